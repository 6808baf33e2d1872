// SPDX-License-Identifier: MIT
// burden: particle-fluid convection, eqs. 3.15-3.16. SI units.
//
// A convection law is a pure correlation Nu(Re, Pr, eps). The heat flow into particle i is
//   Q_i,f = h A_i (T_f - T_i) = G (T_f - T_i),  h = Nu k_f / d,  A_i = pi d^2 (the sphere's surface),
// so the conductance is G = Nu k_f pi d (W/K).
//
// Which Reynolds number. MODEL.md and the drag laws (drag/law.hpp) use Re_i = rho d eps |u - v| / mu
// with u the interstitial gas velocity: the Reynolds number of the superficial slip eps |u - v|.
// Every law here uses that same Re, so a model's drag and heat see one Re. It is also the Re of
// Gunn's correlation (fitted against superficial velocities). For the single-sphere correlations
// (the thesis's, Ranz-Marshall) in a bed it is a choice: the interstitial Re would be larger by 1/eps
// (by 2.5 at eps = 0.4, so Nu - 2 by 1.6).
#pragma once
#include <cmath>
#include <concepts>
#include <numbers>
#include <string_view>

#include "../core/error.hpp"

#include "terms.hpp"

namespace burden::heat {

/// What a convection correlation needs of one particle and its cell.
struct ConvectionInput {
  double d;     ///< particle diameter, m
  double eps;   ///< void fraction of its cell, (0, 1]
  double slip;  ///< |u - v|, u the INTERSTITIAL gas velocity at the particle, m/s, >= 0
  double rho;   ///< gas density, kg/m^3
  double mu;    ///< gas dynamic viscosity, Pa s
  double k_f;   ///< gas thermal conductivity, W/(m K)
  double pr;    ///< gas Prandtl number, -
};

/// Particle Reynolds number on the superficial slip: rho d eps slip / mu (as drag::reynolds).
inline double reynolds(const ConvectionInput& in) noexcept { return in.rho * in.d * in.eps * in.slip / in.mu; }

/// h A = Nu k_f pi d, W/K, from a Nusselt number.
inline double conductance_from_nusselt(double nu, const ConvectionInput& in) noexcept {
  return nu * in.k_f * std::numbers::pi * in.d;
}

/// A convection law: a small value type with a name, Nu(Input) and G(Input) = Nu k_f pi d. Both
/// finite and >= 0 for every valid input, slip = 0 included.
template <class L>
concept ConvectionLaw = std::copy_constructible<L> && requires(const L& law, const ConvectionInput& in) {
  { L::name } -> std::convertible_to<std::string_view>;
  { law.nusselt(in) } noexcept -> std::same_as<double>;
  { law.conductance(in) } noexcept -> std::same_as<double>;
};

/// Zhou, Yu & Zulli, AIChE J. 55 (2009) 868: Nu = 2 + a Re^b Pr^(1/3), a = 1.2, b = 0.5, the
/// thesis's eq. 3.16 (section 3.5, "based on the recent literature data"; its name there,
/// NusseltThesis, is an alias). The 2 is the conduction limit of a sphere in still gas (the thesis
/// calls it natural convection).
struct ZhouYuZulli {
  using term = heat::term::gas;
  /// The name checkpoints of every build carry (the thesis's law, whatever the C++ name).
  static constexpr std::string_view name = "thesis";
  double a = 1.2;
  double b = 0.5;

  double nusselt(const ConvectionInput& in) const noexcept {
    const double re = reynolds(in);
    const double reb = b == 0.5 ? std::sqrt(re) : std::pow(re, b);  // pow(0, b) = 0 for b > 0
    return 2.0 + a * reb * std::cbrt(in.pr);
  }
  double conductance(const ConvectionInput& in) const noexcept { return conductance_from_nusselt(nusselt(in), in); }
};
/// The thesis's name for it (eq. 3.16).
using NusseltThesis = ZhouYuZulli;

/// Ranz & Marshall, Chem. Eng. Prog. 48 (1952) 141 and 173: Nu = 2 + 0.6 Re^(1/2) Pr^(1/3), for a
/// single sphere (their evaporating drops, Re up to about 200).
struct RanzMarshall {
  using term = heat::term::gas;
  static constexpr std::string_view name = "ranz_marshall";

  double nusselt(const ConvectionInput& in) const noexcept {
    return 2.0 + 0.6 * std::sqrt(reynolds(in)) * std::cbrt(in.pr);
  }
  double conductance(const ConvectionInput& in) const noexcept { return conductance_from_nusselt(nusselt(in), in); }
};

/// Gunn, Int. J. Heat Mass Transfer 21 (1978) 467 (fixed and fluidised beds, eps 0.35 to 1,
/// Re up to 1e5):
///   Nu = (7 - 10 eps + 5 eps^2)(1 + 0.7 Re^0.2 Pr^(1/3)) + (1.33 - 2.4 eps + 1.2 eps^2) Re^0.7 Pr^(1/3).
/// At Re = 0 it gives 7 - 10 eps + 5 eps^2: 2 at eps = 1 (the single sphere), 3.8 at eps = 0.4.
struct Gunn {
  using term = heat::term::gas;
  static constexpr std::string_view name = "gunn";

  double nusselt(const ConvectionInput& in) const noexcept {
    const double e = in.eps;
    const double re = reynolds(in);
    const double p3 = std::cbrt(in.pr);
    // one log and two exp instead of two pow; Re = 0 handled apart (log 0)
    double re02 = 0.0, re07 = 0.0;
    if (re > 0.0) {
      const double l = std::log(re);
      re02 = std::exp(0.2 * l);
      re07 = std::exp(0.7 * l);
    }
    return (7.0 - 10.0 * e + 5.0 * e * e) * (1.0 + 0.7 * re02 * p3) + (1.33 - 2.4 * e + 1.2 * e * e) * re07 * p3;
  }
  double conductance(const ConvectionInput& in) const noexcept { return conductance_from_nusselt(nusselt(in), in); }
};

/// Throws ParameterError ("convection.d", ...) unless in is valid. nusselt() and conductance() are
/// noexcept and check nothing: check inputs from outside the library here.
/// The envelope of drag::validate (inside it Re and every Nusselt law stay finite), and a fluid
/// conductivity of 1e-6-1e4 W/(m K), Prandtl 1e-6-1e6 (liquid metals to oils).
inline void validate(const ConvectionInput& in) {
  require("convection.d", in.d, Range::closed(1e-7, 10.0), "m");
  require("convection.eps", in.eps, Range::closed(1e-6, 1.0));
  require("convection.slip", in.slip, Range::closed(0.0, 1e4), "m/s");
  require("convection.rho", in.rho, Range::closed(1e-6, 1e5), "kg/m^3");
  require("convection.mu", in.mu, Range::closed(1e-8, 1e5), "Pa s");
  require("convection.k_f", in.k_f, Range::closed(1e-6, 1e4), "W/(m K)");
  require("convection.pr", in.pr, Range::closed(1e-6, 1e6));
}

}  // namespace burden::heat
