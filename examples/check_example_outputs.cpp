// SPDX-License-Identifier: MIT
// check_example_outputs: the CI check of an example's output folder (examples/CMakeLists.txt runs
// each example with --preset tiny, then this). Exit status 0 when every check passes.
//
//   check_example_outputs DIR [--csv FILE COL,COL,...] [--png GLOB] [--vtk GLOB] [--pvd FILE]
//                             [--summary FILE] [--energy] [--tracers] [--close-to REF REL [--except COL,...]]
//
// --csv      FILE exists, has a header naming every COL and at least one row, and each of those
//            columns holds a finite number in every row (no nan, no inf, no text);
// --png      every file matching GLOB ('*' in the file name only; at least one) starts with the
//            PNG signature and an IHDR chunk and ends with IEND;
// --vtk      every file matching GLOB holds "<VTKFile" and "</VTKFile>";
// --pvd      the ParaView collection lists at least one dataset, and each exists and is VTK;
// --summary  one row per case, checked for
//            - the discharged mass against the set rate: M = set_rate_kg_s x discharge_s to 2 %,
//              or, for runs too short for 2 % (the tiny preset: a few kg, spheres of up to 0.49 kg),
//              the screws' count-quantised expectation: each screw removes whole spheres while its
//              budget (rate x time) covers the next one, so a screw whose trough never ran dry ends
//              less than one sphere short: M in (set x time - 2 max_particle_kg, set x time];
//            - particles_start == particles_end (every discharged sphere charged again), and the
//              same for ore_start / ore_end where present;
// --energy   (with --summary) |energy_residual_J| <= 1e-6 x (|gas_in_J - gas_out_J| + |radiation_in_J|):
//            the energy ledger of the heat examples closes (it does to round-off).
// --tracers  tracers.csv against residence.csv and summary.csv (rs_slot): two ways of counting the
//            settled bed's spheres that left, by id lookup and by the screws' removal events, must
//            agree: at the last time, region "all" marks particles_start spheres and has as many
//            left as residence.csv has initial-fill rows; in every row left + still <= marked.
// --close-to every file under folder REF (but checkpoint.bin and summary.*) is under DIR too; each
//            CSV file of REF has DIR's shape and agrees cell by cell, numbers to REL relative
//            (|a - b| <= REL max(|a|, |b|, the column's largest |value|)), text exactly; each .pvd
//            is byte for byte the same; --except names columns left out (how the run went, not
//            what it found: a load imbalance). For runs that agree to round-off, not bit for bit (a restart on MPI ranks).
// SI units throughout (kg, s, J).
#include <burden/io/csv.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
int failures = 0;

