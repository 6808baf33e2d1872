// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::analysis: the error a choice of time step, coupling interval and thermal interval
// carries, from the measured accuracy study (bench/accuracy.cpp, docs/accuracy.md). The study
// swept one setting at a time around the thesis's defaults and measured, per scene and quantity,
// the relative deviation from an analytic answer or from a fine-setting reference run; its
// numbers live in the generated accuracy_table.hpp. error_estimate() interpolates them log-log
// and adds the settings' shares (one-at-a-time errors: their sum bounds the combined error
// where the settings' effects add), and says when a setting lies outside what was measured.
// Units: dt as a fraction of the Rayleigh time (TimeStepReport::fraction_rayleigh()), intervals
// in DEM steps, cell size in sphere diameters; errors are relative (0.01 = 1 %).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "../core/error.hpp"
#include "accuracy_table.hpp"

namespace burden::analysis {

/// A swept setting of the study (the `parameter` of accuracy_points).
enum class Knob { dt_fraction, coupling_interval, thermal_interval, cell_size };

inline std::string_view knob_name(Knob k) noexcept {
  switch (k) {
    case Knob::dt_fraction: return "dt_fraction";
    case Knob::coupling_interval: return "coupling_interval";
    case Knob::thermal_interval: return "thermal_interval";
    case Knob::cell_size: return "cell_size";
  }
  return "";
}

/// One setting's error read from the study.
struct KnobError {
  double error = 0;       ///< relative
  bool measured = false;  ///< this scene and quantity swept the knob
  bool in_range = true;   ///< the value lies within the swept values
  double lo = 0, hi = 0;  ///< the swept values
};

namespace detail {

inline std::vector<AccuracyPoint> sweep(std::string_view scene, std::string_view quantity, std::string_view knob) {
  std::vector<AccuracyPoint> pts;
  for (const AccuracyPoint& p : accuracy_points)
    if (scene == p.scene && quantity == p.quantity && knob == p.parameter) pts.push_back(p);
  std::sort(pts.begin(), pts.end(), [](const AccuracyPoint& a, const AccuracyPoint& b) { return a.value < b.value; });
  return pts;
}

inline bool known(std::string_view scene, std::string_view quantity) {
  for (const AccuracyPoint& p : accuracy_points)
    if (scene == p.scene && quantity == p.quantity) return true;
  return false;
}

}  // namespace detail

/// The error the study measured for `scene` / `quantity` with setting `knob` at `value` (the
/// others at their defaults). Between two measured points: log-log interpolation (linear next to
/// the reference point, whose error is 0 by definition). Finer than the finest point: the finest
/// point's error (the study cannot resolve less); coarser than the coarsest: the log-log trend of
/// the last two points extended, at least the last error, flagged out of range. A knob the scene
/// did not sweep gives measured = false and error 0. Throws ParameterError for an unknown scene
/// or quantity.
inline KnobError error_along(std::string_view scene, std::string_view quantity, Knob knob, double value) {
  if (!detail::known(scene, quantity))
    throw ParameterError("accuracy.scene", "the accuracy study has no quantity '" + std::string(quantity) +
                                               "' for scene '" + std::string(scene) + "' (see accuracy_table.hpp)");
  require("accuracy." + std::string(knob_name(knob)), value, Range::positive());
  const auto pts = detail::sweep(scene, quantity, knob_name(knob));
  KnobError out;
  if (pts.empty()) return out;
  out.measured = true;
  out.lo = pts.front().value;
  out.hi = pts.back().value;
  const double tol = 1e-9 * out.hi;
  if (value <= out.lo + tol) {
    out.in_range = value >= out.lo - tol;
    out.error = pts.front().error;
    return out;
  }
  std::size_t k = 1;
  while (k < pts.size() && pts[k].value < value - tol) ++k;
  if (k == pts.size()) {  // coarser than measured: extend the last two points' trend
    out.in_range = false;
    const AccuracyPoint &a = pts.size() >= 2 ? pts[pts.size() - 2] : pts.back(), &b = pts.back();
    double slope = 1;
    if (a.error > 0 && b.error > 0 && b.value > a.value)
      slope = std::max(0.0, std::log(b.error / a.error) / std::log(b.value / a.value));
    out.error = b.error * std::pow(value / b.value, slope);
    return out;
  }
  const AccuracyPoint &a = pts[k - 1], &b = pts[k];
  if (value >= b.value - tol) {
    out.error = b.error;
  } else if (a.error > 0 && b.error > 0) {
    const double f = std::log(value / a.value) / std::log(b.value / a.value);
    out.error = std::exp(std::log(a.error) + f * std::log(b.error / a.error));
  } else {
    out.error = a.error + (b.error - a.error) * (value - a.value) / (b.value - a.value);
  }
  return out;
}

/// The floor of a quantity, where the study measured one: what a change that should not matter
/// makes of it (the bed: another random pour; the slot: dt x (1 + 1e-6)) in a chaotic scene.
/// Deviations at or below it are not resolved. NaN where not measured.
inline double error_floor(std::string_view scene, std::string_view quantity) {
  for (const AccuracyPoint& p : accuracy_points)
    if (scene == p.scene && quantity == p.quantity && std::string_view(p.parameter) == "floor") return p.error;
  return std::numeric_limits<double>::quiet_NaN();
}

/// The estimate for a set of settings.
struct ErrorEstimate {
  std::string scene, quantity;
  double error = 0;                ///< relative: the sum of the knobs' shares
  KnobError dt, coupling, thermal;  ///< each knob's share
  double floor = std::numeric_limits<double>::quiet_NaN();  ///< what a change that should not matter moves, where measured
  bool in_range = true;            ///< every given setting within the measured sweeps
  std::string note;                ///< which settings lay outside, in words

