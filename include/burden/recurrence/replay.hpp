// SPDX-License-Identifier: MIT
// burden::recurrence: the replay, the solids' and the gas's enthalpy per cell carried on a
// recording's frames (recording.hpp) for as long as needed. SI units (m, s, kg, K, W, J).
//
// State: per node (solid cell x material) its mass M and temperature T; per gas cell its
// temperature and gas mass rho eps. One frame of the recording, of length dt_f, in 2 x `substeps`
// implicit steps of dt = dt_f / (2 substeps), the solids moved (1.) between the halves (Strang
// splitting):
//   1. the solids move: the burden is the recording's, node by node (the replay's flow is the
//      recorded one): each shift moves its recorded mass from node a to node b at a's
//      temperature; discharged mass leaves at its node's temperature, charged mass comes in at the
//      feed temperature. Where the replay's masses differ from the frame's recorded start (at a
//      seam: after the last frame, or from the solver's state), each material's surpluses go to
//      the nearest nodes that lack (seam(): mass and energy kept and booked).
//      Shares of the replay's own masses instead (S_ab / M_a times M_a,replay) would let the
//      masses drift to the product operator's stationary state, which a short recording leaves
//      far from the bed's: mass piled up in a few nodes (+7 % to +54 % in the small slot);
//   2. backward Euler over dt on the coupled network of nodes and gas cells:
//        node n:  (C_n/dt + sum G) T_n' - G_gs T_g' - sum_m G_nm T_m' = C_n/dt T_n + G_w T_w + G_env T_env
//        gas  c:  (m' c V/dt + sum_out F c + sum D + G) T_c' - sum_in F c T_up' - D T_nb' - G_gs T_n'
//                   = m c V/dt T_c + F_in c T_inlet + G_wall T_wall
//      with the recorded conductances (the node holds the recorded mass). The
//      environment terms (radiation) come from the policy's own mechanisms at the replay's
//      temperatures: each node's particles see their cell's particles (by the recorded counts)
//      and the gas, as the engine's neighbourhoods do, the secant conductance lagged by a step.
// The gas rows are upwind and the node rows symmetric: the matrix is an M-matrix whenever the gas
// mass in a cell does not fall faster than its net inflow can fill it, which the recorded flow
// satisfies to the gas solver's tolerance; a substep too long for the recorded imbalances is
// refused by name. Pair flows and the gas-solid exchange are antisymmetric and every face flux
// carries its upwind cell's enthalpy out of one cell into the other: the energy books close to
// round-off (Books::residual).
//
// Frames are played in order. At the end of the recording the next frame is frame 0 (Order::loop)
// or, as rCFD's recurrence statistics do (Order::recurrence), one of the `candidates` frames whose
// start masses are nearest (L2 over the nodes) the replay's own masses, chosen at random (seeded).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include "../core/error.hpp"
#include "../core/material.hpp"
#include "../heat/terms.hpp"
#include "../heat/transfer.hpp"
#include "recording.hpp"

namespace burden::recurrence {

enum class Order { loop, recurrence };

struct ReplaySettings {
  int substeps = 1;          ///< implicit steps per frame
  Order order = Order::loop;
  int candidates = 3;        ///< Order::recurrence: frames drawn among
  std::uint64_t seed = 1;

  void validate() const {
    require("replay.substeps", substeps, Range::closed(1, 1e6), "steps per frame");
    require("replay.candidates", candidates, Range::closed(1, 1e6), "frames");
  }
};

/// The replay's state: per node mass (kg) and temperature (K), per gas cell temperature (K) and
/// gas mass per volume rho eps (kg/m^3); the time (s).
struct State {
  std::vector<double> mass, T, gas_T, gas_mass;
  double time = 0;
};

/// Energy books from the replay's start, J (enthalpies c_p T from 0 K).
struct Books {
  double solid_start = 0, gas_start = 0, solid = 0, gas = 0;
  double gas_in = 0, gas_out = 0;   ///< carried by the inlets in, through the outlet out
  double gas_walls = 0, solid_walls = 0;  ///< from the walls into the gas, into the solids
  double environment = 0;           ///< net into the solids from environment terms (radiation)
  double discharged = 0, charged = 0;
  double discharged_mass = 0, discharged_mT = 0;  ///< kg, kg K (the discharged burden's temperature)
  double charged_mass = 0;          ///< kg
  double seam_mass = 0;             ///< kg moved to bring the burden to a frame's recorded start
  /// Stored now less stored at the start less what came in: 0 to round-off.
  double residual() const noexcept {
    return (solid + gas) - (solid_start + gas_start) -
           (gas_in - gas_out + gas_walls + solid_walls + environment - discharged + charged);
  }
  double supplied() const noexcept { return std::abs(gas_in) + std::abs(environment) + std::abs(charged); }
};

template <class Policy>
class Replay;

template <class... Ms>
class Replay<heat::Transfer<Ms...>> {
 public:
  using policy_type = heat::Transfer<Ms...>;
  static constexpr std::size_t size = sizeof...(Ms);

