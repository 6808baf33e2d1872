// SPDX-License-Identifier: MIT
// burden: normal contact laws (the first slot of contact::Law). SI units.
// A normal law maps the contact geometry to the elastic and total normal force magnitudes.
// It also knows its contact time and its stability limit, so the solver can check dt.
// operator() is a template over the number type: double, or a SIMD lane type (core/lanes.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

#include "../core/error.hpp"
#include "../core/material.hpp"
#include "geometry.hpp"
#include "restitution.hpp"

namespace burden::contact {

/// The onset factor of a damping term that grows as d^(Num/Den) from first touch.
///
/// Velocity Verlet books the force evaluated at a step's end over the step around it. A contact
/// that began within the last step (s = d / (-v_n dt) <= 1: its overlap younger than one step at
/// its approach speed) has had part of its first impulse fall between the evaluations, and a term
/// that starts as d^p with p < 1 is too rough at onset for that to average out: the restitution of
/// heavily damped contacts was first order in dt, varying with where in a step the contact began.
/// The factor books the impulse from the estimated onset to half a step past the evaluation,
///   int_0^((s+1/2) dt) t^p dt / (dt (s dt)^p) = (s + 1/2)^(p+1) / ((p + 1) s^p),
/// and is 1 for every other contact (docs/accuracy.md, "Restitution against the time step").
/// Elastic terms start as d^1 or smoother and are second order as they are.
template <int Num, int Den, class R>
BURDEN_INLINE R onset_factor(const BasicGeometry<R>& g) noexcept {
  static_assert(Den > 0 && (Num == 0 || 4 % Den == 0) && Num * 4 < 4 * Den, "p in {0, 1/4, 1/2, 3/4}");
  const R reach = -g.v_n * g.dt;  // the overlap one step of approach makes
  const auto young = g.overlap > 0.0 && g.overlap < reach;
  if (!lanes::any(young)) return R(1);
  const R s = g.overlap / lanes::select(young, reach, g.overlap);
  const R x = s + 0.5, r = x / s;
  R rp = R(1);
  if constexpr (Num * 4 == Den) rp = lanes::sqrt(lanes::sqrt(r));         // p = 1/4
  else if constexpr (Num * 2 == Den) rp = lanes::sqrt(r);                 // p = 1/2
  else if constexpr (Num * 4 == 3 * Den) rp = r / lanes::sqrt(lanes::sqrt(r));  // p = 3/4
  constexpr double p = static_cast<double>(Num) / Den;
  return lanes::select(young, x * rp * (1.0 / (1.0 + p)), R(1));
}

/// The thesis's damped Hertz law (Table 3.1; Zhu et al. 2007):
///   f_en = 4/3 E* sqrt(R*) d^1.5,  f_dn = -c_n sqrt(6 m_ij E* sqrt(R* d)) v_n,
/// with c_n computed from the pair's restitution (hertz_damping_from_restitution) and the total
/// normal force clamped at zero.
struct HertzDamped {
  static constexpr std::string_view name = "hertz_damped";
  struct Pair {
    double E_star;      ///< Pa
    double c_n;         ///< -
    bool onset = true;  ///< onset_factor on the dashpot (Settings::legacy_contact_kinematics: false)
  };
  Pair pair(const MaterialPair& m) const { return {m.E_star, hertz_damping_from_restitution(m.restitution)}; }

  template <class R>
  BURDEN_INLINE BasicNormalForce<R> operator()(const Pair& p, const BasicGeometry<R>& g) const noexcept {
    const R a = lanes::sqrt(g.r_eff * g.overlap);             // contact radius
    const R elastic = (4.0 / 3.0) * p.E_star * a * g.overlap; // = 4/3 E* sqrt(R*) d^1.5
    R damp = p.c_n * lanes::sqrt(6.0 * g.m_eff * p.E_star * a);
    if (p.onset) damp *= onset_factor<1, 4>(g);  // the dashpot ~ d^(1/4)
    const R total = elastic - damp * g.v_n;
    return {elastic, lanes::select(total > 0.0, total, 0.0), a};
  }

  /// Elastic energy stored in the contact: 8/15 E* sqrt(R*) d^2.5, J.
  double potential(const Pair& p, const Geometry& g) const noexcept {
    return (8.0 / 15.0) * p.E_star * std::sqrt(g.r_eff * g.overlap) * g.overlap * g.overlap;
  }
  /// Undamped Hertz contact time at impact speed v: 2.868 (m*^2/(R* E*^2 v))^(1/5).
  double contact_time(const Pair& p, double m_eff, double r_eff, double v) const {
    return 2.0 * max_overlap(p, m_eff, r_eff, v) / v * hertz_duration_integral();
  }
  /// Largest overlap of an undamped impact at speed v: (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
  static double max_overlap(const Pair& p, double m_eff, double r_eff, double v) {
    return std::pow(15.0 * m_eff * v * v / (16.0 * p.E_star * std::sqrt(r_eff)), 0.4);
  }
  /// Velocity Verlet is stable while omega dt < 2 for the stiffest linearised contact. The Hertz
  /// stiffness dF/dd = 2 E* sqrt(R* d) is largest at the deepest overlap of the fastest impact,
  /// and damping lowers the bound by (sqrt(1 + zeta^2) - zeta).
  double max_stable_dt(const Pair& p, double m_eff, double r_eff, double v) const {
    const double d = max_overlap(p, m_eff, r_eff, v);
    const double k = 2.0 * p.E_star * std::sqrt(r_eff * d);
    const double omega = std::sqrt(k / m_eff);
    const double c = p.c_n * std::sqrt(6.0 * m_eff * p.E_star * std::sqrt(r_eff * d));
    const double zeta = c / (2.0 * std::sqrt(k * m_eff));
    return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
  }
  /// int_0^1 dx / sqrt(1 - x^2.5) = (2/5) B(2/5, 1/2) = 1.4716...
  static double hertz_duration_integral() {
    return 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
  }
};

/// Linear spring-dashpot (Cundall & Strack 1979): f = k_n d - 2 zeta sqrt(k_n m_ij) v_n, with zeta
/// from the pair's restitution for the clamped force (linear_damping_ratio_from_restitution).
/// k_n is a property of the law, not of the materials: set it on the law object.
struct LinearSpringDashpot {
  static constexpr std::string_view name = "linear_spring_dashpot";
  double stiffness = 1.0e5;  ///< k_n, N/m

