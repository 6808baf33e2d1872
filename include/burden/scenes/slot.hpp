// SPDX-License-Identifier: MIT
// burden: the COREX reduction-shaft slot model (MODEL.md section 6): geometry, filling, screw
// discharge and recycling to the top. SI units (m, kg, s).
//
// Axes: x across the slot (0 .. width), y up (the floor at y = 0), z the periodic depth of the
// particle slab (4 d_p). The screws lie on the floor, reaching in from each side wall; particles
// leave through an opening at each screw tip into a trough, from which they are taken at a set
// mass rate and charged again on the burden surface.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "../boundary/box.hpp"
#include "../boundary/walls.hpp"
#include "../core/error.hpp"
#include "../core/particles.hpp"
#include "../core/random.hpp"
#include "../core/vec3.hpp"
#include "../fluid/gas.hpp"
#include "../fluid/grid.hpp"
#include "../solver.hpp"  // ParticleSpec: what the charger adds

namespace burden::scenes {

/// The two gas inlets of the slot (the bustle zone): horizontal openings in both side walls, a
/// little above the screws (MODEL.md section 6; the thesis ignores their inclination). The
/// thesis's Fig. 4.2 with their position is not in our text. Our reading: the screws lie on the
/// floor and are about as thick as their discharge openings are wide (0.24-0.3 m), so "a little
/// above the screws" is an opening whose lower edge clears them by half their thickness. The
/// defaults put it at y 0.45 .. 0.75 m, centre 0.6 m: 3 to 5 cells of 0.15 m up, edges on cell
/// faces, so the thesis's 20 x 44 mesh gets exactly two inlet faces per wall and the inlet area
/// (2 x 0.3 m x depth) does not depend on sampling. Both are parameters.
struct SlotInlets {
  double height = 0.6;          ///< m, centre of each opening above the floor
  double width = 0.3;           ///< m, vertical extent of each opening
  double velocity = 4.0;        ///< m/s, superficial, into the slot (the thesis's standard; ch. 4 also 2 and 6)
  double temperature = 1273.15; ///< K, of the entering gas (1000 C)
  double start_time = 0.0;      ///< s, the inlets are closed (walls) before this

  void validate() const {
    require("inlets.height", height, Range::positive(), "m");
    require("inlets.width", width, Range::positive(), "m");
    require("inlets.velocity", velocity, Range::non_negative(), "m/s");
    require("inlets.temperature", temperature, Range::temperature(), "K");
    require("inlets.start_time", start_time, Range::finite(), "s");
  }
};

/// Dimensions of the slot. The thesis's Fig. 4.2 is not in our text: these defaults are
/// MODEL.md's documented reading (3.0 m x 6.6 m, the 20 x 44 mesh of 0.15 m cells).
struct SlotGeometry {
  double width = 3.0;              ///< m, between the side walls at the floor
  double height = 6.6;             ///< m, the modelled shaft height (top of the gas mesh)
  double depth = 0.24;             ///< m, periodic slab depth (4 d_p for 60 mm spheres)
  double taper = 0.0;              ///< m, each side wall leans inwards by this much at `height`
  double screw_length = 0.9;       ///< m, how far each screw reaches in from its wall
  double opening_width = 0.3;      ///< m, the discharge opening at each screw tip
  double trough_depth = 0.4;       ///< m, below the floor: where discharged particles gather
  double headroom = 3.5;           ///< m of domain above `height`, for pouring and charging
  std::uint32_t wall_material = 0; ///< material index of all walls

  void validate() const {
    require("slot.width", width, Range::positive(), "m");
    require("slot.height", height, Range::positive(), "m");
    require("slot.depth", depth, Range::positive(), "m");
    require("slot.taper", taper, Range::closed(0.0, 0.45 * width), "m");
    require("slot.opening_width", opening_width, Range::positive(), "m");
    require("slot.screw_length", screw_length, Range::open(0.5 * opening_width, 0.5 * width - 0.5 * opening_width), "m");
    require("slot.trough_depth", trough_depth, Range::positive(), "m");
    require("slot.headroom", headroom, Range::non_negative(), "m");
  }

