// SPDX-License-Identifier: MIT
// burden: walls. Infinite planes, and polylines in the x-y plane extruded along z (the slot's wall
// profile). A wall is a particle of infinite mass and radius made of its own material, so walls use
// the same contact law as particles. SI units (m).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"

namespace burden {

/// An infinite plane through `point`; particles live on the side `normal` points to.
struct PlaneWall {
  Vec3 point;
  Vec3 normal{0, 1, 0};
  std::uint32_t material = 0;
};

/// A polyline of vertices in the x-y plane, extruded along z; both faces are solid. Segments
/// share their vertices: a particle whose nearest point is a shared vertex is touched once.
struct PolylineWall {
  std::vector<std::array<double, 2>> vertices;
  std::uint32_t material = 0;
};

/// Where a particle centre p touches a wall: distance to the surface and the unit normal from
/// the wall to the centre.
struct WallHit {
  double distance;
  Vec3 normal;
};

/// The walls of a scene, flattened to planes and segments for the contact loop.
class Walls {
 public:
  struct Segment {
    double ax, ay, bx, by;
    double inv_len2;
    bool owns_end;   ///< false when the next segment of the polyline handles vertex b
    bool has_prev;   ///< true when the previous segment (index - 1) shares vertex a
    std::uint32_t material;
  };

  void add(const PlaneWall& p) {
    const double n = norm(p.normal);
    require("plane.normal length", n, Range::positive());
    planes_.push_back({p.point, (1.0 / n) * p.normal, p.material});
  }
  void add(const PolylineWall& w) {
    require("polyline.vertices count", static_cast<double>(w.vertices.size()), Range::closed(2, 1e9));
    for (std::size_t k = 0; k + 1 < w.vertices.size(); ++k) {
      const auto& a = w.vertices[k];
      const auto& b = w.vertices[k + 1];
      const double l2 = (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]);
      require("polyline segment length", std::sqrt(l2), Range::positive(), "m");
      segments_.push_back({a[0], a[1], b[0], b[1], 1.0 / l2, k + 2 == w.vertices.size(), k > 0, w.material});
    }
  }

  std::size_t count() const noexcept { return planes_.size() + segments_.size(); }
  std::uint32_t material(std::size_t k) const {
    return k < planes_.size() ? planes_[k].material : segments_[k - planes_.size()].material;
  }
  const std::vector<PlaneWall>& planes() const { return planes_; }
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  /// Where p projects on the segment's line: 0 at a, 1 at b.
  static double param(const Segment& s, const Vec3& p) noexcept {
    return ((p.x - s.ax) * (s.bx - s.ax) + (p.y - s.ay) * (s.by - s.ay)) * s.inv_len2;
  }

 public:

  /// Distance and normal from wall k to centre p. A polyline's shared vertex belongs to no
  /// segment whose interior is nearer: where p lies beside segment A's interior, segment B's
  /// clamped start vertex is not a second contact (distance +inf), and A never counts its end
  /// vertex (B does, when p is past both). With owned = false the plain distance is returned,
  /// for the neighbour list: a listed wall must not drop out while p moves between regions.
  WallHit hit(std::size_t k, const Vec3& p, bool owned = true) const noexcept {
    if (k < planes_.size()) {
      const PlaneWall& w = planes_[k];
      return {dot(p - w.point, w.normal), w.normal};
    }
    const std::size_t ks = k - planes_.size();
    const Segment& s = segments_[ks];
    double t = param(s, p);
    if (t >= 1.0) {
      if (owned && !s.owns_end) return {INFINITY, {}};
      t = 1.0;
    } else if (t < 0.0) {
      if (owned && s.has_prev && param(segments_[ks - 1], p) < 1.0) return {INFINITY, {}};
      t = 0.0;
    }
    const double ex = s.bx - s.ax, ey = s.by - s.ay;
    const double dx = p.x - (s.ax + t * ex), dy = p.y - (s.ay + t * ey);
    const double d = std::sqrt(dx * dx + dy * dy);
    if (d == 0.0) return {0.0, {-ey * std::sqrt(s.inv_len2), ex * std::sqrt(s.inv_len2), 0.0}};
    return {d, {dx / d, dy / d, 0.0}};
  }

  void validate(std::size_t material_count) const {
    for (const auto& p : planes_)
      require("plane.material", p.material, Range::closed(0, static_cast<double>(material_count) - 1));
    for (const auto& s : segments_)
      require("polyline.material", s.material, Range::closed(0, static_cast<double>(material_count) - 1));
  }

 private:
  std::vector<PlaneWall> planes_;
  std::vector<Segment> segments_;
};

}  // namespace burden
