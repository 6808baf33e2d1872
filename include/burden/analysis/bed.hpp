// SPDX-License-Identifier: MIT
// burden: bed measures: solid fraction in a region, the bed's top surface, rest criterion. SI units.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "../boundary/box.hpp"
#include "../core/error.hpp"
#include "../core/vec3.hpp"

namespace burden::analysis {

/// An axis-aligned region, m.
struct Region {
  Vec3 lo, hi;
  double volume() const { return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z); }
  /// Bounds inclusive.
  bool contains(const Vec3& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
};

/// Solid volume fraction of the spheres inside `region`, by counting sample points on a regular
/// lattice of spacing `h` that fall inside a sphere (periodic images through `box`). The error is
/// of order h/d of the solid fraction's surface term: h = d/20 gives about 0.2 %.
template <class P>
double solid_fraction(const P& p, const Box& box, const Region& region, double h) {
  require("solid_fraction.spacing", h, Range::positive(), "m");
  double rmax = 0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  if (p.size() == 0 || region.volume() <= 0) return 0.0;
  // Centres and their periodic images near the region, binned in cubes of 2 rmax: a sample
  // point's spheres then lie in the 27 cubes around it.
  const double c = 2.0 * rmax;
  std::vector<Vec3> centre;
  std::vector<double> rad;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = box.wrap(p.x[i]);
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy)
        for (int iz = -1; iz <= 1; ++iz) {
          const int s3[3] = {ix, iy, iz};
          Vec3 y = x;
          bool ok = true;
          for (int a = 0; a < 3; ++a) {
            if (s3[a] == 0) continue;
            if (!box.periodic[a]) { ok = false; break; }
            y[a] += s3[a] * box.length(a);
          }
          if (!ok) continue;
          bool near = true;
          for (int a = 0; a < 3; ++a) near = near && y[a] > region.lo[a] - c && y[a] < region.hi[a] + c;
          if (near) { centre.push_back(y); rad.push_back(p.radius[i]); }
        }
  }
  using Key = std::array<std::int64_t, 3>;
  auto key = [c](const Vec3& x) {
    return Key{static_cast<std::int64_t>(std::floor(x.x / c)), static_cast<std::int64_t>(std::floor(x.y / c)),
               static_cast<std::int64_t>(std::floor(x.z / c))};
  };
  auto hash = [](const Key& k) {
    return static_cast<std::uint64_t>(k[0] * 73856093) ^ static_cast<std::uint64_t>(k[1] * 19349663) ^
           static_cast<std::uint64_t>(k[2] * 83492791);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> bins;
  for (std::size_t i = 0; i < centre.size(); ++i) bins[hash(key(centre[i]))].push_back(static_cast<std::uint32_t>(i));
  std::size_t inside = 0, total = 0;
  for (double z = region.lo.z + 0.5 * h; z < region.hi.z; z += h)
    for (double y = region.lo.y + 0.5 * h; y < region.hi.y; y += h)
      for (double x = region.lo.x + 0.5 * h; x < region.hi.x; x += h) {
        ++total;
        const Vec3 q{x, y, z};
        const Key k = key(q);
        bool hit = false;
        for (int dz = -1; dz <= 1 && !hit; ++dz)
          for (int dy = -1; dy <= 1 && !hit; ++dy)
            for (int dx = -1; dx <= 1 && !hit; ++dx) {
              auto it = bins.find(hash(Key{k[0] + dx, k[1] + dy, k[2] + dz}));
              if (it == bins.end()) continue;
              for (std::uint32_t i : it->second)
                if (norm2(centre[i] - q) < rad[i] * rad[i]) { hit = true; break; }
            }
        if (hit) ++inside;
      }
  return total ? static_cast<double>(inside) / static_cast<double>(total) : 0.0;
}

/// Kinetic energy per particle relative to the work of lifting it by one diameter against
/// gravity: KE / (N m g d). Below 1e-4 the rms speed is under about sqrt(2e-4 g d), i.e. 1 cm/s
/// for 60 mm spheres: a bed at rest for every purpose of the studies.
inline double rest_measure(double kinetic_energy, std::size_t n, double mean_mass, double g, double d) {
  if (n == 0) return 0.0;
  return kinetic_energy / (static_cast<double>(n) * mean_mass * g * d);
}

}  // namespace burden::analysis
