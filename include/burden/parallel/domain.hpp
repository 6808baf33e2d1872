// SPDX-License-Identifier: MIT
// burden: DomainSolver<Model, Comm>, the DEM step over slabs of the domain, one per rank.
//
// Each rank runs an ordinary Solver<Model> on the particles its slab owns plus ghosts, copies of
// the particles of the adjacent slabs within one ghost depth (largest diameter + skin) of its faces.
// The Solver's step is unchanged; its exchange hook, called after the drift, makes the ranks agree
// on a rebuild (a max over ranks of "some particle moved half a skin": the same steps as a serial
// run rebuilds on), and then
//   * at a rebuild: owned particles that left the slab migrate to the neighbour (all arrays of the
//     store, ids included, with the histories of their pairs and wall pairs), the slabs' cuts may
//     move (balance_every), and the ghost layers are rebuilt; then the lists are rebuilt;
//   * otherwise: every ghost is refreshed in place from its owner (position, velocity, spin and
//     every other array), in the order of the last rebuild.
// Rules that make np ranks give np = 1's results to round-off:
//   * pairs: owned-owned once, as in a serial run; owned-ghost on both ranks, each keeping the force
//     on its own particle (the ghost's is discarded); no ghost-ghost or ghost-wall pairs;
//   * history: an owned-ghost pair's history lives on both ranks, each updating its own copy from
//     the same inputs (they agree to round-off). A migrating particle brings every non-zero
//     history of its pairs, keyed by the id pair and seen from the lower id, so a pair that was
//     owned-owned on the sender finds its history on the receiver (the receiver's own copy wins
//     where it has one);
//   * counts: a contact is counted on the rank owning its lower id (owned-owned: once anyway);
//   * periodic along the cut axis: the rank at each end sends its ghosts to the other end shifted
//     by the box length; locally the axis is bounded (the ghosts are the images). Periodic axes
//     across the cuts stay periodic in each rank's Solver, as in a serial run.
//   * heat: the ghosts reach the thermal pair loop's cutoff plus the skin
//     (4 rmax with radiation, else 3 rmax); the same pair rules (an owned-ghost conductance in the
//     owned row only, the ghost's temperature a known column; radiation's neighbour mean counts
//     ghosts); the update solves for the owned temperatures by a conjugate gradient across the
//     ranks (heat/transfer.hpp's Halo: Jacobi, dot products summed, the search direction's ghost
//     entries sent along the refresh's lists each iteration); the collisional contact ages live
//     like the histories (both ranks of an owned-ghost pair, carried by migrants, the receiver's
//     copy wins); the rates are summed over ranks, and a bad temperature stops every rank.
// Gas (a model with a drag law): the mesh is replicated, the particles split. Each coupling step
// maps only the rank's owned particles; the per-cell deposits (solid volume; beta, beta v_s and
// with heat the exchange conductance and source) are summed over ranks, packed, so every rank
// runs the same gas solve on the same inputs (MPI_Allreduce gives every rank the same bits;
// gas_replicas_agree() checks it); forces go back to owned particles only, a ghost's travels with
// its refresh; the coupling report is the whole domain's (fluid/coupling.hpp, SplitRanks).
// Gas and heat together: the coupling's heat exchange is summed like its drag deposits.
// A split gas mesh (a model naming gas_part = fluid::RowSplit<Comm>, its coupling built with the
// split): the gas solve runs in bands of rows across the ranks (fluid/split.hpp), the deposits
// are summed as above, and after each gas step pressure, density and velocities are made whole
// on every rank (one reduction of the mesh's size), so the particles read any cell; the replicas
// then agree bit for bit as before. The split must span this DomainSolver's ranks.
// With one rank (SerialComm or an MPI run of 1) it is the plain Solver: no hook, no ghosts.
// Checkpoints: save() writes the serial checkpoint of the whole domain (gathered on rank 0 in id
// order, histories keyed by id pair), which load() restarts on any rank count, as does a serial
// Solver; the slabs are the loading options', and the lists are rebuilt at the first step. With
// gas: rank 0's replica, report and counters, the cells' reaction summed over ranks; the
// coupling's per-slot cell weights are left out (the next exchange recomputes them; the held
// fluid force and gas heat travel as particle arrays). With heat: rank 0's counters and booked
// heat (already global), the contact ages one per pair (from the rank owning the lower id), kept
// at load for the pairs near each slab, like the histories.
// Charging and discharge: remove_if(pred) and add(specs), collective, between steps: a removal
// asks each rank about its owned particles; an add gives the serial run's ids (every rank adds
// every spec, keeps its own); both rebuild the ghosts, and the next step's agreed rebuild drops
// the removed pairs' histories; a spec refused on any rank is refused on all, nothing added.
// One dt: every rank's time-step analysis counts the whole domain's sizes (Solver::set_scene_sizes),
// so auto_dt picks the serial run's dt on every rank and an added particle is checked against the
// whole scene. The last good state (Settings::keep_state_every) is kept at the same steps on every
// rank, with this driver's slabs and ghost lists; a non-finite state on any rank restores every
// rank to it and throws on every rank (that rank NonFiniteError, the others RankFailureError),
// agreed on the exchange's rebuild reduction (no extra message on an ordinary step), at the end
// of a step with a heat or gas stage or a keep, and at the end of each step()/run() call.
// Output across ranks: parallel/output.hpp (a .vtp piece per rank, a .pvtp on rank 0).
// The slot study on ranks: scenes/slot_study_ranks.hpp. The gas mesh split (a model's gas_part,
// fluid/split.hpp): the solve across ranks, the arrays still whole on every rank.
// Not yet here (docs/scaling.md): the gas mesh's memory split (a split rank still holds the
// whole mesh's arrays), deposits sent to the owning rank's rows only, the gas energy equation on
// a split mesh, OpenMP determinism across rank
// counts.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../io/checkpoint.hpp"
#include "../solver.hpp"
#include "comm.hpp"
#include "decomposition.hpp"
#include "exchange.hpp"

namespace burden::parallel {

/// How the domain is cut and balanced.
struct DomainOptions {
  int axis = 1;              ///< slabs along this axis (y: the shaft height)
  int balance_every = 0;     ///< rebalance at the first rebuild after this many steps (0: never)
  int balance_bins = 512;    ///< histogram bins along the axis for the balancer
  std::vector<double> cuts;  ///< initial cuts (ranks + 1); empty: equal slabs
  double max_radius = 0;     ///< m: the largest sphere add() may bring (0: the scene's largest); sizes the ghosts

  void validate() const {
    require("DomainOptions.axis", axis, Range::closed(0, 2));
    require("DomainOptions.balance_every", balance_every, Range::closed(0, 1e9));
    require("DomainOptions.balance_bins", balance_bins, Range::closed(1, 1e7));
    require("DomainOptions.max_radius", max_radius, Range::non_negative(), "m");
  }
};

/// Totals over all ranks.
struct Totals {
  std::int64_t particles = 0;
  std::int64_t contacts = 0;  ///< particle-particle, each once
  double mass = 0;            ///< kg, mobile particles
  Vec3 momentum{};            ///< kg m/s
  double kinetic_energy = 0;  ///< J, translational + rotational
};

/// One particle's state as gathered on rank 0, sorted by id.
struct GatheredParticle {
  std::uint64_t id;
  Vec3 x, v, w;
};

template <class Model, Comm C = SerialComm>
class DomainSolver {
 public:
  using solver_type = Solver<Model>;
  using particles_type = typename solver_type::particles_type;
  using list_type = NeighborList<typename solver_type::history_type>;
  using Entry = typename list_type::Entry;

