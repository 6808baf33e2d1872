// SPDX-License-Identifier: MIT
// rs_slot_ranks: the chapter-4 slot study (rs_slot's scene, options and presets) on MPI ranks,
// `mpirun -np N rs_slot_ranks [rs_slot's options]`: scenes::DomainSlotStudy cuts the bed into
// slabs along the height (the balancer moves the cuts), the screws and the charger act across the
// ranks, the gas mesh is replicated. Output (parallel/output.hpp): one .vtp piece per rank under a
// .pvtp per frame in particles.pvd, the gas in gas.pvd, totals.csv (sums over ranks, rank 0
// writes); the analysis runs on rank 0 on the gathered store (DomainSolver::gather_store): the
// time-averaged solid velocity, solid fraction and flow zones per window as CSV and PNG, as
// rs_slot writes them. SI units throughout. Checkpoints (--checkpoint-every, --checkpoint-wall,
// --restart, and a last one on SIGINT, SIGTERM or SIGUSR1): the whole domain as one file (rank 0
// writes it, DomainSlotStudy::save) with rank 0's accumulators; a restart, on any number of
// ranks, writes the same outputs as an uninterrupted run on that number. A checkpoint of rs_slot
// is taken over (rs_slot_setup.hpp's SlotRun: a run moved onto a cluster), and rs_slot takes
// over this program's.
#include <CLI/CLI.hpp>

#include <burden/analysis/bed.hpp>
#include <burden/analysis/fields.hpp>
#include <burden/analysis/tracers.hpp>
#include <burden/analysis/zones.hpp>
#include <burden/burden.hpp>
#include <burden/io/csv.hpp>
#include <burden/io/progress.hpp>
#include <burden/parallel/mpi_comm.hpp>
#include <burden/parallel/output.hpp>
#include <burden/report/field_map.hpp>
#include <burden/report/field_output.hpp>
#include <burden/scenes/slot_study_ranks.hpp>

#include "checkpoint_options.hpp"
#include "rs_slot_setup.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

