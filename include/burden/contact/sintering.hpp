// SPDX-License-Identifier: MIT
// burden: temperature-activated sticking, a solid (sintered) bridge that grows between touching
// particles above a critical temperature. A cohesion law with history (fourth slot of
// contact::Law). SI units: m, s, K, Pa, J/mol.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>
#include <type_traits>

#include "../core/error.hpp"
#include "../core/lanes.hpp"
#include "../core/material.hpp"
#include "geometry.hpp"

namespace burden::contact {

/// A sintered solid bridge ("neck") between two touching particles, after Frenkel's viscous
/// sintering of two spheres (J. Frenkel, "Viscous flow of crystalline bodies under the action of
/// surface tension", J. Phys. (USSR) 9 (1945) 385): the neck radius x of two spheres of radius a
/// grows as
///   x^2 = (3 gamma a / (2 eta)) t,
/// gamma the surface energy, eta the (Newtonian) viscosity, with an Arrhenius viscosity
/// eta(T) = eta_0 exp(Q / (R_gas T)); the same pair (Frenkel neck, Arrhenius viscosity) is the
/// basis of the sintering models of high-temperature agglomeration in fluidised beds (Seville,
/// Silomon-Pflug & Knight, Powder Technol. 97 (1998) 160). Written per step,
///   d(x^2)/dt = 2 R* K(T),   K(T) = 3 gamma / (2 eta(T)) = K_c exp(Q/R_gas (1/T_c - 1/T))  for T > T_c,
///   K(T) = 0                                                                              for T <= T_c,
/// with a = 2 R* (the sphere radius for two equal spheres; the "effective diameter" MercuryDPM's
/// sinter contact of Luding, Manetsberger & Muellers, J. Mech. Phys. Solids 53 (2005) 455 scales
/// with; 2 R_i at a wall) and K_c the rate constant at T_c. The step integrates it exactly for the
/// step's temperature: x_new^2 = x^2 + 2 R* K(T) dt. The neck stops at x_max = max_neck_ratio 2 R*
/// (Frenkel's first-stage law holds up to x/a of about 0.3), and it never shrinks: a bridge formed
/// above T_c keeps its strength when the contact cools.
///
/// The attraction while in contact is the bridge's strength (a solid bridge breaking in tension
/// across its neck section, as in Rumpf's solid-bridge agglomerate strength),
///   f_c = sigma_b pi x^2,
/// held up to the end of the contact: a pull above f_c unloads the normal spring to zero overlap,
/// the contact opens, the solver zeroes its history and the bridge is gone (it does not re-form
/// without a new contact and new growth). A pull below f_c leaves the pair touching, where the
/// elastic push balances f_c minus the pull.
///
/// What is published and what is ours. Published: the neck law (Frenkel), the Arrhenius viscosity
/// and the tensile bridge force. OUR DESIGN, not a published calibration (MODEL.md section 1): the
/// sharp threshold at T_c (no growth at or below it; default 950 C, where the thesis's chapter 2,
/// after Yi et al. 2013, reports the sticking index of pellets to rise sharply, flat from 800 to
/// 900 C), the rate constant K_c at T_c, the activation energy Q, the bridge strength sigma_b and
/// the cap. Calibrate them against sticking tests before reading numbers off a simulation.
///
/// Temperature: Geometry::temperature, the mean of the two particles' temperatures (a wall
/// contact: the particle's), which the solver fills only in a model with heat (0 K without: no
/// growth). `fixed_temperature` > 0 overrides it with one temperature for every contact: for tests
/// and for isothermal scenes without a heat model.
///
/// Time step: a bridge much stronger than the particles' weight pulls them into overlaps deeper
/// than the design impact of the time-step check; the Hertz stiffness grows with sqrt(overlap), so
/// check the stable dt at the overlap f_c produces (4/3 E* sqrt(R*) d^1.5 = f_c) in such scenes.
struct TemperatureBond {
  static constexpr std::string_view name = "temperature_bond";

  /// Per contact: the neck radius x, m. Zero is a fresh contact. Symmetric in the pair.
  template <class R>
  struct BasicHistory {
    R neck = R(0);  ///< x, m
    constexpr BasicHistory flipped() const noexcept { return *this; }
    friend constexpr bool operator==(const BasicHistory& a, const BasicHistory& b) noexcept
      requires std::is_same_v<R, double>
    { return a.neck == b.neck; }
  };
  using History = BasicHistory<double>;
  template <class R>
  using HistoryOf = BasicHistory<R>;

