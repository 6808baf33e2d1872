// SPDX-License-Identifier: MIT
// burden: porosity (void fraction) of the gas mesh from the particles, MODEL.md section 2,
// eps = 1 - sum_i V_i / dV. A map spreads each particle over cells with weights summing to 1;
// void_fraction sums the solid volume of each cell and gives eps_c = 1 - Vs_c / (open_c V_c),
// clamped to [eps_min, 1]. The same weights spread the particle-fluid force back onto the cells
// (eq. 3.13), so use one map for both and momentum stays conserved. SI units (m, m^3).
//
// Maps:
// - Centroid: the whole particle in the cell holding its centre. Cheap, but a cell's solid
//   volume jumps by V_i when a centre crosses a face (noisy eps, can exceed the cell's volume).
// - DividedVolume: the particle split over the cells it overlaps. Along each mesh axis the share
//   between two planes is exact (spherical caps); a cell's weight is the product of its axis
//   shares. That is exact where the sphere crosses one plane (a face) and an approximation where
//   it crosses two or three (a cell edge or corner). Worst cell-weight error, as a fraction of the
//   particle volume, against quadrature (tests/fluid/porosity_divided.cpp): cells >= d, 0.94 % at
//   an edge (the 2-D slab) and 2.5 % at a corner (3-D); cells = r, the coarsest allowed, 3.8 %
//   and 8.6 % (a sphere centred in its cell, reaching all 3^D cells). The weights still sum to 1,
//   so no volume is lost, only misplaced between neighbours.
//
// Masked cells (open fraction 0) never get weight: their share is dropped and the rest
// renormalised, so each particle's volume stays on the gas mesh. A particle whose centre is
// outside the mesh (along its D axes) or whose every touched cell is masked gets no cells.
// For Cartesian<2> only x and y are split: a cell spans the slab depth.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "grid.hpp"

namespace burden::fluid {

struct CellWeight {
  std::uint32_t cell;
  double w;
};

/// The cells a particle is spread over, with weights summing to 1 (to round-off), or count == 0
/// when every cell it touches is masked or its centre is outside the mesh. Capacity 27 (3 cells
/// per axis).
struct Weights {
  std::array<CellWeight, 27> e;
  int count = 0;
  const CellWeight* begin() const noexcept { return e.data(); }
  const CellWeight* end() const noexcept { return e.data() + count; }
};

namespace detail {
inline constexpr const char* porosity_axis[3] = {"x", "y", "z"};

/// Fraction of a sphere's volume below the plane at t = (plane - centre) / r: the spherical cap
/// of height r (1 + t), pi h^2 (3r - h) / 3 over 4 pi r^3 / 3.
constexpr double below(double t) noexcept {
  t = t < -1.0 ? -1.0 : (t > 1.0 ? 1.0 : t);
  return 0.25 * (1.0 + t) * (1.0 + t) * (2.0 - t);
}

/// Squared distance from x to the box of cell q along the mesh's D axes.
template <class G>
double cell_distance2(const G& g, const Vec3& x, const std::array<int, 3>& q) noexcept {
  double d2 = 0.0;
  for (int a = 0; a < G::dim; ++a) {
    const double c0 = g.lo()[a] + q[a] * g.h(a), c1 = c0 + g.h(a);
    const double d = x[a] < c0 ? c0 - x[a] : (x[a] > c1 ? x[a] - c1 : 0.0);
    d2 += d * d;
  }
  return d2;
}
}  // namespace detail

/// Whole particle in the cell that holds its centre. If that cell is masked (a centre in a thin
/// sliver behind an inclined wall), the particle goes to the unmasked neighbour its sphere reaches
/// nearest to the centre, so its volume stays on the mesh; none reached: count = 0.
struct Centroid {
  static constexpr std::string_view name = "centroid";

