// SPDX-License-Identifier: MIT
// parallel/comm.hpp and exchange.hpp without MPI: the serial policy, particle records with policy
// fields, history records keyed by id pair, the neighbour list's carried-in histories, and a
// DomainSolver over SerialComm being the plain Solver bit for bit (with gas too, and its checkpoints).
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/parallel/domain.hpp>

#include "gas_scene.hpp"

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;

namespace {
struct Dem {
  using contact = contact::ThesisLaw;
};

/// A few hundred polydisperse spheres falling onto a floor in an x-z periodic box.
struct Bed {
  MaterialTable mt;
  Walls walls;
  Settings s;
  std::vector<ParticleSpec> specs;
  Bed() {
    Material m;
    m.youngs_modulus = 1e6;
    m.friction = 0.4;
    m.rolling_friction = 1e-4;
    mt.add(m);
    walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    s.box.lo = {0, 0, 0};
    s.box.hi = {0.08, 0.2, 0.08};
    s.box.periodic = {true, false, true};
    s.dt = 4e-5;
    Random rng(7);
    for (int l = 0; l < 9; ++l)
      for (int a = 0; a < 6; ++a)
        for (int c = 0; c < 6; ++c)
          specs.push_back({{0.007 + 0.0133 * a, 0.02 + 0.02 * l, 0.007 + 0.0133 * c},
                           0.004 + 0.001 * rng.uniform(0, 1), 0,
                           {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()}});
  }
};
}  // namespace

TEST_CASE("serial comm: rank 0 of 1, identity reductions, sendrecv returns what it sends") {
  SerialComm c;
  CHECK(c.rank() == 0);
  CHECK(c.size() == 1);
  CHECK(c.sum(2.5) == 2.5);
  CHECK(c.max(std::int64_t{3}) == 3);
  Buffer out{1, 2, 3}, in;
  c.sendrecv(out, 0, in, 0);
  CHECK(in == out);
  c.sendrecv(out, -1, in, -1);
  CHECK(in.empty());
  CHECK(c.gather(out).size() == 1);
}

TEST_CASE("exchange: a particle record carries every array, policy fields and id included") {
  using P = Particles<type_list<field::Temperature, field::FluidForce>>;
  P a, b;
  a.push_back({1, 2, 3}, {4, 5, 6}, {7, 8, 9}, 0.01, 0.002, false, 3, 42);
  a.push_back({-1, -2, -3}, {0, 0, 1}, {0, 1, 0}, 0.02, 0.004, true, 1, 7);
  a.get<field::Temperature>()[1] = 1234.5;
  a.get<field::FluidForce>()[1] = {0.1, 0.2, 0.3};
  a.f[1] = {9, 9, 9};
  Buffer buf;
  pack_particle(a, 1, buf, {0, 10, 0});
  CHECK(buf.size() == record_bytes<P>());
  CHECK(record_bytes<P>() == P::bytes_per_particle());
  Reader r(buf);
  const std::size_t i = unpack_particle(b, r);
  CHECK(r.done());
  CHECK(b.size() == 1);
  CHECK(b.id[i] == 7);
  CHECK(b.x[i] == Vec3{-1, 8, -3});  // shifted image
  CHECK(a.x[1] == Vec3{-1, -2, -3}); // the original is untouched
  CHECK(b.inv_mass[i] == 0.0);
  CHECK(b.material[i] == 1);
  CHECK(b.f[i] == Vec3{9, 9, 9});
  CHECK(b.get<field::Temperature>()[i] == 1234.5);
  CHECK(b.get<field::FluidForce>()[i] == Vec3{0.1, 0.2, 0.3});
  Reader r2(buf);
  unpack_particle_into(a, 0, r2);
  CHECK(a.id[0] == 7);
  truncate(a, 1);
  CHECK(a.size() == 1);
  CHECK(a.get<field::Temperature>().size() == 1);
}

