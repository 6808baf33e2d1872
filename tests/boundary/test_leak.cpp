// SPDX-License-Identifier: MIT
// Nothing leaks through the slot's walls: a small slot of 600 spheres discharged by the screws
// and charged again on top for a few simulated seconds.
#include <catch2/catch.hpp>

#include "../scenes/slot_bed.hpp"

using namespace slot_test;

TEST_CASE("no particle leaks through the slot's walls during discharge and recycling", "[boundary][slot][leak]") {
  const auto g = slot(0.8, 0.8);
  SlotSolver s = poured(g, 600, 5);
  scenes::ScrewDischarge screws(g, 20.0);  // kg/s, both screws
  scenes::TopCharger charger(g, 6);
  const auto steps = static_cast<std::uint64_t>(4.0 / kDt);
  std::size_t leaks = 0, checks = 0;
  double lowest = INFINITY;
  for (std::uint64_t k = 0; k < steps; ++k) {
    s.step();
    if (s.time() > 1.0) charger.apply(s, screws.apply(s), [](std::uint64_t, const scenes::Removed&) {});
    if (k % 50 == 0) {
      const auto& p = s.particles();
      for (std::size_t i = 0; i < p.size(); ++i) {
        ++checks;
        // the centre at least R/2 inside the wall-bounded region: no wall overlap above R/2
        if (!inside_slot(g, p.x[i], 0.5 * kR)) {
          if (leaks < 5) UNSCOPED_INFO("outside: id " << p.id[i] << " at (" << p.x[i].x << ", " << p.x[i].y << ") t " << s.time());
          ++leaks;
        }
        lowest = std::min(lowest, p.x[i].y);
      }
    }
  }
  WARN("leak test: " << screws.discharged_count() << " spheres recycled in " << s.time() - 1.0 << " s, "
                     << checks << " position checks, " << leaks << " outside, lowest centre y " << lowest << " m");
  CHECK(leaks == 0);
  CHECK(s.size() == 600);
  CHECK(screws.discharged_count() > 100);
  CHECK(lowest >= -g.trough_depth + 0.5 * kR);
}
