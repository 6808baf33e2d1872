// SPDX-License-Identifier: MIT
// Test 5: a sphere rolling without slip on a plane under ConstantRolling decelerates at
// a = (5/7) mu_r g / R (the torque mu_r m g against the rolling sphere's inertia m + I/R^2).
#include <catch2/catch.hpp>

#include <vector>

#include "impact.hpp"

using namespace burden_test;

namespace {
struct Fit {
  double slope, intercept;
};
Fit least_squares(const std::vector<double>& t, const std::vector<double>& v) {
  double st = 0, sv = 0, stt = 0, stv = 0;
  const double n = static_cast<double>(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    st += t[k]; sv += v[k]; stt += t[k] * t[k]; stv += t[k] * v[k];
  }
  const double slope = (n * stv - st * sv) / (n * stt - st * st);
  return {slope, (sv - slope * st) / n};
}
}  // namespace

TEST_CASE("ConstantRolling: rolling sphere decelerates at 5/7 mu_r g / R", "[contact][rolling]") {
  using L = contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::ConstantRolling>;
  const double R = 0.03, g = 9.81, v0 = 0.5;
  for (double mu_r : {1e-3, 3e-4}) {
    Material mat = material(1e8, 2500, 0.5, 0.5);
    mat.rolling_friction = mu_r;
    const double m = sphere_mass(mat, R);
    const double K = 4.0 / 3.0 * e_star(mat) * std::sqrt(R);
    const double d_eq = std::pow(m * g / K, 2.0 / 3.0);  // static Hertz overlap
    MaterialTable mt;
    mt.add(mat);
    Settings s = quiet_settings(2e-5);
    s.gravity = {0, -g, 0};
    s.design_impact_speed = 1.0;
    Solver<ModelOf<L>> sol(mt, floor_wall(), s);
    // rolling without slip along +x: w = -v / a about z, a the lever arm R - d/2
    const double a = R - 0.5 * d_eq;
    sol.add_particle({{0, R - d_eq, 0}, R, 0, {v0, 0, 0}, {0, 0, -v0 / a}});
    const double a_expect = 5.0 / 7.0 * mu_r * g / R;
    const double t_stop = v0 / a_expect;
    std::vector<double> ts, vs;
    double max_slip = 0;
    while (sol.time() < 0.9 * t_stop) {
      sol.step();
      const auto& p = sol.particles();
      const double arm = R - 0.5 * (R - p.x[0].y);
      if (sol.time() > 0.05 * t_stop) {
        ts.push_back(sol.time());
        vs.push_back(p.v[0].x);
        max_slip = std::max(max_slip, std::abs(p.v[0].x + arm * p.w[0].z));
      }
    }
    const Fit fit = least_squares(ts, vs);
    const double err = std::abs(-fit.slope / a_expect - 1);
    INFO("mu_r " << mu_r << ": deceleration " << -fit.slope << " vs " << a_expect << " (err " << 100 * err
                 << " %), max slip speed " << max_slip);
    CHECK(err < 0.01);
    CHECK(max_slip < 1e-3 * v0);  // it rolls, it does not slide
    CHECK(std::abs(fit.intercept - v0) < 0.01 * v0);
    // and it comes to rest near t_stop, without creeping on or chattering
    sol.run(static_cast<std::uint64_t>(0.2 * t_stop / s.dt));
    const double v_end = std::abs(sol.particles().v[0].x);
    INFO("speed at 1.1 t_stop " << v_end);
    CHECK(v_end < 1e-3 * v0);
    WARN("rolling (mu_r = " << mu_r << "): deceleration error " << 100 * err << " %");
  }
}
