// SPDX-License-Identifier: MIT
// The gas mesh split over ranks (fluid::RowSplit, bands of cell rows along y): the SIMPLEC solve
// for a given porosity and drag field, against the whole mesh solved serially on each rank.
//   slot:  the reduction shaft's tapered slot (20 x 44 cells of 0.15 m, cut and masked cells
//          next to the inclined walls, the two side-wall inlets at 4 m/s), an ideal gas through a
//          packed bed of 60 mm spheres whose void fraction varies in space and in time (Ergun's
//          drag), 40 gas steps: the pressure builds up against the bed (a damped swing);
//   box:   a 3-D mesh (6 x 12 x 4 cells) with a floor inlet patch and a side inlet, a bed in its
//          lower half, 10 steps;
//   cuts:  the slot on uneven bands (np2: 30 / 14 rows; np3: 40 / 2 / 2);
//   coupled: a DomainSolver whose model splits the gas (gas_part) on the parallel tests' gas bed
//          against the serial Solver (positions, gas fields, momentum balance, replicas);
//   failures: an unconverged split solve throws on every rank (fields restored); the energy
//          equation on a split mesh is refused;
//   bad:   cuts that leave a rank one row are refused on every rank.
// Checked per step: pressure (relative to the bed's pressure drop), face velocities (relative to
// their largest), mass balance in = out + storage; at the end the SIMPLEC iterations, the Krylov
// iterations and the halo bytes are printed (docs/scaling.md quotes them).
#include <burden/burden.hpp>
#include <burden/drag/ergun_wen_yu.hpp>
#include <burden/fluid/split.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>
#include <burden/scenes/slot.hpp>

#include "gas_scene.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;

