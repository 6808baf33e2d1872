// SPDX-License-Identifier: MIT
// The MPI test (run by CTest with mpiexec -n 1 and -n 2): the same DEM scenes on the ranks of
// MPI_COMM_WORLD through DomainSolver<Dem, MpiComm>, and on rank 0 alone through a plain Solver;
// the totals (particle count, mass, momentum, kinetic energy, contact count) and every particle's
// final position and velocity, gathered by id on rank 0, must agree to round-off:
//   1. bed:      324 spheres falling onto a floor, x-z periodic, slabs along y (migration down
//                through the cut, ghosts both ways);
//   2. periodic: a granular gas in a box periodic along y too (migration and ghosts across the
//                periodic ends of the slabs), no gravity;
//   3. balance:  the bed with the balancer on: the cut must follow the bed down;
//   4. gas:      a bed settling in a slot with gas blown through it (gas_scene.hpp), the mesh
//                replicated on the ranks: trajectories and totals as above, the gas pressure and
//                velocity fields against the serial run's, the interphase momentum balance over
//                the ranks, and the ranks' gas replicas bit-identical after every coupling step;
//   5. restarts: checkpoints across rank counts (issue 7): the bed and the periodic gas saved
//                after n steps and continued m more, against restarts on this rank count, in a
//                serial Solver from the DomainSolver's file, and in a DomainSolver from a serial
//                Solver's file (bit for bit on one rank, to round-off on two); files missing,
//                corrupted or of another scene refused on every rank without a hang; with the
//                balancer on, the restart cuts as its own options say; two spheres in sticking
//                contact crossing the cut at the restart's first step keep their history; the
//                gas bed with gas, with gas and heat, and with contact ages too, saved between
//                two coupling steps, restarted the same three ways (gas fields, temperatures,
//                thermal energy and ages compared too).
// `test_parallel_mpi --bench LAYERS STEPS SIDE` instead times a bigger bed and prints the
// communication share; `--omp LAYERS THREADS STEPS` compares a bed big enough for the threaded
// pair loop inside each rank (built with burden::openmp).
#include <burden/burden.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>

#include "mpi_check.hpp"

#include "gas_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <cstdlib>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;
using test::check;
using test::failures;
using test::rel;

