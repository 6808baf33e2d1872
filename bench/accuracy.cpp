// SPDX-License-Identifier: MIT
// burden benchmarks: error against run time (issue 6). Runs each validation case at a sweep of
// settings (DEM time step, coupling interval, thermal interval, gas cell size) and reports, per
// setting, the relative error against the analytic or reference answer and the run time (wall
// seconds, CPU ns per particle-step): one CSV per case, one Markdown table of all, a
// work-precision plot per case (log-log error against wall time, one curve per swept setting and
// quantity), the 1 % and 5 % thresholds, and optionally the generated lookup table
// include/burden/report/accuracy_table.hpp that analysis::error_estimate() reads.
//
//   bench_accuracy [--quick] [--out DIR] [--table PATH] [--cases hertz,bed,ergun,heat,slot] [--reuse DIR]
//
// Cases: Hertz impact (contact time and restitution against Hertz theory and e), the settled
// slot bed (solid fraction, coordination number against a fine-dt run of the same seed), Ergun
// pressure drop through a fixed bed (against Ergun's equation at the bed's true porosity), the
// lumped particle in hot gas (against the exponential), the heated packed bed (energy balance),
// and the slot scene with gas and heat (solid velocity field, mean bed temperature, discharged
// mass against a fine-setting run from the same settled bed). Errors are relative (0.01 = 1 %);
// SI units otherwise. --quick is the CI cut (a few points per sweep, small scenes, < 60 s).
#include <burden/analysis/bed.hpp>
#include <burden/analysis/fields.hpp>
#include <burden/burden.hpp>
#include <burden/io/csv.hpp>
#include <burden/report/plot.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "../tests/contact/impact.hpp"
#include "../tests/scenes/slot_bed.hpp"
#include "bed_cache.hpp"
#if BURDEN_ACCURACY_WITH_RS_SLOT
#include "../examples/rs_slot_setup.hpp"
#endif

namespace {

using namespace burden;

// ---------------------------------------------------------------- bookkeeping

/// Wall and CPU time of one run.
class Clock {
 public:
  /// process: the CPU time of the whole process; thread: of the calling thread (runs side by side).
  enum Scope { process, thread };
  explicit Clock(Scope scope = process) : scope_(scope), w0_(std::chrono::steady_clock::now()), c0_(cpu()) {}
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - w0_).count(); }
  double cpu_s() const { return cpu() - c0_; }

 private:
  double cpu() const {
    timespec t{};
    clock_gettime(scope_ == thread ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }
  Scope scope_;
  std::chrono::steady_clock::time_point w0_;
  double c0_;
};

/// One measured point: a case's quantity at one setting.
struct Row {
  std::string scene, quantity, parameter;  ///< parameter: the swept knob (analysis::Knob names) or "floor"
  double value = 0;      ///< the knob's value (dt / t_R, interval in steps, cell size / d)
  std::string setting;   ///< the setting in words (e.g. "dt = t_c/50")
  double measured = 0, reference = 0, error = 0;  ///< error: |measured - reference| / scale
  double wall_s = 0, cpu_s = 0, particle_steps = 0;
  bool is_reference = false;  ///< the fine run the others are measured against
  double ns_per_particle_step() const { return particle_steps > 0 ? 1e9 * cpu_s / particle_steps : 0.0; }
};

struct Options {
  bool quick = false;
  std::string out = "accuracy_out";
  std::string table;  ///< path of the generated header, empty: none
  std::string reuse;  ///< folder of an earlier run: the cases not run now are read from its CSVs
  std::vector<std::string> cases{"hertz", "bed", "ergun", "heat", "slot"};  ///< slot_thesis only when named
  int jobs = 1;                 ///< slot_thesis: runs side by side, one thread each
  std::string bed = "slot_bed_25000.bin";  ///< slot_thesis: the settled bed's cache (bench/bed_cache.hpp)
  double thesis_slot_time = 10;  ///< slot_thesis: s of discharge per run (fields averaged after 2 s)
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream in(s);
  for (std::string w; std::getline(in, w, ',');)
    if (!w.empty()) v.push_back(w);
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  auto value = [&](int& k) -> std::string {
    if (k + 1 >= argc) throw std::invalid_argument(std::string("bench_accuracy: ") + argv[k] + " needs a value");
    return argv[++k];
  };
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--quick") o.quick = true;
    else if (a == "--out") o.out = value(k);
    else if (a == "--table") o.table = value(k);
    else if (a == "--cases") o.cases = split(value(k));
    else if (a == "--reuse") o.reuse = value(k);
    else if (a == "--jobs") o.jobs = std::stoi(value(k));
    else if (a == "--bed") o.bed = value(k);
    else if (a == "--thesis-slot-time") o.thesis_slot_time = std::stod(value(k));
    else if (a == "--help" || a == "-h") {
      std::cout << "bench_accuracy [--quick] [--out DIR] [--table PATH] [--cases hertz,bed,ergun,heat,slot,slot_thesis]\n"
                   "               [--reuse DIR] [--jobs N] [--bed PATH] [--thesis-slot-time S]\n"
                   "  error against run time of the validation cases over sweeps of dt, coupling and thermal\n"
                   "  interval and gas cell size; --quick: the CI cut (< 60 s); --table: write the generated\n"
                   "  lookup header (include/burden/report/accuracy_table.hpp); --reuse: the cases not run\n"
                   "  are read from an earlier run's CSVs in DIR (tables and plots then cover all);\n"
                   "  slot_thesis (only when named, no quick mode): rs_slot --preset thesis's scene from the\n"
                   "  settled 25,000-sphere bed (--bed, poured and cached when absent), dt 7.5e-5 .. 4.7e-4 s\n"
                   "  and the coupling interval, --thesis-slot-time s per run (10), --jobs runs at a time\n";
      std::exit(0);
    } else
      throw std::invalid_argument("bench_accuracy: unknown argument '" + a + "' (see --help)");
  }
  for (const auto& c : o.cases)
    if (c != "hertz" && c != "bed" && c != "ergun" && c != "heat" && c != "slot" && c != "slot_thesis")
      throw std::invalid_argument("bench_accuracy: unknown case '" + c +
                                  "'; allowed: hertz, bed, ergun, heat, slot, slot_thesis");
  if (o.jobs < 1 || o.jobs > 64) throw std::invalid_argument("bench_accuracy: --jobs must be in [1, 64]");
  if (!(o.thesis_slot_time > 2.0)) throw std::invalid_argument("bench_accuracy: --thesis-slot-time must be > 2 s");
  if (o.cases.empty()) throw std::invalid_argument("bench_accuracy: --cases is empty");
  if (!o.reuse.empty() && !std::filesystem::is_directory(o.reuse))
    throw std::invalid_argument("bench_accuracy: --reuse '" + o.reuse + "' is not a folder");
  return o;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

void say(const Row& r) {
  std::printf("  %-14s %-24s %-18s %-22s error %9.3e  wall %7.2f s  %7.1f ns/particle-step%s\n", r.scene.c_str(),
              r.quantity.c_str(), r.parameter.c_str(), r.setting.c_str(), r.error, r.wall_s, r.ns_per_particle_step(),
              r.is_reference ? "  (reference)" : "");
  std::fflush(stdout);
}

// ---------------------------------------------------------------- 1. Hertz impact

struct Elastic {
  using contact = contact::Law<contact::HertzDamped>;
};

