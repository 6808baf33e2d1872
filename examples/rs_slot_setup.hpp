// SPDX-License-Identifier: MIT
// The chapter-4 slot scene of the rs_slot examples (rs_slot.cpp, serial; rs_slot_ranks.cpp, on
// MPI ranks): the models, the options and presets, the command line, and the study settings and
// materials they give. SI units throughout.
#pragma once
#include <CLI/CLI.hpp>

#include <burden/analysis/fields.hpp>
#include <burden/analysis/residence.hpp>
#include <burden/analysis/tracers.hpp>
#include <burden/analysis/zones.hpp>
#include <burden/burden.hpp>
#include <burden/io/csv.hpp>
#include <burden/report/draw.hpp>
#include <burden/report/field_map.hpp>
#include <burden/report/field_output.hpp>
#include <burden/report/plot.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include "checkpoint_options.hpp"
#include "error_budget_options.hpp"
#include "slot_checks.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

namespace rs_slot_setup {
using namespace burden;

/// The models, by rolling law (--rolling-law): the thesis's constant torque, or the spring-dashpot
/// that holds a heap at rest (contact::EpsdRolling). Each is its own solver type.
template <class Rolling>
using SlotLaw = contact::Law<contact::HertzDamped, contact::ThesisTangential, Rolling>;
static_assert(std::is_same_v<SlotLaw<contact::ConstantRolling>, contact::ThesisLaw>);
template <class Rolling = contact::ConstantRolling>
struct SlotDem {
  using contact = SlotLaw<Rolling>;
};
template <class Rolling = contact::ConstantRolling>
struct SlotGas {
  using contact = SlotLaw<Rolling>;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
};

struct Options {
  std::string preset = "quick";
  std::string gas = "on";
  double diameter = 0.06, density = 2500, youngs = 1e7, poisson = 0.3, friction = 0.3, restitution = 0.8;
  double rolling = 1e-3, wall_friction = 0.3;
  std::string rolling_law = "constant";
  double dt = 7.5e-5;
  double taper = 0;
  double along_screw = 0;       // share of the rate taken along the screws
  double inlet_velocity = 4.0, inlet_height = 0.6, inlet_width = 0.3, gas_temperature = 298.15;
  double gas_density = 1.2, gas_viscosity = 1.8e-5;
  int coupling_interval = 50;
  ::examples::ErrorBudgetOption budget;  ///< --error-target: dt and the coupling interval chosen unless given
  int bands = 6;
  int threads = 0;
  std::uint64_t seed = 1;
  std::string out = "rs_slot_out";
  double progress_seconds = 5;
  bool check_options = false;  // --check-options: check and print the settings, do not run
  bool legacy_kinematics = false;  // --legacy-kinematics (Settings::legacy_contact_kinematics)
  std::set<std::string> named;  ///< the options on the command line: a refusal names one of them
  ::examples::CheckpointOptions checkpoints;
  ::examples::OptionValues run_options;  ///< as parsed: what a checkpoint records, a restart compares

