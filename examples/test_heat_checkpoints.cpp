// SPDX-License-Identifier: MIT
// The heat studies' checkpoints (discharge_rate, burden_distribution: heat_study.hpp) across
// builds: discharge_rate's file of 9517738 (format version 1, before the options record; taken
// while the bed settled: tests/io/checkpoints/discharge_rate_9517738) loads and settles on; a
// file whose bed was poured into the older default room (2.4 bed heights, builds before d665ad3)
// is restarted in that room, as keep_checkpoint_headroom says, where the scene check would refuse
// it, naming both versions. The driver's own restart of the file is the CTest "example:
// discharge_rate restarts the checkpoint of 9517738".
#include <catch2/catch.hpp>

#include "heat_study.hpp"

#include <burden/io/checkpoint.hpp>

#include <filesystem>
#include <string>

using namespace burden;
using namespace heat_study;

namespace {

const std::string fixtures = BURDEN_CHECKPOINT_FIXTURES;

Options preset(const std::string& name) {
  Options o;
  o.preset = name;
  o.threads = 1;
  o.budget.target = 0;  // the fixtures predate --error-target: the thesis's settings, as a restart reads them
  apply_preset(o, {18.07, 16.07, 15.22, 13.77}, 1000.0, 6.0);  // discharge_rate's
  return o;
}

std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("burden_heat_checkpoints_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("heat checkpoints: discharge_rate's file of 9517738 loads and settles on", "[examples][checkpoint]") {
  const std::string path = fixtures + "/discharge_rate_9517738/checkpoint.bin";
  Options o = preset("tiny");
  o.checkpoints.restart = path;
  CHECK(keep_checkpoint_headroom(o).empty());  // tiny: 1 m of room in both builds
  CHECK_FALSE(o.given.headroom);
  CHECK(o.headroom == default_headroom(o));
  const io::CheckpointReader r(path);
  CHECK(r.version() == 1);
  CHECK(r.composition() == Study::checkpoint_composition() + "; discharge_rate");
  CHECK_FALSE(r.has("app:options"));  // before 6038c78: restarted unchecked, with a note
  CHECK_FALSE(r.has("app:case"));     // the bed was settling
  Study s(study_settings(o), materials(o));
  s.load(io::PrefixedReader(r, "bed:uniform."));
  auto in = r.section("app:bed:uniform");
  bool settled = true;
  in.get(settled);
  in.finish();
  CHECK_FALSE(settled);
  CHECK(s.solver().step_count() == 2000);
  CHECK(s.solver().time() == Approx(0.15).epsilon(1e-12));
  CHECK(s.solver().size() == o.ore + o.coal);
  const double e0 = s.solver().kinetic_energy();
  CHECK(e0 > 0);
  s.solver().run(2000);  // settling on
  CHECK(s.solver().step_count() == 4000);
  CHECK(s.solver().size() == o.ore + o.coal);
  CHECK(std::isfinite(s.solver().kinetic_energy()));
}

TEST_CASE("heat checkpoints: a bed poured into the older default room restarts in it", "[examples][checkpoint]") {
  // the quick preset's room changed in d665ad3 (2.4 to 2.8 bed heights): a file of an older build
  // holds the smaller box, which this build's default scene would refuse
  const auto dir = scratch("room");
  const std::string path = (dir / "older_room.ckpt").string();
  Options older = preset("quick");
  older.headroom = default_headroom(older, 2.4);
  REQUIRE(older.headroom < default_headroom(older));
  {
    Study s(study_settings(older), materials(older));
    s.pour();
    io::CheckpointWriter w(Study::checkpoint_composition() + "; discharge_rate");
    io::PrefixedWriter pw(w, "bed:uniform.");
    s.save(pw);
    w.section("app:bed:uniform").put(false);
    w.write(path);
  }
  SECTION("without --headroom the restart takes the file's room") {
    Options o = preset("quick");
    o.checkpoints.restart = path;
    const std::string note = keep_checkpoint_headroom(o);
    CHECK_THAT(note, Catch::Contains("2.4 bed heights of room") && Catch::Contains("before d665ad3") &&
                         Catch::Contains("format version 2 by burden"));
    CHECK(o.headroom == older.headroom);
    Study s(study_settings(o), materials(o));
    CHECK_NOTHROW(s.load(io::PrefixedReader(io::CheckpointReader(path), "bed:uniform.")));
    CHECK(s.solver().size() == o.ore + o.coal);
  }
  SECTION("this build's default room would refuse it, naming both versions") {
    Options o = preset("quick");
    Study s(study_settings(o), materials(o));
    try {
      s.load(io::PrefixedReader(io::CheckpointReader(path), "bed:uniform."));
      FAIL("loaded");
    } catch (const CheckpointError& e) {
      CHECK_THAT(e.what(), Catch::Contains("box upper corner, m, along y") &&
                               Catch::Contains("the file: format version 2 by burden") &&
                               Catch::Contains("this build: format version 2 by burden"));
    }
  }
  SECTION("a room given on the command line, or a box of neither default, is left alone") {
    Options o = preset("quick");
    o.checkpoints.restart = path;
    o.given.headroom = o.headroom = 3.0;  // --headroom 3, as apply_preset resolves it
    CHECK(keep_checkpoint_headroom(o).empty());
    CHECK(o.headroom == 3.0);
    Options other = preset("quick");
    other.width = 1.3;  // another box: the scene check names what differs
    other.checkpoints.restart = path;
    const double room = other.headroom;
    CHECK(keep_checkpoint_headroom(other).empty());
    CHECK(other.headroom == room);
  }
}
