// SPDX-License-Identifier: MIT
// burden: the gas mesh. A uniform Cartesian grid in 2-D or 3-D, with cells and faces cut by the
// walls (open fractions). SI units (m, m^2, m^3).
//
// D = 2: cells span x and y; each cell reaches through the whole z extent of the mesh (the
// periodic slab of particles), so the gas is averaged over the slab depth. D = 3: cells in x, y, z.
//
// Cut cells: the fluid region is given by a predicate (inside the walls); each cell keeps the
// fraction of its volume that is fluid, each face the fraction of its area that is open. Cells
// whose open fraction falls below `min_open` are masked (solid) and all their faces closed, so a
// thin sliver of fluid behind an inclined wall cannot make a stiff, tiny control volume; gas
// passes only through open faces, so inclined walls do not leak.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"

namespace burden::fluid {

template <int D>
class Cartesian {
  static_assert(D == 2 || D == 3, "fluid::Cartesian<D>: D is 2 (a slab averaged over z) or 3");

 public:
  static constexpr int dim = D;
  static constexpr const char* axis_name[3] = {"x", "y", "z"};

  Cartesian() = default;
  /// `cells[a]` cells along axis a < D over [lo, hi]; for D = 2, lo.z and hi.z bound the slab.
  Cartesian(std::array<int, D> cells, Vec3 lo, Vec3 hi) : lo_(lo), hi_(hi) {
    for (int a = 0; a < 3; ++a) {
      require(std::string("grid.lo.") + axis_name[a], lo[a], Range::finite(), "m");
      require(std::string("grid.hi.") + axis_name[a], hi[a], Range::open(lo[a], INFINITY), "m");
    }
    for (int a = 0; a < D; ++a) require(std::string("grid.cells.") + axis_name[a], cells[a], Range::closed(1, 1 << 20));
    double total = 1.0;
    for (int a = 0; a < D; ++a) total *= cells[a];
    // cells are numbered in 32 bits where particles are spread over them (fluid::CellWeight)
    require("grid cells total", total, Range::closed(1, 4294967295.0));
    n_ = {1, 1, 1};
    for (int a = 0; a < D; ++a) n_[a] = cells[a];
    for (int a = 0; a < 3; ++a) h_[a] = (hi[a] - lo[a]) / n_[a];
    open_.assign(size(), 1.0);
    for (int a = 0; a < D; ++a) face_open_[a].assign(faces(a), 1.0);
  }

  // ---- cells ----
  int n(int a) const noexcept { return n_[a]; }
  double h(int a) const noexcept { return h_[a]; }  ///< cell size along a (D = 2, a = 2: the slab depth)
  const Vec3& lo() const noexcept { return lo_; }
  const Vec3& hi() const noexcept { return hi_; }
  std::size_t size() const noexcept { return std::size_t(n_[0]) * n_[1] * n_[2]; }
  double volume() const noexcept { return h_[0] * h_[1] * h_[2]; }  ///< full cell volume
  std::size_t index(int i, int j, int k = 0) const noexcept {
    return (std::size_t(k) * n_[1] + j) * n_[0] + i;
  }
  std::array<int, 3> ijk(std::size_t c) const noexcept {
    const int i = int(c % n_[0]);
    const std::size_t r = c / n_[0];
    return {i, int(r % n_[1]), int(r / n_[1])};
  }
  Vec3 center(std::size_t c) const noexcept {
    const auto q = ijk(c);
    Vec3 x;
    for (int a = 0; a < 3; ++a) x[a] = lo_[a] + (q[a] + 0.5) * h_[a];
    return x;
  }
  /// Inside the mesh along its D axes (for D = 2 the z position does not matter).
  bool contains(const Vec3& x) const noexcept {
    for (int a = 0; a < D; ++a)
      if (!(x[a] >= lo_[a] && x[a] <= hi_[a])) return false;
    return true;
  }
  /// Cell indices of x, clamped to the mesh.
  std::array<int, 3> cell_of(const Vec3& x) const noexcept {
    std::array<int, 3> q{0, 0, 0};
    for (int a = 0; a < D; ++a)
      q[a] = std::clamp(static_cast<int>(std::floor((x[a] - lo_[a]) / h_[a])), 0, n_[a] - 1);
    return q;
  }

  // ---- faces: faces(a) normal to axis a; face (i, j, k) along a is the lower face of cell
  // (i, j, k), with the index along a running to n(a) (the upper face of the last cell) ----
  std::size_t faces(int a) const noexcept {
    std::size_t s = 1;
    for (int b = 0; b < 3; ++b) s *= std::size_t(n_[b] + (b == a ? 1 : 0));
    return s;
  }
  std::size_t face(int a, int i, int j, int k = 0) const noexcept {
    const int nx = n_[0] + (a == 0), ny = n_[1] + (a == 1);
    return (std::size_t(k) * ny + j) * nx + i;
  }
  std::array<int, 3> face_ijk(int a, std::size_t f) const noexcept {
    const int nx = n_[0] + (a == 0), ny = n_[1] + (a == 1);
    const int i = int(f % nx);
    const std::size_t r = f / nx;
    return {i, int(r % ny), int(r / ny)};
  }
  double face_area(int a) const noexcept { return volume() / h_[a]; }  ///< full face area

