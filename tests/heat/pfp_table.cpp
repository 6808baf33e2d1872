// SPDX-License-Identifier: MIT
// The tabulated PFP conductance (heat/pfp_table.hpp) against the closed form it is built from:
// the worst relative error over dense random pairs and over a structured sample (the patch seam
// h = 0, the ends h = -0.1 and 0.5, eps = 0 and 1, nodes and cell midpoints), for lambda from 1e-4
// to 2 and the thesis's ore; the neglect limit decided exactly as the closed form; bad lambda.
#include <catch2/catch.hpp>

#include <burden/core/random.hpp>
#include <burden/heat/conduction.hpp>
#include <burden/heat/pfp.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {
using namespace burden;
using namespace burden::heat;

/// The tolerance the table meets: the worst measured is 3.9e-7 (docs/model.md).
constexpr double tolerance = 5e-7;

/// Several lambdas from 1e-4 to 2, with the thesis's ore (k_f = 0.0262, k_p = 80 W/(m K)).
const std::vector<double> lambdas = {1e-4, 3e-4, 0.0262 * (2.0 / 80.0), 1e-3, 1e-2, 0.1, 0.5, 1.0, 1.7, 2.0};

/// A real pair with this lambda: k_f given, k_i free, k_j to match; Hertz r_c = sqrt(R |H|).
PfpInput pair(double lambda, double R, double H, double eps, double k_f, double k_i_share) {
  const double sum = lambda / k_f;                          // 1/k_i + 1/k_j
  const double k_i = 1.0 / (k_i_share * sum), k_j = 1.0 / ((1.0 - k_i_share) * sum);
  return {R, H, H < 0.0 ? std::sqrt(-R * H) : 0.0, eps, k_i, k_j, k_f};
}

struct Worst {
  double rel = 0.0, h = 0.0, eps = 0.0, lambda = 0.0;
  int compared = 0;
  void add(double table, double closed, double h_, double eps_, double lambda_) {
    REQUIRE(closed > 0.0);
    REQUIRE(std::isfinite(table));
    ++compared;
    const double r = std::abs(table - closed) / closed;
    if (!(r <= rel)) *this = {r, h_, eps_, lambda_, compared};
  }
};
}  // namespace

TEST_CASE("table against the closed form: dense random pairs", "[heat][pfp]") {
  const ParticleFluidParticle law;
  Worst worst;
  Random rng(31);
  for (double lambda : lambdas) {
    const PfpTable table(lambda);
    for (int k = 0; k < 30000; ++k) {
      double h = rng.uniform(-0.1, 0.5);
      if (k % 4 == 1) h = 0.5 * std::pow(rng.uniform(), 6);    // near contact, gap side
      if (k % 4 == 2) h = -0.1 * std::pow(rng.uniform(), 6);   // near contact, overlap side
      double eps = rng.uniform();
      if (k % 5 == 1) eps = 1.0 - std::pow(rng.uniform(), 6);  // near eps = 1 (q -> 0)
      if (k % 5 == 2) eps = std::pow(rng.uniform(), 6);        // near eps = 0
      const double R = 0.003 * std::pow(10.0, rng.uniform()), k_f = rng.uniform(0.02, 0.1);
      const PfpInput in = pair(lambda, R, h * R, eps, k_f, rng.uniform(0.1, 0.9));
      worst.add(table.conductance(in.R, in.gap_half, in.eps, in.k_f), law.conductance(in), h, eps, lambda);
    }
  }
  WARN("table vs closed form, " << worst.compared << " random pairs: worst relative error " << worst.rel
       << " at h = " << worst.h << " eps = " << worst.eps << " lambda = " << worst.lambda);
  CHECK(worst.compared == 30000 * static_cast<int>(lambdas.size()));
  CHECK(worst.rel > 1e-12);  // the comparison is real: an interpolant, not the closed form
  CHECK(worst.rel < tolerance);
}