/// A 60 mm sphere of Table 4.1 (E 1e7 Pa, 2500 kg/m^3) on a plane wall at 1 m/s, dt = t_c / N:
/// the elastic contact time against Hertz's, and the damped (e = 0.8) rebound against e.
std::vector<Row> hertz_case(const Options& o) {
  using namespace burden_test;
  const double R = 0.03, v = 1.0;
  std::vector<Row> rows;
  const std::vector<double> per_contact = o.quick ? std::vector<double>{10, 100} : std::vector<double>{10, 20, 50, 100, 200, 500, 1000};
  for (double e : {1.0, 0.8}) {
    const Material mat = material(1e7, 2500, e);
    const double m = sphere_mass(mat, R);
    const HertzAnalytic h(e_star(mat), R, m, v);
    const double tR = rayleigh_time(mat, R);
    for (double N : per_contact) {
      MaterialTable mt;
      mt.add(mat);
      Settings st = quiet_settings(h.duration / N);
      st.check_time_step = false;
      {  // untimed: the first use of the damped law solves its c_n(e) once
        Solver<Elastic> s(mt, floor_wall(), st);
        s.add_particle({{0, R + 1e-5, 0}, R, 0, {0, -v, 0}});
        run_impact(s, FloorOverlap{});
      }
      // the impact alone timed (not the solver's construction), repeated until 20 ms have
      // passed, the fastest repetition kept: one impact of 10 steps is too short to time once
      // on a loaded machine
      const Clock total;
      ImpactMeasure r;
      double steps = 0, wall = HUGE_VAL, cpu = HUGE_VAL;
      do {
        Solver<Elastic> s(mt, floor_wall(), st);
        s.add_particle({{0, R + 1e-5, 0}, R, 0, {0, -v, 0}});
        const Clock clock;
        r = run_impact(s, FloorOverlap{});
        wall = std::min(wall, clock.wall());
        cpu = std::min(cpu, clock.cpu_s());
        steps = double(s.step_count());
      } while (total.wall() < 0.02);
      Row row;
      row.scene = "hertz";
      row.parameter = "dt_fraction";
      row.value = st.dt / tR;
      char buf[64];
      std::snprintf(buf, sizeof buf, "dt = t_c/%g", N);
      row.setting = buf;
      row.wall_s = wall;
      row.cpu_s = cpu;
      row.particle_steps = steps;
      if (e == 1.0) {
        row.quantity = "contact_time";
        row.measured = r.duration;
        row.reference = h.duration;
      } else {
        row.quantity = "restitution";
        row.measured = r.v0_out.y / v;
        row.reference = e;
      }
      row.error = rel(row.measured, row.reference);
      say(row);
      rows.push_back(row);
    }
  }
  return rows;
}

// ---------------------------------------------------------------- 2. the settled bed

/// Pour `n` spheres into a slot and settle (rest measure 1e-4, checked every 0.05 s after 1 s, at
/// most t_max) at time step dt: core solid fraction and coordination number.
struct BedResult {
  double solid_fraction = 0, coordination = 0, wall_s = 0, cpu_s = 0, particle_steps = 0;
};

BedResult settle_bed(std::size_t n, double width, double height, double dt, std::uint64_t seed, double t_max,
                     double margin) {
  using namespace slot_test;
  const auto g = slot(width, height);
  Settings st = slot_settings(g, 1);
  st.dt = dt;
  st.check_time_step = false;
  Clock clock;
  SlotSolver s(thesis_materials(), g.walls(), st);
  scenes::PourFill fill;
  fill.seed = seed;
  fill.fill(g, n, [](std::size_t) { return kR; }, [&](Vec3 x, Vec3 v, std::size_t) { s.add_particle({x, kR, 0, v}); });
  const auto check = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(0.05 / dt)));
  double particle_steps = 0;
  while (s.time() < t_max) {
    s.run(check);
    particle_steps += double(check) * double(s.size());
    if (s.time() > 1.0 && rest(s) < 1e-4) break;
  }
  BedResult b;
  const auto& p = s.particles();
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.x[i].y + p.radius[i]);
  const analysis::Region core{{margin, margin, 0.0}, {g.width - margin, top - margin, g.depth}};
  b.solid_fraction = analysis::solid_fraction(p, s.settings().box, core, kD / 20);
  std::size_t contacts = 0;
  s.for_each_contact([&](std::size_t, std::size_t j, const contact::Geometry&, const auto&) {
    if (j < s.size()) ++contacts;
  });
  b.coordination = 2.0 * double(contacts) / double(p.size());
  b.wall_s = clock.wall();
  b.cpu_s = clock.cpu_s();
  b.particle_steps = particle_steps;
  return b;
}

std::vector<Row> bed_case(const Options& o) {
  // full: tests/scenes/test_bed.cpp's bed (core 4 d from the walls, floor and top); quick: a
  // shallower one (core 2 d in)
  const std::size_t n = o.quick ? 600 : 1500;
  const double width = o.quick ? 0.75 : 1.0, height = o.quick ? 0.8 : 1.2, t_max = o.quick ? 1.5 : 3.0;
  const double margin = (o.quick ? 2 : 4) * slot_test::kD;
  const double base = slot_test::kDt;  // Table 4.1's 7.5e-5 s
  const double tR = rayleigh_time(slot_test::thesis_materials()[0], slot_test::kR);
  const double ref_factor = o.quick ? 0.5 : 0.25;
  const std::vector<double> factors = o.quick ? std::vector<double>{2.0} : std::vector<double>{0.5, 1, 2, 4, 8};
  const BedResult ref = settle_bed(n, width, height, ref_factor * base, 1, t_max, margin);
  std::vector<Row> rows;
  auto add = [&](const BedResult& b, double dt, const std::string& parameter, const std::string& setting, bool is_ref) {
    for (int q = 0; q < 2; ++q) {
      Row r;
      r.scene = "bed";
      r.quantity = q == 0 ? "solid_fraction" : "coordination";
      r.parameter = parameter;
      r.value = parameter == "floor" ? 0.0 : dt / tR;
      r.setting = setting;
      r.measured = q == 0 ? b.solid_fraction : b.coordination;
      r.reference = q == 0 ? ref.solid_fraction : ref.coordination;
      r.error = rel(r.measured, r.reference);
      r.wall_s = b.wall_s;
      r.cpu_s = b.cpu_s;
      r.particle_steps = b.particle_steps;
      r.is_reference = is_ref;
      say(r);
      rows.push_back(r);
    }
  };
  auto words = [&](double f) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "dt = %g x 7.5e-5 s", f);
    return std::string(buf);
  };
  add(ref, ref_factor * base, "dt_fraction", words(ref_factor), true);
  for (double f : factors) add(settle_bed(n, width, height, f * base, 1, t_max, margin), f * base, "dt_fraction", words(f), false);
  if (!o.quick)  // the same fine dt, another pour: what randomness alone moves
    add(settle_bed(n, width, height, ref_factor * base, 2, t_max, margin), ref_factor * base, "floor", "reference dt, seed 2", false);
  return rows;
}

// ---------------------------------------------------------------- 3. Ergun

template <class L>
struct BedModel {
  using contact = contact::ThesisLaw;
  using drag = L;
  using grid = fluid::Cartesian<3>;
};

/// Random sequential addition of non-overlapping spheres of diameter d, periodic across x and z
/// over [0, w], centres in y over [y0, y1], to solid fraction phi of that slab.
std::vector<Vec3> random_bed(double d, double w, double y0, double y1, double phi, std::uint64_t seed) {
  const double vp = std::numbers::pi / 6.0 * d * d * d;
  const auto n = static_cast<std::size_t>(phi * w * w * (y1 - y0) / vp);
  Random rng(seed);
  std::vector<Vec3> x;
  const int c = std::max(1, static_cast<int>(w / d)), cy = std::max(1, static_cast<int>((y1 - y0) / d));
  const double sx = w / c, sy = (y1 - y0) / cy;
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(c * c * cy));
  auto cell = [&](int i, int j, int k) { return static_cast<std::size_t>((k * cy + j) * c + i); };
  for (std::uint64_t tries = 0; x.size() < n && tries < 100000000ull; ++tries) {
    const Vec3 p{rng.uniform(0.0, w), rng.uniform(y0, y1), rng.uniform(0.0, w)};
    const int i = std::min(static_cast<int>(p.x / sx), c - 1), j = std::min(static_cast<int>((p.y - y0) / sy), cy - 1),
              k = std::min(static_cast<int>(p.z / sx), c - 1);
    bool free = true;
    for (int dk = -1; dk <= 1 && free; ++dk)
      for (int dj = -1; dj <= 1 && free; ++dj)
        for (int di = -1; di <= 1 && free; ++di) {
          const int jj = j + dj;
          if (jj < 0 || jj >= cy) continue;
          for (std::uint32_t q : cells[cell((i + di + c) % c, jj, (k + dk + c) % c)]) {
            Vec3 s = x[q] - p;
            s.x -= w * std::nearbyint(s.x / w);
            s.z -= w * std::nearbyint(s.z / w);
            if (norm2(s) < d * d) { free = false; break; }
          }
        }
    if (!free) continue;
    cells[cell(i, j, k)].push_back(static_cast<std::uint32_t>(x.size()));
    x.push_back(p);
  }
  return x;
}

