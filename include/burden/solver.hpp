// SPDX-License-Identifier: MIT
// burden: Solver<Model>, the DEM step. SI units throughout (m, s, kg, N, rad).
//
// One step (velocity Verlet, DESIGN.md "data flow"):
//   1. half kick of v and w with the forces of the last step, then drift of x;
//   2. neighbour lists rebuilt only when some particle moved more than half the skin
//      (positions wrapped, particles sorted by cell now and then; history survives both);
//   3. contact forces and torques, each pair once (Newton's third law exactly), then walls; the
//      normal damping reads the normal velocity at the step's end (the half-step velocity plus the
//      half kick the step began with), so damped contacts are second order in dt;
//   4. second half kick; a non-finite state stops the run and restores the last good state (on
//      ranks, parallel/domain.hpp: every rank, once the ranks agree);
//   5. the model's stages, in order (stage/stage.hpp): with heat mechanisms the thermal update
//      every heat interval (stage/heat.hpp), with a drag law the gas coupling every coupling
//      interval (stage/gas.hpp: porosity and drag to the mesh, one gas step, the fluid force back
//      to the particles, held over the next interval), then the model's own stages. A scene
//      without gas or heat compiles none of them.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#if defined(BURDEN_WITH_OPENMP) && defined(_OPENMP)
#include <omp.h>
#define BURDEN_OMP 1
#else
#define BURDEN_OMP 0
#endif

#include "boundary/box.hpp"
#include "boundary/walls.hpp"
#include "contact/batch.hpp"
#include "contact/law.hpp"
#include "core/eigen_threads.hpp"
#include "core/error.hpp"
#include "core/material.hpp"
#include "core/policy_name.hpp"
#include "core/timestep.hpp"
#include "fluid/coupling.hpp"
#include "heat/engine.hpp"
#include "model.hpp"
#include "neighbor/cell_grid.hpp"
#include "neighbor/neighbor_list.hpp"
#include "stage/gas.hpp"
#include "stage/heat.hpp"
#include "stage/stage.hpp"

namespace burden {

/// Scene-wide settings of a solver.
struct Settings {
  Box box;                          ///< domain; periodic axes wrap
  Vec3 gravity{0.0, -9.81, 0.0};    ///< m/s^2
  double dt = 1.0e-5;               ///< s (with auto_dt: used only while no particle bounds it)
  bool auto_dt = false;             ///< prepare() sets dt to TimeStepReport::recommended_dt()
  double skin = -1.0;               ///< Verlet skin, m; negative: 0.1 x the largest diameter
  double design_impact_speed = 5.0; ///< m/s, the fastest impact the dt check must survive
  bool check_time_step = true;      ///< refuse an unstable dt (ParameterError), warn above the fractions
  double max_initial_overlap = 0.05;///< initial overlaps above this fraction of the smaller radius are refused
  int sort_every = 20;              ///< sort particles by cell every this many list builds (0: never)
  std::uint64_t keep_state_every = 1000;  ///< steps between copies of the last good state (0: never)
  int threads = 0;                  ///< OpenMP threads (0: all); ignored without burden::openmp
  bool simd = true;                 ///< contact forces a vector of pairs at a time (core/lanes.hpp) where
                                    ///< every slot of the law allows it; false: one pair at a time (the
                                    ///< same forces to round-off, for checks)
  /// The force pass gathers the touching pairs first (and runs the law on them alone) while the
  /// last step's contacts are under this fraction of the listed pairs; above it, it runs the
  /// listed pairs in place. The forces are the same to the bit either way; only the speed
  /// differs (docs/performance.md: a dilute chute 1.2-1.7 times faster compacted, a settled bed
  /// 10-25 % slower). 0: never compact; above 1: always.
  double compact_below = 0.6;
  /// With particles of several materials, the force pass compacts whatever compact_below says and
  /// groups each chunk's touching pairs by material pair, so that a batch of lanes runs the law
  /// once rather than once per material pair among its lanes (docs/performance.md: the two-material
  /// ch. 5 slot 1.17 times faster). The same forces to the bit; false: as compact_below alone says.
  bool group_materials = true;
  heat::Settings heat;              ///< read only by a model with heat transfer
  /// The contact kinematics of builds before 2026-12-25 (dde0cf1): lever arms R - d/2 whatever
  /// the stiffnesses, the normal damping at the half-step velocity, no onset factor (first order
  /// in dt for heavily damped contacts; docs/accuracy.md). For restarting those builds' checkpoints
  /// and reproducing their runs to round-off, and for LAMMPS's conventions (its granular pair
  /// styles damp with the half-step velocity and turn about R - d/2).
  bool legacy_contact_kinematics = false;
  bool echo_warnings = true;        ///< also print each warning to std::cerr as it is raised
                                    ///< (Solver::warnings() keeps them all either way)

  void validate() const {
    box.validate();
    require("gravity", norm(gravity), Range::non_negative(), "m/s^2");
    require("dt", dt, Range::positive(), "s");
    if (!(skin < 0.0)) require("skin", skin, Range::positive(), "m");  // negative: automatic
    require("design_impact_speed", design_impact_speed, Range::positive(), "m/s");
    require("max_initial_overlap", max_initial_overlap, Range::closed(0.0, 1.0));
    require("sort_every", sort_every, Range::closed(0, 1e9));
    require("threads", threads, Range::closed(0, 4096));
    require("compact_below", compact_below, Range::non_negative());
    heat.validate();
  }
};

/// What add_particle takes.
struct ParticleSpec {
  Vec3 x;                       ///< m
  double radius = 0.03;         ///< m
  std::uint32_t material = 0;
  Vec3 v{};                     ///< m/s
  Vec3 w{};                     ///< rad/s
  bool frozen = false;          ///< a frozen particle never moves (infinite mass in contacts)
  double temperature = std::numeric_limits<double>::quiet_NaN();  ///< K; NaN: Settings::heat.initial_temperature
};

/// One current contact as a user reads it (Solver::contacts()).
struct ContactRecord {
  std::uint64_t id = 0;        ///< permanent id of particle i
  std::uint64_t partner = 0;   ///< permanent id of particle j; for a wall, its index in Walls
  bool wall = false;           ///< j is a wall
  double overlap = 0;          ///< m
  Vec3 normal{};               ///< unit normal from i's centre towards j
  double normal_speed = 0;     ///< v_rel . n, m/s (negative while approaching)
};

/// Per-step statistics of the contact loop.
struct ContactStats {
  std::size_t contacts = 0;        ///< particle-particle contacts
  std::size_t wall_contacts = 0;
  double max_overlap_ratio = 0.0;  ///< max overlap / (R_i + R_j) (walls: overlap / 2 R_i)
};

namespace detail {
/// A DEM-only solver holds no coupling, no mesh, no gas fields.
struct NoGasCoupling {};
template <class T, bool = T::has_gas>
struct coupling_of { using type = NoGasCoupling; };
template <class T>
struct coupling_of<T, true> {
  using porosity = std::conditional_t<std::is_void_v<typename T::porosity>, fluid::DividedVolume, typename T::porosity>;
  using part = std::conditional_t<std::is_void_v<typename T::gas_part>, fluid::WholeGrid, typename T::gas_part>;
  using type = fluid::Coupling<typename T::drag, porosity, T::grid::dim, heat::convection_t<typename T::heat>, part>;
};
/// A cold solver holds no thermal engine.
struct NoThermalEngine {};
template <class T, bool = T::has_heat>
struct thermal_of { using type = NoThermalEngine; };
template <class T>
struct thermal_of<T, true> { using type = heat::Engine<typename T::heat>; };
/// A contact's thermal history as it migrates between ranks (none without heat).
template <class E> struct carried_of { struct type { std::uint64_t key; }; };
template <class H> struct carried_of<heat::Engine<H>> { using type = typename heat::Engine<H>::carried_type; };
/// A model's stages in the order they run after the DEM step: heat before gas (the gas's held
/// heat is spent over its whole interval before the next exchange), then the model's own.
template <class Model, class Coupling, bool Convection>
struct stages_of {
  using T = ModelTraits<Model>;
  using type = join_t<std::conditional_t<T::has_heat, type_list<stage::Heat<typename T::heat>>, type_list<>>,
                      std::conditional_t<T::has_gas, type_list<stage::Gas<Coupling, Convection>>, type_list<>>,
                      typename T::stages>;
};
}  // namespace detail

template <class Model>
class Solver {
 public:
  using traits = ModelTraits<Model>;
  using law_type = typename traits::contact;
  using particles_type = typename traits::particles;
  using history_type = typename law_type::History;
  using pair_params = typename law_type::Pair;
  using coupling_type = typename detail::coupling_of<traits>::type;
  using thermal_type = typename detail::thermal_of<traits>::type;
  using carried_age_type = typename detail::carried_of<thermal_type>::type;
  static constexpr bool has_gas = traits::has_gas;
  static constexpr bool has_heat = traits::has_heat;
  static constexpr bool has_convection = has_heat && !std::is_void_v<heat::convection_t<typename traits::heat>>;
  static_assert(!has_convection || has_gas, "a convection law needs the gas: give the model a drag law and a grid");
  /// The built-in stages' types (only those the model has are in stages_type).
  using heat_stage = stage::Heat<typename traits::heat>;
  using gas_stage = stage::Gas<coupling_type, has_convection>;
  /// The stages the step runs after the DEM step, in order (stage/stage.hpp).
  using stages_type = typename detail::stages_of<Model, coupling_type, has_convection>::type;

  /// A scene without gas.
  Solver(MaterialTable materials, Walls walls, Settings settings, law_type law = {}) requires(!has_gas)
      : materials_(std::move(materials)), walls_(std::move(walls)), settings_(validated(std::move(settings))),
        law_(law), stages_(make_stages(detail::NoGasCoupling{})) {
    validate_scene();
  }
  /// A scene with gas: the coupling holds the mesh, the gas settings and the coupling interval.
  Solver(MaterialTable materials, Walls walls, Settings settings, coupling_type coupling, law_type law = {})
    requires(has_gas)
      : materials_(std::move(materials)), walls_(std::move(walls)), settings_(validated(std::move(settings))),
        law_(law), stages_(make_stages(std::move(coupling))) {
    validate_scene();
  }

  // ---- building the scene ----

