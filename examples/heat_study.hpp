// SPDX-License-Identifier: MIT
// heat_study.hpp: what the two heat-transfer examples of the thesis (chapter 5, discharge_rate;
// chapter 6, burden_distribution) share on top of the library's scene builder
// (scenes::SlotStudy): the model, the command-line options and presets, one case (a copy of the
// settled bed discharging at one rate with the hot gas on), its time series, snapshots, porosity
// map, energy balance and the heat exchange rates by mechanism, and the figures. SI units (m, s,
// kg, K, W, J); temperatures are printed and plotted in degrees Celsius as well. Checkpoints
// (class Checkpoints below): every --checkpoint-every or --checkpoint-wall and on SIGINT or SIGTERM;
// --restart goes on from one, with the same outputs as an uninterrupted run (run times aside).
#pragma once
#include <CLI/CLI.hpp>

#include <burden/analysis/approach.hpp>
#include <burden/analysis/fields.hpp>
#include <burden/analysis/sticking.hpp>
#include <burden/analysis/thermal_history.hpp>
#include <burden/analysis/zones.hpp>
#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>
#include <burden/io/csv.hpp>
#include <burden/io/progress.hpp>
#include <burden/io/vtk.hpp>
#include <burden/io/vtk_gas.hpp>
#include <burden/report/accuracy.hpp>
#include <burden/report/field_map.hpp>
#include <burden/report/plot.hpp>
#include <burden/report/snapshot.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include "checkpoint_options.hpp"
#include "error_budget_options.hpp"
#include "slot_checks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace heat_study {

using namespace burden;

/// The thesis's chapter-5/6 model: Hertz-Mindlin contacts, Di Felice drag on the 2-D slab mesh,
/// convection (the thesis's Nusselt law), static, collisional and particle-fluid-particle
/// conduction, and radiation.
struct HotSlot {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis, heat::StaticConduction, heat::CollisionalConduction,
                              heat::ParticleFluidParticle, heat::Radiation>;
};
using Study = scenes::SlotStudy<HotSlot, scenes::UniformMix>;
using CentralStudy = scenes::SlotStudy<HotSlot, scenes::CentralBand>;

inline constexpr double kelvin = 273.15;

/// Every parameter of a run. Those that default from the preset (or from other options) are in
/// `given` as the user gave them, and resolved by apply_preset into the fields below it.
struct Options {
  std::string preset = "quick";  ///< quick | thesis | tiny
  std::string thermal = "thesis";///< thesis (Table 5.1's c_p) | realistic
  std::string gas_law = "constant";  ///< constant (Table 5.1's 1.2 kg/m^3) | ideal (1.2 at the start temperature)
  // burden: ore and coal (Table 5.1 / 6.1), mechanics as chapter 4 (Table 4.1)
  double ore_diameter = 0.06, ore_density = 4300;
  double coal_diameter = 0.04, coal_density = 2500;
  double emissivity = 0.8;
  double youngs = 1e7, poisson = 0.3, friction = 0.3, restitution = 0.8, rolling = 1e-3, wall_friction = 0.3;
  double dt = 7.5e-5;
  // the slot
  double taper = 0;
  double along_screw = 0;  ///< share of the rate taken along the screws
  std::vector<double> rates;  ///< kg/s, both screws together; empty: from the preset (CLI11 takes no empty list)
  std::vector<double> thesis_rates;  ///< the thesis's rates the preset scaled (empty for --rates)
  // heat and gas (Table 5.1)
  double start_temperature = 298.15, inlet_temperature = 1273.15;
  double inlet_velocity = 10.2, inlet_width = 0.3;
  double gas_density = 1.2, gas_viscosity = 1.8e-5, gas_conductivity = 0.0262, gas_heat_capacity = 1000;
  double gas_prandtl = 0.712;
  int coupling_interval = 50, heat_interval = 50;
  examples::ErrorBudgetOption budget;  ///< --error-target: dt and the intervals chosen unless given
  int gas_iterations = 300;
  // --method recurrence (issue 22): the full model to the end of a recording, its heat replayed after
  std::string method = "full";   ///< full | recurrence
  // the defaults from the error study in the small slot (docs/accuracy.md, "Recurrence")
  double record_start = 20;      ///< s of hot gas before the recording starts (the flow settles first)
  double record_length = 40;     ///< s recorded
  double frame = 2;              ///< s per frame
  int refine = 2;                ///< solid cells per gas cell and axis
  int replay_substeps = 1;
  std::string replay_order = "loop";  ///< loop | recurrence
  int threads = 0;
  std::uint64_t seed = 1;
  std::string out;
  double progress_seconds = 5;
  bool check_options = false;   ///< --check-options: check and print the settings, do not run
  bool legacy_kinematics = false;  ///< --legacy-kinematics (Settings::legacy_contact_kinematics)
  std::set<std::string> named;  ///< the options on the command line: a refusal names one of them
  examples::CheckpointOptions checkpoints;
  examples::OptionValues run_options;  ///< as parsed: what a checkpoint records, a restart compares

  /// The options that default from the preset (or from other options), as the user gave them:
  /// empty unless given, so that no value of theirs reads as "from the preset".
  struct Given {
    std::optional<std::size_t> ore, coal;
    std::optional<double> ore_conductivity, ore_heat_capacity, coal_conductivity, coal_heat_capacity;
    std::optional<double> width, height, screw, opening, headroom, trough, band_width;
    std::optional<double> inlet_height;
    std::optional<double> settle_time, gas_start, end_time, sample_every, snapshot_every, average_window;
    std::optional<double> gas_tolerance;
  } given;
  // what apply_preset resolves them to
  std::size_t ore = 0, coal = 0;
  double ore_conductivity = 0, ore_heat_capacity = 0, coal_conductivity = 0, coal_heat_capacity = 0;
  double width = 0, height = 0, screw = 0, opening = 0, headroom = 0, trough = 0;
  double band_width = 0;  ///< m, the central band (coal in chapter 6; the "centre" region of the curves)
  double inlet_height = 0;
  // time line: the thesis's clock, 0 at the pour
  double settle_time = 0, gas_start = 0, end_time = 0;
  double sample_every = 0, snapshot_every = 0, average_window = 0;
  double gas_tolerance = 0;  ///< the gas solve's mass residual (fluid::GasSolverSettings)
  /// K: each discharged particle's time above these (discharged_particles.csv); 100, 300, 500 C
  std::vector<double> above{373.15, 573.15, 773.15};
  double history_every = 0.05;  ///< s between observations of the particles' thermal histories
};

/// --rates (`rates_default`: what the driver runs without it) and --band-width, as discharge_rate
/// and sticking take them.
inline void add_rate_options(CLI::App& app, Options& o, const std::string& rates_default) {
  app.add_option("--rates", o.rates,
                 "discharge rates of both screws together, kg/s, comma-separated (default: " + rates_default + ")")
      ->delimiter(',')->check(examples::positive("kg/s"));
  app.add_option("--band-width", o.given.band_width,
                 "central region of the centre/outer curves, m (default: the coal's share of the burden volume x "
                 "width), less than the width")
      ->check(examples::positive("m"));
}