  template <Grid G>
  void operator()(const G& g, const Vec3& x, double r, Weights& out) const noexcept {
    out.count = 0;
    if (!g.contains(x)) return;
    const auto q = g.cell_of(x);
    const std::size_t c = g.index(q[0], q[1], q[2]);
    if (g.open(c) > 0.0) {
      out.e[0] = {static_cast<std::uint32_t>(c), 1.0};
      out.count = 1;
      return;
    }
    double best = r * r;  // only cells the sphere reaches (NaN r: none)
    std::size_t pick = 0;
    bool found = false;
    const int kr = G::dim == 3 ? 1 : 0;
    for (int dk = -kr; dk <= kr; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const std::array<int, 3> p{q[0] + di, q[1] + dj, q[2] + dk};
          bool in = true;
          for (int a = 0; a < G::dim; ++a) in = in && p[a] >= 0 && p[a] < g.n(a);
          if (!in) continue;
          const std::size_t n = g.index(p[0], p[1], p[2]);
          if (g.open(n) == 0.0) continue;
          const double d2 = detail::cell_distance2(g, x, p);
          if (d2 < best) { best = d2; pick = n; found = true; }
        }
    if (!found) return;
    out.e[0] = {static_cast<std::uint32_t>(pick), 1.0};
    out.count = 1;
  }

  /// Any cell size works for the centroid map; only the radius is checked.
  template <Grid G>
  void check_resolution(const G&, double rmax) const {
    require("porosity rmax", rmax, Range::non_negative(), "m");
  }
};

/// DividedVolume needs each cell at least the particle radius along each mesh axis, so that a
/// sphere reaches only the neighbouring cells (3 per axis). Throws ParameterError naming the cell
/// size ("grid.h.x" ...) otherwise.
template <Grid G>
void check_resolution(const G& grid, double rmax) {
  require("porosity rmax", rmax, Range::non_negative(), "m");
  for (int a = 0; a < G::dim; ++a)
    require(std::string("grid.h.") + detail::porosity_axis[a], grid.h(a),
            Range::closed(rmax, std::numeric_limits<double>::infinity()), "m");
}

/// Each particle spread over the cells it overlaps, by volume (see the top of this file for the
/// product approximation and its error). Needs check_resolution(grid, rmax) to hold: with cells
/// smaller than r the volume beyond the neighbours lands in the neighbours (still conserved).
/// Parts of the sphere outside the mesh are dropped and the rest renormalised. r <= 0 (or not
/// finite): treated as a point, as Centroid.
struct DividedVolume {
  static constexpr std::string_view name = "divided";

  template <Grid G>
  void operator()(const G& g, const Vec3& x, double r, Weights& out) const noexcept {
    constexpr int D = G::dim;
    out.count = 0;
    if (!(r > 0.0 && r <= std::numeric_limits<double>::max())) {
      Centroid{}(g, x, r, out);
      return;
    }
    if (!g.contains(x)) return;
    const auto q = g.cell_of(x);
    // f[a][s]: share of the sphere in cell q[a] + s - 1 along axis a; lo/hi: offsets kept
    std::array<std::array<double, 3>, 3> f{{{0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}}};
    std::array<int, 3> lo{0, 0, 0}, hi{0, 0, 0};
    const double inv = 1.0 / r;
    for (int a = 0; a < D; ++a) {
      const double p0 = g.lo()[a] + q[a] * g.h(a), p1 = p0 + g.h(a);
      // by symmetry the share above p1 is below(-t): no 1 - F cancellation. Shares under 1e-14
      // are the round-off of a sphere touching a plane: dropped, not carried as extra cells.
      double below = detail::below((p0 - x[a]) * inv), above = detail::below((x[a] - p1) * inv);
      if (below < 1e-14) below = 0.0;
      if (above < 1e-14) above = 0.0;
      f[a] = {below, std::max(0.0, 1.0 - below - above), above};
      lo[a] = q[a] > 0 && below > 0.0 ? -1 : 0;
      hi[a] = q[a] < g.n(a) - 1 && above > 0.0 ? 1 : 0;
    }
    double sum = 0.0;
    int n = 0;
    for (int dk = lo[2]; dk <= hi[2]; ++dk)
      for (int dj = lo[1]; dj <= hi[1]; ++dj) {
        const double wjk = f[1][dj + 1] * f[2][dk + 1];
        for (int di = lo[0]; di <= hi[0]; ++di) {
          const double w = f[0][di + 1] * wjk;
          if (!(w > 0.0)) continue;
          const std::size_t c = g.index(q[0] + di, q[1] + dj, q[2] + dk);
          if (g.open(c) == 0.0) continue;
          out.e[static_cast<std::size_t>(n++)] = {static_cast<std::uint32_t>(c), w};
          sum += w;
        }
      }
    if (n == 0) return;
    const double s = 1.0 / sum;  // renormalise: dropped masked and outside shares, round-off
    for (int m = 0; m < n; ++m) out.e[static_cast<std::size_t>(m)].w *= s;
    out.count = n;
  }