  double top() const { return height + headroom; }
  /// x of the screw tips (centres of the openings).
  std::array<double, 2> tips() const { return {screw_length, width - screw_length}; }
  /// Inner x bounds of the side walls at height y (taper grows linearly up to `height`).
  std::array<double, 2> walls_at(double y) const {
    const double s = taper * std::clamp(y / height, 0.0, 1.0 + headroom / height);
    return {s, width - s};
  }

  Box box() const {
    Box b;
    b.lo = {-0.05 * width, -trough_depth - 0.1, 0.0};
    b.hi = {1.05 * width, top() + 0.1, depth};
    b.periodic = {false, false, true};
    return b;
  }

  /// Inside the slot's gas region: between the side walls at height y (walls_at(y)) and
  /// 0 <= y <= height. z (the periodic depth) does not matter.
  bool fluid(const Vec3& x) const {
    if (!(x.y >= 0.0 && x.y <= height)) return false;
    const auto [xl, xr] = walls_at(x.y);
    return x.x >= xl && x.x <= xr;
  }

  /// The gas mesh: nx x ny cells over [0, width] x [0, height] (the thesis's 20 x 44, cells of
  /// 0.15 m at the default size), each cell through the slab depth [0, depth], cut by fluid().
  /// A tapered wall leaves partly open cells next to it and masks those it nearly fills
  /// (Cartesian::min_open). The mesh's side boundaries x = 0 and x = width: a sample point there
  /// counts as gas where 0 <= y <= height, so a side boundary face is open exactly when the cell
  /// behind it is not masked. Such a face stands for the piece of side wall crossing its cell
  /// (near-vertical: the same projected area), which is where the side-wall inlets enter; elsewhere
  /// a side boundary face is a no-slip wall whatever its open fraction (the gas solver passes gas
  /// only through interior faces, inlets and the outlet), so this changes nothing else. Without it
  /// a tapered wall (inner x > 0 for y > 0) would close every side face, inlets included, and the
  /// round-off of n h against width would close the high side of an untapered one.
  fluid::Cartesian<2> gas_mesh(int nx = 20, int ny = 44) const {
    validate();
    fluid::Cartesian<2> g({nx, ny}, Vec3{0.0, 0.0, 0.0}, Vec3{width, height, depth});
    const double tol = 1e-9 * std::max(width, height);
    g.cut([&](const Vec3& x) {
      Vec3 q = x;
      if (q.y < 0.0 && q.y >= -tol) q.y = 0.0;  // the floor and top faces, against round-off
      if (q.y > height && q.y <= height + tol) q.y = height;
      if (q.x <= tol || q.x >= width - tol) return q.y >= 0.0 && q.y <= height;
      return fluid(q);
    });
    return g;
  }

  /// The two side-wall inlets of `in`: at x = 0 (low side) and x = width (high side), each over
  /// y in [in.height - in.width / 2, in.height + in.width / 2] and the whole depth, for gas_mesh()
  /// (fluid::GasSettings::inlets; the default outlet, the top of the mesh, is the slot's top).
  /// Throws ParameterError unless the openings lie within the walls' height [0, height].
  std::vector<fluid::Inlet> gas_inlets(const SlotInlets& in) const {
    validate();
    in.validate();
    // each opening, inlets.width high, within the side walls, from the floor to slot.height
    require("inlets.height", in.height, Range::closed(0.5 * in.width, height - 0.5 * in.width), "m");
    std::vector<fluid::Inlet> out;
    for (const bool high : {false, true}) {
      fluid::Inlet i;
      i.axis = 0;
      i.high_side = high;
      i.lo = {high ? width : 0.0, in.height - 0.5 * in.width, 0.0};
      i.hi = {high ? width : 0.0, in.height + 0.5 * in.width, depth};
      i.velocity = in.velocity;
      i.temperature = in.temperature;
      i.start_time = in.start_time;
      out.push_back(i);
    }
    return out;
  }

