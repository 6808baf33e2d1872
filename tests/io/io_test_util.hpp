// SPDX-License-Identifier: MIT
// Helpers shared by the io tests: a scratch folder and whole-file reads.
#pragma once
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace burden_test {

/// A fresh folder under the system temp dir, unique per test name (removed first if left over).
inline std::filesystem::path scratch_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("burden_io_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

inline std::string read_all(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace burden_test