TEST_CASE("exchange: histories leave keyed by id pair, seen from the lower id, and come back") {
  using H = contact::ThesisLaw::History;
  using List = NeighborList<H>;
  using Entry = List::Entry;
  Bed bed;
  Solver<Dem> sol(bed.mt, bed.walls, bed.s);
  for (const auto& s : bed.specs) sol.add_particle(s);
  sol.run(2500);  // a settled bed: many lasting contacts with tangential history
  const auto& p = sol.particles();
  const auto& lists = sol.neighbors();
  std::vector<Entry> pairs, walls;
  histories_of(lists, p.id, [&](std::size_t i) { return p.id[i] == 5; }, pairs, walls);
  REQUIRE(!pairs.empty());
  for (const auto& e : pairs) {
    CHECK(e.first.first < e.first.second);
    CHECK((e.first.first == 5 || e.first.second == 5));
  }
  Buffer buf;
  pack_entries(pairs, buf);
  pack_entries(walls, buf);
  Reader r(buf);
  std::vector<Entry> back, back_w;
  unpack_entries(r, back);
  unpack_entries(r, back_w);
  CHECK(r.done());
  REQUIRE(back.size() == pairs.size());
  CHECK(std::memcmp(&back[0].second, &pairs[0].second, sizeof(H)) == 0);
  CHECK(back_w.size() == walls.size());
}

TEST_CASE("neighbor list: carried-in histories are restored for pairs the build lists") {
  using H = contact::ThesisLaw::History;
  using List = NeighborList<H>;
  Box box;
  box.hi = {1, 1, 1};
  std::vector<Vec3> x{{0.5, 0.5, 0.5}, {0.52, 0.5, 0.5}, {0.9, 0.9, 0.9}};
  std::vector<double> r{0.011, 0.011, 0.011}, im{1, 1, 1};
  std::vector<std::uint64_t> id{30, 10, 20};
  CellGrid g;
  g.build(box, x, 0.05);
  List l;
  H h{};
  h.tangential.disp = {1e-4, 2e-4, 0};
  // seen from the lower id 10: the slot of id 30 comes first, so it gets the flipped one
  l.carry({{{10, 30}, h}, {{10, 20}, h}}, {});
  l.build(box, Walls{}, x, r, im, id, g, 0.001);
  REQUIRE(l.pair_count() == 1);
  CHECK(l.carried_over() == 1);
  CHECK(std::memcmp(&l.history[0], &h, sizeof(H)) != 0);
  const H f = h.flipped();
  CHECK(std::memcmp(&l.history[0], &f, sizeof(H)) == 0);
}

TEST_CASE("neighbor list: ghost slots pair with owned ones only, never with each other or walls") {
  using List = NeighborList<contact::ThesisLaw::History>;
  Box box;
  std::vector<Vec3> x{{0.5, 0.5, 0.5}, {0.52, 0.5, 0.5}, {0.54, 0.5, 0.5}, {0.5, 0.001, 0.5}};
  std::vector<double> r(4, 0.011), im(4, 1.0);
  std::vector<std::uint64_t> id{0, 1, 2, 3};
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  CellGrid g;
  g.build(box, x, 0.05);
  List l;
  l.build(box, w, x, r, im, id, g, 0.001, 1);  // slot 0 owned, slots 1..3 ghosts
  CHECK(l.pair_count() == 1);                  // 0-1; 1-2 is ghost-ghost
  CHECK(l.wall_pair_count() == 0);             // slot 3 touches the floor but is a ghost
}

TEST_CASE("domain solver over SerialComm is the plain Solver, bit for bit") {
  Bed bed;
  Solver<Dem> ref(bed.mt, bed.walls, bed.s);
  for (const auto& s : bed.specs) ref.add_particle(s);
  DomainSolver<Dem> dom(SerialComm{}, bed.mt, bed.walls, bed.s, bed.specs);
  ref.run(500);
  dom.run(500);
  const Totals t = dom.totals();
  CHECK(t.particles == static_cast<std::int64_t>(bed.specs.size()));
  CHECK(t.kinetic_energy == ref.kinetic_energy());
  CHECK(t.contacts == static_cast<std::int64_t>(ref.contact_stats().contacts));
  const auto g = dom.gather();
  const auto& p = ref.particles();
  std::size_t same = 0;
  for (std::size_t i = 0; i < p.size(); ++i) same += g[p.id[i]].x == ref.settings().box.wrap(p.x[i]);
  CHECK(same == p.size());
}

