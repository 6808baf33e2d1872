// SPDX-License-Identifier: MIT
// Checkpoints (io/checkpoint.hpp): a run restarted from one continues bit for bit (a small slot
// study with gas, heat, discharge and charging on; a DEM-only one), a DEM-only checkpoint holds
// no gas or heat, files of another version or model, truncated, corrupted or of another scene
// are refused naming the section, an interrupted write (a throwing hook, a child killed mid-write)
// leaves the previous checkpoint intact, and the stop signal and the checkpoint policy.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>
#include <burden/scenes/presets.hpp>
#include <burden/scenes/slot_study.hpp>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "../scenes/tiny_slot.hpp"
#include "io_test_util.hpp"

using namespace burden;

namespace {

using test::ColdSlot;
using test::HotSlot;
using test::tiny_materials;
using test::tiny_settings;
using HotStudy = scenes::SlotStudy<HotSlot, scenes::CentralBand>;
using ColdStudy = scenes::SlotStudy<ColdSlot>;

template <class StudyT>
void discharge(StudyT& s, std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) s.discharge_step([](std::uint64_t, const scenes::Removed&) {});
}

/// Every particle array, the lists and the scene counters equal, bit for bit.
template <class StudyT>
void require_identical(const StudyT& a, const StudyT& b) {
  const auto& sa = a.solver();
  const auto& sb = b.solver();
  REQUIRE(sa.step_count() == sb.step_count());
  REQUIRE(sa.time() == sb.time());
  REQUIRE(sa.size() == sb.size());
  const auto& pa = sa.particles();
  const auto& pb = sb.particles();
  CHECK(pa.id == pb.id);
  bool same_x = true, same_v = true, same_w = true, same_f = true;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    same_x = same_x && pa.x[i].x == pb.x[i].x && pa.x[i].y == pb.x[i].y && pa.x[i].z == pb.x[i].z;
    same_v = same_v && pa.v[i].x == pb.v[i].x && pa.v[i].y == pb.v[i].y && pa.v[i].z == pb.v[i].z;
    same_w = same_w && pa.w[i].x == pb.w[i].x && pa.w[i].y == pb.w[i].y && pa.w[i].z == pb.w[i].z;
    same_f = same_f && pa.f[i].x == pb.f[i].x && pa.f[i].y == pb.f[i].y && pa.f[i].z == pb.f[i].z;
  }
  CHECK(same_x);
  CHECK(same_v);
  CHECK(same_w);
  CHECK(same_f);
  CHECK(sa.neighbors().builds() == sb.neighbors().builds());
  CHECK(sa.neighbors().partner == sb.neighbors().partner);
  CHECK(a.screws().discharged_count() == b.screws().discharged_count());
  CHECK(a.screws().discharged_mass() == b.screws().discharged_mass());
  if constexpr (StudyT::has_heat) {
    CHECK(pa.template get<field::Temperature>() == pb.template get<field::Temperature>());
    CHECK(pa.template get<field::HeatFlow>() == pb.template get<field::HeatFlow>());
    CHECK(pa.template get<field::GasHeat>() == pb.template get<field::GasHeat>());
    CHECK(sa.thermal().totals().total() == sb.thermal().totals().total());
    CHECK(sa.thermal().updates() == sb.thermal().updates());
  }
  if constexpr (StudyT::has_gas) {
    const auto& ga = sa.gas();
    const auto& gb = sb.gas();
    CHECK(ga.pressure() == gb.pressure());
    CHECK(ga.temperature() == gb.temperature());
    CHECK(ga.density() == gb.density());
    CHECK(ga.void_fraction() == gb.void_fraction());
    CHECK(ga.face_velocity(0) == gb.face_velocity(0));
    CHECK(ga.face_velocity(1) == gb.face_velocity(1));
    CHECK(sa.coupling().exchanges() == sb.coupling().exchanges());
    bool same_ff = true;
    const auto& fa = pa.template get<field::FluidForce>();
    const auto& fb = pb.template get<field::FluidForce>();
    for (std::size_t i = 0; i < fa.size(); ++i) same_ff = same_ff && fa[i].x == fb[i].x && fa[i].y == fb[i].y;
    CHECK(same_ff);
  }
}

