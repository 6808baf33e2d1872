// SPDX-License-Identifier: MIT
// The recurrence replay (recurrence/replay.hpp) on recordings made by hand: a counter-current
// plug flow through a heated bed against its closed-form steady state, energy and mass books
// closed to round-off on a recording of every kind of term, the substep refusal, and a recording
// of other mechanisms or of another shape refused by name.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/recurrence/replay.hpp>

#include <cmath>
#include <random>

using namespace burden;
using namespace burden::recurrence;

namespace {

/// A vertical column of N cells of height h (one solid cell per gas cell, one material): solids
/// charged at the top at T_feed descend one cell per frame (mass M per cell), gas enters the
/// bottom at T_in with mass flow mg and leaves at the top; each node exchanges G = k h with its
/// cell's gas.
Recording plug_column(int N, double L, double ms, double cs, double mg, double cg, double k, double T_in, double T_feed) {
  Recording r;
  const double h = L / N;
  r.lo = {0, 0, 0};
  r.h = {0.1, h, 0.1};
  r.n = {1, N, 1};
  r.gas_cell.resize(N);
  r.near_gas.resize(N);
  for (int j = 0; j < N; ++j) r.gas_cell[j] = r.near_gas[j] = j;
  r.material_names = {"solid"};
  r.heat_capacity = {cs};
  r.emissivity = {0.8};
  r.radius = {0.01};
  r.feed_temperature = T_feed;
  r.gas_cells = N;
  r.gas_volume.assign(N, 0.1 * h * 0.1);
  r.faces.push_back({1, 0, 0, 0});
  for (int j = 0; j + 1 < N; ++j) r.faces.push_back({0, std::uint32_t(j), std::uint32_t(j + 1), -1});
  r.faces.push_back({2, std::uint32_t(N - 1), std::uint32_t(N - 1), -1});
  r.inlet_temperature = {T_in};
  r.gas_heat_capacity = cg;
  r.mechanisms = {"thesis"};
  const double tau = h * 1.0;  // one cell per frame
  r.frame_interval = tau;
  Frame f;
  f.duration = tau;
  const double M = ms * tau;  // the mass of one cell: what passes in one frame
  f.mass_start.assign(N, M);
  f.count.assign(N, 1.0);
  f.exchange.assign(N, k * h);
  const std::uint32_t out = r.outside();
  f.shifts.push_back({0, out, M});
  for (int j = 1; j < N; ++j) f.shifts.push_back({std::uint32_t(j), std::uint32_t(j - 1), M});
  f.shifts.push_back({out, std::uint32_t(N - 1), M});
  f.flux.assign(r.faces.size(), mg);
  f.diffusion.assign(r.faces.size(), 0.0);
  f.eps.assign(N, 0.4);
  f.gas_mass_start.assign(N, 1e-3);
  f.gas_mass_end.assign(N, 1e-3);
  f.wall_heating.assign(N, 0.0);
  f.wall_cooling.assign(N, 0.0);
  r.frames = {f};
  return r;
}

State uniform_state(const Recording& r, double T) {
  State x;
  x.mass = r.frames[0].mass_start;
  x.T.assign(r.nodes(), T);
  x.gas_T.assign(r.gas_cells, T);
  x.gas_mass = r.frames[0].gas_mass_start;
  return x;
}

using Conv = heat::Transfer<heat::NusseltThesis>;

}  // namespace

TEST_CASE("a counter-current plug flow through a heated bed reaches the exchanger's closed-form steady state",
          "[recurrence]") {
  // Steady state, z up from the gas inlet: Cg T_g' = -k (T_g - T_s), Cs T_s' = -k (T_g - T_s) with
  // T_g(0) = T_in, T_s(L) = T_feed: D = T_g - T_s = D0 exp(-a z), a = k (1/Cg - 1/Cs),
  // D0 = (T_in - T_feed) / (1 + k/Cs (1 - exp(-a L)) / a).
  const double L = 2.0, ms = 2.0, cs = 800, mg = 1.0, cg = 1000, k = 1500, T_in = 1273.15, T_feed = 298.15;
  const double Cs = ms * cs, Cg = mg * cg, a = k * (1 / Cg - 1 / Cs);
  const double D0 = (T_in - T_feed) / (1 + k / Cs * (1 - std::exp(-a * L)) / a);
  auto Ts = [&](double z) { return T_in - D0 - k / Cs * D0 * (1 - std::exp(-a * z)) / a; };
  auto error_at = [&](int N, int substeps) {
    Replay<Conv> rp(plug_column(N, L, ms, cs, mg, cg, k, T_in, T_feed), Conv{},
                    uniform_state(plug_column(N, L, ms, cs, mg, cg, k, T_in, T_feed), T_feed), {substeps});
    rp.advance_to(20 * L);  // 20 residence times
    double worst = 0;
    const auto T = rp.cell_temperature();
    for (int j = 0; j < N; ++j) worst = std::max(worst, std::abs(T[j] - Ts((j + 0.5) * L / N)));
    // the discharged burden, at the bottom
    const Books& b = rp.books();
    CHECK(std::abs(b.residual()) < 1e-10 * b.supplied());
    return worst / (T_in - T_feed);
  };
  const double e50 = error_at(50, 4), e100 = error_at(100, 4), e200 = error_at(200, 4);
  UNSCOPED_INFO("max error / (T_in - T_feed): " << e50 << " " << e100 << " " << e200);
  CHECK(e100 < 0.004);  // measured 0.0021 (and 0.0040, 0.0011 at 50 and 200 cells)
  CHECK(e200 < 0.002);
  // first order in the cell size
  CHECK(e50 / e100 == Approx(2.0).margin(0.35));
  CHECK(e100 / e200 == Approx(2.0).margin(0.35));
}