  /// Add a particle; returns its permanent id. Throws ParameterError on bad input.
  std::uint64_t add_particle(const ParticleSpec& s) {
    require("particle.radius", s.radius, Range::positive(), "m");
    for (int k = 0; k < 3; ++k) {
      require("particle.x", s.x[k], Range::finite(), "m");
      require("particle.v", s.v[k], Range::finite(), "m/s");
      require("particle.w", s.w[k], Range::finite(), "rad/s");
    }
    materials_.check_index(s.material);
    if (materials_[s.material].rigid)
      throw ParameterError("particle.material", "parameter 'particle.material' = " + std::to_string(s.material) +
                                                    " is material '" + materials_[s.material].name +
                                                    "', which is rigid; allowed: a material that is not "
                                                    "(Material::rigid is for walls)");
    for (int k = 0; k < 3; ++k)
      if (!settings_.box.periodic[k] && !(s.x[k] >= settings_.box.lo[k] && s.x[k] <= settings_.box.hi[k])) {
        static const char* axis[3] = {"x", "y", "z"};
        std::ostringstream msg;
        msg << "parameter 'particle.x' = (" << s.x.x << ", " << s.x.y << ", " << s.x.z
            << ") m is outside the domain box along the bounded axis " << axis[k] << "; allowed: ["
            << settings_.box.lo[k] << ", " << settings_.box.hi[k] << "] m along " << axis[k];
        throw ParameterError("particle.x", msg.str());
      }
    const Material& m = materials_[s.material];
    const double mass = m.density * 4.0 / 3.0 * 3.141592653589793 * s.radius * s.radius * s.radius;
    if (!(mass > 0.0 && std::isfinite(mass) && std::isfinite(2.5 / (mass * s.radius * s.radius)))) {
      // a radius so small (or large) that its mass or moment of inertia under- or overflows
      std::ostringstream msg;
      msg << "parameter 'particle.radius' = " << s.radius << " m gives a sphere of material '" << m.name << "' ("
          << m.density << " kg/m^3) the mass " << mass << " kg and the moment of inertia "
          << 0.4 * mass * s.radius * s.radius << " kg m^2; allowed: a radius for which both are positive and finite";
      throw ParameterError("particle.radius", msg.str());
    }
    if (prepared_) {  // checked before anything changes: a refused particle leaves no trace
      check_new_radius(s.radius);
      check_new_time_step(s.material, s.radius);
    }
    const std::uint64_t id = next_id_++;
    if constexpr (has_heat) {
      const double T = std::isnan(s.temperature) ? settings_.heat.initial_temperature : s.temperature;
      require("particle.temperature", T, Range::temperature(), "K");
      p_.push_back(settings_.box.wrap(s.x), s.v, s.w, s.radius, mass, s.frozen, s.material, id);
      p_.template get<field::Temperature>().back() = T;
    } else {
      p_.push_back(settings_.box.wrap(s.x), s.v, s.w, s.radius, mass, s.frozen, s.material, id);
    }
    dirty_ = true;
    return id;
  }

  /// Remove every particle for which pred(index) is true; returns how many were removed.
  template <class Pred>
  std::size_t remove_if(Pred&& pred) {
    std::size_t removed = 0;
    for (std::size_t i = p_.size(); i-- > 0;)
      if (pred(i)) { p_.swap_remove(i); ++removed; }
    if (removed) dirty_ = true;
    return removed;
  }

  /// Validate the scene, check the time step, build the lists and compute the first forces.
  /// Called by the first step(); call it yourself to see the time-step report before running.
  void prepare() {
    if (settings_.skin < 0.0) {
      double rmax = 0;
      for (double r : p_.radius) rmax = std::max(rmax, r);
      skin_ = rmax > 0 ? 0.2 * rmax : 1e-3;
    } else {
      skin_ = settings_.skin;
    }
    build_pair_table();
    analyse_time_step();
    warn_mixing();
    check_periodic_lengths();
    rebuild();
    check_initial_overlaps();
    kick_.assign(p_.size(), Vec3{});  // the velocities are the step's end already
    compute_forces();
    static_assert(stage::all_stages<stages_type, StageHost>,
                  "each of Model::stages needs bool due(const Host&) const and void run(Host&) (stage/stage.hpp)");
    StageHost host(*this);
    stage::for_each(stages_, [&](auto& s) { stage::prepare(s, host); });
    prepared_ = true;
    keep_good_state();
  }

  // ---- running ----

  void step() {
    if (!prepared_) prepare();
    const double h = 0.5 * settings_.dt, dt = settings_.dt;
    const Vec3 g = settings_.gravity;
    const long n = static_cast<long>(owned_count());  // ghosts (parallel/) are never integrated
    const bool par = threaded();
    // half kick + drift, and the largest displacement since the last list build
    const auto& x0 = lists_.build_positions();
    const bool same = x0.size() == p_.size();
    const NearestImage image(settings_.box);
    double disp2 = 0.0;
    kick_.resize(p_.size());
    const bool predict = !settings_.legacy_contact_kinematics;
#if BURDEN_OMP
#pragma omp parallel for schedule(static) reduction(max : disp2) if (par) num_threads(threads_used())
#endif
    for (long i = 0; i < n; ++i) {
      const double im = p_.inv_mass[i];
      if (im == 0.0) {
        kick_[i] = Vec3{};
        continue;
      }
      const Vec3 k = h * (im * total_force(i) + g);
      kick_[i] = predict ? k : Vec3{};
      p_.v[i] += k;
      p_.w[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
      p_.x[i] += dt * p_.v[i];
      if (same) disp2 = std::max(disp2, norm2(image(p_.x[i] - x0[i])));
    }
    // two particles each moving half a skin could just touch: rebuild before that
    bool again = dirty_ || !same || disp2 > 0.25 * skin_ * skin_;
    if (exchange_) again = exchange_(again);  // parallel/: ranks agree, migrate, refresh ghosts
    if (again) rebuild();
    // a rebuild may have sorted the slots, and ghosts (parallel/) arrive with their owners' forces
    if (again || owned_count() < p_.size()) fill_kicks(again ? 0 : owned_count());
    compute_forces();
    const long n2 = static_cast<long>(owned_count());  // particles may have migrated (parallel/)
    long bad = n2;
#if BURDEN_OMP
#pragma omp parallel for schedule(static) reduction(min : bad) if (par) num_threads(threads_used())
#endif
    for (long i = 0; i < n2; ++i) {  // second half kick
      const double im = p_.inv_mass[i];
      if (im == 0.0) continue;
      p_.v[i] += h * (im * total_force(i) + g);
      p_.w[i] += (h * p_.inv_inertia[i]) * p_.torque[i];
      if (!(isfinite(p_.v[i]) && isfinite(p_.x[i]) && isfinite(p_.w[i]))) bad = std::min(bad, i);
    }
    (void)par;
    ++step_;
    time_ += settings_.dt;
    if (bad != n2) {
      if (!settle_) fail(static_cast<std::size_t>(bad));
      pending_ = failure_of(static_cast<std::size_t>(bad));  // parallel/: the ranks agree first
    }
    // parallel/: before a stage that communicates or a keep, every rank knows of a failure on any
    // (otherwise the next step's exchange agrees, on the rebuild's reduction)
    if (settle_ && stage_due()) settle_();
    StageHost host(*this);
    stage::for_each(stages_, [&](auto& s) {
      if (s.due(host)) s.run(host);
    });
    if (settings_.keep_state_every && step_ % settings_.keep_state_every == 0) keep_good_state();
  }

  /// Run n steps.
  void run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) step();
  }

  // ---- hooks for a domain-decomposed driver (parallel/domain.hpp); a serial run sets none ----