namespace {
int failures = 0;

void check(bool ok, const char* what, int rank) {
  if (!ok) {
    ++failures;
    std::printf("rank %d: FAILED: %s\n", rank, what);
  }
}

/// The bed: eps in [0.36, 0.5] varying with position and time, Ergun's beta for 60 mm spheres at
/// rest (1 m/s slip), in every cell (each rank sets all; a split rank reads its rows and halos).
template <class G>
void set_bed(G& s, int step, double bed_top) {
  const auto& m = s.grid();
  const double d = 0.06, vp = std::numbers::pi / 6 * d * d * d;
  const double rho = s.settings().gas.rho(s.settings().gas.pressure, s.settings().gas.temperature);
  for (std::size_t c = 0; c < m.size(); ++c) {
    const Vec3 x = m.center(c);
    double eps = 1.0;
    if (x.y < bed_top) eps = 0.43 + 0.05 * std::sin(3.0 * x.x + 1.7 * x.y + 0.3 * step) * std::cos(2.0 * x.z + 0.2 * step);
    s.void_fraction()[c] = eps;
    s.drag_coefficient()[c] = eps < 1.0 ? drag::ErgunWenYu{}.coefficient({d, eps, 1.0, rho, 1.8e-5}) * (1.0 - eps) / vp : 0.0;
    for (int a = 0; a < G::grid_type::dim; ++a) s.drag_velocity(a)[c] = 0.0;
  }
}

struct Diff {
  double p = 0, u = 0, balance = 0;
};

/// Run the serial and the split solver side by side; the largest differences over the steps.
template <int D, class Split>
Diff compare(const char* name, const fluid::Cartesian<D>& mesh, const fluid::GasSettings& gs, Split part, int steps,
             double dt, double bed_top, const MpiComm& world, double tol_p, double tol_u) {
  fluid::GasSolver<D> serial(mesh, gs);
  fluid::GasSolver<D, Split> split(mesh, gs, std::move(part));
  Diff worst;
  long it_serial = 0, it_split = 0;
  for (int k = 1; k <= steps; ++k) {
    set_bed(serial, k, bed_top);
    set_bed(split, k, bed_top);
    const auto rs = serial.advance(dt, k * dt);
    const auto rp = split.advance(dt, k * dt);
    it_serial += rs.iterations;
    it_split += rp.iterations;
    const auto p = split.gathered(split.pressure());
    double pmin = 1e300, pmax = -1e300, dp = 0;
    for (std::size_t c = 0; c < mesh.size(); ++c) {
      if (split.grid().masked(c)) continue;
      pmin = std::min(pmin, serial.pressure()[c]);
      pmax = std::max(pmax, serial.pressure()[c]);
      dp = std::max(dp, std::abs(p[c] - serial.pressure()[c]));
    }
    double du = 0, umax = 0;
    for (int a = 0; a < D; ++a) {
      const auto u = split.gathered(split.face_velocity(a), a);
      for (std::size_t f = 0; f < u.size(); ++f) {
        du = std::max(du, std::abs(u[f] - serial.face_velocity(a)[f]));
        umax = std::max(umax, std::abs(serial.face_velocity(a)[f]));
      }
    }
    worst.p = std::max(worst.p, dp / (pmax - pmin));
    worst.u = std::max(worst.u, du / umax);
    worst.balance = std::max(worst.balance, std::abs(rp.inlet_mass_flow - rp.outlet_mass_flow - rp.storage_rate) /
                                                rp.inlet_mass_flow);
    // the report's sums agree with the serial ones
    worst.balance = std::max(worst.balance, std::abs(rp.inlet_mass_flow - rs.inlet_mass_flow) / rs.inlet_mass_flow);
  }
  const auto& st = split.part().stats();
  const double bytes = world.sum(static_cast<double>(st.halo_bytes));
  if (world.rank() == 0)
    std::printf("%s on %d rank(s), bands %s: max |dp| / dp_bed %.2e, max |du| / u_max %.2e, balance %.1e; SIMPLEC "
                "iterations %ld serial, %ld split; per split solve: %.1f BiCGSTAB, %.1f CG iterations; %llu halo "
                "exchanges, %.0f bytes (all ranks) per gas step, %llu reductions per step on a rank\n",
                name, world.size(),
                [&] {
                  std::string b;
                  for (int c : split.part().cuts()) b += std::to_string(c) + " ";
                  return b;
                }().c_str(),
                worst.p, worst.u, worst.balance, it_serial, it_split,
                static_cast<double>(st.momentum_iterations) / std::max(1.0, static_cast<double>(st.momentum_solves)),
                static_cast<double>(st.pressure_iterations) / std::max(1.0, static_cast<double>(st.pressure_solves)),
                static_cast<unsigned long long>(st.halo_exchanges / steps), bytes / steps,
                static_cast<unsigned long long>(st.reductions / steps));
  check(worst.p < tol_p, (std::string(name) + ": pressure against the serial solve").c_str(), world.rank());
  check(worst.u < tol_u, (std::string(name) + ": velocities against the serial solve").c_str(), world.rank());
  check(worst.balance < 1e-8, (std::string(name) + ": mass balance and inflow").c_str(), world.rank());
  return worst;
}

/// The costs on a bigger 3-D mesh (nx x ny x nz cells over 0.1 m cells, a floor inlet, a bed in
/// the lower half): the serial solve on rank 0 alone (the others wait), then the split one on
/// every rank; wall times, iterations, bytes, and the largest differences (docs/scaling.md).
void bench(int nx, int ny, int nz, int steps, const MpiComm& world) {
  fluid::GasSettings gs;
  fluid::Inlet floor;
  floor.axis = 1;
  floor.lo = {0.25 * nx * 0.1, 0, 0.25 * nz * 0.1};
  floor.hi = {0.75 * nx * 0.1, 0, 0.75 * nz * 0.1};
  floor.velocity = 2.0;
  floor.temperature = gs.gas.temperature;
  gs.inlets = {floor};
  const fluid::Cartesian<3> mesh({nx, ny, nz}, Vec3{0, 0, 0}, Vec3{0.1 * nx, 0.1 * ny, 0.1 * nz});
  const double dt = 4e-3, top = 0.05 * ny;
  std::vector<double> p_serial;
  std::array<std::vector<double>, 3> u_serial;
  double t_serial = 0;
  long it_serial = 0;
  if (world.rank() == 0) {
    fluid::GasSolver<3> serial(mesh, gs);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 1; k <= steps; ++k) {
      set_bed(serial, k, top);
      it_serial += serial.advance(dt, k * dt).iterations;
    }
    t_serial = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    p_serial = serial.pressure();
    for (int a = 0; a < 3; ++a) u_serial[a] = serial.face_velocity(a);
  }
  world.barrier();
  fluid::GasSolver<3, fluid::RowSplit<MpiComm>> split(mesh, gs, fluid::RowSplit<MpiComm>(world));
  const double c0 = world.comm_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  long it_split = 0;
  for (int k = 1; k <= steps; ++k) {
    set_bed(split, k, top);
    it_split += split.advance(dt, k * dt).iterations;
  }
  const double t_split = world.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const double comm = world.max(world.comm_seconds() - c0);
  const auto p = split.gathered(split.pressure());
  std::array<std::vector<double>, 3> u;
  for (int a = 0; a < 3; ++a) u[a] = split.gathered(split.face_velocity(a), a);
  const auto& st = split.part().stats();
  const double bytes = world.sum(static_cast<double>(st.halo_bytes));
  if (world.rank() == 0) {
    double dp = 0, du = 0, umax = 0;
    const auto [lo, hi] = std::minmax_element(p_serial.begin(), p_serial.end());
    for (std::size_t c = 0; c < p.size(); ++c) dp = std::max(dp, std::abs(p[c] - p_serial[c]));
    for (int a = 0; a < 3; ++a)
      for (std::size_t f = 0; f < u[a].size(); ++f) {
        du = std::max(du, std::abs(u[a][f] - u_serial[a][f]));
        umax = std::max(umax, std::abs(u_serial[a][f]));
      }
    std::printf("bench %d x %d x %d cells, %d steps on %d rank(s): serial %.2f s (%ld SIMPLEC iterations), split %.2f s "
                "(%ld; communication %.0f %%); per split solve %.1f BiCGSTAB, %.1f CG iterations; %.0f halo bytes per "
                "step (all ranks); |dp| / dp %.1e, |du| / u_max %.1e\n",
                nx, ny, nz, steps, world.size(), t_serial, it_serial, t_split, it_split, 100 * comm / t_split,
                static_cast<double>(st.momentum_iterations) / std::max(1.0, static_cast<double>(st.momentum_solves)),
                static_cast<double>(st.pressure_iterations) / std::max(1.0, static_cast<double>(st.pressure_solves)),
                bytes / steps, dp / (*hi - *lo), du / umax);
  }
}

