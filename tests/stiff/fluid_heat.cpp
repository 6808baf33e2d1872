// SPDX-License-Identifier: MIT
// Stiff and extreme cases of the gas and the heat (issue 6): void fraction near 0 and 1 in gas
// cells (the clamp), particle Reynolds numbers 0 .. 1e5 for every drag law and Nusselt
// correlation, temperatures 25 C .. 1500 C with radiation and heat capacities 6 .. 1000 J/(kg K)
// (the implicit thermal update keeps every temperature between the system's extremes).
#include "common.hpp"

#include <limits>
#include <vector>

using namespace stiff_test;

namespace {
std::vector<double> res() {  // 0 and 1e-8 .. 1e5
  std::vector<double> v{0.0};
  for (double lr = -8; lr <= 5.0001; lr += 0.05) v.push_back(std::pow(10.0, lr));
  return v;
}
const std::vector<double> voids{1e-3, 0.05, 0.25, 0.4, 0.6, 0.799999, 0.8, 0.95, 0.999999, 1.0};
constexpr double rho_g = 1.2, mu_g = 1.8e-5, d_p = 0.006;
double slip_for(double re, double eps) { return re * mu_g / (rho_g * d_p * eps); }

template <class L>
void check_drag(const L& law, const char* label) {
  for (double eps : voids) {
    double last_f = -1, last_K = 0;
    for (double re : res()) {
      const drag::Input in{d_p, eps, slip_for(re, eps), rho_g, mu_g};
      const double K = law.coefficient(in), f = drag::force(law, in);
      INFO(label << " eps " << eps << " Re " << re << " K " << K);
      REQUIRE(std::isfinite(K));
      CHECK(K > 0.0);
      CHECK(std::isfinite(f));
      CHECK(f > last_f);  // the drag force grows with the slip
      if (re == 0.0) CHECK(f == 0.0);
      last_f = f;
      last_K = K;
    }
    (void)last_K;
  }
}

template <class L>
void check_nusselt(const L& law, const char* label) {
  for (double eps : voids) {
    double last = 0;
    for (double re : res()) {
      const heat::ConvectionInput in{d_p, eps, slip_for(re, eps), rho_g, mu_g, 0.0262, 0.712};
      const double nu = law.nusselt(in), G = law.conductance(in);
      INFO(label << " eps " << eps << " Re " << re << " Nu " << nu);
      REQUIRE(std::isfinite(nu));
      CHECK(std::isfinite(G));
      CHECK(nu > 0.0);
      CHECK(G > 0.0);
      CHECK(nu >= last);  // non-decreasing in Re
      last = nu;
    }
  }
}
}  // namespace

TEST_CASE("stiff: every drag law at Re 0 .. 1e5 and eps 1e-3 .. 1: K finite and positive, force monotone in Re", "[stiff][drag]") {
  check_drag(drag::DiFelice{}, "di_felice");
  check_drag(drag::DiFelice{drag::DiFelice::Exponent::eq_3_7}, "di_felice eq 3.7");
  check_drag(drag::ErgunWenYu{}, "ergun_wen_yu");
  check_drag(drag::Beetstra{}, "beetstra");
}

TEST_CASE("stiff: every Nusselt correlation at Re 0 .. 1e5 and eps 1e-3 .. 1: finite, positive, non-decreasing in Re", "[stiff][heat][convection]") {
  check_nusselt(heat::NusseltThesis{}, "thesis");
  check_nusselt(heat::RanzMarshall{}, "ranz_marshall");
  check_nusselt(heat::Gunn{}, "gunn");
}

