// SPDX-License-Identifier: MIT
// burden: the heat-transfer policy of a model, its thermal settings and the heat booked by
// mechanism. SI units (K, W, J, s, m).
//
//   struct Hot { ...; using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction,
//                heat::CollisionalConduction, heat::ParticleFluidParticle, heat::Radiation,
//                heat::WallConduction>; };
//
// Each mechanism is a small type that declares its term (heat/terms.hpp) and returns a
// conductance G (W/K); Transfer<> lists the ones a scene uses, each at most once, and Rates<>
// books the heat exchange rate (HER) of each under the mechanism's own index. The thermal
// update that folds over them is heat/engine.hpp.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "../core/error.hpp"
#include "../core/particles.hpp"
#include "../core/type_list.hpp"
#include "conduction.hpp"
#include "convection.hpp"
#include "pfp.hpp"
#include "radiation.hpp"
#include "terms.hpp"

namespace burden::heat {

/// Thermal settings of a scene.
struct Settings {
  int interval = 1;                    ///< DEM steps per thermal update
  double initial_temperature = 298.15; ///< K, of particles added without one
  /// Without gas: the fluid around the particles (radiation's environment) is at this
  /// temperature and void fraction.
  double ambient_temperature = 298.15;
  double ambient_void_fraction = 0.4;
  /// Temperature of each wall (index as in Walls), K; a wall not listed or NaN is adiabatic.
  std::vector<double> wall_temperature;
  double tolerance = 1e-14;            ///< relative residual of the implicit update (energy is conserved to it)
  /// When particles were sorted, added or removed, or a few moved half the skin, the near list
  /// (PFP's and radiation's neighbours) is patched, only those few searched again, rather than
  /// rebuilt by a cell search of every particle; the temperatures are the same to the bit
  /// (heat/engine.hpp, refresh_near_list). false: rebuilt every time.
  bool patch_near_list = true;

  void validate() const {
    require("heat.interval", interval, Range::closed(1, 1e9), "DEM steps");
    require("heat.initial_temperature", initial_temperature, Range::temperature(), "K");
    require("heat.ambient_temperature", ambient_temperature, Range::temperature(), "K");
    require("heat.ambient_void_fraction", ambient_void_fraction, Range::left_open(0.0, 1.0));
    for (std::size_t k = 0; k < wall_temperature.size(); ++k)
      if (!std::isnan(wall_temperature[k]))
        require("heat.wall_temperature[" + std::to_string(k) + "]", wall_temperature[k], Range::temperature(), "K");
    require("heat.tolerance", tolerance, Range::positive());
  }
};

/// A model's heat policy: the mechanisms it uses, each at most once, each declaring its term.
template <class... Ms>
struct Transfer {
  std::tuple<Ms...> mechanisms;
  static constexpr std::size_t size = sizeof...(Ms);
  template <class M> static constexpr bool has = (std::is_same_v<M, Ms> || ...);
  template <class Term> static constexpr std::size_t count = ((std::is_same_v<term_t<Ms>, Term> ? 1 : 0) + ... + 0);
  template <class Term> static constexpr bool has_term = count<Term> > 0;
  static constexpr bool has_convection = has_term<term::gas>;
  static constexpr bool has_radiation = has_term<term::environment>;
  static_assert((!std::is_void_v<term_t<Ms>> && ...), "heat::Transfer: every mechanism declares its term (heat/terms.hpp)");
  static_assert(count<term::gas> <= 1, "heat::Transfer: one convection law at most");
  template <class M> static constexpr std::size_t occurrences = ((std::is_same_v<M, Ms> ? 1 : 0) + ... + 0);
  static_assert(((occurrences<Ms> == 1) && ...), "heat::Transfer: each mechanism at most once");
  using fields = std::conditional_t<has_convection, type_list<field::Temperature, field::HeatFlow, field::GasHeat>,
                                    type_list<field::Temperature, field::HeatFlow>>;
  template <class M> const M& get() const { return std::get<M>(mechanisms); }
  template <class M> M& get() { return std::get<M>(mechanisms); }
  template <std::size_t I> using at = std::tuple_element_t<I, std::tuple<Ms...>>;
};

namespace detail {
template <class... Ms> struct first_convection { using type = void; };
template <class M, class... Rest> struct first_convection<M, Rest...> {
  using type = std::conditional_t<std::is_same_v<term_t<M>, term::gas>, M, typename first_convection<Rest...>::type>;
};
template <class T> struct convection_of { using type = void; };
template <class... Ms> struct convection_of<Transfer<Ms...>> { using type = typename first_convection<Ms...>::type; };
}  // namespace detail
/// The convection law of a heat policy, or void.
template <class H> using convection_t = typename detail::convection_of<H>::type;

/// Where heat went, by mechanism, in the order of the policy's list: her, the sum over particles
/// of |Q_i| of each mechanism (the thesis's HER, Fig. 6.7), and net, the heat into the particles
/// (zero to round-off for the pair terms, which only move heat between particles). W for rates,
/// J for totals.
template <class H>
struct Rates;
template <class... Ms>
struct Rates<Transfer<Ms...>> {
  using policy = Transfer<Ms...>;
  static constexpr std::size_t size = sizeof...(Ms);
  std::array<double, size> her{};
  std::array<double, size> net{};