/// The options every heat example shares, each number with its allowed range (option_checks.hpp);
/// the caller adds its own (--rates, --band-width) and the rates' help.
inline void add_options(CLI::App& app, Options& o) {
  using examples::allowed, examples::positive, examples::non_negative, examples::at_least;
  app.add_option("--preset", o.preset, "quick (default: a reduced slot, minutes), thesis (the full study), tiny (CI: seconds)")
      ->capture_default_str();
  app.add_option("--thermal", o.thermal,
                 "thesis (Table 5.1: ore c_p 6, coal 8.5 J/(kg K); k 80, 1.70 W/(m K)) or realistic (ore c_p 800, "
                 "coal 1250; k 2.5, 0.3: scenes::realistic_ore/coal)")
      ->capture_default_str();
  app.add_option("--gas-law", o.gas_law,
                 "constant (Table 5.1's density) or ideal (density from pressure and temperature, --gas-density at the "
                 "start temperature)")
      ->capture_default_str();
  app.add_option("--ore", o.given.ore, "number of ore spheres (default from the preset; 0 with some coal)")
      ->check(at_least<std::size_t>(0));
  app.add_option("--coal", o.given.coal, "number of coal spheres (default from the preset; 0 with some ore and a --band-width)")
      ->check(at_least<std::size_t>(0));
  app.add_option("--ore-diameter", o.ore_diameter, "m (the slab's depth is 4 of them; the openings' default 4 too)")
      ->check(positive("m"))->capture_default_str();
  app.add_option("--ore-density", o.ore_density, "kg/m^3")->check(positive("kg/m^3"))->capture_default_str();
  app.add_option("--ore-conductivity", o.given.ore_conductivity, "W/(m K) (default from --thermal)")
      ->check(positive("W/(m K)"));
  app.add_option("--ore-heat-capacity", o.given.ore_heat_capacity, "J/(kg K) (default from --thermal)")
      ->check(positive("J/(kg K)"));
  app.add_option("--coal-diameter", o.coal_diameter, "m")->check(positive("m"))->capture_default_str();
  app.add_option("--coal-density", o.coal_density, "kg/m^3")->check(positive("kg/m^3"))->capture_default_str();
  app.add_option("--coal-conductivity", o.given.coal_conductivity, "W/(m K) (default from --thermal)")
      ->check(positive("W/(m K)"));
  app.add_option("--coal-heat-capacity", o.given.coal_heat_capacity, "J/(kg K) (default from --thermal)")
      ->check(positive("J/(kg K)"));
  app.add_option("--emissivity", o.emissivity, "particle emissivity (both kinds)")
      ->check(allowed(Range::closed(0, 1)))->capture_default_str();
  app.add_option("--youngs-modulus", o.youngs, "Pa (both kinds and the walls)")->check(positive("Pa"))->capture_default_str();
  app.add_option("--poisson", o.poisson, "Poisson ratio")->check(allowed(Range::open(-1, 0.5)))->capture_default_str();
  app.add_option("--friction", o.friction, "particle-particle sliding friction")->check(non_negative())->capture_default_str();
  app.add_option("--wall-friction", o.wall_friction, "particle-wall sliding friction")->check(non_negative())->capture_default_str();
  app.add_option("--rolling-friction", o.rolling, "rolling friction mu_r, m (a lever arm; not in the thesis)")
      ->check(non_negative("m"))->capture_default_str();
  app.add_option("--restitution", o.restitution, "coefficient of restitution")
      ->check(allowed(Range::left_open(0, 1)))->capture_default_str();
  app.add_option("--dt", o.dt, "time step, s (its stability is checked as the spheres are poured)")
      ->check(positive("s"))->capture_default_str();
  app.add_option("--width", o.given.width,
                 "slot width, m (default from the preset; with the screws 0.3 x width, at least 2.5 openings wide)")
      ->check(positive("m"));
  app.add_option("--height", o.given.height,
                 "slot height (top of the gas mesh), m (default from the preset; up to the inlets' tops at least)")
      ->check(positive("m"));
  app.add_option("--taper", o.taper, "inward lean of each side wall at the top, m, at most 0.45 x width")
      ->check(non_negative("m"))->capture_default_str();
  app.add_option("--screw-length", o.given.screw,
                 "how far each screw reaches in from its wall, m (default 0.3 x width): between half an opening and "
                 "half the width less half an opening")
      ->check(positive("m"));
  app.add_option("--opening", o.given.opening,
                 "width of the opening at each screw tip, m (default 4 ore diameters): less than twice the screw "
                 "length and than the width less two screw lengths")
      ->check(positive("m"));
  app.add_option("--along-screw", o.along_screw, "share of the discharge rate taken from the spheres resting on the floor over each screw (between its wall and its opening, at random), the rest through the opening at its tip: the removal profile along the screw (0: all at the tips, as the thesis describes)")
      ->check(allowed(Range::closed(0, 1)))->capture_default_str();
  app.add_option("--trough-depth", o.given.trough, "depth of the screw troughs below the floor, m (default 0.4; tiny 0.12)")
      ->check(positive("m"));
  app.add_option("--headroom", o.given.headroom, "domain above the slot for the pour and the charging, m (default: from the bed)")
      ->check(non_negative("m"));
  app.add_option("--start-temperature", o.start_temperature, "burden and gas at the start, and charged burden, K")
      ->check(allowed(Range::temperature(), "K"))->capture_default_str();
  app.add_option("--inlet-temperature", o.inlet_temperature, "hot gas at the two side-wall inlets, K")
      ->check(allowed(Range::temperature(), "K"))->capture_default_str();
  app.add_option("--inlet-velocity", o.inlet_velocity, "superficial gas velocity into the slot, m/s")
      ->check(non_negative("m/s"))->capture_default_str();
  app.add_option("--inlet-height", o.given.inlet_height,
                 "centre of each side-wall inlet above the floor, m (default 0.6; tiny 0.15): the inlet within the "
                 "wall, from half the inlet width to the height less that")
      ->check(positive("m"));
  app.add_option("--inlet-width", o.inlet_width, "vertical extent of each inlet, m")->check(positive("m"))->capture_default_str();
  app.add_option("--gas-density", o.gas_density, "kg/m^3 (constant, or the ideal gas's at the start temperature)")
      ->check(positive("kg/m^3"))->capture_default_str();
  app.add_option("--gas-viscosity", o.gas_viscosity, "Pa s")->check(positive("Pa s"))->capture_default_str();
  app.add_option("--gas-conductivity", o.gas_conductivity, "W/(m K)")->check(positive("W/(m K)"))->capture_default_str();
  app.add_option("--gas-heat-capacity", o.gas_heat_capacity, "J/(kg K)")->check(positive("J/(kg K)"))->capture_default_str();
  app.add_option("--gas-prandtl", o.gas_prandtl, "Prandtl number of the Nusselt law (the thesis fixes 0.712)")
      ->check(positive())->capture_default_str();
  app.add_option("--settle-time", o.given.settle_time, "longest settling after the pour, s (default from the preset)")
      ->check(non_negative("s"));
  app.add_option("--gas-start", o.given.gas_start,
                 "simulated time the hot gas is switched on, s (thesis 120; before the bed settled: right after)")
      ->check(non_negative("s"));
  app.add_option("--end-time", o.given.end_time, "simulated time each case ends, s (0 at the pour; default from the preset)")
      ->check(positive("s"));
  app.add_option("--sample-every", o.given.sample_every, "simulated seconds between samples of the curves")
      ->check(positive("s"));
  app.add_option("--snapshot-every", o.given.snapshot_every, "simulated seconds between snapshots (PNG, VTK)")
      ->check(positive("s"));
  app.add_option("--above", o.above,
                 "temperatures, K, ascending: each discharged particle's time above each goes to "
                 "discharged_particles.csv, with its highest temperature and residence time")
      ->check(positive("K"))->delimiter(',')->capture_default_str();
  app.add_option("--history-every", o.history_every,
                 "simulated seconds between observations of the particles' thermal histories (the time "
                 "above a temperature is exact to one of them per crossing)")
      ->check(positive("s"))->capture_default_str();
  app.add_option("--average-window", o.given.average_window, "simulated seconds at the end over which the porosity is averaged")
      ->check(positive("s"));
  app.add_option("--coupling-interval", o.coupling_interval, "DEM steps per gas step")
      ->check(allowed<int>(Range::closed(1, 1e9)))->capture_default_str();
  app.add_option("--heat-interval", o.heat_interval, "DEM steps per thermal update (must divide the coupling interval)")
      ->check(allowed<int>(Range::closed(1, 1e9)))->capture_default_str();
  examples::add_error_budget_option(app, o.budget, "the mean bed temperature's curve");
  app.add_option("--gas-tolerance", o.given.gas_tolerance,
                 "mass residual at which a gas solve has converged (default 1e-9; the ideal gas 1e-7: at rest its "
                 "solve stalls near 1.5e-8)")
      ->check(positive());
  app.add_option("--gas-iterations", o.gas_iterations, "most SIMPLEC iterations per gas step")
      ->check(allowed<int>(Range::closed(1, 1e6)))->capture_default_str();
  app.add_option("--method", o.method,
                 "full (CFD-DEM to --end-time) or recurrence: CFD-DEM until a recording of the flow ends "
                 "(--record-start, --record-length), then the heat carried on the recorded flow to --end-time "
                 "(recurrence/replay.hpp; docs/accuracy.md gives its error against full CFD-DEM)")
      ->capture_default_str();
  app.add_option("--record-start", o.record_start, "--method recurrence: s of hot gas before the recording starts")
      ->check(non_negative("s"))->capture_default_str();
  app.add_option("--record-length", o.record_length, "--method recurrence: s recorded (whole frames)")
      ->check(positive("s"))->capture_default_str();
  app.add_option("--frame-interval", o.frame, "--method recurrence: s per recorded frame (at least a gas step)")
      ->check(positive("s"))->capture_default_str();
  app.add_option("--refine", o.refine, "--method recurrence: solid cells per gas cell and axis")
      ->check(allowed<int>(Range::closed(1, 16)))->capture_default_str();
  app.add_option("--replay-substeps", o.replay_substeps, "--method recurrence: implicit heat steps per frame")
      ->check(allowed<int>(Range::closed(1, 1e6)))->capture_default_str();
  app.add_option("--replay-order", o.replay_order,
                 "--method recurrence: loop (the frames in order, again from the first) or recurrence (after the "
                 "last, one of the 3 frames whose start is nearest the replay's burden, at random)")
      ->capture_default_str();
  app.add_option("--threads", o.threads, "OpenMP threads (0: all)")->check(allowed<int>(Range::closed(0, 4096)))->capture_default_str();
  app.add_option("--seed", o.seed, "random seed of the pour and the charging")
      ->check(at_least<std::uint64_t>(0))->capture_default_str();
  app.add_option("--out", o.out, "output folder (one per run)")->capture_default_str();
  app.add_option("--progress-seconds", o.progress_seconds, "wall seconds between progress lines (0: none)")
      ->check(non_negative("s"))->capture_default_str();
  app.add_flag("--check-options", o.check_options,
               "check the options (each its own range, then those that depend on others), print the settings a run "
               "would use, and exit without running: 0 if they are fine");
  app.add_flag("--legacy-kinematics", o.legacy_kinematics,
               "the contact kinematics of builds before 2026-12-25 (lever arms R - d/2, normal damping at the "
               "half-step velocity, no onset factor): to restart their checkpoints and reproduce their runs");
  examples::add_checkpoint_options(app, o.checkpoints,
                 "go on from a checkpoint of this program, with the same options (all but --threads, --progress-seconds and the checkpoint options are checked against the ones it was written with). It "
                 "holds the settled bed(s), the finished cases' results and the running case (study, curves, energy "
                 "books, averaging window, VTK series; its history.csv is cut back to the checkpoint): the curves, "
                 "tables and figures come out as from an uninterrupted run (run times aside). On SIGINT or SIGTERM "
                 "the run writes a checkpoint and stops");
}

inline MaterialTable materials(const Options& o);
inline scenes::SlotStudySettings study_settings(const Options& o);
inline double bed_height(const Options& o);
inline double default_headroom(const Options& o, double cloud = 2.8);
inline double coal_volume_share(const Options& o);

/// The smallest Rayleigh time of the burden's particles, s (ore and coal as the options give them).
inline double rayleigh_time_of(const Options& o) {
  const MaterialTable m = materials(o);
  double t = std::numeric_limits<double>::infinity();
  if (o.ore > 0) t = std::min(t, rayleigh_time(m[0], 0.5 * o.ore_diameter));
  if (o.coal > 0) t = std::min(t, rayleigh_time(m[1], 0.5 * o.coal_diameter));
  return t;
}

/// --error-target: dt, the coupling and the heat interval chosen for the mean bed temperature of
/// the accuracy study's hot slot (docs/accuracy.md), those given by hand kept.
inline void apply_error_budget(Options& o) {
  analysis::Budget b;
  b.scene = "slot";
  b.quantities = {"mean_temperature"};
  b.rayleigh_time = rayleigh_time_of(o);
  b.thermal_divides_coupling = true;
  examples::apply_error_budget(o.budget, b, o.named, o.dt, &o.coupling_interval, &o.heat_interval);
}

/// Presets. thesis: Table 6.1's 10,000 ore + 8,500 coal (chapter 5 gives no counts; its
/// geometry and burden are chapter 6's) in the 3.0 m x 6.6 m slot (a bed about 3.3 m high), gas
/// at 120 s, the thesis's end time (`thesis_end_time`: 1000 s, 650 s). The reduced scenes keep
/// the 0.15 m gas cells, the particle sizes, the ore/coal ratio by number, the inlets (size,
/// velocity, temperature) and the physics, and shrink the slot: quick is 1.2 m x 2.4 m with 2960
/// spheres (a bed about 1.3 m high over the inlets at 0.45-0.75 m), the gas on as soon as the bed
/// has settled (at most 2 s) and the cases ending at `quick_end_time` (6 s, 5 s: the thesis's
/// 1000 s and 650 s in proportion, roughly); tiny (CI) is 0.75 m x 1.2 m with 300
/// spheres, shallow troughs and low inlets, 0.5 s of discharge. The discharge rates scale with
/// the width (`thesis_rates` x width / 3 m: the thesis's solid flux per unit width, so the same
/// descent speed). Throws ParameterError for an unknown preset or option word.
inline void apply_preset(Options& o, std::vector<double> thesis_rates, double thesis_end_time, double quick_end_time) {
  const bool thesis = o.preset == "thesis", tiny = o.preset == "tiny";
  if (!thesis && !tiny && o.preset != "quick")
    throw ParameterError("preset", "parameter 'preset' = '" + o.preset + "' is not known; allowed: quick, thesis, tiny");
  if (o.thermal != "thesis" && o.thermal != "realistic")
    throw ParameterError("thermal", "parameter 'thermal' = '" + o.thermal + "' is not known; allowed: thesis, realistic");
  if (o.gas_law != "ideal" && o.gas_law != "constant")
    throw ParameterError("gas-law", "parameter 'gas-law' = '" + o.gas_law + "' is not known; allowed: ideal, constant");
  if (o.method != "full" && o.method != "recurrence")
    throw ParameterError("method", "--method '" + o.method + "' is not known; allowed: full, recurrence");
  if (o.replay_order != "loop" && o.replay_order != "recurrence")
    throw ParameterError("replay-order", "--replay-order '" + o.replay_order + "' is not known; allowed: loop, recurrence");
  if (o.above.size() > 16)
    throw ParameterError("above", "--above has " + std::to_string(o.above.size()) + " temperatures; allowed: 0 to 16");
  for (std::size_t k = 1; k < o.above.size(); ++k)
    if (!(o.above[k] > o.above[k - 1]))
      throw ParameterError("above", "--above " + examples::num(o.above[k]) + " K after " + examples::num(o.above[k - 1]) +
                                        " K; allowed: temperatures in ascending order");
  const Options::Given& g = o.given;
  const double share = tiny ? 300.0 / 18500.0 : thesis ? 1.0 : 2960.0 / 18500.0;
  o.ore = g.ore.value_or(static_cast<std::size_t>(std::lround(10000 * share)));
  o.coal = g.coal.value_or(static_cast<std::size_t>(std::lround(8500 * share)));
  o.width = g.width.value_or(thesis ? 3.0 : tiny ? 0.75 : 1.2);
  o.height = g.height.value_or(thesis ? 6.6 : tiny ? 1.2 : 2.4);
  o.screw = g.screw.value_or(0.3 * o.width);
  o.opening = g.opening.value_or(4 * o.ore_diameter);
  o.inlet_height = g.inlet_height.value_or(tiny ? 0.15 : 0.6);  // the tiny bed is 0.25 m high
  o.trough = g.trough.value_or(tiny ? 0.12 : 0.4);               // ... and 0.4 m troughs would swallow it
  o.headroom = g.headroom.value_or(default_headroom(o));
  if (o.rates.empty()) {
    o.thesis_rates = thesis_rates;
    for (double r : thesis_rates) o.rates.push_back(r * o.width / 3.0);
  }
  // the thermal data: the library's presets (scenes/presets.hpp), unless given
  const bool real = o.thermal == "realistic";
  const Material ore = real ? scenes::realistic_ore() : scenes::thesis_ore();
  const Material coal = real ? scenes::realistic_coal() : scenes::thesis_coal();
  o.ore_heat_capacity = g.ore_heat_capacity.value_or(ore.heat_capacity);
  o.coal_heat_capacity = g.coal_heat_capacity.value_or(coal.heat_capacity);
  o.ore_conductivity = g.ore_conductivity.value_or(ore.conductivity);
  o.coal_conductivity = g.coal_conductivity.value_or(coal.conductivity);
  o.settle_time = g.settle_time.value_or(thesis ? 20.0 : tiny ? 0.6 : 2.0);
  o.gas_start = g.gas_start.value_or(thesis ? 120.0 : 0.0);
  o.end_time = g.end_time.value_or(thesis ? thesis_end_time : tiny ? 1.1 : quick_end_time);
  o.sample_every = g.sample_every.value_or(thesis ? 5.0 : tiny ? 0.05 : 0.1);
  o.snapshot_every = g.snapshot_every.value_or(thesis ? 100.0 : tiny ? 0.25 : 2.0);
  o.average_window = g.average_window.value_or(thesis ? 20.0 : tiny ? 0.2 : 1.0);
  o.gas_tolerance = g.gas_tolerance.value_or(o.gas_law == "ideal" ? 1e-7 : 1e-9);

  // the ranges that depend on other options (each option's own range CLI11 checked)
  using examples::Setting;
  const auto named = [&](const char* option) { return o.named.count(option) > 0; };
  if (o.ore + o.coal == 0)
    throw ParameterError("ore", "--ore 0 and --coal 0 leave nothing to pour; allowed: at least one sphere of either");
  apply_error_budget(o);  // before the intervals' checks below: it may choose them
  const std::string preset = "the " + o.preset + " preset's";
  const Setting width{"--width", o.width, g.width.has_value(), preset}, height{"--height", o.height, g.height.has_value(), preset};
  const Setting taper{"--taper", o.taper, named("--taper"), "the default"};
  examples::check_slot(width, {"--screw-length", o.screw, g.screw.has_value(), "0.3 x width"},
                       {"--opening", o.opening, g.opening.has_value(), "4 x the ore diameter"},
                       {"--ore-diameter", o.ore_diameter, named("--ore-diameter"), "the default"}, 0.3);
  const Setting inlet_height{"--inlet-height", o.inlet_height, g.inlet_height.has_value(), preset};
  const Setting inlet_width{"--inlet-width", o.inlet_width, named("--inlet-width"), "the default"};
  examples::check_inlets(height, inlet_height, inlet_width);
  {
    const scenes::SlotStudySettings ss = study_settings(o);
    const examples::InletMesh mesh{ss.geometry, ss.inlets, ss.mesh_cells_x, ss.mesh_cells_y};
    examples::check_taper(taper, width, &mesh);
    examples::check_inlet_cells(mesh, taper, inlet_height, inlet_width, height, width);
  }
  if (o.coupling_interval % o.heat_interval != 0) {
    std::vector<int> d;  // the coupling interval's divisors, in pairs up to its square root
    for (int k = 1; k <= o.coupling_interval / k; ++k)
      if (o.coupling_interval % k == 0) d.insert(d.end(), {k, o.coupling_interval / k});
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
    std::string divisors;
    for (std::size_t k = 0; k < d.size(); ++k)
      divisors += k == 12 && d.size() > 13 ? ", ..." : k > 12 && k + 1 < d.size() ? "" : (k ? ", " : "") + std::to_string(d[k]);
    if (named("--heat-interval") || !named("--coupling-interval"))
      throw ParameterError("heat-interval", "--heat-interval " + std::to_string(o.heat_interval) +
                                                " does not divide the coupling interval (" +
                                                (named("--coupling-interval") ? "--coupling-interval " : "") +
                                                std::to_string(o.coupling_interval) +
                                                (named("--coupling-interval") ? "" : ", the default") +
                                                "); allowed: a divisor of it: " + divisors);
    throw ParameterError("coupling-interval", "--coupling-interval " + std::to_string(o.coupling_interval) +
                                                  " is not a multiple of the heat interval (" +
                                                  std::to_string(o.heat_interval) + ", the default); allowed: a "
                                                  "multiple of " + std::to_string(o.heat_interval));
  }
  // --method recurrence: the recording (from --record-start of hot gas on) ends a frame before the
  // end at the latest (the hot gas starts at --gas-start or later: checked again when it starts)
  if (o.method == "recurrence") {
    if (!o.checkpoints.restart.empty())
      throw ParameterError("restart", "--restart: a --method recurrence run cannot go on from a checkpoint (its "
                                      "recording in progress is not in it); allowed: --method full, or run it again");
    const double record_to = o.gas_start + o.record_start + o.record_length;
    if (record_to > o.end_time - o.frame)
      throw ParameterError(
          "record-length", "--record-length " + examples::num(o.record_length) + " s after --record-start " +
                               examples::num(o.record_start) + " s of hot gas (from --gas-start " +
                               examples::num(o.gas_start) + " s) ends the recording at t = " + examples::num(record_to) +
                               " s; allowed: a recording that ends a --frame-interval (" + examples::num(o.frame) +
                               " s) or more before --end-time (" + examples::num(o.end_time) + " s)");
    if (o.record_length < o.frame)
      throw ParameterError("record-length", "--record-length " + examples::num(o.record_length) +
                                                " s is shorter than one --frame-interval (" + examples::num(o.frame) +
                                                " s); allowed: at least one frame");
  }
  // the central band: the coal's share of the burden volume x width unless given, inside the slot
  o.band_width = g.band_width.value_or(coal_volume_share(o) * o.width);
  if (!Range::open(0.0, o.width).contains(o.band_width)) {
    const std::string range = examples::describe(Range::open(0.0, o.width), "m");
    if (g.band_width)
      throw ParameterError("band-width", "--band-width " + examples::num(o.band_width) + " m is not inside the slot (" +
                                             width.str("width", "m") + "); allowed: " + range);
    const char* option = o.coal == 0 ? "--coal" : "--ore";
    throw ParameterError(option + 2, std::string(option) + " 0 makes the central band's default width (the coal's share "
                                     "of the burden volume x the width) " + examples::num(o.band_width) +
                                     " m, not inside the slot; allowed: a --band-width " + range + " with it");
  }
}

