// SPDX-License-Identifier: MIT
// Test 6: SimplifiedJKR. Without gravity a sphere touching a wall (or another sphere) is pulled in
// until the Hertz repulsion balances the cohesion: 4/3 E* sqrt(R*) d^1.5 = k_c pi R* d, i.e.
// d_eq = (3 pi k_c sqrt(R*) / (4 E*))^2.
#include <catch2/catch.hpp>

#include "impact.hpp"

using namespace burden_test;

TEST_CASE("SimplifiedJKR: equilibrium overlap without gravity (wall and pair)", "[contact][cohesion]") {
  using L = contact::Law<contact::HertzDamped, contact::NoTangential, contact::NoRolling, contact::SimplifiedJKR>;
  const double R = 0.03;
  for (bool wall : {true, false})
    for (double k_c : {3e4, 1.5e5}) {
      Material mat = material(1e7, 2500, 0.3);
      mat.cohesion_energy_density = k_c;
      const double Es = e_star(mat), r_eff = wall ? R : R / 2;
      const double d_eq = std::pow(3.0 * std::numbers::pi * k_c * std::sqrt(r_eff) / (4.0 * Es), 2.0);
      const double m = sphere_mass(mat, R);
      const HertzAnalytic h(Es, r_eff, wall ? m : m / 2, 0.1);
      MaterialTable mt;
      mt.add(mat);
      Solver<ModelOf<L>> sol(mt, wall ? floor_wall() : Walls{}, quiet_settings(h.duration / 200));
      // start just touching (overlap d_eq / 4), at rest: cohesion wins and pulls the bodies in
      if (wall) {
        sol.add_particle({{0, R - 0.25 * d_eq, 0}, R, 0});
      } else {
        sol.add_particle({{0, 0, 0}, R, 0});
        sol.add_particle({{0, 2 * R - 0.25 * d_eq, 0}, R, 0});
      }
      auto overlap = [&] { return wall ? FloorOverlap{}(sol) : PairOverlap{}(sol); };
      double d_max = 0;
      for (int k = 0; k < 40000; ++k) {
        sol.step();
        d_max = std::max(d_max, overlap());
      }
      const double d = overlap();
      const double err = std::abs(d / d_eq - 1);
      double v_max = 0;
      for (const Vec3& v : sol.particles().v) v_max = std::max(v_max, norm(v));
      INFO((wall ? "wall" : "pair") << ", k_c " << k_c << ": overlap " << d << " vs " << d_eq << " (err " << 100 * err
                                    << " %), peak " << d_max << ", residual speed " << v_max);
      CHECK(d_max < 2 * d_eq);  // pulled in from d_eq / 4 (the error check below), without runaway
      CHECK(err < 0.01);
      CHECK(v_max < 1e-6);
      WARN("SJKR " << (wall ? "wall" : "pair") << " k_c " << k_c << ": equilibrium overlap error " << 100 * err
                   << " % (d_eq / R = " << d_eq / R << ")");
    }
}
