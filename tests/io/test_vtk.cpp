// SPDX-License-Identifier: MIT
// VTK output read back: the XML header, each appended block's byte count against its declared
// type and size, decoded values, and the .pvd collection.
#include <catch2/catch.hpp>

#include <burden/io/vtk.hpp>

#include <cstdint>
#include <cstring>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "io_test_util.hpp"

using namespace burden;

namespace {

struct Array {
  std::string type, name;
  int components = 1;
  std::size_t offset = 0;
  std::uint64_t bytes = 0;
  const char* data = nullptr;
};

std::size_t type_size(const std::string& t) {
  if (t == "Float64" || t == "Int64" || t == "UInt64") return 8;
  if (t == "Float32" || t == "Int32" || t == "UInt32") return 4;
  if (t == "UInt8") return 1;
  FAIL("unexpected type " << t);
  return 0;
}

std::string attr(const std::string& tag, const std::string& key) {
  std::smatch m;
  const std::regex re("\\b" + key + "=\"([^\"]*)\"");
  return std::regex_search(tag, m, re) ? m[1].str() : std::string();
}

// A minimal reader for the files write_*_vtp makes; it checks the block layout as it goes.
struct Vtp {
  std::string file, xml;
  std::map<std::string, std::string> piece;
  std::map<std::string, Array> arrays;  // keyed "Section/Name"

  explicit Vtp(const std::filesystem::path& p) : file(burden_test::read_all(p)) {
    const std::string marker = "<AppendedData encoding=\"raw\">";
    const std::size_t a = file.find(marker);
    REQUIRE(a != std::string::npos);
    const std::size_t us = file.find('_', a + marker.size());
    REQUIRE(us != std::string::npos);
    xml = file.substr(0, a);
    const std::size_t base = us + 1;
    CHECK(xml.find("type=\"PolyData\"") != std::string::npos);
    CHECK(xml.find("header_type=\"UInt64\"") != std::string::npos);
    CHECK(xml.find("byte_order=\"LittleEndian\"") != std::string::npos);
    std::smatch m;
    REQUIRE(std::regex_search(xml, m, std::regex("<Piece[^>]*>")));
    for (const char* k : {"NumberOfPoints", "NumberOfVerts", "NumberOfPolys", "NumberOfLines"})
      piece[k] = attr(m[0].str(), k);
    // Walk the sections in file order, so each array knows where it belongs.
    const std::regex tag("<(PointData|CellData|Points|Verts|Polys)>|<DataArray[^>]*/>");
    std::string section;
    std::size_t expect_offset = 0;
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
      const std::string t = (*it)[0].str();
      if ((*it)[1].matched) {
        section = (*it)[1].str();
        continue;
      }
      Array arr;
      arr.type = attr(t, "type");
      arr.name = attr(t, "Name");
      arr.components = std::stoi(attr(t, "NumberOfComponents"));
      CHECK(attr(t, "format") == "appended");
      arr.offset = std::stoull(attr(t, "offset"));
      CHECK(arr.offset == expect_offset);  // blocks are back to back, in tag order
      REQUIRE(base + arr.offset + 8 <= file.size());
      std::memcpy(&arr.bytes, file.data() + base + arr.offset, 8);
      arr.data = file.data() + base + arr.offset + 8;
      REQUIRE(base + arr.offset + 8 + arr.bytes <= file.size());
      expect_offset = arr.offset + 8 + arr.bytes;
      arrays[section + "/" + arr.name] = arr;
    }
    // The appended block ends exactly where the closing tags begin.
    CHECK(file.substr(base + expect_offset) == "\n</AppendedData>\n</VTKFile>\n");
  }

  const Array& get(const std::string& key) const {
    const auto it = arrays.find(key);
    if (it == arrays.end()) FAIL("no array " << key);
    return it->second;
  }
  /// Checks count * components * size == byte count, returns the tuple count.
  std::size_t tuples(const std::string& key) const {
    const Array& a = get(key);
    const std::size_t per = static_cast<std::size_t>(a.components) * type_size(a.type);
    CHECK(a.bytes % per == 0);
    return static_cast<std::size_t>(a.bytes / per);
  }
  template <class T>
  T value(const std::string& key, std::size_t k) const {
    const Array& a = get(key);
    REQUIRE(sizeof(T) == type_size(a.type));
    REQUIRE((k + 1) * sizeof(T) <= a.bytes);
    T v;
    std::memcpy(&v, a.data + k * sizeof(T), sizeof(T));
    return v;
  }
};

}  // namespace

