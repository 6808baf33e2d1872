// SPDX-License-Identifier: MIT
// burden: Verlet neighbour lists (particle pairs and particle-wall pairs) with contact history.
// Lists hold every pair closer than the sum of radii plus a skin; they are rebuilt only when some
// particle has moved more than half the skin. History is keyed by the particles' permanent ids, so
// it survives rebuilds, sorting, insertion and removal: a pair's history is always kept as seen
// from its lower slot i (flipped when the slots' order and the ids' order disagree). SI units (m).
#pragma once
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "../boundary/box.hpp"
#include "../boundary/walls.hpp"
#include "cell_grid.hpp"

#if defined(BURDEN_WITH_OPENMP) && defined(_OPENMP)
#include <omp.h>
#define BURDEN_LIST_OMP 1
#else
#define BURDEN_LIST_OMP 0
#endif

namespace burden {

/// Storage for a per-contact history that may be empty: an empty History stores nothing.
template <class History, bool Stored = !std::is_empty_v<History>>
struct HistoryArray {
  std::vector<History> data;
  History& operator[](std::size_t k) noexcept { return data[k]; }
  void assign(std::size_t n) { data.assign(n, History{}); }
  static constexpr bool stored = true;
};
template <class History>
struct HistoryArray<History, false> {
  History dummy{};
  History& operator[](std::size_t) noexcept { return dummy; }
  void assign(std::size_t) {}
  static constexpr bool stored = false;
};

template <class History>
inline bool is_zero(const History& h) noexcept {
  if constexpr (std::is_empty_v<History>) {
    return true;
  } else {
    static_assert(std::is_trivially_copyable_v<History>);
    History z{};
    return std::memcmp(&h, &z, sizeof(History)) == 0;
  }
}

template <class History>
class NeighborList {
 public:
  static constexpr bool has_history = !std::is_empty_v<History>;

  // Particle pairs, half list in CSR form: partners of i are partner[offset[i] .. offset[i+1]).
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> partner;
  HistoryArray<History> history;
  // Particle-wall pairs, sorted by particle.
  std::vector<std::uint32_t> wall_particle;
  std::vector<std::uint32_t> wall_index;
  HistoryArray<History> wall_history;

  // Derived from offset and partner by index_pairs() after every build and load (never saved):
  // the owner i of each pair k, and the transpose, the pairs whose partner is j, in increasing k:
  // rev_pair[rev_offset[j] .. rev_offset[j+1]). They let the force loop run over pairs in any
  // grouping and then sum each particle's forces in one fixed order.
  std::vector<std::uint32_t> owner;
  std::vector<std::uint32_t> rev_offset;
  std::vector<std::uint32_t> rev_pair;

  std::size_t pair_count() const noexcept { return partner.size(); }
  std::size_t wall_pair_count() const noexcept { return wall_particle.size(); }
  std::uint64_t builds() const noexcept { return builds_; }

