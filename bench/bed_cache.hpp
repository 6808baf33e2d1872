// SPDX-License-Identifier: MIT
// burden benchmarks: the settled slot bed, poured once and cached on disk (positions, radii,
// materials), because pouring 25,000 spheres takes minutes and every benchmark run needs it.
#pragma once
#include <burden/analysis/bed.hpp>
#include <burden/burden.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace bench {

inline burden::MaterialTable thesis_materials() { return burden::scenes::thesis_materials(); }

struct BedSpec {
  std::size_t count = 25000;
  double diameter = 0.06;
  double width = 3.0, height = 6.6;
  double dt = 7.5e-5;
  double settle_time = 4.0;    ///< s, at most
  double rest_threshold = 1e-4;  ///< KE / (N m g d), see analysis::rest_measure
};

inline burden::scenes::SlotGeometry geometry(const BedSpec& s) {
  burden::scenes::SlotGeometry g;
  g.width = s.width;
  g.height = s.height;
  g.depth = 4 * s.diameter;
  g.screw_length = 0.3 * s.width;
  g.opening_width = 4 * s.diameter;
  g.headroom = 1.1 * s.height + 1.0;  // room for the loose poured cloud
  g.wall_material = 1;
  return g;
}

struct Bed {
  std::vector<burden::Vec3> x;
  std::vector<double> r;
};

/// Pour and settle the bed with the given solver type, or read it from `path` if present.
template <class Model>
Bed settled_bed(const BedSpec& spec, const std::string& path) {
  Bed bed;
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::size_t n = 0;
    bool ok = std::fread(&n, sizeof n, 1, f) == 1 && n == spec.count;
    if (ok) {
      bed.x.resize(n);
      bed.r.resize(n);
      ok = std::fread(bed.x.data(), sizeof(burden::Vec3), n, f) == n && std::fread(bed.r.data(), sizeof(double), n, f) == n;
    }
    std::fclose(f);
    if (ok) return bed;
  }
  std::cerr << "bench: pouring and settling " << spec.count << " spheres (cached afterwards in " << path << ")\n";
  const auto g = geometry(spec);
  burden::Settings s;
  s.box = g.box();
  s.dt = spec.dt;
  burden::Solver<Model> solver(thesis_materials(), g.walls(), s);
  burden::scenes::PourFill fill;
  fill.fill(g, spec.count, [&](std::size_t) { return 0.5 * spec.diameter; },
            [&](burden::Vec3 x, burden::Vec3 v, std::size_t) { solver.add_particle({x, 0.5 * spec.diameter, 0, v}); });
  const double m = solver.particles().mass[0];
  while (solver.time() < spec.settle_time) {
    solver.run(1000);
    const double rest = burden::analysis::rest_measure(solver.kinetic_energy(), solver.size(), m, 9.81, spec.diameter);
    std::cerr << "  t " << solver.time() << " s, rest measure " << rest << "\n";
    if (solver.time() > 1.0 && rest < spec.rest_threshold) break;
  }
  bed.x = solver.particles().x;
  bed.r = solver.particles().radius;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    const std::size_t n = bed.x.size();
    std::fwrite(&n, sizeof n, 1, f);
    std::fwrite(bed.x.data(), sizeof(burden::Vec3), n, f);
    std::fwrite(bed.r.data(), sizeof(double), n, f);
    std::fclose(f);
  }
  return bed;
}

/// The thesis's 25,000-sphere bed, or BURDEN_BENCH_PARTICLES spheres in a slot scaled (width and
/// height alike) to hold them at the same packing.
inline BedSpec spec_from_environment() {
  BedSpec s;
  if (const char* n = std::getenv("BURDEN_BENCH_PARTICLES")) {
    s.count = std::strtoul(n, nullptr, 10);
    const double scale = std::sqrt(static_cast<double>(s.count) / 25000.0);
    s.width *= scale;
    s.height *= scale;
  }
  return s;
}

/// settled_bed cached in the working folder as slot_bed_<count>.bin.
template <class Model>
Bed cached_bed(const BedSpec& spec) {
  return settled_bed<Model>(spec, "slot_bed_" + std::to_string(spec.count) + ".bin");
}

/// The environment's bed for Model (spec_from_environment), settled or read from the cache once
/// per process and shared by every benchmark of it.
template <class Model>
const Bed& shared_bed() {
  static const Bed b = cached_bed<Model>(spec_from_environment());
  return b;
}

}  // namespace bench
