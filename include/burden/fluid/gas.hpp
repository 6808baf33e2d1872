// SPDX-License-Identifier: MIT
// burden: the gas phase. Locally averaged Navier-Stokes, "Set I" (MODEL.md section 2), on a
// staggered finite-volume mesh, with SIMPLEC pressure-velocity coupling and Eigen's sparse solvers.
// SI units (m, s, kg, Pa, K).
//
// Per unit volume, with u the interstitial gas velocity and eps the void fraction:
//   d(rho eps)/dt + div(rho eps u) = 0
//   d(rho eps u)/dt + div(rho eps u u) = -eps grad p - beta (u - v_s) + div(tau) + rho eps g
//   tau = mu (grad u + grad u^T)
// The -grad p - F_fp of eq. 3.4 is written as -eps grad p - beta (u - v_s): F_fp holds the
// pressure-gradient force on the particles, -(1 - eps) grad p, and their drag, beta (u - v_s).
// beta and beta v_s come from the particles (the coupling); the drag is implicit in u, so a dense
// bed's large beta does not limit the gas time step.
//
// Layout: pressure, density, void fraction and temperature at cell centres; velocity component a
// at the faces normal to a. Convection first-order upwind, diffusion central, time implicit Euler.
// Boundaries: velocity inlets (patches of the mesh boundary, superficial velocity into the mesh),
// one pressure outlet (every open boundary face on one side), no-slip walls elsewhere (the mesh
// boundary, and cut faces closed by the wall profile).
// Across ranks: GasSolver<D, fluid::RowSplit<Comm>> splits the mesh in bands of cell rows along y
// (fluid/split.hpp; halos, BiCGSTAB and CG across the ranks); the default fluid::WholeGrid is the
// serial solver.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "../heat/wall.hpp"
#include "grid.hpp"
#include "split.hpp"

namespace burden::fluid {

/// Gas properties. The density follows the ideal-gas law from the absolute pressure and the
/// temperature, unless `ideal_gas` is false (then it is `density` everywhere).
struct GasProperties {
  double viscosity = 1.8e-5;      ///< Pa s (MODEL.md Table, ch. 5)
  double density = 1.2;           ///< kg/m^3: the constant density, when ideal_gas is false
  bool ideal_gas = true;
  double molar_mass = 0.0289;     ///< kg/mol (reducing gas near air's; the thesis gives rho only)
  double temperature = 298.15;    ///< K, initial gas temperature of every cell
  double pressure = 101325.0;     ///< Pa, initial pressure (and the outlet's, unless set there)
  double conductivity = 0.0262;   ///< W/(m K) (MODEL.md ch. 5)
  double heat_capacity = 1000.0;  ///< J/(kg K), at constant pressure
  double prandtl = 0.712;         ///< - (the thesis fixes it; used by the Nusselt laws)

  static constexpr double gas_constant = 8.314462618;  ///< J/(mol K)

  void validate() const {
    require("gas.viscosity", viscosity, Range::positive(), "Pa s");
    require("gas.density", density, Range::positive(), "kg/m^3");
    require("gas.molar_mass", molar_mass, Range::positive(), "kg/mol");
    require("gas.temperature", temperature, Range::temperature(), "K");
    require("gas.pressure", pressure, Range::positive(), "Pa");
    require("gas.conductivity", conductivity, Range::positive(), "W/(m K)");
    require("gas.heat_capacity", heat_capacity, Range::positive(), "J/(kg K)");
    require("gas.prandtl", prandtl, Range::positive());
  }
  /// d rho / d p at temperature T (0 for constant density).
  double psi(double T) const noexcept { return ideal_gas ? molar_mass / (gas_constant * T) : 0.0; }
  double rho(double p, double T) const noexcept { return ideal_gas ? p * psi(T) : density; }
};

/// A velocity inlet: the open boundary faces on one side of the mesh whose centres lie in the
/// patch [lo, hi] (along the axes other than `axis`; the coordinate along `axis` is ignored).
struct Inlet {
  int axis = 0;                ///< 0: x, 1: y, 2: z (3-D only)
  bool high_side = false;      ///< false: the face at grid.lo[axis], true: at grid.hi[axis]
  Vec3 lo{}, hi{};             ///< m, the patch
  double velocity = 4.0;       ///< m/s, superficial, into the mesh
  double temperature = 1273.15;///< K (the thesis's 1000 C)
  double start_time = 0.0;     ///< s, closed (a wall) before this
};

/// The pressure outlet: every open boundary face on one side of the mesh.
struct Outlet {
  int axis = 1;
  bool high_side = true;
  double pressure = 101325.0;  ///< Pa
};

/// Numerical settings of the gas solve.
struct GasSolverSettings {
  int max_iterations = 300;       ///< SIMPLEC iterations per gas time step
  double mass_tolerance = 1e-9;   ///< summed |cell mass imbalance| / reference mass flow
  double velocity_tolerance = 1e-7; ///< max velocity change per iteration / reference velocity
  double relax_velocity = 0.8;    ///< momentum under-relaxation (SIMPLEC takes the pressure unrelaxed)
  double relax_pressure = 1.0;
  bool viscous_transpose = true;  ///< keep the grad u^T part of tau (eq. 3.5)

  void validate() const {
    require("gas.max_iterations", max_iterations, Range::closed(1, 1e6));
    require("gas.mass_tolerance", mass_tolerance, Range::positive());
    require("gas.velocity_tolerance", velocity_tolerance, Range::positive());
    require("gas.relax_velocity", relax_velocity, Range::left_open(0.0, 1.0));
    require("gas.relax_pressure", relax_pressure, Range::left_open(0.0, 1.0));
  }
};

struct GasSettings {
  GasProperties gas;
  std::vector<Inlet> inlets;
  Outlet outlet;
  Vec3 gravity{0.0, -9.81, 0.0};  ///< m/s^2
  GasSolverSettings solver;
  /// Solve the gas energy equation (a scene with heat transfer turns it on): the inlets bring
  /// their temperature, the particles exchange heat with the cells, walls are adiabatic.
  bool energy = false;
  /// Fluid-wall convection (eqs. 3.17-3.18, Dittus-Boelter with a laminar floor): the walls' temperature,
  /// K; NaN keeps them adiabatic. The closed faces of the mesh (its boundary and faces shut by
  /// the wall profile) exchange with it.
  double wall_temperature = std::numeric_limits<double>::quiet_NaN();
  double wall_hydraulic_diameter = 0.0;  ///< m; 0: 2 x the mesh width along x (a slot between plates)
};

/// What one gas time step did.
struct GasSolveReport {
  int iterations = 0;
  double mass_residual = 0.0;      ///< summed |imbalance| / reference mass flow, at the end
  double velocity_residual = 0.0;  ///< last max |du| / reference velocity
  double inlet_mass_flow = 0.0;    ///< kg/s
  double outlet_mass_flow = 0.0;   ///< kg/s, out of the mesh (positive)
  double storage_rate = 0.0;       ///< kg/s, d(mass in the mesh)/dt
  // with the energy equation (W; enthalpies c_p T from 0 K):
  double enthalpy_in = 0.0;        ///< carried in by the inlets
  double enthalpy_out = 0.0;       ///< carried out through the outlet
  double heat_to_particles = 0.0;  ///< given by the gas to the particles
  double energy_storage_rate = 0.0;///< d(gas enthalpy in the mesh)/dt
  double heat_from_walls = 0.0;    ///< given by the walls to the gas
};

/// `Part`: how the mesh is shared among ranks (fluid/split.hpp): WholeGrid (the default, serial)
/// or RowSplit (bands of cell rows along y, halos, Krylov solves across the ranks). With a split,
/// every call that advances or measures the gas is collective, and a rank's arrays hold valid
/// values only in its rows and their halos (gathered() assembles a whole field).
template <int D, class Part = WholeGrid>
class GasSolver {
 public:
  using grid_type = Cartesian<D>;
  using part_type = Part;
  using SpMat = Eigen::SparseMatrix<double>;
  static constexpr bool split = Part::split;

