// SPDX-License-Identifier: MIT
// The slot drivers' checkpoints of every layout they wrote (tests/io/checkpoints/README.md): each
// file kept from an older build is migrated by SlotRun::load into the state the current layout
// holds. All of them are the same tiny run (rs_slot or rs_slot_ranks --preset tiny, checkpoint at
// step 10000, 0.15 s into the discharge) by builds whose physics did not change, so each migrated
// state is checked against the one read from the current layout's file (ff1962c), field by field,
// where the older layout had the field; what it lacked against what the migration documents;
// and the run goes on from each. The drivers' own restarts from these files are the CTests
// "example: rs_slot restarts the checkpoint of <build>" (run_migration_test.cmake).
#include <catch2/catch.hpp>

#include "rs_slot_setup.hpp"

#include <burden/io/checkpoint.hpp>
#include <burden/io/vtk.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

using namespace burden;
using namespace rs_slot_setup;

namespace {

const std::string fixtures = BURDEN_CHECKPOINT_FIXTURES;
using Model = SlotGas<>;
using Study = scenes::SlotStudy<Model>;

Options tiny() {
  Options o;
  o.preset = "tiny";
  o.threads = 1;
  o.budget.target = 0;  // the fixtures predate --error-target: the thesis's settings, as a restart reads them
  apply_preset(o);
  return o;
}

/// A driver's state, read from one checkpoint as rs_slot reads it.
struct Loaded {
  Options o = tiny();
  Study study{study_settings(o), materials(o)};
  analysis::SlabField field{study.settings().mesh_cells_x, study.settings().mesh_cells_y, {0, 0, 0},
                            {o.width, o.height, 4 * o.diameter}};
  ChosenTimes chosen{o.snapshot_times, o.average_window, field};
  analysis::ResidenceTime residence;
  analysis::Tracers tracers{{true, true, false}};
  SlotRun run{{}, field, chosen, residence, tracers};
  std::filesystem::path dir;
  io::VtkSeries series, gas_series;
  std::uint64_t frames = 0;
  std::optional<Migrated> migrated;
  std::uint32_t version = 0;

  explicit Loaded(const std::string& path, const std::string& scratch)
      : dir(std::filesystem::temp_directory_path() / ("burden_slot_checkpoints_" + scratch)),
        series((dir / "particles.pvd").string()), gas_series((dir / "gas.pvd").string()) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    io::load_checkpoint(path, study, [&](const io::CheckpointReader& r) {
      version = r.version();
      migrated = run.load(
          r,
          [&](auto& in) {
            std::uint64_t gas_frames = 0;
            in.get(frames, gas_frames);
            series.load(in);
            gas_series.load(in);
          },
          study.solver().time());
    });
    if (migrated) run.start_missing(*migrated, study.solver().particles(), study.solver().time());
  }
  bool has_note(const std::string& part) const {
    for (const auto& n : run.notes)
      if (n.find(part) != std::string::npos) return true;
    return false;
  }
};

/// The current layout's own section, as rs_slot reads it.
struct RsSlotSection {
  RsSlotOwn own;
  std::vector<std::pair<std::uint64_t, int>> bands;
};
RsSlotSection rs_slot_section(const std::string& path) {
  const io::CheckpointReader r(path);
  auto in = r.section("app:rs_slot");
  RsSlotSection s;
  in.get(s.own, s.bands);
  in.finish();
  return s;
}

template <class StudyT>
bool same_particles(const StudyT& a, const StudyT& b) {
  const auto& pa = a.solver().particles();
  const auto& pb = b.solver().particles();
  if (pa.size() != pb.size() || pa.id != pb.id) return false;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (pa.x[i].x != pb.x[i].x || pa.x[i].y != pb.x[i].y || pa.x[i].z != pb.x[i].z || pa.v[i].x != pb.v[i].x ||
        pa.v[i].y != pb.v[i].y)
      return false;
  return true;
}

void discharge(Study& s, std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) s.discharge_step([](std::uint64_t, const scenes::Removed&) {});
}

/// The bytes of a file's first line, its end of line included (a CSV's header).
std::uint64_t header_bytes(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  return line.size() + 1;
}

}  // namespace

