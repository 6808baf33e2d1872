// SPDX-License-Identifier: MIT
// rs_slot: gas-solid flow in the COREX reduction-shaft slot model, the thesis's chapter 4. Pour
// and settle the bed, switch on the gas at the two side-wall inlets, discharge through the screw
// tips at a set rate and charge the discharged spheres again on top. Writes VTK (ParaView), CSV
// and PNG: particles by initial height band, the solid velocity field, the flow zones, the gas
// velocity and porosity. SI units throughout. `rs_slot --help` lists every parameter.
// Checkpoints (io/checkpoint.hpp): --checkpoint-every, --checkpoint-wall; SIGINT or SIGTERM writes
// one and stops; --restart goes on from one and writes the same outputs as an uninterrupted run,
// or from one of rs_slot_ranks (a run moved off a cluster: rs_slot_setup.hpp's SlotRun).
#include <CLI/CLI.hpp>

#include <burden/analysis/bed.hpp>
#include <burden/analysis/fields.hpp>
#include <burden/analysis/tracers.hpp>
#include <burden/analysis/zones.hpp>
#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>
#include <burden/io/csv.hpp>
#include <burden/io/progress.hpp>
#include <burden/io/vtk.hpp>
#include <burden/io/vtk_gas.hpp>
#include <burden/report/accuracy.hpp>
#include <burden/report/field_map.hpp>
#include <burden/report/field_output.hpp>
#include <burden/report/snapshot.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include "checkpoint_options.hpp"
#include "rs_slot_setup.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <unordered_map>