/// Solid volume of the burden, m^3.
inline double burden_volume(const Options& o) {
  const double pi6 = 3.141592653589793 / 6;
  return double(o.ore) * pi6 * std::pow(o.ore_diameter, 3) + double(o.coal) * pi6 * std::pow(o.coal_diameter, 3);
}
/// The height of the settled bed at solid fraction 0.6, m.
inline double bed_height(const Options& o) { return burden_volume(o) / (0.6 * o.width * 4 * o.ore_diameter); }
/// The coal's share of the burden's solid volume: the central band's default share of the width
/// (a band of that width holds the coal at the same packing as the ore around it, so the two
/// columns rise together when charged simultaneously).
inline double coal_volume_share(const Options& o) {
  return double(o.coal) * std::pow(o.coal_diameter, 3) /
         (double(o.ore) * std::pow(o.ore_diameter, 3) + double(o.coal) * std::pow(o.coal_diameter, 3));
}

/// The room above the slot for the pour and the charging when --headroom is not given, m: the
/// poured cloud (solid fraction 0.3) is about twice the settled bed's height, and the
/// central-coal pour's stands 22 % higher (thesis preset: 8.49 m against 6.94 m, 2.6 bed
/// heights): room for `cloud` = 2.8 bed heights (2.4 held 18,026 of the thesis's 18,500 spheres
/// in a central band). Builds before d665ad3 gave 2.4 (the thesis preset 2.8 from 68c0f09).
inline double default_headroom(const Options& o, double cloud) {
  return std::max(1.0, cloud * bed_height(o) + 0.5 - o.height);
}

inline scenes::SlotStudySettings study_settings(const Options& o) {
  scenes::SlotStudySettings ss;
  ss.legacy_contact_kinematics = o.legacy_kinematics;
  scenes::SlotGeometry& g = ss.geometry;
  g.width = o.width;
  g.height = o.height;
  g.depth = 4 * o.ore_diameter;
  g.taper = o.taper;
  g.screw_length = o.screw;
  g.opening_width = o.opening;
  g.trough_depth = o.trough;
  g.headroom = o.headroom;  // apply_preset's: from the bed unless given
  g.wall_material = 2;
  ss.species = {{o.ore, o.ore_diameter, 0}, {o.coal, o.coal_diameter, 1}};
  ss.dt = o.dt;
  ss.settle_time = o.settle_time;
  ss.discharge_rate = o.rates.front();
  ss.along_screw = o.along_screw;
  ss.feed_temperature = o.start_temperature;
  ss.seed = o.seed;
  ss.threads = o.threads;
  ss.mesh_cells_x = std::max(1, static_cast<int>(std::lround(o.width / 0.15)));
  ss.mesh_cells_y = std::max(1, static_cast<int>(std::lround(o.height / 0.15)));
  ss.inlets.height = o.inlet_height;
  ss.inlets.width = o.inlet_width;
  ss.inlets.velocity = o.inlet_velocity;
  ss.inlets.temperature = o.inlet_temperature;
  ss.inlets.start_time = 1e300;  // opened per case
  ss.gas.ideal_gas = o.gas_law == "ideal";
  ss.gas.density = o.gas_density;
  // the ideal gas's molar mass that gives --gas-density at the start temperature and 1 atm
  ss.gas.molar_mass = o.gas_density * fluid::GasProperties::gas_constant * o.start_temperature / ss.gas.pressure;
  ss.gas.viscosity = o.gas_viscosity;
  ss.gas.temperature = o.start_temperature;
  ss.gas.conductivity = o.gas_conductivity;
  ss.gas.heat_capacity = o.gas_heat_capacity;
  ss.gas.prandtl = o.gas_prandtl;
  ss.gas_solver.mass_tolerance = o.gas_tolerance;
  ss.gas_solver.max_iterations = o.gas_iterations;
  ss.coupling_interval = o.coupling_interval;
  ss.heat.interval = o.heat_interval;
  ss.heat.initial_temperature = o.start_temperature;
  ss.heat.ambient_temperature = o.start_temperature;
  return ss;
}

/// A restart without --headroom of a checkpoint whose bed was poured with the older default room
/// (2.4 bed heights: builds before d665ad3, the thesis preset before 68c0f09; where 1 m was the
/// larger, as for the tiny preset, nothing changed): sets o.headroom to that room, so the scene
/// is built as the file's, and returns a note saying so; "" where there is nothing to keep. A
/// box that neither default gives is left to the restart's scene check, which names it.
inline std::string keep_checkpoint_headroom(Options& o) {
  if (o.checkpoints.restart.empty() || o.given.headroom) return "";
  const io::CheckpointReader r(o.checkpoints.restart);
  std::string scene;  // the first study in the file: a settled bed's ("bed:<burden>.") or the case's
  for (const auto& e : r.sections())
    if (e.name.size() >= 5 && e.name.compare(e.name.size() - 5, 5, "scene") == 0) {
      scene = e.name;
      break;
    }
  if (scene.empty()) return "";
  const io::PrefixedReader pr(r, scene.substr(0, scene.size() - 5));
  const double top = Solver<HotSlot>::checkpoint_box(pr).hi.y;
  if (top == study_settings(o).geometry.box().hi.y) return "";
  Options older = o;
  older.headroom = default_headroom(o, 2.4);
  if (top != study_settings(older).geometry.box().hi.y) return "";
  o.headroom = older.headroom;
  return "the checkpoint (" + r.written_by() + ") poured its bed into 2.4 bed heights of room, as builds before " +
         "d665ad3 did (the thesis preset: before 68c0f09): the restart keeps its " + io::format_number(o.headroom, 6) +
         " m above the slot (this build's default: " + io::format_number(default_headroom(o), 6) + " m)";
}

/// Ore (0), coal (1), walls (2): the library's Table 5.1 presets (scenes::thesis_ore / coal, or
/// realistic_ore / coal), Table 4.1's mechanics, then the options.
inline MaterialTable materials(const Options& o) {
  const bool real = o.thermal == "realistic";
  Material ore = real ? scenes::realistic_ore() : scenes::thesis_ore();
  Material coal = real ? scenes::realistic_coal() : scenes::thesis_coal();
  for (Material* m : {&ore, &coal}) {
    m->youngs_modulus = o.youngs;
    m->poisson_ratio = o.poisson;
    m->friction = o.friction;
    m->rolling_friction = o.rolling;
    m->restitution = o.restitution;
    m->emissivity = o.emissivity;
  }
  ore.density = o.ore_density;
  coal.density = o.coal_density;
  ore.conductivity = o.ore_conductivity;  // apply_preset's: from --thermal unless given
  coal.conductivity = o.coal_conductivity;
  ore.heat_capacity = o.ore_heat_capacity;
  coal.heat_capacity = o.coal_heat_capacity;
  Material wall = ore;
  wall.name = "wall";
  wall.friction = o.wall_friction;
  MaterialTable mats;
  mats.add(ore);
  mats.add(coal);
  mats.add(wall);
  mats.set_pair(0, 2, PairOverride{o.wall_friction, {}, {}, {}});
  mats.set_pair(1, 2, PairOverride{o.wall_friction, {}, {}, {}});
  return mats;
}

// ---------------------------------------------------------------- one case

/// The study's ledger of heat by the thesis's mechanisms (Fig. 6.7), W or J: each mechanism's
/// HER from the engine's rates (heat::Rates, 0 for one the model lacks), laid out as the study's
/// checkpoints hold it.
struct HerLedger {
  double convection = 0, static_conduction = 0, collisional = 0, pfp = 0, radiation = 0, wall = 0;
  double net_convection = 0, net_radiation = 0, net_wall = 0;  ///< into the particles
  double total() const noexcept { return convection + static_conduction + collisional + pfp + radiation + wall; }
};
template <class Rates>
HerLedger ledger_of(const Rates& r) {
  return {r.template her_of_term<heat::term::gas>(),       r.template her_of<heat::StaticConduction>(),
          r.template her_of<heat::CollisionalConduction>(), r.template her_of<heat::ParticleFluidParticle>(),
          r.template her_of<heat::Radiation>(),             r.template her_of<heat::WallConduction>(),
          r.template net_of_term<heat::term::gas>(),       r.template net_of<heat::Radiation>(),
          r.template net_of<heat::WallConduction>()};
}

