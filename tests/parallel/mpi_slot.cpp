// SPDX-License-Identifier: MIT
// The slot study across ranks (issue 7; run by CTest with mpiexec -n 1, 2 and 3): the tiny slot
// of tests/scenes/tiny_slot.hpp with everything on (hot gas through the side-wall inlets,
// convection, static and collisional conduction, particle-fluid-particle conduction, radiation),
// a central coal band, the screws discharging at 40 kg/s and the charger putting every sphere
// back on top, run as a scenes::DomainSlotStudy on the ranks and as a serial scenes::SlotStudy on
// rank 0, from the same settled bed:
//   1. settled serially, saved (a SlotStudy checkpoint), loaded by both (serial -> ranks);
//      cut along y (the slot's layout) and, again, along x (both ranks discharge and charge);
//   2. 3000 discharge steps, the balancer moving the cuts every 500: every 500 steps the totals
//      (particles, contacts, mass, momentum, kinetic energy), the discharged mass and count, the
//      thermal energy sum m c T and the mean bed temperature against the serial run's; at the end
//      every particle's position, velocity and temperature by id, and the ids the charger gave;
//      the solid fields (analysis::SlabField) from the ranks' gathered store against the serial;
//   3. the ranks' checkpoint restarted by a serial SlotStudy (ranks -> serial), both run on 500
//      steps: the same discharge and the same particles;
//   4. the pour itself on the ranks (DomainSlotStudy::pour: the serial study's spheres and ids)
//      against the serial pour, 400 steps of the falling cloud.
// One rank: bit for bit everywhere. Two and three: round-off, which the bed's own chaos grows
// (mpi_bed.cpp measures some 100-fold per 1000 steps).
#include <burden/burden.hpp>
#include <burden/analysis/fields.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>

#include "mpi_check.hpp"
#include <burden/scenes/slot_study_ranks.hpp>

#include "../scenes/tiny_slot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;
using test::check;
using test::failures;
using test::rel;

namespace {
using Study = scenes::SlotStudy<test::HotSlot, scenes::CentralBand>;
using Ranks = scenes::DomainSlotStudy<test::HotSlot, MpiComm, scenes::CentralBand>;


scenes::SlotStudySettings settings() {
  auto ss = test::tiny_settings(300, 250);
  ss.settle_time = 0.6;
  return ss;
}
scenes::CentralBand band() {
  scenes::CentralBand b;
  b.width = 0.2;
  return b;
}

/// What both runs report every 500 steps.
struct Sample {
  std::int64_t particles = 0, contacts = 0;
  double mass = 0, ke = 0, thermal = 0, mean_t = 0, discharged = 0;
  Vec3 momentum{};
  std::size_t count = 0;
};

Sample sample(const Ranks& r) {
  const Totals t = r.domain().totals();
  Sample s;
  s.particles = t.particles;
  s.contacts = t.contacts;
  s.mass = t.mass;
  s.momentum = t.momentum;
  s.ke = t.kinetic_energy;
  s.thermal = r.domain().thermal_energy();
  s.mean_t = r.mean_temperature();
  s.discharged = r.screws().discharged_mass();
  s.count = r.screws().discharged_count();
  return s;
}
Sample sample(const Study& st) {
  const auto& sv = st.solver();
  const auto& p = sv.particles();
  const auto& T = p.get<field::Temperature>();
  Sample s;
  s.particles = static_cast<std::int64_t>(p.size());
  sv.for_each_contact([&](std::size_t, std::size_t j, const auto&, const auto&) { s.contacts += j < p.size(); });
  double mt = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    s.mass += p.mass[i];
    mt += p.mass[i] * T[i];
    s.thermal += p.mass[i] * sv.materials()[p.material[i]].heat_capacity * T[i];
  }
  s.mean_t = mt / s.mass;
  s.momentum = sv.momentum();
  s.ke = sv.kinetic_energy();
  s.discharged = st.screws().discharged_mass();
  s.count = st.screws().discharged_count();
  return s;
}

/// One particle's state by id, positions wrapped into the slot's box.
struct State {
  Vec3 x, v;
  double t;
};
std::map<std::uint64_t, State> states(const Ranks& r) {
  // gather() carries x, v, w; the temperatures come in a second gather of (id, T)
  std::map<std::uint64_t, State> out;
  for (const auto& g : r.domain().gather()) out[g.id] = {g.x, g.v, 0.0};
  const auto& p = r.domain().local().particles();
  const auto& T = p.get<field::Temperature>();
  Buffer mine;
  Writer w(mine);
  for (std::size_t i = 0; i < r.domain().owned(); ++i) {
    w.put(p.id[i]);
    w.put(T[i]);
  }
  for (const Buffer& b : r.domain().comm().gather(mine)) {
    Reader rd(b);
    while (!rd.done()) {
      const auto id = rd.get<std::uint64_t>();
      out[id].t = rd.get<double>();
    }
  }
  return out;
}
std::map<std::uint64_t, State> states(const Study& st, const Box& box) {
  std::map<std::uint64_t, State> out;
  const auto& p = st.solver().particles();
  const auto& T = p.get<field::Temperature>();
  for (std::size_t i = 0; i < p.size(); ++i) out[p.id[i]] = {box.wrap(p.x[i]), p.v[i], T[i]};
  return out;
}

