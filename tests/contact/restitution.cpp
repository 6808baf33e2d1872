// SPDX-License-Identifier: MIT
// Test 2: damped impacts. The simulated restitution (rebound / approach normal speed) matches the
// pair's e for the damped Hertz law (particle-wall and particle-particle) and the linear
// spring-dashpot, at impact speeds over two decades; the c_n(e) inversion and its ODE are converged;
// the error falls as dt^2 whatever the phase of the step at first touch (it was first order in dt
// and phase-dependent before 2026-12-25: 4.6 % at e = 0.05 and 100 steps per contact).
#include <catch2/catch.hpp>

#include <cstdio>
#include <vector>

#include "impact.hpp"

using namespace burden_test;

namespace {
const std::vector<double> restitutions{0.1, 0.3, 0.5, 0.8, 0.95, 0.99};
const std::vector<double> speeds{0.1, 1.0, 10.0};

/// `phase` in [0, 1): where in a step the first touch falls (the start gap grows by phase v dt).
template <class LawT>
double simulated_restitution(const LawT& law, const Material& mat, double v, bool wall, double t_c,
                             double steps_per_contact, double phase = 0.0) {
  MaterialTable mt;
  mt.add(mat);
  const double dt = t_c / steps_per_contact;
  Settings st = quiet_settings(dt);
  st.design_impact_speed = std::max(v, 1.0);
  Solver<ModelOf<LawT>> s(mt, wall ? floor_wall() : Walls{}, st, law);
  const double R = 0.03, gap = 1e-5 + phase * v * dt;
  if (wall) {
    s.add_particle({{0, R + gap, 0}, R, 0, {0, -v, 0}});
    const ImpactMeasure r = run_impact(s, FloorOverlap{});
    return r.v0_out.y / v;
  }
  s.add_particle({{0, 0, 0}, R, 0, {0, 0, 0}});
  s.add_particle({{0.3 * 1e-5, 2 * R + gap, 0.4 * 1e-5}, R, 0, {0, -v, 0}});  // slightly off axis
  const ImpactMeasure r = run_impact(s, PairOverlap{});
  const auto& p = s.particles();
  const std::size_t a = slot_of(p, 0), b = slot_of(p, 1);
  const Vec3 n = (1.0 / norm(p.x[b] - p.x[a])) * (p.x[b] - p.x[a]);
  return dot(r.v1_out - r.v0_out, n) / v;
}

/// RK4 on the dimensionless clamped Hertz impact x'' = -max(0, x^1.5 + beta x^0.25 x'), x(0) = 0,
/// x'(0) = 1, at step h; returns the exit speed (written independently of restitution.hpp).
double reference_hertz_restitution(double c_n, double h) {
  const double beta = std::sqrt(4.5) * c_n;
  auto acc = [beta](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -std::max(0.0, std::pow(xp, 1.5) + beta * std::pow(xp, 0.25) * v);
  };
  double x = 0, v = 1;
  for (;;) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (vn < 0 && acc(xn, vn) == 0.0) return -vn;  // force off: free flight from here on
    if (xn <= 0) return -(v + (vn - v) * (x / (x - xn)));
    x = xn;
    v = vn;
  }
}
}  // namespace

TEST_CASE("Damped Hertz: simulated restitution equals e (wall and pair, 0.1 to 10 m/s)", "[contact][restitution]") {
  const contact::Law<contact::HertzDamped> law;
  double worst = 0;
  for (bool wall : {true, false})
    for (double e : restitutions)
      for (double v : speeds) {
        const Material mat = material(1e8, 2500, e);
        const double m = sphere_mass(mat, 0.03);
        const HertzAnalytic h(e_star(mat), wall ? 0.03 : 0.015, wall ? m : m / 2, v);
        const double e_sim = simulated_restitution(law, mat, v, wall, h.duration, 1000);
        const double err = std::abs(e_sim / e - 1);
        worst = std::max(worst, err);
        INFO((wall ? "wall" : "pair") << " e = " << e << ", v = " << v << ": simulated " << e_sim);
        CHECK(err < 0.01);
      }
  WARN("damped Hertz: worst restitution error " << 100 * worst << " %");
}

TEST_CASE("Linear spring-dashpot: simulated restitution equals e", "[contact][restitution]") {
  contact::Law<contact::LinearSpringDashpot> law;
  law.normal.stiffness = 2e6;
  double worst = 0;
  for (bool wall : {true, false})
    for (double e : restitutions)
      for (double v : speeds) {
        const Material mat = material(1e8, 2500, e);
        const double m = sphere_mass(mat, 0.03);
        const double t_c = std::numbers::pi / std::sqrt(law.normal.stiffness / (wall ? m : m / 2));
        const double e_sim = simulated_restitution(law, mat, v, wall, t_c, 200);
        const double err = std::abs(e_sim / e - 1);
        worst = std::max(worst, err);
        INFO((wall ? "wall" : "pair") << " e = " << e << ", v = " << v << ": simulated " << e_sim);
        CHECK(err < 0.01);
      }
  WARN("linear spring-dashpot: worst restitution error " << 100 * worst << " %");
}

