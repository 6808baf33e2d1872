// SPDX-License-Identifier: MIT
// discharge_rate: heat transfer in the COREX reduction-shaft slot at four discharge rates, the
// thesis's chapter 5. An ore and coal burden (Table 5.1) is poured and settled once; each rate
// runs from a copy of that bed: discharge through the screw tips, the discharged burden charged
// again on top at 25 C, hot gas (1000 C, 10.2 m/s) at the two side-wall inlets. Writes, in one
// folder: the mean bed temperature against time for every rate (bed_temperature.png, the rates'
// differences in bed_temperature_spread.png, curves.csv), the final temperature snapshots side by
// side (temperature_end.png), the porosity maps at the end (porosity.png), the heat exchange rate
// shares (her_shares.png), and per rate a folder with VTK series (particles with their
// temperature, gas) and temperature snapshots; summary.txt and summary.csv close the run
// (discharge measured against set, the energy balance, the heat exchange rate by mechanism).
// `discharge_rate --help` lists every parameter. SI units; temperatures also in C.
#include "heat_study.hpp"

int main(int argc, char** argv) {
  using namespace heat_study;
  Options o;
  o.out = "discharge_rate_out";
  CLI::App app{"discharge_rate: heat transfer in the COREX reduction-shaft slot at several discharge rates (thesis ch. 5)"};
  add_options(app, o);
  add_rate_options(app, o, "the thesis's 18.07,16.07,15.22,13.77 x width / 3 m");
  CLI11_PARSE(app, argc, argv);
  return guarded_main("discharge_rate", [&]() -> int {
    const auto wall0 = std::chrono::steady_clock::now();
    settle_options(app, o, "discharge_rate", {18.07, 16.07, 15.22, 13.77}, 1000.0, 6.0);
    if (o.check_options) {  // the scene built as the run builds it (the library's checks too), not poured
      Study check(study_settings(o), materials(o));
      print_settings(std::cout, app, o, "discharge_rate");
      return 0;
    }
    std::filesystem::create_directories(o.out);
    const std::string header = settings_summary(o, "discharge_rate");
    std::cout << header;

    Checkpoints checkpoints(o, "discharge_rate");
    Study base(study_settings(o), materials(o));
    pour_and_settle(base, o, "discharge_rate", checkpoints, "uniform");
    const std::string out = o.out + "/";
    write_burden_snapshot(out + "settled.png", base.solver(), base.settings().geometry,
                          "t = " + io::format_number(base.solver().time(), 3) + " s: ore blue, coal red");

    Run run{o, out};
    run.checkpoints = &checkpoints;
    run.band_lo = 0.5 * (o.width - o.band_width);
    run.band_hi = 0.5 * (o.width + o.band_width);
    io::Progress progress(o.rates.size() * case_steps(o, base.solver().time()),
                          io::ProgressEvery::wall_seconds(o.progress_seconds));
    run.progress = &progress;
    const std::vector<CaseResult> cases = run_rates(base, run, "uniform", "");

    // figures and tables of the run
    std::vector<const CaseResult*> all;
    std::vector<io::Image> finals;
    for (const auto& c : cases) {
      all.push_back(&c);
      finals.push_back(c.final_temperature);
    }
    const std::string thermal = o.thermal == "thesis" ? "thesis c_p" : "realistic c_p";
    write_temperature_plot(out + "bed_temperature.png", all,
                           "mean bed temperature (mass-weighted) at each discharge rate, " + thermal);
    if (cases.size() > 1) {  // the rates' differences, which a short run leaves small
      io::LinePlot spread(960, 620);
      spread.title("mean bed temperature minus its average over the rates")
          .x_label("time since the hot gas was switched on (s)")
          .y_label("difference (K)")
          .legend(io::Corner::top_left);
      for (std::size_t k = 0; k < cases.size(); ++k) {
        io::Series s;
        s.name = cases[k].label;
        for (std::size_t i = 0; i < cases[k].t_gas.size(); ++i) {
          double mean = 0;
          for (const auto& c : cases) mean += c.T_mean[std::min(i, c.T_mean.size() - 1)];
          s.x.push_back(cases[k].t_gas[i]);
          s.y.push_back(cases[k].T_mean[i] - mean / double(cases.size()));
        }
        spread.add(s);
      }
      spread.write(out + "bed_temperature_spread.png");
    }
    write_curves_csv(out + "curves.csv", cases);
    write_porosity_maps(out + "porosity.png", all, o,
                        "porosity at the end, averaged over the last " + io::format_number(o.average_window, 3) + " s");
    io::write_png(out + "temperature_end.png", hstack(finals, 12));
    if (all.size() > 1)
      write_her_plot(out + "her_shares.png", {all.front(), all.back()},
                     "HER shares: " + io::format_number(all.front()->rate, 4) + " kg/s (lines), " +
                         io::format_number(all.back()->rate, 4) + " kg/s (dots)");
    else
      write_her_plot(out + "her_shares.png", all, "HER shares: " + all.front()->label);
    write_summary_csv(out + "summary.csv", cases);

    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    double psteps = 0;
    for (const auto& c : cases) psteps += c.particle_steps;
    std::ostringstream s;
    s << "\ndischarge_rate summary\n" << header;
    s << "  settled at t = " << io::format_number(cases.front().t_discharge, 4) << " s; " << cases.size()
      << " rates, each from a copy of that bed\n";
    for (const auto& c : cases) s << case_summary(c);
    s << "  total run time " << io::format_number(wall_s, 4) << " s, " << io::format_number(psteps / wall_s, 3)
      << " particle-steps/s (the cases; pour, settle and output included in the time) on " << base.solver().threads()
      << " thread(s), SIMD lanes of " << lanes::describe() << "\n"
      << "  output: " << o.out
      << "/ (bed_temperature.png, curves.csv, porosity.png, temperature_end.png, her_shares.png, settled.png, "
         "summary.csv, summary.txt; per rate: particles.pvd, gas.pvd, walls.vtp, temperature_*.png, history.csv, "
         "porosity.csv)\n";
    s << accuracy_block(base.solver(), o, wall_s);
    std::cout << s.str();
    std::ofstream(out + "summary.txt") << s.str();
    return 0;
  });
}
