// SPDX-License-Identifier: MIT
// The gas solver alone (no particles): rest, porous columns and channels against analytic
// solutions, continuity, cut cells, bad input and a solve that does not converge.
#include <catch2/catch.hpp>

#include <burden/fluid/gas.hpp>

#include <cmath>

using namespace burden;
using namespace burden::fluid;

namespace {

double max_speed(const auto& gs, int dim) {
  double u = 0;
  for (int a = 0; a < dim; ++a)
    for (double x : gs.face_velocity(a)) u = std::max(u, std::abs(x));
  return u;
}

Inlet bottom_inlet(double U) {
  Inlet in;
  in.axis = 1;
  in.high_side = false;
  in.lo = {-1e9, 0, -1e9};
  in.hi = {1e9, 0, 1e9};
  in.velocity = U;
  in.temperature = 298.15;
  return in;
}

double abs_sum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += std::abs(x);
  return s;
}

}  // namespace

TEST_CASE("gas at rest without particles stays at rest, with the hydrostatic pressure", "[fluid][gas]") {
  for (bool ideal : {false, true}) {
    GasSettings s;
    s.gas.ideal_gas = ideal;
    Cartesian<2> g({6, 30}, {0, 0, 0}, {0.6, 3.0, 0.1});
    GasSolver<2> gs(g, s);
    for (int k = 1; k <= 50; ++k) gs.advance(0.01, 0.01 * k);
    INFO("ideal gas " << ideal);
    CHECK(max_speed(gs, 2) < 1e-10);
    // hydrostatic: p(y) = p_out + rho g (H - y) for constant density; the ideal gas to 1e-9 of it
    const double H = 3.0, rho = s.gas.rho(s.outlet.pressure, s.gas.temperature);
    for (int j : {0, 10, 29}) {
      const double y = g.center(g.index(3, j)).y;
      const double expect = s.outlet.pressure + rho * 9.81 * (H - y);
      CHECK(gs.pressure()[g.index(3, j)] == Approx(expect).epsilon(ideal ? 1e-6 : 1e-12));
    }
  }
  SECTION("3-D") {
    GasSettings s;
    Cartesian<3> g({4, 8, 4}, {0, 0, 0}, {0.4, 0.8, 0.4});
    GasSolver<3> gs(g, s);
    for (int k = 1; k <= 20; ++k) gs.advance(0.01, 0.01 * k);
    CHECK(max_speed(gs, 3) < 1e-10);
  }
}

TEST_CASE("porous column: Darcy-like pressure gradient eps dp/dy = -beta u + rho eps g, continuity to 1e-8", "[fluid][gas]") {
  for (bool ideal : {false, true}) {
    GasSettings s;
    s.gas.ideal_gas = ideal;
    const double U = 0.8, eps = 0.42, beta = 2500.0;
    s.inlets = {bottom_inlet(U)};
    Cartesian<2> g({8, 40}, {0, 0, 0}, {0.4, 2.0, 0.1});
    GasSolver<2> gs(g, s);
    std::fill(gs.void_fraction().begin(), gs.void_fraction().end(), eps);
    std::fill(gs.drag_coefficient().begin(), gs.drag_coefficient().end(), beta);
    GasSolveReport r;
    const double dt = 0.02;
    for (int k = 1; k <= 30; ++k) r = gs.advance(dt, dt * k);
    const std::size_t c1 = g.index(4, 10), c2 = g.index(4, 30);
    const double dpdy = (gs.pressure()[c2] - gs.pressure()[c1]) / (g.center(c2).y - g.center(c1).y);
    const double rho = gs.density()[g.index(4, 20)];
    const double u = gs.velocity(g.index(4, 20)).y;
    INFO("ideal gas " << ideal << ", dp/dy " << dpdy << ", u " << u);
    // with the ideal gas, the gas expands slightly as the pressure falls: compare with the local u
    CHECK(dpdy == Approx(-beta * u / eps - rho * 9.81).epsilon(ideal ? 2e-3 : 1e-9));
    // the no-slip side walls brake their cells a little (a Brinkman layer far thinner than a cell)
    if (!ideal) CHECK(u == Approx(U / eps).epsilon(1e-5));
    CHECK(r.inlet_mass_flow == Approx(s.gas.rho(gs.pressure()[g.index(4, 0)], 298.15) * U * 0.4 * 0.1).epsilon(1e-7));
    CHECK(std::abs(r.inlet_mass_flow - r.outlet_mass_flow - r.storage_rate) < 1e-8 * r.inlet_mass_flow);
    CHECK(abs_sum(gs.mass_imbalance(dt)) < 1e-8 * r.inlet_mass_flow);
    // a uniform column has (next to) no cross-flow
    for (double x : gs.face_velocity(0)) CHECK(std::abs(x) < 1e-4 * U);
  }
}

