// SPDX-License-Identifier: MIT
// The gas phase's cost per coupling step.
//
// BM_GasSolve: one GasSolver::advance over a coupling step of 50 thesis DEM steps (3.75e-3 s),
// warm-started from a converged state, on a packed-bed-like state: eps 0.40 +- 0.04 (uniform
// random per cell), beta = n K / V from Ergun (ErgunWenYu, 60 mm spheres at rest, 1 m/s slip),
// constant-density gas 1.2 kg/m^3, mu 1.8e-5 Pa s. Meshes:
//   slot   20 x 44  the thesis's slot mesh (SlotGeometry::gas_mesh) with its two side-wall inlets
//   fine   80 x 176 the same slot at 4x the resolution per axis
//   3-D    40 x 40 x 80 (x, z, y up) over 3 m x 3 m x 6 m, a 1 m x 1 m inlet in the floor's centre
// Warm start: the 2-D meshes march up to 400 gas steps towards the bed's steady state (until a
// step needs one iteration); the 3-D mesh, at tens of seconds per step, only 2.
// Argument: porosity noise in units of 1e-4: before each solve every cell's eps is redrawn within
// +-arg x 1e-4 of its base value (beta recomputed): 0 the same bed every solve (a settled bed at
// its steady state, the least work), 5 (+-5e-4) about the change of a slowly discharging bed
// over a coupling step (0.05 m/s x 3.75e-3 s = 0.2 mm of travel), 20 a busier bed.
// Counters: ms_per_solve (wall), cpu_ms_per_solve (process CPU: robust on a loaded machine),
// iterations (SIMPLEC, mean), cells (open), warm_steps.
//
// BM_Exchange: the coupling's particle side alone per coupling step (porosity mapping, drag
// coefficients, deposit of beta and beta v_s, interpolation of u and grad p back, reaction):
// Coupling::exchange minus its gas solve, on the settled 25,000-sphere slot bed
// (bed_cache.hpp), the 20 x 44 slot mesh. Counter: ns_per_particle.
//
//   bench_gas [--benchmark_filter=GasSolve] ; BURDEN_BENCH_PARTICLES=5000 for a smaller bed
#include <benchmark/benchmark.h>

#include <burden/core/random.hpp>
#include <burden/drag/drag.hpp>
#include <burden/fluid/coupling.hpp>
#include <burden/fluid/gas.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <numbers>
#include <string>
#include <vector>

#include "bed_cache.hpp"

