// SPDX-License-Identifier: MIT
// burden_distribution: the effect of the burden distribution on heat transfer in the COREX
// reduction-shaft slot, the thesis's chapter 6. 10,000 ore and 8,500 coal spheres (Table 6.1) are
// charged either with the coal in a central band and the ore around it (scenes::CentralBand, in
// the pour and in every recharge) or as a uniform mix, settled once per burden, and each
// discharge rate runs from a copy of that bed with the hot gas on. Writes, in one folder: the mean
// bed temperature against time for every case (bed_temperature.png), the central band against
// the rest (temperature_regions.png), the porosity maps of the two burdens side by side per rate
// (porosity_<rate>.png), the heat exchange rate shares of convection, conduction and radiation
// against time (her_shares_<rate>.png; the thesis's Fig. 6.7), the burden and temperature at the
// end (burden_end.png, temperature_end.png), curves.csv, summary.csv and summary.txt, and per case
// a folder with VTK series and snapshots. `burden_distribution --help` lists every parameter.
// SI units; temperatures also in C.
#include "heat_study.hpp"

namespace {

using namespace heat_study;

std::vector<const CaseResult*> pick(const std::vector<CaseResult>& all, const std::string& burden, double rate) {
  std::vector<const CaseResult*> out;
  for (const auto& c : all)
    if ((burden.empty() || c.burden == burden) && (rate < 0 || c.rate == rate)) out.push_back(&c);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.out = "burden_distribution_out";
  std::string burden = "both";
  CLI::App app{"burden_distribution: central coal against a uniform burden in the COREX reduction-shaft slot (thesis ch. 6)"};
  add_options(app, o);
  app.add_option("--burden", burden, "central (coal in a central band, ore around it), uniform, or both")
      ->capture_default_str();
  app.add_option("--band-width", o.given.band_width,
                 "width of the central coal band, m (default: the coal's share of the burden volume x width, so the "
                 "coal and ore columns rise together), less than the width")
      ->check(examples::positive("m"));
  app.add_option("--rates", o.rates,
                 "discharge rates of both screws together, kg/s, comma-separated (default: the thesis's "
                 "72.3,24.1,20.66 x width / 3 m)")
      ->delimiter(',')->check(examples::positive("kg/s"));
  CLI11_PARSE(app, argc, argv);
  return guarded_main("burden_distribution", [&]() -> int {
    const auto wall0 = std::chrono::steady_clock::now();
    if (burden != "central" && burden != "uniform" && burden != "both")
      throw ParameterError("burden", "parameter 'burden' = '" + burden + "' is not known; allowed: central, uniform, both");
    settle_options(app, o, "burden_distribution", {72.3, 24.1, 20.66}, 650.0, 5.0);
    const scenes::CentralBand band{1, o.band_width, -1};
    band.validate(o.width);
    if (o.check_options) {  // the scenes built as the run builds them (the library's checks too), not poured
      if (burden != "uniform") CentralStudy check(study_settings(o), materials(o), band);
      if (burden != "central") Study check(study_settings(o), materials(o));
      print_settings(std::cout, app, o, "burden_distribution", {{"--burden", burden}});
      return 0;
    }
    std::filesystem::create_directories(o.out);
    std::ostringstream head;
    head << settings_summary(o, "burden_distribution") << "  burden " << burden << "; central coal band "
         << io::format_number(o.band_width, 3) << " m wide (" << io::format_number(100 * o.band_width / o.width, 3)
         << " % of the width; coal is " << io::format_number(100 * coal_volume_share(o), 3)
         << " % of the burden volume)\n";
    const std::string header = head.str();
    std::cout << header;
    const std::string out = o.out + "/";
    const bool central = burden != "uniform", uniform = burden != "central";

    // one settled bed per burden; every rate runs from a copy of it
    Checkpoints checkpoints(o, "burden_distribution");
    std::optional<CentralStudy> base_c;
    std::optional<Study> base_u;
    std::uint64_t total = 0;
    if (central) {
      base_c.emplace(study_settings(o), materials(o), band);
      pour_and_settle(*base_c, o, "burden_distribution (central)", checkpoints, "central");
      write_burden_snapshot(out + "settled_central.png", base_c->solver(), base_c->settings().geometry,
                            "central, t = " + io::format_number(base_c->solver().time(), 3) + " s");
      total += o.rates.size() * case_steps(o, base_c->solver().time());
    }
    if (uniform) {
      base_u.emplace(study_settings(o), materials(o));
      pour_and_settle(*base_u, o, "burden_distribution (uniform)", checkpoints, "uniform");
      write_burden_snapshot(out + "settled_uniform.png", base_u->solver(), base_u->settings().geometry,
                            "uniform, t = " + io::format_number(base_u->solver().time(), 3) + " s");
      total += o.rates.size() * case_steps(o, base_u->solver().time());
    }
    Run run{o, out};
    run.checkpoints = &checkpoints;
    run.band_lo = 0.5 * (o.width - o.band_width);
    run.band_hi = 0.5 * (o.width + o.band_width);
    io::Progress progress(total, io::ProgressEvery::wall_seconds(o.progress_seconds));
    run.progress = &progress;
    std::vector<CaseResult> cases;
    if (central)
      for (auto& c : run_rates(*base_c, run, "central", "central_")) cases.push_back(std::move(c));
    if (uniform)
      for (auto& c : run_rates(*base_u, run, "uniform", "uniform_")) cases.push_back(std::move(c));

    // figures and tables
    const std::string thermal = o.thermal == "thesis" ? "thesis c_p" : "realistic c_p";
    std::vector<const CaseResult*> all = pick(cases, "", -1);
    write_temperature_plot(out + "bed_temperature.png", all,
                           "mean bed temperature, " + thermal + (central && uniform ? ": central (lines), uniform (dots)" : ""),
                           false, central && uniform ? o.rates.size() : 0);
    std::vector<const CaseResult*> first_rate = pick(cases, "", o.rates.front());
    write_temperature_plot(out + "temperature_regions.png", first_rate,
                           "central band (" + io::format_number(o.band_width, 3) + " m) and outside it, " +
                               io::format_number(o.rates.front(), 4) + " kg/s",
                           true);
    for (double r : o.rates) {
      const std::string tag = io::format_number(r, 4);
      const auto both = pick(cases, "", r);
      write_porosity_maps(out + "porosity_" + tag + ".png", both, o,
                          "porosity at the end (last " + io::format_number(o.average_window, 3) + " s), " + tag + " kg/s");
      write_her_plot(out + "her_shares_" + tag + ".png", both,
                     both.size() > 1 ? "HER shares, " + tag + " kg/s: central (lines), uniform (dots)"
                                     : "HER shares, " + both.front()->label);
    }
    std::vector<io::Image> temps, burdens;
    for (const auto& c : cases) {
      temps.push_back(c.final_temperature);
      burdens.push_back(c.final_burden);
    }
    io::write_png(out + "temperature_end.png", hstack(temps, 12));
    io::write_png(out + "burden_end.png", hstack(burdens, 12));
    write_curves_csv(out + "curves.csv", cases);
    write_summary_csv(out + "summary.csv", cases);

    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    double psteps = 0;
    for (const auto& c : cases) psteps += c.particle_steps;
    std::ostringstream s;
    s << "\nburden_distribution summary\n" << header;
    for (const auto& c : cases) s << case_summary(c);
    s << "  total run time " << io::format_number(wall_s, 4) << " s, " << io::format_number(psteps / wall_s, 3)
      << " particle-steps/s (the cases; pours, settling and output included in the time) on "
      << (central ? base_c->solver().threads() : base_u->solver().threads()) << " thread(s), SIMD lanes of "
      << lanes::describe() << "\n"
      << "  output: " << o.out
      << "/ (bed_temperature.png, temperature_regions.png, porosity_<rate>.png, her_shares_<rate>.png, "
         "temperature_end.png, burden_end.png, settled_*.png, curves.csv, summary.csv, summary.txt; per case: "
         "particles.pvd, gas.pvd, walls.vtp, temperature_*.png, history.csv, porosity.csv)\n";
    s << (central ? accuracy_block(base_c->solver(), o, wall_s) : accuracy_block(base_u->solver(), o, wall_s));
    std::cout << s.str();
    std::ofstream(out + "summary.txt") << s.str();
    return 0;
  });
}