  // ---- cut cells ----
  double min_open = 0.1;  ///< cells with less open volume than this fraction are masked
  double open(std::size_t c) const noexcept { return open_[c]; }
  double face_open(int a, std::size_t f) const noexcept { return face_open_[a][f]; }
  bool masked(std::size_t c) const noexcept { return open_[c] == 0.0; }
  const std::vector<double>& open_fractions() const noexcept { return open_; }
  std::size_t masked_count() const noexcept { return std::size_t(std::count(open_.begin(), open_.end(), 0.0)); }

  /// Cut the mesh by the fluid region: inside(Vec3) is true where gas may be. Open fractions by
  /// sampling `samples` points per cell side (samples^D per cell, samples^(D-1) per face).
  template <class Inside>
  void cut(Inside&& inside, int samples = 8) {
    require("grid.cut samples", samples, Range::closed(1, 256));
    require("grid.min_open", min_open, Range::closed(0.0, 1.0));
    const double zmid = 0.5 * (lo_[2] + hi_[2]);
    for (std::size_t c = 0; c < size(); ++c) {
      const auto q = ijk(c);
      int hit = 0, all = 0;
      const int sz = D == 3 ? samples : 1;
      for (int s2 = 0; s2 < sz; ++s2)
        for (int s1 = 0; s1 < samples; ++s1)
          for (int s0 = 0; s0 < samples; ++s0) {
            const Vec3 x{lo_[0] + (q[0] + (s0 + 0.5) / samples) * h_[0], lo_[1] + (q[1] + (s1 + 0.5) / samples) * h_[1],
                         D == 3 ? lo_[2] + (q[2] + (s2 + 0.5) / samples) * h_[2] : zmid};
            hit += inside(x) ? 1 : 0;
            ++all;
          }
      open_[c] = double(hit) / all;
      if (open_[c] < min_open) open_[c] = 0.0;
    }
    for (int a = 0; a < D; ++a) {
      const int b = (a + 1) % D, e = (a + 2) % 3;  // the face's in-plane axes (e unused in 2-D)
      for (std::size_t f = 0; f < faces(a); ++f) {
        const auto q = face_ijk(a, f);
        // a face is open only between two unmasked cells (the mesh boundary is closed here;
        // inlets and outlets open their own faces)
        std::array<int, 3> lo_c = q, hi_c = q;
        lo_c[a] -= 1;
        const bool lo_ok = lo_c[a] >= 0 && !masked(index(lo_c[0], lo_c[1], lo_c[2]));
        const bool hi_ok = hi_c[a] < n_[a] && !masked(index(hi_c[0], hi_c[1], hi_c[2]));
        const bool boundary = lo_c[a] < 0 || hi_c[a] >= n_[a];
        if (!((lo_ok && hi_ok) || (boundary && (lo_ok || hi_ok)))) { face_open_[a][f] = 0.0; continue; }
        int hit = 0, all = 0;
        const int se = D == 3 ? samples : 1;
        for (int t2 = 0; t2 < se; ++t2)
          for (int t1 = 0; t1 < samples; ++t1) {
            Vec3 x;
            x[a] = lo_[a] + q[a] * h_[a];
            x[b] = lo_[b] + (q[b] + (t1 + 0.5) / samples) * h_[b];
            if (D == 3) x[e] = lo_[e] + (q[e] + (t2 + 0.5) / samples) * h_[e];
            else x[2] = zmid;
            hit += inside(x) ? 1 : 0;
            ++all;
          }
        face_open_[a][f] = double(hit) / all;
      }
    }
  }

 private:
  Vec3 lo_{}, hi_{1, 1, 1};
  std::array<int, 3> n_{1, 1, 1};
  std::array<double, 3> h_{1, 1, 1};
  std::vector<double> open_;
  std::array<std::vector<double>, D> face_open_;
};

/// Grid policies are the Cartesian meshes (or anything with the same interface).
template <class G>
concept Grid = requires(const G& g, const Vec3& x, std::size_t c) {
  { G::dim } -> std::convertible_to<int>;
  { g.size() } -> std::convertible_to<std::size_t>;
  { g.volume() } -> std::convertible_to<double>;
  { g.open(c) } -> std::convertible_to<double>;
  { g.cell_of(x) };
  { g.contains(x) } -> std::convertible_to<bool>;
};

}  // namespace burden::fluid