namespace {

using namespace burden;

constexpr double kD = 0.06;         ///< m
constexpr double kDtGas = 3.75e-3;  ///< s: 50 DEM steps of 7.5e-5 s

fluid::GasSettings gas_settings() {
  fluid::GasSettings gs;
  gs.gas.ideal_gas = false;
  gs.gas.density = 1.2;
  gs.gas.viscosity = 1.8e-5;
  return gs;
}

/// The slot's gas mesh (nx x ny) with its two side-wall inlets at the thesis's 4 m/s.
fluid::GasSolver<2> slot_gas(int nx, int ny) {
  const scenes::SlotGeometry g;
  auto gs = gas_settings();
  gs.inlets = g.gas_inlets(scenes::SlotInlets{});
  return fluid::GasSolver<2>(g.gas_mesh(nx, ny), gs);
}

/// 40 x 40 x 80 cells over 3 m x 3 m x 6 m (y up), a 1 m x 1 m inlet at 4 m/s in the floor's centre.
fluid::GasSolver<3> box_gas() {
  auto gs = gas_settings();
  fluid::Inlet in;
  in.axis = 1;
  in.high_side = false;
  in.lo = {1.0, 0.0, 1.0};
  in.hi = {2.0, 0.0, 2.0};
  in.velocity = 4.0;
  gs.inlets = {in};
  return fluid::GasSolver<3>(fluid::Cartesian<3>({40, 80, 40}, Vec3{0, 0, 0}, Vec3{3.0, 6.0, 3.0}), gs);
}

/// A packed bed of 60 mm spheres at rest: eps per cell base[c] (+ uniform noise of +-amp), beta =
/// n K / V from Ergun.
template <int D>
void set_bed(fluid::GasSolver<D>& s, const std::vector<double>& base, Random* rng, double amp) {
  const double vp = std::numbers::pi / 6 * kD * kD * kD;
  auto& eps = s.void_fraction();
  auto& beta = s.drag_coefficient();
  for (std::size_t c = 0; c < base.size(); ++c) {
    if (s.grid().masked(c)) { eps[c] = 1.0; beta[c] = 0.0; continue; }
    const double e = base[c] + (rng ? rng->uniform(-amp, amp) : 0.0);
    eps[c] = e;
    beta[c] = drag::ErgunWenYu{}.coefficient({kD, e, 1.0, 1.2, 1.8e-5}) * (1.0 - e) / vp;
  }
  for (int a = 0; a < D; ++a) s.drag_velocity(a).assign(base.size(), 0.0);
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// warm: gas steps to march towards this bed's steady state before timing (stops early once a
/// step needs a single iteration).
template <int D>
void run_solve(benchmark::State& state, fluid::GasSolver<D> s, int warm) {
  const double amp = 1e-4 * static_cast<double>(state.range(0));
  Random rng(7);
  std::vector<double> base(s.grid().size());
  for (double& e : base) e = 0.4 + rng.uniform(-0.04, 0.04);
  set_bed(s, base, nullptr, 0.0);
  double t = 0;
  int warmed = 0;
  for (; warmed < warm; ++warmed) {
    t += kDtGas;
    if (s.advance(kDtGas, t).iterations <= 1 && warmed > 2) break;
  }
  double iters = 0, solves = 0, wall = 0, cpu = 0;
  for (auto _ : state) {
    if (amp > 0) set_bed(s, base, &rng, amp);
    t += kDtGas;
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = s.advance(kDtGas, t);
    const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += cpu_seconds() - c0;
    state.SetIterationTime(w);
    wall += w;
    iters += r.iterations;
    solves += 1;
  }
  state.counters["ms_per_solve"] = wall / solves * 1e3;
  state.counters["cpu_ms_per_solve"] = cpu / solves * 1e3;
  state.counters["iterations"] = iters / solves;
  state.counters["cells"] = static_cast<double>(s.grid().size() - s.grid().masked_count());
  state.counters["warm_steps"] = warmed;
}

void BM_GasSolve_Slot20x44(benchmark::State& state) { run_solve(state, slot_gas(20, 44), 400); }
void BM_GasSolve_Slot80x176(benchmark::State& state) { run_solve(state, slot_gas(80, 176), 400); }
void BM_GasSolve_Box40x40x80(benchmark::State& state) { run_solve(state, box_gas(), 2); }
BENCHMARK(BM_GasSolve_Slot20x44)->Arg(0)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK(BM_GasSolve_Slot80x176)->Arg(0)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond)->UseManualTime();
// about 30 s per solve on the development machine: two solves after two warm-up steps
BENCHMARK(BM_GasSolve_Box40x40x80)->Arg(5)->Iterations(2)->Unit(benchmark::kMillisecond)->UseManualTime();

// ---- the particle side of the exchange ----

struct Thesis {
  using contact = contact::ThesisLaw;
};

bench::BedSpec spec() { return bench::spec_from_environment(); }

/// What Coupling::exchange reads of the particles.
struct Cloud {
  std::vector<Vec3> x, v;
  std::vector<double> radius, inv_mass;
  std::vector<std::uint64_t> id;
  std::size_t size() const noexcept { return x.size(); }
};

template <class Drag, class Map>
void BM_Exchange(benchmark::State& state) {
  const auto sp = spec();
  const bench::Bed bed = bench::cached_bed<Thesis>(sp);
  const auto g = bench::geometry(sp);
  Cloud p;
  p.x = bed.x;
  p.radius = bed.r;
  p.v.assign(p.size(), Vec3{});
  Random rng(3);
  for (auto& v : p.v) v = {0.01 * rng.normal(), 0.01 * rng.normal(), 0.01 * rng.normal()};  // a creeping bed
  for (double r : p.radius) p.inv_mass.push_back(1.0 / (2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r));
  for (std::size_t i = 0; i < p.size(); ++i) p.id.push_back(i);
  auto gs = gas_settings();
  gs.inlets = g.gas_inlets(scenes::SlotInlets{});
  fluid::CouplingSettings cs;
  cs.require_coverage = false;  // the troughs' particles lie below the mesh
  fluid::Coupling<Drag, Map, 2> c(g.gas_mesh(), gs, cs);
  c.check(p);
  std::vector<Vec3> force;
  double t = 0;
  for (int k = 0; k < 20; ++k) c.exchange(p, kDtGas, t += kDtGas, force);  // the gas's steady state
  double particle_side = 0;
  for (auto _ : state) {
    const auto& r = c.exchange(p, kDtGas, t += kDtGas, force);
    state.SetIterationTime(r.seconds - r.gas_seconds);
    particle_side += r.seconds - r.gas_seconds;
    benchmark::DoNotOptimize(force.data());
  }
  const double n = static_cast<double>(p.size());
  state.counters["ns_per_particle"] = particle_side / (static_cast<double>(state.iterations()) * n) * 1e9;
  state.counters["outside"] = static_cast<double>(c.last_report().outside);
  state.counters["gas_ms"] = c.last_report().gas_seconds * 1e3;
  state.counters["particles"] = n;
}
BENCHMARK_TEMPLATE(BM_Exchange, drag::DiFelice, fluid::DividedVolume)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_TEMPLATE(BM_Exchange, drag::DiFelice, fluid::Centroid)->Unit(benchmark::kMillisecond)->UseManualTime();
BENCHMARK_TEMPLATE(BM_Exchange, drag::ErgunWenYu, fluid::DividedVolume)->Unit(benchmark::kMillisecond)->UseManualTime();

}  // namespace

BENCHMARK_MAIN();