namespace {

using Full = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::ParticleFluidParticle, heat::Radiation,
                            heat::WallConduction>;

/// A 4 x 5 cell slab, two materials, random shifts (discharge and charging too), links by two
/// pair mechanisms, walls for the solids and the gas, backflow at the outlet, three frames.
Recording messy(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Recording r;
  r.n = {4, 5, 1};
  r.h = {0.15, 0.15, 0.2};
  const std::size_t nc = r.solid_cells();
  r.gas_cell.resize(nc);
  r.near_gas.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) r.gas_cell[c] = r.near_gas[c] = static_cast<std::int32_t>(c);
  r.gas_cell[0] = -1;  // a trough below the mesh: no gas exchange
  r.material_names = {"ore", "coal"};
  r.heat_capacity = {800, 1250};
  r.emissivity = {0.8, 0.9};
  r.radius = {0.03, 0.02};
  r.feed_temperature = 300;
  r.gas_cells = nc;
  r.gas_volume.assign(nc, 0.15 * 0.15 * 0.2);
  r.inlet_temperature = {1273, 900};
  r.gas_heat_capacity = 1100;
  r.wall_temperature = 500;
  r.mechanisms = {"thesis", "static", "pfp", "radiation", "wall"};
  r.pair_mechanisms = {"static", "pfp"};
  // faces: inlets under the bottom row, interior faces along y, outlets over the top row
  for (int i = 0; i < 4; ++i) r.faces.push_back({1, std::uint32_t(i), std::uint32_t(i), i % 2});
  for (int j = 0; j + 1 < 5; ++j)
    for (int i = 0; i < 4; ++i) r.faces.push_back({0, std::uint32_t(j * 4 + i), std::uint32_t((j + 1) * 4 + i), -1});
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i + 1 < 4; ++i) r.faces.push_back({0, std::uint32_t(j * 4 + i), std::uint32_t(j * 4 + i + 1), -1});
  for (int i = 0; i < 4; ++i) r.faces.push_back({2, std::uint32_t(16 + i), std::uint32_t(16 + i), -1});
  r.frame_interval = 0.5;
  const std::size_t nn = r.nodes();
  const std::uint32_t out = r.outside();
  for (int k = 0; k < 3; ++k) {
    Frame f;
    f.t0 = 0.5 * k;
    f.duration = 0.5;
    f.mass_start.resize(nn);
    f.count.resize(nn);
    f.exchange.resize(nn);
    for (std::size_t n = 0; n < nn; ++n) {
      f.mass_start[n] = n == 7 ? 0.0 : 5 + 10 * u(rng);  // node 7 empty when recorded
      f.count[n] = 3 + 10 * u(rng);
      f.exchange[n] = 0.5 * u(rng);
    }
    for (std::uint32_t n = 0; n < nn; ++n) {
      if (f.mass_start[n] == 0) continue;
      // a node hands its mass to itself, a neighbour node and, at the bottom row, outside
      const double a = u(rng), b = (n < 8) ? 0.2 * u(rng) : 0.0;
      const auto to = static_cast<std::uint32_t>((n + 2 * (1 + rng() % 3)) % nn);
      f.shifts.push_back({n, n, f.mass_start[n] * (1 - a * 0.3 - b)});
      f.shifts.push_back({n, to, f.mass_start[n] * a * 0.3});
      if (b > 0) f.shifts.push_back({n, out, f.mass_start[n] * b});
    }
    f.shifts.push_back({out, std::uint32_t(nn - 1), 4.0});
    f.shifts.push_back({out, std::uint32_t(nn - 4), 2.5});
    for (int l = 0; l < 60; ++l) {
      auto a = static_cast<std::uint32_t>(rng() % nn), b = static_cast<std::uint32_t>(rng() % nn);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      f.links.push_back({a, b});
      f.link_G.push_back(0.3 * u(rng));
      f.link_G.push_back(0.1 * u(rng));
    }
    f.walls.push_back({3, 4, 0.2, 450.0});
    f.walls.push_back({10, 4, 0.1, 350.0});
    // a gas flow that keeps continuity with a changing gas mass: up the columns, 0.2 kg/s each,
    // with a sideways exchange, the top row's outlets taking the rest
    f.gas_mass_start.resize(nc);
    f.gas_mass_end.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      f.gas_mass_start[c] = 0.4 + 0.05 * u(rng);
      f.gas_mass_end[c] = 0.4 + 0.05 * u(rng);
    }
    f.flux.assign(r.faces.size(), 0.0);
    f.diffusion.assign(r.faces.size(), 0.0);
    std::vector<double> column(4, 0.2);
    for (int i = 0; i < 4; ++i) f.flux[i] = column[i];
    // march up: each cell passes on its inflow less what its gas mass gains
    for (int j = 0; j < 5; ++j) {
      std::vector<double> pass(4);
      for (int i = 0; i < 4; ++i) {
        const std::size_t c = j * 4 + i;
        const double gain = (f.gas_mass_end[c] - f.gas_mass_start[c]) * r.gas_volume[c] / f.duration;
        pass[i] = column[i] - gain;
      }
      // a sideways flux between columns 1 and 2 of this row
      const std::size_t side = 4 + 16 + j * 3 + 1;
      f.flux[side] = 0.01 * (u(rng) - 0.5);
      pass[1] -= f.flux[side];
      pass[2] += f.flux[side];
      for (int i = 0; i < 4; ++i) {
        if (j + 1 < 5) f.flux[4 + j * 4 + i] = pass[i];
        else f.flux[4 + 16 + 15 + i] = pass[i];
        column[i] = pass[i];
      }
    }
    for (std::size_t k2 = 0; k2 < r.faces.size(); ++k2)
      if (r.faces[k2].kind == 0) f.diffusion[k2] = 0.01 * u(rng);
    f.eps.assign(nc, 0.45);
    f.wall_heating.assign(nc, 0.05);
    f.wall_cooling.assign(nc, 0.03);
    r.frames.push_back(f);
  }
  return r;
}

