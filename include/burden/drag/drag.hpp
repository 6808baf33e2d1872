// SPDX-License-Identifier: MIT
// burden: umbrella header of the drag laws (pure correlations K(Input), kg/s). SI units.
// The null policy drag::NoDrag lives in model.hpp.
#pragma once
#include "beetstra.hpp"
#include "di_felice.hpp"
#include "ergun_wen_yu.hpp"
#include "fixed_bed.hpp"
#include "law.hpp"
#include "terminal.hpp"
