// SPDX-License-Identifier: MIT
// burden::io: a CSV writer for time series and tables; numbers keep full double precision (17
// significant digits, so they read back bit-exact). Units are SI; put them in the column names.
#pragma once
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace burden::io {

/// Writes a header line once, then rows. Each row must have as many fields as the header.
/// Strings are quoted (RFC 4180) only when they contain a comma, quote or line break.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, std::vector<std::string> header)
      : path_(path), columns_(header.size()), f_(path, std::ios::trunc) {
    if (!f_) throw std::runtime_error("burden::io::CsvWriter: cannot open '" + path + "' for writing");
    if (header.empty()) throw std::invalid_argument("burden::io::CsvWriter: empty header");
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (k) f_ << ',';
      f_ << quote(header[k]);
    }
    f_ << '\n';
  }

  /// Go on with a file a checkpointed run was writing: cut it back to `bytes` (what it held at the
  /// checkpoint: bytes()), then append; rows written after the checkpoint are dropped.
  struct Resume {
    std::uintmax_t bytes;
  };
  CsvWriter(const std::string& path, std::vector<std::string> header, Resume resume)
      : path_(path), columns_(header.size()) {
    if (header.empty()) throw std::invalid_argument("burden::io::CsvWriter: empty header");
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec || size < resume.bytes)
      throw std::runtime_error("burden::io::CsvWriter: cannot resume '" + path + "': it holds " +
                               (ec ? std::string("nothing") : std::to_string(size) + " bytes") + ", the checkpoint " +
                               std::to_string(resume.bytes));
    std::filesystem::resize_file(path, resume.bytes);
    f_.open(path, std::ios::app);
    if (!f_) throw std::runtime_error("burden::io::CsvWriter: cannot open '" + path + "' for writing");
  }
  /// Bytes written so far (flushed): what a checkpoint records to resume the file.
  std::uintmax_t bytes() {
    f_.flush();
    return static_cast<std::uintmax_t>(f_.tellp());
  }

  /// One row: any mix of arithmetic values and strings.
  template <class... T>
  CsvWriter& row(const T&... fields) {
    if (sizeof...(T) != columns_)
      throw std::invalid_argument("burden::io::CsvWriter: row of " + std::to_string(sizeof...(T)) +
                                  " fields for " + std::to_string(columns_) + " columns in '" + path_ + "'");
    std::string line;
    bool first = true;
    ((line += (first ? "" : ","), line += field(fields), first = false), ...);
    f_ << line << '\n';
    if (!f_) throw std::runtime_error("burden::io::CsvWriter: failed writing '" + path_ + "'");
    return *this;
  }
  /// One row of numbers (e.g. built in a loop).
  CsvWriter& row_values(const std::vector<double>& values) {
    if (values.size() != columns_)
      throw std::invalid_argument("burden::io::CsvWriter: row of " + std::to_string(values.size()) +
                                  " fields for " + std::to_string(columns_) + " columns in '" + path_ + "'");
    std::string line;
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (k) line += ',';
      line += field(values[k]);
    }
    f_ << line << '\n';
    return *this;
  }

  void flush() { f_.flush(); }
  std::size_t columns() const noexcept { return columns_; }
  const std::string& path() const noexcept { return path_; }

  /// Full-precision text of a double ("%.17g": round-trips exactly through strtod).
  static std::string number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }

 private:
  static std::string quote(std::string_view s) {
    if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
    std::string o = "\"";
    for (char c : s) {
      if (c == '"') o += '"';
      o += c;
    }
    return o + '"';
  }
  template <class T>
  static std::string field(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      return v ? "1" : "0";
    } else if constexpr (std::is_integral_v<T>) {
      return std::to_string(v);
    } else if constexpr (std::is_floating_point_v<T>) {
      return number(static_cast<double>(v));
    } else {
      return quote(std::string_view(v));
    }
  }

  std::string path_;
  std::size_t columns_;
  std::ofstream f_;
};

}  // namespace burden::io
