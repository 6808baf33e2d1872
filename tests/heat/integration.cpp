// SPDX-License-Identifier: MIT
// Heat transfer through the solver: the lumped particle in hot gas, two spheres in contact,
// one collision, radiative cooling, a heated bed's energy balance, and the stiff cases.
#include <catch2/catch.hpp>

#include "common.hpp"

#include <burden/burden.hpp>

#include <cmath>
#include <numbers>

using namespace burden;
using heat_test::one_material;

namespace {

double volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

fluid::Inlet bottom_inlet(double U, double T, double w) {
  fluid::Inlet in;
  in.axis = 1;
  in.lo = {0, 0, 0};
  in.hi = {w, 0, w};
  in.velocity = U;
  in.temperature = T;
  return in;
}

struct Conv {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<3>;
  using heat = heat::Transfer<heat::NusseltThesis>;
};

}  // namespace

TEST_CASE("a particle in gas of fixed temperature and velocity heats as the lumped-capacitance solution", "[heat][integration]") {
  // 10 mm sphere with the thesis's c_p = 6 J/(kg K) in a 1273 K gas at 1 m/s: tau = C/G ~ 0.3 s.
  // The gas column carries ~600 times the particle's conductance, so the gas barely cools.
  const double r = 0.005, rho = 2500, cp = 6;
  Settings st;
  st.box.hi = {0.1, 0.4, 0.1};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.heat.initial_temperature = 298.15;
  fluid::GasSettings gs;
  gs.gas.ideal_gas = false;
  gs.gas.temperature = 1273.15;
  gs.gravity = {0, 0, 0};
  gs.inlets = {bottom_inlet(1.0, 1273.15, 0.1)};
  fluid::CouplingSettings cs;
  cs.interval = 5;
  using S = Solver<Conv>;
  S s(one_material(rho, cp, 10), Walls{}, st, S::coupling_type(fluid::Cartesian<3>({1, 4, 1}, {0, 0, 0}, {0.1, 0.4, 0.1}), gs, cs));
  s.add_particle({{0.05, 0.15, 0.05}, r, 0, {}, {}, true});
  s.prepare();
  const auto& g = s.gas();
  const std::size_t c = 1;
  const double slip = norm(g.velocity(c));
  const heat::ConvectionInput in{2 * r, g.void_fraction()[c], slip, g.density()[c], gs.gas.viscosity, gs.gas.conductivity, gs.gas.prandtl};
  const double G = heat::NusseltThesis{}.conductance(in);
  const double C = rho * volume(r) * cp;
  const double tau = C / G;
  INFO("tau " << tau << " s, Nu " << heat::NusseltThesis{}.nusselt(in));
  const auto& T = s.particles().get<field::Temperature>();
  // the first exchange saw the gas still at rest (the coefficients lag one interval): start the
  // analytic curve once the flow is there
  s.run(static_cast<std::uint64_t>(cs.interval));
  const double t1 = s.time(), T1 = T[0];
  for (double t_end : {0.5 * tau, tau, 3 * tau}) {
    while (s.time() < t1 + t_end - 1e-12) s.step();
    const double Tg = g.temperature()[c];
    const double expect = Tg + (T1 - Tg) * std::exp(-G * (s.time() - t1) / C);
    CHECK(T[0] == Approx(expect).epsilon(0.005));
    CHECK(std::abs(Tg - 1273.15) < 0.01 * (1273.15 - 298.15));
  }
}

TEST_CASE("two spheres in static contact: the heat flow of eq. 3.20 and the analytic relaxation", "[heat][integration]") {
  struct Cond {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::StaticConduction>;
  };
  const double r = 0.03, rho = 2500, cp = 1, k = 5;  // relaxation time 3.6 s
  Settings st;
  st.box.hi = {0.3, 0.3, 0.3};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.max_initial_overlap = 0.1;
  Solver<Cond> s(one_material(rho, cp, k), Walls{}, st);
  const double overlap = 1e-3;
  s.add_particle({{0.1, 0.15, 0.15}, r, 0, {}, {}, true, 1000.0});
  s.add_particle({{0.1 + 2 * r - overlap, 0.15, 0.15}, r, 0, {}, {}, true, 400.0});
  s.prepare();
  const double rc = std::sqrt(0.5 * r * overlap);
  const double G = 4 * rc / (2.0 / k);  // eq. 3.20
  const double C = rho * volume(r) * cp;
  const double rate = G * 2.0 / C;      // d(dT)/dt = -G (1/C_i + 1/C_j) dT
  const auto& T = s.particles().get<field::Temperature>();
  s.step();
  // the booked heat flow is eq. 3.20 at the updated temperatures
  CHECK(s.particles().get<field::HeatFlow>()[0] == Approx(G * (T[1] - T[0])).epsilon(1e-9));
  const double t_end = 1.0 / rate;  // one relaxation time, 3600 steps
  while (s.time() < t_end - 1e-12) s.step();
  const double dT = T[0] - T[1];
  // backward Euler at rate dt = x: error x/2 per relaxation time
  CHECK(dT == Approx(600.0 * std::exp(-rate * s.time())).epsilon(0.5 * rate * st.dt + 1e-4));
  CHECK(T[0] + T[1] == Approx(1400.0).epsilon(1e-10));  // energy conserved to round-off
}