  /// Side walls, floor with the two openings, and the troughs below them.
  Walls walls() const {
    Walls w;
    const auto [t1, t2] = tips();
    const double h = 0.5 * opening_width, yt = -trough_depth;
    const double top_left = taper * top() / height;
    auto add = [&](std::vector<std::array<double, 2>> v) { w.add(PolylineWall{std::move(v), wall_material}); };
    add({{top_left, top()}, {0.0, 0.0}, {t1 - h, 0.0}, {t1 - h, yt}});
    add({{t1 + h, yt}, {t1 + h, 0.0}, {t2 - h, 0.0}, {t2 - h, yt}});
    add({{t2 + h, yt}, {t2 + h, 0.0}, {width, 0.0}, {width - top_left, top()}});
    w.add(PlaneWall{{0.0, yt, 0.0}, {0.0, 1.0, 0.0}, wall_material});
    return w;
  }
};

/// Charging patterns: where across the slot a sphere of a given material may land, both in the
/// initial pour and when it is charged again on top. A pattern is any type with
/// `XRange x_range(std::uint32_t material, double x_left, double x_right) const`
/// (x_left, x_right: the side walls at that height); ring or chute patterns are further types.
struct XRange {
  double lo, hi;         ///< m
  bool outside = false;  ///< land outside [lo, hi] (between the walls) instead of inside
};

/// Every material anywhere: a uniform random mix (the thesis's chapters 4 and 5).
struct UniformMix {
  XRange x_range(std::uint32_t, double xl, double xr) const noexcept { return {xl, xr}; }
};

/// One material (coal) in a central band, the others (ore) around it: the thesis's chapter-6
/// central-coal burden. The ore/coal ratio is the caller's (how many of each it pours and charges).
struct CentralBand {
  std::uint32_t material = 1;  ///< the material charged in the centre (coal)
  double width = 1.0;          ///< m, width of the central band
  double centre = -1;          ///< m, its centre (negative: the middle of the slot)

  void validate(double slot_width) const {
    require("charging.band_width", width, Range::open(0.0, slot_width), "m");
  }
  XRange x_range(std::uint32_t m, double xl, double xr) const noexcept {
    const double c = centre < 0 ? 0.5 * (xl + xr) : centre;
    return {std::max(xl, c - 0.5 * width), std::min(xr, c + 0.5 * width), m != material};
  }
};

namespace detail {
/// A random centre x for a sphere of radius r where the pattern lets it land, clear of the walls.
template <class Pattern>
double pick_x(const Pattern& pat, std::uint32_t material, double xl, double xr, double r, Random& rng) {
  const XRange q = pat.x_range(material, xl, xr);
  const double lo = xl + 1.02 * r, hi = xr - 1.02 * r;
  if (!q.outside) {
    const double a = std::max(lo, q.lo + r), b = std::min(hi, q.hi - r);
    return b > a ? rng.uniform(a, b) : 0.5 * (a + b);
  }
  const double left = std::max(0.0, q.lo - r - lo), right = std::max(0.0, hi - (q.hi + r));
  const double u = rng.uniform(0.0, left + right);
  return u < left ? lo + u : q.hi + r + (u - left);
}
}  // namespace detail

/// Places spheres at random, without overlap, in the slot from the floor up, at a loose solid
/// fraction; gravity then packs them ("pour and settle"). Random sequential addition: each sphere
/// tries random positions in the current layer until one is free. A lattice start would be faster
/// to fill but makes monodisperse spheres crystallise (solid fraction 0.70 instead of about 0.6).
/// Reproducible from the seed.
struct PourFill {
  double solid_fraction = 0.30;  ///< of the loose, poured cloud
  double speed = 0.2;            ///< m/s, random initial speeds (standard deviation per axis)
  double floor_clearance = 0.1;  ///< m above the floor for the lowest spheres
  std::uint64_t seed = 1;

