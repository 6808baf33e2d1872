// SPDX-License-Identifier: MIT
// sticking: what temperature-activated sticking does to the hot burden's flow (the thesis's
// subject; issue 23, item 2). The discharge_rate scene (ore and coal, hot gas at the side-wall
// inlets, discharge through the screw tips, recharging on top) is poured and settled once; each
// rate then runs twice from that bed, with the same contact law: once with the sintered bridges'
// strength at zero (no sticking), once with contact::TemperatureBond (a neck grows between touching
// spheres above the critical temperature, after Frenkel, and holds them together with its tensile
// strength). Per case, beside discharge_rate's outputs: sticking.csv (stuck contacts and clusters
// against time), sticking_profile.csv (where the bonds are, by height, with the temperature),
// flow_zones.csv, discharged_particles.csv. In the run folder: sticking.png (the bonds against
// time), sticking_flow.png (the discharge with and without), summary.txt. The bond's constants
// are our design, not a calibration (contact/sintering.hpp): --bond-* set them.
// `sticking --help` lists every parameter. SI units; temperatures also in C.
#include "heat_study.hpp"

namespace {

using namespace burden;

/// discharge_rate's model with a sintering bond in the contact law's cohesion slot.
struct BondedSlot {
  using contact = contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::ConstantRolling,
                               contact::TemperatureBond>;
  using drag = heat_study::HotSlot::drag;
  using grid = heat_study::HotSlot::grid;
  using heat = heat_study::HotSlot::heat;
};
using BondedStudy = scenes::SlotStudy<BondedSlot, scenes::UniformMix>;

struct BondOptions {
  contact::TemperatureBond law;
};

/// The series of a case's sticking.csv / history.csv as (time since the gas, value).
std::pair<std::vector<double>, std::vector<double>> series(const std::string& file, const std::string& column) {
  const io::CsvTable t = io::read_csv(file);
  return {t.numbers("time_since_gas_s"), t.numbers(column)};
}

/// Discharge steadiness: the screws' rate over each sample interval, its mean and coefficient of
/// variation after the first `skip` seconds of gas.
std::string discharge_steadiness(const std::string& dir, double skip) {
  const io::CsvTable t = io::read_csv(dir + "history.csv");
  const auto tg = t.numbers("time_since_gas_s"), m = t.numbers("discharged_mass_kg"), tt = t.numbers("time_s");
  std::vector<double> rate;
  for (std::size_t k = 1; k < tt.size(); ++k)
    if (tg[k - 1] >= skip && tt[k] > tt[k - 1]) rate.push_back((m[k] - m[k - 1]) / (tt[k] - tt[k - 1]));
  if (rate.size() < 2) return "discharge: too few samples";
  double mean = 0, var = 0;
  for (double r : rate) mean += r;
  mean /= double(rate.size());
  for (double r : rate) var += (r - mean) * (r - mean);
  const double cv = std::sqrt(var / double(rate.size() - 1)) / mean;
  return "discharge " + io::format_number(mean, 4) + " kg/s, varying by " + io::format_number(100 * cv, 3) +
         " % (coefficient of variation over " + std::to_string(rate.size()) + " samples)";
}

/// The solid's descent speed (mm/s) across the slot in the cell row at half the bed's height, from
/// a case's porosity.csv (the last window's mean field).
std::pair<std::vector<double>, std::vector<double>> descent_profile(const std::string& file, double bed) {
  const io::CsvTable t = io::read_csv(file);
  const auto y = t.numbers("y_m"), x = t.numbers("x_m"), vy = t.numbers("vy_m_s");
  double best = INFINITY, row = 0;
  for (double yy : y)
    if (std::abs(yy - 0.5 * bed) < best) {
      best = std::abs(yy - 0.5 * bed);
      row = yy;
    }
  std::vector<double> xs, vs;
  for (std::size_t k = 0; k < y.size(); ++k)
    if (y[k] == row && std::isfinite(vy[k])) {
      xs.push_back(x[k]);
      vs.push_back(-1e3 * vy[k]);
    }
  return {xs, vs};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace heat_study;
  Options o;
  BondOptions b;
  o.out = "sticking_out";
  CLI::App app{"sticking: what temperature-activated sticking does to the hot burden's flow (the thesis's subject)"};
  add_options(app, o);
  add_rate_options(app, o, "the thesis's 18.07 x width / 3 m; each runs without and with the bonds");
  app.add_option("--bond-temperature", b.law.critical_temperature,
                 "T_c, K: necks grow only above it (950 C: where the sticking index of pellets rises, thesis ch. 2)")
      ->check(examples::positive("K"))->capture_default_str();
  app.add_option("--bond-rate", b.law.rate_prefactor, "K_c, m/s: x^2 = 2 R* K_c t at T_c")
      ->check(examples::positive("m/s"))->capture_default_str();
  app.add_option("--bond-activation", b.law.activation_energy, "Q, J/mol, of the Arrhenius viscosity")
      ->check(examples::non_negative("J/mol"))->capture_default_str();
  app.add_option("--bond-strength", b.law.bond_strength, "sigma_b, Pa: the bridge holds sigma_b pi x^2")
      ->check(examples::positive("Pa"))->capture_default_str();
  app.add_option("--bond-max-neck", b.law.max_neck_ratio, "the largest neck over 2 R*, in (0, 1]")
      ->check(examples::allowed(Range::left_open(0.0, 1.0)))->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return guarded_main("sticking", [&]() -> int {
    const auto wall0 = std::chrono::steady_clock::now();
    settle_options(app, o, "sticking", {18.07}, 120.0, 12.0);
    b.law.validate();
    contact::TemperatureBond off = b.law;
    off.bond_strength = 0.0;  // the necks grow, but hold nothing: the reference flow
    BondedSlot::contact law_on, law_off;
    law_on.cohesion = b.law;
    law_off.cohesion = off;
    if (o.check_options) {
      BondedStudy check(study_settings(o), materials(o), {}, law_on);
      print_settings(std::cout, app, o, "sticking",
                     {{"--bond-temperature", examples::num(b.law.critical_temperature)},
                      {"--bond-rate", examples::num(b.law.rate_prefactor)},
                      {"--bond-activation", examples::num(b.law.activation_energy)},
                      {"--bond-strength", examples::num(b.law.bond_strength)},
                      {"--bond-max-neck", examples::num(b.law.max_neck_ratio)}});
      return 0;
    }
    std::filesystem::create_directories(o.out);
    std::ostringstream hs;
    hs << settings_summary(o, "sticking") << "  bonds: T_c " << io::format_number(b.law.critical_temperature - kelvin, 4)
       << " C, K_c " << b.law.rate_prefactor << " m/s, Q " << b.law.activation_energy << " J/mol, sigma_b "
       << b.law.bond_strength << " Pa, neck at most " << b.law.max_neck_ratio << " x 2 R*\n";
    const std::string header = hs.str();
    std::cout << header;

    Checkpoints checkpoints(o, "sticking");
    BondedStudy base(study_settings(o), materials(o), {}, law_off);  // cold: no neck grows while it settles
    pour_and_settle(base, o, "sticking", checkpoints, "uniform");
    const std::string out = o.out + "/";
    Run run{o, out};
    run.checkpoints = &checkpoints;
    run.band_lo = 0.5 * (o.width - o.band_width);
    run.band_hi = 0.5 * (o.width + o.band_width);
    io::Progress progress(2 * o.rates.size() * case_steps(o, base.solver().time()),
                          io::ProgressEvery::wall_seconds(o.progress_seconds));
    run.progress = &progress;
    const auto none = run_rates(base, run, "no sticking", "no_bonds_", [&](BondedStudy& s) { s.solver().set_law(law_off); });
    const auto bonded = run_rates(base, run, "sticking", "bonds_", [&](BondedStudy& s) { s.solver().set_law(law_on); });

    // the bonds against time; the descent across the slot with and without them (the screws take
    // their set rate either way: what sticking changes is how the bed above them moves)
    io::LinePlot sp(860, 520);
    sp.title("temperature-activated sticking").x_label("time since the hot gas (s)").y_label("share of the spheres (%)");
    io::LinePlot fl(860, 520);
    fl.title("descent speed across the slot at mid-bed, last " + io::format_number(o.average_window, 3) + " s")
        .x_label("x (m)")
        .y_label("descent speed (mm/s)");
    std::ostringstream s;
    s << "\nsticking summary\n" << header;
    for (std::size_t k = 0; k < o.rates.size(); ++k) {
      const CaseResult& a = none[k];
      const CaseResult& c = bonded[k];
      auto [t, in] = series(c.folder + "/sticking.csv", "particles_in_clusters");
      const auto [t2, n] = series(c.folder + "/sticking.csv", "particles");
      auto [t3, wall] = series(c.folder + "/sticking.csv", "stuck_wall_contacts");
      for (std::size_t i = 0; i < in.size(); ++i) {
        in[i] = n[i] > 0 ? 100.0 * in[i] / n[i] : 0.0;
        wall[i] = n[i] > 0 ? 100.0 * wall[i] / n[i] : 0.0;
      }
      sp.add(c.label + ": in clusters", t, in);
      sp.add(c.label + ": bonded to a wall", t3, wall);
      for (const CaseResult* r : {&a, &c}) {
        const auto [x, v] = descent_profile(r->folder + "/porosity.csv", bed_height(o));
        fl.add(r->label, x, v, io::Style::line_and_markers);
      }
      s << case_summary(a) << case_summary(c);
      const double skip = 0.25 * (o.end_time - c.t_gas_on);
      s << "  " << a.label << ": " << discharge_steadiness(a.folder + "/", skip) << "\n";
      s << "  " << c.label << ": " << discharge_steadiness(c.folder + "/", skip) << "\n";
    }
    sp.write(out + "sticking.png");
    fl.write(out + "sticking_flow.png");
    std::vector<CaseResult> cases = none;
    cases.insert(cases.end(), bonded.begin(), bonded.end());
    write_summary_csv(out + "summary.csv", cases);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    s << "  total run time " << io::format_number(wall_s, 4) << " s on " << base.solver().threads() << " thread(s), SIMD lanes of " << lanes::describe() << "\n"
      << "  output: " << o.out
      << "/ (sticking.png, sticking_flow.png, summary.csv, summary.txt; per case: sticking.csv, "
         "sticking_profile.csv, flow_zones.csv, discharged_particles.csv, history.csv, particles.pvd, gas.pvd)\n";
    s << accuracy_block(base.solver(), o, wall_s);
    std::cout << s.str();
    std::ofstream(out + "summary.txt") << s.str();
    return 0;
  });
}
