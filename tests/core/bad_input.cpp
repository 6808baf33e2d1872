// SPDX-License-Identifier: MIT
// Test 9: bad input throws burden::ParameterError whose what() names the parameter and the allowed
// range; an unstable dt throws UnstableTimeStepError with the largest stable dt; a state that goes
// non-finite throws NonFiniteError naming the step and the particle, and the solver holds the last
// good state.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace burden;
using Catch::Matchers::Contains;

namespace {
struct M {
  using contact = contact::ThesisLaw;
};
constexpr double qnan = std::numeric_limits<double>::quiet_NaN();

/// Runs fn, which must throw ParameterError, and checks the message names `param` and `range`.
template <class Fn>
void expect_parameter_error(Fn&& fn, const std::string& param, const std::string& range) {
  try {
    fn();
    FAIL("no ParameterError for " << param);
  } catch (const ParameterError& e) {
    INFO("what(): " << e.what());
    CHECK_THAT(e.what(), Contains("'" + param) && Contains("allowed: " + range));
    CHECK_THAT(e.parameter(), Contains(param));
  }
}

void add_material(const Material& m) {
  MaterialTable mt;
  mt.add(m);
}

Settings small_settings() {
  Settings s;
  s.gravity = {0, 0, 0};
  s.dt = 1e-5;
  return s;
}

MaterialTable one_material() {
  MaterialTable mt;
  mt.add(Material{});
  return mt;
}
}  // namespace

TEST_CASE("Bad material parameters throw ParameterError naming the range", "[core][errors]") {
  auto with = [](auto set) { Material m; m.name = "ore"; set(m); return m; };
  for (double rho : {0.0, -2500.0, qnan})
    expect_parameter_error([&] { add_material(with([&](Material& m) { m.density = rho; })); }, "material 'ore'.density", "(0, inf)");
  for (double E : {0.0, -1e7})
    expect_parameter_error([&] { add_material(with([&](Material& m) { m.youngs_modulus = E; })); }, "material 'ore'.youngs_modulus", "(0, inf)");
  for (double nu : {-1.0, 0.5, 0.7, -1.5})
    expect_parameter_error([&] { add_material(with([&](Material& m) { m.poisson_ratio = nu; })); }, "material 'ore'.poisson_ratio", "(-1, 0.5)");
  expect_parameter_error([&] { add_material(with([](Material& m) { m.friction = -0.1; })); }, "material 'ore'.friction", "[0, inf)");
  expect_parameter_error([&] { add_material(with([](Material& m) { m.rolling_friction = -1e-3; })); }, "material 'ore'.rolling_friction", "[0, inf)");
  for (double e : {0.0, 1.5, -0.2})
    expect_parameter_error([&] { add_material(with([&](Material& m) { m.restitution = e; })); }, "material 'ore'.restitution", "(0, 1]");
  // valid edges are accepted
  CHECK_NOTHROW(add_material(with([](Material& m) { m.restitution = 1.0; m.friction = 0.0; m.poisson_ratio = 0.49; })));
  // pair overrides are checked too
  MaterialTable mt = one_material();
  PairOverride o;
  o.restitution = 0.0;
  expect_parameter_error([&] { mt.set_pair(0, 0, o); }, "pair.restitution", "(0, 1]");
  // the restitution inversion itself refuses e outside (0, 1]
  expect_parameter_error([] { (void)contact::hertz_damping_from_restitution(1.5); }, "restitution", "(0, 1]");
  expect_parameter_error([] { (void)contact::hertz_damping_from_restitution(0.0); }, "restitution", "(0, 1]");
}