/// The heat that left the gas for each mechanism, booked between two samples.
struct HerSample {
  double t = 0;  ///< s, end of the interval
  HerLedger rate;  ///< W, mean over the interval
  double conduction() const { return rate.static_conduction + rate.collisional + rate.pfp; }
};

/// The mean rates between two ledgers of booked heat, at t_before and t (s).
inline HerSample her_between(const HerLedger& before, const HerLedger& now, double t_before, double t) {
  HerSample h;
  h.t = t;
  const double inv = t > t_before ? 1 / (t - t_before) : 0.0;
  h.rate.convection = (now.convection - before.convection) * inv;
  h.rate.static_conduction = (now.static_conduction - before.static_conduction) * inv;
  h.rate.collisional = (now.collisional - before.collisional) * inv;
  h.rate.pfp = (now.pfp - before.pfp) * inv;
  h.rate.radiation = (now.radiation - before.radiation) * inv;
  return h;
}

/// Energy bookkeeping of a case, J, from its start: what the gas brought in and took out
/// (enthalpies c_p T from 0 K), the gas's own storage, the particles' m c_p T, the burden
/// discharged (at its temperature) and charged again (at the feed temperature), and the gas heat
/// held by the particles but not yet spent (in flight).
/// Radiation (eqs. 3.22-3.23) exchanges each particle with a local environment at a mix of the
/// gas's and the neighbours' temperatures and pairs no one: its net heat into the particles is
/// drawn from neither the gas nor other particles, an outside source in the balance.
struct Ledger {
  double in = 0, out = 0, gas_store = 0, particles_start = 0, particles_end = 0, removed = 0, charged = 0;
  double flight_start = 0, flight_end = 0, radiation = 0;
  double net_gas() const { return in - out; }
  double accounted() const {
    return gas_store + (particles_end - particles_start) + removed - charged + (flight_end - flight_start);
  }
  /// in - out + radiation - (gas storage + particles' gain + discharged - charged + in flight)
  double residual() const { return net_gas() + radiation - accounted(); }
};

/// What the replay of one case measured (not in checkpoints: a recurrence run does not restart).
struct Replayed {
  double record_from = 0, record_to = 0;  ///< s
  std::size_t frames = 0;
  std::size_t recording_bytes = 0, frame_bytes = 0;
  double full_wall_s = 0, replay_wall_s = 0;  ///< the full CFD-DEM part (with its recording), the replay
  double residual = 0, supplied = 0;          ///< the replay's energy books, J
  double discharged_T = 0;                    ///< K, the burden discharged during the replay
  double seam_share = 0;                      ///< mass moved at the seams per frame played / the burden's
};

struct CaseResult {
  std::string name, label, folder;  ///< e.g. "rate_18.07", "18.07 kg/s", out/rate_18.07
  std::string burden = "uniform";
  double rate = 0;                  ///< kg/s, set
  std::vector<double> t, t_gas, T_mean, T_centre, T_outer;  ///< s, s since the gas, K
  std::vector<HerSample> her;
  double t_discharge = 0, t_gas_on = 0, t_end = 0;
  double discharged = 0, discharged_T_sum = 0, max_mass = 0;
  std::size_t discharged_count = 0, particles_start = 0, particles_end = 0;
  std::size_t ore_start = 0, ore_end = 0;
  Ledger energy;
  HerLedger her_total;        ///< J by mechanism over the case
  std::vector<double> porosity;     ///< per cell of the mesh, NaN above the bed
  int nx = 0, ny = 0;
  io::Image final_temperature{1, 1};  ///< the last temperature snapshot
  io::Image final_burden{1, 1};       ///< the burden by material at the end
  double wall_s = 0, particle_steps = 0;
  std::optional<Replayed> replayed;  ///< --method recurrence (not in checkpoints)
  double mean_discharge_temperature() const {
    return discharged > 0 ? discharged_T_sum / discharged : std::numeric_limits<double>::quiet_NaN();
  }
};

template <class P>
double particle_enthalpy(const P& p, const std::vector<double>& cp) {
  const auto& T = p.template get<field::Temperature>();
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) e += p.mass[i] * cp[p.material[i]] * T[i];
  return e;
}

/// The gas heat the particles still hold at step `step` (spent over the rest of the coupling
/// interval, heat_interval steps at a time), J.
template <class S>
double heat_in_flight(const S& solver, const Options& o) {
  const auto& q = solver.particles().template get<field::GasHeat>();
  const std::uint64_t k = solver.step_count() % static_cast<std::uint64_t>(o.coupling_interval);
  const std::uint64_t h = static_cast<std::uint64_t>(o.heat_interval);
  const double left = o.dt * double(static_cast<std::uint64_t>(o.coupling_interval) - h * (k / h));
  double s = 0;
  for (double x : q) s += x;
  return s * left;
}

/// Temperature colours: turbo from the start to the inlet temperature, in Celsius.
inline io::ColorBarSpec temperature_bar(const Options& o) {
  return {io::turbo, o.start_temperature - kelvin, o.inlet_temperature - kelvin, "T (C)"};
}

/// Side by side, tops aligned, on white.
inline io::Image hstack(const std::vector<io::Image>& parts, int gap = 8) {
  int w = 0, h = 0;
  for (const auto& p : parts) {
    w += p.width() + gap;
    h = std::max(h, p.height());
  }
  io::Image img(std::max(1, w - gap), std::max(1, h));
  int x0 = 0;
  for (const auto& p : parts) {
    for (int y = 0; y < p.height(); ++y)
      for (int x = 0; x < p.width(); ++x) img.set(x0 + x, y, p.at(x, y));
    x0 += p.width() + gap;
  }
  return img;
}

/// `pic` with a ticked colour bar (round values: 0, 200, ... C) on its right, top aligned with
/// the picture's frame at `top`.
inline io::Image with_colour_bar(const io::Image& pic, const io::ColorBarSpec& cb, int top, int s = 2) {
  const int bar_h = std::clamp(pic.height() - top - 12 * s - 40, 60, 320);
  int pw = 0, ph = 0;
  io::detail::colorbar_size(cb.vmin, cb.vmax, cb.label, s, bar_h, pw, ph);
  io::Image img(pic.width() + pw + 12 * s, std::max(pic.height(), top + ph + 6 * s));
  for (int y = 0; y < pic.height(); ++y)
    for (int x = 0; x < pic.width(); ++x) img.set(x, y, pic.at(x, y));
  io::detail::draw_colorbar_ticked(img, pic.width() + 4 * s, top, bar_h, cb.map, cb.vmin, cb.vmax, cb.label, s);
  return img;
}

/// A caption line under `img` (widened to hold it).
inline io::Image with_caption(const io::Image& img, const std::string& caption, int s = 2) {
  const int th = io::text_height(s);
  io::Image out(std::max(img.width(), io::text_width(caption, s) + 8 * s), img.height() + th + 6 * s);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) out.set(x, y, img.at(x, y));
  io::draw_label(out, 4 * s, img.height() + th / 2 + 2 * s, caption, {0, 0, 0}, s);
  return out;
}

/// The view of the slot for snapshots.
inline io::SnapshotStyle slot_style(const scenes::SlotGeometry& g, double top, const std::string& title) {
  io::SnapshotStyle st;
  st.view = {-0.05 * g.width, -g.trough_depth - 0.05, 1.05 * g.width, std::max(top, 0.5 * g.height) + 0.15};
  st.pixels_per_metre = std::min(300.0, 900.0 / (st.view.y_max - st.view.y_min));
  st.title = title;
  return st;
}

template <class S>
double bed_top(const S& solver) {
  const auto& p = solver.particles();
  std::vector<double> y;
  for (std::size_t i = 0; i < p.size(); ++i) y.push_back(p.x[i].y + p.radius[i]);
  if (y.empty()) return 0;
  // the 99th percentile: a charged sphere still falling does not count
  std::nth_element(y.begin(), y.begin() + static_cast<long>(0.99 * double(y.size() - 1)), y.end());
  return y[static_cast<std::size_t>(0.99 * double(y.size() - 1))];
}

/// The burden by material (ore blue, coal red).
template <class S>
io::Image render_burden(const S& solver, const scenes::SlotGeometry& g, const std::string& title) {
  const auto& p = solver.particles();
  return io::render_snapshot(
      p, [&](std::size_t i) { return p.material[i] == 1 ? io::Rgb{214, 39, 40} : io::Rgb{31, 119, 180}; },
      slot_style(g, bed_top(solver), title), &solver.walls());
}

/// Steps of one case from a bed settled at t_settled.
inline std::uint64_t case_steps(const Options& o, double t_settled) {
  return static_cast<std::uint64_t>(std::max(0.0, std::round((o.end_time - t_settled) / o.dt)));
}

// ---------------------------------------------------------------- checkpoints

/// An image in a checkpoint (the cases' last snapshots go into the run's figures).
template <class Out>
void save_image(Out& out, const io::Image& img) {
  std::vector<io::Rgb> px;
  px.reserve(static_cast<std::size_t>(img.width()) * static_cast<std::size_t>(img.height()));
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) px.push_back(img.at(x, y));
  out.put(img.width(), img.height(), px);
}
template <class In>
io::Image load_image(In& in) {
  int w = 0, h = 0;
  std::vector<io::Rgb> px;
  in.get(w, h, px);
  if (w < 0 || h < 0 || px.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h))
    in.fail("an image's pixels do not match its size");
  io::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.set(x, y, px[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x]);
  return img;
}
template <class Out>
void save_case(Out& out, const CaseResult& c) {
  out.put(c.name, c.label, c.folder, c.burden, c.rate, c.t, c.t_gas, c.T_mean, c.T_centre, c.T_outer, c.her,
          c.t_discharge, c.t_gas_on, c.t_end, c.discharged, c.discharged_T_sum, c.max_mass);
  out.put(static_cast<std::uint64_t>(c.discharged_count), static_cast<std::uint64_t>(c.particles_start),
          static_cast<std::uint64_t>(c.particles_end), static_cast<std::uint64_t>(c.ore_start),
          static_cast<std::uint64_t>(c.ore_end));
  out.put(c.energy, c.her_total, c.porosity, c.nx, c.ny, c.wall_s, c.particle_steps);
  save_image(out, c.final_temperature);
  save_image(out, c.final_burden);
}
template <class In>
CaseResult load_case(In& in) {
  CaseResult c;
  in.get(c.name, c.label, c.folder, c.burden, c.rate, c.t, c.t_gas, c.T_mean, c.T_centre, c.T_outer, c.her,
         c.t_discharge, c.t_gas_on, c.t_end, c.discharged, c.discharged_T_sum, c.max_mass);
  std::uint64_t n[5];
  in.get(n[0], n[1], n[2], n[3], n[4]);
  c.discharged_count = n[0];
  c.particles_start = n[1];
  c.particles_end = n[2];
  c.ore_start = n[3];
  c.ore_end = n[4];
  in.get(c.energy, c.her_total, c.porosity, c.nx, c.ny, c.wall_s, c.particle_steps);
  c.final_temperature = load_image(in);
  c.final_burden = load_image(in);
  return c;
}

/// Thrown once the checkpoint that SIGINT or SIGTERM asked for is written: main() prints the
/// message and stops.
struct Stopped {
  std::string message;
};

/// The run's checkpoints, one file (--checkpoint, default <out>/checkpoint.bin): each settled bed
/// (sections "bed:<burden>." and "app:bed:<burden>"), the finished cases' results ("app:cases")
/// and the running case: its study ("case.") and its curves, energy books, averaging window and
/// output series ("app:case"). Written every --checkpoint-every or --checkpoint-wall and on
/// SIGINT or SIGTERM; --restart reads one back, and the run goes on as if it had not stopped.
class Checkpoints {
 public:
  /// `program` goes into the composition: one heat study does not restart from another's file.
  Checkpoints(const Options& o, const std::string& program)
      : path_(o.checkpoints.file(o.out)),
        composition_(Study::checkpoint_composition() + "; " + program), recurrence_(o.method == "recurrence") {
    policy_ = o.checkpoints.policy();
    if (!o.checkpoints.restart.empty()) {
      from_.emplace(o.checkpoints.restart);
      from_->require_composition(composition_);
      examples::check_run_options(*from_, o.run_options, program);
      auto in = from_->section("app:cases");
      const auto n = in.read<std::uint64_t>();
      for (std::uint64_t k = 0; k < n; ++k) finished.push_back(load_case(in));
      in.finish();
      loaded_ = finished.size();
    }
    add("options", [options = o.run_options](io::CheckpointWriter& w) { examples::save_run_options(w, options); });
    add("cases", [this](io::CheckpointWriter& w) {
      auto& out = w.section("app:cases");
      out.put(static_cast<std::uint64_t>(finished.size()));
      for (const auto& c : finished) save_case(out, c);
    });
  }
  Checkpoints(const Checkpoints&) = delete;

