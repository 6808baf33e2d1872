// SPDX-License-Identifier: MIT
// thesis_comparison: reads the output folders of rs_slot, discharge_rate and burden_distribution
// runs and measures what the thesis reports of its three studies (MODEL.md section 6), so that
// docs/thesis-comparison.md quotes numbers, not impressions. Writes figures (PNG) and one
// Markdown file of the measures with the criteria beside them. SI units throughout.
//
//   thesis_comparison --slot slot_v2="2 m/s" --slot slot_v6="6 m/s" --ch5 ch5_a --ch5 ch5_b --ch6 ch6 --out figures
//
// Every measure is defined here once (its comment says how), so a reader can judge it:
// - steady solid flow: the mass-weighted relative change of the averaged solid velocity field
//   between consecutive windows; "steady" from the first window after which it stays below
//   1.25 x its median over the run's second half (the windows' own sampling noise);
// - slow motion near the walls: descent speed of the wall columns over the central half's, over
//   the upper bed (30-80 % of the bed's height);
// - the flow zones' places (zone maps from analysis::FlowZones against the measured plug speed);
// - gas velocity's effect: relative difference of the solid velocity fields and mean difference
//   of the solid fraction between runs, beside the same measure within one run (its noise); the
//   gas field's shape: each run's last gas field over its own RMS, their relative difference and
//   the median angle between them;
// - heating: the bed temperature against time and height, the end temperature against the
//   discharge rate (a least-squares line and its R^2); the steady bed temperature of each case
//   (analysis::fit_approach on the curve from --steady-from on: T_inf - A exp(-t / tau), with
//   its uncertainty and whether the run came near enough to it), and T_inf against the rate;
// - burden distribution: the central band's solid fraction and temperature against the rest,
//   and the HER shares by mechanism;
// - whether the floor's centre is dying: its cells' speed over the plug's, block by block of
//   --last-windows windows through the whole run, with a line through it;
// - the deadman without a mesh (tracers.csv, where a run wrote one): the share of the settled
//   bed's spheres that started on the floor between the screw tips (and above each screw) and are
//   still within one diameter of their start, or have been discharged, against time.
#include <CLI/CLI.hpp>

#include <burden/analysis/approach.hpp>
#include <burden/analysis/zones.hpp>
#include <burden/io/csv.hpp>
#include <burden/io/vtk_grid.hpp>
#include <burden/report/field_map.hpp>
#include <burden/report/field_output.hpp>
#include <burden/report/plot.hpp>
#include <burden/report/png.hpp>

#include "option_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace burden;
namespace fs = std::filesystem;
const double nan = std::nan("");

std::string num(double v, int digits = 3) { return io::format_number(v, digits); }
/// A percentage with one decimal ("12.3").
std::string pct(double share) {
  if (!std::isfinite(share)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * share);
  return b;
}

/// A CSV of a run that may still be running (or was stopped): rows cut short are left out.
io::CsvTable read_run_csv(const std::string& path) {
  io::CsvTable t = io::read_csv(path);
  std::erase_if(t.rows, [&](const std::vector<std::string>& r) { return r.size() != t.header.size(); });
  return t;
}

/// The cells of one averaging window of a SlabField CSV.
struct Window {
  double end = 0;
  std::vector<Vec3> u;
  std::vector<double> phi, mass, temperature;
};

/// A field CSV (SlabField::csv_header, optionally after a "window_end_s" column) as windows.
struct FieldSeries {
  int nx = 0, ny = 0;
  double dx = 0, dy = 0;
  std::vector<Window> windows;
  io::FieldGrid grid() const { return {nx, ny, 0.0, nx * dx, 0.0, ny * dy}; }
  std::size_t size() const { return std::size_t(nx) * std::size_t(ny); }
};

FieldSeries read_fields(const std::string& path) {
  const io::CsvTable t = read_run_csv(path);
  FieldSeries f;
  const bool windowed = t.find("window_end_s") >= 0;
  const auto I = t.numbers("i"), J = t.numbers("j"), X = t.numbers("x_m"), Y = t.numbers("y_m");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    f.nx = std::max(f.nx, int(I[r]) + 1);
    f.ny = std::max(f.ny, int(J[r]) + 1);
  }
  if (f.nx < 1 || f.ny < 1) throw std::runtime_error("thesis_comparison: '" + path + "' has no cells");
  // cell centres sit at (i + 1/2) dx
  f.dx = 2 * X[0] / (2 * I[0] + 1);
  f.dy = 2 * Y[0] / (2 * J[0] + 1);
  const auto vx = t.numbers("vx_m_s"), vy = t.numbers("vy_m_s"), phi = t.numbers("solid_fraction"),
             m = t.numbers("mass_kg"), T = t.numbers("temperature_K");
  const auto ends = windowed ? t.numbers("window_end_s") : std::vector<double>(t.rows.size(), 0.0);
  std::map<std::size_t, std::size_t> counts;  // rows per window
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (f.windows.empty() || ends[r] != f.windows.back().end) {
      Window w;
      w.end = ends[r];
      w.u.assign(f.size(), {nan, nan, nan});
      w.phi.assign(f.size(), nan);
      w.mass.assign(f.size(), 0.0);
      w.temperature.assign(f.size(), nan);
      f.windows.push_back(std::move(w));
    }
    Window& w = f.windows.back();
    const std::size_t c = std::size_t(I[r]) + std::size_t(f.nx) * std::size_t(J[r]);
    w.u[c] = {vx[r], vy[r], 0.0};
    w.phi[c] = phi[r];
    w.mass[c] = std::isfinite(m[r]) ? m[r] : 0.0;
    w.temperature[c] = T[r];
    ++counts[f.windows.size() - 1];
  }
  // a run stopped while writing a window leaves it short of cells: not a window
  if (!f.windows.empty() && counts[f.windows.size() - 1] < f.size()) f.windows.pop_back();
  if (f.windows.empty()) throw std::runtime_error("thesis_comparison: '" + path + "' has no whole window");
  return f;
}

/// Mass-weighted mean of windows [from, to).
Window average(const FieldSeries& f, std::size_t from, std::size_t to) {
  Window a;
  a.end = f.windows[to - 1].end;
  a.u.assign(f.size(), {nan, nan, nan});
  a.phi.assign(f.size(), nan);
  a.mass.assign(f.size(), 0.0);
  a.temperature.assign(f.size(), nan);
  for (std::size_t c = 0; c < f.size(); ++c) {
    double m = 0, phi = 0, T = 0;
    int n = 0;
    Vec3 mu{};
    for (std::size_t w = from; w < to; ++w) {
      const Window& x = f.windows[w];
      if (!(x.mass[c] > 0) || !std::isfinite(x.u[c].x)) continue;
      m += x.mass[c];
      mu += x.mass[c] * x.u[c];
      phi += x.phi[c];
      T += x.mass[c] * x.temperature[c];
      ++n;
    }
    if (m > 0) {
      a.u[c] = (1.0 / m) * mu;
      a.phi[c] = phi / n;
      a.mass[c] = m / double(to - from);
      a.temperature[c] = T / m;
    }
  }
  return a;
}

