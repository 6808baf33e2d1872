// SPDX-License-Identifier: MIT
// burden: particle-fluid-particle conduction (eq. 3.19, heat/pfp.hpp) from a precomputed table.
// SI units: R and H in m, k_f in W/(m K), G in W/K; h, eps, lambda and I dimensionless.
//
// G = k_f R I(h, c, lambda, x_c) (pfp.hpp). In the engine r_c is the Hertz radius, x_c = sqrt(-h)
// for h < 0 (unused for h >= 0), and c = (1 + h)(1 - eps)^(2/3)/0.560, so for one material pair
// and one gas (lambda = k_f (1/k_i + 1/k_j) fixed) I depends on (h, eps) alone, h in [-0.1, 0.5]
// (h = H/R clamped at detail::pfp::h_min below; G = 0 for 2H > R, exactly as the closed form
// decides it) and eps in [0, 1]. PfpTable(lambda) tabulates that I with the closed form
// (ParticleFluidParticle, the one copy of the physics) and interpolates it.
//
// Layout and why:
// - Two patches meeting at h = 0, where the closed form changes branch (the solid-only annulus
//   opens for h < 0). Gap, h in [0, 0.5]: u = h + 0.1 ln(1 + 2h/lambda), 64 cells. For small
//   lambda I rises like -pi ln(lambda + 2h) as h -> 0 (the peak at the axis, width
//   sqrt(lambda + 2h)); the log resolves it, the h term keeps cells small at wide gaps.
//   Overlap, h in [-0.1, 0): s = sqrt(-h) (I is smooth in s: the annulus runs from x_c = s to
//   s sqrt(2 - s^2)), v = s + 0.07 ln(1 + s/sqrt(lambda)), 80 cells: the annulus's pi s^2/lambda
//   and the fluid lens at its rim change over s ~ sqrt(lambda) near contact, and the deep-overlap
//   growth (a log pole at h = -0.17 for eps = 0) needs uniform cells in s at the far end.
// - Porosity: q = (1 - eps)^(2/3) = 0.560 c/(1 + h), 64 uniform cells. I is smooth in q (in eps it
//   has a (1 - eps)^(2/3) cusp at eps = 1). q comes from a bit-trick cube root and two Halley steps
//   (1e-14 relative; std::cbrt costs 10 ns here, as much as the rest of a lookup).
// - Bicubic Hermite in (u or v, q): each node stores I, dI/du, dI/dq, d2I/dudq (in cell units),
//   the derivatives by 7-point (6th-order) finite differences of the nodal values, so the build
//   costs one closed-form evaluation per node (9490 nodes, about 1 ms). 4 doubles a node, 304 kB
//   in all: in L2. A lookup reads two 64-byte runs (the cell's two nodes on each q row).
// Error against the closed form: at most 1e-6 relative over h in [-0.1, 0.5], eps in [0, 1],
// lambda in [1e-4, 2] (tests/heat/pfp_table.cpp; worst measured in docs/model.md). About 10 times
// faster than the closed form (bench/heat.cpp). lambda in (0, 2] is accepted; below 1e-4 the error
// is not measured. lambda > 2 (particles conducting worse than the gas, where the closed form
// falls back to quadrature) is refused: use ParticleFluidParticle for such pairs.
// Deep overlap: beyond H = -R/10 the table returns I at h = -0.1 with x_c = sqrt(0.1), like the
// closed form given that pair's r_c; the closed form given the Hertz r_c of the real, deeper
// overlap (x_c = sqrt(-H/R)) would differ there, far outside a DEM's range.
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "../core/error.hpp"
#include "pfp.hpp"

