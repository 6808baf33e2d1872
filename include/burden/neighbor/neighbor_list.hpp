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
  /// `id` are permanent particle ids (history keys).
  void build(const Box& box, const Walls& walls, const std::vector<Vec3>& x,
             const std::vector<double>& radius, const std::vector<double>& inv_mass,
             const std::vector<std::uint64_t>& id, const CellGrid& grid, double skin,
             std::size_t owned = static_cast<std::size_t>(-1)) {
    std::vector<std::pair<Key, History>> old_pairs, old_walls;
    if constexpr (has_history) {
      collect(old_pairs, old_walls);
    }
    // slots from `owned` on are ghosts (parallel/): they pair with owned particles only
    const std::size_t n_own = std::min(owned, x.size());
    const std::size_t n = x.size();
    const NearestImage image(box);  // positions were wrapped just before the build
    offset.assign(n + 1, 0);
    partner.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (i >= n_own) { offset[i + 1] = offset[i]; continue; }
      const Vec3 xi = x[i];
      const double ri = radius[i] + skin;
      const bool frozen_i = inv_mass[i] == 0.0;
      grid.for_each_near(grid.coord(xi), [&](std::uint32_t j) {
        if (j <= i) return;
        if (frozen_i && inv_mass[j] == 0.0) return;  // two frozen particles never interact
        const double cut = ri + radius[j];
        if (norm2(image(x[j] - xi)) < cut * cut) partner.push_back(j);
      });
      // deterministic, cache-friendlier order of partners
      std::sort(partner.begin() + offset[i], partner.end());
      offset[i + 1] = static_cast<std::uint32_t>(partner.size());
    }
    wall_particle.clear();
    wall_index.clear();
    for (std::size_t i = 0; i < n_own; ++i) {
      if (inv_mass[i] == 0.0) continue;
      for (std::size_t k = 0; k < walls.count(); ++k)
        if (walls.hit(k, x[i], false).distance < radius[i] + skin) {
          wall_particle.push_back(static_cast<std::uint32_t>(i));
          wall_index.push_back(static_cast<std::uint32_t>(k));
        }
    }
    history.assign(partner.size());
    wall_history.assign(wall_particle.size());
    if constexpr (has_history) {
      restore(old_pairs, old_walls, id);
    }
    x_build_ = x;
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

  void collect(std::vector<std::pair<Key, History>>& pairs, std::vector<std::pair<Key, History>>& wl) {
    // The old list refers to the slots as they were at the last build, whose ids slot_id_ kept:
    // particles may have been sorted, added or removed since.
    const std::size_t n = std::min(offset.empty() ? 0 : offset.size() - 1, slot_id_.size());
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k)
        if (!is_zero(history[k])) {
          // stored as seen from the lower id
          const bool ordered = slot_id_[i] < slot_id_[partner[k]];
          pairs.push_back({key(slot_id_[i], slot_id_[partner[k]]), ordered ? history[k] : history[k].flipped()});
        }
    for (std::size_t k = 0; k < wall_particle.size(); ++k)
      if (!is_zero(wall_history[k])) wl.push_back({Key{slot_id_[wall_particle[k]], wall_index[k]}, wall_history[k]});
    // carried-in entries go last: a stable sort keeps this list's own first for a duplicate key
    pairs.insert(pairs.end(), pending_.begin(), pending_.end());
    wl.insert(wl.end(), pending_walls_.begin(), pending_walls_.end());
    pending_.clear();
    pending_walls_.clear();
    std::stable_sort(pairs.begin(), pairs.end(), [](auto& a, auto& b) { return a.first < b.first; });
    std::stable_sort(wl.begin(), wl.end(), [](auto& a, auto& b) { return a.first < b.first; });
  }

  void restore(const std::vector<std::pair<Key, History>>& pairs, const std::vector<std::pair<Key, History>>& wl,
               const std::vector<std::uint64_t>& id) {
    carried_ = 0;
    auto find = [](const auto& v, const Key& k) -> const History* {
      auto it = std::lower_bound(v.begin(), v.end(), k, [](const auto& e, const Key& kk) { return e.first < kk; });
      return it != v.end() && it->first == k ? &it->second : nullptr;
    };
    if (!pairs.empty()) {
      const std::size_t n = offset.size() - 1;
      for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k)
          if (const History* h = find(pairs, key(id[i], id[partner[k]]))) {
            history[k] = id[i] < id[partner[k]] ? *h : h->flipped();  // now seen from slot i
            ++carried_;
          }
    }
    if (!wl.empty())
      for (std::size_t k = 0; k < wall_particle.size(); ++k)
        if (const History* h = find(wl, Key{id[wall_particle[k]], wall_index[k]})) { wall_history[k] = *h; ++carried_; }
    slot_id_ = id;
  }

  static Key key(std::uint64_t a, std::uint64_t b) noexcept { return a < b ? Key{a, b} : Key{b, a}; }

  std::vector<Vec3> x_build_;
  std::vector<std::uint64_t> slot_id_;  // ids of the slots as they were at the last build
  std::vector<Entry> pending_, pending_walls_;  // carried in since the last build (parallel/)
  std::uint64_t builds_ = 0;
  std::size_t carried_ = 0;
};

}  // namespace burden
