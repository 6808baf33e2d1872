// SPDX-License-Identifier: MIT
// burden::io: a CSV writer for time series and tables; numbers keep full double precision (17
// significant digits, so they read back bit-exact). Units are SI; put them in the column names.
// read_csv reads such a file back (RFC 4180 quoting), for analyses that compare runs.
#pragma once
#include <cstdint>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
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
  /// A new file without `resume`, the checkpointed run's with it.
  CsvWriter(const std::string& path, std::vector<std::string> header, std::optional<Resume> resume)
      : CsvWriter(resume ? CsvWriter(path, std::move(header), *resume) : CsvWriter(path, std::move(header))) {}
  /// A checkpoint's byte count as a Resume: 0 (the file was not begun then) is a new file.
  static std::optional<Resume> resume_from(std::uintmax_t bytes) {
    return bytes ? std::optional<Resume>(Resume{bytes}) : std::nullopt;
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

/// A CSV file read back: its header and its rows as text; numbers on demand.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  /// Index of the column `name`, or -1.
  int find(std::string_view name) const noexcept {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return static_cast<int>(k);
    return -1;
  }
  /// Index of the column `name`; throws std::invalid_argument naming the file when it is absent.
  std::size_t column(std::string_view name) const {
    const int k = find(name);
    if (k < 0) throw std::invalid_argument("burden::io::CsvTable: '" + path + "' has no column '" + std::string(name) + "'");
    return static_cast<std::size_t>(k);
  }
  /// The cell (row r, column `name`) as a number: NaN when empty, "nan" or not a number.
  double number(std::size_t r, std::string_view name) const {
    const std::size_t k = column(name);
    if (r >= rows.size() || k >= rows[r].size()) return std::nan("");
    const std::string& s = rows[r][k];
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    return s.empty() || end != s.c_str() + s.size() ? std::nan("") : v;
  }
  /// The whole column `name` as numbers (NaN where a cell is not one).
  std::vector<double> numbers(std::string_view name) const {
    std::vector<double> v(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) v[r] = number(r, name);
    return v;
  }
  /// The whole column `name` as text.
  std::vector<std::string> strings(std::string_view name) const {
    const std::size_t k = column(name);
    std::vector<std::string> v(rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) v[r] = k < rows[r].size() ? rows[r][k] : std::string();
    return v;
  }
};

/// Reads a CSV file with a header line (quoted fields may hold commas, quotes and line breaks).
/// Throws std::runtime_error when it cannot be opened or has no header.
inline CsvTable read_csv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("burden::io::read_csv: cannot open '" + path + "'");
  CsvTable t;
  t.path = path;
  std::vector<std::string> record;
  std::string field;
  bool quoted = false, any = false;
  auto end_record = [&] {
    record.push_back(std::move(field));
    field.clear();
    if (t.header.empty()) t.header = std::move(record);
    else if (!(record.size() == 1 && record[0].empty())) t.rows.push_back(std::move(record));
    record.clear();
    any = false;
  };
  char c;
  while (f.get(c)) {
    any = true;
    if (quoted) {
      if (c != '"') { field += c; continue; }
      if (f.peek() == '"') { field += '"'; f.get(c); continue; }
      quoted = false;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      record.push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      end_record();
    } else if (c != '\r') {
      field += c;
    }
  }
  if (any || !record.empty()) end_record();
  if (t.header.empty() || (t.header.size() == 1 && t.header[0].empty()))
    throw std::runtime_error("burden::io::read_csv: '" + path + "' has no header line");
  return t;
}

}  // namespace burden::io