std::string bytes_of(const std::string& path) { return burden_test::read_all(path); }
void write_bytes(const std::string& path, const std::string& b) { std::ofstream(path, std::ios::binary) << b; }

/// The CheckpointError's message when loading `path` into `s`, or "" when it loads.
template <class T>
std::string refusal(const std::string& path, T& s) {
  try {
    io::load_checkpoint(path, s);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("checkpoint: CRC-32 is zlib's, sections read back what was put", "[io][checkpoint]") {
  CHECK(io::crc32("123456789", 9) == 0xCBF43926u);
  CHECK(io::crc32("", 0) == 0u);
  {  // eight bytes a step against the bitwise definition, at every length and alignment
    std::vector<unsigned char> b(300);
    std::uint32_t x = 12345;
    for (auto& c : b) c = static_cast<unsigned char>((x = x * 1103515245u + 12345u) >> 24);
    auto bitwise = [](const unsigned char* p, std::size_t n) {
      std::uint32_t c = 0xFFFFFFFFu;
      for (std::size_t k = 0; k < n; ++k) {
        c ^= p[k];
        for (int i = 0; i < 8; ++i) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      }
      return ~c;
    };
    bool same = true;
    for (std::size_t at = 0; at < 9; ++at)
      for (std::size_t n = 0; n + at <= b.size(); n += 7) same = same && io::crc32(b.data() + at, n) == bitwise(b.data() + at, n);
    CHECK(same);
    CHECK(io::crc32(b.data() + 100, 200, io::crc32(b.data(), 100)) == io::crc32(b.data(), 300));  // chained
  }
  io::SectionOut out;
  const std::vector<double> v{1.5, -0.0, 1e-300};
  const std::array<std::vector<int>, 2> av{std::vector<int>{1, 2}, std::vector<int>{}};
  out.put(std::uint32_t{7}, std::string("abc"), v, av, Vec3{1, 2, 3});
  io::SectionIn in("mem", "test", out.bytes().data(), out.bytes().size());
  std::uint32_t a;
  std::string s;
  std::vector<double> w;
  std::array<std::vector<int>, 2> aw;
  Vec3 x;
  in.get(a, s, w, aw, x);
  CHECK(a == 7);
  CHECK(s == "abc");
  CHECK(w == v);
  CHECK(aw == av);
  CHECK(x.z == 3.0);
  CHECK_NOTHROW(in.finish());
  io::SectionIn short_in("mem", "test", out.bytes().data(), 10);
  CHECK_THROWS_WITH(short_in.get(a, s), Catch::Contains("section 'test'") && Catch::Contains("truncated"));
}

TEST_CASE("checkpoint: a slot study with gas, heat, discharge and charging restarts bit for bit", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_hot");
  const std::string path = (dir / "hot.ckpt").string();
  scenes::CentralBand band;
  band.width = 0.25;
  HotStudy a(tiny_settings(60, 50), tiny_materials(), band);
  a.pour();
  discharge(a, 2017);  // not a multiple of the coupling or heat interval: held forces and heat matter
  const std::size_t bytes = io::save_checkpoint(path, a);
  CHECK(bytes == std::filesystem::file_size(path));
  const io::CheckpointReader r(path);
  for (const char* s : {"scene", "solver", "particles", "contacts", "gas", "coupling", "heat", "slot"}) {
    INFO(s);
    CHECK(r.has(s));
  }
  CHECK(r.composition() == HotStudy::checkpoint_composition());
  discharge(a, 3000);  // the uninterrupted run

  HotStudy b(tiny_settings(60, 50), tiny_materials(), band);  // a new program: built, not poured
  io::load_checkpoint(path, b);
  REQUIRE(b.solver().step_count() == 2017);
  discharge(b, 3000);
  INFO("discharged " << a.screws().discharged_count() << " spheres");
  CHECK(a.screws().discharged_count() > 0);  // the screws and the charger took part
  CHECK(a.solver().gas().temperature()[0] > 300.0);  // and the hot gas
  const auto& T = a.solver().particles().get<field::Temperature>();
  CHECK(*std::max_element(T.begin(), T.end()) > 299.0);  // which heated the burden
  require_identical(a, b);

  // a checkpoint of the restarted run is the same file as one of the uninterrupted run
  const std::string pa = (dir / "a.ckpt").string(), pb = (dir / "b.ckpt").string();
  io::save_checkpoint(pa, a);
  io::save_checkpoint(pb, b);
  auto strip_timing = [](const std::string& p) {  // wall-clock seconds of the coupling differ
    const io::CheckpointReader rr(p);
    std::vector<std::string> s;
    for (const auto& e : rr.sections())
      if (e.name != "coupling") s.push_back(e.name + ":" + std::to_string(e.crc));
    return s;
  };
  CHECK(strip_timing(pa) == strip_timing(pb));
}

TEST_CASE("checkpoint: a DEM-only study restarts bit for bit and pays for no gas or heat", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_cold");
  const std::string path = (dir / "cold.ckpt").string();
  ColdStudy a(tiny_settings(60, 50), tiny_materials());
  a.pour();
  discharge(a, 1500);
  io::save_checkpoint(path, a);
  const io::CheckpointReader r(path);
  CHECK_FALSE(r.has("gas"));
  CHECK_FALSE(r.has("coupling"));
  CHECK_FALSE(r.has("heat"));
  CHECK(r.composition().find("no gas; no heat") != std::string::npos);
  CHECK(r.composition().find("fields []") != std::string::npos);
  discharge(a, 2000);
  ColdStudy b(tiny_settings(60, 50), tiny_materials());
  io::load_checkpoint(path, b);
  discharge(b, 2000);
  require_identical(a, b);

  SECTION("a plain solver, saved before it was prepared, too") {
    Settings st;
    st.box = {{0, 0, 0}, {0.5, 0.5, 0.5}, {false, false, true}};
    st.dt = 7.5e-5;
    Walls w;
    w.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    Solver<ColdSlot> s(tiny_materials(), w, st);
    for (int k = 0; k < 20; ++k) s.add_particle({{0.05 + 0.1 * (k % 4), 0.05 + 0.1 * (k / 4), 0.25}, 0.03, 0});
    const std::string p0 = (dir / "solver.ckpt").string();
    io::save_checkpoint(p0, s);
    Solver<ColdSlot> t(tiny_materials(), w, st);
    io::load_checkpoint(p0, t);
    s.run(800);
    t.run(800);
    bool same = s.size() == t.size();
    for (std::size_t i = 0; same && i < s.size(); ++i) same = s.particles().x[i].y == t.particles().x[i].y;
    CHECK(same);
  }
}

TEST_CASE("checkpoint: another model, version, scene, a truncated or corrupted file are refused", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_refuse");
  const std::string cold = (dir / "cold.ckpt").string(), bad = (dir / "bad.ckpt").string();
  ColdStudy a(tiny_settings(20, 10), tiny_materials());
  a.pour();
  discharge(a, 50);
  io::save_checkpoint(cold, a);
  const std::string good = bytes_of(cold);

  SECTION("another model") {
    HotStudy h(tiny_settings(20, 10), tiny_materials());
    const std::string m = refusal(cold, h);
    CHECK_THAT(m, Catch::Contains("section 'header'") && Catch::Contains("another composition") &&
                      Catch::Contains("no gas; no heat") && Catch::Contains("di_felice"));
  }
  SECTION("another scene: dt, or a box of another size") {
    auto ss = tiny_settings(20, 10);
    ss.dt = 5e-5;
    ColdStudy b(ss, tiny_materials());
    CHECK_THAT(refusal(cold, b), Catch::Contains("section 'scene'") && Catch::Contains("dt, s: this solver has 5e-05") &&
                                     Catch::Contains("the checkpoint 7.5e-05"));
    auto s2 = tiny_settings(20, 10);
    s2.geometry.width = 0.7;
    ColdStudy c(s2, tiny_materials());
    CHECK_THAT(refusal(cold, c), Catch::Contains("box lower corner"));
    CHECK(c.solver().size() == 0);  // untouched
  }
  SECTION("another format version") {
    std::string b = good;
    b[8] = 9;
    write_bytes(bad, b);
    ColdStudy c(tiny_settings(20, 10), tiny_materials());
    CHECK_THAT(refusal(bad, c), Catch::Contains("written in format version 9 by burden ") &&
                                    Catch::Contains("reads format versions 1 to 2"));
  }
  SECTION("not a checkpoint") {
    write_bytes(bad, "hello, this is not a checkpoint at all");
    ColdStudy c(tiny_settings(20, 10), tiny_materials());
    CHECK_THAT(refusal(bad, c), Catch::Contains("not a burden checkpoint"));
    write_bytes(bad, "BURD");
    CHECK_THAT(refusal(bad, c), Catch::Contains("truncated: 4 bytes"));
    CHECK_THAT(refusal((dir / "none.ckpt").string(), c), Catch::Contains("cannot open"));
  }
  SECTION("truncated") {
    for (std::size_t keep : {good.size() - 1, good.size() / 2, std::size_t{40}}) {
      INFO("kept " << keep << " of " << good.size() << " bytes");
      write_bytes(bad, good.substr(0, keep));
      ColdStudy c(tiny_settings(20, 10), tiny_materials());
      CHECK_THAT(refusal(bad, c), Catch::Contains("truncated"));
      CHECK(c.solver().size() == 0);
    }
  }
  SECTION("corrupted: one bit of the particles, or of the header") {
    const io::CheckpointReader r(cold);
    std::uint64_t at = 0;
    for (const auto& e : r.sections())
      if (e.name == "particles") at = e.offset + e.size / 2;
    std::string b = good;
    const std::size_t payload = good.size() - [&] {
      std::uint64_t total = 0;
      for (const auto& e : r.sections()) total += e.size;
      return total;
    }();
    b[payload + at] ^= 0x10;
    write_bytes(bad, b);
    ColdStudy c(tiny_settings(20, 10), tiny_materials());
    CHECK_THAT(refusal(bad, c), Catch::Contains("section 'particles': corrupted: its CRC-32 is 0x"));
    b = good;
    b[30] ^= 0x01;
    write_bytes(bad, b);
    CHECK_THAT(refusal(bad, c), Catch::Contains("section 'header': corrupted"));
  }
}

TEST_CASE("checkpoint: an interrupted write leaves the previous checkpoint intact", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_atomic");
  const std::string path = (dir / "run.ckpt").string(), tmp = path + ".tmp";
  ColdStudy a(tiny_settings(60, 50), tiny_materials());
  a.pour();
  io::save_checkpoint(path, a);  // the previous checkpoint: step 0
  discharge(a, 100);
  const io::WriteHook fail_half = [](std::size_t written, std::size_t total) {
    if (written >= total / 2) throw std::runtime_error("disk pulled out");
  };
  // a large extra section: the write takes several chunks
  const auto big = [](io::CheckpointWriter& w) { w.section("app:big").put(std::vector<double>(100000, 1.0)); };

  SECTION("a write that throws half way") {
    CHECK_THROWS_WITH(io::save_checkpoint(path, a, big, fail_half), "disk pulled out");
    CHECK_FALSE(std::filesystem::exists(tmp));
    ColdStudy b(tiny_settings(60, 50), tiny_materials());
    io::load_checkpoint(path, b);
    CHECK(b.solver().step_count() == 0);
    CHECK(b.solver().size() == 110);
  }
  SECTION("a process killed half way through the write") {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        io::save_checkpoint(path, a, big, [](std::size_t written, std::size_t total) {
          if (written >= total / 2) ::raise(SIGKILL);
        });
      } catch (...) {
      }
      ::_exit(3);  // not reached
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    REQUIRE(WIFSIGNALED(status));
    CHECK(WTERMSIG(status) == SIGKILL);
    REQUIRE(std::filesystem::exists(tmp));  // the half-written file is there...
    CHECK(std::filesystem::file_size(tmp) < std::filesystem::file_size(path) + 800000);
    ColdStudy b(tiny_settings(60, 50), tiny_materials());
    CHECK_THAT(refusal(tmp, b), Catch::Contains("truncated"));  // ...and refused
    io::load_checkpoint(path, b);  // the previous one is whole
    CHECK(b.solver().step_count() == 0);
    // the next write replaces the leftover and succeeds
    io::save_checkpoint(path, a);
    CHECK_FALSE(std::filesystem::exists(tmp));
    io::load_checkpoint(path, b);
    CHECK(b.solver().step_count() == 100);
  }
}

TEST_CASE("checkpoint: an application's own sections travel with the state", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_app");
  const std::string path = (dir / "app.ckpt").string();
  ColdStudy a(tiny_settings(10, 10), tiny_materials());
  a.pour();
  const std::vector<double> series{1, 2, 3};
  io::save_checkpoint(path, a, [&](io::CheckpointWriter& w) { w.section("app:test").put(std::string("hello"), series); });
  ColdStudy b(tiny_settings(10, 10), tiny_materials());
  std::string s;
  std::vector<double> v;
  io::load_checkpoint(path, b, [&](const io::CheckpointReader& r) {
    auto in = r.section("app:test");
    in.get(s, v);
    in.finish();
    CHECK_THROWS_WITH(r.section("app:other"), Catch::Contains("missing: the checkpoint has the sections scene, solver"));
  });
  CHECK(s == "hello");
  CHECK(v == series);
}

TEST_CASE("checkpoint: SIGINT, SIGTERM and SIGUSR1 set the stop flag, the policy says when one is due", "[io][checkpoint]") {
  {
    io::StopSignal stop;
    CHECK_FALSE(stop.requested());
    std::raise(SIGTERM);
    CHECK(stop.requested());
    CHECK(stop.signal() == SIGTERM);
    CHECK(std::string(stop.name()) == "SIGTERM");
  }
  {
    io::StopSignal stop;  // a new one starts clear
    CHECK_FALSE(stop.requested());
    std::raise(SIGINT);
    CHECK(stop.signal() == SIGINT);
  }
  {
    io::StopSignal stop;  // what mpirun passes on to every rank
    std::raise(SIGUSR1);
    CHECK(stop.requested());
    CHECK(std::string(stop.name()) == "SIGUSR1");
  }

  io::CheckpointPolicy p;
  CHECK_FALSE(p.enabled());
  p.set_every("0.5");
  CHECK(p.every_time == 0.5);
  p.set_every("0.25s");
  CHECK(p.every_time == 0.25);
  p.set_every("2000steps");
  CHECK(p.every_steps == 2000);
  CHECK(p.every_time == 0.0);
  CHECK_THROWS_AS(p.set_every("soon"), ParameterError);
  CHECK_THROWS_AS(p.set_every("-1"), ParameterError);
  CHECK_THROWS_AS(p.set_every("1.5steps"), ParameterError);
  p.start(0.0, 0);
  CHECK_FALSE(p.due(0.1, 1999));
  CHECK(p.due(0.1, 2000));
  p.written(0.1, 2000);
  CHECK_FALSE(p.due(0.2, 3999));
  p.set_every("0.5");
  p.start(0.3, 4000);
  CHECK_FALSE(p.due(0.49, 6000));
  CHECK(p.due(0.5000000001, 6001));
  p.every_time = 0;
  p.every_wall = 1e-9;
  CHECK(p.due(0.6, 6002));
}
