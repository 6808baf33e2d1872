// SPDX-License-Identifier: MIT
// Test 8c: a list built on 2 threads is the list built on 1 (pairs, wall pairs, their order), and
// a rebuild carries every pair's history by the particles' ids, seen from the right side, after
// the slots were shuffled and particles removed, added and moved: on 1 and 2 threads alike, with
// dense ids (the id table) and sparse ones (the sorted fallback).
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

using namespace burden;

namespace {

/// A history whose value says which pair it was set for and from which side.
struct H {
  double from = 0, to = 0;  ///< the ids of the slot it is seen from and of the other
  H flipped() const { return {to, from}; }
};

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r, inv_mass;
  std::vector<std::uint64_t> id;
};

Cloud cloud(const Box& box, std::size_t n, std::uint64_t id_step, std::uint64_t seed) {
  Random rng(seed);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back({rng.uniform(box.lo.x, box.hi.x), rng.uniform(box.lo.y, box.hi.y), rng.uniform(box.lo.z, box.hi.z)});
    c.r.push_back(rng.uniform(0.004, 0.008));
    c.inv_mass.push_back(rng.uniform() < 0.05 ? 0.0 : 1.0);
    c.id.push_back(1 + id_step * i);
  }
  return c;
}

Walls box_walls() {
  Walls w;
  w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
  w.add(PlaneWall{{0, 0, 0}, {1, 0, 0}, 0});
  return w;
}

using List = NeighborList<H>;

List build(const Box& box, const Cloud& c, int threads, List list = {}) {
  CellGrid g;
  g.build(box, c.x, 2 * 0.008 + 0.002);
  list.build(box, box_walls(), c.x, c.r, c.inv_mass, c.id, g, 0.002, static_cast<std::size_t>(-1), threads);
  return list;
}

void same_lists(const List& a, const List& b) {
  CHECK(a.offset == b.offset);
  CHECK(a.partner == b.partner);
  CHECK(a.wall_particle == b.wall_particle);
  CHECK(a.wall_index == b.wall_index);
  REQUIRE(a.history.data.size() == b.history.data.size());
  for (std::size_t k = 0; k < a.history.data.size(); ++k) {
    CHECK(a.history.data[k].from == b.history.data[k].from);
    CHECK(a.history.data[k].to == b.history.data[k].to);
  }
  CHECK(a.carried_over() == b.carried_over());
}

}  // namespace

TEST_CASE("list build: 2 threads list what 1 does; histories carried by id through shuffles, removals and additions",
          "[neighbor][history]") {
  Box box;
  box.hi = {0.5, 0.3, 0.3};
  for (std::uint64_t id_step : {std::uint64_t{1}, std::uint64_t{1000003}}) {  // dense ids, then sparse
    INFO("ids 1 + " << id_step << " k");
    Cloud c = cloud(box, 9000, id_step, 7);
    List one = build(box, c, 1), two = build(box, c, 2);
    same_lists(one, two);
    REQUIRE(one.pair_count() > 9000);
    REQUIRE(one.wall_pair_count() > 100);
    // every pair's history: (id of its row's particle, id of the other); every third left zero
    std::map<std::pair<std::uint64_t, std::uint64_t>, bool> set;  // (lower, higher) -> set
    auto mark = [&](List& l) {
      std::size_t q = 0;
      for (std::size_t i = 0; i + 1 < l.offset.size(); ++i)
        for (std::uint32_t k = l.offset[i]; k < l.offset[i + 1]; ++k, ++q) {
          const std::uint64_t a = c.id[i], b = c.id[l.partner[k]];
          const bool on = q % 3 != 0;
          l.history.data[k] = on ? H{double(a), double(b)} : H{};
          set[{std::min(a, b), std::max(a, b)}] = on;
        }
      for (std::size_t k = 0; k < l.wall_pair_count(); ++k)
        l.wall_history.data[k] = k % 2 ? H{double(c.id[l.wall_particle[k]]), double(l.wall_index[k])} : H{};
    };
    mark(one);
    mark(two);
    const List walls_before = one;
    // shuffle the slots, drop every 7th particle, add 500 new ones, move all a little
    Cloud d;
    std::vector<std::size_t> order(c.x.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    Random rng(3);
    for (std::size_t k = order.size(); k > 1; --k) std::swap(order[k - 1], order[static_cast<std::size_t>(rng.uniform() * static_cast<double>(k)) % k]);
    for (std::size_t s : order) {
      if (c.id[s] % 7 == 3) continue;
      d.x.push_back(c.x[s] + Vec3{rng.uniform(-5e-4, 5e-4), rng.uniform(-5e-4, 5e-4), rng.uniform(-5e-4, 5e-4)});
      d.r.push_back(c.r[s]);
      d.inv_mass.push_back(c.inv_mass[s]);
      d.id.push_back(c.id[s]);
    }
    const Cloud extra = cloud(box, 500, id_step, 11);
    for (std::size_t k = 0; k < extra.x.size(); ++k) {
      d.x.push_back(extra.x[k]);
      d.r.push_back(extra.r[k]);
      d.inv_mass.push_back(1.0);
      d.id.push_back(1 + id_step * (9000 + k));  // ids never used before
    }
    for (auto& p : d.x) p = box.wrap(p);
    const List again1 = build(box, d, 1, one), again2 = build(box, d, 2, two);
    same_lists(again1, again2);
    // each pair listed again has its old history, seen from its new row's particle
    std::size_t expected = 0;
    for (std::size_t i = 0; i + 1 < again1.offset.size(); ++i)
      for (std::uint32_t k = again1.offset[i]; k < again1.offset[i + 1]; ++k) {
        const std::uint64_t a = d.id[i], b = d.id[again1.partner[k]];
        const auto it = set.find({std::min(a, b), std::max(a, b)});
        const H& h = again1.history.data[k];
        if (it != set.end() && it->second) {
          ++expected;
          CHECK(h.from == double(a));
          CHECK(h.to == double(b));
        } else {
          CHECK(h.from == 0);
          CHECK(h.to == 0);
        }
      }
    // wall pairs: by (id, wall)
    std::map<std::pair<std::uint64_t, std::uint32_t>, double> wall_set;
    for (std::size_t k = 0; k < walls_before.wall_pair_count(); ++k)
      if (walls_before.wall_history.data[k].from != 0)
        wall_set[{c.id[walls_before.wall_particle[k]], walls_before.wall_index[k]}] = walls_before.wall_history.data[k].from;
    for (std::size_t k = 0; k < again1.wall_pair_count(); ++k) {
      const auto it = wall_set.find({d.id[again1.wall_particle[k]], again1.wall_index[k]});
      if (it != wall_set.end()) {
        ++expected;
        CHECK(again1.wall_history.data[k].from == it->second);
      } else {
        CHECK(again1.wall_history.data[k].from == 0);
      }
    }
    CHECK(again1.carried_over() == expected);
    CHECK(expected > 1000);
  }
}
