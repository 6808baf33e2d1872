// SPDX-License-Identifier: MIT
// The MPI heat test (run by CTest with mpiexec -n 1 and -n 2): a falling bed hot at the bottom and
// cold at the top, heat without gas, through DomainSolver<Model, MpiComm> on the ranks of
// MPI_COMM_WORLD and through a plain Solver on rank 0 alone. Each particle's temperature (gathered
// by id), the thermal energy sum m c T, the last update's heat rates and the booked totals must
// agree with the serial run to the CG tolerance, the trajectories to round-off; one rank must be
// the serial run bit for bit.
//   1. radiating: static + collisional + PFP conduction + radiation (ghosts 4 rmax + skin deep),
//                 and the floor's conduction at 600 K;
//   2. closed:    static + collisional + PFP, no walls' heat, no radiation: sum m c T must stay
//                 constant to the solver's tolerance, on every rank count.
//   3. still:     a lattice that never moves (PFP and radiation only): the positions are the same
//                 bits on every rank count, so only the solve's round-off is left in T;
//   4. a temperature gone bad on one rank stops every rank at the same update.
// The slabs are cut at 2.5 cm, inside the settling bed: pairs cross the cut, particles migrate.
// `test_parallel_heat_mpi --bed LAYERS SIDE STEPS` runs a bigger radiating bed the same way (cut
// at mid height) and prints the solve's costs.
#include <burden/burden.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>

#include "mpi_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;
using test::check;
using test::failures;
using test::rel;

namespace {
struct Radiating {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::CollisionalConduction, heat::ParticleFluidParticle,
                              heat::Radiation, heat::WallConduction>;
};
struct Closed {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::CollisionalConduction, heat::ParticleFluidParticle>;
};

struct Scene {
  MaterialTable mt;
  Walls walls;
  Settings s;
  std::vector<ParticleSpec> specs;
};

/// A still lattice: no gravity, no velocity, layers 12 mm apart (gaps of 2-4 mm: no contacts,
/// PFP and radiation across the layers). Nothing moves, so positions are the same bits on every
/// rank count and the temperatures differ only by the solve's round-off.
Scene still_lattice(Scene c) {
  c.s.gravity = {0, 0, 0};
  for (std::size_t k = 0; k < c.specs.size(); ++k) {
    const std::size_t l = k / 36;  // the 9 x 6 x 6 bed
    c.specs[k].x.y = 0.01 + 0.012 * static_cast<double>(l);
    c.specs[k].v = {};
    c.specs[k].w = {};
  }
  return c;
}

/// 9 layers of 6 x 6 spheres of radius 4-5 mm falling onto an 8 cm square floor (x-z periodic),
/// 1200 K at the bottom layer down to 400 K at the top (a bigger bed for --bed: `side` spheres
/// a side over a floor `side` x 1.33 cm wide, the same temperatures spread over its layers). A soft, conductive stone of small heat
/// capacity, so that a pair's time constant (C / G ~ 0.05 s) is well inside the run.
Scene hot_bed(int layers = 9, int side = 6) {
  Scene c;
  Material m;
  m.youngs_modulus = 1e6;
  m.friction = 0.4;
  m.rolling_friction = 1e-4;
  m.conductivity = 200.0;
  m.heat_capacity = 10.0;
  c.mt.add(m);
  c.walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  c.s.box.lo = {0, 0, 0};
  const double w = 0.08 * side / 6.0;
  c.s.box.hi = {w, 0.02 * layers + 0.03, w};
  c.s.box.periodic = {true, false, true};
  c.s.dt = 4e-5;
  c.s.heat.interval = 10;
  c.s.heat.wall_temperature = {600.0};  // read by the radiating model only
  Random rng(7);
  const double pitch = w / side;
  for (int l = 0; l < layers; ++l)
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b) {
        ParticleSpec p{{0.5 * pitch + pitch * a, 0.02 + 0.02 * l, 0.5 * pitch + pitch * b},
                       0.004 + 0.001 * rng.uniform(0, 1), 0,
                       {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()},
                       {10 * rng.normal(), 10 * rng.normal(), 10 * rng.normal()}};
        p.temperature = 1200.0 - 800.0 * l / std::max(layers - 1, 1) + 20.0 * rng.uniform(-1, 1);
        c.specs.push_back(p);
      }
  return c;
}