namespace burden::heat {

namespace detail::pfp_table {

/// (w^2)^(1/3) for w in [0, 1]: a bit-trick first guess (3.5 % off), then two Halley steps
/// (cubic: 3e-5, then 1e-14 relative). Below 1e-100, where w^2 would underflow, 0 (q < 1e-66).
inline double two_thirds_power(double w) noexcept {
  if (!(w > 1e-100)) return 0.0;
  const double a = w * w;
  double y = std::bit_cast<double>(std::bit_cast<std::uint64_t>(a) / 3 + 0x2a9f84fe24ecd800ull);
  for (int k = 0; k < 2; ++k) {
    const double y3 = y * y * y;
    y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
  }
  return y;
}

/// 7-point weights of the first derivative at node `at` (0..6) from nodes 0..6, unit spacing:
/// L_k'(at) of the Lagrange basis; exact for degree 6.
inline std::array<std::array<double, 7>, 7> derivative_weights() noexcept {
  std::array<std::array<double, 7>, 7> w{};
  for (int at = 0; at < 7; ++at)
    for (int k = 0; k < 7; ++k) {
      double sum = 0.0;
      for (int m = 0; m < 7; ++m) {
        if (m == k) continue;
        double prod = 1.0 / (k - m);
        for (int l = 0; l < 7; ++l)
          if (l != k && l != m) prod *= static_cast<double>(at - l) / (k - l);
        sum += prod;
      }
      w[at][k] = sum;
    }
  return w;
}

/// d/dindex of n values f[0], f[stride], ...: centred 7-point stencils, shifted inward at the ends.
inline void differentiate(const double* f, std::size_t stride, int n, double* d, std::size_t d_stride) noexcept {
  static const auto w = derivative_weights();
  for (int i = 0; i < n; ++i) {
    const int lo = std::clamp(i - 3, 0, n - 7);
    double s = 0.0;
    for (int k = 0; k < 7; ++k) s += w[i - lo][k] * f[(lo + k) * stride];
    d[i * d_stride] = s;
  }
}

/// The cubic Hermite basis on [0, 1]: value at 0, slope at 0, value at 1, slope at 1.
struct Hermite {
  double v0, d0, v1, d1;
  explicit Hermite(double t) noexcept {
    const double t2 = t * t, t3 = t2 * t;
    v1 = 3.0 * t2 - 2.0 * t3;
    v0 = 1.0 - v1;
    d0 = t3 - 2.0 * t2 + t;
    d1 = t3 - t2;
  }
};

}  // namespace detail::pfp_table

/// Eq. 3.19's conductance for one lambda = k_f (1/k_i + 1/k_j), tabulated in (h, eps).
class PfpTable {
 public:
  static constexpr int gap_cells = 64;      ///< h in [0, 0.5]
  static constexpr int overlap_cells = 80;  ///< h in [-0.1, 0)
  static constexpr int eps_cells = 64;      ///< eps in [0, 1]
  static constexpr double h_max = 0.5;      ///< G = 0 beyond 2H > R

  explicit PfpTable(double lambda) : lambda_(lambda) {
    require("pfp_table.lambda", lambda, Range::left_open(0.0, 2.0));  // k_f (1/k_i + 1/k_j)
    gap_scale_ = 2.0 / lambda;
    overlap_scale_ = 1.0 / std::sqrt(lambda);
    const double s_max = std::sqrt(-detail::pfp::h_min);
    du_inv_ = gap_cells / gap_coordinate(h_max);
    dv_inv_ = overlap_cells / overlap_coordinate(s_max);
    node_.resize(4 * static_cast<std::size_t>(gap_cells + 1 + overlap_cells + 1) * (eps_cells + 1));
    // node positions: invert the (increasing) coordinates by bisection, ends exact
    std::vector<double> h_gap(gap_cells + 1), h_overlap(overlap_cells + 1);
    for (int i = 0; i <= gap_cells; ++i)
      h_gap[i] = invert([&](double h) { return gap_coordinate(h); }, i / du_inv_, 0.0, h_max);
    h_gap[0] = 0.0;
    h_gap[gap_cells] = h_max;
    for (int i = 0; i <= overlap_cells; ++i) {
      const double s = invert([&](double x) { return overlap_coordinate(x); }, i / dv_inv_, 0.0, s_max);
      h_overlap[i] = -s * s;
    }
    h_overlap[0] = 0.0;  // the limit h -> 0-: the annulus closes, both branches give I(0)
    h_overlap[overlap_cells] = detail::pfp::h_min;
    fill(gap_offset(), h_gap);
    fill(overlap_offset(), h_overlap);
  }

  double lambda() const noexcept { return lambda_; }
  /// The table's memory, bytes.
  std::size_t bytes() const noexcept { return node_.size() * sizeof(double); }

  /// I(h, eps), dimensionless: G/(k_f R). h = H/R, clamped at -0.1 below; 0 for h > 0.5
  /// (NaN h too, as the closed form's test does); NaN for NaN eps; eps clamped to [0, 1].
  double integral(double h, double eps) const noexcept {
    if (!(h <= h_max)) return 0.0;  // neglected
    return lookup(h, eps);
  }

  /// G (W/K) of a pair of radius R (pair_radius), half gap H (< 0 overlapping, Hertz contact),
  /// porosity eps, gas conductivity k_f: k_f R I, 0 when 2H > R exactly as the closed form.
  double conductance(double R, double gap_half, double eps, double k_f) const noexcept {
    if (!(2.0 * gap_half <= R)) return 0.0;  // neglected
    return k_f * R * lookup(gap_half / R, eps);
  }

