// SPDX-License-Identifier: MIT
// Box::wrap / separation / inside, and a sphere exactly on a periodic face interacting with its
// image neighbour like any other pair.
#include <catch2/catch.hpp>

#include "../scenes/slot_bed.hpp"

using namespace slot_test;

TEST_CASE("Box::wrap brings positions into the box along periodic axes only", "[boundary][box]") {
  Box b;
  b.lo = {-1, 0, 0.0};
  b.hi = {1, 2, 0.24};
  b.periodic = {false, false, true};
  CHECK(b.wrap({5, -3, 0.0}) == Vec3{5, -3, 0.0});           // bounded axes untouched
  CHECK(b.wrap({0, 0, 0.24}).z == 0.0);                      // the upper face is the lower one
  CHECK(b.wrap({0, 0, 0.0}).z == 0.0);
  CHECK(b.wrap({0, 0, 0.30}).z == Approx(0.06).epsilon(1e-12));
  CHECK(b.wrap({0, 0, -0.06}).z == Approx(0.18).epsilon(1e-12));
  CHECK(b.wrap({0, 0, 0.24 * 7 + 0.01}).z == Approx(0.01).epsilon(1e-9));
  CHECK(b.wrap({0, 0, -0.24 * 5 - 0.01}).z == Approx(0.23).epsilon(1e-9));
  for (double z : {-1e-17, -1e-300, 0.24 - 1e-17, 0.24 + 1e-17, -0.24, 0.48}) {
    const double w = b.wrap({0, 0, z}).z;
    INFO("z " << z << " -> " << w);
    CHECK(w >= 0.0);
    CHECK(w < 0.24);
  }
  b.lo.z = 1.0;  // a box not starting at 0
  b.hi.z = 1.5;
  CHECK(b.wrap({0, 0, 1.6}).z == Approx(1.1).epsilon(1e-12));
  CHECK(b.wrap({0, 0, 0.9}).z == Approx(1.4).epsilon(1e-12));
}

TEST_CASE("Box::separation is the nearest image along periodic axes", "[boundary][box]") {
  Box b;
  b.lo = {0, 0, 0};
  b.hi = {1, 1, 0.24};
  b.periodic = {false, false, true};
  const Vec3 d = b.separation({0.1, 0.1, 0.01}, {0.9, 0.2, 0.23});
  CHECK(d.x == Approx(0.8).epsilon(1e-12));  // bounded: no image
  CHECK(d.y == Approx(0.1).epsilon(1e-12));
  CHECK(d.z == Approx(-0.02).epsilon(1e-9));  // through the periodic face
  CHECK(b.separation({0, 0, 0.0}, {0, 0, 0.24}).z == Approx(0.0).margin(1e-15));
  CHECK(b.separation({0, 0, 0.05}, {0, 0, 0.10}).z == Approx(0.05).epsilon(1e-12));
  CHECK(std::abs(b.separation({0, 0, 0.0}, {0, 0, 0.13}).z) <= 0.12 + 1e-12);
  // antisymmetric
  const Vec3 a{0.3, 0.4, 0.02}, c{0.5, 0.1, 0.21};
  CHECK(norm(b.separation(a, c) + b.separation(c, a)) < 1e-15);
  b.periodic = {true, true, true};
  const Vec3 e = b.separation({0.05, 0.95, 0.0}, {0.95, 0.05, 0.12});
  CHECK(e.x == Approx(-0.1).epsilon(1e-12));
  CHECK(e.y == Approx(0.1).epsilon(1e-12));
  CHECK(std::abs(e.z) == Approx(0.12).epsilon(1e-12));
}

TEST_CASE("Box::inside checks bounded axes only", "[boundary][box]") {
  Box b;
  b.lo = {0, 0, 0};
  b.hi = {1, 1, 1};
  b.periodic = {false, false, true};
  CHECK(b.inside({0.5, 0.5, 7.0}));
  CHECK(b.inside({0.0, 1.0, -3.0}));
  CHECK_FALSE(b.inside({-1e-9, 0.5, 0.5}));
  CHECK_FALSE(b.inside({0.5, 1.0 + 1e-9, 0.5}));
}

namespace {
/// Two spheres approaching along z, the first at z1, the second at z1 - gap (images taken care
/// of by the box); no gravity. Returns both velocities after the collision, and the first
/// particle's position right after add_particle.
struct PairRun {
  Vec3 v0, v1;
  double z0_added;
  std::size_t contacts_at_start;
};
PairRun collide(double z1, double gap, double L) {
  Settings s;
  s.box.lo = {0, 0, 0};
  s.box.hi = {1, 1, L};
  s.box.periodic = {false, false, true};
  s.gravity = {0, 0, 0};
  s.dt = kDt;
  MaterialTable m = thesis_materials();
  SlotSolver sol(m, Walls{}, s);
  sol.add_particle({{0.5, 0.5, z1}, kR, 0, {0, 0, -0.5}});
  PairRun r{};
  r.z0_added = sol.particles().x[0].z;
  sol.add_particle({{0.5, 0.5, z1 - gap}, kR, 0, {0, 0, 0.5}});
  sol.prepare();
  r.contacts_at_start = sol.contact_stats().contacts;
  sol.run(2000);
  for (std::size_t i = 0; i < 2; ++i) (sol.particles().id[i] == 0 ? r.v0 : r.v1) = sol.particles().v[i];
  return r;
}
}  // namespace

TEST_CASE("a sphere exactly on the periodic face wraps and meets its image neighbour like any other", "[boundary][box][periodic]") {
  const double L = 4 * kD;
  const double gap = 2 * kR * 0.999;  // already in contact: overlap 0.1 % of d
  const PairRun ref = collide(0.5 * L, gap, L);     // in the middle of the slab
  const PairRun on_hi = collide(L, gap, L);         // exactly on z = depth
  const PairRun on_lo = collide(0.0, gap, L);       // exactly on z = 0: the partner sits across the face
  const PairRun cross = collide(0.0, -gap, L);      // on z = 0, the partner inside; moving apart
  INFO("ref v0 " << ref.v0.z << ", on z = depth " << on_hi.v0.z << ", on z = 0 " << on_lo.v0.z);
  CHECK(on_hi.z0_added == 0.0);  // z = depth wraps to z = 0
  CHECK(on_lo.z0_added == 0.0);
  CHECK(ref.contacts_at_start == 1);
  CHECK(on_hi.contacts_at_start == 1);
  CHECK(on_lo.contacts_at_start == 1);
  CHECK(cross.contacts_at_start == 1);
  CHECK(ref.v0.z > 0.3);  // they bounced
  for (const PairRun* r : {&on_hi, &on_lo}) {
    CHECK(r->v0.z == Approx(ref.v0.z).epsilon(1e-9));
    CHECK(r->v1.z == Approx(ref.v1.z).epsilon(1e-9));
    CHECK(std::abs(r->v0.x) + std::abs(r->v0.y) < 1e-12);
  }
}