TEST_CASE("slot checkpoints: rs_slot's files of every layout of format version 1 migrate", "[examples][checkpoint]") {
  const std::string current = fixtures + "/rs_slot_ff1962c/checkpoint.bin";
  const Loaded ref(current, "ref");
  const RsSlotSection ref_own = rs_slot_section(current);
  REQUIRE(ref.version == 1);
  REQUIRE_FALSE(ref.migrated);  // the shared sections, read as they are
  CHECK_FALSE(ref.run.sampling_from);
  const SlotRun::State& rs = ref.run.state;
  REQUIRE(rs.phase == 1);
  CHECK(rs.discharge_from == 8000);  // 0.6 s of settling at 7.5e-5 s
  CHECK(ref.study.solver().step_count() == 10000);
  CHECK(ref.study.solver().size() == 300);
  CHECK(ref.frames == 1);  // the settled bed's snapshot
  CHECK(ref_own.bands.size() == 300);

  // the layouts, oldest first: the sections each lacked
  struct Layout {
    const char* build;
    bool times, residence, tracers;
  };
  const Layout layouts[] = {{"ababfff", false, false, false},
                            {"9517738", true, false, false},
                            {"6038c78", true, false, false},  // + app:options
                            {"1d323ed", true, true, false},
                            {"80b1131", true, true, true}};
  std::optional<Loaded> first;  // the oldest, against which the others' own counts are compared
  for (const Layout& l : layouts) {
    INFO("the checkpoint of " << l.build);
    const std::string dir = fixtures + "/rs_slot_" + l.build + "/";
    const Loaded m(dir + "checkpoint.bin", l.build);
    CHECK(m.version == 1);
    REQUIRE(m.migrated);
    CHECK(m.migrated->driver == "rs_slot");
    // the study, as the current layout's file holds it: the same run at the same step
    CHECK(m.study.solver().step_count() == ref.study.solver().step_count());
    CHECK(m.study.solver().time() == ref.study.solver().time());
    CHECK(same_particles(m.study, ref.study));
    CHECK(m.study.screws().discharged_mass() == ref.study.screws().discharged_mass());
    // the run state, moved from the old run state's place
    const SlotRun::State& s = m.run.state;
    CHECK(s.phase == rs.phase);
    CHECK(s.window == rs.window);
    CHECK(s.phi == rs.phi);
    CHECK(s.t0 == rs.t0);
    CHECK(s.next_window == rs.next_window);
    CHECK(s.next_snapshot == rs.next_snapshot);
    CHECK(s.particles_start == rs.particles_start);
    CHECK(s.discharge_from == rs.discharge_from);
    CHECK(s.fields_bytes == rs.fields_bytes);
    CHECK(s.fields_bytes == header_bytes(dir + "fields.csv"));  // no window closed yet
    CHECK(m.frames == ref.frames);
    CHECK(m.series.size() == ref.series.size());
    CHECK(m.gas_series.size() == ref.gas_series.size());
    CHECK(m.migrated->rs_slot.rest == ref_own.own.rest);
    CHECK(m.migrated->rs_slot.top == ref_own.own.top);
    CHECK(m.migrated->bands == ref_own.bands);
    // samples counted from step 0, as that build did: the window's sums are that build's, so
    // the same in every old layout, and the run goes on sampling at its steps
    REQUIRE(m.run.sampling_from);
    CHECK(*m.run.sampling_from == 0);
    CHECK(m.has_note("counted from step 0"));
    CHECK(m.run.sample_due(10656, 666));
    CHECK_FALSE(m.run.sample_due(10664, 666));
    CHECK(ref.run.sample_due(10664, 666));
    CHECK(m.field.samples() == ref.field.samples());
    if (!first) {
      first.emplace(dir + "checkpoint.bin", "first");
    } else {
      CHECK(m.field.total_weight() == first->field.total_weight());
      CHECK(m.migrated->rs_slot.history_bytes == first->migrated->rs_slot.history_bytes);
    }
    // the sections a layout lacked: as the documented defaults
    if (l.residence) {
      CHECK(m.residence.records().size() == ref.residence.records().size());
      CHECK(m.residence.in_bed() == ref.residence.in_bed());
      CHECK(m.residence.mean_age(1.0) == ref.residence.mean_age(1.0));
    } else {
      CHECK(m.has_note("no residence times"));
      CHECK(m.residence.in_bed() == 300);  // the bed at the checkpoint, entered at its time
      CHECK(m.residence.mean_age(m.study.solver().time()) == 0.0);
    }
    if (l.tracers) {
      CHECK(m.tracers.mark_time() == ref.tracers.mark_time());
      CHECK(m.tracers.summary(m.o.diameter).marked == ref.tracers.summary(m.o.diameter).marked);
      CHECK(s.tracers_bytes == rs.tracers_bytes);
      CHECK(s.tracers_bytes == header_bytes(dir + "tracers.csv"));
    } else {
      CHECK(m.has_note("no tracers"));
      CHECK(m.tracers.mark_time() == m.study.solver().time());
      CHECK(s.tracers_bytes == 0);  // tracers.csv begins at the restart
    }
    if (l.times) {  // both windows open, as in the current layout's file
      CHECK(m.chosen.due(0.2, 7.5e-5) == std::optional<std::size_t>(0));
      CHECK(m.chosen.field(0).samples() == ref.chosen.field(0).samples());
    } else {
      // 0.2 s of discharge averages [0, 0.2] s, begun before the checkpoint's 0.15 s: skipped;
      // 0.5 s averages [0.25, 0.5] s, all to come
      CHECK(m.has_note("cannot be made and are skipped: 0.2 s"));
      CHECK_FALSE(m.chosen.due(0.2, 7.5e-5));
      CHECK(m.chosen.due(0.5, 7.5e-5) == std::optional<std::size_t>(1));
      CHECK(m.chosen.field(1).samples() == 0);
    }

    // and the run goes on: 700 more steps, as the run read from the current layout does
    Loaded a(dir + "checkpoint.bin", std::string(l.build) + "_on");
    Loaded b(current, std::string(l.build) + "_ref_on");
    discharge(a.study, 700);
    discharge(b.study, 700);
    CHECK(a.study.solver().step_count() == 10700);
    CHECK(same_particles(a.study, b.study));
    CHECK(a.study.screws().discharged_count() == b.study.screws().discharged_count());
    CHECK(a.study.screws().discharged_count() > ref.study.screws().discharged_count());
  }
}

