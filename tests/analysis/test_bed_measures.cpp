// SPDX-License-Identifier: MIT
// analysis::solid_fraction on configurations with known answers, and rest_measure.
#include <catch2/catch.hpp>

#include <burden/analysis/bed.hpp>
#include <burden/burden.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace burden;

namespace {
/// The fields solid_fraction reads.
struct Spheres {
  std::vector<Vec3> x;
  std::vector<double> radius;
  std::size_t size() const { return x.size(); }
  void add(Vec3 c, double r) { x.push_back(c); radius.push_back(r); }
};
constexpr double kD = 0.06, kR = 0.03;
double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
Box closed_box(Vec3 lo, Vec3 hi) {
  Box b;
  b.lo = lo;
  b.hi = hi;
  return b;
}
}  // namespace

TEST_CASE("solid_fraction of a single sphere inside a region", "[analysis][solid_fraction]") {
  Spheres p;
  p.add({0.1, 0.1, 0.1}, kR);
  const Box box = closed_box({0, 0, 0}, {0.2, 0.2, 0.2});
  const analysis::Region region{{0, 0, 0}, {0.2, 0.2, 0.2}};
  const double exact = sphere_volume(kR) / region.volume();
  const double phi = analysis::solid_fraction(p, box, region, kD / 40);
  WARN("single sphere: solid fraction " << phi << ", exact " << exact << ", relative error " << phi / exact - 1);
  CHECK(phi == Approx(exact).epsilon(0.01));
  // off-centre, off-lattice: still within 1 %
  Spheres q;
  q.add({0.0731, 0.1187, 0.0913}, kR);
  CHECK(analysis::solid_fraction(q, box, region, kD / 40) == Approx(exact).epsilon(0.01));
  // a sphere outside the region counts nothing
  Spheres far;
  far.add({0.5, 0.5, 0.5}, kR);
  CHECK(analysis::solid_fraction(far, closed_box({0, 0, 0}, {1, 1, 1}), region, kD / 40) == 0.0);
}

TEST_CASE("solid_fraction of a simple cubic lattice of touching spheres is pi/6", "[analysis][solid_fraction]") {
  Spheres p;
  const int n = 4;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.add({(i + 0.5) * kD, (j + 0.5) * kD, (k + 0.5) * kD}, kR);
  const Box box = closed_box({0, 0, 0}, {n * kD, n * kD, n * kD});
  const analysis::Region region{{0, 0, 0}, {n * kD, n * kD, n * kD}};
  const double phi = analysis::solid_fraction(p, box, region, kD / 40);
  WARN("simple cubic lattice: solid fraction " << phi << ", pi/6 = " << std::numbers::pi / 6);
  CHECK(phi == Approx(std::numbers::pi / 6).epsilon(0.01));
  // an inner region of whole cells gives the same
  const analysis::Region inner{{kD, kD, kD}, {3 * kD, 3 * kD, 3 * kD}};
  CHECK(analysis::solid_fraction(p, box, inner, kD / 40) == Approx(std::numbers::pi / 6).epsilon(0.01));
}

TEST_CASE("solid_fraction counts a sphere cut by a periodic face fully", "[analysis][solid_fraction]") {
  const double L = 4 * kD;
  Box box = closed_box({0, 0, 0}, {0.2, 0.2, L});
  box.periodic = {false, false, true};
  const analysis::Region region{{0, 0, 0}, {0.2, 0.2, L}};
  const double exact = sphere_volume(kR) / region.volume();
  for (double z : {0.0, L - 0.5 * kR, 0.5 * kR, L}) {
    Spheres p;
    p.add({0.1, 0.1, z}, kR);
    const double phi = analysis::solid_fraction(p, box, region, kD / 40);
    INFO("centre z " << z << ": " << phi << " (exact " << exact << ")");
    CHECK(phi == Approx(exact).epsilon(0.01));
  }
  // without the periodic axis the face cuts the sphere in half
  Spheres p;
  p.add({0.1, 0.1, 0.0}, kR);
  box.periodic = {false, false, false};
  CHECK(analysis::solid_fraction(p, box, region, kD / 40) == Approx(0.5 * exact).epsilon(0.01));
  CHECK_THROWS_AS(analysis::solid_fraction(p, box, region, 0.0), ParameterError);
}

TEST_CASE("rest_measure is KE / (N m g d)", "[analysis][rest]") {
  const double m = 2500 * sphere_volume(kR), g = 9.81;
  const std::size_t n = 10;
  // every sphere at 1 cm/s: KE = N m v^2 / 2, measure = v^2 / (2 g d)
  const double v = 0.01;
  const double ke = static_cast<double>(n) * 0.5 * m * v * v;
  CHECK(analysis::rest_measure(ke, n, m, g, kD) == Approx(v * v / (2 * g * kD)).epsilon(1e-14));
  CHECK(analysis::rest_measure(0.0, n, m, g, kD) == 0.0);
  CHECK(analysis::rest_measure(1.0, 0, m, g, kD) == 0.0);
  // the documented threshold: 1e-4 is an rms speed of sqrt(2e-4 g d), about 1.1 cm/s for 60 mm
  const double v_rms = std::sqrt(2e-4 * g * kD);
  CHECK(v_rms == Approx(0.0108).epsilon(0.01));
  CHECK(analysis::rest_measure(static_cast<double>(n) * 0.5 * m * v_rms * v_rms, n, m, g, kD) == Approx(1e-4).epsilon(1e-12));
}

namespace {
struct Dem {
  using contact = contact::ThesisLaw;
};
}  // namespace

TEST_CASE("rest_measure of a solver's kinetic energy, known velocities", "[analysis][rest]") {
  Settings s;
  s.box = closed_box({0, 0, 0}, {1, 1, 1});
  s.gravity = {0, 0, 0};
  s.dt = 7.5e-5;
  MaterialTable mt;
  mt.add(Material{});
  Solver<Dem> sol(mt, Walls{}, s);
  // 8 spheres apart, each at 2 cm/s translation and spinning at 1 rad/s
  for (int i = 0; i < 8; ++i) sol.add_particle({{0.1 + 0.1 * i, 0.5, 0.5}, kR, 0, {0.02, 0, 0}, {0, 0, 1.0}});
  const double m = sol.particles().mass[0];
  const double ke = 8 * (0.5 * m * 0.02 * 0.02 + 0.5 * 0.4 * m * kR * kR * 1.0);
  CHECK(sol.kinetic_energy() == Approx(ke).epsilon(1e-12));
  CHECK(analysis::rest_measure(sol.kinetic_energy(), sol.size(), m, 9.81, kD) == Approx(ke / (8 * m * 9.81 * kD)).epsilon(1e-12));
}