  /// The position of mechanism M in the list.
  template <class M>
  static constexpr std::size_t index = index_of_v<M, type_list<Ms...>>;
  /// The mechanisms' names, in the list's order.
  static constexpr std::array<std::string_view, size> names{Ms::name...};

  /// M's HER, or 0 for a mechanism the policy does not have.
  template <class M>
  double her_of() const noexcept {
    if constexpr (policy::template has<M>) return her[index<M>];
    else return 0.0;
  }
  template <class M>
  double net_of() const noexcept {
    if constexpr (policy::template has<M>) return net[index<M>];
    else return 0.0;
  }
  /// The HER (net) summed over the mechanisms of one term: term::gas for convection whatever its
  /// correlation.
  template <class Term>
  double her_of_term() const noexcept {
    double s = 0.0;
    std::size_t k = 0;
    ((s += std::is_same_v<term_t<Ms>, Term> ? her[k] : 0.0, ++k), ...);
    return s;
  }
  template <class Term>
  double net_of_term() const noexcept {
    double s = 0.0;
    std::size_t k = 0;
    ((s += std::is_same_v<term_t<Ms>, Term> ? net[k] : 0.0, ++k), ...);
    return s;
  }
  double total() const noexcept {
    double s = 0.0;
    for (double v : her) s += v;
    return s;
  }
  Rates& operator+=(const Rates& o) noexcept {
    for (std::size_t k = 0; k < size; ++k) her[k] += o.her[k], net[k] += o.net[k];
    return *this;
  }
  Rates scaled(double s) const noexcept {
    Rates r = *this;
    for (std::size_t k = 0; k < size; ++k) r.her[k] *= s, r.net[k] *= s;
    return r;
  }
};

/// What a domain-decomposed run (parallel/domain.hpp) gives the update; a serial run passes
/// none. Slots [owned, size()) of the store are ghosts, copies of other ranks' particles. The
/// unknowns are the owned temperatures: each rank keeps its own particles' rows (an owned-ghost
/// pair's conductance goes in the owned row only, the ghost is a column) and the conjugate
/// gradient sums its dot products over ranks and fetches the ghost entries of its search
/// direction each iteration.
struct Halo {
  std::size_t owned = 0;                               ///< the solver sets it before each update
  std::function<void()> refresh;                       ///< ghosts' state from their owners, before the update
  std::function<void(std::vector<double>&)> exchange;  ///< a per-slot vector's ghost entries from their owners
  std::function<void(double*, std::size_t)> sum;       ///< element-wise sum over ranks, in place
  std::function<double(double)> max;                   ///< max over ranks
};

}  // namespace burden::heat
