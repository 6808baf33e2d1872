// SPDX-License-Identifier: MIT
// burden::recurrence: a recording of a statistically steady bed flow, the data a replay
// (replay.hpp) transports heat on. SI units (m, s, kg, K, W/K, J/(kg K)).
//
// Recurrence CFD in its transport form (Lichtenegger & Pirker, Chem. Eng. Sci. 143 (2016)
// 236-249; Pirker & Lichtenegger, Chem. Eng. Sci. 188 (2018) 65-83): a short full CFD-DEM run is
// turned into per-frame operators between cells, and the passive fields (here the solid's and the
// gas's enthalpy) are then carried along them for as long as needed.
//
// Nodes. The solids are lumped per (solid cell, material): node = cell * materials + material.
// The solid cells are the gas mesh's cells, optionally split `refine` times per axis, extended
// over the whole box (cells outside the gas mesh, such as screw troughs below it, carry solids but
// exchange no heat with the gas). Node `n_nodes()` stands for "outside": a shift from it is charged
// burden (at the feed temperature), a shift to it burden discharged.
//
// One frame, over [t0, t0 + duration):
//   - shifts: the solid mass that went from node a at the frame's start to node b at its end
//     (each particle's mass, by its cell at both ends), with the node masses at the start;
//   - the frame means of: each node's gas-particle conductance (the study's convection law,
//     sum of h A over its particles), particle count and the pair conductances between nodes by
//     contact and near mechanism (sums of the thermal engine's pairs across cells), the
//     particle-wall terms by node; the gas's face mass fluxes and diffusive conductances, the
//     cells' void fraction and fluid-wall conductances; the gas mass per cell (rho eps) at the
//     frame's start and end.
// What a recording assumes: the flow is statistically steady and does not depend on the
// temperatures (no thermal effect on the motion or the gas flow; sticking off); conductances are
// temperature-independent except radiation's, which the replay evaluates at its own temperatures
// from the recorded counts and emissivities. docs/model.md ("Recurrence") states where that fails.
//
// The file is a burden checkpoint container (io/checkpoint.hpp: magic, header and per-section
// CRC-32, atomic writes) of composition "burden recurrence recording", with the recording's own
// format version in its "recording" section: a corrupted or foreign file, a later format, or a
// recording of another scene (replay.hpp checks it against its mechanisms) is refused by name.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "../io/checkpoint.hpp"

namespace burden::recurrence {

/// The recording's own format version (the "recording" section).
inline constexpr std::uint32_t recording_format_version = 1;
inline constexpr const char* recording_composition = "burden recurrence recording";

/// A gas face of the energy transport (fluid::GasSolver::TransportFace's topology).
struct Face {
  std::uint32_t kind;  ///< 0 interior, 1 inlet, 2 outlet (32 bits: no padding bytes on disk)
  std::uint32_t lo, hi;
  std::int32_t inlet;
};

/// A solid mass shift of one frame: `mass` (kg) from node `from` at the start to node `to` at the
/// end (either may be the outside node).
struct Shift {
  std::uint32_t from, to;
  double mass;
};

/// A conducting link between two nodes a < b (its conductances by pair mechanism in Frame::link_G).
struct Link {
  std::uint32_t a, b;
};

/// A particle-wall term of a node: its frame-mean conductance (W/K) to a wall at temperature T.
struct WallTerm {
  std::uint32_t node;
  std::uint32_t mechanism;  ///< index of the wall mechanism in the heat policy
  double G, T;
};

struct Frame {
  double t0 = 0, duration = 0;  ///< s
  std::vector<double> mass_start;  ///< kg per node at the start
  std::vector<double> count;       ///< mean particle count per node
  std::vector<Shift> shifts;
  std::vector<double> exchange;    ///< W/K per node: gas-particle conductance, mean
  std::vector<Link> links;
  std::vector<double> link_G;      ///< W/K, pair_mechanisms per link, mean
  std::vector<WallTerm> walls;
  // the gas
  std::vector<double> flux;        ///< kg/s per face (Face order), mean
  std::vector<double> diffusion;   ///< W/K per face, mean
  std::vector<double> eps;         ///< void fraction per gas cell, mean
  std::vector<double> gas_mass_start, gas_mass_end;  ///< rho eps per gas cell, kg/m^3
  std::vector<double> wall_heating, wall_cooling;    ///< W/K per gas cell (fluid-wall), mean