  /// Rates of the last substep by mechanism (heat::Rates, as the thermal engine's), W: `her` the
  /// sum of |Q| over the network's exchanges of that mechanism, `net` the heat into the solids.
  using Rates = heat::Rates<policy_type>;

  Replay(Recording rec, policy_type policy, State initial, ReplaySettings s = {})
      : rec_(std::move(rec)), h_(std::move(policy)), s_(s), x_(std::move(initial)), rng_(s.seed) {
    s_.validate();
    rec_.check();
    if (rec_.frames.empty()) throw ParameterError("recording", "parameter 'recording' holds no frame; allowed: one or more frames");
    // the recording must be of this policy's mechanisms, in this order
    const std::vector<std::string> mine(Rates::names.begin(), Rates::names.end());
    if (mine != rec_.mechanisms) {
      auto join = [](const std::vector<std::string>& v) {
        std::string t;
        for (const auto& x : v) t += (t.empty() ? "" : ", ") + x;
        return t;
      };
      throw ParameterError("recording", "parameter 'recording' was made with the heat mechanisms (" + join(rec_.mechanisms) +
                                            "); allowed: a recording of this replay's (" + join(mine) + ")");
    }
    const std::size_t nn = rec_.nodes();
    if (x_.mass.size() != nn || x_.T.size() != nn || x_.gas_T.size() != rec_.gas_cells ||
        x_.gas_mass.size() != rec_.gas_cells)
      throw ParameterError("replay state", "parameter 'replay state' does not fit the recording (" + std::to_string(nn) +
                                               " nodes, " + std::to_string(rec_.gas_cells) + " gas cells)");
    for (std::size_t n = 0; n < nn; ++n)
      if (x_.mass[n] > 0) require("replay state temperature", x_.T[n], Range::temperature(), "K");
    for (std::size_t k = 0; k < size; ++k) pair_slot_[k] = -1;
    for (std::size_t s2 = 0; s2 < rec_.pair_mechanisms.size(); ++s2)
      for (std::size_t k = 0; k < size; ++k)
        if (rec_.mechanisms[k] == rec_.pair_mechanisms[s2] && pair_slot_[k] < 0) pair_slot_[k] = static_cast<int>(s2);
    for (std::size_t k = 0; k < rec_.materials(); ++k) {
      Material m;
      m.name = rec_.material_names[k];
      m.heat_capacity = rec_.heat_capacity[k];
      m.emissivity = rec_.emissivity[k];
      mat_.push_back(m);
    }
    check_substeps();
    if (s_.order == Order::recurrence) next_ = recurrent();  // the recorded start nearest where the replay begins
    b_.solid_start = b_.solid = solid_enthalpy();
    b_.gas_start = b_.gas = gas_enthalpy();
  }

  const Recording& recording() const noexcept { return rec_; }
  const State& state() const noexcept { return x_; }
  const Books& books() const noexcept { return b_; }
  const Rates& rates() const noexcept { return rates_; }
  /// Heat by mechanism since the start, J (as rates()).
  const Rates& totals() const noexcept { return totals_; }
  double time() const noexcept { return x_.time; }
  std::size_t frame() const noexcept { return next_; }
  std::uint64_t frames_played() const noexcept { return played_; }

  /// Play one frame.
  /// Play one frame: heat over its first half on the burden where the frame found it, the shifts,
  /// heat over its second half where they left it (Strang splitting: second order in the frame
  /// length where shifting first is first order: 105 C against 95 C at 5 s frames in the small slot).
  void advance_frame() {
    const Frame& f = rec_.frames[next_];
    seam(f);
    const int n = 2 * s_.substeps;
    const double dt = f.duration / n;
    for (int k = 0; k < n; ++k) {
      if (k == s_.substeps) shift(f);
      thermal_step(f, dt, double(k + 1) / n);
      x_.time += dt;
    }
    ++played_;
    next_ = next_frame();
  }
  /// Play whole frames until the time reaches t (s); the time reached may pass t by less than a frame.
  void advance_to(double t) {
    while (x_.time < t - 1e-9 * std::max(1.0, std::abs(t))) advance_frame();
  }

