// SPDX-License-Identifier: MIT
// burden: the slot study, the scene builder the three thesis examples share (MODEL.md section 6):
// the slot, its burden (one or more species of spheres), the gas mesh and the two side-wall
// inlets (when the model has gas), the heat settings (when it has heat), pouring and settling,
// and the discharge through the screws with recycling to the top in a charging pattern.
// SI units (m, s, kg, K).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "../analysis/bed.hpp"
#include "../core/error.hpp"
#include "../core/material.hpp"
#include "../solver.hpp"
#include "slot.hpp"

namespace burden::scenes {

/// One kind of sphere in the burden.
struct Species {
  std::size_t count = 0;
  double diameter = 0.06;     ///< m
  std::uint32_t material = 0;
};

struct SlotStudySettings {
  SlotGeometry geometry;
  bool legacy_contact_kinematics = false;  ///< Settings::legacy_contact_kinematics
  std::vector<Species> species{{25000, 0.06, 0}};  ///< poured interleaved, in proportion to their counts
  double dt = 7.5e-5;              ///< s (the thesis's)
  double settle_time = 3.0;        ///< s, the longest settling before discharge
  double rest_threshold = 1e-4;    ///< analysis::rest_measure below which the bed counts as settled
  double discharge_rate = 36.14;   ///< kg/s, both screws together
  double along_screw = 0.0;        ///< share of the rate taken along the screws (ScrewDischarge)
  double feed_temperature = 298.15;///< K, of charged spheres (25 C); also the initial bed's
  std::uint64_t seed = 1;
  int threads = 0;
  // with gas
  SlotInlets inlets;
  int mesh_cells_x = 20, mesh_cells_y = 44;  ///< the thesis's 20 x 44 over the slot
  fluid::GasProperties gas;
  fluid::GasSolverSettings gas_solver;
  int coupling_interval = 50;      ///< DEM steps per gas step
  // with heat
  heat::Settings heat;

