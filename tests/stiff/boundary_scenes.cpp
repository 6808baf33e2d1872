// SPDX-License-Identifier: MIT
// Stiff and extreme cases of the geometry and the scene (issue 6): a particle exactly on a
// periodic boundary, on a gas cell face and corner, at a wall corner; an empty scene, a single
// particle, and every particle of a slot scene discharged (and charged again) at once.
#include "common.hpp"

#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include <vector>

using namespace stiff_test;

namespace {
constexpr double R = 0.03;

struct Gas3 {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<3>;
};
struct HotGas2 {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::Radiation, heat::WallConduction>;
};
struct HotDem {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::ParticleFluidParticle, heat::Radiation>;
};

template <class P>
bool all_finite(const P& p) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(isfinite(p.x[i]) && isfinite(p.v[i]) && isfinite(p.w[i]) && isfinite(p.f[i]))) return false;
  return true;
}
}  // namespace

TEST_CASE("stiff: a sphere exactly on the periodic boundary collides across it, conserving momentum", "[stiff][boundary][periodic]") {
  for (double x0 : {0.0, 1.0, 1.0 - 1e-17, -0.0}) {
    Settings st;
    st.gravity = {0, 0, 0};
    st.box.periodic = {true, false, false};
    st.auto_dt = true;
    Solver<Dem> s(table(material(2e11, 4300)), Walls{}, st);
    s.add_particle({{x0, 0.5, 0.5}, R, 0, {1, 0, 0}});           // on the face x = 0 or x = 1 (wraps to 0)
    s.add_particle({{2 * R + 1e-3, 0.5, 0.5}, R, 0, {-1, 0, 0}});  // its partner just inside
    s.add_particle({{1.0 - 2 * R - 1e-3, 0.5, 0.5}, R, 0, {0, 0, 0}});  // one across the face, at rest
    const Vec3 p0 = s.momentum();
    const double e0 = s.kinetic_energy();
    double emax = 0;
    std::size_t contacts = 0;
    for (int k = 0; k < 20000; ++k) {
      s.step();
      emax = std::max(emax, s.kinetic_energy() + s.contact_energy());
      contacts += s.contact_stats().contacts;
    }
    INFO("x0 " << x0 << " contacts " << contacts);
    CHECK(contacts > 0);
    CHECK(all_finite(s.particles()));
    CHECK(norm(s.momentum() - p0) < 1e-12 * norm(p0) + 1e-15);
    CHECK(emax <= e0 * (1 + 1e-3));
    CHECK(s.kinetic_energy() < 0.99 * e0);  // they collided (e = 0.8)
    for (std::size_t i = 0; i < s.size(); ++i) CHECK((s.particles().x[i].x >= 0.0 && s.particles().x[i].x < 1.0));
  }
}

TEST_CASE("stiff: a sphere centred exactly on a gas cell face, edge, corner or the mesh boundary: weights sum to 1, drag finite", "[stiff][fluid][porosity]") {
  const fluid::Cartesian<3> g({4, 4, 4}, {0, 0, 0}, {0.2, 0.2, 0.2});  // cells of 50 mm
  const std::vector<Vec3> spots{{0.05, 0.075, 0.075}, {0.05, 0.05, 0.075}, {0.05, 0.05, 0.05},
                                {0.0, 0.1, 0.1},      {0.2, 0.2, 0.2},    {0.0, 0.0, 0.0}};
  for (const Vec3& x : spots) {
    for (int map = 0; map < 2; ++map) {
      fluid::Weights w;
      if (map == 0) fluid::DividedVolume{}(g, x, R, w);
      else fluid::Centroid{}(g, x, R, w);
      double sum = 0;
      for (const auto& e : w) {
        CHECK(std::isfinite(e.w));
        CHECK(e.w >= 0.0);
        CHECK(e.cell < g.size());
        sum += e.w;
      }
      INFO("x (" << x.x << ", " << x.y << ", " << x.z << ") map " << map << " cells " << w.count);
      CHECK(w.count >= 1);
      CHECK(sum == Approx(1.0).epsilon(1e-12));
    }
  }
  // through the coupled solver: spheres on a face, an edge and a corner of cells, gas blowing
  using S = Solver<Gas3>;
  Settings st;
  st.box.hi = {0.2, 0.2, 0.2};
  st.gravity = {0, 0, 0};
  st.auto_dt = true;
  fluid::GasSettings gs;
  fluid::Inlet in;
  in.axis = 1;
  in.hi = {0.2, 0, 0.2};
  in.velocity = 2.0;
  in.temperature = 298.15;
  gs.inlets = {in};
  gs.gravity = st.gravity;
  fluid::CouplingSettings cs;
  cs.interval = 10;
  S s(table(material(1e7, 2500)), Walls{}, st, S::coupling_type(g, gs, cs));
  for (std::size_t k = 0; k < 3; ++k) s.add_particle({spots[k] + Vec3{0.04 * double(k), 0, 0}, 0.01});
  s.run(200);
  CHECK(all_finite(s.particles()));
  for (double K : s.coupling().particle_drag_coefficient()) CHECK((std::isfinite(K) && K > 0));
  const auto& r = s.coupling().last_report();
  CHECK(norm(r.particle_force + r.gas_reaction) < 1e-9 * norm(r.particle_force));
}

