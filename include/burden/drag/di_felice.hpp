// SPDX-License-Identifier: MIT
// burden: the Di Felice drag law, the thesis's (eqs. 3.7-3.10, Table 3.1). SI units.
//
// Di Felice, Int. J. Multiphase Flow 20 (1994) 153; as printed in the thesis's Table 3.1 (after
// Hou et al. 2012), with Re = rho d eps |u - v| / mu (superficial slip):
//   f_d  = 0.5 C_d0 rho pi R^2 eps^2 |u - v| (u - v) eps^-chi
//   C_d0 = (0.63 + 4.8 / sqrt(Re))^2                       (Dallavalle 1948)
//   chi  = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)
// so K = pi/8 rho d^2 eps^(2-chi) C_d0 slip. C_d0 slip is multiplied out,
//   C_d0 slip = (0.63 sqrt(slip) + 4.8 sqrt(mu / (rho d eps)))^2,
// so slip = 0 gives a finite K and exactly zero force; chi -> 3.7 as Re -> 0 (set explicitly).
//
// Which exponent. Eq. 3.7 prints f_d = f_0 eps^-(chi+1), Table 3.1 eps^-chi (one eps apart). The
// model is Set I / model A (MODEL.md sections 2-3), in which the fixed-bed pressure gradient is
// -dp/dx = n K u / eps = 0.75 C_d0 (1-eps) rho U^2/d eps^-(chi+1). With Table 3.1's exponent that
// stays near Ergun; with eq. 3.7's it is 1.4 to 3.4 times Ergun. Table 3.1's reading is also what
// CFDEMcoupling's DiFeliceDrag uses for model A (eps^(2 - Xi)). Hence the default: table_3_1.
// Measured ratio of this law's fixed-bed -dp/dx to Ergun's, Re 1..1000 (tests/drag/di_felice.cpp):
//   eps = 0.35: 0.981 .. 1.185   eps = 0.40: 0.901 .. 0.988
//   eps = 0.45: 0.821 .. 0.884   eps = 0.50: 0.705 .. 0.829
//   (eq_3_7: the same divided by eps, 1.41 .. 3.38)
// Validity: Di Felice fitted data for eps about 0.4 to 1 and Re about 1e-2 to 1e4. At eps = 1,
// C_d0 is Dallavalle's single-sphere curve: 1.0 % (Re = 0.1) to 13 % (Re = 100) above
// Schiller-Naumann, 39 % above at Re = 1000, and 4 % below as Re -> 0 (23.04/Re against 24/Re).
#pragma once
#include <cmath>
#include <numbers>
#include <string_view>

#include "law.hpp"

namespace burden::drag {

struct DiFelice {
  static constexpr std::string_view name = "di_felice";
  /// Which printed voidage exponent: Table 3.1's eps^-chi (default, see above) or eq. 3.7's
  /// eps^-(chi+1).
  enum class Exponent { table_3_1, eq_3_7 };
  Exponent exponent = Exponent::table_3_1;

  /// Di Felice's exponent chi(Re); 3.7 at Re = 0, where log10 is singular.
  static double chi(double re) noexcept {
    if (!(re > 0.0)) return 3.7;
    const double t = 1.5 - std::log10(re);
    return 3.7 - 0.65 * std::exp(-0.5 * t * t);
  }
  /// Dallavalle's single-sphere drag coefficient C_d0(Re), Re > 0.
  static double cd0(double re) noexcept {
    const double s = 0.63 + 4.8 / std::sqrt(re);
    return s * s;
  }

  double coefficient(const Input& in) const noexcept {
    const double c = chi(reynolds(in));
    const double s = 0.63 * std::sqrt(in.slip) + 4.8 * std::sqrt(in.mu / (in.rho * in.d * in.eps));
    const double power = (exponent == Exponent::table_3_1 ? 2.0 : 1.0) - c;
    return 0.125 * std::numbers::pi * in.rho * in.d * in.d * std::pow(in.eps, power) * s * s;
  }
};

}  // namespace burden::drag