struct Diff {
  bool same_ids = true;
  double dx = 0, dv = 0, dt = 0;
};
Diff diff(const std::map<std::uint64_t, State>& a, const std::map<std::uint64_t, State>& b, const Box& box) {
  Diff d;
  d.same_ids = a.size() == b.size();
  for (const auto& [id, s] : b) {
    auto it = a.find(id);
    if (it == a.end()) { d.same_ids = false; continue; }
    d.dx = std::max(d.dx, norm(box.separation(it->second.x, s.x)));
    d.dv = std::max(d.dv, norm(it->second.v - s.v));
    d.dt = std::max(d.dt, std::abs(it->second.t - s.t));
  }
  return d;
}

void compare(const std::string& what, const Sample& a, const Sample& b, bool bitwise, int rank) {
  if (rank == 0)
    std::printf("  %s: particles %lld/%lld, contacts %lld/%lld, discharged %zu/%zu spheres %.6f/%.6f kg, "
                "|dP| %.1e, dKE/KE %.1e, d(mcT)/mcT %.1e, dT_mean %.1e K\n",
                what.c_str(), (long long)a.particles, (long long)b.particles, (long long)a.contacts,
                (long long)b.contacts, a.count, b.count, a.discharged, b.discharged, norm(a.momentum - b.momentum),
                rel(a.ke, b.ke), rel(a.thermal, b.thermal), std::abs(a.mean_t - b.mean_t));
  check(a.particles == b.particles, what + ": particle count", rank);
  check(a.count == b.count, what + ": discharged count", rank);
  check(rel(a.discharged, b.discharged) < 1e-14, what + ": discharged mass", rank);
  check(rel(a.mass, b.mass) < 1e-13, what + ": mass", rank);
  check(std::abs(a.contacts - b.contacts) <= std::max<std::int64_t>(1, b.contacts / 200), what + ": contacts", rank);
  check(norm(a.momentum - b.momentum) <= 1e-8 * std::max(1.0, norm(b.momentum)), what + ": momentum", rank);
  check(rel(a.ke, b.ke) < 1e-6, what + ": kinetic energy", rank);
  check(rel(a.thermal, b.thermal) < 1e-12, what + ": thermal energy", rank);
  check(std::abs(a.mean_t - b.mean_t) < 1e-9, what + ": mean bed temperature", rank);
  if (bitwise)
    check(a.contacts == b.contacts && a.ke == b.ke && a.thermal == b.thermal && a.momentum.x == b.momentum.x &&
              a.momentum.y == b.momentum.y,
          what + ": np1 bit for bit", rank);
}

/// The bed, poured and settled once, serially, saved to `settled`.
void settle_case(const MpiComm& world, const std::string& settled) {
  if (world.rank() == 0) {
    Study s(settings(), test::tiny_materials(), band());
    s.pour();
    s.settle([] {});
    io::save_checkpoint(settled, s);
  }
  world.barrier();
}

