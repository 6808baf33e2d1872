// SPDX-License-Identifier: MIT
// burden: the particles' thermal update, folded over a heat policy's mechanisms by their terms
// (heat/terms.hpp). SI units (K, W, J, s, m).
//
// The update, every `interval` DEM steps over dt_th = interval * dt, is backward Euler on the
// particles' network:
//   (C_i/dt_th + sum_j G_ij + G_env,i + G_wall,i) T_i' - sum_j G_ij T_j'
//       = C_i/dt_th T_i + Q_gas,i + G_env,i T_env,i + G_wall,i T_wall
// G_ij summed over the contact and near mechanisms, G_env over the environment ones (radiation,
// as its exact secant conductance at the current temperatures, G_rad = sigma e A (T_local + T_i)
// (T_local^2 + T_i^2), so Q_rad = G_rad (T_local - T_i'): the tangent 4 sigma e A T_i^3 with
// Q_rad(T_i) on the right overshoots T_local by far when a cold particle of small capacity meets a
// hot environment over a long update). The matrix is symmetric positive definite, so the update is
// unconditionally stable and never overshoots a neighbour's, the wall's or the environment's
// temperature however stiff (small c_p, fines, high k, a long interval); pair flows are
// antisymmetric, so conduction conserves energy exactly. The gas's heat Q_gas,i is held over the
// coupling interval with an exponential effective conductance (fluid/coupling.hpp).
//
// Where the pairs come from, at the DEM's cost:
// - contact terms run over the DEM's own neighbour list (every touching pair is listed there);
//   their per-contact histories (the collisional stage's age) are kept on its pairs and carried
//   across its rebuilds by the particles' ids, as the contact laws' histories are;
// - near and environment terms (PFP, radiation's neighbourhood) reach beyond the DEM's cutoff:
//   they run over a near list of the pairs within the policy's reach plus the DEM's skin,
//   rebuilt when the slots changed or a particle moved half a skin since (a copy of the
//   engine, the last good state's, does not carry it: it is rebuilt on demand, to the same order).
// Frozen particles (inverse mass 0) are never listed with each other by the DEM: the contact
// terms of two touching frozen particles come from the near list (built for them alone when the
// policy has no near terms), their histories kept by pair key.
// The solve is a Jacobi-preconditioned conjugate gradient on the pair list itself (no assembled
// matrix), Eigen's algorithm and stopping rule, the same code on one rank and across ranks.
#pragma once
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "../boundary/box.hpp"
#include "../boundary/walls.hpp"
#include "../core/error.hpp"
#include "../core/material.hpp"
#include "../core/particles.hpp"
#include "../neighbor/cell_grid.hpp"
#include "../neighbor/neighbor_list.hpp"
#include "transfer.hpp"

#if defined(BURDEN_WITH_OPENMP) && defined(_OPENMP)
#include <omp.h>
#define BURDEN_HEAT_OMP 1
#else
#define BURDEN_HEAT_OMP 0
#endif

namespace burden::heat {

namespace detail {
/// A mechanism without a per-contact history, I its place in the policy (distinct empty types
/// share no address, so a pack of them stores nothing).
template <std::size_t I>
struct NoHistory {};
/// The per-contact histories of a policy, one per mechanism (empty for most): trivially copyable,
/// zero while the particles are apart, of the pair (no side: it is never flipped).
template <class... Hs>
struct HistoryPack {};
template <class H, class... Rest>
struct HistoryPack<H, Rest...> {
  [[no_unique_address]] H head{};
  [[no_unique_address]] HistoryPack<Rest...> tail{};
};
template <std::size_t I, class P>
constexpr auto& history_at(P& p) noexcept {
  if constexpr (I == 0) return p.head;
  else return history_at<I - 1>(p.tail);
}
template <class P>
bool all_zero(const P& p) noexcept {
  if constexpr (std::is_empty_v<P>) {
    return true;
  } else {
    static_assert(std::is_trivially_copyable_v<P>);
    return is_zero(p);
  }
}
/// A near list stores no history; a copy of it is no list (rebuilt where it is needed).
struct NoPairState {
  NoPairState flipped() const noexcept { return *this; }
};
struct NearList {
  NeighborList<NoPairState> list;
  bool valid = false;
  NearList() = default;
  NearList(const NearList&) {}
  NearList& operator=(const NearList&) {
    valid = false;
    return *this;
  }
  NearList(NearList&&) noexcept = default;
  NearList& operator=(NearList&&) noexcept = default;
};
}  // namespace detail

template <class H>
class Engine;

/// The particles' thermal state beyond their fields: the contact histories, the booked heat and
/// the update's working lists. Owned by the solver, copied with its good state.
template <class... Ms>
class Engine<Transfer<Ms...>> {
 public:
  using policy_type = Transfer<Ms...>;
  using rates_type = Rates<policy_type>;
  static constexpr std::size_t size = sizeof...(Ms);

 private:
  template <std::size_t I>
  using mech = std::tuple_element_t<I, std::tuple<Ms...>>;
  template <class M, class T>
  static constexpr bool is = std::is_same_v<term_t<M>, T>;
  template <class M>
  static constexpr bool is_pair = is<M, term::contact> || is<M, term::near>;
  template <class M>
  static constexpr bool contact_history = is<M, term::contact> && requires { typename M::History; };
  template <class M>
  static constexpr bool claims = [] {
    if constexpr (requires { M::claims_contact_time; }) return bool(M::claims_contact_time);
    else return false;
  }();
  template <std::size_t I, class M, bool = contact_history<M>>
  struct history_of {
    using type = detail::NoHistory<I>;
  };
  template <std::size_t I, class M>
  struct history_of<I, M, true> {
    using type = typename M::History;
  };
  template <class Seq>
  struct pack_for;
  template <std::size_t... I>
  struct pack_for<std::index_sequence<I...>> {
    using type = detail::HistoryPack<typename history_of<I, mech<I>>::type...>;
  };
  /// Each pair (environment) mechanism's slot among those of its kind, in the list's order; -1 for others.
  static constexpr std::array<int, size> pair_slot = [] {
    std::array<int, size> a{};
    int k = 0;
    std::size_t i = 0;
    ((a[i++] = is_pair<Ms> ? k++ : -1), ...);
    return a;
  }();
  static constexpr std::array<int, size> env_slot = [] {
    std::array<int, size> a{};
    int k = 0;
    std::size_t i = 0;
    ((a[i++] = is<Ms, term::environment> ? k++ : -1), ...);
    return a;
  }();
  static constexpr std::size_t n_pair = ((is_pair<Ms> ? 1 : 0) + ... + 0);
  static constexpr std::size_t n_env = ((is<Ms, term::environment> ? 1 : 0) + ... + 0);
  static constexpr bool has_contact = policy_type::template has_term<term::contact>;
  static constexpr bool has_near = policy_type::template has_term<term::near> || n_env > 0;
  static constexpr bool has_wall = policy_type::template has_term<term::wall>;
  static constexpr bool has_gas = policy_type::has_convection;

