// SPDX-License-Identifier: MIT
// heat_replay.hpp: --method recurrence of the heat studies (included by heat_study.hpp, which
// declares what it uses): a case runs in full CFD-DEM until its recording ends, then its heat is
// carried on the recorded flow (burden/recurrence/replay.hpp) to --end-time. The curves, history
// and figures go on as the full run's; the case's folder gets recording.bin and the replay's cell
// field (replay_temperature.csv / .vti / .png). SI units; temperatures also in Celsius.
#pragma once
#include <burden/io/vtk_grid.hpp>
#include <burden/recurrence/recorder.hpp>
#include <burden/recurrence/replay.hpp>

namespace heat_study {

/// The replay's temperature per solid cell as a map, the same colours as the particle snapshots.
inline io::Image replay_map(const recurrence::Recording& rec, const std::vector<double>& T, const Options& o,
                            double top, const std::string& title) {
  // the cells above the floor up to the bed's top, between the walls (the columns that hold
  // burden in the recording), (i, j) with x fastest
  int i0 = rec.n[0], i1 = 0;
  for (std::size_t c = 0; c < rec.solid_cells(); ++c)
    for (std::size_t k = 0; k < rec.materials(); ++k)
      if (rec.frames.front().mass_start[c * rec.materials() + k] > 0) {
        i0 = std::min(i0, int(c % std::size_t(rec.n[0])));
        i1 = std::max(i1, int(c % std::size_t(rec.n[0])) + 1);
      }
  if (i1 <= i0) i0 = 0, i1 = rec.n[0];
  const int nx = i1 - i0;
  int j0 = 0;
  while (j0 < rec.n[1] && rec.lo.y + (j0 + 0.5) * rec.h.y < 0) ++j0;
  int j1 = j0;
  while (j1 < rec.n[1] && rec.lo.y + j1 * rec.h.y < top) ++j1;
  const int ny = std::max(j1 - j0, 1);
  io::FieldGrid g{nx, ny, rec.lo.x + i0 * rec.h.x, rec.lo.x + i1 * rec.h.x, rec.lo.y + j0 * rec.h.y,
                  rec.lo.y + (j0 + ny) * rec.h.y};
  std::vector<double> v(g.size(), std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double t = T[std::size_t(j0 + j) * std::size_t(rec.n[0]) + std::size_t(i0 + i)];
      v[std::size_t(j) * nx + i] = std::isnan(t) ? t : t - kelvin;
    }
  io::FieldMapStyle st;
  st.title = title;
  st.label = "T (C)";
  st.map = io::turbo;
  st.vmin = o.start_temperature - kelvin;
  st.vmax = o.inlet_temperature - kelvin;
  return io::render_field_map(g, v, st);
}

/// Replay the case's heat from the end of its recording to --end-time: `c`'s curves, `hist` and
/// HER series go on from the replay, its discharge and heat totals are added to the full part's.
template <class S>
Replayed replay_case(const S& solver, recurrence::Recording rec, const Options& o, const Run& run, CaseResult& c,
                     io::CsvWriter& hist, double discharged_before) {
  using Policy = typename S::thermal_type::policy_type;
  Replayed out;
  out.frames = rec.frames.size();
  out.record_from = rec.frames.empty() ? solver.time() : rec.frames.front().t0;
  out.record_to = solver.time();
  out.frame_bytes = rec.frame_bytes();
  out.recording_bytes = rec.save(c.folder + "/recording.bin");
  const auto w0 = std::chrono::steady_clock::now();
  recurrence::ReplaySettings rs;
  rs.substeps = o.replay_substeps;
  rs.order = o.replay_order == "recurrence" ? recurrence::Order::recurrence : recurrence::Order::loop;
  rs.seed = o.seed;
  const recurrence::State x0 = recurrence::state_of(rec, solver);
  recurrence::Replay<Policy> rp(std::move(rec), solver.thermal().policy(), x0, rs);
  const recurrence::Recording& r = rp.recording();
  auto bed = [](const Vec3& x) { return x.y >= 0; };
  auto centre = [&](const Vec3& x) { return x.y >= 0 && x.x >= run.band_lo && x.x <= run.band_hi; };
  auto outer = [&](const Vec3& x) { return x.y >= 0 && !(x.x >= run.band_lo && x.x <= run.band_hi); };
  // the inlets' mass flow and the outlet's temperature, from the recorded flow and the replay's gas
  auto gas_report = [&](std::size_t frame, double& inflow, double& outlet_T) {
    const recurrence::Frame& f = r.frames[frame];
    double F_out = 0, H_out = 0;
    inflow = 0;
    for (std::size_t k = 0; k < r.faces.size(); ++k) {
      if (r.faces[k].kind == 1) inflow += std::max(f.flux[k], 0.0);
      if (r.faces[k].kind == 2) {
        F_out += f.flux[k];
        H_out += f.flux[k] * rp.state().gas_T[r.faces[k].lo];
      }
    }
    outlet_T = F_out > 0 ? H_out / F_out : 0.0;
  };
  HerLedger last = ledger_of(rp.totals());
  double t_last = rp.time();
  // the cells' temperature averaged over the last --average-window (by frame, mass-weighted)
  std::vector<double> win_m(r.solid_cells(), 0.0), win_mT(r.solid_cells(), 0.0);
  while (rp.time() < o.end_time - 1e-9) {
    const std::size_t frame = rp.frame();
    rp.advance_frame();
    if (rp.time() > o.end_time - o.average_window) {
      const std::vector<double> Tc = rp.cell_temperature(), Mc = rp.cell_mass();
      for (std::size_t k = 0; k < Tc.size(); ++k)
        if (Mc[k] > 0) win_m[k] += Mc[k], win_mT[k] += Mc[k] * Tc[k];
    }
    const bool at_end = rp.time() >= o.end_time - 1e-9;
    if (!at_end && rp.time() - t_last < o.sample_every - 1e-9) continue;
    const double t = rp.time();
    c.t.push_back(t);
    c.t_gas.push_back(t - c.t_gas_on);
    c.T_mean.push_back(rp.mean_temperature(bed));
    c.T_centre.push_back(rp.mean_temperature(centre));
    c.T_outer.push_back(rp.mean_temperature(outer));
    const HerLedger now = ledger_of(rp.totals());
    const HerSample h = her_between(last, now, t_last, t);
    c.her.push_back(h);
    last = now;
    t_last = t;
    double inflow = 0, outlet_T = 0;
    gas_report(frame, inflow, outlet_T);
    double count = 0;
    for (double v : r.frames[frame].count) count += v;
    hist.row(t, t - c.t_gas_on, c.T_mean.back(), c.T_centre.back(), c.T_outer.back(), std::llround(count),
             discharged_before + rp.books().discharged_mass, c.rate * (t - c.t_discharge), inflow, outlet_T,
             h.rate.convection, h.conduction(), h.rate.radiation, 0);
  }
  out.replay_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  const recurrence::Books& b = rp.books();
  out.residual = b.residual();
  out.supplied = b.supplied();
  double burden = 0;
  for (double m : x0.mass) burden += m;
  out.seam_share = b.seam_mass / std::max(1.0, double(rp.frames_played())) / std::max(burden, 1e-300);
  out.discharged_T = b.discharged_mass > 0 ? b.discharged_mT / b.discharged_mass : std::numeric_limits<double>::quiet_NaN();
  c.t_end = rp.time();
  c.discharged += b.discharged_mass;
  c.discharged_T_sum += b.discharged_mT;
  const HerLedger tot = ledger_of(rp.totals());
  c.her_total.convection += tot.convection;
  c.her_total.static_conduction += tot.static_conduction;
  c.her_total.collisional += tot.collisional;
  c.her_total.pfp += tot.pfp;
  c.her_total.radiation += tot.radiation;
  // the cell field at the end: CSV, VTK and a map
  const std::vector<double> T = rp.cell_temperature(), M = rp.cell_mass();
  {
    io::CsvWriter f(c.folder + "/replay_temperature.csv", {"x_m", "y_m", "T_K", "solid_mass_kg", "window_T_K"});
    // the cells that held burden over the window (T_K: at the end, or the window's mean where the
    // cell is empty at the end); the .vti has every cell
    for (std::size_t k = 0; k < r.solid_cells(); ++k) {
      if (!(win_m[k] > 0)) continue;
      const Vec3 x = r.centre(k);
      const double Tw = win_mT[k] / win_m[k];
      f.row(x.x, x.y, M[k] > 0 ? T[k] : Tw, M[k], Tw);
    }
  }
  io::write_image_data_vti(c.folder + "/replay_temperature.vti", r.n, r.lo, r.h,
                           {{"temperature_K", 1, T}, {"solid_mass_kg", 1, M}});
  double top = 0;
  for (std::size_t k = 0; k < r.solid_cells(); ++k)
    if (M[k] > 0) top = std::max(top, r.centre(k).y + 0.5 * r.h.y);
  c.final_temperature = with_caption(
      replay_map(r, T, o, top, "replay, t = " + io::format_number(rp.time(), 4) + " s"), c.label);
  io::write_png(c.folder + "/replay_temperature.png", c.final_temperature);
  return out;
}

/// replay.csv in the case's folder: the replay's settings, sizes, run times and books, one row
/// (what recurrence_error reads beside the full run's).
inline void write_replay_csv(const std::string& path, const Replayed& r, const Options& o, double cell_x, double cell_y) {
  io::CsvWriter f(path, {"record_from_s", "record_to_s", "frames", "frame_interval_s", "refine", "substeps", "order",
                         "frame_bytes", "recording_bytes", "full_wall_s", "replay_wall_s", "seam_share",
                         "energy_residual_J", "energy_supplied_J", "discharged_T_K", "gas_cell_x_m", "gas_cell_y_m"});
  f.row(r.record_from, r.record_to, r.frames, o.frame, o.refine, o.replay_substeps, o.replay_order, r.frame_bytes,
        r.recording_bytes, r.full_wall_s, r.replay_wall_s, r.seam_share, r.residual, r.supplied, r.discharged_T, cell_x,
        cell_y);
}

/// The summary's lines of a replayed case.
inline std::string replay_summary(const Replayed& r) {
  std::ostringstream s;
  s << "    recurrence: recorded t = " << io::format_number(r.record_from, 5) << " to " << io::format_number(r.record_to, 5)
    << " s (" << r.frames << " frames, " << io::format_number(double(r.frame_bytes) / 1024.0, 3) << " kB each, recording.bin "
    << io::format_number(double(r.recording_bytes) / 1048576.0, 3) << " MB); full CFD-DEM to the recording's end "
    << io::format_number(r.full_wall_s, 4) << " s, replay " << io::format_number(r.replay_wall_s, 3)
    << " s; the replay's energy books: residual " << io::format_number(r.residual, 3) << " J of "
    << io::format_number(r.supplied, 4) << " J; seams moved " << io::format_number(100 * r.seam_share, 3)
    << " % of the burden per frame; burden discharged during the replay at "
    << io::format_number(r.discharged_T - kelvin, 4) << " C\n";
  return s.str();
}

}  // namespace heat_study
