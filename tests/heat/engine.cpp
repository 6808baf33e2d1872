// SPDX-License-Identifier: MIT
// The thermal engine's composition (heat/engine.hpp): a mechanism of one's own is one type; a
// contact history follows its pair through the DEM list's rebuilds and sorting; the near list's
// build moment does not change a digit; the heat is booked by mechanism.
#include <catch2/catch.hpp>

#include "common.hpp"

#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>
#include <vector>

using namespace burden;
using heat_test::one_material;

namespace {

/// A contact mechanism of the test's own: a fixed conductance per contact.
struct FixedContact {
  using term = heat::term::contact;
  static constexpr const char* name = "fixed";
  double G = 0.25;  // W/K
  double contact(const heat::PairView&) const noexcept { return G; }
};

/// A contact mechanism with its own history: the conductance grows with the number of updates the
/// contact has lasted, G_n = g n (n = 1 at first touch).
struct Aging {
  using term = heat::term::contact;
  static constexpr const char* name = "aging";
  struct History {
    double updates;
  };
  double g = 1e-3;  // W/K per update
  double contact(heat::PairView&, History& h) const noexcept {
    h.updates += 1.0;
    return g * h.updates;
  }
};

/// Every mechanism of the thesis but convection, and the wall.
struct Hot {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction, heat::CollisionalConduction, heat::ParticleFluidParticle,
                              heat::Radiation, heat::WallConduction>;
};

/// 6 layers of 6 x 6 spheres of 4-5 mm falling onto a floor held at 600 K (x-z periodic), 1200 K
/// at the bottom to 400 K at the top: every mechanism moves heat, contacts begin and end.
template <class Model>
Solver<Model> falling_bed(int threads = 1, int layers = 6, int side = 6, bool patch_near_list = true) {
  Material m;
  m.youngs_modulus = 1e6;
  m.friction = 0.4;
  m.rolling_friction = 1e-4;
  m.conductivity = 200.0;
  m.heat_capacity = 10.0;
  MaterialTable mt;
  mt.add(m);
  Walls walls;
  walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  Settings s;
  const double w = 0.08 * side / 6.0;
  s.box.lo = {0, 0, 0};
  s.box.hi = {w, 0.02 * layers + 0.03, w};
  s.box.periodic = {true, false, true};
  s.dt = 4e-5;
  s.heat.interval = 5;
  s.heat.wall_temperature = {600.0};
  s.heat.patch_near_list = patch_near_list;
  s.threads = threads;
  Solver<Model> sv(mt, walls, s);
  Random rng(7);
  const double pitch = w / side;
  for (int l = 0; l < layers; ++l)
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b) {
        ParticleSpec p{{0.5 * pitch + pitch * a, 0.02 + 0.02 * l, 0.5 * pitch + pitch * b},
                       0.004 + 0.001 * rng.uniform(0, 1), 0,
                       {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()},
                       {10 * rng.normal(), 10 * rng.normal(), 10 * rng.normal()}};
        p.temperature = 1200.0 - 800.0 * l / (layers - 1) + 20.0 * rng.uniform(-1, 1);
        sv.add_particle(p);
      }
  return sv;
}

template <class Model>
double thermal_energy(const Solver<Model>& s) {
  const auto& p = s.particles();
  const auto& T = p.template get<field::Temperature>();
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * s.materials()[p.material[i]].heat_capacity * T[i];
  return e;
}

}  // namespace

TEST_CASE("heat engine: a mechanism of one's own composes with the library's, booked under its own index",
          "[heat][engine]") {
  struct Own {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<heat::StaticConduction, FixedContact>;
  };
  using R = Solver<Own>::thermal_type::rates_type;
  STATIC_REQUIRE(R::size == 2);
  STATIC_REQUIRE(R::index<FixedContact> == 1);
  CHECK(std::string(R::names[0]) == "static");
  CHECK(std::string(R::names[1]) == "fixed");
  const double r = 0.03, rho = 2500, cp = 1, k = 5, overlap = 1e-3;
  Settings st;
  st.box.hi = {0.3, 0.3, 0.3};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.max_initial_overlap = 0.1;
  Solver<Own> s(one_material(rho, cp, k), Walls{}, st);
  s.add_particle({{0.1, 0.15, 0.15}, r, 0, {}, {}, true, 1000.0});
  s.add_particle({{0.1 + 2 * r - overlap, 0.15, 0.15}, r, 0, {}, {}, true, 400.0});
  s.step();
  const auto& T = s.particles().get<field::Temperature>();
  const double G_static = 4 * std::sqrt(0.5 * r * overlap) / (2.0 / k), G = G_static + FixedContact{}.G;
  const double C = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  // one backward-Euler step of the pair: dT' = dT / (1 + 2 G dt / C)
  CHECK(T[0] - T[1] == Approx(600.0 / (1.0 + 2.0 * G * st.dt / C)).epsilon(1e-12));
  const auto& rates = s.thermal().rates();
  const double dT = T[0] - T[1];
  // HER: each particle's |Q| of the mechanism, both particles
  CHECK(rates.her_of<FixedContact>() == Approx(2.0 * FixedContact{}.G * dT).epsilon(1e-12));
  CHECK(rates.her_of<heat::StaticConduction>() == Approx(2.0 * G_static * dT).epsilon(1e-12));
  CHECK(rates.her_of<heat::Radiation>() == 0.0);  // not in the model: 0, no compile error
  CHECK(std::abs(rates.net_of<FixedContact>()) < 1e-12 * rates.her_of<FixedContact>());
  CHECK(rates.total() == Approx(2.0 * G * dT).epsilon(1e-12));
}