TEST_CASE("stiff: the void fraction clamp near 0 and at 1; eps_min outside (0, 1) refused", "[stiff][fluid][porosity]") {
  fluid::Cartesian<3> g({2, 2, 2}, {0, 0, 0}, {0.2, 0.2, 0.2});
  const double V = g.volume();
  std::vector<double> solid(g.size(), 0.0), eps;
  solid[0] = 3.0 * V;        // more solid than the cell holds: eps would be -2
  solid[1] = 0.999999 * V;   // eps would be 1e-6
  solid[2] = 1e-12 * V;      // practically empty
  fluid::PorosityClamp clamp;
  fluid::void_fraction_from_solid(g, std::span<const double>(solid), clamp, eps);
  CHECK(eps[0] == clamp.eps_min);
  CHECK(eps[1] == clamp.eps_min);
  CHECK(eps[2] == Approx(1.0).margin(1e-11));
  CHECK(eps[3] == 1.0);
  for (double e : eps) CHECK((e >= clamp.eps_min && e <= 1.0));
  for (double bad : {0.0, 1.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    fluid::PorosityClamp c;
    c.eps_min = bad;
    expect_refusal<ParameterError>([&] { fluid::void_fraction_from_solid(g, std::span<const double>(solid), c, eps); },
                                   {"parameter 'porosity.eps_min'", "allowed: (0, 1)"});
  }
  // the smallest clamp allowed still gives a finite drag in every law
  fluid::PorosityClamp tiny;
  tiny.eps_min = 1e-6;
  fluid::void_fraction_from_solid(g, std::span<const double>(solid), tiny, eps);
  CHECK(eps[0] == 1e-6);
  for (double e : {eps[0], eps[1]}) {
    const drag::Input in{0.06, e, 2.0, 1.2, 1.8e-5};
    CHECK(std::isfinite(drag::DiFelice{}.coefficient(in)));
    CHECK(std::isfinite(drag::ErgunWenYu{}.coefficient(in)));
    CHECK(std::isfinite(drag::Beetstra{}.coefficient(in)));
  }
}

namespace {
template <class Map>
struct Packed {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<3>;
  using porosity = Map;
};
}  // namespace

TEST_CASE("stiff: a coupled run with cells packed beyond their volume (eps clamped) and empty cells (eps = 1)", "[stiff][fluid][coupling]") {
  // 0.2 m cube, 4 x 4 x 4 cells of 50 mm; 60 mm spheres in the lower half, several centres per
  // cell (the centroid map piles them up: eps would be negative), the upper half empty
  using S = Solver<Packed<fluid::Centroid>>;
  Settings st;
  st.box.hi = {0.2, 0.4, 0.2};
  st.auto_dt = true;
  st.design_impact_speed = 2.0;
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  fluid::GasSettings gs;
  fluid::Inlet in;
  in.axis = 1;
  in.lo = {0, 0, 0};
  in.hi = {0.2, 0, 0.2};
  in.velocity = 1.0;
  in.temperature = 298.15;
  gs.inlets = {in};
  fluid::CouplingSettings cs;
  cs.interval = 5;
  S s(table(material(1e7, 2500)), w, st, S::coupling_type(fluid::Cartesian<3>({4, 8, 4}, {0, 0, 0}, {0.2, 0.4, 0.2}), gs, cs));
  for (double x = 0.031; x < 0.2 - 0.03; x += 0.0605)
    for (double y = 0.031; y < 0.12; y += 0.0605)
      for (double z = 0.031; z < 0.2 - 0.03; z += 0.0605) s.add_particle({{x, y, z}, 0.03});
  s.prepare();
  const auto& eps = s.gas().void_fraction();
  double eps_lo = 1, eps_hi = 0;
  for (double e : eps) { eps_lo = std::min(eps_lo, e); eps_hi = std::max(eps_hi, e); }
  INFO("eps " << eps_lo << " .. " << eps_hi << ", dt " << s.settings().dt);
  CHECK(eps_lo == cs.clamp.eps_min);  // some cell is over-full and clamped
  CHECK(eps_hi == 1.0);               // the empty cells
  const double m0 = [&] { double m = 0; for (double x : s.particles().mass) m += x; return m; }();
  for (int k = 0; k < 400; ++k) s.step();
  const auto& r = s.coupling().last_report();
  CHECK(std::isfinite(r.particle_force.y));
  CHECK(r.particle_force.y > 0);  // the gas pushes the bed up
  // the drag is exchanged exactly between the phases
  CHECK(norm(r.drag_on_particles - r.drag_of_cells) < 1e-9 * norm(r.drag_on_particles));
  CHECK(norm(r.particle_force + r.gas_reaction) < 1e-9 * norm(r.particle_force));
  // the gas's mass balance closes: in = out + storage
  CHECK(std::abs(r.gas.inlet_mass_flow - r.gas.outlet_mass_flow - r.gas.storage_rate) < 1e-6 * r.gas.inlet_mass_flow);
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(isfinite(s.particles().v[i]));
  double m1 = 0;
  for (double x : s.particles().mass) m1 += x;
  CHECK(m1 == m0);
}

TEST_CASE("stiff: a gas step too long for the drag on fines is refused naming the interval that works", "[stiff][fluid][coupling]") {
  // 6 mm fines in a dense-gas clamp cell: K dt_gas / m far above 1
  using S = Solver<Packed<fluid::DividedVolume>>;
  Settings st;
  st.box.hi = {0.2, 0.4, 0.2};
  st.dt = 1e-4;
  st.check_time_step = false;
  fluid::GasSettings gs;
  gs.gas.ideal_gas = false;
  gs.gas.density = 1000;
  gs.gas.viscosity = 1.0;  // a viscous liquid: strong Stokes drag
  fluid::CouplingSettings cs;
  cs.interval = 100;
  S s(table(material(1e7, 1000)), Walls{}, st, S::coupling_type(fluid::Cartesian<3>({4, 8, 4}, {0, 0, 0}, {0.2, 0.4, 0.2}), gs, cs));
  s.add_particle({{0.1, 0.2, 0.1}, 0.003});
  expect_refusal<ParameterError>([&] { s.prepare(); },
                                 {"parameter 'coupling.interval'", "allowed: a gas time step up to", "max_relaxation"});
}

// ---- heat ----

namespace {
struct Hot {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::ParticleFluidParticle, heat::Radiation, heat::WallConduction>;
};
struct Cond {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::ParticleFluidParticle>;
};

/// A frozen cluster: a 60 mm sphere with 6 mm fines pressed into it, a second 60 mm sphere
/// touching the first, hot and cold.
template <class S>
void add_cluster(S& s, double T_cold, double T_hot) {
  const Vec3 c{0.2, 0.3, 0.2};
  s.add_particle({c, 0.03, 0, {}, {}, true, T_cold});
  s.add_particle({c + Vec3{0.0599, 0, 0}, 0.03, 0, {}, {}, true, T_hot});
  const double d = 0.03 + 0.003 - 2e-4;
  const Vec3 dirs[4] = {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
  int k = 0;
  for (const Vec3& u : dirs) s.add_particle({c + d * u, 0.003, 1, {}, {}, true, (k++ % 2) ? T_hot : T_cold});
}
}  // namespace

TEST_CASE("stiff: 25 C .. 1500 C with radiation, c_p 6 .. 1000 J/(kg K): temperatures stay within the system's range", "[stiff][heat]") {
  const double T_cold = 298.15, T_hot = 1773.15;
  for (double cp : {6.0, 100.0, 1000.0})
    for (int interval : {1, 100, 10000})
      for (double T_amb : {T_cold, T_hot}) {
        MaterialTable t;
        Material ore = material(1e7, 4300);
        ore.heat_capacity = cp;
        ore.conductivity = 80;
        t.add(ore);
        ore.density = 1433;  // fines three times lighter
        t.add(ore);
        Settings st;
        st.box.hi = {0.4, 0.4, 0.4};
        st.dt = 7.5e-5;
        st.check_time_step = false;
        st.max_initial_overlap = 0.1;
        st.heat.interval = interval;
        st.heat.ambient_temperature = T_amb;
        st.heat.wall_temperature = {0.5 * (T_cold + T_hot)};
        Walls w;
        w.add(PlaneWall{{0, 0.2, 0}, {0, 1, 0}, 0});
        Solver<Hot> s(t, w, st);
        add_cluster(s, T_cold, T_hot);
        // and a cold sphere resting on the wall (frozen spheres have no wall contacts)
        s.add_particle({{0.1, 0.2 + 0.03 - 1e-5, 0.1}, 0.03, 0, {}, {}, false, T_cold});
        const auto& T = s.particles().get<field::Temperature>();
        double lo = 1e300, hi = 0;
        const int updates = interval > 1000 ? 10 : 40;
        for (int k = 0; k < updates * interval; ++k) {
          s.step();
          if ((k + 1) % interval) continue;
          for (double x : T) { lo = std::min(lo, x); hi = std::max(hi, x); }
        }
        INFO("c_p " << cp << " interval " << interval << " ambient " << T_amb << ": T in " << lo << " .. " << hi);
        CHECK(lo >= T_cold * (1 - 1e-12));  // the maximum principle
        CHECK(hi <= T_hot * (1 + 1e-12));
        CHECK(std::isfinite(s.thermal().totals().total()));
      }
}

TEST_CASE("stiff: conduction alone conserves the particles' energy exactly at c_p 6 and 1000", "[stiff][heat]") {
  for (double cp : {6.0, 1000.0})
    for (int interval : {1, 1000}) {
      MaterialTable t;
      Material ore = material(1e7, 4300);
      ore.heat_capacity = cp;
      ore.conductivity = 80;
      t.add(ore);
      ore.density = 1433;
      t.add(ore);
      Settings st;
      st.box.hi = {0.4, 0.4, 0.4};
      st.dt = 7.5e-5;
      st.check_time_step = false;
      st.gravity = {0, 0, 0};
      st.max_initial_overlap = 0.1;
      st.heat.interval = interval;
      Solver<Cond> s(t, Walls{}, st);
      add_cluster(s, 298.15, 1773.15);
      const auto& p = s.particles();
      auto energy = [&] {
        double e = 0;
        for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * cp * p.get<field::Temperature>()[i];
        return e;
      };
      const double e0 = energy();
      double lo = 1e300, hi = 0;
      for (int k = 0; k < 20 * interval; ++k) s.step();
      for (double x : p.get<field::Temperature>()) { lo = std::min(lo, x); hi = std::max(hi, x); }
      INFO("c_p " << cp << " interval " << interval << " relative energy change " << (energy() - e0) / e0);
      CHECK(std::abs(energy() - e0) < 1e-11 * e0);
      CHECK(lo >= 298.15 * (1 - 1e-12));
      CHECK(hi <= 1773.15 * (1 + 1e-12));
      CHECK(hi - lo < 1475.0);  // heat did flow
    }
}
