// SPDX-License-Identifier: MIT
// burden: the simulation domain, an axis-aligned box, periodic or bounded along each axis. SI units (m).
#pragma once
#include <array>
#include <cmath>
#include <string>

#include "../core/error.hpp"
#include "../core/lanes.hpp"
#include "../core/vec3.hpp"

namespace burden {

/// The domain. Along a periodic axis positions wrap and pairs see their nearest image; along a
/// bounded axis the box only sizes the neighbour grid: walls keep particles in, and a particle
/// that leaves the box is still found by its neighbours (edge cells take all that lie beyond).
struct Box {
  Vec3 lo{0, 0, 0};
  Vec3 hi{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};

  double length(int k) const { return hi[k] - lo[k]; }
  void validate() const {
    static const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k) {
      require(std::string("box.lo.") + axis[k], lo[k], Range::finite(), "m");
      require(std::string("box.hi.") + axis[k], hi[k], Range::open(lo[k], INFINITY), "m");
    }
  }
  /// Nearest-image separation b - a.
  Vec3 separation(const Vec3& a, const Vec3& b) const noexcept {
    Vec3 d = b - a;
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) {
        const double L = hi[k] - lo[k];
        d[k] -= L * std::nearbyint(d[k] * (1.0 / L));
      }
    return d;
  }
  /// Bring a position back into [lo, hi) along periodic axes.
  Vec3 wrap(Vec3 p) const noexcept {
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) {
        const double L = hi[k] - lo[k];
        p[k] -= L * std::floor((p[k] - lo[k]) / L);
        if (p[k] >= hi[k]) p[k] = lo[k];  // round-off at the upper face
      }
    return p;
  }
  bool inside(const Vec3& p) const noexcept {
    for (int k = 0; k < 3; ++k)
      if (!periodic[k] && (p[k] < lo[k] || p[k] > hi[k])) return false;
    return true;
  }
};

/// Nearest image along the periodic axes for separations shorter than 1.5 box lengths, with the
/// lengths held in registers: one compare and shift per axis instead of a division and a rounding.
/// Valid for the pairs of the neighbour lists (positions are wrapped at each build and move less
/// than half a skin between builds) and for displacements since the last build.
struct NearestImage {
  double Lx, Ly, Lz;
  bool px, py, pz;
  explicit NearestImage(const Box& b) noexcept
      : Lx(b.length(0)), Ly(b.length(1)), Lz(b.length(2)), px(b.periodic[0]), py(b.periodic[1]), pz(b.periodic[2]) {}
  /// R: double, or a lane type (core/lanes.hpp) for one separation per lane.
  template <class R>
  BURDEN_INLINE static R shift(const R& d, double L) noexcept {
    return lanes::select(d > 0.5 * L, d - L, lanes::select(d < -0.5 * L, d + L, d));
  }
  template <class R>
  BURDEN_INLINE BasicVec3<R> operator()(BasicVec3<R> d) const noexcept {
    if (px) d.x = shift(d.x, Lx);
    if (py) d.y = shift(d.y, Ly);
    if (pz) d.z = shift(d.z, Lz);
    return d;
  }
};

}  // namespace burden
