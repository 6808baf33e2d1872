// SPDX-License-Identifier: MIT
// Progress line: its fields, the ETA arithmetic, the print interval, and sample(solver).
#include <catch2/catch.hpp>

#include <burden/io/progress.hpp>

#include <sstream>
#include <string>

using burden::io::Progress;
using burden::io::ProgressEvery;
using burden::io::ProgressSample;

namespace {
bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Stands in for Solver: same read-out functions, nothing else.
struct FakeStats {
  std::size_t contacts = 12, wall_contacts = 3;
  double max_overlap_ratio = 0.004;
};
struct FakeSolver {
  std::uint64_t step_count() const { return 77; }
  double time() const { return 0.5; }
  std::size_t size() const { return 10; }
  double kinetic_energy() const { return 2.5; }
  const FakeStats& contact_stats() const { return st; }
  FakeStats st;
};
}  // namespace

TEST_CASE("progress: the line shows every field, and the ETA follows the rate", "[io][progress]") {
  std::ostringstream out;
  const Progress p(4000, ProgressEvery::step_count(100), out);
  ProgressSample s;
  s.step = 1000;
  s.time = 0.0125;
  s.particles = 500;
  s.kinetic_energy = 3.25e-4;
  s.contacts = 1000;
  s.wall_contacts = 40;
  s.max_overlap_ratio = 0.005;
  // 1000 steps in 10 s: 100 steps/s, 3000 left -> 30 s; 500 particles -> 5e4 particle-steps/s.
  const std::string l = p.format(s, 10.0, 1000);
  INFO(l);
  CHECK(has(l, "step 1000/4000 (25.0%)"));
  CHECK(has(l, "t=1.2500e-02 s"));
  CHECK(has(l, "N=500"));
  CHECK(has(l, "Ek=3.2500e-04 J"));
  CHECK(has(l, "contacts=1000 (2.00/p)"));
  CHECK(has(l, "wall=40"));
  CHECK(has(l, "ovl/d max=0.500%"));
  CHECK(has(l, "5e+04 p-steps/s"));
  CHECK(has(l, "elapsed 0:00:10"));
  CHECK(has(l, "ETA 0:00:30"));
  CHECK(l.find('\n') == std::string::npos);
  // No time elapsed yet: the ETA is unknown, not infinite or negative; at the end it is zero.
  CHECK(has(p.format(s, 0.0, 0), "ETA --:--:--"));
  s.step = 4000;
  CHECK(has(p.format(s, 40.0, 4000), "ETA 0:00:00"));
  CHECK(burden::io::format_hms(3661.2) == "1:01:01");
  CHECK(burden::io::format_hms(90061) == "25:01:01");
}

TEST_CASE("progress: prints once per step interval and on demand", "[io][progress]") {
  std::ostringstream out;
  Progress p(100, ProgressEvery::step_count(10), out);
  int printed = 0;
  ProgressSample s;
  s.particles = 1;
  for (std::uint64_t k = 0; k <= 100; ++k) {
    s.step = k;
    printed += p.update(s) ? 1 : 0;
  }
  p.print(s);
  int newlines = 0;
  for (char c : out.str()) newlines += c == '\n';
  CHECK(printed == 10);
  CHECK(newlines == 11);
  CHECK(has(out.str(), "step 50/100"));
  CHECK(!has(out.str(), "step 55/100"));
}

TEST_CASE("progress: sample() reads the solver's read-out functions", "[io][progress]") {
  const FakeSolver solver;
  const ProgressSample s = burden::io::sample(solver);
  CHECK(s.step == 77);
  CHECK(s.time == 0.5);
  CHECK(s.particles == 10);
  CHECK(s.kinetic_energy == 2.5);
  CHECK(s.contacts == 12);
  CHECK(s.wall_contacts == 3);
  CHECK(s.max_overlap_ratio == 0.004);
}