namespace {
struct Dem {
  using contact = contact::ThesisLaw;
};

struct Scene {
  MaterialTable mt;
  Walls walls;
  Settings s;
  std::vector<ParticleSpec> specs;
};

Material stone() {
  Material m;
  m.youngs_modulus = 1e6;
  m.friction = 0.4;
  m.rolling_friction = 1e-4;
  return m;
}

/// Layers of 6 x 6 spheres of radius 4-5 mm over an 8 cm square floor (x-z periodic).
Scene bed(int layers, int per_side = 6) {
  Scene c;
  c.mt.add(stone());
  c.walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  const double w = 0.08 * per_side / 6.0;
  c.s.box.lo = {0, 0, 0};
  c.s.box.hi = {w, 0.02 * layers + 0.03, w};
  c.s.box.periodic = {true, false, true};
  c.s.dt = 4e-5;
  Random rng(7);
  const double pitch = w / per_side;
  for (int l = 0; l < layers; ++l)
    for (int a = 0; a < per_side; ++a)
      for (int b = 0; b < per_side; ++b)
        c.specs.push_back({{0.5 * pitch + pitch * a, 0.02 + 0.02 * l, 0.5 * pitch + pitch * b},
                           0.004 + 0.001 * rng.uniform(0, 1), 0,
                           {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()},
                           {10 * rng.normal(), 10 * rng.normal(), 10 * rng.normal()}});
  return c;
}

/// A granular gas in a fully periodic box, no walls, no gravity.
Scene periodic_gas() {
  Scene c;
  c.mt.add(stone());
  c.s.box.lo = {0, 0, 0};
  c.s.box.hi = {0.08, 0.12, 0.08};
  c.s.box.periodic = {true, true, true};
  c.s.gravity = {0, 0, 0};
  c.s.dt = 4e-5;
  Random rng(11);
  for (int l = 0; l < 6; ++l)
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        c.specs.push_back({{0.007 + 0.0133 * a, 0.01 + 0.02 * l, 0.007 + 0.0133 * b}, 0.004 + 0.001 * rng.uniform(0, 1), 0,
                           {rng.normal(), 1.0 + rng.normal(), rng.normal()}});
  return c;
}

/// Two spheres side by side in contact (one spinning: sliding and rolling histories), moving up
/// together so that they cross y = 6 cm between steps 20 and 21, before any rebuild: a restart
/// from step 20 migrates them at its first step, and the rank they go to must already hold their
/// pair's history (load keeps the histories within a ghost depth of each slab, not only its own).
Scene crossing() {
  Scene c;
  c.mt.add(stone());
  c.s.box.lo = {0, 0, 0};
  c.s.box.hi = {0.08, 0.12, 0.08};
  c.s.gravity = {0, 0, 0};
  c.s.dt = 4e-5;
  const double r = 0.005, y0 = 0.06 - 1e-5 - 20 * 0.5 * c.s.dt;
  c.specs.push_back({{0.03, y0, 0.04}, r, 0, {0, 0.5, 0}, {0, 0, 0.5}});  // slow: the spring sticks
  c.specs.push_back({{0.03 + 2 * r - 2e-5, y0, 0.04}, r, 0, {0, 0.5, 0}, {0, 0, 0}});
  return c;
}



/// A serial reference run against particles gathered by id: every id once, the largest position
/// (nearest image) and velocity differences, and the reference's contacts, momentum and mass.
struct Against {
  bool all;
  double dx, dv;
  std::int64_t contacts;
  Vec3 P;
  double mass;
};
template <class S>
Against against(const S& ref, const std::vector<GatheredParticle>& g, const Box& box) {
  const auto& p = ref.particles();
  Against a{g.size() == p.size(), 0, 0, 0, ref.momentum(), 0};
  for (std::size_t i = 0; a.all && i < p.size(); ++i) {
    const auto& q = g[p.id[i]];
    a.all = q.id == p.id[i];
    a.dx = std::max(a.dx, norm(box.separation(q.x, p.x[i])));
    a.dv = std::max(a.dv, norm(q.v - p.v[i]));
  }
  ref.for_each_contact([&](std::size_t, std::size_t j, const auto&, const auto&) { a.contacts += j < p.size(); });
  for (std::size_t i = 0; i < p.size(); ++i) a.mass += p.mass[i];
  return a;
}

/// Run a scene both ways and compare on rank 0. Returns the domain solver's last cut.
double compare(const char* name, const Scene& c, int steps, DomainOptions opt, double tol_x, const MpiComm& world) {
  const int rank = world.rank();
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
  const auto t0 = std::chrono::steady_clock::now();
  const double comm0 = dom.comm().comm_seconds();
  dom.run(static_cast<std::uint64_t>(steps));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double comm_share = world.max((dom.comm().comm_seconds() - comm0) / wall);
  const double wall_max = world.max(wall);
  const Totals t = dom.totals();
  const auto g = dom.gather();
  const auto ghosts = world.sum(static_cast<std::int64_t>(dom.ghosts()));
  const auto migrated = world.sum(static_cast<std::int64_t>(dom.migrated()));
  const double imb = dom.imbalance_now();
  const double cut = dom.slabs().ranks() > 1 ? dom.slabs().cut[1] : NAN;
  // the Solver threads its pair loop from 2048 slots (owned + ghosts) on: the smallest rank's
  const auto local_min = -world.max(-static_cast<std::int64_t>(dom.local().size()));
  const int threads = dom.local().threads();
  if (rank == 0) {
    Solver<Dem> ref(c.mt, c.walls, c.s);
    for (const auto& s : c.specs) ref.add_particle(s);
    ref.run(static_cast<std::uint64_t>(steps));
    const auto& p = ref.particles();
    const auto [all, dx, dv, contacts, P, mass] = against(ref, g, c.s.box);
    std::printf("%s: ranks %d, %d steps, %.3f s (comm share %.1f %%), owned imbalance %.3f, cut[1] %.4f m, "
                "ghosts %lld, migrated %lld, threads %d (smallest rank's store %lld)\n",
                name, world.size(), steps, wall_max, 100 * comm_share, imb, cut, (long long)ghosts, (long long)migrated,
                threads, (long long)local_min);
    std::printf("  vs serial: particles %lld/%zu, contacts %lld/%lld, |dm|/m %.2e, |dP| %.2e kg m/s (|P| %.2e), "
                "dKE/KE %.2e, max |dx| %.2e m, max |dv| %.2e m/s\n",
                (long long)t.particles, p.size(), (long long)t.contacts, (long long)contacts, rel(t.mass, mass),
                norm(t.momentum - P), norm(P), rel(t.kinetic_energy, ref.kinetic_energy()), dx, dv);
    check(all, std::string(name) + ": every id gathered once", rank);
    check(t.particles == static_cast<std::int64_t>(p.size()), std::string(name) + ": particle count", rank);
    check(rel(t.mass, mass) < 1e-14, std::string(name) + ": mass", rank);
    check(std::abs(t.contacts - contacts) <= std::max<std::int64_t>(1, contacts / 200), std::string(name) + ": contact count", rank);
    check(norm(t.momentum - P) <= 1e-9 * std::max(1.0, norm(P)), std::string(name) + ": momentum", rank);
    check(rel(t.kinetic_energy, ref.kinetic_energy()) < 1e-7, std::string(name) + ": kinetic energy", rank);
    check(dx < tol_x, std::string(name) + ": positions (max |dx| " + std::to_string(dx) + " m)", rank);
    if (world.size() == 1)  // one rank is the plain Solver's code path: nothing may differ
      check(dx == 0.0 && dv == 0.0 && t.kinetic_energy == ref.kinetic_energy(), std::string(name) + ": np1 bit for bit", rank);
    if (world.size() > 1) {
      check(ghosts > 0, std::string(name) + ": ghosts exist", rank);
      check(migrated > 0, std::string(name) + ": particles migrated", rank);
    }
  }
  return cut;
}

/// Every owned particle's temperature on rank 0, indexed by id (empty elsewhere).
template <class D>
std::vector<double> gather_temperatures(const D& dom, std::size_t n, const MpiComm& world) {
  Buffer mine;
  Writer w(mine);
  const auto& p = dom.local().particles();
  for (std::size_t i = 0; i < dom.owned(); ++i) {
    w.put(p.id[i]);
    w.put(p.template get<field::Temperature>()[i]);
  }
  std::vector<double> T(world.rank() == 0 ? n : 0, NAN);
  for (const Buffer& b : world.gather(mine)) {
    Reader r(b);
    while (!r.done()) {
      const auto id = r.get<std::uint64_t>();
      T.at(id) = r.get<double>();
    }
  }
  return T;
}

/// The gas bed both ways, with a cut through the bed (where cells hold both ranks' particles);
/// with a model with heat (test::GasHeatDem) the temperatures, the thermal energy and the heat
/// exchanged with the gas too.
template <class M = test::GasDem>
void compare_gas(int layers, int steps, double cut, double tol_x, const MpiComm& world) {
  constexpr bool hot = Solver<M>::has_heat;
  const std::string name = hot ? "gas+heat" : "gas";
  const int rank = world.rank();
  test::GasBed c(layers);
  if constexpr (hot) c.make_hot();
  DomainOptions opt;
  if (world.size() == 2) opt.cuts = {0.0, cut, c.s.box.hi.y};
  DomainSolver<M, MpiComm> dom(world, c.mt, c.walls, c.s, c.template coupling<M>(), c.specs, opt);
  const int interval = c.cs.interval;
  const auto t0 = std::chrono::steady_clock::now();
  const double comm0 = dom.comm().comm_seconds();
  int disagree = 0, unbalanced = 0;
  double worst_balance = 0;
  for (int k = 0; k < steps / interval; ++k) {
    dom.run(static_cast<std::uint64_t>(interval));
    // the ranks' replicas, bit for bit, after every coupling step (a collective call)
    disagree += !dom.gas_replicas_agree();
    // interphase momentum: the owned particles' fluid forces (the field they are kicked with)
    // against the cells' reaction, each summed over the ranks
    const auto& p = dom.local().particles();
    const auto& ff = p.template get<field::FluidForce>();
    Vec3 f{}, react{};
    for (std::size_t i = 0; i < dom.owned(); ++i) f += ff[i];
    for (const Vec3& q : dom.local().coupling().reaction()) react += q;
    std::vector<double> s{f.x, f.y, f.z, react.x, react.y, react.z};
    world.sum_in_place(s);
    const Vec3 F{s[0], s[1], s[2]}, R{s[3], s[4], s[5]};
    const auto& rep = dom.local().coupling().last_report();
    const double b = std::max({norm(F + R), norm(rep.particle_force - F), norm(rep.gas_reaction - R)}) / norm(F);
    worst_balance = std::max(worst_balance, b);
    unbalanced += !(b < 1e-13) || !(norm(rep.drag_on_particles - rep.drag_of_cells) < 1e-12 * norm(rep.drag_on_particles));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& cp = dom.local().coupling();
  const double wall_max = world.max(wall), comm_share = world.max((dom.comm().comm_seconds() - comm0) / wall);
  const double coupling_share = world.max(cp.total_seconds() / wall), gas_share = world.max(cp.total_gas_seconds() / wall);
  const double bytes_per_exchange = double(cp.reduced_bytes()) / double(std::max<std::uint64_t>(1, cp.exchanges()));
  const Totals t = dom.totals();
  const auto g = dom.gather();
  const auto ghosts = world.sum(static_cast<std::int64_t>(dom.ghosts()));
  const auto migrated = world.sum(static_cast<std::int64_t>(dom.migrated()));
  const Vec3 fluid_total = cp.last_report().particle_force;
  [[maybe_unused]] double thermal = 0, gas_heat = 0;
  std::vector<double> T_dom;
  if constexpr (hot) {
    thermal = dom.thermal_energy();
    gas_heat = cp.last_report().heat_to_particles;  // the whole domain's, every rank
    T_dom = gather_temperatures(dom, c.specs.size(), world);
  }
  if (rank == 0) {
    Solver<M> ref(c.mt, c.walls, c.s, c.template coupling<M>());
    for (const auto& s : c.specs) ref.add_particle(s);
    const auto r0 = std::chrono::steady_clock::now();
    ref.run(static_cast<std::uint64_t>(steps / interval * interval));
    const double ref_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    const auto& p = ref.particles();
    const auto [all, dx, dv, contacts, P, mass] = against(ref, g, c.s.box);
    // the gas fields: pressure against the pressure drop across the mesh, velocities against the
    // fastest face
    const auto& ga = ref.gas();
    const auto& gb = dom.local().gas();
    double pmin = ga.pressure()[0], pmax = pmin, dp = 0, umax = 0, du = 0;
    for (std::size_t k = 0; k < ga.pressure().size(); ++k) {
      pmin = std::min(pmin, ga.pressure()[k]);
      pmax = std::max(pmax, ga.pressure()[k]);
      dp = std::max(dp, std::abs(ga.pressure()[k] - gb.pressure()[k]));
    }
    for (int a = 0; a < 2; ++a)
      for (std::size_t k = 0; k < ga.face_velocity(a).size(); ++k) {
        umax = std::max(umax, std::abs(ga.face_velocity(a)[k]));
        du = std::max(du, std::abs(ga.face_velocity(a)[k] - gb.face_velocity(a)[k]));
      }
    const double fr = norm(ref.coupling().last_report().particle_force - fluid_total) /
                      norm(ref.coupling().last_report().particle_force);
    double weight = 0;
    for (std::size_t i = 0; i < p.size(); ++i) weight += p.mass[i] * 9.81;
    std::printf("%s: ranks %d, %zu particles, %d steps (%llu exchanges) in %.3f s (serial %.3f s), comm share %.1f %%, "
                "coupling share %.1f %% (gas solve %.1f %%), %.0f bytes reduced per exchange, ghosts %lld, "
                "migrated %lld, fluid force %.3f of the weight\n",
                name.c_str(), world.size(), p.size(), steps, (unsigned long long)cp.exchanges(), wall_max, ref_wall, 100 * comm_share,
                100 * coupling_share, 100 * gas_share, bytes_per_exchange, (long long)ghosts, (long long)migrated,
                ref.coupling().last_report().particle_force.y / weight);
    std::printf("  vs serial: particles %lld/%zu, contacts %lld/%lld, |dm|/m %.2e, |dP| %.2e kg m/s (|P| %.2e), "
                "dKE/KE %.2e, max |dx| %.2e m, max |dv| %.2e m/s; max |dp| %.2e Pa (drop %.2e Pa), max |du| %.2e m/s "
                "(max |u| %.2e), |dF|/|F| %.2e; momentum balance %.2e; replicas disagreed %d times\n",
                (long long)t.particles, p.size(), (long long)t.contacts, (long long)contacts, rel(t.mass, mass),
                norm(t.momentum - P), norm(P), rel(t.kinetic_energy, ref.kinetic_energy()), dx, dv, dp, pmax - pmin, du,
                umax, fr, worst_balance, disagree);
    check(all, name + ": every id gathered once", rank);
    check(t.particles == static_cast<std::int64_t>(p.size()), name + ": particle count", rank);
    check(rel(t.mass, mass) < 1e-14, name + ": mass", rank);
    check(std::abs(t.contacts - contacts) <= std::max<std::int64_t>(1, contacts / 200), name + ": contact count", rank);
    check(norm(t.momentum - P) <= 1e-9 * std::max(1.0, norm(P)), name + ": momentum", rank);
    check(rel(t.kinetic_energy, ref.kinetic_energy()) < 1e-7, name + ": kinetic energy", rank);
    check(dx < tol_x, name + ": positions (max |dx| " + std::to_string(dx) + " m)", rank);
    check(dp < 1e-8 * (pmax - pmin) && du < 1e-8 * umax, name + ": pressure and velocity fields as the serial run's", rank);
    check(fr < 1e-8, name + ": the fluid force on the particles as the serial run's", rank);
    check(ref.coupling().last_report().particle_force.y > 0.1 * weight, name + ": the drag carries a good part of the weight", rank);
    check(cp.exchanges() == ref.coupling().exchanges(), name + ": exchange count", rank);
    if constexpr (hot) {
      const auto& pr = ref.particles();
      const auto& Tr = pr.template get<field::Temperature>();
      double e = 0, dT = 0, Tmin = Tr[0], Tmax = Tr[0], mT = 0, m = 0;
      for (std::size_t i = 0; i < pr.size(); ++i) {
        e += pr.mass[i] * c.mt[pr.material[i]].heat_capacity * Tr[i];
        mT += pr.mass[i] * Tr[i];
        m += pr.mass[i];
        dT = std::max(dT, std::abs(T_dom[pr.id[i]] - Tr[i]));
        Tmin = std::min(Tmin, Tr[i]);
        Tmax = std::max(Tmax, Tr[i]);
      }
      const double q_ref = ref.coupling().last_report().heat_to_particles;
      std::printf("  heat: mean T %.2f K (from about 320), T %.1f-%.1f K, max |dT| %.2e K, thermal energy %.2e, heat from the gas %.4e W (%.2e), "
                  "CG iterations %d\n",
                  mT / m, Tmin, Tmax, dT, rel(thermal, e), q_ref, rel(gas_heat, q_ref), ref.thermal().iterations());
      check(mT / m > 325.0, name + ": the gas heated the bed (mean T " + std::to_string(mT / m) + " K)", rank);
      check(dT < 1e-7 * (Tmax - Tmin), name + ": temperatures as the serial run's (max |dT| " + std::to_string(dT) + " K)",
            rank);
      check(rel(thermal, e) < 1e-10, name + ": thermal energy sum m c T as the serial run's", rank);
      check(rel(gas_heat, q_ref) < 1e-8, name + ": heat from the gas as the serial run's", rank);
    }
    if (world.size() == 1)
      check(dx == 0.0 && dv == 0.0 && dp == 0.0 && du == 0.0 && bytes_per_exchange == 0.0, name + ": np1 bit for bit", rank);
    if (world.size() > 1) {
      check(ghosts > 0, name + ": ghosts exist", rank);
      check(migrated > 0, name + ": particles migrated", rank);
      check(bytes_per_exchange > 0.0, name + ": deposits reduced", rank);
    }
  }
  check(disagree == 0, name + ": the ranks' gas replicas bit-identical after every exchange", rank);
  check(unbalanced == 0, name + ": interphase momentum balance over the ranks (worst " + std::to_string(worst_balance) + ")",
        rank);
}

// ---------------------------------------------------------------- checkpoints across rank counts

/// A run's state for the restart comparisons: every particle (sorted by id) and the totals.
struct State {
  std::vector<GatheredParticle> g;  // rank 0 only
  Totals t;
};

State state_of(const DomainSolver<Dem, MpiComm>& d) { return {d.gather(), d.totals()}; }

State state_of(const Solver<Dem>& s) {
  const auto& p = s.particles();
  State st;
  for (std::size_t i = 0; i < p.size(); ++i) {
    st.g.push_back({p.id[i], s.settings().box.wrap(p.x[i]), p.v[i], p.w[i]});
    if (p.inv_mass[i] == 0.0) continue;
    st.t.mass += p.mass[i];
  }
  std::sort(st.g.begin(), st.g.end(), [](auto& a, auto& b) { return a.id < b.id; });
  st.t.particles = static_cast<std::int64_t>(p.size());
  s.for_each_contact([&](std::size_t, std::size_t j, const auto&, const auto&) { st.t.contacts += j < p.size(); });
  st.t.momentum = s.momentum();
  st.t.kinetic_energy = s.kinetic_energy();
  return st;
}

/// Compare a restarted run with the uninterrupted one on rank 0: every particle's position,
/// velocity and spin within tol (0: bit for bit), the totals to round-off. Prints the differences.
void compare_restart(const std::string& what, const State& a, const State& ref, const Box& box, double tol, int rank) {
  if (rank != 0) return;
  bool all = a.g.size() == ref.g.size();
  double dx = 0, dv = 0, dw = 0;
  for (std::size_t k = 0; all && k < a.g.size(); ++k) {
    all = a.g[k].id == ref.g[k].id;
    dx = std::max(dx, norm(box.separation(a.g[k].x, ref.g[k].x)));
    dv = std::max(dv, norm(a.g[k].v - ref.g[k].v));
    dw = std::max(dw, norm(a.g[k].w - ref.g[k].w));
  }
  const double dm = rel(a.t.mass, ref.t.mass), dP = norm(a.t.momentum - ref.t.momentum);
  const double dE = rel(a.t.kinetic_energy, ref.t.kinetic_energy);
  std::printf("  %s: max |dx| %.2e m, |dv| %.2e m/s, |dw| %.2e rad/s; |dm|/m %.1e, |dP| %.1e kg m/s, dKE/KE %.1e, "
              "contacts %lld/%lld\n",
              what.c_str(), dx, dv, dw, dm, dP, dE, (long long)a.t.contacts, (long long)ref.t.contacts);
  check(all, what + ": the same ids", rank);
  check(a.t.particles == ref.t.particles, what + ": particle count", rank);
  if (tol == 0.0) {
    check(dx == 0 && dv == 0 && dw == 0 && dE == 0 && dP == 0 && a.t.contacts == ref.t.contacts, what + ": bit for bit",
          rank);
    return;
  }
  char lim[96];
  std::snprintf(lim, sizeof lim, " (|dx| < %.0e m, |dv| < %.0e m/s, |dw| < %.0e rad/s)", tol, 1e3 * tol, 1e5 * tol);
  check(dx < tol && dv < 1e3 * tol && dw < 1e5 * tol, what + ": positions, velocities, spins" + lim, rank);
  check(dm < 1e-14, what + ": mass", rank);
  check(dP <= 1e-9 * std::max(1.0, norm(ref.t.momentum)), what + ": momentum", rank);
  check(dE < 1e-7, what + ": kinetic energy", rank);
  check(std::abs(a.t.contacts - ref.t.contacts) <= std::max<std::int64_t>(1, ref.t.contacts / 200), what + ": contact count",
        rank);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Issue 7's restarts: run n steps, save, run m more (the reference); restart from the file on
/// this rank count and run m; restart a serial Solver (rank 0) from the same file; and a file a
/// serial Solver wrote restarts a DomainSolver here. On one rank every restart is bit for bit.
void restarts(const char* name, const Scene& c, int n, int m, const DomainOptions& opt, const MpiComm& world) {
  const int rank = world.rank(), np = world.size();
  const std::string file = std::string("mpi_ck_") + name + "_np" + std::to_string(np) + ".bin";
  const std::string serial_file = std::string("mpi_ck_") + name + "_serial_np" + std::to_string(np) + ".bin";
  const double tol = np == 1 ? 0.0 : 1e-9;
  State ref;
  {
    DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
    dom.run(static_cast<std::uint64_t>(n));
    auto t0 = std::chrono::steady_clock::now();
    const std::size_t bytes = dom.save(file);
    const double write_s = world.max(seconds_since(t0));
    const double cut_saved = np > 1 ? dom.slabs().cut[1] : NAN;
    const std::vector<double> cuts_saved = dom.slabs().cut;
    const auto builds0 = dom.local().neighbors().builds();
    dom.run(static_cast<std::uint64_t>(m));
    const auto ref_builds = dom.local().neighbors().builds() - builds0;
    ref = state_of(dom);
    // the same rank count
    DomainSolver<Dem, MpiComm> again(world, c.mt, c.walls, c.s, {}, opt);
    t0 = std::chrono::steady_clock::now();
    again.load(file);
    const double read_s = world.max(seconds_since(t0));
    check(again.local().step_count() == static_cast<std::uint64_t>(n) && again.totals().particles == ref.t.particles,
          std::string(name) + ": the restart holds step n and every particle", rank);
    if (rank == 0)
      std::printf("%s restarts: ranks %d, %zu particles, %d + %d steps; checkpoint %zu bytes, write %.1f ms, read %.1f ms\n",
                  name, np, c.specs.size(), n, m, bytes, 1e3 * write_s, 1e3 * read_s);
    if (rank == 0 && np > 1)
      std::printf("  cut[1]: the writer's at the save %.4f m, the restart's %.4f m (%s)\n", cut_saved,
                  again.slabs().cut[1], opt.cuts.empty() ? "the file's" : "its own options'");
    // as many ranks and no cuts given: the writer's slabs (the file's domain:slabs); else the options'
    if (np > 1)
      check(again.slabs().cut == (opt.cuts.empty() ? cuts_saved : opt.cuts),
            std::string(name) + ": the restart's slabs are " + (opt.cuts.empty() ? "the writer's" : "its options'"), rank);
    const auto again_builds0 = again.local().neighbors().builds();
    again.run(static_cast<std::uint64_t>(m));
    // the restart rebuilds its lists at its first step, the reference when its own skin said so
    if (rank == 0)
      std::printf("  list builds in the last %d steps: uninterrupted %llu, restarted %llu\n", m,
                  (unsigned long long)ref_builds, (unsigned long long)(again.local().neighbors().builds() - again_builds0));
    compare_restart(std::to_string(np) + " ranks -> " + std::to_string(np), state_of(again), ref, c.s.box, tol, rank);
  }
  // the DomainSolver's file is a serial checkpoint: a plain Solver continues it
  if (rank == 0) {
    Solver<Dem> s(c.mt, c.walls, c.s);
    io::load_checkpoint(file, s);
    s.run(static_cast<std::uint64_t>(m));
    compare_restart(std::to_string(np) + " ranks -> serial Solver", state_of(s), ref, c.s.box, tol, rank);
  }
  // a serial Solver's file restarts a DomainSolver on this rank count
  State sref;
  if (rank == 0) {
    Solver<Dem> s(c.mt, c.walls, c.s);
    for (const auto& sp : c.specs) s.add_particle(sp);
    s.run(static_cast<std::uint64_t>(n));
    io::save_checkpoint(serial_file, s);
    s.run(static_cast<std::uint64_t>(m));
    sref = state_of(s);
  }
  {
    DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, {}, opt);
    dom.load(serial_file);  // rank 0 wrote it above; load() waits for rank 0's read
    dom.run(static_cast<std::uint64_t>(m));
    compare_restart("serial Solver -> " + std::to_string(np) + " ranks", state_of(dom), sref, c.s.box, tol, rank);
  }
  if (rank == 0) {
    // both files hold step n of the same run: the same sections, of the same sizes (the lists the
    // ranks assembled list as many pairs and wall pairs as the serial run's), and on more than one
    // rank the ranks' own last (domain:slabs: the cuts, which serial readers pass by)
    const io::CheckpointReader a(file), b(serial_file);
    const std::size_t own = np > 1 ? 1 : 0;
    bool same = a.composition() == b.composition() && a.sections().size() == b.sections().size() + own;
    for (std::size_t k = 0; same && k < b.sections().size(); ++k)
      same = a.sections()[k].name == b.sections()[k].name && a.sections()[k].size == b.sections()[k].size;
    if (same && own) same = a.sections().back().name == "domain:slabs";
    check(same, std::string(name) + ": the DomainSolver's file has the serial Solver's sections and sizes", rank);
    std::remove(file.c_str());
    std::remove(serial_file.c_str());
  }
}

// ---------------------------------------------------------------- restarts with gas and heat

/// The gas+heat scene with collisional conduction too: contact ages in the checkpoint.
struct GasHeatAgesDem : test::GasDem {
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::CollisionalConduction, heat::Radiation>;
};

/// A gas run's state for the restart comparisons, on rank 0: every particle (by id) and its
/// temperature, the gas fields, the thermal energy and the engine's counters.
struct GasState {
  std::vector<GatheredParticle> g;
  std::vector<double> T, pressure, u;
  double thermal = 0, booked = 0;
  std::uint64_t step = 0, exchanges = 0, ages = 0;
};

template <class M>
GasState gas_state(const DomainSolver<M, MpiComm>& d, std::size_t n, const MpiComm& world) {
  GasState st;
  st.g = d.gather();
  st.step = d.local().step_count();
  st.exchanges = d.local().coupling().exchanges();
  st.pressure = d.local().gas().pressure();
  for (int a = 0; a < 2; ++a)
    for (double v : d.local().gas().face_velocity(a)) st.u.push_back(v);
  if constexpr (Solver<M>::has_heat) {
    st.T = gather_temperatures(d, n, world);
    st.thermal = d.thermal_energy();
    st.booked = d.heat_rates().template her_of_term<heat::term::gas>();
    // each owned-ghost pair's age lives on both ranks: counted on the rank owning the lower id
    const auto& p = d.local().particles();
    std::vector<std::uint64_t> ids(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(d.owned()));
    std::sort(ids.begin(), ids.end());
    auto in = [&](std::uint64_t id) { return std::binary_search(ids.begin(), ids.end(), id); };
    std::int64_t k = 0;
    for (const auto& a : d.local().thermal().ages_of(in)) k += in(a.key >> 32);
    st.ages = static_cast<std::uint64_t>(world.sum(k));
  }
  return st;
}

template <class M>
GasState gas_state(const Solver<M>& s) {
  GasState st;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) st.g.push_back({p.id[i], s.settings().box.wrap(p.x[i]), p.v[i], p.w[i]});
  std::sort(st.g.begin(), st.g.end(), [](auto& a, auto& b) { return a.id < b.id; });
  st.step = s.step_count();
  st.exchanges = s.coupling().exchanges();
  st.pressure = s.gas().pressure();
  for (int a = 0; a < 2; ++a)
    for (double v : s.gas().face_velocity(a)) st.u.push_back(v);
  if constexpr (Solver<M>::has_heat) {
    st.T.assign(p.size(), NAN);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double T = p.template get<field::Temperature>()[i];
      st.T.at(p.id[i]) = T;
      st.thermal += p.mass[i] * s.materials()[p.material[i]].heat_capacity * T;
    }
    st.booked = s.thermal().rates().template her_of_term<heat::term::gas>();
    st.ages = s.thermal().ages_of([](std::uint64_t) { return true; }).size();
  }
  return st;
}

