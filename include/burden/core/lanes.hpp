// SPDX-License-Identifier: MIT
// burden: SIMD lanes for the contact kernels. A kernel is written once as a template over its
// number type R and instantiated with R = double (one contact; walls, tests, the scalar path) and
// with R = Lane (one contact per lane: 8 with AVX-512, 4 with AVX2, 2 with SSE2). What the kernels
// may use on R is listed here: arithmetic, comparisons giving mask_t<R>, and the functions below.
// No unit of its own: lanes carry whatever quantity the kernel computes, in SI.
//
// The layer is GCC's std::experimental::simd (Parallelism TS v2, libstdc++ 11 and later): no
// dependency, and its native ABI follows -march, so a build without -march=native gets SSE2's two
// lanes and -march=native on an AVX-512 machine eight (docs/performance.md measures it against
// xsimd and Highway). Define BURDEN_SIMD=0 to build the scalar path only; a standard library
// without the TS (libc++) gets it too.
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>

#include "vec3.hpp"

#ifndef BURDEN_SIMD
#if defined(__has_include)
#if __has_include(<experimental/simd>) && defined(__GLIBCXX__)
#define BURDEN_SIMD 1
#endif
#endif
#endif
#ifndef BURDEN_SIMD
#define BURDEN_SIMD 0
#endif

#if BURDEN_SIMD
#include <experimental/simd>
#endif

// GCC 12's AVX-512 intrinsics (sqrt, extract) start from an undefined register that
// -W(maybe-)uninitialized reports wherever they are inlined: a false positive of the compiler's
// own header, silenced for the functions below only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace burden::lanes {

#if BURDEN_SIMD
namespace stdx = std::experimental;
/// The widest vector of doubles the target has.
using Lane = stdx::native_simd<double>;
#else
using Lane = double;
#endif

/// Lanes of R: 1 for double.
template <class R>
inline constexpr std::size_t width = 1;
#if BURDEN_SIMD
template <class T, class Abi>
inline constexpr std::size_t width<stdx::simd<T, Abi>> = stdx::simd<T, Abi>::size();
#endif

/// The mask a comparison of two R gives: bool for double.
template <class R>
using mask_t = decltype(std::declval<R>() < std::declval<R>());

// ---- double: the plain scalar meaning ----
BURDEN_INLINE double select(bool m, double a, double b) noexcept { return m ? a : b; }
BURDEN_INLINE double sqrt(double a) noexcept { return std::sqrt(a); }
BURDEN_INLINE double exp(double a) noexcept { return std::exp(a); }
BURDEN_INLINE double max(double a, double b) noexcept { return a < b ? b : a; }  // std::max
BURDEN_INLINE double min(double a, double b) noexcept { return b < a ? b : a; }  // std::min
BURDEN_INLINE bool any(bool m) noexcept { return m; }
BURDEN_INLINE bool all(bool m) noexcept { return m; }
BURDEN_INLINE std::size_t count(bool m) noexcept { return m ? 1 : 0; }
BURDEN_INLINE double hmax(double a) noexcept { return a; }
BURDEN_INLINE double lane(double a, std::size_t) noexcept { return a; }
/// The mask as bits, lane l at bit l.
BURDEN_INLINE unsigned bits(bool m) noexcept { return m ? 1u : 0u; }

