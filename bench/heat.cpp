// SPDX-License-Identifier: MIT
// Each heat-transfer kernel alone on 4096 random but realistic states: ns per evaluation. Particles
// 3-30 mm in radius, eps 0.25-0.95, k_p 0.1-100 W/(m K), k_f 0.02-0.1; PFP pairs from H/R = -0.05
// (Hertz r_c) to 0.5, the closed form against the adaptive quadrature it replaces; and the same
// pairs as one material and gas (the thesis's ore, k_p = 80, k_f = 0.0262: one lambda), the closed
// form against the table (heat/pfp_table.hpp) built for that lambda.
#include <benchmark/benchmark.h>

#include <burden/core/random.hpp>
#include <burden/heat/heat.hpp>
#include <burden/heat/pfp_table.hpp>

#include <cmath>
#include <vector>

namespace {

using namespace burden;
using namespace burden::heat;

constexpr std::size_t n_states = 4096;

double log_uniform(Random& rng, double a, double b) { return a * std::pow(b / a, rng.uniform()); }

const std::vector<ConvectionInput>& convection_inputs() {
  static const std::vector<ConvectionInput> in = [] {
    std::vector<ConvectionInput> out;
    Random rng(21);
    for (std::size_t k = 0; k < n_states; ++k)
      out.push_back({rng.uniform(0.006, 0.06), rng.uniform(0.25, 0.95), rng.uniform(0.0, 10.0), rng.uniform(0.3, 1.2),
                     rng.uniform(1.8e-5, 4.5e-5), rng.uniform(0.02, 0.1), 0.712});
    return out;
  }();
  return in;
}

struct Contact {
  double r_c, k_i, k_j;
};
const std::vector<Contact>& contacts() {
  static const std::vector<Contact> in = [] {
    std::vector<Contact> out;
    Random rng(22);
    for (std::size_t k = 0; k < n_states; ++k)
      out.push_back({rng.uniform(1e-4, 3e-3), log_uniform(rng, 0.1, 100.0), log_uniform(rng, 0.1, 100.0)});
    return out;
  }();
  return in;
}

/// Like impacts: m* = m/2, R* = R/2, E* = 5 MPa, v_n 0.05-2 m/s.
struct Impact {
  double m_eff, r_eff, v_n;
};
const std::vector<Impact>& impacts() {
  static const std::vector<Impact> in = [] {
    std::vector<Impact> out;
    Random rng(23);
    for (std::size_t k = 0; k < n_states; ++k) {
      const double R = rng.uniform(0.003, 0.03);
      out.push_back({0.5 * 4300.0 * 4.0 / 3.0 * 3.141592653589793 * R * R * R, 0.5 * R, rng.uniform(0.05, 2.0)});
    }
    return out;
  }();
  return in;
}
constexpr double E_star = 5e6;

const std::vector<CollisionInput>& collisions() {
  static const std::vector<CollisionInput> in = [] {
    std::vector<CollisionInput> out;
    Random rng(25);
    for (const Impact& c : impacts()) {
      const double t_c = CollisionalConduction::collision_time(c.m_eff, E_star, c.r_eff, c.v_n);
      const double r_c = CollisionalConduction::max_contact_radius(c.m_eff, E_star, c.r_eff, c.v_n);
      out.push_back({r_c, t_c, rng.uniform(2000.0, 5000.0), rng.uniform(5.0, 1000.0), log_uniform(rng, 0.1, 100.0),
                     rng.uniform(2000.0, 5000.0), rng.uniform(5.0, 1000.0), log_uniform(rng, 0.1, 100.0)});
    }
    return out;
  }();
  return in;
}

const std::vector<PfpInput>& pairs() {
  static const std::vector<PfpInput> in = [] {
    std::vector<PfpInput> out;
    Random rng(24);
    for (std::size_t k = 0; k < n_states; ++k) {
      const double R = log_uniform(rng, 0.003, 0.03), H = rng.uniform(-0.05, 0.5) * R;
      out.push_back({R, H, H < 0.0 ? std::sqrt(-R * H) : 0.0, rng.uniform(0.25, 0.95), log_uniform(rng, 0.1, 100.0),
                     log_uniform(rng, 0.1, 100.0), rng.uniform(0.02, 0.1)});
    }
    return out;
  }();
  return in;
}

/// pairs() as the thesis's ore in air: R, H, r_c and eps the same, one lambda = 0.0262 (2/80).
const std::vector<PfpInput>& ore_pairs() {
  static const std::vector<PfpInput> in = [] {
    std::vector<PfpInput> out = pairs();
    for (PfpInput& p : out) {
      p.k_i = p.k_j = 80.0;
      p.k_f = 0.0262;
    }
    return out;
  }();
  return in;
}

template <class In, class F>
void run(benchmark::State& state, const std::vector<In>& in, const F& kernel) {
  for (auto _ : state)
    for (const In& x : in) benchmark::DoNotOptimize(kernel(x));
  state.counters["ns_per_eval"] = benchmark::Counter(static_cast<double>(state.iterations() * in.size()) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

template <ConvectionLaw L>
void convection(benchmark::State& s) {
  run(s, convection_inputs(), [](const ConvectionInput& x) { return L{}.conductance(x); });
}
void BM_Heat_NusseltThesis(benchmark::State& s) { convection<NusseltThesis>(s); }
void BM_Heat_RanzMarshall(benchmark::State& s) { convection<RanzMarshall>(s); }
void BM_Heat_Gunn(benchmark::State& s) { convection<Gunn>(s); }
void BM_Heat_Static(benchmark::State& s) {
  run(s, contacts(), [](const Contact& c) { return StaticConduction{}.conductance(c.r_c, c.k_i, c.k_j); });
}
void BM_Heat_Collisional(benchmark::State& s) {
  run(s, collisions(), [](const CollisionInput& c) { return CollisionalConduction{}.conductance(c); });
}
void BM_Heat_CollisionTime(benchmark::State& s) {
  run(s, impacts(), [](const Impact& c) { return CollisionalConduction::collision_time(c.m_eff, E_star, c.r_eff, c.v_n); });
}
void BM_Heat_PfpClosedForm(benchmark::State& s) {
  run(s, pairs(), [](const PfpInput& p) { return ParticleFluidParticle{}.conductance(p); });
}
void BM_Heat_PfpQuadrature(benchmark::State& s) {
  run(s, pairs(), [](const PfpInput& p) { return pfp_quadrature(p); });
}
void BM_Heat_PfpClosedFormOre(benchmark::State& s) {
  run(s, ore_pairs(), [](const PfpInput& p) { return ParticleFluidParticle{}.conductance(p); });
}
void BM_Heat_PfpTableOre(benchmark::State& s) {
  static const PfpTable table(0.0262 * (1.0 / 80.0 + 1.0 / 80.0));
  run(s, ore_pairs(), [](const PfpInput& p) { return table.conductance(p.R, p.gap_half, p.eps, p.k_f); });
}
void BM_Heat_PfpTableBuild(benchmark::State& s) {  // one table, ms
  for (auto _ : s) benchmark::DoNotOptimize(PfpTable(0.0262 * (2.0 / 80.0)).lambda());
}
void BM_Heat_Radiation(benchmark::State& s) {
  run(s, contacts(), [](const Contact& c) {
    const Radiation rad;
    const double T_local = 300.0 + 10.0 * c.k_i, T_i = 300.0 + 10.0 * c.k_j;  // 300-1300 K
    return rad.heat(0.8, Radiation::area(20.0 * c.r_c), T_local, T_i);
  });
}
BENCHMARK(BM_Heat_NusseltThesis);
BENCHMARK(BM_Heat_RanzMarshall);
BENCHMARK(BM_Heat_Gunn);
BENCHMARK(BM_Heat_Static);
BENCHMARK(BM_Heat_Collisional);
BENCHMARK(BM_Heat_CollisionTime);
BENCHMARK(BM_Heat_PfpClosedForm);
BENCHMARK(BM_Heat_PfpQuadrature);
BENCHMARK(BM_Heat_PfpClosedFormOre);
BENCHMARK(BM_Heat_PfpTableOre);
BENCHMARK(BM_Heat_PfpTableBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Heat_Radiation);

}  // namespace

BENCHMARK_MAIN();
