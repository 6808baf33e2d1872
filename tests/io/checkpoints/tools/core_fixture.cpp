// SPDX-License-Identifier: MIT
// Writes the library-level checkpoint fixtures of one build: the tiny slot of tests/io
// (hot: gas + every heat mechanism; cold: DEM only), and the same runs some steps further as
// reference values (CSV) for the test that restarts the fixture in a later build.
#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>
#include <cstdio>
#include <fstream>
#include <string>
using namespace burden;
struct HotSlot {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::CollisionalConduction,
                              heat::ParticleFluidParticle, heat::Radiation>;
};
struct ColdSlot {
  using contact = contact::ThesisLaw;
};
scenes::SlotStudySettings tiny_settings(std::size_t ore, std::size_t coal) {
  scenes::SlotStudySettings ss;
  auto& g = ss.geometry;
  g.width = 0.6; g.height = 0.6; g.depth = 0.2; g.screw_length = 0.18; g.opening_width = 0.2;
  g.trough_depth = 0.06; g.headroom = 0.6; g.wall_material = 2;
  ss.species = {{ore, 0.05, 0}, {coal, 0.04, 1}};
  ss.dt = 7.5e-5; ss.discharge_rate = 40.0; ss.seed = 3; ss.threads = 1;
  ss.mesh_cells_x = 4; ss.mesh_cells_y = 4;
  ss.inlets.height = 0.15; ss.inlets.width = 0.15; ss.inlets.velocity = 3.0;
  ss.inlets.temperature = 1273.15; ss.inlets.start_time = 0.0;
  ss.coupling_interval = 20; ss.heat.interval = 5;
  return ss;
}
MaterialTable tiny_materials() {
  Material ore = scenes::thesis_ore(), coal = scenes::thesis_coal();
  Material wall = ore; wall.name = "wall";
  MaterialTable m; m.add(ore); m.add(coal); m.add(wall);
  return m;
}
template <class S> void discharge(S& s, std::uint64_t n) {
  for (std::uint64_t k = 0; k < n; ++k) s.discharge_step([](std::uint64_t, const scenes::Removed&) {});
}
// id, x, y, z, vx, vy (and T) of every particle, then the scalars: the reference a later build compares with
template <class S> void reference(const S& s, const std::string& path) {
  std::ofstream f(path);
  const auto& sv = s.solver();
  char b[512];
  std::snprintf(b, sizeof b, "step,%llu\ntime,%.17g\nparticles,%zu\ndischarged_count,%zu\ndischarged_mass,%.17g\n",
                (unsigned long long)sv.step_count(), sv.time(), sv.size(), (std::size_t)s.screws().discharged_count(),
                s.screws().discharged_mass());
  f << b;
  if constexpr (S::has_gas) {
    std::snprintf(b, sizeof b, "gas_T0,%.17g\ngas_p0,%.17g\n", sv.gas().temperature()[0], sv.gas().pressure()[0]);
    f << b;
  }
  f << "id,x,y,z,vx,vy" << (S::has_heat ? ",T" : "") << "\n";
  const auto& p = sv.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::snprintf(b, sizeof b, "%llu,%.17g,%.17g,%.17g,%.17g,%.17g", (unsigned long long)p.id[i], p.x[i].x, p.x[i].y,
                  p.x[i].z, p.v[i].x, p.v[i].y);
    f << b;
    if constexpr (S::has_heat) {
      std::snprintf(b, sizeof b, ",%.17g", p.template get<field::Temperature>()[i]);
      f << b;
    }
    f << "\n";
  }
}
int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : ".";
  {
    scenes::CentralBand band;
    band.width = 0.25;
    scenes::SlotStudy<HotSlot, scenes::CentralBand> a(tiny_settings(60, 50), tiny_materials(), band);
    a.pour();
    discharge(a, 2017);  // not a multiple of the coupling or heat interval
    io::save_checkpoint(out + "/hot_slot.ckpt", a);
    reference(a, out + "/hot_slot_at_checkpoint.csv");
    discharge(a, 1000);
    reference(a, out + "/hot_slot_after_1000.csv");
  }
  {
    scenes::SlotStudy<ColdSlot> a(tiny_settings(60, 50), tiny_materials());
    a.pour();
    discharge(a, 1500);
    io::save_checkpoint(out + "/cold_slot.ckpt", a);
    reference(a, out + "/cold_slot_at_checkpoint.csv");
    discharge(a, 1000);
    reference(a, out + "/cold_slot_after_1000.csv");
  }
  return 0;
}
