// SPDX-License-Identifier: MIT
// --error-target, shared by the examples: the run's time step, coupling interval and thermal
// interval chosen by an error budget (report/error_budget.hpp) over the answers the example
// names, unless given by hand (--dt, --coupling-interval, --heat-interval win and their estimate
// is printed). 0 turns the budget off: the thesis's own settings. SI units.
#pragma once
#include <CLI/CLI.hpp>

#include <burden/io/checkpoint.hpp>
#include <burden/report/error_budget.hpp>

#include "checkpoint_options.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace examples {

/// The option and what it chose.
struct ErrorBudgetOption {
  double target = 0.01;  ///< relative; 0: off (the thesis's settings)
  std::optional<burden::analysis::BudgetChoice> choice;

  /// The options the budget set (for --check-options), empty when off.
  std::set<std::string> chosen() const {
    std::set<std::string> s;
    if (!choice) return s;
    if (!choice->dt_given) s.insert("--dt");
    if (choice->coupling_interval > 0 && !choice->coupling_given) s.insert("--coupling-interval");
    if (choice->thermal_interval > 0 && !choice->thermal_given) s.insert("--heat-interval");
    return s;
  }
};

/// `answers`: what the budget governs, in words, for --help.
inline void add_error_budget_option(CLI::App& app, ErrorBudgetOption& o, const std::string& answers) {
  app.add_option("--error-target", o.target,
                 "relative error the run may make in " + answers +
                     " (0.01 = 1 %): the time step and the gas and heat intervals are the cheapest whose error, as "
                     "the accuracy study (docs/accuracy.md) estimates it, stays within it; --dt, --coupling-interval "
                     "and --heat-interval given by hand win (their estimate is printed); 0: the thesis's own settings "
                     "(dt 7.5e-5 s, gas and heat every 50 steps)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

/// Runs the budget (when on) and writes its choice into dt and the intervals (`thermal` may be
/// null: no heat; `coupling` null: no gas). `named`: the options on the command line.
inline void apply_error_budget(ErrorBudgetOption& o, burden::analysis::Budget b, const std::set<std::string>& named,
                               double& dt, int* coupling, int* thermal) {
  o.choice.reset();
  if (o.target <= 0) return;
  b.target = o.target;
  b.gas = coupling != nullptr;
  b.heat = thermal != nullptr;
  if (named.count("--dt")) b.dt = dt;
  if (coupling && named.count("--coupling-interval")) b.coupling_interval = *coupling;
  if (thermal && named.count("--heat-interval")) b.thermal_interval = *thermal;
  try {
    o.choice = burden::analysis::choose_settings(b);
  } catch (const burden::ParameterError& e) {
    if (e.parameter() != "error target") throw;
    char t[32];
    std::snprintf(t, sizeof t, "%g", o.target);
    throw burden::ParameterError("error-target", "--error-target " + std::string(t) + " cannot be met: " + e.what());
  }
  dt = o.choice->dt;
  if (coupling) *coupling = o.choice->coupling_interval;
  if (thermal) *thermal = o.choice->thermal_interval;
}

/// A restart goes on with the settings its run used: the budget of the run that wrote the
/// checkpoint (its recorded --error-target, unless one is given here: then the options' check
/// refuses a different one by name). A checkpoint whose record has no --error-target was written
/// by a build before the budget, whose runs used the thesis's settings unless given: the budget
/// is off for it (said on stdout). Call before the options are resolved; `restart` empty: nothing.
inline void error_budget_for_restart(ErrorBudgetOption& o, const std::set<std::string>& named, const std::string& restart,
                                     const std::string& program) {
  if (restart.empty()) return;
  const burden::io::CheckpointReader r(restart);
  if (r.has("app:options")) {
    auto in = r.section("app:options");
    OptionValues theirs;
    in.get(theirs);
    in.finish();
    for (const auto& [name, value] : theirs)
      if (name == "--error-target") {
        if (!named.count("--error-target")) o.target = std::stod(value);
        return;
      }
  }
  if (named.count("--error-target")) return;  // given: the options' check decides
  o.target = 0;
  std::cout << program << ": the checkpoint was written before --error-target (an older build): its run goes on "
            << "with its own time step and intervals, as given or the thesis's defaults\n";
}

/// The settings the budget chose, into the run's options record (as "error-budget dt" and so on),
/// so that a restart whose build would choose otherwise is refused by name rather than mixing two
/// runs. Nothing when the budget is off.
inline void record_error_budget(const ErrorBudgetOption& o, OptionValues& run_options) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", o.target);  // the target in effect (0 where a restart turned it off)
  for (auto& [name, value] : run_options)
    if (name == "--error-target") value = b;
  if (!o.choice) return;
  std::snprintf(b, sizeof b, "%.17g", o.choice->dt);
  run_options.emplace_back("error-budget dt", b);
  if (o.choice->coupling_interval > 0)
    run_options.emplace_back("error-budget coupling-interval", std::to_string(o.choice->coupling_interval));
  if (o.choice->thermal_interval > 0)
    run_options.emplace_back("error-budget heat-interval", std::to_string(o.choice->thermal_interval));
  std::sort(run_options.begin(), run_options.end());
}

}  // namespace examples
