// SPDX-License-Identifier: MIT
// burden: spatial decomposition of the domain into slabs along one axis (y, the shaft height, by
// default), one slab per rank, and the balancer that moves the cuts between them (the idea of
// LAMMPS's `balance shift`: cuts move, the topology stays). Pure functions, no communication:
// the driver sums the histogram over the ranks and every rank computes the same cuts. SI units (m).
#pragma once
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../boundary/box.hpp"
#include "../core/error.hpp"

namespace burden::parallel {

/// Slabs [cut[r], cut[r+1]) along `axis`, rank r owning slab r. Along a bounded axis the first and
/// last slabs also own whatever lies beyond the box (walls keep particles in; a leaker stays owned).
struct Slabs {
  int axis = 1;
  std::vector<double> cut;  ///< size ranks + 1, increasing, cut.front() = box.lo, cut.back() = box.hi

  /// Equal slabs over the box.
  static Slabs uniform(const Box& box, int ranks, int axis = 1) {
    require("ranks", ranks, Range::closed(1, 1 << 20));
    require("decomposition axis", axis, Range::closed(0, 2));
    Slabs s;
    s.axis = axis;
    const double lo = box.lo[axis], L = box.length(axis);
    for (int r = 0; r <= ranks; ++r) s.cut.push_back(r == ranks ? box.hi[axis] : lo + L * r / ranks);
    return s;
  }

  int ranks() const noexcept { return static_cast<int>(cut.size()) - 1; }
  double lo(int r) const noexcept { return cut[static_cast<std::size_t>(r)]; }
  double hi(int r) const noexcept { return cut[static_cast<std::size_t>(r) + 1]; }
  double width(int r) const noexcept { return hi(r) - lo(r); }
  double min_width() const noexcept {
    double w = INFINITY;
    for (int r = 0; r < ranks(); ++r) w = std::min(w, width(r));
    return w;
  }

  /// The rank owning coordinate c along the axis (c already wrapped along a periodic axis).
  int owner(double c) const noexcept {
    const auto it = std::upper_bound(cut.begin() + 1, cut.end() - 1, c);
    return static_cast<int>(it - (cut.begin() + 1));
  }

  /// Throws ParameterError unless the cuts increase, span the box, and every slab is at least
  /// `min_width` thick (the ghost depth: ghosts must come from the adjacent slabs only).
  void validate(const Box& box, double min_w) const {
    require("decomposition axis", axis, Range::closed(0, 2));
    require("slab count", ranks(), Range::closed(1, 1 << 20));
    if (cut.front() != box.lo[axis] || cut.back() != box.hi[axis])
      throw ParameterError("slab cuts", "parameter 'slab cuts' must start at box.lo and end at box.hi along the axis");
    if (ranks() > 1)
      for (int r = 0; r < ranks(); ++r)
        require("slab[" + std::to_string(r) + "] width", width(r), Range::closed(min_w, INFINITY),
                "m (at least the ghost depth, the largest diameter plus the skin)");
  }
};

/// max / mean of per-rank counts (1 is perfect balance), the figure LAMMPS reports.
inline double imbalance(const std::vector<double>& counts) {
  if (counts.empty()) return 1.0;
  double mx = 0, s = 0;
  for (double c : counts) { mx = std::max(mx, c); s += c; }
  return s > 0 ? mx * static_cast<double>(counts.size()) / s : 1.0;
}

/// Per-slab counts from a histogram of equal bins over [cut.front(), cut.back()] (a bin split by
/// a cut counts in proportion to its parts: a uniform density within a bin).
inline std::vector<double> slab_counts(const Slabs& s, const std::vector<double>& hist) {
  std::vector<double> c(static_cast<std::size_t>(s.ranks()), 0.0);
  const double lo = s.cut.front(), bw = (s.cut.back() - lo) / static_cast<double>(hist.size());
  for (std::size_t b = 0; b < hist.size(); ++b) {
    const double a0 = lo + bw * static_cast<double>(b), a1 = a0 + bw;
    for (int r = 0; r < s.ranks(); ++r) {
      const double ov = std::min(a1, s.hi(r)) - std::max(a0, s.lo(r));
      if (ov > 0) c[static_cast<std::size_t>(r)] += hist[b] * ov / bw;
    }
  }
  return c;
}

/// Move the interior cuts so that each slab holds about total/ranks of the histogram's count:
/// each cut goes to where the cumulative count (linear within a bin) reaches its share, then the
/// cuts are pushed apart to keep every slab at least `min_width` thick. `hist` has equal bins over
/// [cut.front(), cut.back()]. Returns the new slabs; the outer cuts never move.
inline Slabs balance_shift(const Slabs& s, const std::vector<double>& hist, double min_width) {
  require("balance histogram bins", static_cast<double>(hist.size()), Range::closed(1, 1e9));
  require("balance min_width", min_width, Range::non_negative(), "m");
  const int n = s.ranks();
  const double lo = s.cut.front(), hi = s.cut.back();
  require("balance min_width", min_width * n, Range::closed(0, hi - lo), "m (ranks x min_width must fit the box)");
  Slabs out = s;
  double total = 0;
  for (double h : hist) {
    require("balance histogram count", h, Range::non_negative());
    total += h;
  }
  if (n == 1 || total <= 0) return out;
  const double bw = (hi - lo) / static_cast<double>(hist.size());
  std::size_t b = 0;
  double below = 0;  // count in bins [0, b)
  for (int k = 1; k < n; ++k) {
    const double target = total * k / n;
    while (b < hist.size() && below + hist[b] < target) below += hist[b++];
    double c = hi;
    if (b < hist.size()) c = lo + bw * (static_cast<double>(b) + (hist[b] > 0 ? (target - below) / hist[b] : 0.0));
    out.cut[static_cast<std::size_t>(k)] = c;
  }
  for (int k = 1; k < n; ++k)  // thick enough from below ...
    out.cut[k] = std::max(out.cut[k], out.cut[k - 1] + min_width);
  for (int k = n - 1; k >= 1; --k)  // ... and from above (fits: n x min_width <= hi - lo)
    out.cut[k] = std::min(out.cut[k], out.cut[k + 1] - min_width);
  return out;
}

}  // namespace burden::parallel