  double critical_temperature = 1223.15;  ///< T_c, K (950 C); no growth at or below it
  double activation_energy = 2.5e5;       ///< Q, J/mol (of the order of iron's lattice self-diffusion, 250-280 kJ/mol)
  double rate_prefactor = 1.0e-6;         ///< K_c = 3 gamma / (2 eta(T_c)), m/s: x^2 = 2 R* K_c t at T_c
  double bond_strength = 1.0e6;           ///< sigma_b, tensile strength of the bridge, Pa
  double max_neck_ratio = 0.3;            ///< x_max / (2 R*), -, in (0, 1]
  double fixed_temperature = 0.0;         ///< K; > 0: used for every contact instead of Geometry::temperature

  struct Pair {
    double T_c;          ///< K
    double q_over_r;     ///< Q / R_gas, K
    double K_c;          ///< m/s
    double sigma_b;      ///< Pa
    double max_ratio;    ///< -
    double T_fixed;      ///< K; 0: use the contact's
  };

  static constexpr double gas_constant = 8.314462618;  ///< R_gas, J/(mol K)

  /// Validates the law's parameters (ParameterError naming "sintering.<parameter>").
  void validate() const {
    require("sintering.critical_temperature", critical_temperature, Range::positive(), "K");
    require("sintering.activation_energy", activation_energy, Range::non_negative(), "J/mol");
    require("sintering.rate_prefactor", rate_prefactor, Range::non_negative(), "m/s");
    require("sintering.bond_strength", bond_strength, Range::non_negative(), "Pa");
    require("sintering.max_neck_ratio", max_neck_ratio, Range::left_open(0.0, 1.0));
    require("sintering.fixed_temperature", fixed_temperature, Range::non_negative(), "K");
  }

  /// The law's constants; the same for every material pair (the materials carry no sintering data).
  Pair pair(const MaterialPair&) const {
    validate();
    return {critical_temperature, activation_energy / gas_constant, rate_prefactor, bond_strength, max_neck_ratio,
            fixed_temperature};
  }

  /// K(T) = 3 gamma / (2 eta(T)), m/s: the neck grows as d(x^2)/dt = 2 R* K(T). Zero at or below T_c.
  static double growth_rate(const Pair& p, double T) noexcept {
    if (!(T > p.T_c)) return 0.0;
    return p.K_c * std::exp(p.q_over_r * (1.0 / p.T_c - 1.0 / T));
  }
  /// The largest neck of a contact of effective radius R*, m.
  static double max_neck(const Pair& p, double r_eff) noexcept { return p.max_ratio * 2.0 * r_eff; }
  /// The bridge's strength for a neck x, N: sigma_b pi x^2.
  static double bond_force(const Pair& p, double neck) noexcept { return p.sigma_b * std::numbers::pi * neck * neck; }
  static double bond_force(const Pair& p, const History& h) noexcept { return bond_force(p, h.neck); }
  /// The analytic neck after a time t in contact at a constant temperature T, m (capped).
  static double neck_at(const Pair& p, double r_eff, double T, double t) noexcept {
    return std::min(max_neck(p, r_eff), std::sqrt(2.0 * r_eff * growth_rate(p, T) * t));
  }

  /// Grows the neck over the step (only while touching: the solver calls cohesion laws for
  /// contacts with overlap > 0 and zeroes the history when the contact opens) and returns the
  /// bridge's attraction, N.
  template <class R>
  BURDEN_INLINE R operator()(const Pair& p, const BasicGeometry<R>& g, const BasicNormalForce<R>&,
                             BasicHistory<R>& h) const noexcept {
    const R T = p.T_fixed > 0.0 ? R(p.T_fixed) : g.temperature;
    const R x_max = p.max_ratio * 2.0 * g.r_eff;  // max_neck
    const auto grows = T > p.T_c && h.neck < x_max;
    if (lanes::any(grows)) {
      // growth_rate, where T > T_c
      const R rate = p.K_c * lanes::exp(p.q_over_r * (1.0 / p.T_c - 1.0 / T));
      const R x2 = h.neck * h.neck + 2.0 * g.r_eff * rate * g.dt;
      h.neck = lanes::select(grows, lanes::min(x_max, lanes::sqrt(x2)), h.neck);
    }
    return p.sigma_b * std::numbers::pi * h.neck * h.neck;  // bond_force
  }
};

}  // namespace burden::contact
