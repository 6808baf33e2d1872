// SPDX-License-Identifier: MIT
// The cost of heat transfer in whole DEM steps on the settled slot bed (25,000 spheres of 60 mm,
// bed_cache.hpp; ThesisLaw contacts, dt 7.5e-5 s, 1 thread): each mechanism alone
// (heat::Transfer<StaticConduction>, <CollisionalConduction>, <ParticleFluidParticle>,
// <Radiation>) and all four together, at thermal interval 1 and 10 (Settings::heat.interval).
//
// No gas, so no convection: the particles radiate to and conduct through an ambient at
// heat::Settings::ambient_temperature / ambient_void_fraction (298.15 K, 0.4), PFP with air's
// k_f 0.0262. Convection's cost lies inside the coupling (mapping the particles' heat to the mesh
// and back), measured by bench/gas_share.cpp. Walls adiabatic (no WallConduction).
//
// Materials: Table 4.1 mechanics (the bed was settled with them) with the thermal data of the
// thesis's ore (scenes::thesis_ore: k 80 W/(m K), c_p 6 J/(kg K), emissivity 0.8). Temperatures:
// a linear gradient by height, 1300 K at the bottom of the bed to 300 K at its top, so every
// mechanism moves heat (counter her_W, the last update's total heat exchange rate).
//
// Each heat benchmark alternates chunks of 10 steps of its solver with 10 steps of one DEM-only
// Solver (the same bed, shared by all benchmarks), so both see the same machine load; the
// reported time is the heat solver's alone (manual time). Counters, all wall time:
//   ns_per_particle_step       the heat solver's step
//   ns_per_particle_step_dem   the DEM-only step, timed in the same alternation
//   extra_ns_per_particle_step their difference: the cost of heat per particle and DEM step
//   extra_ns_per_update        the same per particle and thermal update (x interval; not for FieldsOnly)
//   overhead                   heat / DEM - 1
//   cpu_*                      the same in process CPU time: robust to a loaded machine on one
//                              thread; on two it counts libgomp's spinning threads too
//   upd_*                      the thermal update's parts (heat::Engine::profile), ns per particle
//                              and update: sources (capacities, gas heat), contact (contact terms over
//                              the DEM's list), near_build (the near list's rebuilds), near (near and
//                              environment terms), solve (the conjugate gradient), book (flows by
//                              mechanism); cg_iterations those of the last update, pairs_per_particle
//                              its conducting pairs (a touching pair counts once for its contact
//                              terms and once for PFP), near_builds the near list's builds so far
//   floor_ratio                as bench_slot_bed: the step against the memory-bandwidth floor of
//                              its DEM data (particle state incl. the thermal fields, pair list)
// Threads: the second argument is Settings::threads for the heat solver and for the DEM-only one
// it alternates with (All on 2 as well: the threaded update against the threaded DEM step).
// SlotHeat/FieldsOnly is Transfer<StaticConduction> with an interval of 1e9 steps (no update
// runs): the cost of carrying the temperature fields through the DEM step alone.
// SlotHeat/DemOnly times the DEM solver alone (no alternation): the plain baseline.
//
//   bench_slot_heat [--benchmark_min_time=0.3] ; BURDEN_BENCH_PARTICLES=5000 for a smaller bed
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "bed_cache.hpp"

