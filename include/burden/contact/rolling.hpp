// SPDX-License-Identifier: MIT
// burden: rolling resistance laws (third slot of contact::Law). SI units; mu_r is a length (m).
#pragma once
#include <cmath>
#include <string_view>

#include "../core/error.hpp"
#include "../core/material.hpp"
#include "geometry.hpp"
#include "tangential.hpp"

namespace burden::contact {

/// No rolling resistance.
struct NoRolling {
  static constexpr std::string_view name = "no_rolling";
  using History = NoHistory;
  template <class R>
  using HistoryOf = NoHistory;
  struct Pair {};
  Pair pair(const MaterialPair&) const { return {}; }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(const Pair&, const BasicGeometry<R>&, const BasicNormalForce<R>&,
                                        History&) const noexcept {
    return {};
  }
};

/// The thesis's rolling friction (Table 3.1; Zhou et al. 1999): a torque of constant magnitude
/// mu_r |f_en| opposing the relative rotation, T_i = -mu_r |f_en| w_rel / |w_rel|.
/// A constant torque would flip the relative spin every step once it is nearly stopped (chatter);
/// so its magnitude is capped at what stops the relative rotation within one step, I_eff |w| / dt.
struct ConstantRolling {
  static constexpr std::string_view name = "constant_rolling";
  using History = NoHistory;
  template <class R>
  using HistoryOf = NoHistory;
  struct Pair {
    double mu_r;  ///< m
  };
  Pair pair(const MaterialPair& m) const { return {m.rolling}; }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(const Pair& p, const BasicGeometry<R>& g, const BasicNormalForce<R>& nf,
                                        History&) const noexcept {
    using V = BasicVec3<R>;
    const R w2 = norm2(g.w_rel);
    const auto still = w2 == 0.0;
    if (p.mu_r == 0.0 || lanes::all(still)) return {};
    const R w = lanes::sqrt(lanes::select(still, 1.0, w2));
    const R mag = p.mu_r * nf.elastic;
    const R spin = g.dt * g.inv_inertia;  // the spin change a unit torque makes in one step
    const R inv = 1.0 / (w * spin);       // one division for 1/w and 1/spin
    // would this torque reverse the relative spin within the step? then just stop it
    const auto stops = mag * spin > w;
    const V brake = lanes::select(stops, (-(w * inv)) * g.w_rel, (-(mag * spin * inv)) * g.w_rel);
    return lanes::select(still, V{}, brake);
  }
};

/// The rolling spring's torque on i (EpsdRolling), N m, kept per contact in the contact plane.
/// Seen from j the relative rotation and the torque both point the other way.
template <class R>
struct BasicRollingSpringHistory {
  BasicVec3<R> torque;
  constexpr BasicRollingSpringHistory flipped() const noexcept { return {-torque}; }
};
using RollingSpringHistory = BasicRollingSpringHistory<double>;

/// Elastic-plastic spring-dashpot rolling resistance (Ai, Chen, Rotter & Ooi 2011, "model C"; as
/// LIGGGHTS's `epsd2`): a spring on the relative rolling rotation, capped at the same limit as the
/// thesis's constant torque, with a dashpot while the spring is not fully mobilised:
///   M_k <- M_k - k_r w_r dt,   |M_k| <= mu_r |f_en|,   k_r = 2.25 mu_r^2 k_n,  k_n = |f_en| / delta_n,
///   M_d = -eta_r 2 sqrt(I_r k_r) w_r  while |M_k| < mu_r |f_en|  (0 once mobilised),
/// w_r = the part of omega_i - omega_j in the contact plane (twist about n is left free), and
/// I_r = 1 / (1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2)), the spheres' inertia about their contact
/// points (Ai et al.), = 3.5 / (1/I_i + 1/I_j) for solid spheres. Rolling, it gives the constant
/// torque's mu_r |f_en|; at rest it holds a load below that on the spring. ConstantRolling only
/// brakes: under a steady torque T below its limit a sphere creeps at w = T dt / I (tested).
/// Stability: a sphere spinning in place on the spring (its centre held by its neighbours) rings at
/// sqrt(k_r / I); against the normal contact's sqrt(k_n / m_ij) that is 2.4 mu_r / R for two equal
/// spheres (and for a sphere on a wall), so mu_r above ~0.4 R could outrun a step chosen for the
/// normal law: a spring stiffer than the step resolves (sqrt(k_r / I) dt > 0.5) is softened to 0.5,
/// which keeps the limit torque, and so a heap's strength, as set.
struct EpsdRolling {
  static constexpr std::string_view name = "epsd_rolling";
  using History = RollingSpringHistory;
  template <class R>
  using HistoryOf = BasicRollingSpringHistory<R>;
  double damping_ratio = 0.3;  ///< eta_r, of critical (Ai et al.'s choice)
  double stiffness_factor = 2.25;  ///< k_r / (mu_r^2 k_n) (Ai et al.; Iwashita & Oda 1998's form)

  struct Pair {
    double mu_r;  ///< m
    double eta, factor;
  };
  Pair pair(const MaterialPair& m) const {
    require("EpsdRolling.damping_ratio", damping_ratio, Range::closed(0.0, 1.0));
    require("EpsdRolling.stiffness_factor", stiffness_factor, Range::positive());
    return {m.rolling, damping_ratio, stiffness_factor};
  }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(const Pair& p, const BasicGeometry<R>& g, const BasicNormalForce<R>& nf,
                                        BasicRollingSpringHistory<R>& h) const noexcept {
    using V = BasicVec3<R>;
    const auto open = g.overlap <= 0.0;
    if (p.mu_r == 0.0 || lanes::all(open)) {
      h.torque = {};
      return {};
    }
    const V w_r = g.w_rel - dot(g.w_rel, g.n) * g.n;
    // the stored torque lies in last step's contact plane: turn it into this one, keeping its
    // size at every turn (the study runs of docs/thesis-comparison.md were made so)
    V m = detail::turn_into_plane(h.torque, g.n, 0.0);
    R k_r = p.factor * p.mu_r * p.mu_r * nf.elastic / g.overlap;
    const R k_cap = 0.25 / (g.inv_inertia * g.dt * g.dt);  // spinning in place: w dt = 0.5
    k_r = lanes::select(k_r > k_cap, k_cap, k_r);
    m -= (k_r * g.dt) * w_r;
    const R m_max = p.mu_r * nf.elastic;
    const R m2 = norm2(m);
    const auto mobilised = m2 >= m_max * m_max;  // rolls on at the limit, no dashpot
    const auto shrink = mobilised && m2 > 0.0;
    if (lanes::any(shrink)) m = lanes::select(shrink, m * (m_max / lanes::sqrt(lanes::select(shrink, m2, 1.0))), m);
    h.torque = lanes::select(open, V{}, m);
    if (lanes::all(mobilised || open)) return h.torque;
    const R i_r = 3.5 / g.inv_inertia;  // solid spheres: I + m R^2 = 3.5 I
    const V elastic = m - (p.eta * 2.0 * lanes::sqrt(i_r * k_r)) * w_r;
    return lanes::select(open, V{}, lanes::select(mobilised, m, elastic));
  }
};

}  // namespace burden::contact