TEST_CASE("stiff: a sphere at a wall corner rests there; one thrown into the corner rebounds with bounded energy", "[stiff][boundary][walls]") {
  for (int kind = 0; kind < 2; ++kind) {  // two planes, or the concave vertex of a polyline
    Walls w;
    if (kind == 0) {
      w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
      w.add(PlaneWall{{0, 0, 0}, {1, 0, 0}, 0});
    } else {
      w.add(PolylineWall{{{0.0, 1.0}, {0.0, 0.0}, {1.0, 0.0}}, 0});
    }
    Settings st;
    st.gravity = {-3, -9.81, 0};  // pressed into the corner
    st.box.lo = {-0.1, -0.1, 0};
    st.box.hi = {1, 1, 0.2};
    st.box.periodic = {false, false, true};
    st.auto_dt = true;
    st.design_impact_speed = 10;
    {
      Solver<Dem> s(table(material(2e11, 4300)), w, st);
      s.add_particle({{R, R, 0.1}, R});  // touching both walls
      double ov = 0;
      for (int k = 0; k < 20000; ++k) {
        s.step();
        ov = std::max(ov, s.contact_stats().max_overlap_ratio);
      }
      INFO("kind " << kind << " wall contacts " << s.contact_stats().wall_contacts << " max overlap/d " << ov);
      CHECK(all_finite(s.particles()));
      CHECK(s.contact_stats().wall_contacts == 2);  // one contact per wall, no double count at the vertex
      CHECK(norm(s.particles().v[0]) < 1e-3);
      CHECK(ov < 1e-4);
    }
    {
      st.gravity = {0, 0, 0};
      Solver<Dem> s(table(material(2e11, 4300)), w, st);
      s.add_particle({{0.2, 0.2, 0.1}, R, 0, {-7.07, -7.07, 0}});  // 10 m/s into the corner
      const double e0 = s.kinetic_energy();
      double emax = 0;
      for (int k = 0; k < 60000 && s.particles().x[0].x < 0.3; ++k) {
        s.step();
        emax = std::max(emax, s.kinetic_energy() + s.contact_energy());
      }
      const Vec3 v = s.particles().v[0];
      INFO("kind " << kind << " out (" << v.x << ", " << v.y << ") energy " << s.kinetic_energy() / e0);
      CHECK(all_finite(s.particles()));
      CHECK(v.x > 0);
      CHECK(v.y > 0);
      CHECK(emax <= e0 * (1 + 1e-3));
      CHECK(s.kinetic_energy() < e0);
    }
  }
  // a sphere centred on the corner itself overlaps both walls by its radius: refused
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  w.add(PlaneWall{{0, 0, 0}, {1, 0, 0}, 0});
  Solver<Dem> s(table(material(1e7, 2500)), w, Settings{});
  s.add_particle({{0, 0, 0.5}, R});
  expect_refusal<ParameterError>([&] { s.prepare(); }, {"parameter 'initial overlap'", "Settings::max_initial_overlap"});
}

TEST_CASE("stiff: an empty scene runs (DEM, gas, heat) and keeps its dt; a particle can join it later", "[stiff][scene][empty]") {
  {
    Settings st;
    st.auto_dt = true;  // nothing bounds dt: Settings::dt stays
    Solver<Dem> s(table(material(1e7, 2500)), Walls{}, st);
    s.run(100);
    CHECK(s.size() == 0);
    CHECK(s.settings().dt == st.dt);
    CHECK(s.time() == Approx(100 * st.dt));
    CHECK(s.kinetic_energy() == 0.0);
    CHECK(s.momentum().x == 0.0);
    s.add_particle({{0.5, 0.5, 0.5}, R});
    s.run(100);
    CHECK(all_finite(s.particles()));
    CHECK(s.particles().v[0].y == Approx(-9.81 * 100 * st.dt).epsilon(1e-9));
  }
  {
    using S = Solver<Gas3>;
    Settings st;
    st.box.hi = {0.2, 0.2, 0.2};
    fluid::GasSettings gs;
    fluid::Inlet in;
    in.axis = 1;
    in.hi = {0.2, 0, 0.2};
    in.velocity = 1.0;
    in.temperature = 298.15;
    gs.inlets = {in};
    S s(table(material(1e7, 2500)), Walls{}, st,
        S::coupling_type(fluid::Cartesian<3>({2, 2, 2}, {0, 0, 0}, {0.2, 0.2, 0.2}), gs, fluid::CouplingSettings{}));
    s.run(200);
    CHECK(s.coupling().exchanges() >= 4);
    for (double e : s.gas().void_fraction()) CHECK(e == 1.0);
    const auto& r = s.coupling().last_report().gas;
    CHECK(std::abs(r.inlet_mass_flow - r.outlet_mass_flow - r.storage_rate) < 1e-6 * r.inlet_mass_flow);
  }
  {
    Settings st;
    Solver<HotDem> s(table(material(1e7, 2500)), Walls{}, st);
    s.run(50);
    CHECK(s.thermal().totals().total() == 0.0);
  }
}