  /// The checkpoint being restarted from, or null.
  const io::CheckpointReader* restart() const noexcept { return from_ ? &*from_ : nullptr; }
  const std::string& path() const noexcept { return path_; }
  /// A part of the state: while registered, it writes its sections into every checkpoint.
  void add(const std::string& key, std::function<void(io::CheckpointWriter&)> part) {
    parts_.emplace_back(key, std::move(part));
  }
  void remove(const std::string& key) {
    std::erase_if(parts_, [&](const auto& p) { return p.first == key; });
  }
  /// A study starts running (the policy counts from its time and step).
  void started(double time, std::uint64_t step) { policy_.start(time, step); }
  /// Between two steps of the running study: a checkpoint when one is due; after a stop signal, a
  /// last one, then Stopped.
  void between_steps(double time, std::uint64_t step) {
    if (stop_.requested()) {
      const std::string how = write();
      throw Stopped{std::string(stop_.name()) + " at t = " + io::format_number(time, 6) + " s (step " +
                    std::to_string(step) + "): checkpoint written to " + path_ + " (" + how + ")" +
                    (recurrence_ ? std::string("; a --method recurrence run does not restart (its recording in progress "
                                               "is not in the checkpoint): run it again")
                                 : "; go on with --restart " + path_ + " and the same options")};
    }
    if (policy_.enabled() && policy_.due(time, step)) {
      write();
      policy_.written(time, step);
    }
  }
  std::string write() {
    const auto w0 = std::chrono::steady_clock::now();
    io::CheckpointWriter w(composition_);
    for (const auto& p : parts_) p.second(w);
    const std::string b = w.bytes();
    io::write_file_atomic(path_, b);
    return std::to_string(b.size() / 1024) + " KiB in " +
           io::format_number(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(), 3) + " s";
  }

  /// Case `index` of the run is the one the checkpoint being restarted from was running.
  bool resumes_case(std::size_t index) const { return from_ && index == loaded_ && from_->has("app:case"); }

  std::vector<CaseResult> finished;  ///< the cases run to their end, in order
  std::map<std::string, bool> settled;  ///< per burden: its bed has settled

 private:
  std::string path_, composition_;
  bool recurrence_ = false;  ///< --method recurrence: its checkpoints do not restart
  io::StopSignal stop_;
  io::CheckpointPolicy policy_;
  std::optional<io::CheckpointReader> from_;
  std::size_t loaded_ = 0;  // finished cases read from it
  std::vector<std::pair<std::string, std::function<void(io::CheckpointWriter&)>>> parts_;
};

/// Everything a run shares across its cases.
struct Run {
  const Options& o;
  std::string out;  ///< the run's folder, with a trailing '/'
  io::Progress* progress = nullptr;
  std::uint64_t steps_before = 0;  ///< steps of the cases already run (for the progress line)
  double band_lo = 0, band_hi = 0; ///< m, the central band (the "centre" of the curves)
  Checkpoints* checkpoints = nullptr;
  std::size_t case_index = 0;      ///< of the next case, over the whole run
};

}  // namespace heat_study
#include "heat_replay.hpp"  // --method recurrence (it uses the declarations above)
namespace heat_study {

/// Run one case: `study` is a copy of the settled bed at the case's rate. Writes the case's
/// folder (history.csv, porosity.csv, particles.pvd, gas.pvd, walls.vtp, temperature_*.png).
/// `resume`: go on with the case of the checkpoint being restarted from, whose study is in
/// `study` already.
/// The flow zones of a case's last window (analysis/zones.hpp, against the plug flow's descent
/// speed at the set rate and a solid fraction of 0.6): flow_zones.csv (per cell) and the shares.
template <class P>
std::string write_flow_zones(const std::string& dir, const analysis::SlabField& field, double rate, const P& p,
                             const scenes::SlotGeometry& g) {
  if (field.samples() == 0) return "flow zones: no window sampled";
  double m = 0, v = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m += p.mass[i];
    v += 4.0 / 3.0 * 3.141592653589793 * p.radius[i] * p.radius[i] * p.radius[i];
  }
  const double density = v > 0 ? m / v : 1.0;  // the burden's mean solid density
  const double v_ref = analysis::mean_descent_speed(rate, density, g.width, g.depth, 0.6);
  const analysis::FlowZones z(field, v_ref);
  io::CsvWriter w(dir + "flow_zones.csv", {"x_m", "y_m", "zone"});
  for (int j = 0; j < field.ny(); ++j)
    for (int i = 0; i < field.nx(); ++i)
      w.row((i + 0.5) * field.dx(), (j + 0.5) * field.dy(),
            analysis::zone_name(static_cast<analysis::Zone>(z.map()[static_cast<std::size_t>(i + field.nx() * j)])));
  std::ostringstream out;
  out << "flow zones of the last window (plug speed " << io::format_number(1e3 * v_ref, 3) << " mm/s):";
  std::size_t bed = 0;
  for (int k = 1; k < analysis::zone_count; ++k) bed += z.count(static_cast<analysis::Zone>(k));
  for (int k = 1; k < analysis::zone_count; ++k)
    out << " " << analysis::zone_name(static_cast<analysis::Zone>(k)) << " "
        << io::format_number(bed ? 100.0 * double(z.count(static_cast<analysis::Zone>(k))) / double(bed) : 0.0, 3) << " %";
  return out.str();
}

/// Where the bonds are at the end of a case with a sticking law: per tenth of the bed's height,
/// its particles, their mean temperature, the stuck contacts (by the lower particle) and the
/// particles in clusters (sticking_profile.csv); returns the summary line.
template <class S>
std::string write_sticking_profile(const std::string& dir, const S& solver, const scenes::SlotGeometry&) {
  const auto& p = solver.particles();
  const auto& T = p.template get<field::Temperature>();
  const double top = bed_top(solver);
  const int bands = 10;
  auto band = [&](std::size_t i) {
    return std::clamp(static_cast<int>(std::floor(p.x[i].y / top * bands)), 0, bands - 1);
  };
  std::vector<double> n(bands, 0), t(bands, 0), stuck(bands, 0), clustered(bands, 0);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  std::size_t walls = 0;
  analysis::for_each_stuck(
      solver, 0.0, [&](std::size_t i, std::size_t j) { pairs.emplace_back(i, j); }, [&](std::size_t, std::size_t) { ++walls; });
  analysis::DisjointSets sets(p.size());
  for (const auto& [i, j] : pairs) {
    sets.unite(i, j);
    if (p.x[i].y >= 0 || p.x[j].y >= 0) stuck[band(p.x[i].y < p.x[j].y ? i : j)] += 1;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i].y < 0) continue;  // the troughs
    const int b = band(i);
    n[b] += 1;
    t[b] += T[i];
    if (sets.size_of(i) > 1) clustered[b] += 1;
  }
  io::CsvWriter w(dir + "sticking_profile.csv", {"y_lo_m", "y_hi_m", "particles", "mean_T_K", "stuck_contacts",
                                                 "particles_in_clusters", "clustered_share"});
  for (int b = 0; b < bands; ++b)
    w.row(b * top / bands, (b + 1) * top / bands, n[b], n[b] > 0 ? t[b] / n[b] : std::nan(""), stuck[b], clustered[b],
          n[b] > 0 ? clustered[b] / n[b] : 0.0);
  const analysis::StickingStats ss = analysis::cluster_stats(p.size(), pairs, walls);
  std::ostringstream out;
  out << "sticking at the end: " << ss.stuck_contacts << " stuck contacts (+" << ss.stuck_wall_contacts
      << " on walls), " << ss.clusters << " clusters, the largest " << ss.largest_cluster << " particles, "
      << ss.particles_in_clusters << " of " << p.size() << " particles in clusters";
  return out.str();
}

/// The discharged particles' thermal histories of a case (its discharged_particles.csv, which a
/// restarted case goes on writing): discharged_particles.png (highest temperature against residence
/// time, the initial fill apart from the charged particles), and a summary line per cohort.
inline std::string particle_histories(const std::string& dir, const Options& o, const std::string& label) {
  const io::CsvTable t = io::read_csv(dir + "discharged_particles.csv");
  std::vector<analysis::ThermalStay> stays(t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    analysis::ThermalStay& st = stays[r];
    st.initial_fill = t.number(r, "initial_fill") != 0.0;
    st.t_enter = t.number(r, "entered_s");
    st.t_leave = t.number(r, "left_s");
    st.T_leave = t.number(r, "T_discharge_K");
    st.T_max = t.number(r, "T_max_K");
    for (double T : o.above) st.time_above.push_back(t.number(r, "above_" + io::format_number(T, 6) + "K_s"));
  }
  io::LinePlot plot(760, 480);
  plot.title(label + ": discharged particles").x_label("residence time, s").y_label("highest temperature, C");
  plot.legend(io::Corner::bottom_right);  // the hot stays crowd the top
  for (const bool fill : {true, false}) {
    std::vector<double> x, y;
    for (const auto& st : stays)
      if (st.initial_fill == fill) {
        x.push_back(st.residence());
        y.push_back(st.T_max - kelvin);
      }
    io::Series se;
    se.name = fill ? "in the bed at the start (times cut short)" : "charged during the case";
    se.x = std::move(x);
    se.y = std::move(y);
    se.style = io::Style::markers;
    se.marker_radius = 2.0;
    plot.add(std::move(se));
  }
  if (!stays.empty()) plot.write(dir + "discharged_particles.png");
  std::ostringstream out;
  out << "discharged particles: " << stays.size();
  for (const bool fill : {false, true}) {
    const analysis::ThermalSummary su =
        analysis::summarise(stays, o.above.size(), [fill](const analysis::ThermalStay& st) { return st.initial_fill == fill; });
    out << (fill ? "; initial fill " : " (charged ") << su.count;
    if (su.count == 0) {
      out << (fill ? "" : ")");
      continue;
    }
    out << ": highest T " << io::format_number(su.T_max_mean - kelvin, 4) << " C mean ("
        << io::format_number(su.T_max_lo - kelvin, 4) << " to " << io::format_number(su.T_max_hi - kelvin, 4)
        << "), residence " << io::format_number(su.residence_mean, 4) << " s";
    for (std::size_t k = 0; k < o.above.size(); ++k)
      out << ", above " << io::format_number(o.above[k] - kelvin, 4) << " C: " << io::format_number(100 * su.share_above[k], 3)
          << " % for " << io::format_number(su.mean_time_above[k], 3) << " s";
    out << (fill ? "" : ")");
  }
  return out.str();
}

