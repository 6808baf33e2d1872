// SPDX-License-Identifier: MIT
// The MPI test of what every rank must agree on besides the step itself (run by CTest with
// mpiexec -n 1 and -n 2), against a serial Solver run on rank 0:
//   1. auto_dt: a bed whose smallest sphere (1 mm among 4-5 mm) sits on the upper rank only:
//      every rank's dt and time-step report equal the serial Solver's, bit for bit (and differ
//      from the report without the small sphere: the test can tell); an added sphere within the
//      whole scene's sizes but outside the lower rank's leaves every report as the serial one's,
//      and a sphere too small for dt is refused on every rank, as by the serial Solver;
//   2. last good state: the bed with Settings::keep_state_every = 100; one sphere far from the
//      cut (never a ghost) goes non-finite on the upper rank only (its spin set to NaN between
//      steps). Every rank must throw (that rank NonFiniteError naming the step and the sphere, the
//      others RankFailureError naming the rank) and hold the last good step, equal to the serial
//      run at that step; the run then goes on from it as the serial one does. Three ways the
//      failure is agreed: at the next step's exchange (inside run()), at the end of a step()
//      call, and at a keep step (the failed step is not kept);
//   3. the same with heat (a thermal update every step: the failure agreed before it; the thermal
//      energy the serial run's at the good step) and with gas (agreed before the coupling step:
//      no rank maps a NaN).
#include <burden/burden.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>

#include "mpi_check.hpp"

#include "gas_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <limits>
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

/// 9 layers of 6 x 6 spheres of 4-5 mm falling onto a floor (x-z periodic); `small`: one more,
/// of 1 mm, at the top (the upper rank's slab).
Scene bed(bool small, int layers = 9, int side = 6) {
  Scene c;
  Material m;
  m.youngs_modulus = 1e6;
  m.friction = 0.4;
  m.rolling_friction = 1e-4;
  c.mt.add(m);
  c.walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  c.s.box.lo = {0, 0, 0};
  const double w = 0.08 * side / 6.0, pitch = w / side;
  c.s.box.hi = {w, 0.02 * layers + 0.03, w};
  c.s.box.periodic = {true, false, true};
  c.s.dt = 4e-5;
  Random rng(7);
  for (int l = 0; l < layers; ++l)
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b)
        c.specs.push_back({{0.5 * pitch + pitch * a, 0.02 + 0.02 * l, 0.5 * pitch + pitch * b}, 0.004 + 0.001 * rng.uniform(0, 1), 0,
                           {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()}});
  if (small) c.specs.push_back({{0.04, 0.2, 0.04}, 0.001, 0, {0, -0.5, 0}});
  return c;
}

DomainOptions cut_at(double y, const Scene& c, int np) {
  DomainOptions o;
  if (np == 2) o.cuts = {0.0, y, c.s.box.hi.y};
  return o;
}

/// Whether a double is the same on every rank (a collective call).
bool same_everywhere(double v, const MpiComm& w) { return w.max(v) == -w.max(-v); }

bool same_report(const TimeStepReport& a, const TimeStepReport& b) {
  return a.dt == b.dt && a.rayleigh_time == b.rayleigh_time && a.contact_time == b.contact_time &&
         a.largest_stable_dt == b.largest_stable_dt;
}

