// SPDX-License-Identifier: MIT
// burden: a small 3-vector for the hot loops. Units: whatever the quantity is, in SI.
#pragma once
#include <cmath>
#include <concepts>

/// Force inlining of the small per-contact kernels into the pair loop (a call per contact would
/// spill the contact state to memory).
#if defined(__GNUC__) || defined(__clang__)
#define BURDEN_INLINE inline __attribute__((always_inline))
#else
#define BURDEN_INLINE inline
#endif

namespace burden {

/// Plain 3-vector. R is double everywhere but in the contact kernels, which also instantiate it
/// with a SIMD lane type (core/lanes.hpp: one vector of contacts at a time). Trivially copyable
/// and constexpr so kernels stay pure functions on plain data. The operators are hidden friends:
/// non-templates of each instantiation, so `2 * v` converts the int as it always did. Eigen is used
/// where linear algebra is needed.
template <class R>
struct BasicVec3 {
  R x = R(0), y = R(0), z = R(0);

  BURDEN_INLINE constexpr R& operator[](int k) noexcept { return k == 0 ? x : (k == 1 ? y : z); }
  BURDEN_INLINE constexpr const R& operator[](int k) const noexcept { return k == 0 ? x : (k == 1 ? y : z); }
  BURDEN_INLINE constexpr BasicVec3& operator+=(const BasicVec3& o) noexcept { x += o.x; y += o.y; z += o.z; return *this; }
  BURDEN_INLINE constexpr BasicVec3& operator-=(const BasicVec3& o) noexcept { x -= o.x; y -= o.y; z -= o.z; return *this; }
  BURDEN_INLINE constexpr BasicVec3& operator*=(const R& s) noexcept { x *= s; y *= s; z *= s; return *this; }

  BURDEN_INLINE friend constexpr bool operator==(const BasicVec3& a, const BasicVec3& b) noexcept
    requires requires(R u) { { u == u } -> std::same_as<bool>; }
  { return a.x == b.x && a.y == b.y && a.z == b.z; }
  BURDEN_INLINE friend constexpr BasicVec3 operator+(BasicVec3 a, const BasicVec3& b) noexcept { return a += b; }
  BURDEN_INLINE friend constexpr BasicVec3 operator-(BasicVec3 a, const BasicVec3& b) noexcept { return a -= b; }
  BURDEN_INLINE friend constexpr BasicVec3 operator-(const BasicVec3& a) noexcept { return {-a.x, -a.y, -a.z}; }
  BURDEN_INLINE friend constexpr BasicVec3 operator*(const R& s, BasicVec3 a) noexcept { return a *= s; }
  BURDEN_INLINE friend constexpr BasicVec3 operator*(BasicVec3 a, const R& s) noexcept { return a *= s; }
  BURDEN_INLINE friend constexpr R dot(const BasicVec3& a, const BasicVec3& b) noexcept { return a.x * b.x + a.y * b.y + a.z * b.z; }
  BURDEN_INLINE friend constexpr BasicVec3 cross(const BasicVec3& a, const BasicVec3& b) noexcept {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  BURDEN_INLINE friend constexpr R norm2(const BasicVec3& a) noexcept { return dot(a, a); }
};

using Vec3 = BasicVec3<double>;

inline double norm(const Vec3& a) noexcept { return std::sqrt(norm2(a)); }
inline bool isfinite(const Vec3& a) noexcept {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

}  // namespace burden
