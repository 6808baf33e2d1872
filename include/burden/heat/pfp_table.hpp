// SPDX-License-Identifier: MIT
// burden: particle-fluid-particle conduction (eq. 3.19, heat/pfp.hpp) from a precomputed table.
// SI units: R and H in m, k_f in W/(m K), G in W/K; h, eps, lambda and I dimensionless.
//
// G = k_f R I(h, c, lambda, x_c) (pfp.hpp). In the engine r_c is the Hertz radius, x_c = sqrt(-h)
// for h < 0 (unused for h >= 0), and c = (1 + h)(1 - eps)^(2/3)/0.560, so for one material pair
// and one gas (lambda = k_f (1/k_i + 1/k_j) fixed) I depends on (h, eps) alone, h in [-0.1, 0.5]
// (h = H/R clamped at detail::pfp::h_min below; G = 0 for 2H > R, exactly as the closed form
// decides it) and eps in [0, 1]. PfpTable(lambda) tabulates that I with the closed form
// (pfp_closed_form, the one copy of the physics) and interpolates it.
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
//   has a (1 - eps)^(2/3) cusp at eps = 1).
// - Bicubic Hermite in (u or v, q): each node stores I, dI/du, dI/dq, d2I/dudq (in cell units),
//   the derivatives by 7-point (6th-order) finite differences of the nodal values, so the build
//   costs one closed-form evaluation per node (9490 nodes, about 1.2 ms). 4 doubles a node, 304 kB
//   in all: in L2. A lookup reads two 64-byte runs (the cell's two nodes on each q row).
// - The log and the cube root of a lookup are inline (detail::pfp_table::Elementary), not libm's:
//   std::cbrt alone costs 10 ns here. The lookup has no branch on h's sign or eps.
// Error against the closed form: at most 3.9e-7 relative measured over h in [-0.1, 0.5], eps in
// [0, 1], lambda in [1e-4, 2] (worst at lambda = 1e-4, h = -0.098, eps = 0.011; tests/heat/
// pfp_table.cpp holds it to 5e-7). Below lambda = 1e-4 it grows (1.8e-6 at 1e-5, 6e-6 at 1e-6).
// Cost: about 20 ns a pair against the closed form's 85-90 ns on the development machine
// (bench/heat.cpp, docs/model.md): 4 to 4.5 times faster, of which the bicubic's 16 loads and
// 40 flops are 12-14 ns. lambda in (0, 2] is accepted; lambda > 2 (particles conducting worse than
// the gas, where the closed form falls back to quadrature) is refused: use the closed form.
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
#include <numbers>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"  // BURDEN_INLINE
#include "pfp_kernel.hpp"

namespace burden::heat {

namespace detail::pfp_table {

/// Two elementary functions the lookup needs, inline, branch-free and division-free (libm's
/// std::cbrt costs 10 ns here, std::log 3-8 ns). Both reduce the argument by its exponent and a
/// small table; the table's coordinates use these same functions when it is built, so nodes and
/// lookups agree exactly.
class Elementary {
 public:
  Elementary() noexcept {
    for (int k = 0; k < 256; ++k) {
      log_inv_c_[k] = 1.0 / (1.0 + (k + 0.5) / 256.0);
      log_c_[k] = -std::log(log_inv_c_[k]);
    }
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 16; ++k) {
        const double c = std::ldexp(1.0 + (k + 0.5) / 16.0, j);
        cbrt_inv_c_[16 * j + k] = std::ldexp(1.0, j) / c;  // 2^j m / c - 1 = r
        cbrt_c_[16 * j + k] = std::cbrt(c);
      }
  }

  /// ln x, finite x >= 1: x = m 2^e, m/c_k - 1 = r with c_k the centre of m's 1/256 (|r| < 1/512),
  /// ln(1 + r) by 4 terms of its series (error r^5/5 < 6e-15).
  double log(double x) const noexcept {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
    const int e = static_cast<int>(bits >> 52) - 1023;
    const int k = static_cast<int>((bits >> 44) & 255);
    const double m = std::bit_cast<double>((bits & mantissa) | one);
    const double r = std::fma(m, log_inv_c_[k], -1.0), r2 = r * r;
    const double p = (r - 0.5 * r2) + r2 * r * (1.0 / 3.0 - 0.25 * r);
    return e * std::numbers::ln2 + log_c_[k] + p;
  }

  /// (w^2)^(1/3) = (1 - eps)^(2/3), w in [1e-30, 1]: a = w^2 = m 2^E, E = 3k + j, so
  /// a^(1/3) = 2^k (2^j m)^(1/3); 2^j m/c - 1 = r with c the centre of its 1/16 (|r| < 1/32), and
  /// (1 + r)^(1/3) by 7 terms of its series (error 5e-13).
  double two_thirds_power(double w) const noexcept {
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(w * w);
    const int E = static_cast<int>(bits >> 52) - 1023 + 300;  // >= 100: floor division is plain
    const int k = E / 3, j = E - 3 * k;
    const int idx = 16 * j + static_cast<int>((bits >> 48) & 15);
    const double m = std::bit_cast<double>((bits & mantissa) | one);
    const double r = std::fma(m, cbrt_inv_c_[idx], -1.0), r2 = r * r, r4 = r2 * r2;
    const double p = (1.0 + r * (1.0 / 3.0)) + r2 * (-1.0 / 9.0 + r * (5.0 / 81.0)) +
                     r4 * ((-10.0 / 243.0 + r * (22.0 / 729.0)) + r2 * (-154.0 / 6561.0));
    const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(k - 100 + 1023) << 52);
    return cbrt_c_[idx] * p * scale;
  }