  template <class F, std::size_t... I>
  static constexpr void each(F&& f, std::index_sequence<I...>) {
    (f.template operator()<I>(), ...);
  }
  /// f<I>() for every mechanism, in the list's order.
  template <class F>
  static constexpr void for_each_mechanism(F&& f) {
    each(f, std::index_sequence_for<Ms...>{});
  }

 public:
  using history_type = typename pack_for<std::index_sequence_for<Ms...>>::type;
  static constexpr bool has_contact_history = !std::is_empty_v<history_type>;
  /// A contact's history as a migrating particle carries it (parallel/domain.hpp), keyed by the
  /// pair's ids (lower << 32 ^ higher).
  struct Carried {
    std::uint64_t key;
    history_type h;
  };
  using carried_type = Carried;

  Engine() = default;
  explicit Engine(policy_type policy, Settings s) : h_(std::move(policy)), s_(std::move(s)) { s_.validate(); }
  const policy_type& policy() const noexcept { return h_; }
  policy_type& policy() noexcept { return h_; }
  const Settings& settings() const noexcept { return s_; }
  /// The rates of the last update, W, by mechanism.
  const rates_type& rates() const noexcept { return rates_; }
  /// Heat booked since the start, by mechanism, J.
  const rates_type& totals() const noexcept { return totals_; }
  std::uint64_t updates() const noexcept { return updates_; }
  /// Conjugate-gradient iterations of the last update.
  int iterations() const noexcept { return iterations_; }
  /// Near-list builds so far, and the conducting pairs of the last update (diagnostics).
  std::uint64_t near_builds() const noexcept { return near_builds_; }
  /// Near-list patches so far (refresh_near_list: a few particles searched again, not all).
  std::uint64_t near_patches() const noexcept { return near_patches_; }
  std::size_t conducting_pairs() const noexcept { return gt_.size(); }
  /// The conducting pairs of the last update, for a program that sums them by region
  /// (recurrence/recorder.hpp): pair k joins the particles in slots pair_i(k) and pair_j(k) (as
  /// the slots were at that update) with pair_conductances(k)[s], W/K, for each contact and near
  /// mechanism s in the policy's order; pair_mechanism(s) is s's index in the policy.
  static constexpr std::size_t pair_mechanisms = n_pair;
  static constexpr std::size_t pair_mechanism(std::size_t s) noexcept {
    for (std::size_t i = 0; i < size; ++i)
      if (pair_slot[i] == static_cast<int>(s)) return i;
    return size;
  }
  std::size_t pair_count() const noexcept { return pi_.size(); }
  std::uint32_t pair_i(std::size_t k) const noexcept { return pi_[k]; }
  std::uint32_t pair_j(std::size_t k) const noexcept { return pj_[k]; }
  const double* pair_conductances(std::size_t k) const noexcept { return g_.data() + k * n_pair; }
  /// The particle-wall terms of the last update: f(slot, mechanism index, G in W/K, T_wall in K).
  template <class F>
  void for_each_wall_term(F&& f) const {
    for (const WallTerm& w : wall_terms_) f(w.i, w.mechanism, w.G, w.T);
  }
  /// Wall time spent in each part of the updates so far, s (the profile of docs/performance.md).
  struct Profile {
    double sources = 0, contact = 0, near_build = 0, near = 0, walls = 0, solve = 0, book = 0;
    double total() const noexcept { return sources + contact + near_build + near + walls + solve + book; }
  };
  const Profile& profile() const noexcept { return profile_; }

  /// The farthest centre distance any mechanism looks, for particles of radius at most rmax
  /// (a domain's ghosts must reach as far, parallel/domain.hpp): touching for contact terms,
  /// each near and environment mechanism's own reach.
  static constexpr double cutoff(double rmax) noexcept {
    double c = has_contact ? 2.0 * rmax : 0.0;
    for_each_mechanism([&]<std::size_t I>() {
      using M = mech<I>;
      if constexpr (is<M, term::near> || is<M, term::environment>) c = std::max(c, M::reach(rmax, rmax));
    });
    return c;
  }

  /// The histories of the contacts of the particles `pick(id)` selects (a domain's migrants),
  /// sorted by key.
  template <class Pick>
  std::vector<Carried> ages_of(Pick&& pick) const {
    std::vector<Carried> out;
    for (const Carried& c : held())
      if (pick(c.key >> 32) || pick(c.key & 0xffffffffu)) out.push_back(c);
    return out;
  }
  /// Histories a migrant brought; this rank's own copy of a pair wins.
  void carry_ages(const std::vector<Carried>& in) { pending_.insert(pending_.end(), in.begin(), in.end()); }
  /// Checkpoints across rank counts (parallel/domain.hpp): these histories replace every one held.
  void set_ages(const std::vector<Carried>& in) {
    pending_ = in;
    frozen_hist_.clear();
    hist_.clear();
    hist_key_.clear();
    hist_aligned_ = false;
  }

  /// Check the materials' thermal data before a run.
  void check(const MaterialTable& m) {
    for (std::size_t k = 0; k < m.size(); ++k) m[k].validate("material '" + m[k].name + "'");
    prepared_ = false;
  }

