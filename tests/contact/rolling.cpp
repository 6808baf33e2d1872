// SPDX-License-Identifier: MIT
// Test 5: a sphere rolling without slip on a plane under ConstantRolling decelerates at
// a = (5/7) mu_r g / R (the torque mu_r m g against the rolling sphere's inertia m + I/R^2).
// EpsdRolling: its spring and limit against the formula, its free oscillation against the
// damped oscillator's period and decrement; both laws on an incline: a sphere holds still below
// tan(theta) = mu_r / R and rolls away above it at (5/7) g (sin theta - mu_r / R cos theta).
#include <catch2/catch.hpp>

#include <numbers>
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

TEST_CASE("EpsdRolling: the spring torque grows as k_r theta, then holds at mu_r |f_en|", "[contact][rolling]") {
  const contact::EpsdRolling law;
  MaterialPair mp;
  mp.rolling = 2e-3;
  const auto pr = law.pair(mp);
  const double F = 50.0, delta = 1e-4, I = 1e-4, w = 0.3, dt = 1e-5;
  contact::Geometry g{};
  g.overlap = delta;
  g.n = {0, 1, 0};
  g.inv_inertia = 1.0 / I;
  g.w_rel = {0, 0, w};
  g.dt = dt;
  const contact::NormalForce nf{F, F, std::sqrt(0.03 * delta)};
  const double k_r = 2.25 * mp.rolling * mp.rolling * F / delta, m_max = mp.rolling * F;
  const double c_r = 0.3 * 2.0 * std::sqrt(3.5 * I * k_r);  // I_r = 3.5 I: a sphere about its contact point
  contact::RollingSpringHistory h{};
  const auto n_elastic = static_cast<int>(m_max / (k_r * w * dt));  // steps before the limit
  REQUIRE(n_elastic > 100);
  for (int k = 1; k <= n_elastic; ++k) {
    const Vec3 t = law(pr, g, nf, h);
    if (k == 1 || k == n_elastic) {
      INFO("step " << k);
      CHECK(h.torque.z == Approx(-k_r * w * dt * k).epsilon(1e-12));
      CHECK(t.z == Approx(-k_r * w * dt * k - c_r * w).epsilon(1e-12));  // the dashpot while elastic
      CHECK(t.x == 0.0);
      CHECK(t.y == 0.0);
    }
  }
  for (int k = 0; k < 10; ++k) {
    const Vec3 t = law(pr, g, nf, h);
    CHECK(t.z == Approx(-m_max).epsilon(1e-12));  // mobilised: the limit, no dashpot
  }
  // rolling back unloads the spring at once (elastic again), with the dashpot against the new spin
  g.w_rel = {0, 0, -w};
  const Vec3 back = law(pr, g, nf, h);
  CHECK(h.torque.z == Approx(-m_max + k_r * w * dt).epsilon(1e-12));
  CHECK(back.z == Approx(-m_max + k_r * w * dt + c_r * w).epsilon(1e-12));

  SECTION("twist about the normal is left free") {
    contact::RollingSpringHistory h2{};
    g.w_rel = {0, 5.0, 0};
    const Vec3 t = law(pr, g, nf, h2);
    CHECK(norm(t) == 0.0);
    CHECK(norm(h2.torque) == 0.0);
  }
  SECTION("the stored torque turns with the contact plane, keeping its size") {
    const double m0 = norm(h.torque);
    const double a = 0.01;  // the normal tilts by 10 mrad
    g.n = {std::sin(a), std::cos(a), 0};
    g.w_rel = {};
    law(pr, g, nf, h);
    CHECK(dot(h.torque, g.n) == Approx(0.0).margin(1e-15 * m0));
    CHECK(norm(h.torque) == Approx(m0).epsilon(1e-12));
  }
  SECTION("a spring stiffer than the step resolves is softened to w_r dt = 0.5") {
    contact::RollingSpringHistory h3{};
    g.dt = 1e-2;  // k_r dt^2 / I_r = 2.25 * 4e-6 * 5e5 * 1e-4 / 1e-4 = 4.5 > 0.25
    g.w_rel = {0, 0, 1e-3};
    law(pr, g, nf, h3);
    CHECK(h3.torque.z == Approx(-0.25 * I / (g.dt * g.dt) * g.dt * 1e-3).epsilon(1e-12));
  }
  SECTION("a contact without rolling friction, or not touching, stores nothing") {
    MaterialPair none;
    contact::RollingSpringHistory h4{{1, 2, 3}};
    CHECK(norm(law(law.pair(none), g, nf, h4)) == 0.0);
    CHECK(norm(h4.torque) == 0.0);
  }
  SECTION("bad parameters name themselves") {
    contact::EpsdRolling bad;
    bad.damping_ratio = 1.5;
    CHECK_THROWS_WITH(bad.pair(mp), Catch::Contains("EpsdRolling.damping_ratio"));
    bad = {};
    bad.stiffness_factor = 0;
    CHECK_THROWS_WITH(bad.pair(mp), Catch::Contains("EpsdRolling.stiffness_factor"));
  }
}

