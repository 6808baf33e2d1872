// SPDX-License-Identifier: MIT
// A small settled bed in the default run: 1500 spheres of 60 mm (Table 4.1, ThesisLaw, dt 7.5e-5)
// poured into a 1.0 m slot and settled to rest; the packing must look like a real random packing.
#include <catch2/catch.hpp>

#include "slot_bed.hpp"

using namespace slot_test;

namespace {
void check_bed(const BedReport& b, std::size_t n, double t_max) {
  INFO("settled at t = " << b.settle_time << " s, rest measure " << b.rest << ", top " << b.top << " m");
  INFO("core solid fraction " << b.solid_fraction << " (x " << b.core.lo.x << ".." << b.core.hi.x << ", y "
                              << b.core.lo.y << ".." << b.core.hi.y << ")");
  INFO("coordination " << b.coordination << ", max overlap " << b.max_overlap << " d, outside " << b.outside
                       << ", in troughs " << b.in_troughs);
  WARN("settled bed of " << n << ": t " << b.settle_time << " s, rest " << b.rest << ", top " << b.top
                         << " m, core solid fraction " << b.solid_fraction << ", coordination " << b.coordination
                         << ", max overlap " << b.max_overlap << " d, in troughs " << b.in_troughs);
  CHECK(b.rest < 1e-4);
  CHECK(b.settle_time <= t_max + 1e-9);
  // real random packings of monodisperse spheres: random loose ~0.55 to random close ~0.64
  CHECK(b.solid_fraction > 0.55);
  CHECK(b.solid_fraction < 0.64);
  CHECK(b.coordination > 4.0);
  CHECK(b.coordination < 7.0);
  CHECK(b.max_overlap < 0.10);
  CHECK(b.outside == 0);  // nothing below the floor except in the troughs, nothing in a wall
}
}  // namespace

TEST_CASE("a small slot bed (1500 spheres, 1.0 m) settles to a random packing", "[scenes][bed]") {
  const auto g = slot(1.0, 1.2);
  SlotSolver s = poured(g, 1500, 1);
  const BedReport b = settle_and_measure(s, g, 3.0);
  check_bed(b, 1500, 3.0);
  CHECK(b.core.hi.y - b.core.lo.y > 0.4);  // a core of some height
}