/// ||a - b|| / ||b||, weighted by b's mass, over the cells with solid in both.
double relative_difference(const Window& a, const Window& b) {
  double num2 = 0, den2 = 0;
  for (std::size_t c = 0; c < a.u.size(); ++c) {
    if (!(a.mass[c] > 0 && b.mass[c] > 0) || !std::isfinite(a.u[c].x) || !std::isfinite(b.u[c].x)) continue;
    const Vec3 d = a.u[c] - b.u[c];
    num2 += b.mass[c] * (d.x * d.x + d.y * d.y);
    den2 += b.mass[c] * (b.u[c].x * b.u[c].x + b.u[c].y * b.u[c].y);
  }
  return den2 > 0 ? std::sqrt(num2 / den2) : nan;
}

/// Mean |phi_a - phi_b| over the cells where both hold a packed bed (phi > 0.3 in both).
double solid_fraction_difference(const Window& a, const Window& b) {
  double s = 0;
  int n = 0;
  for (std::size_t c = 0; c < a.phi.size(); ++c)
    if (a.phi[c] > 0.3 && b.phi[c] > 0.3) { s += std::abs(a.phi[c] - b.phi[c]); ++n; }
  return n ? s / n : nan;
}

/// The bed's top: the upper edge of the highest row whose mean solid fraction exceeds 0.3.
double bed_top(const FieldSeries& f, const Window& w) {
  double top = 0;
  for (int j = 0; j < f.ny; ++j) {
    double s = 0;
    int n = 0;
    for (int i = 0; i < f.nx; ++i) {
      const double p = w.phi[std::size_t(i + f.nx * j)];
      if (std::isfinite(p)) { s += p; ++n; }
    }
    if (n && s / n > 0.3) top = (j + 1) * f.dy;
  }
  return top;
}

/// Mass-weighted mean descent speed (-v_y) of the cells with lo <= y < hi and column i in cols.
double descent(const FieldSeries& f, const Window& w, double lo, double hi, int i0, int i1) {
  double m = 0, mv = 0;
  for (int j = 0; j < f.ny; ++j) {
    const double y = (j + 0.5) * f.dy;
    if (y < lo || y >= hi) continue;
    for (int i = i0; i < i1; ++i) {
      const std::size_t c = std::size_t(i + f.nx * j);
      if (!(w.mass[c] > 0) || !std::isfinite(w.u[c].y)) continue;
      m += w.mass[c];
      mv -= w.mass[c] * w.u[c].y;
    }
  }
  return m > 0 ? mv / m : nan;
}

/// The plug speed that the zones are measured against: the mass-weighted descent at 55-80 % of
/// the bed's height (a shallow bed with no cell centre there: its upper half, then all of it).
double plug_speed(const FieldSeries& f, const Window& w) {
  const double top = bed_top(f, w);
  for (auto [lo, hi] : {std::pair{0.55, 0.8}, std::pair{0.5, 1.0}, std::pair{0.0, 1.0}}) {
    const double v = descent(f, w, lo * top, hi * top, 0, f.nx);
    if (v > 0) return v;
  }
  throw std::runtime_error("thesis_comparison: the bed does not descend (no positive plug speed)");
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return nan;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// Least-squares line y = a + b x and its R^2.
void fit_line(const std::vector<double>& x, const std::vector<double>& y, double& a, double& b, double& r2) {
  const double n = double(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
    syy += (y[k] - my) * (y[k] - my);
  }
  b = sxx > 0 ? sxy / sxx : nan;
  a = my - b * mx;
  r2 = sxx > 0 && syy > 0 ? sxy * sxy / (sxx * syy) : nan;
}

/// Panels side by side (top-aligned) on white.
io::Image row_of(const std::vector<io::Image>& panels) {
  int w = 0, h = 0;
  for (const auto& p : panels) { w += p.width(); h = std::max(h, p.height()); }
  io::Image img(w, h);
  int x = 0;
  for (const auto& p : panels) { img.paste(p, x, 0); x += p.width(); }
  return img;
}
io::Image column_of(const std::vector<io::Image>& rows) {
  int w = 0, h = 0;
  for (const auto& r : rows) { w = std::max(w, r.width()); h += r.height(); }
  io::Image img(w, h);
  int y = 0;
  for (const auto& r : rows) { img.paste(r, 0, y); y += r.height(); }
  return img;
}

io::FieldMapStyle small_map(const std::string& title, double height_m) {
  io::FieldMapStyle st;
  st.title = title;
  st.pixels_per_metre = 330.0 / height_m;
  st.text_scale = 1;
  return st;
}

// ------------------------------------------------------------------------------------ ch. 4

struct SlotRun {
  std::string dir, label;
  FieldSeries f;
  io::CsvTable history;
  double t0 = 0;  // discharge start
  // the last gas file's superficial velocity (m/s), nan in closed cells; empty without gas
  std::vector<Vec3> gas_u;
};

/// How far two runs' gas fields differ in shape, whatever their strength: each superficial
/// velocity over its own RMS over the cells open in both; ||a' - b'|| / ||b'||, and the median
/// angle between a and b where both flow (speed above 1 % of the RMS). nan without gas in both.
struct GasShape {
  double difference = nan, median_angle_deg = nan;
};
GasShape gas_shape_difference(const SlotRun& a, const SlotRun& b) {
  GasShape s;
  if (a.gas_u.empty() || a.gas_u.size() != b.gas_u.size()) return s;
  auto open = [&](std::size_t c) { return isfinite(a.gas_u[c]) && isfinite(b.gas_u[c]); };
  double ra = 0, rb = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < a.gas_u.size(); ++c)
    if (open(c)) {
      ra += dot(a.gas_u[c], a.gas_u[c]);
      rb += dot(b.gas_u[c], b.gas_u[c]);
      ++n;
    }
  if (!(n > 0 && ra > 0 && rb > 0)) return s;
  ra = std::sqrt(ra / double(n));
  rb = std::sqrt(rb / double(n));
  double num2 = 0, den2 = 0;
  std::vector<double> angles;
  for (std::size_t c = 0; c < a.gas_u.size(); ++c) {
    if (!open(c)) continue;
    const Vec3 ua = a.gas_u[c] * (1 / ra), ub = b.gas_u[c] * (1 / rb);
    num2 += dot(ua - ub, ua - ub);
    den2 += dot(ub, ub);
    const double na = norm(ua), nb = norm(ub);
    if (na > 0.01 && nb > 0.01)
      angles.push_back(std::acos(std::clamp(dot(ua, ub) / (na * nb), -1.0, 1.0)) * 180 / std::numbers::pi);
  }
  s.difference = std::sqrt(num2 / den2);
  if (!angles.empty()) s.median_angle_deg = median(angles);
  return s;
}

struct Md {
  std::ostringstream s;
  template <class T>
  Md& operator<<(const T& v) { s << v; return *this; }
};

