// SPDX-License-Identifier: MIT
// burden: particle-particle conduction through the contact, eqs. 3.20-3.21. SI units.
//
// Each kernel returns a conductance G (W/K): the heat flow into particle i is Q_i = G (T_j - T_i),
// and G is symmetric in i and j, so Q_j = -Q_i and the pair conserves energy. A wall is a particle of
// infinite radius and mass made of its own material (MODEL.md section 1).
//
// Which applies (thesis section 3.5, after Zhou, Yu & Zulli, AIChE J. 55 (2009) 868): a contact whose
// actual duration t_d is at most the collision time t_c passes heat by the collisional law only; a
// contact that lasts longer (t_d > t_c: the particles stay together) passes heat by the collisional
// law during t_c, then by the static law for t_d - t_c (CollisionalConduction::heat_of_contact).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "terms.hpp"

namespace burden::heat {

/// Static contact conduction, eq. 3.20 (Batchelor & O'Brien, Proc. R. Soc. Lond. A 355 (1977) 313;
/// Cheng, Yu & Zulli, Chem. Eng. Sci. 54 (1999) 4199): G = 4 r_c / (1/k_i + 1/k_j), the two
/// half-spaces' constriction resistances 1/(4 k r_c) in series.
struct StaticConduction {
  using term = heat::term::contact;
  static constexpr std::string_view name = "static";

  /// The engine's call (heat/terms.hpp): eq. 3.20 over the share of the update the contact
  /// conducts statically (all of it without a collisional stage).
  double contact(const PairView& q) const noexcept {
    return std::max(q.static_share, 0.0) * conductance(q.contact_radius, q.mi->conductivity, q.mj->conductivity);
  }

  double conductance(double contact_radius, double k_i, double k_j) const noexcept {
    return contact_radius > 0.0 ? 4.0 * contact_radius / (1.0 / k_i + 1.0 / k_j) : 0.0;
  }
  /// Hertz contact radius r_c = sqrt(R* overlap), m; 0 for no overlap. R* = R_i R_j/(R_i + R_j).
  static double hertz_contact_radius(double r_eff, double overlap) noexcept {
    return overlap > 0.0 ? std::sqrt(r_eff * overlap) : 0.0;
  }
};

/// What the collisional law needs of one collision: the contact radius r_c (Sun & Chen: the largest
/// of the collision, CollisionalConduction::max_contact_radius), the collision time t_c
/// (collision_time) and each particle's density, heat capacity and conductivity.
struct CollisionInput {
  double contact_radius;  ///< r_c, m
  double t_c;             ///< collision time, s
  double rho_i, c_i, k_i; ///< particle i: kg/m^3, J/(kg K), W/(m K)
  double rho_j, c_j, k_j; ///< particle j
};

/// Collisional conduction, eq. 3.21 (Sun & Chen, Int. J. Heat Mass Transfer 31 (1988) 969; the
/// correction c' of Zhou, Yu & Horio, Chem. Eng. J. 139 (2008) 510):
///   G  = c' pi r_c^2 t_c^(-1/2) / ((rho c k)_i^(-1/2) + (rho c k)_j^(-1/2)),
///   c' = 0.435 (sqrt(c2^2 - 4 c1 (c3 - Fo)) - c2) / c1,  Fo = a t_c / r_c^2,
/// c1, c2, c3 quadratics in x = (rho c)_i / (rho c)_j (eqs. 3.21c-e). G t_c is the heat per kelvin of
/// one collision, Sun & Chen's c' pi r_c^2 t_c^(1/2) / (...).
///
/// Choices the thesis leaves open, made so that G_ij = G_ji:
/// - x. The fit is not symmetric under i <-> j (c'(x = 2, Fo = 0) = 1.22, c'(1/2, 0) = 0.87), so x is
///   the smaller (rho c) over the larger, x in (0, 1], where c' is smooth and near Sun & Chen's 0.87.
/// - a, the particle's thermal diffusivity k/(rho c) in Fo: the mean of the two particles'.
/// - the square root's argument. For x < 0.555 (c1 < 0) it turns negative above Fo of about 16,
///   outside the fit; there it is clamped at 0, which holds c' at the fit's largest value,
///   -0.435 c2/c1 (the vertex of Fo(c') = c1 y^2 + c2 y + c3, y = c'/0.87).
/// The root is evaluated in whichever of its two algebraically equal forms does not cancel, so it
/// is accurate through c1 = 0 (x = 0.555).
struct CollisionalConduction {
  using term = heat::term::contact;
  static constexpr std::string_view name = "collisional";
  /// The collisional stage comes first in a contact: static conduction gets the rest of the update.
  static constexpr bool claims_contact_time = true;

  /// Per contact, kept from its first touch (zero while apart: age > 0 once seen).
  struct History {
    double age;  ///< s since the pair was first seen touching
    double t_c;  ///< its collision time at the first-touch normal speed (0: formed at rest)
    double g;    ///< eq. 3.21's conductance with the impact's largest contact radius, W/K
  };

  /// The engine's call (heat/terms.hpp): at first touch the impact's normal speed sets t_c and the
  /// largest contact radius (a contact formed at rest has none: t_c = inf, so it conducts
  /// statically); over an update of length dt the contact conducts collisionally for the part
  /// before t_c, and leaves the rest to the static law.
  double contact(PairView& q, History& h) const noexcept {
    if (h.age == 0.0) {
      const double vn = std::abs(dot(q.vj - q.vi, q.d)) / std::max(q.dist, 1e-300);
      const double m_eff = 1.0 / (1.0 / q.mass_i + 1.0 / q.mass_j);
      const double E = mix(*q.mi, *q.mj).E_star;
      const double tc = collision_time(m_eff, E, q.r_eff, vn);
      const double rc_max = max_contact_radius(m_eff, E, q.r_eff, vn);
      const CollisionInput ci{rc_max, tc, q.mi->density, q.mi->heat_capacity, q.mi->conductivity,
                              q.mj->density, q.mj->heat_capacity, q.mj->conductivity};
      h = {0.0, std::isfinite(tc) ? tc : 0.0, conductance(ci)};
    }
    const double f = std::clamp((h.t_c - h.age) / q.dt, 0.0, 1.0);  // share of this update before t_c
    h.age += q.dt;
    q.static_share -= f;
    return f * h.g;
  }

