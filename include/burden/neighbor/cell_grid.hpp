// SPDX-License-Identifier: MIT
// burden: linked cells. Bins particle centres into a uniform grid over the domain box, so that
// candidate pairs are found among the 27 (or fewer) cells around each particle. SI units (m).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../boundary/box.hpp"
#include "../core/vec3.hpp"

namespace burden {

class CellGrid {
 public:
  /// Bin the positions; cells are at least min_cell wide, and never more than about
  /// 2 per particle (a huge, sparse box must not allocate a huge grid).
  void build(const Box& box, const std::vector<Vec3>& x, double min_cell) {
    box_ = box;
    const double n_max = std::max<double>(64.0, 2.0 * static_cast<double>(x.size()));
    double cell = min_cell;
    for (;;) {
      double total = 1;
      for (int k = 0; k < 3; ++k) {
        // clamped before the cast: a huge box over a tiny cell must not overflow int
        n_[k] = static_cast<int>(std::clamp(std::floor(box.length(k) / cell), 1.0, 1.0e9));
        total *= n_[k];
      }
      if (total <= n_max) break;
      cell *= 1.26;  // about doubles the cell volume
    }
    for (int k = 0; k < 3; ++k) inv_size_[k] = n_[k] / box.length(k);
    // Number cells with the axis of fewest cells running fastest: sorting particles in cell order
    // then keeps every neighbour within a few slabs of cells in memory (the slot's 3-4 cells of
    // depth fastest, then its width, then its height), not a whole x-y layer away.
    order_ = {0, 1, 2};
    std::sort(order_.begin(), order_.end(), [this](int a, int b) { return n_[a] > n_[b]; });
    const std::size_t ncell = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
    start_.assign(ncell + 1, 0);
    cell_of_.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      cell_of_[i] = index(coord(x[i]));
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    items_.resize(x.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < x.size(); ++i) items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    // neighbour offsets per axis: deduplicated where a periodic axis has fewer than 3 cells
    for (int k = 0; k < 3; ++k) {
      offsets_[k].clear();
      for (int o = -1; o <= 1; ++o) {
        if (box.periodic[k] && n_[k] < 3 && o != 0 && (n_[k] == 1 || o == -1)) continue;
        offsets_[k].push_back(o);
      }
    }
  }

  std::array<int, 3> coord(const Vec3& p) const noexcept {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const double s = (p[k] - box_.lo[k]) * inv_size_[k];
      int ck = std::isfinite(s) ? static_cast<int>(std::floor(std::clamp(s, -1.0, n_[k] + 1.0))) : 0;
      if (box_.periodic[k]) ck = ((ck % n_[k]) + n_[k]) % n_[k];
      c[k] = std::clamp(ck, 0, n_[k] - 1);
    }
    return c;
  }
  std::uint32_t index(const std::array<int, 3>& c) const noexcept {
    return static_cast<std::uint32_t>((c[order_[0]] * n_[order_[1]] + c[order_[1]]) * n_[order_[2]] + c[order_[2]]);
  }

  /// Call fn(j) for every particle j in the cells around cell coordinate c.
  template <class Fn>
  void for_each_near(const std::array<int, 3>& c, Fn&& fn) const {
    for (int oz : offsets_[2]) {
      int cz = c[2] + oz;
      if (!wrap_or_skip(cz, 2)) continue;
      for (int oy : offsets_[1]) {
        int cy = c[1] + oy;
        if (!wrap_or_skip(cy, 1)) continue;
        for (int ox : offsets_[0]) {
          int cx = c[0] + ox;
          if (!wrap_or_skip(cx, 0)) continue;
          const std::uint32_t cell = index({cx, cy, cz});
          for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) fn(items_[k]);
        }
      }
    }
  }

  /// Particle indices in cell order (used to sort particles for locality).
  const std::vector<std::uint32_t>& cell_order() const { return items_; }
  const std::vector<std::uint32_t>& cell_of() const { return cell_of_; }
  std::array<int, 3> dims() const { return n_; }

 private:
  bool wrap_or_skip(int& c, int k) const noexcept {
    if (c >= 0 && c < n_[k]) return true;
    if (!box_.periodic[k]) return false;
    c = (c + n_[k]) % n_[k];
    return true;
  }
  Box box_;
  std::array<int, 3> n_{1, 1, 1};
  std::array<int, 3> order_{2, 1, 0};  ///< axes from slowest to fastest in the cell numbering
  std::array<double, 3> inv_size_{1, 1, 1};
  std::array<std::vector<int>, 3> offsets_;
  std::vector<std::uint32_t> start_, items_, cell_of_;
};

}  // namespace burden
