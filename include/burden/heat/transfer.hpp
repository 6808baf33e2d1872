// SPDX-License-Identifier: MIT
// burden: the heat-transfer policy of a model and the particles' thermal update. SI units
// (K, W, J, s, m).
//
//   struct Hot { ...; using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction,
//                heat::CollisionalConduction, heat::ParticleFluidParticle, heat::Radiation,
//                heat::WallConduction>; };
//
// Each mechanism is a kernel returning a conductance G (W/K) (heat/*.hpp); Transfer<> lists the
// ones a scene uses and books the heat exchange rate (HER) of each. The update, every
// `interval` DEM steps over dt_th = interval * dt, is backward Euler on the particles' network:
//   (C_i/dt_th + sum_j G_ij + G_rad,i + G_wall,i) T_i' - sum_j G_ij T_j'
//       = C_i/dt_th T_i + Q_gas,i + G_rad,i T_local,i + G_wall,i T_wall
// with radiation as its exact secant conductance at the current temperatures,
// G_rad = sigma e A (T_local + T_i)(T_local^2 + T_i^2), so Q_rad = G_rad (T_local - T_i') (the
// tangent 4 sigma e A T_i^3 with Q_rad(T_i) on the right overshoots T_local by far when a cold
// particle of small capacity meets a hot environment over a long update). The matrix is
// symmetric positive definite, so the update is unconditionally stable and never overshoots a
// neighbour's, the wall's or the environment's temperature however stiff (small c_p, fines, high
// k, a long interval); pair flows are antisymmetric,
// so conduction conserves energy exactly. The gas's heat Q_gas,i is held over the coupling
// interval with an exponential effective conductance (fluid/coupling.hpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>

#include "../boundary/box.hpp"
#include "../core/eigen_threads.hpp"
#include "../core/error.hpp"
#include "../core/material.hpp"
#include "../core/particles.hpp"
#include "../core/type_list.hpp"
#include "../neighbor/cell_grid.hpp"
#include "conduction.hpp"
#include "convection.hpp"
#include "pfp.hpp"
#include "radiation.hpp"