/// The settled bed's own spheres by start region (tracers.csv of rs_slot / rs_slot_ranks), for the
/// runs that wrote one: a table of the last row per region, and ch4_tracers.png, the share of the
/// floor's spheres (the lowest 5 d) still in the bed against time, between the tips and above the
/// two screws (both sides together), per run: a deadman keeps its spheres, a swept floor loses them.
void chapter4_tracers(const std::vector<SlotRun>& runs, const fs::path& out, Md& md) {
  const char* regions[] = {"floor_between_tips", "floor_above_left_screw", "floor_above_right_screw", "all"};
  io::LinePlot plot(760, 460);
  plot.title("the settled floor's spheres still in the bed").x_label("time since discharge start (s)")
      .y_label("share of the floor's spheres").y_range(0, 1.05);
  bool any = false;
  for (const SlotRun& r : runs) {
    const fs::path path = fs::path(r.dir) / "tracers.csv";
    if (!fs::exists(path)) continue;
    const io::CsvTable t = read_run_csv(path.string());
    const auto region = t.strings("region");
    const auto time = t.numbers("discharge_s"), marked = t.numbers("marked"), still = t.numbers("still_share"),
               left = t.numbers("left_share"), p50 = t.numbers("displacement_p50_m"), n_left = t.numbers("left");
    if (!any)
      md << "The settled bed's own spheres by start region (tracers.csv: still = within one diameter of the start "
            "in x-y, left = discharged; last row):\n\n| run | after (s) | region | spheres | still | left | median "
            "displacement of the rest (m) |\n|---|---|---|---|---|---|---|\n";
    any = true;
    std::map<double, std::array<double, 2>> screws;  // time -> (left, marked) over both screws
    std::vector<double> x, y;                          // between the tips
    for (const char* name : regions) {
      std::size_t last = region.size();
      for (std::size_t k = 0; k < region.size(); ++k) {
        if (region[k] != name) continue;
        last = k;
        if (std::string(name) == "floor_between_tips") {
          x.push_back(time[k]);
          y.push_back(1 - left[k]);
        } else if (std::string(name) != "all") {
          screws[time[k]][0] += n_left[k];
          screws[time[k]][1] += marked[k];
        }
      }
      if (last == region.size()) continue;
      md << "| " << r.label << " | " << num(time[last], 4) << " | " << name << " | " << num(marked[last], 5) << " | "
         << pct(still[last]) << " % | " << pct(left[last]) << " % | " << num(p50[last], 3) << " |\n";
    }
    plot.add(r.label + ": between the tips", x, y, io::Style::line_and_markers);
    std::vector<double> xs, ys;
    for (const auto& [tk, lm] : screws) {
      xs.push_back(tk);
      ys.push_back(lm[1] > 0 ? 1 - lm[0] / lm[1] : nan);
    }
    plot.add(r.label + ": above the screws", xs, ys, io::Style::line_and_markers);
  }
  if (!any) return;
  plot.write((out / "ch4_tracers.png").string());
  md << "\nFigure: `ch4_tracers.png` (the floor's spheres still in the bed, between the tips and above the "
        "screws).\n\n";
}

/// Does the centre of the floor slow down into a deadman? Per block of `block` consecutive
/// averaging windows from the discharge's start: the floor row's cells at the centre (|x - W/2| <
/// max(W / 20, dx): the two cells between the tips in the 3 m slot), the mass-weighted mean of
/// their speeds and their solid fraction, against the block's plug speed; the zone bounds of
/// analysis::ZoneCriteria (stagnant 0.05, quasi-stagnant 0.3 of the plug) beside them; and a line
/// through speed / plug against time, whose slope says whether the centre is dying.
void chapter4_centre_floor(const std::vector<SlotRun>& runs, int block, const fs::path& out, Md& md) {
  io::LinePlot plot(760, 460);
  plot.title("the floor's centre: speed over the plug's").x_label("time since discharge start (s)").y_label("speed / plug speed");
  const analysis::ZoneCriteria zc;
  md << "The floor's centre against time (blocks of " << block << " window(s); the floor row's cells within max(W/20, dx) "
        "of the centre; the mass-weighted mean of their speeds):\n\n"
     << "| run | block (s of discharge) | speed (mm/s) | sideways / down (mm/s) | solid fraction | plug (mm/s) | "
        "speed / plug |\n|---|---|---|---|---|---|---|\n";
  double t_max = 0;
  for (const SlotRun& r : runs) {
    const FieldSeries& f = r.f;
    const double W = f.nx * f.dx, half = std::max(0.05 * W, f.dx);
    std::vector<double> tb, ratio;
    for (std::size_t b = 0; b + std::size_t(block) <= f.windows.size(); b += std::size_t(block)) {
      const Window w = average(f, b, b + std::size_t(block));
      // each cell's speed, then their mass-weighted mean: the two cells move toward opposite tips,
      // and a mean velocity first would cancel that
      double m = 0, phi = 0, speed = 0, side = 0, down = 0;
      int n = 0;
      for (int i = 0; i < f.nx; ++i) {
        const std::size_t c = std::size_t(i);  // row j = 0
        if (std::abs((i + 0.5) * f.dx - 0.5 * W) >= half || !(w.mass[c] > 0) || !std::isfinite(w.u[c].x)) continue;
        m += w.mass[c];
        speed += w.mass[c] * std::hypot(w.u[c].x, w.u[c].y);
        side += w.mass[c] * std::abs(w.u[c].x);
        down -= w.mass[c] * w.u[c].y;
        phi += w.phi[c];
        ++n;
      }
      if (!(m > 0)) continue;
      speed /= m;
      const double plug = plug_speed(f, w);
      const double start = b ? f.windows[b - 1].end : r.t0;  // the first window opens with the discharge
      const double t0 = std::max(0.0, std::round(1e6 * (start - r.t0)) / 1e6), t1 = w.end - r.t0;
      tb.push_back(0.5 * (t0 + t1));
      ratio.push_back(speed / plug);
      md << "| " << r.label << " | " << num(t0, 3) << "-" << num(t1, 3) << " | " << num(1e3 * speed, 3) << " | "
         << num(1e3 * side / m, 2) << " / " << num(1e3 * down / m, 2) << " | " << num(phi / n, 3) << " | "
         << num(1e3 * plug, 3) << " | " << num(speed / plug, 2) << " |\n";
    }
    if (tb.empty()) continue;
    t_max = std::max(t_max, tb.back());
    plot.add(r.label, tb, ratio, io::Style::line_and_markers);
    if (tb.size() >= 3) {
      double a, s, r2;
      fit_line(tb, ratio, a, s, r2);
      const double lo = *std::min_element(ratio.begin(), ratio.end()), hi = *std::max_element(ratio.begin(), ratio.end());
      md << "| " << r.label << " | trend | " << num(a, 3) << (s < 0 ? " - " : " + ") << num(std::abs(100 * s), 2)
         << " per 100 s (R^2 " << num(r2, 2) << ") | range " << num(lo, 2) << " - " << num(hi, 2) << " | | | "
         << (hi < zc.stagnant ? "stagnant" : lo < zc.quasi_stagnant ? "at times quasi-stagnant" : "moving") << " |\n";
    }
  }
  plot.add("quasi-stagnant below", {0.0, t_max}, {zc.quasi_stagnant, zc.quasi_stagnant});
  plot.add("stagnant below", {0.0, t_max}, {zc.stagnant, zc.stagnant});
  plot.y_range(0, 1);
  plot.write((out / "ch4_centre_floor.png").string());
  md << "\nFigure: `ch4_centre_floor.png`.\n\n";
}

