// SPDX-License-Identifier: MIT
// checkpoint_options.hpp: the checkpoint options every example driver takes (--checkpoint-every,
// --checkpoint-wall, --checkpoint, --restart), parsed once here; what a restart restores is each
// driver's own and is said in its --restart help. Times in s.
#pragma once
#include <CLI/CLI.hpp>

#include <burden/io/checkpoint.hpp>

#include <filesystem>
#include <string>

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

/// The four options; `restart_help` says what this driver's restart brings back.
inline void add_checkpoint_options(CLI::App& app, CheckpointOptions& o, const std::string& restart_help) {
  app.add_option("--checkpoint-every", o.every,
                 "write a checkpoint every so much simulated time (0.5 or 0.5s) or so many steps (2000steps)");
  app.add_option("--checkpoint-wall", o.wall, "write a checkpoint every so many wall-clock seconds");
  app.add_option("--checkpoint", o.path, "checkpoint file (default <out>/checkpoint.bin)");
  app.add_option("--restart", o.restart, restart_help);
}

}  // namespace examples