#if BURDEN_SIMD
// ---- SIMD: the same names; the scalar arguments of select/max/min are broadcast ----
template <class T, class A>
using simd_ = stdx::simd<T, A>;
template <class T, class A>
BURDEN_INLINE simd_<T, A> select(const stdx::simd_mask<T, A>& m, const std::type_identity_t<simd_<T, A>>& a,
                                 std::type_identity_t<simd_<T, A>> b) noexcept {
  stdx::where(m, b) = a;
  return b;
}
template <class T, class A>
BURDEN_INLINE simd_<T, A> sqrt(const simd_<T, A>& a) noexcept { return stdx::sqrt(a); }
template <class T, class A>
BURDEN_INLINE simd_<T, A> exp(const simd_<T, A>& a) noexcept { return stdx::exp(a); }
template <class T, class A>
BURDEN_INLINE simd_<T, A> max(const simd_<T, A>& a, const std::type_identity_t<simd_<T, A>>& b) noexcept {
  return stdx::max(a, b);
}
template <class T, class A>
BURDEN_INLINE simd_<T, A> min(const simd_<T, A>& a, const std::type_identity_t<simd_<T, A>>& b) noexcept {
  return stdx::min(a, b);
}
template <class T, class A>
BURDEN_INLINE bool any(const stdx::simd_mask<T, A>& m) noexcept { return stdx::any_of(m); }
template <class T, class A>
BURDEN_INLINE bool all(const stdx::simd_mask<T, A>& m) noexcept { return stdx::all_of(m); }
template <class T, class A>
BURDEN_INLINE std::size_t count(const stdx::simd_mask<T, A>& m) noexcept {
  return static_cast<std::size_t>(stdx::popcount(m));
}
template <class T, class A>
BURDEN_INLINE T hmax(const simd_<T, A>& a) noexcept { return stdx::hmax(a); }
template <class T, class A>
BURDEN_INLINE T lane(const simd_<T, A>& a, std::size_t l) noexcept { return a[l]; }
template <class T, class A>
BURDEN_INLINE unsigned bits(const stdx::simd_mask<T, A>& m) noexcept {
  static_assert(simd_<T, A>::size() <= 32, "a mask of at most 32 lanes");
  unsigned b = 0;
  for (std::size_t l = 0; l < simd_<T, A>::size(); ++l) b |= static_cast<unsigned>(static_cast<bool>(m[l])) << l;
  return b;
}
#endif

/// Componentwise select of two vectors: a where m, else b.
template <class R, class M>
BURDEN_INLINE BasicVec3<R> select(const M& m, const BasicVec3<R>& a, const BasicVec3<R>& b) noexcept {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

/// R filled lane by lane from f(l), l = 0 .. width - 1 (a gather).
template <class R, class F>
BURDEN_INLINE R generate(F&& f) noexcept {
  if constexpr (std::is_same_v<R, double>) {
    return f(std::size_t{0});
  }
#if BURDEN_SIMD
  else {
    // through a buffer: the TS's generator constructor is a function GCC 12 does not always inline
    alignas(stdx::memory_alignment_v<R>) double buf[width<R>];
    for (std::size_t l = 0; l < width<R>; ++l) buf[l] = f(l);
    return R(buf, stdx::vector_aligned);
  }
#endif
}

/// Stores width<R> contiguous doubles to p (no alignment assumed).
template <class R>
BURDEN_INLINE void store(const R& a, double* p) noexcept {
  if constexpr (std::is_same_v<R, double>) *p = a;
#if BURDEN_SIMD
  else a.copy_to(p, stdx::element_aligned);
#endif
}

/// Doubles per lane vector this CPU runs, read at run time (x86: 8 with AVX-512F, 4 with AVX, else
/// 2; elsewhere what the build compiled). Beside width<Lane>, what the build compiled, it says
/// whether a build for this CPU (-march=native) would give the contact pass wider lanes.
inline std::size_t cpu_width() noexcept {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  if (__builtin_cpu_supports("avx512f")) return 8;
  if (__builtin_cpu_supports("avx")) return 4;
  return 2;
#else
  return width<Lane>;
#endif
}

/// The lanes in words, for a run's summary: "8 doubles", or "2 doubles (this CPU runs 8: a
/// -march=native build, cmake --preset native, is faster)".
inline std::string describe() {
  const std::size_t w = width<Lane>, c = cpu_width();
  std::string s = std::to_string(w) + (w == 1 ? " double" : " doubles");
  if (c > w)
    s += " (this CPU runs " + std::to_string(c) +
         ": a build for it, -march=native or cmake --preset native, runs the contact pass wider and faster)";
  return s;
}

}  // namespace burden::lanes

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
