// SPDX-License-Identifier: MIT
// Adding and removing particles during a run across ranks (issue 7; run by CTest with mpiexec -n 1
// and -n 2): a scripted discharge and charge. Every K steps the spheres below a height are
// removed (DomainSolver::remove_if) and as many added at the top (DomainSolver::add), the same as
// a serial Solver does on rank 0 (remove_if, add_particle). The counts of every cycle, the ids the
// adds give, the totals (particles, mass, momentum, kinetic energy, contacts) and every particle's
// final position and velocity must agree to round-off (one rank: bit for bit):
//   1. y-slabs: the bed of mpi_bed.cpp, cut along y at 3 cm: the bottom rank discharges, the top
//      rank charges (the slot's layout);
//   2. x-slabs: the same bed cut along x (periodic across the slabs' ends): both ranks discharge
//      and both charge;
//   3. gas:     the gas bed (gas_scene.hpp), cut along y through the bed, with the replicated gas;
//   4. refusals: a list with a sphere refused (unstable dt, larger than the ghosts cover) throws on
//      every rank and adds nothing; the ids go on as if it had never been passed;
//   5. crossing: a pair in sticking contact migrates at the step after a removal moved the
//      store's slots, and keeps its history.
// Each bed settles 2000 steps, then 4 cycles of 500 steps. The bed's own chaos grows round-off
// some 100-fold per 1000 steps; `--cycles-off` runs the same without removing anything (every
// removal check then fails), the differences a run of that length has anyway.
#include <burden/burden.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>

#include "mpi_check.hpp"

#include "gas_scene.hpp"

#include <algorithm>
#include <memory>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;
using test::check;
using test::failures;
using test::rel;

namespace {
struct Dem {
  using contact = contact::ThesisLaw;
};

double cycle_scale = 1.0;  // --cycles-off: the same runs without removal (the round-off's own growth)

/// The script: discharge below y_out, charge n spheres in a grid of nx x nz over the box's
/// x-z extent, layers down from y_in; shifted a little each cycle so that no two cycles stack.
struct Script {
  double y_out, y_in;
  int nx, nz;
  double w, d;
  int settle, every, cycles;  ///< steps before the first cycle, between cycles; cycles

