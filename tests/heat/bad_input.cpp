// SPDX-License-Identifier: MIT
// Bad input: validate_thermal, GasThermal::validate and the convection input's validate throw
// ParameterError naming the parameter. The kernels themselves are noexcept and check nothing.
#include <catch2/catch.hpp>

#include <burden/model.hpp>  // heat::NoHeat beside the kernels: one namespace, no clash

#include <limits>
#include <string>

#include "common.hpp"

using namespace heat_test;
using Catch::Matchers::Contains;

namespace {
constexpr double qnan = std::numeric_limits<double>::quiet_NaN();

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

TEST_CASE("validate_thermal names the bad parameter", "[heat][bad_input]") {
  CHECK_NOTHROW(validate_thermal(80.0, 6.0, 0.8, "iron"));
  CHECK_NOTHROW(validate_thermal(80.0, 6.0, 0.0, "iron"));  // emissivity 0 and 1 are valid
  CHECK_NOTHROW(validate_thermal(80.0, 6.0, 1.0, "iron"));
  CHECK(parameter_of([] { validate_thermal(0.0, 6.0, 0.8, "iron"); }) == "iron.conductivity");
  CHECK(parameter_of([] { validate_thermal(-1.0, 6.0, 0.8, "iron"); }) == "iron.conductivity");
  CHECK(parameter_of([] { validate_thermal(qnan, 6.0, 0.8, "iron"); }) == "iron.conductivity");
  CHECK(parameter_of([] { validate_thermal(80.0, 0.0, 0.8, "coal"); }) == "coal.heat_capacity");
  CHECK(parameter_of([] { validate_thermal(80.0, -6.0, 0.8, "coal"); }) == "coal.heat_capacity");
  CHECK(parameter_of([] { validate_thermal(80.0, 6.0, -0.1, "coal"); }) == "coal.emissivity");
  CHECK(parameter_of([] { validate_thermal(80.0, 6.0, 1.1, "coal"); }) == "coal.emissivity");
  CHECK(parameter_of([] { validate_thermal(80.0, 6.0, qnan, "coal"); }) == "coal.emissivity");
  CHECK_THROWS_WITH(validate_thermal(80.0, 6.0, 1.5, "coal"),
                    Contains("'coal.emissivity' = 1.5") && Contains("allowed: [0, 1]"));
  CHECK_THROWS_WITH(validate_thermal(-2.0, 6.0, 0.5, "coal"), Contains("W/(m K)"));
}

TEST_CASE("GasThermal::validate names the bad parameter", "[heat][bad_input]") {
  const GasThermal air;
  CHECK_NOTHROW(air.validate());
  CHECK(air.conductivity == 0.0262);
  CHECK(air.heat_capacity == 1000.0);
  CHECK(air.prandtl == 0.712);
  GasThermal g = air;
  g.conductivity = 0.0;
  CHECK(parameter_of([&] { g.validate(); }) == "gas.conductivity");
  g = air;
  g.heat_capacity = -1.0;
  CHECK(parameter_of([&] { g.validate(); }) == "gas.heat_capacity");
  g = air;
  g.prandtl = qnan;
  CHECK(parameter_of([&] { g.validate("inlet_gas"); }) == "inlet_gas.prandtl");
}

TEST_CASE("the convection input's validate names the bad parameter", "[heat][bad_input]") {
  const ConvectionInput good{0.06, 0.4, 2.0, 1.2, 1.8e-5, 0.0262, 0.712};
  CHECK_NOTHROW(validate(good));
  CHECK_NOTHROW(validate(ConvectionInput{0.06, 1.0, 0.0, 1.2, 1.8e-5, 0.0262, 0.712}));
  const struct {
    ConvectionInput in;
    const char* name;
  } cases[] = {
      {{0.0, 0.4, 2.0, 1.2, 1.8e-5, 0.0262, 0.712}, "convection.d"},
      {{0.06, 0.0, 2.0, 1.2, 1.8e-5, 0.0262, 0.712}, "convection.eps"},
      {{0.06, 1.01, 2.0, 1.2, 1.8e-5, 0.0262, 0.712}, "convection.eps"},
      {{0.06, 0.4, -2.0, 1.2, 1.8e-5, 0.0262, 0.712}, "convection.slip"},
      {{0.06, 0.4, 2.0, 0.0, 1.8e-5, 0.0262, 0.712}, "convection.rho"},
      {{0.06, 0.4, 2.0, 1.2, 0.0, 0.0262, 0.712}, "convection.mu"},
      {{0.06, 0.4, 2.0, 1.2, 1.8e-5, -0.0262, 0.712}, "convection.k_f"},
      {{0.06, 0.4, 2.0, 1.2, 1.8e-5, 0.0262, qnan}, "convection.pr"},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    CHECK(parameter_of([&] { validate(c.in); }) == c.name);
  }
  static_assert(!std::is_same_v<burden::heat::NoHeat, Gunn>);
}
