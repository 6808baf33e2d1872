// SPDX-License-Identifier: MIT
// burden: the slot study across ranks. DomainSlotStudy is scenes::SlotStudy (the same slot, pour,
// settling, gas, heat, screws and charger, from the same settings) on a parallel::DomainSolver:
// the particles cut into slabs along the height, the screws' candidates and the charger's burden
// surface gathered from every rank so that every rank makes the same picks and drops with the same
// random draws, the removals and additions collective. Its checkpoints are a serial SlotStudy's
// (either restarts the other's, on any rank count). SI units (m, s, kg, K).
//
// Only this header (and parallel/domain.hpp) knows of ranks: slot.hpp's ScrewDischarge and
// TopCharger ask their run through RunAccess, specialised here for a DomainSolver.
#pragma once
#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../analysis/bed.hpp"
#include "../io/checkpoint.hpp"
#include "../parallel/domain.hpp"
#include "slot_study.hpp"

namespace burden::scenes {

/// The screws and the charger on a DomainSolver: each rank scans its owned particles; the few
/// records they pick from are gathered to every rank (rank order, then sorted by the caller);
/// removal and addition are the DomainSolver's collective remove_if and add. Every call is
/// collective.
template <class Model, parallel::Comm C>
struct RunAccess<parallel::DomainSolver<Model, C>> {
  using S = parallel::DomainSolver<Model, C>;
  static const auto& store(const S& s) { return s.local().particles(); }
  static std::size_t scanned(const S& s) { return s.owned(); }
  static double dt(const S& s) { return s.local().settings().dt; }
  template <class T>
  static std::vector<T> all_gather(const S& s, std::vector<T> mine) {
    if (s.comm().size() == 1) return mine;
    parallel::Buffer b;
    parallel::Writer w(b);
    for (const T& v : mine) w.put(v);
    parallel::Buffer all;
    for (const parallel::Buffer& part : s.comm().gather(b)) all.insert(all.end(), part.begin(), part.end());
    s.comm().broadcast(all, 0);
    std::vector<T> out;
    out.reserve(all.size() / sizeof(T));
    parallel::Reader r(all);
    while (!r.done()) out.push_back(r.template get<T>());
    return out;
  }
  static double max(const S& s, double v) { return s.comm().max(v); }
  static void remove_ids(S& s, const std::vector<std::uint64_t>& sorted_ids) {
    s.remove_if([&](const auto& p, std::size_t i) { return std::binary_search(sorted_ids.begin(), sorted_ids.end(), p.id[i]); });
  }
  template <class Spec>
  static std::vector<std::uint64_t> add(S& s, const std::vector<Spec>& specs) { return s.add(specs); }
};

/// The slot study on ranks. Every rank constructs it with the same settings and calls the same
/// members in the same order (each is collective). Between pour() and the discharge, domain()
/// is the run: its totals(), thermal_energy(), gather(), owned_counts()...
template <class Model, parallel::Comm C = parallel::SerialComm, class Pattern = UniformMix>
class DomainSlotStudy {
 public:
  using domain_type = parallel::DomainSolver<Model, C>;
  using solver_type = Solver<Model>;
  static constexpr bool has_gas = solver_type::has_gas;
  static constexpr bool has_heat = solver_type::has_heat;

  DomainSlotStudy(C comm, SlotStudySettings s, MaterialTable materials, parallel::DomainOptions opt = {},
                  Pattern pattern = {})
      : comm_(std::move(comm)), s_(std::move(s)), materials_(std::move(materials)), opt_(std::move(opt)),
        pattern_(pattern), screws_(s_.geometry, s_.discharge_rate, s_.along_screw),
        charger_(s_.geometry, s_.seed + 1, pattern) {
    s_.validate();
    opt_.validate();
    charger_.feed_temperature = s_.feed_temperature;
  }

  /// Pour the burden (the serial study's spheres, ids and order) and cut it into slabs: builds
  /// the run. Collective.
  void pour() { build(detail::study_pour(s_, pattern_)); }

  /// Let the poured bed settle, as SlotStudy::settle (the rest measure from the totals over
  /// every rank, so every rank stops at the same step). Collective.
  template <class OnSample, class Stop>
  double settle(OnSample&& on_sample, Stop&& stop) {
    const parallel::Totals t0 = run().totals();
    const double m = t0.particles ? t0.mass / double(t0.particles) : 0.0;
    const double d = mean_diameter();
    auto& dom = run();
    struct Clock {  // what the settling loop asks of its run
      domain_type& d;
      void step() { d.step(); }
      std::uint64_t step_count() const { return d.local().step_count(); }
      double time() const { return d.local().time(); }
    } clock{dom};
    const detail::Settled r = detail::settle_loop(
        s_, clock,
        [&] {
          const parallel::Totals t = dom.totals();
          return analysis::rest_measure(t.kinetic_energy, static_cast<std::size_t>(t.particles), m, 9.81, d);
        },
        on_sample, stop);
    if (r.done) t_discharge_ = dom.local().time();
    return r.rest;
  }
  template <class OnSample>
  double settle(OnSample&& on_sample) {
    return settle(on_sample, [] { return false; });
  }

