// SPDX-License-Identifier: MIT
// Test 8a: the Verlet list holds exactly the pairs a brute-force O(N^2) search finds within
// R_i + R_j + skin, for random polydisperse particles with 0, 1 and 3 periodic axes, periodic
// axes only 2 or 3 cells wide, particles beyond the box along bounded axes, and frozen particles.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <algorithm>
#include <set>
#include <utility>
#include <vector>

using namespace burden;

namespace {
using PairSet = std::set<std::pair<std::uint64_t, std::uint64_t>>;

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r, inv_mass;
  std::vector<std::uint64_t> id;
};

/// n particles of radius in [r_lo, r_hi] uniformly in the box; along bounded axes some lie up to
/// 2 r_hi outside it.
Cloud random_cloud(const Box& box, std::size_t n, double r_lo, double r_hi, std::uint64_t seed) {
  Random rng(seed);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const double out = box.periodic[k] ? 0.0 : 2 * r_hi;
      p[k] = rng.uniform(box.lo[k] - out, box.hi[k] + out);
    }
    c.x.push_back(box.wrap(p));
    c.r.push_back(rng.uniform(r_lo, r_hi));
    c.inv_mass.push_back(rng.uniform() < 0.1 ? 0.0 : 1.0);  // some frozen
    c.id.push_back(1000 + 7 * i);                            // ids are not slots
  }
  return c;
}

PairSet brute_force(const Box& box, const std::vector<Vec3>& x, const std::vector<double>& r,
                    const std::vector<double>& inv_mass, const std::vector<std::uint64_t>& id, double skin) {
  PairSet s;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      if (inv_mass[i] == 0.0 && inv_mass[j] == 0.0) continue;
      const double cut = r[i] + r[j] + skin;
      if (norm2(box.separation(x[i], x[j])) < cut * cut) s.insert({std::min(id[i], id[j]), std::max(id[i], id[j])});
    }
  return s;
}

template <class List>
PairSet listed(const List& l, const std::vector<std::uint64_t>& id) {
  PairSet s;
  for (std::size_t i = 0; i + 1 < l.offset.size(); ++i)
    for (std::uint32_t k = l.offset[i]; k < l.offset[i + 1]; ++k) {
      const std::uint64_t a = id[i], b = id[l.partner[k]];
      const bool fresh = s.insert({std::min(a, b), std::max(a, b)}).second;
      CHECK(fresh);  // each pair once
    }
  return s;
}

struct Case {
  const char* name;
  Vec3 lo, hi;
  std::array<bool, 3> periodic;
  std::size_t n;
};
}  // namespace

TEST_CASE("Verlet list equals brute force (NeighborList + CellGrid)", "[neighbor]") {
  const double r_lo = 0.004, r_hi = 0.012, skin = 0.002;
  const double cell = 2 * r_hi + skin;  // 0.026
  const std::vector<Case> cases{
      {"bounded", {0, 0, 0}, {0.3, 0.2, 0.25}, {false, false, false}, 800},
      {"periodic x", {0, 0, 0}, {0.3, 0.2, 0.25}, {true, false, false}, 800},
      {"periodic xyz", {-0.1, 0, 0.05}, {0.2, 0.2, 0.3}, {true, true, true}, 800},
      {"periodic x with 2 cells", {0, 0, 0}, {2.5 * cell, 0.3, 0.3}, {true, false, false}, 400},
      {"periodic x, y with 3 and 2 cells, z bounded", {0, 0, 0}, {3.5 * cell, 2.2 * cell, 0.3}, {true, true, false}, 300},
      {"periodic xyz with 2, 3, 3 cells", {0, 0, 0}, {2.1 * cell, 3.2 * cell, 3.9 * cell}, {true, true, true}, 300},
  };
  std::uint64_t seed = 1;
  for (const Case& c : cases) {
    Box box{c.lo, c.hi, c.periodic};
    const Cloud cl = random_cloud(box, c.n, r_lo, r_hi, seed++);
    CellGrid grid;
    grid.build(box, cl.x, cell);
    NeighborList<contact::NoHistory> list;
    list.build(box, Walls{}, cl.x, cl.r, cl.inv_mass, cl.id, grid, skin);
    const PairSet want = brute_force(box, cl.x, cl.r, cl.inv_mass, cl.id, skin);
    const PairSet got = listed(list, cl.id);
    const auto d = grid.dims();
    INFO(c.name << ": grid " << d[0] << " x " << d[1] << " x " << d[2] << ", brute force " << want.size()
                << " pairs, list " << got.size());
    CHECK(want.size() > c.n / 4);  // dense enough to mean something
    CHECK(got == want);
  }
}

TEST_CASE("Solver's Verlet list equals brute force, before and after running", "[neighbor]") {
  using M = struct { using contact = contact::Law<contact::HertzDamped>; };
  const std::vector<Case> cases{
      {"bounded", {0, 0, 0}, {0.3, 0.2, 0.25}, {false, false, false}, 600},
      {"periodic z", {0, 0, 0}, {0.3, 0.2, 0.25}, {false, false, true}, 600},
      {"periodic xyz, 2 x 3 x 4 cells", {0, 0, 0}, {0.055, 0.08, 0.11}, {true, true, true}, 120},
  };
  std::uint64_t seed = 11;
  for (const Case& c : cases) {
    Settings s;
    s.box = Box{c.lo, c.hi, c.periodic};
    s.gravity = {0, 0, 0};
    s.dt = 2e-5;
    s.skin = 0.002;
    s.max_initial_overlap = 1.0;  // random placement: deep overlaps allowed here
    s.sort_every = 1;
    s.check_time_step = false;
    MaterialTable mt;
    Material m;
    m.restitution = 0.3;
    mt.add(m);
    Solver<M> sol(mt, Walls{}, s);
    Random rng(seed++);
    std::vector<Vec3> xs;
    std::vector<double> rs;
    while (xs.size() < c.n) {
      Vec3 x;
      for (int k = 0; k < 3; ++k) x[k] = rng.uniform(c.lo[k], c.hi[k]);
      const double r = rng.uniform(0.004, 0.012);
      bool ok = true;  // overlaps up to half the smaller radius
      for (std::size_t j = 0; j < xs.size() && ok; ++j)
        ok = rs[j] + r - norm(s.box.separation(x, xs[j])) < 0.5 * std::min(r, rs[j]);
      if (!ok) continue;
      xs.push_back(x);
      rs.push_back(r);
      sol.add_particle({x, r, 0, {rng.normal(), rng.normal(), rng.normal()}, {}, rng.uniform() < 0.1});
    }
    sol.prepare();
    const auto& p = sol.particles();
    {
      const PairSet want = brute_force(s.box, p.x, p.radius, p.inv_mass, p.id, sol.skin());
      const PairSet got = listed(sol.neighbors(), p.id);
      INFO(c.name << ": brute force " << want.size() << ", list " << got.size());
      CHECK(got == want);
    }
    // After running, the list is from the last rebuild; every pair now in contact must be in it.
    const std::uint64_t builds0 = sol.neighbors().builds();
    sol.run(200);
    const PairSet contacts = brute_force(s.box, p.x, p.radius, p.inv_mass, p.id, 0.0);
    const PairSet got = listed(sol.neighbors(), p.id);
    INFO(c.name << ": " << sol.neighbors().builds() - builds0 << " rebuilds, " << contacts.size() << " contacts");
    CHECK(sol.neighbors().builds() - builds0 >= 3);
    CHECK(std::includes(got.begin(), got.end(), contacts.begin(), contacts.end()));
  }
}