void auto_dt(const MpiComm& world) {
  const int rank = world.rank(), np = world.size();
  Scene c = bed(true);
  c.s.auto_dt = true;
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, cut_at(0.06, c, np));
  const double dt = dom.local().settings().dt;
  const TimeStepReport r = dom.local().time_step_report();
  // where the small sphere is: the top rank
  bool holds_small = false;
  for (std::size_t i = 0; i < dom.owned(); ++i) holds_small = holds_small || dom.local().particles().radius[i] < 0.002;
  const auto holder = world.max(static_cast<std::int64_t>(holds_small ? rank : -1));
  const bool equal_dt = same_everywhere(dt, world) && same_everywhere(r.largest_stable_dt, world) &&
                        same_everywhere(r.rayleigh_time, world) && same_everywhere(r.contact_time, world);
  dom.run(50);
  // a sphere of 2 mm: within the whole scene's sizes (1-5 mm), outside the lower rank's own (4-5 mm)
  const std::vector<ParticleSpec> mid{{{0.04, 0.03, 0.04}, 0.002, 0}};
  dom.add(mid);
  const TimeStepReport r2 = dom.local().time_step_report();
  const bool equal_after = same_everywhere(r2.largest_stable_dt, world) && same_everywhere(r2.rayleigh_time, world) &&
                           same_everywhere(r2.contact_time, world);
  // a sphere of 5 um: its contacts are far too short for dt, the serial Solver refuses it
  bool refused = false;
  std::string msg;
  try {
    dom.add({{{0.04, 0.05, 0.04}, 5e-6, 0}});
  } catch (const UnstableTimeStepError& e) {
    refused = true;
    msg = e.what();
  }
  const bool refused_everywhere = world.max(static_cast<std::int64_t>(!refused)) == 0;
  const auto count = dom.totals().particles;
  dom.run(50);  // still stepping together
  if (rank != 0) return;
  Solver<Dem> ref(c.mt, c.walls, c.s);
  for (const auto& s : c.specs) ref.add_particle(s);
  ref.prepare();
  const TimeStepReport rr = ref.time_step_report();
  Scene big = bed(false);
  big.s.auto_dt = true;
  Solver<Dem> without(big.mt, big.walls, big.s);
  for (const auto& s : big.specs) without.add_particle(s);
  without.prepare();
  ref.run(50);
  ref.add_particle(mid[0]);
  const TimeStepReport rr2 = ref.time_step_report();
  bool ref_refused = false;
  try {
    ref.add_particle({{0.04, 0.05, 0.04}, 5e-6, 0});
  } catch (const UnstableTimeStepError&) {
    ref_refused = true;
  }
  std::printf("auto_dt: ranks %d, the 1 mm sphere on rank %lld; dt %.6e s (serial %.6e s, without the small sphere "
              "%.6e s), largest stable %.6e s (serial %.6e s)\n",
              np, (long long)holder, dt, ref.settings().dt, without.settings().dt, r.largest_stable_dt, rr.largest_stable_dt);
  std::printf("  after a 2 mm sphere: largest stable %.6e s (serial %.6e s); a 5 um sphere refused: %s\n",
              r2.largest_stable_dt, rr2.largest_stable_dt, msg.c_str());
  check(np == 1 || holder == np - 1, "auto_dt: the small sphere sits on the top rank", rank);
  check(equal_dt, "auto_dt: every rank the same dt and report", rank);
  check(dt == ref.settings().dt && same_report(r, rr), "auto_dt: dt and report as the serial Solver's, bit for bit", rank);
  check(without.settings().dt != dt, "auto_dt: the small sphere sets dt (the test can tell)", rank);
  check(equal_after && same_report(r2, rr2), "auto_dt: after an add, every rank's report the serial Solver's", rank);
  check(ref_refused && refused_everywhere, "auto_dt: a sphere too small for dt refused on every rank, as serially", rank);
  check(count == static_cast<std::int64_t>(c.specs.size() + 1), "auto_dt: the refused sphere not added", rank);
}

// ---------------------------------------------------------------- the last good state

struct Snap {
  std::vector<GatheredParticle> g;  // rank 0
  std::uint64_t step = 0;
};

template <class S>
Snap snap_serial(const S& s) {
  Snap out;
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) out.g.push_back({p.id[i], s.settings().box.wrap(p.x[i]), p.v[i], p.w[i]});
  std::sort(out.g.begin(), out.g.end(), [](auto& a, auto& b) { return a.id < b.id; });
  out.step = s.step_count();
  return out;
}

