// SPDX-License-Identifier: MIT
// burden: a small, portable random generator. The standard distributions are
// implementation-defined, so scenes built from a seed would differ between standard libraries;
// this one gives the same numbers everywhere.
#pragma once
#include <cmath>
#include <cstdint>

namespace burden {

/// xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64.
class Random {
 public:
  explicit Random(std::uint64_t seed = 0x9E3779B97F4A7C15ull) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    for (auto& w : s_) {
      seed += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      w = z ^ (z >> 31);
    }
  }
  std::uint64_t next() {
    const std::uint64_t r = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0]; s_[3] ^= s_[1]; s_[1] ^= s_[2]; s_[0] ^= s_[3];
    s_[2] ^= t; s_[3] = rotl(s_[3], 45);
    return r;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal (Box-Muller; one of the pair is dropped for simplicity).
  double normal() {
    double u1 = uniform();
    while (u1 <= 0.0) u1 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * uniform());
  }
  const std::uint64_t* state() const { return s_; }
  void set_state(const std::uint64_t (&s)[4]) { for (int k = 0; k < 4; ++k) s_[k] = s[k]; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace burden
