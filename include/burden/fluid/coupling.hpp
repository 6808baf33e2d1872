// SPDX-License-Identifier: MIT
// burden: the CFD-DEM coupling loop (MODEL.md section 5), written once for every drag law and
// porosity map. SI units (m, s, kg, N).
//
// One coupling step, every `interval` DEM steps (section 3.4):
//   1. each particle's cell weights (the porosity map) give the void fraction of every cell;
//   2. each particle's drag coefficient K_i from the gas velocity interpolated with the same
//      weights, and the cell fields beta = sum w K / V and beta v_s = sum w K v / V;
//   3. the gas advances one step with the drag implicit in its velocity;
//   4. each particle gets f_i = K_i (u_i - v_i) - V_i grad p_i, from the new gas fields
//      interpolated with its weights; the force is held over the next interval.
// With heat (a convection law), the same loop exchanges heat: each particle's conductance G_i
// (its Nusselt law) becomes the effective G_eff = C_i (1 - exp(-G_i dt_gas / C_i)) / dt_gas, the
// exact mean conductance of a lump of capacity C_i relaxing towards a fixed gas temperature over
// the interval; the gas takes sum w G_eff (T_i - T_cell) implicitly, the particle gets
// Q_i = G_eff (T_gas,i - T_i) held over the interval. G_eff <= C_i/dt_gas: a particle can never
// overshoot the gas temperature however small its heat capacity, and the two sides book the
// same heat (exact energy exchange).
// Interpolating with the weights that deposited K makes the exchange exact: the drag summed over
// particles equals sum_c beta_c V_c (u_c - v_s,c), the drag of the gas's cells, to round-off.
// Split over ranks (parallel/domain.hpp), the mesh is replicated: each rank maps only its owned
// particles, the ranks' deposits are summed in one packed reduction before the gas step (every rank
// then solves the same gas from the same inputs), and forces go to the owned particles only.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <type_traits>
#include <variant>
#include <span>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "../drag/law.hpp"
#include "gas.hpp"
#include "grid.hpp"
#include "porosity.hpp"

namespace burden::fluid {

struct CouplingSettings {
  int interval = 50;                  ///< DEM steps per gas step
  PorosityClamp clamp;                ///< lower bound of the void fraction
  /// The drag is held over an interval: explicit in the particle velocity, stable only while
  /// K dt_gas / m stays below 2. Refuse above this (a particle would overshoot the gas velocity).
  double max_relaxation = 1.0;
  bool require_coverage = true;       ///< refuse particles outside the mesh at the start

  void validate() const {
    require("coupling.interval", interval, Range::closed(1, 1e9), "DEM steps");
    clamp.validate();
    require("coupling.max_relaxation", max_relaxation, Range::left_open(0.0, 2.0));
  }
};

/// What one coupling step did.
struct CouplingReport {
  GasSolveReport gas;
  std::size_t outside = 0;        ///< particles outside the mesh (no gas force on them)
  double max_relaxation = 0.0;    ///< max K dt_gas / m over the particles
  Vec3 particle_force{};          ///< sum of the fluid forces on the particles, N
  Vec3 gas_reaction{};            ///< sum over cells of the force the particles put on the gas, N
  Vec3 drag_on_particles{};       ///< sum of the drag parts alone, N
  Vec3 drag_of_cells{};           ///< sum_c beta_c V_c (u_c - v_s,c) over the gas's cells, N
  double heat_to_particles = 0.0; ///< W, sum of Q_i (with heat)
  double seconds = 0.0;           ///< wall time of this step (mapping, gas, forces)
  double gas_seconds = 0.0;       ///< of which the gas solve
};

/// What the heat exchange needs of the particles (with a convection law).
struct ThermalExchange {
  const std::vector<double>& temperature;    ///< K, per particle
  const std::vector<double>& heat_capacity;  ///< J/(kg K), per material
  std::vector<double>& gas_heat;             ///< W, written: Q_i held over the interval
};

/// One rank holds every particle: no reduction, the default of Coupling::exchange (compiles to
/// nothing).
struct SerialRanks {
  static constexpr bool split = false;
  void sum(std::vector<double>&) const noexcept {}
  double max(double v) const noexcept { return v; }
};

/// The particles split over ranks, the mesh replicated (parallel/domain.hpp sets it): `sum`
/// replaces a packed vector by its element-wise sum over ranks, `max` returns the max over ranks.
/// Every rank must get bit-identical results (MPI_Allreduce does), or the gas states drift apart.
struct SplitRanks {
  static constexpr bool split = true;
  std::function<void(std::vector<double>&)> sum;
  std::function<double(double)> max;
  explicit operator bool() const noexcept { return static_cast<bool>(sum); }
};

/// `Part`: the gas mesh whole on each rank (WholeGrid) or split in bands of rows (RowSplit, see
/// GasSolver): with a split, the gas solve is split and, after each gas step, its pressure,
/// density and velocities are made whole again on every rank (GasSolver::make_whole), so that
/// the mapping to and from the particles reads every cell as before.
template <drag::DragLaw Drag, PorosityMap Map, int D, class Convection = void, class Part = WholeGrid>
class Coupling {
 public:
  using grid_type = Cartesian<D>;
  using gas_type = GasSolver<D, Part>;
  using drag_type = Drag;
  using map_type = Map;
  static constexpr bool has_heat = !std::is_void_v<Convection>;