template <class StudyT>
CaseResult run_case(StudyT& study, Run& run, CaseResult c, bool resume = false) {
  const Options& o = run.o;
  auto& solver = study.solver();
  const auto& g = study.settings().geometry;
  const auto wall0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(c.folder);
  const std::string dir = c.folder + "/";
  std::vector<double> cp;
  for (std::size_t k = 0; k < solver.materials().size(); ++k) cp.push_back(solver.materials()[k].heat_capacity);

  // the case's state beyond its study's, in the checkpoints ("app:case")
  struct CaseState {
    std::uint64_t first = 0, exchanges = 0, hist_bytes = 0;
    std::int32_t frame = 0;
    double t_last = 0;
    double wall_s = 0;  // run time of the case before this process
    HerLedger her0, her_last;
  } cs;
  io::VtkSeries series(dir + "particles.pvd"), gas_series(dir + "gas.pvd");
  analysis::SlabField field(study.settings().mesh_cells_x, study.settings().mesh_cells_y, {0, 0, 0},
                            {g.width, g.height, g.depth});
  // each discharged particle's highest temperature, time above --above and residence
  analysis::ThermalHistory histories(o.above);
  std::uint64_t stays_bytes = 0, sticking_bytes = 0;
  using SolverOf = std::remove_cvref_t<decltype(solver)>;
  constexpr bool bonds = SolverOf::law_type::has_cohesion_history;  // a sticking law: its measures too
  if (resume) {
    auto in = run.checkpoints->restart()->section("app:case");
    c = load_case(in);
    in.get(cs);
    series.load(in);
    gas_series.load(in);
    field.load(in);
    if (in.left() > 0) {  // written from 2026-12-25 on; an older case's histories start at the restart
      histories.load(in);
      in.get(stays_bytes, sticking_bytes);
    }
    in.finish();
  } else {
    // the hot gas: at --gas-start, or now if the bed settled later
    c.t_discharge = solver.time();
    c.t_gas_on = std::max(o.gas_start, c.t_discharge);
    auto& gs = solver.coupling().gas();
    for (std::size_t k = 0; k < gs.inlet_count(); ++k) gs.inlet(k).start_time = c.t_gas_on;
    cs.first = solver.step_count();
  }
  const std::uint64_t first = cs.first;
  const std::uint64_t steps = case_steps(o, c.t_discharge);
  const std::uint64_t end = first + steps;
  // --method recurrence: the full model until its recording ends, the heat replayed after
  const bool replay = o.method == "recurrence";
  const double record_from = c.t_gas_on + o.record_start, record_to = record_from + o.record_length;
  if (replay && record_to > o.end_time - o.frame)
    throw ParameterError("record-length", "--record-length " + examples::num(o.record_length) + " s after --record-start " +
                                              examples::num(o.record_start) + " s of hot gas end the recording at t = " +
                                              examples::num(record_to) + " s; allowed: a recording that ends a frame (" +
                                              examples::num(o.frame) + " s) or more before --end-time (" +
                                              examples::num(o.end_time) + " s)");
  const std::uint64_t full_end =
      replay ? std::min(end, first + static_cast<std::uint64_t>(std::llround((record_to - c.t_discharge) / o.dt))) : end;
  using SolverT = std::remove_cvref_t<decltype(solver)>;
  std::optional<recurrence::Recorder<SolverT>> recorder;
  const auto& p = solver.particles();
  Ledger& E = c.energy;
  if (!resume) {
    for (std::size_t i = 0; i < p.size(); ++i) c.max_mass = std::max(c.max_mass, p.mass[i]);
    c.particles_start = p.size();
    c.ore_start = static_cast<std::size_t>(std::count(p.material.begin(), p.material.end(), 0u));
    E.particles_start = particle_enthalpy(p, cp);
    E.flight_start = heat_in_flight(solver, o);
    cs.her0 = cs.her_last = ledger_of(solver.thermal().totals());
    cs.t_last = solver.time();
    cs.exchanges = solver.coupling().exchanges();
  }
  const HerLedger her0 = cs.her0;
  const double dt_gas = o.dt * o.coupling_interval;

  io::write_walls_vtp(dir + "walls.vtp", solver.walls(), solver.settings().box);
  const std::vector<std::string> hist_header = {
      "time_s", "time_since_gas_s", "mean_T_K", "centre_T_K", "outer_T_K", "particles", "discharged_mass_kg",
      "set_mass_kg", "gas_inlet_kg_s", "gas_outlet_T_K", "her_convection_W", "her_conduction_W", "her_radiation_W",
      "gas_iterations"};
  io::CsvWriter hist = resume ? io::CsvWriter(dir + "history.csv", hist_header, io::CsvWriter::Resume{cs.hist_bytes})
                              : io::CsvWriter(dir + "history.csv", hist_header);
  std::vector<std::string> stays_header = {"id", "material", "initial_fill", "entered_s", "left_s", "residence_s",
                                           "T_discharge_K", "T_max_K"};
  for (double T : o.above) stays_header.push_back("above_" + io::format_number(T, 6) + "K_s");
  io::CsvWriter stays = stays_bytes > 0
                            ? io::CsvWriter(dir + "discharged_particles.csv", stays_header, io::CsvWriter::Resume{stays_bytes})
                            : io::CsvWriter(dir + "discharged_particles.csv", stays_header);
  if (!histories.started()) histories.observe(p, solver.time());  // the bed now is the initial fill
  std::optional<io::CsvWriter> sticking_csv;
  if constexpr (bonds) {
    const std::vector<std::string> h = {"time_s", "time_since_gas_s", "stuck_contacts", "stuck_wall_contacts",
                                        "clusters", "largest_cluster", "particles_in_clusters", "particles", "max_T_K"};
    if (sticking_bytes > 0) sticking_csv.emplace(dir + "sticking.csv", h, io::CsvWriter::Resume{sticking_bytes});
    else sticking_csv.emplace(dir + "sticking.csv", h);
  }
  // while the case runs, it is in every checkpoint
  run.checkpoints->add("case", [&](io::CheckpointWriter& w) {
    io::PrefixedWriter pw(w, "case.");
    study.save(pw);
    cs.hist_bytes = hist.bytes();
    const double wall_before = cs.wall_s;
    cs.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    auto& out = w.section("app:case");
    save_case(out, c);
    out.put(cs);
    series.save(out);
    gas_series.save(out);
    field.save(out);
    histories.save(out);
    out.put(static_cast<std::uint64_t>(stays.bytes()),
            static_cast<std::uint64_t>(sticking_csv ? sticking_csv->bytes() : 0));
    cs.wall_s = wall_before;
  });
  struct Unregister {
    Checkpoints* ck;
    ~Unregister() { ck->remove("case"); }
  } unregister{run.checkpoints};
  run.checkpoints->started(solver.time(), solver.step_count());
  const io::ColorBarSpec bar = temperature_bar(o);
  auto snapshot = [&] {
    char name[64];
    std::snprintf(name, sizeof name, "particles_%04d.vtp", cs.frame);
    io::write_particles_vtp(dir + name, p);
    series.add(solver.time(), dir + name);
    std::snprintf(name, sizeof name, "gas_%04d.vti", cs.frame);
    io::write_gas_vti(dir + name, solver.gas());
    gas_series.add(solver.time(), dir + name);
    const io::SnapshotStyle st = slot_style(g, bed_top(solver), "t = " + io::format_number(solver.time(), 4) + " s");
    const auto& T = p.template get<field::Temperature>();
    std::snprintf(name, sizeof name, "temperature_%04d.png", cs.frame);
    c.final_temperature = with_caption(
        with_colour_bar(io::render_snapshot(p, io::colour_by([&](std::size_t i) { return T[i] - kelvin; }, bar.vmin,
                                                             bar.vmax, io::turbo),
                                            st, &solver.walls()),
                        bar, 2 * st.text_scale * 6 + io::text_height(st.text_scale)),
        c.label);
    io::write_png(dir + name, c.final_temperature);
    ++cs.frame;
  };
  // the bed: the spheres above the floor (the stock in the screw troughs, our reading of the
  // screws' casing, is left out), mass-weighted
  auto sample = [&] {
    const auto& T = p.template get<field::Temperature>();
    double m = 0, mt = 0, mc = 0, mtc = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.x[i].y < 0) continue;
      m += p.mass[i];
      mt += p.mass[i] * T[i];
      if (p.x[i].x >= run.band_lo && p.x[i].x <= run.band_hi) {
        mc += p.mass[i];
        mtc += p.mass[i] * T[i];
      }
    }
    const double t = solver.time();
    c.t.push_back(t);
    c.t_gas.push_back(t - c.t_gas_on);
    c.T_mean.push_back(mt / m);
    c.T_centre.push_back(mc > 0 ? mtc / mc : std::numeric_limits<double>::quiet_NaN());
    c.T_outer.push_back(m > mc ? (mt - mtc) / (m - mc) : std::numeric_limits<double>::quiet_NaN());
    const HerLedger now = ledger_of(solver.thermal().totals());
    const HerSample h = her_between(cs.her_last, now, cs.t_last, t);
    c.her.push_back(h);
    cs.her_last = now;
    cs.t_last = t;
    const auto& gr = solver.coupling().last_report().gas;
    const double out_T = gr.outlet_mass_flow > 0 ? gr.enthalpy_out / (gr.outlet_mass_flow * o.gas_heat_capacity) : 0.0;
    hist.row(t, t - c.t_gas_on, c.T_mean.back(), c.T_centre.back(), c.T_outer.back(), p.size(),
             study.screws().discharged_mass(), c.rate * (t - c.t_discharge), gr.inlet_mass_flow, out_T,
             h.rate.convection, h.conduction(), h.rate.radiation, gr.iterations);
    if constexpr (bonds) {
      const analysis::StickingStats ss = analysis::sticking(solver);
      sticking_csv->row(t, t - c.t_gas_on, ss.stuck_contacts, ss.stuck_wall_contacts, ss.clusters, ss.largest_cluster,
                        ss.particles_in_clusters, p.size(), *std::max_element(T.begin(), T.end()));
    }
  };
  std::cout << "case " << c.label << ": " << steps << " steps from t = " << io::format_number(c.t_discharge, 4)
            << " s to " << io::format_number(o.end_time, 4) << " s, hot gas from t = " << io::format_number(c.t_gas_on, 4)
            << " s" << (resume ? ", restarted at t = " + io::format_number(solver.time(), 6) + " s" : "") << "\n";

  if (!resume) sample();  // the start
  const auto every = [&](double dt) { return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(dt / o.dt))); };
  const std::uint64_t sample_every = every(o.sample_every), snapshot_every = every(o.snapshot_every),
                      field_every = every(std::min(0.05, o.average_window)), history_every = every(o.history_every);
  const std::uint64_t window_start = full_end - std::min(full_end - first, every(o.average_window));
  while (solver.step_count() < full_end) {
    study.discharge_step([&](std::uint64_t, const scenes::Removed& rm) {
      // what a screw took (at its temperature) is charged again at the feed temperature
      E.removed += rm.mass * cp[rm.material] * rm.temperature;
      E.charged += rm.mass * cp[rm.material] * o.start_temperature;
      c.discharged_T_sum += rm.mass * rm.temperature;
      const analysis::ThermalStay st = histories.leave(rm.id, rm.material, solver.time(), rm.temperature);
      std::vector<double> row{double(st.id), double(st.material), st.initial_fill ? 1.0 : 0.0, st.t_enter,
                              st.t_leave, st.residence(), st.T_leave, st.T_max};
      row.insert(row.end(), st.time_above.begin(), st.time_above.end());
      stays.row_values(row);
    });
    if (replay) {
      if (recorder) recorder->sample(solver);
      else if (solver.time() >= record_from - 0.5 * o.dt)
        recorder.emplace(solver, recurrence::RecorderSettings{o.frame, o.refine, o.start_temperature});
    }
    if (solver.coupling().exchanges() != cs.exchanges) {
      cs.exchanges = solver.coupling().exchanges();
      const auto& gr = solver.coupling().last_report().gas;
      E.in += gr.enthalpy_in * dt_gas;
      E.out += gr.enthalpy_out * dt_gas;
      E.gas_store += gr.energy_storage_rate * dt_gas;
    }
    const std::uint64_t k = solver.step_count() - first;
    if (k % history_every == 0) histories.observe(p, solver.time());
    if ((k % sample_every == 0 && steps - k >= sample_every / 2) || solver.step_count() == full_end) sample();
    if (solver.step_count() > window_start && (solver.step_count() - window_start) % field_every == 0) field.add(p);
    // every snapshot_every, and at the end (unless a snapshot was just taken)
    if ((k % snapshot_every == 0 && steps - k >= snapshot_every / 2) || solver.step_count() == full_end) snapshot();
    if (run.progress) {
      io::ProgressSample ps = io::sample(solver);
      ps.step = run.steps_before + k;
      run.progress->update(ps);
    }
    if (solver.step_count() < full_end) run.checkpoints->between_steps(solver.time(), solver.step_count());
  }
  run.steps_before += full_end - first;
  stays.flush();
  std::cout << "case " << c.label << ": " << particle_histories(dir, o, c.label) << "\n";
  std::cout << "case " << c.label << ": " << write_flow_zones(dir, field, c.rate, p, g) << "\n";
  {  // where the thermal updates' time went (docs/performance.md), since the start of the process
    const auto& th = solver.thermal();
    const auto& pr = th.profile();
    std::cout << "case " << c.label << ": thermal engine: " << th.updates() << " updates, near list built "
              << th.near_builds() << " times and patched " << th.near_patches() << " times; " << io::format_number(pr.total(), 4) << " s (near-list builds "
              << io::format_number(pr.near_build, 3) << ", near pass " << io::format_number(pr.near, 3) << ", contact pass "
              << io::format_number(pr.contact, 3) << ", solve " << io::format_number(pr.solve, 3) << ")\n";
  }
  if constexpr (bonds) std::cout << "case " << c.label << ": " << write_sticking_profile(dir, solver, g) << "\n";
  c.t_end = solver.time();
  c.particles_end = p.size();
  c.ore_end = static_cast<std::size_t>(std::count(p.material.begin(), p.material.end(), 0u));
  c.discharged = study.screws().discharged_mass();
  c.discharged_count = study.screws().discharged_count();
  E.particles_end = particle_enthalpy(p, cp);
  E.flight_end = heat_in_flight(solver, o);
  const HerLedger now = ledger_of(solver.thermal().totals());
  c.her_total.convection = now.convection - her0.convection;
  c.her_total.static_conduction = now.static_conduction - her0.static_conduction;
  c.her_total.collisional = now.collisional - her0.collisional;
  c.her_total.pfp = now.pfp - her0.pfp;
  c.her_total.radiation = now.radiation - her0.radiation;
  E.radiation = now.net_radiation - her0.net_radiation;
  // porosity at the end: 1 - solid fraction, averaged over the window; no data above the bed and
  // in the loose cells of its free surface (solid fraction under 0.4)
  c.nx = field.nx();
  c.ny = field.ny();
  c.porosity.assign(field.size(), std::numeric_limits<double>::quiet_NaN());
  if (field.samples())
    for (std::size_t k = 0; k < field.size(); ++k)
      if (field.solid_fraction(k) >= 0.4) c.porosity[k] = 1 - field.solid_fraction(k);
  field.write_csv(dir + "porosity.csv");
  c.final_burden = with_caption(render_burden(solver, g, "t = " + io::format_number(solver.time(), 4) + " s"), c.label);
  c.wall_s = cs.wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  c.particle_steps = double(full_end - first) * double(p.size());
  if (replay) {
    if (!recorder || recorder->recording().frames.empty())
      throw ParameterError("record-length", "--record-length " + examples::num(o.record_length) +
                                                " s recorded no whole frame; allowed: at least --frame-interval (" +
                                                examples::num(o.frame) + " s)");
    Replayed r = replay_case(solver, recorder->take(), o, run, c, hist, c.discharged);
    r.full_wall_s = c.wall_s;
    c.wall_s += r.replay_wall_s;
    c.replayed = r;
    write_replay_csv(c.folder + "/replay.csv", r, o, field.dx(), field.dy());
  }
  return c;
}