  template <class P>
  bool out(const P& p, std::size_t i) const {
    return p.x[i].y < y_out * cycle_scale && p.inv_mass[i] != 0.0;
  }
  std::vector<ParticleSpec> charge(std::int64_t n, int cycle) const {
    std::vector<ParticleSpec> s;
    const double px = w / nx, pz = d / nz, jig = 0.1 * (cycle % 3);
    for (std::int64_t k = 0; k < n; ++k) {
      const int a = static_cast<int>(k % nx), b = static_cast<int>(k / nx % nz), l = static_cast<int>(k / (nx * nz));
      s.push_back({{px * (a + 0.5) + jig * (px - 0.009), y_in - 0.011 * l, pz * (b + 0.5)}, 0.0045, 0, {0, -1.0, 0}});
    }
    return s;
  }
};

/// Run the script both ways; make_dom builds the DomainSolver, make_ref the serial Solver.
template <class MakeDom, class MakeRef>
void compare(const char* name, MakeDom&& make_dom, MakeRef&& make_ref, const Script& sc, const Box& box, double tol_x,
             const MpiComm& world) {
  const int rank = world.rank(), n = world.size();
  auto dom = make_dom();
  using D = typename decltype(dom)::element_type;
  std::vector<std::int64_t> removed, added_ids;
  std::vector<double> out_by_rank(static_cast<std::size_t>(n), 0.0), in_by_rank(out_by_rank);
  dom->run(static_cast<std::uint64_t>(sc.settle));
  for (int c = 0; c < sc.cycles; ++c) {
    dom->run(static_cast<std::uint64_t>(sc.every));
    std::int64_t mine = 0;
    const std::int64_t k = dom->remove_if([&](const typename D::particles_type& p, std::size_t i) {
      const bool o = sc.out(p, i);
      mine += o;
      return o;
    });
    out_by_rank[static_cast<std::size_t>(rank)] += static_cast<double>(mine);
    const std::size_t before = dom->owned();
    for (auto id : dom->add(sc.charge(k, c))) added_ids.push_back(static_cast<std::int64_t>(id));
    in_by_rank[static_cast<std::size_t>(rank)] += static_cast<double>(dom->owned() - before);
    removed.push_back(k);
  }
  dom->run(static_cast<std::uint64_t>(sc.every));
  world.sum_in_place(out_by_rank);
  world.sum_in_place(in_by_rank);
  const Totals t = dom->totals();
  const auto g = dom->gather();
  bool gas_ok = true;
  if constexpr (D::solver_type::has_gas) gas_ok = dom->gas_replicas_agree();
  if (rank != 0) return;
  auto ref = make_ref();
  std::vector<std::int64_t> removed_ref, ids_ref;
  ref->run(static_cast<std::uint64_t>(sc.settle));
  for (int c = 0; c < sc.cycles; ++c) {
    ref->run(static_cast<std::uint64_t>(sc.every));
    const auto& p = ref->particles();
    const auto k = static_cast<std::int64_t>(ref->remove_if([&](std::size_t i) { return sc.out(p, i); }));
    for (const auto& s : sc.charge(k, c)) ids_ref.push_back(static_cast<std::int64_t>(ref->add_particle(s)));
    removed_ref.push_back(k);
  }
  ref->run(static_cast<std::uint64_t>(sc.every));
  const auto& p = ref->particles();
  double dx = 0, dv = 0;
  bool all = g.size() == p.size();
  for (std::size_t i = 0; all && i < p.size(); ++i) {
    auto it = std::lower_bound(g.begin(), g.end(), p.id[i], [](const auto& q, std::uint64_t id) { return q.id < id; });
    all = it != g.end() && it->id == p.id[i];
    if (!all) break;
    dx = std::max(dx, norm(box.separation(it->x, p.x[i])));
    dv = std::max(dv, norm(it->v - p.v[i]));
  }
  std::int64_t contacts = 0;
  ref->for_each_contact([&](std::size_t, std::size_t j, const auto&, const auto&) { contacts += j < p.size(); });
  const Vec3 P = ref->momentum();
  double mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) mass += p.mass[i];
  std::int64_t total = 0;
  for (auto k : removed) total += k;
  std::string by_rank;
  for (int r = 0; r < n; ++r)
    by_rank += " rank " + std::to_string(r) + ": -" + std::to_string(static_cast<long long>(out_by_rank[r])) + " +" +
               std::to_string(static_cast<long long>(in_by_rank[r]));
  std::printf("%s: ranks %d, %d steps, then %d cycles of %d steps, removed and added %lld (%s)\n", name, n, sc.settle,
              sc.cycles, sc.every, (long long)total, by_rank.c_str());
  std::printf("  vs serial: particles %lld/%zu, contacts %lld/%lld, |dm|/m %.2e, |dP| %.2e kg m/s (|P| %.2e), "
              "dKE/KE %.2e, max |dx| %.2e m, max |dv| %.2e m/s\n",
              (long long)t.particles, p.size(), (long long)t.contacts, (long long)contacts, rel(t.mass, mass),
              norm(t.momentum - P), norm(P), rel(t.kinetic_energy, ref->kinetic_energy()), dx, dv);
  const std::string s = name;
  check(removed == removed_ref, s + ": the same count removed every cycle", rank);
  check(added_ids == ids_ref, s + ": the adds give the serial run's ids", rank);
  check(total > 0, s + ": something was removed", rank);
  check(all, s + ": every id gathered once", rank);
  check(t.particles == static_cast<std::int64_t>(p.size()), s + ": particle count", rank);
  check(rel(t.mass, mass) < 1e-14, s + ": mass", rank);
  check(std::abs(t.contacts - contacts) <= std::max<std::int64_t>(1, contacts / 200), s + ": contact count", rank);
  // the ranks sum each particle's contacts in another order than the serial run: round-off that
  // 4,000 steps of a dense flow amplify. With gas, |dP| read 7.9e-10 kg m/s before the vector
  // force loop (sums then by owner, interleaved) and 1.3e-9 after (own pairs, then the partner's)
  check(norm(t.momentum - P) <= 1e-8 * std::max(1.0, norm(P)), s + ": momentum", rank);
  check(rel(t.kinetic_energy, ref->kinetic_energy()) < 1e-7, s + ": kinetic energy", rank);
  check(dx < tol_x, s + ": positions (max |dx| " + std::to_string(dx) + " m)", rank);
  check(gas_ok, s + ": gas replicas agree", rank);
  if (n == 1)
    check(dx == 0.0 && dv == 0.0 && t.kinetic_energy == ref->kinetic_energy(), s + ": np1 bit for bit", rank);
}

