// SPDX-License-Identifier: MIT
// burden: each particle's thermal history by permanent id (Particles::id), for what a process
// engineer asks of a discharged particle: the highest temperature it reached, how long it spent
// above set temperatures, and how long it stayed. SI units: K, s.
//
// Sampled, not integrated: observe() is called on a schedule (the studies: every 0.05 s), and a
// particle counts the interval since the last observation as spent above a threshold when it is
// above it at this observation. The time above a threshold is exact to one interval per crossing,
// and T_max misses what a particle reaches between observations.
//
// A particle enters at its first observation; the ids present at the first observation are the
// initial fill (their histories before it are unknown, so their times are cut short, as in
// analysis/residence.hpp). leave() closes a record when the screws take the particle.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/particles.hpp"

namespace burden::analysis {

/// A finished stay: one particle from its entry to its discharge.
struct ThermalStay {
  std::uint64_t id = 0;
  std::uint32_t material = 0;
  bool initial_fill = false;          ///< in the bed when tracking began: times cut short
  double t_enter = 0, t_leave = 0;    ///< s
  double T_leave = 0;                 ///< K, as discharged
  double T_max = 0;                   ///< K, the highest observed (and at discharge)
  std::vector<double> time_above;     ///< s, per threshold, in the thresholds' order
  double residence() const noexcept { return t_leave - t_enter; }
};

class ThermalHistory {
 public:
  /// Thresholds in K: finite, positive and strictly ascending; at most 16.
  explicit ThermalHistory(std::vector<double> thresholds = {}) : thresholds_(std::move(thresholds)) {
    require("thermal_history.thresholds count", static_cast<double>(thresholds_.size()), Range::closed(0, 16));
    for (std::size_t k = 0; k < thresholds_.size(); ++k) {
      const std::string name = "thermal_history.thresholds[" + std::to_string(k) + "]";
      require(name, thresholds_[k], Range::positive(), "K");
      require(name, thresholds_[k], Range::finite(), "K");
      if (k > 0) require(name, thresholds_[k], Range::open(thresholds_[k - 1], INFINITY), "K");
    }
  }

  const std::vector<double>& thresholds() const noexcept { return thresholds_; }
  std::size_t tracked() const noexcept { return open_.size(); }
  bool started() const noexcept { return started_; }

  /// Every particle of `p` at time t (after the last observation; its temperature field read).
  template <class P>
  void observe(const P& p, double t) {
    require("thermal_history.observe t", t, Range::finite(), "s");
    if (started_ && t < t_last_)
      require("thermal_history.observe t", t, Range::closed(t_last_, INFINITY), "s");
    const double dt = started_ ? t - t_last_ : 0.0;
    const auto& T = p.template get<field::Temperature>();
    const std::size_t nk = thresholds_.size();
    for (std::size_t i = 0; i < p.size(); ++i) {
      auto [it, fresh] = open_.try_emplace(p.id[i]);
      Open& r = it->second;
      const double Ti = T[i];
      if (fresh) {
        r.t_enter = t;
        r.initial_fill = !started_;
        r.material = p.material[i];
        r.T_max = Ti;
        r.above.assign(nk, 0.0);
        continue;  // nothing of the interval before its entry is its own
      }
      r.T_max = std::max(r.T_max, Ti);
      for (std::size_t k = 0; k < nk && Ti > thresholds_[k]; ++k) r.above[k] += dt;
    }
    started_ = true;
    t_last_ = t;
  }

  /// Particle `id` left at time t at temperature T (K): its stay, and it is forgotten. An id never
  /// observed (it came and went between two observations) enters and leaves at t.
  ThermalStay leave(std::uint64_t id, std::uint32_t material, double t, double T) {
    ThermalStay s;
    s.id = id;
    s.t_leave = t;
    s.T_leave = T;
    auto it = open_.find(id);
    if (it == open_.end()) {
      s.material = material;
      s.t_enter = t;
      s.T_max = T;
      s.time_above.assign(thresholds_.size(), 0.0);
      return s;
    }
    Open& r = it->second;
    s.material = r.material;
    s.initial_fill = r.initial_fill;
    s.t_enter = r.t_enter;
    s.T_max = std::isfinite(T) ? std::max(r.T_max, T) : r.T_max;
    s.time_above = std::move(r.above);
    open_.erase(it);
    return s;
  }