namespace {

using namespace burden;

struct Thesis {
  using contact = contact::ThesisLaw;
};
template <class... Ms>
struct Hot {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<Ms...>;
};
using Static = Hot<heat::StaticConduction>;
using Collisional = Hot<heat::CollisionalConduction>;
using Pfp = Hot<heat::ParticleFluidParticle>;
using Radiation = Hot<heat::Radiation>;
using All = Hot<heat::StaticConduction, heat::CollisionalConduction, heat::ParticleFluidParticle, heat::Radiation>;

constexpr int chunk = 10;  // steps per timed chunk: a multiple of both intervals
// steps before timing (contact history, first list rebuilds), multiples of chunk: the DEM-only
// solver's as bench_slot_bed, fewer for the heat solvers, whose steps at interval 1 cost 5-15 times more
constexpr int warmup_dem = 200, warmup_heat = 50;

bench::BedSpec spec() { return bench::spec_from_environment(); }

const bench::Bed& bed() { return bench::shared_bed<Thesis>(); }

/// Table 4.1 mechanics with the thesis ore's thermal data, for the burden and the walls.
MaterialTable materials() {
  const MaterialTable mech = bench::thesis_materials();
  const Material ore = scenes::thesis_ore();
  MaterialTable t;
  for (std::size_t k = 0; k < mech.size(); ++k) {
    Material m = mech[k];
    m.conductivity = ore.conductivity;
    m.heat_capacity = ore.heat_capacity;
    m.emissivity = ore.emissivity;
    t.add(m);
  }
  return t;
}

Settings settings(int interval, int threads = 1) {
  const auto s = spec();
  Settings set;
  set.box = bench::geometry(s).box();
  set.dt = s.dt;
  set.max_initial_overlap = 0.5;  // a settled bed under load
  set.threads = threads;
  set.heat.interval = interval;
  return set;
}

/// The bed in a new solver, 1300 K at its bottom to 300 K at its top, warmed up.
template <class Model>
std::unique_ptr<Solver<Model>> make_solver(int interval, int warmup, int threads = 1) {
  const bench::Bed& b = bed();
  auto solver = std::make_unique<Solver<Model>>(materials(), bench::geometry(spec()).walls(), settings(interval, threads));
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& x : b.x) {
    lo = std::min(lo, x.y);
    hi = std::max(hi, x.y);
  }
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    ParticleSpec p{b.x[i], b.r[i], 0};
    p.temperature = 1300.0 - 1000.0 * (b.x[i].y - lo) / std::max(hi - lo, 1e-12);
    solver->add_particle(p);
  }
  solver->run(warmup);
  return solver;
}

/// The DEM-only solver every heat benchmark alternates with, on 1 or 2 threads.
Solver<Thesis>& dem(int threads = 1) {
  static const std::unique_ptr<Solver<Thesis>> one = make_solver<Thesis>(1, warmup_dem, 1);
  if (threads == 1) return *one;
  static const std::unique_ptr<Solver<Thesis>> two = make_solver<Thesis>(1, warmup_dem, 2);
  return *two;
}

/// Streaming bandwidth (triad a = b + s c over 3 x 32 MiB, best of 7), bytes/s; as bench_slot_bed.
double bandwidth() {
  static const double bw = [] {
    const std::size_t n = (32u << 20) / sizeof(double);
    std::vector<double> a(n, 1.0), b(n, 2.0), c(n, 3.0);
    double best = 1e30;
    for (int rep = 0; rep < 7; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
      benchmark::DoNotOptimize(a.data());
      benchmark::ClobberMemory();
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return 3.0 * static_cast<double>(n * sizeof(double)) / best;
  }();
  return bw;
}

/// bench_slot_bed's floor of one step of this solver, s.
template <class Model>
double floor_seconds(const Solver<Model>& s) {
  using S = Solver<Model>;
  using P = typename S::particles_type;
  const double n = static_cast<double>(s.size());
  const double pairs = static_cast<double>(s.neighbors().pair_count());
  const double hist = S::law_type::has_history ? sizeof(typename S::history_type) : 0.0;
  return (n * static_cast<double>(P::bytes_per_particle() + 5 * sizeof(Vec3)) + pairs * (4.0 + 2.0 * hist)) /
         bandwidth();
}

/// Wall and process CPU seconds since a start.
struct Clock {
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu0 = cpu_now();
  static double cpu_now() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  }
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(); }
  double cpu() const { return cpu_now() - cpu0; }
};

void BM_StreamTriad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bandwidth());
  state.counters["GB_per_s"] = bandwidth() / 1e9;
}
BENCHMARK(BM_StreamTriad)->Iterations(1);

void BM_SlotHeat_DemOnly(benchmark::State& state) {
  Solver<Thesis>& d = dem();
  double wall = 0, cpu = 0;
  for (auto _ : state) {
    const Clock c;
    d.run(chunk);
    const double t = c.wall();
    cpu += c.cpu();
    wall += t;
    state.SetIterationTime(t);
  }
  const double n = static_cast<double>(d.size());
  const double steps = static_cast<double>(state.iterations()) * chunk;
  state.counters["ns_per_particle_step"] = wall / (steps * n) * 1e9;
  state.counters["cpu_ns_per_particle_step"] = cpu / (steps * n) * 1e9;
  state.counters["floor_ratio"] = wall / (steps * floor_seconds(d));
  state.counters["contacts_per_particle"] = static_cast<double>(d.contact_stats().contacts) / n;
}
BENCHMARK(BM_SlotHeat_DemOnly)->Name("SlotHeat/DemOnly")->Unit(benchmark::kMillisecond)->UseManualTime();