 private:
  static constexpr std::uint64_t mantissa = 0x000fffffffffffffull, one = 0x3ff0000000000000ull;
  double log_inv_c_[256], log_c_[256];
  double cbrt_inv_c_[48], cbrt_c_[48];
};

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
    patch_[0] = {gap_log, gap_scale_, du_inv_, gap_cells - 1.0, gap_cells + 1, gap_offset()};
    patch_[1] = {overlap_log, overlap_scale_, dv_inv_, overlap_cells - 1.0, overlap_cells + 1, overlap_offset()};
  }

  double lambda() const noexcept { return lambda_; }
  /// The table's memory, bytes.
  std::size_t bytes() const noexcept { return node_.size() * sizeof(double); }

  /// I(h, eps), dimensionless: G/(k_f R). h = H/R, clamped at -0.1 below; 0 for h > 0.5 (and NaN
  /// h, as the closed form's test !(2H <= R) does); NaN for a NaN or infinite eps, finite eps
  /// clamped to [0, 1].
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
  static constexpr double gap_log = 0.1, overlap_log = 0.07;  // the log's weights in u and v
  double gap_coordinate(double h) const noexcept { return h + gap_log * fn_.log(1.0 + h * gap_scale_); }
  double overlap_coordinate(double s) const noexcept { return s + overlap_log * fn_.log(1.0 + s * overlap_scale_); }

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
    for (int j = 0; j < nq; ++j) {
      const double q = static_cast<double>(j) / eps_cells;
      const double eps = 1.0 - q * std::sqrt(q);  // (1 - eps)^(2/3) = q
      for (int i = 0; i < nu; ++i) {
        const double h = hs[i];
        f[j * nu + i] = pfp_closed_form({1.0, h, h < 0.0 ? std::sqrt(-h) : 0.0, eps, 2.0, 2.0, lambda_}) / lambda_;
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

  BURDEN_INLINE double lookup(double h, double eps) const noexcept {
    using detail::pfp_table::Hermite;
    h = std::max(h, detail::pfp::h_min);
    // No branches (random pairs would mispredict them): a NaN eps reads as eps = 1 here and is
    // passed on at the end; the patch's parameters are picked by index.
    const double w = std::min(1.0, std::max(1e-30, 1.0 - eps));  // q(1e-30) = 1e-20: eps = 1
    const double y = fn_.two_thirds_power(w) * eps_cells;
    const Patch& p = patch_[h < 0.0];  // -0.0 takes the gap patch, like the closed form
    const double lin = std::max(h, 0.0) + std::sqrt(std::max(-h, 0.0));  // h, or s = sqrt(-h)
    const double x = (lin + p.log_weight * fn_.log(1.0 + lin * p.log_scale)) * p.cells_per_unit;
    // the cell and the offset in it (floor in floating point: the int conversion is off that path)
    const double xi = std::min(p.last_cell, std::max(0.0, std::floor(x)));
    const double yj = std::min(eps_cells - 1.0, std::floor(y));
    const Hermite bu(x - xi), bq(y - yj);
    const double* a = node_.data() + p.offset + 4 * (static_cast<std::size_t>(yj) * p.row + static_cast<std::size_t>(xi));
    const double* b = a + 4 * p.row;  // the next q row
    // along q at u_i and u_{i+1}, for I and dI/du, then along u; summed in pairs (shorter chains)
    auto along_q = [&](int k) { return (bq.v0 * a[k] + bq.d0 * a[k + 2]) + (bq.v1 * b[k] + bq.d1 * b[k + 2]); };
    const double g0 = along_q(0), g0u = along_q(1), g1 = along_q(4), g1u = along_q(5);
    return (bu.v0 * g0 + bu.d0 * g0u) + (bu.v1 * g1 + bu.d1 * g1u) + (eps - eps);  // + NaN for NaN eps
  }

  double lambda_;
  detail::pfp_table::Elementary fn_;
  double gap_scale_ = 0, overlap_scale_ = 0;  // 2/lambda, 1/sqrt(lambda)
  double du_inv_ = 0, dv_inv_ = 0;            // cells per unit of u, v
  /// One patch's coordinate (lin + log_weight ln(1 + lin log_scale)) and nodes.
  struct Patch {
    double log_weight, log_scale, cells_per_unit, last_cell;
    std::size_t row, offset;  // nodes per q row; where its nodes start in node_
  };
  Patch patch_[2]{};  // gap (h >= 0), overlap
  std::vector<double> node_;                  // per patch, q rows of nodes {I, I_u, I_q, I_uq}
};

}  // namespace burden::heat
