// SPDX-License-Identifier: MIT
// Fuzz-style robustness (issue 6): random and malformed parameters (negative, zero, NaN, inf,
// huge, tiny, mismatched sizes) from a seeded generator, fed to the public constructors and
// validators: Material and MaterialTable, Settings and Solver, walls and box, the gas mesh, the
// gas solver's settings and inlets, the coupling, the heat settings, the slot scene and
// SlotStudy settings, the charging patterns, the drag and convection inputs. Every input is either
// accepted, and then a short run stays finite, or refused with a burden exception (ParameterError
// or another std::invalid_argument). Never a crash, a hang (every run is a few steps of a tiny
// scene), a NaN in an accepted state, or any other exception. A run may still stop with
// NonFiniteError (state restored) only where the input switched the time-step check off, and with
// ConvergenceError where the gas solve cannot converge a step (fields restored, what() says what
// to change); each case prints what happened.
#include "common.hpp"

#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <typeinfo>
#include <vector>

using namespace stiff_test;

namespace {

constexpr double qnan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

/// A malformed value of about the size of `typical`, or a plausible one.
double wild(Random& rng, double typical) {
  switch (rng.next() % 16) {
    case 0: return 0.0;
    case 1: return -typical;
    case 2: return qnan;
    case 3: return inf;
    case 4: return -inf;
    case 5: return 1e300;
    case 6: return -1e300;
    case 7: return 1e-300;
    case 8: return typical * 1e6;
    case 9: return typical * 1e-6;
    case 10: return -0.0;
    case 11: return std::numeric_limits<double>::denorm_min();
    case 12: return std::numeric_limits<double>::max();
    case 13: return -1.0;
    default: return typical * rng.uniform(0.5, 1.5);
  }
}
/// Mostly plausible (within a factor 1.5 of typical), malformed with probability p.
double pick(Random& rng, double typical, double p = 0.08) {
  return rng.uniform() < p ? wild(rng, typical) : typical * rng.uniform(0.67, 1.5);
}
int pick_int(Random& rng, int typical, double p = 0.08) {
  if (rng.uniform() >= p) return typical;
  static const int pool[] = {0, -1, 1, 2, INT_MIN, INT_MAX, 1 << 20, 100000, 3};
  return pool[rng.next() % (sizeof(pool) / sizeof(pool[0]))];
}
std::uint32_t pick_index(Random& rng, std::uint32_t typical, std::uint32_t count, double p = 0.05) {
  if (rng.uniform() >= p) return typical;
  const std::uint32_t pool[] = {count, count + 1, 1000, UINT32_MAX};
  return pool[rng.next() % 4];
}
Vec3 pick_vec(Random& rng, Vec3 typical, double p = 0.05) {
  Vec3 v = typical;
  for (int k = 0; k < 3; ++k)
    if (rng.uniform() < p) v[k] = wild(rng, typical[k] == 0 ? 1.0 : typical[k]);
  return v;
}
bool coin(Random& rng, double p = 0.5) { return rng.uniform() < p; }

/// What the running combination was built from, printed when it fails.
std::string g_desc;
void describe(const char* what, double v) { g_desc += std::string(what) + " " + std::to_string(v) + "; "; }
void describe(const char* what, const Vec3& v) {
  g_desc += std::string(what) + " (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + "); ";
}

/// What happened to the inputs of one case.
struct Tally {
  const char* name;
  int accepted = 0, refused = 0, stopped = 0;
  ~Tally() { std::printf("fuzz %-12s accepted %5d  refused %5d  stopped in the run %4d\n", name, accepted, refused, stopped); }
};