  /// The options that default from the preset (or from other options), as the user gave them:
  /// empty unless given, so that no value of theirs reads as "from the preset".
  struct Given {
    std::optional<std::size_t> particles;
    std::optional<double> width, height, screw, opening;
    std::optional<double> rate;  // kg/s
    std::optional<double> settle_time, discharge_time, snapshot_every, average_window;
  } given;
  // what apply_preset resolves them to
  std::size_t particles = 0;
  double width = 0, height = 0, screw = 0, opening = 0;
  double rate = 0;
  double settle_time = 0, discharge_time = 0, snapshot_every = 0, average_window = 0;
  std::vector<double> snapshot_times;  // s of discharge; empty: from the preset (CLI11 takes no empty list)
};

inline scenes::SlotStudySettings study_settings(const Options& o);
inline MaterialTable materials(const Options& o);

/// The answers --error-target governs: the chapter-4 scene's descent profile (the flow pattern
/// the thesis reads, v_y per column) and gas pressure drop, as the accuracy study measured them
/// on this scene at thesis scale (slot_thesis, docs/accuracy.md).
inline const std::vector<std::string>& budget_quantities() {
  static const std::vector<std::string> q{"descent_profile", "pressure_drop"};
  return q;
}

/// --error-target: dt and (with the gas) the coupling interval chosen for budget_quantities(),
/// those given by hand kept.
inline void apply_error_budget(Options& o) {
  analysis::Budget b;
  b.scene = "slot_thesis";
  b.quantities = budget_quantities();
  b.rayleigh_time = rayleigh_time(materials(o)[0], 0.5 * o.diameter);
  ::examples::apply_error_budget(o.budget, b, o.named, o.dt, o.gas == "on" ? &o.coupling_interval : nullptr, nullptr);
}

/// The preset's values where the options give none, then the ranges that depend on other options
/// (slot_checks.hpp): throws ParameterError naming the option to change.
inline void apply_preset(Options& o) {
  const bool thesis = o.preset == "thesis", tiny = o.preset == "tiny";
  if (!thesis && !tiny && o.preset != "quick")
    throw ParameterError("preset", "parameter 'preset' = '" + o.preset + "' is not known; allowed: quick, thesis, tiny");
  if (o.gas != "on" && o.gas != "off")
    throw ParameterError("gas", "parameter 'gas' = '" + o.gas + "' is not known; allowed: on, off");
  if (o.rolling_law != "constant" && o.rolling_law != "epsd")
    throw ParameterError("rolling-law", "parameter 'rolling-law' = '" + o.rolling_law + "' is not known; allowed: constant, epsd");
  // quick: half the slot's width and height, a quarter of the particles, the same physics;
  // tiny (CI, seconds): 300 spheres in a 0.75 m x 1.2 m slot, 0.6 s of settling, 0.5 s of discharge
  const Options::Given& g = o.given;
  o.particles = g.particles.value_or(thesis ? 25000 : tiny ? 300 : 6000);
  o.width = g.width.value_or(thesis ? 3.0 : tiny ? 0.75 : 1.5);
  o.height = g.height.value_or(thesis ? 6.6 : tiny ? 1.2 : 3.3);
  o.screw = g.screw.value_or(0.3 * o.width);
  o.opening = g.opening.value_or(4 * o.diameter);
  // the thesis's 36.14 kg/s for the full slot; the quick slot is half as wide
  o.rate = g.rate.value_or(36.14 * o.width / 3.0);
  // the thesis shows its fields at 55 s and 368 s of discharge
  o.settle_time = g.settle_time.value_or(tiny ? 0.6 : 3.0);
  o.discharge_time = g.discharge_time.value_or(thesis ? 368.0 : tiny ? 0.5 : 8.0);
  o.snapshot_every = g.snapshot_every.value_or(thesis ? 23.0 : tiny ? 0.25 : 1.0);
  o.average_window = g.average_window.value_or(thesis ? 20.0 : tiny ? 0.25 : 2.0);
  // times past the discharge are kept, not written: their windows fill up to the run's end, so a
  // restart with a longer --discharge-time writes them as a run that long from the start would
  if (o.snapshot_times.empty()) {
    if (thesis) o.snapshot_times = {55.0, 368.0};
    if (tiny) o.snapshot_times = {0.2, 0.5};  // CI: one window clipped at the discharge's start, one at its end
  }
  std::sort(o.snapshot_times.begin(), o.snapshot_times.end());
  o.snapshot_times.erase(std::unique(o.snapshot_times.begin(), o.snapshot_times.end()), o.snapshot_times.end());
  apply_error_budget(o);

  // the ranges that depend on other options (each option's own range CLI11 checked)
  using ::examples::Setting;
  const auto named = [&](const char* option) { return o.named.count(option) > 0; };
  const std::string preset = "the " + o.preset + " preset's";
  const Setting width{"--width", o.width, g.width.has_value(), preset}, height{"--height", o.height, g.height.has_value(), preset};
  const Setting taper{"--taper", o.taper, named("--taper"), "the default"};
  ::examples::check_slot(width, {"--screw-length", o.screw, g.screw.has_value(), "0.3 x width"},
                         {"--opening", o.opening, g.opening.has_value(), "4 x the diameter"},
                         {"--diameter", o.diameter, named("--diameter"), "the default"}, 0.3);
  if (o.gas == "off") return ::examples::check_taper(taper, width, nullptr);
  // the inlets are in the side walls only when the gas is on
  const Setting inlet_height{"--inlet-height", o.inlet_height, named("--inlet-height"), "the default"};
  const Setting inlet_width{"--inlet-width", o.inlet_width, named("--inlet-width"), "the default"};
  ::examples::check_inlets(height, inlet_height, inlet_width);
  const scenes::SlotStudySettings ss = study_settings(o);
  const ::examples::InletMesh mesh{ss.geometry, ss.inlets, ss.mesh_cells_x, ss.mesh_cells_y};
  ::examples::check_taper(taper, width, &mesh);
  ::examples::check_inlet_cells(mesh, taper, inlet_height, inlet_width, height, width);
}

/// Calls run.template operator()<Model>() with the model the options ask for (--gas, --rolling-law):
/// each a solver type of its own, chosen once here for both drivers.
template <class Run>
int with_slot_model(const Options& o, Run&& run) {
  const bool gas = o.gas == "on";
  if (o.rolling_law == "epsd")
    return gas ? run.template operator()<SlotGas<contact::EpsdRolling>>()
               : run.template operator()<SlotDem<contact::EpsdRolling>>();
  return gas ? run.template operator()<SlotGas<>>() : run.template operator()<SlotDem<>>();
}

/// fields.csv's columns (and fields_at_<T>s.csv's): the window's end, SlabField's, the flow zone.
inline std::vector<std::string> fields_csv_header() {
  auto h = analysis::SlabField::csv_header();
  h.insert(h.begin(), "window_end_s");
  h.push_back("zone");
  return h;
}

/// One averaged solid field: a CSV row per cell into `csv` (the window's end `t`, the field, its
/// zone) and the solid velocity, flow-zone and solid-fraction maps <out>*_<tag>.png, titled with
/// `when`. Returns the zones (rs_slot writes them into its VTK too).
inline analysis::FlowZones write_solid_field(const std::string& out, const analysis::SlabField& f, double v_ref,
                                             double t, const std::string& tag, const std::string& when,
                                             io::CsvWriter& csv) {
  analysis::FlowZones zones(f, v_ref);
  const auto zone_map = zones.map();
  const auto rows = f.csv_rows();
  for (std::size_t c = 0; c < f.size(); ++c) {
    auto row = rows[c];
    row.insert(row.begin(), t);
    row.push_back(double(zone_map[c]));
    csv.row_values(row);
  }
  io::FieldMapStyle st;
  st.title = "solid velocity, " + when;
  analysis::write_velocity_map(out + "solid_velocity_" + tag + ".png", f, st);
  st.title = "flow zones (v_ref " + io::format_number(v_ref * 1e3, 3) + " mm/s), " + when;
  analysis::write_zone_map(out + "flow_zones_" + tag + ".png", f, zones, st);
  st.title = "solid fraction, " + when;
  analysis::write_solid_fraction_map(out + "solid_fraction_" + tag + ".png", f, st);
  return zones;
}

/// The fields and snapshots at chosen discharge times (--snapshot-times; the thesis shows its
/// fields at 55 s and 368 s). Each chosen time T averages its own window [T - w, T] of discharge
/// time (w the --average-window; clipped at the discharge's start), apart from the back-to-back
/// windows, so a chosen time need not fall on a window's end. Times are seconds of discharge.
class ChosenTimes {
 public:
  ChosenTimes(std::vector<double> times, double window, const analysis::SlabField& shape)
      : times_(std::move(times)), window_(window), written_(times_.size(), 0), fields_(times_.size(), shape) {
    for (auto& f : fields_) f.reset();
  }
  /// A sample at discharge time td goes into every window still open that holds td.
  template <class P>
  void sample(double td, const P& particles, double dt) {
    for (std::size_t k = 0; k < times_.size(); ++k)
      if (!written_[k] && td >= times_[k] - window_ - 0.5 * dt && td <= times_[k] + 0.5 * dt) fields_[k].add(particles);
  }
  /// The first chosen time due at td and not yet written.
  std::optional<std::size_t> due(double td, double dt) const {
    for (std::size_t k = 0; k < times_.size(); ++k)
      if (!written_[k] && td >= times_[k] - 0.5 * dt) return k;
    return std::nullopt;
  }
  void written(std::size_t k) { written_[k] = 1; }
  const analysis::SlabField& field(std::size_t k) const { return fields_[k]; }
  double time(std::size_t k) const { return times_[k]; }
  /// When the window of time k began (discharge time).
  double window_start(std::size_t k) const { return std::max(0.0, times_[k] - window_); }
  /// The file-name tag of time k: "at_55s".
  std::string tag(std::size_t k) const { return "at_" + io::format_number(times_[k], 6) + "s"; }
  bool empty() const noexcept { return times_.empty(); }
  std::size_t size() const noexcept { return times_.size(); }