  /// "3.1 % (dt 0.2 %, coupling 2.4 %, thermal 0.5 %; floor 1.2 %)".
  std::string str() const {
    std::ostringstream s;
    s.precision(2);
    auto pc = [&](double e) {
      std::ostringstream q;
      q.precision(e < 0.001 ? 1 : 2);
      q << 100 * e << " %";
      return q.str();
    };
    s << pc(error) << " (";
    bool first = true;
    for (auto [name, k] : {std::pair{"dt", &dt}, std::pair{"coupling", &coupling}, std::pair{"thermal", &thermal}}) {
      if (!k->measured) continue;
      s << (first ? "" : ", ") << name << " " << pc(k->error);
      first = false;
    }
    if (std::isfinite(floor)) s << (first ? "" : "; ") << "floor " << pc(floor);
    s << ")";
    if (!in_range) s << " [" << note << "]";
    return s.str();
  }
};

/// The error of `quantity` in `scene` at dt = dt_fraction x the Rayleigh time, a gas step every
/// coupling_interval DEM steps and a thermal update every thermal_interval, the intervals counted
/// in steps of the study's dt (accuracy_study_dt; estimate_at below converts a run's own, and
/// equals this at that dt): the knobs' errors
/// (error_along) added. A non-positive interval means the run has no gas (or no heat) and adds
/// nothing. Scenes and quantities: those of accuracy_points (e.g. "slot" with "velocity_field",
/// "mean_temperature", "discharged_mass"). Throws ParameterError for an unknown scene or
/// quantity or a non-positive dt_fraction.
inline ErrorEstimate error_estimate(std::string_view scene, std::string_view quantity, double dt_fraction,
                                    double coupling_interval, double thermal_interval) {
  require("accuracy.dt_fraction", dt_fraction, Range::positive());
  ErrorEstimate e;
  e.scene = scene;
  e.quantity = quantity;
  e.dt = error_along(scene, quantity, Knob::dt_fraction, dt_fraction);
  if (coupling_interval > 0) e.coupling = error_along(scene, quantity, Knob::coupling_interval, coupling_interval);
  if (thermal_interval > 0) e.thermal = error_along(scene, quantity, Knob::thermal_interval, thermal_interval);
  e.error = e.dt.error + e.coupling.error + e.thermal.error;
  e.floor = error_floor(scene, quantity);
  std::ostringstream n;
  auto flag = [&](const char* name, const KnobError& k, double v) {
    if (!k.measured || k.in_range) return;
    e.in_range = false;
    n << (n.tellp() > 0 ? "; " : "") << name << " " << v << " outside the measured " << k.lo << " .. " << k.hi
      << (v > k.hi ? " (extrapolated)" : " (finer: at most the finest point's error)");
  };
  flag("dt/t_R", e.dt, dt_fraction);
  flag("coupling interval", e.coupling, coupling_interval);
  flag("thermal interval", e.thermal, thermal_interval);
  e.note = n.str();
  return e;
}

/// The estimate for one quantity at a run's own settings: dt in s against the Rayleigh time, the
/// intervals read at the study's interval of equal time span (0: none).
inline ErrorEstimate estimate_at(std::string_view scene, std::string_view quantity, double dt, double rayleigh_time,
                                 int coupling_interval, int thermal_interval) {
  require("accuracy.dt", dt, Range::positive(), "s");
  require("accuracy.rayleigh_time", rayleigh_time, Range::positive(), "s");
  const double to_study = dt / accuracy_study_dt;
  return error_estimate(scene, quantity, dt / rayleigh_time, coupling_interval > 0 ? coupling_interval * to_study : 0.0,
                        thermal_interval > 0 ? thermal_interval * to_study : 0.0);
}

/// The examples' end-of-run block: the settings a run used (dt in s against the Rayleigh time of
/// its particles, the coupling and thermal intervals in its own DEM steps; <= 0: none), its wall
/// time in s, and the estimate those settings carry for each of `quantities` of `scene`, one line
/// each ("not in the study" for a quantity the table lacks).
inline std::string accuracy_summary(std::string_view scene, const std::vector<std::string>& quantities, double dt,
                                    double rayleigh_time, int coupling_interval, int thermal_interval, double wall_s) {
  std::ostringstream s;
  s.precision(3);
  s << "  accuracy (docs/accuracy.md, " << accuracy_study_mode << " study of scene '" << scene << "'): dt "
    << 100 * dt / rayleigh_time << " % of the Rayleigh time";
  if (coupling_interval > 0) s << ", gas every " << coupling_interval << " steps";
  if (thermal_interval > 0) s << ", heat every " << thermal_interval << " steps";
  s << "; run time " << wall_s << " s\n";
  for (const std::string& q : quantities) {
    s << "    " << q << ": ";
    if (detail::known(scene, q))
      s << estimate_at(scene, q, dt, rayleigh_time, coupling_interval, thermal_interval).str() << "\n";
    else
      s << "not in the study\n";  // an example must finish its summary whatever the table holds
  }
  s << "    (each the sum of the settings' one-at-a-time errors against a fine run: an upper bound)\n";
  return s.str();
}

}  // namespace burden::analysis