TEST_CASE("plane Poiseuille flow: the viscous term and the no-slip walls", "[fluid][gas]") {
  // A 2-D slab mesh is a channel between the walls at x = 0 and x = W (z is averaged over).
  GasSettings s;
  s.gas.ideal_gas = false;
  s.gas.density = 1.0;
  s.gas.viscosity = 0.02;
  s.gravity = {0, 0, 0};
  const double U = 0.01, W = 0.1;  // Re = rho U W / mu = 0.05: develops within a width
  s.inlets = {bottom_inlet(U)};
  const int nx = 20;
  Cartesian<2> g({nx, 60}, {0, 0, 0}, {W, 6 * W, 0.01});
  GasSolver<2> gs(g, s);
  for (int k = 1; k <= 80; ++k) gs.advance(0.05, 0.05 * k);
  // fully developed in the middle: -dp/dy = 12 mu U / W^2
  const std::size_t c1 = g.index(nx / 2, 25), c2 = g.index(nx / 2, 45);
  const double dpdy = (gs.pressure()[c2] - gs.pressure()[c1]) / (g.center(c2).y - g.center(c1).y);
  CHECK(-dpdy == Approx(12 * s.gas.viscosity * U / (W * W)).epsilon(0.01));
  // the parabola u(x) = 6 U x (W - x) / W^2 at the cell centres, within 1 % of the peak
  for (int i = 0; i < nx; ++i) {
    const double x = g.center(g.index(i, 35)).x;
    CHECK(gs.velocity(g.index(i, 35)).y == Approx(6 * U * x * (W - x) / (W * W)).margin(0.01 * 1.5 * U));
  }
}

TEST_CASE("cut cells: an inclined wall closes its faces, and no gas passes them", "[fluid][gas]") {
  GasSettings s;
  s.inlets = {bottom_inlet(1.0)};
  Cartesian<2> g({12, 24}, {0, 0, 0}, {1.2, 2.4, 0.1});
  // a wedge: the right wall leans in from x = 1.2 at the floor to x = 0.6 at the top
  g.cut([](const Vec3& x) { return x.x < 1.2 - 0.25 * x.y; });
  REQUIRE(g.masked_count() > 0);
  GasSolver<2> gs(g, s);
  std::fill(gs.void_fraction().begin(), gs.void_fraction().end(), 0.45);
  std::fill(gs.drag_coefficient().begin(), gs.drag_coefficient().end(), 800.0);
  GasSolveReport r;
  for (int k = 1; k <= 20; ++k) r = gs.advance(0.01, 0.01 * k);
  for (int a = 0; a < 2; ++a)
    for (std::size_t f = 0; f < g.faces(a); ++f)
      if (g.face_open(a, f) == 0.0) CHECK(gs.face_velocity(a)[f] == 0.0);
  CHECK(std::abs(r.inlet_mass_flow - r.outlet_mass_flow - r.storage_rate) < 1e-8 * r.inlet_mass_flow);
  CHECK(abs_sum(gs.mass_imbalance(0.01)) < 1e-8 * r.inlet_mass_flow);
  // the whole floor is open (the wall leans in above it); the density varies by the cells' pressure
  CHECK(r.inlet_mass_flow == Approx(gs.density()[0] * 1.0 * 1.2 * 0.1).epsilon(5e-3));
}

TEST_CASE("the inlet at its temperature: ideal-gas density and mass flow", "[fluid][gas]") {
  GasSettings s;
  s.gas.temperature = 298.15;
  Inlet in = bottom_inlet(2.0);
  in.temperature = 1273.15;
  s.inlets = {in};
  Cartesian<2> g({4, 10}, {0, 0, 0}, {0.4, 1.0, 0.1});
  GasSolver<2> gs(g, s);
  const auto r = gs.advance(0.01, 0.01);
  const double p0 = gs.pressure()[g.index(0, 0)];
  CHECK(r.inlet_mass_flow == Approx(p0 * s.gas.molar_mass / (GasProperties::gas_constant * 1273.15) * 2.0 * 0.4 * 0.1).epsilon(1e-9));
  CHECK(gs.density()[g.index(0, 5)] == Approx(gs.pressure()[g.index(0, 5)] * s.gas.molar_mass / (GasProperties::gas_constant * 298.15)));
}

TEST_CASE("an inlet switches on at its start time", "[fluid][gas]") {
  GasSettings s;
  Inlet in = bottom_inlet(1.0);
  in.start_time = 0.1;
  s.inlets = {in};
  Cartesian<2> g({4, 8}, {0, 0, 0}, {0.4, 0.8, 0.1});
  GasSolver<2> gs(g, s);
  CHECK(gs.advance(0.05, 0.05).inlet_mass_flow == 0.0);
  CHECK(gs.advance(0.05, 0.10).inlet_mass_flow > 0.0);
}

