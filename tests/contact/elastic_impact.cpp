// SPDX-License-Identifier: MIT
// Test 1: head-on elastic impacts against Hertz theory (Johnson, Contact Mechanics, 1985, sec. 11.1)
// and the linear spring-dashpot's half period.
#include <catch2/catch.hpp>

#include "impact.hpp"

using namespace burden_test;
using Elastic = contact::Law<contact::HertzDamped>;

namespace {
constexpr double tol = 0.01;

void check_hertz(const ImpactMeasure& m, const HertzAnalytic& h, double v_in, double v_out) {
  const double e_t = std::abs(m.duration / h.duration - 1);
  const double e_d = std::abs(m.max_overlap / h.delta_max - 1);
  const double e_f = std::abs(m.max_force / h.f_max - 1);
  INFO("duration " << m.duration << " vs " << h.duration << " (err " << 100 * e_t << " %), steps " << m.contact_steps);
  INFO("max overlap " << m.max_overlap << " vs " << h.delta_max << " (err " << 100 * e_d << " %)");
  INFO("max force " << m.max_force << " vs " << h.f_max << " (err " << 100 * e_f << " %)");
  INFO("rebound speed " << v_out << " vs " << v_in);
  CHECK(e_t < tol);
  CHECK(e_d < tol);
  CHECK(e_f < tol);
  CHECK(std::abs(v_out / v_in - 1) < 1e-3);  // e = 1: no energy lost
  WARN("Hertz errors: duration " << 100 * e_t << " %, overlap " << 100 * e_d << " %, force " << 100 * e_f << " %");
}
}  // namespace

TEST_CASE("Hertz: equal spheres, head-on, e = 1", "[contact][hertz]") {
  const Material mat = material(1e7, 2500, 1.0);
  const double R = 0.03, v = 1.0;  // relative approach speed
  const double m = sphere_mass(mat, R);
  const HertzAnalytic h(e_star(mat), R / 2, m / 2, v);
  MaterialTable mt;
  mt.add(mat);
  Solver<ModelOf<Elastic>> s(mt, Walls{}, quiet_settings(h.duration / 200));
  s.add_particle({{-R - 1e-3, 0, 0}, R, 0, {0.5 * v, 0, 0}});
  s.add_particle({{R + 1e-3, 0, 0}, R, 0, {-0.5 * v, 0, 0}});
  const ImpactMeasure r = run_impact(s, PairOverlap{});
  check_hertz(r, h, v, r.v1_out.x - r.v0_out.x);
  CHECK(std::abs(r.v0_out.x + 0.5 * v) < 1e-3 * v);  // exchange of velocities
}

TEST_CASE("Hertz: unequal spheres (radius and density), head-on, e = 1", "[contact][hertz]") {
  Material a = material(1e7, 2500, 1.0), b = material(1e7, 7800, 1.0);
  const double Ra = 0.03, Rb = 0.012, v = 2.0;
  const double ma = sphere_mass(a, Ra), mb = sphere_mass(b, Rb);
  const HertzAnalytic h(e_star(a), Ra * Rb / (Ra + Rb), ma * mb / (ma + mb), v);
  MaterialTable mt;
  mt.add(a);
  mt.add(b);
  Solver<ModelOf<Elastic>> s(mt, Walls{}, quiet_settings(h.duration / 200));
  s.add_particle({{0, 0, 0}, Ra, 0, {0, 0, 0}});
  s.add_particle({{0, Ra + Rb + 1e-3, 0}, Rb, 1, {0, -v, 0}});
  const ImpactMeasure r = run_impact(s, PairOverlap{});
  check_hertz(r, h, v, r.v1_out.y - r.v0_out.y);
  // momentum
  CHECK(std::abs(ma * r.v0_out.y + mb * r.v1_out.y - mb * (-v)) < 1e-9 * mb * v);
}

TEST_CASE("Hertz: sphere on a plane wall, e = 1", "[contact][hertz][wall]") {
  const Material mat = material(1e7, 2500, 1.0);
  const double R = 0.03, v = 1.5;
  const HertzAnalytic h(e_star(mat), R, sphere_mass(mat, R), v);
  MaterialTable mt;
  mt.add(mat);
  Solver<ModelOf<Elastic>> s(mt, floor_wall(), quiet_settings(h.duration / 200));
  s.add_particle({{0, R + 1e-4, 0}, R, 0, {0, -v, 0}});
  const ImpactMeasure r = run_impact(s, FloorOverlap{});
  check_hertz(r, h, v, r.v0_out.y);
}

TEST_CASE("Linear spring-dashpot: duration pi / sqrt(k / m*), e = 1", "[contact][linear]") {
  const Material mat = material(1e7, 2500, 1.0);
  const double R = 0.03, v = 1.0, k = 2e5;
  const double m = sphere_mass(mat, R);
  for (bool wall : {false, true}) {
    const double m_eff = wall ? m : m / 2;
    const double t_c = std::numbers::pi / std::sqrt(k / m_eff);
    contact::Law<contact::LinearSpringDashpot> law;
    law.normal.stiffness = k;
    MaterialTable mt;
    mt.add(mat);
    Solver<ModelOf<decltype(law)>> s(mt, wall ? floor_wall() : Walls{}, quiet_settings(t_c / 200), law);
    ImpactMeasure r;
    double v_out;
    if (wall) {
      s.add_particle({{0, R + 1e-4, 0}, R, 0, {0, -v, 0}});
      r = run_impact(s, FloorOverlap{});
      v_out = r.v0_out.y;
    } else {
      s.add_particle({{-R - 1e-3, 0, 0}, R, 0, {0.5 * v, 0, 0}});
      s.add_particle({{R + 1e-3, 0, 0}, R, 0, {-0.5 * v, 0, 0}});
      r = run_impact(s, PairOverlap{});
      v_out = r.v1_out.x - r.v0_out.x;
    }
    const double err = std::abs(r.duration / t_c - 1);
    const double d_max = v * std::sqrt(m_eff / k);
    INFO((wall ? "wall" : "pair") << ": duration " << r.duration << " vs " << t_c << " (err " << 100 * err << " %)");
    CHECK(err < tol);
    CHECK(std::abs(r.max_overlap / d_max - 1) < tol);
    CHECK(std::abs(v_out / v - 1) < 1e-3);
    WARN("linear " << (wall ? "wall" : "pair") << " duration error " << 100 * err << " %");
  }
}