  /// Rebuild from scratch, carrying over the history of every pair still listed.
  /// `id` are permanent particle ids (history keys). The rows are searched on `threads` OpenMP
  /// threads in contiguous ranges and joined in row order: the list is the same on any count.
  void build(const Box& box, const Walls& walls, const std::vector<Vec3>& x,
             const std::vector<double>& radius, const std::vector<double>& inv_mass,
             const std::vector<std::uint64_t>& id, const CellGrid& grid, double skin,
             std::size_t owned = static_cast<std::size_t>(-1), int threads = 1) {
    // the old list stays whole until the new one is built: its histories are carried from it
    Old old;
    if constexpr (has_history) {
      old.offset.swap(offset);
      old.partner.swap(partner);
      old.history.swap(history.data);
      old.wall_particle.swap(wall_particle);
      old.wall_index.swap(wall_index);
      old.wall_history.swap(wall_history.data);
    }
    // slots from `owned` on are ghosts (parallel/): they pair with owned particles only
    const std::size_t n_own = std::min(owned, x.size());
    const std::size_t n = x.size();
    const NearestImage image(box);  // positions were wrapped just before the build
    offset.assign(n + 1, 0);
    const int team = BURDEN_LIST_OMP && n_own > 2048 ? std::max(1, threads) : 1;
    std::vector<Chunk> chunks(static_cast<std::size_t>(team));
    auto search = [&](Chunk& c, std::size_t r0, std::size_t r1) {
      c.partner.clear();
      c.wall_particle.clear();
      c.wall_index.clear();
      for (std::size_t i = r0; i < r1; ++i) {
        const std::size_t begin = c.partner.size();
        const Vec3 xi = x[i];
        const double ri = radius[i] + skin;
        const bool frozen_i = inv_mass[i] == 0.0;
        grid.for_each_near(grid.coord(xi), [&](std::uint32_t j) {
          if (j <= i) return;
          if (frozen_i && inv_mass[j] == 0.0) return;  // two frozen particles never interact
          const double cut = ri + radius[j];
          if (norm2(image(x[j] - xi)) < cut * cut) c.partner.push_back(j);
        });
        // deterministic, cache-friendlier order of partners
        std::sort(c.partner.begin() + static_cast<std::ptrdiff_t>(begin), c.partner.end());
        offset[i + 1] = static_cast<std::uint32_t>(c.partner.size() - begin);  // a count until the prefix sum
        if (frozen_i) continue;
        for (std::size_t k = 0; k < walls.count(); ++k)
          if (walls.hit(k, x[i], false).distance < radius[i] + skin) {
            c.wall_particle.push_back(static_cast<std::uint32_t>(i));
            c.wall_index.push_back(static_cast<std::uint32_t>(k));
          }
      }
    };
    auto range = [&](int t) {
      return std::pair{n_own * static_cast<std::size_t>(t) / static_cast<std::size_t>(team),
                       n_own * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(team)};
    };
#if BURDEN_LIST_OMP
#pragma omp parallel for schedule(static, 1) num_threads(team) if (team > 1)
#endif
    for (int t = 0; t < team; ++t) {
      const auto [r0, r1] = range(t);
      search(chunks[static_cast<std::size_t>(t)], r0, r1);
    }
    for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
    std::size_t walls_total = 0;
    for (const Chunk& c : chunks) walls_total += c.wall_particle.size();
    partner.resize(offset[n]);
    wall_particle.resize(walls_total);
    wall_index.resize(walls_total);
    {
      std::size_t w = 0;
      for (int t = 0; t < team; ++t) {
        const Chunk& c = chunks[static_cast<std::size_t>(t)];
        std::copy(c.partner.begin(), c.partner.end(), partner.begin() + offset[range(t).first]);
        std::copy(c.wall_particle.begin(), c.wall_particle.end(), wall_particle.begin() + static_cast<std::ptrdiff_t>(w));
        std::copy(c.wall_index.begin(), c.wall_index.end(), wall_index.begin() + static_cast<std::ptrdiff_t>(w));
        w += c.wall_particle.size();
      }
    }
    history.assign(partner.size());
    wall_history.assign(wall_particle.size());
    if constexpr (has_history) {
      restore(old, id, team);
      slot_id_ = id;  // the keys of the next build's carry; a list without history needs none
    }
    x_build_ = x;
    ++builds_;
    index_pairs();
  }

  /// Installs rows found elsewhere, for a list without history (the heat engine's near list,
  /// patched rather than rebuilt): `rows` offsets into `partners` (each row ascending, above its
  /// own slot), valid for the positions `x`. Swaps the three in, so the caller's vectors come
  /// back holding the old contents, to be reused.
  void assign(std::vector<std::uint32_t>& rows, std::vector<std::uint32_t>& partners, std::vector<Vec3>& x)
    requires(!has_history)
  {
    offset.swap(rows);
    partner.swap(partners);
    x_build_.swap(x);
    wall_particle.clear();
    wall_index.clear();
    history.assign(partner.size());
    wall_history.assign(0);
    ++builds_;
    index_pairs();
  }

  /// Rebuilds owner and the transpose from offset and partner (a counting sort: O(n + pairs)).
  void index_pairs() {
    const std::size_t n = offset.empty() ? 0 : offset.size() - 1;
    owner.resize(partner.size());
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) owner[k] = static_cast<std::uint32_t>(i);
    rev_offset.assign(n + 1, 0);
    for (const std::uint32_t j : partner) ++rev_offset[j + 1];
    for (std::size_t j = 0; j < n; ++j) rev_offset[j + 1] += rev_offset[j];
    rev_pair.resize(partner.size());
    std::vector<std::uint32_t> fill(rev_offset.begin(), rev_offset.end() - (n ? 1 : 0));
    for (std::size_t k = 0; k < partner.size(); ++k) rev_pair[fill[partner[k]]++] = static_cast<std::uint32_t>(k);
  }

