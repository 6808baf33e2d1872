// SPDX-License-Identifier: MIT
// burden: terminal settling speed of a sphere under a drag law. SI units.
//
// Solves K(v) v = (rho_p - rho_f) V_p g for v (the speed at which drag balances the buoyant
// weight; under model A the buoyancy is the pressure-gradient force of the hydrostatic gas). The
// laws' K(v) v rises with v from 0, so the root is bracketed by doubling from the Stokes speed and
// then bisected to 1e-13 relative width. A law that jumps (Wen & Yu's C_d at Re = 1000) can put
// the root on the jump; the speed is then the jump's position and the residual is the jump.
#pragma once
#include <cmath>
#include <limits>
#include <numbers>

#include "law.hpp"

namespace burden::drag {

/// Terminal settling speed (m/s) of a sphere of diameter d and density rho_p in still gas of
/// density rho_f and viscosity mu under gravity g (m/s^2, > 0), in a cell of void fraction eps
/// (1: a lone sphere). Throws ParameterError on bad input or rho_p <= rho_f (it would not settle).
template <DragLaw L>
double terminal_velocity(const L& law, double d, double rho_p, double rho_f, double mu, double g,
                         double eps = 1.0) {
  validate(Input{d, eps, 0.0, rho_f, mu});
  // physical bounds (osmium is 22,600 kg/m^3; a centrifuge reaches 1e6 m/s^2): beyond them the
  // Stokes start overflows, and halving an infinite bracket never ends
  require("drag.rho_p", rho_p, Range::left_open(rho_f, 1e5), "kg/m^3");
  require("drag.g", g, Range::left_open(0.0, 1e6), "m/s^2");
  const double weight = (rho_p - rho_f) * (std::numbers::pi / 6.0) * d * d * d * g;
  const auto excess = [&](double v) { return law.coefficient(Input{d, eps, v, rho_f, mu}) * v - weight; };

  double hi = (rho_p - rho_f) * g * d * d / (18.0 * mu);  // Stokes
  require("drag.terminal_velocity (Stokes start)", hi, Range::finite(), "m/s");
  double lo = 0.0;
  while (excess(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
    // a law whose K v stays below the weight for every v has no root: say so, do not loop
    require("drag.terminal_velocity", hi, Range::finite(), "m/s");
  }
  while (lo == 0.0) {  // shrink from above until the bracket spans a factor 2
    const double half = 0.5 * hi;
    if (excess(half) < 0.0) lo = half;
    else hi = half;
    if (!(hi > 0.0) || !std::isfinite(excess(hi))) return 0.0;  // no root above 0 a double can hold
  }
  while (hi - lo > 1e-13 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (excess(mid) < 0.0) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace burden::drag
