// SPDX-License-Identifier: MIT
// burden: Lagrangian tracers: particles marked at one time with their start positions and followed
// by permanent id (Particles::id) until they leave the store. SI units (m, s).
//
// Why: a velocity field averaged over cells of a few diameters cannot tell a dead core under a
// creeping skin from a zone that moves slowly as a whole; the marked particles can. A stagnant
// zone is where they stay put: the share of a region's marked particles still within a distance
// (one diameter, say) of where they started, and the share that has left (discharged), by start
// position (map()), answer "is it dead" without a mesh.
//
// The displacement counts only the axes set in `axes`: leave out a periodic axis (the slot's
// depth z), whose wrap would read as a jump of the box's length. A particle is "left" from the
// first update() that does not find its id (a recycled particle comes back with a new id,
// scenes::TopCharger, so it is not followed again). Updates cost one hash lookup per particle.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

#include "../core/error.hpp"
#include "../core/vec3.hpp"
#include "bed.hpp"
#include "residence.hpp"

namespace burden::analysis {

class Tracers {
 public:
  /// What the marked particles of a region have done since their start.
  struct Summary {
    std::size_t marked = 0;   ///< started in the region
    std::size_t left = 0;     ///< not found since (discharged)
    std::size_t still = 0;    ///< present and within the still distance of their start
    double p50 = 0, p90 = 0;  ///< m, displacement quantiles of the present ones (NaN: none present)
    double still_share() const noexcept { return marked ? double(still) / double(marked) : 0.0; }
    double left_share() const noexcept { return marked ? double(left) / double(marked) : 0.0; }
  };

  /// One cell of a map by start position (map()).
  struct Cell {
    Summary summary;
    double x_lo, x_hi, y_lo, y_hi;  ///< m, the cell's start-position bounds
  };

  explicit Tracers(std::array<bool, 3> axes = {true, true, true}) : axes_(axes) {}

  /// Marks every particle of `p` (or those whose centre lies in `only`, bounds inclusive) at
  /// time t, s, forgetting any earlier marks. Throws ParameterError for a non-finite t.
  template <class P>
  void mark(const P& p, double t, const Region* only = nullptr) {
    require("tracers.mark t", t, Range::finite(), "s");
    reset();
    t_mark_ = t_now_ = t;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 x = p.x[i];
      if (only && !only->contains(x)) continue;
      index_.emplace(p.id[i], id_.size());
      id_.push_back(p.id[i]);
      start_.push_back(x);
      now_.push_back(x);
      left_at_.push_back(nan());
    }
  }

  /// The marked particles' positions now (store `p` at time t, s): those not found are left
  /// from t on. Throws ParameterError for t before the last update.
  template <class P>
  void update(const P& p, double t) {
    require("tracers.update t", t, Range::closed(t_now_, INFINITY), "s");
    t_now_ = t;
    std::vector<std::uint8_t> seen(id_.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto it = index_.find(p.id[i]);
      if (it == index_.end()) continue;
      now_[it->second] = p.x[i];
      seen[it->second] = 1;
    }
    for (std::size_t k = 0; k < id_.size(); ++k)
      if (!seen[k] && std::isnan(left_at_[k])) left_at_[k] = t;
  }

  void reset() {
    index_.clear();
    id_.clear();
    start_.clear();
    now_.clear();
    left_at_.clear();
    t_mark_ = t_now_ = 0;
  }

  std::size_t marked() const noexcept { return id_.size(); }
  double mark_time() const noexcept { return t_mark_; }    ///< s
  double update_time() const noexcept { return t_now_; }   ///< s, of the last update (or the mark)
  std::uint64_t id(std::size_t k) const { return id_.at(k); }
  Vec3 start(std::size_t k) const { return start_.at(k); }
  bool left(std::size_t k) const { return !std::isnan(left_at_.at(k)); }
  double left_at(std::size_t k) const { return left_at_.at(k); }  ///< s; NaN while present
  /// Distance from the start over the counted axes, m; NaN once left.
  double displacement(std::size_t k) const {
    if (left(k)) return nan();
    const Vec3 d = now_[k] - start_[k];
    return std::sqrt((axes_[0] ? d.x * d.x : 0.0) + (axes_[1] ? d.y * d.y : 0.0) + (axes_[2] ? d.z * d.z : 0.0));
  }

  /// The marked particles that started in `region` (all of them without one), with `still` the
  /// distance, m, within which a present particle counts as still. Throws ParameterError for a
  /// negative or non-finite still distance.
  Summary summary(double still, const Region* region = nullptr) const {
    check_still(still);
    std::vector<double> d;
    Summary s;
    for (std::size_t k = 0; k < id_.size(); ++k) {
      if (region && !region->contains(start_[k])) continue;
      tally(k, still, s, d);
    }
    finish(s, d);
    return s;
  }