TEST_CASE("slot checkpoints: a migrated run's next checkpoint keeps its sampling", "[examples][checkpoint]") {
  const auto dir = std::filesystem::temp_directory_path() / "burden_slot_checkpoints_resave";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Loaded m(fixtures + "/rs_slot_ababfff/checkpoint.bin", "resave_from");
  const std::string path = (dir / "v2.ckpt").string();
  io::save_checkpoint(path, m.study, [&](io::CheckpointWriter& w) {
    m.run.save(w, [&](auto& s) {
      s.put(m.frames, m.frames);
      m.series.save(s);
      m.gas_series.save(s);
    });
  });
  const io::CheckpointReader r(path);
  CHECK(r.version() == io::checkpoint_format_version);
  CHECK(r.has("app:slot_run:sampling"));
  const Loaded again(path, "resave_to");
  CHECK_FALSE(again.migrated);
  REQUIRE(again.run.sampling_from);
  CHECK(*again.run.sampling_from == 0);
  CHECK(again.run.state.window == m.run.state.window);
  CHECK(again.run.state.t0 == m.run.state.t0);
  CHECK(again.field.total_weight() == m.field.total_weight());
  CHECK(again.residence.in_bed() == m.residence.in_bed());
  // a run that was never migrated writes no such section: its files are the previous layout's
  Loaded fresh(fixtures + "/rs_slot_ff1962c/checkpoint.bin", "resave_fresh");
  const std::string p2 = (dir / "fresh.ckpt").string();
  io::save_checkpoint(p2, fresh.study, [&](io::CheckpointWriter& w) {
    fresh.run.save(w, [&](auto& s) {
      s.put(fresh.frames, fresh.frames);
      fresh.series.save(s);
      fresh.gas_series.save(s);
    });
  });
  CHECK_FALSE(io::CheckpointReader(p2).has("app:slot_run:sampling"));
}