State state_for(const Recording& r) {
  State x;
  x.mass = r.frames[0].mass_start;
  x.mass[7] = 3.0;  // burden where the recording had none
  x.T.resize(r.nodes());
  for (std::size_t n = 0; n < r.nodes(); ++n) x.T[n] = 300 + 5.0 * double(n);
  x.gas_T.assign(r.gas_cells, 800);
  x.gas_mass = r.frames[0].gas_mass_start;
  return x;
}

double total_mass(const State& x) {
  double m = 0;
  for (double v : x.mass) m += v;
  return m;
}

}  // namespace

TEST_CASE("the replay's energy and mass books close to round-off with every kind of term", "[recurrence]") {
  for (Order order : {Order::loop, Order::recurrence}) {
    const Recording r = messy(7);
    ReplaySettings s;
    s.substeps = 3;
    s.order = order;
    const State x0 = state_for(r);
    Replay<Full> rp(r, Full{}, x0, s);
    for (int k = 0; k < 20; ++k) rp.advance_frame();
    const Books& b = rp.books();
    INFO("residual " << b.residual() << " J of " << b.supplied());
    CHECK(std::abs(b.residual()) < 1e-11 * b.supplied());
    CHECK(b.gas_in > 0);
    CHECK(b.discharged > 0);
    CHECK(b.solid_walls != 0);
    CHECK(b.gas_walls != 0);
    CHECK(b.environment != 0);
    CHECK(total_mass(rp.state()) == Approx(total_mass(x0) + b.charged_mass - b.discharged_mass).epsilon(1e-12));
    // the burden is the recording's: after each frame, the next frame's recorded start (seams aside)
    CHECK(b.seam_mass > 0);
    CHECK(total_mass(rp.state()) == Approx(total_mass(State{r.frames[rp.frame()].mass_start, {}, {}, {}, 0})).epsilon(0.2));
    // every mechanism exchanged heat
    for (std::size_t m = 0; m < Full::size; ++m) CHECK(rp.totals().her[m] > 0);
    // temperatures bounded by the coldest and hottest source (feed 300 K, inlets 1273 K, walls)
    for (std::size_t n = 0; n < r.nodes(); ++n)
      if (rp.state().mass[n] > 0) {
        CHECK(rp.state().T[n] > 299.9);
        CHECK(rp.state().T[n] < 1273.2);
      }
  }
}