/// Runs one combination: fn() builds, runs, and returns whether the state it ended with is all
/// finite; `checked` says whether the time-step check was on (a run-time stop is then a defect).
template <class Fn>
void attempt(Tally& t, int combo, Fn&& fn) {
  static const bool trace = std::getenv("BURDEN_FUZZ_TRACE") != nullptr;  // which combination is running
  if (trace) std::fprintf(stderr, "fuzz %s %d\n", t.name, combo);
  bool checked = true;
  g_desc.clear();
  try {
    const bool finite = fn(checked);
    INFO("combination " << combo << "\n  built from: " << g_desc);
    CHECK(finite);
    ++t.accepted;
  } catch (const std::invalid_argument& e) {  // ParameterError and its kin
    ++t.refused;
    const std::string w = e.what();
    INFO("combination " << combo << ": " << w);
    CHECK(w.find("parameter '") != std::string::npos);  // it names what to change
    // and the allowed range (an unstable dt: the largest stable one)
    CHECK((w.find("allowed") != std::string::npos || w.find("largest stable dt is") != std::string::npos));
  } catch (const NonFiniteError& e) {
    INFO("combination " << combo << ": " << e.what() << "\n  built from: " << g_desc);
    CHECK_FALSE(checked);
    ++t.stopped;
  } catch (const ConvergenceError& e) {
    // the gas solve refusing a step it cannot converge (inlets of 1e6 m/s...): a burden error that
    // says what to change, fields restored; no up-front check can foresee convergence
    const std::string w = e.what();
    CHECK(w.find("Try a smaller gas time step") != std::string::npos);
    ++t.stopped;
  } catch (const std::exception& e) {
    FAIL("combination " << combo << ": a non-burden exception " << typeid(e).name() << ": " << e.what());
  }
}

template <class P>
bool finite_state(const P& p) {
  bool ok = true;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(isfinite(p.x[i]) && isfinite(p.v[i]) && isfinite(p.w[i]))) ok = false;
  if constexpr (P::template has<field::Temperature>)
    for (double T : p.template get<field::Temperature>())
      if (!(std::isfinite(T) && T > 0)) ok = false;
  if (!ok)
    for (std::size_t i = 0; i < p.size(); ++i)
      std::printf("  particle %zu: x (%g %g %g) v (%g %g %g) w (%g %g %g) r %g m %g frozen %d\n", i, p.x[i].x, p.x[i].y,
                  p.x[i].z, p.v[i].x, p.v[i].y, p.v[i].z, p.w[i].x, p.w[i].y, p.w[i].z, p.radius[i], p.mass[i],
                  p.inv_mass[i] == 0.0);
  return ok;
}

Material random_material(Random& rng, double p = 0.08) {
  Material m;
  m.name = coin(rng, 0.02) ? std::string(300, 'x') : (coin(rng, 0.02) ? std::string() : "fuzz");
  m.density = pick(rng, 2500, p);
  m.youngs_modulus = coin(rng) ? pick(rng, 1e7, p) : pick(rng, 1e9, p);
  m.poisson_ratio = pick(rng, 0.3, p);
  m.friction = pick(rng, 0.3, p);
  m.rolling_friction = pick(rng, 1e-3, p);
  // a few restitutions only: each new one costs the damping's inversion (milliseconds)
  static const double e_pool[] = {0.3, 0.5, 0.8, 1.0};
  m.restitution = e_pool[rng.next() % 4];
  if (coin(rng, p)) m.restitution = wild(rng, 0.8);
  m.cohesion_energy_density = coin(rng, 0.9) ? 0.0 : pick(rng, 1e3, p);
  m.conductivity = pick(rng, 1.0, p);
  m.heat_capacity = pick(rng, 500, p);
  m.emissivity = std::min(1.0, pick(rng, 0.6, p));
  if (coin(rng, 0.05)) m.emissivity = wild(rng, 0.8);
  describe("E", m.youngs_modulus); describe("rho", m.density); describe("nu", m.poisson_ratio);
  describe("mu", m.friction); describe("mu_r", m.rolling_friction); describe("e", m.restitution);
  describe("cohesion", m.cohesion_energy_density); describe("k", m.conductivity); describe("c_p", m.heat_capacity);
  return m;
}