Material stone() {
  Material m;
  m.youngs_modulus = 1e6;
  m.friction = 0.4;
  m.rolling_friction = 1e-4;
  return m;
}

/// mpi_bed.cpp's bed: layers of 6 x 6 spheres of radius 4-5 mm over an 8 cm square floor (x-z periodic).
struct Bed {
  MaterialTable mt;
  Walls walls;
  Settings s;
  std::vector<ParticleSpec> specs;
  explicit Bed(int layers) {
    mt.add(stone());
    walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    s.box.lo = {0, 0, 0};
    s.box.hi = {0.08, 0.02 * layers + 0.03, 0.08};
    s.box.periodic = {true, false, true};
    s.dt = 4e-5;
    Random rng(7);
    const double pitch = 0.08 / 6;
    for (int l = 0; l < layers; ++l)
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
          specs.push_back({{0.5 * pitch + pitch * a, 0.02 + 0.02 * l, 0.5 * pitch + pitch * b},
                           0.004 + 0.001 * rng.uniform(0, 1), 0,
                           {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()},
                           {10 * rng.normal(), 10 * rng.normal(), 10 * rng.normal()}});
  }
};

void bed_cases(const MpiComm& world) {
  const Bed b(6);  // 216 spheres, a box 15 cm high
  const Script sc{0.009, 0.14, 6, 6, 0.08, 0.08, 2000, 500, 4};
  auto ref = [&] {
    auto r = std::make_unique<Solver<Dem>>(b.mt, b.walls, b.s);
    for (const auto& s : b.specs) r->add_particle(s);
    return r;
  };
  DomainOptions ycut;
  if (world.size() == 2) ycut.cuts = {0.0, 0.03, b.s.box.hi.y};
  compare("y-slabs", [&] { return std::make_unique<DomainSolver<Dem, MpiComm>>(world, b.mt, b.walls, b.s, b.specs, ycut); },
          ref, sc, b.s.box, 1e-9, world);
  DomainOptions xcut;
  xcut.axis = 0;
  compare("x-slabs", [&] { return std::make_unique<DomainSolver<Dem, MpiComm>>(world, b.mt, b.walls, b.s, b.specs, xcut); },
          ref, sc, b.s.box, 1e-9, world);
}

/// Refusals reach every rank and leave nothing behind: a list whose second sphere is far smaller
/// than any present (an unstable dt for it) or larger than the ghost depth covers throws on every
/// rank, and the next add gives the ids the refused list would have taken.
void refusals(const MpiComm& world) {
  const int rank = world.rank();
  const Bed b(3);
  DomainOptions ycut;
  if (world.size() == 2) ycut.cuts = {0.0, 0.04, b.s.box.hi.y};
  DomainSolver<Dem, MpiComm> dom(world, b.mt, b.walls, b.s, b.specs, ycut);
  dom.run(100);
  const ParticleSpec good{{0.04, 0.06, 0.04}, 0.0045}, low{{0.02, 0.02, 0.02}, 0.0045};
  for (double r : {1e-5, 0.02}) {
    int threw = 0;
    try {
      const ParticleSpec bad{{0.04, 0.07, 0.04}, r};
      // one rank is the plain Solver's add_particle in order, which keeps the spheres before a refusal
      if (world.size() > 1) dom.add({good, bad});
      else dom.add({bad, good});
    } catch (const ParameterError&) {  // UnstableTimeStepError is one
      threw = 1;
    }
    check(world.sum(static_cast<std::int64_t>(threw)) == world.size(),
          "refusals: radius " + std::to_string(r) + " m refused on every rank", rank);
    check(dom.totals().particles == static_cast<std::int64_t>(b.specs.size()), "refusals: nothing added", rank);
  }
  const auto ids = dom.add({good, low});
  check(ids.size() == 2 && ids[0] == b.specs.size() && ids[1] == b.specs.size() + 1, "refusals: the ids go on", rank);
  dom.run(100);
  check(dom.totals().particles == static_cast<std::int64_t>(b.specs.size() + 2), "refusals: then added", rank);
  if (rank == 0) std::printf("refusals: checked\n");
}

