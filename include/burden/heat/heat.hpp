// SPDX-License-Identifier: MIT
// burden: umbrella header of the heat-transfer kernels, eqs. 3.14-3.23. SI units.
// Each kernel is a pure function returning a conductance G (W/K), the heat flow into particle i
// being Q_i = G (T_other - T_i), or (radiation) a heat flow. The null policy heat::NoHeat lives in
// model.hpp.
#pragma once
#include "conduction.hpp"
#include "convection.hpp"
#include "pfp.hpp"
#include "properties.hpp"
#include "radiation.hpp"
#include "wall.hpp"