TEST_CASE("one collision passes the heat of eq. 3.21 over the contact", "[heat][integration]") {
  struct Coll {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::CollisionalConduction>;
  };
  const double r = 0.01, rho = 2500, cp = 1e6, k = 20;  // huge capacity: temperatures stay put
  Settings st;
  st.box.hi = {0.2, 0.2, 0.2};
  st.gravity = {0, 0, 0};
  st.dt = 2e-6;
  auto mat = one_material(rho, cp, k, 1e8);
  Solver<Coll> s(mat, Walls{}, st);
  const double v = 1.0;
  s.add_particle({{0.08, 0.1, 0.1}, r, 0, {0.5 * v, 0, 0}, {}, false, 1000.0});
  s.add_particle({{0.08 + 2 * r + 1e-5, 0.1, 0.1}, r, 0, {-0.5 * v, 0, 0}, {}, false, 400.0});
  s.prepare();
  const auto& T = s.particles().get<field::Temperature>();
  double contact_time = 0;
  for (int k2 = 0; k2 < 20000; ++k2) {
    s.step();
    if (s.contact_stats().contacts) contact_time += st.dt;
    else if (contact_time > 0) break;
  }
  REQUIRE(contact_time > 0);
  const double m = rho * volume(r), C = m * cp;
  const double heat = (1000.0 - T[0]) * C;
  const double m_eff = 0.5 * m, r_eff = 0.5 * r;
  const double E = mix(mat[0], mat[0]).E_star;
  const double tc = heat::CollisionalConduction::collision_time(m_eff, E, r_eff, v);
  const double rc = heat::CollisionalConduction::max_contact_radius(m_eff, E, r_eff, v);
  const double G = heat::CollisionalConduction{}.conductance({rc, tc, rho, cp, k, rho, cp, k});
  const double expect = heat::CollisionalConduction::heat_of_contact(G, 0.0, tc, contact_time, 600.0);
  INFO("t_c " << tc << " s, measured contact " << contact_time << " s");
  CHECK(heat == Approx(expect).epsilon(0.02));
  CHECK((T[1] - 400.0) * C == Approx(heat).epsilon(1e-6));  // what one lost the other gained
}

TEST_CASE("radiation from a particle to a uniform environment follows the analytic cooling curve", "[heat][integration]") {
  struct Rad {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::Radiation>;
  };
  const double r = 0.01, rho = 2500, cp = 50, e = 0.8, Tenv = 300, T0 = 1500;
  Settings st;
  st.box.hi = {0.2, 0.2, 0.2};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.heat.ambient_temperature = Tenv;
  st.heat.ambient_void_fraction = 1.0;  // nothing but the environment around it
  auto mat = one_material(rho, cp, 10);
  Solver<Rad> s(mat, Walls{}, st);
  s.add_particle({{0.1, 0.1, 0.1}, r, 0, {}, {}, true, T0});
  const double C = rho * volume(r) * cp, A = 4 * std::numbers::pi * r * r, sigma = 5.670374419e-8;
  // t(T) = C/(4 sigma e A Te^3) [ln((T+Te)/(T-Te)) + 2 atan(T/Te)] - (same at T0)
  auto t_of = [&](double T) {
    return C / (4 * sigma * e * A * Tenv * Tenv * Tenv) *
           (std::log((T + Tenv) / (T - Tenv)) + 2 * std::atan(T / Tenv) - std::log((T0 + Tenv) / (T0 - Tenv)) -
            2 * std::atan(T0 / Tenv));
  };
  const auto& T = s.particles().get<field::Temperature>();
  for (double target : {1200.0, 900.0, 600.0}) {
    const double t = t_of(target);
    while (s.time() < t - 1e-12) s.step();
    // temperature at the analytic time, within 0.5 %
    CHECK(T[0] == Approx(target).epsilon(0.005));
  }
}