TEST_CASE("slot checkpoints: rs_slot_ranks' files of format version 1 migrate", "[examples][checkpoint]") {
  // read into a serial study, as rs_slot takes over rs_slot_ranks' checkpoints; the run on 2
  // ranks agrees with the serial one to round-off (docs/scaling.md), so against it within 1e-9
  const Loaded ref(fixtures + "/rs_slot_ff1962c/checkpoint.bin", "ranks_ref");
  for (const char* build : {"03a452a", "80b1131"}) {
    INFO("rs_slot_ranks' checkpoint of " << build);
    const std::string dir = fixtures + "/rs_slot_ranks_" + build + "/";
    const Loaded m(dir + "checkpoint.bin", std::string("ranks_") + build);
    CHECK(m.version == 1);
    REQUIRE(m.migrated);
    CHECK(m.migrated->driver == "rs_slot_ranks");
    CHECK_FALSE(m.run.sampling_from);  // rs_slot_ranks counted from the discharge's start
    CHECK(m.study.solver().step_count() == 10000);
    CHECK(m.study.solver().size() == 300);
    const SlotRun::State& s = m.run.state;
    CHECK(s.phase == 1);
    CHECK(s.discharge_from == 8000);
    CHECK(s.window == 0);
    CHECK(s.t0 == ref.run.state.t0);
    CHECK(s.phi == Approx(ref.run.state.phi).epsilon(1e-9));
    CHECK(s.next_window == ref.run.state.next_window);
    CHECK(s.next_snapshot == ref.run.state.next_snapshot);
    CHECK(s.particles_start == 300);
    CHECK(s.fields_bytes == header_bytes(dir + "fields.csv"));
    CHECK(m.migrated->ranks.totals_bytes > header_bytes(dir + "totals.csv"));
    CHECK(m.migrated->ranks.samples > 0);
    CHECK(m.residence.in_bed() == ref.residence.in_bed());
    CHECK(m.field.samples() == ref.field.samples());
    CHECK(m.frames > 0);
    if (std::string(build) == "80b1131") {
      CHECK(m.tracers.mark_time() == ref.tracers.mark_time());
      CHECK(s.tracers_bytes == header_bytes(dir + "tracers.csv"));
    } else {
      CHECK(m.has_note("no tracers"));
      CHECK(m.tracers.mark_time() == m.study.solver().time());
      CHECK(s.tracers_bytes == 0);
    }
  }
}

TEST_CASE("slot checkpoints: a file with no slot driver's sections is refused, naming both versions",
          "[examples][checkpoint]") {
  const auto dir = std::filesystem::temp_directory_path() / "burden_slot_checkpoints_refuse";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Options o = tiny();
  Study s(study_settings(o), materials(o));
  s.pour();
  const std::string path = (dir / "bare.ckpt").string();
  io::save_checkpoint(path, s);  // a study alone, no driver's sections
  try {
    Loaded m(path, "refused");
    FAIL("loaded");
  } catch (const ParameterError& e) {
    CHECK_THAT(e.what(), Catch::Contains("holds no slot driver's sections") &&
                             Catch::Contains("(format version 2 by burden ") &&
                             Catch::Contains("this build (format version 2 by burden "));
  }
}

TEST_CASE("slot checkpoints: --snapshot-times a file lacks are begun afresh or skipped", "[examples][checkpoint]") {
  // builds before 395adaa dropped the times past their --discharge-time (a run of 0.3 s kept
  // 0.2 s of 0.2 and 0.5); this build keeps them all, so such a file holds fewer
  const auto dir = std::filesystem::temp_directory_path() / "burden_slot_checkpoints_times";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Loaded m(fixtures + "/rs_slot_ff1962c/checkpoint.bin", "times_from");
  auto with_times = [&](std::vector<double> times, const std::string& name) {
    ChosenTimes only(std::move(times), m.o.average_window, m.field);
    only.sample(0.1, m.study.solver().particles(), m.o.dt);
    SlotRun r{m.run.state, m.field, only, m.residence, m.tracers};
    const std::string path = (dir / name).string();
    io::save_checkpoint(path, m.study, [&](io::CheckpointWriter& w) {
      r.save(w, [&](auto& s) {
        s.put(m.frames, m.frames);
        m.series.save(s);
        m.gas_series.save(s);
      });
    });
    return path;
  };
  {
    const Loaded a(with_times({0.2}, "without_0.5.ckpt"), "times_a");
    CHECK(a.run.notes.size() == 1);
    CHECK(a.has_note("begun afresh 0.5 s"));
    CHECK(a.chosen.field(0).samples() == 1);  // 0.2 s: the file's window
    CHECK(a.chosen.field(1).samples() == 0);  // 0.5 s: its window [0.25, 0.5] s is all to come
    CHECK(a.chosen.due(0.5, m.o.dt) == std::optional<std::size_t>(0));
  }
  {
    const Loaded b(with_times({0.5}, "without_0.2.ckpt"), "times_b");
    CHECK(b.has_note("skipped, their windows open at its time, 0.2 s"));
    CHECK(b.chosen.due(0.5, m.o.dt) == std::optional<std::size_t>(1));  // 0.2 s written off
  }
  CHECK_THROWS_WITH(Loaded(with_times({0.2, 0.3}, "with_0.3.ckpt"), "times_c"),
                    Catch::Contains("--snapshot-times hold 0.3 s, these options not"));
}
