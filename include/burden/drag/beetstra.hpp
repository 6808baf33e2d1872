// SPDX-License-Identifier: MIT
// burden: the Beetstra-van der Hoef-Kuipers drag law, monodisperse form. SI units.
//
// Beetstra, van der Hoef & Kuipers, AIChE J. 53 (2007) 489, eq. 16 (the eq. number as cited by
// CFDEMcoupling's BeetstraDrag), a fit to lattice-Boltzmann data, with phi = 1 - eps and
// Re = rho d eps slip / mu (superficial slip U = eps slip):
//   F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re / (24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1+4 phi)/2)
// F is normalised by Stokes' 3 pi mu d U, and it is the drag part of the fluid force, not the total
// (drag + pressure gradient): in a fixed bed the total force per particle is (-dp/dx)/n, of which
// the pressure part V_p (-dp/dx) is the fraction 1-eps, so the model-A drag is eps times the total.
// Check: Carman-Kozeny's total, 10 phi/eps^3, times eps is the first term 10 phi/eps^2. (Hill, Koch
// & Ladd's F normalises the total; MFiX notes the factor eps between the two, citing van der Hoef,
// Beetstra & Kuipers, J. Fluid Mech. 528 (2005) 233, eq. 9.)
//
// Conversion to model A: f_d = F 3 pi mu d U = F 3 pi mu d eps slip = K slip, so
//   K = 3 pi mu d eps F,   i.e. beta = n K = 18 mu eps (1-eps) F / d^2,
// the same as MFiX's DRAG_BVK (lDgA = 18 mu eps F/d^2, K = lDgA V_p) and CFDEMcoupling's
// BeetstraDrag (dragCoefficient = 3 pi nu rho eps d F for model A, /eps for model B). In a fixed
// bed -dp/dx = n K u/eps = 18 mu (1-eps) U F / (eps d^2); with the first term of F that is Carman-Kozeny's
// 180 (1-eps)^2 mu U / (eps^3 d^2).
//
// The Re-dependent part is written as Re^a/(Re^a + 10^(3 phi)), a = (1 + 4 phi)/2, and Re^-0.343
// multiplied by Re, so Re = 0 gives exactly the Stokes-flow F and no 0 * inf.
// Validity: fitted for phi 0.1 to 0.6 (eps 0.4 to 0.9) and Re up to 1000. At eps = 1 it gives
// F -> 1 (Stokes) as Re -> 0, but it is not a single-sphere curve at finite Re: its C_d = 24 F/Re
// is 0.93 to 1.69 times Schiller-Naumann's for Re 0.1 to 1000 (tests/drag/beetstra.cpp).
#pragma once
#include <cmath>
#include <numbers>
#include <string_view>

#include "law.hpp"

namespace burden::drag {

struct Beetstra {
  static constexpr std::string_view name = "beetstra";

  /// The normalised drag force F(eps, Re) of eq. 16, Re >= 0.
  static double normalised_force(double eps, double re) noexcept {
    const double phi = 1.0 - eps;
    const double e2 = eps * eps;
    const double stokes = 10.0 * phi / e2 + e2 * (1.0 + 1.5 * std::sqrt(phi));
    if (!(re > 0.0)) return stokes;
    // one log and three exp instead of three pow (the hot path)
    const double lre = std::log(re);
    const double ra = std::exp((0.5 + 2.0 * phi) * lre);  // Re^a
    const double inertial = 0.413 / (24.0 * e2) *
                            (re / eps + 3.0 * eps * phi * re + 8.4 * std::exp(0.657 * lre)) * ra /
                            (ra + std::exp(3.0 * std::numbers::ln10 * phi));
    return stokes + inertial;
  }

  double coefficient(const Input& in) const noexcept {
    return 3.0 * std::numbers::pi * in.mu * in.d * in.eps * normalised_force(in.eps, reynolds(in));
  }
};

}  // namespace burden::drag
