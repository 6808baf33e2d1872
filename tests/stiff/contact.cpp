// SPDX-License-Identifier: MIT
// Stiff and extreme cases of the DEM (issue 6): Young's modulus 1e7 .. 2e11 Pa with the time step
// derived automatically (Settings::auto_dt), too large a dt refused, size ratio 1:10 with density
// ratio 1:3, impacts up to 20 m/s, and overlaps beyond 10 % of the radius.
#include "common.hpp"

#include <vector>

using namespace stiff_test;

namespace {
constexpr double R = 0.03;  // 60 mm spheres

/// Two spheres of material m head-on at relative speed v, no gravity, auto dt at design speed v.
template <class Model = Hertz>
Impact head_on(const Material& m, double v, double r0 = R, double r1 = R) {
  Settings st;
  st.gravity = {0, 0, 0};
  st.box.hi = {1, 1, 1};
  st.auto_dt = true;
  st.design_impact_speed = v;
  Solver<Model> s(table(m), Walls{}, st);
  const double gap = 1e-4;
  s.add_particle({{0.5 - r0 - gap, 0.5, 0.5}, r0, 0, {0.5 * v, 0, 0}});
  s.add_particle({{0.5 + r1 + gap, 0.5, 0.5}, r1, 0, {-0.5 * v, 0, 0}});
  return run_impact(s, r0 + r1, v, false);
}

/// One sphere falling onto a plane wall at speed v, auto dt at design speed v.
Impact on_wall(const Material& m, double v) {
  Settings st;
  st.gravity = {0, 0, 0};
  st.box.hi = {1, 1, 1};
  st.auto_dt = true;
  st.design_impact_speed = v;
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  Solver<Hertz> s(table(m), w, st);
  s.add_particle({{0.5, R + 1e-4, 0.5}, R, 0, {0, -v, 0}});
  return run_impact(s, 2 * R, v, true);
}
}  // namespace

TEST_CASE("stiff: E from 1e7 to 2e11 Pa with auto dt: restitution, bounded overlap and energy, momentum", "[stiff][contact]") {
  for (double E : {1e7, 1e8, 1e9, 1e10, 2e11}) {
    for (double e : {1.0, 0.8, 0.3}) {
      const Material m = material(E, 2500, e, 0.0);
      const double v = 5.0;
      const Impact r = head_on(m, v);
      const double E_star = E / (2 * (1 - 0.09));
      const double bound = hertz_max_overlap(E_star, R / 2, sphere_mass(2500, R) / 2, v);
      INFO("E " << E << " e " << e << " dt " << r.dt << " steps " << r.steps << " overlap/R " << r.max_overlap / R);
      CHECK(r.finite);
      // restitution error below 1 % at every e (until 2026-12-25 the dashpot read the half-step
      // velocity and e = 0.3 needed 2.5 %: docs/accuracy.md, "Restitution against the time step")
      CHECK(std::abs(r.restitution - e) < 0.01 * e);
      CHECK(r.max_overlap <= 1.001 * bound);                  // the undamped Hertz bound
      CHECK(r.max_overlap > (e == 1.0 ? 0.99 : 0.5) * bound);
      CHECK(r.energy_max < 1.0 + 2e-3);                       // KE + elastic never grows
      CHECK(r.momentum_error < 1e-12);
      CHECK(r.steps < 2000);                                  // the auto dt is not needlessly small
    }
  }
}

TEST_CASE("stiff: auto dt is well inside the Rayleigh, contact-time and stability limits, and warns of nothing", "[stiff][contact][timestep]") {
  for (double E : {1e7, 2e11})
    for (double r_fine : {0.003, 0.03}) {
      MaterialTable t;
      t.add(material(E, 4300));
      t.add(material(E, 1430));
      Settings st;
      st.gravity = {0, 0, 0};
      st.auto_dt = true;
      st.design_impact_speed = 20;
      Walls w;
      w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
      Solver<Dem> s(t, w, st);
      s.add_particle({{0.2, 0.5, 0.5}, R, 0});
      s.add_particle({{0.6, 0.5, 0.5}, r_fine, 1});
      s.prepare();
      const TimeStepReport& rep = s.time_step_report();
      INFO(rep.str());
      CHECK(s.settings().dt == rep.dt);
      CHECK(rep.dt == rep.recommended_dt());
      CHECK(rep.dt <= TimeStepReport::auto_fraction_rayleigh * rep.rayleigh_time * (1 + 1e-12));
      CHECK(rep.steps_per_contact() >= TimeStepReport::auto_steps_per_contact * (1 - 1e-12));
      CHECK(rep.dt <= 0.5 * rep.largest_stable_dt * (1 + 1e-12));
      CHECK_FALSE(rep.warn());
      CHECK(s.warnings().empty());
      s.run(10);
      CHECK(std::isfinite(s.kinetic_energy()));
    }
}

