// SPDX-License-Identifier: MIT
// burden: tangential contact laws (second slot of contact::Law). SI units.
// Convention: history `disp` is the accumulated tangential displacement of j relative to i at
// the contact point; the tangential force on i points along it (friction drags i with j).
#pragma once
#include <cmath>
#include <numbers>
#include <string_view>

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

/// Tangential displacement history kept for each contact (24 bytes). Seen from the other
/// particle the displacement points the other way.
struct TangentialHistory {
  Vec3 disp;
  constexpr TangentialHistory flipped() const noexcept { return {-disp}; }
};

namespace detail {
/// Turn a vector stored in last step's contact plane (a history: a displacement, a torque) into
/// the plane normal to n, keeping its length where the plane turned by more than sqrt(min_turn2)
/// rad: below that, projecting shortens it by under min_turn2 / 2, and the sqrt is saved.
BURDEN_INLINE Vec3 turn_into_plane(Vec3 d, const Vec3& n, double min_turn2) noexcept {
  const double dn = dot(d, n);
  if (dn != 0.0) {
    const double len2 = norm2(d);
    d -= dn * n;
    if (dn * dn > min_turn2 * len2) {
      const double proj2 = norm2(d);
      if (proj2 > 0.0) d *= std::sqrt(len2 / proj2);
    }
  }
  return d;
}

/// Add this step's slip and turn the stored displacement into the current tangent plane,
/// keeping its length (the contact plane rotates as the pair rolls over each other). The plane
/// turns by a tiny angle per step: restoring the length only past 1e-5 rad (a shortening of
/// 5e-11) keeps it to 1e-7 over a 2,000-step contact at the cost of a rare sqrt.
BURDEN_INLINE Vec3 advance_displacement(Vec3 d, const Geometry& g) noexcept {
  return turn_into_plane(d, g.n, 1e-10) + g.dt * g.v_t;
}
}  // namespace detail

/// No tangential force (frictionless contacts).
struct NoTangential {
  static constexpr std::string_view name = "frictionless";
  using History = NoHistory;
  struct Pair {};
  Pair pair(const MaterialPair&) const { return {}; }
  BURDEN_INLINE Vec3 operator()(const Pair&, const Geometry&, const NormalForce&, History&) const noexcept { return {}; }
};

/// The thesis's tangential law (Table 3.1; Zhu et al. 2007, after Mindlin & Deresiewicz):
///   f_et = mu_s |f_en| (1 - (1 - s/s_max)^1.5) t,   s_max = mu_s d_n (2 - nu) / (2 (1 - nu)),
///   f_dt = c_t sqrt(6 mu_s m_ij |f_en| sqrt(1 - s/s_max) / s_max) v_t,
/// and pure Coulomb sliding mu_s |f_en| once s >= s_max (s stays clamped there). Tangential
/// damping c_t is not given by the thesis: by default it equals the normal c_n of the pair's e.
/// The sum of spring and dashpot is capped at mu_s |f_en| as well.
struct ThesisTangential {
  static constexpr std::string_view name = "thesis_tangential";
  using History = TangentialHistory;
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
  BURDEN_INLINE Vec3 operator()(const Pair& p, const Geometry& g, const NormalForce& nf, History& h) const noexcept {
    const double s_max = p.mu * g.overlap * p.s_ratio;
    Vec3 d = detail::advance_displacement(h.disp, g);
    const double s2 = norm2(d);
    const double f_max = p.mu * nf.elastic;
    if (s_max <= 0.0 || s2 == 0.0) {
      h.disp = d;
      return {};
    }
    const double s = std::sqrt(s2);
    const double inv_smax = 1.0 / s_max;  // off the critical path: s_max is known early
    const double q = s * inv_smax;        // s / s_max
    const Vec3 t = (1.0 / s) * d;
    if (q >= 1.0) {  // gross sliding: Coulomb, displacement held at the limit
      h.disp = s_max * t;
      return f_max * t;
    }
    h.disp = d;
    const double r = 1.0 - q;
    const double sr = std::sqrt(r);
    const double f_el = f_max * (1.0 - r * sr);
    const double c = p.c_t * std::sqrt(6.0 * p.mu * g.m_eff * nf.elastic * sr * inv_smax);
    Vec3 f = f_el * t + c * g.v_t;
    const double fn2 = norm2(f);
    if (fn2 > f_max * f_max) f *= f_max / std::sqrt(fn2);
    return f;
  }};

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

  struct Pair {
    double G_star, mu, beta;
  };
  Pair pair(const MaterialPair& m) const {
    const double l = std::log(m.restitution);
    return {m.G_star, m.friction, l == 0.0 ? 0.0 : -l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi)};
  }
  BURDEN_INLINE Vec3 operator()(const Pair& p, const Geometry& g, const NormalForce& nf, History& h) const noexcept {
    const double k_t = 8.0 * p.G_star * nf.contact_radius;
    const double gamma = 2.0 * 0.9128709291752769 * p.beta * std::sqrt(k_t * g.m_eff);  // 2 sqrt(5/6)
    Vec3 d = detail::advance_displacement(h.disp, g);
    Vec3 f = k_t * d + gamma * g.v_t;
    const double f_max = p.mu * nf.total;
    const double f2 = norm2(f);
    if (f2 > f_max * f_max) {
      f *= (f2 > 0 ? f_max / std::sqrt(f2) : 0.0);
      d = k_t > 0 ? (1.0 / k_t) * f : Vec3{};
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
  BURDEN_INLINE Vec3 operator()(const Pair& p, const Geometry& g, const NormalForce& nf, History& h) const noexcept {
    const double k = p.scaled ? p.k_t * nf.contact_radius : p.k_t;
    Vec3 d = detail::advance_displacement(h.disp, g);
    Vec3 f = k * d;
    const double f_max = p.mu * nf.total;
    const double f2 = norm2(f);
    if (f2 > f_max * f_max) {
      const double s = f2 > 0 ? f_max / std::sqrt(f2) : 0.0;
      f *= s;
      d *= s;
    }
    h.disp = d;
    return f;
  }
};

}  // namespace burden::contact