namespace burden::heat {

/// Particle-wall conduction: the wall as a particle of infinite radius and its own material
/// (MODEL.md section 4), at the temperature Settings::wall_temperature gives the wall.
struct WallConduction {
  static constexpr const char* name = "wall";
};

enum class Kind { convection, pair, radiation, wall };

template <class M> struct kind_of;
template <> struct kind_of<NusseltThesis> { static constexpr Kind value = Kind::convection; };
template <> struct kind_of<RanzMarshall> { static constexpr Kind value = Kind::convection; };
template <> struct kind_of<Gunn> { static constexpr Kind value = Kind::convection; };
template <> struct kind_of<StaticConduction> { static constexpr Kind value = Kind::pair; };
template <> struct kind_of<CollisionalConduction> { static constexpr Kind value = Kind::pair; };
template <> struct kind_of<ParticleFluidParticle> { static constexpr Kind value = Kind::pair; };
template <> struct kind_of<Radiation> { static constexpr Kind value = Kind::radiation; };
template <> struct kind_of<WallConduction> { static constexpr Kind value = Kind::wall; };

/// Where heat went, by mechanism: sums over particles of |Q_i| (the thesis's HER), in W, and the
/// net heat into the particles, W. Conduction is split by kind.
struct HeatRates {
  double convection = 0, static_conduction = 0, collisional = 0, pfp = 0, radiation = 0, wall = 0;
  double net_convection = 0, net_radiation = 0, net_wall = 0;  ///< into the particles
  double total() const noexcept { return convection + static_conduction + collisional + pfp + radiation + wall; }
  HeatRates& operator+=(const HeatRates& o) noexcept {
    convection += o.convection; static_conduction += o.static_conduction; collisional += o.collisional;
    pfp += o.pfp; radiation += o.radiation; wall += o.wall;
    net_convection += o.net_convection; net_radiation += o.net_radiation; net_wall += o.net_wall;
    return *this;
  }
  HeatRates scaled(double s) const noexcept {
    HeatRates r = *this;
    r.convection *= s; r.static_conduction *= s; r.collisional *= s; r.pfp *= s; r.radiation *= s; r.wall *= s;
    r.net_convection *= s; r.net_radiation *= s; r.net_wall *= s;
    return r;
  }
};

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

/// A model's heat policy: the mechanisms it uses, each at most once.
template <class... Ms>
struct Transfer {
  std::tuple<Ms...> mechanisms;
  template <Kind K> static constexpr bool has_kind = ((kind_of<Ms>::value == K) || ...);
  template <class M> static constexpr bool has = (std::is_same_v<M, Ms> || ...);
  static constexpr bool has_convection = has_kind<Kind::convection>;
  static constexpr bool has_radiation = has_kind<Kind::radiation>;
  static constexpr bool has_pairs = has_kind<Kind::pair> || has_radiation;
  static_assert(((kind_of<Ms>::value == Kind::convection ? 1 : 0) + ... + 0) <= 1, "heat::Transfer: one convection law at most");
  using fields = std::conditional_t<has_convection, type_list<field::Temperature, field::HeatFlow, field::GasHeat>,
                                    type_list<field::Temperature, field::HeatFlow>>;
  template <class M> const M& get() const { return std::get<M>(mechanisms); }
  template <class M> M& get() { return std::get<M>(mechanisms); }
};

namespace detail {
template <class... Ms> struct first_convection { using type = void; };
template <class M, class... Rest> struct first_convection<M, Rest...> {
  using type = std::conditional_t<kind_of<M>::value == Kind::convection, M, typename first_convection<Rest...>::type>;
};
template <class T> struct convection_of { using type = void; };
template <class... Ms> struct convection_of<Transfer<Ms...>> { using type = typename first_convection<Ms...>::type; };
}  // namespace detail
/// The convection law of a heat policy, or void.
template <class H> using convection_t = typename detail::convection_of<H>::type;

/// The gas as the particles see it for radiation: temperature and void fraction at a position.
struct GasView {
  double T, eps;
};

/// What a domain-decomposed run (parallel/domain.hpp) gives the update; a serial run passes
/// none and Eigen's solver runs. Slots [owned, size()) of the store are ghosts, copies of other
/// ranks' particles. The unknowns are the owned temperatures: each rank keeps its own particles'
/// rows (an owned-ghost pair's conductance goes in the owned row only, the ghost is a column) and
/// a conjugate gradient with Eigen's Jacobi preconditioner and stopping rule sums its dot
/// products over ranks and fetches the ghost entries of its search direction each iteration.
struct Halo {
  std::size_t owned = 0;                               ///< the solver sets it before each update
  std::function<void()> refresh;                       ///< ghosts' state from their owners, before the update
  std::function<void(std::vector<double>&)> exchange;  ///< a per-slot vector's ghost entries from their owners
  std::function<void(double*, std::size_t)> sum;       ///< element-wise sum over ranks, in place
  std::function<double(double)> max;                   ///< max over ranks
};

/// A contact age as a migrating particle carries it (parallel/domain.hpp), keyed by id pair.
struct CarriedAge {
  std::uint64_t key;
  double age, t_c, g_coll;
};

/// The particles' thermal state beyond their fields: the contact ages that the collisional
/// scheme needs, and the booked heat. Owned by the solver, copied with its good state.
template <class H>
class Engine {
 public:
  Engine() = default;
  explicit Engine(H policy, Settings s) : h_(std::move(policy)), s_(std::move(s)) { s_.validate(); }
  const H& policy() const noexcept { return h_; }
  H& policy() noexcept { return h_; }
  const Settings& settings() const noexcept { return s_; }
  /// The rates of the last update, W.
  const HeatRates& rates() const noexcept { return rates_; }
  /// Heat booked since the start, by mechanism, J.
  const HeatRates& totals() const noexcept { return totals_; }
  std::uint64_t updates() const noexcept { return updates_; }
  /// Conjugate-gradient iterations of the last update.
  int iterations() const noexcept { return iterations_; }
  /// The pair loop's reach: radiation looks 2 d_p around the centre; the fluid lens of PFP
  /// reaches a gap of R (a domain's ghosts must reach as far, parallel/domain.hpp).
  static constexpr double cutoff(double rmax) noexcept {
    return H::has_radiation ? 4.0 * rmax : (H::has_pairs ? 3.0 * rmax : 0.0);
  }

