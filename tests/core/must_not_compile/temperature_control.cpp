// SPDX-License-Identifier: MIT
// Control of temperature.cpp: the same code with a model that declares the temperature field
// must compile, so that the other one fails for the missing field alone.
#define BURDEN_CONTROL 1
#include "temperature.cpp"
