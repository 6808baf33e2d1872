// SPDX-License-Identifier: MIT
// The gas bed of the parallel tests (exchange.cpp over SerialComm, mpi_bed.cpp over MPI): layers
// of 8 x 4 spheres of radius 4-5 mm falling into a slot 8 cm wide (walls at x = 0 and 8 cm, a
// floor, z periodic over 4 cm), gas blown in through the floor at 1.5 m/s (below the minimum
// fluidisation speed of these spheres, some 4 m/s: the bed settles, the drag holds a good part
// of its weight) and out at the top, on a 2-D mesh of 1 cm cells averaged over z.
#pragma once
#include <burden/burden.hpp>

#include <vector>

namespace burden::test {

struct GasDem {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
};

/// The same with heat: convection from the gas, static contact conduction and radiation (the
/// coupling's heat exchange summed over ranks, the thermal solve across them).
struct GasHeatDem : GasDem {
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::Radiation>;
};

struct GasBed {
  using solver_type = Solver<GasDem>;
  using coupling_type = solver_type::coupling_type;
  MaterialTable mt;
  Walls walls;
  Settings s;
  fluid::GasSettings gs;
  fluid::CouplingSettings cs;
  std::vector<ParticleSpec> specs;

  explicit GasBed(int layers = 12) {
    Material m;
    m.youngs_modulus = 1e6;
    m.friction = 0.4;
    m.rolling_friction = 1e-4;
    mt.add(m);
    const double w = 0.08, depth = 0.04, h = 0.02 * layers + 0.05;
    walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    walls.add(PlaneWall{{0, 0, 0}, {1, 0, 0}, 0});
    walls.add(PlaneWall{{w, 0, 0}, {-1, 0, 0}, 0});
    s.box.lo = {0, 0, 0};
    s.box.hi = {w, h, depth};
    s.box.periodic = {false, false, true};
    s.dt = 4e-5;
    gs.gravity = s.gravity;
    fluid::Inlet in;
    in.axis = 1;
    in.lo = {0, 0, 0};
    in.hi = {w, 0, depth};
    in.velocity = 1.5;
    in.temperature = gs.gas.temperature;
    gs.inlets = {in};
    cs.interval = 20;
    Random rng(5);
    for (int l = 0; l < layers; ++l)
      for (int a = 0; a < 8; ++a)
        for (int b = 0; b < 4; ++b)
          specs.push_back({{0.005 + 0.01 * a, 0.02 + 0.02 * l, 0.005 + 0.01 * b}, 0.004 + 0.0008 * rng.uniform(0, 1), 0,
                           {0.2 * rng.normal(), -0.5 + 0.2 * rng.normal(), 0.2 * rng.normal()},
                           {10 * rng.normal(), 10 * rng.normal(), 10 * rng.normal()}});
  }
  /// The mesh spans the box: 8 x (height / 1 cm) cells.
  template <class M = GasDem>
  typename Solver<M>::coupling_type coupling() const {
    const int ny = static_cast<int>(s.box.hi.y / 0.01 + 0.5);
    return typename Solver<M>::coupling_type(fluid::Cartesian<2>({8, ny}, s.box.lo, s.box.hi), gs, cs);
  }
  /// With heat: gas blown in at 600 K into a bed at 300 K (a low heat capacity, so the bed warms
  /// within the run), the lower half of the spheres a little warmer than the upper.
  void make_hot() {
    Material m = mt[0];
    m.heat_capacity = 20.0;
    m.conductivity = 5.0;
    m.emissivity = 0.8;
    mt = MaterialTable{};
    mt.add(m);
    gs.inlets[0].temperature = 600.0;
    s.heat.initial_temperature = 300.0;
    for (auto& sp : specs) sp.temperature = 300.0 + (sp.x.y < 0.5 * s.box.hi.y ? 40.0 : 0.0);
  }
};

}  // namespace burden::test