  /// One thermal update over dt. `gas_at(x)` gives the gas at a position; `walls(fn)` calls
  /// fn(particle, wall, distance, wall material) for each particle-wall pair of the lists;
  /// `lists` is the DEM's neighbour list, built for the particles as they are now, and `skin` its
  /// skin. With a halo, the rates and totals are sums over every rank's particles.
  template <class P, class GasAt, class WallContacts, class Lists>
  void update(P& p, const MaterialTable& mat, const Box& box, double dt, GasAt&& gas_at, WallContacts&& walls,
              const Lists& lists, double skin, const Halo* halo = nullptr) {
    const std::size_t n = p.size();
    rows_ = halo ? std::min(halo->owned, n) : n;  // ghosts: columns only
    auto& T = p.template get<field::Temperature>();
    auto& Q = p.template get<field::HeatFlow>();
    Q.assign(n, 0.0);
    rates_type r;
    diag_.assign(n, 0.0);
    rhs_.assign(n, 0.0);
    pi_.clear();
    pj_.clear();
    g_.clear();
    gt_.clear();
    wall_terms_.clear();
    ++sweep_;
    if (n == 0 && !halo) {
      rates_ = r;
      return;
    }
    using clock = std::chrono::steady_clock;
    auto t0 = clock::now();
    auto lap = [&t0](double& acc) {
      const auto t1 = clock::now();
      acc += std::chrono::duration<double>(t1 - t0).count();
      t0 = t1;
    };
    if (!prepared_ || gas_conductivity_ != prepared_kf_ || mat.size() != prepared_materials_) prepare(mat);
    // capacities and the explicit sources
    for (std::size_t i = 0; i < n; ++i) {
      const double C = p.mass[i] * mat[p.material[i]].heat_capacity;
      diag_[i] = C / dt;
      rhs_[i] = C / dt * T[i];
    }
    if constexpr (has_gas) {
      const auto& qg = p.template get<field::GasHeat>();
      double her = 0.0, net = 0.0;
      for (std::size_t i = 0; i < rows_; ++i) {
        rhs_[i] += qg[i];
        her += std::abs(qg[i]);
        net += qg[i];
      }
      for_each_mechanism([&]<std::size_t I>() {
        if constexpr (is<mech<I>, term::gas>) r.her[I] = her, r.net[I] = net;
      });
    }
    const NearestImage image(box);
    lap(profile_.sources);
    if constexpr (has_contact) contact_pass(p, mat, image, dt, lists);
    lap(profile_.contact);
    if constexpr (has_near || has_contact) near_pass(p, mat, box, image, dt, gas_at, lists, skin, [&] { lap(profile_.near_build); });
    lap(profile_.near);
    if constexpr (has_wall)
      walls([&](std::size_t i, std::size_t wall, double distance, std::size_t wall_material) {
        if (wall >= s_.wall_temperature.size() || std::isnan(s_.wall_temperature[wall])) return;
        const double ov = p.radius[i] - distance;
        if (!(ov > 0)) return;
        const double k_i = mat[p.material[i]].conductivity;
        // the wall's own conductivity comes from its material; its index is not the particle's
        const double k_w = mat[wall_material].conductivity;
        for_each_mechanism([&]<std::size_t I>() {
          if constexpr (is<mech<I>, term::wall>) {
            const double G = h_.template get<mech<I>>().wall(p.radius[i], ov, k_i, k_w);
            diag_[i] += G;
            rhs_[i] += G * s_.wall_temperature[wall];
            wall_terms_.push_back({i, I, G, s_.wall_temperature[wall]});
          }
        });
      });
    lap(profile_.walls);
    solve(halo, T, n);
    lap(profile_.solve);
    book(p, r, halo);
    lap(profile_.book);
    rates_ = r;
    totals_ += r.scaled(dt);
    ++updates_;
  }

  /// Checkpoints (io/checkpoint.hpp). The heat section keeps format version 2's layout for the
  /// thesis's mechanisms: nine booked rates (convection, static, collisional, PFP, radiation, wall
  /// HER, then the net convection, radiation and wall heat) and as many totals, the counters, then
  /// the contact histories by pair key, sorted; a policy with other mechanisms appends their HER
  /// and net heat (rate, total) at the end, so no earlier file changes meaning.
  template <class Out>
  void save(Out& out) const {
    out.put(s_.interval, legacy(rates_), legacy(totals_), updates_, sweep_, gas_conductivity_);
    const std::vector<Carried> held_now = held();
    out.put(static_cast<std::uint64_t>(held_now.size()));
    if constexpr (has_contact_history)
      for (const Carried& c : held_now) out.put(c.key, c.h, sweep_);
    for_each_mechanism([&]<std::size_t I>() {
      if constexpr (legacy_her<mech<I>>() < 0) out.put(rates_.her[I], rates_.net[I], totals_.her[I], totals_.net[I]);
    });
  }
  template <class In>
  void load(In& in) {
    in.expect("heat interval, DEM steps", s_.interval);
    std::array<double, 9> lr{}, lt{};
    in.get(lr, lt, updates_, sweep_, gas_conductivity_);
    rates_ = from_legacy(lr);
    totals_ = from_legacy(lt);
    const auto n = in.template read<std::uint64_t>();
    constexpr std::size_t entry = 16 + (has_contact_history ? sizeof(history_type) : 0);
    if (n > in.left() / entry) in.fail("truncated: " + std::to_string(n) + " contact ages do not fit the section");
    if (n > 0 && !has_contact_history) in.fail(std::to_string(n) + " contact ages for a heat policy that keeps none");
    pending_.clear();
    if constexpr (has_contact_history) {
      pending_.resize(n);
      for (Carried& c : pending_) {
        std::uint64_t seen = 0;
        in.get(c.key, c.h, seen);
      }
    }
    for_each_mechanism([&]<std::size_t I>() {
      if constexpr (legacy_her<mech<I>>() < 0) in.get(rates_.her[I], rates_.net[I], totals_.her[I], totals_.net[I]);
    });
    hist_.clear();
    hist_key_.clear();
    frozen_hist_.clear();
    hist_aligned_ = false;
    near_ = {};
    bad_ = -1;
  }

  /// OpenMP threads the update may use (the solver's own count; 0: the default).
  void set_threads(int n) noexcept { threads_ = n; }

  /// Index of a particle whose temperature went non-finite or non-positive in the last update, or -1.
  long bad_particle() const noexcept { return bad_; }
  void clear_bad() noexcept { bad_ = -1; }

  /// The gas conductivity near terms (PFP) use (the solver sets it from the gas, or ambient air).
  double gas_conductivity_ = 0.0262;

 private:
  struct WallTerm {
    std::size_t i, mechanism;
    double G, T;
  };

  // ---- the pair passes ----
  // Threads take contiguous ranges of rows and write their pairs to their own chunk; the chunks
  // are joined in row order and the diagonal summed after, in that order, and each particle's
  // neighbourhood is summed over its own pairs and then the pairs it is the partner of: the update
  // is the same to the bit on any number of threads.

