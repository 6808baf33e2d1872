// SPDX-License-Identifier: MIT
// analysis::error_estimate and error_along over the generated accuracy table: measured points
// read back exactly, log-log interpolation between them stays between its neighbours, settings
// outside the sweeps are flagged, the knobs' shares add, and bad input throws.
#include <catch2/catch.hpp>

#include <burden/report/accuracy.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <string>
#include <tuple>
#include <vector>

using namespace burden;
using namespace burden::analysis;

namespace {

using Key = std::tuple<std::string, std::string, std::string>;

std::map<Key, std::vector<AccuracyPoint>> sweeps() {
  std::map<Key, std::vector<AccuracyPoint>> m;
  for (const AccuracyPoint& p : accuracy_points)
    if (std::string(p.parameter) != "floor") m[{p.scene, p.quantity, p.parameter}].push_back(p);
  for (auto& [k, v] : m)
    std::sort(v.begin(), v.end(), [](const AccuracyPoint& a, const AccuracyPoint& b) { return a.value < b.value; });
  return m;
}

Knob knob_of(const std::string& name) {
  for (Knob k : {Knob::dt_fraction, Knob::coupling_interval, Knob::thermal_interval, Knob::cell_size})
    if (knob_name(k) == name) return k;
  FAIL("unknown knob " << name);
  return Knob::dt_fraction;
}

}  // namespace

TEST_CASE("accuracy table: every point is finite, non-negative, of a known knob", "[analysis][accuracy]") {
  REQUIRE(std::size(accuracy_points) > 0);
  for (const AccuracyPoint& p : accuracy_points) {
    INFO(p.scene << " " << p.quantity << " " << p.parameter << " " << p.value);
    CHECK(std::isfinite(p.error));
    CHECK(p.error >= 0);
    if (std::string(p.parameter) != "floor") {
      CHECK(p.value > 0);
      knob_of(p.parameter);
    }
  }
}

TEST_CASE("error_along: measured points exactly, between neighbours in between, flagged outside", "[analysis][accuracy]") {
  for (const auto& [key, pts] : sweeps()) {
    const auto& [scene, quantity, parameter] = key;
    const Knob k = knob_of(parameter);
    INFO(scene << " / " << quantity << " / " << parameter);
    for (const AccuracyPoint& p : pts) {
      const KnobError e = error_along(scene, quantity, k, p.value);
      CHECK(e.measured);
      CHECK(e.in_range);
      CHECK(e.error == Approx(p.error).margin(1e-12));
    }
    for (std::size_t i = 1; i < pts.size(); ++i) {
      if (pts[i].value <= pts[i - 1].value) continue;
      const double mid = std::sqrt(pts[i].value * pts[i - 1].value);
      const KnobError e = error_along(scene, quantity, k, mid);
      CHECK(e.in_range);
      CHECK(e.error >= std::min(pts[i].error, pts[i - 1].error) - 1e-12);
      CHECK(e.error <= std::max(pts[i].error, pts[i - 1].error) + 1e-12);
    }
    const KnobError above = error_along(scene, quantity, k, 2 * pts.back().value);
    CHECK_FALSE(above.in_range);
    CHECK(above.error >= pts.back().error);  // never less than the coarsest measured
    const KnobError below = error_along(scene, quantity, k, 0.5 * pts.front().value);
    CHECK_FALSE(below.in_range);
    CHECK(below.error == Approx(pts.front().error).margin(1e-12));
  }
}

TEST_CASE("error_estimate: the knobs' shares add; no gas or heat adds nothing; out of range says so", "[analysis][accuracy]") {
  const auto all = sweeps();
  for (const auto& [key, pts] : all) {
    const auto& [scene, quantity, parameter] = key;
    if (parameter != "dt_fraction") continue;
    INFO(scene << " / " << quantity);
    const double dt = pts[pts.size() / 2].value;
    const ErrorEstimate dt_only = error_estimate(scene, quantity, dt, 0, 0);
    CHECK(dt_only.in_range);
    CHECK(dt_only.error == Approx(error_along(scene, quantity, Knob::dt_fraction, dt).error).margin(1e-15));
    CHECK_FALSE(dt_only.coupling.measured);
    CHECK_FALSE(dt_only.thermal.measured);
    const bool has_c = all.count({scene, quantity, "coupling_interval"}) > 0;
    const bool has_t = all.count({scene, quantity, "thermal_interval"}) > 0;
    if (has_c && has_t) {
      const ErrorEstimate e = error_estimate(scene, quantity, dt, 50, 50);
      CHECK(e.error == Approx(e.dt.error + e.coupling.error + e.thermal.error).margin(1e-15));
      CHECK(e.coupling.measured);
      CHECK(e.thermal.measured);
      const ErrorEstimate far = error_estimate(scene, quantity, dt, 100000, 50);
      CHECK_FALSE(far.in_range);
      CHECK(far.note.find("coupling interval") != std::string::npos);
      CHECK(far.str().find("extrapolated") != std::string::npos);
    }
  }
}

TEST_CASE("accuracy_summary: one line per quantity after the settings", "[analysis][accuracy]") {
  const AccuracyPoint& p = accuracy_points[0];
  const std::string s = accuracy_summary(p.scene, {p.quantity}, 0.03 * 2.6e-3, 2.6e-3, 50, 50, 12.5);
  CHECK(s.find("run time 12.5 s") != std::string::npos);
  CHECK(s.find(std::string(p.quantity) + ": ") != std::string::npos);
  CHECK(s.find("gas every 50 steps") != std::string::npos);
}

TEST_CASE("error_estimate bad input: unknown scene or quantity, non-positive dt", "[analysis][accuracy][bad input]") {
  CHECK_THROWS_AS(error_estimate("no such scene", "velocity_field", 0.03, 50, 50), ParameterError);
  CHECK_THROWS_AS(error_along(accuracy_points[0].scene, "no such quantity", Knob::dt_fraction, 0.03), ParameterError);
  CHECK_THROWS_AS(error_estimate(accuracy_points[0].scene, accuracy_points[0].quantity, 0.0, 50, 50), ParameterError);
  CHECK_THROWS_AS(error_estimate(accuracy_points[0].scene, accuracy_points[0].quantity, -1.0, 50, 50), ParameterError);
}
