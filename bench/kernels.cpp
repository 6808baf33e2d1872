// SPDX-License-Identifier: MIT
// Each contact-law kernel alone, on a batch of random but realistic contact states (60 mm spheres,
// Table 4.1 materials, overlaps up to 2 % of d, speeds up to 0.5 m/s): ns per contact.
#include <benchmark/benchmark.h>

#include <burden/burden.hpp>
#include <burden/contact/batch.hpp>

#include <type_traits>
#include <vector>

namespace {

using namespace burden;
using namespace burden::contact;

struct Batch {
  std::vector<Geometry> g;
  std::vector<TangentialHistory> h;
};

const Batch& batch() {
  static const Batch b = [] {
    Batch out;
    Random rng(7);
    const std::size_t n = 4096;
    for (std::size_t k = 0; k < n; ++k) {
      Geometry g{};
      const double r = 0.03, m = 2500 * 4.18879 * r * r * r;
      g.overlap = rng.uniform(1e-5, 1.2e-3);
      Vec3 n3{rng.normal(), rng.normal(), rng.normal()};
      g.n = (1.0 / norm(n3)) * n3;
      g.r_eff = 0.5 * r;
      g.m_eff = 0.5 * m;
      g.inv_inertia = 2 * 2.5 / (m * r * r);
      g.v_rel = Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.3;
      g.v_n = dot(g.v_rel, g.n);
      g.v_t = g.v_rel - g.v_n * g.n;
      g.w_rel = Vec3{rng.normal(), rng.normal(), rng.normal()} * 3.0;
      g.dt = 7.5e-5;
      out.g.push_back(g);
      // a history partly loaded, in the tangent plane
      const Vec3 d = g.v_t * (rng.uniform() * 0.02);
      out.h.push_back({d});
    }
    return out;
  }();
  return b;
}

MaterialPair thesis_pair() {
  Material m;
  m.rolling_friction = 1e-3;
  m.cohesion_energy_density = 1e4;
  return mix(m, m);
}

template <class Law>
void run_normal(benchmark::State& state) {
  const Law law{};
  const auto p = law.pair(thesis_pair());
  const Batch& b = batch();
  for (auto _ : state)
    for (const auto& g : b.g) benchmark::DoNotOptimize(law(p, g));
  state.counters["ns_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations() * b.g.size()) * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class Law>
void run_slot(benchmark::State& state) {  // tangential and rolling: take the normal force too
  const Law law{};
  const HertzDamped hz{};
  const auto p = law.pair(thesis_pair());
  const auto pn = hz.pair(thesis_pair());
  Batch b = batch();
  std::vector<NormalForce> nf;
  for (const auto& g : b.g) nf.push_back(hz(pn, g));
  for (auto _ : state)
    for (std::size_t k = 0; k < b.g.size(); ++k) {
      typename Law::History h{};  // a rolling spring starts unloaded: its elastic branch, with the dashpot
      if constexpr (std::is_same_v<typename Law::History, TangentialHistory>) h = b.h[k];
      benchmark::DoNotOptimize(law(p, b.g[k], nf[k], h));
      benchmark::DoNotOptimize(h);
    }
  state.counters["ns_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations() * b.g.size()) * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class Law>
void run_cohesion(benchmark::State& state) {
  const Law law{};
  const HertzDamped hz{};
  const auto p = law.pair(thesis_pair());
  const auto pn = hz.pair(thesis_pair());
  const Batch& b = batch();
  std::vector<NormalForce> nf;
  for (const auto& g : b.g) nf.push_back(hz(pn, g));
  for (auto _ : state)
    for (std::size_t k = 0; k < b.g.size(); ++k) benchmark::DoNotOptimize(law(p, b.g[k], nf[k]));
  state.counters["ns_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations() * b.g.size()) * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <class Law>
void run_composed(benchmark::State& state) {
  const Law law{};
  const auto p = law.pair(thesis_pair());
  Batch b = batch();
  std::vector<typename Law::History> start(b.g.size());
  if constexpr (Law::has_history)
    for (std::size_t k = 0; k < b.g.size(); ++k) start[k].tangential = b.h[k];
  // every iteration from the same histories: carried over, they would drift (springs loading,
  // sliding, reaching their caps) and the figure with them, by the iteration count
  std::vector<typename Law::History> hist;
  for (auto _ : state) {
    state.PauseTiming();
    hist = start;
    state.ResumeTiming();
    for (std::size_t k = 0; k < b.g.size(); ++k) benchmark::DoNotOptimize(law(p, b.g[k], hist[k]));
  }
  state.counters["ns_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations() * b.g.size()) * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// The composed law on lanes (core/lanes.hpp): the batch packed into lane vectors once, then each
/// iteration evaluates it a vector of contacts at a time from the same histories.
template <class Law>
void run_composed_lanes(benchmark::State& state) {
  using lanes::Lane;
  constexpr std::size_t W = lanes::width<Lane>;
  const Law law{};
  const auto p = law.pair(thesis_pair());
  const Batch& b = batch();
  const std::size_t nb = b.g.size() / W;
  std::vector<BasicGeometry<Lane>> g(nb);
  std::vector<typename Law::History> start(b.g.size());
  if constexpr (Law::has_history)
    for (std::size_t k = 0; k < b.g.size(); ++k) start[k].tangential = b.h[k];
  std::vector<typename Law::template HistoryOf<Lane>> hstart(nb);
  for (std::size_t q = 0; q < nb; ++q) {
    auto s = [&](double Geometry::*f) { return lanes::generate<Lane>([&](std::size_t l) { return b.g[q * W + l].*f; }); };
    auto v = [&](Vec3 Geometry::*f) {
      return BasicVec3<Lane>{lanes::generate<Lane>([&](std::size_t l) { return (b.g[q * W + l].*f).x; }),
                             lanes::generate<Lane>([&](std::size_t l) { return (b.g[q * W + l].*f).y; }),
                             lanes::generate<Lane>([&](std::size_t l) { return (b.g[q * W + l].*f).z; })};
    };
    g[q] = {s(&Geometry::overlap), v(&Geometry::n), s(&Geometry::r_eff), s(&Geometry::m_eff), s(&Geometry::inv_inertia),
            v(&Geometry::v_rel), s(&Geometry::v_n), v(&Geometry::v_t), v(&Geometry::w_rel), s(&Geometry::dt),
            s(&Geometry::temperature)};
    if constexpr (Law::has_history) load_lanes<Lane>(&start[q * W], W, hstart[q]);
  }
  auto hist = hstart;
  for (auto _ : state) {
    state.PauseTiming();
    hist = hstart;
    state.ResumeTiming();
    for (std::size_t q = 0; q < nb; ++q) benchmark::DoNotOptimize(law(p, g[q], hist[q]));
  }
  state.counters["lanes"] = static_cast<double>(W);
  state.counters["ns_per_contact"] = benchmark::Counter(static_cast<double>(state.iterations() * nb * W) * 1e-9,
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Normal_HertzDamped(benchmark::State& s) { run_normal<HertzDamped>(s); }
void BM_Normal_LinearSpringDashpot(benchmark::State& s) { run_normal<LinearSpringDashpot>(s); }
void BM_Tangential_Thesis(benchmark::State& s) { run_slot<ThesisTangential>(s); }
void BM_Tangential_Mindlin(benchmark::State& s) { run_slot<MindlinTangential>(s); }
void BM_Rolling_Constant(benchmark::State& s) { run_slot<ConstantRolling>(s); }
void BM_Rolling_Epsd(benchmark::State& s) { run_slot<EpsdRolling>(s); }
void BM_Cohesion_SimplifiedJKR(benchmark::State& s) { run_cohesion<SimplifiedJKR>(s); }
void BM_Composed_ThesisLaw(benchmark::State& s) { run_composed<ThesisLaw>(s); }
void BM_Composed_ThesisEpsd(benchmark::State& s) { run_composed<Law<HertzDamped, ThesisTangential, EpsdRolling>>(s); }
void BM_Composed_HertzMindlinRollingSJKR(benchmark::State& s) {
  run_composed<Law<HertzDamped, MindlinTangential, ConstantRolling, SimplifiedJKR>>(s);
}
BENCHMARK(BM_Normal_HertzDamped);
BENCHMARK(BM_Normal_LinearSpringDashpot);
BENCHMARK(BM_Tangential_Thesis);
BENCHMARK(BM_Tangential_Mindlin);
BENCHMARK(BM_Rolling_Constant);
BENCHMARK(BM_Rolling_Epsd);
BENCHMARK(BM_Cohesion_SimplifiedJKR);
BENCHMARK(BM_Composed_ThesisLaw);
BENCHMARK(BM_Composed_ThesisEpsd);
BENCHMARK(BM_Composed_HertzMindlinRollingSJKR);
void BM_ComposedLanes_ThesisLaw(benchmark::State& s) { run_composed_lanes<ThesisLaw>(s); }
void BM_ComposedLanes_ThesisEpsd(benchmark::State& s) { run_composed_lanes<Law<HertzDamped, ThesisTangential, EpsdRolling>>(s); }
void BM_ComposedLanes_HertzMindlinRollingSJKR(benchmark::State& s) {
  run_composed_lanes<Law<HertzDamped, MindlinTangential, ConstantRolling, SimplifiedJKR>>(s);
}
BENCHMARK(BM_ComposedLanes_ThesisLaw);
BENCHMARK(BM_ComposedLanes_ThesisEpsd);
BENCHMARK(BM_ComposedLanes_HertzMindlinRollingSJKR);

}  // namespace

BENCHMARK_MAIN();