/// The coupled run: a DomainSolver whose model splits the gas mesh (gas_part), on the parallel
/// tests' gas bed (tests/parallel/gas_scene.hpp: 384 spheres settling into a slot, gas blown
/// through the floor), against the serial Solver on rank 0: positions, velocities, the gas
/// fields; the interphase momentum balance (the particles' fluid forces against the cells'
/// reaction, each summed over the ranks) and the replicas' agreement after every coupling step.
struct SplitGasDem : test::GasDem {
  using gas_part = fluid::RowSplit<MpiComm>;
};

void coupled(int layers, int steps, const MpiComm& world, double tol_x) {
  const int rank = world.rank();
  test::GasBed c(layers);
  const int ny = static_cast<int>(c.s.box.hi.y / 0.01 + 0.5);
  Solver<SplitGasDem>::coupling_type cp(fluid::Cartesian<2>({8, ny}, c.s.box.lo, c.s.box.hi), c.gs, c.cs, {}, {},
                                        fluid::RowSplit<MpiComm>(world));
  DomainSolver<SplitGasDem, MpiComm> dom(world, c.mt, c.walls, c.s, cp, c.specs);
  const int interval = c.cs.interval;
  int disagree = 0;
  double worst_balance = 0;
  for (int k = 0; k < steps / interval; ++k) {
    dom.run(static_cast<std::uint64_t>(interval));
    disagree += !dom.gas_replicas_agree();
    const auto& p = dom.local().particles();
    const auto& ff = p.template get<field::FluidForce>();
    Vec3 f{}, react{};
    for (std::size_t i = 0; i < dom.owned(); ++i) f += ff[i];
    for (const Vec3& q : dom.local().coupling().reaction()) react += q;
    std::vector<double> s{f.x, f.y, f.z, react.x, react.y, react.z};
    world.sum_in_place(s);
    const Vec3 F{s[0], s[1], s[2]}, R{s[3], s[4], s[5]};
    const auto& rep = dom.local().coupling().last_report();
    worst_balance = std::max({worst_balance, norm(F + R) / norm(F), norm(rep.particle_force - F) / norm(F),
                              norm(rep.gas_reaction - R) / norm(F),
                              norm(rep.drag_on_particles - rep.drag_of_cells) / norm(rep.drag_on_particles)});
  }
  // checkpoints of a split gas are refused on every rank (not written yet)
  bool refused = false;
  try {
    dom.save("mpi_gas_split.ckpt");
  } catch (const ParameterError& e) {
    refused = e.parameter() == "checkpoint";
  }
  check(world.sum(static_cast<std::int64_t>(refused)) == world.size(), "coupled: a checkpoint refused on every rank", rank);
  const auto g = dom.gather();
  const auto& gas = dom.local().gas();
  const auto& st = gas.part().stats();
  const double halo = world.sum(static_cast<double>(st.halo_bytes));
  const double whole = static_cast<double>(st.whole_bytes);
  const auto ex = dom.local().coupling().exchanges();
  if (rank != 0) return;
  Solver<test::GasDem> ref(c.mt, c.walls, c.s, c.coupling<test::GasDem>());
  for (const auto& sp : c.specs) ref.add_particle(sp);
  ref.run(static_cast<std::uint64_t>(steps / interval * interval));
  const auto& p = ref.particles();
  bool all = g.size() == p.size();
  double dx = 0, dv = 0;
  for (std::size_t i = 0; all && i < p.size(); ++i) {
    const std::size_t k = p.id[i];
    all = k < g.size() && g[k].id == k;
    if (!all) break;
    dx = std::max(dx, norm(c.s.box.separation(g[k].x, p.x[i])));
    dv = std::max(dv, norm(g[k].v - p.v[i]));
  }
  const auto& ga = ref.gas();
  double pmin = 1e300, pmax = -1e300, dp = 0, du = 0, umax = 0;
  for (std::size_t k = 0; k < ga.pressure().size(); ++k) {
    pmin = std::min(pmin, ga.pressure()[k]);
    pmax = std::max(pmax, ga.pressure()[k]);
    dp = std::max(dp, std::abs(ga.pressure()[k] - gas.pressure()[k]));
  }
  for (int a = 0; a < 2; ++a)
    for (std::size_t k = 0; k < ga.face_velocity(a).size(); ++k) {
      umax = std::max(umax, std::abs(ga.face_velocity(a)[k]));
      du = std::max(du, std::abs(ga.face_velocity(a)[k] - gas.face_velocity(a)[k]));
    }
  std::printf("coupled on %d rank(s), %zu particles, %d steps (%llu gas steps): max |dx| %.2e m, |dv| %.2e m/s; "
              "|dp| / dp %.2e, |du| / u_max %.2e; momentum balance %.1e; replicas disagreed %d times; per gas step "
              "%.0f halo bytes (all ranks), %.0f bytes made whole (per rank); per split solve %.1f BiCGSTAB, %.1f CG "
              "iterations\n",
              world.size(), p.size(), steps, static_cast<unsigned long long>(ex), dx, dv, dp / (pmax - pmin), du / umax,
              worst_balance, disagree, halo / static_cast<double>(ex), whole / static_cast<double>(ex),
              static_cast<double>(st.momentum_iterations) / std::max(1.0, static_cast<double>(st.momentum_solves)),
              static_cast<double>(st.pressure_iterations) / std::max(1.0, static_cast<double>(st.pressure_solves)));
  check(all, "coupled: every id gathered once", rank);
  check(dx < tol_x, "coupled: positions against the serial run", rank);
  check(dp < 1e-8 * (pmax - pmin) && du < 1e-8 * umax, "coupled: gas fields against the serial run", rank);
  check(worst_balance < 1e-12, "coupled: interphase momentum balance over the ranks", rank);
  check(disagree == 0, "coupled: every rank holds the same whole gas fields", rank);
}