/// max |dx|, |dv|, |dw| of gathered states (every id the same, else infinity).
double differ(const std::vector<GatheredParticle>& a, const std::vector<GatheredParticle>& b, const Box& box) {
  if (a.size() != b.size()) return INFINITY;
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].id != b[k].id) return INFINITY;
    d = std::max({d, norm(box.separation(a[k].x, b[k].x)), 1e-3 * norm(a[k].v - b[k].v), 1e-5 * norm(a[k].w - b[k].w)});
  }
  return d;
}

/// Set the spin of the top rank's highest owned sphere to NaN; returns its id (every rank gets it).
template <class D>
std::uint64_t poison(D& dom, const MpiComm& world) {
  const int np = world.size();
  std::int64_t id = -1;
  if (world.rank() == np - 1) {
    auto& p = dom.local().particles();
    std::size_t top = 0;
    for (std::size_t i = 1; i < dom.owned(); ++i)
      if (p.x[i].y > p.x[top].y) top = i;
    p.w[top].x = std::numeric_limits<double>::quiet_NaN();
    id = static_cast<std::int64_t>(p.id[top]);
  }
  return static_cast<std::uint64_t>(world.max(id));
}

/// One failure: poison, then `go` (which must throw on every rank). Checks the exceptions, the
/// restored step, and the state against the serial run's at that step.
template <class D, class Go>
void failure(const std::string& what, D& dom, Go&& go, std::uint64_t fail_step, const Snap& good, const Box& box,
             const MpiComm& world, double tol) {
  const int rank = world.rank(), np = world.size();
  const std::uint64_t id = poison(dom, world);
  int kind = 0;  // 1: NonFiniteError of this rank, 2: RankFailureError naming the top rank
  std::string msg;
  std::uint64_t at = 0, restored = 0, pid = 0;
  try {
    go();
  } catch (const RankFailureError& e) {
    kind = e.rank() == np - 1 ? 2 : -2;
    msg = e.what();
    at = e.step(), restored = e.restored_step(), pid = e.particle_id();
  } catch (const NonFiniteError& e) {
    kind = e.field() == "angular velocity" ? 1 : -1;
    msg = e.what();
    at = e.step(), restored = e.restored_step(), pid = e.particle_id();
  }
  const bool right_kind = rank == np - 1 ? kind == 1 : kind == 2;
  const bool all_right = world.max(static_cast<std::int64_t>(!right_kind)) == 0;
  const bool named = world.max(static_cast<std::int64_t>(!(at == fail_step && pid == id && restored == good.step))) == 0;
  const bool step_ok = world.max(static_cast<std::int64_t>(dom.local().step_count() != good.step)) == 0;
  const auto g = dom.gather();
  if (rank == 0) {
    const double d = differ(g, good.g, box);
    std::printf("  %s: sphere %llu NaN on rank %d; rank 0: %s\n", what.c_str(), (unsigned long long)id, np - 1, msg.c_str());
    std::printf("  %s: restored to step %llu, max difference from the serial run there %.2e m\n", what.c_str(),
                (unsigned long long)good.step, d);
    check(all_right, what + ": every rank throws (the failing rank NonFiniteError, the others RankFailureError)", rank);
    check(named, what + ": every rank's error names step " + std::to_string(fail_step) + ", the sphere and the restored step", rank);
    check(step_ok, what + ": every rank back at the last good step", rank);
    check(tol == 0.0 ? d == 0.0 : d < tol, what + ": the state is the serial run's at the last good step", rank);
  }
}

