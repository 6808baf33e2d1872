// SPDX-License-Identifier: MIT
// burden: tangential contact laws (second slot of contact::Law). SI units.
// Convention: history `disp` is the accumulated tangential displacement of j relative to i at
// the contact point; the tangential force on i points along it (friction drags i with j).
#pragma once
#include <cmath>
#include <numbers>
#include <string_view>
#include <type_traits>

#include "../core/lanes.hpp"
#include "../core/material.hpp"
#include "../core/vec3.hpp"
#include "geometry.hpp"
#include "restitution.hpp"

namespace burden::contact {

/// Histories say how they look from the other particle of the pair (flipped()): the neighbour
/// list stores each pair once, seen from one side, and the side can change when particles are
/// sorted or removed.
struct NoHistory {
  constexpr NoHistory flipped() const noexcept { return {}; }
};

/// A law's history for number type R (core/lanes.hpp): L::HistoryOf<R> where the law declares it,
/// its History for double. A law without HistoryOf runs one contact at a time only.
template <class L, class R>
struct history_of {};
template <class L>
  requires requires { typename L::History; }
struct history_of<L, double> { using type = typename L::History; };
template <class L, class R>
  requires(!std::is_same_v<R, double>) && requires { typename L::template HistoryOf<R>; }
struct history_of<L, R> { using type = typename L::template HistoryOf<R>; };
template <class L, class R>
using history_of_t = typename history_of<L, R>::type;

/// Tangential displacement history kept for each contact (24 bytes). Seen from the other
/// particle the displacement points the other way.
template <class R>
struct BasicTangentialHistory {
  BasicVec3<R> disp;
  constexpr BasicTangentialHistory flipped() const noexcept { return {-disp}; }
};
using TangentialHistory = BasicTangentialHistory<double>;

namespace detail {
/// Turn a vector stored in last step's contact plane (a history: a displacement, a torque) into
/// the plane normal to n, keeping its length where the plane turned by more than sqrt(min_turn2)
/// rad: below that, projecting shortens it by under min_turn2 / 2, and the sqrt is saved.
template <class R>
BURDEN_INLINE BasicVec3<R> turn_into_plane(BasicVec3<R> d, const BasicVec3<R>& n, double min_turn2) noexcept {
  const R dn = dot(d, n);
  const R len2 = norm2(d);
  d -= dn * n;
  const R proj2 = norm2(d);
  const auto restore = dn * dn > min_turn2 * len2 && proj2 > 0.0;
  if (lanes::any(restore)) d *= lanes::select(restore, lanes::sqrt(len2 / lanes::select(restore, proj2, 1.0)), 1.0);
  return d;
}

/// Add this step's slip and turn the stored displacement into the current tangent plane,
/// keeping its length (the contact plane rotates as the pair rolls over each other). The plane
/// turns by a tiny angle per step: restoring the length only past 1e-5 rad (a shortening of
/// 5e-11) keeps it to 1e-7 over a 2,000-step contact at the cost of a rare sqrt.
template <class R>
BURDEN_INLINE BasicVec3<R> advance_displacement(const BasicVec3<R>& d, const BasicGeometry<R>& g) noexcept {
  return turn_into_plane(d, g.n, 1e-10) + g.dt * g.v_t;
}
}  // namespace detail

/// No tangential force (frictionless contacts).
struct NoTangential {
  static constexpr std::string_view name = "frictionless";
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

/// Mindlin and Deresiewicz's partial slip in the form of Zhu et al. 2007, the thesis's tangential
/// law (Table 3.1; its name there, ThesisTangential, is an alias):
///   f_et = mu_s |f_en| (1 - (1 - s/s_max)^1.5) t,   s_max = mu_s d_n (2 - nu) / (2 (1 - nu)),
///   f_dt = c_t sqrt(6 mu_s m_ij |f_en| sqrt(1 - s/s_max) / s_max) v_t,
/// and pure Coulomb sliding mu_s |f_en| once s >= s_max (s stays clamped there). Tangential
/// damping c_t is not given by the thesis: by default it equals the normal c_n of the pair's e.
/// The sum of spring and dashpot is capped at mu_s |f_en| as well.
struct MindlinDeresiewicz {
  /// The name checkpoints of every build carry (the thesis's law, whatever the C++ name).
  static constexpr std::string_view name = "thesis_tangential";
  using History = TangentialHistory;
  template <class R>
  using HistoryOf = BasicTangentialHistory<R>;
  double damping = -1.0;  ///< c_t; negative means "same as the normal law's c_n"