/// mpi_bed.cpp's crossing pair (two spheres in sticking contact that cross the cut y = 6 cm
/// between steps 20 and 21, before any rebuild) behind a third sphere in the first slot, removed
/// after step 20, and a fourth above the cut (a ghost below it, in the slot the removal freed):
/// the store's slots have moved since the last build when the next step migrates the pair, and
/// its history must still go along under the right ids (the serial run keeps it).
void crossing_after_removal(const MpiComm& world) {
  const int rank = world.rank();
  MaterialTable mt;
  mt.add(stone());
  Settings st;
  st.box.lo = {0, 0, 0};
  st.box.hi = {0.08, 0.12, 0.08};
  st.gravity = {0, 0, 0};
  st.dt = 4e-5;
  const double r = 0.005, y0 = 0.06 - 1e-5 - 20 * 0.5 * st.dt;
  const std::vector<ParticleSpec> specs{{{0.06, 0.01, 0.06}, r},
                                        {{0.03, y0, 0.04}, r, 0, {0, 0.5, 0}, {0, 0, 0.5}},
                                        {{0.03 + 2 * r - 2e-5, y0, 0.04}, r, 0, {0, 0.5, 0}, {0, 0, 0}},
                                        {{0.07, 0.065, 0.07}, r}};  // a ghost below the cut: it takes a freed slot
  DomainOptions mid;
  if (world.size() == 2) mid.cuts = {0.0, 0.06, 0.12};
  if (world.size() == 3) mid.cuts = {0.0, 0.03, 0.06, 0.12};
  DomainSolver<Dem, MpiComm> dom(world, mt, Walls{}, st, specs, mid);
  dom.run(20);
  const auto k = dom.remove_if([](const auto& p, std::size_t i) { return p.id[i] == 0; });
  dom.run(200);
  const auto g = dom.gather();
  const auto migrated = world.sum(static_cast<std::int64_t>(dom.migrated()));
  if (rank != 0) return;
  Solver<Dem> ref(mt, Walls{}, st);
  for (const auto& sp : specs) ref.add_particle(sp);
  ref.run(20);
  ref.remove_if([&](std::size_t i) { return ref.particles().id[i] == 0; });
  ref.run(200);
  const auto& p = ref.particles();
  double dx = 0, dw = 0;
  bool all = g.size() == 3 && p.size() == 3;
  for (std::size_t i = 0; all && i < p.size(); ++i) {
    const auto& q = g[p.id[i] - 1];
    all = q.id == p.id[i];
    dx = std::max(dx, norm(q.x - p.x[i]));
    dw = std::max(dw, norm(q.w - p.w[i]));
  }
  std::printf("crossing after a removal: ranks %d, removed %lld, migrated %lld, max |dx| %.2e m, max |dw| %.2e rad/s\n",
              world.size(), (long long)k, (long long)migrated, dx, dw);
  check(k == 1 && all, "crossing: one removed, the pair gathered", rank);
  check(world.size() > 3 || world.size() == 1 || migrated >= 2, "crossing: the pair migrated", rank);
  check(dx < 1e-14 && dw < 1e-10, "crossing: the pair's history went along (max |dw| " + std::to_string(dw) + ")", rank);
}

void gas_case(const MpiComm& world) {
  const test::GasBed gb(8);  // 256 spheres in the slot, 21 cm high
  const Script sc{0.009, 0.2, 8, 4, 0.08, 0.04, 2000, 500, 4};
  DomainOptions cut;
  if (world.size() == 2) cut.cuts = {0.0, 0.04, gb.s.box.hi.y};
  compare(
      "gas",
      [&] {
        return std::make_unique<DomainSolver<test::GasDem, MpiComm>>(world, gb.mt, gb.walls, gb.s, gb.coupling(),
                                                                      gb.specs, cut);
      },
      [&] {
        auto r = std::make_unique<Solver<test::GasDem>>(gb.mt, gb.walls, gb.s, gb.coupling());
        for (const auto& s : gb.specs) r->add_particle(s);
        return r;
      },
      sc, gb.s.box, 1e-8, world);
}
}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  if (argc >= 2 && std::string(argv[1]) == "--cycles-off") cycle_scale = 0;
  MpiComm world;
  return test::verdict(world, "mpi_addrm", [&] {
    bed_cases(world);
    gas_case(world);
    refusals(world);
    crossing_after_removal(world);
  });
}