/// The engine's rates (heat::Rates) by the mechanisms this test names; 0 for one a model lacks.
struct Ledger {
  double static_conduction, collisional, pfp, radiation, net_radiation, wall, net_wall, all;
  double total() const noexcept { return all; }
};
template <class R>
Ledger ledger(const R& r) {
  return {r.template her_of<heat::StaticConduction>(), r.template her_of<heat::CollisionalConduction>(),
          r.template her_of<heat::ParticleFluidParticle>(), r.template her_of<heat::Radiation>(),
          r.template net_of<heat::Radiation>(), r.template her_of<heat::WallConduction>(),
          r.template net_of<heat::WallConduction>(), r.total()};
}

struct IdT {
  std::uint64_t id;
  double T;
};

template <class Model>
double energy_of(const Solver<Model>& s) {
  const auto& p = s.particles();
  const auto& T = p.template get<field::Temperature>();
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * s.materials()[p.material[i]].heat_capacity * T[i];
  return e;
}

/// Run the scene both ways and compare on rank 0; `closed`: sum m c T must be conserved.
template <class Model>
void compare(const char* name, const Scene& c, int steps, bool closed, double tol_T, const MpiComm& world,
             double cut = 0.025) {
  const int rank = world.rank();
  const bool still = c.s.gravity.y == 0.0;
  DomainOptions opt;
  if (world.size() == 2) opt.cuts = {0.0, cut, c.s.box.hi.y};
  DomainSolver<Model, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
  const double e0 = dom.thermal_energy();
  const auto t0 = std::chrono::steady_clock::now();
  const double comm0 = dom.comm().comm_seconds();
  int iters = 0, iters_max = 0;
  const int updates = steps / c.s.heat.interval;
  for (int k = 0; k < steps; ++k) {
    dom.step();
    if (dom.local().step_count() % static_cast<std::uint64_t>(c.s.heat.interval) == 0) {
      iters += dom.local().thermal().iterations();
      iters_max = std::max(iters_max, dom.local().thermal().iterations());
    }
  }
  const double wall = world.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  const double comm_share = world.max((dom.comm().comm_seconds() - comm0) / wall);
  const double e1 = dom.thermal_energy();
  const Ledger rates = ledger(dom.heat_rates()), totals = ledger(dom.local().thermal().totals());
  const auto g = dom.gather();
  Buffer mine;
  {
    Writer w(mine);
    const auto& p = dom.local().particles();
    const auto& T = p.template get<field::Temperature>();
    for (std::size_t i = 0; i < dom.owned(); ++i) w.put(IdT{p.id[i], T[i]});
  }
  std::vector<IdT> temps;
  for (const Buffer& b : world.gather(mine)) {
    Reader r(b);
    while (!r.done()) temps.push_back(r.template get<IdT>());
  }
  std::sort(temps.begin(), temps.end(), [](auto& a, auto& b) { return a.id < b.id; });
  const auto ghosts = world.sum(static_cast<std::int64_t>(dom.ghosts()));
  const auto migrated = world.sum(static_cast<std::int64_t>(dom.migrated()));
  const auto halo = world.sum(static_cast<std::int64_t>(dom.heat_halo_bytes()));
  if (rank == 0) {
    const auto r0 = std::chrono::steady_clock::now();
    Solver<Model> ref(c.mt, c.walls, c.s);
    for (const auto& s : c.specs) ref.add_particle(s);
    const double re0 = energy_of(ref);
    int ref_iters = 0;
    for (int k = 0; k < steps; ++k) {
      ref.step();
      if (ref.step_count() % static_cast<std::uint64_t>(c.s.heat.interval) == 0) ref_iters += ref.thermal().iterations();
    }
    const double ref_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    const auto& p = ref.particles();
    const auto& T = p.template get<field::Temperature>();
    double dx = 0, dv = 0, dT = 0, dT_rel = 0, moved = 0, Tmin = 1e300, Tmax = 0;
    bool all = g.size() == p.size() && temps.size() == p.size();
    for (std::size_t i = 0; all && i < p.size(); ++i) {
      const auto& q = g[p.id[i]];
      const auto& t = temps[p.id[i]];
      all = q.id == p.id[i] && t.id == p.id[i];
      dx = std::max(dx, norm(c.s.box.separation(q.x, p.x[i])));
      dv = std::max(dv, norm(q.v - p.v[i]));
      dT = std::max(dT, std::abs(t.T - T[i]));
      dT_rel = std::max(dT_rel, rel(t.T, T[i]));
      moved = std::max(moved, std::abs(T[i] - c.specs[p.id[i]].temperature));
      Tmin = std::min(Tmin, T[i]);
      Tmax = std::max(Tmax, T[i]);
    }
    const Ledger rr = ledger(ref.thermal().rates());
    const Ledger rt = ledger(ref.thermal().totals());
    const double re1 = energy_of(ref);
    // a rate agrees to 1e-8 of itself, or of 1e-6 of the total (a mechanism nearly idle)
    auto near = [](double a, double b, double scale) { return std::abs(a - b) <= 1e-8 * (std::abs(b) + 1e-6 * scale); };
    const double her[][2] = {{rates.static_conduction, rr.static_conduction}, {rates.collisional, rr.collisional},
                             {rates.pfp, rr.pfp}, {rates.radiation, rr.radiation},
                             {rates.net_radiation, rr.net_radiation}, {rates.wall, rr.wall}, {rates.net_wall, rr.net_wall}};
    const double tot[][2] = {{totals.static_conduction, rt.static_conduction}, {totals.collisional, rt.collisional},
                             {totals.pfp, rt.pfp}, {totals.radiation, rt.radiation}, {totals.wall, rt.wall}};
    double her_dev = 0, tot_dev = 0;
    for (const auto& h : her) her_dev = std::max(her_dev, std::abs(h[0] - h[1]) / std::max(std::abs(h[1]), 1e-300));
    for (const auto& h : tot) tot_dev = std::max(tot_dev, std::abs(h[0] - h[1]) / std::max(std::abs(h[1]), 1e-300));
    std::printf("%s: ranks %d, %d steps, %d heat updates, %.3f s (serial %.3f s, comm share %.1f %%), ghosts %lld, "
                "migrated %lld\n  CG iterations per update %.2f (max %d; serial %.2f), halo %lld bytes in all "
                "(%.0f per update: the ghosts' velocities, then a double per ghost per CG exchange)\n",
                name, world.size(), steps, updates, wall, ref_wall, 100 * comm_share, (long long)ghosts,
                (long long)migrated, double(iters) / updates, iters_max, double(ref_iters) / updates, (long long)halo,
                double(halo) / updates);
    std::printf("  T in [%.1f, %.1f] K, largest change %.1f K; vs serial: max |dT| %.2e K (rel %.2e), "
                "sum m c T rel %.2e, HER rel max %.2e (static %.4e W, coll %.4e W, pfp %.4e W, rad %.4e W, wall %.4e W), "
                "totals rel max %.2e, max |dx| %.2e m, max |dv| %.2e m/s\n",
                Tmin, Tmax, moved, dT, dT_rel, rel(e1, re1), her_dev, rr.static_conduction, rr.collisional, rr.pfp,
                rr.radiation, rr.wall, tot_dev, dx, dv);
    std::printf("  sum m c T drift: this run %.2e, serial %.2e (relative)\n", rel(e1, e0), rel(re1, re0));
    const std::string n(name);
    check(all, n + ": every id gathered once", rank);
    check(rel(e0, re0) < 1e-14, n + ": initial thermal energy", rank);
    check(moved > 20.0, n + ": heat moved (largest change " + std::to_string(moved) + " K)", rank);
    check(rr.pfp > 0, n + ": PFP is active", rank);
    if (!still) check(rr.static_conduction > 0 && rt.collisional > 0, n + ": contact conduction is active", rank);
    if constexpr (Model::heat::has_radiation) check(rr.radiation > 0, n + ": radiation is active", rank);
    if constexpr (Model::heat::template has<heat::WallConduction>)
      if (!still) check(rr.wall > 0, n + ": the floor conducts", rank);
    check(dT_rel < tol_T, n + ": temperatures (max rel " + std::to_string(dT_rel) + ")", rank);
    // round-off of the ranks' other order of sums, amplified through the positions (radiation):
    // 2.1e-13 before the vector force loop, 2.4e-12 after (max |dx| 1.4e-11 and 3.2e-11 m)
    check(rel(e1, re1) < 1e-11, n + ": thermal energy vs serial", rank);
    for (const auto& h : her) check(near(h[0], h[1], rr.total()), n + ": HER by mechanism vs serial", rank);
    for (const auto& h : tot) check(near(h[0], h[1], rt.total()), n + ": booked heat by mechanism vs serial", rank);
    check(dx < 1e-9, n + ": positions (max |dx| " + std::to_string(dx) + " m)", rank);
    if (closed) {
      check(rel(re1, re0) < 1e-11, n + ": serial sum m c T conserved", rank);
      check(rel(e1, e0) < 1e-11, n + ": sum m c T conserved", rank);
    }
    if (world.size() == 1)  // one rank is the plain Solver's code path: nothing may differ
      check(dx == 0.0 && dv == 0.0 && dT == 0.0 && e1 == re1, n + ": np1 bit for bit", rank);
    if (world.size() > 1) {
      check(ghosts > 0, n + ": ghosts exist", rank);
      if (!still) check(migrated > 0, n + ": particles migrated", rank);
      check(halo > 0, n + ": the solve exchanged ghost values", rank);
    }
  }
}
/// A temperature gone bad on the top rank alone (its topmost particle, far from the cut, set to
/// -1e4 K) must stop every rank at the same update, all naming that particle.
void bad_on_one_rank(const MpiComm& world) {
  const Scene c = hot_bed();
  DomainOptions opt;
  if (world.size() == 2) opt.cuts = {0.0, 0.025, c.s.box.hi.y};
  DomainSolver<Closed, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
  dom.run(25);
  std::uint64_t id = 0;
  if (world.rank() == world.size() - 1) {
    auto& p = dom.local().particles();
    std::size_t top = 0;
    for (std::size_t i = 0; i < dom.owned(); ++i)
      if (p.x[i].y > p.x[top].y) top = i;
    p.template get<field::Temperature>()[top] = -1e4;
    id = p.id[top];
  }
  id = static_cast<std::uint64_t>(world.max(static_cast<std::int64_t>(id)));
  std::int64_t caught = 0, at = -1, named = 0;
  try {
    dom.run(20);
  } catch (const NonFiniteError& e) {
    caught = 1;
    at = static_cast<std::int64_t>(e.step());
    named = e.particle_id() == id;
  }
  const auto all = world.sum(caught), same_step = world.sum(static_cast<std::int64_t>(at == 30)),
             all_named = world.sum(named);
  if (world.rank() == 0)
    std::printf("bad temperature on rank %d: %lld of %d ranks stopped at step 30, %lld naming particle %llu\n",
                world.size() - 1, (long long)all, world.size(), (long long)all_named, (unsigned long long)id);
  check(all == world.size() && same_step == world.size() && all_named == world.size(),
        "a bad temperature on one rank stops every rank", world.rank());
}
}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  return test::verdict(world, "mpi_heat", [&] {
    if (argc >= 2 && std::string(argv[1]) == "--bed") {  // a bigger bed, for the costs in docs/scaling.md
      const int layers = argc > 2 ? std::atoi(argv[2]) : 20, side = argc > 3 ? std::atoi(argv[3]) : 12;
      const int steps = argc > 4 ? std::atoi(argv[4]) : 2000;
      compare<Radiating>("bed", hot_bed(layers, side), steps, false, 1e-9, world, 0.01 * layers);
    } else {
      // moving beds: the trajectories' round-off (1e-11 m) reaches the conductances, ~1e-10 in T
      compare<Radiating>("radiating", hot_bed(), 4000, false, 1e-9, world);
      compare<Closed>("closed", hot_bed(), 4000, true, 1e-9, world);
      // still: only the solve's sums differ (tolerance 1e-14 on the relative residual)
      compare<Radiating>("still", still_lattice(hot_bed()), 2000, false, 1e-12, world);
      bad_on_one_rank(world);
    }
  });
}
