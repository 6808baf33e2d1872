// SPDX-License-Identifier: MIT
// Test 4: oblique impact of a sphere on a plane wall (Maw, Barber & Fawcett 1976; Thornton & Yin
// 1991). Sliding throughout (v_t0 > 3.5 mu (1 + e) v_n0): v_t = v_t0 - mu (1 + e) v_n0 and
// w R = 2.5 mu (1 + e) v_n0. Sticking (small v_t0): |J_t| <= mu J_n and no energy is created.
// Stiff spheres (E = 1e10 Pa, peak overlap 0.5 % of R) so the lever arm R - delta/2 is R to 0.2 %.
#include <catch2/catch.hpp>

#include "impact.hpp"

using namespace burden_test;

namespace {
struct Oblique {
  double vt, vn, wR, ke_in, ke_out;
  int pushing_steps;  ///< steps where the friction force pointed along the contact point's slip
};
// Sticking: an elastic tangential spring may return most of the tangential impulse before the
// contact ends (Maw, Barber & Fawcett 1976), so the net J_t can be small; it must never exceed
// mu J_n, and the rebound must carry no more energy than the approach.

template <class LawT>
Oblique oblique_impact(double e, double mu, double vn0, double vt0, double steps = 400) {
  const Material mat = material(1e10, 2500, e, mu);
  const double R = 0.03;
  const HertzAnalytic h(e_star(mat), R, sphere_mass(mat, R), vn0);
  MaterialTable mt;
  mt.add(mat);
  Settings s = quiet_settings(h.duration / steps);
  s.design_impact_speed = vn0;
  Solver<ModelOf<LawT>> sol(mt, floor_wall(), s);
  sol.add_particle({{0, R + 1e-6, 0}, R, 0, {vt0, -vn0, 0}});
  const double ke_in = sol.kinetic_energy();
  int pushing = 0;
  auto hook = [&](const auto& so) {
    const auto& p = so.particles();
    const double a = R - (R - p.x[0].y) / 2;
    const double slip = p.v[0].x + a * p.w[0].z;  // contact point of the sphere, along x
    if (p.f[0].x * slip > 0 && std::abs(slip) > 1e-3 * vt0) ++pushing;
  };
  const ImpactMeasure r = run_impact(sol, FloorOverlap{}, 2000000, hook);
  // rolling direction: a sphere moving along +x on a floor below it spins about -z
  return {r.v0_out.x, r.v0_out.y, -r.w0_out.z * R, ke_in, sol.kinetic_energy(), pushing};
}

void check_sliding(const Oblique& o, double e, double mu, double vn0, double vt0) {
  const double vt_expect = vt0 - mu * (1 + e) * vn0, wR_expect = 2.5 * mu * (1 + e) * vn0;
  const double err_vt = std::abs(o.vt / vt_expect - 1), err_w = std::abs(o.wR / wR_expect - 1);
  INFO("v_t " << o.vt << " vs " << vt_expect << " (err " << 100 * err_vt << " %); w R " << o.wR << " vs "
              << wR_expect << " (err " << 100 * err_w << " %); v_n out " << o.vn);
  CHECK(err_vt < 0.01);
  CHECK(err_w < 0.01);
  CHECK(std::abs(o.vn / (e * vn0) - 1) < 0.01);
  CHECK(o.ke_out <= o.ke_in);
  CHECK(o.pushing_steps == 0);  // while sliding, friction opposes the slip at every step
  WARN("sliding: v_t error " << 100 * err_vt << " %, w R error " << 100 * err_w << " %");
}

void check_sticking(const Oblique& o, double e, double mu, double vn0, double vt0) {
  const double jt = std::abs(o.vt - vt0), jn = o.vn + vn0;  // impulses per unit mass
  INFO("J_t/m " << jt << ", mu J_n/m " << mu * jn << ", v_t out " << o.vt << ", w R " << o.wR << ", KE in "
                << o.ke_in << " out " << o.ke_out);
  CHECK(std::abs(o.wR) > 0.01 * vt0);  // the tangential law did act (a frictionless wall leaves w = 0)
  CHECK(jt <= mu * jn * (1 + 1e-9));
  CHECK(o.ke_out <= o.ke_in * (1 + 1e-9));
  (void)e;
}
}  // namespace

TEST_CASE("Oblique impact, sliding regime: ThesisTangential (e = 1)", "[contact][tangential]") {
  using L = contact::Law<contact::HertzDamped, contact::ThesisTangential>;
  const double e = 1.0, mu = 0.3, vn0 = 1.0;
  for (double vt0 : {2.5, 5.0, 10.0}) {
    REQUIRE(vt0 > 3.5 * mu * (1 + e) * vn0);
    INFO("v_t0 = " << vt0);
    check_sliding(oblique_impact<L>(e, mu, vn0, vt0), e, mu, vn0, vt0);
  }
}

TEST_CASE("Oblique impact, sliding regime: MindlinTangential (e = 0.8)", "[contact][tangential]") {
  using L = contact::Law<contact::HertzDamped, contact::MindlinTangential>;
  const double e = 0.8, mu = 0.3, vn0 = 1.0;
  for (double vt0 : {2.5, 5.0, 10.0}) {
    REQUIRE(vt0 > 3.5 * mu * (1 + e) * vn0);
    INFO("v_t0 = " << vt0);
    check_sliding(oblique_impact<L>(e, mu, vn0, vt0), e, mu, vn0, vt0);
  }
}

TEST_CASE("Oblique impact, sticking regime: impulse ratio below mu, no energy created", "[contact][tangential]") {
  const double mu = 0.3, vn0 = 1.0;
  for (double vt0 : {0.02, 0.1, 0.3}) {
    INFO("v_t0 = " << vt0);
    {
      using L = contact::Law<contact::HertzDamped, contact::ThesisTangential>;
      for (double e : {1.0, 0.8}) {
        INFO("thesis, e = " << e);
        check_sticking(oblique_impact<L>(e, mu, vn0, vt0), e, mu, vn0, vt0);
      }
    }
    {
      using L = contact::Law<contact::HertzDamped, contact::MindlinTangential>;
      for (double e : {1.0, 0.8}) {
        INFO("mindlin, e = " << e);
        check_sticking(oblique_impact<L>(e, mu, vn0, vt0), e, mu, vn0, vt0);
      }
    }
  }
}
