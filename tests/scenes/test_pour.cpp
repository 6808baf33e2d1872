// SPDX-License-Identifier: MIT
// PourFill: no overlaps, inside the slot, reproducible from the seed, refuses what does not fit.
#include <catch2/catch.hpp>

#include "slot_bed.hpp"

using namespace slot_test;

namespace {
struct Cloud {
  std::vector<Vec3> x, v;
  double top = 0;
};
Cloud pour(const scenes::SlotGeometry& g, std::size_t n, std::uint64_t seed) {
  Cloud c;
  scenes::PourFill f;
  f.seed = seed;
  c.top = f.fill(g, n, [](std::size_t) { return kR; }, [&](Vec3 x, Vec3 v, std::size_t k) {
    REQUIRE(k == c.x.size());
    c.x.push_back(x);
    c.v.push_back(v);
  });
  return c;
}
}  // namespace

TEST_CASE("PourFill places no overlapping spheres, all inside the slot", "[scenes][pour]") {
  const auto g = slot(1.0, 1.2);
  const std::size_t n = 1500;
  const Cloud c = pour(g, n, 1);
  REQUIRE(c.x.size() == n);
  // every pair, brute force, nearest image along the periodic depth
  const Box box = g.box();
  double min_gap = INFINITY;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) min_gap = std::min(min_gap, norm(box.separation(c.x[i], c.x[j])) - 2 * kR);
  double ymax = 0;
  for (const auto& x : c.x) {
    const auto [xl, xr] = g.walls_at(x.y);
    CHECK(x.x - kR >= xl);
    CHECK(x.x + kR <= xr);
    CHECK(x.y - kR >= 0.0);  // above the floor (floor_clearance 0.1 m)
    CHECK(x.y + kR <= g.top());
    CHECK(x.z >= 0.0);
    CHECK(x.z < g.depth);
    ymax = std::max(ymax, x.y + kR);
  }
  INFO("closest pair gap " << min_gap << " m, cloud top " << c.top << " m");
  CHECK(min_gap >= 0.0);
  CHECK(c.top == Approx(ymax).epsilon(1e-12));
  // the loose cloud: solid fraction 0.3 of the layers it fills
  const double cloud_phi = n * 4.18879020478639 * kR * kR * kR / (g.width * (c.top - 0.1) * g.depth);
  WARN("PourFill 1500 spheres: closest gap " << min_gap * 1e3 << " mm, cloud top " << c.top << " m, mean solid fraction " << cloud_phi);
  CHECK(cloud_phi == Approx(0.3).margin(0.03));
}

TEST_CASE("PourFill is reproducible from its seed", "[scenes][pour]") {
  const auto g = slot(1.0, 1.2);
  const Cloud a = pour(g, 800, 7), b = pour(g, 800, 7), c = pour(g, 800, 8);
  REQUIRE(a.x.size() == b.x.size());
  bool same = true, differs = false;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    same = same && a.x[i] == b.x[i] && a.v[i] == b.v[i];
    differs = differs || !(a.x[i] == c.x[i]);
  }
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("PourFill throws ParameterError when the count does not fit", "[scenes][pour]") {
  auto g = slot(1.0, 1.2);
  CHECK_THROWS_AS(pour(g, 8000, 1), ParameterError);
  g.headroom = 0.0;
  CHECK_THROWS_AS(pour(g, 1500, 1), ParameterError);
  CHECK_NOTHROW(pour(slot(1.0, 1.2), 1500, 1));
}