  void validate() const {
    geometry.validate();
    require("study.species count", double(species.size()), Range::closed(1, 1e6));
    for (std::size_t k = 0; k < species.size(); ++k) {
      require("study.species[" + std::to_string(k) + "].diameter", species[k].diameter, Range::positive(), "m");
    }
    require("study.dt", dt, Range::positive(), "s");
    require("study.settle_time", settle_time, Range::non_negative(), "s");
    require("study.feed_temperature", feed_temperature, Range::temperature(), "K");
    require("study.mesh_cells_x", mesh_cells_x, Range::closed(1, 1e5));
    require("study.mesh_cells_y", mesh_cells_y, Range::closed(1, 1e5));
    inlets.validate();
  }
};

namespace detail {
/// The solver settings a study's settings give (SlotStudy and the ranks' DomainSlotStudy).
inline Settings study_solver_settings(const SlotStudySettings& s) {
  Settings st;
  st.box = s.geometry.box();
  st.dt = s.dt;
  st.threads = s.threads;
  st.design_impact_speed = std::sqrt(2 * 9.81 * s.geometry.height);  // a fall from the top of the bed
  st.heat = s.heat;
  st.heat.initial_temperature = s.feed_temperature;
  st.legacy_contact_kinematics = s.legacy_contact_kinematics;
  return st;
}

/// The gas mesh, inlets and coupling a study's settings give.
template <class Coupling>
Coupling study_coupling(const SlotStudySettings& s, const Settings& st) {
  fluid::GasSettings gs;
  gs.gas = s.gas;
  gs.solver = s.gas_solver;
  gs.inlets = s.geometry.gas_inlets(s.inlets);
  gs.gravity = st.gravity;
  fluid::CouplingSettings cs;
  cs.interval = s.coupling_interval;
  cs.require_coverage = false;  // the poured cloud and charged spheres fall from above the mesh
  return Coupling(s.geometry.gas_mesh(s.mesh_cells_x, s.mesh_cells_y), gs, cs);
}

/// The poured burden: species interleaved in proportion (sphere k is of the species whose share
/// is most behind), each where the pattern lets it land; reproducible from the seed.
template <class Pattern>
std::vector<ParticleSpec> study_pour(const SlotStudySettings& s, const Pattern& pattern) {
  std::size_t total = 0;
  for (const auto& sp : s.species) total += sp.count;
  std::vector<std::size_t> left;
  for (const auto& sp : s.species) left.push_back(sp.count);
  std::vector<std::uint32_t> kind(total);
  for (std::size_t k = 0; k < total; ++k) {
    std::size_t best = 0;
    double lag = -1e300;
    for (std::size_t q = 0; q < s.species.size(); ++q) {
      if (!left[q]) continue;
      const double l = double(left[q]) / double(s.species[q].count);
      if (l > lag) { lag = l; best = q; }
    }
    kind[k] = static_cast<std::uint32_t>(best);
    --left[best];
  }
  std::vector<ParticleSpec> out;
  out.reserve(total);
  PourFill fill;
  fill.seed = s.seed;
  fill.fill(
      s.geometry, total, [&](std::size_t k) { return 0.5 * s.species[kind[k]].diameter; },
      [&](std::size_t k) { return s.species[kind[k]].material; }, pattern,
      [&](Vec3 x, Vec3 v, std::size_t k) {
        const Species& sp = s.species[kind[k]];
        out.push_back({x, 0.5 * sp.diameter, sp.material, v});
      });
  return out;
}

/// The settling loop: step until the bed is at rest (rest() below the threshold, after at least
/// 1 s) or settle_time; on_sample() every 0.05 s of simulated time; stop() after every step.
/// Counts the run's steps from the pour, so a restart during it settles on to the same end.
/// Returns the rest measure reached and whether the settling is over (false: stop() cut it short).
struct Settled {
  double rest;
  bool done;
};
template <class Run, class Rest, class OnSample, class Stop>
Settled settle_loop(const SlotStudySettings& s, Run& run, Rest&& rest_now, OnSample&& on_sample, Stop&& stop) {
  const auto steps = static_cast<std::uint64_t>(s.settle_time / s.dt);
  const std::uint64_t check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.05 / s.dt));
  double rest = 1;
  while (run.step_count() < steps) {
    run.step();
    if (run.step_count() % check == 0) {
      on_sample();
      rest = rest_now();
      if (run.time() > 1.0 && rest < s.rest_threshold) break;
    }
    if (stop()) return {rest, false};
  }
  return {rest, true};
}
}  // namespace detail

template <class Model, class Pattern = UniformMix>
class SlotStudy {
 public:
  using solver_type = Solver<Model>;
  static constexpr bool has_gas = solver_type::has_gas;
  static constexpr bool has_heat = solver_type::has_heat;

  /// `law`: the contact law's own parameters (a sticking bond's constants, a linear stiffness).
  SlotStudy(SlotStudySettings s, MaterialTable materials, Pattern pattern = {},
            typename solver_type::law_type law = {})
      : s_(std::move(s)), pattern_(pattern), screws_(s_.geometry, s_.discharge_rate, s_.along_screw),
        charger_(s_.geometry, s_.seed + 1, pattern) {
    s_.validate();
    const Settings st = detail::study_solver_settings(s_);
    charger_.feed_temperature = s_.feed_temperature;
    if constexpr (has_gas)
      solver_ = std::make_unique<solver_type>(std::move(materials), s_.geometry.walls(), st,
                                              detail::study_coupling<typename solver_type::coupling_type>(s_, st), law);
    else
      solver_ = std::make_unique<solver_type>(std::move(materials), s_.geometry.walls(), st, law);
  }

  /// A copy of `other`'s whole state (the solver's particles, contacts, gas and heat; the
  /// charger's random sequence) that discharges at `discharge_rate` from now on, its screws'
  /// counts at zero: several rates run from one poured and settled bed.
  SlotStudy(const SlotStudy& other, double discharge_rate)
      : s_(other.s_), pattern_(other.pattern_), solver_(std::make_unique<solver_type>(*other.solver_)),
        screws_(other.s_.geometry, discharge_rate, other.s_.along_screw), charger_(other.charger_),
        t_discharge_(other.t_discharge_) {
    s_.discharge_rate = discharge_rate;
  }

