// SPDX-License-Identifier: MIT
// burden: particles and contact histories as bytes, for migration and ghosts between ranks.
// A particle record is every array of the store (core and policy fields, id included) in the
// store's own order, so a field a policy adds travels without a line here. A history record is
// the id-pair key and the history as seen from the lower id: it means the same on every rank.
#pragma once
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "../core/vec3.hpp"
#include "../neighbor/neighbor_list.hpp"
#include "comm.hpp"

namespace burden::parallel {

/// Appends trivially copyable values to a buffer and reads them back in order.
class Writer {
 public:
  explicit Writer(Buffer& b) : b_(b) {}
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t at = b_.size();
    b_.resize(at + sizeof(T));
    std::memcpy(b_.data() + at, &v, sizeof(T));
  }

 private:
  Buffer& b_;
};

class Reader {
 public:
  explicit Reader(const Buffer& b) : b_(b) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    if (at_ + sizeof(T) > b_.size()) throw std::runtime_error("burden: parallel::Reader: truncated buffer");
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  bool done() const noexcept { return at_ >= b_.size(); }

 private:
  const Buffer& b_;
  std::size_t at_ = 0;
};

/// Bytes of one particle record of store type P.
template <class P>
std::size_t record_bytes() {
  std::size_t n = 0;
  P probe;
  probe.for_each_array([&n](auto& a) { n += sizeof(typename std::remove_reference_t<decltype(a)>::value_type); });
  return n;
}

/// Append slot i of the store to the buffer, every array, with `shift` added to its position
/// (a periodic image).
template <class P>
void pack_particle(P& p, std::size_t i, Buffer& b, const Vec3& shift = {}) {
  Writer w(b);
  const Vec3 x0 = p.x[i];
  p.x[i] += shift;
  p.for_each_array([&](auto& a) { w.put(a[i]); });
  p.x[i] = x0;
}

/// Read one particle record and append it to the store; returns its slot.
template <class P>
std::size_t unpack_particle(P& p, Reader& r) {
  p.for_each_array([&](auto& a) {
    using T = typename std::remove_reference_t<decltype(a)>::value_type;
    a.push_back(r.template get<T>());
  });
  return p.size() - 1;
}

/// Read one particle record into existing slot i (a ghost's refresh).
template <class P>
void unpack_particle_into(P& p, std::size_t i, Reader& r) {
  p.for_each_array([&](auto& a) {
    using T = typename std::remove_reference_t<decltype(a)>::value_type;
    a[i] = r.template get<T>();
  });
}

/// Drop every slot from n on (never grows the store).
template <class P>
void truncate(P& p, std::size_t n) {
  p.for_each_array([n](auto& a) {
    if (n < a.size()) a.erase(a.begin() + static_cast<std::ptrdiff_t>(n), a.end());
  });
}

/// The histories of the pairs of neighbour list `lists` that touch a particle for which
/// `leaving(slot)` is true, as (id-pair key, history seen from the lower id), and its wall pairs'
/// as ((id, wall), history). Only non-zero histories: a zero one is a fresh contact anyway.
/// `id` must be the slots' ids at the list's last build.
template <class List, class Leaving>
void histories_of(const List& lists, const std::vector<std::uint64_t>& id, Leaving&& leaving,
                  std::vector<typename List::Entry>& pairs, std::vector<typename List::Entry>& walls) {
  if constexpr (List::has_history) {
    auto& L = const_cast<List&>(lists);  // HistoryArray has no const operator[]
    const std::size_t n = lists.offset.empty() ? 0 : lists.offset.size() - 1;
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = lists.offset[i]; k < lists.offset[i + 1]; ++k) {
        const std::uint32_t j = lists.partner[k];
        if (!(leaving(i) || leaving(j)) || is_zero(L.history[k])) continue;
        const bool ordered = id[i] < id[j];
        pairs.push_back({ordered ? typename List::Key{id[i], id[j]} : typename List::Key{id[j], id[i]},
                         ordered ? L.history[k] : L.history[k].flipped()});
      }
    for (std::size_t k = 0; k < lists.wall_pair_count(); ++k) {
      const std::uint32_t i = lists.wall_particle[k];
      if (leaving(i) && !is_zero(L.wall_history[k]))
        walls.push_back({typename List::Key{id[i], lists.wall_index[k]}, L.wall_history[k]});
    }
  }
}

template <class Entry>
void pack_entries(const std::vector<Entry>& e, Buffer& b) {
  Writer w(b);
  w.put(static_cast<std::uint64_t>(e.size()));
  for (const auto& x : e) { w.put(x.first.first); w.put(x.first.second); w.put(x.second); }
}

template <class Entry>
void unpack_entries(Reader& r, std::vector<Entry>& e) {
  const auto n = r.template get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n; ++k) {
    Entry x;
    x.first.first = r.template get<std::uint64_t>();
    x.first.second = r.template get<std::uint64_t>();
    x.second = r.template get<typename Entry::second_type>();
    e.push_back(x);
  }
}

}  // namespace burden::parallel