TEST_CASE("stiff: auto dt accounts for the design impact speed", "[stiff][contact][timestep]") {
  auto dt_at = [](double v) {
    Settings st;
    st.gravity = {0, 0, 0};
    st.auto_dt = true;
    st.design_impact_speed = v;
    Solver<Dem> s(table(material(1e7, 2500)), Walls{}, st);
    s.add_particle({{0.2, 0.5, 0.5}, R, 0});
    s.add_particle({{0.6, 0.5, 0.5}, R, 0});  // a pair that can meet: its contact time bounds dt
    s.prepare();
    return s.settings().dt;
  };
  const double d5 = dt_at(5), d20 = dt_at(20);
  INFO("dt at 5 m/s " << d5 << ", at 20 m/s " << d20);
  CHECK(d20 < d5);
  // contact time ~ v^-1/5: four times the speed, 4^0.2 = 1.32 times shorter
  CHECK(d5 / d20 == Approx(std::pow(4.0, 0.2)).epsilon(0.01));
}

TEST_CASE("stiff: too large a dt is refused with the largest stable dt and what to change", "[stiff][contact][timestep]") {
  for (double E : {1e7, 2e11}) {
    Settings st;
    st.gravity = {0, 0, 0};
    st.auto_dt = true;
    st.design_impact_speed = 20;
    auto build = [&](const Settings& s) {
      Solver<Dem> sol(table(material(E, 4300)), Walls{}, s);
      sol.add_particle({{0.2, 0.5, 0.5}, 0.003, 0});
      sol.add_particle({{0.6, 0.5, 0.5}, R, 0});
      sol.prepare();
      return sol.time_step_report();
    };
    const double limit = build(st).largest_stable_dt;
    st.auto_dt = false;
    st.dt = 1.05 * limit;
    try {
      build(st);
      FAIL("no UnstableTimeStepError at E = " << E);
    } catch (const UnstableTimeStepError& err) {
      INFO(err.what());
      CHECK(err.largest_stable_dt() == Approx(limit).epsilon(1e-12));
      CHECK(err.parameter() == "dt");
      CHECK_THAT(err.what(), Contains("parameter 'dt'") && Contains("the largest stable dt is") &&
                                 Contains("Settings::auto_dt"));
    }
    st.dt = 0.95 * limit;
    CHECK_NOTHROW(build(st));
  }
}

TEST_CASE("stiff: 20 m/s impacts with auto dt: overlap within the Hertz bound, rebound at the set restitution", "[stiff][contact][impact]") {
  for (double E : {1e7, 1e9, 2e11})
    for (double e : {0.9, 0.5}) {
      const Material m = material(E, 4300, e, 0.0);
      const double v = 20.0;
      const double E_star = E / (2 * (1 - 0.09));
      {
        const Impact r = head_on(m, v);
        const double bound = hertz_max_overlap(E_star, R / 2, sphere_mass(4300, R) / 2, v);
        INFO("pair E " << E << " e " << e << " overlap/R " << r.max_overlap / R << " restitution " << r.restitution);
        CHECK(r.finite);
        CHECK(r.max_overlap <= 1.001 * bound);
        CHECK(std::abs(r.restitution - e) < 0.01 * e);
        CHECK(r.energy_max < 1.0 + 2e-3);
        CHECK(r.momentum_error < 1e-12);
      }
      {
        const Impact r = on_wall(m, v);
        const double bound = hertz_max_overlap(E_star, R, sphere_mass(4300, R), v);  // the wall is of the same material
        INFO("wall E " << E << " e " << e << " overlap/R " << r.max_overlap / R << " restitution " << r.restitution);
        CHECK(r.finite);
        CHECK(r.max_overlap <= 1.001 * bound);
        CHECK(std::abs(r.restitution - e) < 0.01 * e);
        CHECK(r.energy_max < 1.0 + 2e-3);
      }
    }
}

TEST_CASE("stiff: an impact faster than the design speed still rebounds (the auto dt has margin)", "[stiff][contact][impact]") {
  // dt derived for 5 m/s, impact at 20 m/s: fewer steps per contact, still stable and close
  Settings st;
  st.gravity = {0, 0, 0};
  st.auto_dt = true;
  st.design_impact_speed = 5;
  Solver<Hertz> s(table(material(2e11, 4300, 0.8, 0.0)), Walls{}, st);
  s.add_particle({{0.5 - R - 1e-4, 0.5, 0.5}, R, 0, {10, 0, 0}});
  s.add_particle({{0.5 + R + 1e-4, 0.5, 0.5}, R, 0, {-10, 0, 0}});
  const Impact r = run_impact(s, 2 * R, 20, false);
  INFO("restitution " << r.restitution << " steps " << r.steps);
  CHECK(r.finite);
  CHECK(std::abs(r.restitution - 0.8) < 0.02);
  CHECK(r.energy_max < 1.0 + 5e-3);
}