  /// Every rank passes the same scene; each keeps the particles its slab owns. Particle ids are
  /// the serial run's (the index in `particles`).
  DomainSolver(C comm, MaterialTable materials, Walls walls, Settings global, const std::vector<ParticleSpec>& particles,
               DomainOptions opt = {}, typename solver_type::law_type law = {})
    requires(!solver_type::has_gas)
      : DomainSolver(std::move(comm), global, particles, std::move(opt), [&](const Settings& s) {
          return solver_type(std::move(materials), std::move(walls), s, law);
        }) {}
  /// A scene with gas: every rank passes the same coupling (mesh, gas settings) and keeps a
  /// replica of the gas; see set_up_gas().
  DomainSolver(C comm, MaterialTable materials, Walls walls, Settings global, typename solver_type::coupling_type coupling,
               const std::vector<ParticleSpec>& particles, DomainOptions opt = {},
               typename solver_type::law_type law = {})
    requires(solver_type::has_gas)
      : DomainSolver(std::move(comm), global, particles, std::move(opt), [&](const Settings& s) {
          return solver_type(std::move(materials), std::move(walls), s, std::move(coupling), law);
        }) {}

 private:
  template <class Make>
  DomainSolver(C comm, const Settings& global, const std::vector<ParticleSpec>& particles, DomainOptions opt, Make&& make)
      : comm_(std::move(comm)), global_(global), opt_(std::move(opt)), solver_(make(local_settings(global, particles))) {
    const int me = comm_.rank(), n = comm_.size();
    const int ax = opt_.axis;
    // every rank adds every particle in order (the ids are the serial run's), then drops the
    // others'; a particle outside this rank's local box is added at a point inside it instead
    const Box& lb = solver_.settings().box;
    for (const ParticleSpec& s : particles) {
      ParticleSpec t = s;
      if (n > 1) {
        if (!periodic() && !(s.x[ax] >= global_.box.lo[ax] && s.x[ax] <= global_.box.hi[ax]))
          require("particle.x along the decomposition axis", s.x[ax], Range::closed(global_.box.lo[ax], global_.box.hi[ax]), "m");
        t.x = global_.box.wrap(s.x);
        if (owner_of(s.x) != me) t.x[ax] = 0.5 * (lb.lo[ax] + lb.hi[ax]);
      }
      solver_.add_particle(t);
    }
    if (n > 1) {
      auto& p = solver_.particles();
      std::vector<char> mine(particles.size());
      for (std::size_t k = 0; k < particles.size(); ++k) mine[k] = owner_of(particles[k].x) == me;
      solver_.remove_if([&](std::size_t i) { return !mine[p.id[i]]; });
      build_ghosts();
      // every rank's dt (auto_dt) and dt checks are the whole scene's: every rank has every spec
      scene_sizes(particles.size(), [&](std::size_t k) { return particles[k].radius; },
                  [&](std::size_t k) { return particles[k].material; }, false);
    }
    if constexpr (solver_type::has_gas)
      if (n > 1) set_up_gas();
    // a non-finite state on any rank restores every rank to the same good state (kept at the
    // same steps on every rank, with this driver's slabs and ghost lists)
    if (n > 1) solver_.set_failure_agreement([this] { settle(); }, [this](bool restore) { driver_state(restore); });
    solver_.prepare();
    if (n > 1) solver_.set_exchange([this](bool need) { return exchange(need); });
    // heat: the thermal update's solve across the ranks
    if constexpr (solver_type::has_heat)
      if (n > 1) solver_.set_heat_halo(heat_halo());
  }

 public:

  DomainSolver(const DomainSolver&) = delete;  // the Solver's hook points at this object
  DomainSolver& operator=(const DomainSolver&) = delete;

  /// One step, n steps. A non-finite state on any rank throws on every rank, all restored to the
  /// same last good state (Settings::keep_state_every): the rank that saw it NonFiniteError, the
  /// others RankFailureError naming it. Each call ends with the ranks agreeing on the last step
  /// (one reduction per call: inside run() the steps' exchanges agree at no extra cost).
  void step() {
    solver_.step();
    if (comm_.size() > 1) settle();
  }
  void run(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) solver_.step();
    if (comm_.size() > 1 && n > 0) settle();
  }

  // ---- adding and removing particles during a run (charging, discharge; docs/scaling.md) ----

  /// Remove every owned particle for which pred(particles, slot) is true, on every rank (a
  /// collective call, between steps); returns how many went over all ranks (every rank gets it).
  /// pred sees this rank's store, owned slots only (id, x, v, radius, material...): the same ids
  /// as a serial Solver's remove_if with the same test. The ghosts are rebuilt on every rank (a
  /// removed particle lingers as nobody's ghost), and the lists at the next step, as a serial run
  /// rebuilds after a removal; the removed particles' histories go with that build. A throw from
  /// pred on any rank throws on every rank (what was removed before it stays removed).
  template <class Pred>
  std::int64_t remove_if(Pred&& pred) {
    auto& p = solver_.particles();
    const auto& cp = p;
    if (comm_.size() == 1)  // the plain Solver's
      return static_cast<std::int64_t>(solver_.remove_if([&](std::size_t i) { return pred(cp, i); }));
    truncate(p, owned());  // the ghosts go first: pred sees owned particles only
    std::exception_ptr e;
    std::size_t k = 0;
    try {
      k = solver_.remove_if([&](std::size_t i) { return pred(cp, i); });
    } catch (...) {
      e = std::current_exception();
    }
    solver_.set_ghost_begin(p.size());
    build_ghosts();  // collective: also after a throw, so no rank is left waiting
    // the dt checks of later adds count the sizes left, as a serial run's
    scene_sizes(owned(), [&](std::size_t i) { return p.radius[i]; }, [&](std::size_t i) { return p.material[i]; }, true);
    agree_refusal(e);
    return comm_.sum(static_cast<std::int64_t>(k));
  }

  /// Add `specs` (every rank passes the same list; a collective call, between steps): each is
  /// kept by the rank whose slab holds it, with the id a serial Solver's add_particle would give
  /// (the next ids in list order); returns them. A particle that one rank refuses (outside the
  /// box along the cut axis, a bad radius, an unstable dt for a new size: each rank checks
  /// against the sizes it holds) is refused by all: every rank throws (the refusing rank its own
  /// exception, the others the same type naming that rank) and nothing of the list is added. With
  /// one rank it is the plain Solver's add_particle in order (a refusal keeps those before it).
  std::vector<std::uint64_t> add(const std::vector<ParticleSpec>& specs) {
    std::vector<std::uint64_t> ids;
    ids.reserve(specs.size());
    if (comm_.size() == 1) {
      for (const ParticleSpec& s : specs) ids.push_back(solver_.add_particle(s));
      return ids;
    }
    auto& p = solver_.particles();
    const std::size_t no = owned();
    const std::uint64_t id0 = solver_.next_id();
    const int me = comm_.rank(), ax = opt_.axis;
    const Box& lb = solver_.settings().box;
    truncate(p, no);  // the new particles follow the owned ones; the ghosts are rebuilt below
    solver_.set_ghost_begin(std::numeric_limits<std::size_t>::max());
    // as the constructor: every rank adds every spec (the ids are the serial run's) and keeps its own;
    // another rank's is added at a point inside this rank's box, so every rank checks it
    std::vector<char> mine(specs.size(), 0);
    std::exception_ptr e;
    try {
      for (std::size_t k = 0; k < specs.size(); ++k) {
        const ParticleSpec& s = specs[k];
        ParticleSpec t = s;
        if (!periodic() && !(s.x[ax] >= global_.box.lo[ax] && s.x[ax] <= global_.box.hi[ax]))
          require("particle.x along the decomposition axis", s.x[ax],
                  Range::closed(global_.box.lo[ax], global_.box.hi[ax]), "m");
        // a larger sphere would reach past the ghost layers (DomainOptions::max_radius sizes them)
        if (!(s.radius <= rmax_))
          require("particle.radius", s.radius, Range::closed(0, rmax_),
                  "m (the largest the ghost depth covers; DomainOptions::max_radius)");
        t.x = global_.box.wrap(s.x);
        mine[k] = owner_of(s.x) == me;
        if (!mine[k]) t.x[ax] = 0.5 * (lb.lo[ax] + lb.hi[ax]);
        ids.push_back(solver_.add_particle(t));
      }
    } catch (...) {
      e = std::current_exception();
    }
    if (comm_.max(static_cast<std::int64_t>(e != nullptr)) > 0) {
      truncate(p, no);  // every rank undoes its additions, ids included
      solver_.set_next_id(id0);
      solver_.set_ghost_begin(no);
      build_ghosts();
      agree_refusal(e);
    }
    solver_.remove_if([&](std::size_t i) { return i >= no && !mine[p.id[i] - id0]; });
    solver_.set_ghost_begin(p.size());
    build_ghosts();
    add_scene_sizes(specs.size(), [&](std::size_t k) { return specs[k].radius; },
                    [&](std::size_t k) { return specs[k].material; });  // every rank has every spec
    return ids;
  }

