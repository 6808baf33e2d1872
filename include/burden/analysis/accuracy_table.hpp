// SPDX-License-Identifier: MIT
// burden::analysis: placeholder until bench_accuracy writes the measured table.
#pragma once

namespace burden::analysis {

struct AccuracyPoint {
  const char* scene;
  const char* quantity;
  const char* parameter;
  double value;  ///< dt / t_R, DEM steps, or cell size / d
  double error;  ///< relative
};

inline constexpr const char* accuracy_study_mode = "none";

inline constexpr AccuracyPoint accuracy_points[] = {
    {"slot", "velocity_field", "dt_fraction", 0.01, 0.0},
};

}  // namespace burden::analysis