  template <Grid G>
  void check_resolution(const G& g, double rmax) const {
    fluid::check_resolution(g, rmax);
  }
};

/// A porosity map: a name, and a noexcept operator()(grid, centre, radius, Weights&) for both
/// meshes. It may have check_resolution(grid, rmax), which void_fraction then calls.
template <class P>
concept PorosityMap = requires(const P& p, const Cartesian<2>& g2, const Cartesian<3>& g3, const Vec3& x,
                               double r, Weights& w) {
  { P::name } -> std::convertible_to<std::string_view>;
  { p(g2, x, r, w) } noexcept;
  { p(g3, x, r, w) } noexcept;
};

static_assert(PorosityMap<Centroid> && PorosityMap<DividedVolume>);

/// Porosity settings. eps_min = 0.25 bounds eps from below: random close packing of spheres is
/// eps ~ 0.36, and even with soft-sphere overlaps of a few % of d (volume counted twice) a real
/// bed stays above ~0.29, so the clamp does not touch resolved values. It only caps the noise
/// that has no physical meaning: the centroid map piling several centres into one cell, and cut
/// cells with small open fraction (down to grid.min_open) where one particle can exceed the open
/// volume; there eps would reach 0 or go negative, and the drag (eps^(2 - chi), chi ~ 3.7, and
/// the pressure drop of a packed bed) would blow up. At 0.25 the drag factor is at most about
/// twice that of a close-packed bed.
struct PorosityClamp {
  double eps_min = 0.25;
  void validate() const { require("porosity.eps_min", eps_min, Range::open(0.0, 1.0)); }
};

/// eps from the solid volume of each cell: eps_c = 1 - Vs_c / (open_c V_c), clamped to
/// [eps_min, 1]. Masked cells get eps = 1: no gas is solved there, and 1 is the neutral value
/// for anything that reads it (no drag correction).
template <Grid G>
void void_fraction_from_solid(const G& grid, std::span<const double> solid_volume, const PorosityClamp& clamp,
                              std::vector<double>& eps) {
  clamp.validate();
  require("void_fraction solid_volume.size()", double(solid_volume.size()),
          Range::closed(double(grid.size()), double(grid.size())));
  eps.resize(grid.size());
  const double v = grid.volume();
  for (std::size_t c = 0; c < grid.size(); ++c) {
    const double open = grid.open(c);
    eps[c] = open == 0.0 ? 1.0 : std::clamp(1.0 - solid_volume[c] / (open * v), clamp.eps_min, 1.0);
  }
}

/// Solid volume of each cell (sum of w V_i, not clamped: the volume the particles put there) and
/// the void fraction eps (see void_fraction_from_solid). x, r: particle centres and radii (vectors
/// or spans of the same length); radii must be positive. Calls map.check_resolution(grid, max r)
/// where the map has it.
template <PorosityMap Map, Grid G>
void void_fraction(const Map& map, const G& grid, std::span<const Vec3> x, std::span<const double> r,
                   const PorosityClamp& clamp, std::vector<double>& solid_volume, std::vector<double>& eps) {
  clamp.validate();
  require("void_fraction r.size()", double(r.size()), Range::closed(double(x.size()), double(x.size())));
  require("void_fraction grid.size()", double(grid.size()),
          Range::closed(1.0, double(std::numeric_limits<std::uint32_t>::max())));  // CellWeight::cell
  double rmax = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!(r[i] > 0.0 && std::isfinite(r[i]))) require("r[" + std::to_string(i) + "]", r[i], Range::positive(), "m");
    rmax = std::max(rmax, r[i]);
  }
  if constexpr (requires { map.check_resolution(grid, rmax); }) map.check_resolution(grid, rmax);
  solid_volume.assign(grid.size(), 0.0);
  Weights w;
  for (std::size_t i = 0; i < x.size(); ++i) {
    map(grid, x[i], r[i], w);
    const double vi = 4.0 / 3.0 * std::numbers::pi * r[i] * r[i] * r[i];
    for (const CellWeight& e : w) solid_volume[e.cell] += e.w * vi;
  }
  void_fraction_from_solid(grid, std::span<const double>(solid_volume), clamp, eps);
}

}  // namespace burden::fluid
