// SPDX-License-Identifier: MIT
// The gas mesh split over ranks (fluid::RowSplit, bands of cell rows along y): the SIMPLEC solve
// for a given porosity and drag field, against the whole mesh solved serially on each rank.
//   slot:  the reduction shaft's tapered slot (20 x 44 cells of 0.15 m, cut and masked cells
//          next to the inclined walls, the two side-wall inlets at 4 m/s), an ideal gas through a
//          packed bed of 60 mm spheres whose void fraction varies in space and in time (Ergun's
//          drag), 40 gas steps: the pressure builds up against the bed (a damped swing);
//   box:   a 3-D mesh (6 x 12 x 4 cells) with a floor inlet patch and a side inlet, a bed in its
//          lower half, 10 steps;
//   cuts:  the slot on uneven bands (np2: 30 / 14 rows);
//   bad:   cuts that leave a rank one row are refused on every rank.
// Checked per step: pressure (relative to the bed's pressure drop), face velocities (relative to
// their largest), mass balance in = out + storage; at the end the SIMPLEC iterations, the Krylov
// iterations and the halo bytes are printed (docs/scaling.md quotes them).
#include <burden/burden.hpp>
#include <burden/drag/ergun_wen_yu.hpp>
#include <burden/fluid/split.hpp>
#include <burden/parallel/mpi_comm.hpp>
#include <burden/scenes/slot.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;

