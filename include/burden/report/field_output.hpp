// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::analysis: figures and ParaView files of a SlabField and its FlowZones: velocity (speed
// colour and arrows), solid fraction and temperature maps, the zone map with its legend (PNG,
// report/field_map.hpp), and all fields as one ImageData file (.vti, io/vtk_grid.hpp). SI units
// (m, m/s, K).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "field_map.hpp"
#include "../io/vtk_grid.hpp"
#include "../analysis/fields.hpp"
#include "../analysis/zones.hpp"

namespace burden::analysis {

/// The map geometry of a field: its cells over its x-y extent.
inline io::FieldGrid field_grid(const SlabField& f) {
  return {f.nx(), f.ny(), f.lo().x, f.hi().x, f.lo().y, f.hi().y};
}

/// The legend of a zone map, indexed by Zone: slow to fast from dark blue to red (a diverging
/// scale, readable with the common colour-vision deficiencies), empty cells white.
inline std::vector<io::Category> zone_categories() {
  return {{zone_name(Zone::empty), {255, 255, 255}},
          {zone_name(Zone::stagnant), {49, 54, 149}},
          {zone_name(Zone::quasi_stagnant), {145, 191, 219}},
          {zone_name(Zone::plug), {254, 224, 144}},
          {zone_name(Zone::funnel), {215, 48, 39}}};
}

namespace detail {
inline io::FieldMapStyle with_label(io::FieldMapStyle st, const char* label) {
  if (st.label.empty()) st.label = label;
  return st;
}
}  // namespace detail

/// In-plane speed as colour, the mean velocity as arrows (label default "speed (m/s)").
inline io::Image render_velocity_map(const SlabField& f, const io::FieldMapStyle& st = {},
                                     const io::QuiverStyle& q = {}) {
  const std::vector<double> s = f.speeds();
  const std::vector<Vec3> v = f.velocities();
  return io::render_quiver_map(field_grid(f), s, v, detail::with_label(st, "speed (m/s)"), q);
}
inline void write_velocity_map(const std::string& path, const SlabField& f, const io::FieldMapStyle& st = {},
                               const io::QuiverStyle& q = {}) {
  io::write_png(path, render_velocity_map(f, st, q));
}

/// Solid fraction (label default "solid fraction", range default from 0 to the largest value).
inline io::Image render_solid_fraction_map(const SlabField& f, const io::FieldMapStyle& st = {}) {
  io::FieldMapStyle s = detail::with_label(st, "solid fraction");
  if (!s.vmin) s.vmin = 0.0;
  const std::vector<double> phi = f.solid_fractions();
  return io::render_field_map(field_grid(f), phi, s);
}
inline void write_solid_fraction_map(const std::string& path, const SlabField& f, const io::FieldMapStyle& st = {}) {
  io::write_png(path, render_solid_fraction_map(f, st));
}

/// Mean temperature (label default "T (K)"); empty cells, or a field without temperature, in the
/// no-data colour.
inline io::Image render_temperature_map(const SlabField& f, const io::FieldMapStyle& st = {}) {
  const std::vector<double> t = f.temperatures();
  return io::render_field_map(field_grid(f), t, detail::with_label(st, "T (K)"));
}
inline void write_temperature_map(const std::string& path, const SlabField& f, const io::FieldMapStyle& st = {}) {
  io::write_png(path, render_temperature_map(f, st));
}

/// The zone map with its legend (title default "flow zone"). Throws std::invalid_argument when
/// the zones are not of f's grid.
inline io::Image render_zone_map(const SlabField& f, const FlowZones& z, const io::FieldMapStyle& st = {}) {
  if (z.nx() != f.nx() || z.ny() != f.ny())
    throw std::invalid_argument("burden::analysis::render_zone_map: zones of a " + std::to_string(z.nx()) + " x " +
                                std::to_string(z.ny()) + " grid for a field of " + std::to_string(f.nx()) + " x " +
                                std::to_string(f.ny()));
  const std::vector<io::Category> cats = zone_categories();
  return io::render_category_map(field_grid(f), z.map(), cats, detail::with_label(st, "flow zone"));
}
inline void write_zone_map(const std::string& path, const SlabField& f, const FlowZones& z,
                           const io::FieldMapStyle& st = {}) {
  io::write_png(path, render_zone_map(f, z, st));
}

/// All fields as cell data of one ImageData file over the slab (nx x ny x 1 cells): velocity
/// (3 components, m/s), speed (in-plane), solid_fraction, temperature (K, where the field has
/// one), mean_count, mass (kg) and, given zones, zone (Int32, Zone's values). Empty cells: NaN.
inline void write_field_vti(const std::string& path, const SlabField& f, const FlowZones* zones = nullptr) {
  std::vector<io::VtkGridArray> cd;
  std::vector<double> v3;
  v3.reserve(3 * f.size());
  for (const Vec3& u : f.velocities()) v3.insert(v3.end(), {u.x, u.y, u.z});
  cd.push_back({"velocity", 3, std::move(v3)});
  cd.push_back({"speed", 1, f.speeds()});
  cd.push_back({"solid_fraction", 1, f.solid_fractions()});
  if (f.has_temperature()) cd.push_back({"temperature", 1, f.temperatures()});
  cd.push_back({"mean_count", 1, f.mean_counts()});
  std::vector<double> m(f.size());
  for (std::size_t c = 0; c < f.size(); ++c) m[c] = f.mass(c);
  cd.push_back({"mass", 1, std::move(m)});
  if (zones) {
    if (zones->size() != f.size())
      throw std::invalid_argument("burden::analysis::write_field_vti: zones of " + std::to_string(zones->size()) +
                                  " cells for a field of " + std::to_string(f.size()));
    cd.push_back({"zone", 1, std::vector<std::int32_t>(zones->map().begin(), zones->map().end())});
  }
  io::write_image_data_vti(path, {f.nx(), f.ny(), 1}, f.lo(), {f.dx(), f.dy(), f.depth()}, cd);
}

}  // namespace burden::analysis
