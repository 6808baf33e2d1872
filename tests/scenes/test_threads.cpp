// SPDX-License-Identifier: MIT
// With burden::openmp: the threaded pair loop (engaged at >= 2048 particles) gives the serial
// positions to round-off, and is deterministic for a given thread count.
#include <catch2/catch.hpp>

#include "slot_bed.hpp"

#include <map>

using namespace slot_test;

namespace {
/// A dense bed of 3072 spheres: a jittered simple cubic lattice slightly compressed (overlaps of
/// about 0.1 % of d), random small velocities, collapsing under gravity in the 1.5 m slot.
SlotSolver dense_bed(int threads) {
  const auto g = slot(1.5, 2.0);
  SlotSolver s(thesis_materials(), g.walls(), slot_settings(g, threads));
  Random rng(11);
  const double a = 0.999 * kD;
  const int nx = 24, ny = 32, nz = 4;
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x{0.03 + kR + i * a + rng.uniform(-1e-5, 1e-5), kR + 0.001 + j * a + rng.uniform(-1e-5, 1e-5),
                     (k + 0.5) * g.depth / nz + rng.uniform(-1e-5, 1e-5)};
        s.add_particle({x, kR, 0, {0.05 * rng.normal(), 0.05 * rng.normal(), 0.05 * rng.normal()}});
      }
  return s;
}

std::map<std::uint64_t, Vec3> run(int threads, int steps, std::size_t* contacts = nullptr, int* used = nullptr) {
  SlotSolver s = dense_bed(threads);
  s.run(static_cast<std::uint64_t>(steps));
  std::map<std::uint64_t, Vec3> out;
  for (std::size_t i = 0; i < s.size(); ++i) out[s.particles().id[i]] = s.particles().x[i];
  if (contacts) *contacts = s.contact_stats().contacts;
  if (used) *used = s.threads();
  return out;
}
}  // namespace

TEST_CASE("threaded pair loop: 1 and 2 threads agree to round-off, 2 threads are deterministic", "[scenes][openmp]") {
#if defined(BURDEN_WITH_OPENMP)
  const int steps = 200;
  std::size_t contacts = 0;
  int used = 0;
  const auto serial = run(1, steps, &contacts);
  const auto two_a = run(2, steps, nullptr, &used);
  const auto two_b = run(2, steps);
  REQUIRE(serial.size() >= 3000);
  REQUIRE(used == 2);
  double worst = 0;
  bool identical = true;
  for (const auto& [id, x] : serial) {
    worst = std::max(worst, norm(two_a.at(id) - x) / norm(x));
    identical = identical && two_a.at(id) == two_b.at(id);
  }
  INFO(serial.size() << " particles, " << contacts << " contacts, worst relative difference " << worst);
  WARN("openmp: " << serial.size() << " particles, " << contacts << " contacts after " << steps
                  << " steps, 1 vs 2 threads worst |dx|/|x| " << worst << ", 2 vs 2 identical " << identical);
  CHECK(contacts > serial.size());  // a dense bed: coordination above 2 throughout the collapse
  CHECK(worst < 1e-10);
  CHECK(identical);
#else
  WARN("burden::openmp is not available: the threaded path is not built, nothing to compare");
  SUCCEED();
#endif
}