void chapter4(std::vector<SlotRun>& runs, int last_windows, double screw_fraction, const fs::path& out, Md& md) {
  md << "## Chapter 4: gas-solid flow (rs_slot)\n\n";
  io::LinePlot steady(760, 460), rate(760, 460);
  steady.title("change of the averaged solid velocity field between windows").x_label("time since discharge start (s)")
      .y_label("relative change").y_scale(io::Scale::log);
  rate.title("discharge rate (windows of 2 s or a quarter of the run)").x_label("time since discharge start (s)").y_label("kg/s");
  std::vector<io::Image> rows;
  md << "| run | windows | steady from (s) | noise (median change) | discharge set / measured, last half (kg/s) | "
        "wall / centre descent | plug, upper half | stagnant, low centre | quasi-stagnant, above the screws | funnel, above the tips | zone shares stag/quasi/plug/funnel |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<Window> finals, previous;
  std::vector<analysis::FlowZones> final_zones;  // each run's, against its plug speed
  std::vector<double> plug_speeds;
  std::set<std::size_t> used_windows;  // --last-windows, at most half a run's windows
  double set_rate_any = nan;
  for (SlotRun& r : runs) {
    const FieldSeries& f = r.f;
    const std::size_t nw = f.windows.size();
    // history: the discharge phase
    const auto ph = r.history.strings("phase");
    const auto t = r.history.numbers("time_s"), m = r.history.numbers("discharged_mass_kg"),
               set = r.history.numbers("set_mass_kg");
    std::vector<double> td, md_, sd;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (ph[k] == "discharge") { td.push_back(t[k]); md_.push_back(m[k]); sd.push_back(set[k]); }
    if (td.size() < 4) throw std::runtime_error("thesis_comparison: '" + r.dir + "' has under 4 discharge samples");
    // the set mass grows as rate x (t - t0) from the discharge's start t0
    const double set_rate = (sd.back() - sd.front()) / (td.back() - td.front());
    r.t0 = td.front() - sd.front() / set_rate;
    set_rate_any = set_rate;
    std::vector<double> rt, rr;
    const double rw = std::min(2.0, (td.back() - td.front()) / 4);  // rate window, s
    for (double w0 = td.front(); w0 + rw <= td.back() + 1e-9; w0 += rw) {
      auto at = [&](double tt) {
        const auto it = std::lower_bound(td.begin(), td.end(), tt);
        return std::size_t(std::min<std::ptrdiff_t>(it - td.begin(), std::ptrdiff_t(td.size()) - 1));
      };
      const std::size_t a = at(w0), b = at(w0 + rw);
      if (td[b] > td[a]) { rt.push_back(0.5 * (td[a] + td[b]) - r.t0); rr.push_back((md_[b] - md_[a]) / (td[b] - td[a])); }
    }
    rate.add(r.label, rt, rr);
    const std::size_t half = td.size() / 2;
    const double measured_late = (md_.back() - md_[half]) / (td.back() - td[half]);
    // steadiness of the field
    std::vector<double> wt, ch;
    for (std::size_t w = 1; w < nw; ++w) {
      wt.push_back(f.windows[w].end - r.t0);
      ch.push_back(relative_difference(f.windows[w], f.windows[w - 1]));
    }
    const double noise = median(std::vector<double>(ch.begin() + std::ptrdiff_t(ch.size() / 2), ch.end()));
    double steady_from = nan;
    for (std::size_t k = ch.size(); k-- > 0;) {
      if (!(ch[k] <= 1.25 * noise)) break;
      steady_from = k ? wt[k - 1] : 0.0;
    }
    steady.add(r.label, wt, ch, io::Style::line_and_markers);
    // final field, zones against the measured plug speed
    const std::size_t k = std::min<std::size_t>(std::size_t(last_windows), nw / 2 == 0 ? 1 : nw / 2);
    used_windows.insert(k);
    const Window fin = average(f, nw - k, nw);
    finals.push_back(fin);
    previous.push_back(nw >= 2 * k ? average(f, nw - 2 * k, nw - k) : fin);
    const double top = bed_top(f, fin), W = f.nx * f.dx;
    const double v_ref = plug_speed(f, fin);
    const int q = std::max(1, f.nx / 4);
    const double wall = 0.5 * (descent(f, fin, 0.3 * top, 0.8 * top, 0, 1) + descent(f, fin, 0.3 * top, 0.8 * top, f.nx - 1, f.nx));
    const double centre = descent(f, fin, 0.3 * top, 0.8 * top, q, f.nx - q);
    const analysis::FlowZones zones(f.nx, f.ny, fin.u, fin.phi, v_ref);
    final_zones.push_back(zones);
    plug_speeds.push_back(v_ref);
    // where the zones lie: each zone's expected region; per zone, the share of its region's bed
    // cells that are of it (coverage) and the share of its cells that lie in its region (precision)
    const double screw = screw_fraction * W;
    auto region = [&](analysis::Zone z, double x, double y) {
      switch (z) {
        case analysis::Zone::plug: return y > 0.5 * top;
        case analysis::Zone::stagnant: return std::abs(x - 0.5 * W) < 0.25 * W && y < top / 3;
        case analysis::Zone::quasi_stagnant: return (x < screw || x > W - screw) && y < 0.5 * top;
        case analysis::Zone::funnel:
          return (std::abs(x - screw) < 0.15 * W || std::abs(x - (W - screw)) < 0.15 * W) && y < 0.5 * top;
        default: return false;
      }
    };
    std::map<analysis::Zone, std::array<int, 3>> placed;  // (of it in its region, region's bed cells, all of it)
    for (int j = 0; j < f.ny; ++j)
      for (int i = 0; i < f.nx; ++i) {
        const double x = (i + 0.5) * f.dx, y = (j + 0.5) * f.dy;
        const analysis::Zone here = zones.at(i, j);
        if (here == analysis::Zone::empty || y > top) continue;
        for (analysis::Zone z : {analysis::Zone::plug, analysis::Zone::stagnant, analysis::Zone::quasi_stagnant,
                                 analysis::Zone::funnel}) {
          auto& p = placed[z];
          const bool in = region(z, x, y);
          p[0] += in && here == z;
          p[1] += in;
          p[2] += here == z;
        }
      }
    auto share = [&](analysis::Zone z) {
      const auto& p = placed[z];
      return pct(p[1] ? double(p[0]) / p[1] : nan) + " / " + pct(p[2] ? double(p[0]) / p[2] : nan) + " %";
    };
    md << "| " << r.label << " | " << nw << " x " << num(nw > 1 ? f.windows[1].end - f.windows[0].end : 0, 2) << " s | "
       << num(steady_from, 3) << " | " << num(noise, 2) << " | " << num(set_rate, 4) << " / " << num(measured_late, 4)
       << " | " << num(wall / centre, 2) << " | " << share(analysis::Zone::plug) << " | "
       << share(analysis::Zone::stagnant) << " | " << share(analysis::Zone::quasi_stagnant) << " | "
       << share(analysis::Zone::funnel) << " | " << pct(zones.fraction(analysis::Zone::stagnant)) << "/"
       << pct(zones.fraction(analysis::Zone::quasi_stagnant)) << "/" << pct(zones.fraction(analysis::Zone::plug)) << "/"
       << pct(zones.fraction(analysis::Zone::funnel))
       << " % |\n";
    // figure row: velocity, zones, solid fraction, gas
    const io::FieldGrid g = f.grid();
    std::vector<double> speed(f.size()), phi(f.size());
    std::vector<Vec3> ub = fin.u;
    for (std::size_t c = 0; c < f.size(); ++c) {
      // the bed only: the charge falling onto it would set the colour scale and hide the bed's flow
      const bool bed = fin.mass[c] > 0 && (double(c / std::size_t(f.nx)) + 0.5) * f.dy < top;
      speed[c] = bed ? std::hypot(fin.u[c].x, fin.u[c].y) : nan;
      if (!bed) ub[c] = {0, 0, 0};
      phi[c] = fin.mass[c] > 0 ? fin.phi[c] : nan;
    }
    const double H = f.ny * f.dy;
    std::vector<io::Image> panels;
    io::QuiverStyle qs;
    auto st = small_map(r.label + ": solid velocity (bed)", H);
    st.label = "m/s";
    panels.push_back(io::render_quiver_map(g, speed, ub, st, qs));
    const auto cats = analysis::zone_categories();
    st = small_map(r.label + ": flow zones", H);
    st.label = "zone";
    panels.push_back(io::render_category_map(g, zones.map(), cats, st));
    st = small_map(r.label + ": solid fraction", H);
    st.label = "phi";
    st.vmin = 0.45;
    st.vmax = 0.7;
    panels.push_back(io::render_field_map(g, phi, st));
    // the last gas file, when the run had gas
    std::vector<fs::path> gas;
    if (fs::is_directory(r.dir))
      for (const auto& e : fs::directory_iterator(r.dir)) {
        const std::string n = e.path().filename().string();
        if (n.rfind("gas_", 0) == 0 && e.path().extension() == ".vti") gas.push_back(e.path());
      }
    std::sort(gas.begin(), gas.end());
    if (!gas.empty()) {
      const io::VtiGrid v = io::read_image_data_vti(gas.back().string());
      const io::FieldGrid gg{v.cells[0], v.cells[1], v.origin.x, v.origin.x + v.cells[0] * v.spacing.x, v.origin.y,
                             v.origin.y + v.cells[1] * v.spacing.y};
      const auto& us = v.values("superficial_velocity");
      const auto& open = v.values("open_fraction");
      std::vector<Vec3> gu(v.size());
      std::vector<double> gs(v.size());
      r.gas_u.assign(v.size(), {nan, nan, nan});
      for (std::size_t c = 0; c < v.size(); ++c) {
        gu[c] = {us[3 * c], us[3 * c + 1], 0.0};
        if (open[c] > 0) r.gas_u[c] = gu[c];
        gs[c] = open[c] > 0 ? std::hypot(us[3 * c], us[3 * c + 1]) : nan;
      }
      st = small_map(r.label + ": gas superficial velocity", gg.y_max - gg.y_min);
      st.label = "m/s";
      st.vmin = std::nullopt;
      st.vmax = std::nullopt;
      panels.push_back(io::render_quiver_map(gg, gs, gu, st, qs));
    }
    rows.push_back(row_of(panels));
  }
  if (std::isfinite(set_rate_any)) {
    double x0 = 1e300, x1 = -1e300;
    for (const auto& s : rate.series()) for (double x : s.x) { x0 = std::min(x0, x); x1 = std::max(x1, x); }
    if (x1 > x0) {
      io::Series s;
      s.name = "set rate";
      s.x = {x0, x1};
      s.y = {set_rate_any, set_rate_any};
      s.colour = io::Rgb{0, 0, 0};
      s.width = 1;
      rate.add(s);
    }
  }
  steady.write((out / "ch4_steadiness.png").string());
  rate.write((out / "ch4_discharge_rate.png").string());
  io::write_png((out / "ch4_fields.png").string(), column_of(rows));
  md << "\nEach zone's column: coverage / precision, i.e. the share of its expected region's bed cells that are "
        "of that zone, and the share of that zone's cells that lie in its region. Regions: plug flow above half the "
        "bed's height; stagnant within the central half and below a third of it; quasi-stagnant above the screws (x "
        "within " << screw_fraction
     << " of the width from a wall) in the lower half; funnel within 0.15 of the width of a screw tip in the lower "
        "half. Zones from the mean of the last ";
  for (auto it = used_windows.begin(); it != used_windows.end(); ++it)
    md << (it == used_windows.begin() ? "" : " or ") << *it;
  md << " window(s) (--last-windows " << last_windows
     << ", at most half a run's) against the measured plug speed (mass-weighted descent at 55-80 % of the bed's "
        "height); the same windows make the final fields below, and the ones before them their noise.\n\n";
  if (runs.size() > 1) {
    md << "Effect of the gas, each run against " << runs[0].label << " (final fields; beside it the same measure "
          "between a run's last two averages, i.e. its own noise):\n\n"
       << "| run | solid velocity difference | solid fraction difference (mean abs) | same zone | own noise: velocity / "
          "solid fraction | gas field shape: difference / median angle (deg) |\n"
       << "|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const analysis::FlowZones &z0 = final_zones[0], &zk = final_zones[k];
      std::size_t same = 0, full = 0;
      for (std::size_t c = 0; c < z0.size() && c < zk.size(); ++c) {
        if (z0.zone(c) == analysis::Zone::empty && zk.zone(c) == analysis::Zone::empty) continue;
        ++full;
        same += z0.zone(c) == zk.zone(c);
      }
      md << "| " << runs[k].label << " | " << num(relative_difference(finals[k], finals[0]), 2) << " | "
         << num(solid_fraction_difference(finals[k], finals[0]), 2) << " | " << pct(full ? double(same) / double(full) : nan)
         << " % | " << num(relative_difference(previous[k], finals[k]), 2) << " / "
         << num(solid_fraction_difference(previous[k], finals[k]), 2) << " | ";
      const GasShape gs = gas_shape_difference(runs[k], runs[0]);
      md << num(gs.difference, 2) << " / " << num(gs.median_angle_deg, 2) << " |\n";
    }
    md << "\nGas field shape: the last gas file of each run (gas_*.vti, by name), each superficial velocity over "
          "its own RMS over the open cells, ||a - b|| / ||b||; the angle between the two velocities, median over "
          "the cells where both flow.\n\n";
  }
  // how firm the zone map is: the same field against thresholds halved and doubled
  md << "How firm the zones are (shares of the bed's cells, stagnant/quasi-stagnant/plug/funnel, with the "
        "stagnant and quasi-stagnant speed thresholds of analysis::ZoneCriteria and the funnel's excess over the plug "
        "speed scaled):\n\n| run | x 0.5 | x 1 (default) | x 2 |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    md << "| " << runs[k].label;
    for (double scale : {0.5, 1.0, 2.0}) {
      analysis::ZoneCriteria zc;
      zc.stagnant *= scale;
      zc.quasi_stagnant *= scale;
      zc.funnel_speed = 1.0 + 0.5 * scale;  // the excess over the plug speed scales
      const analysis::FlowZones z(runs[k].f.nx, runs[k].f.ny, finals[k].u, finals[k].phi, plug_speeds[k], zc);
      md << " | " << pct(z.fraction(analysis::Zone::stagnant)) << "/" << pct(z.fraction(analysis::Zone::quasi_stagnant))
         << "/" << pct(z.fraction(analysis::Zone::plug)) << "/" << pct(z.fraction(analysis::Zone::funnel));
    }
    md << " |\n";
  }
  md << "\n";
  chapter4_tracers(runs, out, md);
  chapter4_centre_floor(runs, last_windows, out, md);
  md << "Figures: `ch4_fields.png` (a row per run: solid velocity, zones, solid fraction, gas), `ch4_steadiness.png`, "
        "`ch4_discharge_rate.png`.\n\n";
}