  /// For a checkpoint: Out/In as io::Section writers and readers (put/get of trivially copyable
  /// values and vectors of them).
  template <class Out>
  void save(Out& out) const {
    out.put(started_, t_last_, static_cast<std::uint64_t>(thresholds_.size()), static_cast<std::uint64_t>(open_.size()));
    out.put(thresholds_);
    std::vector<std::uint64_t> ids;
    ids.reserve(open_.size());
    for (const auto& [id, r] : open_) ids.push_back(id);
    std::sort(ids.begin(), ids.end());  // a file that does not depend on the hash order
    std::vector<double> nums;
    std::vector<std::uint32_t> mats;
    for (std::uint64_t id : ids) {
      const Open& r = open_.at(id);
      nums.push_back(r.t_enter);
      nums.push_back(r.T_max);
      nums.push_back(r.initial_fill ? 1.0 : 0.0);
      nums.insert(nums.end(), r.above.begin(), r.above.end());
      mats.push_back(r.material);
    }
    out.put(ids);
    out.put(mats);
    out.put(nums);
  }
  template <class In>
  void load(In& in) {
    std::uint64_t nk = 0, n = 0;
    in.get(started_, t_last_, nk, n);
    std::vector<double> th;
    in.get(th);
    if (th != thresholds_)
      throw ParameterError("thermal_history.thresholds",
                           "parameter 'thermal_history.thresholds': the checkpoint's thermal history has other "
                           "thresholds than this run's; allowed: the same thresholds");
    std::vector<std::uint64_t> ids;
    std::vector<std::uint32_t> mats;
    std::vector<double> nums;
    in.get(ids);
    in.get(mats);
    in.get(nums);
    const std::size_t per = 3 + thresholds_.size();
    if (ids.size() != n || mats.size() != n || nums.size() != n * per)
      in.fail("the thermal history's arrays differ in length");
    open_.clear();
    open_.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      Open r;
      const double* q = nums.data() + k * per;
      r.t_enter = q[0];
      r.T_max = q[1];
      r.initial_fill = q[2] != 0.0;
      r.material = mats[k];
      r.above.assign(q + 3, q + per);
      open_.emplace(ids[k], std::move(r));
    }
  }

 private:
  struct Open {
    double t_enter = 0, T_max = 0;
    bool initial_fill = false;
    std::uint32_t material = 0;
    std::vector<double> above;
  };
  std::vector<double> thresholds_;
  std::unordered_map<std::uint64_t, Open> open_;
  bool started_ = false;
  double t_last_ = 0;
};

/// A cohort's summary: mean and extremes of T_max, and per threshold the share of stays that went
/// above it and their mean time above it.
struct ThermalSummary {
  std::size_t count = 0;
  double T_max_mean = std::numeric_limits<double>::quiet_NaN(), T_max_lo = T_max_mean, T_max_hi = T_max_mean;
  double residence_mean = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> share_above, mean_time_above;  ///< -, s (over the stays that went above)
};

/// The summary of `stays` for which keep(stay) is true.
template <class Keep>
ThermalSummary summarise(const std::vector<ThermalStay>& stays, std::size_t thresholds, Keep&& keep) {
  ThermalSummary s;
  s.share_above.assign(thresholds, 0.0);
  s.mean_time_above.assign(thresholds, 0.0);
  std::vector<std::size_t> above(thresholds, 0);
  double tm = 0, rt = 0, lo = INFINITY, hi = -INFINITY;
  for (const ThermalStay& st : stays) {
    if (!keep(st)) continue;
    ++s.count;
    tm += st.T_max;
    rt += st.residence();
    lo = std::min(lo, st.T_max);
    hi = std::max(hi, st.T_max);
    for (std::size_t k = 0; k < thresholds && k < st.time_above.size(); ++k)
      if (st.time_above[k] > 0.0) {
        ++above[k];
        s.mean_time_above[k] += st.time_above[k];
      }
  }
  if (s.count == 0) return s;
  s.T_max_mean = tm / double(s.count);
  s.residence_mean = rt / double(s.count);
  s.T_max_lo = lo;
  s.T_max_hi = hi;
  for (std::size_t k = 0; k < thresholds; ++k) {
    s.share_above[k] = double(above[k]) / double(s.count);
    s.mean_time_above[k] = above[k] ? s.mean_time_above[k] / double(above[k]) : 0.0;
  }
  return s;
}

}  // namespace burden::analysis
