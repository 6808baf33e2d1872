// SPDX-License-Identifier: MIT
// burden: materials and the per-pair table of mixed contact parameters. SI units:
// density kg/m^3, Young's modulus Pa, rolling friction m (a lever arm), cohesion J/m^3.
#pragma once
#include <cmath>
#include <cstddef>
#include <algorithm>
#include <map>
#include <optional>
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
  double youngs_modulus = 1.0e7;      ///< Pa
  double poisson_ratio = 0.3;         ///< -, in (-1, 0.5)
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

/// Mixing rules: moduli combine as springs in series (Hertz theory); friction, rolling friction,
/// restitution and cohesion default to the arithmetic mean, unless a pair override is set.
inline MaterialPair mix(const Material& a, const Material& b, const PairOverride& o = {}) {
  MaterialPair p;
  p.E_star = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                    (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  p.G_star = 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                    2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
  p.poisson = 0.5 * (a.poisson_ratio + b.poisson_ratio);
  {
    const double ca = (1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus;
    const double cb = (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus;
    p.share = ca == cb ? 0.5 : ca / (ca + cb);  // exactly 1/2 for like materials
  }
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
