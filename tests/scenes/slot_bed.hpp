// SPDX-License-Identifier: MIT
// Helpers for the slot-scene tests: the thesis's Table 4.1 materials, a small slot, pour and
// settle, and brute-force checks (overlaps, containment).
#pragma once
#include <burden/analysis/bed.hpp>
#include <burden/burden.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace slot_test {

using namespace burden;

struct SlotDem {
  using contact = contact::ThesisLaw;
};
using SlotSolver = Solver<SlotDem>;

constexpr double kD = 0.06;  ///< sphere diameter, m
constexpr double kR = 0.5 * kD;
constexpr double kDt = 7.5e-5;  ///< s, Table 4.1
constexpr double kG = 9.81;

inline MaterialTable thesis_materials() { return scenes::thesis_materials(); }

/// A slot as bench/bed_cache.hpp and examples/rs_slot.cpp build it, of the given size.
inline scenes::SlotGeometry slot(double width, double height) {
  scenes::SlotGeometry g;
  g.width = width;
  g.height = height;
  g.depth = 4 * kD;
  g.screw_length = 0.3 * width;
  g.opening_width = 4 * kD;
  g.headroom = 1.1 * height + 1.0;  // room for the loose poured cloud
  g.wall_material = 1;
  g.validate();
  return g;
}

inline Settings slot_settings(const scenes::SlotGeometry& g, int threads = 0) {
  Settings s;
  s.box = g.box();
  s.dt = kDt;
  s.threads = threads;
  s.design_impact_speed = std::sqrt(2 * kG * (g.height + g.headroom));  // a fall from the top of the domain
  return s;
}

/// Pour `count` spheres of kD into g with seed `seed`.
inline SlotSolver poured(const scenes::SlotGeometry& g, std::size_t count, std::uint64_t seed = 1, int threads = 0) {
  SlotSolver s(thesis_materials(), g.walls(), slot_settings(g, threads));
  scenes::PourFill fill;
  fill.seed = seed;
  fill.fill(g, count, [](std::size_t) { return kR; },
            [&](Vec3 x, Vec3 v, std::size_t) { s.add_particle({x, kR, 0, v}); });
  return s;
}

template <class S>
double rest(const S& s) {
  return analysis::rest_measure(s.kinetic_energy(), s.size(), s.particles().mass[0], kG, kD);
}

/// Run until the rest measure is below `threshold` (checked every 0.05 s, after 1 s), or
/// `t_max` simulated seconds. Returns the final rest measure.
template <class S>
double settle(S& s, double threshold, double t_max) {
  const auto check = static_cast<std::uint64_t>(0.05 / kDt);
  double r = rest(s);
  while (s.time() < t_max) {
    s.run(check);
    r = rest(s);
    if (s.time() > 1.0 && r < threshold) break;
  }
  return r;
}

/// Largest overlap / d over all pairs (cell hash, nearest image along periodic axes).
template <class P>
double max_pair_overlap(const P& p, const Box& box, double d, std::size_t* pairs_overlapping = nullptr) {
  double worst = 0;
  std::size_t n_ov = 0;
  // bin by cells of d along x and y, brute force along z (the slab is 4 d deep)
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (std::size_t i = 0; i < p.size(); ++i) {
    xmin = std::min(xmin, p.x[i].x); xmax = std::max(xmax, p.x[i].x);
    ymin = std::min(ymin, p.x[i].y); ymax = std::max(ymax, p.x[i].y);
  }
  double rmax = 0;
  for (double r : p.radius) rmax = std::max(rmax, r);
  const double c = 2 * rmax;
  const int nx = static_cast<int>((xmax - xmin) / c) + 1, ny = static_cast<int>((ymax - ymin) / c) + 1;
  std::vector<std::vector<std::size_t>> cell(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  auto cx = [&](const Vec3& x) { return std::min(nx - 1, static_cast<int>((x.x - xmin) / c)); };
  auto cy = [&](const Vec3& x) { return std::min(ny - 1, static_cast<int>((x.y - ymin) / c)); };
  for (std::size_t i = 0; i < p.size(); ++i)
    cell[static_cast<std::size_t>(cy(p.x[i]) * nx + cx(p.x[i]))].push_back(i);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int ix = cx(p.x[i]), iy = cy(p.x[i]);
    for (int jy = std::max(0, iy - 1); jy <= std::min(ny - 1, iy + 1); ++jy)
      for (int jx = std::max(0, ix - 1); jx <= std::min(nx - 1, ix + 1); ++jx)
        for (std::size_t j : cell[static_cast<std::size_t>(jy * nx + jx)]) {
          if (j <= i) continue;
          const double ov = p.radius[i] + p.radius[j] - norm(box.separation(p.x[i], p.x[j]));
          if (ov > 0) { ++n_ov; worst = std::max(worst, ov / d); }
        }
  }
  if (pairs_overlapping) *pairs_overlapping = n_ov;
  return worst;
}

