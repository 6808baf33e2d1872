// SPDX-License-Identifier: MIT
// Walls: planes and polylines use the same contact law; shared polyline vertices are touched
// once; concave corners touch both segments; a convex corner pushes along vertex -> centre.
#include <catch2/catch.hpp>

#include "../scenes/slot_bed.hpp"

#include <cmath>
#include <vector>

using namespace slot_test;

namespace {

/// One material (Table 4.1), no gravity unless asked, a closed box of 2 m.
Settings wall_settings(Vec3 gravity = {0, -kG, 0}) {
  Settings s;
  s.box.lo = {-1, -1, -1};
  s.box.hi = {1, 1, 1};
  s.gravity = gravity;
  s.dt = kDt;
  s.design_impact_speed = 5.0;
  return s;
}

MaterialTable one_material() {
  MaterialTable m = thesis_materials();
  return m;
}

struct Bounce {
  double v_in = 0, v_out = 0, max_overlap = 0;
  std::vector<double> y;  // trajectory
};

/// Drop a sphere from y0 onto `walls` (a floor at y = 0) and follow it through one rebound.
Bounce drop(const Walls& walls, double x0) {
  SlotSolver s(one_material(), walls, wall_settings());
  s.add_particle({{x0, 0.2, 0.0}, kR, 0});
  Bounce b;
  bool touched = false;
  for (int k = 0; k < 40000; ++k) {
    const double vy = s.particles().v[0].y;
    s.step();
    const double y = s.particles().x[0].y;
    b.y.push_back(y);
    if (kR - y > 0) {
      if (!touched) b.v_in = vy;
      touched = true;
      b.max_overlap = std::max(b.max_overlap, kR - y);
    } else if (touched) {
      s.step();
      b.v_out = s.particles().v[0].y;
      return b;
    }
  }
  FAIL("no rebound");
  return b;
}

}  // namespace

TEST_CASE("a sphere rebounds identically from a PlaneWall and a horizontal polyline segment", "[boundary][walls]") {
  Walls plane;
  plane.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 1});
  Walls line;
  line.add(PolylineWall{{{-0.9, 0.0}, {0.9, 0.0}}, 1});
  const Bounce a = drop(plane, 0.1);
  const Bounce b = drop(line, 0.1);
  INFO("plane: v_in " << a.v_in << " v_out " << a.v_out << " max overlap " << a.max_overlap);
  INFO("line : v_in " << b.v_in << " v_out " << b.v_out << " max overlap " << b.max_overlap);
  REQUIRE(a.y.size() == b.y.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.y.size(); ++k) worst = std::max(worst, std::abs(a.y[k] - b.y[k]));
  CHECK(worst < 1e-12);
  CHECK(b.v_out == Approx(a.v_out).epsilon(1e-10));
  CHECK(b.max_overlap == Approx(a.max_overlap).epsilon(1e-10));
  // the contact law is the thesis's: a rebound near e = 0.8 (gravity during the short contact
  // changes it by well under 1 %)
  CHECK(-a.v_out / a.v_in == Approx(0.8).epsilon(0.02));
}

namespace {
/// Let a sphere settle (no gravity-free tricks: gravity on, damping of the law) at x0 on `walls`
/// and report the wall contacts and the wall force at rest.
struct Rest {
  std::size_t wall_contacts;
  Vec3 force;
  double weight;
  double y;
};
Rest rest_on(const Walls& walls, Vec3 x0, int steps = 30000) {
  SlotSolver s(one_material(), walls, wall_settings());
  s.add_particle({x0, kR, 0});
  s.run(static_cast<std::uint64_t>(steps));
  return {s.contact_stats().wall_contacts, s.particles().f[0], s.particles().mass[0] * kG, s.particles().x[0].y};
}
}  // namespace

TEST_CASE("a sphere resting exactly on the shared vertex of two collinear segments feels one contact", "[boundary][walls]") {
  Walls single;
  single.add(PolylineWall{{{-0.9, 0.0}, {0.9, 0.0}}, 1});
  Walls split;
  split.add(PolylineWall{{{-0.9, 0.0}, {0.0, 0.0}, {0.9, 0.0}}, 1});
  const Rest ref = rest_on(single, {0.0, kR, 0.0});
  const Rest r = rest_on(split, {0.0, kR, 0.0});
  INFO("single segment: contacts " << ref.wall_contacts << ", F_y " << ref.force.y << " N, weight " << ref.weight << " N, y " << ref.y);
  INFO("shared vertex : contacts " << r.wall_contacts << ", F_y " << r.force.y << " N, y " << r.y);
  CHECK(ref.wall_contacts == 1);
  CHECK(r.wall_contacts == 1);
  CHECK(r.force.y == Approx(r.weight).epsilon(1e-6));
  CHECK(std::abs(r.force.x) < 1e-9 * r.weight);
  // the same equilibrium overlap as on one segment: the force is one contact's, not two halves
  CHECK(r.y == Approx(ref.y).epsilon(1e-9));
}