/// A gas restart against the uninterrupted run, on rank 0: positions and velocities within tol
/// (0: bit for bit), the gas pressure and face velocities, temperatures, thermal energy. Prints
/// the differences; returns the largest |dx|.
void compare_gas_restart(const std::string& what, const GasState& a, const GasState& ref, const Box& box, double tol,
                         int rank) {
  if (rank != 0) return;
  bool all = a.g.size() == ref.g.size() && a.T.size() == ref.T.size() && a.pressure.size() == ref.pressure.size() &&
             a.u.size() == ref.u.size();
  double dx = 0, dv = 0, dT = 0, dp = 0, du = 0, prange = 0, umax = 0, Trange = 0;
  for (std::size_t k = 0; all && k < a.g.size(); ++k) {
    all = a.g[k].id == ref.g[k].id;
    dx = std::max(dx, norm(box.separation(a.g[k].x, ref.g[k].x)));
    dv = std::max(dv, norm(a.g[k].v - ref.g[k].v));
  }
  if (all && !ref.T.empty()) {
    const auto [lo, hi] = std::minmax_element(ref.T.begin(), ref.T.end());
    Trange = *hi - *lo;
    for (std::size_t k = 0; k < a.T.size(); ++k) dT = std::max(dT, std::abs(a.T[k] - ref.T[k]));
  }
  if (all) {
    const auto [lo, hi] = std::minmax_element(ref.pressure.begin(), ref.pressure.end());
    prange = *hi - *lo;
    for (std::size_t k = 0; k < a.pressure.size(); ++k) dp = std::max(dp, std::abs(a.pressure[k] - ref.pressure[k]));
    for (std::size_t k = 0; k < a.u.size(); ++k) {
      umax = std::max(umax, std::abs(ref.u[k]));
      du = std::max(du, std::abs(a.u[k] - ref.u[k]));
    }
  }
  const double dE = ref.T.empty() ? 0.0 : rel(a.thermal, ref.thermal), dq = ref.T.empty() ? 0.0 : rel(a.booked, ref.booked);
  std::printf("  %s: max |dx| %.2e m, |dv| %.2e m/s; |dp| %.2e Pa (range %.2e), |du| %.2e m/s (max %.2e)", what.c_str(), dx,
              dv, dp, prange, du, umax);
  if (!ref.T.empty())
    std::printf("; |dT| %.2e K (range %.1f), thermal energy %.1e, convection rate %.1e, contact ages %llu/%llu", dT,
                Trange, dE, dq, (unsigned long long)a.ages, (unsigned long long)ref.ages);
  std::printf("\n");
  check(all, what + ": the same ids and fields", rank);
  check(a.step == ref.step && a.exchanges == ref.exchanges, what + ": step and exchange counts", rank);
  if (tol == 0.0) {
    check(dx == 0 && dv == 0 && dp == 0 && du == 0 && dT == 0 && dE == 0 && a.ages == ref.ages, what + ": bit for bit", rank);
    return;
  }
  char lim[64];
  std::snprintf(lim, sizeof lim, " (|dx| < %.0e m, |dv| < %.0e m/s)", tol, 1e3 * tol);
  check(dx < tol && dv < 1e3 * tol, what + ": positions and velocities" + lim, rank);
  check(dp < 1e-8 * prange && du < 1e-8 * umax, what + ": gas pressure and velocity fields", rank);
  if (!ref.T.empty()) {
    check(dT < 1e-7 * Trange && dE < 1e-10 && dq < 1e-8, what + ": temperatures, thermal energy, convection", rank);
    check(a.ages == ref.ages, what + ": as many contact ages", rank);
  }
}

