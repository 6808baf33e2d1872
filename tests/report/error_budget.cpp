// SPDX-License-Identifier: MIT
// analysis::choose_settings over the generated accuracy table: the choice meets the target for
// every governed answer, nothing cheaper on a finer search does, settings given by hand are kept
// (and reported, not refused, when they break the target), the heat interval divides the
// coupling interval where asked, intervals are read by the time they span, the floor discount
// only ever lowers what is counted, and bad budgets throw naming the parameter.
#include <catch2/catch.hpp>

#include <burden/report/error_budget.hpp>

#include <cmath>
#include <string>

using namespace burden;
using namespace burden::analysis;

namespace {

/// The hot slot of the heat studies: ore of Table 5.1 (t_R 3.40 ms), gas and heat.
Budget hot_slot(double target) {
  Budget b;
  b.scene = "slot";
  b.quantities = {"mean_temperature"};
  b.target = target;
  b.rayleigh_time = 3.40e-3;
  b.gas = b.heat = true;
  b.thermal_divides_coupling = true;
  return b;
}

/// The chapter-4 bed at thesis scale: Table 4.1 (t_R 2.60 ms), gas, no heat.
Budget thesis_slot(double target) {
  Budget b;
  b.scene = "slot_thesis";
  b.quantities = {"descent_profile", "pressure_drop"};
  b.target = target;
  b.rayleigh_time = 2.596e-3;
  b.gas = true;
  return b;
}

double counted(const Budget& b, const std::string& q, double dt, int nc, int nt) {
  const ErrorEstimate e = estimate_at(b.scene, q, dt, b.rayleigh_time, nc, nt);
  auto share = [&](const KnobError& k) {
    if (!b.discount_floor || !std::isfinite(e.floor) || e.floor <= 0) return k.error;
    return std::sqrt(std::max(0.0, k.error * k.error - e.floor * e.floor));
  };
  return share(e.dt) + share(e.coupling) + share(e.thermal);
}

double cost(const Budget& b, double dt, int nc, int nt) {
  return (1 + (nc > 0 ? b.gas_step_cost / nc : 0) + (nt > 0 ? b.heat_update_cost / nt : 0)) / dt + b.time_cost;
}

}  // namespace

TEST_CASE("choose_settings: within the target, and nothing cheaper within it on a finer search", "[analysis][budget]") {
  for (const Budget& b : {hot_slot(0.01), hot_slot(0.005), thesis_slot(0.01), thesis_slot(0.03)}) {
    INFO(b.scene << " at " << b.target);
    const BudgetChoice c = choose_settings(b);
    CHECK(c.within);
    CHECK_FALSE(c.dt_given);
    REQUIRE(c.counted.size() == b.quantities.size());
    for (std::size_t q = 0; q < b.quantities.size(); ++q) {
      CHECK(c.counted[q] <= b.target * (1 + 1e-9));
      CHECK(c.counted[q] == Approx(counted(b, b.quantities[q], c.dt, c.coupling_interval, c.thermal_interval)));
      CHECK(c.counted[q] <= c.estimates[q].error + 1e-15);  // the discount never adds
    }
    CHECK(c.dt <= b.max_dt_fraction * b.rayleigh_time * (1 + 1e-12));
    if (b.heat) CHECK(c.coupling_interval % c.thermal_interval == 0);
    CHECK(c.speedup == Approx(cost(b, 7.5e-5, 50, b.heat ? 50 : 0) / cost(b, c.dt, c.coupling_interval, c.thermal_interval)));
    // brute force on a finer dt grid and every interval within the sweeps: nothing cheaper meets the target
    const double chosen = cost(b, c.dt, c.coupling_interval, c.thermal_interval);
    const double dt_hi = std::min(b.max_dt_fraction * b.rayleigh_time, 0.25 * b.rayleigh_time);
    for (double dt = 7.5e-5 / 4; dt <= dt_hi; dt *= 1.05) {
      const KnobError k = error_along(b.scene, b.quantities[0], Knob::dt_fraction, dt / b.rayleigh_time);
      if (!k.in_range) continue;
      for (int nc = 1; nc <= 400; nc += nc < 20 ? 1 : 7) {
        if (!error_along(b.scene, b.quantities[0], Knob::coupling_interval, nc * dt / accuracy_study_dt).in_range) continue;
        for (int nt : b.heat ? std::vector<int>{1, 2, 5, 10, 25, 50} : std::vector<int>{0}) {
          if (b.heat && (nc % nt != 0 ||
                         !error_along(b.scene, b.quantities[0], Knob::thermal_interval, nt * dt / accuracy_study_dt).in_range))
            continue;
          bool ok = true;
          for (const auto& q : b.quantities) ok = ok && counted(b, q, dt, nc, b.heat ? nt : 0) <= b.target;
          if (ok) CHECK(cost(b, dt, nc, b.heat ? nt : 0) >= chosen * (1 - 0.05));  // the chooser searches a 2^(1/32) grid in dt, 2^(1/8) in gas step
        }
      }
    }
  }
}