namespace {

using namespace burden;

using namespace rs_slot_setup;

// the options a restart may change: how the run goes, and how long it goes on (rs_slot_ranks: also
// --balance-every)
const char* const free_on_restart =
    "--threads, --progress-seconds, --discharge-time (a run goes on longer) and the checkpoint options";

template <class Model>
int run(const Options& o) {
  constexpr bool gas_on = Solver<Model>::has_gas;
  std::filesystem::create_directories(o.out);
  const auto wall_clock0 = std::chrono::steady_clock::now();

  const scenes::SlotStudySettings ss = study_settings(o);
  const scenes::SlotGeometry& g = ss.geometry;
  const MaterialTable mats = materials(o);

  scenes::SlotStudy<Model> study(ss, mats);
  auto& solver = study.solver();
  const std::string out = o.out + "/";
  // rs_slot's own part of its checkpoints (section "app:rs_slot"; the part rs_slot_ranks shares is
  // SlotRun's)
  RsSlotOwn own;
  std::int32_t frame = 0;                       // snapshots written (particles_<frame>, gas_<frame>)
  std::unordered_map<std::uint64_t, int> band;  // colour band by initial height, follows recycling
  analysis::ResidenceTime residence;            // from the discharge's start: charged -> discharged
  // the settled bed's own spheres followed by id, in x-y (the depth is periodic): a dead zone is
  // where they stay put, which cells averaged over 2.5 diameters cannot tell from a slow one
  analysis::Tracers tracers({true, true, false});
  const TracerRegions tracer_regions(g, o.diameter);
  io::VtkSeries series(out + "particles.pvd");
  io::VtkSeries gas_series(out + "gas.pvd");
  analysis::SlabField field(ss.mesh_cells_x, ss.mesh_cells_y, {0, 0, 0}, {g.width, g.height, g.depth});
  ChosenTimes chosen(o.snapshot_times, o.average_window, field);  // --snapshot-times
  SlotRun run{{}, field, chosen, residence, tracers};                // what rs_slot_ranks shares
  SlotRun::State& rs = run.state;
  bool handed_over = false;  // restarted from a checkpoint of rs_slot_ranks
  const std::vector<std::string> history_header = {"time_s", "phase", "particles", "kinetic_energy_J", "contacts",
                                                   "max_overlap_ratio", "discharged_mass_kg", "set_mass_kg",
                                                   "gas_inlet_kg_s", "gas_pressure_drop_Pa", "gas_iterations"};
  const std::vector<std::string> fields_header = fields_csv_header();
  if (o.checkpoints.restart.empty()) {
    pour(study, o);
  } else {
    std::optional<Migrated> migrated;  // a checkpoint of format version 1 before the shared sections
    std::string written_by;
    io::load_checkpoint(o.checkpoints.restart, study, [&](const io::CheckpointReader& r) {
      written_by = r.written_by();
      examples::check_run_options(r, o.run_options, "rs_slot", free_on_restart);
      migrated = run.load(
          r,
          [&](auto& in) {  // the VTK series, as rs_slot_ranks writes them too
            std::uint64_t frames = 0, gas_frames = 0;
            in.get(frames, gas_frames);
            frame = static_cast<std::int32_t>(std::max(frames, gas_frames));
            series.load(in);
            if constexpr (gas_on) gas_series.load(in);
          },
          solver.time());
      std::vector<std::pair<std::uint64_t, int>> bands;
      if (migrated) {
        handed_over = migrated->driver != "rs_slot";
        own = migrated->rs_slot;
        bands = migrated->bands;
      } else {
        handed_over = !r.has("app:rs_slot");
        if (!handed_over) {
          auto in = r.section("app:rs_slot");
          in.get(own, bands);
          in.finish();
        }
      }
      band.insert(bands.begin(), bands.end());
    });
    if (migrated) run.start_missing(*migrated, solver.particles(), solver.time());
    std::cout << "rs_slot: restarted from " << o.checkpoints.restart << " at step " << solver.step_count() << ", t = "
              << solver.time() << " s (" << (rs.phase == 0 ? "settling" : "discharging") << "; " << written_by << ")\n";
    if (migrated)
      std::cout << "rs_slot: the checkpoint has " << migrated->driver << "'s layout of format version 1, migrated:\n";
    else if (!run.notes.empty())
      std::cout << "rs_slot: the checkpoint of an older build lacks what this one keeps:\n";
    for (const std::string& note : run.notes) std::cout << "  " << note << "\n";
    if (handed_over)
      std::cout << "rs_slot: the checkpoint is rs_slot_ranks': the study, the averaging windows, fields.csv, "
                   "tracers.csv, the residence times and the VTK series go on; history.csv begins at this time, and "
                   "the spheres charged before it are grey in the snapshots (the height bands are rs_slot's own)\n";
  }
  const std::uint64_t first_step = solver.step_count();  // of this process (the throughput below)
  std::cout << "rs_slot: " << solver.size() << " spheres of " << o.diameter * 1e3 << " mm, slot " << g.width << " m x "
            << g.height << " m x " << g.depth << " m, law " << Model::contact::name() << ", gas "
            << (gas_on ? "on (Di Felice, " + std::to_string(ss.mesh_cells_x) + " x " + std::to_string(ss.mesh_cells_y) +
                             " mesh, coupling every " + std::to_string(o.coupling_interval) + " steps)"
                       : std::string("off"))
            << "\nrs_slot: " << solver.time_step_report().str() << "\n";
  if (o.budget.choice) std::cout << "rs_slot: settings\n" << o.budget.choice->str();

  io::write_walls_vtp(out + "walls.vtp", solver.walls(), solver.settings().box);
  io::CsvWriter history(out + "history.csv", history_header, io::CsvWriter::resume_from(own.history_bytes));
  // fields.csv begins with the discharge
  std::optional<io::CsvWriter> fields_csv;
  auto open_fields_csv = [&] {
    fields_csv.emplace(out + "fields.csv", fields_header, io::CsvWriter::resume_from(rs.fields_bytes));
  };
  std::optional<io::CsvWriter> tracers_csv;  // tracers.csv, from the discharge's start too
  auto open_tracers_csv = [&] {
    tracers_csv.emplace(out + "tracers.csv", TracerRegions::header(), io::CsvWriter::resume_from(rs.tracers_bytes));
  };
  if (rs.phase == 1) {
    open_fields_csv();
    open_tracers_csv();
  }

  // checkpoints: every --checkpoint-every / --checkpoint-wall, and on SIGINT or SIGTERM
  io::StopSignal stop;
  io::CheckpointPolicy policy = o.checkpoints.policy();
  policy.start(solver.time(), solver.step_count());
  const std::string checkpoint_path = o.checkpoints.file(out);
  auto write_checkpoint = [&] {
    const auto w0 = std::chrono::steady_clock::now();
    own.history_bytes = history.bytes();
    rs.fields_bytes = fields_csv ? fields_csv->bytes() : 0;
    rs.tracers_bytes = tracers_csv ? tracers_csv->bytes() : 0;
    const std::size_t bytes = io::save_checkpoint(checkpoint_path, study, [&](io::CheckpointWriter& w) {
      examples::save_run_options(w, o.run_options);
      run.save(w, [&](auto& s) {
        s.put(static_cast<std::uint64_t>(frame), static_cast<std::uint64_t>(frame));
        series.save(s);
        if constexpr (gas_on) gas_series.save(s);
      });
      auto& s = w.section("app:rs_slot");
      std::vector<std::pair<std::uint64_t, int>> bands(band.begin(), band.end());
      std::sort(bands.begin(), bands.end());
      s.put(own, bands);
    });
    policy.written(solver.time(), solver.step_count());
    return std::to_string(bytes / 1024) + " KiB in " +
           io::format_number(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(), 3) + " s";
  };
  // between steps: a checkpoint when due; true when a signal asks the run to stop
  auto stop_now = [&] {
    if (stop.requested()) return true;
    if (policy.enabled() && policy.due(solver.time(), solver.step_count())) write_checkpoint();
    return false;
  };
  auto stopped = [&] {
    const std::string how = write_checkpoint();
    std::cout << "\nrs_slot: " << stop.name() << " at step " << solver.step_count() << ", t = " << solver.time()
              << " s: checkpoint written to " << checkpoint_path << " (" << how << "); go on with --restart "
              << checkpoint_path << " and the same options\n";
    return 0;
  };

  // a snapshot: particles_<frame> (or particles_<tag> at a chosen time) and the gas beside it
  auto snapshot = [&](const std::string& title, const std::string& tag = {}) {
    char numbered[16];
    std::snprintf(numbered, sizeof numbered, "%04d", frame);
    const std::string name = "particles_" + (tag.empty() ? std::string(numbered) : tag);
    const auto& p = solver.particles();
    std::vector<double> b(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) b[i] = band.count(p.id[i]) ? band[p.id[i]] : -1;
    io::write_particles_vtp(out + name + ".vtp", p, {{"height_band", b}});
    series.add(solver.time(), out + name + ".vtp");  // a path from here, as VtkSeries wants
    if constexpr (gas_on) {
      const std::string gname = "gas_" + (tag.empty() ? std::string(numbered) : tag) + ".vti";
      io::write_gas_vti(out + gname, solver.gas());
      gas_series.add(solver.time(), out + gname);
    }
    io::SnapshotStyle st;
    st.view = {-0.05 * g.width, -g.trough_depth - 0.05, 1.05 * g.width, std::max(g.height, 0.0) + 0.3};
    st.pixels_per_metre = std::min(400.0, 1400.0 / (st.view.y_max - st.view.y_min));
    st.title = title;
    io::write_snapshot(out + name + ".png", p,
                       [&](std::size_t i) {
                         if (b[i] == -1) return io::Rgb{150, 150, 150};
                         if (b[i] == -2) return io::Rgb{240, 228, 66};
                         return io::category(static_cast<std::size_t>(b[i]));
                       },
                       st, &solver.walls());
    if (tag.empty()) ++frame;  // the numbered series stays without gaps
  };
  auto gas_numbers = [&](double& inflow, double& dp, int& it) {
    inflow = dp = 0;
    it = 0;
    if constexpr (gas_on) {
      const auto& gs = solver.gas();
      const auto& r = gs.last_report();
      inflow = r.inlet_mass_flow;
      it = r.iterations;
      // pressure drop from the inlets' height to the top of the mesh, mid-slot
      const auto& mg = gs.grid();
      const auto lo = mg.cell_of({0.5 * g.width, o.inlet_height, 0}), hi = mg.cell_of({0.5 * g.width, g.height, 0});
      dp = gs.pressure()[mg.index(lo[0], lo[1])] - gs.pressure()[mg.index(hi[0], hi[1])];
    }
  };
  auto record = [&](const char* phase, double discharged, double set) {
    double inflow, dp;
    int it;
    gas_numbers(inflow, dp, it);
    history.row(solver.time(), phase, solver.size(), solver.kinetic_energy(), solver.contact_stats().contacts,
                solver.contact_stats().max_overlap_ratio, discharged, set, inflow, dp, it);
  };

  // 1. pour and settle (the gas stays closed)
  const auto discharge_steps = static_cast<std::uint64_t>(o.discharge_time / o.dt);
  io::Progress progress(static_cast<std::uint64_t>(o.settle_time / o.dt) + discharge_steps,
                        io::ProgressEvery::wall_seconds(o.progress_seconds));
  if (rs.phase == 0) {
    own.rest = study.settle(
        [&] {
          record("settle", 0, 0);
          progress.update(io::sample(solver));
        },
        stop_now);
    if (stop.requested()) return stopped();
    for (std::size_t i = 0; i < solver.size(); ++i) own.top = std::max(own.top, solver.particles().x[i].y);
    for (std::size_t i = 0; i < solver.size(); ++i) {
      const double y = solver.particles().x[i].y;
      // spheres already in the screw troughs are grey; the bed's bands count from the floor up
      band[solver.particles().id[i]] = y < 0 ? -1 : std::clamp(static_cast<int>(y / own.top * o.bands), 0, o.bands - 1);
    }
  }
  const double top = own.top;
  const analysis::Region core{{0.25 * g.width, 0.15 * top, 0}, {0.75 * g.width, 0.75 * top, g.depth}};
  if (rs.phase == 0) {
    rs.phi = analysis::solid_fraction(solver.particles(), solver.settings().box, core, o.diameter / 20);
    std::cout << "rs_slot: settled at t = " << solver.time() << " s (rest measure " << own.rest << "), bed top " << top
              << " m, solid fraction " << rs.phi << " (porosity " << 1 - rs.phi << ")\n";
    snapshot("settled bed, t = " + io::format_number(solver.time(), 3) + " s");
  }
  const double phi = rs.phi;

  // 2. the gas on, discharge through the screw-tip openings, charging on the burden surface
  if (rs.phase == 0) {
    rs.phase = 1;
    rs.t0 = solver.time();
    rs.particles_start = solver.size();
    if constexpr (gas_on) {  // open the inlets now
      auto& gs = solver.coupling().gas();
      for (std::size_t k = 0; k < gs.inlet_count(); ++k) gs.inlet(k).start_time = rs.t0;
    }
    rs.next_snapshot = rs.t0 + o.snapshot_every;
    rs.next_window = rs.t0 + o.average_window;
    rs.discharge_from = solver.step_count();
    residence.enter_all(solver.particles(), rs.t0);  // the settled bed: the initial fill
    tracers.mark(solver.particles(), rs.t0);
    open_fields_csv();
    open_tracers_csv();
  }
  const double t0 = rs.t0;
  const std::size_t particles_start = rs.particles_start;
  const double v_ref = analysis::mean_descent_speed(o.rate, o.density, g.width, g.depth, phi);
  // the averaged solid fields, their flow zones, and the gas, as CSV, VTK and PNG
  // one averaged field as maps (PNG), VTK and CSV rows (into `csv`), named by `tag`; the gas beside it
  auto write_field_files = [&](const analysis::SlabField& f, const std::string& tag, const std::string& when,
                               io::CsvWriter& csv) {
    const analysis::FlowZones zones = write_solid_field(out, f, v_ref, solver.time(), tag, when, csv);
    analysis::write_field_vti(out + "solid_fields_" + tag + ".vti", f, &zones);
    if constexpr (gas_on) {
      const auto& gs = solver.gas();
      const auto& mg = gs.grid();
      const io::FieldGrid fg{mg.n(0), mg.n(1), mg.lo().x, mg.hi().x, mg.lo().y, mg.hi().y};
      std::vector<double> eps(mg.size()), speed(mg.size());
      std::vector<Vec3> us(mg.size());
      for (std::size_t c = 0; c < mg.size(); ++c) {
        const bool solid = mg.masked(c);
        eps[c] = solid ? std::nan("") : gs.void_fraction()[c];
        us[c] = gs.superficial_velocity(c);
        speed[c] = solid ? std::nan("") : std::hypot(us[c].x, us[c].y);
      }
      io::FieldMapStyle gst;
      gst.title = "gas superficial velocity, t = " + io::format_number(solver.time(), 3) + " s";
      gst.label = "speed (m/s)";
      io::QuiverStyle q;
      io::write_quiver_map(out + "gas_velocity_" + tag + ".png", fg, speed, us, gst, q);
      gst.title = "porosity (gas mesh), t = " + io::format_number(solver.time(), 3) + " s";
      gst.label = "void fraction";
      io::write_field_map(out + "porosity_" + tag + ".png", fg, eps, gst);
    }
  };
  auto tracer_rows = [&] {
    tracers.update(solver.particles(), solver.time());
    tracer_regions.rows(*tracers_csv, tracers, solver.time(), o.diameter);
  };
  auto write_fields = [&](const analysis::SlabField& f) {  // the next back-to-back window
    char tag[32];
    std::snprintf(tag, sizeof tag, "%04d", rs.window++);
    write_field_files(f, tag,
                      "t = " + io::format_number(solver.time() - o.average_window, 3) + " .. " +
                          io::format_number(solver.time(), 3) + " s",
                      *fields_csv);
  };
  auto write_chosen = [&](std::size_t k) {  // a --snapshot-times time: its own window and a snapshot
    const std::string tag = chosen.tag(k);
    const std::string when = io::format_number(chosen.window_start(k), 4) + " .. " +
                             io::format_number(chosen.time(k), 4) + " s of discharge";
    io::CsvWriter csv(out + "fields_" + tag + ".csv", fields_header);
    write_field_files(chosen.field(k), tag, when, csv);
    snapshot("after " + io::format_number(chosen.time(k), 4) + " s of discharge at " + io::format_number(o.rate, 3) +
                 " kg/s (t = " + io::format_number(solver.time(), 4) + " s)",
             tag);
    chosen.written(k);
  };
  const std::uint64_t sample_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.05 / o.dt));
  const std::uint64_t end = rs.discharge_from + discharge_steps;
  while (solver.step_count() < end) {
    const auto removed = study.discharge_step([&](std::uint64_t id, const scenes::Removed& rm) {
      band[id] = -2;  // charged again on top: its own colour
      band.erase(rm.id);
      residence.enter(id, solver.time());
    });
    residence.leave_all(removed, solver.time());
    progress.update(io::sample(solver));
    // every 0.05 s of discharge, counted from its start as rs_slot_ranks counts (a run handed
    // between the two samples at the same steps), or as the build that wrote a migrated
    // checkpoint counted
    if (run.sample_due(solver.step_count(), sample_every)) {
      record("discharge", study.screws().discharged_mass(), o.rate * (solver.time() - t0));
      field.add(solver.particles());
      chosen.sample(solver.time() - t0, solver.particles(), o.dt);
    }
    if (solver.time() >= rs.next_window - 0.5 * o.dt) {
      write_fields(field);
      field.reset();
      tracer_rows();
      rs.next_window += o.average_window;
    }
    if (solver.time() >= rs.next_snapshot - 0.5 * o.dt) {
      snapshot("discharge at " + io::format_number(o.rate, 3) + " kg/s, t = " + io::format_number(solver.time(), 3) + " s");
      rs.next_snapshot += o.snapshot_every;
    }
    while (const auto k = chosen.due(solver.time() - t0, o.dt)) write_chosen(*k);
    if (stop_now()) return stopped();
  }
  // a time at the very end (the step count rounds the discharge time down by up to one step)
  while (const auto k = chosen.due(o.discharge_time, o.dt)) write_chosen(*k);
  if (tracers.update_time() < solver.time()) tracer_rows();  // the end, where it is no window's
  const std::string tracers_line =
      write_tracers(out, tracers, tracer_regions, g, ss.mesh_cells_x, ss.mesh_cells_y, o.diameter);

  // residence times: every stay that ended in the screws, as CSV and a histogram by cohort
  double bed_mass = 0;
  for (double m : solver.particles().mass) bed_mass += m;
  const std::string residence_line = write_residence(out, residence, bed_mass / o.rate);

  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_clock0).count();
  {  // the CI checker's summary (examples/check_example_outputs.cpp)
    double m_max = 0;
    for (double m : solver.particles().mass) m_max = std::max(m_max, m);
    io::CsvWriter summary(out + "summary.csv", {"case", "set_rate_kg_s", "discharge_s", "discharged_kg",
                                                "discharged_count", "max_particle_kg", "particles_start",
                                                "particles_end"});
    summary.row("rs_slot", o.rate, solver.time() - t0, study.screws().discharged_mass(),
                study.screws().discharged_count(), m_max, particles_start, solver.size());
  }
  const double measured_rate = study.screws().discharged_mass() / std::max(solver.time() - t0, 1e-12);
  std::cout << "\nrs_slot summary\n"
            << "  preset " << o.preset << ", gas " << o.gas << ", " << solver.size() << " spheres, dt " << o.dt << " s, "
            << solver.step_count() << " steps, simulated " << solver.time() << " s\n"
            << "  run time " << wall_s << " s, "
            << static_cast<double>(solver.step_count() - first_step) * static_cast<double>(solver.size()) / wall_s
            << " particle-steps/s on " << solver.threads() << " thread(s), SIMD lanes of " << lanes::describe() << "\n"
            << "  time step: " << solver.time_step_report().str() << "\n"
            << "  settled solid fraction " << phi << " (sampled in the bed's core, d/20 lattice: +-0.003)\n"
            << "  discharge: set " << o.rate << " kg/s"
            << (o.along_screw > 0 ? " (" + io::format_number(100 * o.along_screw, 3) + " % along the screws)" : std::string())
            << ", measured " << measured_rate << " kg/s ("
            << study.screws().discharged_count() << " spheres, " << study.screws().discharged_mass() << " kg in "
            << solver.time() - t0 << " s)\n";
  std::cout << "  " << residence_line << "\n  " << tracers_line << "\n";
  if constexpr (gas_on) {
    const auto& c = solver.coupling();
    std::cout << "  gas: inlets " << o.inlet_velocity << " m/s, " << c.exchanges() << " gas steps, "
              << 100.0 * c.total_seconds() / wall_s << " % of the run time in the coupling ("
              << 100.0 * c.total_gas_seconds() / wall_s << " % in the gas solve), last solve "
              << c.last_report().gas.iterations << " iterations, mass residual " << c.last_report().gas.mass_residual
              << "\n";
  }
  if constexpr (gas_on) {
    // Sec. 4.3 says the gas-solid forces are small next to gravity; measured at the run's end: the
    // gas's upward force on the bed over its weight, the largest sphere's, and the pressure drop
    // from the inlets' height to the top against Ergun's for the settled porosity and the
    // superficial velocity of the whole inflow over the slot's section (a 1-D estimate: the gas
    // enters through side inlets and spreads over the bed's lower part)
    const auto& pp = solver.particles();
    const auto& ff = pp.template get<field::FluidForce>();
    const Vec3 gv = solver.settings().gravity;
    const double gn = norm(gv);
    const Vec3 up = gn > 0 ? (-1.0 / gn) * gv : Vec3{0, 1, 0};
    double lift = 0, weight = 0, worst = 0;
    for (std::size_t i = 0; i < pp.size(); ++i) {
      lift += dot(ff[i], up);
      weight += pp.mass[i] * gn;
      if (pp.mass[i] > 0 && gn > 0) worst = std::max(worst, norm(ff[i]) / (pp.mass[i] * gn));
    }
    const auto& gs = solver.gas();
    const auto& mg = gs.grid();
    const auto mid = mg.cell_of({0.5 * g.width, 0.5 * (o.inlet_height + top), 0});
    const double rho = gs.density()[mg.index(mid[0], mid[1])], mu = gs.settings().gas.viscosity;
    double inflow, dp;
    int it;
    gas_numbers(inflow, dp, it);
    const double U = inflow / (rho * g.width * g.depth), bed = std::max(top - o.inlet_height, 0.0);
    const double dp_ergun = drag::ergun_pressure_gradient(o.diameter, 1 - phi, U, rho, mu) * bed;
    io::CsvWriter forces(out + "gas_solid_forces.csv",
                         {"time_s", "gas_lift_over_weight", "max_sphere_gas_force_over_weight", "superficial_velocity_m_s",
                          "bed_porosity", "bed_above_inlets_m", "pressure_drop_Pa", "ergun_pressure_drop_Pa"});
    forces.row(solver.time(), weight > 0 ? lift / weight : 0.0, worst, U, 1 - phi, bed, dp, dp_ergun);
    std::cout << "  gas-solid forces at the end (Sec. 4.3): the gas carries " << 100 * (weight > 0 ? lift / weight : 0.0)
              << " % of the bed's weight (the most on one sphere: " << 100 * worst << " % of its own); pressure drop "
              << dp << " Pa from the inlets' height to the top against Ergun's " << dp_ergun << " Pa (porosity "
              << 1 - phi << ", superficial " << U << " m/s over " << bed << " m)\n";
  }
  std::cout << "  output: " << o.out
            << "/ (particles.pvd, gas.pvd, walls.vtp, particles_*.png, history.csv, fields.csv, residence.csv, "
               "residence_times.png, tracers.csv, tracer_map.csv, tracers_*.png, summary.csv"
            << (gas_on ? ", gas_solid_forces.csv" : "") << "; *_at_<T>s.* at the --snapshot-times)\n";
  // the error budget's choice and the accuracy study's estimate for these settings
  // (report/error_budget.hpp, report/accuracy.hpp, docs/accuracy.md)
  if (o.budget.choice) std::cout << o.budget.choice->str();
  std::cout << analysis::accuracy_summary("slot_thesis", {"descent_profile", "pressure_drop", "velocity_field"}, o.dt,
                                          solver.time_step_report().rayleigh_time, gas_on ? o.coupling_interval : 0, 0,
                                          wall_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"rs_slot: gas-solid flow in the COREX reduction-shaft slot model (thesis ch. 4)"};
  add_options(app, o);
  examples::add_checkpoint_options(app, o.checkpoints,
                 "go on from a checkpoint of this program, with the same options (all but --threads, --progress-seconds, --discharge-time and the checkpoint options are checked against the ones it was written with; a longer --discharge-time extends the run as if it had been set from the start): the "
                 "solver, gas, screws, charger, the height bands, the averaging windows, the residence times, the "
                 "tracers, the VTK series and history.csv, fields.csv and tracers.csv (cut back to the checkpoint) all "
                 "continue as if the run had not stopped; on SIGINT or SIGTERM the run writes a checkpoint and stops. "
                 "A checkpoint of rs_slot_ranks is taken over too: all of that but the height bands and history.csv, "
                 "which begin at the restart");
  CLI11_PARSE(app, argc, argv);
  o.run_options = examples::run_options(app, {"--discharge-time"});
  o.named = examples::named_options(app);
  try {
    examples::error_budget_for_restart(o.budget, o.named, o.checkpoints.restart, "rs_slot");
    apply_preset(o);
    examples::record_error_budget(o.budget, o.run_options);
    if (o.check_options) {  // the scene built as the run builds it (the library's checks too), not poured
      with_slot_model(o, [&]<class Model>() {
        scenes::SlotStudy<Model> study(study_settings(o), materials(o));
        return 0;
      });
      print_settings(std::cout, app, o, "rs_slot");
      return 0;
    }
    return with_slot_model(o, [&]<class Model>() { return run<Model>(o); });
  } catch (const std::exception& e) {
    std::cerr << "rs_slot: error: " << e.what() << "\n";
    return 1;
  }
}