  /// Checkpoints: the chosen times (checked), which are written, and each open window's sums.
  template <class Out>
  void save(Out& out) const {
    out.put(times_, written_);
    for (const auto& f : fields_) f.save(out);
  }
  /// `td`: the checkpoint's time of discharge, s. Builds before 395adaa dropped the times past
  /// their --discharge-time: a time the file lacks is begun afresh, or skipped where its window
  /// began before td (it cannot be made); returns a note saying which, "" for none.
  template <class In>
  std::string load(In& in, double td) {
    std::vector<double> times;
    std::vector<std::uint8_t> written;
    in.get(times, written);
    if (written.size() != times.size()) in.fail("the --snapshot-times and their flags differ in number");
    std::vector<int> at(times.size(), -1);  // this run's index of each of the file's times
    for (std::size_t k = 0; k < times.size(); ++k) {
      const auto it = std::find(times_.begin(), times_.end(), times[k]);
      if (it == times_.end())
        in.fail("the checkpoint's --snapshot-times hold " + io::format_number(times[k], 6) + " s, these options not");
      at[k] = static_cast<int>(it - times_.begin());
    }
    std::vector<std::uint8_t> seen(times_.size(), 0);
    for (std::size_t k = 0; k < times.size(); ++k) {
      fields_[at[k]].load(in);
      written_[at[k]] = written[k];
      seen[at[k]] = 1;
    }
    std::string begun, skipped;
    for (std::size_t k = 0; k < times_.size(); ++k) {
      if (seen[k]) continue;
      std::string& list = window_start(k) < td ? skipped : begun;
      list += (list.empty() ? "" : ", ") + io::format_number(times_[k], 6) + " s";
      if (window_start(k) < td) written_[k] = 1;
    }
    if (begun.empty() && skipped.empty()) return "";
    return "--snapshot-times the checkpoint lacks (a build that dropped those past its --discharge-time): " +
           (begun.empty() ? std::string() : "begun afresh " + begun) + (!begun.empty() && !skipped.empty() ? "; " : "") +
           (skipped.empty() ? std::string() : "skipped, their windows open at its time, " + skipped);
  }

 private:
  std::vector<double> times_;
  double window_;
  std::vector<std::uint8_t> written_;
  std::vector<analysis::SlabField> fields_;
};

/// rs_slot's own part of its checkpoints (section "app:rs_slot"; rs_slot_ranks writes no height
/// bands and no history.csv): the rest measure and bed top of the settling, history.csv's length.
struct RsSlotOwn {
  double rest = 1, top = 0;
  std::uint64_t history_bytes = 0;
};
static_assert(sizeof(RsSlotOwn) == 3 * 8, "RsSlotOwn has padding bytes");
/// rs_slot_ranks' own part (section "app:rs_slot_ranks"; rs_slot writes no totals.csv): the
/// settling's sample count and totals.csv's length.
struct RanksOwn {
  std::uint64_t samples = 0, totals_bytes = 0;
};

/// What a checkpoint of format version 1 from before the shared sections (builds c4cf8e3 to
/// 80b1131, each driver its own layout) held of the driver that wrote it, migrated by
/// SlotRun::load (which says in SlotRun::notes what it had to make up).
struct Migrated {
  std::string driver;  ///< the writer: "rs_slot" or "rs_slot_ranks"
  RsSlotOwn rs_slot;   ///< rs_slot's
  std::vector<std::pair<std::uint64_t, int>> bands;
  RanksOwn ranks;      ///< rs_slot_ranks'
  bool enter_residence = false, mark_tracers = false;  ///< SlotRun::start_missing's work
};

/// What both slot drivers (rs_slot, rs_slot_ranks) keep of a run beyond the study, in checkpoint
/// sections of one layout, so that each restarts the other's checkpoints: a run moves between a
/// cluster's ranks and one machine. Sections: "app:slot_run" (the state below, the VTK series as
/// the driver writes them, the averaging window), "app:slot_run:residence", "app:slot_run:times"
/// (with --snapshot-times), "app:slot_run:tracers", and from format version 2
/// "app:slot_run:sampling" (only in a run migrated from version 1 whose samples count from
/// another step than the discharge's start). A driver's own extras (rs_slot: the height bands,
/// history.csv; rs_slot_ranks: totals.csv) go in a section of its own name; restarted by the
/// other driver, those begin again at the restart. Values known on rank 0 only (phi, the byte
/// counts) are rank 0's.
///
/// The layouts of format version 1 that load() migrates (tests/io/checkpoints/README.md keeps a
/// file of each; examples/test_slot_checkpoints.cpp loads them):
///   rs_slot, c4cf8e3 to ababfff: "app:rs_slot" alone (its run state with the frame count, the
///     rest measure, bed top and history.csv's length; the bands; both VTK series; the window);
///   + "app:rs_slot:times" (93d84e6), + "app:options" (6038c78, checkpoint_options.hpp), +
///     "app:rs_slot:residence" (bec4a04), + "app:rs_slot:tracers" with tracers.csv's length after
///     the tracers (03a452a, to 80b1131);
///   rs_slot_ranks, bd29d5b to 03a452a: "app:rs_slot_ranks" (run state with the settling's
///     sample count and totals.csv's length; the VTK series; the window) with ":residence" and
///     ":times"; + ":tracers" (305fbd4, to 80b1131);
///   the shared sections (5f5fcf4 to ff1962c), read as they are.
/// A section the older layout lacked gets what the build of that layout did without it: the
/// residence times count from the checkpoint's time with its bed as the initial fill, the
/// tracers mark its bed at its time (tracers.csv begins there), and a --snapshot-times window
/// that began before the checkpoint cannot be made and is skipped (so is one of the times that
/// builds before 395adaa dropped past their --discharge-time; one still to come begins afresh:
/// ChosenTimes::load). What was made up is said in `notes`. rs_slot's own samples counted
/// from step 0, not from the discharge's start: a migrated run keeps that count
/// ("app:slot_run:sampling"), so it goes on writing what the build that wrote it would have.
struct SlotRun {
  struct State {
    std::int32_t phase = 0;   // 0: settling, 1: discharging
    std::int32_t window = 0;  // back-to-back field windows written
    double phi = 0, t0 = 0, next_window = 0, next_snapshot = 0;
    std::uint64_t particles_start = 0, discharge_from = 0, fields_bytes = 0, tracers_bytes = 0;
  };
  static_assert(sizeof(State) == 2 * 4 + 4 * 8 + 4 * 8, "SlotRun::State has padding bytes");

