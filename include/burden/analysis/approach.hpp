// SPDX-License-Identifier: MIT
// burden: how far a record is from its steady value. Fits v(t) = v_inf - A exp(-(t - t0) / tau)
// to the tail of a time series (a mean bed temperature, a wall column's speed) and says what the
// steady value would be, how sure the fit is of it, and whether the record has come near enough
// to it for the extrapolation to be worth anything. Time in s; values in their own unit (SI).
//
// Why a fit and not the last value: a heated bed with real heat capacities is still rising when
// a run has to stop, and "is the steady temperature linear in the discharge rate" is a question
// about v_inf, not about where each run happened to be stopped.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "../core/error.hpp"

namespace burden::analysis {

/// The fitted approach. `determined` is false where the record is still a ramp (the best time
/// constant is longer than the fitted window): v_inf then lies beyond what the data can say.
struct Approach {
  double final_value = std::numeric_limits<double>::quiet_NaN();    ///< v_inf, the value's unit
  double uncertainty = std::numeric_limits<double>::quiet_NaN();    ///< of v_inf (fit_approach), the value's unit
  double time_constant = std::numeric_limits<double>::quiet_NaN();  ///< tau, s; NaN where the record is flat (no approach to fit)
  double last_value = std::numeric_limits<double>::quiet_NaN();     ///< the fitted curve at the last sample
  double drift = std::numeric_limits<double>::quiet_NaN();          ///< its slope there, the value's unit per s
  double rms_residual = std::numeric_limits<double>::quiet_NaN();   ///< of the samples about the curve
  double window = 0.0;                                               ///< fitted span of time, s
  std::size_t samples = 0;
  bool determined = false;
  /// How far the record's end still is from the steady value.
  double remaining() const noexcept { return final_value - last_value; }
};

namespace detail {

/// Least squares of v = c0 + c1 exp(-(t - t0) / tau) at a fixed tau: c0, c1, the residual sum
/// of squares and the standard error of c0 (from the residual's variance, as if uncorrelated).
struct FixedTauFit {
  double c0 = 0, c1 = 0, rss = 0, se_c0 = 0, se_c1 = 0, mean = 0, sd = 0;  ///< mean, sd: of the values
};

inline FixedTauFit fit_fixed_tau(const std::vector<double>& t, const std::vector<double>& v, double tau) {
  const double t0 = t.front();
  const std::size_t n = t.size();
  double me = 0, mv = 0;
  std::vector<double> e(n);
  for (std::size_t k = 0; k < n; ++k) {
    e[k] = std::exp(-(t[k] - t0) / tau);
    me += e[k];
    mv += v[k];
  }
  me /= double(n);
  mv /= double(n);
  double see = 0, sev = 0, svv = 0;
  for (std::size_t k = 0; k < n; ++k) {
    see += (e[k] - me) * (e[k] - me);
    sev += (e[k] - me) * (v[k] - mv);
    svv += (v[k] - mv) * (v[k] - mv);
  }
  FixedTauFit f;
  f.mean = mv;
  f.sd = n > 1 ? std::sqrt(svv / double(n - 1)) : 0.0;
  f.c1 = see > 0 ? sev / see : 0.0;
  f.c0 = mv - f.c1 * me;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = v[k] - f.c0 - f.c1 * e[k];
    f.rss += r * r;
  }
  // Var(c0) = sigma^2 (1/n + me^2 / see): the intercept of a centred line, read at e = 0.
  const double s2 = n > 3 ? f.rss / double(n - 3) : 0.0;
  f.se_c0 = std::sqrt(s2 * (1.0 / double(n) + (see > 0 ? me * me / see : 0.0)));
  f.se_c1 = see > 0 ? std::sqrt(s2 / see) : 0.0;
  return f;
}

/// The best tau of a record by its residual: a scan in log tau, then golden section between the
/// scan's neighbours of its minimum. Bounded by [window / 50, window * 100].
inline Approach fit_tail(const std::vector<double>& t, const std::vector<double>& v) {
  const double window = t.back() - t.front();
  const double lo = std::log(window / 50.0), hi = std::log(window * 100.0);
  constexpr int scan = 64;
  auto rss = [&](double u) { return fit_fixed_tau(t, v, std::exp(u)).rss; };
  int best = 0;
  double best_rss = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= scan; ++k) {
    const double r = rss(lo + (hi - lo) * k / scan);
    if (r < best_rss) { best_rss = r; best = k; }
  }
  double a = lo + (hi - lo) * std::max(best - 1, 0) / scan, b = lo + (hi - lo) * std::min(best + 1, scan) / scan;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = rss(x1), f2 = rss(x2);
  for (int it = 0; it < 80 && b - a > 1e-10; ++it) {
    if (f1 < f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = rss(x1); }
    else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = rss(x2); }
  }
  const double tau = std::exp(0.5 * (a + b));
  const FixedTauFit f = fit_fixed_tau(t, v, tau);
  const std::size_t n = t.size();
  auto residual = [&](std::size_t k, bool flat) {
    return flat ? v[k] - f.mean : v[k] - f.c0 - f.c1 * std::exp(-(t[k] - t.front()) / tau);
  };
  // The standard errors assume independent residuals; a bed's temperature wanders on the time
  // scale of its charging (minutes), so they are inflated by the batch-means factor: 8
  // consecutive blocks of m samples, VIF = m var(block means) / var(residuals) (1 for white scatter).
  auto inflation = [&](bool flat, double var) {
    constexpr std::size_t blocks = 8;
    if (n < 2 * blocks || !(var > 0)) return 1.0;
    std::vector<double> mean(blocks, 0.0);
    std::vector<std::size_t> count(blocks, 0);
    for (std::size_t k = 0; k < n; ++k) {
      mean[k * blocks / n] += residual(k, flat);
      ++count[k * blocks / n];
    }
    double mm = 0;
    for (std::size_t j = 0; j < blocks; ++j) mm += (mean[j] /= double(count[j])) / double(blocks);
    double sb2 = 0;
    for (double x : mean) sb2 += (x - mm) * (x - mm) / double(blocks - 1);
    return std::max(1.0, double(n) / double(blocks) * sb2 / var);
  };
  const double vif = inflation(false, n > 3 ? f.rss / double(n - 3) : 0.0);
  Approach r;
  r.window = window;
  r.samples = n;
  // An approach the record cannot tell from its own wander (its amplitude within two inflated
  // standard errors) is no approach: the record is flat, steady at its mean.
  if (!(std::abs(f.c1) > 2.0 * f.se_c1 * std::sqrt(vif))) {
    const double vif0 = inflation(true, f.sd * f.sd);
    r.final_value = r.last_value = f.mean;
    r.drift = 0.0;
    r.rms_residual = f.sd * std::sqrt(double(n - 1) / double(n));
    r.uncertainty = 2.0 * f.sd / std::sqrt(double(n)) * std::sqrt(vif0);
    r.determined = true;
    return r;
  }
  r.final_value = f.c0;
  r.time_constant = tau;
  const double e_last = std::exp(-window / tau);
  r.last_value = f.c0 + f.c1 * e_last;
  r.drift = -f.c1 * e_last / tau;
  r.rms_residual = std::sqrt(f.rss / double(n));
  r.uncertainty = 2.0 * f.se_c0 * std::sqrt(vif);  // about 95 %
  // Steady where the curve has turned over within the window, or where it is flat already (a
  // remaining step below the samples' own scatter needs no time constant).
  r.determined = tau <= window || std::abs(r.remaining()) <= r.rms_residual;
  return r;
}

}  // namespace detail

