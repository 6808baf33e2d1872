// SPDX-License-Identifier: MIT
// burden: what a heat mechanism declares to the thermal engine (heat/engine.hpp), and the views of
// a pair and of the gas the engine hands it. SI units (m, m/s, kg, K, W/K, s).
//
// A mechanism is a small value type with a `name` and a `term`, the kind of term it adds to the
// particles' implicit energy balance; the engine folds over a model's mechanisms by their terms
// and books the heat of each under its own index (no registry of mechanisms anywhere):
//
//   term::gas          heat from the gas, computed by the gas coupling (fluid/coupling.hpp) with
//                      the mechanism's correlation and held over the coupling interval; the engine
//                      adds and books it. The convection laws (heat/convection.hpp).
//   term::contact      a conductance between two touching particles, over the DEM's own neighbour
//                      list: `double contact(PairView&) const`, or with a per-contact history
//                      (`struct History`, trivially copyable, zero when the particles are apart,
//                      kept on the DEM list's pairs) `double contact(PairView&, History&) const`.
//                      One that takes the contact for part of the update (the collisional stage)
//                      declares `claims_contact_time = true`, runs before the others and lowers
//                      PairView::static_share.
//   term::near         a conductance between two particles closer than `reach(r_i, r_j)` (centre
//                      distance), over the engine's near list: `double near(const PairView&) const`;
//                      `prepare(const MaterialTable&, double k_f)` (optional) runs before an
//                      update whenever the materials or the gas conductivity changed.
//   term::environment  a conductance from each particle to a local environment temperature built
//                      from its neighbours closer than `reach(r_i, r_j)`: a `Neighbourhood`
//                      accumulator, `neighbour(dist, r_self, r_other, T_other, n_self)` for each
//                      neighbour (its own pairs first, then those it is the partner of: a fixed
//                      order, whatever the threads), and
//                      `Exchange environment(n_i, GasView, Material, r_i, T_i) const`.
//   term::wall         a conductance between a particle and a wall of the DEM's wall list:
//                      `double wall(r_i, overlap, k_i, k_wall) const`.
//
// Every conductance G is >= 0 and symmetric in i and j, so the pair flows Q_i = G (T_j - T_i)
// cancel and conduction conserves energy exactly.
#pragma once
#include <cstdint>

#include "../core/material.hpp"
#include "../core/vec3.hpp"

namespace burden::heat {

namespace term {
struct gas {};
struct contact {};
struct near {};
struct environment {};
struct wall {};
}  // namespace term

/// A mechanism's term, or void for a type that declares none.
template <class M>
struct term_of {
  using type = void;
};
template <class M>
  requires requires { typename M::term; }
struct term_of<M> {
  using type = typename M::term;
};
template <class M>
using term_t = typename term_of<M>::type;

/// The gas as a particle or pair sees it: temperature (K) and void fraction at a position.
struct GasView {
  double T, eps;
};

/// One particle pair at a thermal update, as the contact and near mechanisms see it.
struct PairView {
  double ri, rj;          ///< radii, m
  double dist;            ///< centre distance, m
  double overlap;         ///< ri + rj - dist, m (> 0 touching)
  double R;               ///< the pair's equal-sphere radius 2 ri rj/(ri + rj), m
  double r_eff;           ///< ri rj/(ri + rj) = R/2, m
  double contact_radius;  ///< Hertz sqrt(r_eff overlap) when touching, else 0, m
  Vec3 d;                 ///< x_j - x_i (nearest image), m
  Vec3 vi, vj;            ///< velocities, m/s
  double mass_i, mass_j;  ///< kg
  const Material* mi;     ///< materials
  const Material* mj;
  std::uint32_t ai, aj;   ///< their indices in the material table
  double dt;              ///< the update's length, s
  /// The share of the update the contact conducts statically: 1, lowered by mechanisms that claim
  /// part of the contact's time (contact terms only).
  double static_share = 1.0;
  GasView gas{};          ///< at the pair's midpoint (near terms only)
  double k_f = 0.0;       ///< gas conductivity, W/(m K) (near terms only)
};

}  // namespace burden::heat