  GasSolver() = default;
  GasSolver(grid_type grid, GasSettings settings, Part part = {})
      : g_(std::move(grid)), s_(std::move(settings)), part_(std::move(part)) {
    s_.gas.validate();
    s_.solver.validate();
    part_.bind(g_.n(1));
    if constexpr (split) {
      j0_ = part_.lo();
      j1_ = part_.hi();
      if (s_.energy)
        throw ParameterError("gas.energy", "parameter 'gas.energy' is not solved on a split mesh yet; allowed: false "
                                           "(or the whole mesh on each rank)");
    } else {
      j1_ = g_.n(1);
    }
    const std::size_t nc = g_.size();
    for (int a = 0; a < 3; ++a) require("gas.gravity", s_.gravity[a], Range::finite(), "m/s^2");
    if (!std::isnan(s_.wall_temperature)) require("gas.wall_temperature", s_.wall_temperature, Range::temperature(), "K");
    require("gas.wall_hydraulic_diameter", s_.wall_hydraulic_diameter, Range::non_negative(), "m (0: automatic)");
    p_.assign(nc, s_.gas.pressure);
    T_.assign(nc, s_.gas.temperature);
    eps_.assign(nc, 1.0);
    eps_old_ = eps_;
    beta_.assign(nc, 0.0);
    for (int a = 0; a < D; ++a) {
      beta_v_[a].assign(nc, 0.0);
      u_[a].assign(g_.faces(a), 0.0);
    }
    classify_faces();
    hx_g_.assign(nc, 0.0);
    hx_gt_.assign(nc, 0.0);
    for (std::size_t c = 0; c < nc; ++c) rho_.push_back(s_.gas.rho(p_[c], T_[c]));
    hydrostatic_start();
  }

  // ---- the exchange with the particles: set before advance() ----
  /// Void fraction per cell, in (0, 1].
  std::vector<double>& void_fraction() noexcept { return eps_; }
  /// beta per cell, kg/(m^3 s): sum of the particles' drag coefficients K over the cell's open volume.
  std::vector<double>& drag_coefficient() noexcept { return beta_; }
  /// beta v_s per cell along axis a, kg/(m^2 s^2): sum of K v over the cell's open volume.
  std::vector<double>& drag_velocity(int a) noexcept { return beta_v_[a]; }

  /// Inlet k, to change its velocity, temperature or start time between steps (not its patch).
  Inlet& inlet(std::size_t k) {
    require("gas inlet index", double(k), Range::closed(0, double(s_.inlets.size()) - 1));
    return s_.inlets[k];
  }
  std::size_t inlet_count() const noexcept { return s_.inlets.size(); }

  /// Heat exchange with the particles, per cell: sum of the particles' conductances G (W/K) and
  /// of G T_particle (W); the gas gets sum G (T_particle - T_cell), implicit in T_cell.
  std::vector<double>& exchange_conductance() noexcept { return hx_g_; }
  std::vector<double>& exchange_source() noexcept { return hx_gt_; }

  /// One gas time step of length dt ending at `time`. Throws ConvergenceError (fields restored).
  GasSolveReport advance(double dt, double time) {
    require("gas time step", dt, Range::positive(), "s");
    time_ = time;
    // the inputs a rank set in its own rows, copied into its neighbours' halos
    if constexpr (split) {
      std::vector<std::vector<double>*> in{&eps_, &beta_, &T_};
      for (int a = 0; a < D; ++a) in.push_back(&beta_v_[a]);
      halo(in, -1, 2);
    }
    // the first void fraction has no history: particles present from the start displace no gas
    if (!started_) { eps_old_ = eps_; started_ = true; }
    update_inlets(time);
    if constexpr (split) halo_velocity();
    const auto saved_u = u_;
    const auto saved_p = p_, saved_rho = rho_;
    rho_eps_old_.resize(g_.size());
    for (std::size_t c = 0; c < g_.size(); ++c) rho_eps_old_[c] = rho_[c] * eps_old_[c];
    u_old_ = u_;
    GasSolveReport r;
    const double ref_m = reference_mass_flow(), ref_u = reference_velocity();
    for (int it = 1; it <= s_.solver.max_iterations; ++it) {
      fluxes();
      double du = 0.0;
      for (int a = 0; a < D; ++a) du = std::max(du, momentum(a, dt));
      du = part_.max(du);
      fluxes();
      pressure_correction(dt);
      fluxes();
      r.iterations = it;
      r.velocity_residual = du / ref_u;
      r.mass_residual = part_.sum(imbalance_sum(dt)) / ref_m;
      if (!std::isfinite(r.mass_residual) || !std::isfinite(r.velocity_residual)) break;
      if (r.mass_residual < s_.solver.mass_tolerance && r.velocity_residual < s_.solver.velocity_tolerance) {
        balance(dt, r);
        if (s_.energy) energy(dt, r);
        eps_old_ = eps_;
        last_ = r;
        return r;
      }
    }
    u_ = saved_u; p_ = saved_p; rho_ = saved_rho;
    throw ConvergenceError("gas solve (SIMPLEC)", r.iterations, r.mass_residual, r.velocity_residual, time);
  }

  // ---- fields ----
  const grid_type& grid() const noexcept { return g_; }
  const GasSettings& settings() const noexcept { return s_; }
  const std::vector<double>& pressure() const noexcept { return p_; }
  const std::vector<double>& density() const noexcept { return rho_; }
  std::vector<double>& temperature() noexcept { return T_; }
  const std::vector<double>& temperature() const noexcept { return T_; }
  const std::vector<double>& void_fraction() const noexcept { return eps_; }
  /// Interstitial velocity component a at the faces normal to a.
  const std::vector<double>& face_velocity(int a) const noexcept { return u_[a]; }
  const GasSolveReport& last_report() const noexcept { return last_; }

  /// Interstitial velocity at the centre of cell c (mean of its two faces per axis).
  Vec3 velocity(std::size_t c) const noexcept {
    Vec3 v{};
    const auto q = g_.ijk(c);
    for (int a = 0; a < D; ++a) {
      auto hi = q;
      ++hi[a];
      v[a] = 0.5 * (u_[a][g_.face(a, q[0], q[1], q[2])] + u_[a][g_.face(a, hi[0], hi[1], hi[2])]);
    }
    return v;
  }
  /// Superficial velocity eps u at the centre of cell c.
  Vec3 superficial_velocity(std::size_t c) const noexcept { return eps_[c] * velocity(c); }
  /// Pressure gradient at the centre of cell c: the mean of the gradients across its open faces
  /// along each axis (one-sided next to walls and inlets; across the half cell at the outlet).
  Vec3 pressure_gradient(std::size_t c) const noexcept {
    Vec3 gp{};
    const auto q = g_.ijk(c);
    for (int a = 0; a < D; ++a) {
      double s = 0;
      int k = 0;
      for (int side = 0; side < 2; ++side) {
        auto fq = q;
        fq[a] += side;
        const std::size_t f = g_.face(a, fq[0], fq[1], fq[2]);
        const Role role = role_[a][f];
        if (role == Role::interior) {
          auto o = q;
          o[a] += side ? 1 : -1;
          const double dp = p_[g_.index(o[0], o[1], o[2])] - p_[c];
          s += (side ? dp : -dp) / g_.h(a);
          ++k;
        } else if (role == Role::outlet) {
          const double dp = s_.outlet.pressure - p_[c];
          s += (side ? dp : -dp) / (0.5 * g_.h(a));
          ++k;
        }
      }
      gp[a] = k ? s / k : 0.0;
    }
    return gp;
  }

