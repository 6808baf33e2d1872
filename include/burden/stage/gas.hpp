// SPDX-License-Identifier: MIT
// burden: the gas coupling as a stage (stage/stage.hpp). SI units (s, N, W).
//
// Every coupling interval: porosity and drag to the mesh, one gas step over the interval that ends
// now, drag and pressure-gradient force back to the particles (fluid/coupling.hpp), held in
// field::FluidForce over the next interval. With a convection law the gas's heat to each particle
// goes to field::GasHeat as well, spent by the heat stage over the same interval.
// May touch: the coupling (its mesh and gas), the particles' FluidForce and GasHeat fields.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

#include "../core/eigen_threads.hpp"
#include "../core/error.hpp"
#include "../core/policy_name.hpp"
#include "../fluid/coupling.hpp"

namespace burden::stage {

/// `Coupling`: the model's fluid::Coupling; `Convection`: whether the model has a convection law
/// (the exchange then carries the particles' temperatures and heat capacities).
template <class Coupling, bool Convection>
class Gas {
 public:
  using coupling_type = Coupling;
  static constexpr std::string_view name = "gas";

  Gas() = default;
  explicit Gas(Coupling c) : coupling_(std::move(c)) {}

  const Coupling& coupling() const noexcept { return coupling_; }
  Coupling& coupling() noexcept { return coupling_; }
  /// parallel/: the reductions that make each coupling step the whole domain's.
  void set_ranks(fluid::SplitRanks ranks) { ranks_ = std::move(ranks); }

  template <class Host>
  bool due(const Host& h) const noexcept {
    return h.step() % static_cast<std::uint64_t>(coupling_.settings().interval) == 0;
  }

  /// The first exchange: the particles' first fluid forces come with the first forces.
  template <class Host>
  void prepare(Host& h) {
    coupling_.check(h.particles(), h.owned_count());
    run(h);
  }

  /// One coupling step. A gas solve that does not converge restores the last good state
  /// (particles and gas) and rethrows.
  template <class Host>
  void run(Host& h) {
    auto& p = h.particles();
    const double dt_gas = h.settings().dt * coupling_.settings().interval;
    // a serial run takes SerialRanks: the exchange compiles with no reduction at all
    auto exchange = [&](const auto& ranks) {
      if constexpr (Convection) {
        const fluid::ThermalExchange hx{p.template get<field::Temperature>(), h.heat_capacities(),
                                        p.template get<field::GasHeat>()};
        coupling_.exchange(p, dt_gas, h.time() + dt_gas, p.template get<field::FluidForce>(), &hx, h.owned_count(),
                           ranks);
      } else {
        coupling_.exchange(p, dt_gas, h.time() + dt_gas, p.template get<field::FluidForce>(), nullptr,
                           h.owned_count(), ranks);
      }
    };
    const EigenThreads eigen_threads(h.threads());  // the gas solve's Krylov products too
    try {
      if (ranks_) exchange(ranks_);
      else exchange(fluid::SerialRanks{});
    } catch (const ConvergenceError&) {
      h.restore_good_state();
      throw;
    }
  }

  const Coupling& keep() const noexcept { return coupling_; }
  void restore(const Coupling& kept) { coupling_ = kept; }

  template <class W>
  void save(W& w) const {
    auto& gas = w.section("gas");
    coupling_.save(gas, w.section("coupling"));
  }
  template <class R>
  void load(const R& r) {
    auto gas = r.section("gas");
    auto own = r.section("coupling");
    coupling_.load(gas, own);
    gas.finish();
    own.finish();
  }

  /// The drag law, porosity map and mesh dimension a checkpoint must match.
  static std::string composition() {
    return "; gas " + policy_name<typename Coupling::drag_type>() + " drag, " +
           policy_name<typename Coupling::map_type>() + " porosity, " + std::to_string(Coupling::grid_type::dim) +
           "-D mesh";
  }

 private:
  Coupling coupling_;
  fluid::SplitRanks ranks_;  ///< parallel/ only: not part of the state kept or checkpointed
};

}  // namespace burden::stage
