// SPDX-License-Identifier: MIT
// burden::recurrence: recording a running CFD-DEM study with heat into frames (recording.hpp).
// SI units (m, s, kg, K, W/K).
//
// Call sample(solver) after every step. The recorder reads what the step computed and touches
// nothing: the coupling's per-particle gas-particle conductances and the gas's energy transport
// after each gas exchange, the thermal engine's conducting pairs and wall terms after each
// thermal update, and the particles' cells at the frame's ends. A frame opens on the first gas
// exchange sampled and closes on the first exchange at least frame_interval after it, so that
// the gas's mass books of a frame balance (the mean face fluxes carry the change of rho eps
// between the frame's two ends).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/particles.hpp"
#include "recording.hpp"
#include "replay.hpp"

namespace burden::recurrence {

struct RecorderSettings {
  double frame_interval = 1.0;       ///< s, at least one gas step
  int refine = 1;                    ///< solid cells per gas cell and axis
  double feed_temperature = 298.15;  ///< K, of the burden charged

  void validate() const {
    require("recording.frame_interval", frame_interval, Range::positive(), "s");
    require("recording.refine", refine, Range::closed(1, 16), "solid cells per gas cell and axis");
    require("recording.feed_temperature", feed_temperature, Range::temperature(), "K");
  }
};

/// Records a solver S (a model with gas and a convection law) frame by frame.
template <class S>
class Recorder {
 public:
  using policy_type = typename S::thermal_type::policy_type;
  static constexpr std::size_t n_pair = S::thermal_type::pair_mechanisms;

  Recorder(const S& solver, RecorderSettings s) : s_(s) {
    s_.validate();
    const auto& gas = solver.coupling().gas();
    const auto& g = gas.grid();
    constexpr int D = std::remove_cvref_t<decltype(g)>::dim;
    const auto& box = solver.settings().box;
    Recording& r = rec_;
    r.refine = s_.refine;
    for (int a = 0; a < 3; ++a) {
      if (a < D) {
        const double hs = g.h(a) / s_.refine;
        const double glo = g.lo()[a];
        const int lo = static_cast<int>(std::floor((box.lo[a] - glo) / hs + 1e-9));
        const int hi = static_cast<int>(std::ceil((box.hi[a] - glo) / hs - 1e-9));
        r.lo[a] = glo + lo * hs;
        r.h[a] = hs;
        r.n[a] = std::max(hi - lo, 1);
      } else {  // a slab mesh's depth: one cell
        r.lo[a] = box.lo[a];
        r.h[a] = box.hi[a] - box.lo[a];
        r.n[a] = 1;
      }
    }
    const std::size_t nsc = r.solid_cells();
    r.gas_cell.assign(nsc, -1);
    r.near_gas.assign(nsc, 0);
    for (std::size_t c = 0; c < nsc; ++c) {
      const Vec3 x = r.centre(c);
      std::array<int, 3> q{0, 0, 0};
      bool inside = true;
      for (int a = 0; a < D; ++a) {
        const int k = static_cast<int>(std::floor((x[a] - g.lo()[a]) / g.h(a)));
        inside = inside && k >= 0 && k < g.n(a);
        q[a] = std::clamp(k, 0, g.n(a) - 1);
      }
      const auto gc = static_cast<std::int32_t>(g.index(q[0], q[1], q[2]));
      r.near_gas[c] = gc;
      if (inside && gas.solved(static_cast<std::size_t>(gc))) r.gas_cell[c] = gc;
    }
    const auto& mat = solver.materials();
    const auto& p = solver.particles();
    std::vector<double> rsum(mat.size(), 0.0), rn(mat.size(), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      rsum[p.material[i]] += p.radius[i];
      rn[p.material[i]] += 1;
    }
    for (std::size_t k = 0; k < mat.size(); ++k) {
      r.material_names.push_back(mat[k].name);
      r.heat_capacity.push_back(mat[k].heat_capacity);
      r.emissivity.push_back(mat[k].emissivity);
      r.radius.push_back(rn[k] > 0 ? rsum[k] / rn[k] : 0.0);
    }
    r.feed_temperature = s_.feed_temperature;
    r.gas_cells = g.size();
    r.gas_volume.assign(g.size(), 0.0);
    for (std::size_t c = 0; c < g.size(); ++c)
      if (gas.solved(c)) r.gas_volume[c] = g.open(c) * g.volume();
    for (const auto& f : gas.transport_faces())
      r.faces.push_back({static_cast<std::uint32_t>(f.kind), f.lo, f.hi, f.inlet});
    for (std::size_t k = 0; k < gas.inlet_count(); ++k) r.inlet_temperature.push_back(gas.settings().inlets[k].temperature);
    r.gas_heat_capacity = gas.settings().gas.heat_capacity;
    r.wall_temperature = gas.settings().wall_temperature;
    for (const std::string_view name : heat::Rates<policy_type>::names) r.mechanisms.emplace_back(name);
    for (std::size_t k = 0; k < n_pair; ++k) r.pair_mechanisms.push_back(r.mechanisms[S::thermal_type::pair_mechanism(k)]);
    r.frame_interval = s_.frame_interval;
    exchanges_ = solver.coupling().exchanges();
    updates_ = solver.thermal().updates();
  }

