// SPDX-License-Identifier: MIT
// The thesis's bed: 25,000 spheres of 60 mm in the full 3.0 m x 6.6 m slot (bench/bed_cache.hpp's
// geometry), poured and settled; label "long" (10+ minutes).
#include <catch2/catch.hpp>

#include "slot_bed.hpp"

using namespace slot_test;

TEST_CASE("the full slot bed (25,000 spheres, 3.0 m x 6.6 m) settles to a random packing", "[scenes][bed][long]") {
  const auto g = slot(3.0, 6.6);
  SlotSolver s = poured(g, 25000, 1);
  const double t_max = 5.0;
  const BedReport b = settle_and_measure(s, g, t_max);
  INFO("settled at t = " << b.settle_time << " s, rest measure " << b.rest << ", top " << b.top << " m");
  INFO("core solid fraction " << b.solid_fraction << ", coordination " << b.coordination << ", max overlap "
                              << b.max_overlap << " d, outside " << b.outside << ", in troughs " << b.in_troughs);
  WARN("settled bed of 25000: t " << b.settle_time << " s, rest " << b.rest << ", top " << b.top
                                  << " m, core solid fraction " << b.solid_fraction << ", coordination "
                                  << b.coordination << ", max overlap " << b.max_overlap << " d");
  CHECK(b.rest < 1e-4);
  CHECK(b.solid_fraction > 0.55);
  CHECK(b.solid_fraction < 0.64);
  CHECK(b.coordination > 4.0);
  CHECK(b.coordination < 7.0);
  CHECK(b.max_overlap < 0.10);
  CHECK(b.outside == 0);
}