TEST_CASE("stiff: a single particle falls, bounces and keeps its energy bounded; alone in a periodic box it keeps its momentum", "[stiff][scene][single]") {
  {
    Settings st;
    st.auto_dt = true;
    st.design_impact_speed = 5;
    Walls w;
    w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    Solver<Dem> s(table(material(2e11, 4300, 0.8)), w, st);
    s.add_particle({{0.5, 0.5, 0.5}, R});
    const double e0 = s.kinetic_energy() + s.potential_energy();
    double emax = -1e300;
    for (int k = 0; k < 400000 && s.time() < 1.0; ++k) {
      s.step();
      emax = std::max(emax, s.kinetic_energy() + s.potential_energy() + s.contact_energy());
    }
    INFO("dt " << s.settings().dt << " E_max - E0 " << emax - e0);
    CHECK(all_finite(s.particles()));
    CHECK(emax <= e0 + 1e-4 * std::abs(e0));
    CHECK(s.particles().x[0].y > 0.9 * R);
  }
  {
    Settings st;
    st.gravity = {0, 0, 0};
    st.box.periodic = {true, true, true};
    Solver<Dem> s(table(material(1e7, 2500)), Walls{}, st);
    s.add_particle({{0.999999, 0.0, 0.5}, R, 0, {3, -2, 1}, {10, 0, 5}});
    const Vec3 p0 = s.momentum();
    const double e0 = s.kinetic_energy();
    s.run(5000);
    CHECK(norm(s.momentum() - p0) == 0.0);
    CHECK(s.kinetic_energy() == Approx(e0).epsilon(1e-14));
  }
}

namespace {
scenes::SlotStudySettings tiny_slot() {
  scenes::SlotStudySettings ss;
  auto& g = ss.geometry;
  g.width = 0.8;
  g.height = 0.6;
  g.depth = 0.24;
  g.screw_length = 0.2;
  g.opening_width = 0.24;
  g.trough_depth = 0.3;
  g.headroom = 1.0;
  g.wall_material = 1;
  ss.species = {{0, 0.06, 0}};
  ss.discharge_rate = 1e12;  // kg/s: far more than there is
  ss.mesh_cells_x = 4;
  ss.mesh_cells_y = 4;
  ss.coupling_interval = 10;
  ss.inlets.height = 0.3;
  ss.inlets.width = 0.15;
  ss.inlets.velocity = 1.0;
  return ss;
}

/// Every sphere placed in the two troughs, then one discharge step with a huge rate: all of them
/// leave at once and are charged again on the top. Checks count, mass, finiteness and that the
/// study goes on running.
template <class Model>
void all_at_once() {
  auto ss = tiny_slot();
  scenes::SlotStudy<Model> study(ss, scenes::thesis_materials());
  auto& s = study.solver();
  const auto tips = ss.geometry.tips();
  std::size_t n = 0;
  for (double tip : tips)
    for (double y = -0.27; y < -0.07; y += 0.065)
      for (double dx : {-0.06, 0.0, 0.06})
        for (double z : {0.04, 0.12, 0.2}) {
          s.add_particle({{tip + dx, y, z}, 0.03});
          ++n;
        }
  s.prepare();
  const double mass0 = static_cast<double>(n) * s.particles().mass[0];
  std::size_t charged = 0;
  const auto removed = study.discharge_step([&](std::uint64_t, const scenes::Removed&) { ++charged; });
  INFO("model " << typeid(Model).name() << ": " << n << " spheres");
  CHECK(removed.size() == n);  // every one at once
  CHECK(charged == n);
  CHECK(study.screws().discharged_mass() == Approx(mass0).epsilon(1e-12));
  CHECK(s.size() == n);
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(s.particles().x[i].y > 0.0);  // all on top now
  s.run(200);
  CHECK(all_finite(s.particles()));
  CHECK(s.size() == n);
  // and with nothing left at all: screws without a charger empty the scene, which still runs
  for (std::size_t i = 0; i < s.size(); ++i) s.particles().x[i].y = -0.2;  // all dropped into the troughs
  s.particles().x[0].y = -0.2;
  const auto gone = study.screws().apply(s);
  CHECK(s.size() == 0);
  CHECK(gone.size() == n);
  s.run(50);
  CHECK(s.size() == 0);
}
}  // namespace

TEST_CASE("stiff: every particle of a slot scene discharged at once (huge rate) and charged again: DEM and hot gas", "[stiff][scene][discharge]") {
  all_at_once<Dem>();
  all_at_once<HotGas2>();
}

TEST_CASE("stiff: a slot study with no spheres pours nothing and runs", "[stiff][scene][empty]") {
  auto ss = tiny_slot();
  scenes::SlotStudy<Dem> study(ss, scenes::thesis_materials());
  study.pour();
  CHECK(study.solver().size() == 0);
  study.solver().run(20);
  const auto removed = study.discharge_step([](std::uint64_t, const scenes::Removed&) {});
  CHECK(removed.empty());
}