  const C& comm() const noexcept { return comm_; }
  const Slabs& slabs() const noexcept { return slabs_; }
  /// This rank's Solver: slots [0, owned()) are its own particles, the rest ghosts. Its own sums
  /// (kinetic_energy(), momentum(), contact_stats()...) count the ghosts too: use totals().
  solver_type& local() noexcept { return solver_; }
  const solver_type& local() const noexcept { return solver_; }
  std::size_t owned() const noexcept { return solver_.owned_count(); }
  std::size_t ghosts() const noexcept { return solver_.size() - solver_.owned_count(); }
  double ghost_depth() const noexcept { return depth_; }
  std::uint64_t migrated() const noexcept { return migrated_; }     ///< particles sent away so far
  std::uint64_t rebalances() const noexcept { return rebalances_; } ///< cut moves so far
  double last_imbalance() const noexcept { return imbalance_; }     ///< max/mean owned, at the last balance

  /// Owned-particle counts per rank (every rank gets them) and their max / mean.
  std::vector<double> owned_counts() const {
    std::vector<double> c(static_cast<std::size_t>(comm_.size()), 0.0);
    c[static_cast<std::size_t>(comm_.rank())] = static_cast<double>(owned());
    comm_.sum_in_place(c);
    return c;
  }
  double imbalance_now() const { return imbalance(owned_counts()); }

  /// A checksum (FNV-1a) of this rank's gas replica: pressure, density, temperature, void
  /// fraction and face velocities, bit for bit. Only with gas.
  std::uint64_t gas_checksum() const requires(solver_type::has_gas) {
    const auto& g = solver_.gas();
    std::uint64_t h = 1469598103934665603ull;
    auto add = [&h](const std::vector<double>& a) {
      const auto* b = reinterpret_cast<const unsigned char*>(a.data());
      for (std::size_t k = 0; k < a.size() * sizeof(double); ++k) h = (h ^ b[k]) * 1099511628211ull;
    };
    add(g.pressure());
    add(g.density());
    add(g.temperature());
    add(g.void_fraction());
    for (int a = 0; a < solver_type::coupling_type::grid_type::dim; ++a) add(g.face_velocity(a));
    return h;
  }
  /// Whether every rank's gas replica is the same, bit for bit (a collective call). The ranks
  /// solve the same gas from the same reduced deposits; this is the guard that they still do.
  bool gas_replicas_agree() const requires(solver_type::has_gas) {
    const auto h = static_cast<std::int64_t>(gas_checksum() >> 2);  // 62 bits: -h never overflows
    return comm_.max(h) == -comm_.max(-h);
  }

  /// Totals over all ranks (every rank gets them).
  Totals totals() const {
    const auto& p = solver_.particles();
    const std::size_t no = owned();
    Totals t;
    double m = 0, e = 0;
    Vec3 q{};
    for (std::size_t i = 0; i < no; ++i) {
      if (p.inv_mass[i] == 0.0) continue;
      m += p.mass[i];
      q += p.mass[i] * p.v[i];
      e += 0.5 * p.mass[i] * norm2(p.v[i]) + 0.2 * p.mass[i] * p.radius[i] * p.radius[i] * norm2(p.w[i]);
    }
    std::int64_t contacts = 0;
    solver_.for_each_contact([&](std::size_t i, std::size_t j, const contact::Geometry&, const auto&) {
      if (j >= p.size()) return;  // a wall
      if (j < no || p.id[i] < p.id[j]) ++contacts;
    });
    std::vector<double> s{m, q.x, q.y, q.z, e};
    comm_.sum_in_place(s);
    t.particles = comm_.sum(static_cast<std::int64_t>(no));
    t.contacts = comm_.sum(contacts);
    t.mass = s[0];
    t.momentum = {s[1], s[2], s[3]};
    t.kinetic_energy = s[4];
    return t;
  }

  /// Heat: the thermal energy sum m c T of every rank's particles, J (every rank gets it).
  double thermal_energy() const requires(solver_type::has_heat) {
    const auto& p = solver_.particles();
    const auto& T = p.template get<field::Temperature>();
    double e = 0;
    for (std::size_t i = 0; i < owned(); ++i) e += p.mass[i] * solver_.materials()[p.material[i]].heat_capacity * T[i];
    return comm_.sum(e);
  }
  /// Heat: the last update's rates by mechanism, W, over every rank (the engine sums them).
  const auto& heat_rates() const requires(solver_type::has_heat) { return solver_.thermal().rates(); }
  /// Heat: bytes this rank sent for the thermal solve's halo (ghost values per CG iteration).
  std::uint64_t heat_halo_bytes() const noexcept { return heat_bytes_; }