TEST_CASE("a heated bed: energy carried in by the gas = carried out + stored in gas and particles", "[heat][integration]") {
  struct Bed {
    using contact = contact::ThesisLaw;
    using drag = drag::DiFelice;
    using grid = fluid::Cartesian<3>;
    using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::ParticleFluidParticle>;
  };
  const double r = 0.01, rho = 2500, cp = 20, k = 10, W = 0.12, H = 0.36;
  Settings st;
  st.box.hi = {W, H, W};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.max_initial_overlap = 0.1;
  fluid::GasSettings gs;
  gs.inlets = {bottom_inlet(0.5, 1273.15, W)};
  fluid::CouplingSettings cs;
  cs.interval = 10;
  using S = Solver<Bed>;
  S s(one_material(rho, cp, k), Walls{}, st, S::coupling_type(fluid::Cartesian<3>({3, 9, 3}, {0, 0, 0}, {W, H, W}), gs, cs));
  // a simple cubic stack of touching frozen spheres in the lower half (small overlaps conduct)
  const double a = 2 * r * 0.999;
  for (double y = r; y < 0.5 * H; y += a)
    for (double x = r; x < W - r + 1e-9; x += a)
      for (double z = r; z < W - r + 1e-9; z += a) s.add_particle({{x, y, z}, r, 0, {}, {}, true});
  s.prepare();
  const auto& p = s.particles();
  auto particle_energy = [&] {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * cp * p.get<field::Temperature>()[i];
    return e;
  };
  const double e0 = particle_energy();
  const double dt_gas = st.dt * cs.interval;
  // the exchange at prepare() already advanced the gas over the first interval
  const auto& r0 = s.coupling().last_report().gas;
  double in = r0.enthalpy_in * dt_gas, out = r0.enthalpy_out * dt_gas, gas_store = r0.energy_storage_rate * dt_gas;
  for (int k2 = 0; k2 < 300; ++k2) {
    s.run(static_cast<std::uint64_t>(cs.interval));
    const auto& r2 = s.coupling().last_report().gas;
    in += r2.enthalpy_in * dt_gas;
    out += r2.enthalpy_out * dt_gas;
    gas_store += r2.energy_storage_rate * dt_gas;
  }
  // the heat the gas gave at the last exchange is still on its way (held over the next interval)
  double in_flight = 0;
  for (double q : p.get<field::GasHeat>()) in_flight += q * dt_gas;
  const double stored = particle_energy() - e0;
  INFO("in " << in << " J, out " << out << " J, gas " << gas_store << " J, particles " << stored << " J, in flight "
             << in_flight << " J");
  REQUIRE(stored > 0.05 * (in - out));
  CHECK(std::abs(in - out - gas_store - stored - in_flight) < 1e-6 * in);
  CHECK(std::abs(in - out - gas_store - stored) < 0.005 * (in - out));
}

TEST_CASE("stiff: the thesis's 6 J/(kg K) particles and 6 mm fines in a 60 mm bed stay stable at the thesis's time step", "[heat][integration][stiff]") {
  struct Stiff {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::StaticConduction, heat::ParticleFluidParticle, heat::Radiation>;
  };
  Material ore;
  ore.density = 4300;
  ore.heat_capacity = 6;
  ore.conductivity = 80;
  MaterialTable t;
  t.add(ore);
  Settings st;
  st.box.hi = {0.4, 0.4, 0.4};
  st.dt = 7.5e-5;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.max_initial_overlap = 0.2;
  st.heat.ambient_temperature = 1273.15;
  Solver<Stiff> s(t, Walls{}, st);
  // a 60 mm sphere with four 6 mm fines pressed into it, hot and cold
  s.add_particle({{0.2, 0.2, 0.2}, 0.03, 0, {}, {}, true, 298.15});
  const double d = 0.03 + 0.003 - 3e-4;
  const Vec3 dirs[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  for (const Vec3& u : dirs) s.add_particle({Vec3{0.2, 0.2, 0.2} + d * u, 0.003, 0, {}, {}, true, 1773.15});
  double e_min = 1e300, e_max = 0;
  const auto& T = s.particles().get<field::Temperature>();
  for (int k2 = 0; k2 < 4000; ++k2) {
    s.step();
    for (double x : T) {
      e_min = std::min(e_min, x);
      e_max = std::max(e_max, x);
    }
  }
  // no overshoot: every temperature stays within the initial and the environment's range
  CHECK(e_min >= 298.15 - 1e-9);
  CHECK(e_max <= 1773.15 + 1e-9);
  for (double x : T) CHECK(std::isfinite(x));
  // the fines (G dt / C ~ 10 per step for conduction alone) reached the big sphere's level
  CHECK(std::abs(T[1] - T[0]) < 0.05 * 1475.0);
}

TEST_CASE("heat bad input: non-positive capacity or conductivity, emissivity outside [0, 1], T <= 0", "[heat][bad input]") {
  struct Cond {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::StaticConduction>;
  };
  Material m;
  m.heat_capacity = 0;
  CHECK_THROWS_AS(m.validate(), ParameterError);
  m = {};
  m.conductivity = -1;
  CHECK_THROWS_AS(m.validate(), ParameterError);
  m = {};
  m.emissivity = 1.2;
  try {
    m.validate();
    FAIL("no exception");
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == "material.emissivity");
  }
  Settings st;
  st.check_time_step = false;
  Solver<Cond> s(one_material(2500, 1000, 1), Walls{}, st);
  try {
    s.add_particle({{0.5, 0.5, 0.5}, 0.01, 0, {}, {}, false, 0.0});
    FAIL("no exception");
  } catch (const ParameterError& e) {
    CHECK(e.parameter() == "particle.temperature");
  }
  st.heat.interval = 0;
  CHECK_THROWS_AS(Solver<Cond>(one_material(2500, 1000, 1), Walls{}, st), ParameterError);
}