// ------------------------------------------------------------------------------ ch. 5 and 6

/// One case of a heat study: its folder's history.csv (written as it runs, so a case still
/// running or stopped early can be read) and, once the case has ended, its porosity.csv.
struct HeatCase {
  std::string name, burden;
  double rate = 0;                            // kg/s, from the set mass's slope
  std::vector<double> t, T, centre, outer;    // s since the hot gas; C; K
  std::vector<double> conv, cond, rad;        // HER by mechanism, W
  bool has_field = false;
  FieldSeries field;
};

/// Every case folder (a subfolder with a history.csv) of each study folder, in name order.
std::vector<HeatCase> read_heat_cases(const std::vector<std::string>& dirs) {
  std::vector<HeatCase> cases;
  for (const std::string& d : dirs) {
    std::vector<fs::path> sub;
    for (const auto& e : fs::directory_iterator(d))
      if (e.is_directory() && fs::exists(e.path() / "history.csv") && fs::file_size(e.path() / "history.csv") > 0)
        sub.push_back(e.path());
    std::sort(sub.begin(), sub.end());
    for (const fs::path& c : sub) {
      HeatCase h;
      h.name = c.filename().string();
      h.burden = h.name.rfind("central", 0) == 0 ? "central" : "uniform";
      const io::CsvTable t = read_run_csv((c / "history.csv").string());
      const auto ts = t.numbers("time_since_gas_s"), T = t.numbers("mean_T_K"), ce = t.numbers("centre_T_K"),
                 ou = t.numbers("outer_T_K"), set = t.numbers("set_mass_kg"), cv = t.numbers("her_convection_W"),
                 cd = t.numbers("her_conduction_W"), rd = t.numbers("her_radiation_W");
      for (std::size_t r = 0; r < ts.size(); ++r) {
        if (!std::isfinite(ts[r]) || !std::isfinite(T[r])) continue;  // a row cut short by a running case
        h.t.push_back(ts[r]);
        h.T.push_back(T[r] - 273.15);
        h.centre.push_back(ce[r]);
        h.outer.push_back(ou[r]);
        h.conv.push_back(cv[r]);
        h.cond.push_back(cd[r]);
        h.rad.push_back(rd[r]);
        if (h.t.size() > 1 && h.t.back() > h.t.front()) h.rate = (set[r] - set[0]) / (h.t.back() - h.t.front());
      }
      if (h.t.size() < 2) {  // a case that has only just started
        std::cerr << "thesis_comparison: skipping '" << c.string() << "' (under two samples)\n";
        continue;
      }
      if (fs::exists(c / "porosity.csv")) {
        h.field = read_fields((c / "porosity.csv").string());
        h.has_field = true;
      }
      cases.push_back(std::move(h));
    }
  }
  if (cases.empty()) throw std::runtime_error("thesis_comparison: no case folder with a history.csv");
  return cases;
}