TEST_CASE("table against the closed form: ends, seam, nodes and midpoints", "[heat][pfp]") {
  const ParticleFluidParticle law;
  Worst worst;
  std::vector<double> hs = {-0.1, -0.099, -0.05, -0.01, -1e-3, -1e-4, -1e-6, -1e-9, -1e-12,
                            0.0, 1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.1, 0.25, 0.49, 0.5};
  std::vector<double> epss = {0.0, 1e-9, 0.1, 0.25, 0.4, 0.476, 0.6, 0.8, 0.95, 0.99, 0.999, 1.0 - 1e-9, 1.0};
  for (int j = 0; j <= 2 * PfpTable::eps_cells; ++j) {  // q nodes and midpoints, q = (1 - eps)^(2/3)
    const double q = 0.5 * j / PfpTable::eps_cells;
    epss.push_back(1.0 - q * std::sqrt(q));
  }
  for (double lambda : lambdas) {
    const PfpTable table(lambda);
    std::vector<double> h_all = hs;
    for (int k = 0; k <= 400; ++k) {  // finer than the cells on both sides, log-spaced near contact
      h_all.push_back(0.5 * std::pow(1e-8, 1.0 - k / 400.0));
      h_all.push_back(-0.1 * std::pow(1e-8, 1.0 - k / 400.0));
    }
    for (double h : h_all)
      for (double eps : epss) {
        const PfpInput in = pair(lambda, 1.0, h, eps, 1.0, 0.5);  // R = 1, k_f = 1: G = I
        const double closed = law.conductance(in);
        worst.add(table.integral(h, eps), closed, h, eps, lambda);
        const PfpInput dim = pair(lambda, 0.02, 0.02 * h, eps, 0.0262, 0.3);
        worst.add(table.conductance(dim.R, dim.gap_half, dim.eps, dim.k_f), law.conductance(dim), h, eps, lambda);
      }
  }
  WARN("table vs closed form, " << worst.compared << " structured points: worst relative error " << worst.rel
       << " at h = " << worst.h << " eps = " << worst.eps << " lambda = " << worst.lambda);
  CHECK(worst.rel > 1e-12);
  CHECK(worst.rel < tolerance);
}

TEST_CASE("table: G = 0 beyond 2H > R as the closed form decides it, and the clamps", "[heat][pfp]") {
  const ParticleFluidParticle law;
  const double lambda = 0.0262 * (2.0 / 80.0);
  const PfpTable table(lambda);
  for (double eps : {0.0, 0.4, 1.0}) {
    for (double R : {0.003, 0.02, 0.1}) {
      const PfpInput at = pair(lambda, R, 0.5 * R, eps, 0.0262, 0.5);  // 2H = R exactly: kept
      REQUIRE(2.0 * at.gap_half == at.R);
      CHECK(table.conductance(at.R, at.gap_half, eps, at.k_f) > 0.0);
      CHECK(table.conductance(at.R, at.gap_half, eps, at.k_f) ==
            Approx(law.conductance(at)).epsilon(tolerance));
      const double above = std::nextafter(0.5 * R, 1.0);  // one ulp beyond
      PfpInput beyond = at;
      beyond.gap_half = above;
      CHECK(law.conductance(beyond) == 0.0);
      CHECK(table.conductance(R, above, eps, 0.0262) == 0.0);
      CHECK(table.conductance(R, 10.0 * R, eps, 0.0262) == 0.0);
    }
    CHECK(table.integral(0.5, eps) > 0.0);
    CHECK(table.integral(std::nextafter(0.5, 1.0), eps) == 0.0);
    CHECK(table.integral(1.0 + 1e-9, eps) == 0.0);
    // h below -0.1 is evaluated at -0.1 (x_c = sqrt(0.1)), as the closed form with that pair's r_c
    CHECK(table.integral(-0.5, eps) == table.integral(-0.1, eps));
    PfpInput deep = pair(lambda, 1.0, -0.1, eps, 1.0, 0.5);
    deep.gap_half = -0.5;
    CHECK(table.integral(-0.5, eps) == Approx(law.conductance(deep)).epsilon(tolerance));
  }
  // eps outside [0, 1] is clamped like the closed form's 1 - eps; NaN h is neglected, NaN eps NaN
  CHECK(table.integral(0.01, -0.5) == table.integral(0.01, 0.0));
  CHECK(table.integral(0.01, 1.5) == table.integral(0.01, 1.0));
  CHECK(table.integral(std::numeric_limits<double>::quiet_NaN(), 0.4) == 0.0);
  CHECK(std::isnan(table.integral(0.01, std::numeric_limits<double>::quiet_NaN())));
  // the steep rise at contact for small lambda that the mapping is there for
  CHECK(table.integral(0.0, 0.4) > 3.0 * table.integral(0.05, 0.4));
  CHECK(table.bytes() < 512 * 1024);  // stays in L2
}

