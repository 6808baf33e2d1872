// SPDX-License-Identifier: MIT
// burden: the small, immutable state of one contact that every contact law reads. SI units.
#pragma once
#include "../core/lanes.hpp"
#include "../core/vec3.hpp"

namespace burden::contact {

/// One contact between particle i and partner j (a particle, or a wall: infinite mass and radius).
/// Built once per contact by the solver; laws read it and never write it. R is double for one
/// contact, or a lane type (core/lanes.hpp) for one contact per lane.
template <class R>
struct BasicGeometry {
  R overlap;          ///< delta_n > 0, m
  BasicVec3<R> n;     ///< unit normal from the centre of i towards j
  R r_eff;            ///< R*, 1/R* = 1/R_i + 1/R_j (wall: R_i), m
  R m_eff;            ///< m_ij, 1/m_ij = 1/m_i + 1/m_j (wall or frozen partner: m_i), kg
  R inv_inertia;      ///< 1/I_i + 1/I_j (wall: 1/I_i), 1/(kg m^2); rolling laws cap their torque with it
  BasicVec3<R> v_rel; ///< velocity of j's surface relative to i's at the contact point, m/s
  R v_n;              ///< v_rel . n (negative while approaching), m/s
  BasicVec3<R> v_t;   ///< tangential part of v_rel, m/s
  BasicVec3<R> w_rel; ///< omega_i - omega_j, rad/s
  R dt;               ///< time step, s (laws with history integrate over it)
  R temperature = R(0);  ///< contact temperature, K: the mean of the two particles' (wall: the
                         ///< particle's); 0 in a model without heat
};
using Geometry = BasicGeometry<double>;

/// What a normal law returns: magnitudes along -n on i (repulsive positive).
template <class R>
struct BasicNormalForce {
  R elastic;         ///< |f_en|, N
  R total;           ///< elastic + damping, clamped at >= 0 (no attraction from damping), N
  R contact_radius;  ///< a, m (Hertz: sqrt(R* delta_n))
};
using NormalForce = BasicNormalForce<double>;

/// The sum of a contact law's output, as seen by particle i. j receives the opposite force;
/// the solver turns `tangential` into torques on both and adds `torque_i` / -`torque_i`.
template <class R>
struct BasicResult {
  BasicVec3<R> force;        ///< total force on i, N
  BasicVec3<R> tangential;   ///< tangential part of `force` (lever arm -> torque), N
  BasicVec3<R> torque;       ///< extra torque on i not from the tangential force (rolling), N m
};
using Result = BasicResult<double>;

}  // namespace burden::contact