/// Fits the approach to the samples with t >= from. The uncertainty of v_inf is twice the fit's
/// own standard error (inflated where the residuals are correlated: batch means) plus the difference between v_inf from the whole window and from its later
/// half alone (at the same tau): the second catches what the first cannot, a record whose noise
/// is correlated (batches of cold burden charged) or whose tail bends away from one exponential. Needs at least 8 samples from
/// `from` on, in increasing time, all finite.
inline Approach fit_approach(const std::vector<double>& t, const std::vector<double>& v, double from = 0.0) {
  if (t.size() != v.size())
    throw ParameterError("approach.samples", "parameter 'approach.samples': " + std::to_string(t.size()) +
                                                 " times against " + std::to_string(v.size()) + " values; they must pair");
  std::vector<double> ts, vs;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < from) continue;
    require("approach.time", t[k], Range::finite(), "s");
    require("approach.value", v[k], Range::finite(), "");
    if (!ts.empty() && !(t[k] > ts.back()))
      throw ParameterError("approach.time", "parameter 'approach.time': the samples' times must increase (" +
                                                std::to_string(ts.back()) + " s, then " + std::to_string(t[k]) + " s)");
    ts.push_back(t[k]);
    vs.push_back(v[k]);
  }
  constexpr std::size_t need = 8;
  if (ts.size() < need)
    throw ParameterError("approach.from", "parameter 'approach.from' = " + std::to_string(from) + " s leaves " +
                                              std::to_string(ts.size()) + " samples; the fit needs at least " +
                                              std::to_string(need));
  Approach whole = detail::fit_tail(ts, vs);
  const double mid = 0.5 * (ts.front() + ts.back());
  std::vector<double> th, vh;
  for (std::size_t k = 0; k < ts.size(); ++k)
    if (ts[k] >= mid) { th.push_back(ts[k]); vh.push_back(vs[k]); }
  // The later half at the whole window's tau: a free tau there would wander to a ramp on a flat,
  // noisy tail and extrapolate without bound; at a fixed tau the half's v_inf is a line's intercept.
  if (th.size() >= need / 2) {
    // a flat record's steady value is its mean: the later half's mean, no fit at a made-up tau
    const double half = std::isnan(whole.time_constant)
                            ? std::accumulate(vh.begin(), vh.end(), 0.0) / double(vh.size())
                            : detail::fit_fixed_tau(th, vh, whole.time_constant).c0;
    whole.uncertainty += std::abs(half - whole.final_value);
  }
  return whole;
}

}  // namespace burden::analysis
