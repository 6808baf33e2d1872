// SPDX-License-Identifier: MIT
// burden: cohesion laws (fourth slot of contact::Law). SI units. A cohesion law returns an
// attractive normal force magnitude, subtracted from the repulsive total normal force.
#pragma once
#include <numbers>
#include <string_view>

#include "../core/material.hpp"
#include "geometry.hpp"

namespace burden::contact {

/// No cohesion.
struct NoCohesion {
  static constexpr std::string_view name = "no_cohesion";
  struct Pair {};
  Pair pair(const MaterialPair&) const { return {}; }
  template <class R>
  BURDEN_INLINE R operator()(const Pair&, const BasicGeometry<R>&, const BasicNormalForce<R>&) const noexcept {
    return R(0);
  }
};

/// Simplified JKR cohesion (after Johnson, Kendall & Roberts, Proc. R. Soc. A 324 (1971) 301; in
/// the simplified form of LIGGGHTS `cohesion sjkr`): while in contact, an attraction
///   f_c = k_c A,   A = pi a^2 = pi R* d_n   (the Hertz contact area),
/// with k_c the cohesion energy density (J/m^3) of the material pair. It vanishes at separation
/// (no pull-off neck): dry, short-range cohesion of fine powders and moist burden alike.
struct SimplifiedJKR {
  static constexpr std::string_view name = "sjkr";
  struct Pair {
    double k_c;  ///< J/m^3
  };
  Pair pair(const MaterialPair& m) const { return {m.cohesion}; }
  template <class R>
  BURDEN_INLINE R operator()(const Pair& p, const BasicGeometry<R>&, const BasicNormalForce<R>& nf) const noexcept {
    return p.k_c * std::numbers::pi * nf.contact_radius * nf.contact_radius;
  }
};

}  // namespace burden::contact