Settings random_settings(Random& rng, double p = 0.05) {
  Settings st;
  st.box.lo = pick_vec(rng, {0, 0, 0}, p);
  st.box.hi = pick_vec(rng, {0.4, 0.4, 0.4}, p);
  for (int k = 0; k < 3; ++k) st.box.periodic[k] = coin(rng, 0.3);
  st.gravity = pick_vec(rng, {0, -9.81, 0}, p);
  st.dt = pick(rng, 1e-5, p);
  st.auto_dt = coin(rng, 0.3);
  st.skin = coin(rng, 0.5) ? -1.0 : pick(rng, 3e-3, p);
  st.design_impact_speed = pick(rng, 3.0, p);
  st.check_time_step = !coin(rng, 0.1);
  st.max_initial_overlap = coin(rng, 0.9) ? 0.05 : wild(rng, 0.05);
  st.sort_every = pick_int(rng, 20, p);
  st.keep_state_every = coin(rng, 0.9) ? 1000 : (coin(rng) ? 0 : 1);
  st.threads = pick_int(rng, 0, p);
  describe("box.lo", st.box.lo); describe("box.hi", st.box.hi); describe("gravity", st.gravity); describe("dt", st.dt);
  describe("auto_dt", st.auto_dt); describe("skin", st.skin); describe("design speed", st.design_impact_speed);
  describe("check dt", st.check_time_step); describe("max_initial_overlap", st.max_initial_overlap);
  return st;
}

/// 0 .. 4 particles in the box (some outside it, some overlapping, some frozen).
template <class S>
void add_random_particles(Random& rng, S& s, const Settings& st, std::uint32_t materials, double p = 0.05) {
  const int n = static_cast<int>(rng.next() % 5);
  for (int k = 0; k < n; ++k) {
    ParticleSpec ps;
    const Vec3 lo = st.box.lo, hi = st.box.hi;
    Vec3 x;
    for (int a = 0; a < 3; ++a)
      x[a] = std::isfinite(lo[a]) && std::isfinite(hi[a]) && hi[a] > lo[a] ? rng.uniform(lo[a], hi[a]) : 0.2;
    ps.x = pick_vec(rng, x, p);
    ps.radius = pick(rng, coin(rng) ? 0.02 : 0.003, p);
    ps.material = pick_index(rng, static_cast<std::uint32_t>(rng.next() % materials), materials, p);
    ps.v = pick_vec(rng, {rng.normal(), rng.normal(), rng.normal()}, p);
    ps.w = pick_vec(rng, {rng.normal(), 0.0, 0.0}, p);
    ps.frozen = coin(rng, 0.1);
    if (coin(rng, 0.3)) ps.temperature = pick(rng, 800, p);
    describe("x", ps.x); describe("r", ps.radius); describe("v", ps.v); describe("w", ps.w);
    describe("frozen", ps.frozen); describe("material", ps.material); describe("T", ps.temperature);
    s.add_particle(ps);
  }
}

Walls random_walls(Random& rng, std::uint32_t materials, double p = 0.05) {
  Walls w;
  const int planes = static_cast<int>(rng.next() % 3);
  for (int k = 0; k < planes; ++k)
    w.add(PlaneWall{pick_vec(rng, {0, 0.01, 0}, p), pick_vec(rng, {0, 1, 0}, p), pick_index(rng, 0, materials, p)});
  if (coin(rng, 0.4)) {
    PolylineWall pl;
    const int nv = static_cast<int>(rng.next() % 5);
    for (int k = 0; k < nv; ++k) pl.vertices.push_back({pick(rng, 0.1 * k + 0.05, p), pick(rng, 0.05 + 0.02 * (k % 2), p)});
    if (nv >= 2 && coin(rng, 0.1)) pl.vertices[1] = pl.vertices[0];  // a zero-length segment
    pl.material = pick_index(rng, 0, materials, p);
    w.add(pl);
  }
  return w;
}

struct Dem2 {
  using contact = contact::ThesisLaw;
};
struct Cohesive {
  using contact = contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::ConstantRolling,
                               contact::SimplifiedJKR>;
};
struct Hot {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::CollisionalConduction, heat::ParticleFluidParticle,
                              heat::Radiation, heat::WallConduction>;
};
struct Gas2 {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction>;
};
struct Gas3 {
  using contact = contact::ThesisLaw;
  using drag = drag::Beetstra;
  using grid = fluid::Cartesian<3>;
  using porosity = fluid::Centroid;
};

constexpr std::uint64_t kSeed = 20261214;

}  // namespace

