// SPDX-License-Identifier: MIT
// Shared helpers of the stiff and extreme cases (issue 6): materials, a two-body impact run to
// separation with its energy and momentum record, and the checks every case makes.
#pragma once
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace stiff_test {

using namespace burden;
using Catch::Matchers::Contains;

struct Dem {
  using contact = contact::ThesisLaw;
};
/// Frictionless damped Hertz: the normal impact alone.
struct Hertz {
  using contact = contact::Law<contact::HertzDamped>;
};

inline Material material(double E, double rho, double e = 0.8, double mu = 0.3) {
  Material m;
  m.youngs_modulus = E;
  m.density = rho;
  m.restitution = e;
  m.friction = mu;
  return m;
}
inline MaterialTable table(const Material& m) {
  MaterialTable t;
  t.add(m);
  return t;
}
inline double sphere_mass(double rho, double r) { return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

/// Largest overlap of an undamped Hertz impact at speed v: the bound a damped one stays under.
inline double hertz_max_overlap(double E_star, double r_eff, double m_eff, double v) {
  return std::pow(15.0 * m_eff * v * v / (16.0 * E_star * std::sqrt(r_eff)), 0.4);
}

/// What an impact run measured.
struct Impact {
  double dt = 0;
  double max_overlap = 0;      ///< m
  double energy_max = 0;       ///< max over the run of (KE + elastic) / KE at the start
  double momentum_error = 0;   ///< max |P - P0| / |P0| (two spheres; 0 for a wall)
  double restitution = 0;      ///< |v_n out| / |v_n in|
  int steps = 0;
  bool finite = true;
};

/// Runs until the bodies have touched and separated again (at most max_steps), recording the
/// overlap (from the contact statistics: overlap / (R_i + R_j), walls overlap / 2 R), the energy
/// ratio and the momentum error. rs: R_i + R_j (or 2 R for a wall); v_in: the approach speed.
template <class S>
Impact run_impact(S& s, double rs, double v_in, bool wall, int max_steps = 200000) {
  Impact m;
  s.prepare();
  m.dt = s.settings().dt;
  const double e0 = s.kinetic_energy();
  const Vec3 p0 = s.momentum();
  bool touched = false;
  for (int k = 0; k < max_steps; ++k) {
    s.step();
    ++m.steps;
    const auto& st = s.contact_stats();
    const bool in = st.contacts + st.wall_contacts > 0;
    m.max_overlap = std::max(m.max_overlap, st.max_overlap_ratio * rs);
    m.energy_max = std::max(m.energy_max, (s.kinetic_energy() + s.contact_energy()) / e0);
    if (!wall) m.momentum_error = std::max(m.momentum_error, norm(s.momentum() - p0) / norm(p0));
    if (in) touched = true;
    if (touched && !in) break;
  }
  const auto& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) m.finite = m.finite && isfinite(p.x[i]) && isfinite(p.v[i]);
  if (wall) {
    m.restitution = std::abs(p.v[0].y) / v_in;
  } else {
    const Vec3 rel = p.v[1] - p.v[0];
    m.restitution = std::abs(rel.x) / v_in;
  }
  if (!touched) m.restitution = -1;
  return m;
}

/// Expect fn to throw E, whose what() contains every string in `parts`.
template <class E, class Fn>
void expect_refusal(Fn&& fn, std::initializer_list<std::string> parts) {
  try {
    fn();
    FAIL("no exception");
  } catch (const E& e) {
    INFO("what(): " << e.what());
    for (const auto& s : parts) CHECK_THAT(e.what(), Contains(s));
  }
}

}  // namespace stiff_test