/// Frozen spheres of 1 mm at solid fraction 0.35 in a column 6 d wide (periodic packing across),
/// the bed over y in [3 d, 27 d] of a 30 d column; gas (constant density) enters over the bottom
/// at Re_p = rho U d / mu. The cell size h = 6 d / n; -dp/dy is the least-squares slope of the
/// layer-mean pressures whose centres lie in [6 d, 24 d] (3 d from the bed's ends), less rho g,
/// against Ergun's equation at the bed's true porosity and the inlet's superficial velocity.
std::vector<Row> ergun_case(const Options& o) {
  const double d = 1e-3, w = 6 * d, H = 30 * d, mu = 1.8e-5, rho = 1.2, g = 9.81;
  const auto bed = random_bed(d, w, 3 * d, 27 * d, 0.35, 20240601);
  const double eps_true = 1.0 - double(bed.size()) * std::numbers::pi / 6.0 * d * d * d / (w * w * 24 * d);
  const std::vector<int> across = o.quick ? std::vector<int>{2, 4} : std::vector<int>{1, 2, 3, 4};
  std::vector<Row> rows;
  for (double re : {10.0, 100.0}) {
    for (int n : across) {
      const double h = w / n;
      const int ny = 5 * n;
      Clock clock;
      Material m;
      MaterialTable mt;
      mt.add(m);
      Settings st;
      st.box.lo = {0, 0, 0};
      st.box.hi = {w, H, w};
      st.gravity = {0, -g, 0};
      st.dt = 1e-3;
      st.check_time_step = false;
      st.threads = 1;
      fluid::GasSettings gs;
      gs.gas.ideal_gas = false;
      gs.gas.density = rho;
      gs.gas.viscosity = mu;
      gs.gravity = st.gravity;
      gs.solver.max_iterations = 1000;
      fluid::Inlet in;
      in.axis = 1;
      in.lo = st.box.lo;
      in.hi = st.box.hi;
      in.velocity = re * mu / (rho * d);
      in.temperature = gs.gas.temperature;
      gs.inlets.push_back(in);
      fluid::CouplingSettings cs;
      cs.interval = 1;
      using S = Solver<BedModel<drag::ErgunWenYu>>;
      S s(mt, Walls{}, st, S::coupling_type(fluid::Cartesian<3>({n, ny, n}, st.box.lo, st.box.hi), gs, cs));
      for (const Vec3& x : bed) s.add_particle({x, 0.5 * d, 0, {}, {}, true});
      const auto& grid = s.gas().grid();
      auto slope = [&] {  // least squares of the layer means against the layer centres
        double sy = 0, sp = 0, syy = 0, syp = 0;
        int k = 0;
        for (int j = 0; j < ny; ++j) {
          const double y = (j + 0.5) * h;
          if (y < 6 * d - 1e-12 || y > 24 * d + 1e-12) continue;
          double p = 0;
          for (int kk = 0; kk < n; ++kk)
            for (int i = 0; i < n; ++i) p += s.gas().pressure()[grid.index(i, j, kk)];
          p /= n * n;
          sy += y;
          sp += p;
          syy += y * y;
          syp += y * p;
          ++k;
        }
        return -(k * syp - sy * sp) / (k * syy - sy * sy);
      };
      s.prepare();
      double previous = slope();
      int calm = 0, steps = 0;
      for (; steps < 300 && calm < 2; ++steps) {
        s.step();
        const double now = slope();
        calm = std::abs(now - previous) < 1e-9 * std::abs(now) ? calm + 1 : 0;
        previous = now;
      }
      Row r;
      r.scene = "ergun";
      char q[32];
      std::snprintf(q, sizeof q, "dp_dy_Re%g", re);
      r.quantity = q;
      r.parameter = "cell_size";
      r.value = h / d;
      char buf[64];
      std::snprintf(buf, sizeof buf, "h = %.3g d (%d x %d x %d)", h / d, n, ny, n);
      r.setting = buf;
      r.measured = previous - rho * g;
      r.reference = drag::ergun_pressure_gradient(d, eps_true, in.velocity, rho, mu);
      r.error = rel(r.measured, r.reference);
      r.wall_s = clock.wall();
      r.cpu_s = clock.cpu_s();
      r.particle_steps = double(steps) * double(bed.size());
      say(r);
      rows.push_back(r);
    }
  }
  return rows;
}

// ---------------------------------------------------------------- 4. heat

MaterialTable one_material(double density, double cp, double k) {
  Material m;
  m.density = density;
  m.heat_capacity = cp;
  m.conductivity = k;
  MaterialTable t;
  t.add(m);
  return t;
}

fluid::Inlet bottom_inlet(double U, double T, double w) {
  fluid::Inlet in;
  in.axis = 1;
  in.lo = {0, 0, 0};
  in.hi = {w, 0, w};
  in.velocity = U;
  in.temperature = T;
  return in;
}

struct Conv {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<3>;
  using heat = heat::Transfer<heat::NusseltThesis>;
};

/// The lumped particle (tests/heat/integration.cpp): a frozen 10 mm sphere, c_p 6 J/(kg K), in
/// 1273 K gas at 1 m/s, dt 1 ms; gas and heat every N steps (coupling = thermal interval: the
/// convective heat is booked at the exchange). The temperature after one time constant against
/// Tg + (T1 - Tg) exp(-G t / C), relative to the rise Tg - T1.
std::vector<Row> heat_particle_case(const Options& o) {
  const double r = 0.005, rho = 2500, cp = 6, dt = 1e-3;
  const std::vector<int> intervals = o.quick ? std::vector<int>{1, 20} : std::vector<int>{1, 2, 5, 10, 20, 50, 100, 200, 300};
  std::vector<Row> rows;
  for (int N : intervals) {
    Clock clock;
    Settings st;
    st.box.hi = {0.1, 0.4, 0.1};
    st.dt = dt;
    st.check_time_step = false;
    st.gravity = {0, 0, 0};
    st.heat.initial_temperature = 298.15;
    st.heat.interval = N;
    st.threads = 1;
    fluid::GasSettings gs;
    gs.gas.ideal_gas = false;
    gs.gas.temperature = 1273.15;
    gs.gravity = {0, 0, 0};
    gs.inlets = {bottom_inlet(1.0, 1273.15, 0.1)};
    fluid::CouplingSettings cs;
    cs.interval = N;
    using S = Solver<Conv>;
    S s(one_material(rho, cp, 10), Walls{}, st, S::coupling_type(fluid::Cartesian<3>({1, 4, 1}, {0, 0, 0}, {0.1, 0.4, 0.1}), gs, cs));
    s.add_particle({{0.05, 0.15, 0.05}, r, 0, {}, {}, true});
    s.prepare();
    // warm-up of 20 ms at every interval (the first exchange saw the gas at rest), then the curve
    while (s.time() < 0.02 - 1e-12 || s.step_count() % static_cast<std::uint64_t>(N) != 0) s.step();
    const auto& gas = s.gas();
    const std::size_t c = 1;
    const heat::ConvectionInput in{2 * r, gas.void_fraction()[c], norm(gas.velocity(c)), gas.density()[c],
                                   gs.gas.viscosity, gs.gas.conductivity, gs.gas.prandtl};
    const double G = heat::NusseltThesis{}.conductance(in), C = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r * cp;
    const double tau = C / G;
    const auto& T = s.particles().get<field::Temperature>();
    const double t1 = s.time(), T1 = T[0];
    while (s.time() < t1 + tau - 1e-12 || s.step_count() % static_cast<std::uint64_t>(N) != 0) s.step();
    const double Tg = gas.temperature()[c];
    const double expect = Tg + (T1 - Tg) * std::exp(-(s.time() - t1) / tau);
    Row row;
    row.scene = "heat_particle";
    row.quantity = "temperature";
    row.parameter = "thermal_interval";
    row.value = N;
    row.setting = "interval " + std::to_string(N) + " (dt_th/tau " + io::format_number(N * dt / tau, 2) + ")";
    row.measured = T[0];
    row.reference = expect;
    row.error = std::abs(T[0] - expect) / std::abs(Tg - T1);
    row.wall_s = clock.wall();
    row.cpu_s = clock.cpu_s();
    row.particle_steps = double(s.step_count());
    say(row);
    rows.push_back(row);
  }
  return rows;
}