  State state;
  analysis::SlabField& field;
  ChosenTimes& chosen;
  analysis::ResidenceTime& residence;
  analysis::Tracers& tracers;
  /// The step the discharge's 0.05 s samples count from: empty, the discharge's start.
  std::optional<std::uint64_t> sampling_from{};
  /// What load() made up for a file of an older build, for the driver to print.
  std::vector<std::string> notes{};

  /// Whether step `step` of the discharge is a sample step (every `every` steps).
  bool sample_due(std::uint64_t step, std::uint64_t every) const { return steps_since_origin(step) % every == 0; }
  /// Steps since the samples' origin (the discharge's start, or a migrated run's own).
  std::uint64_t steps_since_origin(std::uint64_t step) const { return step - sampling_from.value_or(state.discharge_from); }

  /// `series(out)` writes the VTK series into the section (the layout of
  /// parallel::DomainOutput::save: two frame counts, then the particle and the gas io::VtkSeries).
  template <class Series>
  void save(io::CheckpointWriter& w, Series&& series) const {
    auto& s = w.section("app:slot_run");
    s.put(state);
    series(s);
    field.save(s);
    residence.save(w.section("app:slot_run:residence"));
    if (!chosen.empty()) chosen.save(w.section("app:slot_run:times"));
    tracers.save(w.section("app:slot_run:tracers"));
    if (sampling_from) w.section("app:slot_run:sampling").put(*sampling_from);
  }
  /// Reads the shared sections, or migrates a file of a driver's own earlier layout (above), of
  /// a study whose time is `time` (s). `series(in)` reads the VTK series as save() wrote them.
  /// Returns, for a migrated file, its driver's own state and what remains to do once the bed is
  /// at hand (start_missing); nothing for the shared sections (each driver reads its own section).
  /// Throws ParameterError("restart") for a file with neither.
  template <class Series>
  std::optional<Migrated> load(const io::CheckpointReader& r, Series&& series, double time) {
    notes.clear();
    if (!r.has("app:slot_run")) {
      if (r.has("app:rs_slot")) return load_rs_slot_v1(r, series, time);
      if (r.has("app:rs_slot_ranks")) return load_ranks_v1(r, series, time);
      throw ParameterError("restart", "--restart " + r.path() + " (" + r.written_by() +
                                          ") holds no slot driver's sections (app:slot_run, or app:rs_slot or "
                                          "app:rs_slot_ranks of the builds before them); this build (" +
                                          io::checkpoint_reader_build() +
                                          ") restarts the checkpoints of rs_slot and rs_slot_ranks");
    }
    auto in = r.section("app:slot_run");
    in.get(state);
    series(in);
    field.load(in);
    in.finish();
    auto rt = r.section("app:slot_run:residence");
    residence.load(rt);
    rt.finish();
    if (!chosen.empty()) {
      auto ct = r.section("app:slot_run:times");
      if (std::string n = chosen.load(ct, discharge_time(time)); !n.empty()) notes.push_back(std::move(n));
      ct.finish();
    }
    auto ts = r.section("app:slot_run:tracers");
    tracers.load(ts);
    ts.finish();
    sampling_from.reset();
    if (r.has("app:slot_run:sampling")) {
      auto sm = r.section("app:slot_run:sampling");
      sampling_from = sm.read<std::uint64_t>();
      sm.finish();
    }
    return std::nullopt;
  }
  /// After a migration: the residence times and the tracers a layout lacked start from the bed
  /// `all` at `time` (on ranks, rank 0 with the gathered store).
  template <class P>
  void start_missing(const Migrated& m, const P& all, double time) {
    if (m.enter_residence) residence.enter_all(all, time);
    if (m.mark_tracers) tracers.mark(all, time);
  }

