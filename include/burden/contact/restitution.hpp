// SPDX-License-Identifier: MIT
// burden: the damping constant c_n of the thesis's damped Hertz law from a restitution e.
#pragma once
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include "../core/error.hpp"

namespace burden::contact {

namespace detail {
/// Exit speed of a unit-speed impact in dimensionless form x'' = acc(x, x'), x(0) = 0, x'(0) = 1,
/// where acc already includes the clamp of the total force at zero. RK4, h = 2e-4 (errors in e
/// below 1e-5, checked against h/4 in the tests).
template <class Acc>
double exit_speed(Acc acc) {
  double x = 0, v = 1;
  const double h = 2.0e-4;
  for (int step = 0; step < 400000; ++step) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    // Once the clamped force is zero on the way out it stays zero (the elastic part falls faster
    // than the damping part): the particles have separated in effect and leave at speed -v.
    if (vn < 0 && (xn <= 0 || acc(xn, vn) == 0.0)) {
      if (xn <= 0) return -(v + (vn - v) * (x / (x - xn)));  // interpolate the crossing
      return -vn;
    }
    x = xn;
    v = vn;
  }
  return 0.0;  // fully damped: never came back
}

/// Bisection for the damping parameter that gives restitution e; e_of is decreasing.
template <class EOf>
double invert_restitution(double e, EOf e_of) {
  double lo = 0.0, hi = 1.0;
  while (e_of(hi) > e) hi *= 2.0;
  for (int it = 0; it < 48; ++it) {
    const double mid = 0.5 * (lo + hi);
    (e_of(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

template <class Solve>
double cached(double e, int law, Solve solve) {
  static std::mutex mutex;
  static std::map<std::pair<int, double>, double> cache;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find({law, e}); it != cache.end()) return it->second;
  }
  const double c = solve();
  std::lock_guard<std::mutex> lock(mutex);
  cache[{law, e}] = c;
  return c;
}
}  // namespace detail

/// Restitution of the damped Hertz law f = K d^1.5 + c_n sqrt(6 m E* sqrt(R* d)) v (MODEL.md
/// section 1) with the total normal force clamped at zero (no attraction before separation).
///
/// In units d = a x, t = b s with a/b the impact speed and b^2.5 = m/(K sqrt(v0)), the contact
/// obeys x'' = -x^1.5 - beta x^0.25 x', beta = sqrt(4.5) c_n: the restitution depends on c_n
/// alone, never on the impact speed, mass or modulus. Clamping is the physical choice; it needs a
/// larger c_n than the closed forms of Tsuji et al. (1992) or Antypov & Elliott (2011), which let
/// the force turn attractive at the end of the contact.
inline double hertz_restitution_from_damping(double c_n) {
  const double beta = std::sqrt(4.5) * c_n;
  return detail::exit_speed([beta](double x, double v) {
    const double xp = x > 0 ? x : 0.0;
    const double f = xp * std::sqrt(xp) + beta * std::sqrt(std::sqrt(xp)) * v;
    return -(f > 0 ? f : 0.0);
  });
}

/// The c_n of the thesis's damped Hertz law that gives restitution e, e in (0, 1]. Cached: it is
/// called once per material pair and costs some milliseconds.
inline double hertz_damping_from_restitution(double e) {
  require("restitution", e, Range::left_open(0.0, 1.0));
  if (e == 1.0) return 0.0;
  return detail::cached(e, 0, [e] { return detail::invert_restitution(e, hertz_restitution_from_damping); });
}

/// Restitution of a linear spring-dashpot f = k d + 2 zeta sqrt(k m) v, force clamped at zero.
inline double linear_restitution_from_damping_ratio(double zeta) {
  return detail::exit_speed([zeta](double x, double v) {
    const double f = (x > 0 ? x : 0.0) + 2.0 * zeta * v;
    return -(f > 0 ? f : 0.0);
  });
}

/// The damping ratio zeta of the clamped linear spring-dashpot that gives restitution e. Without the
/// clamp it would be -ln e / sqrt(pi^2 + ln^2 e); the clamp ends the contact early, so more is needed.
inline double linear_damping_ratio_from_restitution(double e) {
  require("restitution", e, Range::left_open(0.0, 1.0));
  if (e == 1.0) return 0.0;
  return detail::cached(e, 1, [e] { return detail::invert_restitution(e, linear_restitution_from_damping_ratio); });
}

}  // namespace burden::contact