struct HeatBed {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<3>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::ParticleFluidParticle>;
};

/// The heated packed bed (tests/heat/integration.cpp): a cubic stack of frozen 20 mm spheres
/// (c_p 20) under 1273 K gas at 0.5 m/s, dt 1 ms, gas every 50 steps, heat every N (a divisor);
/// 3 s (quick 1 s). Quantities: the energy books' residual (in - out - gas storage - particles'
/// gain - the gas heat still held by the particles) over in - out, and the particles' heat gain
/// against N = 1.
std::vector<Row> heat_bed_case(const Options& o) {
  const double r = 0.01, rho = 2500, cp = 20, k = 10, W = 0.12, H = 0.36;
  const std::vector<int> intervals = o.quick ? std::vector<int>{1, 50} : std::vector<int>{1, 5, 10, 25, 50};
  const int coupling = 50, exchanges = o.quick ? 20 : 60;
  std::vector<Row> rows;
  double gain_ref = 0;
  for (int N : intervals) {
    Clock clock;
    Settings st;
    st.box.hi = {W, H, W};
    st.dt = 1e-3;
    st.check_time_step = false;
    st.max_initial_overlap = 0.1;
    st.heat.interval = N;
    st.threads = 1;
    fluid::GasSettings gs;
    gs.inlets = {bottom_inlet(0.5, 1273.15, W)};
    fluid::CouplingSettings cs;
    cs.interval = coupling;
    using S = Solver<HeatBed>;
    S s(one_material(rho, cp, k), Walls{}, st, S::coupling_type(fluid::Cartesian<3>({3, 9, 3}, {0, 0, 0}, {W, H, W}), gs, cs));
    const double a = 2 * r * 0.999;
    for (double y = r; y < 0.5 * H; y += a)
      for (double x = r; x < W - r + 1e-9; x += a)
        for (double z = r; z < W - r + 1e-9; z += a) s.add_particle({{x, y, z}, r, 0, {}, {}, true});
    s.prepare();
    const auto& p = s.particles();
    auto energy = [&] {
      double e = 0;
      for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * cp * p.get<field::Temperature>()[i];
      return e;
    };
    const double e0 = energy(), dt_gas = st.dt * coupling;
    const auto& r0 = s.coupling().last_report().gas;
    double in = r0.enthalpy_in * dt_gas, out = r0.enthalpy_out * dt_gas, store = r0.energy_storage_rate * dt_gas;
    for (int x = 0; x < exchanges; ++x) {
      s.run(static_cast<std::uint64_t>(coupling));
      const auto& r2 = s.coupling().last_report().gas;
      in += r2.enthalpy_in * dt_gas;
      out += r2.enthalpy_out * dt_gas;
      store += r2.energy_storage_rate * dt_gas;
    }
    const double gain = energy() - e0;
    double in_flight = 0;  // held over the rest of the interval (whole: the run ends on an exchange)
    for (double q : p.get<field::GasHeat>()) in_flight += q * dt_gas;
    if (N == intervals.front()) gain_ref = gain;
    for (int q = 0; q < 2; ++q) {
      Row row;
      row.scene = "heat_bed";
      row.parameter = "thermal_interval";
      row.value = N;
      row.setting = "interval " + std::to_string(N) + " (gas every " + std::to_string(coupling) + ")";
      if (q == 0) {
        row.quantity = "energy_balance";
        row.measured = in - out - store - gain - in_flight;
        row.reference = 0;
        row.error = std::abs(row.measured) / std::abs(in - out);
      } else {
        row.quantity = "heat_gain";
        row.measured = gain;
        row.reference = gain_ref;
        row.error = rel(gain, gain_ref);
        row.is_reference = N == intervals.front();
      }
      row.wall_s = clock.wall();
      row.cpu_s = clock.cpu_s();
      row.particle_steps = double(s.step_count()) * double(p.size());
      say(row);
      rows.push_back(row);
    }
  }
  return rows;
}

// ---------------------------------------------------------------- 5. the slot scene

/// The slot with gas and heat, as examples/heat_study.hpp's HotSlot (ThesisLaw, Di Felice, the
/// Nusselt law, static, collisional and particle-fluid-particle conduction, radiation).
struct HotSlot {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::CollisionalConduction,
                              heat::ParticleFluidParticle, heat::Radiation>;
};
using HotStudy = scenes::SlotStudy<HotSlot>;

struct SlotSpec {
  std::size_t count = 1200;
  double width = 1.0, height = 1.5;
  double discharge = 3.0;  ///< s of discharge, the gas on from its start
  double rate = 18.07;     ///< kg/s for the 3 m slot, scaled by the width (the thesis's solid flux)
};

scenes::SlotStudySettings slot_settings(const SlotSpec& sp, double dt, int coupling, int thermal) {
  scenes::SlotStudySettings ss;
  auto& g = ss.geometry;
  g.width = sp.width;
  g.height = sp.height;
  g.depth = 0.24;
  g.screw_length = 0.3 * sp.width;
  g.opening_width = 0.24;
  g.trough_depth = 0.12;
  g.headroom = 1.0;
  g.wall_material = 1;
  ss.species = {{sp.count, 0.06, 0}};
  ss.dt = dt;
  ss.settle_time = 2.0;
  ss.discharge_rate = sp.rate * sp.width / 3.0;
  ss.seed = 1;
  ss.threads = 1;
  ss.mesh_cells_x = std::max(1, static_cast<int>(std::lround(sp.width / 0.15)));
  ss.mesh_cells_y = std::max(1, static_cast<int>(std::lround(sp.height / 0.15)));
  ss.inlets.height = 0.25;
  ss.inlets.width = 0.2;
  ss.inlets.velocity = 10.2;           // Table 5.1
  ss.inlets.temperature = 1273.15;
  ss.inlets.start_time = 0.0;          // on from the start of each run (the bed is settled already)
  ss.gas.ideal_gas = false;
  ss.gas.temperature = 298.15;
  ss.coupling_interval = coupling;
  ss.heat.interval = thermal;
  ss.heat.initial_temperature = 298.15;
  ss.heat.ambient_temperature = 298.15;
  return ss;
}

MaterialTable slot_materials() {
  MaterialTable m;
  Material ore = scenes::thesis_ore();  // Table 5.1: c_p 6 J/(kg K), so the bed heats in seconds
  m.add(ore);
  Material wall = ore;
  wall.name = "wall";
  m.add(wall);
  return m;
}

/// A settled bed: positions and spins of a poured and settled slot.
struct Settled {
  std::vector<Vec3> x, v, w;
  std::vector<double> r;
};

Settled settle_slot(const SlotSpec& sp) {
  auto ss = slot_settings(sp, 7.5e-5, 50, 50);
  ss.inlets.start_time = 1e300;  // settled without gas: this bed is the shared start, not compared
  HotStudy st(ss, slot_materials());
  st.pour();
  st.settle([] {});
  const auto& p = st.solver().particles();
  return {p.x, p.v, p.w, p.radius};
}