  /// One face of the energy equation's transport, as recurrence/recorder.hpp records the flow:
  /// an interior face between cells `lo` and `hi` (the lower and the upper along its axis) with
  /// its mass flux from lo to hi (kg/s) and diffusive conductance k eps A / h (W/K); an inlet face
  /// of cell `lo` with its mass flux into the mesh and its inlet's index; an outlet face of cell
  /// `lo` with its outward mass flux (negative: backflow).
  struct TransportFace {
    enum class Kind : std::uint8_t { interior, inlet, outlet } kind;
    std::uint32_t lo, hi;
    std::int32_t inlet;
    double flux, diffusion;
  };
  /// The energy equation's faces on the current flow, in the mesh's face order (whole mesh only).
  std::vector<TransportFace> transport_faces() const {
    std::vector<TransportFace> out;
    const double k = s_.gas.conductivity;
    for (int a = 0; a < D; ++a)
      for (std::size_t f = 0; f < flux_[a].size(); ++f) {
        const Role role = role_[a][f];
        if (role == Role::closed) continue;
        const auto q = g_.face_ijk(a, f);
        if (role == Role::interior) {
          auto l = q;
          --l[a];
          out.push_back({TransportFace::Kind::interior, static_cast<std::uint32_t>(g_.index(l[0], l[1], l[2])),
                         static_cast<std::uint32_t>(g_.index(q[0], q[1], q[2])), -1, flux_[a][f],
                         k * face_field(a, f, eps_) * face_area_open(a, f) / g_.h(a)});
          continue;
        }
        const double in_sign = q[a] == 0 ? 1.0 : -1.0;
        const auto c = static_cast<std::uint32_t>(inner_cell(a, f));
        if (role == Role::inlet) out.push_back({TransportFace::Kind::inlet, c, c, inlet_of_[a][f], in_sign * flux_[a][f], 0.0});
        else out.push_back({TransportFace::Kind::outlet, c, c, -1, -in_sign * flux_[a][f], 0.0});
      }
    return out;
  }
  /// Whether cell c is solved (open, not masked).
  bool solved(std::size_t c) const noexcept { return cell_unknown_[c] >= 0; }
  /// Fluid-wall conductance of cell c (W/K) on the current flow, as the gas heats the walls
  /// (`heating` false) or they heat it: 0 with adiabatic walls.
  double wall_conductance(std::size_t c, bool heating) const noexcept {
    if (std::isnan(s_.wall_temperature)) return 0.0;
    const auto q = g_.ijk(c);
    double area = 0;
    for (int a = 0; a < D; ++a)
      for (int side = 0; side < 2; ++side) {
        auto fq = q;
        fq[a] += side;
        if (role_[a][g_.face(a, fq[0], fq[1], fq[2])] == Role::closed) area += g_.face_area(a);
      }
    if (area == 0.0) return 0.0;
    const double Dh = s_.wall_hydraulic_diameter > 0 ? s_.wall_hydraulic_diameter : 2.0 * (g_.hi().x - g_.lo().x);
    const Vec3 us = superficial_velocity(c);
    const double Re = heat::FluidWall::reynolds(rho_[c], norm(us), Dh, s_.gas.viscosity);
    return heat::FluidWall{}.conductance(Re, s_.gas.prandtl, heating, s_.gas.conductivity, Dh, area);
  }

  /// Mass flow into the mesh through the inlets now, kg/s (split: through this rank's faces).
  double inlet_mass_flow() const {
    double m = 0;
    for (int a = 0; a < D; ++a)
      for_owned(a, [&](std::size_t f) {
        if (role_[a][f] == Role::inlet) m += std::abs(flux_[a][f]);
      });
    return m;
  }

  /// Checkpoints (io/checkpoint.hpp): every field a next step reads (pressure, density,
  /// temperature, face velocities and fluxes, void fractions now and before, the exchange terms),
  /// the inlets' velocity, temperature and start time (a program may change them between steps),
  /// time and the last report. The mesh, the faces' roles and the settings are the scene's: the
  /// reader checks the mesh's shape and the inlet count.
  template <class Out>
  void save(Out& out) const {
    for (int a = 0; a < D; ++a) out.put(g_.n(a));
    out.put(g_.lo(), g_.hi(), static_cast<std::uint64_t>(s_.inlets.size()));
    for (const Inlet& in : s_.inlets) out.put(in.velocity, in.temperature, in.start_time);
    out.put(p_, rho_, T_, eps_, eps_old_, rho_eps_old_, beta_, hx_g_, hx_gt_, beta_v_, u_, u_old_, flux_, dcoef_);
    out.put(time_, started_, last_);
  }
  template <class In>
  void load(In& in) {
    static const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < D; ++a) in.expect(std::string("gas mesh cells along ") + axis[a], g_.n(a));
    for (int k = 0; k < 3; ++k) in.expect(std::string("gas mesh lower corner, m, along ") + axis[k], g_.lo()[k]);
    for (int k = 0; k < 3; ++k) in.expect(std::string("gas mesh upper corner, m, along ") + axis[k], g_.hi()[k]);
    in.expect("gas inlets", static_cast<std::uint64_t>(s_.inlets.size()));
    for (Inlet& i : s_.inlets) in.get(i.velocity, i.temperature, i.start_time);
    in.get(p_, rho_, T_, eps_, eps_old_, rho_eps_old_, beta_, hx_g_, hx_gt_, beta_v_, u_, u_old_, flux_, dcoef_);
    in.get(time_, started_, last_);
    for (int a = 0; a < D; ++a)
      if (u_[a].size() != g_.faces(a) || flux_[a].size() != g_.faces(a))
        in.fail("the gas face fields do not match the mesh");
    if (p_.size() != g_.size() || T_.size() != g_.size() || eps_.size() != g_.size())
      in.fail("the gas cell fields have " + std::to_string(p_.size()) + " cells, the mesh " + std::to_string(g_.size()));
    ldlt_ = Factorisation{};  // analysed afresh (the same pattern: the same factor)
  }

  /// Per-cell mass imbalance of the current fields, kg/s (for tests: zero when converged).
  std::vector<double> mass_imbalance(double dt) const {
    std::vector<double> out(g_.size(), 0.0);
    for_owned(-1, [&](std::size_t c) {
      if (!g_.masked(c)) out[c] = cell_imbalance(c, dt);
    });
    return out;
  }

  // ---- the split (fluid/split.hpp) ----
  /// Pressure, density and face velocities whole on every rank (collective; one reduction of
  /// the mesh's size): for a coupling whose particles are split otherwise than the rows. The
  /// next step solves from the same values (a rank's own rows do not change).
  void make_whole() {
    if constexpr (split) {
      std::vector<double> pack;
      std::size_t at = 0;
      auto fields = [&](auto&& visit) {
        visit(p_, -1);
        visit(rho_, -1);
        for (int a = 0; a < D; ++a) visit(u_[a], a);
      };
      fields([&](std::vector<double>& v, int) { at += v.size(); });
      pack.assign(at, 0.0);
      at = 0;
      fields([&](std::vector<double>& v, int axis) {
        for_owned(axis, [&](std::size_t e) { pack[at + e] = v[e]; });
        at += v.size();
      });
      part_.sum_in_place(pack);
      part_.stats().whole_bytes += pack.size() * sizeof(double);
      at = 0;
      fields([&](std::vector<double>& v, int) {
        std::copy(pack.begin() + static_cast<std::ptrdiff_t>(at), pack.begin() + static_cast<std::ptrdiff_t>(at + v.size()), v.begin());
        at += v.size();
      });
    }
  }

  const Part& part() const noexcept { return part_; }
  /// This rank's cell rows along y, [begin, end) (the whole mesh without a split).
  int row_begin() const noexcept { return j0_; }
  int row_end() const noexcept { return j1_; }
  /// A whole field from the ranks' owned values (collective with a split; a copy without):
  /// `axis` -1 for a cell field, a for the faces normal to a.
  std::vector<double> gathered(const std::vector<double>& field, int axis = -1) const {
    if constexpr (!split) {
      return field;
    } else {
      std::vector<double> out(field.size(), 0.0);
      for_owned(axis, [&](std::size_t e) { out[e] = field[e]; });
      part_.sum_in_place(out);
      return out;
    }
  }

 private:
  enum class Role : std::uint8_t { closed, interior, inlet, outlet };

  // ---- the rows this rank works on (all of them without a split) ----
  /// One past the last owned row of a field (axis -1: cells, a: faces normal to a); the last
  /// rank also owns the y-faces on the mesh's top.
  int own_hi(int axis) const noexcept { return j1_ + (axis == 1 && j1_ == g_.n(1) ? 1 : 0); }
  /// f(element) for the elements of a field in rows [jlo, jhi) along y (clipped to the mesh), in
  /// ascending order (over every row: the serial loops' order).
  template <class F>
  void for_rows(int axis, int jlo, int jhi, F&& f) const {
    const int nx = g_.n(0) + (axis == 0), ny = g_.n(1) + (axis == 1);
    const int nz = D == 3 ? g_.n(2) + (axis == 2) : 1;
    jlo = std::max(jlo, 0);
    jhi = std::min(jhi, ny);
    if (jlo >= jhi) return;
    for (int k = 0; k < nz; ++k) {
      const std::size_t b = (std::size_t(k) * ny + jlo) * nx, e = (std::size_t(k) * ny + jhi) * nx;
      for (std::size_t i = b; i < e; ++i) f(i);
    }
  }
  template <class F>
  void for_owned(int axis, F&& f) const { for_rows(axis, j0_, own_hi(axis), std::forward<F>(f)); }