TEST_CASE("vtk: particle file has every array with matching byte counts and values", "[io][vtk]") {
  Particles<type_list<>> p;
  for (int i = 0; i < 3; ++i)
    p.push_back({0.1 * i, 0.2, 1.0 / 3.0}, {1.5, -2.0 * i, 0.25}, {0, 0, 10.0 * i}, 0.001 * (i + 1), 2.0,
                i == 2, static_cast<std::uint32_t>(i % 2), 100 + static_cast<std::uint64_t>(i));
  p.f[1] = {3, 4, 5};
  const auto dir = burden_test::scratch_dir("vtk_particles");
  io::write_particles_vtp((dir / "p.vtp").string(), p, {{"band", {0, 1, 2}}, {"phi <&>", {0.5, 0.6, 0.7}}});
  const Vtp v(dir / "p.vtp");
  CHECK(v.piece.at("NumberOfPoints") == "3");
  CHECK(v.piece.at("NumberOfVerts") == "3");
  CHECK(v.tuples("Points/Points") == 3);
  CHECK(v.get("Points/Points").components == 3);
  CHECK(v.get("Points/Points").type == "Float64");
  for (const char* k : {"id", "radius", "material", "velocity", "angular_velocity", "force", "mass", "band"})
    CHECK(v.tuples(std::string("PointData/") + k) == 3);
  CHECK(v.get("PointData/id").type == "UInt64");
  CHECK(v.get("PointData/material").type == "UInt32");
  CHECK(v.get("PointData/velocity").components == 3);
  CHECK(v.tuples("PointData/phi &lt;&amp;&gt;") == 3);  // the name is escaped in the XML
  CHECK(v.xml.find("Name=\"phi &lt;&amp;&gt;\"") != std::string::npos);
  CHECK(v.value<std::uint64_t>("PointData/id", 2) == 102);
  CHECK(v.value<double>("PointData/radius", 1) == 0.002);
  CHECK(v.value<std::uint32_t>("PointData/material", 1) == 1);
  CHECK(v.value<double>("PointData/velocity", 3 * 2 + 1) == -4.0);
  CHECK(v.value<double>("PointData/angular_velocity", 3 * 1 + 2) == 10.0);
  CHECK(v.value<double>("PointData/force", 3 * 1 + 2) == 5.0);
  CHECK(v.value<double>("PointData/band", 2) == 2.0);
  CHECK(v.value<double>("Points/Points", 3 * 2 + 0) == 0.1 * 2);
  CHECK(v.value<double>("Points/Points", 3 * 0 + 2) == 1.0 / 3.0);
  CHECK(v.tuples("Verts/connectivity") == 3);
  CHECK(v.value<std::int64_t>("Verts/connectivity", 2) == 2);
  CHECK(v.value<std::int64_t>("Verts/offsets", 2) == 3);
}

TEST_CASE("vtk: zero particles is a valid file with empty arrays", "[io][vtk]") {
  Particles<type_list<>> p;
  const auto dir = burden_test::scratch_dir("vtk_empty");
  io::write_particles_vtp((dir / "e.vtp").string(), p);
  const Vtp v(dir / "e.vtp");
  CHECK(v.piece.at("NumberOfPoints") == "0");
  CHECK(v.tuples("Points/Points") == 0);
  CHECK(v.tuples("PointData/radius") == 0);
  CHECK(v.tuples("Verts/offsets") == 0);
}

TEST_CASE("vtk: policy fields are written where the store has them, bad extras throw", "[io][vtk]") {
  Particles<type_list<field::Temperature, field::FluidForce>> p;
  p.push_back({}, {}, {}, 0.001, 1.0, false, 0, 7);
  p.get<field::Temperature>()[0] = 412.5;
  p.get<field::FluidForce>()[0] = {0, 0, -1e-3};
  const auto dir = burden_test::scratch_dir("vtk_fields");
  io::write_particles_vtp((dir / "t.vtp").string(), p);
  const Vtp v(dir / "t.vtp");
  CHECK(v.value<double>("PointData/temperature", 0) == 412.5);
  CHECK(v.get("PointData/fluid_force").components == 3);
  CHECK(v.value<double>("PointData/fluid_force", 2) == -1e-3);
  CHECK(v.arrays.count("PointData/heat_flow") == 0);
  CHECK_THROWS_AS(io::write_particles_vtp((dir / "x.vtp").string(), p, {{"short", {}}}), std::invalid_argument);
  CHECK_THROWS_AS(io::write_particles_vtp((dir / "nodir" / "x.vtp").string(), p), std::runtime_error);
}