void good_state(const MpiComm& world) {
  const int rank = world.rank(), np = world.size();
  Scene c = bed(false);
  c.s.keep_state_every = 100;
  const double tol = np == 1 ? 0.0 : 1e-9;
  // the serial run's states at the steps the failures go back to
  std::vector<Snap> ref;
  if (rank == 0) {
    Solver<Dem> s(c.mt, c.walls, c.s);
    for (const auto& sp : c.specs) s.add_particle(sp);
    for (int k : {200, 300, 400, 500}) {
      s.run(static_cast<std::uint64_t>(k) - s.step_count());
      ref.push_back(snap_serial(s));
    }
  } else {
    ref.resize(4);
    for (int k = 0; k < 4; ++k) ref[k].step = 200 + 100 * static_cast<std::uint64_t>(k);
  }
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, cut_at(0.06, c, np));
  dom.run(250);
  if (rank == 0) std::printf("good state: ranks %d, %zu particles, keep every 100 steps\n", np, c.specs.size());
  // 1. agreed at the next step's exchange, inside run(): NaN at step 251, restored to 200
  failure("at the next exchange", dom, [&] { dom.run(20); }, 251, ref[0], c.s.box, world, tol);
  // the run goes on from step 200 as the serial one does
  dom.run(100);
  const auto g300 = dom.gather();
  if (rank == 0) {
    const double d = differ(g300, ref[1].g, c.s.box);
    std::printf("  continued to step 300: max difference from the serial run %.2e m\n", d);
    // a restore rebuilds the lists at the next step (the uninterrupted run did not): round-off
    check(d < 1e-9, "continued after a restore: the serial run's state at step 300", rank);
  }
  // 2. agreed at the end of a step() call: NaN at step 301, restored to 300
  // (after a restore the state is the serial run's to round-off: the lists were rebuilt at 201)
  failure("at the end of step()", dom, [&] { dom.step(); }, 301, ref[1], c.s.box, world, 1e-9);
  // 3. agreed at a keep step, which is then not kept: NaN at step 400, restored to 300
  dom.run(99);
  failure("at a keep step", dom, [&] { dom.run(5); }, 400, ref[1], c.s.box, world, 1e-9);
  dom.run(200);
  const auto g500 = dom.gather();
  const auto ghosts = world.sum(static_cast<std::int64_t>(dom.ghosts()));
  const auto migrated = world.sum(static_cast<std::int64_t>(dom.migrated()));
  if (rank == 0) {
    const double d = differ(g500, ref[3].g, c.s.box);
    std::printf("  continued to step 500: max difference %.2e m; ghosts %lld, migrated %lld\n", d, (long long)ghosts,
                (long long)migrated);
    check(d < 1e-9, "continued after three restores: the serial run's state at step 500", rank);
    if (np > 1) check(ghosts > 0 && migrated > 0, "good state: ghosts and migrants (the cut is in the bed)", rank);
  }
}

struct Warm {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction>;
};

/// The bed with heat (a thermal update every step, its conjugate gradient across the ranks): the
/// failure agreed at the end of its step, before the thermal update reads the NaN.
void good_state_heat(const MpiComm& world) {
  const int rank = world.rank(), np = world.size();
  Scene c = bed(false);
  c.s.keep_state_every = 100;
  c.mt = MaterialTable{};
  Material m;
  m.youngs_modulus = 1e6;
  m.friction = 0.4;
  m.rolling_friction = 1e-4;
  m.conductivity = 200.0;
  m.heat_capacity = 10.0;
  c.mt.add(m);
  for (auto& sp : c.specs) sp.temperature = 400.0 + 2000.0 * (0.2 - sp.x.y);  // hot at the bottom
  const double tol = np == 1 ? 0.0 : 1e-9;
  Snap ref;
  double e_ref = 0;
  if (rank == 0) {
    Solver<Warm> s(c.mt, c.walls, c.s);
    for (const auto& sp : c.specs) s.add_particle(sp);
    s.run(200);
    ref = snap_serial(s);
    const auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i) e_ref += p.mass[i] * m.heat_capacity * p.template get<field::Temperature>()[i];
  }
  ref.step = 200;
  DomainSolver<Warm, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, cut_at(0.03, c, np));
  dom.run(249);
  if (rank == 0) std::printf("good state with heat: ranks %d, %zu particles, a thermal update every step\n", np, c.specs.size());
  failure("heat, before a thermal update", dom, [&] { dom.run(10); }, 250, ref, c.s.box, world, tol);
  const double e = dom.thermal_energy();
  if (rank == 0) {
    std::printf("  heat: thermal energy after the restore %.12e J (serial at step 200 %.12e J)\n", e, e_ref);
    check(std::abs(e - e_ref) <= 1e-12 * e_ref, "heat: the thermal energy is the serial run's at the good step", rank);
  }
  dom.run(50);  // on together
}