TEST_CASE("domain solver over SerialComm: remove_if and add are the plain Solver's, bit for bit") {
  Bed bed;
  Solver<Dem> ref(bed.mt, bed.walls, bed.s);
  for (const auto& s : bed.specs) ref.add_particle(s);
  DomainSolver<Dem> dom(SerialComm{}, bed.mt, bed.walls, bed.s, bed.specs);
  auto low = [](const auto& p, std::size_t i) { return p.x[i].y < 0.012; };
  auto top = [](std::int64_t n) {
    std::vector<ParticleSpec> s;
    for (int k = 0; k < n; ++k)
      s.push_back({{0.007 + 0.0133 * (k % 6), 0.19 - 0.011 * (k / 36), 0.007 + 0.0133 * (k / 6 % 6)}, 0.0045});
    return s;
  };
  std::int64_t removed = 0;
  for (int c = 0; c < 3; ++c) {
    ref.run(300);
    dom.run(300);
    const auto& rp = ref.particles();
    const auto k = static_cast<std::int64_t>(ref.remove_if([&](std::size_t i) { return low(rp, i); }));
    CHECK(dom.remove_if(low) == k);
    std::vector<std::uint64_t> ids;
    for (const auto& s : top(k)) ids.push_back(ref.add_particle(s));
    CHECK(dom.add(top(k)) == ids);
    removed += k;
  }
  ref.run(300);
  dom.run(300);
  CHECK(removed > 0);
  const Totals t = dom.totals();
  CHECK(t.particles == static_cast<std::int64_t>(ref.size()));
  CHECK(t.kinetic_energy == ref.kinetic_energy());
  const auto& p = ref.particles();
  const auto& q = dom.local().particles();
  REQUIRE(q.size() == p.size());
  std::size_t same = 0;
  for (std::size_t i = 0; i < p.size(); ++i) same += q.id[i] == p.id[i] && q.x[i] == p.x[i] && q.v[i] == p.v[i];
  CHECK(same == p.size());
  // a refusal is the plain Solver's too: an added sphere far smaller than any present needs a
  // shorter dt than this one, and is refused before anything changes
  CHECK_THROWS_AS(dom.add({ParticleSpec{{0.04, 0.19, 0.04}, 1e-5}}), UnstableTimeStepError);
  CHECK(dom.owned() == p.size());
}

TEST_CASE("domain solver over SerialComm with gas is the plain gas Solver, bit for bit") {
  // one rank takes the coupling's serial path (no reduction, every particle mapped): the same
  // particles, the same gas fields, the same coupling report, bit for bit
  const test::GasBed bed(6);
  Solver<test::GasDem> ref(bed.mt, bed.walls, bed.s, bed.coupling());
  for (const auto& s : bed.specs) ref.add_particle(s);
  DomainSolver<test::GasDem> dom(SerialComm{}, bed.mt, bed.walls, bed.s, bed.coupling(), bed.specs);
  ref.run(400);
  dom.run(400);
  REQUIRE(ref.coupling().exchanges() == 21);  // at prepare, then every 20 steps
  CHECK(dom.local().coupling().exchanges() == 21);
  CHECK(dom.local().coupling().reduced_bytes() == 0);
  const auto& a = ref.gas();
  const auto& b = dom.local().gas();
  CHECK(a.pressure() == b.pressure());
  CHECK(a.face_velocity(0) == b.face_velocity(0));
  CHECK(a.face_velocity(1) == b.face_velocity(1));
  CHECK(a.void_fraction() == b.void_fraction());
  const auto& ra = ref.coupling().last_report();
  const auto& rb = dom.local().coupling().last_report();
  CHECK(ra.particle_force == rb.particle_force);
  CHECK(ra.gas_reaction == rb.gas_reaction);
  CHECK(ra.drag_of_cells == rb.drag_of_cells);
  CHECK(norm(ra.particle_force) > 0.0);
  const Totals t = dom.totals();
  CHECK(t.kinetic_energy == ref.kinetic_energy());
  const auto g = dom.gather();
  const auto& p = ref.particles();
  std::size_t same = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    same += g[p.id[i]].x == ref.settings().box.wrap(p.x[i]) && g[p.id[i]].v == p.v[i];
  CHECK(same == p.size());
  // the guard against drifting replicas sees one rank, and a checksum that follows the gas
  CHECK(dom.gas_replicas_agree());
  const auto h = dom.gas_checksum();
  dom.run(20);
  CHECK(dom.gas_checksum() != h);
}