/// Issue 7's restarts with gas (and heat): the gas bed saved after n steps (between two coupling
/// steps: the held fluid forces and gas heat travel with the particles) and continued m more,
/// against restarts on this rank count, in a serial Solver from the DomainSolver's file, and in a
/// DomainSolver from a serial Solver's file.
template <class M>
void restarts_gas(const std::string& name, int layers, int n, int m, double cut, const MpiComm& world) {
  const int rank = world.rank(), np = world.size();
  const std::string file = "mpi_ck_" + name + "_np" + std::to_string(np) + ".bin";
  const std::string serial_file = "mpi_ck_" + name + "_serial_np" + std::to_string(np) + ".bin";
  const double tol = np == 1 ? 0.0 : 1e-9;
  test::GasBed c(layers);
  if constexpr (Solver<M>::has_heat) c.make_hot();
  DomainOptions opt;
  if (np == 2) opt.cuts = {0.0, cut, c.s.box.hi.y};
  const std::size_t count = c.specs.size();
  GasState ref;
  {
    DomainSolver<M, MpiComm> dom(world, c.mt, c.walls, c.s, c.template coupling<M>(), c.specs, opt);
    dom.run(static_cast<std::uint64_t>(n));
    auto t0 = std::chrono::steady_clock::now();
    const std::size_t bytes = dom.save(file);
    const double write_s = world.max(seconds_since(t0));
    dom.run(static_cast<std::uint64_t>(m));
    ref = gas_state(dom, count, world);
    DomainSolver<M, MpiComm> again(world, c.mt, c.walls, c.s, c.template coupling<M>(), {}, opt);
    t0 = std::chrono::steady_clock::now();
    again.load(file);
    const double read_s = world.max(seconds_since(t0));
    if (rank == 0)
      std::printf("%s restarts: ranks %d, %zu particles, %d + %d steps; checkpoint %zu bytes, write %.1f ms, read %.1f ms\n",
                  name.c_str(), np, count, n, m, bytes, 1e3 * write_s, 1e3 * read_s);
    again.run(static_cast<std::uint64_t>(m));
    compare_gas_restart(std::to_string(np) + " ranks -> " + std::to_string(np), gas_state(again, count, world), ref, c.s.box,
                        tol, rank);
    // the cut runs through the bed: pairs across it (ghosts), particles crossing it after the restart
    const auto ghosts = world.sum(static_cast<std::int64_t>(again.ghosts()));
    const auto migrated = world.sum(static_cast<std::int64_t>(again.migrated()));
    if (rank == 0 && np > 1) std::printf("  the restart: ghosts %lld, migrated %lld\n", (long long)ghosts, (long long)migrated);
    if (np > 1) check(ghosts > 0 && migrated > 0, name + ": the restart has ghosts and migrants", rank);
    check(again.gas_replicas_agree(), name + ": the restart's gas replicas bit-identical", rank);
  }
  if (rank == 0) {
    Solver<M> s(c.mt, c.walls, c.s, c.template coupling<M>());
    io::load_checkpoint(file, s);
    s.run(static_cast<std::uint64_t>(m));
    compare_gas_restart(std::to_string(np) + " ranks -> serial Solver", gas_state(s), ref, c.s.box, tol, rank);
  }
  GasState sref;
  if (rank == 0) {
    Solver<M> s(c.mt, c.walls, c.s, c.template coupling<M>());
    for (const auto& sp : c.specs) s.add_particle(sp);
    s.run(static_cast<std::uint64_t>(n));
    io::save_checkpoint(serial_file, s);
    s.run(static_cast<std::uint64_t>(m));
    sref = gas_state(s);
  }
  {
    DomainSolver<M, MpiComm> dom(world, c.mt, c.walls, c.s, c.template coupling<M>(), {}, opt);
    dom.load(serial_file);
    dom.run(static_cast<std::uint64_t>(m));
    compare_gas_restart("serial Solver -> " + std::to_string(np) + " ranks", gas_state(dom, count, world), sref, c.s.box, tol,
                        rank);
  }
  if (rank == 0) {
    // the same sections as the serial Solver's file; the same sizes but the coupling's, which on
    // more than one rank holds no per-particle cell weights (recomputed at the next exchange)
    const io::CheckpointReader a(file), b(serial_file);
    const std::size_t own = np > 1 ? 1 : 0;  // domain:slabs, last
    bool same = a.composition() == b.composition() && a.sections().size() == b.sections().size() + own;
    if (same && own) same = a.sections().back().name == "domain:slabs";
    std::size_t weights = 0;
    for (std::size_t k = 0; same && k < b.sections().size(); ++k) {
      same = a.sections()[k].name == b.sections()[k].name;
      if (a.sections()[k].name == "coupling" && np > 1) weights = b.sections()[k].size - a.sections()[k].size;
      else same = same && a.sections()[k].size == b.sections()[k].size;
    }
    std::printf("  file: %zu sections as the serial Solver's; the coupling's per-particle weights left out: %zu bytes\n",
                a.sections().size(), weights);
    check(same, name + ": the DomainSolver's file has the serial Solver's sections and sizes", rank);
    std::remove(file.c_str());
    std::remove(serial_file.c_str());
  }
}