  /// One thread's pairs of one pass.
  struct Chunk {
    std::vector<std::uint32_t> pi, pj;
    std::vector<double> g;  ///< n_pair per pair
    std::vector<Carried> frozen;
    void clear() {
      pi.clear();
      pj.clear();
      g.clear();
      frozen.clear();
    }
    void push(std::size_t i, std::size_t j, const std::array<double, n_pair>& gs) {
      double G = 0.0;
      for (double v : gs) G += v;
      if (!(G > 0.0)) return;
      pi.push_back(static_cast<std::uint32_t>(i));
      pj.push_back(static_cast<std::uint32_t>(j));
      g.insert(g.end(), gs.begin(), gs.end());
    }
  };

  int team(std::size_t n) const noexcept {
#if BURDEN_HEAT_OMP
    const int t = threads_ > 0 ? threads_ : omp_get_max_threads();
    return n >= 2048 ? std::max(t, 1) : 1;
#else
    (void)n;
    return 1;
#endif
  }

  /// body(lo, hi, thread) over [0, rows) split into `threads` contiguous ranges.
  template <class Body>
  static void over_ranges(std::size_t rows, int threads, Body&& body) {
#if BURDEN_HEAT_OMP
    if (threads > 1) {
#pragma omp parallel num_threads(threads)
      {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        const auto T = static_cast<std::size_t>(omp_get_num_threads());  // may be fewer than asked
        body(rows * t / T, rows * (t + 1) / T, t);
      }
      return;
    }
#endif
    (void)threads;
    body(std::size_t{0}, rows, std::size_t{0});
  }

  /// The chunks' pairs, in order, into the update's list; their conductances onto the diagonal.
  void join(std::vector<Chunk>& chunks) {
    for (Chunk& c : chunks) {
      pi_.insert(pi_.end(), c.pi.begin(), c.pi.end());
      pj_.insert(pj_.end(), c.pj.begin(), c.pj.end());
      g_.insert(g_.end(), c.g.begin(), c.g.end());
    }
    const std::size_t first = gt_.size();
    gt_.resize(pi_.size());
    for (std::size_t k = first; k < pi_.size(); ++k) {
      double G = 0.0;
      for (std::size_t s = 0; s < n_pair; ++s) G += g_[k * n_pair + s];
      gt_[k] = G;
      diag_[pi_[k]] += G;
      diag_[pj_[k]] += G;
    }
  }

  /// The pair as the near terms see it: geometry, materials (and, for contact terms, motion).
  template <bool Motion, class P>
  PairView view(const P& p, const MaterialTable& mat, std::size_t i, std::size_t j, const Vec3& d, double dist,
                double dt) const {
    const double ri = p.radius[i], rj = p.radius[j];
    PairView q{};
    q.ri = ri;
    q.rj = rj;
    q.dist = dist;
    q.overlap = ri + rj - dist;
    q.R = 2.0 * ri * rj / (ri + rj);
    q.r_eff = 0.5 * q.R;
    q.contact_radius = StaticConduction::hertz_contact_radius(q.r_eff, q.overlap);
    q.d = d;
    if constexpr (Motion) {
      q.vi = p.v[i];
      q.vj = p.v[j];
      q.mass_i = p.mass[i];
      q.mass_j = p.mass[j];
    }
    q.ai = p.material[i];
    q.aj = p.material[j];
    q.mi = &mat[q.ai];
    q.mj = &mat[q.aj];
    q.dt = dt;
    return q;
  }

  /// The contact mechanisms on one touching pair: those that take part of the contact's time
  /// first, then the rest.
  void run_contact(PairView& q, std::array<double, n_pair>& g, history_type& h) const {
    auto run = [&]<std::size_t I>() {
      using M = mech<I>;
      if constexpr (is<M, term::contact>) {
        if constexpr (contact_history<M>) g[pair_slot[I]] = h_.template get<M>().contact(q, detail::history_at<I>(h));
        else g[pair_slot[I]] = h_.template get<M>().contact(q);
      }
    };
    for_each_mechanism([&]<std::size_t I>() {
      if constexpr (claims<mech<I>>) run.template operator()<I>();
    });
    for_each_mechanism([&]<std::size_t I>() {
      if constexpr (!claims<mech<I>>) run.template operator()<I>();
    });
  }

  /// Contact terms over the DEM's list; their histories follow its pairs.
  template <class P, class Lists>
  void contact_pass(const P& p, const MaterialTable& mat, const NearestImage& image, double dt, const Lists& lists) {
    if constexpr (has_contact_history) align_histories(p, lists);
    const std::size_t rows = std::min(rows_, lists.offset.empty() ? 0 : lists.offset.size() - 1);
    const int T = team(p.size());
    contact_chunks_.resize(static_cast<std::size_t>(T));
    for (Chunk& c : contact_chunks_) c.clear();  // a team smaller than asked leaves some unused
    over_ranges(rows, T, [&](std::size_t lo, std::size_t hi, std::size_t t) {
      Chunk& out = contact_chunks_[t];
      for (std::size_t i = lo; i < hi; ++i) {
        const Vec3 xi = p.x[i];
        const double ri = p.radius[i];
        for (std::uint32_t k = lists.offset[i]; k < lists.offset[i + 1]; ++k) {
          const std::uint32_t j = lists.partner[k];
          const Vec3 d = image(p.x[j] - xi);
          const double d2 = norm2(d), cut = ri + p.radius[j];
          if (!(d2 < cut * cut)) {
            if constexpr (has_contact_history) hist_[k] = history_type{};  // apart: the contact ended
            continue;
          }
          PairView q = view<true>(p, mat, i, j, d, std::sqrt(d2), dt);
          std::array<double, n_pair> g{};
          if constexpr (has_contact_history) {
            run_contact(q, g, hist_[k]);
          } else {
            history_type none{};
            run_contact(q, g, none);
          }
          out.push(i, j, g);
        }
      }
    });
    join(contact_chunks_);
  }

