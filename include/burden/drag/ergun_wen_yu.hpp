// SPDX-License-Identifier: MIT
// burden: the Gidaspow drag law, Ergun below eps = 0.8 and Wen & Yu above. SI units.
//
// Gidaspow, Multiphase Flow and Fluidization, Academic Press (1994); the same switch as Ding &
// Gidaspow, AIChE J. 36 (1990) 523 and MFiX's DRAG_GIDASPOW. With Re = eps rho d slip / mu:
//   eps <  0.8 (Ergun, Chem. Eng. Prog. 48 (1952) 89):
//     beta = 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho slip / d
//   eps >= 0.8 (Wen & Yu, Chem. Eng. Prog. Symp. Ser. 62 (1966) 100):
//     beta = 0.75 C_d eps (1-eps) rho slip / d  eps^-2.65,
//     C_d = 24/Re (1 + 0.15 Re^0.687) for Re < 1000 (Schiller & Naumann 1933), 0.44 above.
// Model A: K = beta V_p / (1-eps), V_p = pi d^3 / 6. In a fixed bed (v = 0, U = eps u) the gas
// balance -eps dp/dx = beta u then gives exactly Ergun's equation
//   -dp/dx = 150 (1-eps)^2 mu U / (eps^3 d^2) + 1.75 (1-eps) rho U^2 / (eps^3 d).
// At eps = 1 Wen & Yu is the Schiller-Naumann single sphere: f_d = C_d rho pi d^2/8 slip^2.
//
// Validity: Ergun for packed beds (eps about 0.35 to 0.55, any Re); Wen & Yu for dilute
// suspensions. The switch is NOT continuous: at eps = 0.8 Wen & Yu's K is 0.27 to 0.98 of Ergun's
// (0.867 as Re -> 0, 0.58 at Re = 100, 0.27 from Re = 1000 on; tests/drag/ergun_wen_yu.cpp).
// Blended forms exist (Huilin & Gidaspow 2003); this is the plain law most CFD-DEM codes call
// "Gidaspow".
#pragma once
#include <cmath>
#include <numbers>
#include <string_view>

#include "law.hpp"

namespace burden::drag {

/// Schiller-Naumann standard drag curve, C_d(Re) = 24/Re (1 + 0.15 Re^0.687), Re > 0; valid to
/// Re about 1000 (Schiller & Naumann, Z. Ver. Dtsch. Ing. 77 (1933) 318).
inline double schiller_naumann(double re) noexcept {
  return 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
}

struct ErgunWenYu {
  static constexpr std::string_view name = "ergun_wen_yu";
  static constexpr double eps_switch = 0.8;  ///< Gidaspow's switch: Ergun below, Wen & Yu at and above
  static constexpr double re_newton = 1000.0;  ///< Wen & Yu: C_d = 0.44 from here on

  double coefficient(const Input& in) const noexcept {
    constexpr double pi = std::numbers::pi;
    if (in.eps < eps_switch) {
      // beta V_p/(1-eps): the viscous term loses one (1-eps) and the 1/d^2 against V_p's d^3
      return 25.0 * pi * (1.0 - in.eps) * in.mu * in.d / in.eps +
             (1.75 / 6.0) * pi * in.rho * in.d * in.d * in.slip;
    }
    const double re = reynolds(in);
    if (re < re_newton) {
      // C_d slip multiplied out, 24 mu/(eps rho d) (1 + 0.15 Re^0.687): finite at slip = 0
      return 3.0 * pi * in.mu * in.d * std::pow(in.eps, -2.65) * (1.0 + 0.15 * std::pow(re, 0.687));
    }
    return 0.125 * pi * 0.44 * in.rho * in.d * in.d * in.slip * std::pow(in.eps, -1.65);
  }
};

}  // namespace burden::drag
