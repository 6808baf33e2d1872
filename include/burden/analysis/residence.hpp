// SPDX-License-Identifier: MIT
// burden: residence times of particles in the bed, by permanent id (Particles::id), s. A particle
// enters when it is charged (or at the start of the tracking, for the initial fill) and leaves when
// the screws take it; its residence time is the difference. A recycled particle comes back with a
// new id (scenes::TopCharger), so it starts a new record; an id may also enter again after it left.
//
// The initial fill's particles are marked: their times run from the start of the tracking, not
// from their charging, so they are cut short. Cohort::charged gives the steady-state distribution
// once the bed has been turned over; Cohort::all mixes both.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "../core/error.hpp"

namespace burden::analysis {

/// Counts of values in equal bins over [lo, lo + bins * width); values outside land in below /
/// above (NaN in neither: counted nowhere).
struct Histogram {
  double lo = 0.0, width = 1.0;
  std::vector<std::size_t> counts;
  std::size_t below = 0, above = 0;

  std::size_t bins() const noexcept { return counts.size(); }
  double edge(std::size_t k) const noexcept { return lo + double(k) * width; }  ///< lower edge of bin k
  double centre(std::size_t k) const noexcept { return lo + (double(k) + 0.5) * width; }
  std::size_t total() const noexcept {
    std::size_t s = below + above;
    for (std::size_t c : counts) s += c;
    return s;
  }
};

/// Histogram of `values` over [lo, hi) in `bins` equal bins (hi itself goes to the last bin).
/// Throws ParameterError unless bins >= 1 and hi > lo.
inline Histogram histogram(std::span<const double> values, int bins, double lo, double hi) {
  require("histogram.bins", bins, Range::closed(1, 1 << 24));
  require("histogram.lo", lo, Range::finite());
  require("histogram.hi", hi, Range::open(lo, INFINITY));
  Histogram h;
  h.lo = lo;
  h.width = (hi - lo) / bins;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  for (double v : values) {
    if (std::isnan(v)) continue;
    if (v < lo) { ++h.below; continue; }
    if (v > hi) { ++h.above; continue; }
    const auto k = std::min(static_cast<std::size_t>((v - lo) / h.width), h.counts.size() - 1);
    ++h.counts[k];
  }
  return h;
}

/// The q-quantile (q in [0, 1]) of sorted values by linear interpolation between order statistics
/// (Hyndman and Fan type 7, numpy's default); NaN for none. Throws ParameterError for q outside [0, 1].
inline double quantile_sorted(std::span<const double> sorted, double q) {
  require("quantile.q", q, Range::closed(0.0, 1.0));
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = q * double(sorted.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(h));
  if (k + 1 >= sorted.size()) return sorted.back();
  return sorted[k] + (h - double(k)) * (sorted[k + 1] - sorted[k]);
}

/// Which particles' times: all, only those charged while tracking, or only the initial fill.
enum class Cohort { all, charged, initial };

class ResidenceTime {
 public:
  /// One particle's stay.
  struct Record {
    std::uint64_t id;
    double entered, left;  ///< s
    bool initial;          ///< entered at the start of the tracking (the initial fill)
    double time() const noexcept { return left - entered; }
  };

  struct Stats {
    std::size_t count = 0;
    double mean = 0, stddev = 0, min = 0, max = 0;  ///< s; stddev is the sample's (n - 1); NaN for none
    double p10 = 0, p50 = 0, p90 = 0;               ///< s, quantiles (type 7)
  };

  /// Particle `id` enters the bed at time t (s); `initial` marks the fill present at the start.
  /// Throws ParameterError if the id is in the bed already or t is not finite.
  void enter(std::uint64_t id, double t, bool initial = false) {
    require("residence.enter t", t, Range::finite(), "s");
    const auto [it, fresh] = in_.try_emplace(id, Entry{t, initial});
    if (!fresh)
      throw ParameterError("residence.id", "parameter 'residence.id' = " + std::to_string(id) +
                                               " entered the bed twice without leaving; allowed: ids not in the bed");
  }

  /// Every particle of the store (its `id` array) enters at t, marked as the initial fill.
  template <class P>
  void enter_all(const P& p, double t) {
    for (std::uint64_t id : p.id) enter(id, t, true);
  }

  /// Particle `id` leaves at time t (s): its record is completed. Returns false (and counts it in
  /// unknown()) for an id that never entered. Throws ParameterError if t is before its entry.
  bool leave(std::uint64_t id, double t) {
    const auto it = in_.find(id);
    if (it == in_.end()) { ++unknown_; return false; }
    require("residence.leave t", t, Range::closed(it->second.t, INFINITY), "s");
    done_.push_back({id, it->second.t, t, it->second.initial});
    in_.erase(it);
    return true;
  }

  /// Each element of `removed` (anything with an `id`, e.g. scenes::Removed) leaves at t; returns
  /// how many were known.
  template <class Range_>
  std::size_t leave_all(const Range_& removed, double t) {
    std::size_t n = 0;
    for (const auto& r : removed) n += leave(r.id, t) ? 1 : 0;
    return n;
  }

  void reset() {
    in_.clear();
    done_.clear();
    unknown_ = 0;
  }