  /// Slots [first, size()) hold ghosts, copies of particles other ranks own: never integrated,
  /// their forces discarded, no ghost-ghost or ghost-wall pairs listed, no sorting while any.
  void set_ghost_begin(std::size_t first) noexcept { ghost_begin_ = first; dirty_ = true; }
  /// Slots [0, owned_count()) are this rank's own particles (all of them in a serial run).
  std::size_t owned_count() const noexcept { return std::min(ghost_begin_, p_.size()); }
  /// Called each step after the drift with whether this rank's lists need a rebuild; returns
  /// whether to rebuild (the driver makes the ranks agree and exchanges particles in between).
  void set_exchange(std::function<bool(bool)> fn) { exchange_ = std::move(fn); }
  /// The id the next add_particle gives, and setting it back: a collective add
  /// (DomainSolver::add) that one rank refused undoes every rank's additions, ids included.
  std::uint64_t next_id() const noexcept { return next_id_; }
  void set_next_id(std::uint64_t id) noexcept { next_id_ = id; }
  /// What a rank saw go non-finite, until the ranks agree (parallel/ only).
  struct Failure {
    std::uint64_t step = 0, id = 0;
    std::string field;
  };
  /// A non-finite state on any rank stops every rank at the same step, restored to the same last
  /// good state. `settle` (collective) makes the ranks agree on pending failures and, if any,
  /// calls stop_on_failure(); the Solver calls it at the end of a step that runs a heat or gas
  /// stage or keeps a good state, the driver at every other step's exchange (piggy-backed on its
  /// reduction) and after its last step. `driver` keeps (false) or restores (true) the driver's
  /// own state (slabs, ghost lists) with the good state. Without them a failure throws at once.
  void set_failure_agreement(std::function<void()> settle, std::function<void(bool)> driver) {
    settle_ = std::move(settle);
    driver_state_ = std::move(driver);
  }
  /// This rank's failure the ranks have not agreed on yet (none: empty).
  const std::optional<Failure>& failure_pending() const noexcept { return pending_; }
  /// The ranks agreed that rank `first` failed (`f` what it saw): restore the last good state and
  /// throw, this rank's own NonFiniteError if it failed, else RankFailureError naming `first`.
  [[noreturn]] void stop_on_failure(int first, const Failure& f) {
    const std::optional<Failure> mine = std::move(pending_);
    pending_.reset();
    restore_good_state();
    const std::uint64_t good = good_ ? good_->step : 0;
    if (mine) throw NonFiniteError(mine->step, mine->id, mine->field, good);
    throw RankFailureError(first, f.step, f.id, f.field, good);
  }
  /// Keep the good state now (the driver, after it restarted the ranks from a checkpoint).
  void keep_state() { keep_good_state(); }
  /// Per material, the smallest and largest radius of the whole domain (every rank's particles;
  /// INFINITY and 0 for a material nobody holds): the time-step analysis counts them with this
  /// store's own, so that every rank picks the whole scene's dt (auto_dt) and checks an added
  /// particle against the whole scene's sizes, as a serial run would. Empty: this store's only.
  void set_scene_sizes(std::vector<double> rmin, std::vector<double> rmax) {
    scene_rmin_ = std::move(rmin);
    scene_rmax_ = std::move(rmax);
  }
  /// With gas: the reductions that make each coupling step the whole domain's while this rank
  /// maps only its owned particles (fluid::SplitRanks; the mesh is replicated on every rank).
  void set_reduce_cells(fluid::SplitRanks ranks) requires(has_gas) { stage<gas_stage>().set_ranks(std::move(ranks)); }
  /// Contact histories (keyed by id pair, seen from the lower id) to restore at the next build:
  /// those a migrating particle brings along.
  template <class Pairs, class WallPairs>
  void carry_history(Pairs&& pairs, WallPairs&& wall_pairs) {
    lists_.carry(std::forward<Pairs>(pairs), std::forward<WallPairs>(wall_pairs));
  }
  /// Checkpoints of a decomposed run (DomainSolver::save): this solver, a copy of a rank's,
  /// becomes the whole domain, so that save() writes an ordinary serial checkpoint of it: the
  /// scene `whole` (the global box), the particles `p` of every rank, their positions at the last
  /// list build `x_build` and their pairs' histories (keyed by id pair, seen from the lower id);
  /// the clock stays this one's. The lists are built again at `x_build` as a serial run last built
  /// them (every pair the ranks listed, owned-owned or owned-ghost, is within the cutoff there),
  /// so a serial restart rebuilds when an uninterrupted serial run would.
  template <class Entries>
  void assemble(const Settings& whole, particles_type p, const std::vector<Vec3>& x_build, Entries pairs,
                Entries wall_pairs, const ContactStats& stats) {
    const double dt = settings_.dt;  // auto_dt may have chosen it
    settings_ = whole;
    settings_.dt = dt;
    p_ = std::move(p);
    exchange_ = {};
    settle_ = {};
    driver_state_ = {};
    ghost_begin_ = std::numeric_limits<std::size_t>::max();
    good_.reset();
    double rmax = 0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    grid_.build(settings_.box, x_build, std::max(2.0 * rmax + skin_, 1e-12));
    lists_ = {};
    lists_.carry(std::move(pairs), std::move(wall_pairs));
    lists_.build(settings_.box, walls_, x_build, p_.radius, p_.inv_mass, p_.id, grid_, skin_,
                 static_cast<std::size_t>(-1), threads_used());
    stats_ = stats;
    dirty_ = false;
    particle_types_ = 0;
  }
  /// Restarts of a decomposed run (DomainSolver::load): this rank's solver continues `whole`'s run
  /// (a serial solver that read the checkpoint of the whole domain) under the rank's `settings`:
  /// whole's clock (time, step, next id, skin, dt) and counters; with gas whole's gas and coupling
  /// (the caller drops what it holds per particle slot), with heat its thermal engine (the caller
  /// keeps the contact ages of its pairs) and the heat capacities. The particles are the caller's
  /// (with the checkpoint's forces, fluid forces and gas heat for the first half kick); the lists
  /// start empty and are built at the first step, which restores the histories carried in.
  void resume_from(const Solver& whole, const Settings& settings) {
    settings_ = settings;
    settings_.dt = whole.settings_.dt;
    time_ = whole.time_;
    step_ = whole.step_;
    next_id_ = whole.next_id_;
    skin_ = whole.skin_;
    builds_since_sort_ = whole.builds_since_sort_;
    stats_ = whole.stats_;
    dt_report_ = whole.dt_report_;
    dt_rmin_ = whole.dt_rmin_;  // the whole scene's sizes: an add is checked as the file's run would
    dt_rmax_ = whole.dt_rmax_;
    dt_count_ = whole.dt_count_;
    prepared_ = whole.prepared_;
    restore_stages(whole.kept_stages());  // the stages' state, not this rank's wiring of them
    StageHost host(*this);
    stage::for_each(stages_, [&](auto& s) { stage::loaded(s, host); });
    dirty_ = true;
    lists_ = {};
    good_.reset();
    pending_.reset();
    if (prepared_) build_pair_table();
  }
  /// Whether the lists and first forces exist (prepare() has run, or a prepared run was loaded).
  bool prepared() const noexcept { return prepared_; }
  /// The thermal update across ranks (heat/transfer.hpp's Halo): with one set, the update solves
  /// for the owned temperatures only, with the other ranks.
  void set_heat_halo(heat::Halo h) requires(has_heat) { stage<heat_stage>().set_halo(std::move(h)); }

  // ---- reading the state ----

  particles_type& particles() noexcept { return p_; }
  const particles_type& particles() const noexcept { return p_; }
  const Settings& settings() const noexcept { return settings_; }
  const MaterialTable& materials() const noexcept { return materials_; }
  const Walls& walls() const noexcept { return walls_; }
  const law_type& law() const noexcept { return law_; }
  /// Replace the contact law's own parameters mid-run (copies of one settled bed run with other
  /// laws): the per-pair table and the time-step analysis follow; the contact histories are kept.
  void set_law(law_type law) {
    law_ = std::move(law);
    if (prepared_) {
      build_pair_table();
      analyse_time_step();
    }
  }
  const NeighborList<history_type>& neighbors() const noexcept { return lists_; }
  double time() const noexcept { return time_; }
  std::uint64_t step_count() const noexcept { return step_; }
  double skin() const noexcept { return skin_; }
  const ContactStats& contact_stats() const noexcept { return stats_; }
  const TimeStepReport& time_step_report() const noexcept { return dt_report_; }
  /// Every warning raised so far, oldest first (printed as well unless Settings::echo_warnings is off).
  const std::vector<std::string>& warnings() const noexcept { return warnings_; }
  std::size_t size() const noexcept { return p_.size(); }
  /// The slot holding the particle of permanent id `id` (Particles::id), or none. Slots move when
  /// the store is sorted, particles are removed or a state is restored; this looks the id up again
  /// whenever the slot it remembers holds another. Not thread-safe (it keeps its index).
  std::optional<std::size_t> slot_of(std::uint64_t id) const {
    if (auto it = id_slot_.find(id); it != id_slot_.end() && it->second < p_.size() && p_.id[it->second] == id)
      return it->second;
    id_slot_.clear();
    id_slot_.reserve(p_.size());
    for (std::size_t i = 0; i < p_.size(); ++i) id_slot_.emplace(p_.id[i], static_cast<std::uint32_t>(i));
    if (auto it = id_slot_.find(id); it != id_slot_.end()) return it->second;
    return std::nullopt;
  }
  int threads() const noexcept { return threads_used(); }
  /// A stage of stages_type (a model's own stages' parameters are set through it).
  template <class S>
  S& stage() noexcept {
    return std::get<S>(stages_);
  }
  template <class S>
  const S& stage() const noexcept {
    return std::get<S>(stages_);
  }
  /// The gas phase and its coupling (only in a scene with gas).
  const coupling_type& coupling() const noexcept requires(has_gas) { return stage<gas_stage>().coupling(); }
  coupling_type& coupling() noexcept requires(has_gas) { return stage<gas_stage>().coupling(); }
  const auto& gas() const noexcept requires(has_gas) { return coupling().gas(); }
  /// The thermal engine: heat rates by mechanism, totals (only with heat).
  const thermal_type& thermal() const noexcept requires(has_heat) { return stage<heat_stage>().engine(); }
  thermal_type& thermal() noexcept requires(has_heat) { return stage<heat_stage>().engine(); }