void good_state_gas(const MpiComm& world) {
  using M = test::GasDem;
  const int rank = world.rank(), np = world.size();
  test::GasBed c(4);
  c.s.keep_state_every = 100;
  const double tol = np == 1 ? 0.0 : 1e-9;
  Snap ref;
  if (rank == 0) {
    Solver<M> s(c.mt, c.walls, c.s, c.template coupling<M>());
    for (const auto& sp : c.specs) s.add_particle(sp);
    s.run(200);
    ref = snap_serial(s);
  }
  ref.step = 200;
  DomainOptions opt;
  if (np == 2) opt.cuts = {0.0, 0.04, c.s.box.hi.y};
  DomainSolver<M, MpiComm> dom(world, c.mt, c.walls, c.s, c.template coupling<M>(), c.specs, opt);
  dom.run(239);
  if (rank == 0) std::printf("good state with gas: ranks %d, %zu particles, coupling every %d steps\n", np, c.specs.size(),
                             c.cs.interval);
  // NaN at step 240, a coupling step: agreed before the coupling maps the particles
  failure("gas, at a coupling step", dom, [&] { dom.run(10); }, 240, ref, c.s.box, world, tol);
  check(dom.gas_replicas_agree(), "gas: the replicas agree after the restore", rank);
  dom.run(60);  // on together
}
/// `--bench LAYERS SIDE STEPS`: the cost of keeping the good state on every rank and of the
/// failure agreement: a bigger bed run STEPS steps (after settling) with keep_state_every 0, 1000
/// and 100, as run(STEPS) and as STEPS step() calls (one more reduction each).
void bench(int layers, int side, int steps, const MpiComm& world) {
  for (std::uint64_t keep : {0, 1000, 100})
    for (int calls = 0; calls < 2; ++calls) {  // each a fresh run over the same steps
      Scene c = bed(false, layers, side);
      c.s.keep_state_every = keep;
      DomainOptions opt;
      opt.balance_every = 500;
      DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
      dom.run(1000);
      world.barrier();
      const double c0 = dom.comm().comm_seconds();
      const auto t0 = std::chrono::steady_clock::now();
      if (calls == 0) dom.run(static_cast<std::uint64_t>(steps));
      else
        for (int k = 0; k < steps; ++k) dom.step();
      const double wall = world.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      const double comm = world.max(dom.comm().comm_seconds() - c0);
      if (world.rank() == 0)
        std::printf("bench: %zu particles, %d ranks, keep every %llu, %s: %d steps in %.3f s (%.1f us per step, comm %.1f %%)\n",
                    c.specs.size(), world.size(), (unsigned long long)keep, calls == 0 ? "run(n)" : "step() x n", steps,
                    wall, 1e6 * wall / steps, 100 * comm / wall);
    }
}
}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  if (argc >= 2 && std::string(argv[1]) == "--bench") {
    bench(argc > 2 ? std::atoi(argv[2]) : 20, argc > 3 ? std::atoi(argv[3]) : 12, argc > 4 ? std::atoi(argv[4]) : 2000, world);
    return 0;
  }
  return test::verdict(world, "mpi_state", [&] {
    auto_dt(world);
    good_state(world);
    good_state_heat(world);
    good_state_gas(world);
  });
}
