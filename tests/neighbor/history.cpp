// SPDX-License-Identifier: MIT
// Test 8b: contact history survives list rebuilds, particle sorting and removal. A sphere slides
// and rolls over a row of frozen spheres (gravity presses it on), a second one slides on a plane
// wall; a run with a small skin and a sort at every rebuild must give the same forces, step by
// step, as a run with a skin so large that the list is never rebuilt and no sort.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <cmath>
#include <map>
#include <vector>

using namespace burden;

namespace {
struct Model {
  using contact = contact::ThesisLaw;
};
using Forces = std::map<std::uint64_t, std::pair<Vec3, Vec3>>;  // id -> (force, torque)

constexpr double R = 0.01;
constexpr std::uint64_t bed_count = 45;

struct Scene {
  Solver<Model> solver;
  explicit Scene(double skin, int sort_every, bool extra_particle)
      : solver(materials(), walls(), settings(skin, sort_every)) {
    // gravity along -x presses the sliders on the bed (spheres at x = R) and on the wall x = 0;
    // sorting is by cell with x fastest: the slider (cell x 1) and the bed sphere it touches
    // (cell x 0) swap slots when the slider crosses into the bed sphere's z cell, so the pair's
    // i and j swap too.
    for (std::uint64_t k = 0; k < bed_count; ++k)
      solver.add_particle({{R, 0.012, 0.02 + 0.5 * R * static_cast<double>(k)}, R, 0, {}, {}, true});
    solver.add_particle({{3 * R + 1e-5, 0.012, 0.03}, R, 0, {0, 0, 1.2}, {0, 5, 0}});  // on the bed
    solver.add_particle({{R - 1e-5, 0.037, 0.03}, R, 0, {0, 0, 0.9}, {0, -20, 0}});  // on the wall
    if (extra_particle) solver.add_particle({{0.04, 0.04, 0.28}, R, 0, {0, 0, 0}, {}, true});  // far away
  }
  static MaterialTable materials() {
    MaterialTable mt;
    Material m;
    m.restitution = 0.5;
    m.friction = 0.3;
    m.rolling_friction = 1e-4;
    mt.add(m);
    return mt;
  }
  static Walls walls() {
    Walls w;
    w.add(PlaneWall{{0, 0, 0}, {1, 0, 0}, 0});
    return w;
  }
  static Settings settings(double skin, int sort_every) {
    Settings s;
    s.box.lo = {0, 0, 0};
    s.box.hi = {0.05, 0.05, 0.3};  // 2 x 2 x 14 cells: the grid is not coarsened
    s.gravity = {-9.81, 0, 0};
    s.dt = 2e-5;
    s.skin = skin;
    s.sort_every = sort_every;
    s.design_impact_speed = 1.0;
    return s;
  }
  Forces forces() const {
    Forces f;
    const auto& p = solver.particles();
    for (std::size_t i = 0; i < p.size(); ++i) f[p.id[i]] = {p.f[i], p.torque[i]};
    return f;
  }
};

/// Largest difference of forces and torques between two runs, relative to the largest force and
/// torque of the reference run.
double difference(const Forces& a, const Forces& b) {
  double df = 0, dt = 0, fmax = 1e-300, tmax = 1e-300;
  for (const auto& [id, ft] : b) {
    const auto it = a.find(id);
    REQUIRE(it != a.end());
    df = std::max(df, norm(it->second.first - ft.first));
    dt = std::max(dt, norm(it->second.second - ft.second));
    fmax = std::max(fmax, norm(ft.first));
    tmax = std::max(tmax, norm(ft.second));
  }
  return std::max(df / fmax, dt / tmax);
}
}  // namespace

TEST_CASE("Contact history survives rebuilds and sorting: same forces as a never-rebuilt list", "[neighbor][history]") {
  Scene a(0.1 * R, 1, false);  // rebuilt every 0.5 mm of motion, sorted at every rebuild
  Scene b(0.5, 0, false);      // one list for the whole run, never sorted
  a.solver.prepare();
  b.solver.prepare();
  const std::uint64_t builds_b = b.solver.neighbors().builds();
  double worst = 0, tangential_seen = 0;
  int slot_changes = 0;
  std::size_t last_slot = 0;
  for (int step = 0; step < 12000; ++step) {
    a.solver.step();
    b.solver.step();
    worst = std::max(worst, difference(a.forces(), b.forces()));
    const auto& p = a.solver.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.id[i] == bed_count) {
        if (i != last_slot) ++slot_changes;
        last_slot = i;
        tangential_seen = std::max(tangential_seen, std::hypot(p.f[i].y, p.f[i].z));
      }
  }
  double z_slider = 0;
  for (std::size_t i = 0; i < a.solver.size(); ++i)
    if (a.solver.particles().id[i] == bed_count) z_slider = a.solver.particles().x[i].z;
  INFO("rebuilds " << a.solver.neighbors().builds() << " vs " << b.solver.neighbors().builds()
                   << ", slider slot changes " << slot_changes << ", slider at z = " << z_slider
                   << ", largest tangential force " << tangential_seen << " N; worst relative difference " << worst);
  CHECK(a.solver.neighbors().builds() > 50);
  CHECK(b.solver.neighbors().builds() == builds_b);
  CHECK(slot_changes > 5);
  CHECK(z_slider > 0.03 + 6 * R);  // slid over several bed spheres
  CHECK(tangential_seen > 0.01);
  CHECK(worst < 1e-12);
  WARN("history across rebuilds/sorts: worst relative force difference " << worst << " over "
                                                                           << a.solver.neighbors().builds() << " rebuilds");
}

TEST_CASE("remove_if keeps the history of the other pairs", "[neighbor][history]") {
  Scene a(0.1 * R, 1, true);  // with a far-away particle removed mid-run (last id)
  Scene b(0.1 * R, 1, false);
  double worst = 0;
  for (int step = 0; step < 6000; ++step) {
    if (step == 3000) {
      const auto& p = a.solver.particles();
      REQUIRE(a.solver.remove_if([&](std::size_t i) { return p.id[i] == bed_count + 2; }) == 1);
      // and a frozen bed sphere the sliders have passed: a slot in the middle moves
      REQUIRE(a.solver.remove_if([&](std::size_t i) { return p.id[i] == 0; }) == 1);
      REQUIRE(b.solver.remove_if([&](std::size_t i) { return b.solver.particles().id[i] == 0; }) == 1);
    }
    a.solver.step();
    b.solver.step();
    worst = std::max(worst, difference(a.forces(), b.forces()));
  }
  INFO("worst relative difference " << worst);
  CHECK(a.solver.size() == b.solver.size());
  CHECK(worst < 1e-12);
}