TEST_CASE("heat engine: a contact history follows its pair through list rebuilds, sorting and a checkpoint",
          "[heat][engine]") {
  struct Own {
    using contact = contact::ThesisLaw;
    using heat = heat::Transfer<Aging>;
  };
  using E = Solver<Own>::thermal_type;
  STATIC_REQUIRE(E::has_contact_history);
  STATIC_REQUIRE(sizeof(E::history_type) == sizeof(Aging::History));
  // a sphere resting on a frozen one, and far from both a row of spheres that are added one by
  // one: each add marks the lists for a rebuild, and the slots are sorted now and then
  const double r = 0.01, rho = 2500, cp = 1e6, k = 5;
  Settings st;
  st.box.hi = {0.6, 0.3, 0.3};
  st.dt = 1e-4;
  st.check_time_step = false;
  st.gravity = {0, -9.81, 0};
  st.max_initial_overlap = 0.1;
  st.heat.interval = 1;
  Solver<Own> s(one_material(rho, cp, k, 1e8), Walls{}, st);
  s.add_particle({{0.45, 0.1, 0.15}, r, 0, {}, {}, true, 1000.0});
  s.add_particle({{0.45, 0.1 + 2 * r - 7e-6, 0.15}, r, 0, {}, {}, false, 400.0});  // near its resting overlap
  s.run(2000);  // settled on it: one contact from the first update on
  const std::uint64_t first = s.thermal().updates();
  for (int a = 0; a < 20; ++a) {
    s.add_particle({{0.02 + 0.03 * a, 0.25, 0.15}, r, 0, {}, {}, true, 300.0});  // apart from everything
    s.run(50);
  }
  const auto& p = s.particles();
  // the aging contact has lasted every update: G = g n with n the updates so far
  const double n = static_cast<double>(s.thermal().updates());
  REQUIRE(n == static_cast<double>(first + 1000));
  std::size_t lower = 0, upper = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] == 0) lower = i;
    if (p.id[i] == 1) upper = i;
  }
  const auto& T = p.get<field::Temperature>();
  const auto& Q = p.get<field::HeatFlow>();
  CHECK(Q[upper] == Approx(Aging{}.g * n * (T[lower] - T[upper])).epsilon(1e-10));
  // the same after a checkpoint, in a fresh solver
  const std::string path = "burden_heat_test_engine_aging.ckpt";
  io::save_checkpoint(path, s);
  Solver<Own> t(one_material(rho, cp, k, 1e8), Walls{}, st);
  io::load_checkpoint(path, t);
  s.step();
  t.step();
  const auto& Qs = s.particles().get<field::HeatFlow>();
  const auto& Qt = t.particles().get<field::HeatFlow>();
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(Qt[i] == Qs[i]);
  std::remove(path.c_str());
}

TEST_CASE("heat engine: the near list's build moment changes no digit; energy is conserved by the pair terms",
          "[heat][engine]") {
  Solver<Hot> a = falling_bed<Hot>(), b = falling_bed<Hot>();
  for (int k = 0; k < 300; ++k) {
    a.run(5);
    b.run(5);
    Solver<Hot> copy = b;  // a copy of the engine carries no near list: rebuilt at its next update
    b = std::move(copy);
  }
  REQUIRE(b.thermal().near_builds() > a.thermal().near_builds());
  const auto& Ta = a.particles().get<field::Temperature>();
  const auto& Tb = b.particles().get<field::Temperature>();
  double moved = 0;
  for (std::size_t i = 0; i < Ta.size(); ++i) {
    REQUIRE(Ta[i] == Tb[i]);
    moved = std::max(moved, std::abs(Ta[i] - 800.0));
  }
  CHECK(moved > 300.0);
  const auto& r = a.thermal().rates();
  CHECK(r.her_of<heat::StaticConduction>() > 0);
  CHECK(r.her_of<heat::ParticleFluidParticle>() > 0);
  CHECK(r.her_of<heat::Radiation>() > 0);
  CHECK(r.her_of<heat::WallConduction>() > 0);
  CHECK(a.thermal().totals().her_of<heat::CollisionalConduction>() > 0);
  // the pair terms move heat between particles only
  for (double net : {r.net_of<heat::StaticConduction>(), r.net_of<heat::CollisionalConduction>(),
                     r.net_of<heat::ParticleFluidParticle>()})
    CHECK(std::abs(net) < 1e-9 * r.total());
}