TEST_CASE("vtk: walls become quads (segments over the z range, planes clipped to the box)", "[io][vtk]") {
  Walls w;
  w.add(PlaneWall{{0, 0.25, 0}, {0, 1, 0}, 1});                       // y = 0.25 across the box
  w.add(PlaneWall{{0, 5, 0}, {0, 1, 0}, 1});                          // misses the box: skipped
  w.add(PolylineWall{{{0.1, 0.9}, {0.5, 0.4}, {0.9, 0.9}}, 2});         // two segments
  Box box;
  box.lo = {0, 0, -0.05};
  box.hi = {1, 1, 0.05};
  const auto dir = burden_test::scratch_dir("vtk_walls");
  io::write_walls_vtp((dir / "w.vtp").string(), w, box);
  const Vtp v(dir / "w.vtp");
  CHECK(v.piece.at("NumberOfPolys") == "3");
  CHECK(v.piece.at("NumberOfPoints") == "12");
  CHECK(v.tuples("Points/Points") == 12);
  CHECK(v.tuples("Polys/offsets") == 3);
  CHECK(v.value<std::int64_t>("Polys/offsets", 2) == 12);
  CHECK(v.tuples("CellData/material") == 3);
  CHECK(v.value<std::uint32_t>("CellData/material", 0) == 1);
  CHECK(v.value<std::uint32_t>("CellData/material", 2) == 2);
  CHECK(v.value<std::uint32_t>("CellData/wall", 1) == 2);  // index 1 (the far plane) was skipped
  double xmin = 1e9, xmax = -1e9, zmin = 1e9, zmax = -1e9;
  for (std::size_t k = 0; k < 4; ++k) {  // the plane's polygon: y = 0.25, spanning the box in x, z
    CHECK(v.value<double>("Points/Points", 3 * k + 1) == Approx(0.25));
    xmin = std::min(xmin, v.value<double>("Points/Points", 3 * k));
    xmax = std::max(xmax, v.value<double>("Points/Points", 3 * k));
    zmin = std::min(zmin, v.value<double>("Points/Points", 3 * k + 2));
    zmax = std::max(zmax, v.value<double>("Points/Points", 3 * k + 2));
  }
  CHECK(xmin == 0.0);
  CHECK(xmax == 1.0);
  CHECK(zmin == -0.05);
  CHECK(zmax == 0.05);
  CHECK(v.value<double>("Points/Points", 3 * 4 + 0) == 0.1);   // first segment, first corner
  CHECK(v.value<double>("Points/Points", 3 * 6 + 2) == 0.05);  // its third corner is at the top
}

TEST_CASE("vtk: plane cut of a box is an ordered convex polygon", "[io][vtk]") {
  Box box;  // unit cube
  const Vec3 n = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};
  const auto poly = io::detail::clip_plane_to_box({0.5, 0.5, 0.5}, n, box);
  REQUIRE(poly.size() == 6);  // the regular hexagon
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec3 e = poly[(k + 1) % 6] - poly[k];
    CHECK(norm(e) == Approx(std::sqrt(0.5)));  // neighbours in order: all sides equal
    CHECK(dot(poly[k] - Vec3{0.5, 0.5, 0.5}, n) == Approx(0).margin(1e-12));
  }
  CHECK(io::detail::clip_plane_to_box({0, 0, 2}, {0, 0, 1}, box).empty());
}

TEST_CASE("vtk: the .pvd lists every file with its time, relative to its folder", "[io][vtk]") {
  const auto dir = burden_test::scratch_dir("vtk_series");
  Particles<type_list<>> p;
  io::VtkSeries s((dir / "run.pvd").string());
  for (int k = 0; k < 3; ++k) {
    const auto f = dir / ("p_" + std::to_string(k) + ".vtp");
    io::write_particles_vtp(f.string(), p);
    s.add(0.1 * k, f.string());
  }
  s.add(0.0, (dir / "walls.vtp").string(), 1);
  CHECK(s.size() == 4);
  const std::string pvd = burden_test::read_all(dir / "run.pvd");
  CHECK(pvd.find("type=\"Collection\"") != std::string::npos);
  const std::regex ds("<DataSet timestep=\"([^\"]*)\" group=\"\" part=\"([0-9]+)\" file=\"([^\"]*)\"/>");
  std::vector<std::string> files;
  std::vector<double> times;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), ds); it != std::sregex_iterator(); ++it) {
    times.push_back(std::stod((*it)[1].str()));
    files.push_back((*it)[3].str());
  }
  CHECK(files == std::vector<std::string>{"p_0.vtp", "p_1.vtp", "p_2.vtp", "walls.vtp"});
  REQUIRE(times.size() == 4);
  CHECK(times[2] == 0.1 * 2);  // %.17g: exact
  CHECK(!std::filesystem::exists(dir / "run.pvd.tmp"));
}