  /// Summaries by start position over an nx x ny grid of [lo.x, hi.x] x [lo.y, hi.y] (the slab
  /// seen along z, as SlabField), row by row from lo (cell (i, j) at index j * nx + i); marked
  /// particles that started outside it are left out. Throws ParameterError for an empty grid or
  /// a still distance as summary() does.
  std::vector<Cell> map(int nx, int ny, Vec3 lo, Vec3 hi, double still) const {
    require("tracers.map nx", nx, Range::closed(1, 1 << 20));
    require("tracers.map ny", ny, Range::closed(1, 1 << 20));
    require("tracers.map hi.x", hi.x, Range::open(lo.x, INFINITY), "m");
    require("tracers.map hi.y", hi.y, Range::open(lo.y, INFINITY), "m");
    check_still(still);
    const double dx = (hi.x - lo.x) / nx, dy = (hi.y - lo.y) / ny;
    std::vector<std::vector<std::size_t>> members(std::size_t(nx) * std::size_t(ny));
    for (std::size_t k = 0; k < id_.size(); ++k) {
      const Vec3 x = start_[k];
      if (!(x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y)) continue;
      const int i = std::min(nx - 1, static_cast<int>((x.x - lo.x) / dx));
      const int j = std::min(ny - 1, static_cast<int>((x.y - lo.y) / dy));
      members[std::size_t(j) * std::size_t(nx) + std::size_t(i)].push_back(k);
    }
    std::vector<Cell> cells(members.size());
    std::vector<double> d;
    for (std::size_t c = 0; c < members.size(); ++c) {
      const int i = static_cast<int>(c % std::size_t(nx)), j = static_cast<int>(c / std::size_t(nx));
      Cell& cell = cells[c];
      cell.x_lo = lo.x + i * dx;
      cell.x_hi = lo.x + (i + 1) * dx;
      cell.y_lo = lo.y + j * dy;
      cell.y_hi = lo.y + (j + 1) * dy;
      d.clear();
      for (std::size_t k : members[c]) tally(k, still, cell.summary, d);
      finish(cell.summary, d);
    }
    return cells;
  }

  /// Checkpoints (io/checkpoint.hpp): the counted axes, the times, and per marked particle (in
  /// marking order) its id, start, last position and leaving time; field by field, no padding.
  template <class Out>
  void save(Out& out) const {
    std::vector<double> xyz;
    xyz.reserve(6 * id_.size());
    for (std::size_t k = 0; k < id_.size(); ++k)
      for (const Vec3& v : {start_[k], now_[k]}) xyz.insert(xyz.end(), {v.x, v.y, v.z});
    const std::vector<std::uint8_t> axes{axes_[0], axes_[1], axes_[2]};
    out.put(axes, t_mark_, t_now_, id_, xyz, left_at_);
  }
  template <class In>
  void load(In& in) {
    std::vector<std::uint8_t> axes;
    std::vector<std::uint64_t> id;
    std::vector<double> xyz, left_at;
    double t_mark = 0, t_now = 0;
    in.get(axes, t_mark, t_now, id, xyz, left_at);
    if (axes.size() != 3 || xyz.size() != 6 * id.size() || left_at.size() != id.size())
      in.fail("the tracers' arrays differ in length");
    if (std::array<bool, 3>{axes[0] != 0, axes[1] != 0, axes[2] != 0} != axes_)
      in.fail("the tracers count other axes than this run's");
    reset();
    t_mark_ = t_mark;
    t_now_ = t_now;
    id_ = std::move(id);
    left_at_ = std::move(left_at);
    start_.resize(id_.size());
    now_.resize(id_.size());
    for (std::size_t k = 0; k < id_.size(); ++k) {
      start_[k] = {xyz[6 * k], xyz[6 * k + 1], xyz[6 * k + 2]};
      now_[k] = {xyz[6 * k + 3], xyz[6 * k + 4], xyz[6 * k + 5]};
      if (!index_.emplace(id_[k], k).second) in.fail("the tracers hold an id twice");
    }
  }

 private:
  static double nan() noexcept { return std::numeric_limits<double>::quiet_NaN(); }
  static void check_still(double still) {
    require("tracers.still", still, Range::non_negative(), "m");
    require("tracers.still", still, Range::finite(), "m");
  }
  void tally(std::size_t k, double still, Summary& s, std::vector<double>& d) const {
    ++s.marked;
    if (left(k)) {
      ++s.left;
      return;
    }
    const double dk = displacement(k);
    d.push_back(dk);
    if (dk <= still) ++s.still;
  }
  static void finish(Summary& s, std::vector<double>& d) {
    std::sort(d.begin(), d.end());
    s.p50 = quantile_sorted(d, 0.5);
    s.p90 = quantile_sorted(d, 0.9);
  }

  std::array<bool, 3> axes_;
  std::unordered_map<std::uint64_t, std::size_t> index_;  // id -> k
  std::vector<std::uint64_t> id_;
  std::vector<Vec3> start_, now_;
  std::vector<double> left_at_;  // s; NaN while present
  double t_mark_ = 0, t_now_ = 0;
};

}  // namespace burden::analysis
