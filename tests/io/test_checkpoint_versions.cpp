// SPDX-License-Identifier: MIT
// Checkpoint format versions (io/checkpoint.hpp, "Versions"): this build writes version 2 and
// names its build; files of version 1 kept from build 8427580, the first with checkpoints
// (tests/io/checkpoints/core_8427580: the tiny slot with gas and every heat mechanism, and
// DEM-only), load with the state that build had and go on; a version-2 file is a version-1 file
// but for its header; a file of a later version is refused naming both versions and the build
// that wrote it; a section that does not read names both too.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>
#include <burden/scenes/slot_study.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

const std::string fixtures = BURDEN_CHECKPOINT_FIXTURES;

template <class StudyT>
void discharge(StudyT& s, std::uint64_t steps) {
  for (std::uint64_t k = 0; k < steps; ++k) s.discharge_step([](std::uint64_t, const scenes::Removed&) {});
}

/// A state as the writing build printed it (core_fixture.cpp): the scalars by name, and per
/// particle id, x, y, z, vx, vy (and T), each to 17 digits (so read back exactly).
struct Reference {
  std::map<std::string, double> scalar;
  std::vector<std::vector<double>> particle;
};
Reference read_reference(const std::string& path) {
  std::ifstream f(path);
  REQUIRE(f);
  Reference r;
  std::string line;
  bool table = false;
  while (std::getline(f, line)) {
    if (line.rfind("id,", 0) == 0) {
      table = true;
      continue;
    }
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (table) {
      std::vector<double> row;
      for (const auto& c : cells) row.push_back(std::stod(c));
      r.particle.push_back(row);
    } else {
      REQUIRE(cells.size() == 2);
      r.scalar[cells[0]] = std::stod(cells[1]);
    }
  }
  return r;
}

/// The study against a reference: step, time, counts exactly; positions and velocities within
/// `tol_x` (m) and `tol_v` (m/s), temperatures within `tol_T` (K); every particle by id.
template <class StudyT>
void compare(const StudyT& s, const Reference& ref, double tol_x, double tol_v, double tol_T) {
  const auto& sv = s.solver();
  CHECK(sv.step_count() == static_cast<std::uint64_t>(ref.scalar.at("step")));
  CHECK(sv.time() == ref.scalar.at("time"));
  REQUIRE(sv.size() == static_cast<std::size_t>(ref.scalar.at("particles")));
  CHECK(s.screws().discharged_count() == static_cast<std::size_t>(ref.scalar.at("discharged_count")));
  CHECK(s.screws().discharged_mass() == Approx(ref.scalar.at("discharged_mass")).epsilon(1e-12));
  const auto& p = sv.particles();
  std::map<std::uint64_t, std::size_t> at;
  for (std::size_t i = 0; i < p.size(); ++i) at[p.id[i]] = i;
  double dx = 0, dv = 0, dT = 0;
  bool ids = true;
  for (const auto& row : ref.particle) {
    const auto it = at.find(static_cast<std::uint64_t>(row[0]));
    if (it == at.end()) {
      ids = false;
      continue;
    }
    const std::size_t i = it->second;
    dx = std::max({dx, std::abs(p.x[i].x - row[1]), std::abs(p.x[i].y - row[2]), std::abs(p.x[i].z - row[3])});
    dv = std::max({dv, std::abs(p.v[i].x - row[4]), std::abs(p.v[i].y - row[5])});
    if constexpr (StudyT::has_heat) dT = std::max(dT, std::abs(p.template get<field::Temperature>()[i] - row[6]));
  }
  INFO("largest difference: x " << dx << " m, v " << dv << " m/s, T " << dT << " K");
  CHECK(ids);
  CHECK(dx <= tol_x);
  CHECK(dv <= tol_v);
  CHECK(dT <= tol_T);
  if constexpr (StudyT::has_gas) {
    CHECK(sv.gas().temperature()[0] == Approx(ref.scalar.at("gas_T0")).epsilon(tol_T > 0 ? 1e-3 : 1e-15));
    CHECK(sv.gas().pressure()[0] == Approx(ref.scalar.at("gas_p0")).epsilon(1e-9));
  }
}