  /// The ages of the contacts of the particles `pick(id)` selects (a domain's migrants).
  template <class Pick>
  std::vector<CarriedAge> ages_of(Pick&& pick) const {
    std::vector<CarriedAge> out;
    for (const auto& [key, a] : ages_)
      if (pick(key >> 32) || pick(key & 0xffffffffu)) out.push_back({key, a.age, a.t_c, a.g_coll});
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
    return out;
  }
  /// Ages a migrant brought; this rank's own copy of a pair wins.
  void carry_ages(const std::vector<CarriedAge>& in) {
    for (const CarriedAge& c : in) ages_.try_emplace(c.key, ContactAge{c.age, c.t_c, c.g_coll, sweep_});
  }

  /// Checkpoints across rank counts (parallel/domain.hpp): these ages replace every one held.
  void set_ages(const std::vector<CarriedAge>& in) {
    ages_.clear();
    carry_ages(in);
  }

  /// Check the materials' thermal data before a run.
  void check(const MaterialTable& m) const {
    for (std::size_t k = 0; k < m.size(); ++k) m[k].validate("material '" + m[k].name + "'");
  }

  /// One thermal update over dt. `gas_at(x)` gives the gas at a position; `walls(fn)` calls
  /// fn(particle, wall, distance, wall material) for each particle-wall pair of the lists. With
  /// a halo, the rates and totals are sums over every rank's particles.
  template <class P, class GasAt, class WallContacts>
  void update(P& p, const MaterialTable& mat, const Box& box, double dt, GasAt&& gas_at, WallContacts&& walls,
              const Halo* halo = nullptr) {
    const std::size_t n = p.size();
    rows_ = halo ? std::min(halo->owned, n) : n;  // ghosts: columns only
    auto& T = p.template get<field::Temperature>();
    auto& Q = p.template get<field::HeatFlow>();
    Q.assign(n, 0.0);
    HeatRates r;
    diag_.assign(n, 0.0);
    rhs_.assign(n, 0.0);
    trip_.clear();
    pairs_.clear();
    if (n == 0 && !halo) { rates_ = r; return; }  // a rank without particles still joins the sums
    // capacities and the explicit sources
    for (std::size_t i = 0; i < n; ++i) {
      const Material& m = mat[p.material[i]];
      const double C = p.mass[i] * m.heat_capacity;
      diag_[i] = C / dt;
      rhs_[i] = C / dt * T[i];
      if constexpr (H::has_convection) {
        if (i >= rows_) continue;
        const double q = p.template get<field::GasHeat>()[i];
        rhs_[i] += q;
        r.convection += std::abs(q);
        r.net_convection += q;
      }
    }
    // pairs: conduction (touching or within the fluid lens) and radiation's neighbourhood
    if constexpr (H::has_pairs) collect_pairs(p, mat, box, dt, gas_at, r);
    // walls
    if constexpr (H::template has<WallConduction>)
      walls([&](std::size_t i, std::size_t wall, double distance, std::size_t wall_material) {
        if (wall >= s_.wall_temperature.size() || std::isnan(s_.wall_temperature[wall])) return;
        const double ov = p.radius[i] - distance;
        if (!(ov > 0)) return;
        const Material& mi = mat[p.material[i]];
        const double rc = StaticConduction::hertz_contact_radius(p.radius[i], ov);
        // the wall's own conductivity comes from its material; its index is not the particle's
        const double G = StaticConduction{}.conductance(rc, mi.conductivity, mat[wall_material].conductivity);
        diag_[i] += G;
        rhs_[i] += G * s_.wall_temperature[wall];
        wall_terms_.push_back({i, G, s_.wall_temperature[wall]});
      });
    // assemble and solve
    for (std::size_t i = 0; i < rows_; ++i) trip_.emplace_back(static_cast<int>(i), static_cast<int>(i), diag_[i]);
    Eigen::VectorXd x;
    if (halo) {
      x = solve_across(*halo, T, n);
    } else {
      Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
      A.setFromTriplets(trip_.begin(), trip_.end());
      Eigen::Map<Eigen::VectorXd> b(rhs_.data(), static_cast<Eigen::Index>(n));
      Eigen::VectorXd x0 = Eigen::Map<Eigen::VectorXd>(T.data(), static_cast<Eigen::Index>(n));
      // Lower|Upper makes Eigen multiply with the row-major transpose, which it threads over all
      // OpenMP threads once nnz > 20000: held to the solver's count, or a 1-thread run forks a
      // spinning team every CG iteration (14 % of a 2,960-sphere run)
      const EigenThreads eigen_threads(threads_);
      Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> cg;
      cg.setTolerance(s_.tolerance);
      cg.setMaxIterations(max_iterations);
      cg.compute(A);
      x = cg.solveWithGuess(b, x0);
      iterations_ = static_cast<int>(cg.iterations());
    }
    // book the flows at the new temperatures
    // HER per mechanism: sum over particles of |net heat of that mechanism| (the thesis's Fig. 6.7)
    q_st_.assign(n, 0.0);
    q_co_.assign(n, 0.0);
    q_pf_.assign(n, 0.0);
    for (const Pair& e : pairs_) {
      const double dT = x[static_cast<Eigen::Index>(e.j)] - x[static_cast<Eigen::Index>(e.i)];
      const double q_st = e.g_static * dT, q_co = e.g_coll * dT, q_pf = e.g_pfp * dT;
      q_st_[e.i] += q_st; q_st_[e.j] -= q_st;
      q_co_[e.i] += q_co; q_co_[e.j] -= q_co;
      q_pf_[e.i] += q_pf; q_pf_[e.j] -= q_pf;
    }
    for (std::size_t i = 0; i < rows_; ++i) {
      r.static_conduction += std::abs(q_st_[i]);
      r.collisional += std::abs(q_co_[i]);
      r.pfp += std::abs(q_pf_[i]);
      Q[i] += q_st_[i] + q_co_[i] + q_pf_[i];
    }
    for (const auto& rad : rad_terms_) {
      const double q = rad.G * (rad.T_local - x[static_cast<Eigen::Index>(rad.i)]);
      r.radiation += std::abs(q);
      r.net_radiation += q;
      Q[rad.i] += q;
    }
    for (const auto& w : wall_terms_) {
      const double q = w.G * (w.T - x[static_cast<Eigen::Index>(w.i)]);
      r.wall += std::abs(q);
      r.net_wall += q;
      Q[w.i] += q;
    }
    wall_terms_.clear();
    rad_terms_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if constexpr (H::has_convection) Q[i] += p.template get<field::GasHeat>()[i];
      T[i] = x[static_cast<Eigen::Index>(i)];
      if (i < rows_ && (!(T[i] > 0.0) || !std::isfinite(T[i]))) bad_ = static_cast<long>(i);
    }
    if (halo) {  // every rank books every rank's heat
      double v[9] = {r.convection, r.static_conduction, r.collisional, r.pfp, r.radiation, r.wall,
                     r.net_convection, r.net_radiation, r.net_wall};
      halo->sum(v, 9);
      r = HeatRates{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]};
    }
    rates_ = r;
    totals_ += r.scaled(dt);
    ++updates_;
  }

  /// Checkpoints (io/checkpoint.hpp): the contact ages of the collisional scheme (sorted by pair,
  /// so the file does not depend on the hash map's order), the booked heat and the counters.
  template <class Out>
  void save(Out& out) const {
    out.put(s_.interval, rates_, totals_, updates_, sweep_, gas_conductivity_);
    std::vector<std::pair<std::uint64_t, ContactAge>> ages(ages_.begin(), ages_.end());
    std::sort(ages.begin(), ages.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    out.put(static_cast<std::uint64_t>(ages.size()));
    for (const auto& [key, a] : ages) out.put(key, a.age, a.t_c, a.g_coll, a.seen);
  }
  template <class In>
  void load(In& in) {
    in.expect("heat interval, DEM steps", s_.interval);
    in.get(rates_, totals_, updates_, sweep_, gas_conductivity_);
    const auto n = in.template read<std::uint64_t>();
    if (n > in.left() / 40) in.fail("truncated: " + std::to_string(n) + " contact ages do not fit the section");
    ages_.clear();
    ages_.reserve(n);
    for (std::uint64_t k = 0; k < n; ++k) {
      std::uint64_t key;
      ContactAge a;
      in.get(key, a.age, a.t_c, a.g_coll, a.seen);
      ages_.emplace(key, a);
    }
    bad_ = -1;
  }

  /// OpenMP threads the implicit solve may use (the solver's own count; 0: Eigen's default).
  void set_threads(int n) noexcept { threads_ = n; }

  /// Index of a particle whose temperature went non-finite or non-positive in the last update, or -1.
  long bad_particle() const noexcept { return bad_; }
  void clear_bad() noexcept { bad_ = -1; }

 private:
  struct Pair {
    std::size_t i, j;
    double g_static, g_coll, g_pfp;
  };
  struct RadTerm {
    std::size_t i;
    double G, T_local;
  };
  struct WallTerm {
    std::size_t i;
    double G, T;
  };
  struct ContactAge {
    double age;     ///< s since the pair was first seen touching
    double t_c;     ///< its collision time (eq. 3.21's t_c) at the first-touch normal speed
    double g_coll;  ///< eq. 3.21's conductance, with the impact's largest contact radius
    std::uint64_t seen;
  };

  template <class P, class GasAt>
  void collect_pairs(const P& p, const MaterialTable& mat, const Box& box, double dt, GasAt&& gas_at, HeatRates&) {
    const std::size_t n = p.size();
    const auto& T = p.template get<field::Temperature>();
    if (n == 0) {  // a rank without particles (parallel/)
      ages_.clear();
      ++sweep_;
      return;
    }
    double rmax = 0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    const double reach = cutoff(rmax);
    grid_.build(box, p.x, reach);
    std::vector<double>& tsum = tsum_;
    std::vector<int>& tcount = tcount_;
    tsum.assign(n, 0.0);
    tcount.assign(n, 0);
    ++sweep_;
    // positions moved less than half a skin since the solver last wrapped them: the nearest
    // image is a compare per axis, not a division and a rounding
    const NearestImage image(box);
    const double cut2 = reach * reach;
    for (std::size_t i = 0; i < rows_; ++i) {  // ghosts come after: no ghost-ghost pairs
      const Vec3 xi = p.x[i];
      const double ri = p.radius[i];
      grid_.for_each_near(grid_.coord(xi), [&](std::uint32_t j) {
        if (j <= i) return;
        const Vec3 d = image(p.x[j] - xi);
        const double d2 = norm2(d);
        if (d2 >= cut2) return;  // most candidates: no square root for them
        const double dist = std::sqrt(d2);
        const double rj = p.radius[j];
        if constexpr (H::has_radiation) {
          if (dist < 2.0 * (2.0 * ri)) { tsum[i] += T[j]; ++tcount[i]; }
          if (dist < 2.0 * (2.0 * rj)) { tsum[j] += T[i]; ++tcount[j]; }
        }
        if constexpr (H::template has_kind<Kind::pair>) pair_conductance(p, mat, i, j, d, dist, ri, rj, dt, gas_at);
      });
    }
    // forget contacts that ended
    if constexpr (H::template has<CollisionalConduction>)
      std::erase_if(ages_, [this](const auto& kv) { return kv.second.seen != sweep_; });
    if constexpr (H::has_radiation) {
      const Radiation& rad = h_.template get<Radiation>();
      for (std::size_t i = 0; i < rows_; ++i) {
        const GasView g = gas_at(p.x[i]);
        const double mean = tcount[i] ? tsum[i] / tcount[i] : g.T;
        const double Tl = Radiation::local_temperature(g.eps, g.T, mean, tcount[i]);
        const double e = mat[p.material[i]].emissivity;
        const double A = 4.0 * std::numbers::pi * p.radius[i] * p.radius[i];
        const double G = rad.secant_conductance(e, A, Tl, T[i]);
        diag_[i] += G;
        rhs_[i] += G * Tl;
        rad_terms_.push_back({i, G, Tl});
      }
    }
  }

  template <class P, class GasAt>
  void pair_conductance(const P& p, const MaterialTable& mat, std::size_t i, std::size_t j, const Vec3& d, double dist,
                        double ri, double rj, double dt, GasAt&& gas_at) {
    const Material& mi = mat[p.material[i]];
    const Material& mj = mat[p.material[j]];
    const double overlap = ri + rj - dist;
    const double r_eff = ri * rj / (ri + rj);
    double g_st = 0, g_co = 0, g_pf = 0;
    if (overlap > 0) {
      const double rc = StaticConduction::hertz_contact_radius(r_eff, overlap);
      const double G_static = StaticConduction{}.conductance(rc, mi.conductivity, mj.conductivity);
      double f_coll = 0;  // fraction of this update spent in the collisional stage
      if constexpr (H::template has<CollisionalConduction>) {
        const std::uint64_t key = pair_key(p.id[i], p.id[j]);
        auto it = ages_.find(key);
        if (it == ages_.end()) {
          // first seen touching: the impact's normal speed sets t_c and the largest contact radius
          // (a contact formed at rest has none: t_c = inf and r_c = 0, so it conducts statically)
          const double vn = std::abs(dot(p.v[j] - p.v[i], d)) / std::max(dist, 1e-300);
          const double m_eff = 1.0 / (1.0 / p.mass[i] + 1.0 / p.mass[j]);
          const double E = mix(mi, mj).E_star;
          const double tc = CollisionalConduction::collision_time(m_eff, E, r_eff, vn);
          const double rc_max = CollisionalConduction::max_contact_radius(m_eff, E, r_eff, vn);
          const CollisionInput ci{rc_max, tc, mi.density, mi.heat_capacity, mi.conductivity,
                                  mj.density, mj.heat_capacity, mj.conductivity};
          const double g = h_.template get<CollisionalConduction>().conductance(ci);
          it = ages_.emplace(key, ContactAge{0.0, std::isfinite(tc) ? tc : 0.0, g, sweep_}).first;
        }
        ContactAge& a = it->second;
        a.seen = sweep_;
        f_coll = std::clamp((a.t_c - a.age) / dt, 0.0, 1.0);  // share of this update before t_c
        g_co = f_coll * a.g_coll;
        a.age += dt;
      }
      if constexpr (H::template has<StaticConduction>) g_st = (1.0 - f_coll) * G_static;
    }
    if constexpr (H::template has<ParticleFluidParticle>) {
      const double R = 2.0 * ri * rj / (ri + rj);  // the pair's radius (heat/pfp.hpp)
      const double H_gap = 0.5 * (dist - ri - rj);
      if (2.0 * H_gap <= R) {
        const GasView g = gas_at(0.5 * (p.x[i] + p.x[i] + d));
        const double rc = overlap > 0 ? StaticConduction::hertz_contact_radius(r_eff, overlap) : 0.0;
        g_pf = h_.template get<ParticleFluidParticle>().conductance(
            PfpInput{R, H_gap, rc, g.eps, mi.conductivity, mj.conductivity, gas_conductivity_});
      }
    }
    const double G = g_st + g_co + g_pf;
    if (G <= 0) return;
    diag_[i] += G;
    diag_[j] += G;
    trip_.emplace_back(static_cast<int>(i), static_cast<int>(j), -G);
    if (j < rows_) trip_.emplace_back(static_cast<int>(j), static_cast<int>(i), -G);  // a ghost's row is its owner's
    pairs_.push_back({i, j, g_st, g_co, g_pf});
  }

  /// Eigen's ConjugateGradient over the ranks (Halo): x0 the current temperatures (ghosts'
  /// included), the same Jacobi preconditioner, threshold max(tol^2 |b|^2, DBL_MIN) on |r|^2 and
  /// iteration cap; the dot products summed over ranks, the search direction's ghost entries
  /// fetched once per iteration. Returns every slot's new temperature (ghosts' from their owners).
  Eigen::VectorXd solve_across(const Halo& h, const std::vector<double>& T, std::size_t n) {
    using Vec = Eigen::VectorXd;
    const auto rows = static_cast<Eigen::Index>(rows_);
    Eigen::SparseMatrix<double, Eigen::RowMajor> A(rows, static_cast<Eigen::Index>(n));
    A.setFromTriplets(trip_.begin(), trip_.end());
    const Eigen::Map<const Vec> b(rhs_.data(), rows);
    xs_.assign(T.begin(), T.end());
    ps_.assign(n, 0.0);
    Eigen::Map<Vec> x(xs_.data(), static_cast<Eigen::Index>(n)), pv(ps_.data(), static_cast<Eigen::Index>(n));
    Vec inv(rows), res(rows), z(rows), q(rows);
    for (Eigen::Index i = 0; i < rows; ++i) inv[i] = 1.0 / diag_[static_cast<std::size_t>(i)];
    res = b - A * x;
    double s[2] = {b.squaredNorm(), res.squaredNorm()};
    h.sum(s, 2);
    const double b2 = s[0];
    double r2 = s[1];
    iterations_ = 0;
    if (b2 == 0.0) {
      x.head(rows).setZero();
    } else if (r2 >= std::max(s_.tolerance * s_.tolerance * b2, std::numeric_limits<double>::min())) {
      const double threshold = std::max(s_.tolerance * s_.tolerance * b2, std::numeric_limits<double>::min());
      pv.head(rows) = inv.cwiseProduct(res);
      double abs_new = res.dot(pv.head(rows));
      h.sum(&abs_new, 1);
      while (iterations_ < max_iterations) {
        h.exchange(ps_);
        q.noalias() = A * pv;
        double pq = pv.head(rows).dot(q);
        h.sum(&pq, 1);
        const double alpha = abs_new / pq;
        x.head(rows) += alpha * pv.head(rows);
        res -= alpha * q;
        z = inv.cwiseProduct(res);
        double t[2] = {res.squaredNorm(), res.dot(z)};  // one sum for both
        h.sum(t, 2);
        r2 = t[0];
        if (r2 < threshold) break;
        const double abs_old = abs_new;
        abs_new = t[1];
        pv.head(rows) = z + (abs_new / abs_old) * pv.head(rows);
        ++iterations_;
      }
    }
    h.exchange(xs_);  // the ghosts' new temperatures: the pair flows need them
    return x;
  }

  static std::uint64_t pair_key(std::uint64_t a, std::uint64_t b) noexcept {
    if (a > b) std::swap(a, b);
    return (a << 32) ^ b;
  }

 public:
  /// The gas conductivity PFP conduction uses (the solver sets it from the gas, or ambient air).
  double gas_conductivity_ = 0.0262;

 private:
  H h_;
  Settings s_;
  int threads_ = 0;
  HeatRates rates_, totals_;
  static constexpr int max_iterations = 1000;
  std::uint64_t updates_ = 0, sweep_ = 0;
  std::size_t rows_ = 0;  ///< particles whose rows this rank keeps: all, or the owned ones
  int iterations_ = 0;
  long bad_ = -1;
  CellGrid grid_;
  std::vector<double> diag_, rhs_, tsum_, q_st_, q_co_, q_pf_, xs_, ps_;
  std::vector<int> tcount_;
  std::vector<Eigen::Triplet<double>> trip_;
  std::vector<Pair> pairs_;
  std::vector<RadTerm> rad_terms_;
  std::vector<WallTerm> wall_terms_;
  std::unordered_map<std::uint64_t, ContactAge> ages_;
};

}  // namespace burden::heat