  /// One step of the discharge: DEM (and gas, heat) on every rank, the screws take their share,
  /// the charger puts it back on top; every rank gets the same list back and on_charged(new_id,
  /// removed) is called on every rank. Collective.
  template <class OnCharged>
  std::vector<Removed> discharge_step(OnCharged&& on_charged) {
    run().step();
    auto removed = screws_.apply(run());
    charger_.apply(run(), removed, on_charged);
    return removed;
  }

  domain_type& domain() { return run(); }
  const domain_type& domain() const { return run(); }
  bool poured() const noexcept { return dom_ != nullptr; }
  const SlotStudySettings& settings() const noexcept { return s_; }
  ScrewDischarge& screws() noexcept { return screws_; }
  const ScrewDischarge& screws() const noexcept { return screws_; }
  TopCharger<Pattern>& charger() noexcept { return charger_; }
  double discharge_start() const noexcept { return t_discharge_; }

  /// Mean sphere diameter over every rank, m. Collective.
  double mean_diameter() const {
    const auto& p = run().local().particles();
    double sum = 0;
    for (std::size_t i = 0; i < run().owned(); ++i) sum += 2.0 * p.radius[i];
    const double n = static_cast<double>(run().comm().sum(static_cast<std::int64_t>(run().owned())));
    return n > 0 ? run().comm().sum(sum) / n : 0.0;
  }

  /// Mass-weighted mean bed temperature over every rank, K. Collective.
  double mean_temperature() const requires(has_heat) {
    const auto& p = run().local().particles();
    const auto& T = p.template get<field::Temperature>();
    std::vector<double> s{0.0, 0.0};
    for (std::size_t i = 0; i < run().owned(); ++i) {
      s[0] += p.mass[i] * T[i];
      s[1] += p.mass[i];
    }
    run().comm().sum_in_place(s);
    return s[1] > 0 ? s[0] / s[1] : 0.0;
  }

  // ---- checkpoints: a serial SlotStudy's file (the whole domain and the "slot" section) ----

  /// Write the study to `path` (rank 0 writes; the screws and charger are the same on every
  /// rank), and `extra`'s sections, which rank 0 alone writes (a program's own accumulators:
  /// what rank 0 holds is what goes in the file). A SlotStudy, or a DomainSlotStudy on any rank
  /// count, restarts from it. Collective.
  std::size_t save(const std::string& path, const std::function<void(io::CheckpointWriter&)>& extra = {}) const {
    return run().save(path, [&](io::CheckpointWriter& w) {
      auto& out = w.section("slot");
      out.put(t_discharge_, s_.discharge_rate);
      screws_.save(out);
      charger_.save(out);
      if (extra) extra(w);
    });
  }
  /// Restart from a file of save() or of a serial SlotStudy of the same settings (the screws'
  /// rate comes from the file). Builds the run if pour() has not. `extra` reads the program's
  /// own sections on every rank; if it throws (on any rank), every rank throws and the study is
  /// left as it was. Collective.
  void load(const std::string& path, const std::function<void(const io::CheckpointReader&)>& extra = {}) {
    if (!dom_) build({});
    double t_discharge = 0, rate = 0;
    ScrewDischarge screws = screws_;
    TopCharger<Pattern> charger = charger_;
    dom_->load(path, [&](const io::CheckpointReader& r) {
      auto in = r.section("slot");
      in.get(t_discharge, rate);
      screws.load(in);
      charger.load(in);
      in.finish();
      if (extra) extra(r);
    });
    t_discharge_ = t_discharge;
    s_.discharge_rate = rate;
    screws_ = screws;
    charger_ = charger;
  }

 private:
  domain_type& run() const {
    if (!dom_) throw std::logic_error("burden: DomainSlotStudy: pour() or load() first");
    return *dom_;
  }

  void build(const std::vector<ParticleSpec>& specs) {
    const Settings st = detail::study_solver_settings(s_);
    parallel::DomainOptions opt = opt_;
    // the charger brings the poured sizes back; the ghosts must reach for the largest of them
    for (const Species& sp : s_.species) opt.max_radius = std::max(opt.max_radius, 0.5 * sp.diameter);
    if constexpr (has_gas)
      dom_ = std::make_unique<domain_type>(comm_, materials_, s_.geometry.walls(), st,
                                           detail::study_coupling<typename solver_type::coupling_type>(s_, st), specs, opt);
    else
      dom_ = std::make_unique<domain_type>(comm_, materials_, s_.geometry.walls(), st, specs, opt);
    dom_->set_checkpoint_composition_tail("; slot study");
  }

  C comm_;
  SlotStudySettings s_;
  MaterialTable materials_;
  parallel::DomainOptions opt_;
  Pattern pattern_;
  std::unique_ptr<domain_type> dom_;
  ScrewDischarge screws_;
  TopCharger<Pattern> charger_;
  double t_discharge_ = 0;
};

}  // namespace burden::scenes
