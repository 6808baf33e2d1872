// SPDX-License-Identifier: MIT
// parallel/decomposition.hpp without MPI: slab ownership, bad cuts refused, and the balancer
// (balance_shift) moving cuts to even the counts of a skewed bed while keeping slabs a ghost
// depth thick.
#include <catch2/catch.hpp>

#include <burden/parallel/decomposition.hpp>

#include <vector>

using namespace burden;
using namespace burden::parallel;

namespace {
Box box_y(double lo, double hi) {
  Box b;
  b.lo = {0, lo, 0};
  b.hi = {1, hi, 1};
  return b;
}
}  // namespace

TEST_CASE("slabs: uniform cuts and the owner of a coordinate") {
  const Slabs s = Slabs::uniform(box_y(0.0, 4.0), 4);
  REQUIRE(s.ranks() == 4);
  CHECK(s.lo(0) == 0.0);
  CHECK(s.hi(3) == 4.0);
  CHECK(s.width(2) == Approx(1.0));
  CHECK(s.owner(0.5) == 0);
  CHECK(s.owner(1.0) == 1);  // a cut belongs to the slab above it
  CHECK(s.owner(3.99) == 3);
  CHECK(s.owner(-7.0) == 0);  // beyond a bounded end: the end slab
  CHECK(s.owner(9.0) == 3);
  CHECK(Slabs::uniform(box_y(0, 1), 1).owner(0.3) == 0);
}

TEST_CASE("slabs: thin slabs, cuts off the box and bad counts are refused") {
  const Box b = box_y(0.0, 1.0);
  CHECK_NOTHROW(Slabs::uniform(b, 4).validate(b, 0.25));
  CHECK_THROWS_AS(Slabs::uniform(b, 5).validate(b, 0.25), ParameterError);
  Slabs off{1, {0.0, 0.5, 0.9}};
  CHECK_THROWS_AS(off.validate(b, 0.1), ParameterError);
  CHECK_THROWS_AS(Slabs::uniform(b, 0), ParameterError);
  CHECK_THROWS_AS(Slabs::uniform(b, 2, 3), ParameterError);
}

TEST_CASE("balance_shift: a bed in the lowest fifth of the box gets cuts there") {
  const Box b = box_y(0.0, 1.0);
  const Slabs s = Slabs::uniform(b, 4);
  std::vector<double> hist(100, 0.0);
  for (int k = 0; k < 20; ++k) hist[static_cast<std::size_t>(k)] = 50.0;  // 1000 particles in y < 0.2
  hist[90] = 1.0;                                                        // and a stray one high up
  CHECK(imbalance(slab_counts(s, hist)) == Approx(4.0 * 1000.0 / 1001.0));
  const Slabs t = balance_shift(s, hist, 0.01);
  CHECK(t.cut.front() == 0.0);
  CHECK(t.cut.back() == 1.0);
  CHECK(t.cut[1] == Approx(0.05).margin(1e-3));
  CHECK(t.cut[2] == Approx(0.1).margin(1e-3));
  CHECK(t.cut[3] == Approx(0.15).margin(1e-3));
  CHECK(imbalance(slab_counts(t, hist)) < 1.01);
}

TEST_CASE("balance_shift: slabs stay at least min_width thick") {
  const Box b = box_y(0.0, 1.0);
  std::vector<double> hist(100, 0.0);
  hist[0] = 1000.0;  // everything at the floor
  const Slabs t = balance_shift(Slabs::uniform(b, 4), hist, 0.1);
  for (int r = 0; r < 4; ++r) CHECK(t.width(r) >= 0.1 - 1e-12);
  CHECK(t.cut[3] <= 0.3 + 1e-12);  // as low as the widths allow
  CHECK_THROWS_AS(balance_shift(Slabs::uniform(b, 4), hist, 0.3), ParameterError);  // 4 x 0.3 > 1
  CHECK_THROWS_AS(balance_shift(Slabs::uniform(b, 4), std::vector<double>{}, 0.1), ParameterError);
}

TEST_CASE("balance_shift: an even bed keeps its cuts, an empty one too") {
  const Box b = box_y(0.0, 2.0);
  const Slabs s = Slabs::uniform(b, 2);
  const Slabs t = balance_shift(s, std::vector<double>(64, 3.0), 0.1);
  CHECK(t.cut[1] == Approx(1.0));
  const Slabs u = balance_shift(s, std::vector<double>(64, 0.0), 0.1);
  CHECK(u.cut == s.cut);
}