 private:
  /// Past one io::VtkSeries::save() (a count, then time, file and part per entry), copied into
  /// `out` where it is given.
  template <class In>
  static void copy_series(In& in, io::SectionOut* out) {
    const auto n = in.template read<std::uint64_t>();
    if (n > in.left()) in.fail("truncated: " + std::to_string(n) + " series entries do not fit the section");
    if (out) out->put(n);
    for (std::uint64_t k = 0; k < n; ++k) {
      double t = 0;
      std::string file;
      int part = 0;
      in.get(t, file, part);
      if (out) out->put(t, file, part);
    }
  }
  /// Seconds of discharge at study time `time` (0 while settling).
  double discharge_time(double time) const { return state.phase == 1 ? time - state.t0 : 0.0; }
  /// The sections a version-1 layout may lack, as the build of that layout did without them.
  void optional_sections(const io::CheckpointReader& r, const std::string& prefix, Migrated& m, double time) {
    if (r.has(prefix + ":residence")) {
      auto rt = r.section(prefix + ":residence");
      residence.load(rt);
      rt.finish();
    } else if (state.phase == 1) {
      m.enter_residence = true;
      notes.push_back("no residence times (a build before bec4a04): they count from its time, its bed as the "
                        "initial fill");
    }
    if (r.has(prefix + ":times")) {
      if (!chosen.empty()) {
        auto ct = r.section(prefix + ":times");
        if (std::string n = chosen.load(ct, discharge_time(time)); !n.empty()) notes.push_back(std::move(n));
        ct.finish();
      }
    } else if (!chosen.empty() && state.phase == 1) {
      // a build before --snapshot-times, or before 395adaa, which dropped the times past its
      // --discharge-time (this build keeps them for a run extended later)
      std::string skipped;
      const double td = discharge_time(time);
      for (std::size_t k = 0; k < chosen.size(); ++k)
        if (chosen.window_start(k) < td) {
          chosen.written(k);
          skipped += (skipped.empty() ? "" : ", ") + io::format_number(chosen.time(k), 6) + " s";
        }
      notes.push_back("no --snapshot-times windows (a build before 93d84e6, or one that dropped the times past its "
                        "--discharge-time): those open at its time (" +
                        io::format_number(td, 6) + " s of discharge) cannot be made and are skipped" +
                        (skipped.empty() ? std::string(" (none)") : ": " + skipped));
    }
    if (r.has(prefix + ":tracers")) {
      auto ts = r.section(prefix + ":tracers");
      tracers.load(ts);
      state.tracers_bytes = ts.read<std::uint64_t>();  // tracers.csv's length came last
      ts.finish();
    } else if (state.phase == 1) {
      m.mark_tracers = true;
      notes.push_back("no tracers (a build before 03a452a): its bed is marked at its time, tracers.csv begins "
                        "there");
    }
  }
  /// rs_slot's layouts of format version 1 (c4cf8e3 to 80b1131).
  template <class Series>
  Migrated load_rs_slot_v1(const io::CheckpointReader& r, Series& series, double time) {
    Migrated m;
    m.driver = "rs_slot";
    auto in = r.section("app:rs_slot");
    std::int32_t phase = 0, frame = 0, window = 0;
    std::uint32_t padding = 0;  // the old run state was one struct, with 4 padding bytes here
    State st;
    RsSlotOwn own;
    double next_snapshot = 0, next_window = 0;
    std::uint64_t particles_start = 0, discharge_from = 0, fields_bytes = 0;
    in.get(phase, frame, window, padding, own.rest, own.top, st.phi, st.t0, next_snapshot, next_window,
           particles_start, discharge_from, own.history_bytes, fields_bytes);
    if (phase != 0 && phase != 1) in.fail("phase " + std::to_string(phase) + " (0 or 1) in " + r.written_by());
    st.phase = phase;
    st.window = window;
    st.next_window = next_window;
    st.next_snapshot = next_snapshot;
    st.particles_start = particles_start;
    st.discharge_from = discharge_from;
    st.fields_bytes = fields_bytes;
    in.get(m.bands);
    // the two VTK series, the gas one written even without gas, into the shared layout
    io::SectionOut vtk;
    vtk.put(static_cast<std::uint64_t>(frame), static_cast<std::uint64_t>(frame));
    copy_series(in, &vtk);
    copy_series(in, r.composition().find("; no gas") == std::string::npos ? &vtk : nullptr);
    field.load(in);
    in.finish();
    io::SectionIn vin(r.path(), "app:rs_slot (its VTK series)", vtk.bytes().data(), vtk.bytes().size());
    series(vin);
    vin.finish();
    state = st;
    m.rs_slot = own;
    optional_sections(r, "app:rs_slot", m, time);
    sampling_from = 0;  // rs_slot's samples counted from step 0 then
    notes.push_back("samples every 0.05 s counted from step 0, as the build that wrote it did");
    return m;
  }
  /// rs_slot_ranks' layouts of format version 1 (bd29d5b to 80b1131).
  template <class Series>
  Migrated load_ranks_v1(const io::CheckpointReader& r, Series& series, double time) {
    Migrated m;
    m.driver = "rs_slot_ranks";
    auto in = r.section("app:rs_slot_ranks");
    std::int32_t phase = 0, window = 0;
    State st;
    std::uint64_t fields_bytes = 0;
    in.get(phase, window, st.phi, st.t0, st.next_window, st.next_snapshot, m.ranks.samples, st.particles_start,
           st.discharge_from, m.ranks.totals_bytes, fields_bytes);
    if (phase != 0 && phase != 1) in.fail("phase " + std::to_string(phase) + " (0 or 1) in " + r.written_by());
    st.phase = phase;
    st.window = window;
    st.fields_bytes = fields_bytes;
    series(in);  // parallel::DomainOutput's layout, as the shared sections keep it
    field.load(in);
    in.finish();
    state = st;
    optional_sections(r, "app:rs_slot_ranks", m, time);
    sampling_from.reset();  // rs_slot_ranks counted from the discharge's start then too
    return m;
  }
};

/// The residence times at the end of a run: residence.csv (every stay that ended in the screws)
/// and residence_times.png (a histogram per cohort); returns the summary line. `turnover`: the
/// bed's mass over the set rate, a plug flow's residence time, s.
inline std::string write_residence(const std::string& out, const analysis::ResidenceTime& residence,
                                   double turnover) {
  {
    io::CsvWriter csv(out + "residence.csv", {"id", "entered_s", "left_s", "residence_s", "initial_fill"});
    for (const auto& r : residence.records()) csv.row(r.id, r.entered, r.left, r.time(), r.initial ? 1 : 0);
  }
  if (residence.completed() > 0) {
    const double hi = std::max(residence.stats().max, 1e-3);
    io::LinePlot plot(760, 460);
    plot.title("residence times (plug flow " + io::format_number(turnover, 3) + " s)")
        .x_label("time in the bed (s)")
        .y_label("spheres per bin");
    std::size_t tallest = 1;
    const std::pair<analysis::Cohort, const char*> cohorts[] = {
        {analysis::Cohort::charged, "charged during the run"},
        {analysis::Cohort::initial, "settled bed, timed from the start"}};
    for (const auto& [cohort, name] : cohorts) {
      const analysis::Histogram h = residence.histogram(30, cohort, 0.0, hi);
      if (h.total() == 0) continue;
      std::vector<double> x, y;
      for (std::size_t k = 0; k < h.bins(); ++k) {
        x.push_back(h.centre(k));
        y.push_back(static_cast<double>(h.counts[k]));
        tallest = std::max(tallest, h.counts[k]);
      }
      plot.add(name, x, y, io::Style::line_and_markers);
    }
    plot.y_range(0, 1.3 * static_cast<double>(tallest));  // from zero, and room for the legend
    plot.write(out + "residence_times.png");
  }
  const auto line = [](const analysis::ResidenceTime::Stats& s) {
    return std::to_string(s.count) + (s.count ? ", mean " + io::format_number(s.mean, 4) + " s, 10/50/90 % " +
                                                    io::format_number(s.p10, 4) + " / " + io::format_number(s.p50, 4) +
                                                    " / " + io::format_number(s.p90, 4) + " s"
                                              : std::string());
  };
  return "residence (residence.csv): charged during the discharge and discharged again " +
         line(residence.stats(analysis::Cohort::charged)) + "; the settled bed's spheres discharged " +
         line(residence.stats(analysis::Cohort::initial)) + " (timed from the discharge's start); " +
         std::to_string(residence.in_bed()) + " still in the bed; plug flow " + io::format_number(turnover, 4) +
         " s (bed mass / rate)";
}

/// The regions of the settled bed whose own spheres tracers.csv follows, by start position: the
/// whole charge ("all", the screw troughs too), and the lowest 5 d of the floor between the two
/// openings (where the thesis's deadman sits) and above each screw (its quasi-stagnant zones).
struct TracerRegions {
  std::vector<std::pair<std::string, analysis::Region>> regions;
  TracerRegions(const scenes::SlotGeometry& g, double diameter) {
    const auto tips = g.tips();
    const double h = 5 * diameter, half = 0.5 * g.opening_width, lo = -g.trough_depth - 1, big = 1e9;
    regions = {{"all", {{-big, lo, -big}, {big, big, big}}},
               {"floor_between_tips", {{tips[0] + half, 0, -big}, {tips[1] - half, h, big}}},
               {"floor_above_left_screw", {{-big, 0, -big}, {tips[0] - half, h, big}}},
               {"floor_above_right_screw", {{tips[1] + half, 0, -big}, {big, h, big}}}};
  }
  static std::vector<std::string> header() {
    return {"time_s", "discharge_s", "region", "marked", "left", "still", "still_share", "left_share",
            "displacement_p50_m", "displacement_p90_m"};
  }
  /// One row per region into `csv` (tracers.csv); `still`: the distance that counts as still, m.
  void rows(io::CsvWriter& csv, const analysis::Tracers& tr, double t, double still) const {
    for (const auto& [name, r] : regions) {
      const auto s = tr.summary(still, &r);
      csv.row(t, t - tr.mark_time(), name, s.marked, s.left, s.still, s.still_share(), s.left_share(), s.p50, s.p90);
    }
  }
};

/// The settled bed's own spheres at the end of a run, by start cell (the fields' grid over the
/// slot): tracer_map.csv, tracers_still.png (the share within `still` m of its start: 1 where the
/// bed is dead) and tracers_left.png (the share discharged); returns the summary line.
inline std::string write_tracers(const std::string& out, const analysis::Tracers& tr, const TracerRegions& regions,
                                 const scenes::SlotGeometry& g, int nx, int ny, double still) {
  const auto cells = tr.map(nx, ny, {0, 0, 0}, {g.width, g.height, 0}, still);
  std::vector<double> still_share(cells.size()), left_share(cells.size());
  {
    io::CsvWriter csv(out + "tracer_map.csv", {"i", "j", "x_lo_m", "x_hi_m", "y_lo_m", "y_hi_m", "marked", "left",
                                               "still", "still_share", "left_share", "displacement_p50_m"});
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const auto& s = cells[c].summary;
      const double nan = std::nan("");
      still_share[c] = s.marked ? s.still_share() : nan;
      left_share[c] = s.marked ? s.left_share() : nan;
      csv.row(c % std::size_t(nx), c / std::size_t(nx), cells[c].x_lo, cells[c].x_hi, cells[c].y_lo, cells[c].y_hi,
              s.marked, s.left, s.still, still_share[c], left_share[c], s.p50);
    }
  }
  const double after = tr.update_time() - tr.mark_time();
  const io::FieldGrid fg{nx, ny, 0, g.width, 0, g.height};
  io::FieldMapStyle st;
  st.vmin = 0;
  st.vmax = 1;
  st.title = "settled bed's spheres within " + io::format_number(still * 1e3, 3) + " mm of their start, after " +
             io::format_number(after, 4) + " s";
  st.label = "share, by start cell";
  io::write_field_map(out + "tracers_still.png", fg, still_share, st);
  st.title = "settled bed's spheres discharged, after " + io::format_number(after, 4) + " s";
  io::write_field_map(out + "tracers_left.png", fg, left_share, st);
  std::string line = "tracers (tracers.csv, tracer_map.csv): of the settled bed's spheres after " +
                     io::format_number(after, 4) + " s";
  for (const auto& [name, r] : regions.regions) {
    const auto s = tr.summary(still, &r);
    line += "; " + name + " " + std::to_string(s.marked) + ": " + io::format_number(100 * s.left_share(), 3) +
            " % left, " + io::format_number(100 * s.still_share(), 3) + " % still";
  }
  return line + " (still: within " + io::format_number(still * 1e3, 3) + " mm of the start in x-y)";
}

