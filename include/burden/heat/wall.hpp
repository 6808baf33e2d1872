// SPDX-License-Identifier: MIT
// burden: fluid-wall convection, eqs. 3.17-3.18. SI units.
//
//   Nu_D = h D / k_f = 0.023 Re_D^0.8 Pr^n,  n = 0.4 when the gas is heated (T_wall > T_f), 0.3 when
//   it is cooled;  Q_f,wall = h A (T_wall - T_f) = G (T_wall - T_f),  G = Nu_D k_f A / D,
// D the hydraulic diameter and A the gas-wall contact area (Dittus & Boelter, Univ. Calif. Publ.
// Eng. 2 (1930) 443, in McAdams's coefficients; see Winterton, Int. J. Heat Mass Transfer 41 (1998)
// 809 on the form's origin).
//
// Validity: fully developed turbulent pipe flow, Re_D > 1e4, 0.6 < Pr < 160, L/D > 10 (errors up to
// about 25 %). Below Re_D = 1e4 the flow is transitional or laminar and the correlation overpredicts
// more and more, while it goes to 0 with Re_D; a wall still conducts heat into still gas. So
// Nu_D = max(0.023 Re_D^0.8 Pr^n, 3.66), 3.66 being fully developed laminar flow in a tube at
// uniform wall temperature (Incropera & DeWitt, eq. 8.55). The two meet near Re_D = 670 for air
// (Pr = 0.712, heating). For transitional flow Gnielinski's correlation (Int. Chem. Eng. 16 (1976)
// 359) would be the better fit; the thesis uses Dittus-Boelter.
#pragma once
#include <algorithm>
#include <cmath>
#include <string_view>

namespace burden::heat {

struct FluidWall {
  static constexpr std::string_view name = "dittus_boelter";
  /// The laminar floor of Nu_D (uniform wall temperature).
  double laminar_nusselt = 3.66;

  /// Nu_D for Re_D >= 0, Pr > 0; heating: the gas is heated by the wall.
  double nusselt(double Re_D, double Pr, bool heating) const noexcept {
    const double n = heating ? 0.4 : 0.3;
    const double turbulent = Re_D > 0.0 ? 0.023 * std::pow(Re_D, 0.8) * std::pow(Pr, n) : 0.0;
    return std::max(turbulent, laminar_nusselt);
  }
  /// G = h A = Nu_D k_f A / D_h, W/K: Q into the gas = G (T_wall - T_f).
  double conductance(double Re_D, double Pr, bool heating, double k_f, double D_h, double area) const noexcept {
    return nusselt(Re_D, Pr, heating) * k_f * area / D_h;
  }
  /// Re_D = rho |u| D_h / mu, u the gas velocity along the wall.
  static double reynolds(double rho, double speed, double D_h, double mu) noexcept { return rho * speed * D_h / mu; }
};

}  // namespace burden::heat
