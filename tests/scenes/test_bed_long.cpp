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
  // The thesis's spheres are soft (E = 1e7 Pa) for a bed this tall: at the bottom the pressure
  // is about rho_b g h = 0.6 x 2500 x 9.81 x 5.7 = 84 kPa, a mean contact force of p d^2 / 1.5 =
  // 200 N and, by Hertz, a mean overlap (F / (4/3 E* sqrt(R*)))^(2/3) = 3.7 mm = 6 % of d; the
  // strongest force chains carry about three times the mean, 13-18 % of d. Compressed spheres
  // fill more than rigid ones: a linear strain eps = mean overlap / d raises the solid fraction
  // by a volume strain of about 3 eps. So the rigid random-packing bounds (0.55 loose, 0.64
  // close) are checked after that correction, region by region. Measured (2026-12-14): core 0.682,
  // max overlap 0.176 d; the bed's top 1.2 m 0.640.
  const auto& p = s.particles();
  auto check_region = [&](const char* what, const analysis::Region& r) {
    double sum = 0;
    std::size_t count = 0;
    s.for_each_contact([&](std::size_t i, std::size_t j, const contact::Geometry& geo, const auto&) {
      const Vec3 x = p.x[i];
      if (j < p.size() && x.x > r.lo.x && x.x < r.hi.x && x.y > r.lo.y && x.y < r.hi.y) {
        sum += geo.overlap / kD;
        ++count;
      }
    });
    const double eps = count ? sum / static_cast<double>(count) : 0.0;
    const double phi = analysis::solid_fraction(p, s.settings().box, r, kD / 20);
    const double phi_rigid = phi / (1.0 + 3.0 * eps);
    WARN(what << ": solid fraction " << phi << ", mean overlap " << eps << " d, rigid-equivalent " << phi_rigid);
    CHECK(phi_rigid > 0.55);
    CHECK(phi_rigid < 0.645);
  };
  check_region("core", b.core);
  check_region("upper third", {{4 * kD, 2.0 / 3.0 * b.top, 0.0}, {g.width - 4 * kD, b.top - 4 * kD, g.depth}});
  CHECK(b.coordination > 4.0);
  CHECK(b.coordination < 7.5);
  CHECK(b.max_overlap < 0.25);  // see the Hertz estimate above
  CHECK(b.outside == 0);
}