fluid::GasSettings slot_settings(const scenes::SlotGeometry& g) {
  const scenes::SlotInlets in;
  fluid::GasSettings gs;
  gs.gas.temperature = in.temperature;
  gs.inlets = g.gas_inlets(in);
  return gs;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  const int rank = world.rank(), np = world.size();
  using Split = fluid::RowSplit<MpiComm>;
  try {
    if (argc >= 2 && std::string(argv[1]) == "--bench") {  // docs/scaling.md's costs
      const int nx = argc > 2 ? std::atoi(argv[2]) : 20, ny = argc > 3 ? std::atoi(argv[3]) : 40;
      const int nz = argc > 4 ? std::atoi(argv[4]) : 20, steps = argc > 5 ? std::atoi(argv[5]) : 3;
      bench(nx, ny, nz, steps, world);
      return 0;
    }
    scenes::SlotGeometry g;
    g.taper = 0.45;  // inclined walls: cut and masked cells on every band
    const auto gs = slot_settings(g);
    // not bit for bit: the split solves its linear systems by Krylov iterations to a relative
    // residual of 1e-12 (momentum) and 1e-10 (pressure; the serial one factorises it), so each
    // SIMPLEC iteration differs by about that; both take the same SIMPLEC iterations here
    // (measured ~1e-13 of the pressure drop and of the largest velocity). A step that stopped one
    // SIMPLEC iteration apart would differ by up to the convergence tolerances (1e-7 velocity).
    compare("slot", g.gas_mesh(), gs, Split(world), 40, 50 * 7.5e-5, g.height, world, 1e-10, 1e-10);

    fluid::GasSettings bs;
    fluid::Inlet floor;
    floor.axis = 1;
    floor.lo = {0.2, 0, 0.1};
    floor.hi = {0.4, 0, 0.3};
    floor.velocity = 2.0;
    floor.temperature = bs.gas.temperature;
    fluid::Inlet side = floor;
    side.axis = 0;
    side.lo = {0, 0.1, 0};
    side.hi = {0, 0.3, 0.4};
    side.velocity = 1.0;
    bs.inlets = {floor, side};
    const fluid::Cartesian<3> box({6, 12, 4}, Vec3{0, 0, 0}, Vec3{0.6, 1.2, 0.4});
    compare("box", box, bs, Split(world), 10, 4e-3, 0.6, world, 1e-10, 1e-10);

    if (np == 2) compare("cuts", g.gas_mesh(), gs, Split(world, {0, 30, 44}), 10, 50 * 7.5e-5, g.height, world, 1e-10, 1e-10);
    // the thinnest bands: the middle and the last rank 2 rows (a halo as deep as the band)
    if (np == 3) compare("cuts", g.gas_mesh(), gs, Split(world, {0, 40, 42, 44}), 10, 50 * 7.5e-5, g.height, world, 1e-10, 1e-10);

    coupled(12, 1500, world, 1e-9);

    // a solve that cannot converge in its iterations throws on every rank (the residuals are
    // reduced, so every rank sees the same), its fields restored
    {
      auto few = gs;
      few.solver.max_iterations = 2;
      fluid::GasSolver<2, Split> s(g.gas_mesh(), few, Split(world));
      set_bed(s, 1, g.height);
      const auto p0 = s.gathered(s.pressure());
      bool threw = false;
      try {
        s.advance(50 * 7.5e-5, 50 * 7.5e-5);
      } catch (const ConvergenceError&) {
        threw = true;
      }
      check(world.sum(static_cast<std::int64_t>(threw)) == np, "an unconverged split solve throws on every rank", rank);
      check(s.gathered(s.pressure()) == p0, "an unconverged split solve restores the pressure", rank);
    }
    // the gas energy equation is not split yet: refused, naming the parameter
    {
      auto hot = gs;
      hot.energy = true;
      bool refused = false;
      try {
        fluid::GasSolver<2, Split> s(g.gas_mesh(), hot, Split(world));
      } catch (const ParameterError& e) {
        refused = std::string(e.parameter()) == "gas.energy";
      }
      check(refused, "a split solve with the energy equation refused", rank);
    }
    // a band of one row is refused on every rank, naming the parameter
    if (np >= 2) {
      std::vector<int> cuts(np + 1);
      for (int r = 0; r <= np; ++r) cuts[r] = r == np ? 44 : r;
      bool refused = false;
      try {
        fluid::GasSolver<2, Split> bad(g.gas_mesh(), gs, Split(world, cuts));
      } catch (const ParameterError& e) {
        refused = std::string(e.what()).find("gas split rows") != std::string::npos;
      }
      check(refused, "bad cuts: a band of one row refused", rank);
    }
  } catch (const std::exception& e) {
    std::printf("rank %d: exception: %s\n", rank, e.what());
    ++failures;
  }
  const auto bad = world.max(static_cast<std::int64_t>(failures));
  if (rank == 0) std::printf("%s\n", bad ? "mpi_gas: FAILED" : "mpi_gas: all checks passed");
  return bad ? 1 : 0;
}
