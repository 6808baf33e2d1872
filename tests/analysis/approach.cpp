// SPDX-License-Identifier: MIT
// analysis::fit_approach: the steady value of a record against exact exponentials (rising and
// falling), the same with noise (its stated uncertainty covers the truth), a ramp that has no
// steady value in sight, a flat record, and bad input naming its parameter.
#include <catch2/catch.hpp>

#include <burden/analysis/approach.hpp>
#include <burden/core/random.hpp>

#include <cmath>
#include <vector>

using namespace burden;

namespace {
struct Record {
  std::vector<double> t, v;
};
// v(t) = v_inf - A exp(-t / tau) sampled every dt from 0 to t_end, with N(0, sigma) noise
Record exponential(double v_inf, double A, double tau, double t_end, double dt, double sigma = 0.0,
                   std::uint64_t seed = 7) {
  Record r;
  Random rng(seed);
  for (double t = 0.0; t <= t_end + 1e-9; t += dt) {
    r.t.push_back(t);
    r.v.push_back(v_inf - A * std::exp(-t / tau) + sigma * rng.normal());
  }
  return r;
}
}  // namespace

TEST_CASE("fit_approach recovers an exact exponential's steady value and time constant", "[analysis][approach]") {
  SECTION("rising, the tail from one time constant on") {
    const Record r = exponential(375.0, 300.0, 200.0, 900.0, 2.0);
    const analysis::Approach a = analysis::fit_approach(r.t, r.v, 200.0);
    CHECK(a.determined);
    CHECK(a.final_value == Approx(375.0).epsilon(1e-8));
    CHECK(a.time_constant == Approx(200.0).epsilon(1e-6));
    CHECK(a.uncertainty < 1e-6);
    CHECK(a.window == Approx(700.0));
    CHECK(a.samples == 351);
    CHECK(a.last_value == Approx(375.0 - 300.0 * std::exp(-4.5)).epsilon(1e-9));
    CHECK(a.remaining() == Approx(300.0 * std::exp(-4.5)).epsilon(1e-6));
    CHECK(a.drift == Approx(300.0 / 200.0 * std::exp(-4.5)).epsilon(1e-6));
  }
  SECTION("falling (a bed cooling), and a window shorter than the time constant but past its knee") {
    const Record r = exponential(300.0, -500.0, 150.0, 600.0, 1.0);
    const analysis::Approach a = analysis::fit_approach(r.t, r.v, 500.0);  // 100 s of a 150 s tau
    CHECK(a.final_value == Approx(300.0).epsilon(1e-7));
    CHECK(a.time_constant == Approx(150.0).epsilon(1e-5));
    CHECK(a.drift < 0.0);
    // tau > window: not "determined" by the rule, unless what is left is below the scatter
    CHECK_FALSE(a.determined);
  }
}

TEST_CASE("fit_approach with noise: its uncertainty covers the true steady value", "[analysis][approach]") {
  // The heated bed's scale: 25 C to 120 C with tau 250 s, 1 K of scatter, sampled every 0.5 s.
  int covered = 0, cases = 0;
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Record r = exponential(120.0, 95.0, 250.0, 900.0, 0.5, 1.0, seed);
    const analysis::Approach a = analysis::fit_approach(r.t, r.v, 120.0);
    ++cases;
    CHECK(a.determined);
    CHECK(a.rms_residual == Approx(1.0).margin(0.06));
    const double err = std::abs(a.final_value - 120.0);
    worst = std::max(worst, err);
    if (err <= a.uncertainty) ++covered;
    CHECK(a.uncertainty < 1.0);  // worth having: a twentieth of the 58 K still to rise at 120 s
  }
  INFO("worst error " << worst << " K");
  CHECK(worst < 0.5);
  CHECK(covered >= cases - 1);
}

TEST_CASE("fit_approach with correlated scatter: batch means widen the uncertainty to cover it", "[analysis][approach]") {
  // A plateau that wanders: Ornstein-Uhlenbeck noise of 4 K with a 40 s memory (a bed charged
  // in batches) on 25 -> 110 C with tau 60 s, sampled every 0.5 s, fitted from 300 s to 900 s.
  int covered = 0, cases = 0;
  double widest = 0.0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    Record r;
    Random rng(seed);
    const double dt = 0.5, memory = 40.0, sigma = 4.0, a = std::exp(-dt / memory);
    double noise = sigma * rng.normal();
    for (double t = 0.0; t <= 900.0 + 1e-9; t += dt) {
      r.t.push_back(t);
      r.v.push_back(110.0 - 85.0 * std::exp(-t / 60.0) + noise);
      noise = a * noise + sigma * std::sqrt(1 - a * a) * rng.normal();
    }
    const analysis::Approach fit = analysis::fit_approach(r.t, r.v, 300.0);
    ++cases;
    CHECK(fit.determined);
    widest = std::max(widest, fit.uncertainty);
    if (std::abs(fit.final_value - 110.0) <= fit.uncertainty) ++covered;
  }
  INFO("covered " << covered << " of " << cases << ", widest uncertainty " << widest << " K");
  CHECK(covered >= cases - 2);
  CHECK(widest < 6.0);  // wide enough to be honest, not so wide as to say nothing
}

TEST_CASE("fit_approach says when a record has no steady value in sight", "[analysis][approach]") {
  SECTION("a straight ramp") {
    Record r;
    for (int k = 0; k <= 300; ++k) { r.t.push_back(k); r.v.push_back(25.0 + 0.1 * k); }
    const analysis::Approach a = analysis::fit_approach(r.t, r.v);
    CHECK_FALSE(a.determined);
    CHECK(a.time_constant > 10.0 * a.window);
    CHECK(a.drift == Approx(0.1).epsilon(0.02));
    CHECK(a.remaining() > 100.0);  // far beyond the record: a number not to be believed
  }
  SECTION("a flat record is steady at its value") {
    Record r;
    Random rng(3);
    for (int k = 0; k <= 200; ++k) { r.t.push_back(0.5 * k); r.v.push_back(80.0 + 0.2 * rng.normal()); }
    const analysis::Approach a = analysis::fit_approach(r.t, r.v);
    CHECK(a.determined);
    CHECK(a.final_value == Approx(80.0).margin(0.2));
    CHECK(std::abs(a.drift) < 0.01);
  }
}

TEST_CASE("fit_approach refuses bad input by name", "[analysis][approach][bad_input]") {
  const Record r = exponential(1.0, 1.0, 1.0, 10.0, 0.5);
  auto says = [](const std::string& what) { return Catch::Matchers::Contains(what); };
  std::vector<double> short_v(r.v.begin(), r.v.end() - 1);
  CHECK_THROWS_WITH(analysis::fit_approach(r.t, short_v), says("approach.samples"));
  CHECK_THROWS_WITH(analysis::fit_approach(r.t, r.v, 8.0), says("approach.from") && says("at least 8"));
  std::vector<double> bad = r.v;
  bad[5] = std::nan("");
  CHECK_THROWS_WITH(analysis::fit_approach(r.t, bad), says("approach.value"));
  std::vector<double> back = r.t;
  std::swap(back[3], back[4]);
  CHECK_THROWS_WITH(analysis::fit_approach(back, r.v), says("approach.time") && says("increase"));
  CHECK_THROWS_AS(analysis::fit_approach(r.t, short_v), ParameterError);
}