struct SlotResult {
  std::vector<double> T_mean;      ///< mass-weighted mean bed temperature at the samples, K
  std::vector<Vec3> velocity;      ///< solid velocity per SlabField cell, over the discharge
  std::vector<double> cell_mass;
  std::vector<double> profile;     ///< mass-weighted mean v_y per column (the descent profile), m/s
  double discharged = 0;           ///< kg
  double pressure_drop = 0;        ///< Pa, inlets' height to the mesh's top, mid-slot, time-averaged
  double wall_s = 0, cpu_s = 0, particle_steps = 0;
};

/// The averaged velocity field of `field`, its cells' masses and its descent profile, into `out`.
void take_fields(SlotResult& out, const analysis::SlabField& field) {
  out.velocity = field.velocities();
  for (std::size_t c = 0; c < field.size(); ++c) out.cell_mass.push_back(field.mass(c));
  for (int i = 0; i < field.nx(); ++i) {
    double m = 0, mv = 0;
    for (int j = 0; j < field.ny(); ++j) {
      const std::size_t c = field.index(i, j);
      if (field.mass(c) > 0 && std::isfinite(out.velocity[c].y)) {
        m += field.mass(c);
        mv += field.mass(c) * out.velocity[c].y;
      }
    }
    out.profile.push_back(m > 0 ? mv / m : 0.0);
  }
}

/// One run from the settled bed at the given settings: the study's pieces (slot_study.hpp) put
/// together here rather than through SlotStudy, because the transplanted bed's resting overlaps
/// (up to about 6 % of the radius under its own weight) need Settings::max_initial_overlap above
/// its default, which SlotStudySettings does not pass on.
SlotResult run_slot(const SlotSpec& sp, const Settled& bed, double dt, int coupling, int thermal) {
  Clock clock;
  const scenes::SlotStudySettings ss = slot_settings(sp, dt, coupling, thermal);
  const auto& g = ss.geometry;
  Settings set;
  set.box = g.box();
  set.dt = dt;
  set.threads = 1;
  set.design_impact_speed = std::sqrt(2 * 9.81 * g.height);
  set.max_initial_overlap = 0.15;
  set.heat = ss.heat;
  fluid::GasSettings gs;
  gs.gas = ss.gas;
  gs.solver = ss.gas_solver;
  gs.inlets = g.gas_inlets(ss.inlets);
  gs.gravity = set.gravity;
  fluid::CouplingSettings cs;
  cs.interval = coupling;
  cs.require_coverage = false;  // charged spheres fall from above the mesh
  using S = Solver<HotSlot>;
  S s(slot_materials(), g.walls(), set, S::coupling_type(g.gas_mesh(ss.mesh_cells_x, ss.mesh_cells_y), gs, cs));
  scenes::ScrewDischarge screws(g, ss.discharge_rate, ss.along_screw);
  scenes::TopCharger<scenes::UniformMix> charger(g, ss.seed + 1);
  charger.feed_temperature = ss.feed_temperature;
  for (std::size_t i = 0; i < bed.x.size(); ++i) s.add_particle({bed.x[i], bed.r[i], 0, bed.v[i], bed.w[i]});
  s.prepare();
  analysis::SlabField field(std::max(1, static_cast<int>(std::lround(g.width / 0.15))),
                            std::max(1, static_cast<int>(std::lround(g.height / 0.15))), {0, 0, 0},
                            {g.width, g.height, g.depth});
  const auto steps = static_cast<std::uint64_t>(std::llround(sp.discharge / dt));
  const auto sample = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(0.05 / dt)));
  SlotResult out;
  out.T_mean.push_back(analysis::mean_temperature(s.particles()));
  for (std::uint64_t k = 1; k <= steps; ++k) {
    s.step();
    const auto removed = screws.apply(s);
    charger.apply(s, removed, [](std::uint64_t, const scenes::Removed&) {});
    out.particle_steps += double(s.size());
    if (k % sample == 0) {
      field.add(s.particles());
      out.T_mean.push_back(analysis::mean_temperature(s.particles()));
    }
  }
  take_fields(out, field);
  out.discharged = screws.discharged_mass();
  out.wall_s = clock.wall();
  out.cpu_s = clock.cpu_s();
  return out;
}

/// The quantities' deviation of `a` from the reference `ref`: the velocity fields' L2 difference
/// (mass-weighted, over the cells both filled) over the reference's L2 norm; the mean bed
/// temperature curves' largest difference over the reference's rise; the discharged mass's
/// relative difference; the descent profiles' (v_y per column, averaged over the height) L2
/// difference over the reference's norm, less noisy than the cell field.
/// The velocity fields' mass-weighted L2 difference over the reference's norm (cells both filled),
/// and the descent profiles' L2 difference over the reference's.
std::array<double, 2> field_errors(const SlotResult& a, const SlotResult& ref) {
  double num = 0, den = 0;
  for (std::size_t c = 0; c < ref.velocity.size(); ++c) {
    const Vec3 u = a.velocity[c], v = ref.velocity[c];
    if (!(std::isfinite(u.x) && std::isfinite(v.x))) continue;
    const double w = ref.cell_mass[c];
    num += w * ((u.x - v.x) * (u.x - v.x) + (u.y - v.y) * (u.y - v.y));
    den += w * (v.x * v.x + v.y * v.y);
  }
  double pn = 0, pd = 0;
  for (std::size_t i = 0; i < ref.profile.size(); ++i) {
    pn += (a.profile[i] - ref.profile[i]) * (a.profile[i] - ref.profile[i]);
    pd += ref.profile[i] * ref.profile[i];
  }
  return {std::sqrt(num / std::max(den, 1e-300)), std::sqrt(pn / std::max(pd, 1e-300))};
}

std::array<double, 4> slot_errors(const SlotResult& a, const SlotResult& ref) {
  const auto fe = field_errors(a, ref);
  double dT = 0;
  const std::size_t n = std::min(a.T_mean.size(), ref.T_mean.size());
  for (std::size_t k = 0; k < n; ++k) dT = std::max(dT, std::abs(a.T_mean[k] - ref.T_mean[k]));
  const double rise = std::abs(ref.T_mean[n - 1] - ref.T_mean[0]);
  return {fe[0], dT / std::max(rise, 1e-300), rel(a.discharged, std::max(ref.discharged, 1e-300)), fe[1]};
}