// ---------------------------------------------------------------- the run's figures and summary

/// Porosity maps of the cases side by side, one colour scale, cropped a cell row above the bed.
inline void write_porosity_maps(const std::string& path, const std::vector<const CaseResult*>& cases,
                                const Options& o, const std::string& what) {
  double lo = 1, hi = 0;
  int rows = 1;
  for (const auto* c : cases)
    for (std::size_t k = 0; k < c->porosity.size(); ++k)
      if (std::isfinite(c->porosity[k])) {
        lo = std::min(lo, c->porosity[k]);
        hi = std::max(hi, c->porosity[k]);
        rows = std::max(rows, static_cast<int>(k / static_cast<std::size_t>(c->nx)) + 2);
      }
  if (!(hi > lo)) { lo = 0.3; hi = 0.6; }
  lo = std::floor(lo * 20) / 20;
  hi = std::ceil(hi * 20) / 20;
  std::vector<io::Image> parts;
  const char* letters = "abcdefghijklmnopqrstuvwxyz";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseResult& c = *cases[k];
    const int ny = std::min(rows, c.ny);
    const io::FieldGrid grid{c.nx, ny, 0, o.width, 0, o.height * ny / c.ny};
    const std::vector<double> v(c.porosity.begin(), c.porosity.begin() + static_cast<long>(grid.size()));
    io::FieldMapStyle st;
    st.title = "(" + std::string(1, letters[k % 26]) + ") " + c.label;
    st.label = "porosity";
    st.vmin = lo;
    st.vmax = hi;
    st.pixels_per_metre = std::min(240.0, 480.0 / grid.y_max);
    parts.push_back(io::render_field_map(grid, v, st));
  }
  io::write_png(path, with_caption(hstack(parts, 12), what + "; grey: above the bed, or looser than 0.6"));
}

/// Mean bed temperature (C) against the time since the hot gas went on, one line per case; with
/// `group` > 0 case k takes colour k % group and every group after the first thin lines with dots
/// (the same rates for another burden). centre_and_outer: the central band's and the rest's.
inline void write_temperature_plot(const std::string& path, const std::vector<const CaseResult*>& cases,
                                   const std::string& title, bool centre_and_outer = false, std::size_t group = 0) {
  io::LinePlot plot(960, 620);
  plot.title(title).x_label("time since the hot gas was switched on (s)").y_label("temperature (C)");
  plot.legend(io::Corner::top_left);
  auto celsius = [](std::vector<double> v) {
    for (double& x : v) x -= kelvin;
    return v;
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseResult& c = *cases[k];
    io::Series s;
    s.x = c.t_gas;
    const bool second = group > 0 && k >= group;
    s.colour = io::category(group > 0 ? k % group : k);
    s.style = second ? io::Style::line_and_markers : io::Style::line;
    s.marker_radius = 2.5;
    s.width = second ? 1.0 : 2.0;
    if (!centre_and_outer) {
      s.name = c.label;
      s.y = celsius(c.T_mean);
      plot.add(s);
    } else {
      s.name = c.burden + " burden: central band";
      s.y = celsius(c.T_centre);
      plot.add(s);
      s.name = c.burden + " burden: outside it";
      s.y = celsius(c.T_outer);
      s.colour = io::darker(*s.colour, 0.55);
      plot.add(s);
    }
  }
  plot.write(path);
}

/// HER shares (convection, conduction, radiation) against time: solid lines for the first case,
/// lines with dots for the second (if any).
inline void write_her_plot(const std::string& path, const std::vector<const CaseResult*>& cases, const std::string& title) {
  io::LinePlot plot(960, 620);
  plot.title(title).x_label("time since the hot gas was switched on (s)").y_label("share of the total HER (%)");
  plot.y_range(0, 100).legend(io::Corner::top_right);
  const char* names[3] = {"convection", "conduction", "radiation"};
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const CaseResult& c = *cases[k];
    for (int m = 0; m < 3; ++m) {
      io::Series s;
      if (k == 0) s.name = names[m];  // the title says which case is which line style
      s.colour = io::category(static_cast<std::size_t>(m));
      s.style = k == 0 ? io::Style::line : io::Style::line_and_markers;
      s.marker_radius = 2.5;
      s.width = k == 0 ? 2.5 : 1.0;
      for (std::size_t i = 0; i < c.her.size(); ++i) {
        if (c.t_gas[i] <= 0) continue;  // before the gas: nothing to share
        const HerLedger& r = c.her[i].rate;
        const double tot = r.total();
        if (!(tot > 0)) continue;
        const double v = m == 0 ? r.convection : m == 1 ? c.her[i].conduction() : r.radiation;
        s.x.push_back(c.t_gas[i]);
        s.y.push_back(100 * v / tot);
      }
      plot.add(s);
    }
  }
  plot.write(path);
}

/// One row per case and sample: the curves.
inline void write_curves_csv(const std::string& path, const std::vector<CaseResult>& cases) {
  io::CsvWriter w(path, {"case", "burden", "rate_kg_s", "time_s", "time_since_gas_s", "mean_T_K", "mean_T_C",
                         "centre_T_K", "outer_T_K", "her_convection_W", "her_static_W", "her_collisional_W",
                         "her_pfp_W", "her_radiation_W", "her_total_W", "share_convection", "share_conduction",
                         "share_radiation"});
  for (const auto& c : cases)
    for (std::size_t i = 0; i < c.t.size(); ++i) {
      const HerLedger& r = c.her[i].rate;
      const double tot = r.total();
      const double inv = tot > 0 ? 1 / tot : 0.0;
      w.row(c.name, c.burden, c.rate, c.t[i], c.t_gas[i], c.T_mean[i], c.T_mean[i] - kelvin, c.T_centre[i], c.T_outer[i],
            r.convection, r.static_conduction, r.collisional, r.pfp, r.radiation, tot, r.convection * inv,
            c.her[i].conduction() * inv, r.radiation * inv);
    }
}

/// summary.csv (the CI checker reads it): one row per case.
inline void write_summary_csv(const std::string& path, const std::vector<CaseResult>& cases) {
  io::CsvWriter w(path, {"case", "burden", "set_rate_kg_s", "discharge_s", "discharged_kg", "discharged_count",
                         "max_particle_kg", "particles_start", "particles_end", "ore_start", "ore_end",
                         "final_mean_T_K", "discharge_mean_T_K", "gas_in_J", "gas_out_J", "gas_store_J",
                         "particles_gain_J", "discharged_J", "charged_J", "in_flight_J", "radiation_in_J", "energy_residual_J",
                         "her_convection_J", "her_conduction_J", "her_radiation_J", "wall_s"});
  for (const auto& c : cases) {
    const Ledger& E = c.energy;
    const HerLedger& h = c.her_total;
    w.row(c.name, c.burden, c.rate, c.t_end - c.t_discharge, c.discharged, c.discharged_count, c.max_mass,
          c.particles_start, c.particles_end, c.ore_start, c.ore_end, c.T_mean.empty() ? 0.0 : c.T_mean.back(),
          c.mean_discharge_temperature(), E.in, E.out, E.gas_store, E.particles_end - E.particles_start, E.removed,
          E.charged, E.flight_end - E.flight_start, E.radiation, E.residual(), h.convection,
          h.static_conduction + h.collisional + h.pfp, h.radiation, c.wall_s);
  }
}

/// Where the case's bed temperature was heading: analysis::fit_approach on its curve over the
/// last two thirds of the hot gas, so that a case stopped before its steady state says so.
inline std::string steady_summary(const CaseResult& c) {
  std::ostringstream s;
  s << "    steady bed temperature (T_inf - A exp(-t / tau), fitted from a third of the hot gas on): ";
  try {
    const analysis::Approach a = analysis::fit_approach(c.t_gas, c.T_mean, std::max(0.0, c.t_gas.back() / 3));
    s << io::format_number(a.final_value - kelvin, 4) << " +- " << io::format_number(a.uncertainty, 2) << " C, "
      << (std::isnan(a.time_constant) ? std::string("flat (no approach left within its scatter)")
                                      : "tau " + io::format_number(a.time_constant, 3) + " s")
      << ", " << io::format_number(a.remaining(), 3) << " K still to rise (" << io::format_number(a.drift, 2)
      << " K/s at the end): "
      << (a.determined ? "reached within the run's scatter or its time constant"
                       : "NOT reached: the run ended on a ramp, T_inf is an extrapolation; run longer")
      << "\n";
  } catch (const ParameterError& e) {
    s << "not fitted (" << e.what() << ")\n";
  }
  return s.str();
}

/// The human summary of one case.
inline std::string case_summary(const CaseResult& c) {
  std::ostringstream s;
  const Ledger& E = c.energy;
  const double dur = c.t_end - c.t_discharge;
  const double MJ = 1e-6;
  s << "  " << c.label << ":\n"
    << "    bed temperature (mass-weighted, above the floor) " << io::format_number(c.T_mean.front() - kelvin, 4) << " C -> "
    << io::format_number(c.T_mean.back() - kelvin, 4) << " C at t = " << io::format_number(c.t_end, 4) << " s ("
    << io::format_number(c.t_end - c.t_gas_on, 4) << " s of hot gas); central band "
    << io::format_number(c.T_centre.back() - kelvin, 4) << " C, outside it " << io::format_number(c.T_outer.back() - kelvin, 4)
    << " C\n"
    << "    discharge: set " << io::format_number(c.rate, 4) << " kg/s, measured "
    << io::format_number(c.discharged / std::max(dur, 1e-12), 4) << " kg/s (" << c.discharged_count << " spheres, "
    << io::format_number(c.discharged, 5) << " kg of " << io::format_number(c.rate * dur, 5) << " kg set in "
    << io::format_number(dur, 4) << " s; whole spheres: at most " << io::format_number(2 * c.max_mass, 3)
    << " kg short), discharged burden at " << io::format_number(c.mean_discharge_temperature() - kelvin, 4)
    << " C; particles " << c.particles_start << " -> " << c.particles_end << " (ore " << c.ore_start << " -> "
    << c.ore_end << ")\n"
    << "    energy" << (c.replayed ? " of the full CFD-DEM part (to t = " + io::format_number(c.replayed->record_to, 5) + " s)" : std::string())
    << ": gas in - out " << io::format_number(E.net_gas() * MJ, 5) << " MJ + radiation from the particles' "
    << "surroundings " << io::format_number(E.radiation * MJ, 4) << " MJ = gas storage "
    << io::format_number(E.gas_store * MJ, 4)
    << " + particles' gain " << io::format_number((E.particles_end - E.particles_start) * MJ, 4) << " + discharged "
    << io::format_number(E.removed * MJ, 4) << " - charged " << io::format_number(E.charged * MJ, 4) << " + in flight "
    << io::format_number((E.flight_end - E.flight_start) * MJ, 3) << " MJ; residual " << io::format_number(E.residual() * MJ, 3)
    << " MJ (" << io::format_number(100 * E.residual() / std::max(std::abs(E.net_gas()) + std::abs(E.radiation), 1e-300), 3)
    << " %)\n";
  const HerLedger& h = c.her_total;
  const double tot = h.total() > 0 ? h.total() : 1;
  s << "    HER over the case (sum over particles of |Q|): convection " << io::format_number(h.convection * MJ, 4)
    << " MJ (" << io::format_number(100 * h.convection / tot, 3) << " %), conduction "
    << io::format_number((h.static_conduction + h.collisional + h.pfp) * MJ, 4) << " MJ ("
    << io::format_number(100 * (h.static_conduction + h.collisional + h.pfp) / tot, 3) << " %: static "
    << io::format_number(100 * h.static_conduction / tot, 3) << ", collisional "
    << io::format_number(100 * h.collisional / tot, 3) << ", particle-fluid-particle "
    << io::format_number(100 * h.pfp / tot, 3) << "), radiation " << io::format_number(h.radiation * MJ, 4) << " MJ ("
    << io::format_number(100 * h.radiation / tot, 3) << " %)\n"
    << steady_summary(c) << (c.replayed ? replay_summary(*c.replayed) : std::string())
    << "    run time " << io::format_number(c.wall_s, 4) << " s, "
    << io::format_number(c.particle_steps / std::max(c.wall_s, 1e-9), 3) << " particle-steps/s\n";
  return s.str();
}