  /// radius_of(k) gives sphere k's radius; add(x, v, k) is called for k = 0 .. count-1.
  /// Returns the height of the top of the cloud.
  template <class RadiusOf, class Add>
  double fill(const SlotGeometry& g, std::size_t count, RadiusOf&& radius_of, Add&& add) const {
    return fill(g, count, radius_of, [](std::size_t) { return std::uint32_t{0}; }, UniformMix{}, add);
  }
  /// The same with each sphere's material (material_of(k)) placed where `pattern` lets it land.
  template <class RadiusOf, class MaterialOf, class Pattern, class Add>
  double fill(const SlotGeometry& g, std::size_t count, RadiusOf&& radius_of, MaterialOf&& material_of,
              const Pattern& pattern, Add&& add) const {
    require("fill.solid_fraction", solid_fraction, Range::open(0.0, 0.45));
    if (count == 0) return 0.0;  // nothing to pour (and no radius to size the hash cells by)
    Random rng(seed);
    double rmax = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const double r = radius_of(k);
      require("particle.radius", r, Range::positive(), "m");
      rmax = std::max(rmax, r);
    }
    // grid hash of placed spheres, cells of 2 rmax, but at most about 1024 along the slot's
    // longest side (tiny spheres in a big slot: larger cells only hold more spheres each, whereas
    // 2 rmax cells would number beyond memory, and beyond int)
    const double c = std::max(2.0 * rmax, std::max({g.width, g.depth, g.top()}) / 1024.0);
    const int nx = std::max(1, static_cast<int>(std::ceil(g.width / c)) + 2);
    const int nz = std::max(1, static_cast<int>(std::floor(g.depth / c)));
    std::vector<std::vector<std::pair<Vec3, double>>> cells;
    auto cell_of = [&](const Vec3& x, int& ix, int& iy, int& iz) {
      ix = std::clamp(static_cast<int>(std::floor(x.x / c)) + 1, 0, nx - 1);
      iy = std::max(0, static_cast<int>(std::floor(x.y / c)));
      iz = std::clamp(static_cast<int>(std::floor(x.z / g.depth * nz)), 0, nz - 1);
    };
    auto at = [&](int ix, int iy, int iz) -> std::vector<std::pair<Vec3, double>>& {
      const std::size_t idx = (static_cast<std::size_t>(iy) * nz + iz) * nx + ix;
      if (idx >= cells.size()) cells.resize(idx + 1);
      return cells[idx];
    };
    auto free_at = [&](const Vec3& x, double r) {
      int ix, iy, iz;
      cell_of(x, ix, iy, iz);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz)
          for (int dx = -1; dx <= 1; ++dx) {
            const int jx = ix + dx, jy = iy + dy, jz = ((iz + dz) % nz + nz) % nz;
            if (jx < 0 || jx >= nx || jy < 0) continue;
            for (const auto& [y, ry] : at(jx, jy, jz)) {
              Vec3 d = y - x;
              d.z -= g.depth * std::nearbyint(d.z / g.depth);
              if (norm2(d) < (r + ry) * (r + ry)) return false;
            }
            if (nz == 1) break;  // a single cell along z: the other dz are the same cell
          }
      return true;
    };
    // fill in layers of height c, each to the target solid fraction
    double y0 = floor_clearance, top = 0;
    std::size_t k = 0;
    while (k < count) {
      const auto [xl, xr] = g.walls_at(y0 + c);
      const double layer_vol = (xr - xl) * c * g.depth;
      double placed = 0;
      int misses = 0;
      while (k < count && placed < solid_fraction * layer_vol && misses < 2000) {
        const double r = radius_of(k);
        const Vec3 x{detail::pick_x(pattern, material_of(k), xl, xr, r, rng), rng.uniform(y0 + r, y0 + c - r),
                     rng.uniform(0.0, g.depth)};
        if (!free_at(x, r)) { ++misses; continue; }
        int ix, iy, iz;
        cell_of(x, ix, iy, iz);
        at(ix, iy, iz).push_back({x, r});
        add(x, Vec3{speed * rng.normal(), speed * rng.normal(), speed * rng.normal()}, k++);
        placed += 4.18879020478639 * r * r * r;
        misses = 0;
        top = std::max(top, x.y + r);
      }
      y0 += c;
      if (k < count && y0 + c > g.top())
        throw ParameterError("particle count", "parameter 'particle count' = " + std::to_string(count) +
                                                   " does not fit the slot's domain when poured at solid fraction " +
                                                   std::to_string(solid_fraction) + "; allowed: at most " +
                                                   std::to_string(k) + " (raise slot.headroom)");
    }
    return top;
  }
};

