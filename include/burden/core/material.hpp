// SPDX-License-Identifier: MIT
// burden: materials and the per-pair table of mixed contact parameters. SI units:
// density kg/m^3, Young's modulus Pa, rolling friction m (a lever arm), cohesion J/m^3.
#pragma once
#include <cmath>
#include <cstddef>
#include <algorithm>
#include <map>
#include <optional>
#include <sstream>
#include <utility>
#include <string>
#include <vector>

#include "error.hpp"

namespace burden {

/// A solid material. Walls are materials too: a wall is treated as a particle of infinite mass
/// and radius made of its own material (MODEL.md section 1).
struct Material {
  std::string name = "material";
  double density = 2500.0;            ///< kg/m^3
  double youngs_modulus = 1.0e7;      ///< Pa (not read for a rigid material)
  double poisson_ratio = 0.3;         ///< -, in (-1, 0.5) (not read for a rigid material)
  /// An infinitely stiff surface: a contact's compliance is then the other body's alone (its
  /// E*, G* and Poisson ratio; the contact point on this surface). Walls only: a particle of a
  /// rigid material is refused (its Rayleigh time would be zero).
  bool rigid = false;
  double friction = 0.3;              ///< sliding friction coefficient mu_s, -
  double rolling_friction = 0.0;      ///< rolling friction mu_r, m (a lever arm)
  double restitution = 0.8;           ///< normal coefficient of restitution e, in (0, 1]
  double cohesion_energy_density = 0.0;  ///< J/m^3, used by cohesion::SimplifiedJKR
  // thermal (read only by a model with heat transfer)
  double conductivity = 1.0;          ///< W/(m K)
  double heat_capacity = 1000.0;      ///< J/(kg K)
  double emissivity = 0.8;            ///< -, in [0, 1] (MODEL.md: eps_p = 0.8)

