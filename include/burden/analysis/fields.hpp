// SPDX-License-Identifier: MIT
// burden: time-averaged solid fields of a slab on an x-y grid (MODEL.md section 6: the slot seen
// along its periodic depth z): per cell the mass-weighted solid velocity, the solid fraction, the
// mass-weighted temperature and how many particle centres it held; and the bed's mean temperature.
// SI units (m, m/s, kg, K).
//
// A SlabField is a grid of nx x ny cells over [lo.x, hi.x] x [lo.y, hi.y], each reaching through
// the slab [lo.z, hi.z] (z is averaged). add(particles) at sample times accumulates; the means are
// over all samples so far, reset() starts a new window:
//   velocity    u_c = sum_t w_t sum_i s_ic m_i v_i / sum_t w_t sum_i s_ic m_i   (NaN: no mass ever)
//   temperature T_c = the same with T_i for v_i (NaN: no mass, or no temperature field)
//   solid fraction phi_c = sum_t w_t sum_i s'_ic V_i / (sum_t w_t V_cell)
// with w_t the sample's weight (1 by default; pass the time it stands for when samples are not
// evenly spaced) and s_ic, s'_ic the particle's share in the cell by SlabOptions: all in the cell
// holding its centre (Split::centre) or by volume over the cells it overlaps (Split::divided, the
// gas mesh's fluid::DividedVolume: exact where the sphere crosses one cell face, within 1 % of the
// particle volume at a cell corner for cells >= d). The defaults: solid fraction divided (a
// centre map puts a whole 60 mm sphere into one 0.15 m cell and swings phi by 0.16 when it moves
// across a face), velocity and temperature by centre (each particle's v and T counted once, in
// one cell, as the thesis's maps do).
//
// Particles whose centre lies outside the grid (along x or y) are left out; a sphere whose centre
// is inside but which pokes out of the grid (the free surface at hi.y) has all its volume counted
// inside (DividedVolume renormalises), which biases the edge row up by at most its outside part.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/particles.hpp"
#include "../core/vec3.hpp"
#include "../fluid/grid.hpp"
#include "../fluid/porosity.hpp"
#include "../io/csv.hpp"

namespace burden::analysis {

namespace detail {
/// True when P is a particle store that declares field::Temperature (false for any other type).
template <class P>
constexpr bool has_temperature = requires { requires P::template has<field::Temperature>; };

inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace detail

/// How a particle is shared among the cells: whole in the cell holding its centre, or by volume
/// over the cells its sphere overlaps (needs cells at least one radius wide along x and y).
enum class Split { centre, divided };

struct SlabOptions {
  Split solid = Split::divided;   ///< for the solid volume (solid fraction)
  Split velocity = Split::centre; ///< for the mass behind the velocity and temperature means
};

/// Time-averaged solid fields on an nx x ny grid over x-y; see the top of this file.
class SlabField {
 public:
  /// nx x ny cells over [lo.x, hi.x] x [lo.y, hi.y]; [lo.z, hi.z] is the slab depth. For the slot
  /// (scenes::SlotGeometry g): SlabField(nx, ny, {0, 0, 0}, {g.width, g.height, g.depth}).
  /// Throws ParameterError for no cells or an empty box.
  SlabField(int nx, int ny, const Vec3& lo, const Vec3& hi, SlabOptions options = {})
      : grid_({nx, ny}, lo, hi), opt_(options) {
    reset();
  }

  // ---- the grid ----
  int nx() const noexcept { return grid_.n(0); }
  int ny() const noexcept { return grid_.n(1); }
  std::size_t size() const noexcept { return grid_.size(); }
  /// Cell index of column i (along x), row j (along y): i + nx j (row 0 at lo.y).
  std::size_t index(int i, int j) const noexcept { return grid_.index(i, j); }
  std::array<int, 2> ij(std::size_t c) const noexcept {
    const auto q = grid_.ijk(c);
    return {q[0], q[1]};
  }
  /// Centre of cell c (z: the middle of the slab), m.
  Vec3 centre(std::size_t c) const noexcept { return grid_.center(c); }
  double dx() const noexcept { return grid_.h(0); }
  double dy() const noexcept { return grid_.h(1); }
  double depth() const noexcept { return grid_.h(2); }
  double cell_volume() const noexcept { return grid_.volume(); }
  const Vec3& lo() const noexcept { return grid_.lo(); }
  const Vec3& hi() const noexcept { return grid_.hi(); }
  const SlabOptions& options() const noexcept { return opt_; }
  /// The grid as a gas-mesh type (all cells open), e.g. for fluid::void_fraction.
  const fluid::Cartesian<2>& grid() const noexcept { return grid_; }