/// Cut along `axis`: y (the slot's layout: the bottom slab discharges, the top one charges) or x
/// (each rank holds one screw and half the burden surface; a sphere charged near the cut lands on
/// the other rank's spheres).
void discharge_case(const MpiComm& world, const std::string& dir, int axis) {
  const int rank = world.rank(), n = world.size();
  const std::string settled = dir + "/settled.ckpt", moved = dir + "/ranks.ckpt";
  DomainOptions opt;
  opt.axis = axis;
  opt.balance_every = 500;
  Ranks r(world, settings(), test::tiny_materials(), opt, band());
  r.load(settled);
  const Box box = settings().geometry.box();
  constexpr int every = 500, blocks = 6;
  std::vector<Sample> got;
  std::vector<std::uint64_t> ids, ids_ref;
  // analysis across ranks: the time-averaged solid fields from rank 0's gathered store
  const auto& g = settings().geometry;
  analysis::SlabField field(6, 6, {0, 0, 0}, {g.width, g.height, g.depth});
  double cut = 0;
  for (int b = 0; b < blocks; ++b) {
    for (int k = 0; k < every; ++k) r.discharge_step([&](std::uint64_t id, const scenes::Removed&) { ids.push_back(id); });
    got.push_back(sample(r));
    const auto all = r.domain().gather_store();
    if (rank == 0) field.add(all);
    if (n > 1) cut = r.domain().slabs().cut[1];
  }
  const auto st = states(r);
  const double imb = r.domain().imbalance_now();
  const std::uint64_t moves = r.domain().rebalances();
  r.save(moved);
  // 3. the ranks' run continues 500 steps (compared with a serial restart below)
  for (int k = 0; k < every; ++k) r.discharge_step([](std::uint64_t, const scenes::Removed&) {});
  const Sample after = sample(r);
  const auto st_after = states(r);
  const bool gas_ok = r.domain().gas_replicas_agree();
  if (rank != 0) return;

  Study s(settings(), test::tiny_materials(), band());
  io::load_checkpoint(settled, s);
  analysis::SlabField field_ref(6, 6, {0, 0, 0}, {g.width, g.height, g.depth});
  std::printf("slot study, cut along %c: %d ranks, %lld spheres settled at t = %.3f s, %d discharge steps at %.1f kg/s\n",
              "xyz"[axis], n, (long long)s.solver().size(), s.solver().time(), blocks * every, s.settings().discharge_rate);
  std::printf("  cuts moved %llu times, last cut at %c = %.3f m, imbalance %.3f\n", (unsigned long long)moves, "xyz"[axis],
              cut, imb);
  for (int b = 0; b < blocks; ++b) {
    for (int k = 0; k < every; ++k) s.discharge_step([&](std::uint64_t id, const scenes::Removed&) { ids_ref.push_back(id); });
    compare("step +" + std::to_string((b + 1) * every), got[static_cast<std::size_t>(b)], sample(s), n == 1, rank);
    field_ref.add(s.solver().particles());
  }
  double dphi = 0, du = 0, dT = 0, umax = 0;
  for (std::size_t c = 0; c < field.size(); ++c) {
    dphi = std::max(dphi, std::abs(field.solid_fraction(c) - field_ref.solid_fraction(c)));
    if (field_ref.empty(c) || field.empty(c)) continue;
    du = std::max(du, norm(field.velocity(c) - field_ref.velocity(c)));
    umax = std::max(umax, norm(field_ref.velocity(c)));
    dT = std::max(dT, std::abs(field.temperature(c) - field_ref.temperature(c)));
  }
  std::printf("  fields from the gathered store (6 x 6, 6 samples): |d phi| %.1e, |du| %.1e m/s (of %.2e), |dT| %.1e K\n",
              dphi, du, umax, dT);
  bool same_cells = true;
  for (std::size_t c = 0; c < field.size(); ++c) same_cells = same_cells && field.empty(c) == field_ref.empty(c);
  check(same_cells && field.samples() == field_ref.samples(), "fields: the same cells hold mass", rank);
  check(dphi < 1e-10 && du < 1e-8 && dT < 1e-8, "fields across ranks equal the serial ones", rank);
  const Diff d = diff(st, states(s, box), box);
  std::printf("  particles vs serial: max |dx| %.2e m, |dv| %.2e m/s, |dT| %.2e K; %zu spheres charged\n", d.dx, d.dv,
              d.dt, ids.size());
  check(d.same_ids, "the same ids on both", rank);
  check(ids == ids_ref, "the charger gives the serial run's ids", rank);
  check(ids.size() >= 10, "the screws took and the charger put back at least 10 spheres", rank);
  check(d.dx < 1e-9, "positions (max |dx| " + std::to_string(d.dx) + " m)", rank);
  check(d.dt < 1e-8, "temperatures", rank);
  check(gas_ok, "the gas replicas agree", rank);
  if (n == 1) check(d.dx == 0 && d.dv == 0 && d.dt == 0, "np1: particles bit for bit", rank);
  check(n == 1 || moves > 0, "the balancer moved the cuts", rank);

  // 3. ranks -> serial: a SlotStudy restarts the ranks' file and runs as the ranks did
  Study c(settings(), test::tiny_materials(), band());
  io::load_checkpoint(moved, c);
  for (int k = 0; k < every; ++k) c.discharge_step([](std::uint64_t, const scenes::Removed&) {});
  compare("restart on 1 rank, +500", after, sample(c), n == 1, rank);
  const Diff dr = diff(st_after, states(c, box), box);
  std::printf("  restart: max |dx| %.2e m, |dT| %.2e K\n", dr.dx, dr.dt);
  check(dr.same_ids && dr.dx < 1e-9 && dr.dt < 1e-8, "restart: particles", rank);
}

void pour_case(const MpiComm& world) {
  const int rank = world.rank(), n = world.size();
  auto ss = settings();
  Ranks r(world, ss, test::tiny_materials(), {}, band());
  r.pour();
  for (int k = 0; k < 400; ++k) r.domain().step();
  const Sample a = sample(r);
  const auto st = states(r);
  if (rank != 0) return;
  Study s(ss, test::tiny_materials(), band());
  s.pour();
  for (int k = 0; k < 400; ++k) s.solver().step();
  std::printf("pour: %d ranks, %lld spheres\n", n, (long long)a.particles);
  compare("pour +400", a, sample(s), n == 1, rank);
  const Diff d = diff(st, states(s, ss.geometry.box()), ss.geometry.box());
  check(d.same_ids && d.dx < 1e-9, "pour: particles (max |dx| " + std::to_string(d.dx) + " m)", rank);
}
}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  const int rank = world.rank();
  namespace fs = std::filesystem;
  const std::string dir = (fs::temp_directory_path() / ("burden_mpi_slot_" + std::to_string(world.size()))).string();
  if (rank == 0) fs::create_directories(dir);
  world.barrier();
  const int status = test::verdict(world, "mpi_slot", [&] {
    settle_case(world, dir + "/settled.ckpt");
    discharge_case(world, dir, 1);
    discharge_case(world, dir, 0);
    pour_case(world);
  });
  if (rank == 0) fs::remove_all(dir);
  return status;
}