  struct Pair {
    double k_n;         ///< N/m
    double zeta;        ///< damping ratio, -
    bool onset = true;  ///< onset_factor on the dashpot (Settings::legacy_contact_kinematics: false)
  };
  Pair pair(const MaterialPair& m) const {
    require("LinearSpringDashpot.stiffness", stiffness, Range::positive(), "N/m");
    return {stiffness, linear_damping_ratio_from_restitution(m.restitution)};
  }
  template <class R>
  BURDEN_INLINE BasicNormalForce<R> operator()(const Pair& p, const BasicGeometry<R>& g) const noexcept {
    const R elastic = p.k_n * g.overlap;
    R damp = 2.0 * p.zeta * lanes::sqrt(p.k_n * g.m_eff);
    if (p.onset) damp *= onset_factor<0, 1>(g);  // the dashpot jumps at first touch
    const R total = elastic - damp * g.v_n;
    return {elastic, lanes::select(total > 0.0, total, 0.0), lanes::sqrt(g.r_eff * g.overlap)};
  }
  double potential(const Pair& p, const Geometry& g) const noexcept { return 0.5 * p.k_n * g.overlap * g.overlap; }
  double contact_time(const Pair& p, double m_eff, double, double) const {
    const double w0 = std::sqrt(p.k_n / m_eff);
    return std::numbers::pi / (w0 * std::sqrt(std::max(1e-12, 1.0 - p.zeta * p.zeta)));
  }
  double max_stable_dt(const Pair& p, double m_eff, double, double) const {
    return 2.0 / std::sqrt(p.k_n / m_eff) * (std::sqrt(1.0 + p.zeta * p.zeta) - p.zeta);
  }
};

/// LAMMPS's `gran/hertz/history` normal law (LAMMPS pair_gran_hertz_history; Brilliantov et al.
/// 1996, Silbert et al. 2001): both spring and dashpot scaled by a = sqrt(R* d),
///   f = a (k_n d - m_ij gamma_n v_n),
/// here clamped at zero like every burden normal law. k_n (N/m^1.5 in effect) and gamma_n (1/(s m^0.5))
/// are properties of the law, as in LAMMPS; materials only set friction. For racing LAMMPS on its
/// own benchmark and for comparing results with it.
struct HertzScaledSpring {
  static constexpr std::string_view name = "hertz_scaled_spring";
  double stiffness = 2e5;  ///< k_n
  double damping = 50;     ///< gamma_n
  struct Pair {
    double k_n, gamma_n;
    bool onset = true;  ///< onset_factor on the dashpot (Settings::legacy_contact_kinematics: false)
  };
  Pair pair(const MaterialPair&) const {
    require("HertzScaledSpring.stiffness", stiffness, Range::positive());
    require("HertzScaledSpring.damping", damping, Range::non_negative());
    return {stiffness, damping};
  }
  template <class R>
  BURDEN_INLINE BasicNormalForce<R> operator()(const Pair& p, const BasicGeometry<R>& g) const noexcept {
    const R a = lanes::sqrt(g.r_eff * g.overlap);
    const R elastic = a * p.k_n * g.overlap;
    R damp = a * g.m_eff * p.gamma_n;
    if (p.onset) damp *= onset_factor<1, 2>(g);  // the dashpot ~ d^(1/2)
    const R total = elastic - damp * g.v_n;
    return {elastic, lanes::select(total > 0.0, total, 0.0), a};
  }
  double potential(const Pair& p, const Geometry& g) const noexcept {
    return 0.4 * p.k_n * std::sqrt(g.r_eff * g.overlap) * g.overlap * g.overlap;
  }
  double contact_time(const Pair& p, double m_eff, double r_eff, double v) const {
    const HertzDamped h;
    return h.contact_time({0.75 * p.k_n, 0.0}, m_eff, r_eff, v);  // E* = 3/4 k_n
  }
  double max_stable_dt(const Pair& p, double m_eff, double r_eff, double v) const {
    const double d = HertzDamped::max_overlap({0.75 * p.k_n, 0.0}, m_eff, r_eff, v);
    const double a = std::sqrt(r_eff * d);
    const double omega = std::sqrt(1.5 * p.k_n * a / m_eff);
    const double zeta = a * p.gamma_n / (2.0 * omega);
    return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
  }
};

}  // namespace burden::contact