TEST_CASE("choose_settings: a looser target never costs more", "[analysis][budget]") {
  double last = 0;
  for (double target : {0.003, 0.005, 0.01, 0.02, 0.05}) {
    Budget b = hot_slot(target);
    const BudgetChoice c = choose_settings(b);
    CHECK(c.speedup >= last * (1 - 1e-12));
    last = c.speedup;
  }
}

TEST_CASE("choose_settings: settings given by hand are kept, and reported when they break the target", "[analysis][budget]") {
  Budget b = hot_slot(0.01);
  b.dt = 1.0e-4;
  const BudgetChoice c = choose_settings(b);
  CHECK(c.dt == 1.0e-4);
  CHECK(c.dt_given);
  CHECK_FALSE(c.coupling_given);
  CHECK(c.within);
  CHECK(c.str().find("given") != std::string::npos);
  CHECK(c.str().find("chosen") != std::string::npos);

  Budget h = hot_slot(0.01);
  h.thermal_interval = 7;  // must divide the coupling interval: the choice is a multiple of 7
  const BudgetChoice ch = choose_settings(h);
  CHECK(ch.thermal_interval == 7);
  CHECK(ch.coupling_interval % 7 == 0);

  Budget all = hot_slot(1e-3);  // above the floor, far below what these settings give: reported, not refused
  all.dt = 3e-4;
  all.coupling_interval = 200;
  all.thermal_interval = 100;
  const BudgetChoice ca = choose_settings(all);
  CHECK_FALSE(ca.within);
  CHECK(ca.dt == 3e-4);
  CHECK(ca.coupling_interval == 200);
  CHECK(ca.thermal_interval == 100);
  CHECK(ca.str().find("ABOVE THE TARGET") != std::string::npos);

  Budget ref = hot_slot(0.5);  // the thesis's own settings given: speed-up 1
  ref.dt = 7.5e-5;
  ref.coupling_interval = 50;
  ref.thermal_interval = 50;
  CHECK(choose_settings(ref).speedup == Approx(1.0));
}

TEST_CASE("estimate_at: intervals read by the time they span", "[analysis][budget]") {
  const double tR = 3.40e-3;
  const ErrorEstimate at_study = estimate_at("slot", "mean_temperature", accuracy_study_dt, tR, 50, 50);
  const ErrorEstimate direct = error_estimate("slot", "mean_temperature", accuracy_study_dt / tR, 50, 50);
  CHECK(at_study.error == Approx(direct.error).margin(1e-15));
  const ErrorEstimate doubled = estimate_at("slot", "mean_temperature", 2 * accuracy_study_dt, tR, 50, 25);
  CHECK(doubled.coupling.error == Approx(error_along("slot", "mean_temperature", Knob::coupling_interval, 100).error));
  CHECK(doubled.thermal.error == Approx(error_along("slot", "mean_temperature", Knob::thermal_interval, 50).error));
}

TEST_CASE("choose_settings: the floor discount off counts the raw estimate", "[analysis][budget]") {
  Budget b = thesis_slot(0.05);
  b.discount_floor = false;
  const BudgetChoice c = choose_settings(b);
  for (std::size_t q = 0; q < c.estimates.size(); ++q) CHECK(c.counted[q] == Approx(c.estimates[q].error).margin(1e-15));
  Budget d = thesis_slot(0.05);
  CHECK(choose_settings(d).speedup >= c.speedup * (1 - 1e-12));  // discounting can only allow more
}

TEST_CASE("choose_settings bad input: each parameter named", "[analysis][budget][bad input]") {
  auto names = [](Budget b, const char* parameter) {
    try {
      choose_settings(b);
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == parameter);
      return;
    }
    FAIL("no ParameterError for " << parameter);
  };
  Budget b = hot_slot(0.01);
  b.target = 0;
  names(b, "budget.target");
  b = hot_slot(0.01);
  b.rayleigh_time = 0;
  names(b, "budget.rayleigh_time");
  b = hot_slot(0.01);
  b.quantities = {"no such answer"};
  names(b, "budget.quantities");
  b = hot_slot(0.01);
  b.quantities.clear();
  names(b, "budget.quantities");
  b = hot_slot(0.01);
  b.dt = -1.0;
  names(b, "budget.dt");
  for (Budget tight : {hot_slot(1e-6), thesis_slot(0.005)}) {  // below the floor (0.0011 %; 0.94 %): refused
    try {
      choose_settings(tight);
      FAIL("a target below the floor was accepted");
    } catch (const ParameterError& e) {
      CHECK(e.parameter() == "error target");
      CHECK(std::string(e.what()).find("chaotic floor") != std::string::npos);
      CHECK(std::string(e.what()).find("allowed: at least") != std::string::npos);
    }
  }
}
