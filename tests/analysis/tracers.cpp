// SPDX-License-Identifier: MIT
// analysis::Tracers: marked particles followed by id through moves, removals, reorderings and
// newcomers; summaries and maps by start position against counts done by hand; checkpoints.
#include <catch2/catch.hpp>

#include <burden/analysis/tracers.hpp>
#include <burden/core/particles.hpp>
#include <burden/io/checkpoint.hpp>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

using namespace burden;

namespace {
using Cold = Particles<type_list<>>;

// 16 spheres on a 4 x 4 lattice of 0.25 m in x-y (ids 100 + 4 j + i), z = 0.1
Cold lattice() {
  Cold p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i)
      p.push_back({0.125 + 0.25 * i, 0.125 + 0.25 * j, 0.1}, {}, {}, 0.03, 1.0, false, 0, std::uint64_t(100 + 4 * j + i));
  return p;
}
std::size_t index_of(const Cold& p, std::uint64_t id) {
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] == id) return i;
  FAIL("id " << id << " not in the store");
  return 0;
}
}  // namespace

TEST_CASE("Tracers: follow marked particles by id through moves, removals and reordering", "[analysis][tracers]") {
  Cold p = lattice();
  analysis::Tracers tr({true, true, false});  // z periodic: not counted
  tr.mark(p, 2.0);
  REQUIRE(tr.marked() == 16);
  CHECK(tr.mark_time() == 2.0);
  // the upper two rows sink by 0.3 m (plug flow), the lowest row's right half slides 0.02 m,
  // and every sphere jumps across the periodic depth (z counted nowhere)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i].y > 0.5) p.x[i].y -= 0.3;
    p.x[i].z += 0.2;
  }
  p.x[index_of(p, 102)].x += 0.02;
  p.x[index_of(p, 103)].x += 0.02;
  // the screws take 100 and 101 (swap_remove moves others to new indices); a charged newcomer
  // with a fresh id is not followed; the store is reordered
  p.swap_remove(index_of(p, 100));
  p.swap_remove(index_of(p, 101));
  p.push_back({0.5, 1.2, 0.1}, {}, {}, 0.03, 1.0, false, 0, 999);
  std::vector<std::uint32_t> order(p.size());
  std::iota(order.rbegin(), order.rend(), 0u);
  p.permute(order);
  tr.update(p, 5.0);
  CHECK(tr.update_time() == 5.0);

  const auto all = tr.summary(0.06);  // still: within one diameter
  CHECK(all.marked == 16);
  CHECK(all.left == 2);
  // still: 102 and 103 (slid 0.02 m) and row 1 (104-107, unmoved); rows 2-3 sank
  CHECK(all.still == 6);
  CHECK(all.still_share() == Approx(6.0 / 16).epsilon(1e-15));
  CHECK(all.left_share() == Approx(2.0 / 16).epsilon(1e-15));
  // present displacements sorted: 0 x4, 0.02 x2, 0.3 x8: 14 values, median between 7th and 8th
  CHECK(all.p50 == Approx(0.3).epsilon(1e-12));
  CHECK(all.p90 == Approx(0.3).epsilon(1e-12));
  for (std::size_t k = 0; k < tr.marked(); ++k) {
    if (tr.id(k) == 100 || tr.id(k) == 101) {
      CHECK(tr.left(k));
      CHECK(tr.left_at(k) == 5.0);
      CHECK(std::isnan(tr.displacement(k)));
    } else {
      CHECK_FALSE(tr.left(k));
    }
    if (tr.id(k) == 102) CHECK(tr.displacement(k) == Approx(0.02).epsilon(1e-12));
    if (tr.id(k) == 110) CHECK(tr.displacement(k) == Approx(0.3).epsilon(1e-12));
  }

  // a region of start positions: the floor row (y < 0.25)
  const analysis::Region floor{{0, 0, 0}, {1, 0.25, 1}};
  const auto f = tr.summary(0.06, &floor);
  CHECK(f.marked == 4);
  CHECK(f.left == 2);
  CHECK(f.still == 2);
  CHECK(f.p50 == Approx(0.02).epsilon(1e-12));
  // with a still distance of zero the sliding pair no longer counts
  CHECK(tr.summary(0.0, &floor).still == 0);

  // a later update: left stays at its first time; the z axis counted would see the 0.2 m jump
  tr.update(p, 6.0);
  for (std::size_t k = 0; k < tr.marked(); ++k)
    if (tr.left(k)) CHECK(tr.left_at(k) == 5.0);
  analysis::Tracers tz;  // all three axes
  Cold q = lattice();
  tz.mark(q, 0.0);
  for (auto& x : q.x) x.z += 0.2;
  tz.update(q, 1.0);
  CHECK(tz.summary(0.06).still == 0);
  CHECK(tz.summary(0.06).p50 == Approx(0.2).epsilon(1e-12));

  // marking only a region
  analysis::Tracers part({true, true, false});
  part.mark(lattice(), 0.0, &floor);
  CHECK(part.marked() == 4);
}

