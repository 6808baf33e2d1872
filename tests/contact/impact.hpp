// SPDX-License-Identifier: MIT
// Helpers for the two-body impact tests: a head-on or oblique impact of two spheres or of a sphere
// on a plane wall, run through the Solver until the bodies separate, with the contact duration
// (overlap interpolated linearly to zero at entry and exit), peak overlap and peak force.
#pragma once
#include <burden/burden.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace burden_test {

using namespace burden;

inline double hertz_integral() { return 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9); }

/// Analytic undamped Hertz impact at relative normal speed v.
struct HertzAnalytic {
  double K, delta_max, f_max, duration;
  HertzAnalytic(double E_star, double r_eff, double m_eff, double v) {
    K = 4.0 / 3.0 * E_star * std::sqrt(r_eff);
    delta_max = std::pow(15.0 * m_eff * v * v / (16.0 * E_star * std::sqrt(r_eff)), 0.4);
    f_max = K * std::pow(delta_max, 1.5);
    duration = 2.0 * delta_max / v * hertz_integral();
  }
};

inline Material material(double E, double rho, double e, double mu = 0.0, double nu = 0.3) {
  Material m;
  m.youngs_modulus = E;
  m.density = rho;
  m.restitution = e;
  m.friction = mu;
  m.poisson_ratio = nu;
  return m;
}

inline double sphere_mass(const Material& m, double r) { return m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }
/// E* of two bodies of the same material.
inline double e_star(const Material& m) { return 1.0 / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus); }

struct ImpactMeasure {
  double duration = 0;      ///< s, interpolated
  double max_overlap = 0;   ///< m
  double max_force = 0;     ///< N (|f| of body 0)
  int contact_steps = 0;
  Vec3 v0_out{}, w0_out{}, v1_out{};  ///< after separation
  double ke_max_rel_change = 0;
};

struct NoHook {
  template <class S>
  void operator()(const S&) const {}
};

/// Runs `solver` (bodies already added; body 0 is the first particle by id) until the signed
/// overlap, given by overlap(solver), has been positive and is negative again; on_contact_step(solver)
/// is called after each step in contact. Throws if the contact never starts or never ends.
template <class S, class Overlap, class Hook = NoHook>
ImpactMeasure run_impact(S& solver, Overlap overlap, std::uint64_t max_steps = 2000000, Hook on_contact_step = {}) {
  ImpactMeasure m;
  solver.prepare();
  double t_prev = solver.time(), d_prev = overlap(solver);
  if (d_prev > 0) throw std::logic_error("run_impact: bodies start in contact");
  double t_in = -1;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    solver.step();
    const double t = solver.time(), d = overlap(solver);
    if (d > 0) {
      if (t_in < 0) t_in = t_prev + (t - t_prev) * (-d_prev) / (d - d_prev);
      ++m.contact_steps;
      on_contact_step(solver);
      m.max_overlap = std::max(m.max_overlap, d);
      const auto& p = solver.particles();
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.id[i] == 0) m.max_force = std::max(m.max_force, norm(p.f[i]));
    } else if (t_in >= 0) {
      const double t_out = t_prev + (t - t_prev) * d_prev / (d_prev - d);
      m.duration = t_out - t_in;
      solver.step();  // one more step: the last half kick is force-free now
      const auto& p = solver.particles();
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.id[i] == 0) { m.v0_out = p.v[i]; m.w0_out = p.w[i]; }
        if (p.id[i] == 1) m.v1_out = p.v[i];
      }
      return m;
    }
    t_prev = t;
    d_prev = d;
  }
  throw std::logic_error(t_in < 0 ? "run_impact: no contact" : "run_impact: contact never ended");
}

/// Index of the particle with permanent id `id`.
template <class P>
std::size_t slot_of(const P& p, std::uint64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  throw std::logic_error("no such particle id");
}

/// Signed overlap of particles 0 and 1 (ids).
struct PairOverlap {
  template <class S>
  double operator()(const S& s) const {
    const auto& p = s.particles();
    const std::size_t a = slot_of(p, 0), b = slot_of(p, 1);
    return p.radius[a] + p.radius[b] - norm(s.settings().box.separation(p.x[a], p.x[b]));
  }
};
/// Signed overlap of particle 0 with the floor y = 0.
struct FloorOverlap {
  template <class S>
  double operator()(const S& s) const {
    const auto& p = s.particles();
    const std::size_t a = slot_of(p, 0);
    return p.radius[a] - p.x[a].y;
  }
};

inline Settings quiet_settings(double dt) {
  Settings s;
  s.box.lo = {-1, -1, -1};
  s.box.hi = {1, 1, 1};
  s.gravity = {0, 0, 0};
  s.dt = dt;
  s.skin = 1e-3;
  s.design_impact_speed = 10.0;
  return s;
}

/// A compressed cluster's settings: n^3 spheres of radius 10 mm on a lattice of 0.98 diameters in
/// a fully periodic box, overlaps up to 15 % of a radius allowed.
inline Settings cluster_settings(int n, int threads) {
  const double spacing = 2 * 0.01 * 0.98;
  Settings s = quiet_settings(2e-6);
  s.box.lo = {0, 0, 0};
  s.box.hi = {n * spacing, n * spacing, n * spacing};
  s.box.periodic = {true, true, true};
  s.design_impact_speed = 2.0;
  s.sort_every = 5;
  s.threads = threads;
  s.max_initial_overlap = 0.15;  // a compressed cluster: overlaps up to 10 % of R
  return s;
}

inline Walls floor_wall(std::uint32_t material = 0) {
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, material});
  return w;
}

template <class Law>
struct ModelOf {
  using contact = Law;
};

}  // namespace burden_test