/// v(t) by linear interpolation (the last value past the end).
double at_time(const std::vector<double>& t, const std::vector<double>& v, double x) {
  const auto it = std::lower_bound(t.begin(), t.end(), x);
  if (it == t.begin()) return v.front();
  if (it == t.end()) return v.back();
  const std::size_t k = std::size_t(it - t.begin());
  const double w = (x - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - w) * v[k - 1] + w * v[k];
}

/// Heat exchanged by each mechanism up to time x (trapezoid rule over the samples), J.
std::array<double, 3> her_until(const HeatCase& h, double x) {
  std::array<double, 3> q{};
  for (std::size_t k = 1; k < h.t.size() && h.t[k] <= x + 1e-12; ++k) {
    const double dt = h.t[k] - h.t[k - 1];
    q[0] += 0.5 * dt * (h.conv[k] + h.conv[k - 1]);
    q[1] += 0.5 * dt * (h.cond[k] + h.cond[k - 1]);
    q[2] += 0.5 * dt * (h.rad[k] + h.rad[k - 1]);
  }
  return q;
}
std::string her_shares(const std::array<double, 3>& q) {
  const double s = q[0] + q[1] + q[2];
  return pct(q[0] / s) + " / " + pct(q[1] / s) + " / " + pct(q[2] / s) + " %";
}
double common_time(const std::vector<HeatCase>& cases) {
  double t = 1e300;
  for (const HeatCase& h : cases) t = std::min(t, h.t.back());
  return t;
}

/// Mean solid fraction and temperature over the packed cells inside (or outside) the central
/// band |x - W/2| < band/2, from a height lo to hi.
void band_means(const FieldSeries& f, const Window& w, double band, double lo, double hi, bool inside, double& phi,
                double& T) {
  const double W = f.nx * f.dx;
  double sp = 0, sm = 0, smT = 0;
  int n = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const double x = (i + 0.5) * f.dx, y = (j + 0.5) * f.dy;
      const std::size_t c = std::size_t(i + f.nx * j);
      if (y < lo || y >= hi || (std::abs(x - 0.5 * W) < 0.5 * band) != inside || !(w.phi[c] > 0.3)) continue;
      sp += w.phi[c];
      ++n;
      if (std::isfinite(w.temperature[c])) { sm += w.mass[c]; smT += w.mass[c] * w.temperature[c]; }
    }
  phi = n ? sp / n : nan;
  T = sm > 0 ? smT / sm : nan;
}

