// SPDX-License-Identifier: MIT
// CSV: header once, rows with the right field count, doubles that read back bit-exact.
#include <catch2/catch.hpp>

#include <burden/io/csv.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io_test_util.hpp"

namespace {
std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> o;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) o.push_back(l);
  return o;
}
std::vector<std::string> split(const std::string& l) {
  std::vector<std::string> o(1);
  for (char c : l) {
    if (c == ',')
      o.emplace_back();
    else
      o.back().push_back(c);
  }
  return o;
}
}  // namespace

TEST_CASE("csv: doubles round-trip exactly, integers and strings as written", "[io][csv]") {
  const auto dir = burden_test::scratch_dir("csv");
  const auto path = (dir / "t.csv").string();
  const std::vector<double> values = {0.1,    1.0 / 3.0, -2.5e-300, 4.9e-324, 1.7976931348623157e308,
                                      6.02214076e23, -0.0, 123456789.123456789};
  {
    burden::io::CsvWriter w(path, {"t (s)", "E_k (J)", "label"});
    for (double v : values) w.row(v, static_cast<std::uint64_t>(42), "x");
    w.row(1.0, -7, "has, comma");
    CHECK_THROWS_AS(w.row(1.0, 2.0), std::invalid_argument);
    CHECK_THROWS_AS(w.row_values({1, 2, 3, 4}), std::invalid_argument);
    w.row_values({0.5, 0.25, 0.125});
  }
  const auto ls = lines(burden_test::read_all(path));
  REQUIRE(ls.size() == values.size() + 3);
  CHECK(ls[0] == "t (s),E_k (J),label");
  for (std::size_t k = 0; k < values.size(); ++k) {
    const auto f = split(ls[k + 1]);
    REQUIRE(f.size() == 3);
    const double back = std::strtod(f[0].c_str(), nullptr);
    INFO(f[0]);
    CHECK(back == values[k]);
    CHECK(std::signbit(back) == std::signbit(values[k]));
    CHECK(f[1] == "42");
    CHECK(f[2] == "x");
  }
  CHECK(ls[values.size() + 1] == "1,-7,\"has, comma\"");
  CHECK(ls[values.size() + 2] == "0.5,0.25,0.125");
  CHECK_THROWS_AS(burden::io::CsvWriter((dir / "no" / "x.csv").string(), {"a"}), std::runtime_error);
}

TEST_CASE("csv: read_csv reads back what CsvWriter wrote, quoted fields included", "[io][csv]") {
  const auto dir = burden_test::scratch_dir("csv_read");
  const auto path = (dir / "r.csv").string();
  {
    burden::io::CsvWriter w(path, {"name", "x_m", "note"});
    w.row("a", 0.1, "plain");
    w.row("b", -2.5e-300, "with, comma");
    w.row("c", std::nan(""), "say \"hi\"\nnext line");
  }
  const auto t = burden::io::read_csv(path);
  REQUIRE(t.header == std::vector<std::string>{"name", "x_m", "note"});
  REQUIRE(t.rows.size() == 3);
  CHECK(t.number(0, "x_m") == 0.1);
  CHECK(t.number(1, "x_m") == -2.5e-300);
  CHECK(std::isnan(t.number(2, "x_m")));
  CHECK(t.strings("note") == std::vector<std::string>{"plain", "with, comma", "say \"hi\"\nnext line"});
  CHECK(t.numbers("x_m").size() == 3);
  CHECK(t.find("missing") == -1);
  CHECK_THROWS_WITH(t.column("missing"), Catch::Contains("no column 'missing'"));
  CHECK_THROWS_AS(burden::io::read_csv((dir / "absent.csv").string()), std::runtime_error);
}

TEST_CASE("csv: a checkpointed run's file resumes at the checkpoint's bytes; 0 bytes is a new file", "[io][csv]") {
  using burden::io::CsvWriter;
  const auto dir = burden_test::scratch_dir("csv_resume");
  const auto path = (dir / "r.csv").string();
  std::uintmax_t at_checkpoint = 0;
  {
    CsvWriter w(path, {"t", "x"});
    w.row(1, 10);
    at_checkpoint = w.bytes();
    w.row(2, 20);  // written after the checkpoint: dropped on resume
  }
  {
    CsvWriter w(path, {"t", "x"}, CsvWriter::resume_from(at_checkpoint));
    CHECK(w.bytes() == at_checkpoint);
    w.row(2, 21);
  }
  CHECK(lines(burden_test::read_all(path)) == std::vector<std::string>{"t,x", "1,10", "2,21"});
  // a checkpoint taken before the file was begun: a new file, header only
  { CsvWriter w(path, {"t", "x"}, CsvWriter::resume_from(0)); }
  CHECK(lines(burden_test::read_all(path)) == std::vector<std::string>{"t,x"});
  // a file shorter than the checkpoint says (another run's, or cut): refused, naming both sizes
  CHECK_THROWS_WITH(CsvWriter(path, {"t", "x"}, CsvWriter::resume_from(1000)),
                    Catch::Contains("cannot resume") && Catch::Contains("holds 4 bytes, the checkpoint 1000"));
  CHECK_THROWS_WITH(CsvWriter((dir / "absent.csv").string(), {"t"}, CsvWriter::resume_from(3)),
                    Catch::Contains("holds nothing"));
}