  /// Near and environment terms over the near list, and the contact terms of pairs of frozen
  /// particles (which the DEM never lists). Pass 1 over the pairs: their distance, the near and
  /// frozen contact terms; pass 2 over the particles: the environment terms from each one's
  /// neighbours.
  template <class P, class GasAt, class Lists, class Built>
  void near_pass(const P& p, const MaterialTable& mat, const Box& box, const NearestImage& image, double dt,
                 GasAt&& gas_at, const Lists& lists, double skin, Built&& built) {
    const std::size_t n = p.size();
    bool frozen = false;
    if constexpr (has_contact)
      for (std::size_t i = 0; i < n && !frozen; ++i) frozen = p.inv_mass[i] == 0.0;
    if (n == 0 || !(has_near || frozen)) {
      frozen_hist_.clear();
      return;
    }
    double rmax = 0;
    for (double rr : p.radius) rmax = std::max(rmax, rr);
    const double reach = cutoff(rmax);
    refresh_near_list(p, box, lists, skin, reach);
    built();
    const auto& nl = near_.list;
    const double reach2 = reach * reach;
    const std::size_t rows = std::min(rows_, nl.offset.empty() ? 0 : nl.offset.size() - 1);
    const int T = team(n);
    near_chunks_.resize(static_cast<std::size_t>(T));
    for (Chunk& c : near_chunks_) c.clear();  // a team smaller than asked leaves some unused
    if constexpr (n_env > 0) dist_.resize(nl.partner.size());
    over_ranges(rows, T, [&](std::size_t lo, std::size_t hi, std::size_t t) {
      Chunk& out = near_chunks_[t];
      for (std::size_t i = lo; i < hi; ++i) {
        const Vec3 xi = p.x[i];
        const double ri = p.radius[i];
        for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
          const std::uint32_t j = nl.partner[k];
          const Vec3 d = image(p.x[j] - xi);
          const double d2 = norm2(d);
          if (d2 >= reach2) {  // most of the list: no square root for them
            if constexpr (n_env > 0) dist_[k] = std::numeric_limits<double>::infinity();
            continue;
          }
          const double dist = std::sqrt(d2), rj = p.radius[j];
          if constexpr (n_env > 0) dist_[k] = dist;
          if constexpr (has_contact)
            if (frozen && p.inv_mass[i] == 0.0 && p.inv_mass[j] == 0.0 && dist < ri + rj) {
              PairView q = view<true>(p, mat, i, j, d, dist, dt);
              std::array<double, n_pair> g{};
              Carried c{pair_key(p.id[i], p.id[j]), {}};
              if constexpr (has_contact_history) {
                auto it = std::lower_bound(frozen_hist_.begin(), frozen_hist_.end(), c.key,
                                           [](const Carried& a, std::uint64_t kk) { return a.key < kk; });
                if (it != frozen_hist_.end() && it->key == c.key) c.h = it->h;
              }
              run_contact(q, g, c.h);
              if constexpr (has_contact_history)
                if (!detail::all_zero(c.h)) out.frozen.push_back(c);
              out.push(i, j, g);
            }
          if constexpr (policy_type::template has_term<term::near>) {
            std::array<double, n_pair> g{};
            bool any = false;
            PairView q{};
            for_each_mechanism([&]<std::size_t I>() {
              using M = mech<I>;
              if constexpr (is<M, term::near>) {
                if (!(dist < M::reach(ri, rj))) return;
                if (!any) {
                  q = view<false>(p, mat, i, j, d, dist, dt);
                  q.gas = gas_at(0.5 * (xi + xi + d));
                  q.k_f = gas_conductivity_;
                  any = true;
                }
                g[pair_slot[I]] = h_.template get<M>().near(q);
              }
            });
            if (any) out.push(i, j, g);
          }
        }
      }
    });
    std::vector<Carried> frozen_next;
    for (const Chunk& c : near_chunks_) frozen_next.insert(frozen_next.end(), c.frozen.begin(), c.frozen.end());
    std::sort(frozen_next.begin(), frozen_next.end(), [](const Carried& a, const Carried& b) { return a.key < b.key; });
    frozen_hist_ = std::move(frozen_next);
    join(near_chunks_);
    if constexpr (n_env > 0) {
      const auto& Tp = p.template get<field::Temperature>();
      env_G_.assign(n_env * rows_, 0.0);
      env_T_.assign(n_env * rows_, 0.0);
      over_ranges(rows_, T, [&](std::size_t lo, std::size_t hi, std::size_t) {
        for (std::size_t i = lo; i < hi; ++i) {
          const double ri = p.radius[i];
          const GasView g = gas_at(p.x[i]);
          const bool listed = i < rows;
          for_each_mechanism([&]<std::size_t I>() {
            using M = mech<I>;
            if constexpr (is<M, term::environment>) {
              typename M::Neighbourhood nb{};
              if (listed) {
                for (std::uint32_t k = nl.offset[i]; k < nl.offset[i + 1]; ++k)  // its own pairs
                  M::neighbour(dist_[k], ri, p.radius[nl.partner[k]], Tp[nl.partner[k]], nb);
                for (std::uint32_t r = nl.rev_offset[i]; r < nl.rev_offset[i + 1]; ++r) {  // those it is partner of
                  const std::uint32_t k = nl.rev_pair[r], o = nl.owner[k];
                  M::neighbour(dist_[k], ri, p.radius[o], Tp[o], nb);
                }
              }
              const auto ex = h_.template get<M>().environment(nb, g, mat[p.material[i]], ri, Tp[i]);
              diag_[i] += ex.G;
              rhs_[i] += ex.G * ex.T;
              env_G_[env_slot[I] * rows_ + i] = ex.G;
              env_T_[env_slot[I] * rows_ + i] = ex.T;
            }
          });
        }
      });
    }
  }