/// The slot study's settings the options give (the inlets closed: opened after settling).
inline scenes::SlotStudySettings study_settings(const Options& o) {
  scenes::SlotStudySettings ss;
  ss.legacy_contact_kinematics = o.legacy_kinematics;
  scenes::SlotGeometry& g = ss.geometry;
  g.width = o.width;
  g.height = o.height;
  g.depth = 4 * o.diameter;
  g.taper = o.taper;
  g.screw_length = o.screw;
  g.opening_width = o.opening;
  g.headroom = 1.1 * o.height + 1.0;  // the loose poured cloud is about twice the bed's height
  g.wall_material = 1;
  ss.species = {{o.particles, o.diameter, 0}};
  ss.dt = o.dt;
  ss.settle_time = o.settle_time;
  ss.discharge_rate = o.rate;
  ss.along_screw = o.along_screw;
  ss.seed = o.seed;
  ss.threads = o.threads;
  // the gas mesh keeps the thesis's 0.15 m cells (20 x 44 over 3.0 m x 6.6 m)
  ss.mesh_cells_x = std::max(1, static_cast<int>(std::lround(o.width / 0.15)));
  ss.mesh_cells_y = std::max(1, static_cast<int>(std::lround(o.height / 0.15)));
  ss.inlets.height = o.inlet_height;
  ss.inlets.width = o.inlet_width;
  ss.inlets.velocity = o.inlet_velocity;
  ss.inlets.temperature = o.gas_temperature;  // chapter 4 has no heat: the gas is at the bed's
  ss.inlets.start_time = 1e300;                // opened after settling (below)
  ss.gas.ideal_gas = false;
  ss.gas.density = o.gas_density;
  ss.gas.viscosity = o.gas_viscosity;
  ss.gas.temperature = o.gas_temperature;
  ss.coupling_interval = o.coupling_interval;
  return ss;
}