/// Is the centre x inside the region the slot's walls bound, at least `inset` from every wall
/// (a sphere of radius R then overlaps no wall by more than R - inset)? The slot above the floor
/// between the (tapered) side walls, or one of the troughs below the openings, down to their
/// bottom.
inline bool inside_slot(const scenes::SlotGeometry& g, const Vec3& x, double inset) {
  const auto [xl, xr] = g.walls_at(std::max(x.y, 0.0));
  if (x.y >= inset && x.x >= xl + inset && x.x <= xr - inset && x.y <= g.top() - inset) return true;
  if (x.y < -g.trough_depth + inset || x.y > inset) return false;
  const double h = 0.5 * g.opening_width;
  for (double t : g.tips())
    if (x.x >= t - h + inset && x.x <= t + h - inset) return true;
  return false;
}

}  // namespace slot_test

namespace slot_test {

/// What a settled bed measures.
struct BedReport {
  double settle_time = 0, rest = 0;
  double top = 0;              ///< m, the highest sphere top
  double solid_fraction = 0;   ///< in the core
  analysis::Region core;
  double coordination = 0;     ///< 2 x particle contacts / N
  double max_overlap = 0;      ///< / d, pairs and walls
  std::size_t outside = 0;     ///< centres outside the wall-bounded region (margin R/2)
  std::size_t in_troughs = 0;
};

/// Pour n spheres into g and settle below rest measure 1e-4: KE / (N m g d) < 1e-4 means an rms
/// speed below sqrt(2e-4 g d) = 1.1 cm/s for 60 mm spheres, a bed at rest for every purpose of the
/// studies (the spheres are 60 mm; it moves less than 0.2 d/s).
inline BedReport settle_and_measure(SlotSolver& s, const scenes::SlotGeometry& g, double t_max) {
  BedReport b;
  b.rest = settle(s, 1e-4, t_max);
  b.settle_time = s.time();
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) b.top = std::max(b.top, p.x[i].y + p.radius[i]);
  // the core: 4 d from the side walls and the floor, 4 d below the top, the full periodic depth
  b.core = {{4 * kD, 4 * kD, 0.0}, {g.width - 4 * kD, b.top - 4 * kD, g.depth}};
  b.solid_fraction = analysis::solid_fraction(p, s.settings().box, b.core, kD / 20);
  std::size_t contacts = 0;
  double wall_ov = 0;
  s.for_each_contact([&](std::size_t, std::size_t j, const contact::Geometry& geo, const auto&) {
    if (j < s.size()) ++contacts;
    else wall_ov = std::max(wall_ov, geo.overlap / kD);
  });
  b.coordination = 2.0 * static_cast<double>(contacts) / static_cast<double>(p.size());
  b.max_overlap = std::max(max_pair_overlap(p, s.settings().box, kD), wall_ov);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!inside_slot(g, p.x[i], 0.5 * kR)) ++b.outside;
    if (p.x[i].y < 0) ++b.in_troughs;
  }
  return b;
}

}  // namespace slot_test
