// SPDX-License-Identifier: MIT
// Shared helpers for the heat tests: a classical RK4 step, the thesis's materials (Table 5.1) and
// a one-material table for the solver tests.
#pragma once
#include <burden/core/material.hpp>
#include <burden/heat/heat.hpp>

#include <array>
#include <cmath>
#include <numbers>

namespace heat_test {
using namespace burden::heat;
constexpr double pi = std::numbers::pi;

/// One RK4 step of dy/dt = f(y) for a state of N doubles.
template <std::size_t N, class F>
std::array<double, N> rk4(const std::array<double, N>& y, double dt, const F& f) {
  auto axpy = [](const std::array<double, N>& a, double s, const std::array<double, N>& b) {
    std::array<double, N> r{};
    for (std::size_t k = 0; k < N; ++k) r[k] = a[k] + s * b[k];
    return r;
  };
  const auto k1 = f(y);
  const auto k2 = f(axpy(y, 0.5 * dt, k1));
  const auto k3 = f(axpy(y, 0.5 * dt, k2));
  const auto k4 = f(axpy(y, dt, k3));
  std::array<double, N> r{};
  for (std::size_t k = 0; k < N; ++k) r[k] = y[k] + dt / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
  return r;
}

/// One material of the given density (kg/m^3), heat capacity (J/(kg K)), conductivity (W/(m K))
/// and Young's modulus (Pa).
inline burden::MaterialTable one_material(double density, double cp, double k, double E = 1e7) {
  burden::Material m;
  m.density = density;
  m.heat_capacity = cp;
  m.conductivity = k;
  m.youngs_modulus = E;
  burden::MaterialTable t;
  t.add(m);
  return t;
}

/// A sphere's mass, kg.
inline double sphere_mass(double density, double d) { return density * pi * d * d * d / 6.0; }

// Table 5.1: iron ore 60 mm, 4300 kg/m^3, 80 W/(m K), 6 J/(kg K); coal 40 mm, 2500 kg/m^3,
// 1.7 W/(m K), 8.5 J/(kg K); gas k_f = 0.0262 W/(m K).
struct Solid {
  double d, rho, k, c;
};
constexpr Solid iron{0.06, 4300.0, 80.0, 6.0};
constexpr Solid coal{0.04, 2500.0, 1.7, 8.5};
}  // namespace heat_test
