// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::analysis: settings chosen by an error budget. Given the answers a run must get right (a
// scene and quantities of the accuracy study, docs/accuracy.md), an error target and the
// particles' Rayleigh time, choose_settings() picks the DEM time step, coupling interval and
// thermal interval of least estimated cost whose estimated error stays within the target for
// every answer. Settings given by hand are kept as given; their estimate is reported, and a
// target they make unreachable is reported, not refused.
//
// Two conventions make one table serve other time steps:
// - an interval enters the estimate by the time it spans: a gas step every N DEM steps of dt is
//   read at the study's interval of the same gas step, N dt / accuracy_study_dt (the lag of the
//   coupling and of the thermal update is one of time, not of steps);
// - a knob's error at or below the quantity's chaotic floor (a change that should not matter, as
//   the study measured it) is not an error the setting made: the budget counts
//   sqrt(max(0, e^2 - floor^2)) per knob (independent scatter adds in quadrature), unless
//   Budget::discount_floor is off. The raw estimate is reported beside it.
// Choices stay within the measured sweeps (no extrapolation) and at or below
// Budget::max_dt_fraction of the Rayleigh time (the solver's own warning, core/timestep.hpp).
// Units: s; errors relative (0.01 = 1 %); intervals in DEM steps.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "accuracy.hpp"

namespace burden::analysis {

/// What a run must get right, and what it may choose.
struct Budget {
  std::string scene;                    ///< a scene of the accuracy table ("slot", "slot_thesis")
  std::vector<std::string> quantities;  ///< the answers the budget governs (each within `target`)
  double target = 0.01;                 ///< relative error allowed for each of them
  double rayleigh_time = 0;             ///< s, of the scene's particles (the smallest)
  bool gas = false, heat = false;       ///< which intervals exist
  std::optional<double> dt;             ///< s, given by hand: kept
  std::optional<int> coupling_interval, thermal_interval;  ///< given by hand: kept
  /// The thesis's own settings: the speed-up's basis.
  double reference_dt = 7.5e-5;
  int reference_coupling = 50, reference_thermal = 50;
  double max_dt_fraction = 0.2;         ///< dt at most this share of the Rayleigh time
  bool thermal_divides_coupling = false;///< the heat studies' update rule (heat_study.hpp)
  /// The cost model of the choice and of the speed-up, in DEM steps' time: one gas exchange, one
  /// thermal update, and the work per simulated second that no time step saves (neighbour-list
  /// rebuilds, which the particles' motion triggers, discharge and charging). Measured on the
  /// chapter-4 thesis bed (docs/accuracy.md, slot_thesis: 3.8 ms per DEM step, 9.4 ms per gas
  /// exchange, 8.6 s of such work per simulated second) and for the thermal engine
  /// (docs/performance.md: all four mechanisms about 8 DEM steps per update).
  double gas_step_cost = 2.5, heat_update_cost = 8, time_cost = 2250;
  bool discount_floor = true;           ///< count knob errors within the chaotic floor as none

  void validate() const {
    require("budget.target", target, Range::left_open(0.0, 1.0));
    require("budget.rayleigh_time", rayleigh_time, Range::positive(), "s");
    require("budget.reference_dt", reference_dt, Range::positive(), "s");
    require("budget.max_dt_fraction", max_dt_fraction, Range::closed(1e-4, 1.0));
    require("budget.gas_step_cost", gas_step_cost, Range::non_negative());
    require("budget.heat_update_cost", heat_update_cost, Range::non_negative());
    require("budget.time_cost", time_cost, Range::non_negative(), "DEM steps per simulated s");
    if (quantities.empty()) throw ParameterError("budget.quantities", "the error budget governs no quantity; allowed: at least one");
    for (const auto& q : quantities)
      if (!detail::known(scene, q))
        throw ParameterError("budget.quantities", "the accuracy study has no quantity '" + q + "' for scene '" + scene +
                                                      "' (see accuracy_table.hpp)");
    if (dt) require("budget.dt", *dt, Range::positive(), "s");
    if (coupling_interval) require("budget.coupling_interval", double(*coupling_interval), Range::closed(1, 1e9));
    if (thermal_interval) require("budget.thermal_interval", double(*thermal_interval), Range::closed(1, 1e9));
  }
};

/// The settings a budget chose, and what they are estimated to cost in error and time.
struct BudgetChoice {
  std::string scene;
  double target = 0;
  double dt = 0;                        ///< s
  double rayleigh_time = 0;             ///< s
  int coupling_interval = 0, thermal_interval = 0;  ///< 0: the run has none
  bool dt_given = false, coupling_given = false, thermal_given = false;
  std::vector<ErrorEstimate> estimates; ///< per governed quantity, raw (the knobs' shares added)
  std::vector<double> counted;          ///< per governed quantity, as the budget counted it
  bool within = true;                   ///< every counted error within the target
  double speedup = 1;                   ///< cost of the thesis's settings over these (the cost model's)
  double reference_dt = 0;
  int reference_coupling = 0, reference_thermal = 0;