  /// Translational plus rotational kinetic energy of the mobile particles, J.
  double kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < p_.size(); ++i) {
      if (p_.inv_mass[i] == 0.0) continue;
      const double m = p_.mass[i];
      e += 0.5 * m * norm2(p_.v[i]) + 0.2 * m * p_.radius[i] * p_.radius[i] * norm2(p_.w[i]);
    }
    return e;
  }
  /// Gravitational potential energy -m g.x of the mobile particles, J.
  double potential_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.inv_mass[i] != 0.0) e -= p_.mass[i] * dot(settings_.gravity, p_.x[i]);
    return e;
  }
  /// Elastic energy stored in the contacts (normal part), J.
  double contact_energy() const {
    double e = 0;
    for_each_contact([&](std::size_t, std::size_t, const contact::Geometry& g, const pair_params& pp) {
      e += law_.normal.potential(pp.n, g);
    });
    return e;
  }
  /// Total momentum of the mobile particles, kg m/s.
  Vec3 momentum() const {
    Vec3 s{};
    for (std::size_t i = 0; i < p_.size(); ++i)
      if (p_.inv_mass[i] != 0.0) s += p_.mass[i] * p_.v[i];
    return s;
  }

  /// The step of the last good state kept, and a restore to it (done automatically on failure).
  std::uint64_t good_state_step() const noexcept { return good_ ? good_->step : 0; }
  void restore_good_state() {
    if (!good_) return;
    p_ = good_->particles;
    lists_ = good_->lists;
    restore_stages(good_->stages);
    time_ = good_->time;
    step_ = good_->step;
    ghost_begin_ = good_->ghost_begin;
    if (driver_state_) driver_state_(true);
    dirty_ = true;
  }

  // ---- checkpoints (io/checkpoint.hpp: io::save_checkpoint, io::load_checkpoint) ----

  /// What a checkpoint of this model must match: contact law and history size, particle fields,
  /// drag law, porosity map and mesh dimension, heat mechanisms, the model's own stages. Two
  /// models of the same composition read each other's checkpoints. The text is that of earlier
  /// builds for every model they could build ("no gas", "no heat" where a built-in stage is absent).
  static std::string checkpoint_composition() {
    std::string s = "burden::Solver; contact " + policy_name<law_type>() + " (history " +
                    std::to_string(HistoryArray<history_type>::stored ? sizeof(history_type) : 0) +
                    " bytes); fields [" + particles_type::field_names() + "]";
    if constexpr (has_gas) s += gas_stage::composition();
    else s += "; no gas";
    if constexpr (has_heat) s += heat_stage::composition();
    else s += "; no heat";
    stage::for_each_type<typename traits::stages>([&]<class S>() { s += stage::composition<S>(); });
    return s;
  }

  /// Write the state as sections of `w` (an io::CheckpointWriter): "scene" (the shape a reader
  /// checks), "solver" (time, step, counters), "particles", "contacts", then the stages' own (with
  /// heat "heat", with gas "gas" and "coupling"). The last good state is not written (a restart
  /// keeps a new one).
  template <class W>
  void save(W& w) const {
    auto& sc = w.section("scene");
    sc.put(settings_.dt, settings_.box.lo, settings_.box.hi, settings_.box.periodic, settings_.gravity,
           static_cast<std::uint64_t>(materials_.size()), static_cast<std::uint64_t>(walls_.count()));
    for (std::size_t k = 0; k < materials_.size(); ++k) sc.put(materials_[k].density);
    w.section("solver").put(time_, step_, next_id_, skin_, builds_since_sort_, prepared_, dirty_, stats_);
    auto& ps = w.section("particles");
    ps.reserve(p_.size() * particles_type::bytes_per_particle() + 1024);
    ps.put(static_cast<std::uint64_t>(p_.size()));
    p_.for_each_array([&](const auto& a) { ps.put(a); });
    lists_.save(w.section("contacts").reserve(lists_.pair_count() * (4 + sizeof(history_type)) +
                                              p_.size() * (4 + 8 + sizeof(Vec3)) + 1024));
    stage::for_each(stages_, [&](const auto& s) { stage::save(s, w); });
  }

  /// The box of the scene a checkpoint holds (its "scene" section, through `r`: an
  /// io::CheckpointReader or PrefixedReader), before any solver is built: a program whose box
  /// follows from defaults that changed between builds can build the file's
  /// (examples/heat_study.hpp, keep_checkpoint_headroom).
  template <class R>
  static Box checkpoint_box(const R& r) {
    auto sc = r.section("scene");
    double dt = 0;
    Box b;
    sc.get(dt, b.lo, b.hi, b.periodic);
    return b;
  }

  /// Read the state from `r` (an io::CheckpointReader) into this solver, which must be built as
  /// the checkpointed one was (materials, walls, settings, mesh). Throws CheckpointError naming
  /// the section on any mismatch; the state changes only once every section has been read.
  template <class R>
  void load(const R& r) {
    auto sc = r.section("scene");
    static const char* axis[3] = {"x", "y", "z"};
    sc.expect("dt, s", settings_.dt);
    for (int k = 0; k < 3; ++k) sc.expect(std::string("box lower corner, m, along ") + axis[k], settings_.box.lo[k]);
    for (int k = 0; k < 3; ++k) sc.expect(std::string("box upper corner, m, along ") + axis[k], settings_.box.hi[k]);
    for (int k = 0; k < 3; ++k) sc.expect(std::string("box periodic along ") + axis[k], settings_.box.periodic[k]);
    for (int k = 0; k < 3; ++k) sc.expect(std::string("gravity, m/s^2, along ") + axis[k], settings_.gravity[k]);
    sc.expect("materials", static_cast<std::uint64_t>(materials_.size()));
    sc.expect("walls", static_cast<std::uint64_t>(walls_.count()));
    for (std::size_t k = 0; k < materials_.size(); ++k)
      sc.expect("density of material " + std::to_string(k) + " ('" + materials_[k].name + "'), kg/m^3",
                materials_[k].density);
    sc.finish();
    Solver t = *this;  // read into a copy: a bad section leaves this solver as it was
    t.good_.reset();
    t.pending_.reset();
    auto so = r.section("solver");
    so.get(t.time_, t.step_, t.next_id_, t.skin_, t.builds_since_sort_, t.prepared_, t.dirty_, t.stats_);
    so.finish();
    auto ps = r.section("particles");
    const auto n = ps.template read<std::uint64_t>();
    t.p_.for_each_array([&](auto& a) {
      ps.get(a);
      if (a.size() != n)
        ps.fail("a particle array holds " + std::to_string(a.size()) + " values for " + std::to_string(n) + " particles");
    });
    ps.finish();
    for (std::size_t i = 0; i < t.p_.size(); ++i)
      if (t.p_.material[i] >= materials_.size())
        ps.fail("particle id " + std::to_string(t.p_.id[i]) + " has material " + std::to_string(t.p_.material[i]) +
                "; this scene has " + std::to_string(materials_.size()) + " materials");
    auto cs = r.section("contacts");
    t.lists_.load(cs);
    cs.finish();
    // lists built for other particles than these (and not due for a rebuild) are another run's
    if (t.prepared_ && !t.dirty_ && (t.lists_.offset.size() != n + 1 || t.lists_.build_positions().size() != n))
      cs.fail("the lists were built for " + std::to_string(t.lists_.build_positions().size()) + " particles, the "
              "checkpoint holds " + std::to_string(n));
    stage::for_each(t.stages_, [&](auto& s) { stage::load(s, r); });
    *this = std::move(t);
    if (prepared_) {  // what prepare() derives from the scene, without touching the state
      build_pair_table();
      analyse_time_step();
      StageHost host(*this);
      stage::for_each(stages_, [&](auto& s) { stage::loaded(s, host); });
      keep_good_state();
    }
  }

  /// Every current contact (particle pairs in list order, then wall contacts), by permanent id.
  std::vector<ContactRecord> contacts() const {
    std::vector<ContactRecord> out;
    for_each_contact([&](std::size_t i, std::size_t j, const contact::Geometry& g, const pair_params&) {
      const bool wall = j >= p_.size();
      out.push_back({p_.id[i], wall ? j - p_.size() : p_.id[j], wall, g.overlap, g.n, g.v_n});
    });
    return out;
  }

  /// Visit every current particle-particle contact as (i, j, geometry, pair params); j is the
  /// partner index, or walls() index + size() for a wall.
  template <class Fn>
  void for_each_contact(Fn&& fn) const {
    const std::size_t nm = materials_.size();
    for (std::size_t i = 0; i < p_.size() && i + 1 < lists_.offset.size(); ++i)
      for (std::uint32_t k = lists_.offset[i]; k < lists_.offset[i + 1]; ++k) {
        const std::uint32_t j = lists_.partner[k];
        contact::Geometry g;
        if (pair_geometry(i, j, g)) fn(i, j, g, pair_tab_[p_.material[i] * nm + p_.material[j]]);
      }
    for (std::size_t k = 0; k < lists_.wall_pair_count(); ++k) {
      const std::uint32_t i = lists_.wall_particle[k];
      contact::Geometry g;
      double ai;
      if (wall_geometry(i, lists_.wall_index[k], g, ai))
        fn(i, p_.size() + lists_.wall_index[k], g, pair_tab_[p_.material[i] * nm + walls_.material(lists_.wall_index[k])]);
    }
  }

 private:
  using stages_tuple = typename stage::tuple_of<stages_type>::stages;
  using kept_tuple = typename stage::tuple_of<stages_type>::kept;

 public:
  /// What a stage may read and touch of the solver when it runs (stage/stage.hpp).
  class StageHost {
   public:
    static constexpr bool has_gas = Solver::has_gas;
    static constexpr bool has_heat = Solver::has_heat;
    explicit StageHost(Solver& s) noexcept : s_(s) {}
    particles_type& particles() noexcept { return s_.p_; }
    const particles_type& particles() const noexcept { return s_.p_; }
    const MaterialTable& materials() const noexcept { return s_.materials_; }
    const Walls& walls() const noexcept { return s_.walls_; }
    const Settings& settings() const noexcept { return s_.settings_; }
    const NeighborList<history_type>& lists() const noexcept { return s_.lists_; }
    double skin() const noexcept { return s_.skin_; }
    double time() const noexcept { return s_.time_; }     ///< s, at the end of the step just done
    std::uint64_t step() const noexcept { return s_.step_; }  ///< the steps done, this one counted
    std::size_t owned_count() const noexcept { return s_.owned_count(); }
    int threads() const noexcept { return s_.threads_used(); }
    /// The gas, which the heat stage reads at each particle.
    const coupling_type& coupling() const noexcept requires(has_gas) { return s_.coupling(); }
    /// J/(kg K) per material, which the gas stage's heat exchange reads.
    const std::vector<double>& heat_capacities() const noexcept requires(has_heat) {
      return s_.template stage<heat_stage>().heat_capacities();
    }
    template <class S>
    S& stage() noexcept {
      return s_.template stage<S>();
    }
    /// A failing stage restores the last good state (the particles, the lists and every stage's
    /// kept part) before it throws.
    void restore_good_state() { s_.restore_good_state(); }
    std::uint64_t good_state_step() const noexcept { return s_.good_state_step(); }

   private:
    Solver& s_;
  };

 private:
  struct GoodState {
    particles_type particles;
    NeighborList<history_type> lists;
    kept_tuple stages;
    double time;
    std::uint64_t step;
    std::size_t ghost_begin;  ///< parallel/: the store's ghosts then
  };

  static Settings validated(Settings s) {
    s.validate();
    return s;
  }
  /// The stages, each built from what it needs: the gas stage from the coupling, the heat stage
  /// from the heat settings, a model's own from the settings where it takes them.
  template <class C>
  stages_tuple make_stages(C&& coupling) const {
    auto make = [&]<class S>() {
      if constexpr (std::is_same_v<S, gas_stage> && has_gas) return S(std::forward<C>(coupling));
      else if constexpr (std::is_same_v<S, heat_stage> && has_heat) return S(settings_.heat);
      else if constexpr (std::is_constructible_v<S, const Settings&>) return S(settings_);
      else return S{};
    };
    return [&]<class... S>(type_list<S...>*) { return stages_tuple{make.template operator()<S>()...}; }(
        static_cast<stages_type*>(nullptr));
  }
  kept_tuple kept_stages() const {
    return [&]<std::size_t... I>(std::index_sequence<I...>) { return kept_tuple{stage::keep(std::get<I>(stages_))...}; }(
        std::make_index_sequence<std::tuple_size_v<stages_tuple>>{});
  }
  void restore_stages(const kept_tuple& k) {
    stage::for_each_kept(stages_, k, [](auto& s, const auto& kept) { stage::restore(s, kept); });
  }

  void validate_scene() {
    require("materials count", static_cast<double>(materials_.size()), Range::closed(1, 65535));
    walls_.validate(materials_.size());
  }

  /// Contact force plus, with gas, the fluid force held since the last exchange.
  BURDEN_INLINE Vec3 total_force(long i) const noexcept {
    if constexpr (has_gas) return p_.f[i] + p_.template get<field::FluidForce>()[i];
    else return p_.f[i];
  }

  /// The threaded paths pay off only for enough particles.
  bool threaded() const noexcept { return threads_used() > 1 && p_.size() >= 2048; }

  int threads_used() const noexcept {
#if BURDEN_OMP
    return settings_.threads > 0 ? settings_.threads : omp_get_max_threads();
#else
    return 1;
#endif
  }

  void build_pair_table() {
    const std::size_t nm = materials_.size();
    pair_tab_.resize(nm * nm);
    share_tab_.resize(nm * nm);
    for (std::size_t a = 0; a < nm; ++a)
      for (std::size_t b = 0; b < nm; ++b) {
        const MaterialPair m = materials_.pair(a, b);
        pair_tab_[a * nm + b] = law_.pair(m);
        if constexpr (requires { pair_tab_[0].n.onset; })  // the normal law's onset factor
          pair_tab_[a * nm + b].n.onset = !settings_.legacy_contact_kinematics;
        share_tab_[a * nm + b] = settings_.legacy_contact_kinematics ? 0.5 : m.share;
      }
  }

  /// Rayleigh time, Hertz contact time and the stability bound over every pair of particle
  /// materials and sizes present (and particle-wall pairs) at the design impact speed.
  /// `extra`: a particle about to be added after prepare() (its material and radius) counted in,
  /// and dt then never changed (auto_dt applies at prepare() only).
  void analyse_time_step(std::optional<std::pair<std::size_t, double>> extra = std::nullopt) {
    const std::size_t nm = materials_.size();
    std::vector<double> rmin(nm, INFINITY), rmax(nm, 0.0);
    std::vector<std::size_t> count(nm, 0);  // a pair of one material needs two of its particles
    for (std::size_t i = 0; i < p_.size(); ++i) {
      rmin[p_.material[i]] = std::min(rmin[p_.material[i]], p_.radius[i]);
      rmax[p_.material[i]] = std::max(rmax[p_.material[i]], p_.radius[i]);
      ++count[p_.material[i]];
    }
    if (scene_rmin_.size() == nm && scene_rmax_.size() == nm)  // parallel/: the other ranks' sizes
      for (std::size_t a = 0; a < nm; ++a) {
        rmin[a] = std::min(rmin[a], scene_rmin_[a]);
        rmax[a] = std::max(rmax[a], scene_rmax_[a]);
        if (scene_rmax_[a] > 0.0) count[a] += 2;  // their counts are not known here: assume they meet
      }
    if (extra) {
      rmin[extra->first] = std::min(rmin[extra->first], extra->second);
      rmax[extra->first] = std::max(rmax[extra->first], extra->second);
      ++count[extra->first];
    }
    TimeStepReport r;
    r.dt = settings_.dt;
    r.impact_speed = settings_.design_impact_speed;
    r.rayleigh_time = r.contact_time = r.largest_stable_dt = INFINITY;
    const double v = settings_.design_impact_speed;
    auto consider = [&](std::size_t ma, double ra, std::size_t mb, double rb, bool wall) {
      const double vol = 4.0 / 3.0 * 3.141592653589793;
      const double mass_a = materials_[ma].density * vol * ra * ra * ra;
      const double m_eff = wall ? mass_a : 1.0 / (1.0 / mass_a + 1.0 / (materials_[mb].density * vol * rb * rb * rb));
      const double r_eff = wall ? ra : ra * rb / (ra + rb);
      const auto& pp = pair_tab_[ma * nm + mb].n;
      r.contact_time = std::min(r.contact_time, law_.normal.contact_time(pp, m_eff, r_eff, v));
      r.largest_stable_dt = std::min(r.largest_stable_dt, law_.normal.max_stable_dt(pp, m_eff, r_eff, v));
    };
    for (std::size_t a = 0; a < nm; ++a) {
      if (rmax[a] == 0.0) continue;
      r.rayleigh_time = std::min(r.rayleigh_time, rayleigh_time(materials_[a], rmin[a]));
      for (std::size_t b = 0; b < nm; ++b) {
        if (rmax[b] == 0.0 || (a == b && count[a] < 2)) continue;  // only pairs that can meet
        for (double ra : {rmin[a], rmax[a]})
          for (double rb : {rmin[b], rmax[b]}) consider(a, ra, b, rb, false);
      }
      for (std::size_t k = 0; k < walls_.count(); ++k)
        for (double ra : {rmin[a], rmax[a]}) consider(a, ra, walls_.material(k), 0.0, true);
    }
    if (!extra && settings_.auto_dt && std::isfinite(r.recommended_dt()) && r.recommended_dt() > 0.0)
      settings_.dt = r.dt = r.recommended_dt();
    dt_count_ = count;
    if (!settings_.check_time_step || !std::isfinite(r.largest_stable_dt)) {
      dt_report_ = r;
      dt_rmin_ = std::move(rmin);
      dt_rmax_ = std::move(rmax);
      return;
    }
    if (settings_.dt > r.largest_stable_dt)
      throw UnstableTimeStepError(settings_.dt, r.largest_stable_dt,
                                  "velocity Verlet on the stiffest contact at the design impact speed of " +
                                      std::to_string(v) + " m/s; " + r.str() +
                                      (extra ? "; the particle added after prepare() (material '" +
                                                   materials_[extra->first].name + "', radius " +
                                                   std::to_string(extra->second) + " m) is not added"
                                             : std::string("; or let Settings::auto_dt = true derive dt")));
    dt_report_ = r;
    dt_rmin_ = std::move(rmin);
    dt_rmax_ = std::move(rmax);
    if (r.warn()) {
      warnings_.push_back("time step: " + r.str() + "; burden warns above " +
                          std::to_string(int(100 * TimeStepReport::warn_fraction_rayleigh)) +
                          " % of the Rayleigh time or below " +
                          std::to_string(int(TimeStepReport::warn_steps_per_contact)) + " steps per contact");
      if (settings_.echo_warnings) std::cerr << "burden: warning: " << warnings_.back() << '\n';
    }
  }

  /// A warning for each pair of materials that can meet (particles' with each other and with the
  /// walls') and took the mean of two differing values for want of an override
  /// (MaterialTable::mixed_by_mean): a sphere's restitution set alone is otherwise averaged with
  /// the wall's unannounced.
  /// Called after analyse_time_step(), whose per-material counts (the other ranks' included) say
  /// which materials the particles have.
  void warn_mixing() {
    const std::size_t nm = materials_.size();
    std::vector<char> particles(nm, 0), walls(nm, 0);
    for (std::size_t a = 0; a < nm && a < dt_count_.size(); ++a) particles[a] = dt_count_[a] > 0;
    for (std::size_t k = 0; k < walls_.count(); ++k) walls[walls_.material(k)] = 1;
    for (std::size_t a = 0; a < nm; ++a)
      for (std::size_t b = a + 1; b < nm; ++b) {
        if (!((particles[a] && (particles[b] || walls[b])) || (particles[b] && walls[a]))) continue;
        const std::string mixed = materials_.mixed_by_mean(a, b);
        if (mixed.empty()) continue;
        warnings_.push_back("materials '" + materials_[a].name + "' and '" + materials_[b].name + "' meet with " +
                            mixed + " (MaterialTable::set_pair gives a pair its own values)");
        if (settings_.echo_warnings) std::cerr << "burden: warning: " << warnings_.back() << '\n';
      }
  }

  /// A particle added mid-run whose material and size lie outside those prepare() analysed (a
  /// smaller or a larger sphere has a shorter contact) is checked against dt before it is added.
  void check_new_time_step(std::size_t material, double r) {
    // a second particle of a material makes a pair type the analysis had no reason to consider
    const bool first_pair = material < dt_count_.size() && dt_count_[material] < 2;
    if (!first_pair && material < dt_rmin_.size() && r >= dt_rmin_[material] && r <= dt_rmax_[material]) return;
    analyse_time_step(std::pair<std::size_t, double>{material, r});
  }

  void check_new_radius(double r) {
    const double cutoff = 2.0 * r + skin_;
    for (int k = 0; k < 3; ++k)
      if (settings_.box.periodic[k] && settings_.box.length(k) < 2.0 * cutoff)
        require("particle.radius", r, Range::open(0, 0.5 * (settings_.box.length(k) / 2.0 - skin_)), "m");
  }

  void check_periodic_lengths() {
    double rmax = 0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    const double cutoff = 2.0 * rmax + skin_;
    static const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (settings_.box.periodic[k])
        require(std::string("box length along periodic ") + axis[k], settings_.box.length(k),
                Range::open(2.0 * cutoff, INFINITY), "m (more than twice the largest diameter plus skin)");
  }

  void check_initial_overlaps() {
    for (std::size_t i = 0; i < p_.size(); ++i)
      for (std::uint32_t k = lists_.offset[i]; k < lists_.offset[i + 1]; ++k) {
        const std::uint32_t j = lists_.partner[k];
        const double d = norm(settings_.box.separation(p_.x[i], p_.x[j]));
        const double ov = p_.radius[i] + p_.radius[j] - d;
        const double rs = std::min(p_.radius[i], p_.radius[j]);
        if (ov > settings_.max_initial_overlap * rs)
          throw ParameterError("initial overlap",
                               "parameter 'initial overlap' of particles " + std::to_string(p_.id[i]) + " and " +
                                   std::to_string(p_.id[j]) + " = " + std::to_string(ov / rs) +
                                   " of the smaller radius is out of range; allowed: [0, " +
                                   std::to_string(settings_.max_initial_overlap) + "] (Settings::max_initial_overlap)");
      }
    for (std::size_t k = 0; k < lists_.wall_pair_count(); ++k) {
      const std::uint32_t i = lists_.wall_particle[k];
      const WallHit hit = walls_.hit(lists_.wall_index[k], p_.x[i]);
      const double ov = p_.radius[i] - hit.distance;
      if (std::isfinite(ov) && ov > settings_.max_initial_overlap * p_.radius[i])
        throw ParameterError("initial overlap",
                             "parameter 'initial overlap' of particle " + std::to_string(p_.id[i]) + " with wall " +
                                 std::to_string(lists_.wall_index[k]) + " = " + std::to_string(ov / p_.radius[i]) +
                                 " of its radius is out of range; allowed: [0, " +
                                 std::to_string(settings_.max_initial_overlap) + "] (Settings::max_initial_overlap)");
    }
  }

  void rebuild() {
    for (auto& x : p_.x) x = settings_.box.wrap(x);
    double rmax = 0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    const double cell = std::max(2.0 * rmax + skin_, 1e-12);
    grid_.build(settings_.box, p_.x, cell);
    if (settings_.sort_every > 0 && ghost_begin_ >= p_.size() &&
        builds_since_sort_++ % static_cast<unsigned>(settings_.sort_every) == 0) {
      p_.permute(grid_.cell_order());
      grid_.build(settings_.box, p_.x, cell);
    }
    lists_.build(settings_.box, walls_, p_.x, p_.radius, p_.inv_mass, p_.id, grid_, skin_, owned_count(),
                 threaded() ? threads_used() : 1);
    dirty_ = false;
    particle_types_ = 0;
  }

  /// What the contact state needs of one particle (R = double), or of one particle per lane.
  template <class R>
  struct BasicSide {
    BasicVec3<R> v, w;
    R r, inv_mass, inv_inertia, T;
    BasicVec3<R> kick;  ///< the half kick of the step's start (kick_), m/s
  };
  using Side = BasicSide<double>;
  BURDEN_INLINE Side side(std::size_t i) const noexcept {
    const std::uint32_t idx = static_cast<std::uint32_t>(i);
    return side_of<double>(&idx);
  }
  /// The sides of particles idx[0 .. width<R>), gathered lane by lane.
  template <class R>
  BURDEN_INLINE BasicSide<R> side_of(const std::uint32_t* idx) const noexcept {
    return side_of<R>(idx, gather<R>(p_.radius, idx));
  }
  template <class R>
  BURDEN_INLINE BasicSide<R> side_of(const std::uint32_t* idx, const R& radius) const noexcept {
    BasicSide<R> o{gather<R>(p_.v, idx), gather<R>(p_.w, idx), radius, gather<R>(p_.inv_mass, idx),
                   gather<R>(p_.inv_inertia, idx), R(0), gather<R>(kick_, idx)};
    if constexpr (has_heat) o.T = gather<R>(p_.template get<field::Temperature>(), idx);
    return o;
  }
  template <class R>
  BURDEN_INLINE static R gather(const std::vector<double>& a, const std::uint32_t* idx) noexcept {
    return lanes::generate<R>([&](std::size_t l) { return a[idx[l]]; });
  }
  template <class R>
  BURDEN_INLINE static BasicVec3<R> gather(const std::vector<Vec3>& a, const std::uint32_t* idx) noexcept {
    return {lanes::generate<R>([&](std::size_t l) { return a[idx[l]].x; }),
            lanes::generate<R>([&](std::size_t l) { return a[idx[l]].y; }),
            lanes::generate<R>([&](std::size_t l) { return a[idx[l]].z; })};
  }

  /// The contact state of touching particles a (i) and b (j) at separation d (nearest image),
  /// |d| = dist; the lever arms a_i, a_j come back too (the torques need them). `share`: the part
  /// of the overlap in i's surface (MaterialPair::share). One form for one contact and for one
  /// contact per lane.
  template <class R>
  BURDEN_INLINE contact::BasicGeometry<R> pair_state(const BasicSide<R>& a, const BasicSide<R>& b,
                                                     const BasicVec3<R>& d, const R& dist, const R& share,
                                                     R& ai, R& aj) const noexcept {
    const R rs = a.r + b.r;
    contact::BasicGeometry<R> g;
    g.overlap = rs - dist;
    // one division for three (the divider's throughput bounds the vector pass): 1/|d|,
    // R* = R_i R_j / (R_i + R_j) and m* = 1 / (1/m_i + 1/m_j)
    const auto apart = dist > 0.0;
    const R dd = lanes::select(apart, dist, 1.0), im = a.inv_mass + b.inv_mass;
    const R q = 1.0 / (dd * rs * im);
    g.n = lanes::select(apart, (rs * im * q) * d, BasicVec3<R>{R(1), R(0), R(0)});
    ai = a.r - share * g.overlap;
    aj = b.r - (1.0 - share) * g.overlap;
    g.r_eff = a.r * b.r * (dd * im * q);
    g.m_eff = dd * rs * q;
    g.inv_inertia = a.inv_inertia + b.inv_inertia;
    g.v_rel = b.v - a.v - cross(ai * a.w + aj * b.w, g.n);
    const R vn_half = dot(g.v_rel, g.n);
    g.v_t = g.v_rel - vn_half * g.n;
    g.v_n = vn_half + dot(b.kick - a.kick, g.n);  // spin adds nothing along n
    g.w_rel = a.w - b.w;
    g.dt = R(settings_.dt);
    if constexpr (has_heat) g.temperature = 0.5 * (a.T + b.T);
    return g;
  }

  /// The state of a listed pair between steps (the velocities are the step's end: no kick).
  bool pair_geometry(std::size_t i, std::size_t j, contact::Geometry& g) const noexcept {
    const Vec3 d = settings_.box.separation(p_.x[i], p_.x[j]);
    const double rs = p_.radius[i] + p_.radius[j], d2 = norm2(d);
    if (d2 >= rs * rs) return false;
    double ai, aj;
    Side a = side(i), b = side(j);
    a.kick = b.kick = Vec3{};
    g = pair_state(a, b, d, std::sqrt(d2), share_tab_[p_.material[i] * materials_.size() + p_.material[j]], ai, aj);
    return true;
  }

  /// Particle i against wall `wall`; `ai`, the lever arm, comes back. `in_step`: inside a step's
  /// force pass, where the normal velocity is predicted to the step's end (between steps it is
  /// there already).
  bool wall_geometry(std::size_t i, std::size_t wall, contact::Geometry& g, double& ai,
                     bool in_step = false) const noexcept {
    const WallHit hit = walls_.hit(wall, p_.x[i]);
    const double ri = p_.radius[i];
    if (!(hit.distance < ri)) return false;
    g.overlap = ri - hit.distance;
    g.n = -hit.normal;
    ai = ri - share_tab_[p_.material[i] * materials_.size() + walls_.material(wall)] * g.overlap;
    g.r_eff = ri;
    g.m_eff = p_.mass[i];
    g.inv_inertia = p_.inv_inertia[i];
    g.v_rel = -p_.v[i] - cross(ai * p_.w[i], g.n);
    const double vn_half = dot(g.v_rel, g.n);
    g.v_t = g.v_rel - vn_half * g.n;
    g.v_n = in_step ? vn_half - dot(kick_[i], g.n) : vn_half;
    g.w_rel = p_.w[i];
    g.dt = settings_.dt;
    if constexpr (has_heat) g.temperature = p_.template get<field::Temperature>()[i];
    return true;
  }

  // ---- the contact forces: two passes (docs/design.md, "Data layout and the step") ----
  // 1. over the listed pairs, a chunk at a time: (a) which touch (a distance test, lanes wide),
  //    their list positions compacted in list order, the others' histories cleared; (b) the
  //    touching ones a batch of lanes::width<R> at a time (any owners): geometry and law per lane,
  //    each pair's force and its torques on i and j into pair_out_, the histories updated;
  //    2. per particle, its pairs' forces summed in one fixed order (its own pairs, then those it
  //    is the partner of). No pair writes another's slot and no particle another's, so threads
  //    share nothing, and the forces do not depend on the thread count. Compacting first keeps
  //    the law's lanes full where most listed pairs are apart (a dilute flow lists ~3 for each
  //    contact), and a pair's lane does not change its arithmetic.

  /// Whether the lane path is compiled: every slot of the law runs on lanes::Lane.
  static constexpr bool lane_law = lanes::width<lanes::Lane> > 1 && law_type::template runs_on<lanes::Lane>;

  /// Per touching pair: the force on i and the torques on i and j. Blocks of W results (the
  /// pass's lane count), each block 9 rows of W: a batch stores whole vectors, and pass 2 finds one
  /// pair's 9 values in one block of 9 W doubles (adjacent cache lines) rather than in 9 distant
  /// rows. A chunk's results lie where its pairs start, compacted; `at_pair` says where each
  /// listed pair's are, a pair that is apart pointing at one block of zeros past them all.
  struct PairOut {
    std::vector<double> data;
    std::vector<std::uint32_t> at_pair;
    std::uint32_t zero = 0;  ///< the zero block's position: a multiple of every pass's W
    void resize(std::size_t pairs) {
      constexpr std::size_t Wl = lanes::width<lanes::Lane>;
      zero = static_cast<std::uint32_t>((pairs / Wl + 1) * Wl);
      const std::size_t n = 9 * (static_cast<std::size_t>(zero) + Wl);
      if (data.size() < n) data.resize(n);
      if (at_pair.size() < pairs) at_pair.resize(pairs);
      std::fill_n(data.begin() + 9 * static_cast<std::ptrdiff_t>(zero), 9 * Wl, 0.0);
    }
    /// Component c of pair k in a layout of W lanes.
    template <std::size_t W>
    static constexpr std::size_t at(std::size_t k, int c) noexcept {
      return (k / W) * (9 * W) + static_cast<std::size_t>(c) * W + k % W;
    }
  };

  /// Pass 1a for the listed pairs k0 .. k1 (one chunk): the touching ones' list positions to sel,
  /// in list order, or (`by_type`) grouped by material pair and in list order within each, so
  /// that a batch of lanes runs one law evaluation instead of one per material pair among its
  /// lanes; at_pair of each pair: base + its place among them, or the zero block. A pair that is
  /// apart starts afresh (its history cleared). Returns how many touch.
  template <class R>
  BURDEN_INLINE std::size_t touching(std::size_t k0, std::size_t k1, std::size_t base, std::uint32_t* sel,
                                     bool by_type) noexcept {
    constexpr std::size_t W = lanes::width<R>;
    if constexpr (W > 1)
      if (by_type) {
        std::uint32_t listed[2048];  // a chunk's pairs (force_passes: 2048 / W batches of W)
        const std::size_t n = touching<R>(k0, k1, base, listed, false);
        const std::size_t nm = materials_.size();
        std::uint16_t type[2048];
        std::array<std::uint32_t, max_sorted_types + 1> start{};
        for (std::size_t s = 0; s < n; ++s) {
          const std::uint32_t kk = listed[s];
          type[s] = static_cast<std::uint16_t>(p_.material[lists_.owner[kk]] * nm + p_.material[lists_.partner[kk]]);
          ++start[type[s] + 1u];
        }
        for (std::size_t q = 1; q <= nm * nm; ++q) start[q] += start[q - 1];
        std::uint32_t* at = pair_out_.at_pair.data();
        for (std::size_t s = 0; s < n; ++s) {
          const std::uint32_t pos = start[type[s]]++;
          sel[pos] = listed[s];
          at[listed[s]] = static_cast<std::uint32_t>(base + pos);
        }
        return n;
      }
    const NearestImage image(settings_.box);
    std::uint32_t* at = pair_out_.at_pair.data();
    const std::uint32_t zero = pair_out_.zero;
    std::size_t n = 0;
    for (std::size_t k = k0; k < k1; k += W) {
      const std::size_t valid = std::min(W, k1 - k);
      std::uint32_t I[W], J[W];
      for (std::size_t l = 0; l < W; ++l) {
        const std::size_t kk = k + (l < valid ? l : valid - 1);
        I[l] = lists_.owner[kk];
        J[l] = lists_.partner[kk];
      }
      const BasicVec3<R> d = image(gather<R>(p_.x, J) - gather<R>(p_.x, I));
      const R rs = gather<R>(p_.radius, I) + gather<R>(p_.radius, J);
      const unsigned m = lanes::bits(norm2(d) < rs * rs);
      for (std::size_t l = 0; l < valid; ++l) {  // no branch: which lanes touch is unpredictable
        const unsigned t = m >> l & 1u;
        sel[n] = static_cast<std::uint32_t>(k + l);
        at[k + l] = t ? static_cast<std::uint32_t>(base + n) : zero;
        n += t;
      }
      if constexpr (law_type::has_history) {
        for (unsigned apart = ~m & ((1u << valid) - 1u); apart != 0; apart &= apart - 1u) {
          const std::size_t kk = k + static_cast<std::size_t>(__builtin_ctz(apart));
          if (!is_zero(lists_.history[kk])) lists_.history[kk] = history_type{};
        }
      }
    }
    return n;
  }

  /// Pass 1b for the touching pairs sel[0 .. valid) (valid <= width<R>; a short batch repeats its
  /// last pair): their forces and torques to the block at `pos`, their histories updated. In
  /// place (`Adjacent`), the pairs pos .. pos + valid, touching or not.
  template <class R, bool Adjacent>
  BURDEN_INLINE void pair_batch(const std::uint32_t* sel, std::size_t valid, std::size_t pos, ContactStats& st) noexcept {
    constexpr std::size_t W = lanes::width<R>;
    using V = BasicVec3<R>;
    using H = typename law_type::template HistoryOf<R>;
    std::uint32_t K[W], I[W], J[W];
    for (std::size_t l = 0; l < W; ++l) {
      const std::size_t c = l < valid ? l : valid - 1;
      K[l] = Adjacent ? static_cast<std::uint32_t>(pos + c) : sel[c];
      I[l] = lists_.owner[K[l]];
      J[l] = lists_.partner[K[l]];
    }
    const NearestImage image(settings_.box);
    const V d = image(gather<R>(p_.x, J) - gather<R>(p_.x, I));
    const R ri = gather<R>(p_.radius, I), rj = gather<R>(p_.radius, J);
    const R rs = ri + rj, d2 = norm2(d);
    auto touch = d2 < rs * rs;  // as pass 1a found (a pair it let through at round-off gets zeros)
    if constexpr (W > 1)
      if (valid < W) touch = touch && lanes::generate<R>([](std::size_t l) { return static_cast<double>(l); }) <
                                          static_cast<double>(valid);
    double* out[9];
    for (int c = 0; c < 9; ++c) out[c] = pair_out_.data.data() + PairOut::template at<W>(pos, c);
    if (!lanes::any(touch)) {  // in place (below), or at round-off in pass 1a
      for (int c = 0; c < 9; ++c) lanes::store(R(0), out[c]);
      if constexpr (law_type::has_history)
        for (std::size_t l = 0; l < valid; ++l)
          if (!is_zero(lists_.history[K[l]])) lists_.history[K[l]] = history_type{};
      return;
    }
    const std::size_t nm = materials_.size();
    const std::size_t q0 = p_.material[I[0]] * nm + p_.material[J[0]];
    bool uniform = true;
    if constexpr (W > 1)
      if (nm > 1)
        for (std::size_t l = 1; l < valid; ++l) uniform = uniform && p_.material[I[l]] * nm + p_.material[J[l]] == q0;
    R share = R(share_tab_[q0]);
    if constexpr (W > 1)
      if (!uniform)
        share = lanes::generate<R>([&](std::size_t l) { return share_tab_[p_.material[I[l]] * nm + p_.material[J[l]]]; });
    R ai, aj;
    const contact::BasicGeometry<R> g =
        pair_state(side_of<R>(I, ri), side_of<R>(J, rj), d, lanes::sqrt(d2), share, ai, aj);
    H h;
    if constexpr (std::is_same_v<R, double>) {
      if constexpr (law_type::has_history) h = lists_.history[K[0]];
    } else if constexpr (law_type::has_history) {
      if constexpr (Adjacent) contact::load_lanes<R>(&lists_.history[pos], valid, h);
      else contact::load_lanes<R>(lists_.history.data.data(), K, valid, h);
    }
    contact::BasicResult<R> res;
    if (uniform) {
      res = law_(pair_tab_[q0], g, h);
    } else if constexpr (W > 1) {  // a batch across material pairs: each pair type over its lanes
      const R q = lanes::generate<R>([&](std::size_t l) {
        return l < valid ? static_cast<double>(p_.material[I[l]] * nm + p_.material[J[l]]) : -1.0;
      });
      const H h0 = h;
      bool done[W] = {};
      for (std::size_t l = 0; l < valid; ++l) {
        if (done[l]) continue;
        const double ql = lanes::lane(q, l);
        const auto m = q == ql;
        for (std::size_t u = l; u < valid; ++u) done[u] = done[u] || lanes::lane(q, u) == ql;
        H hq = h0;
        const contact::BasicResult<R> rq = law_(pair_tab_[static_cast<std::size_t>(ql)], g, hq);
        res.force = lanes::select(m, rq.force, res.force);
        res.tangential = lanes::select(m, rq.tangential, res.tangential);
        res.torque = lanes::select(m, rq.torque, res.torque);
        h = contact::select_lanes<R, history_type>(m, hq, h);
      }
    }
    const V arm = cross(g.n, res.tangential);
    const V f = lanes::select(touch, res.force, V{});
    const V ti = lanes::select(touch, ai * arm + res.torque, V{});
    const V tj = lanes::select(touch, aj * arm - res.torque, V{});
    lanes::store(f.x, out[0]); lanes::store(f.y, out[1]); lanes::store(f.z, out[2]);
    lanes::store(ti.x, out[3]); lanes::store(ti.y, out[4]); lanes::store(ti.z, out[5]);
    lanes::store(tj.x, out[6]); lanes::store(tj.y, out[7]); lanes::store(tj.z, out[8]);
    if constexpr (law_type::has_history) {
      if constexpr (std::is_same_v<R, double>) lists_.history[K[0]] = touch ? h : history_type{};
      else if constexpr (Adjacent) contact::store_lanes<R>(h, touch, valid, &lists_.history[pos]);
      else contact::store_lanes<R>(h, touch, valid, lists_.history.data.data(), K);
    }
    st.contacts += lanes::count(touch);
    const auto deeper = touch && g.overlap > st.max_overlap_ratio * rs;
    if (lanes::any(deeper))
      st.max_overlap_ratio = lanes::hmax(lanes::select(deeper, g.overlap / rs, st.max_overlap_ratio));
  }

  /// Pass 2 for particle i: its own pairs in list order, then those it is the partner of (pass 1
  /// ran W lanes wide; `Mapped`: compacted, the results where at_pair says).
  template <std::size_t W, bool Mapped>
  BURDEN_INLINE void sum_pair_forces(std::size_t i) noexcept {
    const double* o = pair_out_.data.data();
    const std::uint32_t* at = pair_out_.at_pair.data();
    auto where = [at](std::uint32_t k) { return Mapped ? at[k] : k; };
    Vec3 f{}, t{};
    for (std::uint32_t k = lists_.offset[i]; k < lists_.offset[i + 1]; ++k) {
      const double* q = o + PairOut::template at<W>(where(k), 0);
      f += Vec3{q[0], q[W], q[2 * W]};
      t += Vec3{q[3 * W], q[4 * W], q[5 * W]};
    }
    for (std::uint32_t r = lists_.rev_offset[i]; r < lists_.rev_offset[i + 1]; ++r) {
      const double* q = o + PairOut::template at<W>(where(lists_.rev_pair[r]), 0);
      f -= Vec3{q[0], q[W], q[2 * W]};
      t += Vec3{q[6 * W], q[7 * W], q[8 * W]};
    }
    p_.f[i] = f;
    p_.torque[i] = t;
  }
  /// Both passes, interleaved in chunks so that pass 2 reads what pass 1 wrote while it is still in
  /// the cache. `Compact`: pass 1a first, or the listed pairs in place, W adjacent ones a batch
  /// (cheaper where most of them touch: no second distance test, no gathered histories). Either
  /// gives the same forces to the bit: a particle's forces are complete once its own pairs are done (its partners' pairs
  /// come earlier in the list: the partner of a listed pair has the higher slot). Threads take
  /// contiguous ranges of batches; a particle with a pair in another thread's range is summed after
  /// they all finish. The sums' order is fixed either way.
  template <class R, bool Compact>
  void force_passes(bool par, bool by_type) {
    constexpr std::size_t W = lanes::width<R>;
    constexpr std::size_t chunk = 2048 / W;  // batches: ~150 kB of pass-1 output
    const std::size_t np = lists_.pair_count(), nb = (np + W - 1) / W, n = p_.size();
    const std::size_t listed = std::min(n, lists_.offset.empty() ? 0 : lists_.offset.size() - 1);
    const auto& off = lists_.offset;
    static_assert(chunk * W == 2048, "touching(): its scratch holds one chunk");
    auto range = [&](int t, int nt, std::size_t& b0, std::size_t& b1, std::size_t& j0, std::size_t& j1) {
      b0 = nb * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
      b1 = nb * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
      auto first_at = [&](std::size_t k) {
        return static_cast<std::size_t>(std::lower_bound(off.begin(), off.begin() + static_cast<long>(listed), k) - off.begin());
      };
      j0 = t == 0 ? 0 : first_at(std::min(b0 * W, np));
      j1 = t + 1 == nt ? listed : first_at(std::min(b1 * W, np));
    };
    auto work = [&](int t, int nt, ContactStats& st, bool finish) {
      std::size_t b0, b1, j0, j1;
      range(t, nt, b0, b1, j0, j1);
      const std::size_t k0 = std::min(b0 * W, np), k1 = std::min(b1 * W, np);
      // whether all of j's pairs lie in this range (then it is summed here, as soon as they are done)
      auto local = [&](std::size_t j) {
        const std::uint32_t r = lists_.rev_offset[j];
        return off[j + 1] <= k1 && (r == lists_.rev_offset[j + 1] || lists_.rev_pair[r] >= k0);
      };
      if (finish) {
        for (std::size_t j = j0; j < j1; ++j)
          if (!local(j)) sum_pair_forces<W, Compact>(j);
        return;
      }
      std::size_t j = j0;
      std::uint32_t sel[Compact ? chunk * W : 1];
      for (std::size_t b = b0; b < b1 || j < j1;) {
        const std::size_t bend = std::min(b + chunk, b1);
        if (b < bend) {
          const std::size_t ka = std::min(b * W, np), kb = std::min(bend * W, np);
          if constexpr (Compact) {
            const std::size_t nsel = touching<R>(ka, kb, ka, sel, by_type);
            for (std::size_t s = 0; s < nsel; s += W) pair_batch<R, false>(sel + s, std::min(W, nsel - s), ka + s, st);
          } else {
            for (std::size_t k = ka; k < kb; k += W) pair_batch<R, true>(nullptr, std::min(W, kb - k), k, st);
          }
          b = bend;
        }
        const std::size_t done = std::min(b * W, np);
        for (; j < j1 && off[j + 1] <= done; ++j)
          if (local(j)) sum_pair_forces<W, Compact>(j);
        if (b >= b1) break;
      }
    };
    if (!par) {
      work(0, 1, stats_, false);
    } else {
#if BURDEN_OMP
#pragma omp parallel num_threads(threads_used())
      {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        ContactStats local;  // per thread: a shared array of them would bounce one cache line
        work(t, nt, local, false);
#pragma omp barrier
        work(t, nt, local, true);
#pragma omp critical(burden_contact_stats)
        {  // integer sum and max: the same in any order
          stats_.contacts += local.contacts;
          stats_.max_overlap_ratio = std::max(stats_.max_overlap_ratio, local.max_overlap_ratio);
        }
      }
#endif
    }
    for (std::size_t i = listed; i < n; ++i) p_.f[i] = p_.torque[i] = Vec3{};
  }

  /// Particle-wall contacts, one at a time, in list order (sorted by particle). Threaded, each wall
  /// pair's force and torque go to a scratch array first and are added in list order after, so
  /// the forces do not depend on the thread count.
  void wall_forces(bool par) noexcept {
    const std::size_t nw = lists_.wall_pair_count();
    if (!par) {
      for (std::size_t k = 0; k < nw; ++k) {
        Vec3 f, t;
        if (wall_pair(k, f, t, stats_)) {
          p_.f[lists_.wall_particle[k]] += f;
          p_.torque[lists_.wall_particle[k]] += t;
        }
      }
      return;
    }
    wall_out_.resize(2 * nw);
#if BURDEN_OMP
#pragma omp parallel num_threads(threads_used())
    {
      ContactStats local;
#pragma omp for schedule(static)
      for (long k = 0; k < static_cast<long>(nw); ++k) {
        Vec3& f = wall_out_[2 * static_cast<std::size_t>(k)];
        Vec3& t = wall_out_[2 * static_cast<std::size_t>(k) + 1];
        if (!wall_pair(static_cast<std::size_t>(k), f, t, local)) f = t = Vec3{};
      }
#pragma omp critical(burden_contact_stats)
      {
        stats_.wall_contacts += local.wall_contacts;
        stats_.max_overlap_ratio = std::max(stats_.max_overlap_ratio, local.max_overlap_ratio);
      }
    }
#endif
    for (std::size_t k = 0; k < nw; ++k) {
      p_.f[lists_.wall_particle[k]] += wall_out_[2 * k];
      p_.torque[lists_.wall_particle[k]] += wall_out_[2 * k + 1];
    }
  }
  /// Wall pair k: false where the particle does not touch the wall (its history zeroed).
  BURDEN_INLINE bool wall_pair(std::size_t k, Vec3& f, Vec3& t, ContactStats& st) noexcept {
    const std::uint32_t i = lists_.wall_particle[k];
    contact::Geometry g;
    double ai;
    if (!wall_geometry(i, lists_.wall_index[k], g, ai, true)) {
      if constexpr (law_type::has_history)
        if (!is_zero(lists_.wall_history[k])) lists_.wall_history[k] = history_type{};
      return false;
    }
    const auto& pp = pair_tab_[p_.material[i] * materials_.size() + walls_.material(lists_.wall_index[k])];
    const contact::Result res = law_(pp, g, lists_.wall_history[k]);
    f = res.force;
    t = ai * cross(g.n, res.tangential) + res.torque;
    ++st.wall_contacts;
    st.max_overlap_ratio = std::max(st.max_overlap_ratio, 0.5 * g.overlap / p_.radius[i]);
    return true;
  }


  /// kick_ for slots [from, size()) from the forces of the last step (the step's first half kick).
  void fill_kicks(std::size_t from) {
    const double h = 0.5 * settings_.dt;
    kick_.resize(p_.size());
    const bool predict = !settings_.legacy_contact_kinematics;
    for (std::size_t i = from; i < p_.size(); ++i)
      kick_[i] = !predict || p_.inv_mass[i] == 0.0 ? Vec3{} : h * (p_.inv_mass[i] * total_force(i) + settings_.gravity);
  }

  /// Material pairs whose batches the force pass groups (at most 16 materials: the walls' too).
  static constexpr std::size_t max_sorted_types = 256;
  /// Distinct materials among the particles (1 or 2: "more than one"), counted once per list build.
  std::size_t particle_types() noexcept {
    if (particle_types_ == 0) {
      particle_types_ = 1;
      for (std::size_t i = 1; i < p_.size() && particle_types_ == 1; ++i)
        if (p_.material[i] != p_.material[0]) particle_types_ = 2;
    }
    return particle_types_;
  }

  bool grouped_materials() noexcept {
    return settings_.group_materials && materials_.size() * materials_.size() <= max_sorted_types && particle_types() > 1;
  }

  void compute_forces() {
    // Compact where most listed pairs are apart, and wherever the particles are of several
    // materials: in place, a batch spanning k material pairs runs the law k times (2 to 4 times
    // on the two-material slot of ch. 5); grouped, once.
    const bool grouped = grouped_materials();
    const bool compact = static_cast<double>(stats_.contacts) < settings_.compact_below * static_cast<double>(lists_.pair_count()) ||
                         (lane_law && settings_.simd && grouped);
    stats_ = {};
    pair_out_.resize(lists_.pair_count());
    const bool par = threaded();
    auto passes = [&]<class R>() {
      if (compact) force_passes<R, true>(par, grouped);
      else force_passes<R, false>(par, grouped);
    };
    if constexpr (lane_law) {
      if (settings_.simd) passes.template operator()<lanes::Lane>();
      else passes.template operator()<double>();
    } else {
      passes.template operator()<double>();
    }
    wall_forces(par);
  }

  void keep_good_state() {
    if (settings_.keep_state_every == 0) return;
    if (!good_) good_.emplace(GoodState{p_, lists_, kept_stages(), time_, step_, ghost_begin_});
    else *good_ = GoodState{p_, lists_, kept_stages(), time_, step_, ghost_begin_};
    if (driver_state_) driver_state_(false);
  }

  Failure failure_of(std::size_t i) const {
    const char* what = !isfinite(p_.x[i]) ? "position" : (!isfinite(p_.v[i]) ? "velocity" : "angular velocity");
    return {step_, p_.id[i], what};
  }

  [[noreturn]] void fail(std::size_t i) {
    const Failure f = failure_of(i);
    restore_good_state();
    throw NonFiniteError(f.step, f.id, f.field, good_ ? good_->step : 0);
  }

  /// Whether this step (just counted) runs a stage or keeps a good state.
  bool stage_due() noexcept {
    bool due = settings_.keep_state_every && step_ % settings_.keep_state_every == 0;
    const StageHost host(*this);
    stage::for_each(stages_, [&](const auto& s) { due = due || s.due(host); });
    return due;
  }

  MaterialTable materials_;
  Walls walls_;
  Settings settings_;
  law_type law_;
  stages_tuple stages_;
  particles_type p_;
  std::vector<pair_params> pair_tab_;
  std::vector<double> share_tab_;  ///< MaterialPair::share per (a, b), as pair_tab_
  /// Per slot, the half kick h a the step began with (zero for fixed particles), m/s: the normal
  /// damping adds it to the half-step velocity to read the velocity at the step's end. Scratch:
  /// rewritten each step before the forces, neither kept nor checkpointed.
  std::vector<Vec3> kick_;
  NeighborList<history_type> lists_;
  CellGrid grid_;
  ContactStats stats_;
  TimeStepReport dt_report_;
  std::vector<double> dt_rmin_, dt_rmax_;  ///< per material, the sizes dt_report_ covers
  std::vector<std::size_t> dt_count_;      ///< per material, the particles dt_report_ counted
  mutable std::unordered_map<std::uint64_t, std::uint32_t> id_slot_;  ///< slot_of's index
  std::vector<double> scene_rmin_, scene_rmax_;  ///< parallel/ only: the whole domain's sizes
  std::vector<std::string> warnings_;
  PairOut pair_out_;  ///< pass 1's per-pair forces and torques (scratch, rebuilt every step)
  std::vector<Vec3> wall_out_;  ///< threaded wall pairs' force and torque (scratch)
  std::optional<GoodState> good_;
  std::function<bool(bool)> exchange_;  ///< parallel/ only
  std::function<void()> settle_;        ///< parallel/ only: the ranks agree on failures
  std::function<void(bool)> driver_state_;  ///< parallel/ only: the driver's state kept / restored
  std::optional<Failure> pending_;      ///< parallel/ only: a failure not yet agreed
  std::size_t ghost_begin_ = std::numeric_limits<std::size_t>::max();  ///< parallel/ only
  double skin_ = 0;
  double time_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t next_id_ = 0;
  unsigned builds_since_sort_ = 0;
  std::size_t particle_types_ = 0;  ///< particle_types(); 0: to count (after a list build)
  bool prepared_ = false;
  bool dirty_ = true;
};

}  // namespace burden
