// SPDX-License-Identifier: MIT
// burden: rolling resistance laws (third slot of contact::Law). SI units; mu_r is a length (m).
#pragma once
#include <cmath>
#include <string_view>

#include "../core/material.hpp"
#include "geometry.hpp"
#include "tangential.hpp"

namespace burden::contact {

/// No rolling resistance.
struct NoRolling {
  static constexpr std::string_view name = "no_rolling";
  using History = NoHistory;
  struct Pair {};
  Pair pair(const MaterialPair&) const { return {}; }
  BURDEN_INLINE Vec3 operator()(const Pair&, const Geometry&, const NormalForce&, History&) const noexcept { return {}; }
};

/// The thesis's rolling friction (Table 3.1; Zhou et al. 1999): a torque of constant magnitude
/// mu_r |f_en| opposing the relative rotation, T_i = -mu_r |f_en| w_rel / |w_rel|.
/// A constant torque would flip the relative spin every step once it is nearly stopped (chatter);
/// so its magnitude is capped at what stops the relative rotation within one step, I_eff |w| / dt.
struct ConstantRolling {
  static constexpr std::string_view name = "constant_rolling";
  using History = NoHistory;
  struct Pair {
    double mu_r;  ///< m
  };
  Pair pair(const MaterialPair& m) const { return {m.rolling}; }
  BURDEN_INLINE Vec3 operator()(const Pair& p, const Geometry& g, const NormalForce& nf, History&) const noexcept {
    const double w2 = norm2(g.w_rel);
    if (w2 == 0.0 || p.mu_r == 0.0) return {};
    const double w = std::sqrt(w2);
    const double mag = p.mu_r * nf.elastic;
    // would this torque reverse the relative spin within the step? then just stop it
    if (mag * g.dt * g.inv_inertia > w) return (-1.0 / (g.dt * g.inv_inertia)) * g.w_rel;
    return (-mag / w) * g.w_rel;
  }};

}  // namespace burden::contact
