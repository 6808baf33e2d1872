// SPDX-License-Identifier: MIT
// The recorder (recurrence/recorder.hpp) on a running CFD-DEM model with heat: a fixed bed in a
// column of hot gas, recorded, then replayed beside the full model going on from the same state.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/recurrence/recorder.hpp>
#include <burden/recurrence/replay.hpp>

#include <cmath>

using namespace burden;

namespace {

struct HotColumn {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<3>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction>;
};
using S = Solver<HotColumn>;

/// 625 fixed spheres (r 10 mm, c_p 5 J/(kg K): they heat in about a second) in a 0.1 m x 0.6 m x
/// 0.1 m column, 6 gas cells high, hot gas (1273 K, 1 m/s) from below.
S hot_column() {
  Material m;
  m.density = 2500;
  m.heat_capacity = 5;
  m.conductivity = 10;
  m.youngs_modulus = 1e7;
  Settings st;
  st.box.hi = {0.1, 0.6, 0.1};
  st.dt = 1e-3;
  st.check_time_step = false;
  st.gravity = {0, 0, 0};
  st.heat.interval = 5;
  st.heat.initial_temperature = 298.15;
  st.max_initial_overlap = 0.1;
  fluid::GasSettings gs;
  gs.gas.ideal_gas = false;
  gs.gas.temperature = 1273.15;
  gs.gravity = {0, 0, 0};
  fluid::Inlet in;
  in.axis = 1;
  in.lo = {0, 0, 0};
  in.hi = {0.1, 0, 0.1};
  in.velocity = 1.0;
  in.temperature = 1273.15;
  gs.inlets = {in};
  fluid::CouplingSettings cs;
  cs.interval = 5;
  MaterialTable mt;
  mt.add(m);
  S s(mt, Walls{}, st, S::coupling_type(fluid::Cartesian<3>({1, 6, 1}, {0, 0, 0}, {0.1, 0.6, 0.1}), gs, cs));
  const double r = 0.01, pitch = 2 * r - 2e-4;  // touching: static conduction across every contact
  for (int j = 0; j < 25; ++j)
    for (int i = 0; i < 5; ++i)
      for (int k = 0; k < 5; ++k)
        s.add_particle({{0.01 + 0.02 * i, 0.05 + pitch * j, 0.01 + 0.02 * k}, r, 0, {}, {}, true});
  s.prepare();
  return s;
}

double mean_T(const S& s) {
  const auto& T = s.particles().get<field::Temperature>();
  double m = 0, mt = 0;
  for (std::size_t i = 0; i < T.size(); ++i) {
    m += s.particles().mass[i];
    mt += s.particles().mass[i] * T[i];
  }
  return mt / m;
}

}  // namespace

TEST_CASE("a fixed bed in hot gas recorded and replayed follows the full model", "[recurrence]") {
  for (int refine : {1, 2}) {
    S full = hot_column();
    while (full.time() < 0.5 - 1e-9) full.step();
    recurrence::RecorderSettings rs;
    rs.frame_interval = 0.1;
    rs.refine = refine;
    recurrence::Recorder<S> rec(full, rs);
    while (full.time() < 1.0 - 1e-9) {
      full.step();
      rec.sample(full);
    }
    recurrence::Recording r = rec.take();
    // frames open at the first gas exchange sampled: 0.5 s of recording holds 4 whole frames
    REQUIRE(r.frames.size() == 4);
    CHECK(r.n == std::array<int, 3>{refine, 6 * refine, refine});  // a 3-D mesh: split along z too
    CHECK(r.pair_mechanisms == std::vector<std::string>{"static"});
    for (const auto& f : r.frames) {
      CHECK(f.duration == Approx(0.1));
      // a fixed bed: every node keeps its mass, nothing leaves or comes
      double m0 = 0, moved = 0;
      for (double v : f.mass_start) m0 += v;
      for (const auto& sh : f.shifts) {
        CHECK(sh.from == sh.to);
        moved += sh.mass;
      }
      CHECK(moved == Approx(m0).epsilon(1e-14));
      // the gas's mass books balance over the frame: inflow = outflow
      double in = 0, out = 0;
      for (std::size_t k = 0; k < r.faces.size(); ++k) {
        if (r.faces[k].kind == 1) in += f.flux[k];
        if (r.faces[k].kind == 2) out += f.flux[k];
      }
      CHECK(in == Approx(1.2 * 1.0 * 0.01).epsilon(1e-3));
      CHECK(out == Approx(in).epsilon(1e-6));
      // the recorded exchange is the coupling's: sum over nodes = sum over particles (last sample)
      double G = 0;
      for (double v : f.exchange) G += v;
      double Gp = 0;
      for (double v : full.coupling().particle_heat_conductance()) Gp += v;
      CHECK(G == Approx(Gp).epsilon(0.05));
      CHECK(!f.links.empty());
    }
    recurrence::Replay<HotColumn::heat> rp(r, HotColumn::heat{}, recurrence::state_of(r, full), {4});
    const double T0 = mean_T(full);
    CHECK(rp.mean_temperature([](const Vec3&) { return true; }) == Approx(T0).epsilon(1e-12));
    for (double t : {1.5, 2.0, 3.0}) {
      while (full.time() < t - 1e-9) full.step();
      rp.advance_to(t);
      const double Tf = mean_T(full), Tr = rp.mean_temperature([](const Vec3&) { return true; });
      UNSCOPED_INFO("refine " << refine << ", t = " << t << " s: full " << Tf << " K, replay " << Tr << " K (from " << T0 << ")");
      // the lumped nodes against the particles, within 1 % of the heating since the replay began
      CHECK(std::abs(Tr - Tf) < 0.005 * (Tf - T0));  // measured: 0.14 % (0.5 K of 361 K at 3 s)
    }
    const recurrence::Books& b = rp.books();
    CHECK(std::abs(b.residual()) < 1e-11 * b.supplied());
  }
}