  // the linear systems' numbering: field a < D the faces normal to a, field D the cells. Without
  // a split, the unknown's number; with one, this rank's owned unknowns first, then the ghosts
  // (one row below, one above) its rows' stencils reach.
  int local(int field, int unknown) const noexcept {
    if constexpr (split) return lay_[field].local[unknown];
    else return unknown;
  }
  int rows_of(int field) const noexcept {
    if constexpr (split) return lay_[field].n_own;
    else return field == D ? n_cells_open_ : n_unknown_[field];
  }
  int cols_of(int field) const noexcept {
    if constexpr (split) return lay_[field].n_own + lay_[field].n_ghost;
    else return rows_of(field);
  }

  struct Layout {
    int n_own = 0, n_ghost = 0;
    std::vector<int> local;             // by unknown: index in this rank's vectors, -1 if absent
    std::vector<int> send_lo, send_hi;  // owned entries the rank below / above reads as ghosts
    int ghost_lo = 0, ghost_hi = 0;     // first ghost from below / from above
  };
  void make_layouts() {
    for (int fld = 0; fld <= D; ++fld) {
      const int axis = fld == D ? -1 : fld;
      const std::vector<int>& unk = fld == D ? cell_unknown_ : unknown_[fld];
      Layout& L = lay_[fld];
      L = Layout{};
      L.local.assign(fld == D ? n_cells_open_ : n_unknown_[fld], -1);
      int n = 0;
      auto add = [&](std::size_t e) { if (unk[e] >= 0) L.local[unk[e]] = n++; };
      const int hi = own_hi(axis);
      for_rows(axis, j0_, hi, add);
      L.n_own = L.ghost_lo = n;
      for_rows(axis, j0_ - 1, j0_, add);
      L.ghost_hi = n;
      for_rows(axis, hi, hi + 1, add);
      L.n_ghost = n - L.n_own;
      if (part_.below() >= 0)
        for_rows(axis, j0_, j0_ + 1, [&](std::size_t e) { if (unk[e] >= 0) L.send_lo.push_back(L.local[unk[e]]); });
      if (part_.above() >= 0)
        for_rows(axis, hi - 1, hi, [&](std::size_t e) { if (unk[e] >= 0) L.send_hi.push_back(L.local[unk[e]]); });
    }
  }

  // ---- halos: fields copied from the neighbours' owned rows (one message each way) ----
  struct HaloField {
    std::vector<double>* v;
    int axis;   // -1 cells, a faces normal to a
    int width;  // rows
  };
  void halo(const std::vector<HaloField>& fields) {
    std::vector<double> up, down, from_below, from_above;
    for (const HaloField& h : fields) {
      const int hi = own_hi(h.axis);
      if (part_.above() >= 0) for_rows(h.axis, hi - h.width, hi, [&](std::size_t e) { up.push_back((*h.v)[e]); });
      if (part_.below() >= 0) for_rows(h.axis, j0_, j0_ + h.width, [&](std::size_t e) { down.push_back((*h.v)[e]); });
    }
    part_.swap(up, down, from_below, from_above);
    std::size_t k = 0, m = 0;
    for (const HaloField& h : fields) {
      const int hi = own_hi(h.axis);
      for_rows(h.axis, j0_ - h.width, j0_, [&](std::size_t e) { (*h.v)[e] = from_below.at(k++); });
      for_rows(h.axis, hi, hi + h.width, [&](std::size_t e) { (*h.v)[e] = from_above.at(m++); });
    }
    if (k != from_below.size() || m != from_above.size())
      throw std::logic_error("burden: gas halo exchange: the neighbours' rows do not match");
  }
  void halo(const std::vector<std::vector<double>*>& cells_or_faces, int axis, int width) {
    std::vector<HaloField> h;
    for (auto* v : cells_or_faces) h.push_back({v, axis, width});
    halo(h);
  }
  void halo_faces(const std::vector<std::vector<double>*>& per_axis) {
    std::vector<HaloField> h;
    for (int a = 0; a < D; ++a) h.push_back({per_axis[a], a, 1});
    halo(h);
  }
  void halo_velocity() {
    std::vector<std::vector<double>*> u;
    for (int a = 0; a < D; ++a) u.push_back(&u_[a]);
    halo_faces(u);
  }
  /// A vector of a split system's numbering: its ghosts from the neighbours' owned entries.
  void exchange(int fld, Eigen::VectorXd& x) const {
    const Layout& L = lay_[fld];
    std::vector<double> up, down, from_below, from_above;
    for (int i : L.send_hi) up.push_back(x[i]);
    for (int i : L.send_lo) down.push_back(x[i]);
    part_.swap(up, down, from_below, from_above);
    if (from_below.size() != std::size_t(L.ghost_hi - L.ghost_lo) ||
        from_above.size() != std::size_t(L.n_own + L.n_ghost - L.ghost_hi))
      throw std::logic_error("burden: gas split solve: the neighbours' ghosts do not match");
    for (std::size_t k = 0; k < from_below.size(); ++k) x[L.ghost_lo + static_cast<int>(k)] = from_below[k];
    for (std::size_t k = 0; k < from_above.size(); ++k) x[L.ghost_hi + static_cast<int>(k)] = from_above[k];
  }

