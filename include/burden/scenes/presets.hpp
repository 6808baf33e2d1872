// SPDX-License-Identifier: MIT
// burden: the thesis's material presets. SI units (kg/m^3, Pa, m).
#pragma once
#include "../core/material.hpp"

namespace burden::scenes {

/// Table 4.1 (chapter 4): density 2500 kg/m^3, E 1e7 Pa, nu 0.3, mu_s 0.3, e 0.8. The thesis gives
/// no rolling friction: 1 mm (1.7 % of the 60 mm diameter) is burden's documented choice.
inline Material thesis_burden_material() {
  Material m;
  m.name = "burden";
  m.density = 2500;
  m.youngs_modulus = 1e7;
  m.poisson_ratio = 0.3;
  m.friction = 0.3;
  m.restitution = 0.8;
  m.rolling_friction = 1e-3;
  return m;
}

/// The chapter-4 table: material 0 the burden, material 1 the walls (the same properties).
inline MaterialTable thesis_materials() {
  MaterialTable t;
  Material m = thesis_burden_material();
  t.add(m);
  m.name = "wall";
  t.add(m);
  return t;
}

}  // namespace burden::scenes