  Coupling() = default;
  Coupling(grid_type grid, GasSettings gas, CouplingSettings settings = {}, Drag drag = {}, Map map = {},
           Part part = {})
      : gas_(std::move(grid), with_energy(std::move(gas)), std::move(part)), s_(settings), drag_(drag), map_(map) {
    s_.validate();
  }

  gas_type& gas() noexcept { return gas_; }
  const gas_type& gas() const noexcept { return gas_; }
  const CouplingSettings& settings() const noexcept { return s_; }
  const Drag& drag() const noexcept { return drag_; }
  const CouplingReport& last_report() const noexcept { return last_; }
  double total_seconds() const noexcept { return total_seconds_; }
  double total_gas_seconds() const noexcept { return total_gas_seconds_; }
  std::uint64_t exchanges() const noexcept { return exchanges_; }
  /// Force per cell that the particles exert on the gas at the last exchange, N (split over
  /// ranks: this rank's owned particles' share; the report's gas_reaction is the whole domain's).
  const std::vector<Vec3>& reaction() const noexcept { return reaction_; }
  /// Bytes summed over ranks by the exchanges so far (0 in a serial run).
  std::uint64_t reduced_bytes() const noexcept { return reduced_bytes_; }
  /// Drag coefficient of each particle at the last exchange, kg/s.
  const std::vector<double>& particle_drag_coefficient() const noexcept { return K_; }
  /// With heat: each particle's gas-particle conductance h A at the last exchange, W/K, from the
  /// convection law at its interpolated gas state (before the interval's exponential averaging;
  /// 0 outside the mesh). What recurrence/recorder.hpp sums per cell.
  const std::vector<double>& particle_heat_conductance() const noexcept requires(has_heat) { return G_raw_; }

  /// Checks before a run: the mesh covers the particles, the cells are large enough for the map.
  /// Only particles [0, owned) are checked: the rest are ghosts (parallel/), whose owner checks
  /// them (across a periodic cut they sit shifted by the box length, outside the mesh).
  template <class P>
  void check(const P& p, std::size_t owned = std::size_t(-1)) const {
    const grid_type& g = gas_.grid();
    const std::size_t n = std::min(owned, p.size());
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, p.radius[i]);
    if constexpr (requires { map_.check_resolution(g, rmax); })
      if (n) map_.check_resolution(g, rmax);
    if (!s_.require_coverage) return;
    for (std::size_t i = 0; i < n; ++i)
      if (!g.contains(p.x[i])) {
        const Vec3& x = p.x[i];
        throw ParameterError("gas grid", "parameter 'gas grid' does not cover particle id " + std::to_string(p.id[i]) +
                                             " at (" + std::to_string(x.x) + ", " + std::to_string(x.y) + ", " +
                                             std::to_string(x.z) + ") m; allowed: a mesh spanning every particle "
                                             "(or CouplingSettings::require_coverage = false)");
      }
  }

