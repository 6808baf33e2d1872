// SPDX-License-Identifier: MIT
// burden: what a gas-particle drag law is. SI units.
//
// A drag law is a pure correlation: from one particle and its cell (Input) it returns the
// coefficient K (kg/s) of the drag force on the particle, f_d = K (u - v), u the interstitial gas
// velocity at the particle and v the particle's velocity. The coupling loop (interpolation,
// porosity mapping, implicit/explicit split) is written once, elsewhere, for every law.
//
// The laws are written for "Set I" / model A (Zhou et al., J. Fluid Mech. 661 (2010) 482): the gas
// per unit volume sees -eps grad p - beta (u - v), beta = sum of K over the cell's particles / cell
// volume, and each particle sees f_d plus the pressure-gradient force -V_p grad p (added elsewhere).
// Each law's header says how its published form was converted to K under model A.
#pragma once
#include <cmath>
#include <concepts>
#include <string>
#include <string_view>

#include "../core/error.hpp"

namespace burden::drag {

/// What a correlation needs of one particle and its cell. slip = |u - v| with u the
/// INTERSTITIAL gas velocity at the particle and v the particle velocity (m/s).
struct Input {
  double d;     ///< particle diameter, m
  double eps;   ///< void fraction of its cell, (0, 1]
  double slip;  ///< |u - v|, m/s, >= 0
  double rho;   ///< gas density, kg/m^3
  double mu;    ///< gas dynamic viscosity, Pa s
};

/// Particle Reynolds number on the superficial slip: rho d eps slip / mu.
inline double reynolds(const Input& in) noexcept { return in.rho * in.d * in.eps * in.slip / in.mu; }

/// A drag law: a small value type with a name and K(Input) in kg/s. K must be finite and >= 0 for
/// every valid Input, slip = 0 included (the force on a particle at rest in still gas is then
/// exactly 0, never NaN).
template <class L>
concept DragLaw = std::copy_constructible<L> && requires(const L& law, const Input& in) {
  { L::name } -> std::convertible_to<std::string_view>;
  { law.coefficient(in) } noexcept -> std::same_as<double>;
};

/// Throws ParameterError ("drag.d", "drag.eps", ...) unless in is a valid Input. coefficient() is
/// noexcept and on the hot path, so it checks nothing: check inputs from outside the library here.
/// The envelope is physical, not the doubles': fines of 0.1 um to lumps of 10 m, void fractions
/// down to 1e-6, slips to 10 km/s, any gas or liquid (rho 1e-6-1e5 kg/m^3, mu 1e-8-1e5 Pa s).
/// Within it every law's K is finite (Re <= 1e18, eps^-4.4 <= 1e27); beyond it d^2 or Re
/// overflow and K would be inf or NaN.
inline void validate(const Input& in) {
  require("drag.d", in.d, Range::closed(1e-7, 10.0), "m");
  require("drag.eps", in.eps, Range::closed(1e-6, 1.0));
  require("drag.slip", in.slip, Range::closed(0.0, 1e4), "m/s");
  require("drag.rho", in.rho, Range::closed(1e-6, 1e5), "kg/m^3");
  require("drag.mu", in.mu, Range::closed(1e-8, 1e5), "Pa s");
}

/// law.coefficient(in) after validate(in); a K that still comes out non-finite or negative (a
/// law's own defect) throws ParameterError naming the inputs rather than pass on.
template <DragLaw L>
double checked_coefficient(const L& law, const Input& in) {
  validate(in);
  const double K = law.coefficient(in);
  if (!(K >= 0.0) || !std::isfinite(K))
    throw ParameterError("drag inputs", "parameter 'drag inputs' (d " + std::to_string(in.d) + " m, eps " +
                                            std::to_string(in.eps) + ", slip " + std::to_string(in.slip) +
                                            " m/s, rho " + std::to_string(in.rho) + " kg/m^3, mu " +
                                            std::to_string(in.mu) + " Pa s) give " + std::string(L::name) + " the coefficient " +
                                            std::to_string(K) + " kg/s; allowed: inputs with a finite K >= 0");
  return K;
}

/// The drag force magnitude K slip, N (a convenience for tests and diagnostics).
template <DragLaw L>
double force(const L& law, const Input& in) noexcept {
  return law.coefficient(in) * in.slip;
}

}  // namespace burden::drag
