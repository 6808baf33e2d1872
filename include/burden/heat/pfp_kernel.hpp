// SPDX-License-Identifier: MIT
// burden: particle-fluid-particle conduction, eq. 3.19, the kernel (Cheng, Yu & Zulli, Chem. Eng. Sci. 54
// (1999) 4199; Zhou, Yu & Zulli, AIChE J. 55 (2009) 868). SI units.
//
// Heat flows between two near or touching spheres along paths parallel to the line of centres,
// through solid, the fluid lens between them, and solid. At distance r from the axis
//   Q_ij = (T_j - T_i) int_{r_sij}^{r_sf} 2 pi r dr / [ (sqrt(R^2 - r^2) - r (R+H)/r_ij)(1/k_i + 1/k_j)
//                                                    + 2 ((R+H) - sqrt(R^2 - r^2))/k_f ],
//   r_sf = R r_ij / sqrt(r_ij^2 + (R+H)^2),  r_ij = 0.560 R (1 - eps)^(-2/3),
// r_sij = 0 for H >= 0 and r_c for H < 0, neglected (G = 0) when 2H > R. The solid path of each
// sphere ends on the cone from its centre through the lens's rim (radius r_ij on the mid-plane);
// r_sf is where that cone meets the sphere, so the solid path vanishes at the upper limit and the
// integrand is finite on the whole interval.
//
// Choices and one correction:
// - R for unequal spheres: R = 2 R_i R_j/(R_i + R_j) (pair_radius), the equal-sphere radius with the
//   same gap near the axis, 2H + r^2 (1/(2R_i) + 1/(2R_j)), where most of the heat passes; H is half
//   the surface gap. A wall is a sphere of infinite radius: R = 2 R_i. With Hertz, r_c = sqrt(R* d)
//   and R* = R/2, so r_c = sqrt(R |H|).
// - eps is the pair's: use one value for both (e.g. the mean of the two particles' cells), so that
//   G_ij = G_ji and the pair conserves energy.
// - Overlap. For H < 0 the printed fluid path 2((R+H) - sqrt(R^2 - r^2)) is negative where the
//   undeformed spheres interpenetrate, r < r_g = sqrt(R^2 - (R+H)^2), and the Hertz r_c = sqrt(R|H|)
//   is smaller than r_g (by about sqrt 2). The denominator then changes sign, a pole inside the
//   interval, once |H| exceeds about R k_f (1/k_i + 1/k_j) (|H|/R > 4e-4 for k_p = 100, k_f =
//   0.02). Here the fluid path is clamped at 0: on r_c < r < r_g the path is solid only. That is
//   the printed formula wherever its fluid path is >= 0, continuous at H = 0, and an upper bound in
//   the annulus (the deformed surfaces leave a thin gap there). For realistic overlaps the annulus
//   adds little: about pi |H| (1/k_i + 1/k_j)^(-1) against the static 4 r_c (1/k_i + 1/k_j)^(-1).
// - Deep overlap. Even clamped, G grows without bound as r_g approaches r_sf (both paths vanish
//   there), at |H|/R = 0.17 for eps -> 0 (0.27 at eps = 0.25). Overlaps beyond |H| = R/10, far
//   outside a DEM's range, are evaluated at H = -R/10 (finite, and continuous in H).
//
// Two evaluations. With x = r/R, h = H/R, c = (1 + h) R/r_ij, lambda = k_f (1/k_i + 1/k_j),
//   G = k_f R I(h, c, lambda, r_c/R),  I = int 2 pi x dx / [lambda (s - c x) + 2 max(0, 1 + h - s)],
// s = sqrt(1 - x^2). In x = sin(theta) the integrand is 2 pi sin cos / (alpha + beta cos + gamma sin)
// (fluid part: alpha = 2(1 + h), beta = lambda - 2, gamma = -lambda c; solid-only annulus: alpha = 0),
// whose integral is elementary (a log, an atan or atanh, no table):
// - pfp_quadrature: adaptive Gauss-Kronrod (7-15 points) in theta to 1e-10 relative, the reference.
//   theta removes sqrt(1 - x^2)'s singular derivative at x = 1 (r_sf -> R as eps -> 1); the interval
//   is split at r_g, where the clamp puts a kink; the sharp peak near the axis for small H and
//   conductive particles (width about sqrt(lambda + 2h) in theta) is found by bisection.
// - pfp_closed_form: that closed form, within 1e-14 of the quadrature over the model's range
//   (tests/heat/pfp.cpp) and about 7 times faster (bench/heat.cpp: 0.12 against 0.8 us). Where
//   its terms would cancel (the denominator nearly constant, sqrt(beta^2 + gamma^2) < alpha/4) a
//   10-point Gauss-Legendre rule is exact to 1e-14 instead;
//   particles that conduct worse than the gas (lambda > 2: harmonic mean of k_i, k_j below k_f),
//   outside the model, get the quadrature.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace burden::heat {