namespace {

using namespace burden;
using namespace rs_slot_setup;
using parallel::MpiComm;

template <class Model>
int run(const Options& o, const MpiComm& world, int balance_every) {
  constexpr bool gas_on = Solver<Model>::has_gas;
  const bool root = world.rank() == 0;
  const auto wall0 = std::chrono::steady_clock::now();
  const scenes::SlotStudySettings ss = study_settings(o);
  const scenes::SlotGeometry& g = ss.geometry;
  parallel::DomainOptions opt;
  opt.balance_every = balance_every;
  scenes::DomainSlotStudy<Model, MpiComm> study(world, ss, materials(o), opt);
  const std::string out = o.out + "/";
  if (root) std::filesystem::create_directories(o.out);
  world.barrier();

  // rs_slot_ranks' own part of its checkpoints (section "app:rs_slot_ranks"; the part rs_slot
  // shares is SlotRun's, below)
  RanksOwn own;
  // rank 0's accumulators: the solid fields averaged over windows, as rs_slot writes them, the
  // --snapshot-times windows, the residence times (the screws' and the charger's records are
  // every rank's) and the settled bed's own spheres (rs_slot's tracers.csv and maps)
  analysis::SlabField field(ss.mesh_cells_x, ss.mesh_cells_y, {0, 0, 0}, {g.width, g.height, g.depth});
  ChosenTimes chosen(o.snapshot_times, o.average_window, field);
  analysis::ResidenceTime residence;
  analysis::Tracers tracers({true, true, false});
  const TracerRegions tracer_regions(g, o.diameter);
  SlotRun run{{}, field, chosen, residence, tracers};  // what rs_slot shares
  SlotRun::State& rs = run.state;
  bool handed_over = false;  // restarted from a checkpoint of rs_slot
  parallel::DomainOutput<Model, MpiComm> vtk(world, o.out);
  const bool restarted = !o.checkpoints.restart.empty();
  std::string written_by;  // of the checkpoint restarted from
  if (!restarted) {
    pour(study, o);
  } else {
    std::optional<Migrated> migrated;  // a checkpoint of format version 1 before the shared sections
    study.load(o.checkpoints.restart, [&](const io::CheckpointReader& r) {  // every rank
      written_by = r.written_by();
      examples::check_run_options(r, o.run_options, "rs_slot_ranks",
                                  "--threads, --progress-seconds, --balance-every, --discharge-time (a run goes on "
                                  "longer), the checkpoint options and the number of ranks");
      migrated = run.load(r, [&](auto& in) { vtk.load(in); }, study.domain().local().time());
      if (migrated) {
        handed_over = migrated->driver != "rs_slot_ranks";
        if (!handed_over) own = migrated->ranks;
      } else {
        handed_over = !r.has("app:rs_slot_ranks");
        if (!handed_over) {
          auto in = r.section("app:rs_slot_ranks");
          in.get(own);
          in.finish();
        }
      }
    });
    if (migrated && (migrated->enter_residence || migrated->mark_tracers)) {
      const auto all = study.domain().gather_store();  // collective
      if (root) run.start_missing(*migrated, all, study.domain().local().time());
    }
    if (root) {
      if (migrated)
        std::cout << "rs_slot_ranks: the checkpoint (" << written_by << ") has " << migrated->driver
                  << "'s layout of format version 1, migrated:\n";
      else if (!run.notes.empty())
        std::cout << "rs_slot_ranks: the checkpoint (" << written_by << ") of an older build lacks what this one keeps:\n";
      for (const std::string& note : run.notes) std::cout << "  " << note << "\n";
    }
  }
  auto& dom = study.domain();
  const std::uint64_t first_step = dom.local().step_count();  // of this process (the throughput below)
  const std::int64_t poured = dom.totals().particles;  // collective: every rank takes part
  if (root) {
    if (restarted)
      std::cout << "rs_slot_ranks: restarted from " << o.checkpoints.restart << " at step " << dom.local().step_count()
                << ", t = " << dom.local().time() << " s (" << (rs.phase == 0 ? "settling" : "discharging") << "; "
                << written_by << ")\n";
    if (handed_over)
      std::cout << "rs_slot_ranks: the checkpoint is rs_slot's: the study, the averaging windows, fields.csv, "
                   "tracers.csv, the residence times and the VTK series go on; totals.csv begins at this time\n";
    std::cout << "rs_slot_ranks: " << poured << " spheres of " << o.diameter * 1e3 << " mm on " << world.size()
              << " ranks, slot " << g.width << " m x " << g.height << " m, gas "
              << (gas_on ? "on (replicated mesh)" : "off") << ", balancer every " << balance_every << " steps\n"
              << "rs_slot_ranks: " << dom.local().time_step_report().str() << "\n";
    if (o.budget.choice) std::cout << "rs_slot_ranks: settings\n" << o.budget.choice->str();
  }
  const std::vector<std::string> totals_extra = {"discharged_mass_kg", "imbalance"};
  parallel::TotalsCsv<Model, MpiComm> totals(
      dom, out + "totals.csv", totals_extra,
      io::CsvWriter::resume_from(own.totals_bytes));
  const std::vector<std::string> fields_header = fields_csv_header();
  std::optional<io::CsvWriter> fields_csv;  // rank 0; begins with the discharge
  auto open_fields_csv = [&] {
    if (!root) return;
    fields_csv.emplace(out + "fields.csv", fields_header, io::CsvWriter::resume_from(rs.fields_bytes));
  };
  std::optional<io::CsvWriter> tracers_csv;  // rank 0; begins with the discharge too
  auto open_tracers_csv = [&] {
    if (!root) return;
    tracers_csv.emplace(out + "tracers.csv", TracerRegions::header(), io::CsvWriter::resume_from(rs.tracers_bytes));
  };
  if (rs.phase == 1) {
    open_fields_csv();
    open_tracers_csv();
  }

  auto progress = [&](const char* phase) {
    const auto counts = dom.owned_counts();  // collective
    const double imb = parallel::imbalance(counts);
    const parallel::Totals t = dom.totals();
    totals.row(dom, {root ? study.screws().discharged_mass() : 0.0, root ? imb : 0.0});
    if (root)
      std::printf("  %s t = %.3f s, %lld spheres, KE %.3e J, contacts %lld, imbalance %.3f, comm %.0f %%\n", phase,
                  dom.local().time(), (long long)t.particles, t.kinetic_energy, (long long)t.contacts, imb,
                  100.0 * dom.comm().comm_seconds() /
                      std::max(1e-9, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count()));
  };

  // checkpoints: every --checkpoint-every / --checkpoint-wall, and on SIGINT, SIGTERM or SIGUSR1
  // (mpirun passes SIGUSR1 on to the ranks; a SIGTERM to mpirun kills them a few seconds later)
  io::StopSignal stop;
  io::CheckpointPolicy policy = o.checkpoints.policy();
  policy.start(dom.local().time(), dom.local().step_count());
  const std::string checkpoint_path = o.checkpoints.file(out);
  auto write_checkpoint = [&] {  // collective
    const auto w0 = std::chrono::steady_clock::now();
    own.totals_bytes = totals.bytes();
    rs.fields_bytes = fields_csv ? fields_csv->bytes() : 0;
    rs.tracers_bytes = tracers_csv ? tracers_csv->bytes() : 0;
    const std::size_t bytes = study.save(checkpoint_path, [&](io::CheckpointWriter& w) {  // rank 0
      examples::save_run_options(w, o.run_options);
      run.save(w, [&](auto& s) { vtk.save(s); });
      w.section("app:rs_slot_ranks").put(own);
    });
    policy.written(dom.local().time(), dom.local().step_count());
    return std::to_string(bytes / 1024) + " KiB in " +
           io::format_number(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(), 3) + " s";
  };
  // between steps, collective: a checkpoint when due; true when a signal asks the run to stop. A
  // checkpoint every so much simulated time or so many steps falls due on every rank at once; a
  // signal or the wall clock, seen by one rank, acts on all at the next sample step (one max
  // reduction every 0.05 s of simulated time, not every step)
  const auto sample_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.05 / o.dt));
  auto stop_now = [&] {
    const std::uint64_t n = dom.local().step_count();
    bool due = policy.due_by_run(dom.local().time(), n);
    if (n % sample_every == 0) {
      const double flags = world.max((stop.requested() ? 2.0 : 0.0) + (policy.due_by_wall() ? 1.0 : 0.0));
      if (flags >= 2.0) return true;
      due = due || flags >= 1.0;
    }
    if (due) write_checkpoint();
    return false;
  };
  auto stopped = [&] {
    const std::string how = write_checkpoint();
    if (root)
      std::cout << "\nrs_slot_ranks: " << (stop.requested() ? stop.name() : "a signal on another rank") << " at step "
                << dom.local().step_count() << ", t = " << dom.local().time() << " s: checkpoint written to "
                << checkpoint_path << " (" << how << "); go on with --restart " << checkpoint_path
                << " and the same options (on any number of ranks)\n";
    return 0;
  };

  // 1. pour and settle (the gas closed)
  if (rs.phase == 0) {
    study.settle(
        [&] {
          if (++own.samples % 20 == 0) progress("settle");
        },
        stop_now);
    if (world.max(stop.requested() ? 1.0 : 0.0) > 0) return stopped();
    progress("settled");
    vtk.particles(dom);
  }

  // 2. the gas on, discharge and charging
  if (rs.phase == 0) {
    rs.phase = 1;
    rs.t0 = dom.local().time();
    rs.particles_start = static_cast<std::uint64_t>(dom.totals().particles);
    rs.discharge_from = dom.local().step_count();
    rs.next_window = rs.t0 + o.average_window;
    rs.next_snapshot = rs.t0 + o.snapshot_every;
    const auto all = dom.gather_store();
    double top = 0;
    for (std::size_t i = 0; i < all.size(); ++i) top = std::max(top, all.x[i].y);
    const analysis::Region core{{0.25 * g.width, 0.15 * top, 0}, {0.75 * g.width, 0.75 * top, g.depth}};
    if (root) {
      rs.phi = analysis::solid_fraction(all, dom.local().settings().box, core, o.diameter / 20);
      residence.enter_all(all, rs.t0);  // the settled bed: the initial fill
      tracers.mark(all, rs.t0);
      std::cout << "rs_slot_ranks: settled at t = " << rs.t0 << " s, bed top " << top << " m, solid fraction " << rs.phi
                << "\n";
    }
    if constexpr (gas_on) {  // every rank's replica opens its inlets now (a checkpoint keeps the time)
      auto& gs = dom.local().coupling().gas();
      for (std::size_t k = 0; k < gs.inlet_count(); ++k) gs.inlet(k).start_time = rs.t0;
    }
    open_fields_csv();
    open_tracers_csv();
  }
  const double t0 = rs.t0;
  const double v_ref = analysis::mean_descent_speed(o.rate, o.density, g.width, g.depth, std::max(rs.phi, 0.1));
  // one averaged field (rank 0) as maps and CSV rows, named by `tag`
  auto write_field_files = [&](const analysis::SlabField& f, const std::string& tag, const std::string& when,
                               io::CsvWriter& csv) { write_solid_field(out, f, v_ref, dom.local().time(), tag, when, csv); };
  const std::string ranks = ", " + std::to_string(world.size()) + " ranks";
  auto write_fields = [&] {  // the next back-to-back window
    const int w = rs.window++;  // every rank counts: the count goes in the checkpoint
    if (!root) return;
    char tag[32];
    std::snprintf(tag, sizeof tag, "%04d", w);
    write_field_files(field, tag,
                      "t = " + io::format_number(dom.local().time() - o.average_window, 3) + " .. " +
                          io::format_number(dom.local().time(), 3) + " s" + ranks,
                      *fields_csv);
  };
  auto tracer_rows = [&](const auto& all) {  // rank 0, on the gathered store
    if (!root) return;
    tracers.update(all, dom.local().time());
    tracer_regions.rows(*tracers_csv, tracers, dom.local().time(), o.diameter);
  };
  auto write_chosen = [&](std::size_t k) {  // collective: the snapshot
    if (root) {
      io::CsvWriter csv(out + "fields_" + chosen.tag(k) + ".csv", fields_header);
      write_field_files(chosen.field(k), chosen.tag(k),
                        io::format_number(chosen.window_start(k), 4) + " .. " + io::format_number(chosen.time(k), 4) +
                            " s of discharge" + ranks,
                        csv);
    }
    vtk.particles(dom);
    if constexpr (gas_on) vtk.gas(dom);
    chosen.written(k);
  };
  const std::uint64_t end = rs.discharge_from + static_cast<std::uint64_t>(o.discharge_time / o.dt);
  while (dom.local().step_count() < end) {
    const auto removed = study.discharge_step([&](std::uint64_t id, const scenes::Removed&) {
      if (root) residence.enter(id, dom.local().time());
    });
    const double t = dom.local().time();
    if (root) residence.leave_all(removed, t);
    const std::uint64_t k = run.steps_since_origin(dom.local().step_count());
    // the store gathered on rank 0 (collective) at most once a step: a sample and a window's end
    // (which, at a window of whole samples, fall on the same step) share it
    const bool sample = k % sample_every == 0, window_end = t >= rs.next_window - 0.5 * o.dt;
    std::optional<decltype(dom.gather_store())> all;
    if (sample || window_end) all.emplace(dom.gather_store());
    if (sample) {
      if (root) {
        field.add(*all);
        chosen.sample(t - t0, *all, o.dt);
      }
      if (k % (20 * sample_every) == 0) progress("discharge");
    }
    if (window_end) {
      write_fields();
      field.reset();
      tracer_rows(*all);
      rs.next_window += o.average_window;
    }
    if (t >= rs.next_snapshot - 0.5 * o.dt) {
      vtk.particles(dom);
      if constexpr (gas_on) vtk.gas(dom);
      rs.next_snapshot += o.snapshot_every;
    }
    while (const auto c = chosen.due(t - t0, o.dt)) write_chosen(*c);
    if (stop_now()) return stopped();
  }
  while (const auto c = chosen.due(o.discharge_time, o.dt)) write_chosen(*c);  // the step count rounds down
  progress("end");
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const parallel::Totals t = dom.totals();
  const double comm_s = world.max(dom.comm().comm_seconds());
  const auto end_store = dom.gather_store();
  if (root) {
    double m_max = 0, bed_mass = 0;
    for (double m : end_store.mass) {
      m_max = std::max(m_max, m);
      bed_mass += m;
    }
    const std::string residence_line = write_residence(out, residence, bed_mass / o.rate);
    if (tracers.update_time() < dom.local().time()) tracer_rows(end_store);  // the end, where it is no window's
    const std::string tracers_line =
        write_tracers(out, tracers, tracer_regions, g, ss.mesh_cells_x, ss.mesh_cells_y, o.diameter);
    // the CI checker's summary (examples/check_example_outputs.cpp), as rs_slot writes it
    io::CsvWriter summary(out + "summary.csv", {"case", "set_rate_kg_s", "discharge_s", "discharged_kg",
                                                "discharged_count", "max_particle_kg", "particles_start",
                                                "particles_end"});
    summary.row("rs_slot_ranks", o.rate, dom.local().time() - t0, study.screws().discharged_mass(),
                study.screws().discharged_count(), m_max, rs.particles_start, t.particles);
    const double dt_dis = dom.local().time() - t0;
    std::cout << "\nrs_slot_ranks summary\n"
              << "  " << world.size() << " ranks, " << t.particles << " spheres, dt " << o.dt << " s, "
              << dom.local().step_count() << " steps, simulated " << dom.local().time() << " s\n"
              << "  run time " << wall_s << " s" << (restarted ? " (this process, since the restart)" : "") << ", "
              << static_cast<double>(dom.local().step_count() - first_step) * static_cast<double>(t.particles) / wall_s
              << " particle-steps/s over all ranks; communication up to " << 100.0 * comm_s / wall_s
              << " % of a rank's time; cuts moved " << dom.rebalances() << " times\n"
              << "  discharge: set " << o.rate << " kg/s, measured " << study.screws().discharged_mass() / std::max(dt_dis, 1e-12)
              << " kg/s (" << study.screws().discharged_count() << " spheres, " << study.screws().discharged_mass()
              << " kg in " << dt_dis << " s)\n"
              << "  " << residence_line << "\n"
              << "  " << tracers_line << "\n"
              << "  output: " << o.out << "/ (particles.pvd with a piece per rank, gas.pvd, totals.csv, fields.csv, "
              << "residence.csv, residence_times.png, tracers.csv, tracer_map.csv, tracers_*.png, solid_velocity_*.png, flow_zones_*.png, solid_fraction_*.png)\n";
    if (o.budget.choice) std::cout << o.budget.choice->str();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  parallel::MpiSession session(&argc, &argv);
  MpiComm world;
  Options o;
  int balance_every = 500;
  CLI::App app{"rs_slot_ranks: the COREX slot study (thesis ch. 4) on MPI ranks (mpirun -np N rs_slot_ranks ...)"};
  add_options(app, o);
  app.add_option("--balance-every", balance_every, "steps between moves of the cuts (0: never)")
      ->check(examples::allowed<int>(Range::closed(0, 1e9)))->capture_default_str();
  examples::add_checkpoint_options(app, o.checkpoints,
                 "go on from a checkpoint of this program, on any number of ranks, with the same options (all but "
                 "--threads, --progress-seconds, --balance-every, --discharge-time and the checkpoint options are checked against the "
                 "ones it was written with): the study, gas, screws, charger, the averaging windows, the residence "
                 "times, the tracers, the VTK series and totals.csv, fields.csv and tracers.csv (cut back to the "
                 "checkpoint) all continue as if the run had not stopped; on SIGINT, SIGTERM or SIGUSR1 the run "
                 "writes a checkpoint and stops (send mpirun SIGUSR1: it passes that on to every rank). A checkpoint "
                 "of rs_slot is taken over too: all of that but totals.csv, which begins at the restart");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return world.rank() == 0 ? app.exit(e) : (e.get_exit_code());
  }
  o.run_options = examples::run_options(app, {"--balance-every", "--discharge-time"});
  o.named = examples::named_options(app);
  try {
    examples::error_budget_for_restart(o.budget, o.named, o.checkpoints.restart, "rs_slot_ranks");
    apply_preset(o);
    examples::record_error_budget(o.budget, o.run_options);
    if (o.check_options) {  // the study as the run sets it up before its pour (the library's checks too)
      parallel::DomainOptions opt;
      opt.balance_every = balance_every;
      with_slot_model(o, [&]<class Model>() {
        scenes::DomainSlotStudy<Model, MpiComm> study(world, study_settings(o), materials(o), opt);
        return 0;
      });
      if (world.rank() == 0) print_settings(std::cout, app, o, "rs_slot_ranks", {{"--balance-every", std::to_string(balance_every)}});
      std::cout.flush();
      return 0;
    }
    return with_slot_model(o, [&]<class Model>() { return run<Model>(o, world, balance_every); });
  } catch (const std::exception& e) {
    std::cerr << "rs_slot_ranks (rank " << world.rank() << "): error: " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, 1);  // the other ranks may wait in a collective call
    return 1;
  }
}
