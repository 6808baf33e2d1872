// SPDX-License-Identifier: MIT
// Test 2: damped impacts. The simulated restitution (rebound / approach normal speed) matches the
// pair's e for the damped Hertz law (particle-wall and particle-particle) and the linear
// spring-dashpot, at impact speeds over two decades; the c_n(e) inversion and its ODE are converged.
#include <catch2/catch.hpp>

#include <vector>

#include "impact.hpp"

using namespace burden_test;

namespace {
const std::vector<double> restitutions{0.1, 0.3, 0.5, 0.8, 0.95, 0.99};
const std::vector<double> speeds{0.1, 1.0, 10.0};

template <class LawT>
double simulated_restitution(const LawT& law, const Material& mat, double v, bool wall, double t_c,
                             double steps_per_contact) {
  MaterialTable mt;
  mt.add(mat);
  Solver<ModelOf<LawT>> s(mt, wall ? floor_wall() : Walls{}, quiet_settings(t_c / steps_per_contact), law);
  const double R = 0.03;
  if (wall) {
    s.add_particle({{0, R + 1e-5, 0}, R, 0, {0, -v, 0}});
    const ImpactMeasure r = run_impact(s, FloorOverlap{});
    return r.v0_out.y / v;
  }
  s.add_particle({{0, 0, 0}, R, 0, {0, 0, 0}});
  s.add_particle({{0.3 * 1e-5, 2 * R + 1e-5, 0.4 * 1e-5}, R, 0, {0, -v, 0}});  // slightly off axis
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
        // The dashpot force jumps at first touch (and the clamp cuts it at the end): velocity
        // Verlet is first order across that jump, so this law needs a finer step than Hertz.
        const double e_sim = simulated_restitution(law, mat, v, wall, t_c, 4000);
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