template <class Model>
void BM_SlotHeat(benchmark::State& state) {
  const int interval = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  Solver<Thesis>& d = dem(threads);
  const auto hot = make_solver<Model>(interval, warmup_heat, threads);
  const auto profile0 = hot->thermal().profile();
  const auto updates0 = hot->thermal().updates();
  double wall_hot = 0, wall_dem = 0, cpu_hot = 0, cpu_dem = 0;
  for (auto _ : state) {
    const Clock cd;
    d.run(chunk);
    wall_dem += cd.wall();
    cpu_dem += cd.cpu();
    const Clock ch;
    hot->run(chunk);
    const double t = ch.wall();
    cpu_hot += ch.cpu();
    wall_hot += t;
    state.SetIterationTime(t);
  }
  const double n = static_cast<double>(hot->size());
  const double steps = static_cast<double>(state.iterations()) * chunk;
  const double ns_hot = wall_hot / (steps * n) * 1e9, ns_dem = wall_dem / (steps * n) * 1e9;
  state.counters["ns_per_particle_step"] = ns_hot;
  state.counters["ns_per_particle_step_dem"] = ns_dem;
  state.counters["extra_ns_per_particle_step"] = ns_hot - ns_dem;

  state.counters["overhead"] = wall_hot / wall_dem - 1.0;
  const double cpu_ns_hot = cpu_hot / (steps * n) * 1e9, cpu_ns_dem = cpu_dem / (steps * n) * 1e9;
  state.counters["cpu_ns_per_particle_step"] = cpu_ns_hot;
  state.counters["cpu_ns_per_particle_step_dem"] = cpu_ns_dem;
  state.counters["cpu_extra_ns_per_particle_step"] = cpu_ns_hot - cpu_ns_dem;
  if (hot->thermal().updates() > 0) {  // not for FieldsOnly
    state.counters["extra_ns_per_update"] = (ns_hot - ns_dem) * interval;
    state.counters["cpu_extra_ns_per_update"] = (cpu_ns_hot - cpu_ns_dem) * interval;
  }
  if (const auto du = hot->thermal().updates() - updates0; du > 0) {  // the update's parts, ns per particle and update
    const auto& p1 = hot->thermal().profile();
    const double per = 1e9 / (static_cast<double>(du) * n);
    state.counters["upd_sources"] = (p1.sources - profile0.sources) * per;
    state.counters["upd_contact"] = (p1.contact - profile0.contact) * per;
    state.counters["upd_near_build"] = (p1.near_build - profile0.near_build) * per;
    state.counters["upd_near"] = (p1.near - profile0.near) * per;
    state.counters["upd_solve"] = (p1.solve - profile0.solve) * per;
    state.counters["upd_book"] = (p1.book - profile0.book) * per;
    state.counters["cg_iterations"] = hot->thermal().iterations();
    state.counters["pairs_per_particle"] = static_cast<double>(hot->thermal().conducting_pairs()) / n;
    state.counters["near_builds"] = static_cast<double>(hot->thermal().near_builds());
  }
  state.counters["floor_ratio"] = wall_hot / (steps * floor_seconds(*hot));
  state.counters["her_W"] = hot->thermal().rates().total();
  state.counters["updates"] = static_cast<double>(hot->thermal().updates());
  state.counters["threads"] = threads;
}

#define SLOT_HEAT(M)                                                                                    \
  BENCHMARK_TEMPLATE(BM_SlotHeat, M)                                                                    \
      ->Name("SlotHeat/" #M)                                                                            \
      ->ArgNames({"interval", "threads"})                                                               \
      ->Args({1, 1})                                                                                    \
      ->Args({10, 1})                                                                                   \
      ->Unit(benchmark::kMillisecond)                                                                   \
      ->UseManualTime()
SLOT_HEAT(Static);
SLOT_HEAT(Collisional);
SLOT_HEAT(Pfp);
SLOT_HEAT(Radiation);
SLOT_HEAT(All)->Args({1, 2})->Args({10, 2});
#undef SLOT_HEAT
BENCHMARK_TEMPLATE(BM_SlotHeat, Static)
    ->Name("SlotHeat/FieldsOnly")
    ->ArgNames({"interval", "threads"})
    ->Args({1000000000, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime();

}  // namespace

BENCHMARK_MAIN();