std::vector<Row> slot_case(const Options& o) {
  SlotSpec sp;
  if (o.quick) {
    sp.count = 300;
    sp.width = 0.75;
    sp.height = 1.2;
    sp.discharge = 0.5;
  }
  const double base_dt = 7.5e-5;
  const int base_c = 50, base_th = 50;
  const double tR = rayleigh_time(slot_materials()[0], 0.03);
  std::cout << "  slot: pouring and settling " << sp.count << " spheres\n" << std::flush;
  const Settled bed = settle_slot(sp);
  std::vector<Row> rows;
  const char* names[4] = {"velocity_field", "mean_temperature", "discharged_mass", "descent_profile"};
  auto report = [&](const SlotResult& res, const SlotResult& ref, const std::string& parameter, double value,
                    const std::string& setting, bool is_ref) {
    const auto e = slot_errors(res, ref);
    for (int q = 0; q < 4; ++q) {
      Row r;
      r.scene = "slot";
      r.quantity = names[q];
      r.parameter = parameter;
      r.value = value;
      r.setting = setting;
      r.measured = q == 2 ? res.discharged : q == 1 ? res.T_mean.back() : 0.0;
      r.reference = q == 2 ? ref.discharged : q == 1 ? ref.T_mean.back() : 0.0;
      r.error = is_ref ? 0.0 : e[static_cast<std::size_t>(q)];
      r.wall_s = res.wall_s;
      r.cpu_s = res.cpu_s;
      r.particle_steps = res.particle_steps;
      r.is_reference = is_ref;
      say(r);
      rows.push_back(r);
    }
  };
  auto words = [](const char* what, double v) {
    std::ostringstream s;
    s << what << " " << v;
    return s.str();
  };
  if (!o.quick) {  // the defaults twice, dt changed by 1 ppm: what chaos alone makes of a change that should not matter
    const SlotResult a = run_slot(sp, bed, base_dt, base_c, base_th), b = run_slot(sp, bed, base_dt * (1 + 1e-6), base_c, base_th);
    report(b, a, "floor", 0.0, "defaults, dt x (1 + 1e-6)", false);
  }
  // each sweep against its own finest point, the other two settings at the thesis's defaults
  {
    const std::vector<double> f = o.quick ? std::vector<double>{0.5, 2} : std::vector<double>{0.25, 0.5, 1, 2, 4, 6, 8};
    const SlotResult ref = run_slot(sp, bed, f[0] * base_dt, base_c, base_th);
    report(ref, ref, "dt_fraction", f[0] * base_dt / tR, words("dt x", f[0]), true);
    for (std::size_t k = 1; k < f.size(); ++k)
      report(run_slot(sp, bed, f[k] * base_dt, base_c, base_th), ref, "dt_fraction", f[k] * base_dt / tR,
             words("dt x", f[k]), false);
  }
  {
    const std::vector<int> c = o.quick ? std::vector<int>{10, 100} : std::vector<int>{5, 10, 25, 50, 100, 200, 400, 800};
    const SlotResult ref = run_slot(sp, bed, base_dt, c[0], base_th);
    report(ref, ref, "coupling_interval", c[0], words("coupling", c[0]), true);
    for (std::size_t k = 1; k < c.size(); ++k)
      report(run_slot(sp, bed, base_dt, c[k], base_th), ref, "coupling_interval", c[k], words("coupling", c[k]), false);
  }
  {
    const std::vector<int> t = o.quick ? std::vector<int>{5, 50} : std::vector<int>{1, 10, 25, 50, 100, 200, 400};
    const SlotResult ref = run_slot(sp, bed, base_dt, base_c, t[0]);
    report(ref, ref, "thermal_interval", t[0], words("thermal", t[0]), true);
    for (std::size_t k = 1; k < t.size(); ++k)
      report(run_slot(sp, bed, base_dt, base_c, t[k]), ref, "thermal_interval", t[k], words("thermal", t[k]), false);
  }
  return rows;
}

// ---------------------------------------------------------------- 6. the chapter-4 slot at thesis scale

#if BURDEN_ACCURACY_WITH_RS_SLOT
/// rs_slot --preset thesis's scene (examples/rs_slot_setup.hpp: its options, study settings and
/// materials, so the two cannot drift apart): 25,000 spheres of Table 4.1 in the 3.0 m x 6.6 m
/// slot, Di Felice drag on the 20 x 44 gas mesh, the inlets at 4 m/s opened at the discharge's
/// start, 36.14 kg/s through the screws, charging on the surface. Every run starts from the
/// benchmarks' settled bed (bench/bed_cache.hpp, the same geometry; poured once and cached as
/// slot_bed_25000.bin in the working folder, or --bed), positions carried over, at rest.
struct ThesisSlotPoint {
  std::string parameter, setting;
  double dt = 7.5e-5;
  int coupling = 50;
  double value = 0;  ///< the table's knob value (dt / t_R, or the coupling interval at 7.5e-5 s)
  int reference = -1;  ///< index of the point it is measured against; -1: it is a reference
};

SlotResult run_thesis_slot(const bench::Bed& bed, double dt, int coupling, double duration, double skip) {
  Clock clock(Clock::thread);
  rs_slot_setup::Options o;
  o.preset = "thesis";
  o.dt = dt;
  o.coupling_interval = coupling;
  o.threads = 1;
  o.budget.target = 0;  // these settings exactly: the study measures what the budget reads
  rs_slot_setup::apply_preset(o);
  scenes::SlotStudySettings ss = rs_slot_setup::study_settings(o);
  ss.inlets.start_time = 0;  // the gas on from the discharge's start, as rs_slot opens it
  const auto& g = ss.geometry;
  Settings set = scenes::detail::study_solver_settings(ss);
  set.max_initial_overlap = 0.5;  // the settled bed is the same law's equilibrium: up to 0.26 R at its foot
  using S = Solver<rs_slot_setup::SlotGas<>>;
  S s(rs_slot_setup::materials(o), g.walls(), set, scenes::detail::study_coupling<S::coupling_type>(ss, set));
  scenes::ScrewDischarge screws(g, ss.discharge_rate, ss.along_screw);
  scenes::TopCharger<scenes::UniformMix> charger(g, ss.seed + 1);
  for (std::size_t i = 0; i < bed.x.size(); ++i) s.add_particle({bed.x[i], bed.r[i], 0, {0, 0, 0}});
  s.prepare();
  analysis::SlabField field(ss.mesh_cells_x, ss.mesh_cells_y, {0, 0, 0}, {g.width, g.height, g.depth});
  const auto steps = static_cast<std::uint64_t>(std::llround(duration / dt));
  const auto from = static_cast<std::uint64_t>(std::llround(skip / dt));
  const auto sample = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(0.05 / dt)));
  const auto& mg = s.gas().grid();
  const auto lo = mg.cell_of({0.5 * g.width, o.inlet_height, 0}), hi = mg.cell_of({0.5 * g.width, g.height, 0});
  SlotResult out;
  double dp = 0;
  int dp_samples = 0;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    s.step();
    const auto removed = screws.apply(s);
    charger.apply(s, removed, [](std::uint64_t, const scenes::Removed&) {});
    out.particle_steps += double(s.size());
    if (k > from && k % sample == 0) {
      field.add(s.particles());
      const auto& p = s.gas().pressure();
      dp += p[mg.index(lo[0], lo[1])] - p[mg.index(hi[0], hi[1])];
      ++dp_samples;
    }
  }
  take_fields(out, field);
  out.discharged = screws.discharged_mass();
  out.pressure_drop = dp / std::max(1, dp_samples);
  out.wall_s = clock.wall();
  out.cpu_s = clock.cpu_s();
  return out;
}