  // ---- Krylov solves across the ranks: dot products summed, ghosts exchanged per product ----
  /// BiCGSTAB with a diagonal preconditioner (the serial solve's method) on the momentum system
  /// of field a; the same iterations on every rank (the reductions agree). Returns the solution
  /// in the split numbering; NaN where it breaks down (the SIMPLEC loop then fails cleanly).
  Eigen::VectorXd split_bicgstab(int fld, const SpMat& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
                                 double tol, int max_it) const {
    const int n = lay_[fld].n_own, nt = n + lay_[fld].n_ghost;
    auto dot = [&](const Eigen::VectorXd& u, const Eigen::VectorXd& v) { return part_.sum(u.head(n).dot(v.head(n))); };
    Eigen::VectorXd inv = Eigen::VectorXd::Ones(n);
    for (int k = 0; k < A.outerSize(); ++k)
      for (SpMat::InnerIterator it(A, k); it; ++it)
        if (it.row() == it.col() && it.value() != 0.0) inv[it.row()] = 1.0 / it.value();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nt), y = Eigen::VectorXd::Zero(nt), z = Eigen::VectorXd::Zero(nt);
    x.head(n) = x0;
    auto apply = [&](Eigen::VectorXd& in, Eigen::VectorXd& out) { exchange(fld, in); out = A * in; };
    Eigen::VectorXd r(n), v = Eigen::VectorXd::Zero(n), p = Eigen::VectorXd::Zero(n), s(n), t(n);
    apply(x, r);
    r = b - r;
    const double b2 = dot(b, b);
    auto& st = part_.stats();
    ++st.momentum_solves;
    if (b2 == 0.0) return Eigen::VectorXd::Zero(nt);
    const double tol2 = tol * tol * b2, tiny = std::numeric_limits<double>::epsilon() * std::numeric_limits<double>::epsilon();
    Eigen::VectorXd r0 = r;
    double r2 = dot(r, r), r0_2 = r2, rho = 1, alpha = 1, w = 1;
    int i = 0;
    while (r2 > tol2 && i < max_it) {
      const double rho_old = rho;
      rho = dot(r0, r);
      if (std::abs(rho) < tiny * r0_2) {  // r0 nearly orthogonal to r: restart from the true residual
        apply(x, r);
        r = b - r;
        r0 = r;
        rho = r0_2 = dot(r, r);
      }
      const double beta = (rho / rho_old) * (alpha / w);
      p = r + beta * (p - w * v);
      y.head(n) = inv.cwiseProduct(p);
      apply(y, v);
      alpha = rho / dot(r0, v);
      s = r - alpha * v;
      z.head(n) = inv.cwiseProduct(s);
      apply(z, t);
      const double tt = dot(t, t);
      w = tt > 0.0 ? dot(t, s) / tt : 0.0;
      x.head(n) += alpha * y.head(n) + w * z.head(n);
      r = s - w * t;
      r2 = dot(r, r);
      ++i;
    }
    st.momentum_iterations += static_cast<std::uint64_t>(i);
    if (!std::isfinite(r2)) x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return x;
  }

  /// Conjugate gradients on the pressure correction, preconditioned by this rank's block solved
  /// exactly (SimplicialLDLT; incomplete Cholesky above direct_limit cells): block Jacobi across
  /// the ranks, so one rank converges in one iteration. Returns the correction with its ghosts.
  Eigen::VectorXd split_cg(const SpMat& A, const Eigen::VectorXd& b, double tol, int max_it) {
    const Layout& L = lay_[D];
    const int n = L.n_own, nt = n + L.n_ghost;
    const SpMat block = A.leftCols(n);
    using IC = Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>;
    IC ic;
    const bool direct = n <= direct_limit;
    if (n > 0) {
      if (direct) {
        if (!ldlt_.ready) { ldlt_.solver.analyzePattern(block); ldlt_.ready = true; }
        ldlt_.solver.factorize(block);
      } else {
        ic.compute(block);
      }
    }
    auto precondition = [&](const Eigen::VectorXd& r) -> Eigen::VectorXd {
      if (n == 0) return r;
      if (direct) return ldlt_.solver.solve(r);
      return ic.solve(r);
    };
    auto& st = part_.stats();
    ++st.pressure_solves;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nt), p = Eigen::VectorXd::Zero(nt), q(n);
    Eigen::VectorXd r = b, z = precondition(r);
    std::vector<double> sums{r.dot(r), r.dot(z)};
    part_.sum_in_place(sums);
    const double b2 = sums[0], tol2 = tol * tol * b2;
    double r2 = sums[0], rz = sums[1];
    p.head(n) = z;
    int i = 0;
    while (r2 > tol2 && i < max_it) {
      exchange(D, p);
      q = A * p;
      const double alpha = rz / part_.sum(p.head(n).dot(q));
      x.head(n) += alpha * p.head(n);
      r -= alpha * q;
      z = precondition(r);
      sums = {r.dot(r), r.dot(z)};
      part_.sum_in_place(sums);
      r2 = sums[0];
      const double beta = sums[1] / rz;
      rz = sums[1];
      p.head(n) = z + beta * p.head(n);
      ++i;
    }
    st.pressure_iterations += static_cast<std::uint64_t>(i);
    if (!std::isfinite(r2) || (n > 0 && direct && ldlt_.solver.info() != Eigen::Success))
      x.setConstant(std::numeric_limits<double>::quiet_NaN());
    exchange(D, x);  // the faces between ranks correct with both cells
    return x;
  }

  // ---- set-up ----
  void classify_faces() {
    inlet_of_.fill({});
    for (int a = 0; a < D; ++a) {
      role_[a].assign(g_.faces(a), Role::closed);
      inlet_of_[a].assign(g_.faces(a), -1);
      flux_[a].assign(g_.faces(a), 0.0);
      unknown_[a].assign(g_.faces(a), -1);
      for (std::size_t f = 0; f < g_.faces(a); ++f) {
        if (g_.face_open(a, f) <= 0.0) continue;
        const auto q = g_.face_ijk(a, f);
        if (q[a] > 0 && q[a] < g_.n(a)) role_[a][f] = Role::interior;
      }
    }
    // outlet
    const Outlet& o = s_.outlet;
    require("gas.outlet.axis", o.axis, Range::closed(0, D - 1));
    require("gas.outlet.pressure", o.pressure, Range::positive(), "Pa");
    std::size_t n_out = 0;
    for (std::size_t f = 0; f < g_.faces(o.axis); ++f) {
      const auto q = g_.face_ijk(o.axis, f);
      if (q[o.axis] != (o.high_side ? g_.n(o.axis) : 0) || g_.face_open(o.axis, f) <= 0.0) continue;
      role_[o.axis][f] = Role::outlet;
      ++n_out;
    }
    if (n_out == 0)
      throw ParameterError("gas.outlet", "parameter 'gas.outlet' has no open boundary face on its side of the mesh "
                                         "(every face there is blocked by the walls); allowed: a mesh side with open cells");
    // inlets
    for (std::size_t k = 0; k < s_.inlets.size(); ++k) {
      const Inlet& in = s_.inlets[k];
      const std::string name = "gas.inlets[" + std::to_string(k) + "]";
      require(name + ".axis", in.axis, Range::closed(0, D - 1));
      require(name + ".velocity", in.velocity, Range::finite(), "m/s");
      require(name + ".temperature", in.temperature, Range::temperature(), "K");
      require(name + ".start_time", in.start_time, Range::finite(), "s");
      if (in.axis == o.axis && in.high_side == o.high_side)
        throw ParameterError(name, "parameter '" + name + "' lies on the outlet's side of the mesh; allowed: another side");
      std::size_t hits = 0;
      const int a = in.axis;
      for (std::size_t f = 0; f < g_.faces(a); ++f) {
        const auto q = g_.face_ijk(a, f);
        if (q[a] != (in.high_side ? g_.n(a) : 0)) continue;
        bool inside = true;
        for (int b = 0; b < D; ++b) {
          if (b == a) continue;
          const double xc = g_.lo()[b] + (q[b] + 0.5) * g_.h(b);
          inside = inside && xc >= in.lo[b] && xc <= in.hi[b];
        }
        if (!inside) continue;
        if (g_.face_open(a, f) <= 0.0) continue;
        role_[a][f] = Role::inlet;
        inlet_of_[a][f] = static_cast<int>(k);
        ++hits;
      }
      if (hits == 0)
        throw ParameterError(name, "parameter '" + name + "' covers no open boundary face: the patch is outside the "
                                   "mesh side or only on cells blocked by the walls; allowed: a patch over open "
                                   "boundary cells (face centres inside [lo, hi])");
    }
    for (int a = 0; a < D; ++a) {
      int n = 0;
      for (std::size_t f = 0; f < g_.faces(a); ++f)
        if (role_[a][f] == Role::interior || role_[a][f] == Role::outlet) unknown_[a][f] = n++;
      n_unknown_[a] = n;
    }
    n_cells_open_ = 0;
    cell_unknown_.assign(g_.size(), -1);
    for (std::size_t c = 0; c < g_.size(); ++c)
      if (!g_.masked(c)) cell_unknown_[c] = n_cells_open_++;
    if constexpr (split) make_layouts();
  }

  /// Start from the discrete hydrostatic state below the outlet (exactly at rest): each column
  /// from the outlet down, p_lo - p_hi = -rho_face g h with rho_face the mean of the two cells.
  void hydrostatic_start() {
    const int a = s_.outlet.axis;
    for (std::size_t c = 0; c < g_.size(); ++c) {
      const auto q = g_.ijk(c);
      if (q[a] != (s_.outlet.high_side ? g_.n(a) - 1 : 0)) continue;
      const double sgn = s_.outlet.high_side ? 1.0 : -1.0;  // going away from the outlet: -sgn along a
      auto cell_p = [&](double p_far, double T_near, double T_far, double dist) {
        // p_near - p_far = sgn * rho_mean g dist... solved for p_near with rho = psi p (or const)
        if (!s_.gas.ideal_gas) return p_far - sgn * s_.gas.density * s_.gravity[a] * dist;
        const double pf = s_.gas.psi(T_far), pn = s_.gas.psi(T_near);
        return p_far * (1.0 - sgn * 0.5 * pf * s_.gravity[a] * dist) / (1.0 + sgn * 0.5 * pn * s_.gravity[a] * dist);
      };
      auto qq = q;
      std::size_t prev = c;
      p_[c] = s_.gas.ideal_gas
                  ? s_.outlet.pressure / (1.0 + sgn * s_.gas.psi(T_[c]) * s_.gravity[a] * 0.5 * g_.h(a))
                  : s_.outlet.pressure - sgn * s_.gas.density * s_.gravity[a] * 0.5 * g_.h(a);
      for (int k = 1; k < g_.n(a); ++k) {
        qq[a] += s_.outlet.high_side ? -1 : 1;
        const std::size_t cc = g_.index(qq[0], qq[1], qq[2]);
        p_[cc] = cell_p(p_[prev], T_[cc], T_[prev], g_.h(a));
        prev = cc;
      }
    }
    for (std::size_t c = 0; c < g_.size(); ++c) rho_[c] = s_.gas.rho(p_[c], T_[c]);
  }

  void update_inlets(double time) {
    for (int a = 0; a < D; ++a)
      for_owned(a, [&](std::size_t f) {
        if (role_[a][f] != Role::inlet) return;
        const Inlet& in = s_.inlets[inlet_of_[a][f]];
        const double U = time >= in.start_time ? in.velocity : 0.0;
        const std::size_t c = inner_cell(a, f);
        u_[a][f] = (in.high_side ? -U : U) / eps_[c];  // stored interstitial, like every face
      });
  }

  // ---- geometry helpers ----
  std::size_t inner_cell(int a, std::size_t f) const noexcept {
    auto q = g_.face_ijk(a, f);
    if (q[a] == g_.n(a)) --q[a];
    return g_.index(q[0], q[1], q[2]);
  }
  /// Density of the gas crossing face f (inlets: at the inlet temperature).
  double face_rho(int a, std::size_t f) const noexcept {
    const auto q = g_.face_ijk(a, f);
    if (role_[a][f] == Role::inlet) {
      const std::size_t c = inner_cell(a, f);
      return s_.gas.rho(p_[c], s_.inlets[inlet_of_[a][f]].temperature);
    }
    if (q[a] == 0 || q[a] == g_.n(a)) return rho_[inner_cell(a, f)];
    auto l = q;
    --l[a];
    return 0.5 * (rho_[g_.index(l[0], l[1], l[2])] + rho_[g_.index(q[0], q[1], q[2])]);
  }
  /// A cell field at face f: the mean of the two cells, or the inner cell's value on the boundary.
  double face_field(int a, std::size_t f, const std::vector<double>& field) const noexcept {
    const auto q = g_.face_ijk(a, f);
    if (q[a] == 0 || q[a] == g_.n(a)) return field[inner_cell(a, f)];
    auto l = q;
    --l[a];
    return 0.5 * (field[g_.index(l[0], l[1], l[2])] + field[g_.index(q[0], q[1], q[2])]);
  }
  /// Half of each neighbour cell's field times its open volume: the face's share of a cell
  /// quantity, so that the faces' drag sums to the cells' (sum_c beta_c V_c u_c, u_c the mean of
  /// the faces), which the coupling books against the particles.
  double face_share(int a, std::size_t f, const std::vector<double>& field) const noexcept {
    const auto q = g_.face_ijk(a, f);
    double s = 0;
    if (q[a] > 0) { auto l = q; --l[a]; const std::size_t c = g_.index(l[0], l[1], l[2]); s += field[c] * g_.open(c); }
    if (q[a] < g_.n(a)) { const std::size_t c = g_.index(q[0], q[1], q[2]); s += field[c] * g_.open(c); }
    return 0.5 * s * g_.volume();
  }
  double face_area_open(int a, std::size_t f) const noexcept { return g_.face_open(a, f) * g_.face_area(a); }
  /// Volume of face f's momentum control volume (half of each open neighbour cell).
  double face_volume(int a, std::size_t f) const noexcept {
    const auto q = g_.face_ijk(a, f);
    double v = 0;
    if (q[a] > 0) { auto l = q; --l[a]; v += 0.5 * g_.open(g_.index(l[0], l[1], l[2])); }
    if (q[a] < g_.n(a)) v += 0.5 * g_.open(g_.index(q[0], q[1], q[2]));
    return v * g_.volume();
  }

  /// Mass fluxes through the faces (split: the owned ones and the halo's, from the halo's
  /// fields; the outermost halo rows read cells past it and are never used).
  void fluxes() {
    for (int a = 0; a < D; ++a)
      for_rows(a, j0_ - 2, own_hi(a) + 2, [&](std::size_t f) {
        if (role_[a][f] == Role::closed) { flux_[a][f] = 0.0; return; }
        const double e = role_[a][f] == Role::inlet ? eps_[inner_cell(a, f)] : face_field(a, f, eps_);
        flux_[a][f] = face_rho(a, f) * e * u_[a][f] * face_area_open(a, f);
      });
  }

  /// Net mass outflow plus storage of cell c, kg/s.
  double cell_imbalance(std::size_t c, double dt) const noexcept {
    const auto q = g_.ijk(c);
    double m = (rho_[c] * eps_[c] - rho_eps_old_[c]) * g_.open(c) * g_.volume() / dt;
    for (int a = 0; a < D; ++a) {
      auto hi = q;
      ++hi[a];
      m += flux_[a][g_.face(a, hi[0], hi[1], hi[2])] - flux_[a][g_.face(a, q[0], q[1], q[2])];
    }
    return m;
  }
  /// Summed |imbalance| over this rank's cells (the caller sums over ranks).
  double imbalance_sum(double dt) const noexcept {
    double s = 0;
    for_owned(-1, [&](std::size_t c) {
      if (!g_.masked(c)) s += std::abs(cell_imbalance(c, dt));
    });
    return s;
  }

  double reference_mass_flow() const {
    double m = 0;
    for (int a = 0; a < D; ++a)
      for_owned(a, [&](std::size_t f) {
        if (role_[a][f] == Role::inlet) {
          const std::size_t c = inner_cell(a, f);
          m += std::abs(face_rho(a, f) * eps_[c] * u_[a][f]) * face_area_open(a, f);
        }
      });
    // no inflow: measure against 1 mm/s through the outlet
    double area = 0;
    for_owned(s_.outlet.axis, [&](std::size_t f) {
      if (role_[s_.outlet.axis][f] == Role::outlet) area += face_area_open(s_.outlet.axis, f);
    });
    m = part_.sum(m);
    area = part_.sum(area);
    return std::max(m, 1e-3 * s_.gas.rho(s_.outlet.pressure, s_.gas.temperature) * area);
  }
  double reference_velocity() const {
    double u = 1e-3;
    for (int a = 0; a < D; ++a)
      for_owned(a, [&](std::size_t f) { u = std::max(u, std::abs(u_[a][f])); });
    u = part_.max(u);
    return u;
  }

  double divergence(std::size_t c) const noexcept {
    const auto q = g_.ijk(c);
    double d = 0;
    for (int a = 0; a < D; ++a) {
      auto hi = q;
      ++hi[a];
      d += (u_[a][g_.face(a, hi[0], hi[1], hi[2])] - u_[a][g_.face(a, q[0], q[1], q[2])]) / g_.h(a);
    }
    return d;
  }

  /// The diagonally dominant momentum and energy systems: BiCGSTAB with a diagonal
  /// preconditioner, SparseLU where it does not converge. A system SparseLU cannot factorise
  /// either (singular, or non-finite coefficients) gives NaN: the SIMPLEC loop then stops with a
  /// ConvergenceError, its fields restored (solving with a failed factorisation is undefined).
  static Eigen::VectorXd solve_nonsymmetric(const SpMat& A, const Eigen::VectorXd& rhs, const Eigen::VectorXd& guess,
                                            double tolerance, int max_iterations) {
    Eigen::BiCGSTAB<SpMat, Eigen::DiagonalPreconditioner<double>> solver;
    solver.setTolerance(tolerance);
    solver.setMaxIterations(max_iterations);
    solver.compute(A);
    Eigen::VectorXd x = solver.solveWithGuess(rhs, guess);
    if (solver.info() == Eigen::Success) return x;
    Eigen::SparseLU<SpMat> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success) return Eigen::VectorXd::Constant(rhs.size(), std::numeric_limits<double>::quiet_NaN());
    return lu.solve(rhs);
  }

  /// Assemble and solve the momentum equation of component a; returns max |u_new - u_prev|.
  double momentum(int a, double dt) {
    dcoef_[a].assign(u_[a].size(), 0.0);
    if (n_unknown_[a] == 0) return 0.0;  // the whole mesh's count: every rank returns here or none
    const int n = rows_of(a);
    trip_.clear();
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n), guess(n);
    const double mu = s_.gas.viscosity, alpha = s_.solver.relax_velocity;
    const double V = g_.volume();
    for_owned(a, [&](std::size_t f) {
      if (unknown_[a][f] < 0) return;
      const int row = local(a, unknown_[a][f]);
      const auto q = g_.face_ijk(a, f);
      const bool has_lo = q[a] > 0, has_hi = q[a] < g_.n(a);
      const double Vf = face_volume(a, f);
      const double half = (has_lo && has_hi) ? 1.0 : 0.5;  // boundary faces own half a cell
      const double eps_f = face_field(a, f, eps_);
      const double rho_f = face_rho(a, f);
      const double rho_eps_old = face_field(a, f, rho_eps_old_);
      double aP = rho_f * eps_f * Vf / dt, b = rho_eps_old * Vf / dt * u_old_[a][f], sum_nb = 0;
      // drag, implicit in u
      aP += face_share(a, f, beta_);
      b += face_share(a, f, beta_v_[a]);
      // gravity
      b += rho_f * eps_f * s_.gravity[a] * Vf;
      // pressure: -eps grad p integrated over the control volume
      double coef_p;
      {
        double p_lo, p_hi;
        if (has_lo && has_hi) {
          auto l = q; --l[a];
          p_lo = p_[g_.index(l[0], l[1], l[2])];
          p_hi = p_[g_.index(q[0], q[1], q[2])];
          coef_p = eps_f * Vf / g_.h(a);
        } else {  // the outlet: across half a cell
          const std::size_t c = inner_cell(a, f);
          p_lo = has_lo ? p_[c] : s_.outlet.pressure;
          p_hi = has_lo ? s_.outlet.pressure : p_[c];
          coef_p = eps_f * Vf / (0.5 * g_.h(a));
        }
        b += coef_p * (p_lo - p_hi);
      }
      // the transpose part of the viscous stress: mu grad(div u) for constant mu
      if (s_.solver.viscous_transpose && has_lo && has_hi) {
        auto l = q; --l[a];
        b += mu * (divergence(g_.index(q[0], q[1], q[2])) - divergence(g_.index(l[0], l[1], l[2]))) / g_.h(a) * Vf;
      }
      auto neighbour = [&](long g_face, double F_out, double Dc, bool exists) {
        // F_out: mass flux out of the control volume through this side; Dc: diffusion conductance
        aP += std::max(F_out, 0.0);
        if (!exists) return;  // zero gradient (outlet side): no diffusion, inflow ignored
        // upwind: outflow carries u_P (above), inflow the neighbour's value
        const double anb = Dc + std::max(-F_out, 0.0);
        aP += Dc;
        const std::size_t gf = static_cast<std::size_t>(g_face);
        const int col = unknown_[a][gf];
        if (col >= 0) { trip_.emplace_back(row, local(a, col), -anb); sum_nb += anb; }
        else b += anb * u_[a][gf];  // closed (0) or inlet value
      };
      // along a: the control volume's faces sit at the centres of the cells on either side
      {
        const double Aa = V / g_.h(a), Da = mu * Aa / g_.h(a);
        if (has_hi) {
          auto up = q; ++up[a];
          const std::size_t fu = g_.face(a, up[0], up[1], up[2]);
          const double c_open = g_.open(g_.index(q[0], q[1], q[2]));
          neighbour(static_cast<long>(fu), 0.5 * (flux_[a][f] + flux_[a][fu]), Da * c_open, true);
        } else {
          neighbour(-1, flux_[a][f], 0.0, false);
        }
        if (has_lo) {
          auto dn = q; --dn[a];
          const std::size_t fd = g_.face(a, dn[0], dn[1], dn[2]);
          auto l = q; --l[a];
          const double c_open = g_.open(g_.index(l[0], l[1], l[2]));
          neighbour(static_cast<long>(fd), -0.5 * (flux_[a][f] + flux_[a][fd]), Da * c_open, true);
        } else {
          neighbour(-1, -flux_[a][f], 0.0, false);
        }
      }
      // across a: neighbours shifted along b
      for (int bax = 0; bax < D; ++bax) {
        if (bax == a) continue;
        const double Db = half * mu * (V / g_.h(bax)) / g_.h(bax);
        for (int side = 0; side < 2; ++side) {
          // flux through the control volume's side along bax: the bax-faces of the cells
          // the control volume spans, on that side
          double F = 0;
          for (int cs = 0; cs < 2; ++cs) {
            auto cq = q;
            if (cs == 0) { if (!has_lo) continue; --cq[a]; }
            else if (!has_hi) continue;
            auto fq = cq;
            fq[bax] += side;
            F += 0.5 * flux_[bax][g_.face(bax, fq[0], fq[1], fq[2])];
          }
          const double F_out = side ? F : -F;
          auto nq = q;
          nq[bax] += side ? 1 : -1;
          if (nq[bax] < 0 || nq[bax] >= g_.n(bax)) {
            aP += 2.0 * Db;  // no-slip wall half a cell away
            continue;
          }
          neighbour(static_cast<long>(g_.face(a, nq[0], nq[1], nq[2])), F_out, Db, true);
        }
      }
      // under-relaxation
      const double aPr = aP / alpha;
      b += (aPr - aP) * u_[a][f];
      trip_.emplace_back(row, row, aPr);
      rhs[row] = b;
      guess[row] = u_[a][f];
      // SIMPLEC: the neighbours' corrections move with this face's
      const double den = std::max(aPr - sum_nb, 0.05 * aPr);
      dcoef_[a][f] = coef_p / den;
    });
    SpMat A(n, cols_of(a));
    A.setFromTriplets(trip_.begin(), trip_.end());
    Eigen::VectorXd x;
    if constexpr (split) x = split_bicgstab(a, A, rhs, guess, 1e-12, 1000);
    else x = solve_nonsymmetric(A, rhs, guess, 1e-12, 1000);
    double du = 0;
    for_owned(a, [&](std::size_t f) {
      if (unknown_[a][f] < 0) return;
      const int row = local(a, unknown_[a][f]);
      du = std::max(du, std::abs(x[row] - u_[a][f]));
      u_[a][f] = x[row];
    });
    if constexpr (split) halo({&u_[a]}, a, 1);  // the next component's divergence reads them
    return du;  // this rank's (advance() takes the max over ranks)
  }

  /// Solve the pressure correction (symmetric positive definite) and correct p, u and rho.
  void pressure_correction(double dt) {
    if constexpr (split) {
      std::vector<std::vector<double>*> d;
      for (int a = 0; a < D; ++a) d.push_back(&dcoef_[a]);
      halo_faces(d);  // a top row's upper y-faces are the rank above's
    }
    const int n = rows_of(D);
    trip_.clear();
    Eigen::VectorXd rhs(n);
    for_owned(-1, [&](std::size_t c) {
      if (cell_unknown_[c] < 0) return;
      const int row = local(D, cell_unknown_[c]);
      double diag = s_.gas.psi(T_[c]) * eps_[c] * g_.open(c) * g_.volume() / dt;
      const auto q = g_.ijk(c);
      for (int a = 0; a < D; ++a)
        for (int side = 0; side < 2; ++side) {
          auto fq = q;
          fq[a] += side;
          const std::size_t f = g_.face(a, fq[0], fq[1], fq[2]);
          const Role role = role_[a][f];
          if (role != Role::interior && role != Role::outlet) continue;
          const double k = face_rho(a, f) * face_field(a, f, eps_) * face_area_open(a, f) * dcoef_[a][f];
          diag += k;
          if (role == Role::interior) {
            auto o = q;
            o[a] += side ? 1 : -1;
            trip_.emplace_back(row, local(D, cell_unknown_[g_.index(o[0], o[1], o[2])]), -k);
          }
        }
      trip_.emplace_back(row, row, diag);
      rhs[row] = -cell_imbalance(c, dt);
    });
    SpMat A(n, cols_of(D));
    A.setFromTriplets(trip_.begin(), trip_.end());
    Eigen::VectorXd pc;
    if constexpr (split) {
      pc = split_cg(A, rhs, 1e-10, 5000);
    } else if (n <= direct_limit) {
      if (!ldlt_.ready) { ldlt_.solver.analyzePattern(A); ldlt_.ready = true; }
      ldlt_.solver.factorize(A);
      pc = ldlt_.solver.info() == Eigen::Success ? Eigen::VectorXd(ldlt_.solver.solve(rhs))
                                                 : Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
    } else {
      // The correction need not be exact each iteration: a residual of 1e-8 of the imbalance it
      // corrects leaves that much for the next SIMPLEC iteration, far below the mass tolerance.
      // Natural ordering: the mesh numbering is already banded, and AMD's reordering and its
      // permutations cost more than they save (measured 10x set-up, 1.7x iterations).
      Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper,
                               Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::NaturalOrdering<int>>> cg;
      cg.setTolerance(1e-8);
      cg.setMaxIterations(5000);
      cg.compute(A);
      pc = cg.solve(rhs);
    }
    const double ap = s_.solver.relax_pressure;
    for_owned(-1, [&](std::size_t c) {
      if (cell_unknown_[c] < 0) return;
      p_[c] += ap * pc[local(D, cell_unknown_[c])];
    });
    for (int a = 0; a < D; ++a)
      for_owned(a, [&](std::size_t f) {
        const Role role = role_[a][f];
        if (role != Role::interior && role != Role::outlet) return;
        const auto q = g_.face_ijk(a, f);
        double lo = 0, hi = 0;
        if (q[a] > 0) { auto l = q; --l[a]; lo = pc[local(D, cell_unknown_[g_.index(l[0], l[1], l[2])])]; }
        if (q[a] < g_.n(a)) hi = pc[local(D, cell_unknown_[g_.index(q[0], q[1], q[2])])];
        u_[a][f] += dcoef_[a][f] * (lo - hi);
      });
    for_owned(-1, [&](std::size_t c) { rho_[c] = s_.gas.rho(p_[c], T_[c]); });
    update_inlets(time_);
    if constexpr (split) {
      std::vector<HaloField> h{{&p_, -1, 2}, {&rho_, -1, 2}};  // one message: p, rho and u
      for (int a = 0; a < D; ++a) h.push_back({&u_[a], a, 1});
      halo(h);
    }
  }

  void balance(double dt, GasSolveReport& r) const {
    r.inlet_mass_flow = r.outlet_mass_flow = r.storage_rate = 0;
    for (int a = 0; a < D; ++a)
      for_owned(a, [&](std::size_t f) {
        const auto q = g_.face_ijk(a, f);
        const double sign = q[a] == 0 ? 1.0 : -1.0;  // into the mesh
        if (role_[a][f] == Role::inlet) r.inlet_mass_flow += sign * flux_[a][f];
        if (role_[a][f] == Role::outlet) r.outlet_mass_flow -= sign * flux_[a][f];
      });
    for_owned(-1, [&](std::size_t c) {
      if (!g_.masked(c)) r.storage_rate += (rho_[c] * eps_[c] - rho_eps_old_[c]) * g_.open(c) * g_.volume() / dt;
    });
    if constexpr (split) {
      std::vector<double> v{r.inlet_mass_flow, r.outlet_mass_flow, r.storage_rate};
      part_.sum_in_place(v);
      r.inlet_mass_flow = v[0]; r.outlet_mass_flow = v[1]; r.storage_rate = v[2];
    }
  }

  /// The gas energy equation, implicit Euler, upwind, on the converged flow:
  ///   d(rho eps c T)/dt + div(rho eps u c T) = div(eps k grad T) + sum G (T_p - T)
  /// Inflow brings c T_inlet, outflow takes c T, backflow at the outlet brings c T. The density follows the new temperature in the
  /// next step's flow iterations (so the mass of each step stays exactly balanced).
  void energy(double dt, GasSolveReport& r) {
    const double c = s_.gas.heat_capacity, k = s_.gas.conductivity, V = g_.volume();
    const int n = n_cells_open_;
    trip_.clear();
    Eigen::VectorXd rhs(n), guess(n);
    for (std::size_t cell = 0; cell < g_.size(); ++cell) {
      const int row = cell_unknown_[cell];
      if (row < 0) continue;
      const double Vc = g_.open(cell) * V;
      double aP = rho_[cell] * eps_[cell] * c * Vc / dt + hx_g_[cell];
      double b = rho_eps_old_[cell] * c * Vc / dt * T_[cell] + hx_gt_[cell];
      const auto q = g_.ijk(cell);
      const double Gw = wall_conductance(cell);
      aP += Gw;
      b += Gw * (Gw > 0 ? s_.wall_temperature : 0.0);
      for (int a = 0; a < D; ++a)
        for (int side = 0; side < 2; ++side) {
          auto fq = q;
          fq[a] += side;
          const std::size_t f = g_.face(a, fq[0], fq[1], fq[2]);
          const double F_out = side ? flux_[a][f] : -flux_[a][f];
          const Role role = role_[a][f];
          if (role == Role::closed) continue;
          // backflow through the outlet brings the cell's own temperature (zero gradient): its
          // term F_out c T_P enters with either sign, as the outlet's books count it; the row
          // stays diagonally dominant by the old storage rho eps_old c V / dt
          if (role == Role::outlet) { aP += F_out * c; continue; }
          aP += std::max(F_out, 0.0) * c;
          if (role == Role::inlet) { b += std::max(-F_out, 0.0) * c * s_.inlets[inlet_of_[a][f]].temperature; continue; }
          auto o = q;
          o[a] += side ? 1 : -1;
          const std::size_t nb = g_.index(o[0], o[1], o[2]);
          const double Dk = k * face_field(a, f, eps_) * face_area_open(a, f) / g_.h(a);
          const double anb = Dk + std::max(-F_out, 0.0) * c;
          aP += Dk;
          trip_.emplace_back(row, cell_unknown_[nb], -anb);
        }
      trip_.emplace_back(row, row, aP);
      rhs[row] = b;
      guess[row] = T_[cell];
    }
    SpMat A(n, n);
    A.setFromTriplets(trip_.begin(), trip_.end());
    const Eigen::VectorXd x = solve_nonsymmetric(A, rhs, guess, 1e-13, 2000);
    r.enthalpy_in = r.enthalpy_out = r.heat_to_particles = r.energy_storage_rate = r.heat_from_walls = 0;
    for (std::size_t cell = 0; cell < g_.size(); ++cell) {
      const int row = cell_unknown_[cell];
      if (row < 0) continue;
      const double Vc = g_.open(cell) * V;
      const double Gw = wall_conductance(cell);
      if (Gw > 0) r.heat_from_walls += Gw * (s_.wall_temperature - x[row]);
      r.energy_storage_rate += (rho_[cell] * eps_[cell] * x[row] - rho_eps_old_[cell] * T_[cell]) * c * Vc / dt;
      r.heat_to_particles += hx_g_[cell] * x[row] - hx_gt_[cell];
      T_[cell] = x[row];
      if (!(T_[cell] > 0.0) || !std::isfinite(T_[cell]))
        throw ConvergenceError("gas energy equation (cell " + std::to_string(cell) + " went to T = " +
                                   std::to_string(T_[cell]) + " K)",
                               0, 0.0, 0.0, time_);
    }
    for (int a = 0; a < D; ++a)
      for (std::size_t f = 0; f < u_[a].size(); ++f) {
        const auto q = g_.face_ijk(a, f);
        const double in_sign = q[a] == 0 ? 1.0 : -1.0;
        if (role_[a][f] == Role::inlet) r.enthalpy_in += in_sign * flux_[a][f] * c * s_.inlets[inlet_of_[a][f]].temperature;
        if (role_[a][f] == Role::outlet) r.enthalpy_out -= in_sign * flux_[a][f] * c * T_[inner_cell(a, f)];
      }
    // rho follows the new T in the next step's iterations, where continuity books the expansion
  }

  /// Fluid-wall conductance of cell c at its temperature now, W/K (0 with adiabatic walls).
  double wall_conductance(std::size_t c) const noexcept {
    return std::isnan(s_.wall_temperature) ? 0.0 : wall_conductance(c, s_.wall_temperature > T_[c]);
  }

  // cells up to which the pressure correction is factorised directly; above, conjugate gradients.
  // A 3-D mesh's factor fills in badly (a 20 x 40 x 20 mesh spent 87 % of its time factorising).
  static constexpr int direct_limit = D == 2 ? 40000 : 3000;

  grid_type g_;
  GasSettings s_;
  [[no_unique_address]] Part part_;
  int j0_ = 0, j1_ = 0;                 // this rank's cell rows along y (all without a split)
  std::array<Layout, D + 1> lay_;       // the split systems' numbering (empty without a split)
  std::vector<double> p_, rho_, T_, eps_, eps_old_, rho_eps_old_, beta_, hx_g_, hx_gt_;
  std::array<std::vector<double>, D> beta_v_, u_, u_old_, flux_, dcoef_;
  std::array<std::vector<Role>, D> role_;
  std::array<std::vector<int>, D> inlet_of_, unknown_;
  std::array<int, D> n_unknown_{};
  std::vector<int> cell_unknown_;
  int n_cells_open_ = 0;
  std::vector<Eigen::Triplet<double>> trip_;
  /// The pressure matrix's symbolic factorisation, kept between solves (its pattern is fixed);
  /// a copy of the solver (the last good state) analyses it afresh.
  struct Factorisation {
    Eigen::SimplicialLDLT<SpMat> solver;
    bool ready = false;
    Factorisation() = default;
    Factorisation(const Factorisation&) {}
    Factorisation& operator=(const Factorisation&) { ready = false; return *this; }
  };
  Factorisation ldlt_;
  double time_ = 0;
  bool started_ = false;
  GasSolveReport last_;
};

}  // namespace burden::fluid