  template <class Out>
  void save(Out& out) const {
    out.put(t0, duration, mass_start, count, shifts, exchange, links, link_G, walls, flux, diffusion, eps,
            gas_mass_start, gas_mass_end, wall_heating, wall_cooling);
  }
  template <class In>
  void load(In& in) {
    in.get(t0, duration, mass_start, count, shifts, exchange, links, link_G, walls, flux, diffusion, eps,
           gas_mass_start, gas_mass_end, wall_heating, wall_cooling);
  }
  /// Solid mass discharged (to the outside) and charged (from it) over the frame, kg.
  double discharged(std::uint32_t outside) const noexcept {
    double m = 0;
    for (const Shift& s : shifts) m += s.to == outside && s.from != outside ? s.mass : 0.0;
    return m;
  }
  double charged(std::uint32_t outside) const noexcept {
    double m = 0;
    for (const Shift& s : shifts) m += s.from == outside && s.to != outside ? s.mass : 0.0;
    return m;
  }
};

/// The layout every frame shares, and the frames.
struct Recording {
  // solid cells: a box grid of n[0] x n[1] x n[2] cells of size h from lo
  Vec3 lo{}, h{1, 1, 1};
  std::array<int, 3> n{1, 1, 1};
  int refine = 1;
  std::vector<std::int32_t> gas_cell;  ///< per solid cell: its gas cell, or -1 outside the mesh
  std::vector<std::int32_t> near_gas;  ///< per solid cell: the nearest gas cell (its environment)
  // materials
  std::vector<std::string> material_names;
  std::vector<double> heat_capacity;   ///< J/(kg K)
  std::vector<double> emissivity, radius;  ///< -, m (mean radius of the material's particles)
  double feed_temperature = 298.15;    ///< K, of charged burden
  // the gas
  std::size_t gas_cells = 0;
  std::vector<double> gas_volume;      ///< open volume per gas cell, m^3 (0: not solved)
  std::vector<Face> faces;
  std::vector<double> inlet_temperature;  ///< K per inlet
  double gas_heat_capacity = 1000;     ///< J/(kg K)
  double wall_temperature = std::numeric_limits<double>::quiet_NaN();  ///< K, gas walls (NaN adiabatic)
  // the heat policy: its mechanisms by name, the pair mechanisms in their order
  std::vector<std::string> mechanisms, pair_mechanisms;
  double frame_interval = 0;           ///< s
  std::vector<Frame> frames;

  std::size_t materials() const noexcept { return heat_capacity.size(); }
  std::size_t solid_cells() const noexcept { return static_cast<std::size_t>(n[0]) * n[1] * n[2]; }
  std::size_t nodes() const noexcept { return solid_cells() * materials(); }
  std::uint32_t outside() const noexcept { return static_cast<std::uint32_t>(nodes()); }
  double length() const noexcept {
    double t = 0.0;
    for (const Frame& f : frames) t += f.duration;
    return t;
  }
  /// Solid cell of a position (clamped into the grid).
  std::size_t cell_of(const Vec3& x) const noexcept {
    std::array<int, 3> q{};
    for (int a = 0; a < 3; ++a) {
      const int k = static_cast<int>(std::floor((x[a] - lo[a]) / h[a]));
      q[a] = std::clamp(k, 0, n[a] - 1);
    }
    return (static_cast<std::size_t>(q[2]) * n[1] + q[1]) * n[0] + q[0];
  }
  Vec3 centre(std::size_t cell) const noexcept {
    const std::size_t i = cell % n[0], j = (cell / n[0]) % n[1], k = cell / (std::size_t(n[0]) * n[1]);
    return {lo.x + (double(i) + 0.5) * h.x, lo.y + (double(j) + 0.5) * h.y, lo.z + (double(k) + 0.5) * h.z};
  }

  /// Bytes of one frame on disk (the first; frames differ a little by their shifts and links).
  std::size_t frame_bytes() const {
    if (frames.empty()) return 0;
    io::SectionOut out;
    frames.front().save(out);
    return out.bytes().size();
  }

