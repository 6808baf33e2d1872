// SPDX-License-Identifier: MIT
// Test 7: Newton's third law. A dense, polydisperse, random cluster of 512 spheres in a fully
// periodic box with the thesis's full law (damped Hertz, friction, rolling): the forces sum to
// zero to round-off at every step, and the total momentum is conserved.
#include <catch2/catch.hpp>

#include "impact.hpp"

using namespace burden_test;

namespace {
void check_cluster(int n, int threads, int steps) {
  Material mat = material(1e7, 2500, 0.8, 0.5);
  mat.rolling_friction = 1e-3;
  MaterialTable mt;
  mt.add(mat);
  const double R0 = 0.01, spacing = 2 * R0 * 0.98;
  const Settings s = cluster_settings(n, threads);
  Solver<ModelOf<contact::ThesisLaw>> sol(mt, Walls{}, s);
  Random rng(7);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 x{(i + 0.5) * spacing + rng.uniform(-1e-4, 1e-4), (j + 0.5) * spacing + rng.uniform(-1e-4, 1e-4),
                     (k + 0.5) * spacing + rng.uniform(-1e-4, 1e-4)};
        // the drift of 0.2 m/s along x gives a non-zero total momentum to keep
        sol.add_particle({x, R0 * rng.uniform(0.97, 1.03), 0,
                          {0.2 + 0.5 * rng.normal(), 0.5 * rng.normal(), 0.5 * rng.normal()},
                          {50 * rng.normal(), 50 * rng.normal(), 50 * rng.normal()}});
      }
  sol.prepare();
  const Vec3 p0 = sol.momentum();
  double p_scale = 0;  // sum of |m v|
  for (std::size_t i = 0; i < sol.size(); ++i) p_scale += sol.particles().mass[i] * norm(sol.particles().v[i]);
  double worst_f = 0, worst_p = 0;
  std::size_t min_contacts = SIZE_MAX;
  for (int step = 0; step < steps; ++step) {
    sol.step();
    const auto& p = sol.particles();
    Vec3 sum{};
    double abs_sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      sum += p.f[i];
      abs_sum += norm(p.f[i]);
    }
    worst_f = std::max(worst_f, norm(sum) / abs_sum);
    worst_p = std::max(worst_p, norm(sol.momentum() - p0) / p_scale);
    min_contacts = std::min(min_contacts, sol.contact_stats().contacts);
  }
  INFO(sol.size() << " particles, " << sol.threads() << " threads");
  INFO("worst |sum F| / sum |F| = " << worst_f << ", worst |P - P0| / sum |m v| = " << worst_p
                                    << ", fewest contacts " << min_contacts);
  CHECK(min_contacts > 2 * sol.size());  // dense: 2 contacts per particle or more, every step
  CHECK(worst_f < 1e-12);
  CHECK(worst_p < 1e-12);
  CHECK(norm(p0) > 0.1 * p_scale);
  WARN("momentum (" << sol.size() << " particles, " << sol.threads() << " threads): |sum F|/sum|F| <= " << worst_f << ", |dP|/sum|mv| <= " << worst_p << ", contacts >= " << min_contacts);
}
}  // namespace

TEST_CASE("ThesisLaw, periodic dense cluster: sum of forces zero, momentum conserved", "[contact][momentum]") {
  check_cluster(8, 1, 300);
}

// Above 2048 particles and with burden::openmp the pair loop runs threaded, each thread summing
// into its own buffers: the third law must hold there too.
TEST_CASE("ThesisLaw, periodic dense cluster, threaded pair loop", "[contact][momentum]") {
  check_cluster(13, 2, 60);
}
