// SPDX-License-Identifier: MIT
// What an outside user of the public API needs (issue 24, item 8): particles found by their
// permanent id whatever the sorting did, warnings kept by the solver (printing optional), and a
// time-step analysis that counts only the pairs of materials that can meet in the scene.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <cmath>
#include <random>
#include <set>

using namespace burden;

namespace {
struct Dem {
  using contact = contact::ThesisLaw;
};

Material stone() {
  Material m;
  m.youngs_modulus = 1e8;
  m.density = 2500;
  m.restitution = 0.5;
  return m;
}

/// dt giving 32 steps per contact of a sphere on a wall of its own material at 5 m/s: a pair of
/// such spheres (m* = m/2, R* = R/2) has a 13 % shorter contact, under 30 steps: burden warns.
double wall_dt(double R) {
  const Material m = stone();
  const contact::HertzDamped law;
  const double mass = m.density * 4.0 / 3.0 * 3.141592653589793 * R * R * R;
  return law.contact_time(law.pair(mix(m, m)), mass, R, 5.0) / 32.0;
}
/// A sphere-on-a-floor scene: one material, the plane y = 0, a 2 m box, warnings not echoed.
struct FloorScene {
  MaterialTable mt;
  Walls walls;
  Settings st;
  explicit FloorScene(double dt) {
    mt.add(stone());
    walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    st.box.lo = {-1, -1, -1};
    st.box.hi = {1, 1, 1};
    st.dt = dt;
    st.echo_warnings = false;
  }
};
}  // namespace

TEST_CASE("User API: the time-step analysis counts only pairs that can meet", "[core][user_api]") {
  const double R = 0.03;
  const FloorScene f(wall_dt(R));
  const auto& [mt, w, st] = f;
  {  // one sphere: only sphere-wall contacts exist, and they have 32 steps
    Solver<Dem> s(mt, w, st);
    s.add_particle({{0, 0.5, 0}, R, 0});
    s.prepare();
    INFO(s.time_step_report().str());
    CHECK(s.warnings().empty());
    CHECK(s.time_step_report().steps_per_contact() == Approx(32.0).epsilon(1e-9));
    // a second sphere makes the first sphere-sphere pair: analysed as it is added, and warned
    s.add_particle({{0, 0.8, 0}, R, 0});
    REQUIRE(s.warnings().size() == 1);
    CHECK_THAT(s.warnings()[0], Catch::Contains("steps per contact"));
    CHECK(s.time_step_report().steps_per_contact() < 30.0);
  }
  {  // two from the start: warned at prepare(), and kept in warnings() though not printed
    Solver<Dem> s(mt, w, st);
    s.add_particle({{0, 0.5, 0}, R, 0});
    s.add_particle({{0, 0.8, 0}, R, 0});
    s.prepare();
    CHECK(s.warnings().size() == 1);
  }
}

TEST_CASE("User API: a particle is found by its permanent id through sorting and removal", "[core][user_api]") {
  MaterialTable mt;
  mt.add(stone());
  Settings st;
  st.box.lo = {0, 0, 0};
  st.box.hi = {0.5, 0.5, 0.5};
  st.box.periodic = {true, true, true};
  st.gravity = {0, 0, 0};
  st.dt = 2e-5;
  st.sort_every = 1;  // sorted at every list build
  st.echo_warnings = false;
  Solver<Dem> s(mt, Walls{}, st);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> v(-1.0, 1.0);
  for (int k = 0; k < 300; ++k)  // a lattice of 7^3 sites, velocities at random
    s.add_particle({{0.07 * (k % 7) + 0.03, 0.07 * (k / 7 % 7) + 0.03, 0.07 * (k / 49) + 0.03}, 0.01, 0,
                    {v(rng), v(rng), v(rng)}});
  s.run(2000);  // many list builds, each sorting the store
  const auto& p = s.particles();
  bool moved = false;
  for (std::uint64_t id = 0; id < 300; ++id) {
    const auto slot = s.slot_of(id);
    REQUIRE(slot);
    CHECK(p.id[*slot] == id);
    moved = moved || *slot != id;
  }
  CHECK(moved);  // the sorting did move them: the lookup is not the identity
  CHECK_FALSE(s.slot_of(300));
  s.remove_if([&](std::size_t i) { return p.id[i] % 3 == 0; });
  for (std::uint64_t id = 0; id < 300; ++id) {
    const auto slot = s.slot_of(id);
    CHECK(bool(slot) == (id % 3 != 0));
    if (slot) CHECK(p.id[*slot] == id);
  }
}

TEST_CASE("User API: the current contacts with their overlaps, by id", "[core][user_api]") {
  const FloorScene f(1e-6);
  Solver<Dem> s(f.mt, f.walls, f.st);
  const double R = 0.03;
  s.add_particle({{0, R - 1e-4, 0}, R, 0});            // id 0 on the floor, 0.1 mm deep
  s.add_particle({{0, 3 * R - 3e-4, 0}, R, 0});        // id 1 on top of it, 0.2 mm deep
  s.add_particle({{0.5, 0.5, 0}, R, 0});               // id 2 alone
  s.prepare();
  const auto c = s.contacts();
  REQUIRE(c.size() == 2);
  CHECK_FALSE(c[0].wall);
  CHECK(std::set<std::uint64_t>{c[0].id, c[0].partner} == std::set<std::uint64_t>{0, 1});
  CHECK(c[0].overlap == Approx(2e-4).epsilon(1e-9));
  CHECK(std::abs(std::abs(c[0].normal.y) - 1.0) < 1e-12);
  CHECK(c[1].wall);
  CHECK(c[1].id == 0);
  CHECK(c[1].partner == 0);
  CHECK(c[1].overlap == Approx(1e-4).epsilon(1e-9));
  CHECK(c[1].normal.y == Approx(-1.0));
}