  /// After every step.
  void sample(const S& solver) {
    const bool exchanged = solver.coupling().exchanges() != exchanges_;
    const bool updated = solver.thermal().updates() != updates_;
    exchanges_ = solver.coupling().exchanges();
    updates_ = solver.thermal().updates();
    if (!open_) {
      if (exchanged) open(solver);
      return;
    }
    if (exchanged) sample_gas(solver);
    if (updated) sample_heat(solver);
    if (exchanged && solver.time() - frame_.t0 >= s_.frame_interval * (1 - 1e-9)) {
      close(solver);
      open(solver);
    }
  }

  const Recording& recording() const noexcept { return rec_; }
  /// The frames closed so far (an open frame is dropped).
  Recording take() { return std::move(rec_); }
  const RecorderSettings& settings() const noexcept { return s_; }

 private:
  std::uint32_t node_of(const Vec3& x, std::uint32_t material) const noexcept {
    return static_cast<std::uint32_t>(rec_.cell_of(x) * rec_.materials() + material);
  }

  void open(const S& solver) {
    const auto& p = solver.particles();
    const auto& gas = solver.coupling().gas();
    const std::size_t nn = rec_.nodes(), nf = rec_.faces.size(), ng = rec_.gas_cells;
    frame_ = Frame{};
    frame_.t0 = solver.time();
    frame_.mass_start.assign(nn, 0.0);
    frame_.count.assign(nn, 0.0);
    frame_.exchange.assign(nn, 0.0);
    frame_.flux.assign(nf, 0.0);
    frame_.diffusion.assign(nf, 0.0);
    frame_.eps.assign(ng, 0.0);
    frame_.wall_heating.assign(ng, 0.0);
    frame_.wall_cooling.assign(ng, 0.0);
    frame_.gas_mass_start.resize(ng);
    for (std::size_t c = 0; c < ng; ++c) frame_.gas_mass_start[c] = gas.density()[c] * gas.void_fraction()[c];
    start_node_.clear();
    start_node_.reserve(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::uint32_t n = node_of(p.x[i], p.material[i]);
      frame_.mass_start[n] += p.mass[i];
      start_node_.emplace(p.id[i], Start{n, p.mass[i]});
    }
    link_index_.clear();
    wall_index_.clear();
    gas_samples_ = heat_samples_ = 0;
    open_ = true;
  }

  void sample_gas(const S& solver) {
    const auto& p = solver.particles();
    const auto& gas = solver.coupling().gas();
    const auto& G = solver.coupling().particle_heat_conductance();
    for (std::size_t i = 0; i < p.size() && i < G.size(); ++i) frame_.exchange[node_of(p.x[i], p.material[i])] += G[i];
    const auto faces = gas.transport_faces();
    for (std::size_t k = 0; k < faces.size() && k < frame_.flux.size(); ++k) {
      frame_.flux[k] += faces[k].flux;
      frame_.diffusion[k] += faces[k].diffusion;
    }
    for (std::size_t c = 0; c < rec_.gas_cells; ++c) {
      frame_.eps[c] += gas.void_fraction()[c];
      frame_.wall_heating[c] += gas.wall_conductance(c, true);
      frame_.wall_cooling[c] += gas.wall_conductance(c, false);
    }
    ++gas_samples_;
  }

  void sample_heat(const S& solver) {
    const auto& p = solver.particles();
    const auto& th = solver.thermal();
    for (std::size_t i = 0; i < p.size(); ++i) frame_.count[node_of(p.x[i], p.material[i])] += 1.0;
    for (std::size_t k = 0; k < th.pair_count(); ++k) {
      const std::uint32_t i = th.pair_i(k), j = th.pair_j(k);
      std::uint32_t a = node_of(p.x[i], p.material[i]), b = node_of(p.x[j], p.material[j]);
      if (a == b) continue;  // one node, one temperature: no flow between
      if (a > b) std::swap(a, b);
      const std::uint64_t key = (std::uint64_t(a) << 32) | b;
      auto [it, fresh] = link_index_.try_emplace(key, static_cast<std::uint32_t>(frame_.links.size()));
      if (fresh) {
        frame_.links.push_back({a, b});
        frame_.link_G.resize(frame_.link_G.size() + n_pair, 0.0);
      }
      const double* g = th.pair_conductances(k);
      for (std::size_t s = 0; s < n_pair; ++s) frame_.link_G[it->second * n_pair + s] += g[s];
    }
    th.for_each_wall_term([&](std::size_t i, std::size_t mech, double G, double T) {
      const std::uint32_t n = node_of(p.x[i], p.material[i]);
      const std::uint64_t key = (std::uint64_t(n) << 32) ^ (std::uint64_t(mech) << 24) ^
                                static_cast<std::uint64_t>(std::llround(T * 1e3) & 0xffffff);
      auto [it, fresh] = wall_index_.try_emplace(key, static_cast<std::uint32_t>(frame_.walls.size()));
      if (fresh) frame_.walls.push_back({n, static_cast<std::uint32_t>(mech), 0.0, T});
      frame_.walls[it->second].G += G;
    });
    ++heat_samples_;
  }