TEST_CASE("gas bad input names the parameter", "[fluid][gas][bad input]") {
  Cartesian<2> g({4, 8}, {0, 0, 0}, {0.4, 0.8, 0.1});
  auto throws_param = [&](GasSettings s, const std::string& name) {
    try {
      GasSolver<2> gs(g, s);
      FAIL("no exception for " << name);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == name);
      CHECK(std::string(e.what()).find("allowed") != std::string::npos);
    }
  };
  GasSettings s;
  s.gas.viscosity = 0;
  throws_param(s, "gas.viscosity");
  s = {};
  s.gas.density = -1;
  throws_param(s, "gas.density");
  s = {};
  s.gas.temperature = 0;
  throws_param(s, "gas.temperature");
  s = {};
  Inlet in = bottom_inlet(1.0);
  in.lo = {5, 0, 0};
  in.hi = {6, 0, 1};  // beside the mesh
  s.inlets = {in};
  throws_param(s, "gas.inlets[0]");
  s = {};
  in = bottom_inlet(1.0);
  in.axis = 2;  // a 2-D mesh has no z faces
  s.inlets = {in};
  throws_param(s, "gas.inlets[0].axis");
  s = {};
  in = bottom_inlet(1.0);
  in.temperature = -3;
  s.inlets = {in};
  throws_param(s, "gas.inlets[0].temperature");
  s = {};
  s.outlet.pressure = 0;
  throws_param(s, "gas.outlet.pressure");
  s = {};
  s.solver.relax_velocity = 0;
  throws_param(s, "gas.relax_velocity");
  SECTION("an inlet on blocked cells") {
    Cartesian<2> cut = g;
    cut.cut([](const Vec3& x) { return x.x > 0.2; });  // the left half is solid
    GasSettings t;
    Inlet left = bottom_inlet(1.0);
    left.lo = {0, 0, 0};
    left.hi = {0.15, 0, 1};
    t.inlets = {left};
    CHECK_THROWS_AS(GasSolver<2>(cut, t), ParameterError);
  }
  SECTION("an outlet with no open face") {
    Cartesian<2> cut = g;
    cut.cut([](const Vec3& x) { return x.y < 0.7; });
    CHECK_THROWS_AS(GasSolver<2>(cut, GasSettings{}), ParameterError);
  }
}

TEST_CASE("a gas solve that does not converge reports its residuals and keeps the last converged fields", "[fluid][gas]") {
  GasSettings s;
  s.inlets = {bottom_inlet(3.0)};
  s.solver.max_iterations = 2;
  Cartesian<2> g({6, 12}, {0, 0, 0}, {0.6, 1.2, 0.1});
  GasSolver<2> gs(g, s);
  const auto p0 = gs.pressure();
  try {
    gs.advance(0.5, 0.5);
    FAIL("expected ConvergenceError");
  } catch (const ConvergenceError& e) {
    CHECK(e.iterations() == 2);
    CHECK(e.mass_residual() > 0);
    CHECK(std::string(e.what()).find("residual") != std::string::npos);
  }
  CHECK(gs.pressure() == p0);
  for (double u : gs.face_velocity(0)) CHECK(u == 0.0);
}

TEST_CASE("gas energy: hot inflow heats the column, enthalpy balances, exchange with a fixed-temperature bed", "[fluid][gas][energy]") {
  GasSettings s;
  s.energy = true;
  s.gas.temperature = 298.15;
  Inlet in = bottom_inlet(0.5);
  in.temperature = 1273.15;
  s.inlets = {in};
  Cartesian<2> g({4, 20}, {0, 0, 0}, {0.4, 2.0, 0.1});
  GasSolver<2> gs(g, s);
  std::fill(gs.void_fraction().begin(), gs.void_fraction().end(), 0.4);
  std::fill(gs.drag_coefficient().begin(), gs.drag_coefficient().end(), 1000.0);
  // a bed held at 400 K exchanging G = 2 W/K per cell
  std::fill(gs.exchange_conductance().begin(), gs.exchange_conductance().end(), 2.0);
  std::fill(gs.exchange_source().begin(), gs.exchange_source().end(), 2.0 * 400.0);
  const double dt = 0.05;
  double in_sum = 0, out_sum = 0, store_sum = 0, hx_sum = 0;
  GasSolveReport r;
  for (int k = 1; k <= 400; ++k) {
    r = gs.advance(dt, dt * k);
    in_sum += r.enthalpy_in * dt;
    out_sum += r.enthalpy_out * dt;
    store_sum += r.energy_storage_rate * dt;
    hx_sum += r.heat_to_particles * dt;
    // each step balances: in - out = storage + heat to the bed
    CHECK(std::abs(r.enthalpy_in - r.enthalpy_out - r.energy_storage_rate - r.heat_to_particles) <
          1e-8 * r.enthalpy_in);
  }
  CHECK(std::abs(in_sum - out_sum - store_sum - hx_sum) < 1e-8 * in_sum);
  // steady: along the column the gas cools towards the bed as exp(-G y / (m_dot c dy)) per cell
  const double mdot_col = r.inlet_mass_flow / 4, c = s.gas.heat_capacity;
  const double T0 = gs.temperature()[g.index(1, 4)], T1 = gs.temperature()[g.index(1, 5)];
  // upwind per cell: mdot c (T_up - T) = G (T - 400)  =>  (T - 400) = (T_up - 400) / (1 + G/(mdot c))
  CHECK((T1 - 400.0) == Approx((T0 - 400.0) / (1.0 + 2.0 / (mdot_col * c))).epsilon(1e-3));
  CHECK(gs.temperature()[g.index(1, 0)] > gs.temperature()[g.index(1, 19)]);
}