TEST_CASE("Bad particles and settings throw ParameterError naming the range", "[core][errors]") {
  for (double dt : {0.0, -1e-5, qnan}) {
    Settings s = small_settings();
    s.dt = dt;
    expect_parameter_error([&] { Solver<M> sol(one_material(), Walls{}, s); }, "dt", "(0, inf)");
  }
  Solver<M> sol(one_material(), Walls{}, small_settings());
  for (double r : {0.0, -0.01, qnan})
    expect_parameter_error([&] { sol.add_particle({{0.5, 0.5, 0.5}, r}); }, "particle.radius", "(0, inf)");
  expect_parameter_error([&] { sol.add_particle({{qnan, 0.5, 0.5}}); }, "particle.x", "(-inf, inf)");
  expect_parameter_error([&] { sol.add_particle({{0.5, 0.5, 0.5}, 0.01, 0, {0, qnan, 0}}); }, "particle.v", "(-inf, inf)");
  expect_parameter_error([&] { sol.add_particle({{0.5, 0.5, 0.5}, 0.01, 0, {}, {0, 0, INFINITY}}); }, "particle.w", "(-inf, inf)");
  expect_parameter_error([&] { sol.add_particle({{0.5, 0.5, 0.5}, 0.01, 3}); }, "material index", "[0, 0]");
  // outside the box along a bounded axis (the box is [0, 1]^3)
  expect_parameter_error([&] { sol.add_particle({{0.5, 1.2, 0.5}}); }, "particle.x", "[0, 1]");
  CHECK(sol.size() == 0);
  // along a periodic axis the same position is fine: it wraps
  Settings s = small_settings();
  s.box.periodic = {false, true, false};
  Solver<M> wrapped(one_material(), Walls{}, s);
  CHECK_NOTHROW(wrapped.add_particle({{0.5, 1.2, 0.5}}));
  CHECK(wrapped.particles().x[0].y == Approx(0.2));
}

TEST_CASE("Initial overlaps above Settings::max_initial_overlap are refused", "[core][errors]") {
  const double R = 0.03;
  for (double frac : {0.04, 0.06}) {
    Solver<M> sol(one_material(), Walls{}, small_settings());
    sol.add_particle({{0.5, 0.5, 0.5}, R});
    sol.add_particle({{0.5 + 2 * R - frac * R, 0.5, 0.5}, R});
    if (frac < 0.05) {
      CHECK_NOTHROW(sol.prepare());
    } else {
      expect_parameter_error([&] { sol.prepare(); }, "initial overlap", "[0, 0.05");
    }
  }
  // against a wall as well
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  Solver<M> sol(one_material(), w, small_settings());
  sol.add_particle({{0.5, 0.9 * R, 0.5}, R});
  expect_parameter_error([&] { sol.prepare(); }, "initial overlap", "[0, 0.05");
}

TEST_CASE("An unstable dt throws UnstableTimeStepError with the largest stable dt", "[core][errors]") {
  Material m;  // E 1e7, rho 2500, e 0.8
  MaterialTable mt;
  mt.add(m);
  const double R = 0.03, mass = m.density * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  Settings s = small_settings();
  const contact::HertzDamped hertz;
  const auto pair = hertz.pair(mt.pair(0, 0));
  const double limit = hertz.max_stable_dt(pair, mass / 2, R / 2, s.design_impact_speed);
  REQUIRE(limit > 1e-5);
  REQUIRE(limit < 1e-2);
  s.dt = 1.01 * limit;
  Solver<M> bad(mt, Walls{}, s);
  bad.add_particle({{0.2, 0.5, 0.5}, R});
  bad.add_particle({{0.4, 0.5, 0.5}, R});
  try {
    bad.prepare();
    FAIL("no UnstableTimeStepError");
  } catch (const UnstableTimeStepError& e) {
    INFO(e.what());
    CHECK(e.largest_stable_dt() == Approx(limit).epsilon(1e-12));
    std::ostringstream lim;
    lim << limit;
    CHECK_THAT(e.what(), Contains("'dt'") && Contains("largest stable dt is " + lim.str() + " s"));
  }
  s.dt = 0.99 * limit;
  Solver<M> good(mt, Walls{}, s);
  good.add_particle({{0.2, 0.5, 0.5}, R});
  good.add_particle({{0.4, 0.5, 0.5}, R});
  CHECK_NOTHROW(good.prepare());
  CHECK(good.time_step_report().largest_stable_dt == Approx(limit).epsilon(1e-12));
}