TEST_CASE("c_n(e) inverts e(c_n), and its ODE step is converged", "[contact][restitution]") {
  for (double e : {0.05, 0.1, 0.3, 0.5, 0.8, 0.95, 0.99, 1.0}) {
    const double c = contact::hertz_damping_from_restitution(e);
    INFO("e = " << e << ", c_n = " << c);
    CHECK(std::abs(contact::hertz_restitution_from_damping(c) - e) < 1e-6);
    const double z = contact::linear_damping_ratio_from_restitution(e);
    CHECK(std::abs(contact::linear_restitution_from_damping_ratio(z) - e) < 1e-6);
    // the library's RK4 (h = 2e-4) against an independent integration at h / 4
    const double e_ref = reference_hertz_restitution(c, 5e-5);
    INFO("reference (h = 5e-5): " << e_ref);
    CHECK(std::abs(e_ref - e) < 1e-5);
  }
  // e decreases with c_n, and c_n = 0 is elastic
  CHECK(contact::hertz_restitution_from_damping(0.0) == Approx(1.0).epsilon(1e-6));
  CHECK(contact::hertz_restitution_from_damping(0.2) > contact::hertz_restitution_from_damping(0.4));
  // the clamp needs more damping than the unclamped closed form of the linear law
  const double e = 0.5, l = std::log(e);
  CHECK(contact::linear_damping_ratio_from_restitution(e) > -l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi));
}

namespace {
/// The worst restitution error over 8 phases of the step at first touch, at n steps per contact.
template <class LawT, class Tc>
double worst_over_phases(const LawT& law, double e, bool wall, double n, Tc contact_time) {
  const Material mat = material(1e8, 2500, e);
  const double m = sphere_mass(mat, 0.03), t_c = contact_time(wall ? m : m / 2, wall);
  double worst = 0;
  for (int k = 0; k < 8; ++k)
    worst = std::max(worst, std::abs(simulated_restitution(law, mat, 1.0, wall, t_c, n, k / 8.0) / e - 1));
  return worst;
}
}  // namespace

TEST_CASE("Damped impacts: second order in dt whatever the step's phase at first touch", "[contact][restitution]") {
  // The normal damping reads the normal velocity at the step's end, and a contact's first step
  // books its impulse from the estimated moment of touch (contact::onset_factor). Both laws whose
  // dashpot starts rough: damped Hertz (~ d^(1/4)) and the linear dashpot (a jump).
  const contact::Law<contact::HertzDamped> hertz;
  contact::Law<contact::LinearSpringDashpot> linear;
  linear.normal.stiffness = 2e6;
  auto hertz_time = [](double m_eff, bool wall) {
    const Material mat = material(1e8, 2500, 0.5);
    return HertzAnalytic(e_star(mat), wall ? 0.03 : 0.015, m_eff, 1.0).duration;
  };
  auto linear_time = [&](double m_eff, bool) { return std::numbers::pi / std::sqrt(linear.normal.stiffness / m_eff); };
  for (bool wall : {true, false})
    for (double e : {0.05, 0.1, 0.3, 0.5, 0.8, 0.95}) {
      const double h100 = worst_over_phases(hertz, e, wall, 100, hertz_time);
      const double h200 = worst_over_phases(hertz, e, wall, 200, hertz_time);
      const double l100 = worst_over_phases(linear, e, wall, 100, linear_time);
      const double l200 = worst_over_phases(linear, e, wall, 200, linear_time);
      INFO((wall ? "wall" : "pair") << " e = " << e << ": Hertz worst " << 100 * h100 << " % at 100 steps, "
                                    << 100 * h200 << " % at 200; linear " << 100 * l100 << " %, " << 100 * l200 << " %");
      CHECK(h100 < 2.5e-3);  // first order it was 4.6 % at e = 0.05
      CHECK(l100 < 2.5e-3);
      if (e <= 0.5) {  // above, the errors near round-off and phase noise make the ratio meaningless
        CHECK(h100 / h200 > 2.8);  // halving dt: 4 for second order, 2 for first
        CHECK(l100 / l200 > 2.8);
      }
    }
}

TEST_CASE("Table: restitution error against steps per contact, worst over the phase of first touch",
          "[.restitution_table]") {
  // docs/accuracy.md, "Restitution against the time step": test_contact "[.restitution_table]"
  const contact::Law<contact::HertzDamped> hertz;
  auto hertz_time = [](double m_eff, bool wall) {
    const Material mat = material(1e8, 2500, 0.5);
    return HertzAnalytic(e_star(mat), wall ? 0.03 : 0.015, m_eff, 1.0).duration;
  };
  std::printf("damped Hertz, sphere on a wall at 1 m/s: worst |e_sim/e - 1| over 8 phases, %%\n");
  std::printf("e     ");
  for (double n : {25, 50, 100, 200, 400, 800}) std::printf("%10.0f", n);
  std::printf("\n");
  for (double e : {0.05, 0.1, 0.3, 0.5, 0.8, 0.95}) {
    std::printf("%.2f  ", e);
    for (double n : {25, 50, 100, 200, 400, 800}) std::printf("%10.4f", 100 * worst_over_phases(hertz, e, true, n, hertz_time));
    std::printf("\n");
  }
}