TEST_CASE("heat engine: the near list patched (sorting, spheres removed and added, a few moved) gives the rebuilt "
          "list's temperatures to the bit", "[heat][engine]") {
  // rebuilt: whenever the slots changed or any sphere moved half the skin, as before the patch
  Solver<Hot> a = falling_bed<Hot>(), rebuilt = falling_bed<Hot>(1, 6, 6, false);
  for (int k = 0; k < 300; ++k) {
    a.run(5);
    rebuilt.run(5);
    if (k % 40 == 20) {  // as a screw and a charger do: the lowest sphere out, a fresh one on top
      for (Solver<Hot>* s : {&a, &rebuilt}) {
        const auto& x = s->particles().x;
        const std::size_t low = static_cast<std::size_t>(
            std::min_element(x.begin(), x.end(), [](const Vec3& u, const Vec3& v) { return u.y < v.y; }) - x.begin());
        const std::uint64_t id = s->particles().id[low];
        s->remove_if([&](std::size_t i) { return s->particles().id[i] == id; });
        ParticleSpec sp{{0.02 + 0.001 * k / 40, 0.13, 0.03}, 0.0045, 0, {0, -0.5, 0}, {}};
        sp.temperature = 300.0;
        s->add_particle(sp);
      }
    }
  }
  INFO("patched: " << a.thermal().near_builds() << " builds, " << a.thermal().near_patches() << " patches; rebuilt: "
                   << rebuilt.thermal().near_builds() << " builds");
  REQUIRE(a.thermal().near_patches() > 10);
  REQUIRE(rebuilt.thermal().near_patches() == 0);
  REQUIRE(rebuilt.thermal().near_builds() > 2 * a.thermal().near_builds());
  REQUIRE(a.size() == rebuilt.size());
  const auto& Ta = a.particles().get<field::Temperature>();
  const auto& Tr = rebuilt.particles().get<field::Temperature>();
  for (std::size_t i = 0; i < Ta.size(); ++i) {
    REQUIRE(a.particles().id[i] == rebuilt.particles().id[i]);
    REQUIRE(Ta[i] == Tr[i]);
  }
}

TEST_CASE("heat engine: the particles' energy changes by the booked radiation and wall heat only", "[heat][engine]") {
  Solver<Hot> s = falling_bed<Hot>();
  s.prepare();
  const double e0 = thermal_energy(s);
  double booked = 0;
  const double dt_th = s.settings().dt * s.settings().heat.interval;
  for (int k = 0; k < 200; ++k) {
    s.run(5);
    const auto& r = s.thermal().rates();
    booked += (r.net_of<heat::Radiation>() + r.net_of<heat::WallConduction>()) * dt_th;
  }
  const double e1 = thermal_energy(s);
  INFO("energy change " << e1 - e0 << " J, booked " << booked << " J");
  CHECK(std::abs(booked) > 1.0);
  CHECK(e1 - e0 == Approx(booked).epsilon(1e-9));
}

TEST_CASE("heat engine: the update is the same to the bit on 1 and 2 threads", "[heat][engine][threads]") {
  // 2,352 spheres: enough for the threaded passes (2,048 and more)
  Solver<Hot> one = falling_bed<Hot>(1, 12, 14), two = falling_bed<Hot>(2, 12, 14);
  for (int k = 0; k < 40; ++k) {
    one.run(5);
    two.run(5);
  }
  const auto& T1 = one.particles().get<field::Temperature>();
  const auto& T2 = two.particles().get<field::Temperature>();
  const auto& Q1 = one.particles().get<field::HeatFlow>();
  const auto& Q2 = two.particles().get<field::HeatFlow>();
  REQUIRE(T1.size() == 2352);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < T1.size(); ++i) differ += (T1[i] != T2[i]) + (Q1[i] != Q2[i]);
  CHECK(differ == 0);
  CHECK(one.thermal().totals().total() == two.thermal().totals().total());
  CHECK(one.thermal().rates().her_of<heat::ParticleFluidParticle>() > 0);
}