/// A particle taken out by the screws: what is needed to charge it again.
struct Removed {
  std::uint64_t id;
  double radius;
  std::uint32_t material;
  double mass;
  double temperature = std::numeric_limits<double>::quiet_NaN();  ///< K, when the model has heat
};

/// What the screws and the charger ask of the run they act on: the particles to scan, every
/// rank's share of a few records, a maximum over ranks, and removal and addition by the run's own
/// means. This is a serial Solver's (one store, nothing to gather); scenes/slot_study_ranks.hpp
/// specialises it for a parallel::DomainSolver (owned particles scanned, records all-gathered,
/// its collective remove_if and add), so the same selection runs on every rank on the same data.
template <class S>
struct RunAccess {
  static const auto& store(const S& s) { return s.particles(); }
  static std::size_t scanned(const S& s) { return s.particles().size(); }
  static double dt(const S& s) { return s.settings().dt; }
  template <class T>
  static std::vector<T> all_gather(const S&, std::vector<T> mine) { return mine; }
  static double max(const S&, double v) { return v; }
  static void remove_ids(S& s, const std::vector<std::uint64_t>& sorted_ids) {
    const auto& p = s.particles();
    s.remove_if([&](std::size_t i) { return std::binary_search(sorted_ids.begin(), sorted_ids.end(), p.id[i]); });
  }
  template <class Spec>
  static std::vector<std::uint64_t> add(S& s, const std::vector<Spec>& specs) {
    std::vector<std::uint64_t> ids;
    for (const Spec& q : specs) ids.push_back(s.add_particle(q));
    return ids;
  }
};

/// The two screws: particles whose centres have dropped below the floor through an opening are
/// taken out at a set total mass rate (split evenly between the screws, lowest particle first).
/// A rate <= 0 takes every such particle at once. No backlog builds up: a screw that finds its
/// trough empty does not take more later, so the measured rate falls below the set one when the
/// bed cannot feed it (the summary reports both).
class ScrewDischarge {
 public:
  /// along_screw: the share of each screw's rate taken from spheres resting on the floor over the
  /// screw itself (centres within 1.5 radii of the floor, between the wall and the opening), the
  /// rest through the opening at its tip (default 0: all at the tips, where the thesis's
  /// particles mostly leave). The removal profile along the screw is uniform.
  ScrewDischarge(const SlotGeometry& g, double mass_rate, double along_screw = 0.0)
      : g_(g), rate_(mass_rate), along_(along_screw) {
    require("discharge.mass_rate", mass_rate, Range::finite(), "kg/s");
    require("discharge.along_screw", along_screw, Range::closed(0.0, 1.0));
  }