  /// The near list, kept valid for every update: it lists every pair within the reach plus the
  /// skin of each other's reference positions (where each particle was when its row was last
  /// searched), so a pair within the reach now is listed while no particle has moved half the
  /// skin from its reference. Rebuilt by a cell search of every particle when first needed, when
  /// a domain's rows changed, or when many particles must be searched again; otherwise patched
  /// (`heat::Settings::patch_near_list`): the pairs of particles that stayed are carried through
  /// a sort's new slots, and only the particles added or moved half the skin are searched again
  /// (a discharging bed's few falling spheres and fresh charge, where a rebuild at every update
  /// cost a tenth of the ch. 5 thesis step). Each row is kept in ascending order, as a build
  /// writes it, so the pairs within the reach come in the same order as after a rebuild and the
  /// temperatures are the same to the bit (tested).
  template <class P, class Lists>
  void refresh_near_list(const P& p, const Box& box, const Lists&, double skin, double reach) {
    const std::size_t n = p.size();
    const double near_skin = skin, cell = std::max(reach + near_skin, 1e-12);
    const NearestImage image(box);
    bool full = !near_.valid || near_rows_ != rows_ || rows_ != n || near_.list.build_positions().size() != near_ids_.size() ||
                near_.list.offset.size() != near_ids_.size() + 1;
    if (!full) {
      const auto& xb = near_.list.build_positions();
      const std::size_t n_old = near_ids_.size();
      constexpr std::uint32_t none = ~std::uint32_t{0};
      const bool same_slots = n_old == n && std::equal(near_ids_.begin(), near_ids_.end(), p.id.begin());
      if (same_slots) {  // the common case, at most updates: nothing to do unless one moved half the skin
        double worst = 0.0;
        for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, norm2(image(p.x[i] - xb[i])));
        if (!(worst > 0.25 * near_skin * near_skin)) return;
      }
      // the old slot of each particle, by id (the slots are the same unless sorted, added or removed)
      old_of_.assign(n, none);
      if (same_slots) {
        for (std::size_t i = 0; i < n; ++i) old_of_[i] = static_cast<std::uint32_t>(i);
      } else {
        by_id_.resize(n_old);
        for (std::size_t o = 0; o < n_old; ++o) by_id_[o] = {near_ids_[o], static_cast<std::uint32_t>(o)};
        std::sort(by_id_.begin(), by_id_.end());
        for (std::size_t i = 0; i < n; ++i) {
          auto it = std::lower_bound(by_id_.begin(), by_id_.end(), std::pair{p.id[i], std::uint32_t{0}});
          if (it != by_id_.end() && it->first == p.id[i]) old_of_[i] = it->second;
        }
      }
      // who is searched again: the added, and those half the skin from their reference
      x_ref_.resize(n);
      moving_.assign(n, 0);
      std::size_t movers = 0;
      bool moved_slots = n != n_old;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t o = old_of_[i];
        moved_slots = moved_slots || o != i;
        if (o == none || norm2(image(p.x[i] - xb[o])) > 0.25 * near_skin * near_skin) {
          x_ref_[i] = p.x[i];
          moving_[i] = 1;
          ++movers;
        } else {
          x_ref_[i] = xb[o];
        }
      }
      if (movers == 0 && !moved_slots) return;  // valid as it is
      full = !s_.patch_near_list || 8 * movers > n;
      if (!full) {
        half_reach_.assign(n, 0.5 * reach);
        patch_near_list(box, image, cell, near_skin, n_old, movers, moved_slots);
        near_ids_.assign(p.id.begin(), p.id.end());
        ++near_patches_;
        return;
      }
    }
    half_reach_.assign(n, 0.5 * reach);
    ones_.assign(n, 1.0);  // frozen particles too: their near terms are kept
    grid_.build(box, p.x, cell);
    near_.list.build(box, no_walls_, p.x, half_reach_, ones_, p.id, grid_, near_skin, rows_, team(n));
    near_ids_.assign(p.id.begin(), p.id.end());
    near_rows_ = rows_;
    near_.valid = true;
    ++near_builds_;
  }

  /// refresh_near_list's patch: the old list's pairs of particles that stayed (their slots now
  /// old_of_'s inverse), the moving_ particles' pairs found by a cell search over the reference
  /// positions x_ref_, each row sorted where it changed.
  void patch_near_list(const Box& box, const NearestImage& image, double cell, double near_skin, std::size_t n_old,
                       std::size_t movers, bool moved_slots) {
    const std::size_t n = old_of_.size();
    constexpr std::uint32_t none = ~std::uint32_t{0};
    const auto& ol = near_.list;
    new_of_.assign(n_old, none);
    for (std::size_t i = 0; i < n; ++i)
      if (old_of_[i] != none && !moving_[i]) new_of_[old_of_[i]] = static_cast<std::uint32_t>(i);
    // the movers' pairs: every particle within the cutoff of its reference position (two movers
    // once, from the lower slot)
    mover_pairs_.clear();
    mover_pairs_.reserve(movers * 64);
    grid_.build(box, x_ref_, cell);
    for (std::size_t m = 0; m < n; ++m) {
      if (!moving_[m]) continue;
      const Vec3 xm = x_ref_[m];
      const double rm = half_reach_[m] + near_skin;
      grid_.for_each_near(grid_.coord(xm), [&](std::uint32_t j) {
        if (j == m || (moving_[j] && j < m)) return;
        const double cut = rm + half_reach_[j];
        if (norm2(image(x_ref_[j] - xm)) < cut * cut)
          mover_pairs_.push_back({static_cast<std::uint32_t>(std::min<std::size_t>(m, j)), static_cast<std::uint32_t>(std::max<std::size_t>(m, j))});
      });
    }
    // rows: counted, then filled (kept pairs in the old rows' order, then the movers')
    rows_new_.assign(n + 1, 0);
    sorted_.assign(n, moved_slots ? 1 : 0);  // a sort's new slots put a row's partners out of order
    for (std::size_t o = 0; o < n_old; ++o) {
      const std::uint32_t a = new_of_[o];
      if (a == none) continue;
      for (std::uint32_t k = ol.offset[o]; k < ol.offset[o + 1]; ++k) {
        const std::uint32_t b = new_of_[ol.partner[k]];
        if (b != none) ++rows_new_[std::min(a, b) + 1];
      }
    }
    for (const auto& [a, b] : mover_pairs_) {
      ++rows_new_[a + 1];
      sorted_[a] = 1;
    }
    for (std::size_t i = 0; i < n; ++i) rows_new_[i + 1] += rows_new_[i];
    partners_new_.resize(rows_new_[n]);
    fill_.assign(rows_new_.begin(), rows_new_.end() - 1);
    for (std::size_t o = 0; o < n_old; ++o) {
      const std::uint32_t a = new_of_[o];
      if (a == none) continue;
      for (std::uint32_t k = ol.offset[o]; k < ol.offset[o + 1]; ++k) {
        const std::uint32_t b = new_of_[ol.partner[k]];
        if (b == none) continue;
        if (a < b) partners_new_[fill_[a]++] = b;
        else {
          partners_new_[fill_[b]++] = a;
          sorted_[b] = 1;
        }
      }
    }
    for (const auto& [a, b] : mover_pairs_) partners_new_[fill_[a]++] = b;
    for (std::size_t i = 0; i < n; ++i)
      if (sorted_[i])
        std::sort(partners_new_.begin() + rows_new_[i], partners_new_.begin() + rows_new_[i + 1]);
    near_.list.assign(rows_new_, partners_new_, x_ref_);
  }

  /// The contact histories follow the DEM list's pairs: after each of its builds (or a load, or
  /// histories carried in) they are carried over by the pairs' ids.
  template <class P, class Lists>
  void align_histories(const P& p, const Lists& lists) {
    if (hist_aligned_ && hist_builds_ == lists.builds() && hist_.size() == lists.partner.size()) return;
    std::vector<Carried> old = held();  // own first, then carried in, sorted by key
    pending_.clear();
    const std::size_t pairs = lists.partner.size();
    hist_.assign(pairs, history_type{});
    hist_key_.assign(pairs, 0);
    std::vector<char> used(old.size(), 0);
    const std::size_t n = lists.offset.empty() ? 0 : lists.offset.size() - 1;
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = lists.offset[i]; k < lists.offset[i + 1]; ++k) {
        const std::uint64_t key = pair_key(p.id[i], p.id[lists.partner[k]]);
        hist_key_[k] = key;
        if (old.empty()) continue;
        auto it = std::lower_bound(old.begin(), old.end(), key, [](const Carried& c, std::uint64_t kk) { return c.key < kk; });
        if (it != old.end() && it->key == key) {
          hist_[k] = it->h;
          used[static_cast<std::size_t>(it - old.begin())] = 1;
        }
      }
    // the rest: pairs of frozen particles (the near pass keeps those still touching), or ended
    frozen_hist_.clear();
    for (std::size_t m = 0; m < old.size(); ++m)
      if (!used[m]) frozen_hist_.push_back(old[m]);
    hist_builds_ = lists.builds();
    hist_aligned_ = true;
  }

  /// Every contact history held: the aligned ones, then those carried in (the first of a key
  /// wins), sorted by key.
  std::vector<Carried> held() const {
    std::vector<Carried> out;
    if constexpr (has_contact_history) {
      if (hist_aligned_)
        for (std::size_t k = 0; k < hist_.size(); ++k)
          if (!detail::all_zero(hist_[k])) out.push_back({hist_key_[k], hist_[k]});
      out.insert(out.end(), frozen_hist_.begin(), frozen_hist_.end());
      out.insert(out.end(), pending_.begin(), pending_.end());
      std::stable_sort(out.begin(), out.end(), [](const Carried& a, const Carried& b) { return a.key < b.key; });
      out.erase(std::unique(out.begin(), out.end(), [](const Carried& a, const Carried& b) { return a.key == b.key; }),
                out.end());
    }
    return out;
  }

  void prepare(const MaterialTable& mat) {
    for_each_mechanism([&]<std::size_t I>() {
      using M = mech<I>;
      if constexpr (requires(M& m) { m.prepare(mat, 0.0); }) h_.template get<M>().prepare(mat, gas_conductivity_);
    });
    prepared_ = true;
    prepared_kf_ = gas_conductivity_;
    prepared_materials_ = mat.size();
  }

  // ---- the solve ----

  /// y = A v on the rows this rank keeps.
  void multiply(const std::vector<double>& v, std::vector<double>& y) const {
    for (std::size_t i = 0; i < rows_; ++i) y[i] = diag_[i] * v[i];
    for (std::size_t k = 0; k < gt_.size(); ++k) {
      const std::uint32_t i = pi_[k], j = pj_[k];
      y[i] -= gt_[k] * v[j];
      if (j < rows_) y[j] -= gt_[k] * v[i];  // a ghost's row is its owner's
    }
  }

  /// Eigen's ConjugateGradient, on one rank or across ranks (Halo): x0 the current temperatures
  /// (ghosts' included), the Jacobi preconditioner, threshold max(tol^2 |b|^2, DBL_MIN) on |r|^2 and
  /// the iteration cap; across ranks the dot products are summed, the search direction's ghost
  /// entries fetched once per iteration. Leaves every slot's new temperature in x_ (ghosts' from
  /// their owners) and the temperatures in T.
  void solve(const Halo* h, std::vector<double>& T, std::size_t n) {
    const std::size_t rows = rows_;
    auto sum = [h](double* v, std::size_t k) {
      if (h) h->sum(v, k);
    };
    x_.assign(T.begin(), T.end());
    pv_.assign(n, 0.0);
    inv_.resize(rows);
    res_.resize(rows);
    z_.resize(rows);
    q_.assign(n, 0.0);
    for (std::size_t i = 0; i < rows; ++i) inv_[i] = 1.0 / diag_[i];
    multiply(x_, q_);
    double s[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < rows; ++i) {
      res_[i] = rhs_[i] - q_[i];
      s[0] += rhs_[i] * rhs_[i];
      s[1] += res_[i] * res_[i];
    }
    sum(s, 2);
    const double b2 = s[0];
    double r2 = s[1];
    iterations_ = 0;
    const double threshold = std::max(s_.tolerance * s_.tolerance * b2, std::numeric_limits<double>::min());
    if (b2 == 0.0) {
      std::fill(x_.begin(), x_.begin() + static_cast<std::ptrdiff_t>(rows), 0.0);
    } else if (r2 >= threshold) {
      double abs_new = 0.0;
      for (std::size_t i = 0; i < rows; ++i) {
        pv_[i] = inv_[i] * res_[i];
        abs_new += res_[i] * pv_[i];
      }
      sum(&abs_new, 1);
      while (iterations_ < max_iterations) {
        if (h) h->exchange(pv_);
        multiply(pv_, q_);
        double pq = 0.0;
        for (std::size_t i = 0; i < rows; ++i) pq += pv_[i] * q_[i];
        sum(&pq, 1);
        const double alpha = abs_new / pq;
        double t[2] = {0.0, 0.0};  // one sum for both
        for (std::size_t i = 0; i < rows; ++i) {
          x_[i] += alpha * pv_[i];
          res_[i] -= alpha * q_[i];
          z_[i] = inv_[i] * res_[i];
          t[0] += res_[i] * res_[i];
          t[1] += res_[i] * z_[i];
        }
        sum(t, 2);
        r2 = t[0];
        if (r2 < threshold) break;
        const double abs_old = abs_new;
        abs_new = t[1];
        const double beta = abs_new / abs_old;
        for (std::size_t i = 0; i < rows; ++i) pv_[i] = z_[i] + beta * pv_[i];
        ++iterations_;
      }
    }
    if (h) h->exchange(x_);  // the ghosts' new temperatures: the pair flows need them
  }

  /// The flows at the new temperatures, booked by mechanism: the HER of each is the sum over
  /// particles of the magnitude of its net heat into each (the thesis's Fig. 6.7).
  template <class P>
  void book(P& p, rates_type& r, const Halo* halo) {
    const std::size_t n = p.size();
    auto& T = p.template get<field::Temperature>();
    auto& Q = p.template get<field::HeatFlow>();
    if constexpr (n_pair > 0) {
      qm_.assign(n_pair * n, 0.0);
      for (std::size_t k = 0; k < gt_.size(); ++k) {
        const std::uint32_t i = pi_[k], j = pj_[k];
        const double dT = x_[j] - x_[i];
        for (std::size_t s = 0; s < n_pair; ++s) {
          const double q = g_[k * n_pair + s] * dT;
          qm_[s * n + i] += q;
          qm_[s * n + j] -= q;
        }
      }
      for_each_mechanism([&]<std::size_t I>() {
        if constexpr (is_pair<mech<I>>) {
          const double* q = qm_.data() + static_cast<std::size_t>(pair_slot[I]) * n;
          double her = 0.0, net = 0.0;
          for (std::size_t i = 0; i < rows_; ++i) {
            her += std::abs(q[i]);
            net += q[i];
            Q[i] += q[i];
          }
          r.her[I] = her;
          r.net[I] = net;
        }
      });
    }
    if constexpr (n_env > 0)
      for_each_mechanism([&]<std::size_t I>() {
        if constexpr (is<mech<I>, term::environment>) {
          const std::size_t off = static_cast<std::size_t>(env_slot[I]) * rows_;
          double her = 0.0, net = 0.0;
          for (std::size_t i = 0; i < rows_; ++i) {
            const double q = env_G_[off + i] * (env_T_[off + i] - x_[i]);
            her += std::abs(q);
            net += q;
            Q[i] += q;
          }
          r.her[I] = her;
          r.net[I] = net;
        }
      });
    for (const WallTerm& w : wall_terms_) {
      const double q = w.G * (w.T - x_[w.i]);
      for_each_mechanism([&]<std::size_t I>() {
        if (I == w.mechanism) r.her[I] += std::abs(q), r.net[I] += q;
      });
      Q[w.i] += q;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (has_gas) Q[i] += p.template get<field::GasHeat>()[i];
      T[i] = x_[i];
      if (i < rows_ && (!(T[i] > 0.0) || !std::isfinite(T[i]))) bad_ = static_cast<long>(i);
    }
    if (halo) {  // every rank books every rank's heat
      double v[2 * size];
      for (std::size_t k = 0; k < size; ++k) v[k] = r.her[k], v[size + k] = r.net[k];
      halo->sum(v, 2 * size);
      for (std::size_t k = 0; k < size; ++k) r.her[k] = v[k], r.net[k] = v[size + k];
    }
  }

  // ---- the checkpoint's layout of version 2 ----

  /// The slot of a mechanism's HER (net heat) among version 2's nine, or -1.
  template <class M>
  static constexpr int legacy_her() {
    if constexpr (is<M, term::gas>) return 0;
    else if constexpr (std::is_same_v<M, StaticConduction>) return 1;
    else if constexpr (std::is_same_v<M, CollisionalConduction>) return 2;
    else if constexpr (std::is_same_v<M, ParticleFluidParticle>) return 3;
    else if constexpr (std::is_same_v<M, Radiation>) return 4;
    else if constexpr (std::is_same_v<M, WallConduction>) return 5;
    else return -1;
  }
  template <class M>
  static constexpr int legacy_net() {
    if constexpr (is<M, term::gas>) return 6;
    else if constexpr (std::is_same_v<M, Radiation>) return 7;
    else if constexpr (std::is_same_v<M, WallConduction>) return 8;
    else return -1;
  }
  static std::array<double, 9> legacy(const rates_type& r) {
    std::array<double, 9> a{};
    for_each_mechanism([&]<std::size_t I>() {
      if constexpr (legacy_her<mech<I>>() >= 0) a[legacy_her<mech<I>>()] = r.her[I];
      if constexpr (legacy_net<mech<I>>() >= 0) a[legacy_net<mech<I>>()] = r.net[I];
    });
    return a;
  }
  static rates_type from_legacy(const std::array<double, 9>& a) {
    rates_type r;
    for_each_mechanism([&]<std::size_t I>() {
      if constexpr (legacy_her<mech<I>>() >= 0) r.her[I] = a[legacy_her<mech<I>>()];
      if constexpr (legacy_net<mech<I>>() >= 0) r.net[I] = a[legacy_net<mech<I>>()];
    });
    return r;
  }

  static std::uint64_t pair_key(std::uint64_t a, std::uint64_t b) noexcept {
    if (a > b) std::swap(a, b);
    return (a << 32) ^ b;
  }

  policy_type h_;
  Settings s_;
  int threads_ = 0;
  rates_type rates_, totals_;
  static constexpr int max_iterations = 1000;
  std::uint64_t updates_ = 0, sweep_ = 0, near_builds_ = 0;
  Profile profile_;
  std::size_t rows_ = 0;  ///< particles whose rows this rank keeps: all, or the owned ones
  int iterations_ = 0;
  long bad_ = -1;
  bool prepared_ = false;
  double prepared_kf_ = 0.0;
  std::size_t prepared_materials_ = 0;
  // contact histories, aligned with the DEM list's pairs of build hist_builds_
  std::vector<history_type> hist_;
  std::vector<std::uint64_t> hist_key_;
  std::uint64_t hist_builds_ = 0;
  bool hist_aligned_ = false;
  std::vector<Carried> pending_;  ///< carried in or loaded, restored at the next alignment
  std::vector<Carried> frozen_hist_;  ///< of touching pairs of frozen particles, sorted by key
  // the near list and its build's scratch
  detail::NearList near_;
  CellGrid grid_;
  Walls no_walls_;
  std::vector<double> half_reach_, ones_;
  std::vector<std::uint64_t> near_ids_;  ///< the slots' ids at the near list's build
  std::size_t near_rows_ = 0;            ///< and the rows it kept (a domain's owned particles)
  // a patch's scratch (refresh_near_list)
  std::vector<std::uint32_t> old_of_, new_of_, rows_new_, partners_new_, fill_;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_id_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> mover_pairs_;
  std::vector<Vec3> x_ref_;
  std::vector<char> moving_, sorted_;
  std::uint64_t near_patches_ = 0;
  std::vector<Chunk> contact_chunks_, near_chunks_;
  std::vector<double> dist_;  ///< per near pair: its centre distance this update, inf beyond the reach
  // one update's terms: the conducting pairs (G per pair mechanism, and their sum), the
  // environment's and the walls'
  std::vector<std::uint32_t> pi_, pj_;
  std::vector<double> g_, gt_;
  std::vector<double> env_G_, env_T_;
  std::vector<WallTerm> wall_terms_;
  std::vector<double> diag_, rhs_, qm_;
  std::vector<double> x_, pv_, inv_, res_, z_, q_;
};

}  // namespace burden::heat