/// A checkpoint file taken apart: its version, composition, writer and sections, as bytes.
struct FileParts {
  std::uint32_t version = 0;
  std::string composition, writer;
  std::vector<std::pair<std::string, std::string>> sections;
};
FileParts take_apart(const std::string& bytes) {
  const io::CheckpointReader r("parts", bytes);  // verified: magic, CRCs, bounds
  FileParts f{r.version(), r.composition(), r.writer(), {}};
  std::uint64_t hsize;
  std::memcpy(&hsize, bytes.data() + 16, 8);
  const std::size_t payload = 24 + hsize + 4;
  for (const auto& e : r.sections()) f.sections.emplace_back(e.name, bytes.substr(payload + e.offset, e.size));
  return f;
}
/// The file of `f` in the layout of f.version (1: no writer in the header), written here by
/// hand after the format's description, not by CheckpointWriter.
std::string put_together(const FileParts& f) {
  io::SectionOut header;
  header.put(f.composition);
  if (f.version >= 2) header.put(f.writer);
  header.put(static_cast<std::uint32_t>(f.sections.size()));
  std::uint64_t offset = 0;
  std::string payload;
  for (const auto& [name, b] : f.sections) {
    header.put(name, offset, static_cast<std::uint64_t>(b.size()), io::crc32(b.data(), b.size()));
    offset += b.size();
    payload += b;
  }
  io::SectionOut head;
  for (char c : io::checkpoint_magic) head.put(c);
  head.put(f.version, std::uint32_t{0x01020304}, static_cast<std::uint64_t>(header.bytes().size()));
  io::SectionOut crc;
  crc.put(io::crc32(header.bytes().data(), header.bytes().size()));
  return head.bytes() + header.bytes() + crc.bytes() + payload;
}

void write_bytes(const std::string& path, const std::string& b) { std::ofstream(path, std::ios::binary) << b; }