  /// Positions at the last build: the solver rebuilds once some particle has moved more than half
  /// the skin from here (two such particles could otherwise meet unlisted).
  const std::vector<Vec3>& build_positions() const noexcept { return x_build_; }

  /// The slots' ids at the last build: the keys of the lists' pairs (particles may have been
  /// sorted, added or removed since).
  const std::vector<std::uint64_t>& build_ids() const noexcept { return slot_id_; }

  /// Number of history entries carried over by the last build (for tests and diagnostics).
  std::size_t carried_over() const noexcept { return carried_; }

  /// Checkpoints (io/checkpoint.hpp): the lists, their history and what the next build and the
  /// rebuild test need (the ids and positions of the last build), so a restart rebuilds exactly
  /// when an uninterrupted run would.
  template <class Out>
  void save(Out& out) const {
    out.put(offset, partner, wall_particle, wall_index, x_build_, slot_id_, builds_, static_cast<std::uint64_t>(carried_));
    if constexpr (HistoryArray<History>::stored) out.put(history.data, wall_history.data);
  }
  template <class In>
  void load(In& in) {
    std::uint64_t carried = 0;
    in.get(offset, partner, wall_particle, wall_index, x_build_, slot_id_, builds_, carried);
    carried_ = static_cast<std::size_t>(carried);
    if constexpr (HistoryArray<History>::stored) {
      in.get(history.data, wall_history.data);
      if (history.data.size() != partner.size() || wall_history.data.size() != wall_particle.size())
        in.fail("the contact history does not match the lists (" + std::to_string(history.data.size()) + " for " +
                std::to_string(partner.size()) + " pairs)");
    }
    if (offset.empty() ? !partner.empty() : offset.back() != partner.size())
      in.fail("the pair list's offsets do not match its " + std::to_string(partner.size()) + " partners");
    for (const std::uint32_t j : partner)
      if (j + 1 >= offset.size()) in.fail("a pair's partner " + std::to_string(j) + " is beyond the list's particles");
    index_pairs();
  }

  /// A pair's key: (lower id, higher id); a wall pair's: (particle id, wall index).
  using Key = std::pair<std::uint64_t, std::uint64_t>;
  using Entry = std::pair<Key, History>;
  /// Histories from elsewhere (a particle migrating in from another rank brings its pairs'),
  /// pair histories seen from the lower id: the next build restores those whose pair it lists.
  void carry(std::vector<Entry> pairs, std::vector<Entry> wall_pairs) {
    pending_.insert(pending_.end(), pairs.begin(), pairs.end());
    pending_walls_.insert(pending_walls_.end(), wall_pairs.begin(), wall_pairs.end());
  }

 private:

  /// One thread's rows of a build, joined in row order after.
  struct Chunk {
    std::vector<std::uint32_t> partner, wall_particle, wall_index;
  };
  /// The list as it was before a build (its rows are slot_id_'s slots).
  struct Old {
    std::vector<std::uint32_t> offset, partner, wall_particle, wall_index;
    std::vector<History> history, wall_history;
  };

