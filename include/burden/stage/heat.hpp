// SPDX-License-Identifier: MIT
// burden: heat transfer as a stage (stage/stage.hpp). SI units (s, K, W, J/(kg K)).
//
// Every heat interval: the particles' temperatures advance over the interval that ends now, one
// implicit update of the thermal engine (heat/engine.hpp) from its mechanisms, with the gas's
// temperature and void fraction at each particle where the model has gas (ambient values from
// heat::Settings without), and the wall contacts of the DEM's lists.
// May touch: the thermal engine, the particles' Temperature field (and GasHeat, spent).
#pragma once
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "../core/error.hpp"
#include "../core/policy_name.hpp"
#include "../heat/engine.hpp"

namespace burden::stage {

/// `Policy`: the model's heat::Transfer<mechanisms...>.
template <class Policy>
class Heat {
 public:
  using engine_type = heat::Engine<Policy>;
  static constexpr std::string_view name = "heat";

  Heat() = default;
  explicit Heat(const heat::Settings& s) : engine_(Policy{}, s) {}

  const engine_type& engine() const noexcept { return engine_; }
  engine_type& engine() noexcept { return engine_; }
  /// J/(kg K) per material: the scene's materials' heat capacities, derived at prepare and load.
  const std::vector<double>& heat_capacities() const noexcept { return heat_capacity_; }
  /// parallel/: the update across ranks (heat/transfer.hpp's Halo).
  void set_halo(heat::Halo h) { halo_ = std::move(h); }

  template <class Host>
  bool due(const Host& h) const noexcept {
    return h.step() % static_cast<std::uint64_t>(h.settings().heat.interval) == 0;
  }

  template <class Host>
  void prepare(Host& h) {
    engine_.check(h.materials());
    loaded(h);
    if constexpr (Host::has_gas) engine_.gas_conductivity_ = h.coupling().gas().settings().gas.conductivity;
  }
  template <class Host>
  void loaded(Host& h) {
    heat_capacity_.clear();
    for (std::size_t k = 0; k < h.materials().size(); ++k) heat_capacity_.push_back(h.materials()[k].heat_capacity);
  }

  /// The particles' thermal update over heat.interval steps. A temperature that goes non-finite or
  /// non-positive stops the run at the last good state (on ranks: every rank).
  template <class Host>
  void run(Host& h) {
    auto& p = h.particles();
    const auto& lists = h.lists();
    const auto& walls = h.walls();
    const double dt_th = h.settings().dt * h.settings().heat.interval;
    auto gas_at = [&h](const Vec3& x) {
      if constexpr (Host::has_gas) {
        const auto& g = h.coupling().gas();
        const auto q = g.grid().cell_of(x);
        const std::size_t c = g.grid().index(q[0], q[1], q[2]);
        return heat::GasView{g.temperature()[c], g.void_fraction()[c]};
      } else {
        return heat::GasView{h.settings().heat.ambient_temperature, h.settings().heat.ambient_void_fraction};
      }
    };
    auto wall_contacts = [&](auto&& fn) {
      for (std::size_t k = 0; k < lists.wall_pair_count(); ++k) {
        const std::uint32_t i = lists.wall_particle[k];
        const std::size_t w = lists.wall_index[k];
        const WallHit hit = walls.hit(w, p.x[i]);
        if (std::isfinite(hit.distance)) fn(std::size_t(i), w, hit.distance, std::size_t(walls.material(w)));
      }
    };
    heat::Halo* halo = halo_ ? &*halo_ : nullptr;
    if (halo) {  // the ghosts' velocities are half a kick behind: a new contact's impact needs them
      halo->owned = h.owned_count();
      halo->refresh();
    }
    engine_.set_threads(h.threads());
    engine_.update(p, h.materials(), h.settings().box, dt_th, gas_at, wall_contacts, lists, h.skin(), halo);
    long bad = engine_.bad_particle();
    std::uint64_t id = bad >= 0 ? p.id[static_cast<std::size_t>(bad)] : 0;
    if (halo) {  // a bad temperature on any rank stops every rank
      const double worst = halo->max(bad >= 0 ? static_cast<double>(id) : -1.0);
      bad = worst >= 0.0 ? 0 : -1;
      id = bad >= 0 ? static_cast<std::uint64_t>(worst) : 0;
    }
    if (bad >= 0) {
      engine_.clear_bad();
      const std::uint64_t at = h.step();
      h.restore_good_state();
      throw NonFiniteError(at, id, "temperature", h.good_state_step());
    }
  }

  const engine_type& keep() const noexcept { return engine_; }
  void restore(const engine_type& kept) { engine_ = kept; }

  template <class W>
  void save(W& w) const {
    engine_.save(w.section("heat"));
  }
  template <class R>
  void load(const R& r) {
    auto th = r.section("heat");
    engine_.load(th);
    th.finish();
  }

  /// The heat mechanisms a checkpoint must match, in the policy's order.
  static std::string composition() { return "; heat " + names(static_cast<Policy*>(nullptr)); }

 private:
  template <class... Ms>
  static std::string names(heat::Transfer<Ms...>*) {
    std::string s;
    ((s += (s.empty() ? "" : "+") + policy_name<Ms>()), ...);
    return s;
  }

  engine_type engine_;
  std::vector<double> heat_capacity_;
  std::optional<heat::Halo> halo_;  ///< parallel/ only: not part of the state kept or checkpointed
};

}  // namespace burden::stage
