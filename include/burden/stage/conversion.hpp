// SPDX-License-Identifier: MIT
// burden: a solid conversion per particle, as a model's own stage (stage/stage.hpp). SI units
// (s, K, J/mol; the conversion X is a fraction, 0 to 1).
//
//   dX/dt = k(T) (1 - X)^n,   k(T) = A exp(-E / (R T))   (Arrhenius, reaction order n)
//
// the reaction-order model of solid-state kinetics (Khawam and Flanagan, J. Phys. Chem. B 110
// (2006) 17315). n = 2/3 is the shrinking core under chemical reaction control (Levenspiel,
// Chemical Reaction Engineering, 3rd ed., ch. 25: t / tau = 1 - (1 - X)^(1/3), so k = 3 / tau),
// n = 1 first order; A, E and n come from the user's kinetic data. T is the particle's temperature
// where the model carries one (field::Temperature, after the heat stage of the same step) and
// `temperature` otherwise. Each update integrates the law exactly over its interval at that
// temperature, so it is exact for an isothermal particle and stable at any interval. What it
// leaves out: the gas's composition (the reacting gas is taken as unlimited), the heat of
// reaction, and any change of the particle's mass or size with X.
// May touch: field::Conversion of the particles of the converting materials.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "../core/error.hpp"
#include "../core/particles.hpp"
#include "../core/type_list.hpp"

namespace burden::field {
struct Conversion {
  using value_type = double;  ///< the converted fraction X, 0 (fresh) to 1 (converted)
  static constexpr std::string_view name = "conversion";
};
}  // namespace burden::field

namespace burden::stage {

struct Conversion {
  using fields = type_list<field::Conversion>;
  static constexpr std::string_view name = "conversion";
  /// Molar gas constant, J/(mol K) (exact in the 2019 SI).
  static constexpr double gas_constant = 8.314462618;

  double pre_exponential = 1.0;    ///< A, 1/s
  double activation_energy = 0.0;  ///< E, J/mol
  double order = 1.0;              ///< n, the reaction order in (1 - X)
  double temperature = 298.15;     ///< K, the particles' temperature in a model without heat
  int interval = 1;                ///< steps between updates
  std::vector<std::uint32_t> materials;  ///< the materials that convert; empty: every one

  /// Throws ParameterError naming the parameter; `materials_count`: the scene's.
  void validate(std::size_t materials_count) const {
    require("conversion.pre_exponential", pre_exponential, Range::non_negative(), "1/s");
    require("conversion.activation_energy", activation_energy, Range::non_negative(), "J/mol");
    require("conversion.order", order, Range::closed(0.0, 10.0));
    require("conversion.temperature", temperature, Range::temperature(), "K");
    require("conversion.interval", interval, Range::closed(1, 1e9));
    for (std::uint32_t m : materials)
      require("conversion.materials", static_cast<double>(m),
              Range::closed(0.0, static_cast<double>(materials_count) - 1.0), "(a material index)");
  }

  /// k(T), 1/s.
  double rate(double T) const noexcept { return pre_exponential * std::exp(-activation_energy / (gas_constant * T)); }

  /// X after a time t (s) at the rate k (1/s) from X: the law's closed form.
  double advance(double X, double k, double t) const noexcept {
    const double left = 1.0 - X;
    if (order == 1.0) return 1.0 - left * std::exp(-k * t);
    const double a = 1.0 - order;  // d(left^a)/dt = -a k
    const double u = std::pow(left, a) - a * k * t;
    if (a > 0.0 && u <= 0.0) return 1.0;  // an order below 1 converts fully in finite time
    return 1.0 - std::pow(u, 1.0 / a);
  }

  template <class Host>
  bool due(const Host& h) const noexcept {
    return h.step() % static_cast<std::uint64_t>(interval) == 0;
  }

  template <class Host>
  void prepare(Host& h) {
    validate(h.materials().size());
  }

  template <class Host>
  void run(Host& h) {
    validate(h.materials().size());  // the parameters may have changed since prepare (Solver::stage)
    auto& p = h.particles();
    // which materials convert: rebuilt only when the list or the table's size changed
    if (converts_of_ != materials || converts_.size() != h.materials().size()) {
      converts_.assign(h.materials().size(), materials.empty() ? 1 : 0);
      for (std::uint32_t m : materials) converts_[m] = 1;
      converts_of_ = materials;
    }
    const std::vector<char>& converts = converts_;
    auto& X = p.template get<field::Conversion>();
    const double t = h.settings().dt * interval;
    const std::size_t n = h.owned_count();
    for (std::size_t i = 0; i < n; ++i) {
      if (!converts[p.material[i]]) continue;
      double T = temperature;
      if constexpr (std::remove_cvref_t<decltype(p)>::template has<field::Temperature>)
        T = p.template get<field::Temperature>()[i];
      X[i] = advance(X[i], rate(T), t);
    }
  }

 private:
  std::vector<char> converts_;               ///< per material, whether it converts (scratch)
  std::vector<std::uint32_t> converts_of_;   ///< the `materials` that converts_ was built from
};

}  // namespace burden::stage