TEST_CASE("stiff: initial overlaps beyond max_initial_overlap are refused, naming the limit", "[stiff][contact][overlap]") {
  Settings st;
  st.gravity = {0, 0, 0};
  st.max_initial_overlap = 0.1;  // 10 % of the smaller radius
  for (double frac : {0.12, 0.5, 1.5}) {
    Solver<Dem> s(table(material(1e7, 2500)), Walls{}, st);
    s.add_particle({{0.4, 0.5, 0.5}, R});
    s.add_particle({{0.4 + 2 * R - frac * R, 0.5, 0.5}, R});
    expect_refusal<ParameterError>([&] { s.prepare(); },
                                   {"parameter 'initial overlap'", "allowed: [0, 0.1", "Settings::max_initial_overlap"});
  }
  // a sphere whose centre lies on a wall: overlap = its radius
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  Solver<Dem> s(table(material(1e7, 2500)), w, st);
  s.add_particle({{0.5, 0.0, 0.5}, R});
  expect_refusal<ParameterError>([&] { s.prepare(); }, {"with wall 0", "allowed: [0, 0.1"});
  // just inside the limit: accepted, and the overlap relaxes without blowing up
  Solver<Dem> ok(table(material(1e7, 2500)), Walls{}, st);
  ok.add_particle({{0.4, 0.5, 0.5}, R});
  ok.add_particle({{0.4 + 2 * R - 0.099 * R, 0.5, 0.5}, R});
  REQUIRE_NOTHROW(ok.prepare());
  const double e0 = ok.contact_energy();
  double emax = 0;
  for (int k = 0; k < 3000; ++k) {
    ok.step();
    emax = std::max(emax, ok.kinetic_energy() + ok.contact_energy());
  }
  CHECK(emax <= e0 * (1 + 1e-3));
  CHECK(norm(ok.momentum()) < 1e-12);
}

TEST_CASE("stiff: size ratio 1:10 and density ratio 1:3 in a periodic box: momentum conserved, energy bounded", "[stiff][contact][polydisperse]") {
  // 60 mm ore (4300 kg/m^3) and 6 mm fines (1433 kg/m^3), random velocities, no gravity, fully
  // periodic: momentum is conserved exactly, KE + elastic only decreases (e < 1, friction)
  for (double E : {1e7, 2e11}) {
    MaterialTable t;
    t.add(material(E, 4300));
    t.add(material(E, 4300.0 / 3.0));
    Settings st;
    st.gravity = {0, 0, 0};
    st.box.hi = {0.3, 0.3, 0.3};
    st.box.periodic = {true, true, true};
    st.auto_dt = true;
    st.design_impact_speed = 3.0;
    Solver<Dem> s(t, Walls{}, st);
    Random rng(11);
    std::vector<std::pair<Vec3, double>> placed;
    auto try_add = [&](double r, std::uint32_t mat, double speed) {
      for (int attempt = 0; attempt < 1000; ++attempt) {
        const Vec3 x{rng.uniform(0, 0.3), rng.uniform(0, 0.3), rng.uniform(0, 0.3)};
        bool free = true;
        for (const auto& [y, ry] : placed) free = free && norm(st.box.separation(x, y)) > r + ry;
        if (!free) continue;
        placed.push_back({x, r});
        s.add_particle({x, r, mat, {speed * rng.normal(), speed * rng.normal(), speed * rng.normal()}});
        return;
      }
    };
    for (int k = 0; k < 12; ++k) try_add(R, 0, 0.5);
    for (int k = 0; k < 150; ++k) try_add(0.1 * R, 1, 1.0);
    s.prepare();
    const Vec3 p0 = s.momentum();
    double pscale = 0;
    for (std::size_t i = 0; i < s.size(); ++i) pscale += s.particles().mass[i] * norm(s.particles().v[i]);
    const double e0 = s.kinetic_energy() + s.contact_energy();
    // the deepest overlap can be no deeper than an undamped head-on impact of the lightest pair
    // (two fines) at twice the fastest start speed
    double vmax = 0;
    for (std::size_t i = 0; i < s.size(); ++i) vmax = std::max(vmax, norm(s.particles().v[i]));
    const double ov_bound = hertz_max_overlap(E / (2 * (1 - 0.09)), 0.05 * R, 0.5 * sphere_mass(4300.0 / 3, 0.1 * R),
                                              2 * vmax) / (0.2 * R);
    double emax = 0, perr = 0, ov = 0;
    std::size_t contacts = 0;
    const int steps = E > 1e8 ? 4000 : 2000;
    for (int k = 0; k < steps; ++k) {
      s.step();
      emax = std::max(emax, s.kinetic_energy() + s.contact_energy());
      perr = std::max(perr, norm(s.momentum() - p0) / pscale);
      ov = std::max(ov, s.contact_stats().max_overlap_ratio);
      contacts += s.contact_stats().contacts;
    }
    INFO("E " << E << " dt " << s.settings().dt << " contacts " << contacts << " max overlap/(Ri+Rj) " << ov
              << " bound " << ov_bound);
    CHECK(contacts > 100);
    CHECK(emax <= e0 * (1 + 1e-3));
    CHECK(s.kinetic_energy() < e0);
    CHECK(perr < 1e-12);
    CHECK(ov < ov_bound);
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(isfinite(s.particles().v[i]));
  }
}
