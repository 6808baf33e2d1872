// SPDX-License-Identifier: MIT
// Test: the contact point divides the overlap by the two surfaces' compliances (Hertz: each
// surface yields in proportion to (1 - nu^2)/E), so a stiff sphere on a soft plane or against a
// soft sphere turns about a lever arm of nearly its whole radius. Before 2026-12-25 the arm was
// R - delta/2 whatever the stiffnesses, and these tests failed: the arm by 2.5 % of R at a 5 %
// overlap, the spin after a sliding impact by about 2 %.
#include <catch2/catch.hpp>

#include "impact.hpp"

using namespace burden_test;

namespace {
using Friction = contact::Law<contact::HertzDamped, contact::ThesisTangential>;  // no rolling torque

/// The part of the overlap in the surface of a body of modulus Ea against one of Eb (same nu).
double share(double Ea, double Eb) { return (1.0 / Ea) / (1.0 / Ea + 1.0 / Eb); }

/// |torque| / |tangential force| on slot i: the lever arm the solver used.
template <class S>
double arm_of(const S& s, std::size_t i, const Vec3& n) {
  const auto& p = s.particles();
  const Vec3 ft = p.f[i] - dot(p.f[i], n) * n;
  REQUIRE(norm(ft) > 0.0);
  return norm(p.torque[i]) / norm(ft);
}

Settings overlapped_settings() {
  Settings st = quiet_settings(1e-6);
  st.max_initial_overlap = 0.2;
  return st;
}
}  // namespace

TEST_CASE("Contact point: a sphere on a plane turns about R - share * delta", "[contact][contact_point]") {
  const double R = 0.03, delta = 0.05 * R;
  for (const auto& [Ep, Ew] : {std::pair{1e10, 1e7}, std::pair{1e7, 1e10}, std::pair{1e8, 1e8}}) {
    MaterialTable mt;
    mt.add(material(Ep, 2500, 0.5, 0.5));
    mt.add(material(Ew, 7800, 0.5, 0.5));
    Solver<ModelOf<Friction>> s(mt, floor_wall(1), overlapped_settings());
    s.add_particle({{0, R - delta, 0}, R, 0, {0.1, 0, 0}});
    s.prepare();  // the forces of the start state
    const double expect = R - share(Ep, Ew) * delta;
    INFO("E sphere " << Ep << ", E wall " << Ew << ": arm " << arm_of(s, 0, {0, 1, 0}) << ", expected " << expect
                     << " (R - delta/2 = " << R - delta / 2 << ")");
    CHECK(arm_of(s, 0, {0, 1, 0}) == Approx(expect).epsilon(1e-9));
  }
}

TEST_CASE("Contact point: two spheres of unlike stiffness share the overlap by compliance", "[contact][contact_point]") {
  const double R = 0.03, delta = 0.05 * R, Ea = 1e10, Eb = 1e7;
  MaterialTable mt;
  mt.add(material(Ea, 2500, 0.5, 0.5));
  mt.add(material(Eb, 2500, 0.5, 0.5));
  Solver<ModelOf<Friction>> s(mt, Walls{}, overlapped_settings());
  s.add_particle({{0, 0, 0}, R, 0, {0.1, 0, 0}});
  s.add_particle({{0, 2 * R - delta, 0}, R, 1, {-0.1, 0, 0}});
  s.prepare();
  const auto& p = s.particles();
  const std::size_t a = slot_of(p, 0), b = slot_of(p, 1);
  const double arm_a = arm_of(s, a, {0, 1, 0}), arm_b = arm_of(s, b, {0, 1, 0});
  INFO("arms " << arm_a << " and " << arm_b);
  CHECK(arm_a == Approx(R - share(Ea, Eb) * delta).epsilon(1e-9));
  CHECK(arm_b == Approx(R - share(Eb, Ea) * delta).epsilon(1e-9));
  CHECK(arm_a + arm_b == Approx(2 * R - delta).epsilon(1e-12));  // the arms meet at one point
}

TEST_CASE("Contact point: a stiff sphere sliding over a soft plane spins as a rigid sphere", "[contact][contact_point]") {
  // Sliding throughout (v_t0 > 3.5 mu (1 + e) v_n0): the tangential impulse is mu J_n, so
  // w R = 2.5 mu J_n / m (arm / R); a rigid sphere's arm is R. The plane (E 1.6e7 Pa) takes a peak
  // overlap of about 4 % of R and yields 625 times more than the sphere (1e10 Pa).
  const double R = 0.03, mu = 0.1, vn0 = 1.0, vt0 = 2.0;
  MaterialTable mt;
  mt.add(material(1e10, 2500, 0.5, mu));
  mt.add(material(1.6e7, 7800, 0.5, mu));
  Settings st = quiet_settings(1e-6);
  st.design_impact_speed = vn0;
  // a stiff tangential spring: sliding from the first step (the thesis's law builds up to mu f_n)
  using Sliding = contact::Law<contact::HertzDamped, contact::LinearHistoryTangential>;
  Sliding law;
  law.tangential.stiffness = 1e9;
  law.tangential.hertz_scaled = false;
  Solver<ModelOf<Sliding>> s(mt, floor_wall(1), st, law);
  s.add_particle({{0, R + 1e-6, 0}, R, 0, {vt0, -vn0, 0}});
  const ImpactMeasure r = run_impact(s, FloorOverlap{});
  const double jn = r.v0_out.y + vn0;  // normal impulse per unit mass
  const double wR = -r.w0_out.z * R, rigid = 2.5 * mu * jn;
  INFO("peak overlap " << r.max_overlap / R << " R, " << r.contact_steps << " steps; w R " << wR << ", rigid sphere "
                       << rigid);
  CHECK(r.max_overlap > 0.035 * R);
  CHECK(std::abs(wR / rigid - 1) < 2e-3);
  CHECK(std::abs(r.v0_out.x - (vt0 - mu * jn)) < 2e-3 * mu * jn);
}