struct Warm {  // heat on one rank: the plain Solver checkpoints the engine's state too
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction>;
};

TEMPLATE_TEST_CASE("domain solver over SerialComm: its checkpoint is the plain Solver's, a restart bit for bit", "", Dem,
                   Warm) {
  Bed bed;
  for (std::size_t k = 0; k < bed.specs.size(); ++k) bed.specs[k].temperature = 300.0 + 2.0 * static_cast<double>(k % 50);
  const std::string a = "domain_ck_serial_a.bin", b = "domain_ck_serial_b.bin";
  Solver<TestType> ref(bed.mt, bed.walls, bed.s);
  for (const auto& s : bed.specs) ref.add_particle(s);
  DomainSolver<TestType> dom(SerialComm{}, bed.mt, bed.walls, bed.s, bed.specs);
  ref.run(400);
  dom.run(400);
  io::save_checkpoint(a, ref);
  const std::size_t written = dom.save(b);
  CHECK(written == std::filesystem::file_size(b));
  auto bytes = [](const std::string& f) { return io::CheckpointReader::read_bytes(f); };
  CHECK(bytes(a) == bytes(b));  // byte for byte
  dom.run(300);
  DomainSolver<TestType> again(SerialComm{}, bed.mt, bed.walls, bed.s, {});
  again.load(b);
  again.run(300);
  const auto g = dom.gather(), h = again.gather();
  REQUIRE(g.size() == h.size());
  std::size_t same = 0;
  for (std::size_t k = 0; k < g.size(); ++k) same += g[k].id == h[k].id && g[k].x == h[k].x && g[k].v == h[k].v && g[k].w == h[k].w;
  CHECK(same == g.size());
  CHECK(again.totals().kinetic_energy == dom.totals().kinetic_energy);
  if constexpr (Solver<TestType>::has_heat)
    CHECK(again.local().particles().template get<field::Temperature>() ==
          dom.local().particles().template get<field::Temperature>());
  // another scene is refused naming the section, and leaves the solver as it was
  Settings other = bed.s;
  other.box.hi.y = 0.3;
  DomainSolver<TestType> wrong(SerialComm{}, bed.mt, bed.walls, other, {});
  try {
    wrong.load(b);
    FAIL("a checkpoint of another box was loaded");
  } catch (const CheckpointError& e) {
    CHECK(e.section() == "scene");
  }
  CHECK(wrong.totals().particles == 0);
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

TEST_CASE("domain solver: a bad decomposition is refused naming the parameter") {
  Bed bed;
  DomainOptions opt;
  opt.cuts = {0.0, 0.1, 0.2};  // two slabs for one rank
  CHECK_THROWS_AS((DomainSolver<Dem>(SerialComm{}, bed.mt, bed.walls, bed.s, bed.specs, opt)), ParameterError);
  DomainOptions ax;
  ax.axis = 3;
  CHECK_THROWS_AS((DomainSolver<Dem>(SerialComm{}, bed.mt, bed.walls, bed.s, bed.specs, ax)), ParameterError);
}