/// What eq. 3.19 needs of one pair.
struct PfpInput {
  double R;               ///< the pair's radius, m: 2 R_i R_j/(R_i + R_j) (pair_radius)
  double gap_half;        ///< H, half the surface gap, m: (|x_i - x_j| - R_i - R_j)/2; < 0 overlapping
  double contact_radius;  ///< r_c, m, the lower limit when H < 0 (Hertz: sqrt(R* overlap))
  double eps;             ///< the pair's local porosity, [0, 1]
  double k_i, k_j, k_f;   ///< particle and fluid conductivities, W/(m K)
};

/// The pair radius of eq. 3.19 for unequal spheres: 2 R_i R_j/(R_i + R_j); 2 R_i for a wall (R_j = inf).
inline double pair_radius(double R_i, double R_j) noexcept {
  if (std::isinf(R_j)) return 2.0 * R_i;
  if (std::isinf(R_i)) return 2.0 * R_j;
  return 2.0 * R_i * R_j / (R_i + R_j);
}

namespace detail::pfp {

/// The deepest overlap evaluated, H/R (see the header comment).
inline constexpr double h_min = -0.1;

/// The dimensionless pair: h = H/R, c = (1 + h) R/r_ij, lambda = k_f (1/k_i + 1/k_j), xc = r_c/R.
struct Scaled {
  double h, c, lambda, xc;
};
inline Scaled scale(const PfpInput& in) noexcept {
  const double h = std::max(in.gap_half / in.R, h_min);
  const double one_minus = std::clamp(1.0 - in.eps, 0.0, 1.0);
  const double rij_inv = std::cbrt(one_minus * one_minus) / 0.560;  // R / r_ij, 0 at eps = 1
  return {h, (1.0 + h) * rij_inv, in.k_f * (1.0 / in.k_i + 1.0 / in.k_j), in.contact_radius / in.R};
}

/// 1 + h - cos(theta) without cancellation: h + 2 sin^2(theta/2) = h + x^2/(1 + s).
inline double fluid_path(double h, double x, double s) noexcept { return h + x * x / (1.0 + s); }

/// The integrand in theta, fluid path clamped at 0.
inline double integrand(const Scaled& p, double theta) noexcept {
  const double x = std::sin(theta), s = std::cos(theta);
  const double gap = std::max(0.0, fluid_path(p.h, x, s));
  return 2.0 * std::numbers::pi * x * s / (p.lambda * (s - p.c * x) + 2.0 * gap);
}

struct Segment {
  double a, b, value, error;
};
/// Gauss-Kronrod 7-15 on [a, b]; error = |K15 - G7|.
template <class F>
Segment gauss_kronrod(const F& f, double a, double b) noexcept {
  static constexpr double xk[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                   0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                   0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                   0.207784955007898467600689403773245, 0.0};
  static constexpr double wk[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                   0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                   0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                   0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
  static constexpr double wg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                   0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
  const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
  const double fm = f(mid);
  double k = wk[7] * fm, g = wg[3] * fm;
  for (int j = 0; j < 7; ++j) {
    const double pair = f(mid - half * xk[j]) + f(mid + half * xk[j]);
    k += wk[j] * pair;
    if (j % 2 == 1) g += wg[j / 2] * pair;
  }
  return {a, b, k * half, std::abs((k - g) * half)};
}

/// Globally adaptive: bisect the segment with the largest error until the summed error is below
/// rel_tol of the total. A fixed pool (no allocation); 1000 segments is far more than any pair needs.
template <class F>
double integrate(const F& f, const double* breaks, int n_breaks, double rel_tol) noexcept {
  constexpr int pool = 1000;
  Segment seg[pool];
  int n = 0;
  for (int i = 0; i + 1 < n_breaks; ++i)
    if (breaks[i + 1] > breaks[i]) seg[n++] = gauss_kronrod(f, breaks[i], breaks[i + 1]);
  for (;;) {
    double total = 0.0, error = 0.0;
    int worst = 0;
    for (int i = 0; i < n; ++i) {
      total += seg[i].value;
      error += seg[i].error;
      if (seg[i].error > seg[worst].error) worst = i;
    }
    if (n == 0 || error <= rel_tol * std::abs(total) || n == pool) return total;
    const Segment w = seg[worst];
    const double mid = 0.5 * (w.a + w.b);
    seg[worst] = gauss_kronrod(f, w.a, mid);
    seg[n++] = gauss_kronrod(f, mid, w.b);
  }
}

/// A limit of integration: x = sin(theta), s = cos(theta), and the denominator there.
struct Limit {
  double x, s, den;
};

/// int_{t1}^{t2} dt / (t^2 + m), t1 <= t2, t^2 + m > 0 between: stable through m = 0.
inline double inverse_quadratic(double t1, double t2, double m) noexcept {
  const double d = t2 - t1, p = t1 * t2 + m;
  if (m > 0.0) {
    const double r = std::sqrt(m);
    return std::atan2(r * d, p) / r;
  }
  if (m < 0.0) {
    const double r = std::sqrt(-m);
    return std::atanh(r * d / p) / r;
  }
  return d / p;
}

/// 10-point Gauss-Legendre of the fluid integrand on [theta(a), theta(b)], for a nearly constant
/// denominator (poles at least acosh(4) from the real axis: exact to 1e-14).
inline double fluid_gauss_legendre(const Scaled& p, const Limit& a, const Limit& b) noexcept {
  static constexpr double x[5] = {0.148874338981631210884826001129720, 0.433395394129247190799265943165784,
                                  0.679409568299024406234327365114874, 0.865063366688984510732096688423493,
                                  0.973906528517171720077964012084452};
  static constexpr double w[5] = {0.295524224714752870173892994651338, 0.269266719309996355091226921569469,
                                  0.219086362515982043995534934228163, 0.149451349150580593145776339657697,
                                  0.066671344308688137593568809100113};
  const double ta = std::atan2(a.x, a.s), tb = std::atan2(b.x, b.s);
  const double mid = 0.5 * (ta + tb), half = 0.5 * (tb - ta);
  double sum = 0.0;
  for (int k = 0; k < 5; ++k) sum += w[k] * (integrand(p, mid - half * x[k]) + integrand(p, mid + half * x[k]));
  return sum * half;
}

/// 2 pi int sin cos / (alpha + beta cos + gamma sin) dtheta between a and b, closed form, alpha > 0;
/// delta = alpha^2 - beta^2 - gamma^2, passed in a cancellation-free form. With
/// beta cos + gamma sin = -rho cos(psi), psi = theta - theta0, the integrand splits into
/// sin(2 psi) and cos(2 psi) over alpha - rho cos(psi), each elementary (t = tan(psi/2)).
inline double fluid_closed(const Scaled& p, const Limit& a, const Limit& b) noexcept {
  const double alpha = 2.0 * (1.0 + p.h), beta = p.lambda - 2.0, gamma = -p.lambda * p.c;
  const double rho = std::sqrt(beta * beta + gamma * gamma);
  if (rho < 0.25 * alpha) return fluid_gauss_legendre(p, a, b);  // the closed form would cancel
  const double delta = 4.0 * p.h * (2.0 + p.h) + p.lambda * (4.0 - p.lambda * (1.0 + p.c * p.c));
  const double c0 = -beta / rho, s0 = -gamma / rho;  // cos, sin of theta0, in [0, pi/2] for lambda <= 2
  const double sp1 = a.x * c0 - a.s * s0, cp1 = a.s * c0 + a.x * s0;  // sin, cos of psi
  const double sp2 = b.x * c0 - b.s * s0, cp2 = b.s * c0 + b.x * s0;
  const double r2 = rho * rho;
  // int sin(2 psi)/(alpha - rho cos psi) = 2 cos(psi)/rho + 2 alpha/rho^2 ln(alpha - rho cos psi)
  const double d_sin2 = 2.0 * (cp2 - cp1) / rho + 2.0 * alpha / r2 * std::log(b.den / a.den);
  // int cos(2 psi)/(...) = -2 sin(psi)/rho - 2 alpha psi/rho^2 + (2 alpha^2/rho^2 - 1) K,
  // K = int dpsi/(alpha - rho cos psi) = 2/(alpha + rho) int dt/(t^2 + delta/(alpha + rho)^2)
  const double d_theta = std::atan2(b.x * a.s - b.s * a.x, a.s * b.s + a.x * b.x);
  const double t1 = sp1 / (1.0 + cp1), t2 = sp2 / (1.0 + cp2);
  const double ar = alpha + rho;
  const double d_k = 2.0 / ar * inverse_quadratic(t1, t2, delta / (ar * ar));
  const double d_cos2 = -2.0 * (sp2 - sp1) / rho - 2.0 * alpha * d_theta / r2 + (2.0 * alpha * alpha / r2 - 1.0) * d_k;
  // sin(theta) cos(theta) = (sin(2 psi) cos(2 theta0) + cos(2 psi) sin(2 theta0)) / 2
  return std::numbers::pi * ((c0 * c0 - s0 * s0) * d_sin2 + 2.0 * c0 * s0 * d_cos2);
}

/// The solid-only annulus (fluid path clamped at 0): 2 pi/lambda int sin cos/(cos - c sin) dtheta.
/// With cos - c sin = w cos(chi), chi = theta + atan(c), w = sqrt(1 + c^2):
/// (pi/(lambda w)) [cos(2 phi) (-2 cos chi) - sin(2 phi) (2 sin chi - atanh(sin chi))] between limits.
inline double solid_closed(const Scaled& p, double x1, double s1, double x2, double s2) noexcept {
  const double w2 = 1.0 + p.c * p.c, w = std::sqrt(w2);
  const double sc1 = (x1 + p.c * s1) / w, cc1 = (s1 - p.c * x1) / w;  // sin, cos of chi
  const double sc2 = (x2 + p.c * s2) / w, cc2 = (s2 - p.c * x2) / w;
  const double d_atanh = std::atanh((sc2 - sc1) / (1.0 - sc1 * sc2));
  const double cos2 = (1.0 - p.c * p.c) / w2, sin2 = 2.0 * p.c / w2;
  return std::numbers::pi / (p.lambda * w) * (-2.0 * cos2 * (cc2 - cc1) - sin2 * (2.0 * (sc2 - sc1) - d_atanh));
}

/// x_sf = r_sf/R: where the cone meets the sphere, 1/sqrt(1 + c^2).
inline double upper_x(const Scaled& p) noexcept { return 1.0 / std::sqrt(1.0 + p.c * p.c); }
/// x_g = r_g/R, where the undeformed spheres' surfaces cross (h < 0).
inline double crossing_x(double h) noexcept { return std::sqrt(std::max(0.0, -h * (2.0 + h))); }

}  // namespace detail::pfp

/// G of eq. 3.19 (W/K) by adaptive quadrature to rel_tol (the reference; about 2 us a pair).
/// 0 when 2H > R or the interval is empty (r_c >= r_sf).
inline double pfp_quadrature(const PfpInput& in, double rel_tol = 1e-10) noexcept {
  using namespace detail::pfp;
  if (!(2.0 * in.gap_half <= in.R)) return 0.0;
  const Scaled p = scale(in);
  const double theta_sf = std::atan2(1.0, p.c);
  const double theta_lo = p.h >= 0.0 ? 0.0 : std::asin(std::clamp(p.xc, 0.0, 1.0));
  if (!(theta_lo < theta_sf)) return 0.0;
  double breaks[3];
  int n = 0;
  breaks[n++] = theta_lo;
  if (p.h < 0.0) {
    const double theta_g = std::atan2(crossing_x(p.h), 1.0 + p.h);
    if (theta_g > theta_lo && theta_g < theta_sf) breaks[n++] = theta_g;
  }
  breaks[n++] = theta_sf;
  const double I = integrate([&](double t) { return integrand(p, t); }, breaks, n, rel_tol);
  return in.k_f * in.R * I;
}

/// G of eq. 3.19 (W/K) in closed form (see the header comment): within 1e-14 of the quadrature.
inline double pfp_closed_form(const PfpInput& in) noexcept {
  using namespace detail::pfp;
  if (!(2.0 * in.gap_half <= in.R)) return 0.0;  // neglected
  const Scaled p = scale(in);
  if (!(p.lambda <= 2.0)) return pfp_quadrature(in);  // particles conducting worse than the gas
  const double x_sf = upper_x(p), s_sf = p.c * x_sf;
  const Limit top{x_sf, s_sf, 2.0 * fluid_path(p.h, x_sf, s_sf)};  // no solid path at r_sf
  auto fluid_limit = [&](double x, double s) {
    return Limit{x, s, 2.0 * std::max(0.0, fluid_path(p.h, x, s)) + p.lambda * (s - p.c * x)};
  };
  double I = 0.0;
  if (p.h >= 0.0) {
    I = fluid_closed(p, fluid_limit(0.0, 1.0), top);
  } else {
    const double x_c = std::clamp(p.xc, 0.0, 1.0);
    if (!(x_c < x_sf)) return 0.0;
    const double s_c = std::sqrt((1.0 - x_c) * (1.0 + x_c));
    const double x_g = crossing_x(p.h);
    if (x_c >= x_g) {
      I = fluid_closed(p, fluid_limit(x_c, s_c), top);
    } else {  // x_g < x_sf for h >= h_min at every eps
      const double s_g = 1.0 + p.h;
      I = solid_closed(p, x_c, s_c, x_g, s_g) + fluid_closed(p, fluid_limit(x_g, s_g), top);
    }
  }
  return in.k_f * in.R * I;
}
}  // namespace burden::heat