/// The run's settings in words.
inline std::string settings_summary(const Options& o, const std::string& program) {
  std::ostringstream s;
  s << program << ": preset " << o.preset << ", thermal " << o.thermal << " (ore c_p " << o.ore_heat_capacity
    << ", coal " << o.coal_heat_capacity << " J/(kg K); k " << o.ore_conductivity << ", " << o.coal_conductivity
    << " W/(m K)" << (o.thermal == "thesis" ? ": Table 5.1" : "") << "), gas "
    << (o.gas_law == "ideal" ? "ideal (" : "constant density (") << o.gas_density << " kg/m^3"
    << (o.gas_law == "ideal" ? " at the start temperature)" : ")")
    << "\n"
    << "  " << o.ore << " ore spheres (" << o.ore_diameter * 1e3 << " mm, " << o.ore_density << " kg/m^3) + " << o.coal
    << " coal (" << o.coal_diameter * 1e3 << " mm, " << o.coal_density << " kg/m^3), slot " << o.width << " m x "
    << o.height << " m x " << 4 * o.ore_diameter << " m, gas mesh " << std::lround(o.width / 0.15) << " x "
    << std::lround(o.height / 0.15)
    << "\n  hot gas " << o.inlet_temperature - kelvin << " C at " << o.inlet_velocity << " m/s from t = " << o.gas_start
    << " s (or when the bed has settled), burden and feed at " << o.start_temperature - kelvin << " C, cases end at t = "
    << o.end_time << " s; dt " << o.dt << " s, gas every " << o.coupling_interval << " steps, heat every "
    << o.heat_interval << " steps"
    << (o.budget.choice ? " (error budget " + io::format_number(100 * o.budget.target, 3) + " %: " +
                              io::format_number(o.budget.choice->speedup, 3) + " times faster than the thesis's)"
                        : std::string())
    << "\n";
  return s.str();
}

/// --check-options: the resolved settings, each by its option (examples::print_settings);
/// `extra`: a driver's own (burden_distribution: --burden).
inline void print_settings(std::ostream& out, const CLI::App& app, const Options& o, const std::string& program,
                           const std::vector<std::pair<std::string, std::string>>& extra = {}) {
  using examples::num;
  std::vector<std::pair<std::string, std::string>> values = {
      {"--preset", o.preset}, {"--thermal", o.thermal}, {"--gas-law", o.gas_law},
      {"--ore", std::to_string(o.ore)}, {"--coal", std::to_string(o.coal)}, {"--ore-diameter", num(o.ore_diameter)},
      {"--ore-density", num(o.ore_density)}, {"--ore-conductivity", num(o.ore_conductivity)},
      {"--ore-heat-capacity", num(o.ore_heat_capacity)}, {"--coal-diameter", num(o.coal_diameter)},
      {"--coal-density", num(o.coal_density)}, {"--coal-conductivity", num(o.coal_conductivity)},
      {"--coal-heat-capacity", num(o.coal_heat_capacity)}, {"--emissivity", num(o.emissivity)},
      {"--youngs-modulus", num(o.youngs)}, {"--poisson", num(o.poisson)}, {"--friction", num(o.friction)},
      {"--wall-friction", num(o.wall_friction)}, {"--rolling-friction", num(o.rolling)},
      {"--restitution", num(o.restitution)}, {"--dt", num(o.dt)}, {"--width", num(o.width)},
      {"--height", num(o.height)}, {"--taper", num(o.taper)}, {"--screw-length", num(o.screw)},
      {"--opening", num(o.opening)}, {"--along-screw", num(o.along_screw)}, {"--trough-depth", num(o.trough)},
      {"--headroom", num(o.headroom)}, {"--band-width", num(o.band_width)}, {"--rates", examples::nums(o.rates)},
      {"--start-temperature", num(o.start_temperature)}, {"--inlet-temperature", num(o.inlet_temperature)},
      {"--inlet-velocity", num(o.inlet_velocity)}, {"--inlet-height", num(o.inlet_height)},
      {"--inlet-width", num(o.inlet_width)}, {"--gas-density", num(o.gas_density)},
      {"--gas-viscosity", num(o.gas_viscosity)}, {"--gas-conductivity", num(o.gas_conductivity)},
      {"--gas-heat-capacity", num(o.gas_heat_capacity)}, {"--gas-prandtl", num(o.gas_prandtl)},
      {"--settle-time", num(o.settle_time)}, {"--gas-start", num(o.gas_start)}, {"--end-time", num(o.end_time)},
      {"--sample-every", num(o.sample_every)}, {"--snapshot-every", num(o.snapshot_every)},
      {"--average-window", num(o.average_window)}, {"--coupling-interval", std::to_string(o.coupling_interval)},
      {"--heat-interval", std::to_string(o.heat_interval)}, {"--error-target", num(o.budget.target)}, {"--gas-tolerance", num(o.gas_tolerance)},
      {"--gas-iterations", std::to_string(o.gas_iterations)}, {"--threads", std::to_string(o.threads)},
      {"--seed", std::to_string(o.seed)}, {"--out", o.out}, {"--progress-seconds", num(o.progress_seconds)},
      {"--checkpoint-wall", num(o.checkpoints.wall)}, {"--checkpoint", o.checkpoints.file(o.out)},
      {"--method", o.method}, {"--record-start", num(o.record_start)}, {"--record-length", num(o.record_length)},
      {"--frame-interval", num(o.frame)}, {"--refine", std::to_string(o.refine)},
      {"--replay-substeps", std::to_string(o.replay_substeps)}, {"--replay-order", o.replay_order},
      {"--above", examples::nums(o.above)}, {"--history-every", num(o.history_every)}};
  values.insert(values.end(), extra.begin(), extra.end());
  examples::add_checkpoint_settings(values, o.checkpoints);
  examples::print_settings(out, app, examples::checked_before_pour(program), values, o.budget.chosen());
  if (o.budget.choice) out << o.budget.choice->str();
}

/// Label of rate k: "7.228 kg/s (thesis 18.07)" when the preset scaled the thesis's rate.
inline std::string rate_label(const Options& o, std::size_t k) {
  std::string s = io::format_number(o.rates[k], 4) + " kg/s";
  if (k < o.thesis_rates.size() && std::abs(o.rates[k] - o.thesis_rates[k]) > 1e-9 * o.rates[k])
    s += " (thesis " + io::format_number(o.thesis_rates[k], 4) + ")";
  return s;
}

/// The parsed options as every heat driver settles them: what the run records of them, the error
/// budget a restart keeps, the preset (`thesis_rates`, its end time, the quick preset's), the
/// budget's choice recorded, and a restart's headroom kept (said when it is).
inline void settle_options(const CLI::App& app, Options& o, const std::string& program,
                           std::vector<double> thesis_rates, double thesis_end_time, double quick_end_time) {
  o.run_options = examples::run_options(app);
  o.named = examples::named_options(app);
  examples::error_budget_for_restart(o.budget, o.named, o.checkpoints.restart, program);
  apply_preset(o, std::move(thesis_rates), thesis_end_time, quick_end_time);
  examples::record_error_budget(o.budget, o.run_options);
  if (const std::string room = keep_checkpoint_headroom(o); !room.empty()) std::cout << program << ": " << room << "\n";
}

/// A heat driver's body with the handling every driver shares: a clean stop (Stopped: the
/// checkpoint and its message) exits 0, an error is printed with the program's name and exits 1.
template <class Body>
int guarded_main(const std::string& program, Body&& body) {
  try {
    return body();
  } catch (const Stopped& s) {
    std::cout << "\n" << program << ": " << s.message << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

/// Every rate of the options from copies of one settled bed (`base`): the cases differ by
/// their rate alone, not by the randomness of a pour, and the pour and settle run once.
/// Each rate of --rates from a copy of `base`; `setup` changes each copy before it runs (the
/// sticking study's law).
template <class StudyT>
std::vector<CaseResult> run_rates(const StudyT& base, Run& run, const std::string& burden, const std::string& prefix,
                                  const std::type_identity_t<std::function<void(StudyT&)>>& setup = {}) {
  std::vector<CaseResult> out;
  Checkpoints& ck = *run.checkpoints;
  for (std::size_t k = 0; k < run.o.rates.size(); ++k) {
    CaseResult c;
    c.burden = burden;
    c.rate = run.o.rates[k];
    c.name = prefix + "rate_" + io::format_number(c.rate, 4);
    c.label = (prefix.empty() ? "" : burden + ", ") + rate_label(run.o, k);
    c.folder = run.out + c.name;
    const std::size_t index = run.case_index++;
    if (index < ck.finished.size()) {  // run to its end before the restart
      std::cout << "case " << c.label << ": finished before the restart (its results are in the checkpoint)\n";
      out.push_back(ck.finished[index]);
      run.steps_before += case_steps(run.o, out.back().t_discharge);
      continue;
    }
    StudyT s(base, run.o.rates[k]);
    if (setup) setup(s);
    const bool resume = ck.resumes_case(index);
    if (resume) {
      const io::PrefixedReader r(*ck.restart(), "case.");
      s.load(r);
    }
    out.push_back(run_case(s, run, std::move(c), resume));
    ck.finished.push_back(out.back());
  }
  return out;
}

/// Pour and settle a study, with a progress line; returns the rest measure reached (NaN for a
/// bed that had settled before the restart). `burden` names the bed in the checkpoints.
template <class StudyT>
double pour_and_settle(StudyT& study, const Options& o, const std::string& program, Checkpoints& ck,
                       const std::string& burden) {
  auto& solver = study.solver();
  bool& settled = ck.settled[burden];
  ck.add("bed:" + burden, [&study, &settled, burden](io::CheckpointWriter& w) {
    io::PrefixedWriter pw(w, "bed:" + burden + ".");
    study.save(pw);
    w.section("app:bed:" + burden).put(settled);
  });
  if (const io::CheckpointReader* from = ck.restart(); from && from->has("app:bed:" + burden)) {
    const io::PrefixedReader r(*from, "bed:" + burden + ".");
    study.load(r);
    auto in = from->section("app:bed:" + burden);
    in.get(settled);
    in.finish();
    std::cout << program << ": restarted from " << from->path() << " (" << from->written_by() << "): "
              << (settled ? "the settled bed" : "settling, at t = " + io::format_number(solver.time(), 6) + " s") << "\n";
    if (settled) return std::numeric_limits<double>::quiet_NaN();
  } else {
    try {
      study.pour();
    } catch (const ParameterError& e) {  // found only as they are poured: the cloud's height is random
      if (e.parameter() != "particle count") throw;
      throw ParameterError("ore", "the " + std::to_string(o.ore) + " ore (--ore) and " + std::to_string(o.coal) +
                                      " coal (--coal) spheres are too many for the slot's domain, " +
                                      examples::num(o.headroom) + " m above it (--headroom): " + e.what());
    }
    std::cout << program << ": " << solver.size() << " spheres poured; " << solver.time_step_report().str() << "\n";
  }
  io::Progress progress(static_cast<std::uint64_t>(o.settle_time / o.dt), io::ProgressEvery::wall_seconds(o.progress_seconds));
  ck.started(solver.time(), solver.step_count());
  const double rest = study.settle([&] { progress.update(io::sample(solver)); },
                                   [&] {
                                     ck.between_steps(solver.time(), solver.step_count());
                                     return false;
                                   });
  settled = true;
  std::cout << program << ": settled at t = " << io::format_number(solver.time(), 4) << " s (rest measure "
            << io::format_number(rest, 3) << "), bed top " << io::format_number(bed_top(solver), 3) << " m\n";
  return rest;
}

/// A snapshot of the burden by material (ore blue, coal red).
template <class S>
void write_burden_snapshot(const std::string& path, const S& solver, const scenes::SlotGeometry& g, const std::string& title) {
  io::write_png(path, render_burden(solver, g, title));
}

/// The summary's accuracy block: the error budget's choice (when on), the settings, the run time,
/// and the error the accuracy study (report/accuracy.hpp, docs/accuracy.md) gives these settings
/// for the slot scene's mean bed temperature, solid velocity field and discharged mass.
template <class S>
std::string accuracy_block(const S& solver, const Options& o, double wall_s) {
  return (o.budget.choice ? o.budget.choice->str() : std::string()) +
         analysis::accuracy_summary("slot", {"mean_temperature", "velocity_field", "discharged_mass"}, o.dt,
                                    solver.time_step_report().rayleigh_time, o.coupling_interval, o.heat_interval,
                                    wall_s);
}

}  // namespace heat_study