// A sphere whose centre projects just before the shared vertex onto the first segment must not
// also be touched by the second segment's clamped start vertex (Walls::hit gives the vertex to
// neither segment while one of them has the sphere beside its interior).
TEST_CASE("a sphere resting just beside the shared vertex of two collinear segments feels one contact", "[boundary][walls]") {
  Walls single;
  single.add(PolylineWall{{{-0.9, 0.0}, {0.9, 0.0}}, 1});
  Walls split;
  split.add(PolylineWall{{{-0.9, 0.0}, {0.0, 0.0}, {0.9, 0.0}}, 1});
  for (double dx : {-1e-4, 1e-4}) {
    const Rest ref = rest_on(single, {dx, kR, 0.0});
    const Rest r = rest_on(split, {dx, kR, 0.0});
    INFO("dx " << dx << ": contacts " << r.wall_contacts << ", y " << r.y << " (one segment: " << ref.y << ")");
    CHECK(r.wall_contacts == 1);
    CHECK(r.force.y == Approx(r.weight).epsilon(1e-6));
    CHECK(r.y == Approx(ref.y).epsilon(1e-9));
  }
}

TEST_CASE("a sphere in a concave 90 degree corner of a polyline touches both segments", "[boundary][walls]") {
  // floor from x = -0.9 to 0, then a wall up: the corner at the origin, the sphere inside it
  Walls w;
  w.add(PolylineWall{{{-0.9, 0.0}, {0.0, 0.0}, {0.0, 0.9}}, 1});
  SlotSolver s(one_material(), w, wall_settings({0, 0, 0}));
  const double gap = 0.99 * kR;  // overlaps of 1 % of R with both faces
  s.add_particle({{-gap, gap, 0.0}, kR, 0});
  s.prepare();
  const Vec3 f = s.particles().f[0];
  INFO("force (" << f.x << ", " << f.y << ", " << f.z << ") N, wall contacts " << s.contact_stats().wall_contacts);
  CHECK(s.contact_stats().wall_contacts == 2);
  CHECK(f.x < 0);
  CHECK(f.y > 0);
  CHECK(f.x == Approx(-f.y).epsilon(1e-12));  // symmetric: the same overlap with each face
  CHECK(std::abs(f.z) < 1e-12 * norm(f));
  // each face pushes as a single plane would at this overlap
  Walls plane;
  plane.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 1});
  SlotSolver ref(one_material(), plane, wall_settings({0, 0, 0}));
  ref.add_particle({{0.3, gap, 0.0}, kR, 0});
  ref.prepare();
  CHECK(f.y == Approx(ref.particles().f[0].y).epsilon(1e-12));
}

TEST_CASE("a sphere at the convex edge of the slot's floor opening is pushed along vertex -> centre", "[boundary][walls][slot]") {
  const auto g = slot(1.0, 1.2);
  const double edge = g.tips()[0] - 0.5 * g.opening_width;  // the floor ends here, the trough wall goes down
  Settings st = slot_settings(g);
  st.gravity = {0, 0, 0};
  for (double angle_deg : {20.0, 45.0, 70.0}) {
    SlotSolver s(thesis_materials(), g.walls(), st);
    const double a = angle_deg * 3.141592653589793 / 180.0;
    const double dist = 0.98 * kR;
    // over the opening, above the floor level: the nearest wall point is the vertex
    const Vec3 c{edge + dist * std::cos(a), dist * std::sin(a), 0.1};
    s.add_particle({c, kR, 0});
    s.prepare();
    const Vec3 f = s.particles().f[0];
    const Vec3 u = (1.0 / dist) * Vec3{c.x - edge, c.y, 0.0};
    INFO("angle " << angle_deg << " deg: force (" << f.x << ", " << f.y << ", " << f.z << ") N, contacts "
                  << s.contact_stats().wall_contacts);
    CHECK(s.contact_stats().wall_contacts == 1);
    CHECK(norm(f) > 0);
    CHECK(norm(f - dot(f, u) * u) < 1e-12 * norm(f));  // along vertex -> centre
    CHECK(dot(f, u) > 0);                               // pushing the sphere away
  }
}

// The same at the slot's opening: a sphere on the floor within sqrt(2 R overlap) of the edge is
// touched by the floor only, not also by the trough wall's top vertex.
TEST_CASE("a sphere on the floor right beside the opening's edge feels one contact", "[boundary][walls][slot]") {
  const auto g = slot(1.0, 1.2);
  const double edge = g.tips()[0] - 0.5 * g.opening_width;
  Settings st = slot_settings(g);
  st.gravity = {0, 0, 0};
  SlotSolver s(thesis_materials(), g.walls(), st);
  s.add_particle({{edge - 1e-3, 0.98 * kR, 0.1}, kR, 0});
  s.prepare();
  INFO("wall contacts " << s.contact_stats().wall_contacts << ", force x " << s.particles().f[0].x << " N");
  CHECK(s.contact_stats().wall_contacts == 1);
  CHECK(std::abs(s.particles().f[0].x) < 1e-12 * norm(s.particles().f[0]));
}