  /// Every owned particle's id, position, velocity and spin, on rank 0 (sorted by id); empty
  /// elsewhere. Positions wrapped into the global box along its periodic axes.
  std::vector<GatheredParticle> gather() const {
    const auto& p = solver_.particles();
    Buffer mine;
    Writer w(mine);
    for (std::size_t i = 0; i < owned(); ++i) w.put(GatheredParticle{p.id[i], global_.box.wrap(p.x[i]), p.v[i], p.w[i]});
    std::vector<GatheredParticle> out;
    for (const Buffer& b : comm_.gather(mine)) {
      Reader r(b);
      while (!r.done()) out.push_back(r.template get<GatheredParticle>());
    }
    std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.id < b.id; });
    return out;
  }

  /// Every owned particle's whole record (every array of the store: temperature, heat flow and
  /// policy fields included) on rank 0, sorted by id, positions wrapped into the global box; an
  /// empty store elsewhere. Analysis across ranks: the serial analysis (analysis/fields.hpp's
  /// SlabField, zones, residence times, bed temperatures) runs on rank 0's store. Collective;
  /// O(N) bytes to rank 0, so sample it as the analysis needs (every 0.05 s in the examples),
  /// not every step.
  particles_type gather_store() const {
    const auto& p = solver_.particles();
    Buffer mine;
    Writer w(mine);  // pack_particle's record, from a const store
    for (std::size_t i = 0; i < owned(); ++i) p.for_each_array([&](const auto& a) { w.put(a[i]); });
    particles_type all;
    for (const Buffer& b : comm_.gather(mine)) {
      Reader r(b);
      while (!r.done()) unpack_particle(all, r);
    }
    sort_by_id(all);
    for (auto& x : all.x) x = global_.box.wrap(x);
    return all;
  }

  // ---- checkpoints (io/checkpoint.hpp; docs/scaling.md, "Checkpoints across rank counts") ----

  /// Write the whole domain to `path` as the ordinary serial checkpoint a Solver<Model> of the
  /// whole scene would write: every rank's owned particles gathered on rank 0 in id order, their
  /// pairs' histories keyed by id pair (an owned-ghost pair's from the rank owning its lower id),
  /// the lists built again at the positions of their last build, time, step and next id. A plain
  /// Solver, or a DomainSolver on any number of ranks, restarts from it. Only rank 0 writes,
  /// atomically, with `extra`'s sections; the others wait for its status. Collective: every rank
  /// returns the file's size in bytes, or throws if the write failed on any rank.
  std::size_t save(const std::string& path, const std::function<void(io::CheckpointWriter&)>& extra = {},
                   const io::WriteHook& hook = {}) const {
    refuse_split_gas_checkpoint();
    std::exception_ptr e;
    std::size_t bytes = 0;
    if (comm_.size() == 1) {  // the plain Solver's checkpoint, byte for byte
      try {
        bytes = write_checkpoint(path, solver_, extra, hook);
      } catch (...) {
        e = std::current_exception();
      }
      agree(e, path);
      return bytes;
    }
    const auto& p = solver_.particles();
    const auto& lists = solver_.neighbors();
    const std::size_t no = owned();
    ContactStats st = solver_.contact_stats();  // the diagnostics a serial run's section holds
    st.contacts = static_cast<std::size_t>(totals().contacts);
    st.wall_contacts = static_cast<std::size_t>(comm_.sum(static_cast<std::int64_t>(st.wall_contacts)));
    st.max_overlap_ratio = comm_.max(st.max_overlap_ratio);
    // this rank's part: its particle records, each with its position at the last list build, then
    // the histories of its pairs
    const auto& xb = lists.build_positions();
    const bool built = xb.size() == p.size();
    Buffer mine;
    Writer w(mine);
    w.put(static_cast<std::uint64_t>(no));
    for (std::size_t i = 0; i < no; ++i) {
      p.for_each_array([&](const auto& a) { w.put(a[i]); });
      w.put(built ? xb[i] : p.x[i]);
    }
    std::vector<Entry> pairs, walls;
    histories_of(lists, lists.build_ids(), [no](std::size_t i) { return i < no; }, pairs, walls);
    std::vector<std::uint64_t> ids(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(no));
    std::sort(ids.begin(), ids.end());
    // an owned-ghost pair is listed on both ranks (equal to round-off): one copy
    std::erase_if(pairs, [&](const Entry& x) { return !std::binary_search(ids.begin(), ids.end(), x.first.first); });
    pack_entries(pairs, mine);
    pack_entries(walls, mine);
    // heat: the contact ages, an owned-ghost pair's (on both ranks) from the rank owning its lower id
    if constexpr (solver_type::has_heat) {
      auto ages = solver_.thermal().ages_of([&](std::uint64_t id) { return std::binary_search(ids.begin(), ids.end(), id); });
      std::erase_if(ages, [&](const typename solver_type::carried_age_type& a) { return !std::binary_search(ids.begin(), ids.end(), a.key >> 32); });
      Writer wa(mine);
      wa.put(static_cast<std::uint64_t>(ages.size()));
      for (const typename solver_type::carried_age_type& a : ages) wa.put(a);
    }
    // gas: the replica is the same on every rank; the cells' reaction is each rank's share
    [[maybe_unused]] std::vector<Vec3> reaction;
    if constexpr (solver_type::has_gas) {
      reaction = solver_.coupling().reaction();
      std::vector<double> v(3 * reaction.size());
      for (std::size_t c = 0; c < reaction.size(); ++c)
        for (int a = 0; a < 3; ++a) v[3 * c + a] = reaction[c][a];
      comm_.sum_in_place(v);
      for (std::size_t c = 0; c < reaction.size(); ++c) reaction[c] = {v[3 * c], v[3 * c + 1], v[3 * c + 2]};
    }
    const std::vector<Buffer> parts = comm_.gather(mine);
    if (comm_.rank() == 0) {
      try {
        particles_type all;
        std::vector<Vec3> x_build;
        pairs.clear();
        walls.clear();
        [[maybe_unused]] std::vector<typename solver_type::carried_age_type> ages;
        for (const Buffer& b : parts) {
          Reader r(b);
          const auto m = r.template get<std::uint64_t>();
          for (std::uint64_t k = 0; k < m; ++k) {
            unpack_particle(all, r);
            x_build.push_back(r.template get<Vec3>());
          }
          unpack_entries(r, pairs);
          unpack_entries(r, walls);
          if constexpr (solver_type::has_heat) {
            const auto na = r.template get<std::uint64_t>();
            for (std::uint64_t k = 0; k < na; ++k) ages.push_back(r.template get<typename solver_type::carried_age_type>());
          }
        }
        const std::vector<std::uint32_t> order = sort_by_id(all);
        std::vector<Vec3> xs(order.size());
        for (std::size_t k = 0; k < order.size(); ++k) xs[k] = x_build[order[k]];
        solver_type whole = solver_;  // the scene, law and clock; the rest is replaced
        whole.assemble(global_, std::move(all), xs, std::move(pairs), std::move(walls), st);
        // rank 0's gas replica, report and counters are the domain's; its slots are not
        if constexpr (solver_type::has_gas) whole.coupling().drop_particle_weights(std::move(reaction));
        if constexpr (solver_type::has_heat) whole.thermal().set_ages(ages);  // rates, totals, counters: rank 0's, global
        // the ranks' own section, which serial readers pass by: the cuts and the balancer's turn,
        // so that a restart on as many ranks goes on with this run's slabs (load(), read_share)
        const auto with_slabs = [&](io::CheckpointWriter& cw) {
          cw.section("domain:slabs").put(static_cast<std::int32_t>(opt_.axis), static_cast<std::uint64_t>(steps_ - last_balance_),
                                        slabs_.cut);
          if (extra) extra(cw);
        };
        bytes = write_checkpoint(path, whole, with_slabs, hook);
      } catch (...) {
        e = std::current_exception();
      }
    }
    agree(e, path);
    return static_cast<std::size_t>(comm_.max(static_cast<std::int64_t>(bytes)));
  }

  /// Restart from a checkpoint of the whole domain, written by save() on any number of ranks or by
  /// a serial Solver<Model> of the same scene. Rank 0 reads the file and broadcasts it; every rank
  /// verifies its copy and reads it as a serial Solver of the whole scene would (the same
  /// refusals: another model, version or scene throws CheckpointError naming the section), then
  /// keeps the particles its slab owns and the histories of the pairs within a ghost depth of it.
  /// The slabs are cut as this DomainSolver's options say (DomainOptions::cuts, or equal slabs),
  /// not as the writer's were: a file of the whole domain knows no ranks. The ghosts and lists are
  /// built at the first step (the writer's last build positions serve a serial reader only).
  /// `extra` reads the program's own sections. Collective: a failure on any rank throws on every
  /// rank; this solver changes only once the whole file has been read.
  void load(const std::string& path, const std::function<void(const io::CheckpointReader&)>& extra = {}) {
    refuse_split_gas_checkpoint();
    Buffer bytes;
    std::exception_ptr e;
    if (comm_.rank() == 0) {
      try {
        const std::string b = io::CheckpointReader::read_bytes(path);
        bytes.assign(b.begin(), b.end());
      } catch (...) {
        e = std::current_exception();
      }
    }
    agree(e, path);
    comm_.broadcast(bytes, 0);
    std::optional<io::CheckpointReader> r;
    Share sh;
    try {  // no communication in here: a rank that throws must not leave the others waiting
      r.emplace(path, std::string(bytes.begin(), bytes.end()));
      Buffer().swap(bytes);
      r->require_composition(checkpoint_composition());
      if (comm_.size() == 1) solver_.load(*r);
      else sh = read_share(*r);
    } catch (...) {
      e = std::current_exception();
    }
    agree(e, path);
    try {
      if (comm_.size() > 1) take_share(std::move(sh));
      if (extra) extra(*r);
    } catch (...) {
      e = std::current_exception();
    }
    agree(e, path);
  }

  /// The composition a checkpoint of this run names: the Solver's, and the tail a scene built on
  /// it adds (scenes::DomainSlotStudy: "; slot study", so a serial SlotStudy restarts its files).
  std::string checkpoint_composition() const { return solver_type::checkpoint_composition() + composition_tail_; }
  void set_checkpoint_composition_tail(std::string tail) { composition_tail_ = std::move(tail); }

 private:
  /// Put a gathered store in id order (the serial run's); returns the permutation applied.
  static std::vector<std::uint32_t> sort_by_id(particles_type& all) {
    std::vector<std::uint32_t> order(all.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return all.id[a] < all.id[b]; });
    all.permute(order);
    return order;
  }

  std::size_t write_checkpoint(const std::string& path, const solver_type& s,
                               const std::function<void(io::CheckpointWriter&)>& extra, const io::WriteHook& hook) const {
    if (composition_tail_.empty()) return io::save_checkpoint(path, s, extra, hook);
    struct Named {  // the Solver's sections under the scene's composition
      const solver_type& s;
      std::string name;
      std::string checkpoint_composition() const { return name; }
      void save(io::CheckpointWriter& w) const { s.save(w); }
      void load(const io::CheckpointReader&) {}
    } named{s, checkpoint_composition()};
    return io::save_checkpoint(path, named, extra, hook);
  }
  std::string composition_tail_;

  // ---- the gas across ranks: the mesh replicated, the particles split ----

  /// Checkpoints with a split gas mesh are not written or read yet (a whole-domain Solver built
  /// on one rank must not step a split gas alone); the model's type decides, so every rank throws.
  void refuse_split_gas_checkpoint() const {
    if constexpr (solver_type::has_gas) {
      if constexpr (std::remove_cvref_t<decltype(solver_.gas())>::split)
        throw ParameterError("checkpoint", "parameter 'checkpoint' is not supported with a split gas mesh yet "
                                           "(Model::gas_part); allowed: a model with the whole mesh on each rank");
    }
  }

  /// Each rank maps its owned particles only; their deposits are summed over ranks before the
  /// gas step (packed: one reduction for the solid volume, one for beta, beta v_s and the heat
  /// exchange), so every rank solves the same gas; forces go back to owned particles only (a
  /// ghost's travels with its refresh). The coverage check first, agreed: a rank throwing alone
  /// would leave the others waiting in the first exchange's reduction.
  void set_up_gas() requires(solver_type::has_gas) {
    if constexpr (std::remove_cvref_t<decltype(solver_.gas())>::split)
      if (solver_.gas().part().size() != comm_.size())
        throw ParameterError("gas split", "parameter 'gas split' spans " + std::to_string(solver_.gas().part().size()) +
                                              " ranks; allowed: this domain's " + std::to_string(comm_.size()));
    solver_.set_reduce_cells(fluid::SplitRanks{[this](std::vector<double>& v) { comm_.sum_in_place(v); },
                                               [this](double v) { return comm_.max(v); }});
    std::exception_ptr mine;
    try {
      solver_.coupling().check(solver_.particles(), owned());
    } catch (const ParameterError&) {
      mine = std::current_exception();
    }
    if (comm_.max(static_cast<std::int64_t>(mine != nullptr)) == 0) return;
    if (mine) std::rethrow_exception(mine);
    throw ParameterError("gas grid", "parameter 'gas grid' does not cover the particles of another rank; allowed: a "
                                     "mesh spanning every particle (or CouplingSettings::require_coverage = false)");
  }

  /// Every rank learns of a failure on any (a throw on rank 0 alone must not leave the others
  /// waiting in the next collective call): a failing rank rethrows its own exception, the others
  /// throw CheckpointError with the lowest failing rank's section and message. Collective.
  void agree(const std::exception_ptr& e, const std::string& path) const {
    const int n = comm_.size(), me = comm_.rank();
    const int first = n - static_cast<int>(comm_.max(static_cast<std::int64_t>(e ? n - me : 0)));
    if (first == n) return;
    Buffer msg;
    if (me == first) {
      std::string section, text;
      try {
        std::rethrow_exception(e);
      } catch (const CheckpointError& x) {
        section = x.section();
        text = x.what();
        const std::string head = "checkpoint '" + x.path() + "'" + (section.empty() ? "" : ", section '" + section + "'") + ": ";
        if (text.compare(0, head.size(), head) == 0) text.erase(0, head.size());
      } catch (const std::exception& x) {
        text = x.what();
      } catch (...) {
        text = "an exception of unknown type";
      }
      const std::string m = section + '\n' + text;
      msg.assign(m.begin(), m.end());
    }
    comm_.broadcast(msg, first);
    if (e) std::rethrow_exception(e);
    const std::string m(msg.begin(), msg.end());
    const auto cut = m.find('\n');
    throw CheckpointError(path, m.substr(0, cut), m.substr(cut + 1) + " (on rank " + std::to_string(first) + ")");
  }

  /// A refusal of a collective add or remove reaches every rank: a failing rank rethrows its own
  /// exception; the others throw the lowest failing rank's type (UnstableTimeStepError,
  /// ParameterError, else std::runtime_error) with its message and rank. Collective.
  void agree_refusal(const std::exception_ptr& e) const {
    const int n = comm_.size(), me = comm_.rank();
    const int first = n - static_cast<int>(comm_.max(static_cast<std::int64_t>(e ? n - me : 0)));
    if (first == n) return;
    Buffer msg;
    if (me == first) {
      Writer w(msg);
      std::int64_t kind = 0;
      double dt = 0, lim = 0;
      std::string param, text;
      try {
        std::rethrow_exception(e);
      } catch (const UnstableTimeStepError& x) {
        kind = 2, param = x.parameter(), text = x.what(), dt = solver_.settings().dt, lim = x.largest_stable_dt();
      } catch (const ParameterError& x) {
        kind = 1, param = x.parameter(), text = x.what();
      } catch (const std::exception& x) {
        text = x.what();
      } catch (...) {
        text = "an exception of unknown type";
      }
      w.put(kind);
      w.put(dt);
      w.put(lim);
      const std::string m = param + '\n' + text;
      msg.insert(msg.end(), m.begin(), m.end());
    }
    comm_.broadcast(msg, first);
    if (e) std::rethrow_exception(e);
    Reader r(msg);
    const auto kind = r.template get<std::int64_t>();
    const double dt = r.template get<double>(), lim = r.template get<double>();
    const std::string m(msg.begin() + sizeof(std::int64_t) + 2 * sizeof(double), msg.end());
    const auto cut = m.find('\n');
    const std::string param = m.substr(0, cut), text = m.substr(cut + 1) + " (on rank " + std::to_string(first) + ")";
    if (kind == 2)
      throw UnstableTimeStepError(dt, lim, "a particle of a collective add, refused on rank " + std::to_string(first) +
                                               "; nothing of the list is added");
    if (kind == 1) throw ParameterError(param, text);
    throw std::runtime_error(text);
  }

  /// A serial Solver of the whole scene (the global box), as a serial restart would build it.
  solver_type whole_scene() const {
    if constexpr (solver_type::has_gas)
      return solver_type(solver_.materials(), solver_.walls(), global_, solver_.coupling(), solver_.law());
    else
      return solver_type(solver_.materials(), solver_.walls(), global_, solver_.law());
  }

  /// Distance along the cut axis from coordinate c (wrapped) to this rank's slab (0 inside).
  double slab_distance(double c) const {
    const int me = comm_.rank();
    auto d = [&](double y) { return std::max({slabs_.lo(me) - y, y - slabs_.hi(me), 0.0}); };
    if (!periodic()) return d(c);
    const double L = global_.box.length(opt_.axis);
    return std::min({d(c), d(c - L), d(c + L)});
  }

  /// What load() keeps of a checkpoint on more than one rank, read before anything changes.
  struct Share {
    std::optional<solver_type> whole;  ///< the file read as a serial solver of the whole scene
    Settings settings;                 ///< this rank's Solver settings for the file's ghost depth
    Slabs slabs;
    double depth = 0, rmax = 0;
    std::uint64_t balance_since = 0;  ///< the writer's steps since its balancer's last turn (its slabs only)
    Buffer owned;  ///< the particle records this slab owns
    std::uint64_t count = 0;
    std::vector<Entry> pairs, walls;
    std::vector<typename solver_type::carried_age_type> ages;  ///< heat: the contact ages of the same pairs
  };

  /// The checkpoint read whole, then this rank's share picked: the particles its slab owns, and
  /// the histories of every pair with a particle within a ghost depth and a skin of the slab (its
  /// ghosts-to-be, and whatever the first step's drift carries across a cut).
  Share read_share(const io::CheckpointReader& r) {
    Share sh;
    sh.whole.emplace(whole_scene());
    solver_type& whole = *sh.whole;
    whole.load(r);
    auto& wp = whole.particles();
    double rmax = 0;
    for (double x : wp.radius) rmax = std::max(rmax, x);
    Settings g = global_;
    if (whole.prepared()) g.skin = whole.skin();  // the writer's skin: the same ghost depth
    const Slabs slabs = slabs_;
    const double depth = depth_, rm = rmax_;
    try {
      sh.settings = local_settings(g, rmax);  // the slabs must fit this file's ghost depth
    } catch (...) {
      slabs_ = slabs;
      depth_ = depth;
      rmax_ = rm;
      throw;
    }
    // as many ranks as the writer had, along its axis, and no cuts in the options: the writer's
    // slabs (balanced, where it ran a balancer) and its balancer's turn; otherwise the options'
    if (opt_.cuts.empty() && r.has("domain:slabs")) {
      auto in = r.section("domain:slabs");
      std::int32_t axis = 0;
      std::uint64_t since = 0;
      std::vector<double> cuts;
      in.get(axis, since, cuts);
      in.finish();
      if (axis == opt_.axis && cuts.size() == static_cast<std::size_t>(comm_.size()) + 1) {
        const Slabs file{axis, cuts};
        try {
          file.validate(g.box, depth_);
          slabs_ = file;
          sh.balance_since = since;
        } catch (const ParameterError&) {
          // a larger DomainOptions::max_radius here deepens the ghosts past the writer's thinnest
          // slab: the options' equal slabs (validated above) then
        }
      }
    }
    sh.slabs = slabs_;
    sh.depth = depth_;
    sh.rmax = rmax_;
    const double margin = depth_ + sh.settings.skin;
    const int me = comm_.rank(), ax = opt_.axis;
    std::vector<std::uint64_t> near;
    for (std::size_t i = 0; i < wp.size(); ++i) {
      const double c = global_.box.wrap(wp.x[i])[ax];
      if (slabs_.owner(c) == me) {
        pack_particle(wp, i, sh.owned);
        ++sh.count;
      }
      if (slab_distance(c) <= margin) near.push_back(wp.id[i]);
    }
    slabs_ = slabs;  // nothing changes before take_share()
    depth_ = depth;
    rmax_ = rm;
    std::sort(near.begin(), near.end());
    const auto& wl = whole.neighbors();
    const auto& ids = wl.build_ids();
    histories_of(wl, ids, [&](std::size_t k) { return std::binary_search(near.begin(), near.end(), ids[k]); },
                 sh.pairs, sh.walls);
    if constexpr (solver_type::has_heat)
      sh.ages = whole.thermal().ages_of([&](std::uint64_t id) { return std::binary_search(near.begin(), near.end(), id); });
    return sh;
  }

  /// This rank's solver takes its share and continues the file's run; its ghosts and lists are
  /// built at the first step (from a file written before the first step: now, collectively).
  void take_share(Share sh) {
    slabs_ = sh.slabs;
    depth_ = sh.depth;
    rmax_ = sh.rmax;
    auto& p = solver_.particles();
    truncate(p, 0);
    Reader rd(sh.owned);
    for (std::uint64_t k = 0; k < sh.count; ++k) {
      const std::size_t i = unpack_particle(p, rd);
      if (periodic()) p.x[i] = global_.box.wrap(p.x[i]);
    }
    solver_.resume_from(*sh.whole, sh.settings);
    {  // the file's every particle is on every rank: the whole scene's sizes without communication
      const auto& wp = sh.whole->particles();
      scene_sizes(wp.size(), [&](std::size_t i) { return wp.radius[i]; }, [&](std::size_t i) { return wp.material[i]; },
                  false);
    }
    sh.whole.reset();
    // gas: the replica, report and counters are the file's; the per-slot weights go (recomputed at
    // the next exchange) and rank 0 holds the domain's reaction, so that its sum over ranks is
    if constexpr (solver_type::has_gas) {
      const auto& rc = solver_.coupling().reaction();
      solver_.coupling().drop_particle_weights(comm_.rank() == 0 ? rc : std::vector<Vec3>(rc.size()));
    }
    if constexpr (solver_type::has_heat) solver_.thermal().set_ages(sh.ages);
    solver_.set_ghost_begin(p.size());
    for (auto& s : send_) s.clear();
    ghost_from_[0] = ghost_from_[1] = p.size();
    steps_ = sh.balance_since;
    last_balance_ = 0;
    if (!sh.pairs.empty() || !sh.walls.empty()) solver_.carry_history(std::move(sh.pairs), std::move(sh.walls));
    if (!solver_.prepared()) {
      build_ghosts();
      solver_.prepare();  // keeps the good state
    } else {
      solver_.keep_state();  // every rank the file's step, as a serial restart keeps it
    }
  }

  /// The rank's Solver settings: a fixed skin (every rank the same), and along the cut axis a
  /// bounded box one ghost depth beyond the global one (ghosts and periodic images fit in it).
  Settings local_settings(const Settings& g, const std::vector<ParticleSpec>& particles) {
    double rmax = 0;
    for (const auto& s : particles) rmax = std::max(rmax, s.radius);
    return local_settings(g, comm_.max(rmax));
  }
  Settings local_settings(const Settings& g, double rmax) {
    opt_.validate();
    g.validate();
    Settings s = g;
    s.skin = g.skin < 0.0 ? (rmax > 0 ? 0.2 * rmax : 1e-3) : g.skin;  // the Solver's own rule
    rmax = std::max(rmax, opt_.max_radius);  // the ghosts reach the largest sphere add() may bring
    rmax_ = rmax;
    depth_ = 2.0 * rmax + s.skin;
    // heat: the thermal pair loop reaches further than a contact (radiation 4 rmax, PFP 3 rmax),
    // from positions up to half a skin off the last build's, as the contacts
    if constexpr (solver_type::has_heat) depth_ = std::max(depth_, solver_type::thermal_type::cutoff(rmax) + s.skin);
    const int ax = opt_.axis;
    slabs_ = opt_.cuts.empty() ? Slabs::uniform(g.box, comm_.size(), ax) : Slabs{ax, opt_.cuts};
    require("DomainOptions.cuts count", static_cast<double>(slabs_.cut.size()),
            Range::closed(comm_.size() + 1, comm_.size() + 1));
    slabs_.validate(g.box, depth_);
    if (comm_.size() > 1) {
      s.box.periodic[ax] = false;
      s.box.lo[ax] = g.box.lo[ax] - depth_;
      s.box.hi[ax] = g.box.hi[ax] + depth_;
      s.sort_every = 0;       // the Solver never sorts with ghosts in the store anyway
    }
    return s;
  }

  int owner_of(const Vec3& x) const { return slabs_.owner(global_.box.wrap(x)[opt_.axis]); }
  int up() const { const int r = comm_.rank() + 1; return r < comm_.size() ? r : (periodic() ? 0 : -1); }
  int down() const { const int r = comm_.rank() - 1; return r >= 0 ? r : (periodic() ? comm_.size() - 1 : -1); }
  bool periodic() const { return global_.box.periodic[opt_.axis]; }

  // ---- a non-finite state on any rank stops every rank (Solver::set_failure_agreement) ----

  /// The ranks agree on pending failures (one max reduction); with one, every rank stops.
  void settle() {
    const int n = comm_.size(), me = comm_.rank();
    const auto f = comm_.max(static_cast<std::int64_t>(solver_.failure_pending() ? n - me : 0));
    if (f > 0) fail_everywhere(n - static_cast<int>(f));
  }
  /// Rank `first` failed: its step, particle and field go to every rank (a broadcast, only
  /// then), and every rank restores its good state and throws.
  [[noreturn]] void fail_everywhere(int first) {
    Buffer b;
    if (comm_.rank() == first) {
      const auto& f = *solver_.failure_pending();
      Writer w(b);
      w.put(f.step);
      w.put(f.id);
      b.insert(b.end(), f.field.begin(), f.field.end());
    }
    comm_.broadcast(b, first);
    Reader r(b);
    typename solver_type::Failure f;
    f.step = r.template get<std::uint64_t>();
    f.id = r.template get<std::uint64_t>();
    f.field.assign(b.begin() + 2 * sizeof(std::uint64_t), b.end());
    solver_.stop_on_failure(first, f);
  }
  /// This driver's part of the good state: the slabs, the ghost lists of the kept store, the
  /// balancer's clock. Kept (false) and restored (true) with the Solver's.
  void driver_state(bool restore) {
    if (restore) {
      slabs_ = kept_.slabs;
      for (int d = 0; d < 2; ++d) {
        send_[d] = kept_.send[d];
        shift_[d] = kept_.shift[d];
        ghost_from_[d] = kept_.ghost_from[d];
      }
      steps_ = kept_.steps;
      last_balance_ = kept_.last_balance;
      return;
    }
    kept_.slabs = slabs_;
    for (int d = 0; d < 2; ++d) {
      kept_.send[d] = send_[d];
      kept_.shift[d] = shift_[d];
      kept_.ghost_from[d] = ghost_from_[d];
    }
    kept_.steps = steps_;
    kept_.last_balance = last_balance_;
  }

  /// Per material, the smallest and largest radius of n particles (radius(k), material(k)), over
  /// every rank if `reduce` (collective: two max reductions per material), handed to the Solver's
  /// time-step analysis (Solver::set_scene_sizes): every rank then picks the whole scene's dt at
  /// prepare() (auto_dt) and checks an added particle against the whole scene's sizes.
  template <class R, class M>
  void scene_sizes(std::size_t n, R&& radius, M&& material, bool reduce) {
    const std::size_t nm = solver_.materials().size();
    scene_lo_.assign(nm, INFINITY);
    scene_hi_.assign(nm, 0.0);
    add_scene_sizes(n, radius, material, false);
    if (reduce)
      for (std::size_t a = 0; a < nm; ++a) {
        scene_lo_[a] = -comm_.max(-scene_lo_[a]);
        scene_hi_[a] = comm_.max(scene_hi_[a]);
      }
    solver_.set_scene_sizes(scene_lo_, scene_hi_);
  }
  /// The sizes of n more particles, known to every rank, counted in.
  template <class R, class M>
  void add_scene_sizes(std::size_t n, R&& radius, M&& material, bool set = true) {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = material(k);
      if (a >= scene_lo_.size()) continue;
      scene_lo_[a] = std::min(scene_lo_[a], static_cast<double>(radius(k)));
      scene_hi_[a] = std::max(scene_hi_[a], static_cast<double>(radius(k)));
    }
    if (set) solver_.set_scene_sizes(scene_lo_, scene_hi_);
  }

  /// The hook: the ranks agree on a rebuild; then migrate and rebuild the ghosts, or refresh them.
  bool exchange(bool need) {
    // one reduction agrees on the rebuild and on a failure at the last step: 2 (n - rank) + need
    // (the max names the lowest failing rank; without one it is whether any rank needs a rebuild)
    const int n = comm_.size(), me = comm_.rank();
    const std::int64_t v =
        comm_.max(2 * static_cast<std::int64_t>(solver_.failure_pending() ? n - me : 0) + (need ? 1 : 0));
    if (v >= 2) fail_everywhere(n - static_cast<int>(v / 2));
    const bool any = v > 0;
    ++steps_;
    if (!any) {
      refresh_ghosts();
      return false;
    }
    // cuts move first, so one migration (with the histories) takes everyone home
    if (opt_.balance_every > 0 && steps_ - last_balance_ >= static_cast<std::uint64_t>(opt_.balance_every)) {
      last_balance_ = steps_;
      balance();
    }
    migrate();
    build_ghosts();
    return true;
  }

  /// Owned particles whose slab is another rank's go to the neighbour towards it, with their
  /// pairs' histories; repeated until every particle is home (more than one hop only after the
  /// cuts moved by more than a slab; a particle forwarded so takes along the histories and contact
  /// ages its first hop brought). Ghosts are dropped first.
  void migrate() {
    auto& p = solver_.particles();
    const int me = comm_.rank(), ax = opt_.axis;
    // histories that arrived in this call: a migrant forwarded on (after a cut moved by more than
    // a slab) takes its pairs' along again; the solver gets them once every particle is home
    std::vector<Entry> pool_p, pool_w;
    for (int pass = 0; pass < comm_.size(); ++pass) {
      const std::size_t no = solver_.owned_count();
      std::vector<int> dest(p.size(), me);
      for (std::size_t i = 0; i < no; ++i) {
        if (periodic()) p.x[i] = global_.box.wrap(p.x[i]);
        dest[i] = slabs_.owner(p.x[i][ax]);
      }
      // histories first, before the migrants leave the store
      std::vector<Entry> hp[2], hw[2];
      Buffer out[2];
      std::int64_t leaving = 0;
      // 1: up, 0: down; round the shorter way across a periodic end
      auto dir_of = [&](std::size_t i) {
        if (!periodic()) return dest[i] > me ? 1 : 0;
        const int n = comm_.size();
        return (dest[i] - me + n) % n <= n / 2 ? 1 : 0;
      };
      std::vector<std::uint64_t> leave[2];
      for (std::size_t i = 0; i < no; ++i)
        if (dest[i] != me) leave[dir_of(i)].push_back(p.id[i]);
      for (int d = 0; d < 2; ++d) std::sort(leave[d].begin(), leave[d].end());
      auto leaves = [&](int d, std::uint64_t id) { return std::binary_search(leave[d].begin(), leave[d].end(), id); };
      if (pass == 0) {  // the lists' slots are the last build's (an add or remove since moved the store's)
        const auto& bid = solver_.neighbors().build_ids();
        for (int d = 0; d < 2; ++d)
          if (!leave[d].empty())
            histories_of(solver_.neighbors(), bid, [&](std::size_t i) { return leaves(d, bid[i]); }, hp[d], hw[d]);
      } else {  // a forwarded migrant's pairs came in the pool
        for (int d = 0; d < 2; ++d) {
          if (leave[d].empty()) continue;
          for (const Entry& e : pool_p)
            if (leaves(d, e.first.first) || leaves(d, e.first.second)) hp[d].push_back(e);
          for (const Entry& e : pool_w)
            if (leaves(d, e.first.first)) hw[d].push_back(e);
        }
      }
      // heat: the migrants' contact ages go along, like the histories (a forwarded one's too: the
      // engine holds the ages that came with it)
      if constexpr (solver_type::has_heat) carry_ages(no, dest, dir_of);
      std::vector<std::size_t> gone;
      std::uint64_t count[2] = {0, 0};
      Buffer rec[2];
      for (std::size_t i = 0; i < no; ++i)
        if (dest[i] != me) {
          pack_particle(p, i, rec[dir_of(i)]);
          ++count[dir_of(i)];
          gone.push_back(i);
        }
      leaving = static_cast<std::int64_t>(gone.size());
      migrated_ += gone.size();
      truncate(p, no);  // ghosts go; rebuilt after the migration
      for (std::size_t k = gone.size(); k-- > 0;) p.swap_remove(gone[k]);
      for (int d = 0; d < 2; ++d) {
        Writer w(out[d]);
        w.put(count[d]);
        out[d].insert(out[d].end(), rec[d].begin(), rec[d].end());
        pack_entries(hp[d], out[d]);
        pack_entries(hw[d], out[d]);
      }
      Buffer in[2];
      comm_.sendrecv(out[1], up(), in[0], down());  // up-going arrive from below
      comm_.sendrecv(out[0], down(), in[1], up());
      std::vector<Entry> cp, cw;
      for (auto& b : in) {
        if (b.empty()) continue;
        Reader r(b);
        const auto m = r.template get<std::uint64_t>();
        for (std::uint64_t k = 0; k < m; ++k) {
          const std::size_t i = unpack_particle(p, r);
          if (periodic()) p.x[i] = global_.box.wrap(p.x[i]);
        }
        unpack_entries(r, cp);
        unpack_entries(r, cw);
      }
      solver_.set_ghost_begin(p.size());
      pool_p.insert(pool_p.end(), cp.begin(), cp.end());
      pool_w.insert(pool_w.end(), cw.begin(), cw.end());
      if (comm_.max(leaving) == 0) break;
    }
    if (!pool_p.empty() || !pool_w.empty()) solver_.carry_history(std::move(pool_p), std::move(pool_w));
  }

  /// Move the cuts to even the owned counts (balance_shift on the summed histogram).
  void balance() {
    const auto& p = solver_.particles();
    const int ax = opt_.axis;
    std::vector<double> hist(static_cast<std::size_t>(opt_.balance_bins), 0.0);
    const double lo = global_.box.lo[ax], L = global_.box.length(ax);
    for (std::size_t i = 0; i < solver_.owned_count(); ++i) {
      const double s = (p.x[i][ax] - lo) / L * static_cast<double>(hist.size());
      hist[static_cast<std::size_t>(std::clamp(s, 0.0, static_cast<double>(hist.size() - 1)))] += 1.0;
    }
    comm_.sum_in_place(hist);
    imbalance_ = imbalance(slab_counts(slabs_, hist));
    slabs_ = balance_shift(slabs_, hist, depth_);
    ++rebalances_;
  }

  /// Owned particles within one ghost depth of a face go to the rank across it (shifted by the
  /// box length across a periodic end); send lists are kept for the refreshes.
  void build_ghosts() {
    auto& p = solver_.particles();
    const int me = comm_.rank(), n = comm_.size(), ax = opt_.axis;
    const std::size_t no = solver_.owned_count();
    truncate(p, no);
    const double L = global_.box.length(ax);
    for (int d = 0; d < 2; ++d) { send_[d].clear(); shift_[d] = Vec3{}; }
    if (periodic()) {
      if (me == 0) shift_[0][ax] = L;        // below rank 0 is the top of the box
      if (me == n - 1) shift_[1][ax] = -L;
    }
    for (std::size_t i = 0; i < no; ++i) {
      const double c = p.x[i][ax];
      if (down() >= 0 && c < slabs_.lo(me) + depth_) send_[0].push_back(static_cast<std::uint32_t>(i));
      if (up() >= 0 && c >= slabs_.hi(me) - depth_) send_[1].push_back(static_cast<std::uint32_t>(i));
    }
    Buffer out[2], in[2];
    for (int d = 0; d < 2; ++d)
      for (std::uint32_t i : send_[d]) pack_particle(p, i, out[d], shift_[d]);
    comm_.sendrecv(out[1], up(), in[0], down());
    comm_.sendrecv(out[0], down(), in[1], up());
    for (auto& b : in) {
      Reader r(b);
      while (!r.done()) unpack_particle(p, r);
    }
    ghost_from_[0] = no;
    ghost_from_[1] = no + in[0].size() / record_;
    solver_.set_ghost_begin(no);
  }

  /// Every ghost overwritten from its owner's current state, same slots as at the last build.
  void refresh_ghosts() {
    auto& p = solver_.particles();
    Buffer out[2], in[2];
    for (int d = 0; d < 2; ++d)
      for (std::uint32_t i : send_[d]) pack_particle(p, i, out[d], shift_[d]);
    comm_.sendrecv(out[1], up(), in[0], down());
    comm_.sendrecv(out[0], down(), in[1], up());
    for (int d = 0; d < 2; ++d) {
      Reader r(in[d]);
      for (std::size_t i = ghost_from_[d]; !r.done(); ++i) unpack_particle_into(p, i, r);
    }
  }

  // ---- heat across ranks ----

  /// The thermal solve's view of the ranks: the ghosts' velocities before the update, one double
  /// per ghost along the refresh's send lists, sums and maxima over ranks.
  heat::Halo heat_halo() {
    heat::Halo h;
    // the update reads x, radius, mass, material, id, v and T: since this step's refresh only
    // the owners' second half kick changed v (a new contact's impact speed needs it)
    h.refresh = [this] { exchange_values(solver_.particles().v); };
    h.exchange = [this](std::vector<double>& v) { exchange_values(v); };
    h.sum = [this](double* v, std::size_t k) {
      std::vector<double> s(v, v + k);
      comm_.sum_in_place(s);
      std::copy(s.begin(), s.end(), v);
    };
    h.max = [this](double v) { return comm_.max(v); };
    return h;
  }

  /// v's ghost entries overwritten from their owners' entries (same order as the refresh).
  template <class T>
  void exchange_values(std::vector<T>& v) {
    Buffer out[2], in[2];
    for (int d = 0; d < 2; ++d) {
      Writer w(out[d]);
      for (std::uint32_t i : send_[d]) w.put(v[i]);
      heat_bytes_ += out[d].size();
    }
    comm_.sendrecv(out[1], up(), in[0], down());
    comm_.sendrecv(out[0], down(), in[1], up());
    for (int d = 0; d < 2; ++d) {
      Reader r(in[d]);
      for (std::size_t i = ghost_from_[d]; !r.done(); ++i) v[i] = r.template get<T>();
    }
  }

  /// The contact ages of the particles about to leave go to the rank each goes to; a pair that
  /// was owned-owned here finds its age there (the receiver's own copy wins).
  template <class DirOf>
  void carry_ages(std::size_t no, const std::vector<int>& dest, DirOf&& dir_of) {
    const auto& p = solver_.particles();
    const int me = comm_.rank();
    std::vector<std::uint64_t> ids[2];
    for (std::size_t i = 0; i < no; ++i)
      if (dest[i] != me) ids[dir_of(i)].push_back(p.id[i]);
    Buffer out[2], in[2];
    for (int d = 0; d < 2; ++d) {
      std::sort(ids[d].begin(), ids[d].end());
      Writer w(out[d]);
      if (ids[d].empty()) continue;
      for (const typename solver_type::carried_age_type& a : solver_.thermal().ages_of(
               [&](std::uint64_t id) { return std::binary_search(ids[d].begin(), ids[d].end(), id); }))
        w.put(a);
    }
    comm_.sendrecv(out[1], up(), in[0], down());
    comm_.sendrecv(out[0], down(), in[1], up());
    std::vector<typename solver_type::carried_age_type> got;
    for (auto& b : in) {
      Reader r(b);
      while (!r.done()) got.push_back(r.template get<typename solver_type::carried_age_type>());
    }
    solver_.thermal().carry_ages(got);
  }

  C comm_;
  Settings global_;
  DomainOptions opt_;
  Slabs slabs_;
  double depth_ = 0;
  double rmax_ = 0;  ///< m, the largest radius the ghost depth covers
  solver_type solver_;
  std::vector<std::uint32_t> send_[2];
  Vec3 shift_[2];
  std::size_t ghost_from_[2] = {0, 0};
  std::size_t record_ = record_bytes<particles_type>();
  std::uint64_t steps_ = 0, last_balance_ = 0, migrated_ = 0, rebalances_ = 0;
  double imbalance_ = 1.0;
  std::uint64_t heat_bytes_ = 0;
  std::vector<double> scene_lo_, scene_hi_;  ///< m, per material: the whole domain's radius range
  struct Kept {
    Slabs slabs;
    std::vector<std::uint32_t> send[2];
    Vec3 shift[2];
    std::size_t ghost_from[2] = {0, 0};
    std::uint64_t steps = 0, last_balance = 0;
  } kept_;  ///< this driver's part of the last good state
};

}  // namespace burden::parallel