/// The steady bed temperature of each case, fitted to its curve from `from` s of hot gas on (none:
/// from a third of the case's own end), and, where every case has one, T_inf against the rate:
/// a line, and each rate's residual beside its own uncertainty (linear if they are within it).
void steady_temperatures(const std::vector<HeatCase>& cases, std::optional<double> from, Md& md) {
  std::vector<double> rates, t_inf, u;
  bool all = true;
  md << "Steady bed temperature (analysis::fit_approach: T_inf - A exp(-t / tau) fitted to each curve from "
     << (from ? num(*from, 3) + " s" : std::string("a third of its end")) << " on; uncertainty: twice the fit's "
        "standard error plus the change of T_inf when only the later half is fitted (at the same tau); 'reached' where tau is "
        "within the fitted window or what is left is within the curve's scatter):\n\n"
     << "| case | rate (kg/s) | fitted from (s) | T at the end (C) | T_inf (C) | tau (s) | still to rise (K) | "
        "rising at the end (K/s) | scatter (K rms) | reached |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const HeatCase& h : cases) {
    const double f = from ? *from : h.t.back() / 3;
    try {
      const analysis::Approach a = analysis::fit_approach(h.t, h.T, f);
      md << "| " << h.name << " | " << num(h.rate, 4) << " | " << num(f, 3) << " | " << num(h.T.back(), 4) << " | "
         << num(a.final_value, 4) << " +- " << num(a.uncertainty, 2) << " | "
         << (std::isnan(a.time_constant) ? std::string("flat") : num(a.time_constant, 3)) << " | "
         << num(a.remaining(), 3) << " | " << num(a.drift, 2) << " | " << num(a.rms_residual, 2) << " | "
         << (a.determined ? "yes" : "**no**") << " |\n";
      all = all && a.determined;
      rates.push_back(h.rate);
      t_inf.push_back(a.final_value);
      u.push_back(a.uncertainty);
    } catch (const ParameterError& e) {
      md << "| " << h.name << " | " << num(h.rate, 4) << " | " << num(f, 3) << " | " << num(h.T.back(), 4)
         << " | not fitted: " << e.what() << " | | | | | |\n";
      all = false;
    }
  }
  md << "\n";
  if (rates.size() < 2) return;
  double a, b, r2;
  fit_line(rates, t_inf, a, b, r2);
  md << "T_inf against the rate" << (all ? "" : " (not every case reached its steady state: an extrapolation)")
     << ": T_inf = " << num(a, 4) << " C " << (b < 0 ? "- " : "+ ") << num(std::abs(b), 3) << " C per kg/s"
     << (rates.size() > 2 ? ", R^2 " + num(r2, 3) : "") << ".";
  if (rates.size() > 2) {
    int within = 0;
    double worst = 0;
    md << " Residuals about the line (K, against each T_inf's uncertainty):";
    for (std::size_t k = 0; k < rates.size(); ++k) {
      const double r = t_inf[k] - (a + b * rates[k]);
      within += std::abs(r) <= u[k];
      worst = std::max(worst, std::abs(r) / u[k]);
      md << (k ? "," : "") << " " << num(r, 2) << " (+- " << num(u[k], 2) << ")";
    }
    md << "; " << within << " of " << rates.size() << " within their uncertainty, the largest at "
       << num(worst, 2) << " times its own: "
       << (within == int(rates.size()) ? "linear within what the runs can tell" : "not linear within it") << ".";
  }
  md << "\n\n";
}

void chapter5(const std::vector<std::string>& dirs, std::optional<double> steady_from, const fs::path& out, Md& md) {
  md << "## Chapter 5: discharge rate and heating (discharge_rate)\n\n";
  std::vector<HeatCase> cases = read_heat_cases(dirs);
  // the thesis's order, highest rate first, whichever folders the cases came from
  std::stable_sort(cases.begin(), cases.end(), [](const HeatCase& a, const HeatCase& b) { return a.rate > b.rate; });
  const double tc = common_time(cases);
  io::LinePlot temp(760, 460), profile(760, 460);
  temp.title("mean bed temperature").x_label("time since the hot gas (s)").y_label("C");
  profile.title("bed temperature against height, end of each case").x_label("C").y_label("height (m)");
  std::vector<double> rates, at_tc;
  md << "Cases compared at the time all have reached: " << num(tc, 3) << " s of hot gas.\n\n"
     << "| case | rate (kg/s) | T at " << num(tc, 3) << " s (C) | at half that (C) | own end: t (s), T (C) | "
        "lowest / highest third at its end (C) | mean solid fraction | HER conv / cond / rad to " << num(tc, 3) << " s |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::vector<const HeatCase*> with_field;
  for (const HeatCase& h : cases) {
    temp.add(h.name, h.t, h.T);
    rates.push_back(h.rate);
    at_tc.push_back(at_time(h.t, h.T, tc));
    std::string thirds = "n/a", phi_s = "n/a";
    if (h.has_field) {
      const FieldSeries& f = h.field;
      const Window& w = f.windows.back();
      const double top = bed_top(f, w);
      std::vector<double> hy, hT;
      for (int j = 0; j < f.ny; ++j) {
        double m = 0, mT = 0;
        for (int i = 0; i < f.nx; ++i) {
          const std::size_t k = std::size_t(i + f.nx * j);
          if (w.mass[k] > 0 && std::isfinite(w.temperature[k])) { m += w.mass[k]; mT += w.mass[k] * w.temperature[k]; }
        }
        if (m > 0 && (j + 0.5) * f.dy < top) { hy.push_back((j + 0.5) * f.dy); hT.push_back(mT / m - 273.15); }
      }
      if (!hy.empty()) profile.add(h.name, hT, hy, io::Style::line_and_markers);
      double p_all, T_low, T_high, dummy;
      band_means(f, w, 1e9, 0, top, true, p_all, dummy);
      band_means(f, w, 1e9, 0, top / 3, true, dummy, T_low);
      band_means(f, w, 1e9, 2 * top / 3, top, true, dummy, T_high);
      thirds = num(T_low - 273.15, 4) + " / " + num(T_high - 273.15, 4);
      phi_s = num(p_all, 3);
      with_field.push_back(&h);
    }
    md << "| " << h.name << " | " << num(h.rate, 4) << " | " << num(at_tc.back(), 4) << " | "
       << num(at_time(h.t, h.T, 0.5 * tc), 4) << " | " << num(h.t.back(), 3) << ", " << num(h.T.back(), 4) << " | "
       << thirds << " | " << phi_s << " | " << her_shares(her_until(h, tc)) << " |\n";
  }
  temp.write((out / "ch5_bed_temperature.png").string());
  if (!profile.series().empty()) profile.write((out / "ch5_temperature_profile.png").string());
  md << "\n";
  if (cases.size() >= 2) {
    double a, b, r2;
    fit_line(rates, at_tc, a, b, r2);
    md << "Temperature at " << num(tc, 3) << " s against the rate: T = " << num(a, 4) << " C " << (b < 0 ? "- " : "+ ")
       << num(std::abs(b), 3) << " C per kg/s (" << cases.size() << " rates" << (cases.size() > 2 ? ", R^2 " + num(r2, 3) : "")
       << ")" << (b < 0 ? ": the lower rate gives the hotter bed" : ": NOT hotter at the lower rate") << ".\n\n";
  }
  steady_temperatures(cases, steady_from, md);
  if (with_field.size() >= 2) {
    double dphi = 0;
    for (std::size_t k = 1; k < with_field.size(); ++k)
      dphi = std::max(dphi, solid_fraction_difference(with_field[k]->field.windows.back(), with_field[0]->field.windows.back()));
    md << "Largest mean |difference| of the end solid fraction between a case and the first: " << num(dphi, 2) << ".\n";
  }
  md << "\nFigures: `ch5_bed_temperature.png`" << (profile.series().empty() ? "" : ", `ch5_temperature_profile.png`")
     << ".\n\n";
}

