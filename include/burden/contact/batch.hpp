// SPDX-License-Identifier: MIT
// burden: a contact law's histories moved between their stored form (one History per listed pair,
// doubles) and their lane form (one HistoryOf<Lane>: each member a lane vector), for the solver's
// vector pass and for tests that check it. No physics here; units are the histories' own (SI).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "../core/lanes.hpp"

namespace burden::contact {

/// Doubles in a stored history H1 (0 for an empty one). Both forms must be plain structs of the
/// same members, double in H1 and R in HR, so that member c of lane l is double c of pair l.
template <class R, class H1, class HR>
constexpr std::size_t history_doubles() {
  constexpr std::size_t n = std::is_empty_v<H1> ? 0 : sizeof(H1) / sizeof(double);
  static_assert(std::is_empty_v<H1> || (sizeof(H1) == n * sizeof(double) && std::is_trivially_copyable_v<H1>),
                "a contact history is a plain struct of doubles");
  static_assert(n == 0 || (sizeof(HR) == n * sizeof(R) && std::is_trivially_copyable_v<HR>),
                "a history's lane form holds the same members, one lane type each");
  return n;
}

namespace detail {
/// W rows of n doubles (row l: lane l's history) into the lane form, member c from column c.
template <class R, std::size_t n, class HR>
BURDEN_INLINE void rows_to_lanes(const double* buf, HR& out) noexcept {
  R comp[n];
  for (std::size_t c = 0; c < n; ++c) comp[c] = lanes::generate<R>([&](std::size_t l) { return buf[l * n + c]; });
  std::memcpy(static_cast<void*>(&out), comp, sizeof(HR));
}
/// The lane form back to W rows of n doubles, zero where not `keep`.
template <class R, std::size_t n, class HR, class M>
BURDEN_INLINE void lanes_to_rows(const HR& in, const M& keep, double* buf) noexcept {
  constexpr std::size_t W = lanes::width<R>;
  R comp[n];
  std::memcpy(comp, static_cast<const void*>(&in), sizeof(HR));
  alignas(64) double col[W];
  for (std::size_t c = 0; c < n; ++c) {
    lanes::store(lanes::select(keep, comp[c], 0.0), col);
    for (std::size_t l = 0; l < W; ++l) buf[l * n + c] = col[l];
  }
}
}  // namespace detail

/// Histories h[0 .. valid) into the lanes of out (lanes past `valid` get zero histories).
template <class R, class H1, class HR>
BURDEN_INLINE void load_lanes(const H1* h, std::size_t valid, HR& out) noexcept {
  constexpr std::size_t n = history_doubles<R, H1, HR>(), W = lanes::width<R>;
  if constexpr (n > 0) {
    double buf[W * n];
    if (valid == W) {  // a constant size: no call to memcpy
      std::memcpy(buf, h, W * sizeof(H1));
    } else {
      std::memcpy(buf, h, valid * sizeof(H1));
      for (std::size_t q = valid * n; q < W * n; ++q) buf[q] = 0.0;
    }
    detail::rows_to_lanes<R, n>(buf, out);
  }
}

/// The lanes of in back to h[0 .. valid): where `keep`, the lane's history; elsewhere a zero one
/// (a contact that opened starts afresh).
template <class R, class H1, class HR, class M>
BURDEN_INLINE void store_lanes(const HR& in, const M& keep, std::size_t valid, H1* h) noexcept {
  constexpr std::size_t n = history_doubles<R, H1, HR>(), W = lanes::width<R>;
  if constexpr (n > 0) {
    double buf[W * n];
    detail::lanes_to_rows<R, n>(in, keep, buf);
    if (valid == W) std::memcpy(static_cast<void*>(h), buf, W * sizeof(H1));
    else std::memcpy(static_cast<void*>(h), buf, valid * sizeof(H1));
  }
}

/// Histories h[idx[0]] .. h[idx[valid - 1]] into the lanes of out: the gather form of
/// load_lanes, for a batch of listed pairs that are not adjacent (lanes past `valid` get zero
/// histories).
template <class R, class H1, class HR>
BURDEN_INLINE void load_lanes(const H1* h, const std::uint32_t* idx, std::size_t valid, HR& out) noexcept {
  constexpr std::size_t n = history_doubles<R, H1, HR>(), W = lanes::width<R>;
  if constexpr (n > 0) {
    double buf[W * n];
    for (std::size_t l = 0; l < valid; ++l) std::memcpy(buf + l * n, &h[idx[l]], sizeof(H1));
    for (std::size_t q = valid * n; q < W * n; ++q) buf[q] = 0.0;
    detail::rows_to_lanes<R, n>(buf, out);
  }
}

/// The lanes of in back to h[idx[0]] .. h[idx[valid - 1]] (the scatter form of store_lanes):
/// where `keep`, the lane's history; elsewhere a zero one.
template <class R, class H1, class HR, class M>
BURDEN_INLINE void store_lanes(const HR& in, const M& keep, std::size_t valid, H1* h, const std::uint32_t* idx) noexcept {
  constexpr std::size_t n = history_doubles<R, H1, HR>(), W = lanes::width<R>;
  if constexpr (n > 0) {
    double buf[W * n];
    detail::lanes_to_rows<R, n>(in, keep, buf);
    for (std::size_t l = 0; l < valid; ++l) std::memcpy(static_cast<void*>(&h[idx[l]]), buf + l * n, sizeof(H1));
  }
}

/// Where m, a's lanes; elsewhere b's, member by member.
template <class R, class H1, class HR, class M>
BURDEN_INLINE HR select_lanes(const M& m, const HR& a, const HR& b) noexcept {
  constexpr std::size_t n = history_doubles<R, H1, HR>();
  if constexpr (n == 0) {
    return a;
  } else {
    R ca[n], cb[n];
    std::memcpy(ca, static_cast<const void*>(&a), sizeof(HR));
    std::memcpy(cb, static_cast<const void*>(&b), sizeof(HR));
    for (std::size_t c = 0; c < n; ++c) ca[c] = lanes::select(m, ca[c], cb[c]);
    HR o;
    std::memcpy(static_cast<void*>(&o), ca, sizeof(HR));
    return o;
  }
}

}  // namespace burden::contact