  struct Pair {
    double mu;       ///< mu_s
    double s_ratio;  ///< (2 - nu) / (2 (1 - nu))
    double c_t;
  };
  Pair pair(const MaterialPair& m) const {
    return {m.friction, (2.0 - m.poisson) / (2.0 * (1.0 - m.poisson)),
            damping >= 0 ? damping : hertz_damping_from_restitution(m.restitution)};
  }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(const Pair& p, const BasicGeometry<R>& g, const BasicNormalForce<R>& nf,
                                        BasicTangentialHistory<R>& h) const noexcept {
    using V = BasicVec3<R>;
    const R s_max = p.mu * g.overlap * p.s_ratio;
    const V d = detail::advance_displacement(h.disp, g);
    const R s2 = norm2(d);
    const R f_max = p.mu * nf.elastic;
    const auto idle = s_max <= 0.0 || s2 == 0.0;  // no spring to load: no force
    if (lanes::all(idle)) {
      h.disp = d;
      return {};
    }
    const R s = lanes::sqrt(lanes::select(idle, 1.0, s2));
    const R sm = lanes::select(idle, 1.0, s_max);
    const R inv = 1.0 / (s * sm);  // one division for 1/s and 1/s_max
    const R inv_smax = s * inv;
    const R q = s * inv_smax;  // s / s_max
    const V t = (sm * inv) * d;
    const auto slide = q >= 1.0 && !idle;  // gross sliding: Coulomb, displacement held at the limit
    const V slid = s_max * t;
    h.disp = lanes::select(slide, slid, d);
    if (lanes::all(slide)) return f_max * t;
    const R r = lanes::select(slide, 0.0, 1.0 - q);
    const R sr = lanes::sqrt(r);
    const R f_el = f_max * (1.0 - r * sr);
    const R c = p.c_t * lanes::sqrt(6.0 * p.mu * g.m_eff * nf.elastic * sr * inv_smax);
    V f = f_el * t + c * g.v_t;
    const R fn2 = norm2(f);
    const auto cap = fn2 > f_max * f_max;
    if (lanes::any(cap)) f *= lanes::select(cap, f_max / lanes::sqrt(lanes::select(cap, fn2, 1.0)), 1.0);
    return lanes::select(idle, V{}, lanes::select(slide, f_max * t, f));
  }
};
/// The thesis's name for it (Table 3.1).
using ThesisTangential = MindlinDeresiewicz;

/// Linear-history Mindlin law (Mindlin 1949; as in LAMMPS `tangential mindlin` and EDEM's
/// Hertz-Mindlin): k_t = 8 G* a, a = sqrt(R* d_n); f = k_t s + gamma_t v_t with
/// gamma_t = 2 sqrt(5/6) beta sqrt(k_t m_ij), beta = -ln e / sqrt(ln^2 e + pi^2) (Tsuji et al. 1992
/// form), capped at mu_s |f_n| (total normal force). While sliding the spring alone carries the
/// capped force (d = f / k_t, as LIGGGHTS does): keeping the dashpot's share in it, as LAMMPS does,
/// stretches the spring backwards when gamma |v_t| exceeds the cap early in a contact, and as k_t
/// grows with the contact radius that spring then pushes along the slip (friction doing work).
struct MindlinTangential {
  static constexpr std::string_view name = "mindlin";
  using History = TangentialHistory;
  template <class R>
  using HistoryOf = BasicTangentialHistory<R>;

  struct Pair {
    double G_star, mu, beta;
  };
  Pair pair(const MaterialPair& m) const {
    const double l = std::log(m.restitution);
    return {m.G_star, m.friction, l == 0.0 ? 0.0 : -l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi)};
  }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(const Pair& p, const BasicGeometry<R>& g, const BasicNormalForce<R>& nf,
                                        BasicTangentialHistory<R>& h) const noexcept {
    using V = BasicVec3<R>;
    const R k_t = 8.0 * p.G_star * nf.contact_radius;
    const R gamma = 2.0 * 0.9128709291752769 * p.beta * lanes::sqrt(k_t * g.m_eff);  // 2 sqrt(5/6)
    V d = detail::advance_displacement(h.disp, g);
    V f = k_t * d + gamma * g.v_t;
    const R f_max = p.mu * nf.total;
    const R f2 = norm2(f);
    const auto cap = f2 > f_max * f_max;  // then f2 > 0 too
    if (lanes::any(cap)) {
      f = lanes::select(cap, f * (f_max / lanes::sqrt(lanes::select(cap, f2, 1.0))), f);
      const auto stiff = k_t > 0.0;
      d = lanes::select(cap, lanes::select(stiff, (1.0 / lanes::select(stiff, k_t, 1.0)) * f, V{}), d);
    }
    h.disp = d;
    return f;
  }
};

/// LAMMPS's `gran/*/history` tangential law: a linear spring on the accumulated displacement,
/// k_t s (times a = sqrt(R* d) when `hertz_scaled`, as gran/hertz/history does), no tangential
/// dashpot (LAMMPS `dampflag 0`), capped at mu_s |f_n| with the spring rescaled to match.
struct LinearHistoryTangential {
  static constexpr std::string_view name = "linear_history";
  using History = TangentialHistory;
  template <class R>
  using HistoryOf = BasicTangentialHistory<R>;
  double stiffness = 2e5 * 2.0 / 7.0;  ///< k_t (LAMMPS default 2/7 k_n)
  bool hertz_scaled = true;

  struct Pair {
    double k_t, mu;
    bool scaled;
  };
  Pair pair(const MaterialPair& m) const {
    require("LinearHistoryTangential.stiffness", stiffness, Range::positive());
    return {stiffness, m.friction, hertz_scaled};
  }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(const Pair& p, const BasicGeometry<R>& g, const BasicNormalForce<R>& nf,
                                        BasicTangentialHistory<R>& h) const noexcept {
    const R k = p.scaled ? R(p.k_t * nf.contact_radius) : R(p.k_t);
    BasicVec3<R> d = detail::advance_displacement(h.disp, g);
    BasicVec3<R> f = k * d;
    const R f_max = p.mu * nf.total;
    const R f2 = norm2(f);
    const auto cap = f2 > f_max * f_max;  // then f2 > 0 too
    if (lanes::any(cap)) {
      const R s = lanes::select(cap, f_max / lanes::sqrt(lanes::select(cap, f2, 1.0)), 1.0);
      f *= s;
      d *= s;
    }
    h.disp = d;
    return f;
  }
};

}  // namespace burden::contact