TEST_CASE("fuzz: materials, pair overrides and the restitution inversion", "[stiff][fuzz]") {
  Random rng(kSeed);
  Tally t{"material"};
  for (int c = 0; c < 600; ++c)
    attempt(t, c, [&](bool&) {
      MaterialTable mt;
      mt.add(random_material(rng, 0.3));
      if (coin(rng, 0.3)) {
        PairOverride o;
        if (coin(rng)) o.friction = wild(rng, 0.3);
        if (coin(rng)) o.restitution = wild(rng, 0.8);
        if (coin(rng)) o.rolling_friction = wild(rng, 1e-3);
        if (coin(rng)) o.cohesion_energy_density = wild(rng, 1.0);
        mt.set_pair(pick_index(rng, 0, 1, 0.3), pick_index(rng, 0, 1, 0.3), o);
      }
      const MaterialPair mp = mt.pair(0, 0);
      const double cn = contact::hertz_damping_from_restitution(mp.restitution);
      const bool ok = std::isfinite(mp.E_star) && mp.E_star > 0 && std::isfinite(mp.G_star) && mp.G_star > 0 &&
                      std::isfinite(cn) && cn >= 0;
      if (!ok)
        std::printf("material E %g nu %g rho %g e %g: E* %g G* %g c_n %g\n", mt[0].youngs_modulus, mt[0].poisson_ratio,
                    mt[0].density, mp.restitution, mp.E_star, mp.G_star, cn);
      return ok;
    });
}

TEST_CASE("fuzz: Settings, box, walls, particles and a DEM run of a few steps", "[stiff][fuzz]") {
  Random rng(kSeed + 1);
  Tally t{"dem"};
  for (int c = 0; c < 1200; ++c)
    attempt(t, c, [&](bool& checked) {
      MaterialTable mt;
      mt.add(random_material(rng, 0.015));
      mt.add(random_material(rng, 0.015));
      const Settings st = random_settings(rng, 0.02);
      checked = st.check_time_step;
      const Walls w = random_walls(rng, 2);
      if (coin(rng, 0.2)) {
        Solver<Cohesive> s(mt, w, st);
        add_random_particles(rng, s, st, 2);
        s.run(5);
        return finite_state(s.particles());
      }
      Solver<Dem2> s(mt, w, st);
      add_random_particles(rng, s, st, 2);
      s.run(5);
      return finite_state(s.particles());
    });
}

TEST_CASE("fuzz: heat settings, particle temperatures and a hot run of a few steps", "[stiff][fuzz]") {
  Random rng(kSeed + 2);
  Tally t{"heat"};
  for (int c = 0; c < 600; ++c)
    attempt(t, c, [&](bool& checked) {
      MaterialTable mt;
      mt.add(random_material(rng, 0.05));
      Settings st = random_settings(rng, 0.02);
      checked = st.check_time_step;
      st.heat.interval = pick_int(rng, 2, 0.1);
      st.heat.initial_temperature = pick(rng, 600, 0.1);
      st.heat.ambient_temperature = pick(rng, 900, 0.1);
      st.heat.ambient_void_fraction = std::min(1.0, pick(rng, 0.5, 0.1));
      const int nw = static_cast<int>(rng.next() % 3);
      for (int k = 0; k < nw; ++k) st.heat.wall_temperature.push_back(coin(rng, 0.2) ? qnan : pick(rng, 700, 0.1));
      st.heat.tolerance = pick(rng, 1e-12, 0.1);
      describe("heat.interval", st.heat.interval); describe("T0", st.heat.initial_temperature);
      describe("T_amb", st.heat.ambient_temperature); describe("eps_amb", st.heat.ambient_void_fraction);
      for (double Tw : st.heat.wall_temperature) describe("T_wall", Tw);
      describe("tolerance", st.heat.tolerance);
      Solver<Hot> s(mt, random_walls(rng, 1), st);
      add_random_particles(rng, s, st, 1);
      s.run(4);
      return finite_state(s.particles()) && std::isfinite(s.thermal().totals().total());
    });
}