  // ---- accumulation ----
  /// One sample of the particles (any store with x, v, radius, mass; temperature where P declares
  /// field::Temperature). weight > 0: what this sample counts for against the others (default 1).
  /// Throws ParameterError for a non-positive weight, a non-positive radius, or (Split::divided)
  /// cells narrower than the largest radius.
  template <class P>
  void add(const P& p, double weight = 1.0) {
    require("SlabField.add weight", weight, Range::positive());
    const std::size_t n = p.x.size();
    const bool need_divided = opt_.solid == Split::divided || opt_.velocity == Split::divided;
    if (need_divided) {
      double rmax = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (!(p.radius[i] > 0.0 && std::isfinite(p.radius[i])))
          require("SlabField.add radius[" + std::to_string(i) + "]", p.radius[i], Range::positive(), "m");
        rmax = std::max(rmax, p.radius[i]);
      }
      fluid::check_resolution(grid_, rmax);
    }
    constexpr bool with_t = detail::has_temperature<P>;
    if constexpr (with_t) has_temperature_ = true;
    fluid::Weights wc, wd;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = p.x[i];
      if (!grid_.contains(x)) { outside_ += weight; continue; }
      // the centre's cell (grid_.cell_of clamps a centre on the far face into the last cell)
      const auto q = grid_.cell_of(x);
      const std::size_t cc = grid_.index(q[0], q[1]);
      wc.e[0] = {static_cast<std::uint32_t>(cc), 1.0};
      wc.count = 1;
      if (need_divided) fluid::DividedVolume{}(grid_, x, p.radius[i], wd);
      const double r = p.radius[i];
      const double vol = 4.0 / 3.0 * std::numbers::pi * r * r * r;
      for (const fluid::CellWeight& e : opt_.solid == Split::divided ? wd : wc) solid_[e.cell] += weight * e.w * vol;
      const double m = p.mass[i];
      for (const fluid::CellWeight& e : opt_.velocity == Split::divided ? wd : wc) {
        const double wm = weight * e.w * m;
        mass_[e.cell] += wm;
        momentum_[e.cell] += wm * p.v[i];
        if constexpr (with_t) heat_[e.cell] += wm * p.template get<field::Temperature>()[i];
      }
      count_[cc] += weight;
      ++centres_[cc];
    }
    weight_ += weight;
    ++samples_;
  }

  /// Forget all samples (a new averaging window); the grid stays.
  void reset() {
    mass_.assign(size(), 0.0);
    solid_.assign(size(), 0.0);
    heat_.assign(size(), 0.0);
    count_.assign(size(), 0.0);
    momentum_.assign(size(), Vec3{});
    centres_.assign(size(), 0);
    weight_ = 0.0;
    outside_ = 0.0;
    samples_ = 0;
    has_temperature_ = false;
  }

  std::size_t samples() const noexcept { return samples_; }     ///< add() calls since reset()
  double total_weight() const noexcept { return weight_; }       ///< sum of their weights
  bool has_temperature() const noexcept { return has_temperature_; }
  /// Checkpoints (io/checkpoint.hpp): the sums of the window so far, so a restarted run averages
  /// over the same samples.
  template <class Out>
  void save(Out& out) const {
    out.put(grid_.n(0), grid_.n(1), mass_, solid_, heat_, count_, momentum_, centres_, weight_, outside_,
            static_cast<std::uint64_t>(samples_), has_temperature_);
  }
  template <class In>
  void load(In& in) {
    in.expect("field cells along x", grid_.n(0));
    in.expect("field cells along y", grid_.n(1));
    std::uint64_t samples = 0;
    in.get(mass_, solid_, heat_, count_, momentum_, centres_, weight_, outside_, samples, has_temperature_);
    samples_ = static_cast<std::size_t>(samples);
    if (mass_.size() != size()) in.fail("the field's sums do not match its cells");
  }
  /// Mean number of particles per sample whose centre was outside the grid.
  double mean_outside() const noexcept { return weight_ > 0 ? outside_ / weight_ : 0.0; }

  // ---- time-averaged fields, per cell ----
  /// Mass-weighted mean solid velocity, m/s; NaN components where the cell never held mass.
  Vec3 velocity(std::size_t c) const noexcept {
    if (!(mass_[c] > 0.0)) return {detail::nan, detail::nan, detail::nan};
    return (1.0 / mass_[c]) * momentum_[c];
  }
  /// In-plane speed |(u_x, u_y)| of velocity(c), m/s (z, along the periodic depth, is left out).
  double speed(std::size_t c) const noexcept {
    const Vec3 u = velocity(c);
    return std::hypot(u.x, u.y);
  }
  /// Solid volume fraction (0 before any sample).
  double solid_fraction(std::size_t c) const noexcept {
    return weight_ > 0 ? solid_[c] / (weight_ * cell_volume()) : 0.0;
  }
  /// Mass-weighted mean temperature, K; NaN where the cell never held mass or the particles had
  /// no temperature field.
  double temperature(std::size_t c) const noexcept {
    return has_temperature_ && mass_[c] > 0.0 ? heat_[c] / mass_[c] : detail::nan;
  }
  /// Mean solid mass in the cell per sample, kg (by SlabOptions::velocity's split).
  double mass(std::size_t c) const noexcept { return weight_ > 0 ? mass_[c] / weight_ : 0.0; }
  /// Mean number of particle centres in the cell per sample.
  double mean_count(std::size_t c) const noexcept { return weight_ > 0 ? count_[c] / weight_ : 0.0; }
  /// Particle centres counted in the cell, summed over the samples (unweighted).
  std::uint64_t centres(std::size_t c) const noexcept { return centres_[c]; }
  /// The cell never held solid mass in this window.
  bool empty(std::size_t c) const noexcept { return !(mass_[c] > 0.0); }

