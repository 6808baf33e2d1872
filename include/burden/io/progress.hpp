// SPDX-License-Identifier: MIT
// burden::io: a one-line progress report for long runs (step, simulated time, energy, contacts,
// overlap, throughput, ETA). Simulated quantities in SI (s, J); throughput in wall-clock seconds.
#pragma once
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <ostream>
#include <string>

namespace burden::io {

/// The numbers one progress line shows; filled by sample(solver) or by hand.
struct ProgressSample {
  std::uint64_t step = 0;
  double time = 0;                 ///< simulated time, s
  std::size_t particles = 0;
  double kinetic_energy = 0;       ///< J
  std::size_t contacts = 0;        ///< particle-particle contacts
  std::size_t wall_contacts = 0;
  double max_overlap_ratio = 0;    ///< max overlap / (R_i + R_j); printed in %
};

/// Read a ProgressSample off anything with the Solver's read-out functions (no Solver include).
template <class S>
ProgressSample sample(const S& solver) {
  const auto& c = solver.contact_stats();
  ProgressSample s;
  s.step = static_cast<std::uint64_t>(solver.step_count());
  s.time = solver.time();
  s.particles = static_cast<std::size_t>(solver.size());
  s.kinetic_energy = solver.kinetic_energy();
  s.contacts = c.contacts;
  s.wall_contacts = c.wall_contacts;
  s.max_overlap_ratio = c.max_overlap_ratio;
  return s;
}

/// When to print: every `steps` steps and/or every `seconds` of wall time (0 = that trigger off).
struct ProgressEvery {
  std::uint64_t steps = 0;
  double seconds = 0;
  static ProgressEvery step_count(std::uint64_t n) { return {n, 0}; }
  static ProgressEvery wall_seconds(double s) { return {0, s}; }
};

/// "h:mm:ss" of a duration in seconds; "--:--:--" when unknown (negative or not finite).
inline std::string format_hms(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0 || seconds > 3.6e9) return "--:--:--";
  const auto t = static_cast<std::uint64_t>(std::llround(seconds));
  char b[40];
  std::snprintf(b, sizeof b, "%llu:%02llu:%02llu", static_cast<unsigned long long>(t / 3600),
                static_cast<unsigned long long>(t / 60 % 60), static_cast<unsigned long long>(t % 60));
  return b;
}

/// Prints one status line per interval, e.g.
///   step 5000/20000 (25.0%) t=5.000e-02 s N=1200 Ek=3.210e-04 J contacts=2700 (2.25/p) wall=40
///   ovl/d max=0.520% 1.20e+06 p-steps/s elapsed 0:00:05 ETA 0:00:15
/// Throughput and ETA use the steps since the first sample and the wall time since then.
class Progress {
 public:
  using clock = std::chrono::steady_clock;

  Progress(std::uint64_t total_steps, ProgressEvery every = ProgressEvery::wall_seconds(5.0),
           std::ostream& out = std::cout)
      : total_(total_steps), every_(every), out_(&out) {}

  /// Print if an interval has passed since the last line; returns whether it printed.
  bool update(const ProgressSample& s) {
    const clock::time_point now = clock::now();
    if (!started_) start(s, now);
    const bool by_steps = every_.steps > 0 && s.step >= last_step_ + every_.steps;
    const bool by_time =
        every_.seconds > 0 && std::chrono::duration<double>(now - last_print_).count() >= every_.seconds;
    if (!by_steps && !by_time) return false;
    emit(s, now);
    return true;
  }
  /// Print now (e.g. the final state), whatever the interval.
  void print(const ProgressSample& s) {
    const clock::time_point now = clock::now();
    if (!started_) start(s, now);
    emit(s, now);
  }

  /// The line for sample s after `elapsed` wall seconds in which `done` steps were taken (from
  /// the first sample); pure, so it can be tested without a clock.
  std::string format(const ProgressSample& s, double elapsed, std::uint64_t done) const {
    std::string o;
    char b[160];
    const double pct = total_ > 0 ? 100.0 * static_cast<double>(s.step) / static_cast<double>(total_) : 0.0;
    std::snprintf(b, sizeof b, "step %llu/%llu (%.1f%%) t=%.4e s N=%zu Ek=%.4e J",
                  static_cast<unsigned long long>(s.step), static_cast<unsigned long long>(total_), pct,
                  s.time, s.particles, s.kinetic_energy);
    o += b;
    // Contacts per particle counts each contact once (the coordination number is twice this).
    const double per = s.particles > 0 ? static_cast<double>(s.contacts) / static_cast<double>(s.particles) : 0.0;
    std::snprintf(b, sizeof b, " contacts=%zu (%.2f/p) wall=%zu ovl/d max=%.3f%%", s.contacts, per,
                  s.wall_contacts, 100.0 * s.max_overlap_ratio);
    o += b;
    const double steps_per_s = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double psps = steps_per_s * static_cast<double>(s.particles);
    std::snprintf(b, sizeof b, " %.3g p-steps/s", psps);
    o += b;
    const double left = s.step < total_ ? static_cast<double>(total_ - s.step) : 0.0;
    const double eta = left == 0 ? 0.0 : (steps_per_s > 0 ? left / steps_per_s : -1.0);
    o += " elapsed " + format_hms(elapsed) + " ETA " + format_hms(eta);
    return o;
  }

 private:
  void start(const ProgressSample& s, clock::time_point now) {
    started_ = true;
    t0_ = last_print_ = now;
    step0_ = last_step_ = s.step;
  }
  void emit(const ProgressSample& s, clock::time_point now) {
    const double el = std::chrono::duration<double>(now - t0_).count();
    *out_ << format(s, el, s.step >= step0_ ? s.step - step0_ : 0) << '\n' << std::flush;
    last_print_ = now;
    last_step_ = s.step;
  }

  std::uint64_t total_;
  ProgressEvery every_;
  std::ostream* out_;
  bool started_ = false;
  clock::time_point t0_{}, last_print_{};
  std::uint64_t step0_ = 0, last_step_ = 0;
};

}  // namespace burden::io
