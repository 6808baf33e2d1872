// SPDX-License-Identifier: MIT
// Whole DEM steps on the settled slot bed (25,000 spheres of 60 mm, Table 4.1), reported as
// ns per particle-step and as a ratio to a memory-bandwidth floor measured in the same run:
// floor = (essential particle bytes + essential pair bytes of one step) / streaming bandwidth.
//
//   bench_slot_bed [--benchmark_filter=SlotBed] ; BURDEN_BENCH_PARTICLES=5000 for a smaller bed;
//   BURDEN_BENCH_COMPACT_BELOW sets Settings::compact_below (0: pairs in place, 2: always compacted)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <vector>

#include "bed_cache.hpp"

namespace {

using namespace burden;

struct Thesis {
  using contact = contact::ThesisLaw;
};
struct HertzOnly {
  using contact = contact::Law<contact::HertzDamped>;
};
struct HertzMindlin {
  using contact = contact::Law<contact::HertzDamped, contact::MindlinTangential, contact::ConstantRolling>;
};
/// The thesis's law with the rolling spring (rs_slot --rolling-law epsd): 24 more history bytes a pair.
struct ThesisEpsd {
  using contact = contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::EpsdRolling>;
};

bench::BedSpec spec() { return bench::spec_from_environment(); }

/// Streaming bandwidth (triad a = b + s c over 3 x 32 MiB, best of 7), bytes/s.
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

void BM_StreamTriad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bandwidth());
  state.counters["GB_per_s"] = bandwidth() / 1e9;
}
BENCHMARK(BM_StreamTriad)->Iterations(1);

template <class Model>
void BM_SlotBed(benchmark::State& state) {
  const auto s = spec();
  const bench::Bed bed = bench::cached_bed<Thesis>(s);
  const auto g = bench::geometry(s);
  Settings set;
  set.box = g.box();
  set.dt = s.dt;
  set.max_initial_overlap = 0.5;  // a settled bed under load
  set.threads = static_cast<int>(state.range(0));
  if (const char* c = std::getenv("BURDEN_BENCH_COMPACT_BELOW")) set.compact_below = std::atof(c);  // 0 never, 2 always
  Solver<Model> solver(bench::thesis_materials(), g.walls(), set);
  for (std::size_t i = 0; i < bed.x.size(); ++i) solver.add_particle({bed.x[i], bed.r[i], 0});
  solver.run(200);  // let the contact history build up
  const int steps = 50;
  for (auto _ : state) solver.run(steps);
  const double n = static_cast<double>(solver.size());
  const double pairs = static_cast<double>(solver.neighbors().pair_count());
  const double contacts = static_cast<double>(solver.contact_stats().contacts);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * steps * static_cast<int64_t>(n));
  // essential bytes of one step: particle state read and written once, each listed pair's partner
  // index and history read and written once
  using P = typename Solver<Model>::particles_type;
  const double hist = Solver<Model>::law_type::has_history ? sizeof(typename Solver<Model>::history_type) : 0.0;
  const double bytes = n * static_cast<double>(P::bytes_per_particle() + 5 * sizeof(Vec3)) + pairs * (4.0 + 2.0 * hist);
  const double floor_s = bytes / bandwidth();
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * steps * n * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["contacts_per_particle"] = contacts / n;
  state.counters["pairs_per_particle"] = pairs / n;
  state.counters["floor_ns_per_particle_step"] = floor_s / n * 1e9;
  state.counters["floor_ratio"] = benchmark::Counter(static_cast<double>(state.iterations()) * steps * floor_s,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["ns_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations()) * steps * contacts * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["threads"] = solver.threads();
}
BENCHMARK_TEMPLATE(BM_SlotBed, Thesis)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_SlotBed, Thesis)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_SlotBed, ThesisEpsd)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_SlotBed, HertzOnly)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_SlotBed, HertzMindlin)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