namespace {
int failures = 0;

void check(bool ok, const char* what, int rank) {
  if (!ok) {
    ++failures;
    std::printf("rank %d: FAILED: %s\n", rank, what);
  }
}

/// The bed: eps in [0.36, 0.5] varying with position and time, Ergun's beta for 60 mm spheres at
/// rest (1 m/s slip), in every cell (each rank sets all; a split rank reads its rows and halos).
template <class G>
void set_bed(G& s, int step, double bed_top) {
  const auto& m = s.grid();
  const double d = 0.06, vp = std::numbers::pi / 6 * d * d * d;
  const double rho = s.settings().gas.rho(s.settings().gas.pressure, s.settings().gas.temperature);
  for (std::size_t c = 0; c < m.size(); ++c) {
    const Vec3 x = m.center(c);
    double eps = 1.0;
    if (x.y < bed_top) eps = 0.43 + 0.05 * std::sin(3.0 * x.x + 1.7 * x.y + 0.3 * step) * std::cos(2.0 * x.z + 0.2 * step);
    s.void_fraction()[c] = eps;
    s.drag_coefficient()[c] = eps < 1.0 ? drag::ErgunWenYu{}.coefficient({d, eps, 1.0, rho, 1.8e-5}) * (1.0 - eps) / vp : 0.0;
    for (int a = 0; a < G::grid_type::dim; ++a) s.drag_velocity(a)[c] = 0.0;
  }
}

struct Diff {
  double p = 0, u = 0, balance = 0;
};

/// Run the serial and the split solver side by side; the largest differences over the steps.
template <int D, class Split>
Diff compare(const char* name, const fluid::Cartesian<D>& mesh, const fluid::GasSettings& gs, Split part, int steps,
             double dt, double bed_top, const MpiComm& world, double tol_p, double tol_u) {
  fluid::GasSolver<D> serial(mesh, gs);
  fluid::GasSolver<D, Split> split(mesh, gs, std::move(part));
  Diff worst;
  long it_serial = 0, it_split = 0;
  for (int k = 1; k <= steps; ++k) {
    set_bed(serial, k, bed_top);
    set_bed(split, k, bed_top);
    const auto rs = serial.advance(dt, k * dt);
    const auto rp = split.advance(dt, k * dt);
    it_serial += rs.iterations;
    it_split += rp.iterations;
    const auto p = split.gathered(split.pressure());
    double pmin = 1e300, pmax = -1e300, dp = 0;
    for (std::size_t c = 0; c < mesh.size(); ++c) {
      if (split.grid().masked(c)) continue;
      pmin = std::min(pmin, serial.pressure()[c]);
      pmax = std::max(pmax, serial.pressure()[c]);
      dp = std::max(dp, std::abs(p[c] - serial.pressure()[c]));
    }
    double du = 0, umax = 0;
    for (int a = 0; a < D; ++a) {
      const auto u = split.gathered(split.face_velocity(a), a);
      for (std::size_t f = 0; f < u.size(); ++f) {
        du = std::max(du, std::abs(u[f] - serial.face_velocity(a)[f]));
        umax = std::max(umax, std::abs(serial.face_velocity(a)[f]));
      }
    }
    worst.p = std::max(worst.p, dp / (pmax - pmin));
    worst.u = std::max(worst.u, du / umax);
    worst.balance = std::max(worst.balance, std::abs(rp.inlet_mass_flow - rp.outlet_mass_flow - rp.storage_rate) /
                                                rp.inlet_mass_flow);
    // the report's sums agree with the serial ones
    worst.balance = std::max(worst.balance, std::abs(rp.inlet_mass_flow - rs.inlet_mass_flow) / rs.inlet_mass_flow);
  }
  const auto& st = split.part().stats();
  const double bytes = world.sum(static_cast<double>(st.halo_bytes));
  if (world.rank() == 0)
    std::printf("%s on %d rank(s), bands %s: max |dp| / dp_bed %.2e, max |du| / u_max %.2e, balance %.1e; SIMPLEC "
                "iterations %ld serial, %ld split; per split solve: %.1f BiCGSTAB, %.1f CG iterations; %llu halo "
                "exchanges, %.0f bytes (all ranks) per gas step, %llu reductions per step on a rank\n",
                name, world.size(),
                [&] {
                  std::string b;
                  for (int c : split.part().cuts()) b += std::to_string(c) + " ";
                  return b;
                }().c_str(),
                worst.p, worst.u, worst.balance, it_serial, it_split,
                static_cast<double>(st.momentum_iterations) / std::max(1.0, static_cast<double>(st.momentum_solves)),
                static_cast<double>(st.pressure_iterations) / std::max(1.0, static_cast<double>(st.pressure_solves)),
                static_cast<unsigned long long>(st.halo_exchanges / steps), bytes / steps,
                static_cast<unsigned long long>(st.reductions / steps));
  check(worst.p < tol_p, (std::string(name) + ": pressure against the serial solve").c_str(), world.rank());
  check(worst.u < tol_u, (std::string(name) + ": velocities against the serial solve").c_str(), world.rank());
  check(worst.balance < 1e-8, (std::string(name) + ": mass balance and inflow").c_str(), world.rank());
  return worst;
}

fluid::GasSettings slot_settings(const scenes::SlotGeometry& g) {
  const scenes::SlotInlets in;
  fluid::GasSettings gs;
  gs.gas.temperature = in.temperature;
  gs.inlets = g.gas_inlets(in);
  return gs;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  const int rank = world.rank(), np = world.size();
  using Split = fluid::RowSplit<MpiComm>;
  try {
    scenes::SlotGeometry g;
    g.taper = 0.45;  // inclined walls: cut and masked cells on every band
    const auto gs = slot_settings(g);
    // not bit for bit: the split solves its linear systems by Krylov iterations to a relative
    // residual of 1e-12 (momentum) and 1e-10 (pressure; the serial one factorises it), so each
    // SIMPLEC iteration differs by about that; both take the same SIMPLEC iterations here
    // (measured ~1e-13 of the pressure drop and of the largest velocity). A step that stopped one
    // SIMPLEC iteration apart would differ by up to the convergence tolerances (1e-7 velocity).
    compare("slot", g.gas_mesh(), gs, Split(world), 40, 50 * 7.5e-5, g.height, world, 1e-10, 1e-10);

    fluid::GasSettings bs;
    fluid::Inlet floor;
    floor.axis = 1;
    floor.lo = {0.2, 0, 0.1};
    floor.hi = {0.4, 0, 0.3};
    floor.velocity = 2.0;
    floor.temperature = bs.gas.temperature;
    fluid::Inlet side = floor;
    side.axis = 0;
    side.lo = {0, 0.1, 0};
    side.hi = {0, 0.3, 0.4};
    side.velocity = 1.0;
    bs.inlets = {floor, side};
    const fluid::Cartesian<3> box({6, 12, 4}, Vec3{0, 0, 0}, Vec3{0.6, 1.2, 0.4});
    compare("box", box, bs, Split(world), 10, 4e-3, 0.6, world, 1e-10, 1e-10);

    if (np == 2) compare("cuts", g.gas_mesh(), gs, Split(world, {0, 30, 44}), 10, 50 * 7.5e-5, g.height, world, 1e-10, 1e-10);

    // a band of one row is refused on every rank, naming the parameter
    if (np >= 2) {
      std::vector<int> cuts(np + 1);
      for (int r = 0; r <= np; ++r) cuts[r] = r == np ? 44 : r;
      bool refused = false;
      try {
        fluid::GasSolver<2, Split> bad(g.gas_mesh(), gs, Split(world, cuts));
      } catch (const ParameterError& e) {
        refused = std::string(e.what()).find("gas split rows") != std::string::npos;
      }
      check(refused, "bad cuts: a band of one row refused", rank);
    }
  } catch (const std::exception& e) {
    std::printf("rank %d: exception: %s\n", rank, e.what());
    ++failures;
  }
  const auto bad = world.max(static_cast<std::int64_t>(failures));
  if (rank == 0) std::printf("%s\n", bad ? "mpi_gas: FAILED" : "mpi_gas: all checks passed");
  return bad ? 1 : 0;
}