  /// One step's discharge from `run` (a Solver, or a DomainSolver on every rank: a collective
  /// call there, and every rank gets the same list back).
  template <class S>
  std::vector<Removed> apply(S& run) {
    using A = RunAccess<S>;
    const auto& p = A::store(run);
    const double dt = A::dt(run);
    // the few candidates of either screw, of every rank: the selection below then sees the same
    // records in the same order on every rank (sorted by height or id, never by slot)
    const auto [t1, t2] = g_.tips();
    const double h = 0.5 * g_.opening_width;
    std::vector<Candidate> mine;
    for (std::size_t i = 0, n = A::scanned(run); i < n; ++i) {
      if (p.inv_mass[i] == 0.0) continue;
      const Vec3& x = p.x[i];
      const bool below = x.y < -p.radius[i];
      const bool over = along_ > 0.0 && rate_ > 0.0 && x.y > 0.0 && x.y < 1.5 * p.radius[i] && (x.x < t1 - h || x.x > t2 + h);
      if (below || over) mine.push_back({removed_of(p, i), x.x, x.y, below});
    }
    const std::vector<Candidate> all = A::all_gather(run, std::move(mine));
    std::vector<Removed> out;
    const double mid = 0.5 * g_.width;
    for (int screw = 0; screw < 2; ++screw) {
      std::vector<const Candidate*> cand;  // below the floor, on this screw's side of the slot
      for (const Candidate& c : all)
        if (c.below && ((c.x < mid) == (screw == 0))) cand.push_back(&c);
      if (rate_ <= 0.0) {
        std::sort(cand.begin(), cand.end(), [](auto a, auto b) { return a->r.id < b->r.id; });
        for (auto c : cand) out.push_back(c->r);
        continue;
      }
      budget_[screw] += 0.5 * (1.0 - along_) * rate_ * dt;
      if (along_ > 0.0) {
        // over the screw: resting on the floor between the wall and the opening
        along_budget_[screw] += 0.5 * along_ * rate_ * dt;
        std::vector<const Candidate*> bed;
        for (const Candidate& c : all)
          if (!c.below && (screw == 0 ? c.x < t1 - h : c.x > t2 + h)) bed.push_back(&c);
        std::sort(bed.begin(), bed.end(), [](auto a, auto b) { return a->r.id < b->r.id; });
        while (!bed.empty()) {
          const std::size_t k = static_cast<std::size_t>(rng_.uniform() * double(bed.size())) % bed.size();
          if (along_budget_[screw] < bed[k]->r.mass) break;
          along_budget_[screw] -= bed[k]->r.mass;
          out.push_back(bed[k]->r);
          bed[k] = bed.back();
          bed.pop_back();
        }
        if (bed.empty()) along_budget_[screw] = std::min(along_budget_[screw], m_ref_);
      }
      // lowest first; equal heights by id, so the order is the same whatever the store's
      std::sort(cand.begin(), cand.end(), [](auto a, auto b) { return a->y < b->y || (a->y == b->y && a->r.id < b->r.id); });
      std::size_t k = 0;
      while (k < cand.size() && budget_[screw] >= cand[k]->r.mass) {
        budget_[screw] -= cand[k]->r.mass;
        out.push_back(cand[k++]->r);
      }
      // no backlog: a screw that emptied its trough keeps at most one particle's worth
      if (!cand.empty()) m_ref_ = cand.back()->r.mass;
      if (k == cand.size()) budget_[screw] = std::min(budget_[screw], m_ref_);
    }
    if (!out.empty()) {
      std::vector<std::uint64_t> ids;
      for (const auto& r : out) { ids.push_back(r.id); mass_ += r.mass; }
      std::sort(ids.begin(), ids.end());
      A::remove_ids(run, ids);
      count_ += out.size();
    }
    return out;
  }

  double set_rate() const noexcept { return rate_; }
  double discharged_mass() const noexcept { return mass_; }
  std::size_t discharged_count() const noexcept { return count_; }

  /// Checkpoints (io/checkpoint.hpp): the set rate, what each screw has left to take, its
  /// random state and the counts.
  template <class Out>
  void save(Out& out) const {
    out.put(rate_, along_, budget_, along_budget_, m_ref_, mass_, static_cast<std::uint64_t>(count_));
    out.put(rng_.state()[0], rng_.state()[1], rng_.state()[2], rng_.state()[3]);
  }
  template <class In>
  void load(In& in) {
    std::uint64_t count, st[4];
    in.get(rate_, along_, budget_, along_budget_, m_ref_, mass_, count, st[0], st[1], st[2], st[3]);
    count_ = static_cast<std::size_t>(count);
    rng_.set_state(st);
  }

 private:
  /// A sphere the screws may take: below the floor (at a tip) or resting over a screw.
  struct Candidate {
    Removed r;
    double x, y;  ///< m, its centre across and up the slot
    bool below;
  };