  void close(const S& solver) {
    const auto& p = solver.particles();
    const auto& gas = solver.coupling().gas();
    Frame& f = frame_;
    f.duration = solver.time() - f.t0;
    const double ig = gas_samples_ ? 1.0 / double(gas_samples_) : 0.0, ih = heat_samples_ ? 1.0 / double(heat_samples_) : 0.0;
    for (double& v : f.exchange) v *= ig;
    for (double& v : f.flux) v *= ig;
    for (double& v : f.diffusion) v *= ig;
    for (double& v : f.eps) v *= ig;
    for (double& v : f.wall_heating) v *= ig;
    for (double& v : f.wall_cooling) v *= ig;
    for (double& v : f.count) v *= ih;
    for (double& v : f.link_G) v *= ih;
    for (WallTerm& w : f.walls) w.G *= ih;
    f.gas_mass_end.resize(rec_.gas_cells);
    for (std::size_t c = 0; c < rec_.gas_cells; ++c) f.gas_mass_end[c] = gas.density()[c] * gas.void_fraction()[c];
    // the shifts: each particle from its node at the start to its node now; the others left, or came
    const std::uint32_t out = rec_.outside();
    std::unordered_map<std::uint64_t, double> moved;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::uint32_t to = node_of(p.x[i], p.material[i]);
      const auto it = start_node_.find(p.id[i]);
      std::uint32_t from = out;
      if (it != start_node_.end()) {
        from = it->second.node;
        start_node_.erase(it);
      }
      moved[(std::uint64_t(from) << 32) | to] += p.mass[i];
    }
    // the particles still listed left during the frame (discharged)
    for (const auto& [id, st] : start_node_) moved[(std::uint64_t(st.node) << 32) | out] += st.mass;
    f.shifts.reserve(moved.size());
    for (const auto& [key, m] : moved)
      f.shifts.push_back({static_cast<std::uint32_t>(key >> 32), static_cast<std::uint32_t>(key & 0xffffffffu), m});
    std::sort(f.shifts.begin(), f.shifts.end(),
              [](const Shift& a, const Shift& b) { return a.from != b.from ? a.from < b.from : a.to < b.to; });
    // links in node order, so that a recording does not depend on the pairs' order
    std::vector<std::size_t> order(f.links.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return f.links[a].a != f.links[b].a ? f.links[a].a < f.links[b].a : f.links[a].b < f.links[b].b;
    });
    std::vector<Link> links(order.size());
    std::vector<double> lg(order.size() * n_pair);
    for (std::size_t k = 0; k < order.size(); ++k) {
      links[k] = f.links[order[k]];
      for (std::size_t s = 0; s < n_pair; ++s) lg[k * n_pair + s] = f.link_G[order[k] * n_pair + s];
    }
    f.links = std::move(links);
    f.link_G = std::move(lg);
    std::sort(f.walls.begin(), f.walls.end(), [](const WallTerm& a, const WallTerm& b) {
      return a.node != b.node ? a.node < b.node : a.mechanism != b.mechanism ? a.mechanism < b.mechanism : a.T < b.T;
    });
    rec_.frames.push_back(std::move(f));
    open_ = false;
  }

  RecorderSettings s_;
  Recording rec_;
  Frame frame_;
  bool open_ = false;
  std::uint64_t exchanges_ = 0, updates_ = 0;
  std::size_t gas_samples_ = 0, heat_samples_ = 0;
  struct Start {
    std::uint32_t node;
    double mass;
  };
  std::unordered_map<std::uint64_t, Start> start_node_;  // by particle id
  std::unordered_map<std::uint64_t, std::uint32_t> link_index_, wall_index_;
};

/// The replay's state from a solver's particles and gas now: node masses and mass-weighted
/// temperatures, the gas's temperatures and rho eps.
template <class S>
State state_of(const Recording& rec, const S& solver) {
  State x;
  const std::size_t nn = rec.nodes(), nm = rec.materials();
  x.mass.assign(nn, 0.0);
  x.T.assign(nn, rec.feed_temperature);
  std::vector<double> mt(nn, 0.0);
  const auto& p = solver.particles();
  const auto& T = p.template get<field::Temperature>();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t n = rec.cell_of(p.x[i]) * nm + p.material[i];
    x.mass[n] += p.mass[i];
    mt[n] += p.mass[i] * T[i];
  }
  for (std::size_t n = 0; n < nn; ++n)
    if (x.mass[n] > 0) x.T[n] = mt[n] / x.mass[n];
  const auto& gas = solver.coupling().gas();
  x.gas_T = gas.temperature();
  x.gas_mass.resize(rec.gas_cells);
  for (std::size_t c = 0; c < rec.gas_cells; ++c) x.gas_mass[c] = gas.density()[c] * gas.void_fraction()[c];
  x.time = solver.time();
  return x;
}

}  // namespace burden::recurrence