TEST_CASE("the replay is deterministic for a seed and plays the recording in order", "[recurrence]") {
  const Recording r = messy(3);
  ReplaySettings s;
  s.order = Order::recurrence;
  s.seed = 11;
  Replay<Full> a(r, Full{}, state_for(r), s), b(r, Full{}, state_for(r), s);
  for (int k = 0; k < 10; ++k) {
    a.advance_frame();
    b.advance_frame();
  }
  CHECK(a.state().T == b.state().T);
  Replay<Full> l(r, Full{}, state_for(r), {});
  std::vector<std::size_t> seen;
  for (int k = 0; k < 7; ++k) {
    seen.push_back(l.frame());
    l.advance_frame();
  }
  CHECK(seen == std::vector<std::size_t>{0, 1, 2, 0, 1, 2, 0});
  CHECK(l.time() == Approx(3.5));
}

TEST_CASE("the replay refuses what it cannot play, by name", "[recurrence]") {
  const Recording r = messy(5);
  using Other = heat::Transfer<heat::NusseltThesis, heat::Radiation>;
  try {
    Replay<Other> rp(r, Other{}, state_for(r));
    FAIL("a recording of other mechanisms was replayed");
  } catch (const ParameterError& e) {
    CHECK_THAT(e.what(), Catch::Contains("'recording'") && Catch::Contains("static, pfp"));
  }
  State wrong = state_for(r);
  wrong.T.pop_back();
  CHECK_THROWS_WITH((Replay<Full>(r, Full{}, wrong)), Catch::Contains("'replay state'"));
  ReplaySettings zero;
  zero.substeps = 0;
  CHECK_THROWS_WITH((Replay<Full>(r, Full{}, state_for(r), zero)), Catch::Contains("replay.substeps"));
  // a gas cell filled faster than its gas mass allows over a long substep
  Recording bad = r;
  bad.frames[0].flux[0] += 0.5;  // 0.5 kg/s more into cell 0 than leaves it
  try {
    Replay<Full> rp(bad, Full{}, state_for(bad));
    FAIL("an unbalanced flow was replayed in one substep");
  } catch (const ParameterError& e) {
    CHECK_THAT(e.what(), Catch::Contains("'replay.substeps'") && Catch::Contains("allowed: ["));
  }
  ReplaySettings many;
  many.substeps = 100;
  CHECK_NOTHROW(Replay<Full>(bad, Full{}, state_for(bad), many));
  Recording empty = r;
  empty.frames.clear();
  CHECK_THROWS_WITH((Replay<Full>(empty, Full{}, state_for(r))), Catch::Contains("no frame"));
}

TEST_CASE("a recording's round trip through its file, and a corrupted or foreign file refused by name", "[recurrence]") {
  const Recording r = messy(9);
  const std::string path = "recurrence_round_trip.rec";
  const std::size_t bytes = r.save(path);
  CHECK(bytes > 3 * r.frame_bytes());
  const Recording b = Recording::load(path);
  CHECK(b.n == r.n);
  CHECK(b.gas_cell == r.gas_cell);
  CHECK(b.mechanisms == r.mechanisms);
  CHECK(b.frames.size() == r.frames.size());
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    CHECK(b.frames[k].mass_start == r.frames[k].mass_start);
    CHECK(b.frames[k].link_G == r.frames[k].link_G);
    CHECK(b.frames[k].flux == r.frames[k].flux);
    CHECK(b.frames[k].shifts.size() == r.frames[k].shifts.size());
    CHECK(b.frames[k].walls.size() == r.frames[k].walls.size());
  }
  // the same replay from the file as from memory, to the bit
  Replay<Full> x(r, Full{}, state_for(r)), y(b, Full{}, state_for(b));
  x.advance_to(2.0);
  y.advance_to(2.0);
  CHECK(x.state().T == y.state().T);
  // one byte flipped in the payload: the section's CRC names it
  {
    std::string data;
    {
      std::ifstream in(path, std::ios::binary);
      data.assign(std::istreambuf_iterator<char>(in), {});
    }
    data[data.size() - 100] ^= 0x5a;
    std::ofstream(path + ".bad", std::ios::binary) << data;
    CHECK_THROWS_WITH(Recording::load(path + ".bad"), Catch::Contains("corrupted") && Catch::Contains("frame:2"));
  }
  // a checkpoint is not a recording
  {
    io::CheckpointWriter w("some model");
    w.section("solver").put(1.0);
    w.write(path + ".ck");
    CHECK_THROWS_WITH(Recording::load(path + ".ck"), Catch::Contains("not a recurrence recording"));
  }
  // a recording whose arrays do not fit its layout
  {
    Recording c = r;
    c.frames[1].exchange.pop_back();
    c.save(path + ".short");
    CHECK_THROWS_WITH(Recording::load(path + ".short"), Catch::Contains("frame 1"));
  }
  std::remove(path.c_str());
  std::remove((path + ".bad").c_str());
  std::remove((path + ".ck").c_str());
  std::remove((path + ".short").c_str());
}