  bool in_bed(std::uint64_t id) const { return in_.count(id) != 0; }
  std::size_t in_bed() const noexcept { return in_.size(); }   ///< particles entered, not left
  std::size_t completed() const noexcept { return done_.size(); }
  std::size_t unknown() const noexcept { return unknown_; }     ///< leave() calls for ids never entered
  const std::vector<Record>& records() const noexcept { return done_; }

  /// Residence times of the completed records of a cohort, in the order they left, s.
  std::vector<double> times(Cohort c = Cohort::all) const {
    std::vector<double> t;
    for (const Record& r : done_)
      if (c == Cohort::all || r.initial == (c == Cohort::initial)) t.push_back(r.time());
    return t;
  }

  /// Mean, spread, extremes and the 10/50/90 % quantiles of a cohort's residence times.
  Stats stats(Cohort c = Cohort::all) const {
    std::vector<double> t = times(c);
    Stats s;
    s.count = t.size();
    if (t.empty()) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      s.mean = s.stddev = s.min = s.max = s.p10 = s.p50 = s.p90 = nan;
      return s;
    }
    std::sort(t.begin(), t.end());
    double sum = 0.0;
    for (double v : t) sum += v;
    s.mean = sum / double(t.size());
    double ss = 0.0;
    for (double v : t) ss += (v - s.mean) * (v - s.mean);
    s.stddev = t.size() > 1 ? std::sqrt(ss / double(t.size() - 1)) : 0.0;
    s.min = t.front();
    s.max = t.back();
    s.p10 = quantile_sorted(t, 0.1);
    s.p50 = quantile_sorted(t, 0.5);
    s.p90 = quantile_sorted(t, 0.9);
    return s;
  }

  /// The q-quantile of a cohort's residence times, s (NaN for none).
  double quantile(double q, Cohort c = Cohort::all) const {
    std::vector<double> t = times(c);
    std::sort(t.begin(), t.end());
    return quantile_sorted(t, q);
  }

  /// Histogram of a cohort's residence times over [0, max time] (or [lo, hi] when hi > lo).
  Histogram histogram(int bins, Cohort c = Cohort::all, double lo = 0.0, double hi = 0.0) const {
    const std::vector<double> t = times(c);
    if (!(hi > lo)) {
      hi = lo;
      for (double v : t) hi = std::max(hi, v);
      if (!(hi > lo)) hi = lo + 1.0;
    }
    return analysis::histogram(t, bins, lo, hi);
  }

  /// Checkpoints (io/checkpoint.hpp): the particles in the bed sorted by id (the file does not
  /// depend on the hash map's order), the completed records in the order they left, the count of
  /// unknown ids; field by field, so no padding byte is written.
  template <class Out>
  void save(Out& out) const {
    std::vector<std::pair<std::uint64_t, Entry>> in(in_.begin(), in_.end());
    std::sort(in.begin(), in.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::uint64_t> in_id, done_id;
    std::vector<double> in_t, entered, left;
    std::vector<std::uint8_t> in_initial, done_initial;
    for (const auto& [id, e] : in) {
      in_id.push_back(id);
      in_t.push_back(e.t);
      in_initial.push_back(e.initial);
    }
    for (const Record& r : done_) {
      done_id.push_back(r.id);
      entered.push_back(r.entered);
      left.push_back(r.left);
      done_initial.push_back(r.initial);
    }
    out.put(in_id, in_t, in_initial, done_id, entered, left, done_initial, static_cast<std::uint64_t>(unknown_));
  }
  template <class In>
  void load(In& in) {
    std::vector<std::uint64_t> in_id, done_id;
    std::vector<double> in_t, entered, left;
    std::vector<std::uint8_t> in_initial, done_initial;
    std::uint64_t unknown = 0;
    in.get(in_id, in_t, in_initial, done_id, entered, left, done_initial, unknown);
    if (in_t.size() != in_id.size() || in_initial.size() != in_id.size() || entered.size() != done_id.size() ||
        left.size() != done_id.size() || done_initial.size() != done_id.size())
      in.fail("the residence records' arrays differ in length");
    reset();
    in_.reserve(in_id.size());
    for (std::size_t k = 0; k < in_id.size(); ++k) in_.emplace(in_id[k], Entry{in_t[k], in_initial[k] != 0});
    done_.reserve(done_id.size());
    for (std::size_t k = 0; k < done_id.size(); ++k) done_.push_back({done_id[k], entered[k], left[k], done_initial[k] != 0});
    unknown_ = static_cast<std::size_t>(unknown);
  }

  /// Mean time so far in the bed of the particles still in it, at time `now`, s (NaN for none).
  double mean_age(double now) const {
    if (in_.empty()) return std::numeric_limits<double>::quiet_NaN();
    double s = 0.0;
    for (const auto& entry : in_) s += now - entry.second.t;
    return s / double(in_.size());
  }

 private:
  struct Entry {
    double t;
    bool initial;
  };
  std::unordered_map<std::uint64_t, Entry> in_;
  std::vector<Record> done_;
  std::size_t unknown_ = 0;
};

}  // namespace burden::analysis