/// study.pour(), the spheres named by --particles when they do not fit the slot's domain (found
/// only as they are poured: the poured cloud's height is random).
template <class Study>
void pour(Study& study, const Options& o) {
  try {
    study.pour();
  } catch (const ParameterError& e) {
    if (e.parameter() != "particle count") throw;
    throw ParameterError("particles", "--particles " + std::to_string(o.particles) + " of " +
                                          ::examples::num(o.diameter) + " m are too many for this slot (the room "
                                          "to pour them in above it is 1.1 x --height + 1 m): " + e.what());
  }
}

/// The burden (Table 4.1, then the options) and the wall.
inline MaterialTable materials(const Options& o) {
  MaterialTable mats;
  Material burden_mat = scenes::thesis_burden_material();  // Table 4.1, then the options
  burden_mat.density = o.density;
  burden_mat.youngs_modulus = o.youngs;
  burden_mat.poisson_ratio = o.poisson;
  burden_mat.friction = o.friction;
  burden_mat.rolling_friction = o.rolling;
  burden_mat.restitution = o.restitution;
  mats.add(burden_mat);
  Material wall = burden_mat;
  wall.name = "wall";
  wall.friction = o.wall_friction;
  mats.add(wall);
  mats.set_pair(0, 1, PairOverride{o.wall_friction, {}, {}, {}});
  return mats;
}