  /// What charging particle i again needs, with its temperature where the store has one.
  template <class P>
  static Removed removed_of(const P& p, std::size_t i) {
    Removed r{p.id[i], p.radius[i], p.material[i], p.mass[i], std::numeric_limits<double>::quiet_NaN()};
    if constexpr (requires { requires P::template has<field::Temperature>; })
      if constexpr (P::template has<field::Temperature>) r.temperature = p.template get<field::Temperature>()[i];
    return r;
  }

  SlotGeometry g_;
  double rate_;
  double along_ = 0.0;
  Random rng_{7};
  double budget_[2] = {0, 0};
  double along_budget_[2] = {0, 0};
  double m_ref_ = 0;
  double mass_ = 0;
  std::size_t count_ = 0;
};

/// Charges particles again on the burden surface: at a random x across the slot, a random depth,
/// at rest, dropped straight down onto the heap: just above the first sphere it would touch
/// coming down (spheres within one diameter of (x, z), periodic in z), so a charged sphere never
/// lands inside the bed nor on another charged one in mid-air. Reproducible from its seed.
template <class Pattern = UniformMix>
class TopCharger {
 public:
  TopCharger(const SlotGeometry& g, std::uint64_t seed, Pattern pattern = {}) : g_(g), rng_(seed), pattern_(pattern) {}
  /// Charged spheres take this temperature, K (NaN: the solver's initial temperature); the
  /// thesis charges at 25 C.
  double feed_temperature = std::numeric_limits<double>::quiet_NaN();

  /// Checkpoints (io/checkpoint.hpp): the random state and the feed temperature.
  template <class Out>
  void save(Out& out) const {
    out.put(feed_temperature, rng_.state()[0], rng_.state()[1], rng_.state()[2], rng_.state()[3]);
  }
  template <class In>
  void load(In& in) {
    std::uint64_t st[4];
    in.get(feed_temperature, st[0], st[1], st[2], st[3]);
    rng_.set_state(st);
  }