TEST_CASE("EpsdRolling: a rotor on the rolling spring rings at sqrt(k_r / I), decaying at eta_r", "[contact][rolling]") {
  // One body of inertia I against a fixed partner: I dw/dt = M(w), integrated as the solver does
  // (kick then drift); small spin, so the spring stays below its limit. The law takes I_r = 3.5 /
  // inv_inertia (a sphere about its contact point): inv_inertia = 3.5 / I makes I_r the rotor's I.
  MaterialPair mp;
  mp.rolling = 2e-3;
  const double F = 50.0, delta = 1e-4, I = 1e-4;
  const double k_r = 2.25 * mp.rolling * mp.rolling * F / delta;
  const double period = 2 * std::numbers::pi * std::sqrt(I / k_r);
  const double dt = period / 2000;
  for (double eta : {0.0, 0.1, 0.3}) {
    contact::EpsdRolling law;
    law.damping_ratio = eta;
    const auto pr = law.pair(mp);
    contact::Geometry g{};
    g.overlap = delta;
    g.n = {0, 1, 0};
    g.inv_inertia = 3.5 / I;
    g.dt = dt;
    const contact::NormalForce nf{F, F, 0.0};
    contact::RollingSpringHistory h{};
    double w = 1e-3 * mp.rolling * F / std::sqrt(I * k_r);  // amplitude 0.1 % of the limit's angle
    // the angle as the spring sees it (its own sum of w dt: the body's, summed after each kick, runs
    // one step's w dt apart, which against a decaying amplitude would bias the later periods)
    std::vector<double> t_up, peaks;  // upward zero crossings of that angle, and its maxima
    double theta_prev = 0, w_prev = w;
    for (int k = 0; k < 2000 * 3; ++k) {  // three periods: at eta 0.3 the ringing is down to e^-6
      g.w_rel = {0, 0, w};
      w += dt * law(pr, g, nf, h).z / I;
      const double theta = -h.torque.z / k_r;
      if (theta_prev < 0 && theta >= 0) t_up.push_back((k + 1 - theta / (theta - theta_prev)) * dt);
      if (w_prev > 0 && w <= 0) peaks.push_back(theta);
      theta_prev = theta;
      w_prev = w;
    }
    REQUIRE(t_up.size() >= 2);
    REQUIRE(peaks.size() >= 2);
    const double damped = period / std::sqrt(1 - eta * eta);
    const double measured = (t_up.back() - t_up.front()) / double(t_up.size() - 1);
    INFO("eta " << eta << ": period " << measured << " against " << damped);
    CHECK(measured == Approx(damped).epsilon(1e-3));
    const double decrement = std::log(peaks[0] / peaks[1]);
    const double expected = 2 * std::numbers::pi * eta / std::sqrt(1 - eta * eta);
    INFO("log decrement " << decrement << " against " << expected);
    CHECK(decrement == Approx(expected).margin(1e-3 + 1e-3 * expected));
  }
}