std::vector<Row> slot_thesis_case(const Options& o) {
  const double base_dt = 7.5e-5;  // Table 4.1
  const double tR = rayleigh_time(scenes::thesis_burden_material(), 0.03);
  // the gas steps every 3.75 ms (the thesis's 50 x 7.5e-5 s) along the dt sweep, so that it
  // measures the DEM step alone; the coupling sweep at 3.75e-4 s, with its value given as the
  // coupling interval of equal gas step at 7.5e-5 s (analysis::error_estimate's convention)
  std::vector<ThesisSlotPoint> pts;
  auto add = [&](std::string parameter, double dt, int coupling, double value, int ref, std::string words) {
    pts.push_back({std::move(parameter), std::move(words), dt, coupling, value, ref});
    return static_cast<int>(pts.size()) - 1;
  };
  auto label = [](double dt, int c) {
    std::ostringstream w;
    w << "dt " << dt << " s, gas every " << c << " (" << 1e3 * c * dt << " ms)";
    return w.str();
  };
  if (o.quick) throw std::invalid_argument("bench_accuracy: case slot_thesis has no quick mode (it is run by hand)");
  const std::vector<std::pair<double, int>> dts{{7.5e-5, 50}, {1.5e-4, 25}, {2.5e-4, 15}, {3.75e-4, 10}, {4.6875e-4, 8}};
  const int ref = add("dt_fraction", dts[0].first, dts[0].second, dts[0].first / tR, -1, label(dts[0].first, dts[0].second));
  add("floor", base_dt * (1 + 1e-6), 50, 0, ref, "dt 7.5e-5 s x (1 + 1e-6), gas every 50");
  for (std::size_t k = 1; k < dts.size(); ++k)
    add("dt_fraction", dts[k].first, dts[k].second, dts[k].first / tR, ref, label(dts[k].first, dts[k].second));
  {
    const double dt = 3.75e-4;
    const int cref = add("coupling_interval", dt, 5, 5 * dt / base_dt, -1, label(dt, 5));
    for (int c : {10, 20, 40}) add("coupling_interval", dt, c, c * dt / base_dt, cref, label(dt, c));
  }
  const double duration = o.thesis_slot_time, skip = 2.0;
  const bench::BedSpec spec;  // 25,000 spheres, 3.0 m x 6.6 m
  std::cout << "  slot_thesis: " << spec.count << " spheres from " << o.bed << ", " << pts.size() << " runs of " << duration
            << " s of discharge (fields averaged after " << skip << " s), " << o.jobs << " at a time\n" << std::flush;
  const bench::Bed bed = bench::settled_bed<slot_test::SlotDem>(spec, o.bed);
  // the runs are independent: o.jobs of them at a time, each on one thread
  std::vector<SlotResult> res(pts.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> failed(pts.size());
  auto worker = [&] {
    for (std::size_t k; (k = next++) < pts.size();) {
      try {
        res[k] = run_thesis_slot(bed, pts[k].dt, pts[k].coupling, duration, skip);
        std::printf("  slot_thesis: %-40s done, %.0f s wall\n", pts[k].setting.c_str(), res[k].wall_s);
        std::fflush(stdout);
      } catch (...) {
        failed[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> team;
  for (int j = 0; j < std::max(1, o.jobs); ++j) team.emplace_back(worker);
  for (auto& t : team) t.join();
  for (auto& f : failed)
    if (f) std::rethrow_exception(f);
  std::vector<Row> rows;
  const char* names[4] = {"velocity_field", "descent_profile", "discharged_mass", "pressure_drop"};
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const bool is_ref = pts[k].reference < 0;
    const SlotResult& r = res[k];
    const SlotResult& rf = is_ref ? r : res[static_cast<std::size_t>(pts[k].reference)];
    const auto fe = field_errors(r, rf);
    const double e[4] = {fe[0], fe[1], rel(r.discharged, std::max(rf.discharged, 1e-300)),
                         rel(r.pressure_drop, rf.pressure_drop)};
    const double measured[4] = {0, 0, r.discharged, r.pressure_drop}, reference[4] = {0, 0, rf.discharged, rf.pressure_drop};
    for (int q = 0; q < 4; ++q) {
      Row row;
      row.scene = "slot_thesis";
      row.quantity = names[q];
      row.parameter = pts[k].parameter;
      row.value = pts[k].value;
      row.setting = pts[k].setting;
      row.measured = measured[q];
      row.reference = reference[q];
      row.error = is_ref ? 0.0 : e[q];
      row.wall_s = r.wall_s;
      row.cpu_s = r.cpu_s;
      row.particle_steps = r.particle_steps;
      row.is_reference = is_ref;
      say(row);
      rows.push_back(row);
    }
  }
  return rows;
}
#endif

// ---------------------------------------------------------------- outputs

/// Rows back from a CSV that write_csv wrote (fields without commas or quotes, as ours are).
std::vector<Row> read_csv(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("bench_accuracy: --reuse: cannot read '" + path + "'");
  std::vector<Row> rows;
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::vector<std::string> c;
    std::string cell;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) { c.push_back(cell); cell.clear(); }
      else cell += ch;
    }
    c.push_back(cell);
    if (c.size() != 13) throw std::invalid_argument("bench_accuracy: --reuse: bad row in '" + path + "': " + line);
    Row r;
    r.scene = c[0];
    r.quantity = c[1];
    r.parameter = c[2];
    r.value = std::stod(c[3]);
    r.setting = c[4];
    r.measured = std::stod(c[5]);
    r.reference = std::stod(c[6]);
    r.error = std::stod(c[7]);
    r.wall_s = std::stod(c[8]);
    r.cpu_s = std::stod(c[9]);
    r.particle_steps = std::stod(c[10]);
    r.is_reference = c[12] == "1";
    rows.push_back(r);
  }
  return rows;
}

void write_csv(const std::string& path, const std::vector<Row>& rows) {
  io::CsvWriter w(path, {"scene", "quantity", "parameter", "value", "setting", "measured", "reference", "rel_error",
                         "wall_s", "cpu_s", "particle_steps", "cpu_ns_per_particle_step", "is_reference"});
  for (const Row& r : rows)
    w.row(r.scene, r.quantity, r.parameter, r.value, r.setting, r.measured, r.reference, r.error, r.wall_s, r.cpu_s,
          r.particle_steps, r.ns_per_particle_step(), r.is_reference ? 1 : 0);
}

/// The largest swept value whose error stays at or below `limit` with every finer value also
/// below it, interpolated log-log to the crossing; NaN where the first point past the reference
/// (or the first point, in a sweep against an analytic answer) is above already; +inf where no
/// point exceeds it (the sweep's end is then the threshold's lower bound).
double threshold(std::vector<Row> pts, double limit) {
  std::sort(pts.begin(), pts.end(), [](const Row& a, const Row& b) { return a.value < b.value; });
  const std::size_t first = !pts.empty() && pts.front().is_reference ? 1 : 0;
  for (std::size_t k = first; k < pts.size(); ++k) {
    if (pts[k].error <= limit) continue;
    if (k == first) return std::nan("");
    const Row &a = pts[k - 1], &b = pts[k];
    const double f = std::log(limit / a.error) / std::log(b.error / a.error);
    return std::exp(std::log(a.value) + f * std::log(b.value / a.value));
  }
  return HUGE_VAL;
}

std::string fmt(double v, int digits = 3) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return "beyond";
  return io::format_number(v, digits);
}

using Key = std::tuple<std::string, std::string, std::string>;  // scene, quantity, parameter

std::map<Key, std::vector<Row>> sweeps(const std::vector<Row>& rows) {
  std::map<Key, std::vector<Row>> m;
  for (const Row& r : rows)
    if (r.parameter != "floor") m[{r.scene, r.quantity, r.parameter}].push_back(r);
  return m;
}

void write_plot(const std::string& path, const std::string& scene, const std::vector<Row>& rows) {
  io::LinePlot plot(900, 600);
  plot.title("work-precision: " + scene)
      .x_label("wall time per run (s)")
      .y_label("relative error")
      .x_scale(io::Scale::log)
      .y_scale(io::Scale::log);
  for (const auto& [key, pts] : sweeps(rows)) {
    if (std::get<0>(key) != scene) continue;
    io::Series s;
    s.name = std::get<1>(key) + " vs " + std::get<2>(key);
    s.style = io::Style::line_and_markers;
    auto sorted = pts;
    std::sort(sorted.begin(), sorted.end(), [](const Row& a, const Row& b) { return a.wall_s < b.wall_s; });
    for (const Row& r : sorted)
      if (!r.is_reference && r.error > 0) {
        s.x.push_back(r.wall_s);
        s.y.push_back(r.error);
      }
    if (!s.x.empty()) plot.add(s);
  }
  // the legend in the corner with the fewest points (axes widened to whole decades, as plot.hpp does)
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (const auto& sr : plot.series())
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      x0 = std::min(x0, std::log10(sr.x[i]));
      x1 = std::max(x1, std::log10(sr.x[i]));
      y0 = std::min(y0, std::log10(sr.y[i]));
      y1 = std::max(y1, std::log10(sr.y[i]));
    }
  x0 = std::floor(x0 + 1e-9), x1 = std::max(std::ceil(x1 - 1e-9), x0 + 1);
  y0 = std::floor(y0 + 1e-9), y1 = std::max(std::ceil(y1 - 1e-9), y0 + 1);
  const io::Corner corners[4] = {io::Corner::top_right, io::Corner::bottom_left, io::Corner::bottom_right, io::Corner::top_left};
  int best = 0, fewest = 1 << 30;
  for (int c = 0; c < 4; ++c) {
    const bool right = c == 0 || c == 2, top = c == 0 || c == 3;
    int n = 0;
    for (const auto& sr : plot.series())
      for (std::size_t i = 0; i < sr.x.size(); ++i) {
        const double u = (std::log10(sr.x[i]) - x0) / (x1 - x0), w = (std::log10(sr.y[i]) - y0) / (y1 - y0);
        if ((right ? u > 0.45 : u < 0.55) && (top ? w > 0.55 : w < 0.45)) ++n;
      }
    if (n < fewest) { fewest = n; best = c; }
  }
  plot.legend(corners[best]);
  plot.write(path);
}