  /// Add each removed sphere back into `run` (a Solver, or a DomainSolver on every rank with the
  /// same list: collective there); on_added(new_id, removed) lets the caller carry tags over. A
  /// slot too short to charge in throws before any sphere is added.
  template <class S, class OnAdded>
  void apply(S& run, const std::vector<Removed>& removed, OnAdded&& on_added) {
    if (removed.empty()) return;
    using A = RunAccess<S>;
    const auto& p = A::store(run);
    const std::size_t n = A::scanned(run);
    double dmax = 0;
    for (std::size_t i = 0; i < n; ++i) dmax = std::max(dmax, 2 * p.radius[i]);
    for (const auto& r : removed) dmax = std::max(dmax, 2 * r.radius);
    dmax = A::max(run, dmax);
    // columns in x and z at least one diameter wide: a sphere's possible contacts lie in the 3 x 3
    // columns around its own
    const int nc = std::max(1, static_cast<int>(g_.width / dmax));
    const int nz = std::max(1, static_cast<int>(g_.depth / dmax));
    const std::size_t ncol = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nz);
    const double cw = g_.width / nc;
    auto cx_of = [&](double x) { return std::clamp(static_cast<int>(std::floor(x / cw)), 0, nc - 1); };
    auto cz_of = [&](double z) {
      const double zw = z - g_.depth * std::floor(z / g_.depth);
      return std::clamp(static_cast<int>(zw / g_.depth * nz), 0, nz - 1);
    };
    auto col_of = [&](const Vec3& x) { return static_cast<std::size_t>(cz_of(x.z) * nc + cx_of(x.x)); };
    // each column's top over every rank; only the spheres near it are gathered (a drop that
    // lands lower than they can vouch for is done again with all of them)
    constexpr double none = -std::numeric_limits<double>::infinity();
    std::vector<double> top(ncol, none);
    for (std::size_t i = 0; i < n; ++i) {
      double& t = top[col_of(p.x[i])];
      t = std::max(t, p.x[i].y + p.radius[i]);
    }
    {
      const std::vector<double> tops = A::all_gather(run, top);
      for (std::size_t k = 0; k < tops.size(); ++k) top[k % ncol] = std::max(top[k % ncol], tops[k]);
    }
    double y_top = 0;
    for (double t : top) y_top = std::max(y_top, t);
    std::vector<double> floor_of(ncol);  // below this, a column's spheres were not gathered
    const std::uint64_t st0[4] = {rng_.state()[0], rng_.state()[1], rng_.state()[2], rng_.state()[3]};
    for (double depth : {3.0 * dmax, std::numeric_limits<double>::infinity()}) {
      for (std::size_t c = 0; c < ncol; ++c) floor_of[c] = top[c] - depth;
      std::vector<Placed> near;
      for (std::size_t i = 0; i < n; ++i)
        if (p.x[i].y + p.radius[i] >= floor_of[col_of(p.x[i])]) near.push_back({p.x[i].x, p.x[i].y, p.x[i].z, p.radius[i]});
      std::vector<std::vector<Placed>> col(ncol);
      for (const Placed& q : A::all_gather(run, std::move(near))) col[col_of({q.x, q.y, q.z})].push_back(q);
      rng_.set_state(st0);
      if (auto specs = drop(removed, col, floor_of, y_top, nc, nz, cx_of, cz_of)) {
        const std::vector<std::uint64_t> ids = A::add(run, *specs);
        for (std::size_t k = 0; k < ids.size(); ++k) on_added(ids[k], removed[k]);
        return;
      }
    }
  }

 private:
  struct Placed { double x, y, z, r; };

  /// Where each removed sphere lands, in order, onto the gathered spheres and those dropped before
  /// it; nothing if one lands lower than a column's ungathered spheres could have held it.
  template <class Cx, class Cz>
  std::optional<std::vector<ParticleSpec>> drop(const std::vector<Removed>& removed, std::vector<std::vector<Placed>>& col,
                                                const std::vector<double>& floor_of, double y_top, int nc, int nz,
                                                Cx&& cx_of, Cz&& cz_of) {
    std::vector<ParticleSpec> specs;
    for (const auto& r : removed) {
      const auto [xl, xr] = g_.walls_at(std::min(y_top, g_.top()));
      const double x = detail::pick_x(pattern_, r.material, xl, xr, r.radius, rng_);
      const double z = rng_.uniform(0.0, g_.depth);
      const int cx = cx_of(x), cz = cz_of(z);
      double y = 0;          // the floor
      double vouch = -1e300;  // an ungathered sphere would hold it below this
      for (int dz = -1; dz <= 1; ++dz) {
        if (dz > -1 && dz - (-1) >= nz) break;  // fewer than 3 z columns: each once
        const int jz = ((cz + dz) % nz + nz) % nz;
        for (int jx = std::max(0, cx - 1); jx <= std::min(nc - 1, cx + 1); ++jx) {
          const std::size_t c = static_cast<std::size_t>(jz * nc + jx);
          vouch = std::max(vouch, floor_of[c] + r.radius);
          for (const Placed& q : col[c]) {
            double dzq = q.z - z;
            dzq -= g_.depth * std::nearbyint(dzq / g_.depth);
            const double h2 = (q.x - x) * (q.x - x) + dzq * dzq, rs = q.r + r.radius;
            if (h2 < rs * rs) y = std::max(y, q.y + std::sqrt(rs * rs - h2));
          }
        }
      }
      if (y < vouch) return std::nullopt;
      y += r.radius * 0.05;
      if (y < r.radius * 1.05) y = r.radius * 1.05;
      if (y > g_.top() - r.radius)
        throw ParameterError("slot.headroom", "parameter 'slot.headroom' = " + std::to_string(g_.headroom) +
                                                  " m is too small to charge on top of the bed; allowed: more");
      specs.push_back({{x, y, z}, r.radius, r.material, {}, {}, false, feed_temperature});
      col[static_cast<std::size_t>(cz * nc + cx)].push_back({x, y, z, r.radius});
      y_top = std::max(y_top, y + r.radius);
    }
    return specs;
  }

  SlotGeometry g_;
  Random rng_;
  Pattern pattern_;
};

}  // namespace burden::scenes