  std::vector<Vec3> velocities() const { return collect<Vec3>([this](std::size_t c) { return velocity(c); }); }
  std::vector<double> speeds() const { return collect<double>([this](std::size_t c) { return speed(c); }); }
  std::vector<double> solid_fractions() const {
    return collect<double>([this](std::size_t c) { return solid_fraction(c); });
  }
  std::vector<double> temperatures() const {
    return collect<double>([this](std::size_t c) { return temperature(c); });
  }
  std::vector<double> mean_counts() const { return collect<double>([this](std::size_t c) { return mean_count(c); }); }

  /// Mass-weighted mean over the cells whose centre lies in [y_lo, y_hi] of the downward solid
  /// velocity -u_y, m/s (0 if those cells never held mass): the measured descent speed of a band.
  double descent_speed(double y_lo, double y_hi) const noexcept {
    double m = 0.0, p = 0.0;
    for (std::size_t c = 0; c < size(); ++c) {
      const double y = centre(c).y;
      if (y < y_lo || y > y_hi) continue;
      m += mass_[c];
      p += momentum_[c].y;
    }
    return m > 0.0 ? -p / m : 0.0;
  }

  // ---- CSV ----
  /// Column names of csv_rows(): i, j, cell centre, velocity, in-plane speed, solid fraction,
  /// temperature, mean centre count, mean mass. NaN (empty cells) is written as "nan".
  static std::vector<std::string> csv_header() {
    return {"i", "j", "x_m", "y_m", "vx_m_s", "vy_m_s", "vz_m_s", "speed_m_s", "solid_fraction",
            "temperature_K", "mean_count", "mass_kg"};
  }
  /// One row per cell, in index order (i fastest), matching csv_header().
  std::vector<std::vector<double>> csv_rows() const {
    std::vector<std::vector<double>> rows;
    rows.reserve(size());
    for (std::size_t c = 0; c < size(); ++c) {
      const auto q = ij(c);
      const Vec3 x = centre(c), u = velocity(c);
      rows.push_back({double(q[0]), double(q[1]), x.x, x.y, u.x, u.y, u.z, speed(c), solid_fraction(c),
                      temperature(c), mean_count(c), mass(c)});
    }
    return rows;
  }
  /// Write csv_header() and csv_rows(); with `extra` (one value per cell, e.g. a FlowZones map)
  /// as one more column named `extra_name`. Throws std::runtime_error when the file cannot be written.
  void write_csv(const std::string& path, std::span<const double> extra = {},
                 const std::string& extra_name = "zone") const {
    if (!extra.empty() && extra.size() != size())
      require("SlabField.write_csv extra.size()", double(extra.size()), Range::closed(double(size()), double(size())));
    std::vector<std::string> h = csv_header();
    if (!extra.empty()) h.push_back(extra_name);
    io::CsvWriter w(path, h);
    std::vector<std::vector<double>> rows = csv_rows();
    for (std::size_t c = 0; c < rows.size(); ++c) {
      if (!extra.empty()) rows[c].push_back(extra[c]);
      w.row_values(rows[c]);
    }
  }

 private:
  template <class T, class F>
  std::vector<T> collect(F&& f) const {
    std::vector<T> out(size());
    for (std::size_t c = 0; c < size(); ++c) out[c] = f(c);
    return out;
  }

  fluid::Cartesian<2> grid_;
  SlabOptions opt_;
  std::vector<double> mass_, solid_, heat_, count_;  // weighted sums over the samples
  std::vector<Vec3> momentum_;
  std::vector<std::uint64_t> centres_;
  double weight_ = 0.0, outside_ = 0.0;
  std::size_t samples_ = 0;
  bool has_temperature_ = false;
};

/// Mass-weighted mean temperature of all particles, K (NaN for none). The store must declare
/// field::Temperature (a heat policy).
template <class P>
  requires detail::has_temperature<P>
double mean_temperature(const P& p) {
  const auto& t = p.template get<field::Temperature>();
  double m = 0.0, mt = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m += p.mass[i];
    mt += p.mass[i] * t[i];
  }
  return m > 0.0 ? mt / m : detail::nan;
}

/// The temperature field of one moment: a SlabField over [lo, hi] with one sample of p; read it
/// with temperature(c) / temperatures() (mass-weighted, by centre unless `options` says otherwise).
template <class P>
  requires detail::has_temperature<P>
SlabField temperature_map(const P& p, int nx, int ny, const Vec3& lo, const Vec3& hi, SlabOptions options = {}) {
  SlabField f(nx, ny, lo, hi, options);
  f.add(p);
  return f;
}

}  // namespace burden::analysis