template <class T>
std::string refusal(const std::string& path, T& s) {
  try {
    io::load_checkpoint(path, s);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

/// The build id set for a scope, the previous one back at its end.
struct BuildIdFor {
  std::string old = io::build_id();
  explicit BuildIdFor(std::string id) { io::set_build_id(std::move(id)); }
  ~BuildIdFor() { io::set_build_id(old); }
};

}  // namespace

TEST_CASE("checkpoint versions: this build writes format version 2, naming its build", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_versions_writer");
  const std::string path = (dir / "cold.ckpt").string();
  ColdStudy a(tiny_settings(20, 10), tiny_materials());
  a.pour();
  discharge(a, 200);
  const BuildIdFor id("git 0123456789ab-dirty");
  io::save_checkpoint(path, a);
  const std::string b = burden_test::read_all(path);
  std::uint32_t v;
  std::memcpy(&v, b.data() + 8, 4);
  CHECK(v == 2);
  CHECK(io::checkpoint_format_version == 2);
  const io::CheckpointReader r(path);
  CHECK(r.version() == 2);
  CHECK(r.writer() == std::string("burden ") + BURDEN_VERSION_STRING + ", git 0123456789ab-dirty");
  CHECK(r.written_by() == "format version 2 by " + r.writer());
}

TEST_CASE("checkpoint versions: a version-2 file is a version-1 file but for its header", "[io][checkpoint]") {
  // the sections' bytes did not change with version 2: the same state, put together in version
  // 1's layout by hand, loads into the same state
  const auto dir = burden_test::scratch_dir("checkpoint_versions_same");
  const std::string p2 = (dir / "v2.ckpt").string(), p1 = (dir / "v1.ckpt").string();
  scenes::CentralBand band;
  band.width = 0.25;
  HotStudy a(tiny_settings(30, 20), tiny_materials(), band);
  a.pour();
  discharge(a, 321);
  io::save_checkpoint(p2, a);
  FileParts f = take_apart(burden_test::read_all(p2));
  REQUIRE(f.version == 2);
  f.version = 1;
  write_bytes(p1, put_together(f));
  const io::CheckpointReader r1(p1);
  CHECK(r1.version() == 1);
  CHECK(r1.writer().empty());
  CHECK_THAT(r1.written_by(), Catch::Contains("format version 1 by a build of December 2026"));
  HotStudy b(tiny_settings(30, 20), tiny_materials(), band), c(tiny_settings(30, 20), tiny_materials(), band);
  io::load_checkpoint(p1, b);
  io::load_checkpoint(p2, c);
  discharge(a, 300);
  discharge(b, 300);
  discharge(c, 300);
  for (const HotStudy* s : {&b, &c}) {
    CHECK(s->solver().step_count() == a.solver().step_count());
    CHECK(s->solver().particles().id == a.solver().particles().id);
    bool same = true;
    for (std::size_t i = 0; i < a.solver().size(); ++i)
      same = same && s->solver().particles().x[i].y == a.solver().particles().x[i].y &&
             s->solver().particles().get<field::Temperature>()[i] == a.solver().particles().get<field::Temperature>()[i];
    CHECK(same);
  }
}

TEST_CASE("checkpoint versions: files of version 1 written by build 8427580 load and go on", "[io][checkpoint]") {
  const std::string dir = fixtures + "/core_8427580/";
  SECTION("the slot with gas and every heat mechanism") {
    scenes::CentralBand band;
    band.width = 0.25;
    auto ss = tiny_settings(60, 50);
    ss.legacy_contact_kinematics = true;  // that build's kinematics: what is compared is the loading
    HotStudy s(ss, tiny_materials(), band);
    const io::CheckpointReader r(dir + "hot_slot.ckpt");
    CHECK(r.version() == 1);
    CHECK(r.writer().empty());
    CHECK(r.composition() == HotStudy::checkpoint_composition());
    io::load_checkpoint(dir + "hot_slot.ckpt", s);
    // what that build had, to the bit
    compare(s, read_reference(dir + "hot_slot_at_checkpoint.csv"), 0, 0, 0);
    // and 1000 steps on, near where that build went (today 1e-11 m and 0.004 K apart: later
    // builds changed the radiation and the gas energy's backflow, 6a0bc2f and 8b137b4; the bounds
    // leave room for such changes, not for a misread state, which is off by far more)
    discharge(s, 1000);
    compare(s, read_reference(dir + "hot_slot_after_1000.csv"), 1e-6, 1e-4, 0.05);
  }
  SECTION("a DEM-only slot") {
    auto ss = tiny_settings(60, 50);
    ss.legacy_contact_kinematics = true;
    ColdStudy s(ss, tiny_materials());
    io::load_checkpoint(dir + "cold_slot.ckpt", s);
    compare(s, read_reference(dir + "cold_slot_at_checkpoint.csv"), 0, 0, 0);
    discharge(s, 1000);  // today to the bit where that build went
    compare(s, read_reference(dir + "cold_slot_after_1000.csv"), 1e-6, 1e-4, 0);
  }
}

TEST_CASE("checkpoint versions: a later version is refused, naming both versions and its build", "[io][checkpoint]") {
  const auto dir = burden_test::scratch_dir("checkpoint_versions_later");
  const std::string path = (dir / "cold.ckpt").string(), bad = (dir / "later.ckpt").string();
  ColdStudy a(tiny_settings(20, 10), tiny_materials());
  a.pour();
  discharge(a, 50);
  {
    const BuildIdFor id("git fedcba987654");
    io::save_checkpoint(path, a);
  }
  const std::string good = burden_test::read_all(path);
  ColdStudy c(tiny_settings(20, 10), tiny_materials());
  SECTION("version 3, laid out as version 2 begins: its build is named") {
    std::string b = good;
    b[8] = 3;
    write_bytes(bad, b);
    const std::string m = refusal(bad, c);
    CHECK_THAT(m, Catch::Contains("written in format version 3 by burden " BURDEN_VERSION_STRING ", git fedcba987654") &&
                      Catch::Contains("this build (burden " BURDEN_VERSION_STRING) &&
                      Catch::Contains("reads format versions 1 to 2") &&
                      Catch::Contains("go on with a build that reads version 3"));
    CHECK(c.solver().size() == 0);  // untouched
  }
  SECTION("version 7 with a header this build cannot parse: both versions still named") {
    std::string b = good;
    b[8] = 7;
    b[30] ^= 0x40;  // the header's CRC no longer matches
    write_bytes(bad, b);
    const std::string m = refusal(bad, c);
    CHECK_THAT(m, Catch::Contains("written in format version 7; this build") &&
                      Catch::Contains("reads format versions 1 to 2"));
  }
  SECTION("version 0, which no build wrote") {
    std::string b = good;
    b[8] = 0;
    write_bytes(bad, b);
    CHECK_THAT(refusal(bad, c), Catch::Contains("format version 0 was never written by burden") &&
                                    Catch::Contains("reads format versions 1 to 2"));
  }
}

TEST_CASE("checkpoint versions: a section that does not read names both versions", "[io][checkpoint]") {
  // a version-1 file whose "solver" section holds a field more than version 1's layout
  const auto dir = burden_test::scratch_dir("checkpoint_versions_layout");
  FileParts f = take_apart(burden_test::read_all(fixtures + "/core_8427580/cold_slot.ckpt"));
  REQUIRE(f.version == 1);
  for (auto& [name, b] : f.sections)
    if (name == "solver") b += std::string(8, '\0');
  const std::string bad = (dir / "grown.ckpt").string();
  write_bytes(bad, put_together(f));
  ColdStudy c(tiny_settings(60, 50), tiny_materials());
  const std::string m = refusal(bad, c);
  CHECK_THAT(m, Catch::Contains("section 'solver'") && Catch::Contains("8 bytes left unread") &&
                    Catch::Contains("the file: format version 1 by a build of December 2026") &&
                    Catch::Contains("this build: format version 2 by burden " BURDEN_VERSION_STRING));
  CHECK(c.solver().size() == 0);
}
