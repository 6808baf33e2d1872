// SPDX-License-Identifier: MIT
// recurrence_error: the error of heat studies run with --method recurrence against the same case
// run in full CFD-DEM (issue 22's error study, docs/accuracy.md). For each replayed case folder it
// reads history.csv, replay.csv and replay_temperature.csv; for the full case folder history.csv,
// ../summary.csv and the particle snapshots (particles.pvd). It writes, per replayed case:
//   - the steady bed temperature of both (analysis::fit_approach from a third of the hot gas on)
//     and their difference, K;
//   - the largest and the rms difference of the bed's mean temperature over the replayed time, K;
//   - the temperature field's L2 error over the gas mesh's cells above the floor: the replay's
//     window mean against the full run's snapshots in the same window (mass-weighted per cell),
//     relative to the full field's rise above the feed, ||T_r - T_f|| / ||T_f - T_feed||;
//   - the discharged burden's temperature (the replay's own part), both, K;
//   - run times: the full run's, the replayed case's (its full CFD-DEM part with the recording,
//     and the replay alone), the speed-up over the same simulated time.
// Outputs: recurrence_error.csv, bed_temperature.png (the curves), work_precision.png (the steady
// value's error against run time, with the full run's own uncertainty), work_precision_field.png. SI units; temperatures in K (figures in C).
#include <CLI/CLI.hpp>

#include <burden/analysis/approach.hpp>
#include <burden/io/csv.hpp>
#include <burden/report/plot.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace burden;

namespace {

constexpr double kelvin = 273.15;

struct Curve {
  std::vector<double> t_gas, T;
};

Curve read_curve(const fs::path& dir) {
  const io::CsvTable h = io::read_csv((dir / "history.csv").string());
  Curve c;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    c.t_gas.push_back(h.number(r, "time_since_gas_s"));
    c.T.push_back(h.number(r, "mean_T_K"));
  }
  return c;
}

double interpolate(const Curve& c, double t) {
  const auto it = std::lower_bound(c.t_gas.begin(), c.t_gas.end(), t);
  if (it == c.t_gas.begin()) return c.T.front();
  if (it == c.t_gas.end()) return c.T.back();
  const std::size_t k = static_cast<std::size_t>(it - c.t_gas.begin());
  const double a = (t - c.t_gas[k - 1]) / (c.t_gas[k] - c.t_gas[k - 1]);
  return c.T[k - 1] + a * (c.T[k] - c.T[k - 1]);
}

/// The steady value and its uncertainty, NaN where the curve is too short to fit (a CI run of seconds).
analysis::Approach fit(const Curve& c) {
  try {
    return analysis::fit_approach(c.t_gas, c.T, std::max(0.0, c.t_gas.back() / 3));
  } catch (const ParameterError&) {
    return {};
  }
}
double steady(const Curve& c) { return fit(c).final_value; }

/// The arrays of a .vtp written by io::write_particles_vtp (raw appended, UInt64 headers).
struct Snapshot {
  std::vector<double> x, y, mass, T;
};
Snapshot read_vtp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("recurrence_error: cannot read '" + p.string() + "'");
  const std::string data((std::istreambuf_iterator<char>(in)), {});
  const std::size_t app = data.find("<AppendedData encoding=\"raw\">");
  if (app == std::string::npos) throw std::runtime_error("recurrence_error: '" + p.string() + "' has no raw appended data");
  const std::size_t base = data.find('_', app) + 1;
  auto array = [&](const std::string& name) {
    const std::size_t at = data.find("Name=\"" + name + "\"");
    if (at == std::string::npos || at > app) throw std::runtime_error("recurrence_error: '" + p.string() + "' has no " + name);
    const std::size_t off = data.find("offset=\"", at) + 8;
    const std::size_t o = std::stoull(data.substr(off, data.find('"', off) - off));
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, data.data() + base + o, 8);
    std::vector<double> v(bytes / 8);
    std::memcpy(v.data(), data.data() + base + o + 8, bytes);
    return v;
  };
  Snapshot s;
  const std::vector<double> pts = array("Points");
  for (std::size_t k = 0; k + 2 < pts.size(); k += 3) {
    s.x.push_back(pts[k]);
    s.y.push_back(pts[k + 1]);
  }
  s.mass = array("mass");
  s.T = array("temperature");
  return s;
}

/// The snapshots of a particles.pvd: (time, file).
std::vector<std::pair<double, fs::path>> series(const fs::path& dir) {
  std::ifstream in(dir / "particles.pvd");
  std::vector<std::pair<double, fs::path>> out;
  const std::regex re("timestep=\"([^\"]+)\"[^>]*file=\"([^\"]+)\"");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, re)) out.emplace_back(std::stod(m[1]), dir / m[2].str());
  }
  return out;
}