void chapter6(const std::vector<std::string>& dirs, double band_share, const fs::path& out, Md& md) {
  md << "## Chapter 6: burden distribution (burden_distribution)\n\n";
  const std::vector<HeatCase> cases = read_heat_cases(dirs);
  const double tc = common_time(cases);
  io::LinePlot centre(760, 460), shares(760, 460);
  centre.title("central band minus outer temperature").x_label("time since the hot gas (s)").y_label("K");
  shares.title("HER shares by mechanism").x_label("time since the hot gas (s)").y_label("share of the HER")
      .y_range(0, 1);
  md << "Cases compared at " << num(tc, 3) << " s of hot gas.\n\n"
     << "| case | burden | rate (kg/s) | T at " << num(tc, 3) << " s (C) | centre - outer T then (K) | "
        "centre / outer solid fraction at its end, lower half | upper half | HER conv / cond / rad to " << num(tc, 3) << " s |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> burdens;  // in the order of their first case
  for (const HeatCase& h : cases) {
    std::vector<double> d(h.t.size()), sc(h.t.size()), sk(h.t.size()), sr(h.t.size());
    for (std::size_t k = 0; k < h.t.size(); ++k) {
      d[k] = h.centre[k] - h.outer[k];
      const double s = h.conv[k] + h.cond[k] + h.rad[k];
      sc[k] = s > 0 ? h.conv[k] / s : nan;
      sk[k] = s > 0 ? h.cond[k] / s : nan;
      sr[k] = s > 0 ? h.rad[k] / s : nan;
    }
    centre.add(h.name, h.t, d);
    if (std::find(burdens.begin(), burdens.end(), h.burden) == burdens.end()) {  // the first case of each burden
      // colour by mechanism, markers on the second burden; the legend names the mechanisms once (6
      // rows covered the curves in every corner), the title says which burden has the markers
      burdens.push_back(h.burden);
      const io::Style style = burdens.size() == 1 ? io::Style::line : io::Style::line_and_markers;
      const std::pair<const char*, const std::vector<double>*> mech[] = {{"convection", &sc}, {"conduction", &sk}, {"radiation", &sr}};
      for (std::size_t k = 0; k < 3; ++k) {
        io::Series ser;
        if (burdens.size() == 1) ser.name = mech[k].first;
        // the first sample has no heat yet: no share
        ser.x.assign(h.t.begin() + 1, h.t.end());
        ser.y.assign(mech[k].second->begin() + 1, mech[k].second->end());
        ser.style = style;
        ser.marker_radius = 3;
        ser.colour = io::category(k);
        shares.add(std::move(ser));
      }
    }
    std::string lower = "n/a", upper = "n/a";
    if (h.has_field) {
      const FieldSeries& f = h.field;
      const Window& w = f.windows.back();
      const double top = bed_top(f, w), band = band_share * f.nx * f.dx;
      double pcl, pol, pcu, pou, t;
      band_means(f, w, band, 0, 0.5 * top, true, pcl, t);
      band_means(f, w, band, 0, 0.5 * top, false, pol, t);
      band_means(f, w, band, 0.5 * top, top, true, pcu, t);
      band_means(f, w, band, 0.5 * top, top, false, pou, t);
      lower = num(pcl, 3) + " / " + num(pol, 3);
      upper = num(pcu, 3) + " / " + num(pou, 3);
    }
    md << "| " << h.name << " | " << h.burden << " | " << num(h.rate, 4) << " | " << num(at_time(h.t, h.T, tc), 4)
       << " | " << num(at_time(h.t, d, tc), 3) << " | " << lower << " | " << upper << " | "
       << her_shares(her_until(h, tc)) << " |\n";
  }
  centre.write((out / "ch6_centre_minus_outer.png").string());
  if (burdens.size() == 1)
    shares.title("HER shares by mechanism (" + burdens[0] + ")");
  else if (burdens.size() > 1)
    shares.title("HER shares: " + burdens[0] + " lines, " + burdens[1] + " dots");
  shares.write((out / "ch6_her_shares.png").string());
  md << "\nThe central band: |x - W/2| < " << band_share << " W / 2 (the example's default band: the coal's share of "
        "the burden's volume). Figures: `ch6_centre_minus_outer.png`, `ch6_her_shares.png`.\n\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"thesis_comparison: measures rs_slot / discharge_rate / burden_distribution outputs against what the "
               "thesis reports (MODEL.md section 6)"};
  std::vector<std::string> slots;
  std::vector<std::string> ch5, ch6;
  std::string out = "thesis_comparison_out";
  int last_windows = 3;
  double screw_fraction = 0.3, band_share = 0.201;
  std::optional<double> steady_from;  // none: a third of each case's own end
  bool check_options = false;
  app.add_option("--slot", slots, "an rs_slot output folder and its label, DIR=LABEL (repeat; the first is the reference)");
  app.add_option("--ch5", ch5, "discharge_rate output folders (repeat: their cases are compared together)");
  app.add_option("--steady-from", steady_from,
                 "time of hot gas (s) from which each ch. 5 curve is fitted for its steady temperature (default: a "
                 "third of the case's own end)")
      ->check(examples::non_negative("s"));
  app.add_option("--ch6", ch6, "burden_distribution output folders (repeat: their cases are compared together)");
  app.add_option("--band-share", band_share,
                 "central band's share of the width for ch. 6 (default 0.201: the coal's share of the burden's volume "
                 "at the thesis's 10,000 ore of 60 mm and 8,500 coal of 40 mm, the example's default band)")
      ->check(examples::allowed(burden::Range::open(0, 1)))->capture_default_str();
  app.add_option("--last-windows", last_windows, "averaging windows at the end of an rs_slot run that make its final field")
      ->check(examples::allowed<int>(burden::Range::closed(1, 1000)))->capture_default_str();
  app.add_option("--screw-fraction", screw_fraction, "screw length / slot width (rs_slot's default 0.3)")
      ->check(examples::allowed(burden::Range::open(0, 0.5)))->capture_default_str();
  app.add_option("--out", out, "output folder (figures and comparison.md)");
  app.add_flag("--check-options", check_options, "check the options, print the settings, and exit without reading any run");
  CLI11_PARSE(app, argc, argv);
  if (check_options) {
    using examples::num;
    examples::print_settings(std::cout, app, "thesis_comparison: options checked; the settings:",
                             {{"--steady-from", steady_from ? num(*steady_from) : "a third of each case's end"},
                              {"--band-share", num(band_share)}, {"--last-windows", std::to_string(last_windows)},
                              {"--screw-fraction", num(screw_fraction)}, {"--out", out}});
    return 0;
  }
  try {
    fs::create_directories(out);
    Md md;
    md << "# Measures of the runs against the thesis (written by thesis_comparison)\n\n";
    if (!slots.empty()) {
      std::vector<SlotRun> runs;
      for (const std::string& s : slots) {
        SlotRun r;
        const auto eq = s.find('=');
        r.dir = s.substr(0, eq);
        r.label = eq == std::string::npos ? r.dir : s.substr(eq + 1);
        r.f = read_fields((fs::path(r.dir) / "fields.csv").string());
        r.history = read_run_csv((fs::path(r.dir) / "history.csv").string());
        runs.push_back(std::move(r));
      }
      chapter4(runs, last_windows, screw_fraction, out, md);
    }
    if (!ch5.empty()) chapter5(ch5, steady_from, out, md);
    if (!ch6.empty()) chapter6(ch6, band_share, out, md);
    std::ofstream((fs::path(out) / "comparison.md").string()) << md.s.str();
    std::cout << md.s.str();
  } catch (const std::exception& e) {
    std::cerr << "thesis_comparison: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
