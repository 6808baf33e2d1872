// SPDX-License-Identifier: MIT
// Test 3: elastic, frictionless spheres in a closed box of plane walls conserve the total energy
// (kinetic + Hertz contact energy [+ gravitational potential]) to 1e-6 relative over 1e5 steps.
//
// What limits it (measured, 100 spheres, no gravity): velocity Verlet on Hertz contacts keeps no
// exact energy during a contact; the excursion is O((omega dt)^2) of the contact's energy and goes
// away after it, while the secular drift between contacts is a random walk some 10x smaller. The
// largest excursion over 1e5 steps was 2.3e-5 at dt = t_c/100, 5.1e-6 at t_c/200, 1.4e-6 at t_c/400
// and 2.0e-7 at t_c/800 (t_c: Hertz contact time of a pair at 2 m/s relative speed); so this test
// runs at t_c/800. The max is over every step, contacts in progress included.
#include <catch2/catch.hpp>

#include <vector>

#include "impact.hpp"

using namespace burden_test;

namespace {
double worst_energy_error(int count, double gravity, std::size_t* contact_steps) {
  const Material mat = material(1e7, 2500, 1.0);
  const double R = 0.01, L = 0.2, v = 1.0;
  const double m = sphere_mass(mat, R);
  const HertzAnalytic h(e_star(mat), R / 2, m / 2, 2 * v);
  MaterialTable mt;
  mt.add(mat);
  Walls w;
  for (int k = 0; k < 3; ++k) {
    Vec3 n{};
    n[k] = 1;
    Vec3 top{};
    top[k] = L;
    w.add(PlaneWall{{0, 0, 0}, n, 0});
    w.add(PlaneWall{top, -n, 0});
  }
  Settings s = quiet_settings(h.duration / 800);
  s.box.lo = {0, 0, 0};
  s.box.hi = {L, L, L};
  s.gravity = {0, -gravity, 0};
  s.design_impact_speed = 4 * v;
  Solver<ModelOf<contact::Law<contact::HertzDamped>>> sol(mt, w, s);
  Random rng(42);
  std::vector<Vec3> xs;
  while (static_cast<int>(xs.size()) < count) {
    const Vec3 x{rng.uniform(R, L - R), rng.uniform(R, L - R), rng.uniform(R, L - R)};
    bool ok = true;
    for (const Vec3& y : xs) ok = ok && norm(x - y) > 2 * R;
    if (!ok) continue;
    xs.push_back(x);
    sol.add_particle({x, R, 0, {v * rng.normal(), v * rng.normal(), v * rng.normal()}});
  }
  sol.prepare();
  auto energy = [&] { return sol.kinetic_energy() + sol.contact_energy() + sol.potential_energy(); };
  const double e0 = energy();
  double worst = 0;
  *contact_steps = 0;
  for (int k = 0; k < 100000; ++k) {
    sol.step();
    worst = std::max(worst, std::abs(energy() / e0 - 1));
    *contact_steps += sol.contact_stats().contacts + sol.contact_stats().wall_contacts;
  }
  return worst;
}
}  // namespace

TEST_CASE("Elastic gas in a closed box: energy conserved to 1e-6 over 1e5 steps", "[contact][energy]") {
  for (double g : {0.0, 9.81}) {
    std::size_t contact_steps = 0;
    const double worst = worst_energy_error(100, g, &contact_steps);
    INFO("gravity " << g << ": worst relative energy error " << worst << ", contact-steps " << contact_steps);
    // the run must actually contain collisions: at least ~100 whole contacts of ~800 steps
    CHECK(contact_steps > 80000);
    CHECK(worst < 1e-6);
    WARN("energy box (g = " << g << "): worst |E/E0 - 1| = " << worst << " over 1e5 steps, " << contact_steps
                            << " contact-steps");
  }
}
