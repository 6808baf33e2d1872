// SPDX-License-Identifier: MIT
// The gas's share of a coupled run at the thesis's settings: the settled 25,000-sphere slot bed
// (bed_cache.hpp), ThesisLaw contacts, dt 7.5e-5 s, gas by DiFelice drag and DividedVolume porosity
// on the 20 x 44 slot mesh (SlotGeometry::gas_mesh) with the two side-wall inlets at 4 m/s
// (SlotInlets), coupling every 50 or 100 DEM steps. Gas: constant density 1.2 kg/m^3 and mu
// 1.8e-5 Pa s (the thesis's ch. 5 values; third argument 0), or the ideal gas at the inlets'
// 1000 C (third argument 1).
//
// The same bed runs twice in the same process, with gas and without (a DEM-only Solver), in
// alternating chunks of one coupling interval each, so both see the same machine load. Before
// timing, the gas is brought to its steady state over the bed (exchanges on the resting bed)
// and both solvers take 200 steps (contact history, first list rebuilds).
//
// Particles outside the mesh feel no gas (CouplingSettings::require_coverage = false): the
// spheres in the two troughs lie below the floor, y < 0, where the mesh does not reach, and any
// above slot.height (the headroom) too; counter `outside`.
//
// Counters: coupling_share = Coupling::total_seconds() / wall time of the gas run (the whole
// exchange: mapping, drag, deposit, gas solve, forces back), gas_share = total_gas_seconds() /
// the same, exchange_share = the particle side alone; overhead = wall(gas run) / wall(DEM run) - 1
// (it also counts the fluid force the kicks add); ns_per_particle_step with gas and
// ns_per_particle_step_dem without, both wall time; cpu_* the same in process CPU time (only
// meaningful with 1 thread: with 2, OpenMP's waiting threads spin on CPU time);
// ms_per_exchange, gas_ms_per_solve, gas_iterations (mean SIMPLEC iterations per gas step).
//
//   bench_gas_share ; BURDEN_BENCH_PARTICLES=5000 for a smaller bed
#include <benchmark/benchmark.h>

#include <burden/drag/drag.hpp>
#include <burden/fluid/coupling.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "bed_cache.hpp"

namespace {

using namespace burden;

struct Thesis {
  using contact = contact::ThesisLaw;
};
struct SlotGas {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using porosity = fluid::DividedVolume;
};

bench::BedSpec spec() { return bench::spec_from_environment(); }

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void BM_GasShare(benchmark::State& state) {
  const int interval = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const bool ideal = state.range(2) != 0;
  const auto sp = spec();
  const bench::Bed bed = bench::cached_bed<Thesis>(sp);
  const auto g = bench::geometry(sp);
  Settings set;
  set.box = g.box();
  set.dt = sp.dt;                 // the thesis's 7.5e-5 s
  set.max_initial_overlap = 0.5;  // a settled bed under load
  set.threads = threads;

  const scenes::SlotInlets inlets;  // 4 m/s, 1000 C, from t = 0
  fluid::GasSettings gs;
  gs.gas.ideal_gas = ideal;
  gs.gas.density = 1.2;
  gs.gas.viscosity = 1.8e-5;
  gs.gas.temperature = ideal ? inlets.temperature : 298.15;
  gs.gravity = set.gravity;
  gs.inlets = g.gas_inlets(inlets);
  fluid::CouplingSettings cs;
  cs.interval = interval;
  cs.require_coverage = false;  // the troughs (y < 0) are below the mesh

  using Gas = Solver<SlotGas>;
  Gas gas(bench::thesis_materials(), g.walls(), set, Gas::coupling_type(g.gas_mesh(), gs, cs));
  Solver<Thesis> dem(bench::thesis_materials(), g.walls(), set);
  for (std::size_t i = 0; i < bed.x.size(); ++i) {
    gas.add_particle({bed.x[i], bed.r[i], 0});
    dem.add_particle({bed.x[i], bed.r[i], 0});
  }
  gas.prepare();
  dem.prepare();
  // the gas to its steady state over the resting bed (the ideal gas swings for ~60 gas steps)
  const double dt_gas = set.dt * interval;
  std::vector<Vec3> scratch;
  double t = 0;
  for (int k = 0; k < (ideal ? 150 : 40); ++k) gas.coupling().exchange(gas.particles(), dt_gas, t += dt_gas, scratch);
  gas.run(200);
  dem.run(200);

  const int chunks = std::max(1, 600 / interval);
  double wall_gas = 0, wall_dem = 0, cpu_gas = 0, cpu_dem = 0, iters = 0;
  const double c0 = gas.coupling().total_seconds(), g0 = gas.coupling().total_gas_seconds();
  const auto e0 = gas.coupling().exchanges();
  for (auto _ : state) {
    for (int k = 0; k < chunks; ++k) {
      double w = wall_seconds(), c = cpu_seconds();
      dem.run(static_cast<std::uint64_t>(interval));
      wall_dem += wall_seconds() - w;
      cpu_dem += cpu_seconds() - c;
      w = wall_seconds();
      c = cpu_seconds();
      gas.run(static_cast<std::uint64_t>(interval));  // ends on a coupling step
      wall_gas += wall_seconds() - w;
      cpu_gas += cpu_seconds() - c;
      iters += gas.coupling().last_report().gas.iterations;
    }
  }
  const double coupling = gas.coupling().total_seconds() - c0, gas_solve = gas.coupling().total_gas_seconds() - g0;
  const double exchanges = static_cast<double>(gas.coupling().exchanges() - e0);
  const double n = static_cast<double>(gas.size());
  const double steps = static_cast<double>(state.iterations()) * chunks * interval;
  state.counters["coupling_share"] = coupling / wall_gas;
  state.counters["gas_share"] = gas_solve / wall_gas;
  state.counters["exchange_share"] = (coupling - gas_solve) / wall_gas;
  state.counters["overhead"] = wall_gas / wall_dem - 1.0;
  state.counters["cpu_overhead"] = cpu_gas / cpu_dem - 1.0;
  state.counters["ns_per_particle_step"] = wall_gas / (steps * n) * 1e9;
  state.counters["ns_per_particle_step_dem"] = wall_dem / (steps * n) * 1e9;
  state.counters["cpu_ns_per_particle_step"] = cpu_gas / (steps * n) * 1e9;
  state.counters["cpu_ns_per_particle_step_dem"] = cpu_dem / (steps * n) * 1e9;
  state.counters["ms_per_exchange"] = coupling / exchanges * 1e3;
  state.counters["gas_ms_per_solve"] = gas_solve / exchanges * 1e3;
  state.counters["gas_iterations"] = iters / exchanges;
  state.counters["exchanges"] = exchanges;
  state.counters["outside"] = static_cast<double>(gas.coupling().last_report().outside);
  state.counters["threads"] = gas.threads();
}
// interval, threads, ideal gas
BENCHMARK(BM_GasShare)->Args({50, 1, 0})->Args({100, 1, 0})->Args({50, 2, 0})->Args({100, 2, 0})->Args({50, 1, 1})
    ->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