TEST_CASE("fuzz: gas mesh, gas properties and solver settings, inlets, outlet, coupling, and a coupled run", "[stiff][fuzz]") {
  Random rng(kSeed + 3);
  Tally t{"gas"};
  for (int c = 0; c < 700; ++c)
    attempt(t, c, [&](bool& checked) {
      const bool three = coin(rng, 0.4);
      MaterialTable mt;
      mt.add(random_material(rng, 0.02));
      Settings st = random_settings(rng, 0.02);
      checked = st.check_time_step;
      // the mesh: its sizes only as big as a few steps can afford, unless malformed (not run then)
      std::array<int, 3> cells{pick_int(rng, 3, 0.03), pick_int(rng, 4, 0.03), pick_int(rng, 2, 0.03)};
      // a huge count along one axis alone is valid and only slow: make it huge along all, which
      // the mesh refuses (too many cells in all) before allocating anything
      for (int n : cells)
        if (n == (1 << 20) || n == 100000) cells = {1 << 20, 1 << 20, 1 << 20};
      const Vec3 lo = pick_vec(rng, st.box.lo, 0.02), hi = pick_vec(rng, st.box.hi, 0.02);
      fluid::GasSettings gs;
      gs.gas.viscosity = pick(rng, 1.8e-5, 0.02);
      gs.gas.density = pick(rng, 1.2, 0.02);
      gs.gas.ideal_gas = coin(rng, 0.7);
      gs.gas.molar_mass = pick(rng, 0.029, 0.02);
      gs.gas.temperature = pick(rng, 600, 0.02);
      gs.gas.pressure = pick(rng, 101325, 0.02);
      gs.gas.conductivity = pick(rng, 0.03, 0.02);
      gs.gas.heat_capacity = pick(rng, 1000, 0.02);
      gs.gas.prandtl = pick(rng, 0.7, 0.02);
      const int ninlets = static_cast<int>(rng.next() % 3);
      for (int k = 0; k < ninlets; ++k) {
        fluid::Inlet in;
        in.axis = pick_int(rng, coin(rng) ? 0 : 1, 0.03);
        in.high_side = coin(rng, 0.3);
        in.lo = pick_vec(rng, lo, 0.02);
        in.hi = pick_vec(rng, hi, 0.02);
        in.velocity = pick(rng, 1.0, 0.03);
        in.temperature = pick(rng, 1000, 0.03);
        in.start_time = coin(rng, 0.8) ? 0.0 : wild(rng, 1e-4);
        gs.inlets.push_back(in);
      }
      gs.outlet.axis = pick_int(rng, 1, 0.03);
      gs.outlet.high_side = !coin(rng, 0.1);
      gs.outlet.pressure = pick(rng, 101325, 0.03);
      gs.gravity = pick_vec(rng, st.gravity, 0.05);
      gs.solver.max_iterations = pick_int(rng, 100, 0.05);
      gs.solver.mass_tolerance = pick(rng, 1e-8, 0.05);
      gs.solver.velocity_tolerance = pick(rng, 1e-6, 0.05);
      gs.solver.relax_velocity = std::min(1.0, pick(rng, 0.7, 0.05));
      gs.solver.relax_pressure = std::min(1.0, pick(rng, 0.9, 0.05));
      gs.solver.viscous_transpose = coin(rng);
      if (coin(rng, 0.3)) gs.wall_temperature = pick(rng, 800, 0.2);
      if (coin(rng, 0.3)) gs.wall_hydraulic_diameter = wild(rng, 0.5);
      describe("cells.x", cells[0]); describe("cells.y", cells[1]); describe("cells.z", cells[2]);
      describe("grid.lo", lo); describe("grid.hi", hi); describe("mu_g", gs.gas.viscosity);
      describe("rho_g", gs.gas.density); describe("ideal", gs.gas.ideal_gas); describe("M", gs.gas.molar_mass);
      describe("T_g", gs.gas.temperature); describe("p", gs.gas.pressure); describe("k_g", gs.gas.conductivity);
      describe("cp_g", gs.gas.heat_capacity); describe("Pr", gs.gas.prandtl);
      for (const auto& in : gs.inlets) {
        describe("inlet.axis", in.axis); describe("inlet.high", in.high_side); describe("inlet.lo", in.lo);
        describe("inlet.hi", in.hi); describe("inlet.U", in.velocity); describe("inlet.T", in.temperature);
        describe("inlet.t0", in.start_time);
      }
      describe("outlet.axis", gs.outlet.axis); describe("outlet.high", gs.outlet.high_side);
      describe("outlet.p", gs.outlet.pressure); describe("g_gas", gs.gravity);
      describe("T_wall", gs.wall_temperature); describe("D_h", gs.wall_hydraulic_diameter);
      fluid::CouplingSettings cs;
      cs.interval = pick_int(rng, 5, 0.03);
      cs.clamp.eps_min = std::min(0.9, pick(rng, 0.25, 0.03));
      cs.max_relaxation = std::min(2.0, pick(rng, 1.0, 0.03));
      cs.require_coverage = coin(rng, 0.7);
      describe("interval", cs.interval); describe("eps_min", cs.clamp.eps_min); describe("max_relax", cs.max_relaxation);
      auto run = [&](auto grid, auto model) {
        using M = decltype(model);
        using S = Solver<M>;
        if (coin(rng, 0.3)) {
          grid.min_open = pick(rng, 0.1, 0.2);
          const int samples = pick_int(rng, 4, 0.2);
          grid.cut([&](const Vec3& x) { return x.y > 0.05 * (x.x - lo.x); }, samples);
        }
        S s(mt, random_walls(rng, 1, 0.02), st, typename S::coupling_type(std::move(grid), gs, cs));
        add_random_particles(rng, s, st, 1, 0.02);
        if (s.gas().grid().size() > 4096) return true;  // built, not run: a few steps must stay cheap
        s.run(6);
        for (double e : s.gas().void_fraction())
          if (!(e > 0 && e <= 1)) return false;
        for (double p : s.gas().pressure())
          if (!std::isfinite(p)) return false;
        return finite_state(s.particles());
      };
      if (three) return run(fluid::Cartesian<3>(cells, lo, hi), Gas3{});
      return run(fluid::Cartesian<2>({cells[0], cells[1]}, lo, hi), Gas2{});
    });
}