/// Files that must be refused on every rank, and no rank left waiting: one missing (only rank 0
/// reads it), one corrupted, one of another scene; a write into a missing folder fails everywhere.
void refusals(const Scene& c, const DomainOptions& opt, const MpiComm& world) {
  const int rank = world.rank(), np = world.size();
  const std::string good = "mpi_ck_refuse_np" + std::to_string(np) + ".bin";
  const std::string bad = "mpi_ck_refuse_np" + std::to_string(np) + "_corrupt.bin";
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
  dom.run(200);
  dom.save(good);
  if (rank == 0) {  // one payload byte flipped near the end (the last section's CRC no longer matches)
    std::ifstream in(good, std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    b[b.size() - 9] ^= 0x20;
    std::ofstream(bad, std::ios::binary) << b;
  }
  const Totals before = dom.totals();
  auto refused = [&](const std::string& what, auto&& fn, const std::string& section) {
    std::string msg;
    bool thrown = false;
    try {
      fn();
    } catch (const CheckpointError& e) {
      thrown = e.section() == section;
      msg = e.what();
    }
    const bool everywhere = world.max(static_cast<std::int64_t>(!thrown)) == 0;
    if (rank == 0) std::printf("  refused (%s): %s\n", what.c_str(), msg.c_str());
    if (rank == 1) std::printf("  refused on rank 1 (%s): %s\n", what.c_str(), msg.c_str());
    check(everywhere, "refusal: " + what + " throws CheckpointError, section '" + section + "', on every rank", rank);
  };
  refused("missing file", [&] { dom.load("mpi_ck_no_such_file.bin"); }, "file");
  // the last section: the ranks' own (domain:slabs) on more than one rank, checked like the rest
  refused("corrupted file", [&] { dom.load(bad); }, np > 1 ? "domain:slabs" : "contacts");
  Scene other = c;
  other.s.dt *= 0.5;
  DomainSolver<Dem, MpiComm> wrong(world, other.mt, other.walls, other.s, {}, opt);
  refused("another scene (dt)", [&] { wrong.load(good); }, "scene");
  refused("a folder that does not exist", [&] { dom.save("no_such_folder/ck.bin"); }, "file");
  const Totals after = dom.totals();
  check(after.particles == before.particles && after.kinetic_energy == before.kinetic_energy &&
            after.contacts == before.contacts,
        "refusal: a refused load leaves the solver as it was", rank);
  dom.run(10);  // and it still steps, every rank in step
  if (rank == 0) {
    std::remove(good.c_str());
    std::remove(bad.c_str());
  }
}

int bench(int layers, int per_side, int steps, const MpiComm& world) {
  const Scene c = bed(layers, per_side);
  DomainOptions opt;
  opt.balance_every = 500;
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
  dom.run(2000);  // settle a little
  const double c0 = dom.comm().comm_seconds();
  const auto t0 = std::chrono::steady_clock::now();
  dom.run(static_cast<std::uint64_t>(steps));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double share = (dom.comm().comm_seconds() - c0) / wall;
  const double smax = world.max(share), smin = -world.max(-share), wmax = world.max(wall);
  const auto counts = dom.owned_counts();
  const auto ghosts = world.sum(static_cast<std::int64_t>(dom.ghosts()));
  if (world.rank() == 0) {
    std::printf("bench: %zu particles, %d ranks, %d steps in %.3f s: %.0f ns per particle-step (wall x ranks), "
                "comm share %.1f-%.1f %%, owned", c.specs.size(), world.size(), steps, wmax,
                1e9 * wmax * world.size() / (double(steps) * double(c.specs.size())), 100 * smin, 100 * smax);
    for (double n : counts) std::printf(" %.0f", n);
    std::printf(" (imbalance %.3f), ghosts %lld, cut[1] %.4f m\n", imbalance(counts), (long long)ghosts,
                dom.slabs().ranks() > 1 ? dom.slabs().cut[1] : NAN);
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  const int rank = world.rank();
  if (argc >= 2 && std::string(argv[1]) == "--bench") {  // timings, not checks
    const int layers = argc > 2 ? std::atoi(argv[2]) : 40;
    const int steps = argc > 3 ? std::atoi(argv[3]) : 2000;
    const int side = argc > 4 ? std::atoi(argv[4]) : 12;
    return bench(layers, side, steps, world);
  }
  return test::verdict(world, "mpi_bed", [&] {
    if (argc >= 2 && std::string(argv[1]) == "--omp") {
      // OpenMP inside each rank: a bed big enough (>= 2048 per rank) for the threaded pair loop
      Scene c = bed(argc > 2 ? std::atoi(argv[2]) : 30, 12);
      c.s.threads = argc > 3 ? std::atoi(argv[3]) : 2;
      DomainOptions bal;  // the balancer keeps both ranks above the threading threshold
      bal.balance_every = 250;
      compare("omp bed", c, argc > 4 ? std::atoi(argv[4]) : 1000, bal, 1e-9, world);
    } else if (argc >= 2 && std::string(argv[1]) == "--gas") {
      // the gas bed alone: LAYERS STEPS CUT (the timing of the coupling's share)
      compare_gas(argc > 2 ? std::atoi(argv[2]) : 12, argc > 3 ? std::atoi(argv[3]) : 3000,
                  argc > 4 ? std::atof(argv[4]) : 0.04, 1e-9, world);
      compare_gas<test::GasHeatDem>(argc > 2 ? std::atoi(argv[2]) : 12, argc > 3 ? std::atoi(argv[3]) : 3000,
                                    argc > 4 ? std::atof(argv[4]) : 0.04, 1e-9, world);
    } else {
      // the settled bed is some 4 cm deep: a cut at 2.5 cm keeps ghosts and migration busy
      DomainOptions low;
      if (world.size() == 2) low.cuts = {0.0, 0.025, bed(9).s.box.hi.y};
      compare("bed", bed(9), 4000, low, 1e-9, world);
      compare("periodic", periodic_gas(), 3000, {}, 1e-9, world);
      DomainOptions bal;
      bal.balance_every = 250;
      const double cut = compare("balance", bed(9), 4000, bal, 1e-9, world);
      if (world.size() > 1)
        check(cut < 0.1, "balance: the cut follows the bed down (cut[1] " + std::to_string(cut) + ")", rank);
      // round-off differences grow some 100-fold per 1000 steps (the bed's chaos, the gas solve's
      // iterations): by 3000 steps (the bed settled, 150 exchanges) |dx| ~ 2e-11 m, the gas fields
      // ~ 1e-10 of their range
      compare_gas(12, 3000, 0.04, 1e-9, world);
      compare_gas<test::GasHeatDem>(12, 3000, 0.04, 1e-9, world);  // the slot's model: gas and heat
      restarts("bed", bed(9), 2000, 2000, low, world);
      restarts("periodic", periodic_gas(), 1500, 1500, {}, world);
      // the writer's cut had followed the bed down; the restart on as many ranks starts from it
      restarts("balance", bed(9), 1000, 1000, bal, world);
      DomainOptions mid;
      if (world.size() == 2) mid.cuts = {0.0, 0.06, 0.12};
      restarts("crossing", crossing(), 20, 200, mid, world);
      // gas, and gas with heat (and contact ages): saved between two coupling steps
      restarts_gas<test::GasDem>("gas", 6, 410, 390, 0.04, world);
      restarts_gas<test::GasHeatDem>("gas+heat", 6, 410, 390, 0.04, world);
      restarts_gas<GasHeatAgesDem>("gas+heat+ages", 6, 410, 390, 0.04, world);
      refusals(bed(9), low, world);
    }
  });
}