  /// Throws ParameterError naming the first out-of-range field. `where` prefixes the name.
  void validate(const std::string& where = "material") const {
    require(where + ".density", density, Range::positive(), "kg/m^3");
    require(where + ".youngs_modulus", youngs_modulus, Range::positive(), "Pa");
    // a subnormal E (4.9e-324 Pa) passes as positive, but 1/E overflows in the mixing rules: E* = 0
    require(where + ".youngs_modulus", youngs_modulus, Range{1e-100, INFINITY, false, true}, "Pa");
    require(where + ".poisson_ratio", poisson_ratio, Range::open(-1.0, 0.5));
    require(where + ".friction", friction, Range::non_negative());
    require(where + ".rolling_friction", rolling_friction, Range::non_negative(), "m");
    require(where + ".restitution", restitution, Range::left_open(0.0, 1.0));
    require(where + ".cohesion_energy_density", cohesion_energy_density, Range::non_negative(), "J/m^3");
    require(where + ".conductivity", conductivity, Range::positive(), "W/(m K)");
    require(where + ".heat_capacity", heat_capacity, Range::positive(), "J/(kg K)");
    require(where + ".emissivity", emissivity, Range::closed(0.0, 1.0));
  }
};

/// Mixed parameters of a contact between materials a and b; what every contact law starts from.
struct MaterialPair {
  double E_star = 0;        ///< effective modulus, 1/E* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b, Pa
  double G_star = 0;        ///< effective shear modulus, 1/G* = 2(2-nu_a)(1+nu_a)/E_a + (b), Pa
  double poisson = 0;       ///< mean Poisson ratio (for the thesis's dt_max)
  double friction = 0;      ///< mu_s
  double rolling = 0;       ///< mu_r, m
  double restitution = 1;   ///< e
  double cohesion = 0;      ///< J/m^3
  /// The share of the overlap taken by a's surface, (1-nu_a^2)/E_a over the sum of both
  /// compliances (Hertz: each surface yields as its compliance): the contact point lies
  /// R_a - share d from a's centre and R_b - (1 - share) d from b's. 1/2 for like materials.
  double share = 0.5;
};

/// Optional per-pair overrides of the mixing rules (measured pair data beats any rule).
struct PairOverride {
  std::optional<double> friction, rolling_friction, restitution, cohesion_energy_density;
};

/// A surface's normal compliance (1 - nu^2)/E and shear compliance 2(2 - nu)(1 + nu)/E, 1/Pa:
/// zero for a rigid one.
inline double normal_compliance(const Material& m) noexcept {
  return m.rigid ? 0.0 : (1 - m.poisson_ratio * m.poisson_ratio) / m.youngs_modulus;
}
inline double shear_compliance(const Material& m) noexcept {
  return m.rigid ? 0.0 : 2 * (2 - m.poisson_ratio) * (1 + m.poisson_ratio) / m.youngs_modulus;
}

/// Mixing rules, parameter by parameter (docs/model.md, "Materials and mixing"):
/// - E* and G*: the two surfaces' compliances in series (Hertz and Mindlin theory); a rigid
///   surface adds none. Two rigid surfaces give infinite moduli, which no contact reads: only
///   walls may be rigid (the solver refuses a rigid particle), and walls never meet.
/// - the Poisson ratio (the thesis's dt_max, the tangential spring's ratio): the mean, or the
///   compliant body's where the other is rigid;
/// - the contact point's share of the overlap: each surface's normal compliance over the sum;
/// - friction, rolling friction, restitution, cohesion: the arithmetic mean, unless a pair
///   override (MaterialTable::set_pair) gives the pair's own, as measured pair data should.
inline MaterialPair mix(const Material& a, const Material& b, const PairOverride& o = {}) {
  MaterialPair p;
  const double ca = normal_compliance(a), cb = normal_compliance(b);
  p.E_star = 1.0 / (ca + cb);
  p.G_star = 1.0 / (shear_compliance(a) + shear_compliance(b));
  p.poisson = a.rigid == b.rigid ? 0.5 * (a.poisson_ratio + b.poisson_ratio) : (a.rigid ? b : a).poisson_ratio;
  p.share = ca == cb ? 0.5 : ca / (ca + cb);  // exactly 1/2 for like materials, 1 against a rigid b
  p.friction = o.friction.value_or(0.5 * (a.friction + b.friction));
  p.rolling = o.rolling_friction.value_or(0.5 * (a.rolling_friction + b.rolling_friction));
  p.restitution = o.restitution.value_or(0.5 * (a.restitution + b.restitution));
  p.cohesion = o.cohesion_energy_density.value_or(0.5 * (a.cohesion_energy_density + b.cohesion_energy_density));
  return p;
}

/// The materials of a scene (particles and walls alike) with optional pair overrides.
class MaterialTable {
 public:
  std::size_t add(Material m) {
    m.validate("material '" + m.name + "'");
    materials_.push_back(std::move(m));
    return materials_.size() - 1;
  }
  void set_pair(std::size_t a, std::size_t b, const PairOverride& o) {
    check_index(a); check_index(b);
    if (o.friction) require("pair.friction", *o.friction, Range::non_negative());
    if (o.rolling_friction) require("pair.rolling_friction", *o.rolling_friction, Range::non_negative(), "m");
    if (o.restitution) require("pair.restitution", *o.restitution, Range::left_open(0.0, 1.0));
    if (o.cohesion_energy_density) require("pair.cohesion_energy_density", *o.cohesion_energy_density, Range::non_negative());
    overrides_[key(a, b)] = o;
  }
  MaterialPair pair(std::size_t a, std::size_t b) const {
    auto it = overrides_.find(key(a, b));
    return mix(materials_[a], materials_[b], it == overrides_.end() ? PairOverride{} : it->second);
  }
  /// What the pair (a, b) took as the mean of two differing values for want of an override,
  /// as text ("friction 0.4, the mean of 0.3 and 0.5; ..."); empty when nothing was. The solver
  /// warns with it for every pair that can meet (a mean is a convention, not a measurement).
  std::string mixed_by_mean(std::size_t a, std::size_t b) const {
    const auto it = overrides_.find(key(a, b));
    const PairOverride o = it == overrides_.end() ? PairOverride{} : it->second;
    const Material &ma = materials_[a], &mb = materials_[b];
    std::string s;
    auto format_value = [](double v) {
      std::ostringstream t;
      t << v;
      return t.str();
    };
    auto note = [&s, &format_value](const char* what, const std::optional<double>& set, double x, double y) {
      if (set || x == y) return;
      if (!s.empty()) s += "; ";
      s += what;
      s += ' ' + format_value(0.5 * (x + y)) + ", the mean of " + format_value(x) + " and " + format_value(y);
    };
    note("friction", o.friction, ma.friction, mb.friction);
    note("rolling friction", o.rolling_friction, ma.rolling_friction, mb.rolling_friction);
    note("restitution", o.restitution, ma.restitution, mb.restitution);
    note("cohesion energy density", o.cohesion_energy_density, ma.cohesion_energy_density, mb.cohesion_energy_density);
    return s;
  }
  const Material& operator[](std::size_t k) const { return materials_[k]; }
  std::size_t size() const noexcept { return materials_.size(); }
  void check_index(std::size_t k) const {
    if (k >= size())
      require("material index", static_cast<double>(k), Range::closed(0, static_cast<double>(size()) - 1));
  }

 private:
  static std::pair<std::size_t, std::size_t> key(std::size_t a, std::size_t b) {
    return {std::min(a, b), std::max(a, b)};
  }
  std::vector<Material> materials_;
  std::map<std::pair<std::size_t, std::size_t>, PairOverride> overrides_;
};

}  // namespace burden