/// The scene's options on the command line (every physical parameter; `--help` lists them, each
/// number with its allowed range: option_checks.hpp).
inline void add_options(CLI::App& app, Options& o) {
  using ::examples::allowed, ::examples::positive, ::examples::non_negative, ::examples::at_least;
  app.add_option("--preset", o.preset,
                 "quick (default: a half-size slot, minutes), thesis (25,000 spheres, 368 s) or tiny (CI: 300 spheres, seconds)");
  app.add_option("--gas", o.gas, "on (Di Felice drag, the 0.15 m gas mesh) or off (solids only)")->capture_default_str();
  app.add_option("--particles", o.given.particles, "number of spheres (default from the preset)")
      ->check(at_least<std::size_t>(1));
  app.add_option("--diameter", o.diameter, "sphere diameter, m (the slab's depth is 4 d; the openings' default 4 d)")
      ->check(positive("m"))->capture_default_str();
  app.add_option("--density", o.density, "particle density, kg/m^3")->check(positive("kg/m^3"))->capture_default_str();
  app.add_option("--youngs-modulus", o.youngs, "Young's modulus, Pa")->check(positive("Pa"))->capture_default_str();
  app.add_option("--poisson", o.poisson, "Poisson ratio")->check(allowed(Range::open(-1, 0.5)))->capture_default_str();
  app.add_option("--friction", o.friction, "particle-particle sliding friction")->check(non_negative())->capture_default_str();
  app.add_option("--wall-friction", o.wall_friction, "particle-wall sliding friction")->check(non_negative())->capture_default_str();
  app.add_option("--rolling-friction", o.rolling, "rolling friction mu_r, m (a lever arm; not in the thesis)")
      ->check(non_negative("m"))->capture_default_str();
  app.add_option("--rolling-law", o.rolling_law,
                 "constant (the thesis's torque mu_r |f_n| against the relative spin: it brakes, and a sphere under a "
                 "steady load below it creeps at w = T dt / I) or epsd (a rolling spring with that limit and a dashpot, "
                 "Ai et al. 2011: a heap holds at rest)")->capture_default_str();
  app.add_option("--restitution", o.restitution, "coefficient of restitution")
      ->check(allowed(Range::left_open(0, 1)))->capture_default_str();
  app.add_option("--dt", o.dt, "time step, s (its stability is checked as the spheres are poured)")
      ->check(positive("s"))->capture_default_str();
  app.add_option("--width", o.given.width,
                 "slot width, m (default from the preset; with the screws 0.3 x width, at least 2.5 openings wide)")
      ->check(positive("m"));
  app.add_option("--height", o.given.height, "slot height, m (default from the preset; with the gas on, up to the inlets' tops at least)")
      ->check(positive("m"));
  app.add_option("--taper", o.taper, "inward lean of each side wall at the top, m, at most 0.45 x width")
      ->check(non_negative("m"))->capture_default_str();
  app.add_option("--screw-length", o.given.screw,
                 "how far each screw reaches in from its wall, m (default 0.3 x width): between half an opening and "
                 "half the width less half an opening")
      ->check(positive("m"));
  app.add_option("--opening", o.given.opening,
                 "width of the opening at each screw tip, m (default 4 d): less than twice the screw length and than "
                 "the width less two screw lengths")
      ->check(positive("m"));
  app.add_option("--rate", o.given.rate, "discharge mass rate of both screws together, kg/s (default 36.14 x width / 3 m)")
      ->check(positive("kg/s"));
  app.add_option("--along-screw", o.along_screw, "share of the discharge rate taken from the spheres resting on the floor over each screw (between its wall and its opening, at random), the rest through the opening at its tip: the removal profile along the screw (0: all at the tips, as the thesis describes)")
      ->check(allowed(Range::closed(0, 1)))->capture_default_str();
  app.add_option("--inlet-velocity", o.inlet_velocity, "gas inlet superficial velocity, m/s (thesis: 2, 4, 6)")
      ->check(non_negative("m/s"))->capture_default_str();
  app.add_option("--inlet-height", o.inlet_height,
                 "centre of each side-wall inlet above the floor, m (the inlet within the wall: from half the inlet "
                 "width to the height less that)")->check(positive("m"))->capture_default_str();
  app.add_option("--inlet-width", o.inlet_width, "vertical extent of each inlet, m")->check(positive("m"))->capture_default_str();
  app.add_option("--gas-density", o.gas_density, "gas density, kg/m^3 (constant)")->check(positive("kg/m^3"))->capture_default_str();
  app.add_option("--gas-viscosity", o.gas_viscosity, "gas viscosity, Pa s")->check(positive("Pa s"))->capture_default_str();
  app.add_option("--coupling-interval", o.coupling_interval, "DEM steps per gas step")
      ->check(allowed<int>(Range::closed(1, 1e9)))->capture_default_str();
  ::examples::add_error_budget_option(app, o.budget, "the descent profile and the gas pressure drop");
  app.add_option("--settle-time", o.given.settle_time, "longest settling time before discharge, s (default 3; tiny 0.6)")
      ->check(non_negative("s"));
  app.add_option("--discharge-time", o.given.discharge_time, "simulated discharge time, s (default from the preset)")
      ->check(positive("s"));
  app.add_option("--snapshot-every", o.given.snapshot_every, "simulated seconds between snapshots (default from the preset)")
      ->check(positive("s"));
  app.add_option("--average-window", o.given.average_window, "simulated seconds per averaged solid field (default from the preset)")
      ->check(positive("s"));
  app.add_option("--snapshot-times", o.snapshot_times,
                 "seconds of discharge at which to write a snapshot and the fields averaged over the --average-window "
                 "before it, as *_at_<T>s files, comma-separated (default: thesis 55,368; quick none); a time past the "
                 "--discharge-time is not written unless a restart extends the run to it")
      ->delimiter(',')->check(positive("s"));
  app.add_option("--bands", o.bands, "colour bands by initial height")->check(at_least<int>(1))->capture_default_str();
  app.add_option("--threads", o.threads, "OpenMP threads (0: all)")->check(allowed<int>(Range::closed(0, 4096)))->capture_default_str();
  app.add_option("--seed", o.seed, "random seed of the pour and the charging")
      ->check(at_least<std::uint64_t>(0))->capture_default_str();
  app.add_option("--out", o.out, "output folder")->capture_default_str();
  app.add_option("--progress-seconds", o.progress_seconds, "wall seconds between progress lines (0: none)")
      ->check(non_negative("s"))->capture_default_str();
  app.add_flag("--check-options", o.check_options,
               "check the options (each its own range, then those that depend on others), print the settings a run "
               "would use, and exit without running: 0 if they are fine");
  app.add_flag("--legacy-kinematics", o.legacy_kinematics,
               "the contact kinematics of builds before 2026-12-25 (lever arms R - d/2, normal damping at the "
               "half-step velocity, no onset factor): to restart their checkpoints and reproduce their runs");
}

/// --check-options: the resolved settings, each by its option (examples::print_settings).
/// `extra`: a driver's own options (rs_slot_ranks: --balance-every).
inline void print_settings(std::ostream& out, const CLI::App& app, const Options& o, const std::string& program,
                           const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  using ::examples::num;
  std::vector<std::pair<std::string, std::string>> values = {{"--preset", o.preset}, {"--gas", o.gas}, {"--rolling-law", o.rolling_law},
       {"--particles", std::to_string(o.particles)}, {"--diameter", num(o.diameter)}, {"--density", num(o.density)},
       {"--youngs-modulus", num(o.youngs)}, {"--poisson", num(o.poisson)}, {"--friction", num(o.friction)},
       {"--wall-friction", num(o.wall_friction)}, {"--rolling-friction", num(o.rolling)},
       {"--restitution", num(o.restitution)}, {"--dt", num(o.dt)}, {"--width", num(o.width)},
       {"--height", num(o.height)}, {"--taper", num(o.taper)}, {"--screw-length", num(o.screw)},
       {"--opening", num(o.opening)}, {"--rate", num(o.rate)}, {"--along-screw", num(o.along_screw)},
       {"--inlet-velocity", num(o.inlet_velocity)}, {"--inlet-height", num(o.inlet_height)},
       {"--inlet-width", num(o.inlet_width)}, {"--gas-density", num(o.gas_density)},
       {"--gas-viscosity", num(o.gas_viscosity)}, {"--coupling-interval", std::to_string(o.coupling_interval)}, {"--error-target", num(o.budget.target)},
       {"--settle-time", num(o.settle_time)}, {"--discharge-time", num(o.discharge_time)},
       {"--snapshot-every", num(o.snapshot_every)}, {"--average-window", num(o.average_window)},
       {"--snapshot-times", ::examples::nums(o.snapshot_times)}, {"--bands", std::to_string(o.bands)},
       {"--threads", std::to_string(o.threads)}, {"--seed", std::to_string(o.seed)}, {"--out", o.out},
       {"--progress-seconds", num(o.progress_seconds)}, {"--checkpoint-wall", num(o.checkpoints.wall)},
       {"--checkpoint", o.checkpoints.file(o.out)}};
  values.insert(values.end(), extra.begin(), extra.end());
  ::examples::add_checkpoint_settings(values, o.checkpoints);
  ::examples::print_settings(out, app, ::examples::checked_before_pour(program), values, o.budget.chosen());
  if (o.budget.choice) out << o.budget.choice->str();
}

}  // namespace rs_slot_setup