void report(bool ok, const std::string& what) {
  std::cout << (ok ? "ok:   " : "FAIL: ") << what << "\n";
  if (!ok) ++failures;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A CSV file (io::read_csv); false when it cannot be read.
bool read_table(const fs::path& p, burden::io::CsvTable& t) {
  try {
    t = burden::io::read_csv(p.string());
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

/// The whole cell is a number (nan and inf included).
bool number_cell(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return !s.empty() && end == s.c_str() + s.size();
}

bool finite_number(const std::string& s, double& v) { return number_cell(s, v) && std::isfinite(v); }

std::vector<fs::path> glob(const fs::path& dir, const std::string& pattern) {
  const fs::path pat(pattern);
  const fs::path base = dir / pat.parent_path();
  const std::string name = pat.filename().string();
  const auto star = name.find('*');
  std::vector<fs::path> out;
  if (star == std::string::npos) {
    if (fs::exists(base / name)) out.push_back(base / name);
    return out;
  }
  const std::string pre = name.substr(0, star), post = name.substr(star + 1);
  if (!fs::is_directory(base)) return out;
  for (const auto& e : fs::directory_iterator(base)) {
    const std::string n = e.path().filename().string();
    if (n.size() >= pre.size() + post.size() && n.compare(0, pre.size(), pre) == 0 &&
        n.compare(n.size() - post.size(), post.size(), post) == 0)
      out.push_back(e.path());
  }
  return out;
}

void check_csv(const fs::path& dir, const std::string& file, const std::string& cols) {
  burden::io::CsvTable t;
  if (!read_table(dir / file, t)) return report(false, file + ": cannot read");
  report(!t.rows.empty(), file + ": " + std::to_string(t.rows.size()) + " rows");
  std::stringstream ss(cols);
  std::string c;
  while (std::getline(ss, c, ',')) {
    const int k = t.find(c);
    if (k < 0) { report(false, file + ": no column '" + c + "'"); continue; }
    std::size_t bad = 0;
    std::string first;
    for (const auto& r : t.rows) {
      double v;
      if (static_cast<std::size_t>(k) >= r.size() || !finite_number(r[static_cast<std::size_t>(k)], v)) {
        if (!bad++) first = static_cast<std::size_t>(k) < r.size() ? r[static_cast<std::size_t>(k)] : "(missing)";
      }
    }
    report(bad == 0, file + ": column '" + c + "' finite in every row" +
                         (bad ? " (" + std::to_string(bad) + " not, e.g. '" + first + "')" : ""));
  }
}

void check_png(const fs::path& dir, const std::string& pattern) {
  const auto files = glob(dir, pattern);
  report(!files.empty(), pattern + ": " + std::to_string(files.size()) + " PNG file(s)");
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (const auto& f : files) {
    const std::string b = read_file(f);
    bool ok = b.size() > 33;
    for (int k = 0; ok && k < 8; ++k) ok = static_cast<unsigned char>(b[static_cast<std::size_t>(k)]) == sig[k];
    ok = ok && b.compare(12, 4, "IHDR") == 0 && b.compare(b.size() - 8, 4, "IEND") == 0;
    if (!ok) report(false, f.string() + ": not a complete PNG");
  }
}

bool vtk_ok(const fs::path& f) {
  const std::string b = read_file(f);
  return b.find("<VTKFile") != std::string::npos && b.find("</VTKFile>") != std::string::npos;
}

void check_vtk(const fs::path& dir, const std::string& pattern) {
  const auto files = glob(dir, pattern);
  report(!files.empty(), pattern + ": " + std::to_string(files.size()) + " VTK file(s)");
  for (const auto& f : files)
    if (!vtk_ok(f)) report(false, f.string() + ": no <VTKFile> ... </VTKFile>");
}

void check_pvd(const fs::path& dir, const std::string& file) {
  const fs::path p = dir / file;
  const std::string b = read_file(p);
  if (b.find("<VTKFile") == std::string::npos) return report(false, file + ": not a VTK collection");
  std::size_t n = 0, bad = 0, at = 0;
  while ((at = b.find("file=\"", at)) != std::string::npos) {
    at += 6;
    const std::size_t end = b.find('"', at);
    const fs::path ds = p.parent_path() / b.substr(at, end - at);
    ++n;
    if (!fs::exists(ds) || !vtk_ok(ds)) ++bad;
    at = end;
  }
  report(n > 0 && bad == 0, file + ": " + std::to_string(n) + " datasets listed, " + std::to_string(bad) + " missing or bad");
}

void check_summary(const fs::path& dir, const std::string& file, bool energy) {
  burden::io::CsvTable t;
  if (!read_table(dir / file, t)) return report(false, file + ": cannot read");
  report(!t.rows.empty(), file + ": " + std::to_string(t.rows.size()) + " case(s)");
  auto get = [&](const std::vector<std::string>& r, const std::string& name, double& v) {
    const int k = t.find(name);
    return k >= 0 && static_cast<std::size_t>(k) < r.size() && finite_number(r[static_cast<std::size_t>(k)], v);
  };
  for (const auto& r : t.rows) {
    const std::string name = t.find("case") >= 0 ? r[static_cast<std::size_t>(t.find("case"))] : "?";
    double rate, time, mass, mmax, n0, n1;
    if (!get(r, "set_rate_kg_s", rate) || !get(r, "discharge_s", time) || !get(r, "discharged_kg", mass) ||
        !get(r, "max_particle_kg", mmax) || !get(r, "particles_start", n0) || !get(r, "particles_end", n1)) {
      report(false, file + " '" + name + "': a discharge column is missing or not a number");
      continue;
    }
    const double set = rate * time;
    const bool within_2 = std::abs(mass - set) <= 0.02 * set;
    // The screws take whole spheres, never ahead of the set rate. A replay (--method recurrence,
    // its case folder holds replay.csv) discharges at the rate its recording measured, whose own
    // whole-sphere quantisation it carries on over the replay: above the set rate too.
    const bool replayed = std::filesystem::exists(dir / name / "replay.csv");
    const bool quantised = (replayed ? mass < set + 2 * mmax + 1e-12 : mass <= set * (1 + 1e-12) + 1e-12) &&
                           mass > set - 2 * mmax - 1e-12;
    char b[320];
    std::snprintf(b, sizeof b, "discharged %.4f kg against %.4f kg set (%.3g kg/s x %.4g s): %+.2f %%, %s", mass, set,
                  rate, time, set > 0 ? 100 * (mass - set) / set : 0.0,
                  within_2    ? "within 2 %"
                  : quantised ? (replayed ? "within the recording's whole-sphere quantisation (2 spheres, a replay)"
                                          : "within the whole-sphere quantisation (2 spheres)")
                              : "off");
    report(set > 0 && (within_2 || quantised), file + " '" + name + "': " + b);
    report(n0 == n1 && n0 > 0, file + " '" + name + "': particles " + std::to_string(std::llround(n0)) + " -> " +
                                   std::to_string(std::llround(n1)));
    double o0, o1;
    if (get(r, "ore_start", o0) && get(r, "ore_end", o1))
      report(o0 == o1, file + " '" + name + "': ore " + std::to_string(std::llround(o0)) + " -> " +
                           std::to_string(std::llround(o1)));
    if (energy) {
      double in, out, rad, res;
      if (!get(r, "gas_in_J", in) || !get(r, "gas_out_J", out) || !get(r, "radiation_in_J", rad) ||
          !get(r, "energy_residual_J", res)) {
        report(false, file + " '" + name + "': an energy column is missing or not a number");
        continue;
      }
      const double scale = std::abs(in - out) + std::abs(rad);
      std::snprintf(b, sizeof b, "energy residual %.3g J of %.4g J (%.2g)", res, scale, scale > 0 ? res / scale : 0.0);
      report(scale > 0 && std::abs(res) <= 1e-6 * scale, file + " '" + name + "': " + b);
    }
  }
}

/// Two numbers within `rel` of the larger or of the column's largest magnitude `scale` (a value
/// near zero in a column of large ones differs by the column's round-off), or two equal texts.
bool cells_agree(const std::string& a, const std::string& b, double rel, double scale) {
  if (a == b) return true;
  double x, y;
  if (!number_cell(a, x) || !number_cell(b, y)) return false;
  if (std::isnan(x) && std::isnan(y)) return true;
  return std::abs(x - y) <= rel * std::max({std::abs(x), std::abs(y), scale});
}

std::string format_g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void check_tracers(const fs::path& dir) {
  burden::io::CsvTable tr, res, sum;
  if (!read_table(dir / "tracers.csv", tr) || !read_table(dir / "residence.csv", res) ||
      !read_table(dir / "summary.csv", sum))
    return report(false, "--tracers: tracers.csv, residence.csv or summary.csv cannot be read");
  const int region = tr.find("region"), marked = tr.find("marked"), left = tr.find("left"), still = tr.find("still");
  const int initial = res.find("initial_fill"), start = sum.find("particles_start");
  if (region < 0 || marked < 0 || left < 0 || still < 0 || initial < 0 || start < 0 || sum.rows.empty())
    return report(false, "--tracers: a column is missing");
  auto num = [](const std::vector<std::string>& r, int k) {
    double v = NAN;
    if (static_cast<std::size_t>(k) < r.size()) number_cell(r[static_cast<std::size_t>(k)], v);
    return v;
  };
  std::size_t bad = 0;
  const std::vector<std::string>* last_all = nullptr;
  for (const auto& r : tr.rows) {
    if (!(num(r, left) + num(r, still) <= num(r, marked))) ++bad;
    if (static_cast<std::size_t>(region) < r.size() && r[static_cast<std::size_t>(region)] == "all") last_all = &r;
  }
  report(bad == 0, "tracers.csv: left + still <= marked in every row" + (bad ? " (" + std::to_string(bad) + " not)" : ""));
  if (!last_all) return report(false, "tracers.csv: no row of region 'all'");
  std::size_t initial_left = 0;
  for (const auto& r : res.rows) initial_left += num(r, initial) == 1 ? 1 : 0;
  const double m = num(*last_all, marked), l = num(*last_all, left), n0 = num(sum.rows[0], start);
  report(m == n0, "tracers.csv: " + format_g(m) + " spheres marked, " + format_g(n0) + " in the settled bed");
  report(l == double(initial_left), "tracers.csv: " + format_g(l) + " of them left by id, " +
                                         std::to_string(initial_left) + " by the screws' removals (residence.csv)");
}

void check_close_to(const fs::path& dir, const fs::path& ref, double rel, const std::vector<std::string>& except) {
  if (!fs::is_directory(ref)) return report(false, "--close-to: no folder '" + ref.string() + "'");
  std::size_t files = 0, missing = 0, csvs = 0, pvds = 0;
  for (const auto& e : fs::recursive_directory_iterator(ref)) {
    if (!e.is_regular_file()) continue;
    const fs::path relp = fs::relative(e.path(), ref);
    const std::string name = relp.filename().string();
    if (name == "checkpoint.bin" || name.rfind("summary.", 0) == 0) continue;
    ++files;
    const fs::path mine = dir / relp;
    if (!fs::exists(mine)) {
      ++missing;
      report(false, relp.string() + ": in " + ref.string() + " but not here");
      continue;
    }
    if (relp.extension() == ".pvd") {
      ++pvds;
      if (read_file(e.path()) != read_file(mine)) report(false, relp.string() + ": differs from " + ref.string() + "'s");
    } else if (relp.extension() == ".csv") {
      ++csvs;
      burden::io::CsvTable a, b;
      if (!read_table(e.path(), a) || !read_table(mine, b)) {
        report(false, relp.string() + ": cannot read");
        continue;
      }
      if (a.header != b.header || a.rows.size() != b.rows.size()) {
        report(false, relp.string() + ": " + std::to_string(b.rows.size()) + " rows here, " +
                          std::to_string(a.rows.size()) + " in " + ref.string() + " (or another header)");
        continue;
      }
      std::vector<double> scale(a.header.size(), 0.0);  // each column's largest finite magnitude
      for (const auto* t : {&a, &b})
        for (const auto& row : t->rows)
          for (std::size_t c = 0; c < std::min(row.size(), scale.size()); ++c) {
            double v;
            if (number_cell(row[c], v) && std::isfinite(v)) scale[c] = std::max(scale[c], std::abs(v));
          }
      std::size_t bad = 0;
      std::string first;
      for (std::size_t r = 0; r < a.rows.size(); ++r) {
        const auto& ra = a.rows[r];
        const auto& rb = b.rows[r];
        for (std::size_t c = 0; c < std::max(ra.size(), rb.size()); ++c) {
          const std::string va = c < ra.size() ? ra[c] : "(missing)", vb = c < rb.size() ? rb[c] : "(missing)";
          if (c < a.header.size() && std::find(except.begin(), except.end(), a.header[c]) != except.end()) continue;
          if (cells_agree(va, vb, rel, c < scale.size() ? scale[c] : 0.0)) continue;
          if (!bad++) first = "row " + std::to_string(r + 1) + ", column " + std::to_string(c + 1) + ": " + vb + " here, " + va;
        }
      }
      if (bad) report(false, relp.string() + ": " + std::to_string(bad) + " cells differ beyond " + format_g(rel) + " (" + first + ")");
    }
  }
  report(files > 0 && missing == 0, "--close-to " + ref.string() + ": " + std::to_string(files) + " files, " +
                                        std::to_string(missing) + " missing here; " + std::to_string(csvs) +
                                        " CSV files compared to " + format_g(rel) + " relative, " +
                                        std::to_string(pvds) + " .pvd files byte for byte");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: check_example_outputs DIR [--csv FILE COLS] [--png GLOB] [--vtk GLOB] [--pvd FILE] "
                 "[--summary FILE] [--energy] [--tracers] [--close-to REF REL [--except COL,...]]\n";
    return 2;
  }
  const fs::path dir(argv[1]);
  if (!fs::is_directory(dir)) {
    std::cerr << "check_example_outputs: no folder '" << dir.string() << "'\n";
    return 1;
  }
  std::string summary, close_ref;
  double close_rel = 0;
  std::vector<std::string> close_except;
  bool energy = false, tracers = false;
  for (int k = 2; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) {
        std::cerr << "check_example_outputs: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++k];
    };
    if (a == "--csv") {
      const std::string f = next();
      check_csv(dir, f, next());
    } else if (a == "--png") {
      check_png(dir, next());
    } else if (a == "--vtk") {
      check_vtk(dir, next());
    } else if (a == "--pvd") {
      check_pvd(dir, next());
    } else if (a == "--summary") {
      summary = next();
    } else if (a == "--energy") {
      energy = true;
    } else if (a == "--tracers") {
      tracers = true;
    } else if (a == "--close-to") {
      close_ref = next();
      const std::string rel = next();
      if (!finite_number(rel, close_rel) || close_rel < 0) {
        std::cerr << "check_example_outputs: --close-to " << close_ref << " needs a relative tolerance >= 0, not '" << rel
                  << "'\n";
        return 2;
      }
    } else if (a == "--except") {
      std::stringstream cols(next());
      for (std::string c; std::getline(cols, c, ',');) close_except.push_back(c);
    } else {
      std::cerr << "check_example_outputs: unknown argument '" << a << "'\n";
      return 2;
    }
  }
  if (!summary.empty()) check_summary(dir, summary, energy);
  if (tracers) check_tracers(dir);
  if (!close_ref.empty()) check_close_to(dir, close_ref, close_rel, close_except);
  std::cout << (failures ? std::to_string(failures) + " check(s) failed\n" : "all checks passed\n");
  return failures ? 1 : 0;
}