void write_markdown(const std::string& path, const std::vector<Row>& rows, const Options& o, double total_s,
                    const std::string& reused) {
  std::ofstream f(path);
  f << "# burden accuracy study (" << (o.quick ? "quick" : "full") << " mode)\n\n"
    << "Generated by `bench_accuracy" << (o.quick ? " --quick" : "") << "`; " << fmt(total_s, 3) << " s wall"
    << (reused.empty() ? "" : " for the cases run (read back from " + o.reuse + ":" + reused + ")")
    << ". Errors are relative (0.01 = 1 %); times are one thread, noisy on a shared machine.\n\n"
    << "## Thresholds\n\nThe largest setting (dt as a fraction of the Rayleigh time, intervals in DEM steps, cell size in "
       "d) at which the error stays within 1 % and 5 % (interpolated log-log between the points around the "
       "crossing; `> x`: within it over the whole sweep up to x; `< x`: above it already at x, the first point past "
       "the reference).\n\n"
    << "| scene | quantity | setting | swept | 1 % | 5 % | largest error |\n|---|---|---|---|---|---|---|\n";
  for (const auto& [key, pts] : sweeps(rows)) {
    double lo = HUGE_VAL, hi = -HUGE_VAL, first = HUGE_VAL, worst = 0;
    for (const Row& r : pts) {
      lo = std::min(lo, r.value);
      hi = std::max(hi, r.value);
      if (!r.is_reference) first = std::min(first, r.value);
      worst = std::max(worst, r.error);
    }
    auto th = [&](double limit) {
      const double t = threshold(pts, limit);
      return std::isinf(t) ? "> " + fmt(hi) : std::isnan(t) ? "< " + fmt(first) : fmt(t);
    };
    f << "| " << std::get<0>(key) << " | " << std::get<1>(key) << " | " << std::get<2>(key) << " | " << fmt(lo) << " .. "
      << fmt(hi) << " | " << th(0.01) << " | " << th(0.05) << " | " << fmt(worst) << " |\n";
  }
  f << "\n## All points\n\n| scene | quantity | setting | value | measured | reference | error | wall s | CPU ns/particle-step |\n"
    << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    f << "| " << r.scene << " | " << r.quantity << " | " << r.setting << (r.is_reference ? " (reference)" : "")
      << (r.parameter == "floor" ? " (floor)" : "") << " | " << fmt(r.value, 4) << " | "
      << fmt(r.measured, 5) << " | " << fmt(r.reference, 5) << " | " << fmt(r.error, 3) << " | " << fmt(r.wall_s, 3)
      << " | " << fmt(r.ns_per_particle_step(), 4) << " |\n";
}

/// The generated lookup header (report/accuracy.hpp reads it).
void write_table(const std::string& path, const std::vector<Row>& rows, const Options& o) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("bench_accuracy: cannot write '" + path + "'");
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  f << "// SPDX-License-Identifier: MIT\n"
    << "// In the burden::report component (link burden::report): reporting, not the simulator.\n"
    << "// burden::analysis: the accuracy study's measured errors, GENERATED by bench/accuracy.cpp\n"
    << "// (`bench_accuracy" << (o.quick ? " --quick" : "") << " --table <this file>`, " << date
    << "); do not edit: rerun the study.\n"
    << "// Each point: a scene's quantity at one value of one swept setting (the others at the thesis's\n"
    << "// defaults: dt 7.5e-5 s, gas every 50 steps, heat every 50), and its relative deviation from the\n"
    << "// analytic answer or the sweep's finest run (error 0: that reference). parameter: dt_fraction (dt\n"
    << "// over the Rayleigh time), coupling_interval and thermal_interval (DEM steps), cell_size (gas cell\n"
    << "// over d), or floor (a change that should not matter: another pour, dt x (1 + 1e-6)). The\n"
    << "// slot_thesis scene's dt sweep keeps the gas step at 3.75 ms, and its coupling sweep ran at\n"
    << "// dt 3.75e-4 s, its values the interval of equal gas step at accuracy_study_dt.\n"
    << "// Read through report/accuracy.hpp.\n"
    << "#pragma once\n\nnamespace burden::analysis {\n\n"
    << "struct AccuracyPoint {\n  const char* scene;\n  const char* quantity;\n  const char* parameter;\n"
    << "  double value;  ///< dt / t_R, DEM steps, or cell size / d\n  double error;  ///< relative\n};\n\n"
    << "inline constexpr const char* accuracy_study_mode = \"" << (o.quick ? "quick" : "full") << "\";\n"
    << "/// s: the time step the intervals' sweeps ran at (an interval's value is in steps of it)\n"
    << "inline constexpr double accuracy_study_dt = 7.5e-5;\n\n"
    << "inline constexpr AccuracyPoint accuracy_points[] = {\n";
  char buf[256];
  for (const Row& r : rows) {
    std::snprintf(buf, sizeof buf, "    {\"%s\", \"%s\", \"%s\", %.6g, %.4g},\n", r.scene.c_str(), r.quantity.c_str(),
                  r.parameter.c_str(), r.value, r.error);
    f << buf;
  }
  f << "};\n\n}  // namespace burden::analysis\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::filesystem::create_directories(o.out);
    const Clock total;
    std::vector<Row> all;
    std::string reused;
    auto run = [&](const std::string& name, auto&& fn) {
      if (std::find(o.cases.begin(), o.cases.end(), name) == o.cases.end()) {
        const std::string old = o.reuse + "/" + name + ".csv";
        if (o.reuse.empty() || !std::filesystem::exists(old)) return;
        std::vector<Row> rows = read_csv(old);
        reused += " " + name;
        std::cout << "bench_accuracy: case " << name << ": " << rows.size() << " points read from " << old << "\n";
        write_csv(o.out + "/" + name + ".csv", rows);
        all.insert(all.end(), rows.begin(), rows.end());
        return;
      }
      std::cout << "bench_accuracy: case " << name << (o.quick ? " (quick)" : "") << "\n" << std::flush;
      const Clock c;
      std::vector<Row> rows = fn(o);
      write_csv(o.out + "/" + name + ".csv", rows);
      all.insert(all.end(), rows.begin(), rows.end());
      std::cout << "  " << name << ": " << fmt(c.wall(), 3) << " s\n" << std::flush;
    };
    run("hertz", hertz_case);
    run("bed", bed_case);
    run("ergun", ergun_case);
    run("heat", [](const Options& op) {
      auto a = heat_particle_case(op);
      auto b = heat_bed_case(op);
      a.insert(a.end(), b.begin(), b.end());
      return a;
    });
    run("slot", slot_case);
#if BURDEN_ACCURACY_WITH_RS_SLOT
    run("slot_thesis", slot_thesis_case);
#else
    if (std::find(o.cases.begin(), o.cases.end(), "slot_thesis") != o.cases.end())
      throw std::invalid_argument("bench_accuracy: case slot_thesis needs CLI11 (examples/rs_slot_setup.hpp); not built");
#endif
    std::vector<std::string> scenes;
    for (const Row& r : all)
      if (std::find(scenes.begin(), scenes.end(), r.scene) == scenes.end()) scenes.push_back(r.scene);
    for (const auto& s : scenes) write_plot(o.out + "/work_precision_" + s + ".png", s, all);
    write_markdown(o.out + "/accuracy.md", all, o, total.wall(), reused);
    if (!o.table.empty()) write_table(o.table, all, o);
    for (const Row& r : all)
      if (!std::isfinite(r.error)) throw std::runtime_error("bench_accuracy: non-finite error in " + r.scene + " " + r.quantity);
    std::cout << "bench_accuracy: " << all.size() << " points in " << fmt(total.wall(), 3) << " s; outputs in " << o.out
              << "/ (one CSV per case, accuracy.md, work_precision_*.png)" << (o.table.empty() ? "" : ", table " + o.table)
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (what.rfind("bench_accuracy: ", 0) == 0) what.erase(0, 16);  // our own messages carry the name
    std::cerr << "bench_accuracy: error: " << what << "\n";
    return 1;
  }
}