struct Field {
  double dx = 0.15, dy = 0.15;
  std::map<std::pair<int, int>, std::pair<double, double>> cells;  // (i, j) -> (mass, mass T)
  void add(double x, double y, double m, double T) {
    if (y < 0) return;
    auto& c = cells[{static_cast<int>(std::floor(x / dx)), static_cast<int>(std::floor(y / dy))}];
    c.first += m;
    c.second += m * T;
  }
  double at(std::pair<int, int> k) const {
    const auto it = cells.find(k);
    return it == cells.end() || it->second.first <= 0 ? std::nan("") : it->second.second / it->second.first;
  }
};

double wall_of_case(const fs::path& dir) {
  const io::CsvTable s = io::read_csv((dir.parent_path() / "summary.csv").string());
  for (std::size_t r = 0; r < s.rows.size(); ++r)
    if (s.rows[r][s.column("case")] == dir.filename().string()) return s.number(r, "wall_s");
  return std::nan("");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"recurrence_error: heat studies run with --method recurrence against the same case in full CFD-DEM"};
  std::string full, out = "recurrence_error";
  std::vector<std::string> replays;
  double window = 100, feed = 298.15;
  app.add_option("--full", full, "the full run's case folder (e.g. out/rate_4.518)")->required();
  app.add_option("--replay", replays, "a replayed run's case folder, as label=folder or folder (repeat)")->required();
  app.add_option("--window", window, "s before the end over which the fields are averaged")->capture_default_str();
  app.add_option("--feed-temperature", feed, "K, of the charged burden (the fields' error is of the rise above it)")
      ->capture_default_str();
  app.add_option("--out", out, "output folder")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    fs::create_directories(out);
    const fs::path fd(full);
    const Curve cf = read_curve(fd);
    const analysis::Approach af = fit(cf);
    const double Tf_inf = af.final_value, wall_full = wall_of_case(fd);
    const double t_end = cf.t_gas.back();
    // the full field: its snapshots within the window before its end
    const auto snaps = series(fd);
    const double t_last = snaps.empty() ? 0.0 : snaps.back().first;
    io::CsvWriter table((fs::path(out) / "recurrence_error.csv").string(),
                        {"label", "frame_interval_s", "refine", "record_s", "substeps", "order", "steady_full_K",
                         "steady_replay_K", "steady_error_K", "curve_max_error_K", "curve_rms_error_K", "field_L2",
                         "cells", "full_wall_s", "case_wall_s", "record_wall_s", "replay_wall_s", "speedup",
                         "speedup_without_recording", "frame_bytes", "seam_share"});
    io::LinePlot curves(960, 620), wp(960, 620), wf(960, 620);
    wf.title("temperature field error against run time").x_label("run time (s)").y_label("field L2 / full field's rise");
    wf.x_scale(io::Scale::log);
    wf.legend(io::Corner::top_right);
    curves.title("mean bed temperature: full CFD-DEM and recurrence").x_label("time since the hot gas (s)").y_label("temperature (C)");
    curves.legend(io::Corner::bottom_right);
    wp.title("error against run time (same simulated time)").x_label("run time (s)").y_label("|steady T error| (K)");
    wp.x_scale(io::Scale::log);
    wp.legend(io::Corner::top_right);
    {
      io::Series s;
      s.name = "full CFD-DEM";
      s.x = cf.t_gas;
      for (double v : cf.T) s.y.push_back(v - kelvin);
      s.colour = io::Rgb{0, 0, 0};
      s.width = 2.0;
      curves.add(s);
    }
    std::cout << "full run " << full << ": steady " << Tf_inf - kelvin << " +- " << af.uncertainty << " C, " << wall_full
              << " s\n";
    std::size_t k = 0;
    for (const std::string& spec : replays) {
      const auto eq = spec.find('=');
      const std::string label = eq == std::string::npos ? fs::path(spec).parent_path().filename().string() : spec.substr(0, eq);
      const fs::path dir = eq == std::string::npos ? fs::path(spec) : fs::path(spec.substr(eq + 1));
      const Curve cr = read_curve(dir);
      const io::CsvTable rp = io::read_csv((dir / "replay.csv").string());
      const double record_to = rp.number(0, "record_to_s"), record_from = rp.number(0, "record_from_s");
      // the curves over the replayed time
      double worst = 0, sq = 0;
      std::size_t n = 0;
      const io::CsvTable hist = io::read_csv((dir / "history.csv").string());
      const double t0_gas = hist.number(0, "time_s") - hist.number(0, "time_since_gas_s");  // when the gas went on
      for (std::size_t r = 0; r < cr.t_gas.size(); ++r) {
        if (cr.t_gas[r] + t0_gas <= record_to || cr.t_gas[r] > t_end) continue;
        const double d = cr.T[r] - interpolate(cf, cr.t_gas[r]);
        worst = std::max(worst, std::abs(d));
        sq += d * d;
        ++n;
      }
      const double Tr_inf = steady(cr);
      // the fields
      Field ff, fr;
      ff.dx = fr.dx = rp.number(0, "gas_cell_x_m");
      ff.dy = fr.dy = rp.number(0, "gas_cell_y_m");
      for (const auto& [t, file] : snaps)
        if (t >= t_last - window - 1e-9) {
          const Snapshot s = read_vtp(file);
          for (std::size_t i = 0; i < s.x.size(); ++i) ff.add(s.x[i], s.y[i], s.mass[i], s.T[i]);
        }
      const io::CsvTable rt = io::read_csv((dir / "replay_temperature.csv").string());
      for (std::size_t r = 0; r < rt.rows.size(); ++r) {
        const double m = rt.number(r, "solid_mass_kg"), T = rt.number(r, "window_T_K");
        if (m > 0 && std::isfinite(T)) fr.add(rt.number(r, "x_m"), rt.number(r, "y_m"), m, T);
      }
      double num = 0, den = 0;
      std::size_t cells = 0;
      for (const auto& [key, v] : ff.cells) {
        const double a = ff.at(key), b = fr.at(key);
        if (!std::isfinite(a) || !std::isfinite(b)) continue;
        num += (b - a) * (b - a);
        den += (a - feed) * (a - feed);
        ++cells;
      }
      const double L2 = den > 0 ? std::sqrt(num / den) : std::nan("");
      const double case_wall = wall_of_case(dir), record_wall = rp.number(0, "full_wall_s"),
                   replay_wall = rp.number(0, "replay_wall_s");
      const double speedup = wall_full / case_wall, no_rec = wall_full / std::max(replay_wall, 1e-9);
      table.row(label, rp.number(0, "frame_interval_s"), rp.number(0, "refine"), record_to - record_from,
                rp.number(0, "substeps"), rp.rows[0][rp.column("order")], Tf_inf, Tr_inf,
                Tr_inf - Tf_inf, worst, n ? std::sqrt(sq / double(n)) : std::nan(""), L2, cells, wall_full, case_wall,
                record_wall, replay_wall, speedup, no_rec, rp.number(0, "frame_bytes"), rp.number(0, "seam_share"));
      std::cout << label << ": steady " << Tr_inf - kelvin << " C (" << Tr_inf - Tf_inf << " K), curve max "
                << worst << " K, field L2 " << L2 << " over " << cells << " cells, run time " << case_wall
                << " s (replay " << replay_wall << " s): " << speedup << " times faster\n";
      io::Series s;
      s.name = label;
      s.x = cr.t_gas;
      for (double v : cr.T) s.y.push_back(v - kelvin);
      s.colour = io::category(k);
      s.width = 1.2;
      curves.add(s);
      io::Series p;
      p.name = label;
      p.style = io::Style::markers;
      p.marker_radius = 4;
      p.colour = io::category(k);
      p.x = {case_wall};
      p.y = {std::abs(Tr_inf - Tf_inf)};
      wp.add(p);
      p.y = {L2};
      wf.add(p);
      ++k;
    }
    io::Series ref;  // the full run's time, at 0 K: the reference every error is taken against
    ref.name = "full CFD-DEM (the reference)";
    ref.style = io::Style::markers;
    ref.marker_radius = 5;
    ref.colour = io::Rgb{0, 0, 0};
    ref.x = {wall_full};
    ref.y = {0.0};
    wp.add(ref);
    if (std::isfinite(af.uncertainty)) {  // the reference is itself uncertain by this much
      io::Series band;
      band.name = "the full run's own uncertainty";
      band.x = {1.0, 1e5};
      band.y = {af.uncertainty, af.uncertainty};
      band.colour = io::Rgb{0, 0, 0};
      band.width = 1.0;
      wp.add(band);
      wp.x_range(std::max(1.0, wall_full / 1000), wall_full * 3);
    }
    curves.write((fs::path(out) / "bed_temperature.png").string());
    wp.write((fs::path(out) / "work_precision.png").string());
    wf.write((fs::path(out) / "work_precision_field.png").string());
  } catch (const std::exception& e) {
    std::cerr << "recurrence_error: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