  /// Zhou, Yu & Horio's c'(x, Fo), x = (rho c)_i/(rho c)_j > 0, Fo >= 0.
  static double c_prime(double x, double fo) noexcept {
    const double c1 = (-2.300 * x + 8.909) * x - 4.235;
    const double c2 = (8.169 * x - 33.770) * x + 24.885;
    const double c3 = (-5.758 * x + 24.464) * x - 20.511;
    const double disc = c2 * c2 - 4.0 * c1 * (c3 - fo);
    double c;
    if (!(disc > 0.0)) c = -0.435 * c2 / c1;  // clamped: only reached with c1 < 0 < c2
    else if (c2 >= 0.0) c = 1.74 * (fo - c3) / (c2 + std::sqrt(disc));
    else c = 0.435 * (std::sqrt(disc) - c2) / c1;
    return c > 0.0 ? c : 0.0;
  }

  /// Hertz collision time, eq. 3.21f: t_c = 2.94 (5 m*/(4 E_ij))^(2/5) (R* v_n)^(-1/5), s.
  /// E_ij there is Hertz's k/sqrt(R*) = 4/3 E*, with E* the library's effective modulus
  /// (MaterialPair::E_star; f = 4/3 E* sqrt(R*) d^1.5): this gives the duration of the undamped
  /// Hertz impact the DEM integrates, 2.94 d_max/v_n = 2.868 (m*^2/(R* E*^2 v_n))^(1/5)
  /// (= contact::HertzDamped::contact_time). Taken with E* itself it would be 12 % longer.
  /// v_n is the normal approach speed at impact. As v_n -> 0, t_c grows as v_n^(-1/5) without
  /// bound while r_c and the heat of one collision vanish: a contact formed at rest is no
  /// collision, and gets the static law. v_n <= 0 gives +inf.
  static double collision_time(double m_eff, double E_star, double r_eff, double v_n) noexcept {
    if (!(v_n > 0.0)) return std::numeric_limits<double>::infinity();
    return 2.94 * std::pow(15.0 * m_eff / (16.0 * E_star), 0.4) * std::pow(r_eff * v_n, -0.2);
  }
  /// Largest Hertz contact radius of the impact, sqrt(R* d_max), d_max = (15 m* v_n^2/(16 E* sqrt(R*)))^(2/5), m.
  static double max_contact_radius(double m_eff, double E_star, double r_eff, double v_n) noexcept {
    if (!(v_n > 0.0)) return 0.0;
    const double d_max = std::pow(15.0 * m_eff * v_n * v_n / (16.0 * E_star * std::sqrt(r_eff)), 0.4);
    return std::sqrt(r_eff * d_max);
  }

  /// G of eq. 3.21a, W/K; 0 when r_c <= 0 or t_c is not finite and positive.
  double conductance(const CollisionInput& in) const noexcept {
    if (!(in.contact_radius > 0.0) || !(in.t_c > 0.0) || !std::isfinite(in.t_c)) return 0.0;
    const double rc_i = in.rho_i * in.c_i, rc_j = in.rho_j * in.c_j;  // volumetric heat capacities
    const double x = rc_i < rc_j ? rc_i / rc_j : rc_j / rc_i;
    const double a = 0.5 * (in.k_i / rc_i + in.k_j / rc_j);
    const double r2 = in.contact_radius * in.contact_radius;
    const double fo = a * in.t_c / r2;
    const double resist = 1.0 / std::sqrt(rc_i * in.k_i) + 1.0 / std::sqrt(rc_j * in.k_j);
    return c_prime(x, fo) * std::numbers::pi * r2 / (std::sqrt(in.t_c) * resist);
  }

  /// The conductance acting at age t of a contact (t from first touch): the collisional one while
  /// t < t_c, the static one after.
  static double active_conductance(double age, double t_c, double g_collisional, double g_static) noexcept {
    return age < t_c ? g_collisional : g_static;
  }

  /// Heat into particle i over a whole contact of duration t_d at fixed temperatures, J, with
  /// delta_T = T_j - T_i: collisional for min(t_d, t_c), static for the rest (the thesis's scheme).
  static double heat_of_contact(double g_collisional, double g_static, double t_c, double t_d,
                                double delta_T) noexcept {
    const double t_coll = std::min(t_d, t_c);
    const double t_static = t_d > t_c ? t_d - t_c : 0.0;
    return (g_collisional * t_coll + g_static * t_static) * delta_T;
  }
};

/// Particle-wall conduction: the wall as a particle of infinite radius and its own material
/// (MODEL.md section 4), at the temperature heat::Settings::wall_temperature gives the wall:
/// eq. 3.20 with the Hertz radius sqrt(R_i overlap).
struct WallConduction {
  using term = heat::term::wall;
  static constexpr std::string_view name = "wall";
  double wall(double radius, double overlap, double k_i, double k_wall) const noexcept {
    return StaticConduction{}.conductance(StaticConduction::hertz_contact_radius(radius, overlap), k_i, k_wall);
  }
};

}  // namespace burden::heat