  /// Each new pair's history from the old list, found through the ids: the pair (i, j) was
  /// listed in the old row of the lower of their old slots (rows are short: a scan), and its
  /// history was kept as seen from that row's particle; a particle-wall pair from the old wall
  /// pairs of i's old slot. Entries carried in from other ranks (carry()) fill what the old list
  /// lacks, the old list's own winning a duplicate. O(pairs), no sort: the rows on `team` threads.
  void restore(const Old& old, const std::vector<std::uint64_t>& id, int team) {
    (void)team;  // without OpenMP
    carried_ = 0;
    const std::size_t n_old = std::min(old.offset.empty() ? 0 : old.offset.size() - 1, slot_id_.size());
    constexpr std::uint32_t none = ~std::uint32_t{0};
    // ids are dense in practice (a counter from 0): a table from id to old slot; sparse ids go by a sort
    std::uint64_t id_max = 0;
    for (std::size_t a = 0; a < n_old; ++a) id_max = std::max(id_max, slot_id_[a]);
    const bool dense = n_old > 0 && id_max < 8 * (n_old + id.size()) + 1024;
    std::vector<std::uint32_t> slot_of;                             // dense: id -> old slot
    std::vector<std::pair<std::uint64_t, std::uint32_t>> sorted_ids;  // sparse: (id, old slot) by id
    if (dense) {
      slot_of.assign(static_cast<std::size_t>(id_max) + 1, none);
      for (std::size_t a = 0; a < n_old; ++a) slot_of[slot_id_[a]] = static_cast<std::uint32_t>(a);
    } else {
      for (std::size_t a = 0; a < n_old; ++a) sorted_ids.push_back({slot_id_[a], static_cast<std::uint32_t>(a)});
      std::sort(sorted_ids.begin(), sorted_ids.end());
    }
    auto old_slot = [&](std::uint64_t q) -> std::uint32_t {
      if (dense) return q <= id_max ? slot_of[static_cast<std::size_t>(q)] : none;
      auto it = std::lower_bound(sorted_ids.begin(), sorted_ids.end(), std::pair{q, std::uint32_t{0}});
      return it != sorted_ids.end() && it->first == q ? it->second : none;
    };
    // the old wall pairs of each old slot (sorted by particle already)
    std::vector<std::uint32_t> wall_row(n_old + 1, 0);
    for (const std::uint32_t a : old.wall_particle)
      if (a < n_old) ++wall_row[a + 1];
    for (std::size_t a = 0; a < n_old; ++a) wall_row[a + 1] += wall_row[a];
    // carried-in entries, sorted by key (a stable sort: the first of a duplicate wins)
    std::vector<Entry> pend = std::move(pending_), pend_walls = std::move(pending_walls_);
    pending_.clear();
    pending_walls_.clear();
    std::stable_sort(pend.begin(), pend.end(), [](auto& a, auto& b) { return a.first < b.first; });
    std::stable_sort(pend_walls.begin(), pend_walls.end(), [](auto& a, auto& b) { return a.first < b.first; });
    auto find = [](const std::vector<Entry>& v, const Key& k) -> const History* {
      auto it = std::lower_bound(v.begin(), v.end(), k, [](const auto& e, const Key& kk) { return e.first < kk; });
      return it != v.end() && it->first == k ? &it->second : nullptr;
    };
    const std::size_t n = offset.size() - 1;
    std::size_t carried = 0;
#if BURDEN_LIST_OMP
#pragma omp parallel for schedule(static) num_threads(team) if (team > 1) reduction(+ : carried)
#endif
    for (long li = 0; li < static_cast<long>(n); ++li) {
      const std::size_t i = static_cast<std::size_t>(li);
      if (offset[i] == offset[i + 1]) continue;
      const std::uint32_t oi = old_slot(id[i]);
      for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
        const std::uint32_t j = partner[k];
        const std::uint32_t oj = old_slot(id[j]);
        bool found = false;
        if (oi != none && oj != none) {
          const std::uint32_t a = std::min(oi, oj), b = std::max(oi, oj);
          const auto first = old.partner.begin() + old.offset[a], last = old.partner.begin() + old.offset[a + 1];
          const auto it = std::lower_bound(first, last, b);
          if (it != last && *it == b) {
            const History& h = old.history[static_cast<std::size_t>(it - old.partner.begin())];
            if (!is_zero(h)) {
              history[k] = a == oi ? h : h.flipped();  // kept as seen from row a's particle; now from slot i
              ++carried;
              found = true;
            }
          }
        }
        if (!found && !pend.empty())
          if (const History* h = find(pend, key(id[i], id[j]))) {  // seen from the lower id
            history[k] = id[i] < id[j] ? *h : h->flipped();
            ++carried;
          }
      }
    }
    for (std::size_t k = 0; k < wall_particle.size(); ++k) {
      const std::uint32_t oi = old_slot(id[wall_particle[k]]);
      bool found = false;
      if (oi != none)
        for (std::uint32_t q = wall_row[oi]; q < wall_row[oi + 1]; ++q)
          if (old.wall_index[q] == wall_index[k]) {
            if (!is_zero(old.wall_history[q])) {
              wall_history[k] = old.wall_history[q];
              ++carried;
              found = true;
            }
            break;
          }
      if (!found && !pend_walls.empty())
        if (const History* h = find(pend_walls, Key{id[wall_particle[k]], wall_index[k]})) {
          wall_history[k] = *h;
          ++carried;
        }
    }
    carried_ = carried;
  }

  static Key key(std::uint64_t a, std::uint64_t b) noexcept { return a < b ? Key{a, b} : Key{b, a}; }

  std::vector<Vec3> x_build_;
  std::vector<std::uint64_t> slot_id_;  // ids of the slots as they were at the last build
  std::vector<Entry> pending_, pending_walls_;  // carried in since the last build (parallel/)
  std::uint64_t builds_ = 0;
  std::size_t carried_ = 0;
};

}  // namespace burden
