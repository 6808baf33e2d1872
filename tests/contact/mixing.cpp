// SPDX-License-Identifier: MIT
// Test: how a pair of materials mixes. A mean of two differing values taken for want of an
// override is announced for each pair that can meet, and for no other. A rigid wall (Material::rigid) is an infinitely stiff surface: the mixed moduli are the
// sphere's alone (1/E* = (1 - nu^2)/E, 1/G* = 2(2 - nu)(1 + nu)/E), the Poisson ratio the
// sphere's, the contact point on the wall's surface; a Hertz impact on it lasts as Hertz theory
// says for that E*, and no made-up wall modulus is read. A particle of a rigid material is refused
// by name.
#include <catch2/catch.hpp>

#include "impact.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace burden_test;

namespace {
using Elastic = contact::Law<contact::HertzDamped>;
using Friction = contact::Law<contact::HertzDamped, contact::MindlinDeresiewicz>;

Material rigid_wall(double made_up_modulus) {
  Material w = material(made_up_modulus, 7800, 1.0, 0.5, 0.25);
  w.name = "rigid wall";
  w.rigid = true;
  return w;
}
}  // namespace

TEST_CASE("Rigid wall: the pair's moduli, Poisson ratio and contact share are the sphere's", "[contact][rigid]") {
  const Material sphere = material(1e7, 2500, 0.8, 0.3, 0.3);
  for (const double made_up : {1.0, 1e7, 1e300}) {  // whatever E the rigid wall carries, it is not read
    const MaterialPair p = mix(sphere, rigid_wall(made_up));
    CHECK(p.E_star == Approx(1e7 / (1 - 0.09)).epsilon(1e-15));
    CHECK(p.G_star == Approx(1e7 / (2 * 1.7 * 1.3)).epsilon(1e-15));
    CHECK(p.poisson == 0.3);
    CHECK(p.share == 1.0);
    CHECK(mix(rigid_wall(made_up), sphere).share == 0.0);  // seen from the wall
  }
  // the other parameters mix as for any pair
  const MaterialPair p = mix(sphere, rigid_wall(1e7));
  CHECK(p.friction == Approx(0.4));
  CHECK(p.restitution == Approx(0.9));
  // two rigid surfaces have no compliance at all: infinite moduli (no particle can be rigid, so
  // no contact ever reads them)
  CHECK(std::isinf(mix(rigid_wall(1e7), rigid_wall(1e9)).E_star));
}

TEST_CASE("Rigid wall: a Hertz impact lasts as Hertz theory says for the sphere's E* alone", "[contact][rigid][hertz]") {
  const Material mat = material(1e7, 2500, 1.0);
  const double R = 0.03, v = 1.5;
  const HertzAnalytic h(mat.youngs_modulus / (1 - mat.poisson_ratio * mat.poisson_ratio), R, sphere_mass(mat, R), v);
  MaterialTable mt;
  mt.add(mat);
  mt.add(rigid_wall(1.0));  // a made-up 1 Pa would make the wall the softer body by far
  Solver<ModelOf<Elastic>> s(mt, floor_wall(1), quiet_settings(h.duration / 200));
  s.add_particle({{0, R + 1e-4, 0}, R, 0, {0, -v, 0}});
  const ImpactMeasure r = run_impact(s, FloorOverlap{});
  INFO("duration " << r.duration << " vs " << h.duration << ", max overlap " << r.max_overlap << " vs " << h.delta_max);
  CHECK(r.duration == Approx(h.duration).epsilon(0.01));
  CHECK(r.max_overlap == Approx(h.delta_max).epsilon(0.01));
  CHECK(r.v0_out.y == Approx(v).epsilon(1e-3));
  // the time-step analysis reads the same pair (at its design impact speed)
  const HertzAnalytic design(h.K * 0.75 / std::sqrt(R), R, sphere_mass(mat, R), s.settings().design_impact_speed);
  CHECK(s.time_step_report().contact_time == Approx(design.duration).epsilon(0.05));
}

TEST_CASE("Rigid wall: the sphere turns about its whole radius less the overlap", "[contact][rigid][contact_point]") {
  const double R = 0.03, delta = 0.05 * R;
  MaterialTable mt;
  mt.add(material(1e8, 2500, 0.5, 0.5));
  mt.add(rigid_wall(1e7));
  Settings st = quiet_settings(1e-6);
  st.max_initial_overlap = 0.2;
  Solver<ModelOf<Friction>> s(mt, floor_wall(1), st);
  s.add_particle({{0, R - delta, 0}, R, 0, {0.1, 0, 0}});
  s.prepare();
  const auto& p = s.particles();
  const Vec3 ft{p.f[0].x, 0, p.f[0].z};
  REQUIRE(norm(ft) > 0.0);
  CHECK(norm(p.torque[0]) / norm(ft) == Approx(R - delta).epsilon(1e-9));
}

TEST_CASE("Rigid wall: a particle of a rigid material is refused by name", "[contact][rigid][errors]") {
  MaterialTable mt;
  mt.add(material(1e7, 2500, 0.8));
  mt.add(rigid_wall(1e7));
  Solver<ModelOf<Elastic>> s(mt, floor_wall(1), quiet_settings(1e-5));
  try {
    s.add_particle({{0, 0.5, 0}, 0.03, 1});
    FAIL("a rigid particle was accepted");
  } catch (const ParameterError& e) {
    CHECK_THAT(e.what(), Catch::Contains("particle.material") && Catch::Contains("rigid wall") &&
                             Catch::Contains("rigid"));
  }
  CHECK(s.size() == 0);
}

TEST_CASE("Mixing: a mean of two differing values is announced for each pair that can meet", "[contact][mixing]") {
  Material sphere = material(1e7, 2500, 0.5, 0.3), wall = material(1e7, 7800, 0.8, 0.3), spare = material(1e7, 1000, 0.1, 0.9);
  sphere.name = "sphere";
  wall.name = "wall";
  spare.name = "spare";  // neither a particle's nor a wall's: its pairs never meet
  Settings st = quiet_settings(1e-5);
  st.echo_warnings = false;
  {
    MaterialTable mt;
    mt.add(sphere);
    mt.add(wall);
    mt.add(spare);
    Solver<ModelOf<Elastic>> s(mt, floor_wall(1), st);
    s.add_particle({{0, 0.5, 0}, 0.03, 0});
    s.prepare();
    std::vector<std::string> mixing;
    for (const std::string& w : s.warnings())
      if (w.find("meet with") != std::string::npos) mixing.push_back(w);
    REQUIRE(mixing.size() == 1);
    CHECK_THAT(mixing[0], Catch::Contains("'sphere' and 'wall'") &&
                              Catch::Contains("restitution 0.65, the mean of 0.5 and 0.8") &&
                              !Catch::Contains("friction") && Catch::Contains("set_pair"));
  }
  {  // the pair's own value: nothing to announce
    MaterialTable mt;
    mt.add(sphere);
    mt.add(wall);
    mt.add(spare);
    mt.set_pair(0, 1, PairOverride{{}, {}, 0.5, {}});
    CHECK(mt.mixed_by_mean(0, 1).empty());
    CHECK_THAT(mt.mixed_by_mean(0, 2), Catch::Contains("friction 0.6, the mean of 0.3 and 0.9"));
    Solver<ModelOf<Elastic>> s(mt, floor_wall(1), st);
    s.add_particle({{0, 0.5, 0}, 0.03, 0});
    s.prepare();
    for (const std::string& w : s.warnings()) CHECK(w.find("meet with") == std::string::npos);
  }
}