TEST_CASE("fuzz: slot geometry, inlets, SlotStudy settings and charging patterns, pour and a few discharge steps", "[stiff][fuzz]") {
  Random rng(kSeed + 4);
  Tally t{"slot"};
  for (int c = 0; c < 500; ++c)
    attempt(t, c, [&](bool&) {
      scenes::SlotStudySettings ss;
      auto& g = ss.geometry;
      g.width = pick(rng, 0.8, 0.05);
      g.height = pick(rng, 0.6, 0.05);
      g.depth = pick(rng, 0.24, 0.05);
      g.taper = coin(rng, 0.7) ? 0.0 : pick(rng, 0.05, 0.1);
      g.screw_length = pick(rng, 0.25, 0.05);
      g.opening_width = pick(rng, 0.24, 0.05);
      g.trough_depth = pick(rng, 0.3, 0.05);
      g.headroom = pick(rng, 1.0, 0.05);
      g.wall_material = pick_index(rng, 1, 2, 0.05);
      const int nsp = coin(rng, 0.05) ? 0 : 1 + static_cast<int>(rng.next() % 2);
      ss.species.clear();
      for (int k = 0; k < nsp; ++k)
        ss.species.push_back({static_cast<std::size_t>(rng.next() % 12), pick(rng, 0.06, 0.05),
                              pick_index(rng, 0, 2, 0.05)});
      ss.dt = pick(rng, 7.5e-5, 0.05);
      ss.settle_time = pick(rng, 1e-3, 0.05);
      ss.rest_threshold = pick(rng, 1e-4, 0.05);
      ss.discharge_rate = coin(rng, 0.2) ? wild(rng, 10.0) : pick(rng, 10.0);
      ss.along_screw = coin(rng, 0.7) ? 0.0 : pick(rng, 0.3, 0.2);
      ss.feed_temperature = pick(rng, 298.15, 0.05);
      ss.seed = rng.next();
      ss.inlets.height = pick(rng, 0.3, 0.05);
      ss.inlets.width = pick(rng, 0.15, 0.05);
      ss.inlets.velocity = pick(rng, 1.0, 0.05);
      ss.inlets.temperature = pick(rng, 1273, 0.05);
      ss.inlets.start_time = coin(rng, 0.9) ? 0.0 : wild(rng, 1.0);
      ss.mesh_cells_x = pick_int(rng, 4, 0.05);
      ss.mesh_cells_y = pick_int(rng, 4, 0.05);
      ss.gas_solver.max_iterations = 60;
      ss.coupling_interval = pick_int(rng, 10, 0.05);
      ss.heat.interval = pick_int(rng, 1, 0.05);
      scenes::CentralBand band;
      band.material = pick_index(rng, 1, 2, 0.1);
      band.width = pick(rng, 0.3, 0.1);
      band.centre = coin(rng, 0.5) ? -1.0 : pick(rng, 0.4, 0.1);
      auto run = [&](auto study) {
        study.pour();
        for (int k = 0; k < 4; ++k) study.discharge_step([](std::uint64_t, const scenes::Removed&) {});
        return finite_state(study.solver().particles());
      };
      MaterialTable mt = scenes::thesis_materials();
      switch (rng.next() % 3) {
        case 0: {
          band.validate(g.width);
          return run(scenes::SlotStudy<Dem2, scenes::CentralBand>(ss, mt, band));
        }
        case 1: return run(scenes::SlotStudy<Dem2>(ss, mt));
        default: {
          // the hot gas scene: only meshes a few steps can afford
          if (double(ss.mesh_cells_x) * ss.mesh_cells_y > 4096) { ss.validate(); return true; }
          return run(scenes::SlotStudy<Gas2>(ss, mt));
        }
      }
    });
}