  solver_type& solver() noexcept { return *solver_; }
  const solver_type& solver() const noexcept { return *solver_; }
  const SlotStudySettings& settings() const noexcept { return s_; }
  ScrewDischarge& screws() noexcept { return screws_; }
  const ScrewDischarge& screws() const noexcept { return screws_; }
  TopCharger<Pattern>& charger() noexcept { return charger_; }
  double discharge_start() const noexcept { return t_discharge_; }

  // ---- checkpoints (io/checkpoint.hpp: io::save_checkpoint(path, study), io::load_checkpoint) ----

  static std::string checkpoint_composition() { return solver_type::checkpoint_composition() + "; slot study"; }
  /// The solver's sections and "slot": the discharge's start, the screws' rate, budgets, counts
  /// and random state, the charger's random state.
  template <class W>
  void save(W& w) const {
    solver_->save(w);
    auto& out = w.section("slot");
    out.put(t_discharge_, s_.discharge_rate);
    screws_.save(out);
    charger_.save(out);
  }
  /// Read into a study built with the same settings and materials (the screws' rate comes from
  /// the checkpoint).
  template <class R>
  void load(const R& r) {
    auto in = r.section("slot");
    double t_discharge, rate;
    in.get(t_discharge, rate);
    ScrewDischarge screws = screws_;
    TopCharger<Pattern> charger = charger_;
    screws.load(in);
    charger.load(in);
    in.finish();
    solver_->load(r);  // the last that can throw: the study changes all at once
    t_discharge_ = t_discharge;
    s_.discharge_rate = rate;
    screws_ = screws;
    charger_ = charger;
  }

  /// Pour the burden (species interleaved in proportion, each where the pattern lets it land).
  void pour() {
    for (const ParticleSpec& q : detail::study_pour(s_, pattern_)) solver_->add_particle(q);
    solver_->prepare();
  }

  /// Let the poured bed settle: until it is at rest (after at least 1 s) or settle_time.
  /// on_sample() is called every 0.05 s of simulated time. Returns the rest measure reached.
  template <class OnSample>
  double settle(OnSample&& on_sample) {
    return settle(on_sample, [] { return false; });
  }
  /// The same, asking stop() after every step: true leaves the settling unfinished (to write a
  /// checkpoint and stop). The settling counts the solver's steps from the pour, so a study
  /// restarted from a checkpoint taken during it settles on to the same end.
  template <class OnSample, class Stop>
  double settle(OnSample&& on_sample, Stop&& stop) {
    const double m = mean_mass(), d = mean_diameter();
    const detail::Settled r = detail::settle_loop(
        s_, *solver_, [&] { return analysis::rest_measure(solver_->kinetic_energy(), solver_->size(), m, 9.81, d); },
        on_sample, stop);
    if (r.done) t_discharge_ = solver_->time();
    return r.rest;
  }

  /// One step of the discharge: DEM (and gas, heat), the screws take their share, the charger
  /// puts it back on top; on_charged(new_id, removed) carries tags over.
  template <class OnCharged>
  std::vector<Removed> discharge_step(OnCharged&& on_charged) {
    solver_->step();
    auto removed = screws_.apply(*solver_);
    charger_.apply(*solver_, removed, on_charged);
    return removed;
  }

  /// Mean descent speed of the bed under the set discharge rate, m/s: the rate over the solid
  /// density, solid fraction and the slot's horizontal section.
  double mean_descent_speed(double solid_fraction) const {
    const double rho = solver_->materials()[s_.species[0].material].density;
    return s_.discharge_rate / (rho * solid_fraction * s_.geometry.width * s_.geometry.depth);
  }

  double mean_mass() const {
    const auto& p = solver_->particles();
    return p.size() ? std::accumulate(p.mass.begin(), p.mass.end(), 0.0) / double(p.size()) : 0.0;
  }
  double mean_diameter() const {
    const auto& p = solver_->particles();
    return p.size() ? 2.0 * std::accumulate(p.radius.begin(), p.radius.end(), 0.0) / double(p.size()) : 0.0;
  }

 private:
  SlotStudySettings s_;
  Pattern pattern_;
  std::unique_ptr<solver_type> solver_;
  ScrewDischarge screws_;
  TopCharger<Pattern> charger_;
  double t_discharge_ = 0;
};

}  // namespace burden::scenes
