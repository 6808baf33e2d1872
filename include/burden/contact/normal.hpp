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

/// The thesis's damped Hertz law (Table 3.1; Zhu et al. 2007):
///   f_en = 4/3 E* sqrt(R*) d^1.5,  f_dn = -c_n sqrt(6 m_ij E* sqrt(R* d)) v_n,
/// with c_n computed from the pair's restitution (hertz_damping_from_restitution) and the total
/// normal force clamped at zero.
struct HertzDamped {
  static constexpr std::string_view name = "hertz_damped";
  struct Pair {
    double E_star;  ///< Pa
    double c_n;     ///< -
  };
  Pair pair(const MaterialPair& m) const { return {m.E_star, hertz_damping_from_restitution(m.restitution)}; }

  template <class R>
  BURDEN_INLINE BasicNormalForce<R> operator()(const Pair& p, const BasicGeometry<R>& g) const noexcept {
    const R a = lanes::sqrt(g.r_eff * g.overlap);             // contact radius
    const R elastic = (4.0 / 3.0) * p.E_star * a * g.overlap; // = 4/3 E* sqrt(R*) d^1.5
    const R damp = p.c_n * lanes::sqrt(6.0 * g.m_eff * p.E_star * a);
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
    double k_n;   ///< N/m
    double zeta;  ///< damping ratio, -
  };
  Pair pair(const MaterialPair& m) const {
    require("LinearSpringDashpot.stiffness", stiffness, Range::positive(), "N/m");
    return {stiffness, linear_damping_ratio_from_restitution(m.restitution)};
  }
  template <class R>
  BURDEN_INLINE BasicNormalForce<R> operator()(const Pair& p, const BasicGeometry<R>& g) const noexcept {
    const R elastic = p.k_n * g.overlap;
    const R total = elastic - 2.0 * p.zeta * lanes::sqrt(p.k_n * g.m_eff) * g.v_n;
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
    const R total = elastic - a * g.m_eff * p.gamma_n * g.v_n;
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
