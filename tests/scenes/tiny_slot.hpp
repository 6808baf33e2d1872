// SPDX-License-Identifier: MIT
// The tiny slot study of the tests (io/test_checkpoint.cpp, parallel/mpi_slot.cpp): a 0.6 m x
// 0.6 m slot of 5 cm ore and 4 cm coal, the hot gas on from the start, a fast discharge, so that
// a few thousand steps see the screws take spheres and the charger put them back.
#pragma once
#include <burden/burden.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

namespace burden::test {

struct HotSlot {  // examples/heat_study.hpp's model: everything on
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::CollisionalConduction,
                              heat::ParticleFluidParticle, heat::Radiation>;
};
struct ColdSlot {
  using contact = contact::ThesisLaw;
};
/// The tiny slot's settings, with `ore` and `coal` spheres.
inline scenes::SlotStudySettings tiny_settings(std::size_t ore, std::size_t coal) {
  scenes::SlotStudySettings ss;
  auto& g = ss.geometry;
  g.width = 0.6;
  g.height = 0.6;
  g.depth = 0.2;
  g.screw_length = 0.18;
  g.opening_width = 0.2;
  g.trough_depth = 0.06;
  g.headroom = 0.6;
  g.wall_material = 2;
  ss.species = {{ore, 0.05, 0}, {coal, 0.04, 1}};
  ss.dt = 7.5e-5;
  ss.discharge_rate = 40.0;
  ss.seed = 3;
  ss.threads = 1;
  ss.mesh_cells_x = 4;
  ss.mesh_cells_y = 4;
  ss.inlets.height = 0.15;
  ss.inlets.width = 0.15;
  ss.inlets.velocity = 3.0;
  ss.inlets.temperature = 1273.15;
  ss.inlets.start_time = 0.0;
  ss.coupling_interval = 20;
  ss.heat.interval = 5;
  return ss;
}

/// Ore, coal and the wall (ore's properties).
inline MaterialTable tiny_materials() {
  Material ore = scenes::thesis_ore(), coal = scenes::thesis_coal();
  Material wall = ore;
  wall.name = "wall";
  MaterialTable m;
  m.add(ore);
  m.add(coal);
  m.add(wall);
  return m;
}

}  // namespace burden::test