TEST_CASE("fluid-wall convection: hot walls heat still gas, the walls' heat is booked", "[fluid][gas][energy]") {
  GasSettings s;
  s.energy = true;
  s.gas.ideal_gas = false;
  s.gas.temperature = 300.0;
  s.wall_temperature = 600.0;
  Cartesian<2> g({4, 4}, {0, 0, 0}, {0.4, 0.4, 0.1});
  GasSolver<2> gs(g, s);
  double stored = 0, from_walls = 0;
  const double dt = 0.1;
  for (int k = 1; k <= 50; ++k) {
    const auto r = gs.advance(dt, dt * k);
    CHECK(std::abs(r.energy_storage_rate - r.heat_from_walls) < 1e-8 * std::abs(r.heat_from_walls) + 1e-12);
    stored += r.energy_storage_rate * dt;
    from_walls += r.heat_from_walls * dt;
  }
  // every cell warms towards the walls, the corner cells (two walls) fastest, none past 600 K
  CHECK(gs.temperature()[g.index(0, 0)] > gs.temperature()[g.index(1, 1)]);
  for (double T : gs.temperature()) {
    CHECK(T > 300.0);
    CHECK(T < 600.0);
  }
  CHECK(stored == Approx(from_walls).epsilon(1e-8));
  SECTION("adiabatic by default") {
    GasSettings a = s;
    a.wall_temperature = std::numeric_limits<double>::quiet_NaN();
    GasSolver<2> ga(g, a);
    ga.advance(dt, dt);
    for (double T : ga.temperature()) CHECK(T == Approx(300.0).epsilon(1e-12));
  }
}

TEST_CASE("gas energy: an ideal gas cooled by a bed contracts, draws gas back in through the outlet, and its books close", "[fluid][gas][energy]") {
  // No inlet: the hot gas gives its heat to a cold bed, grows denser and pulls gas in through the
  // outlet. That backflow brings the outlet cell's own temperature; the equation and the books
  // must count it the same way (they did not: a 14 % gap in an ideal-gas slot run).
  GasSettings s;
  s.energy = true;
  s.gas.ideal_gas = true;
  s.gas.temperature = 1273.15;
  Cartesian<2> g({4, 10}, {0, 0, 0}, {0.4, 1.0, 0.1});
  GasSolver<2> gs(g, s);
  std::fill(gs.void_fraction().begin(), gs.void_fraction().end(), 0.4);
  std::fill(gs.drag_coefficient().begin(), gs.drag_coefficient().end(), 1000.0);
  std::fill(gs.exchange_conductance().begin(), gs.exchange_conductance().end(), 0.5);
  std::fill(gs.exchange_source().begin(), gs.exchange_source().end(), 0.5 * 300.0);
  const double dt = 0.05;
  double in_minus_out = 0, store = 0, hx = 0, drawn_in = 0;
  for (int k = 1; k <= 100; ++k) {
    const auto r = gs.advance(dt, dt * k);
    const double scale = std::abs(r.heat_to_particles) + std::abs(r.enthalpy_out) + 1e-12;
    CHECK(std::abs(r.enthalpy_in - r.enthalpy_out - r.energy_storage_rate - r.heat_to_particles) < 1e-8 * scale);
    in_minus_out += (r.enthalpy_in - r.enthalpy_out) * dt;
    store += r.energy_storage_rate * dt;
    hx += r.heat_to_particles * dt;
    drawn_in -= r.outlet_mass_flow * dt;
  }
  CHECK(drawn_in > 0.0);  // the case does exercise backflow
  CHECK(hx > 0.0);
  CHECK(std::abs(in_minus_out - store - hx) < 1e-8 * hx);
  for (double T : gs.temperature()) {
    CHECK(T > 300.0);
    CHECK(T < 1273.15 + 1e-9);
  }
}
