// SPDX-License-Identifier: MIT
// checkpoint_options.hpp: the checkpoint options every example driver takes (--checkpoint-every,
// --checkpoint-wall, --checkpoint, --restart), parsed once here; what a restart restores is each
// driver's own and is said in its --restart help. Times in s.
#pragma once
#include <CLI/CLI.hpp>

#include <burden/core/error.hpp>
#include <burden/io/checkpoint.hpp>

#include "option_checks.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace examples {

struct CheckpointOptions {
  std::string every;    ///< "0.5" (simulated s) or "2000steps"; empty: none
  double wall = 0;      ///< wall-clock s between checkpoints; 0: none
  std::string path;     ///< the file; empty: <out>/checkpoint.bin
  std::string restart;  ///< a checkpoint to go on from; empty: a fresh run

  std::string file(const std::string& out) const {
    return path.empty() ? (std::filesystem::path(out) / "checkpoint.bin").string() : path;
  }
  /// When to write, from --checkpoint-every and --checkpoint-wall (throws naming a malformed one).
  burden::io::CheckpointPolicy policy() const {
    burden::io::CheckpointPolicy p;
    if (!every.empty()) p.set_every(every);
    p.every_wall = wall;
    return p;
  }
};

/// A run's options as (name, value) pairs, sorted by name: what a checkpoint records so that a
/// restart goes on with the run it was written by.
using OptionValues = std::vector<std::pair<std::string, std::string>>;

/// The options that decide a run's results, each as given or its default: every option of `app`
/// but those that only say how the run goes (--threads, --progress-seconds, the checkpoint
/// options, --check-options, and the driver's own `also_free`). Numbers are written back in one form ("20" and
/// "2e1" are alike); a list's elements are joined by commas.
inline OptionValues run_options(const CLI::App& app, const std::set<std::string>& also_free = {}) {
  static const std::set<std::string> how_it_runs = {"--help",           "--threads",        "--progress-seconds",
                                                    "--checkpoint-every", "--checkpoint-wall", "--checkpoint",
                                                    "--restart",        "--check-options"};
  const auto canonical = [](const std::string& v) {
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || end != v.c_str() + v.size()) return v;
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", x);
    return std::string(b);
  };
  OptionValues out;
  for (const CLI::Option* opt : app.get_options()) {
    const std::string name = opt->get_name();
    if (name.empty() || how_it_runs.count(name) || also_free.count(name)) continue;
    std::string value;
    if (opt->count() > 0) {
      for (const std::string& r : opt->results()) value += (value.empty() ? "" : ",") + canonical(r);
    } else {
      value = canonical(opt->get_default_str());
    }
    out.emplace_back(name, value);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The run's options into a checkpoint (section "app:options").
inline void save_run_options(burden::io::CheckpointWriter& w, const OptionValues& mine) {
  w.section("app:options").put(mine);
}

/// A restart from `r` with the options `mine`: refuses (ParameterError naming the first option
/// that differs, with every difference in the message) when the checkpoint was written with
/// other options: the running part would go on with the checkpoint's (its times, its rates) and
/// the rest with these, a mix of two runs. Options only one side knows (another build) are not
/// compared. A checkpoint written before the record: says so and goes on unchecked.
inline void check_run_options(const burden::io::CheckpointReader& r, const OptionValues& mine,
                              const std::string& program,
                              const std::string& free = "--threads, --progress-seconds and the checkpoint options") {
  if (!r.has("app:options")) {
    std::cout << program << ": the checkpoint holds no record of its options (an older build): the options "
              << "are not compared with it; they must be the ones it was written with\n";
    return;
  }
  auto in = r.section("app:options");
  OptionValues theirs;
  in.get(theirs);
  in.finish();
  std::string first, diffs;
  for (const auto& [name, value] : mine) {
    const auto it = std::lower_bound(theirs.begin(), theirs.end(), std::make_pair(name, std::string()));
    if (it == theirs.end() || it->first != name || it->second == value) continue;
    if (first.empty()) first = name;
    diffs += "\n  " + name + ": '" + value + "' here, '" + it->second + "' in the checkpoint";
  }
  if (!first.empty())
    throw burden::ParameterError(first.substr(first.find_first_not_of('-')),
                                 "--restart " + r.path() + " was written with other options (a restart goes on with "
                                 "the run's own; only " + free + " may change):" + diffs);
}

/// --check-options: --checkpoint-every and --restart, where given.
inline void add_checkpoint_settings(std::vector<std::pair<std::string, std::string>>& values,
                                    const CheckpointOptions& o) {
  if (!o.every.empty()) values.emplace_back("--checkpoint-every", o.every);
  if (!o.restart.empty()) values.emplace_back("--restart", o.restart);
}

/// The four options; `restart_help` says what this driver's restart brings back.
inline void add_checkpoint_options(CLI::App& app, CheckpointOptions& o, const std::string& restart_help) {
  app.add_option("--checkpoint-every", o.every,
                 "write a checkpoint every so much simulated time (0.5 or 0.5s) or so many steps (2000steps)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {  // refused as it parses, not after the pour
            try {
              burden::io::CheckpointPolicy().set_every(v);
            } catch (const burden::ParameterError& e) {
              return e.what();
            }
            return {};
          },
          ">= 0 s or steps"));
  app.add_option("--checkpoint-wall", o.wall, "write a checkpoint every so many wall-clock seconds (0: none)")
      ->check(non_negative("s"))->capture_default_str();
  app.add_option("--checkpoint", o.path, "checkpoint file (default <out>/checkpoint.bin)");
  app.add_option("--restart", o.restart, restart_help);
}

}  // namespace examples