namespace {
/// A sphere at rest on the floor y = 0 with gravity tilted by theta towards +x (an incline):
/// its centre's x speed at `t_end` s, its travel over the last quarter, and the slope of its x
/// speed against time over the second half.
template <class Rolling>
struct Incline {
  double v_end = 0, travel_late = 0, accel = 0;
  Incline(double tan_theta, double mu_r, double t_end) {
    using L = contact::Law<contact::HertzDamped, contact::ThesisTangential, Rolling>;
    const double R = 0.03, g = 9.81, theta = std::atan(tan_theta);
    Material mat = material(1e8, 2500, 0.5, 0.5);
    mat.rolling_friction = mu_r;
    const double m = sphere_mass(mat, R);
    const double K = 4.0 / 3.0 * e_star(mat) * std::sqrt(R);
    const double d_eq = std::pow(m * g * std::cos(theta) / K, 2.0 / 3.0);
    MaterialTable mt;
    mt.add(mat);
    Settings s = quiet_settings(2e-5);
    s.box.lo = {-5, -1, -1};
    s.box.hi = {5, 1, 1};
    s.gravity = {g * std::sin(theta), -g * std::cos(theta), 0};
    s.design_impact_speed = 1.0;
    Solver<ModelOf<L>> sol(mt, floor_wall(), s);
    sol.add_particle({{0, R - d_eq, 0}, R, 0, {}, {}});
    std::vector<double> ts, vs;
    double x_late = 0;
    while (sol.time() < t_end) {
      sol.step();
      if (x_late == 0 && sol.time() >= 0.75 * t_end) x_late = sol.particles().x[0].x;
      if (sol.time() > 0.5 * t_end) {
        ts.push_back(sol.time());
        vs.push_back(sol.particles().v[0].x);
      }
    }
    v_end = sol.particles().v[0].x;
    travel_late = sol.particles().x[0].x - x_late;
    accel = least_squares(ts, vs).slope;
  }
};
}  // namespace

TEST_CASE("Rolling laws on an incline below tan(theta) = mu_r / R: EpsdRolling holds, ConstantRolling creeps", "[contact][rolling]") {
  const double R = 0.03, g = 9.81, mu_r = 1e-3, tan_theta = 0.7 * mu_r / R, dt = 2e-5;
  // the spring rings at sqrt(k_r / 1.4 m R^2), period 0.29 s here; 2 s damps it by e^-13
  const Incline<contact::EpsdRolling> held(tan_theta, mu_r, 2.0);
  INFO("epsd_rolling: speed " << held.v_end << " m/s, travel over the last 0.5 s " << held.travel_late << " m");
  CHECK(std::abs(held.v_end) < 1e-7);
  CHECK(std::abs(held.travel_late) < 1e-7);  // the braked law creeps 17 times that in 0.15 s
  // the constant torque stops the spin each step and the load starts it again: w = T dt / I with
  // T = m g sin(theta) R (the friction force's torque), so v = w R = 2.5 g sin(theta) dt
  const Incline<contact::ConstantRolling> braked(tan_theta, mu_r, 0.6);
  const double creep = 2.5 * g * std::sin(std::atan(tan_theta)) * dt;
  INFO("constant_rolling: speed " << braked.v_end << " m/s against " << creep);
  CHECK(braked.v_end == Approx(creep).epsilon(0.01));
  CHECK(braked.travel_late == Approx(creep * 0.15).epsilon(0.02));
  WARN("on an incline at 0.7 of the rolling limit, dt 2e-5 s: constant_rolling creeps at " << braked.v_end
                                                                                          << " m/s, epsd_rolling "
                                                                                          << held.v_end);
}

TEMPLATE_TEST_CASE("Rolling laws on an incline above tan(theta) = mu_r / R roll at 5/7 g (sin theta - mu_r / R cos theta)",
                   "[contact][rolling]", contact::ConstantRolling, contact::EpsdRolling) {
  const double R = 0.03, g = 9.81, mu_r = 1e-3;
  const double tan_theta = 2.0 * mu_r / R, theta = std::atan(tan_theta);
  const Incline<TestType> run(tan_theta, mu_r, 0.6);
  const double expect = 5.0 / 7.0 * g * (std::sin(theta) - mu_r / R * std::cos(theta));
  INFO(TestType::name << ": acceleration " << run.accel << " against " << expect);
  CHECK(run.accel == Approx(expect).epsilon(0.02));
}