  /// One coupling step over a gas time step dt_gas ending at `time`; writes each particle's
  /// fluid force (drag + pressure gradient) to fluid_force. Split over ranks: only particles
  /// [0, owned) are this rank's (the rest, ghosts, are neither mapped nor given a force), and
  /// `ranks` sums the deposits and the report over ranks (SplitRanks).
  template <class P, class Ranks = SerialRanks>
  const CouplingReport& exchange(const P& p, double dt_gas, double time, std::vector<Vec3>& fluid_force,
                                 const ThermalExchange* heat = nullptr, std::size_t owned = std::size_t(-1),
                                 const Ranks& ranks = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    const grid_type& g = gas_.grid();
    const std::size_t n = std::min(owned, p.size()), nc = g.size();
    const double V = g.volume();
    CouplingReport r;
    // 1. weights and void fraction
    offset_.assign(n + 1, 0);
    cells_.clear();
    Weights w;
    solid_.assign(nc, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      map_(g, p.x[i], p.radius[i], w);
      const double vi = volume_of(p.radius[i]);
      for (const CellWeight& e : w) {
        cells_.push_back(e);
        solid_[e.cell] += e.w * vi;
      }
      offset_[i + 1] = static_cast<std::uint32_t>(cells_.size());
      if (w.count == 0) ++r.outside;
    }
    // split over ranks: a cell near a cut holds solid of both sides' particles
    if constexpr (Ranks::split) {
      double outside = static_cast<double>(r.outside);
      sum_over_ranks(ranks, {&solid_}, {&outside});
      r.outside = static_cast<std::size_t>(outside);
    }
    auto& eps = gas_.void_fraction();
    void_fraction_from_solid(g, std::span<const double>(solid_), s_.clamp, eps);
    // 2. drag coefficients from the current gas, deposited as beta and beta v_s
    K_.assign(n, 0.0);
    if constexpr (has_heat) {
      G_eff_.assign(n, 0.0);
      G_raw_.assign(n, 0.0);
      gas_.exchange_conductance().assign(nc, 0.0);
      gas_.exchange_source().assign(nc, 0.0);
    }
    auto& beta = gas_.drag_coefficient();
    beta.assign(nc, 0.0);
    for (int a = 0; a < D; ++a) gas_.drag_velocity(a).assign(nc, 0.0);
    const double mu = gas_.settings().gas.viscosity;
    cell_u_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) cell_u_[c] = gas_.velocity(c);
    for (std::size_t i = 0; i < n; ++i) {
      if (offset_[i] == offset_[i + 1]) continue;
      Vec3 u{};
      double e = 0, rho = 0;
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
        const CellWeight& cw = cells_[k];
        u += cw.w * cell_u_[cw.cell];
        e += cw.w * eps[cw.cell];
        rho += cw.w * gas_.density()[cw.cell];
      }
      const double eps_i = std::clamp(e, s_.clamp.eps_min, 1.0), slip = norm(u - p.v[i]);
      const double K = drag_.coefficient({2.0 * p.radius[i], eps_i, slip, rho, mu});
      K_[i] = K;
      if constexpr (has_heat)
        if (heat) {
          const auto& gp = gas_.settings().gas;
          const double G = conv_.conductance({2.0 * p.radius[i], eps_i, slip, rho, mu, gp.conductivity, gp.prandtl});
          const double C = p.mass[i] * heat->heat_capacity[p.material[i]];
          const double x = G * dt_gas / C;
          G_eff_[i] = x > 1e-12 ? -std::expm1(-x) * C / dt_gas : G;
          G_raw_[i] = G;
          for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
            const CellWeight& cw = cells_[k];
            gas_.exchange_conductance()[cw.cell] += cw.w * G_eff_[i];
            gas_.exchange_source()[cw.cell] += cw.w * G_eff_[i] * heat->temperature[i];
          }
        }
      r.max_relaxation = std::max(r.max_relaxation, K * dt_gas * p.inv_mass[i]);
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
        const CellWeight& cw = cells_[k];
        const double share = cw.w * K / (g.open(cw.cell) * V);
        beta[cw.cell] += share;
        for (int a = 0; a < D; ++a) gas_.drag_velocity(a)[cw.cell] += share * p.v[i][a];
      }
    }
    if constexpr (Ranks::split) {  // every rank steps the gas from the whole domain's deposits
      std::vector<double>* cells[D + 3] = {&beta};
      std::size_t k = 1;
      for (int a = 0; a < D; ++a) cells[k++] = &gas_.drag_velocity(a);
      if constexpr (has_heat)
        if (heat) {
          cells[k++] = &gas_.exchange_conductance();
          cells[k++] = &gas_.exchange_source();
        }
      sum_over_ranks(ranks, std::span(cells, k), {});
      r.max_relaxation = ranks.max(r.max_relaxation);  // so that every rank refuses, or none
    }
    if (r.max_relaxation > s_.max_relaxation) {
      const double limit = dt_gas * s_.max_relaxation / r.max_relaxation;
      throw ParameterError("coupling.interval",
                           "parameter 'coupling.interval' gives a gas time step of " + std::to_string(dt_gas) +
                               " s, over which the drag (held explicit in the particle velocity) would relax the "
                               "lightest particles " + std::to_string(r.max_relaxation) +
                               " times: unstable; allowed: a gas time step up to " + std::to_string(limit) +
                               " s (K dt / m <= CouplingSettings::max_relaxation = " +
                               std::to_string(s_.max_relaxation) + ")");
    }
    // 3. the gas step
    const auto tg = std::chrono::steady_clock::now();
    r.gas = gas_.advance(dt_gas, time);
    if constexpr (gas_type::split) gas_.make_whole();  // the particles of every rank read any cell
    r.gas_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - tg).count();
    // 4. forces back to the particles, and their reaction on the cells
    grad_p_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      cell_u_[c] = gas_.velocity(c);
      grad_p_[c] = gas_.pressure_gradient(c);
    }
    reaction_.assign(nc, Vec3{});
    fluid_force.resize(p.size());  // ghosts (split over ranks) keep what their owner sent
    for (std::size_t i = 0; i < n; ++i) {
      Vec3 u{}, gp{};
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) {
        const CellWeight& cw = cells_[k];
        u += cw.w * cell_u_[cw.cell];
        gp += cw.w * grad_p_[cw.cell];
      }
      if (offset_[i] == offset_[i + 1]) {
        fluid_force[i] = Vec3{};
        if constexpr (has_heat) if (heat) heat->gas_heat[i] = 0.0;
        continue;
      }
      if constexpr (has_heat)
        if (heat) {
          double Tg = 0;
          for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) Tg += cells_[k].w * gas_.temperature()[cells_[k].cell];
          const double q = G_eff_[i] * (Tg - heat->temperature[i]);
          heat->gas_heat[i] = q;
          r.heat_to_particles += q;
        }
      const Vec3 fd = K_[i] * (u - p.v[i]);
      const Vec3 f = fd - volume_of(p.radius[i]) * gp;
      fluid_force[i] = f;
      r.particle_force += f;
      r.drag_on_particles += fd;
      for (std::uint32_t k = offset_[i]; k < offset_[i + 1]; ++k) reaction_[cells_[k].cell] -= cells_[k].w * f;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      r.gas_reaction += reaction_[c];
      if (g.masked(c)) continue;
      const double bv = beta[c] * g.open(c) * V;
      for (int a = 0; a < 3; ++a) {
        const double vs = a < D ? gas_.drag_velocity(a)[c] * g.open(c) * V : 0.0;
        r.drag_of_cells[a] += bv * cell_u_[c][a] - vs;
      }
    }
    // the z drag of a slab mesh: the gas has no z velocity, the particles' own v_z is what is
    // drained (the cells' z sum above is exactly 0, so subtracting the sum is the same bits)
    double drained = 0.0;
    if constexpr (D == 2)
      for (std::size_t i = 0; i < n; ++i) drained += offset_[i] == offset_[i + 1] ? 0.0 : K_[i] * p.v[i].z;
    // split over ranks: the particle sums (reaction_ too) hold this rank's owned particles; the
    // cells' drag is from the summed beta, the same on every rank
    if constexpr (Ranks::split)
      sum_over_ranks(ranks, {},
                     {&r.particle_force.x, &r.particle_force.y, &r.particle_force.z, &r.drag_on_particles.x,
                      &r.drag_on_particles.y, &r.drag_on_particles.z, &r.gas_reaction.x, &r.gas_reaction.y,
                      &r.gas_reaction.z, &r.heat_to_particles, &drained});
    r.drag_of_cells.z -= drained;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    total_seconds_ += r.seconds;
    total_gas_seconds_ += r.gas_seconds;
    ++exchanges_;
    last_ = r;
    return last_;
  }

  /// Checkpoints (io/checkpoint.hpp): the gas (its own section, `gas`) and what the coupling
  /// holds between exchanges (`own`): each particle's cell weights and drag coefficient, the
  /// cells' reaction, the last report and the counters.
  template <class Out>
  void save(Out& gas, Out& own) const {
    gas_.save(gas);
    own.put(s_.interval, last_, offset_, cells_, solid_, K_, G_eff_, reaction_, total_seconds_, total_gas_seconds_,
            exchanges_);
  }
  /// Checkpoints across rank counts (parallel/domain.hpp): what the coupling holds per particle
  /// slot (cell weights, K, G_eff) is read by reports only until the next exchange recomputes it,
  /// and a slot's particle changes with every migration, so it is dropped, not gathered; the
  /// cells' reaction becomes `reaction` (the whole domain's on rank 0, zero on the others, so
  /// that its sum over ranks is the domain's). Gas, solid volume, report and counters are kept.
  void drop_particle_weights(std::vector<Vec3> reaction) {
    offset_.assign(1, 0);
    cells_.clear();
    K_.clear();
    G_eff_.clear();
    reaction_ = std::move(reaction);
  }
  template <class In>
  void load(In& gas, In& own) {
    gas_.load(gas);
    own.expect("coupling interval, DEM steps", s_.interval);
    own.get(last_, offset_, cells_, solid_, K_, G_eff_, reaction_, total_seconds_, total_gas_seconds_, exchanges_);
  }

 private:
  static double volume_of(double r) noexcept { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }
  /// The per-cell arrays and the scalars, packed into one vector, summed over ranks, unpacked.
  template <class Ranks>
  void sum_over_ranks(const Ranks& ranks, std::span<std::vector<double>* const> cells,
                      std::initializer_list<double*> scalars) {
    pack_.clear();
    for (const auto* a : cells) pack_.insert(pack_.end(), a->begin(), a->end());
    for (const double* x : scalars) pack_.push_back(*x);
    ranks.sum(pack_);
    auto it = pack_.cbegin();
    for (auto* a : cells) {
      std::copy(it, it + static_cast<std::ptrdiff_t>(a->size()), a->begin());
      it += static_cast<std::ptrdiff_t>(a->size());
    }
    for (double* x : scalars) *x = *it++;
    reduced_bytes_ += pack_.size() * sizeof(double);
  }
  template <class Ranks>
  void sum_over_ranks(const Ranks& ranks, std::initializer_list<std::vector<double>*> cells,
                      std::initializer_list<double*> scalars) {
    sum_over_ranks(ranks, std::span<std::vector<double>* const>(cells.begin(), cells.size()), scalars);
  }
  static GasSettings with_energy(GasSettings g) {
    if constexpr (has_heat) g.energy = true;
    return g;
  }

  gas_type gas_;
  CouplingSettings s_;
  Drag drag_;
  Map map_;
  CouplingReport last_;
  std::vector<std::uint32_t> offset_;
  std::vector<CellWeight> cells_;
  std::vector<double> solid_, K_, G_eff_, G_raw_;  // G_raw_: diagnostics, not in checkpoints
  [[no_unique_address]] std::conditional_t<has_heat, Convection, std::monostate> conv_{};
  std::vector<Vec3> cell_u_, grad_p_, reaction_;
  std::vector<double> pack_;  ///< split over ranks: the deposits on their way to the reduction
  double total_seconds_ = 0.0, total_gas_seconds_ = 0.0;
  std::uint64_t exchanges_ = 0, reduced_bytes_ = 0;
};

}  // namespace burden::fluid
