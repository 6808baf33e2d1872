// SPDX-License-Identifier: MIT
// Checkpoints of the settled slot bed (25,000 spheres of 60 mm, bed_cache.hpp): their size and
// the time to write and read one (io/checkpoint.hpp), for the DEM-only model and for the
// thesis's chapter-5 model with everything on (Di Felice drag on the 20 x 44 gas mesh with the
// side-wall inlets open, convection, static, collisional and particle-fluid-particle conduction,
// radiation), each warmed up first (contact history, gas exchanges, contact
// ages). Counters:
//   bytes        the checkpoint file
//   MB_per_s     bytes over the time (10^6 bytes/s)
// Write/... is save_checkpoint (serialise, write to <path>.tmp, fsync, rename, fsync the folder);
// Read/... is load_checkpoint into a solver built for the scene (read, verify every CRC, copy into
// the state: the solver is read into a copy of itself, then moved in). The file goes to
// $TMPDIR (default /tmp): the fsync is that file system's.
//
//   bench_checkpoint [--benchmark_min_time=0.3] ; BURDEN_BENCH_PARTICLES=5000 for a smaller bed
#include <benchmark/benchmark.h>

#include <burden/io/checkpoint.hpp>
#include <burden/burden.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "bed_cache.hpp"

namespace {

using namespace burden;

struct Thesis {
  using contact = contact::ThesisLaw;
};
struct HotSlot {  // examples/heat_study.hpp's model
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::CollisionalConduction,
                              heat::ParticleFluidParticle, heat::Radiation>;
};

bench::BedSpec spec() { return bench::spec_from_environment(); }

const bench::Bed& bed() { return bench::shared_bed<Thesis>(); }

std::string path(const char* name) {
  const char* t = std::getenv("TMPDIR");
  return (std::filesystem::path(t ? t : "/tmp") / name).string();
}

/// The bed in a solver of `Model` (with gas: the slot's mesh and its two inlets, open and hot),
/// warmed up over `warmup` steps; no particles for warmup 0 (a scene to load into).
template <class Model>
std::unique_ptr<Solver<Model>> make_solver(std::uint64_t warmup) {
  const auto s = spec();
  const scenes::SlotGeometry g = bench::geometry(s);
  Settings set;
  set.box = g.box();
  set.dt = s.dt;
  set.max_initial_overlap = 0.5;  // a settled bed under load
  set.threads = 1;
  set.heat.interval = 10;
  MaterialTable mats;
  const MaterialTable mech = bench::thesis_materials();
  const Material ore = scenes::thesis_ore();
  for (std::size_t k = 0; k < mech.size(); ++k) {
    Material m = mech[k];
    m.conductivity = ore.conductivity;
    m.heat_capacity = ore.heat_capacity;
    m.emissivity = ore.emissivity;
    mats.add(m);
  }
  std::unique_ptr<Solver<Model>> solver;
  if constexpr (Solver<Model>::has_gas) {
    fluid::GasSettings gs;
    gs.inlets = g.gas_inlets(scenes::SlotInlets{});
    gs.gravity = set.gravity;
    fluid::CouplingSettings cs;
    cs.require_coverage = false;
    solver = std::make_unique<Solver<Model>>(mats, g.walls(), set,
                                             typename Solver<Model>::coupling_type(g.gas_mesh(), gs, cs));
  } else {
    solver = std::make_unique<Solver<Model>>(mats, g.walls(), set);
  }
  if (warmup == 0) return solver;
  const bench::Bed& b = bed();
  for (std::size_t i = 0; i < b.x.size(); ++i) solver->add_particle({b.x[i], b.r[i], 0});
  solver->run(warmup);
  return solver;
}

template <class Model>
const Solver<Model>& warmed() {
  static const auto s = make_solver<Model>(200);
  return *s;
}

template <class Model>
void Write(benchmark::State& st) {
  const auto& s = warmed<Model>();
  const std::string p = path("burden_bench.ckpt");
  std::size_t bytes = 0;
  for (auto _ : st) bytes = io::save_checkpoint(p, s);
  st.counters["bytes"] = static_cast<double>(bytes);
  st.counters["MB_per_s"] = benchmark::Counter(1e-6 * static_cast<double>(bytes), benchmark::Counter::kIsIterationInvariantRate);
}
template <class Model>
void Read(benchmark::State& st) {
  const auto& s = warmed<Model>();
  const std::string p = path("burden_bench_read.ckpt");
  const std::size_t bytes = io::save_checkpoint(p, s);
  auto target = make_solver<Model>(0);
  for (auto _ : st) io::load_checkpoint(p, *target);
  if (target->step_count() != s.step_count()) st.SkipWithError("the checkpoint did not load");
  st.counters["bytes"] = static_cast<double>(bytes);
  st.counters["MB_per_s"] = benchmark::Counter(1e-6 * static_cast<double>(bytes), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK_TEMPLATE(Write, Thesis)->Name("Checkpoint/Write/DemOnly")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(Read, Thesis)->Name("Checkpoint/Read/DemOnly")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(Write, HotSlot)->Name("Checkpoint/Write/GasHeat")->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(Read, HotSlot)->Name("Checkpoint/Read/GasHeat")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