TEST_CASE("table: lambda outside 0 < lambda <= 2 throws naming the parameter and its range", "[heat][pfp]") {
  for (double bad : {0.0, -1e-3, 2.0000001, 10.0, std::numeric_limits<double>::quiet_NaN(), HUGE_VAL}) {
    INFO("lambda = " << bad);
    CHECK_THROWS_AS(PfpTable(bad), ParameterError);
    try {
      PfpTable t(bad);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == "pfp_table.lambda");
      CHECK(std::string(e.what()).find("(0, 2]") != std::string::npos);
    }
  }
  CHECK_NOTHROW(PfpTable(2.0));
  CHECK_NOTHROW(PfpTable(1e-6));
  CHECK(PfpTable(0.5).lambda() == 0.5);
}

TEST_CASE("the PFP mechanism evaluates the engine's pairs from its tables, or in closed form when told", "[heat][pfp]") {
  // two materials of the thesis's ore and coke conductivities, and one that conducts worse than
  // the gas (lambda > 2): that pair stays in closed form
  MaterialTable mat;
  for (double k : {80.0, 5.0, 0.01}) {
    Material m;
    m.conductivity = k;
    mat.add(m);
  }
  const double k_f = 0.0262;
  ParticleFluidParticle tab, closed;
  closed.tabulated = false;
  tab.prepare(mat, k_f);
  closed.prepare(mat, k_f);
  Random rng(3);
  double worst = 0;
  for (int n = 0; n < 20000; ++n) {
    heat::PairView q{};
    q.ai = static_cast<std::uint32_t>(n % 3);
    q.aj = static_cast<std::uint32_t>((n / 3) % 3);
    q.mi = &mat[q.ai];
    q.mj = &mat[q.aj];
    q.ri = 0.01 + 0.03 * rng.uniform(0, 1);
    q.rj = 0.01 + 0.03 * rng.uniform(0, 1);
    const double R = pair_radius(q.ri, q.rj);
    q.dist = q.ri + q.rj + R * rng.uniform(-0.19, 1.0);  // H/R from -0.095 to 0.5
    q.overlap = q.ri + q.rj - q.dist;
    q.R = R;
    q.r_eff = 0.5 * R;
    q.contact_radius = StaticConduction::hertz_contact_radius(q.r_eff, q.overlap);
    q.gas = {1000.0, rng.uniform(0.2, 1.0)};
    q.k_f = k_f;
    const double a = tab.near(q), b = closed.near(q);
    REQUIRE(b > 0.0);
    if (q.ai == 2 || q.aj == 2) {
      REQUIRE(a == b);  // lambda > 2: not tabulated
    } else {
      worst = std::max(worst, std::abs(a - b) / b);
    }
  }
  INFO("worst relative difference " << worst);
  CHECK(worst > 1e-12);  // the table is in use
  CHECK(worst < tolerance);
}