 private:
  double gap_coordinate(double h) const noexcept { return h + 0.1 * std::log(1.0 + h * gap_scale_); }
  double overlap_coordinate(double s) const noexcept { return s + 0.07 * std::log(1.0 + s * overlap_scale_); }

  static constexpr std::size_t gap_offset() noexcept { return 0; }
  static constexpr std::size_t overlap_offset() noexcept {
    return 4 * static_cast<std::size_t>(gap_cells + 1) * (eps_cells + 1);
  }

  template <class F>
  static double invert(const F& f, double target, double lo, double hi) noexcept {
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (f(mid) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  /// Nodal values by the closed form (R = 1, k_f = lambda, k_i = k_j = 2: exactly this lambda;
  /// Hertz x_c = sqrt(-h)), then the derivatives in cell units.
  void fill(std::size_t offset, const std::vector<double>& hs) {
    const int nu = static_cast<int>(hs.size()), nq = eps_cells + 1;
    const std::size_t n = static_cast<std::size_t>(nu) * nq;
    std::vector<double> f(n), fu(n), fq(n), fuq(n);
    const ParticleFluidParticle law;
    for (int j = 0; j < nq; ++j) {
      const double q = static_cast<double>(j) / eps_cells;
      const double eps = 1.0 - q * std::sqrt(q);  // (1 - eps)^(2/3) = q
      for (int i = 0; i < nu; ++i) {
        const double h = hs[i];
        f[j * nu + i] = law.conductance({1.0, h, h < 0.0 ? std::sqrt(-h) : 0.0, eps, 2.0, 2.0, lambda_}) / lambda_;
      }
    }
    using detail::pfp_table::differentiate;
    for (int j = 0; j < nq; ++j) differentiate(&f[j * nu], 1, nu, &fu[j * nu], 1);
    for (int i = 0; i < nu; ++i) differentiate(&f[i], nu, nq, &fq[i], nu);
    for (int i = 0; i < nu; ++i) differentiate(&fu[i], nu, nq, &fuq[i], nu);
    double* out = node_.data() + offset;
    for (std::size_t k = 0; k < n; ++k) {
      out[4 * k] = f[k];
      out[4 * k + 1] = fu[k];
      out[4 * k + 2] = fq[k];
      out[4 * k + 3] = fuq[k];
    }
  }

  double lookup(double h, double eps) const noexcept {
    using namespace detail::pfp_table;
    if (std::isnan(eps)) return eps;
    h = std::max(h, detail::pfp::h_min);
    const double w = std::clamp(1.0 - eps, 0.0, 1.0);
    const double y = two_thirds_power(w) * eps_cells;
    double x;
    int nu;
    const double* base;
    if (h >= 0.0) {
      x = gap_coordinate(h) * du_inv_;
      nu = gap_cells + 1;
      base = node_.data() + gap_offset();
    } else {
      x = overlap_coordinate(std::sqrt(-h)) * dv_inv_;
      nu = overlap_cells + 1;
      base = node_.data() + overlap_offset();
    }
    const int i = std::min(static_cast<int>(x), nu - 2);  // x >= 0
    const int j = std::min(static_cast<int>(y), eps_cells - 1);
    const Hermite bu(x - i), bq(y - j);
    const double* a = base + 4 * (static_cast<std::size_t>(j) * nu + i);  // row q_j: nodes i, i+1
    const double* b = a + 4 * static_cast<std::size_t>(nu);              // row q_{j+1}
    // along q at u_i and u_{i+1}, for I and dI/du, then along u
    const double g0 = bq.v0 * a[0] + bq.d0 * a[2] + bq.v1 * b[0] + bq.d1 * b[2];
    const double g0u = bq.v0 * a[1] + bq.d0 * a[3] + bq.v1 * b[1] + bq.d1 * b[3];
    const double g1 = bq.v0 * a[4] + bq.d0 * a[6] + bq.v1 * b[4] + bq.d1 * b[6];
    const double g1u = bq.v0 * a[5] + bq.d0 * a[7] + bq.v1 * b[5] + bq.d1 * b[7];
    return bu.v0 * g0 + bu.d0 * g0u + bu.v1 * g1 + bu.d1 * g1u;
  }

  double lambda_;
  double gap_scale_ = 0, overlap_scale_ = 0;  // 2/lambda, 1/sqrt(lambda)
  double du_inv_ = 0, dv_inv_ = 0;            // cells per unit of u, v
  std::vector<double> node_;                  // per patch, q rows of nodes {I, I_u, I_q, I_uq}
};

}  // namespace burden::heat