TEST_CASE("A particle added mid-run whose contact dt cannot resolve is refused and not added", "[core][errors]") {
  Material m;  // E 1e7, rho 2500, e 0.8
  MaterialTable mt;
  mt.add(m);
  const double R = 0.03, mass = m.density * 4.0 / 3.0 * std::numbers::pi * R * R * R;
  Settings s = small_settings();
  const contact::HertzDamped hertz;
  const auto pair = hertz.pair(mt.pair(0, 0));
  s.dt = 0.9 * hertz.max_stable_dt(pair, mass / 2, R / 2, s.design_impact_speed);
  Solver<M> sol(mt, Walls{}, s);
  sol.add_particle({{0.2, 0.5, 0.5}, R});
  sol.add_particle({{0.4, 0.5, 0.5}, R});
  sol.prepare();
  sol.step();
  // the same size again: nothing to check, accepted
  CHECK_NOTHROW(sol.add_particle({{0.6, 0.5, 0.5}, R}));
  CHECK(sol.size() == 3);
  // a sphere a quarter the size has a contact too short for this dt: refused before it is added
  try {
    sol.add_particle({{0.8, 0.5, 0.5}, R / 4});
    FAIL("no UnstableTimeStepError for a small sphere added after prepare()");
  } catch (const UnstableTimeStepError& e) {
    INFO(e.what());
    CHECK(e.largest_stable_dt() < s.dt);
    CHECK_THAT(e.what(), Contains("'dt'") && Contains("added after prepare()") && Contains("is not added"));
  }
  CHECK(sol.size() == 3);
  CHECK(sol.settings().dt == s.dt);  // never changed mid-run
  CHECK_NOTHROW(sol.step());
  // a larger sphere is slower and passes; the report then covers it
  CHECK_NOTHROW(sol.add_particle({{0.8, 0.5, 0.5}, 1.5 * R}));
  CHECK(sol.size() == 4);
}

TEST_CASE("A non-finite state throws NonFiniteError and the solver keeps the last good state", "[core][errors]") {
  Settings s = small_settings();
  s.keep_state_every = 1000;
  Solver<M> sol(one_material(), Walls{}, s);
  Random rng(5);
  for (int i = 0; i < 30; ++i)
    sol.add_particle({{0.1 + 0.025 * (i % 10), 0.4 + 0.025 * (i / 10), 0.5}, 0.0126, 0,
                      {0.3 * rng.normal(), 0.3 * rng.normal(), 0}});
  const std::uint64_t lonely = sol.add_particle({{0.9, 0.9, 0.9}, 0.01, 0, {0.01, 0, 0}});
  sol.run(1000);
  REQUIRE(sol.good_state_step() == 1000);
  const std::vector<Vec3> kept_x = sol.particles().x, kept_v = sol.particles().v;
  const std::vector<std::uint64_t> kept_id = sol.particles().id;
  sol.run(500);
  // inject a NaN into the velocity of the lonely particle between steps
  auto& p = sol.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == lonely) p.v[i].y = qnan;
  try {
    sol.step();
    FAIL("no NonFiniteError");
  } catch (const NonFiniteError& e) {
    INFO(e.what());
    CHECK(e.step() == 1501);
    CHECK(e.particle_id() == lonely);
    CHECK(e.restored_step() == 1000);
    CHECK_THAT(e.what(), Contains("step 1501") && Contains("particle id " + std::to_string(lonely)));
  }
  CHECK(sol.step_count() == 1000);
  CHECK(sol.time() == Approx(1000 * s.dt));
  REQUIRE(sol.particles().id == kept_id);
  CHECK(sol.particles().x == kept_x);
  CHECK(sol.particles().v == kept_v);
  // and it runs on from there, reproducing the first run
  CHECK_NOTHROW(sol.run(10));
  for (const Vec3& x : sol.particles().x) CHECK(isfinite(x));
}