// drag::validate and heat::validate bound their inputs to a physical envelope inside which every
// correlation is finite (they once accepted any positive double, and rho or mu = 1e300 or d = 1e300
// overflowed to inf or NaN); drag::terminal_velocity once looped on an infinite Stokes start.
TEST_CASE("fuzz: drag, convection and porosity inputs, mismatched sizes", "[stiff][fuzz][kernels]") {
  Random rng(kSeed + 5);
  Tally t{"kernels"};
  for (int c = 0; c < 800; ++c)
    attempt(t, c, [&](bool&) {
      const drag::Input in{pick(rng, 0.01, 0.2), std::min(1.0, pick(rng, 0.5, 0.2)), pick(rng, 1.0, 0.2),
                           pick(rng, 1.2, 0.2), pick(rng, 1.8e-5, 0.2)};
      const double K = drag::checked_coefficient(drag::DiFelice{}, in) + drag::checked_coefficient(drag::ErgunWenYu{}, in) +
                       drag::checked_coefficient(drag::Beetstra{}, in);
      const heat::ConvectionInput ci{in.d, in.eps, in.slip, in.rho, in.mu, pick(rng, 0.03, 0.2), pick(rng, 0.7, 0.2)};
      heat::validate(ci);
      const double G = heat::Gunn{}.conductance(ci) + heat::NusseltThesis{}.conductance(ci) + heat::RanzMarshall{}.conductance(ci);
      bool ok = std::isfinite(K) && K > 0 && std::isfinite(G) && G > 0;
      describe("d", in.d); describe("eps", in.eps); describe("slip", in.slip); describe("rho", in.rho);
      describe("mu", in.mu); describe("K", K); describe("G", G);
      {
        const double vt = drag::terminal_velocity(drag::DiFelice{}, in.d, pick(rng, 2500, 0.2), in.rho, in.mu,
                                                  pick(rng, 9.81, 0.2), in.eps);
        ok = ok && std::isfinite(vt) && vt >= 0;
      }
      // porosity with sizes that may not match
      const fluid::Cartesian<3> grid({3, 3, 3}, {0, 0, 0}, {0.3, 0.3, 0.3});
      std::vector<Vec3> x(rng.next() % 4, Vec3{0.15, 0.15, 0.15});
      std::vector<double> r(coin(rng, 0.8) ? x.size() : rng.next() % 4, pick(rng, 0.03, 0.2));
      std::vector<double> solid, eps;
      fluid::PorosityClamp clamp;
      clamp.eps_min = pick(rng, 0.25, 0.2);
      fluid::void_fraction(fluid::DividedVolume{}, grid, std::span<const Vec3>(x), std::span<const double>(r), clamp,
                           solid, eps);
      std::vector<double> s2(coin(rng, 0.8) ? grid.size() : rng.next() % 40, 0.0);
      fluid::void_fraction_from_solid(grid, std::span<const double>(s2), clamp, eps);
      for (double e : eps) ok = ok && e >= clamp.eps_min && e <= 1.0;
      return ok;
    });
}