  /// Mass-weighted mean temperature of the nodes whose cell centre satisfies `in(centre)`, K.
  template <class Pred>
  double mean_temperature(Pred&& in) const {
    double m = 0, mt = 0;
    const std::size_t nm = rec_.materials();
    for (std::size_t c = 0; c < rec_.solid_cells(); ++c) {
      if (!in(rec_.centre(c))) continue;
      for (std::size_t k = 0; k < nm; ++k) {
        const std::size_t n = c * nm + k;
        m += x_.mass[n];
        mt += x_.mass[n] * x_.T[n];
      }
    }
    return m > 0 ? mt / m : std::numeric_limits<double>::quiet_NaN();
  }
  /// Mass-weighted temperature of each solid cell (NaN where empty), K.
  std::vector<double> cell_temperature() const {
    const std::size_t nm = rec_.materials();
    std::vector<double> out(rec_.solid_cells(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t c = 0; c < rec_.solid_cells(); ++c) {
      double m = 0, mt = 0;
      for (std::size_t k = 0; k < nm; ++k) {
        m += x_.mass[c * nm + k];
        mt += x_.mass[c * nm + k] * x_.T[c * nm + k];
      }
      if (m > 0) out[c] = mt / m;
    }
    return out;
  }
  /// Solid mass per cell, kg.
  std::vector<double> cell_mass() const {
    const std::size_t nm = rec_.materials();
    std::vector<double> out(rec_.solid_cells(), 0.0);
    for (std::size_t c = 0; c < rec_.solid_cells(); ++c)
      for (std::size_t k = 0; k < nm; ++k) out[c] += x_.mass[c * nm + k];
    return out;
  }
  double solid_enthalpy() const {
    double H = 0;
    for (std::size_t n = 0; n < x_.mass.size(); ++n) H += x_.mass[n] * rec_.heat_capacity[n % rec_.materials()] * x_.T[n];
    return H;
  }
  double gas_enthalpy() const {
    double H = 0;
    for (std::size_t c = 0; c < rec_.gas_cells; ++c)
      H += x_.gas_mass[c] * rec_.gas_volume[c] * rec_.gas_heat_capacity * x_.gas_T[c];
    return H;
  }

 private:
  template <class M, class T>
  static constexpr bool is = std::is_same_v<heat::term_t<M>, T>;

  /// Refuse a substep over which a gas cell's recorded net inflow exceeds its storage (the rows
  /// would lose diagonal dominance, and the implicit step its bounds).
  void check_substeps() const {
    for (std::size_t k = 0; k < rec_.frames.size(); ++k) {
      const Frame& f = rec_.frames[k];
      std::vector<double> net(rec_.gas_cells, 0.0), out(rec_.gas_cells, 0.0);
      for (std::size_t j = 0; j < rec_.faces.size(); ++j) {
        const Face& fc = rec_.faces[j];
        const double F = f.flux[j];
        if (fc.kind == 0) {
          net[fc.hi] += F;
          net[fc.lo] -= F;
          out[F > 0 ? fc.lo : fc.hi] += std::abs(F);
        } else if (fc.kind == 1) {
          net[fc.lo] += F;
        } else {
          net[fc.lo] -= F;
          out[fc.lo] += std::abs(F);
        }
      }
      for (std::size_t c = 0; c < rec_.gas_cells; ++c) {
        if (rec_.gas_volume[c] <= 0) continue;
        const double store = std::min(f.gas_mass_start[c], f.gas_mass_end[c]) * rec_.gas_volume[c];
        const double excess = net[c] - 1e-6 * (out[c] + std::abs(net[c]));  // the gas solve's tolerance
        if (excess > 0 && store / excess < f.duration / (2.0 * s_.substeps)) {
          const int need = static_cast<int>(std::ceil(0.5 * f.duration * excess / store));
          throw ParameterError("replay.substeps",
                               "parameter 'replay.substeps' = " + std::to_string(s_.substeps) +
                                   " is out of range: frame " + std::to_string(k) + "'s gas cell " + std::to_string(c) +
                                   " takes in " + std::to_string(excess) + " kg/s more than it gives, more than its " +
                                   std::to_string(store) + " kg of gas over a step (half a frame / substeps); allowed: [" +
                                   std::to_string(need) + ", 1e6]");
        }
      }
    }
  }

  /// Bring the replay's masses to the frame's recorded start (a seam: the last frame's end, or
  /// the solver's state, against another frame's start). Per material, the nodes' surpluses go
  /// to the nearest nodes that lack (pairs taken by increasing distance between their cells:
  /// the burden moves as little as it can, with its enthalpy); a surplus left over is discharged
  /// at its temperature, a lack left over charged at the feed temperature. Mass and energy are
  /// kept, and booked; the seams' mass is reported (Books::seam_mass). Pooling the surpluses over
  /// the whole bed instead mixed 2-17 % of the burden across it per frame in the small slot.
  void seam(const Frame& f) {
    const std::size_t nn = rec_.nodes(), nm = rec_.materials();
    for (std::size_t k = 0; k < nm; ++k) {
      const double c = rec_.heat_capacity[k];
      std::vector<std::size_t> over, under;
      for (std::size_t n = k; n < nn; n += nm) {
        const double d = x_.mass[n] - f.mass_start[n];
        const double tol = 1e-12 * std::max(x_.mass[n], f.mass_start[n]);
        if (d > tol) over.push_back(n);
        else if (d < -tol) under.push_back(n);
      }
      if (over.empty() && under.empty()) continue;
      // what each lacking node receives: mass and mass T
      std::vector<double> got(under.size(), 0.0), got_mT(under.size(), 0.0), need(under.size());
      for (std::size_t u = 0; u < under.size(); ++u) need[u] = f.mass_start[under[u]] - x_.mass[under[u]];
      std::vector<double> left(over.size());
      for (std::size_t o = 0; o < over.size(); ++o) left[o] = x_.mass[over[o]] - f.mass_start[over[o]];
      if (!over.empty() && !under.empty()) {
        struct Pair {
          double d2;
          std::uint32_t o, u;
        };
        std::vector<Pair> pairs;
        pairs.reserve(over.size() * under.size());
        for (std::size_t o = 0; o < over.size(); ++o) {
          const Vec3 xo = rec_.centre(over[o] / nm);
          for (std::size_t u = 0; u < under.size(); ++u)
            pairs.push_back({norm2(rec_.centre(under[u] / nm) - xo), static_cast<std::uint32_t>(o),
                             static_cast<std::uint32_t>(u)});
        }
        std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
          return a.d2 != b.d2 ? a.d2 < b.d2 : a.o != b.o ? a.o < b.o : a.u < b.u;
        });
        for (const Pair& q : pairs) {
          const double m = std::min(left[q.o], need[q.u] - got[q.u]);
          if (!(m > 0)) continue;
          left[q.o] -= m;
          got[q.u] += m;
          got_mT[q.u] += m * x_.T[over[q.o]];
        }
      }
      for (std::size_t o = 0; o < over.size(); ++o) {
        const std::size_t n = over[o];
        b_.seam_mass += x_.mass[n] - f.mass_start[n] - left[o];
        if (left[o] > 0) {  // no node lacks it: discharged
          b_.discharged += left[o] * c * x_.T[n];
          b_.discharged_mass += left[o];
          b_.discharged_mT += left[o] * x_.T[n];
        }
        x_.mass[n] = f.mass_start[n];
      }
      for (std::size_t u = 0; u < under.size(); ++u) {
        const std::size_t n = under[u];
        const double mf = need[u] - got[u];  // none to be had: charged
        const double H = x_.mass[n] * x_.T[n] + got_mT[u] + mf * rec_.feed_temperature;
        x_.mass[n] = f.mass_start[n];
        x_.T[n] = H / x_.mass[n];
        if (mf > 0) {
          b_.charged += mf * c * rec_.feed_temperature;
          b_.charged_mass += mf;
        }
      }
    }
  }

