// SPDX-License-Identifier: MIT
// burden: time-step analysis. SI units (s, m/s).
#pragma once
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "material.hpp"

namespace burden {

/// Rayleigh time of a sphere of radius r (Thornton & Randall 1988; Li, Xu & Thornton 2005):
/// t_R = pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
inline double rayleigh_time(const Material& m, double r) {
  const double G = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return 3.141592653589793 * r * std::sqrt(m.density / G) / (0.1631 * m.poisson_ratio + 0.8766);
}

/// What the solver found out about its time step before running.
struct TimeStepReport {
  double dt = 0;                  ///< s
  double rayleigh_time = 0;       ///< smallest over the particle materials and sizes, s
  double contact_time = 0;        ///< shortest contact at the design impact speed, s
  double impact_speed = 0;        ///< the design impact speed used, m/s
  double largest_stable_dt = 0;   ///< velocity Verlet bound at that speed, s
  double fraction_rayleigh() const { return dt / rayleigh_time; }
  double steps_per_contact() const { return contact_time / dt; }
  /// dt above this fraction of the Rayleigh time, or fewer steps per contact than this, warns.
  static constexpr double warn_fraction_rayleigh = 0.2;
  static constexpr double warn_steps_per_contact = 30.0;
  /// Settings::auto_dt takes dt = recommended_dt(): well inside both warnings and the stability
  /// bound, at most auto_fraction_rayleigh of the Rayleigh time, at least auto_steps_per_contact
  /// steps per Hertz contact at the design impact speed, at most half the largest stable dt.
  /// Infinite when the scene has no particle (nothing bounds dt).
  static constexpr double auto_fraction_rayleigh = 0.1;
  static constexpr double auto_steps_per_contact = 50.0;
  double recommended_dt() const {
    return std::min({auto_fraction_rayleigh * rayleigh_time, contact_time / auto_steps_per_contact,
                     0.5 * largest_stable_dt});
  }
  bool warn() const {
    return fraction_rayleigh() > warn_fraction_rayleigh || steps_per_contact() < warn_steps_per_contact;
  }
  std::string str() const {
    std::ostringstream s;
    s << "dt " << dt << " s = " << 100.0 * fraction_rayleigh() << " % of the Rayleigh time (" << rayleigh_time
      << " s), " << steps_per_contact() << " steps per Hertz contact at " << impact_speed << " m/s ("
      << contact_time << " s); largest stable dt " << largest_stable_dt << " s";
    return s.str();
  }
};

}  // namespace burden