TEST_CASE("Tracers: maps by start position", "[analysis][tracers]") {
  Cold p = lattice();
  analysis::Tracers tr({true, true, false});
  tr.mark(p, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.x[i].x > 0.5) p.x[i].y -= 0.2;  // the right half sinks
  p.swap_remove(index_of(p, 100));
  tr.update(p, 1.0);
  // 2 x 2 cells over [0, 1]^2: each holds four start positions
  const auto cells = tr.map(2, 2, {0, 0, 0}, {1, 1, 0}, 0.06);
  REQUIRE(cells.size() == 4);
  CHECK(cells[0].summary.marked == 4);  // lower left: 100, 101, 104, 105
  CHECK(cells[0].summary.left == 1);
  CHECK(cells[0].summary.still == 3);
  CHECK(cells[0].summary.p50 == 0.0);
  CHECK(cells[1].summary.still == 0);   // lower right sank
  CHECK(cells[1].summary.p50 == Approx(0.2).epsilon(1e-12));
  CHECK(cells[2].summary.still == 4);   // upper left
  CHECK(cells[3].summary.marked == 4);
  CHECK(cells[3].summary.still == 0);
  CHECK(cells[1].x_lo == 0.5);
  CHECK(cells[1].x_hi == 1.0);
  CHECK(cells[2].y_lo == 0.5);
  // start positions outside the grid are left out; an empty cell has NaN quantiles
  const auto wide = tr.map(4, 1, {0, 0, 0}, {2, 0.25, 0}, 0.06);
  CHECK(wide[0].summary.marked == 2);
  CHECK(wide[1].summary.marked == 2);
  CHECK(wide[2].summary.marked == 0);
  CHECK(std::isnan(wide[2].summary.p50));
  CHECK(wide[2].summary.still_share() == 0.0);
  CHECK_THROWS_WITH(tr.map(0, 2, {0, 0, 0}, {1, 1, 0}, 0.06), Catch::Contains("tracers.map nx"));
  CHECK_THROWS_WITH(tr.map(2, 2, {0, 0, 0}, {0, 1, 0}, 0.06), Catch::Contains("tracers.map hi.x"));
  CHECK_THROWS_WITH(tr.summary(-1.0), Catch::Contains("tracers.still"));
  CHECK_THROWS_WITH(tr.update(p, 0.5), Catch::Contains("tracers.update t"));
  CHECK_THROWS_WITH(tr.mark(p, NAN), Catch::Contains("tracers.mark t"));
}

TEST_CASE("Tracers: a checkpoint goes on as the original", "[analysis][tracers]") {
  Cold p = lattice();
  analysis::Tracers a({true, true, false});
  a.mark(p, 1.0);
  for (auto& x : p.x) x.y -= 0.01;
  p.swap_remove(index_of(p, 107));
  a.update(p, 2.0);
  io::SectionOut out;
  a.save(out);
  analysis::Tracers b({true, true, false});
  b.mark(lattice(), 0.0);  // replaced by the load
  io::SectionIn in("mem", "tracers", out.bytes().data(), out.bytes().size());
  b.load(in);
  CHECK_NOTHROW(in.finish());
  CHECK(b.marked() == 16);
  CHECK(b.mark_time() == 1.0);
  CHECK(b.update_time() == 2.0);
  for (auto& x : p.x) x.y -= 0.05;
  p.swap_remove(index_of(p, 112));
  a.update(p, 3.0);
  b.update(p, 3.0);
  const auto sa = a.summary(0.05), sb = b.summary(0.05);
  CHECK(sb.left == 2);
  CHECK(sb.left == sa.left);
  CHECK(sb.still == sa.still);
  CHECK(sb.p50 == sa.p50);
  for (std::size_t k = 0; k < a.marked(); ++k) {
    CHECK(b.id(k) == a.id(k));
    CHECK(b.left(k) == a.left(k));
    if (a.left(k)) CHECK(b.left_at(k) == a.left_at(k));  // 107 at 2 s, 112 at 3 s
  }
  io::SectionOut again, original;
  b.save(again);
  a.save(original);
  CHECK(again.bytes() == original.bytes());
  // another axis set, or a truncated section, is refused by name
  analysis::Tracers c;  // x, y and z
  io::SectionIn in2("mem", "tracers", again.bytes().data(), again.bytes().size());
  CHECK_THROWS_WITH(c.load(in2), Catch::Contains("other axes"));
  io::SectionIn cut("mem", "tracers", again.bytes().data(), again.bytes().size() / 2);
  CHECK_THROWS_WITH(b.load(cut), Catch::Contains("section 'tracers'") && Catch::Contains("truncated"));
}
