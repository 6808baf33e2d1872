// SPDX-License-Identifier: MIT
// Bad input: validate / checked_coefficient / terminal_velocity throw ParameterError naming the
// parameter ("drag.eps", ...). coefficient() itself is noexcept and checks nothing.
#include <catch2/catch.hpp>

#include <limits>
#include <string>

#include "common.hpp"

using namespace drag_test;
using Catch::Matchers::Contains;

namespace {
constexpr double qnan = std::numeric_limits<double>::quiet_NaN();
const Input good{0.05, 0.4, 1.0, 1.2, 1.8e-5};

template <class Fn>
std::string parameter_of(Fn&& fn) {
  try {
    fn();
  } catch (const burden::ParameterError& e) {
    return e.parameter();
  }
  return "(nothing thrown)";
}
}  // namespace

TEST_CASE("validate names the bad parameter", "[drag][bad_input]") {
  CHECK_NOTHROW(validate(good));
  CHECK_NOTHROW(validate(Input{0.05, 1.0, 0.0, 1.2, 1.8e-5}));  // eps = 1 and slip = 0 are valid
  const struct {
    Input in;
    const char* name;
  } cases[] = {
      {{0.0, 0.4, 1.0, 1.2, 1.8e-5}, "drag.d"},   {{-0.05, 0.4, 1.0, 1.2, 1.8e-5}, "drag.d"},
      {{qnan, 0.4, 1.0, 1.2, 1.8e-5}, "drag.d"},  {{0.05, 0.0, 1.0, 1.2, 1.8e-5}, "drag.eps"},
      {{0.05, -0.1, 1.0, 1.2, 1.8e-5}, "drag.eps"}, {{0.05, 1.0000001, 1.0, 1.2, 1.8e-5}, "drag.eps"},
      {{0.05, qnan, 1.0, 1.2, 1.8e-5}, "drag.eps"}, {{0.05, 0.4, -1.0, 1.2, 1.8e-5}, "drag.slip"},
      {{0.05, 0.4, HUGE_VAL, 1.2, 1.8e-5}, "drag.slip"}, {{0.05, 0.4, 1.0, 0.0, 1.8e-5}, "drag.rho"},
      {{0.05, 0.4, 1.0, -1.2, 1.8e-5}, "drag.rho"}, {{0.05, 0.4, 1.0, 1.2, 0.0}, "drag.mu"},
      {{0.05, 0.4, 1.0, 1.2, -1e-5}, "drag.mu"},
      // beyond the physical envelope, where d^2 or Re overflow a double
      {{1e300, 0.4, 1.0, 1.2, 1.8e-5}, "drag.d"},  {{0.05, 1e-300, 1.0, 1.2, 1.8e-5}, "drag.eps"},
      {{0.05, 0.4, 1e300, 1.2, 1.8e-5}, "drag.slip"}, {{0.05, 0.4, 1.0, 1e300, 1.8e-5}, "drag.rho"},
      {{0.05, 0.4, 1.0, 1.2, 1e-300}, "drag.mu"},  {{0.05, 0.4, 1.0, 1.2, 1e300}, "drag.mu"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    CHECK(parameter_of([&] { validate(c.in); }) == c.name);
    CHECK(parameter_of([&] { (void)checked_coefficient(DiFelice{}, c.in); }) == c.name);
    CHECK(parameter_of([&] { (void)checked_coefficient(ErgunWenYu{}, c.in); }) == c.name);
    CHECK(parameter_of([&] { (void)checked_coefficient(Beetstra{}, c.in); }) == c.name);
  }
  CHECK_THROWS_WITH(validate(Input{0.05, 1.5, 1.0, 1.2, 1.8e-5}),
                    Contains("'drag.eps' = 1.5") && Contains("allowed: [1e-06, 1]"));
  // the envelope's corners give every law a finite K
  for (const Input& in : {Input{1e-7, 1e-6, 1e4, 1e5, 1e-8}, Input{10.0, 1.0, 0.0, 1e-6, 1e5},
                          Input{1e-7, 1.0, 1e4, 1e-6, 1e5}, Input{10.0, 1e-6, 1e4, 1e5, 1e-8}}) {
    CHECK(std::isfinite(checked_coefficient(DiFelice{}, in)));
    CHECK(std::isfinite(checked_coefficient(ErgunWenYu{}, in)));
    CHECK(std::isfinite(checked_coefficient(Beetstra{}, in)));
  }
  CHECK(checked_coefficient(Beetstra{}, good) == Beetstra{}.coefficient(good));
}

TEST_CASE("terminal_velocity rejects bad input", "[drag][bad_input]") {
  const ErgunWenYu law{};
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.0, 2500, 1.2, 1.8e-5, 9.81); }) == "drag.d");
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 2500, 1.2, 1.8e-5, 9.81, 0.0); }) == "drag.eps");
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 2500, 0.0, 1.8e-5, 9.81); }) == "drag.rho");
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 2500, 1.2, 0.0, 9.81); }) == "drag.mu");
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 1.0, 1.2, 1.8e-5, 9.81); }) == "drag.rho_p");
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 2500, 1.2, 1.8e-5, 0.0); }) == "drag.g");
  // once an infinite Stokes start that halving never shrank: a hang, now refused
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 1e300, 1.2, 1.8e-5, 9.81); }) == "drag.rho_p");
  CHECK(parameter_of([&] { (void)terminal_velocity(law, 0.01, 2500, 1.2, 1.8e-5, 1e300); }) == "drag.g");
  // the envelope's corners settle at a finite speed
  CHECK(std::isfinite(terminal_velocity(DiFelice{}, 10.0, 1e5, 1e-6, 1e-8, 1e6)));
  CHECK(std::isfinite(terminal_velocity(DiFelice{}, 1e-7, 1e5, 1e-6, 1e5, 1e-3)));
}
