// SPDX-License-Identifier: MIT
// burden: particle radiation, eqs. 3.22-3.23. SI units (temperatures in K).
//
//   Q_i,rad = sigma e_p A_i (T_local^4 - T_i^4),   A_i = pi d^2, e_p = 0.8 in the thesis,
//   T_local = eps_f T_f + (1 - eps_f) mean(T_j, j != i, within a sphere of radius 2 d_p about i),
// eps_f and T_f the porosity and gas temperature of i's cell. Gas radiation is neglected (its
// emissivity is low). The particle sees an environment at T_local; the law does not pair particles,
// so the sum of Q_i,rad over a bed is not zero: radiation here is an exchange with the local
// environment, not between particles.
//
// No neighbours within 2 d_p: eq. 3.23's mean is 0/0. The solid fraction of the neighbourhood
// other than i itself is then empty, so T_local = T_f: the particle radiates to the gas (and what
// lies beyond it, at the gas's temperature).
#pragma once
#include <algorithm>
#include <numbers>
#include <string_view>

#include "terms.hpp"

namespace burden::heat {

struct Radiation {
  using term = heat::term::environment;
  static constexpr std::string_view name = "radiation";
  /// Stefan-Boltzmann constant, W/(m^2 K^4) (CODATA 2018, exact in the 2019 SI).
  static constexpr double sigma = 5.670374419e-8;
  /// The thesis's particle emissivity (section 3.5); Material::emissivity holds each material's.
  double emissivity_default = 0.8;

  /// Eq. 3.23: T_local, K. mean_T_neighbours is the mean temperature of the count particles j != i
  /// within radius(d_p) of i; count = 0 gives T_f.
  static double local_temperature(double eps_f, double T_f, double mean_T_neighbours, int count) noexcept {
    if (count <= 0) return T_f;
    return eps_f * T_f + (1.0 - eps_f) * mean_T_neighbours;
  }
  /// Eq. 3.22: heat flow into the particle, W.
  double heat(double emissivity, double area, double T_local, double T_i) const noexcept {
    const double l2 = T_local * T_local, i2 = T_i * T_i;
    return sigma * emissivity * area * (l2 * l2 - i2 * i2);
  }
  /// 4 sigma e A T^3, W/K: the law linearised about T, Q ~ G (T_local - T_i) for T_local and T_i
  /// near T (for an implicit update; dQ/dT_local at T_local = T, -dQ/dT_i at T_i = T).
  double linear_conductance(double emissivity, double area, double T) const noexcept {
    return 4.0 * sigma * emissivity * area * T * T * T;
  }
  /// The exact secant conductance, W/K: heat() = G (T_local - T_i) with
  /// G = sigma e A (T_local + T_i)(T_local^2 + T_i^2) >= 0.
  double secant_conductance(double emissivity, double area, double T_local, double T_i) const noexcept {
    return sigma * emissivity * area * (T_local + T_i) * (T_local * T_local + T_i * T_i);
  }
  /// The radius of eq. 3.23's neighbourhood, 2 d_p (thesis section 3.5), m.
  static constexpr double radius(double d_p) noexcept { return 2.0 * d_p; }
  /// The sphere's surface pi d^2, m^2.
  static constexpr double area(double d_p) noexcept { return std::numbers::pi * d_p * d_p; }

  // ---- the engine's calls (heat/terms.hpp) ----

  /// Pairs farther apart than this see each other in neither neighbourhood, m.
  static double reach(double ri, double rj) noexcept { return radius(2.0 * std::max(ri, rj)); }
  /// Eq. 3.23's neighbours of one particle: their summed temperature and count.
  struct Neighbourhood {
    double T_sum = 0.0;
    int count = 0;
  };
  /// One neighbour at `dist` of a particle of radius r_self: in its neighbourhood within 2 d_p.
  static void neighbour(double dist, double r_self, double /*r_other*/, double T_other, Neighbourhood& n) noexcept {
    if (dist < radius(2.0 * r_self)) {
      n.T_sum += T_other;
      ++n.count;
    }
  }
  /// The conductance to the environment and the environment's temperature.
  struct Exchange {
    double G, T;
  };
  /// Radiation as its exact secant conductance at the current temperatures (heat/engine.hpp).
  Exchange environment(const Neighbourhood& n, GasView g, const Material& m, double r, double T) const noexcept {
    const double mean = n.count ? n.T_sum / n.count : g.T;
    const double Tl = local_temperature(g.eps, g.T, mean, n.count);
    return {secant_conductance(m.emissivity, 4.0 * std::numbers::pi * r * r, Tl, T), Tl};
  }
};

}  // namespace burden::heat