  /// The frame's solid shifts, on the masses of its recorded start (the replay's burden is the
  /// recording's, node by node): each moves its recorded mass at its node's temperature.
  void shift(const Frame& f) {
    const std::size_t nn = rec_.nodes(), nm = rec_.materials();
    const std::uint32_t out = rec_.outside();
    std::vector<double> M(nn, 0.0), H(nn, 0.0);
    auto cp = [&](std::size_t n) { return rec_.heat_capacity[n % nm]; };
    for (const Shift& s : f.shifts) {
      if (s.from == out && s.to == out) continue;
      const double m = s.mass;
      const double T = s.from == out ? rec_.feed_temperature : x_.T[s.from];
      if (s.from == out) {
        b_.charged += m * cp(s.to) * T;
        b_.charged_mass += m;
      }
      if (s.to == out) {
        b_.discharged += m * cp(s.from) * T;
        b_.discharged_mass += m;
        b_.discharged_mT += m * T;
        continue;
      }
      M[s.to] += m;
      H[s.to] += m * cp(s.to) * T;
    }
    for (std::size_t n = 0; n < nn; ++n) {
      x_.mass[n] = M[n];
      if (M[n] > 0) x_.T[n] = H[n] / (M[n] * cp(n));
    }
  }

  void thermal_step(const Frame& f, double dt, double w) {
    const std::size_t nn = rec_.nodes(), nm = rec_.materials(), ng = rec_.gas_cells;
    const double cg = rec_.gas_heat_capacity;
    // unknowns: the nodes holding burden, then the solved gas cells
    row_.assign(nn + ng, -1);
    int rows = 0;
    for (std::size_t n = 0; n < nn; ++n)
      if (x_.mass[n] > 0) row_[n] = rows++;
    for (std::size_t c = 0; c < ng; ++c)
      if (rec_.gas_volume[c] > 0) row_[nn + c] = rows++;
    trip_.clear();
    diag_.assign(rows, 0.0);
    rhs_.assign(rows, 0.0);
    auto couple = [&](int a, int b, double G) {
      diag_[a] += G;
      diag_[b] += G;
      trip_.emplace_back(a, b, -G);
      trip_.emplace_back(b, a, -G);
    };
    std::array<std::vector<std::pair<double, double>>, size> env_terms;  // per env mechanism: (G, T) per node
    // nodes: storage, exchange with the gas, walls, environment
    for (std::size_t n = 0; n < nn; ++n) {
      const int r = row_[n];
      if (r < 0) continue;
      const double C = x_.mass[n] * rec_.heat_capacity[n % nm];
      diag_[r] += C / dt;
      rhs_[r] += C / dt * x_.T[n];
      const std::size_t cell = n / nm;
      const std::int32_t gc = rec_.gas_cell[cell];
      if (gc >= 0 && row_[nn + gc] >= 0 && f.exchange[n] > 0) couple(r, row_[nn + gc], f.exchange[n]);
    }
    for (const WallTerm& wt : f.walls) {
      const int r = row_[wt.node];
      if (r < 0) continue;
      const double G = wt.G;
      diag_[r] += G;
      rhs_[r] += G * wt.T;
    }
    for_each_mechanism([&]<std::size_t I>() {
      using M = typename policy_type::template at<I>;
      if constexpr (is<M, heat::term::environment>) {
        auto& terms = env_terms[I];
        terms.assign(nn, {0.0, 0.0});
        for (std::size_t n = 0; n < nn; ++n) {
          const int r = row_[n];
          if (r < 0 || !(f.count[n] > 0)) continue;
          const std::size_t cell = n / nm, k = n % nm;
          typename M::Neighbourhood nb{};
          for (std::size_t k2 = 0; k2 < nm; ++k2) {
            const std::size_t o = cell * nm + k2;
            if (x_.mass[o] <= 0) continue;
            const long cnt = std::lround(f.count[o]) - (o == n ? 1 : 0);
            for (long q = 0; q < cnt; ++q) M::neighbour(0.0, rec_.radius[k], rec_.radius[k2], x_.T[o], nb);
          }
          const std::int32_t g = rec_.near_gas[cell];
          const heat::GasView gv{x_.gas_T[g], f.eps[g]};
          const auto ex = h_.template get<M>().environment(nb, gv, mat_[k], rec_.radius[k], x_.T[n]);
          const double G = ex.G * f.count[n];  // each of the node's particles
          terms[n] = {G, ex.T};
          diag_[r] += G;
          rhs_[r] += G * ex.T;
        }
      }
    });
    // links between nodes
    const std::size_t np = rec_.pair_mechanisms.size();
    for (std::size_t l = 0; l < f.links.size(); ++l) {
      const int a = row_[f.links[l].a], b = row_[f.links[l].b];
      if (a < 0 || b < 0) continue;
      double G = 0;
      for (std::size_t s = 0; s < np; ++s) G += f.link_G[l * np + s];
      if (G > 0) couple(a, b, G);
    }
    // gas cells: storage, faces, walls
    std::vector<double> gas_mass_new(ng, 0.0);
    for (std::size_t c = 0; c < ng; ++c) {
      const int r = row_[nn + c];
      if (r < 0) continue;
      const double V = rec_.gas_volume[c];
      gas_mass_new[c] = f.gas_mass_start[c] + w * (f.gas_mass_end[c] - f.gas_mass_start[c]);
      diag_[r] += gas_mass_new[c] * cg * V / dt;
      rhs_[r] += x_.gas_mass[c] * cg * V / dt * x_.gas_T[c];
      if (!std::isnan(rec_.wall_temperature)) {
        const double Gw = rec_.wall_temperature > x_.gas_T[c] ? f.wall_heating[c] : f.wall_cooling[c];
        diag_[r] += Gw;
        rhs_[r] += Gw * rec_.wall_temperature;
      }
    }
    for (std::size_t j = 0; j < rec_.faces.size(); ++j) {
      const Face& fc = rec_.faces[j];
      const double F = f.flux[j];
      const int lo = row_[nn + fc.lo];
      if (fc.kind == 0) {
        const int hi = row_[nn + fc.hi];
        if (lo < 0 || hi < 0) continue;
        const int up = F > 0 ? lo : hi, down = F > 0 ? hi : lo;
        diag_[up] += std::abs(F) * cg;
        trip_.emplace_back(down, up, -std::abs(F) * cg);
        if (f.diffusion[j] > 0) couple(lo, hi, f.diffusion[j]);
      } else if (fc.kind == 1) {
        if (lo < 0) continue;
        if (F >= 0) rhs_[lo] += F * cg * rec_.inlet_temperature[fc.inlet];
        else diag_[lo] += -F * cg;
      } else {
        if (lo < 0) continue;
        diag_[lo] += F * cg;  // backflow (F < 0) brings the cell's own temperature back in
      }
    }
    for (int r = 0; r < rows; ++r) trip_.emplace_back(r, r, diag_[r]);
    Eigen::SparseMatrix<double> A(rows, rows);
    A.setFromTriplets(trip_.begin(), trip_.end());
    Eigen::Map<const Eigen::VectorXd> b(rhs_.data(), rows);
    lu_.analyzePattern(A);
    lu_.factorize(A);
    if (lu_.info() != Eigen::Success) throw ConvergenceError("recurrence replay (sparse LU)", 0, 0.0, 0.0, x_.time);
    const Eigen::VectorXd T = lu_.solve(b);
    // the books and rates, at the new temperatures
    Rates rt;
    auto Tn = [&](std::size_t n) { return T[row_[n]]; };
    auto Tg = [&](std::size_t c) { return T[row_[nn + c]]; };
    for_each_mechanism([&]<std::size_t I>() {
      using M = typename policy_type::template at<I>;
      if constexpr (is<M, heat::term::gas>) {
        for (std::size_t n = 0; n < nn; ++n) {
          const std::int32_t gc = rec_.gas_cell[n / nm];
          if (row_[n] < 0 || gc < 0 || row_[nn + gc] < 0 || !(f.exchange[n] > 0)) continue;
          const double q = f.exchange[n] * (Tg(gc) - Tn(n));
          rt.her[I] += std::abs(q);
          rt.net[I] += q;
        }
      } else if constexpr (is<M, heat::term::contact> || is<M, heat::term::near>) {
        const int s = pair_slot_[I];
        if (s >= 0)
          for (std::size_t l = 0; l < f.links.size(); ++l) {
            const std::uint32_t a = f.links[l].a, bb = f.links[l].b;
            if (row_[a] < 0 || row_[bb] < 0) continue;
            const double G = f.link_G[l * np + s];
            rt.her[I] += std::abs(G * (Tn(bb) - Tn(a)));
          }
      } else if constexpr (is<M, heat::term::environment>) {
        for (std::size_t n = 0; n < nn; ++n) {
          if (row_[n] < 0) continue;
          const double q = env_terms[I][n].first * (env_terms[I][n].second - Tn(n));
          rt.her[I] += std::abs(q);
          rt.net[I] += q;
        }
      } else if constexpr (is<M, heat::term::wall>) {
        for (const WallTerm& wt : f.walls)
          if (wt.mechanism == I && row_[wt.node] >= 0) {
            const double q = wt.G * (wt.T - Tn(wt.node));
            rt.her[I] += std::abs(q);
            rt.net[I] += q;
          }
      }
    });
    double env = 0, swall = 0, gwall = 0, gin = 0, gout = 0;
    for_each_mechanism([&]<std::size_t I>() {
      using M = typename policy_type::template at<I>;
      if constexpr (is<M, heat::term::environment>) env += rt.net[I];
      if constexpr (is<M, heat::term::wall>) swall += rt.net[I];
    });
    for (std::size_t c = 0; c < ng; ++c)
      if (row_[nn + c] >= 0 && !std::isnan(rec_.wall_temperature)) {
        const double Gw = rec_.wall_temperature > x_.gas_T[c] ? f.wall_heating[c] : f.wall_cooling[c];
        gwall += Gw * (rec_.wall_temperature - Tg(c));
      }
    for (std::size_t j = 0; j < rec_.faces.size(); ++j) {
      const Face& fc = rec_.faces[j];
      if (row_[nn + fc.lo] < 0) continue;
      const double F = f.flux[j];
      if (fc.kind == 1) (F >= 0 ? gin += F * cg * rec_.inlet_temperature[fc.inlet] : gout += -F * cg * Tg(fc.lo));
      if (fc.kind == 2) gout += F * cg * Tg(fc.lo);
    }
    for (std::size_t n = 0; n < nn; ++n)
      if (row_[n] >= 0) x_.T[n] = Tn(n);
    for (std::size_t c = 0; c < ng; ++c)
      if (row_[nn + c] >= 0) {
        x_.gas_T[c] = Tg(c);
        x_.gas_mass[c] = gas_mass_new[c];
      }
    b_.gas_in += gin * dt;
    b_.gas_out += gout * dt;
    b_.gas_walls += gwall * dt;
    b_.solid_walls += swall * dt;
    b_.environment += env * dt;
    b_.solid = solid_enthalpy();
    b_.gas = gas_enthalpy();
    rates_ = rt;
    for (std::size_t k = 0; k < size; ++k) {
      totals_.her[k] += rt.her[k] * dt;
      totals_.net[k] += rt.net[k] * dt;
    }
    for (std::size_t n = 0; n < nn; ++n)
      if (!std::isfinite(x_.T[n]) || (x_.mass[n] > 0 && !(x_.T[n] > 0)))
        throw NonFiniteError(played_, n, "recurrence replay node temperature", 0);
  }