  /// Write atomically to `path` (a checkpoint container, CRC-checked); returns its size in bytes.
  std::size_t save(const std::string& path) const {
    io::CheckpointWriter w(recording_composition);
    auto& m = w.section("recording");
    m.put(recording_format_version, lo, h, n, refine, gas_cell, near_gas, material_names, heat_capacity, emissivity,
          radius, feed_temperature, static_cast<std::uint64_t>(gas_cells), gas_volume, faces, inlet_temperature,
          gas_heat_capacity, wall_temperature, mechanisms, pair_mechanisms, frame_interval,
          static_cast<std::uint64_t>(frames.size()));
    for (std::size_t k = 0; k < frames.size(); ++k) frames[k].save(w.section("frame:" + std::to_string(k)));
    return w.write(path);
  }
  /// Read and check `path`: throws CheckpointError naming the file and what is wrong.
  static Recording load(const std::string& path) {
    const io::CheckpointReader r(path);
    if (r.composition() != recording_composition)
      throw CheckpointError(path, "header",
                                "not a recurrence recording: its composition is \"" + r.composition() + "\", not \"" +
                                    recording_composition + "\"");
    Recording rec;
    auto m = r.section("recording");
    const auto version = m.read<std::uint32_t>();
    if (version != recording_format_version)
      m.fail("recording format version " + std::to_string(version) + "; this build reads version " +
             std::to_string(recording_format_version) + ": record again with this build");
    std::uint64_t gc = 0, nf = 0;
    m.get(rec.lo, rec.h, rec.n, rec.refine, rec.gas_cell, rec.near_gas, rec.material_names, rec.heat_capacity,
          rec.emissivity, rec.radius, rec.feed_temperature, gc, rec.gas_volume, rec.faces, rec.inlet_temperature,
          rec.gas_heat_capacity, rec.wall_temperature, rec.mechanisms, rec.pair_mechanisms, rec.frame_interval, nf);
    m.finish();
    rec.gas_cells = gc;
    rec.frames.resize(nf);
    for (std::size_t k = 0; k < nf; ++k) {
      auto in = r.section("frame:" + std::to_string(k));
      rec.frames[k].load(in);
      in.finish();
    }
    rec.check(path);
    return rec;
  }

  /// Every array the size the layout says, every index in range: throws CheckpointError otherwise.
  void check(const std::string& path = "recording") const {
    auto fail = [&](const std::string& what) { throw CheckpointError(path, "recording", what); };
    const std::size_t nn = nodes(), nm = materials(), np = pair_mechanisms.size();
    if (nm == 0 || emissivity.size() != nm || radius.size() != nm || material_names.size() != nm)
      fail("materials: inconsistent counts");
    if (gas_cell.size() != solid_cells() || near_gas.size() != solid_cells()) fail("solid cells: inconsistent counts");
    if (gas_volume.size() != gas_cells) fail("gas cells: inconsistent counts");
    for (std::size_t c = 0; c < solid_cells(); ++c)
      if (gas_cell[c] >= static_cast<std::int32_t>(gas_cells) || near_gas[c] < 0 ||
          near_gas[c] >= static_cast<std::int32_t>(gas_cells))
        fail("solid cell " + std::to_string(c) + ": gas cell out of range");
    for (const Face& f : faces)
      if (f.lo >= gas_cells || f.hi >= gas_cells || f.kind > 2 ||
          (f.kind == 1 && (f.inlet < 0 || f.inlet >= static_cast<std::int32_t>(inlet_temperature.size()))))
        fail("a gas face out of range");
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const Frame& f = frames[k];
      const std::string at = "frame " + std::to_string(k) + ": ";
      if (!(f.duration > 0)) fail(at + "duration " + std::to_string(f.duration) + " s, allowed > 0");
      if (f.mass_start.size() != nn || f.count.size() != nn || f.exchange.size() != nn)
        fail(at + "node arrays of the wrong size");
      if (f.link_G.size() != f.links.size() * np) fail(at + "link conductances of the wrong size");
      if (f.flux.size() != faces.size() || f.diffusion.size() != faces.size()) fail(at + "face arrays of the wrong size");
      if (f.eps.size() != gas_cells || f.gas_mass_start.size() != gas_cells || f.gas_mass_end.size() != gas_cells ||
          f.wall_heating.size() != gas_cells || f.wall_cooling.size() != gas_cells)
        fail(at + "gas cell arrays of the wrong size");
      for (const Shift& s : f.shifts)
        if (s.from > nn || s.to > nn || !(s.mass >= 0)) fail(at + "a shift out of range");
      for (const Link& l : f.links)
        if (l.a >= nn || l.b >= nn) fail(at + "a link out of range");
      for (const WallTerm& w : f.walls)
        if (w.node >= nn) fail(at + "a wall term out of range");
    }
  }
};

}  // namespace burden::recurrence