TEST_CASE("thermal interval: updates every N DEM steps, and the error that carries", "[heat][integration][interval]") {
  struct Cond {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::StaticConduction>;
  };
  const double r = 0.03, rho = 2500, cp = 1, k = 5, overlap = 1e-3;  // tau = 3.6 s
  const double rc = std::sqrt(0.5 * r * overlap), G = 4 * rc / (2.0 / k), C = rho * volume(r) * cp;
  const double rate = 2 * G / C, t_end = 1.0 / rate;  // one relaxation time
  double previous = 0;
  for (int interval : {1, 10, 100}) {
    Settings st;
    st.box.hi = {0.3, 0.3, 0.3};
    st.dt = 1e-3;
    st.check_time_step = false;
    st.gravity = {0, 0, 0};
    st.max_initial_overlap = 0.1;
    st.heat.interval = interval;
    Solver<Cond> s(one_material(rho, cp, k), Walls{}, st);
    s.add_particle({{0.1, 0.15, 0.15}, r, 0, {}, {}, true, 1000.0});
    s.add_particle({{0.1 + 2 * r - overlap, 0.15, 0.15}, r, 0, {}, {}, true, 400.0});
    // stop right after a thermal update, at about one relaxation time
    while (s.time() < t_end - 1e-12 || s.step_count() % static_cast<std::uint64_t>(interval) != 0) s.step();
    const auto& T = s.particles().get<field::Temperature>();
    const double err = (T[0] - T[1]) / (600.0 * std::exp(-rate * s.time())) - 1.0;
    const double x = rate * st.dt * interval;  // rate x thermal step
    const double n = double(s.step_count() / static_cast<std::uint64_t>(interval));
    INFO("interval " << interval << ": rate x dt_th " << x << ", relative error after one tau " << err);
    // backward Euler: (1 + x)^-n against exp(-n x), error ~ x/2 per relaxation time
    CHECK(err == Approx(std::exp(n * x) * std::pow(1.0 + x, -n) - 1.0).epsilon(1e-6).margin(1e-9));
    CHECK(err >= previous);
    previous = err;
    CHECK(T[0] + T[1] == Approx(1400.0).epsilon(1e-10));  // conserved at any interval
  }
}

TEST_CASE("the thermal solve leaves Eigen's own thread setting as it found it", "[heat][integration]") {
  struct Cond {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::StaticConduction>;
  };
  Settings st;
  st.box.hi = {0.3, 0.3, 0.3};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.threads = 1;
  Solver<Cond> s(one_material(2500, 1, 5), Walls{}, st);
  s.add_particle({{0.1, 0.15, 0.15}, 0.03, 0, {}, {}, true, 1000.0});
  s.add_particle({{0.159, 0.15, 0.15}, 0.03, 0, {}, {}, true, 400.0});
  s.prepare();
#ifdef EIGEN_HAS_OPENMP  // this test is linked with OpenMP where the build has it (CMakeLists.txt)
  const int before = Eigen::nbThreads();
  Eigen::setNbThreads(before + 2);  // a user's own setting, whatever it is
  for (int k = 0; k < 3; ++k) s.step();
  CHECK(Eigen::nbThreads() == before + 2);
  Eigen::setNbThreads(before);
#else
  WARN("built without OpenMP: Eigen has one thread, nothing to hold");
#endif
}