  /// The summary block: the settings (each "chosen" or "given"), the speed-up, one line per
  /// governed quantity.
  std::string str() const {
    std::ostringstream s;
    s.precision(3);
    auto pc = [](double e) {
      std::ostringstream q;
      q.precision(2);
      q << 100 * e << " %";
      return q.str();
    };
    s << "  error budget " << pc(target) << " (scene '" << scene << "' of docs/accuracy.md): dt " << dt << " s ("
      << 100 * dt / rayleigh_time << " % of the Rayleigh time, " << (dt_given ? "given" : "chosen") << ")";
    if (coupling_interval > 0)
      s << ", gas every " << coupling_interval << " steps (" << 1e3 * coupling_interval * dt << " ms, "
        << (coupling_given ? "given" : "chosen") << ")";
    if (thermal_interval > 0)
      s << ", heat every " << thermal_interval << " steps (" << 1e3 * thermal_interval * dt << " ms, "
        << (thermal_given ? "given" : "chosen") << ")";
    s << "\n    estimated " << speedup << " times faster than the thesis's settings (dt " << reference_dt << " s";
    if (coupling_interval > 0) s << ", gas every " << reference_coupling;
    if (thermal_interval > 0) s << ", heat every " << reference_thermal;
    s << ")\n";
    for (std::size_t k = 0; k < estimates.size(); ++k) {
      s << "    " << estimates[k].quantity << ": " << pc(counted[k]) << " counted";
      if (counted[k] < estimates[k].error * (1 - 1e-3)) s << " (beyond the chaotic floor)";
      s << "; raw " << estimates[k].str() << (counted[k] > target ? "  ABOVE THE TARGET" : "") << "\n";
    }
    if (!within)
      s << "    the settings given by hand leave the estimate above the target: refine them, or drop them to let the "
           "budget choose\n";
    return s.str();
  }
};

namespace detail {

/// A knob's error as the budget counts it: within the floor counts as none.
inline double counted_share(const KnobError& k, double floor, bool discount) {
  if (!discount || !std::isfinite(floor) || floor <= 0) return k.error;
  return std::sqrt(std::max(0.0, k.error * k.error - floor * floor));
}

/// An estimate as the budget counts it: the knobs' shares, each less the floor, added.
inline double counted(const ErrorEstimate& e, bool discount) {
  return counted_share(e.dt, e.floor, discount) + counted_share(e.coupling, e.floor, discount) +
         counted_share(e.thermal, e.floor, discount);
}

/// The cost of a simulated second in DEM steps' time: the steps, gas exchanges and thermal
/// updates, and the work no time step saves.
inline double run_cost(const Budget& b, double dt, int coupling, int thermal) {
  double per_step = 1;
  if (coupling > 0) per_step += b.gas_step_cost / coupling;
  if (thermal > 0) per_step += b.heat_update_cost / thermal;
  return per_step / dt + b.time_cost;
}

/// The largest value a knob of `scene` was swept to, over the governed quantities that swept it
/// (the smallest of their ends: a choice must lie within every sweep); +inf where none swept it.
inline double knob_limit(const Budget& b, Knob k) {
  double hi = std::numeric_limits<double>::infinity();
  for (const auto& q : b.quantities) {
    const auto pts = sweep(b.scene, q, knob_name(k));
    if (!pts.empty()) hi = std::min(hi, pts.back().value);
  }
  return hi;
}

}  // namespace detail

/// The settings of least estimated cost within the budget (see the file's comment). Throws
/// ParameterError for a malformed budget, and ("error target") for a target below a governed
/// quantity's floor (the study cannot resolve it) or one no choice within the measured sweeps
/// meets although nothing given by hand stands in the way: the message gives what it can promise.
inline BudgetChoice choose_settings(const Budget& b) {
  b.validate();
  // below a quantity's floor the study cannot tell a setting's error from chaos: no promise
  for (const auto& q : b.quantities) {
    const double f = error_floor(b.scene, q);
    if (std::isfinite(f) && b.target < f) {
      std::ostringstream m;
      m.precision(3);
      m << "an error target of " << 100 * b.target << " % is below what the accuracy study resolves for " << q
        << " of scene '" << b.scene << "' (its chaotic floor, " << 100 * f << " %); allowed: at least " << 100 * f << " %";
      throw ParameterError("error target", m.str());
    }
  }
  const double tR = b.rayleigh_time;
  // candidate values of each knob: the given one, or a fine grid within the measured sweeps
  std::vector<double> dts;
  if (b.dt) {
    dts.push_back(*b.dt);
  } else {
    const double hi = std::min(b.max_dt_fraction, detail::knob_limit(b, Knob::dt_fraction)) * tR;
    for (double dt = std::min(b.reference_dt, hi) / 4; dt <= hi * (1 + 1e-12); dt *= std::pow(2.0, 1.0 / 32)) dts.push_back(dt);
    for (const auto& q : b.quantities)
      for (const AccuracyPoint& p : detail::sweep(b.scene, q, knob_name(Knob::dt_fraction)))
        if (p.value * tR <= hi * (1 + 1e-12)) dts.push_back(p.value * tR);
    dts.push_back(std::min(b.reference_dt, hi));
  }
  const double coupling_hi = detail::knob_limit(b, Knob::coupling_interval) * accuracy_study_dt;  // s of gas step
  const double thermal_hi = detail::knob_limit(b, Knob::thermal_interval) * accuracy_study_dt;    // s of heat step

  struct Best {
    bool found = false;
    double cost = std::numeric_limits<double>::infinity(), worst = std::numeric_limits<double>::infinity();
    double dt = 0;
    int coupling = 0, thermal = 0;
  } best, least;  // best: cheapest within the target; least: smallest worst error (the fallback)
  // a chosen knob past its sweep's coarse end is an extrapolation: never chosen (a finer one than
  // measured is: its error is at most the finest point's); given knobs are as given
  auto beyond = [](const KnobError& k, double value) { return k.measured && value > k.hi * (1 + 1e-9); };
  auto evaluate = [&](double dt, int nc, int nt) {
    double worst = 0;
    bool extrapolated = false;
    const double to_study = dt / accuracy_study_dt;
    for (std::size_t q = 0; q < b.quantities.size(); ++q) {
      const ErrorEstimate e = estimate_at(b.scene, b.quantities[q], dt, tR, nc, nt);
      worst = std::max(worst, detail::counted(e, b.discount_floor));
      extrapolated = extrapolated || (!b.dt && beyond(e.dt, dt / tR)) ||
                     (!b.coupling_interval && nc > 0 && beyond(e.coupling, nc * to_study)) ||
                     (!b.thermal_interval && nt > 0 && beyond(e.thermal, nt * to_study));
    }
    const double cost = detail::run_cost(b, dt, nc, nt);
    if (worst < least.worst - 1e-15 || (worst <= least.worst + 1e-15 && cost < least.cost))
      least = {true, cost, worst, dt, nc, nt};
    if (!extrapolated && worst <= b.target * (1 + 1e-12) &&
        (cost < best.cost * (1 - 1e-12) || (cost <= best.cost * (1 + 1e-12) && worst < best.worst)))
      best = {true, cost, worst, dt, nc, nt};
  };
  // interval candidates: whole numbers of steps on a 2^(1/8) grid of the time they span, up to
  // the longest measured (every whole number below 16); `keep` filters them (divisors)
  auto intervals = [](double span_hi, double dt, auto keep) {
    std::vector<int> v;
    const int top = std::max(1, static_cast<int>(std::floor(span_hi / dt * (1 + 1e-9))));
    for (double x = 1; x <= top * (1 + 1e-12); x = std::max(x + 1, x * std::pow(2.0, 1.0 / 8))) {
      const int n = static_cast<int>(std::floor(x + 1e-9));
      if ((v.empty() || v.back() != n) && keep(n)) v.push_back(n);
    }
    if (v.empty() || v.back() != top) if (keep(top)) v.push_back(top);
    return v;
  };
  for (double dt : dts) {
    std::vector<int> ncs{0};
    if (b.gas) {
      // a thermal interval given by hand that must divide the coupling interval: its multiples
      const int given_th = b.heat && b.thermal_divides_coupling && b.thermal_interval ? *b.thermal_interval : 1;
      ncs = b.coupling_interval ? std::vector<int>{*b.coupling_interval}
                                : intervals(std::max(coupling_hi, given_th * dt), dt, [&](int n) { return n % given_th == 0; });
      if (ncs.empty()) ncs.push_back(given_th);
    }
    for (int nc : ncs) {
      std::vector<int> nts{0};
      if (b.heat) {
        if (b.thermal_interval) {
          nts = {*b.thermal_interval};
        } else if (b.thermal_divides_coupling && nc > 0) {
          nts.clear();  // the divisors of the coupling interval within the sweep
          for (int n = 1; n <= nc; ++n)
            if (nc % n == 0 && n * dt <= thermal_hi * (1 + 1e-9)) nts.push_back(n);
          if (nts.empty()) nts.push_back(1);
        } else {
          nts = intervals(thermal_hi, dt, [](int) { return true; });
        }
      }
      for (int nt : nts) evaluate(dt, nc, nt);
    }
  }
  const bool any_given = b.dt || (b.gas && b.coupling_interval) || (b.heat && b.thermal_interval);
  if (!best.found && !any_given) {
    std::ostringstream m;
    m.precision(3);
    m << "no time step and intervals within the accuracy study's sweeps keep ";
    for (std::size_t q = 0; q < b.quantities.size(); ++q) m << (q ? ", " : "") << b.quantities[q];
    m << " of scene '" << b.scene << "' within " << 100 * b.target << " %; allowed: an error target of at least "
      << 100 * least.worst << " % (the least the study can promise here), or settings given by hand";
    throw ParameterError("error target", m.str());
  }
  const Best& pick = best.found ? best : least;
  BudgetChoice c;
  c.scene = b.scene;
  c.target = b.target;
  // a chosen dt down to 3 significant digits (a value a person can type back; never coarser)
  c.dt = b.dt ? pick.dt : [](double dt) {
    const double unit = std::pow(10.0, std::floor(std::log10(dt)) - 2);
    return std::floor(dt / unit * (1 + 1e-12)) * unit;
  }(pick.dt);
  c.rayleigh_time = tR;
  c.coupling_interval = pick.coupling;
  c.thermal_interval = pick.thermal;
  c.dt_given = b.dt.has_value();
  c.coupling_given = b.gas && b.coupling_interval.has_value();
  c.thermal_given = b.heat && b.thermal_interval.has_value();
  c.within = best.found;
  for (const auto& q : b.quantities) {
    const ErrorEstimate e = estimate_at(b.scene, q, c.dt, tR, c.coupling_interval, c.thermal_interval);
    c.counted.push_back(detail::counted(e, b.discount_floor));
    c.estimates.push_back(e);
  }
  c.reference_dt = b.reference_dt;
  c.reference_coupling = b.reference_coupling;
  c.reference_thermal = b.reference_thermal;
  c.speedup = detail::run_cost(b, b.reference_dt, b.gas ? b.reference_coupling : 0, b.heat ? b.reference_thermal : 0) /
              detail::run_cost(b, c.dt, c.coupling_interval, c.thermal_interval);
  return c;
}

}  // namespace burden::analysis