  std::size_t next_frame() {
    const std::size_t F = rec_.frames.size();
    if (next_ + 1 < F) return next_ + 1;
    if (s_.order == Order::loop || F == 1) return 0;
    return recurrent();
  }
  /// Among the frames whose start is nearest the replay's masses, one at random.
  std::size_t recurrent() {
    const std::size_t F = rec_.frames.size();
    std::vector<std::pair<double, std::size_t>> d;
    for (std::size_t k = 0; k + 1 < F || (F == 1 && k == 0); ++k) {
      double e = 0;
      for (std::size_t n = 0; n < x_.mass.size(); ++n) {
        const double q = x_.mass[n] - rec_.frames[k].mass_start[n];
        e += q * q;
      }
      d.emplace_back(e, k);
    }
    std::sort(d.begin(), d.end());
    const std::size_t pick = std::min<std::size_t>(d.size(), static_cast<std::size_t>(s_.candidates));
    std::uniform_int_distribution<std::size_t> u(0, pick - 1);
    return d[u(rng_)].second;
  }

  template <class F>
  static constexpr void for_each_mechanism(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f.template operator()<I>(), ...); }(std::make_index_sequence<size>{});
  }

  Recording rec_;
  policy_type h_;
  ReplaySettings s_;
  State x_;
  std::vector<Material> mat_;
  std::array<int, size> pair_slot_{};
  Books b_;
  Rates rates_, totals_;
  std::size_t next_ = 0;
  std::uint64_t played_ = 0;
  std::mt19937_64 rng_;
  std::vector<int> row_;
  std::vector<double> diag_, rhs_;
  std::vector<Eigen::Triplet<double>> trip_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu_;
};

}  // namespace burden::recurrence
