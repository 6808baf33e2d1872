// SPDX-License-Identifier: MIT
// burden's version, as the project's CMakeLists.txt declares it (which checks that the two agree).
// Checkpoints record it (io/checkpoint.hpp, checkpoint_writer()).
#pragma once

#define BURDEN_VERSION_STRING "0.1.0"

namespace burden {
inline constexpr const char* version_string = BURDEN_VERSION_STRING;
}  // namespace burden
