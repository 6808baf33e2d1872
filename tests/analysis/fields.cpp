// SPDX-License-Identifier: MIT
// analysis::SlabField (cell means of velocity, solid fraction, temperature over samples; centre and
// divided splits), FlowZones on synthetic velocity fields, ResidenceTime on synthetic charge and
// discharge events, mean_temperature / temperature_map, and the PNG and .vti writers read back.
#include <catch2/catch.hpp>

#include <burden/analysis/fields.hpp>
#include <burden/analysis/residence.hpp>
#include <burden/analysis/zones.hpp>
#include <burden/core/particles.hpp>
#include <burden/io/checkpoint.hpp>
#include <burden/io/vtk_grid.hpp>
#include <burden/report/field_map.hpp>
#include <burden/report/field_output.hpp>
#include <burden/report/png.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

using namespace burden;
using analysis::Zone;

namespace {

using Hot = Particles<type_list<field::Temperature>>;
using Cold = Particles<type_list<>>;

double ball(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }

std::filesystem::path scratch(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path d = fs::temp_directory_path() / ("burden_analysis_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void add_hot(Hot& p, Vec3 x, Vec3 v, double r, double m, double t, std::uint64_t id) {
  p.push_back(x, v, {}, r, m, false, 0, id);
  p.get<field::Temperature>().back() = t;
}

// ---- PNG read-back: chunk CRCs (bitwise, independent of the encoder) and IHDR ----
std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | p[3];
}
std::uint32_t crc_bitwise(const unsigned char* d, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= d[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}
/// Parses a PNG file's chunks; returns {width, height}.
std::pair<std::uint32_t, std::uint32_t> check_png_file(const std::filesystem::path& path) {
  const std::string s = slurp(path);
  const auto* f = reinterpret_cast<const unsigned char*>(s.data());
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  REQUIRE(s.size() > 8 + 25);
  REQUIRE(std::memcmp(f, sig, 8) == 0);
  std::size_t p = 8;
  std::uint32_t w = 0, h = 0;
  bool ihdr = false, idat = false, iend = false;
  while (p < s.size()) {
    REQUIRE(p + 12 <= s.size());
    const std::uint32_t len = be32(f + p);
    REQUIRE(p + 12 + len <= s.size());
    const std::string type(s.data() + p + 4, 4);
    CHECK(crc_bitwise(f + p + 4, len + 4) == be32(f + p + 8 + len));
    if (type == "IHDR") {
      ihdr = true;
      w = be32(f + p + 8);
      h = be32(f + p + 12);
      CHECK(f[p + 16] == 8);
      CHECK(f[p + 17] == 2);
    }
    idat = idat || type == "IDAT";
    iend = iend || type == "IEND";
    p += 12 + len;
  }
  CHECK((ihdr && idat && iend));
  CHECK(p == s.size());
  return {w, h};
}

/// The plot area inside its 1-px black frame: the top-left inner pixel of the only W x H area
/// whose frame (one pixel out) is black all round.
std::pair<int, int> find_plot(const io::Image& img, int W, int H) {
  const io::Rgb ink{0, 0, 0};
  std::vector<std::pair<int, int>> found;
  for (int y = 0; y + H + 1 < img.height(); ++y)
    for (int x = 0; x + W + 1 < img.width(); ++x) {
      if (!(img.at(x, y) == ink)) continue;
      bool ok = true;
      for (int k = 0; k < W + 2 && ok; ++k) ok = img.at(x + k, y) == ink && img.at(x + k, y + H + 1) == ink;
      for (int k = 0; k < H + 2 && ok; ++k) ok = img.at(x, y + k) == ink && img.at(x + W + 1, y + k) == ink;
      if (ok) found.push_back({x + 1, y + 1});
    }
  REQUIRE(found.size() == 1);
  return found[0];
}

// ---- .vti read-back ----
std::string attr(const std::string& tag, const std::string& key) {
  std::smatch m;
  const std::regex re("\\b" + key + "=\"([^\"]*)\"");
  return std::regex_search(tag, m, re) ? m[1].str() : std::string();
}
struct Vti {
  struct Array {
    std::string type, section;
    int components = 1;
    std::uint64_t bytes = 0;
    const char* data = nullptr;
  };
  std::string file, xml;
  std::map<std::string, Array> arrays;  // keyed "Section/Name"
  explicit Vti(const std::filesystem::path& p) : file(slurp(p)) {
    const std::string marker = "<AppendedData encoding=\"raw\">";
    const std::size_t a = file.find(marker);
    REQUIRE(a != std::string::npos);
    const std::size_t us = file.find('_', a + marker.size());
    REQUIRE(us != std::string::npos);
    xml = file.substr(0, a);
    CHECK(xml.find("<VTKFile type=\"ImageData\" version=\"1.0\"") != std::string::npos);
    CHECK(xml.find("header_type=\"UInt64\"") != std::string::npos);
    const std::size_t base = us + 1;
    const std::regex tag("<(PointData|CellData)>|<DataArray[^>]*/>");
    std::string section;
    std::size_t expect = 0;
    for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
      const std::string t = (*it)[0].str();
      if ((*it)[1].matched) { section = (*it)[1].str(); continue; }
      Array arr;
      arr.type = attr(t, "type");
      arr.section = section;
      arr.components = std::stoi(attr(t, "NumberOfComponents"));
      CHECK(attr(t, "format") == "appended");
      const std::size_t off = std::stoull(attr(t, "offset"));
      CHECK(off == expect);
      REQUIRE(base + off + 8 <= file.size());
      std::memcpy(&arr.bytes, file.data() + base + off, 8);
      arr.data = file.data() + base + off + 8;
      REQUIRE(base + off + 8 + arr.bytes <= file.size());
      expect = off + 8 + arr.bytes;
      arrays[section + "/" + attr(t, "Name")] = arr;
    }
    CHECK(file.substr(base + expect) == "\n</AppendedData>\n</VTKFile>\n");
  }
  const Array& get(const std::string& k) const {
    const auto it = arrays.find(k);
    if (it == arrays.end()) FAIL("no array " << k);
    return it->second;
  }
  template <class T>
  T value(const std::string& k, std::size_t i) const {
    const Array& a = get(k);
    REQUIRE((i + 1) * sizeof(T) <= a.bytes);
    T v;
    std::memcpy(&v, a.data + i * sizeof(T), sizeof(T));
    return v;
  }
};

/// A velocity field resembling MODEL.md section 6's picture of the slot, on the thesis's 20 x 44
/// mesh of 3.0 m x 6.6 m, with v_ref = 1: plug flow down the upper bed; low in the centre between
/// the tips a motionless deadman; above each screw near its wall a slow zone; above each tip a
/// fast, converging funnel.
struct SlotPattern {
  int nx = 20, ny = 44;
  double w = 3.0, h = 6.6, tip = 0.9;
  std::vector<Vec3> v;
  std::vector<double> phi;
  SlotPattern() {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5) * w / nx, y = (j + 0.5) * h / ny;
        const double xs = std::min(x, w - x);  // distance from the nearer wall
        const double side = x < 0.5 * w ? 1.0 : -1.0;
        Vec3 u{0.0, -1.0, 0.0};  // plug
        if (y < 1.2 && std::abs(x - 0.5 * w) < 0.45) u = {0.0, 0.0, 0.0};                       // deadman
        else if (y < 1.5 && xs < tip - 0.3) u = {0.0, -0.15, 0.0};                             // above the screw
        else if (y < 2.4 && std::abs(xs - tip) < 0.45) u = {side * -0.3 * (xs - tip) / 0.45, -2.2, 0.0};  // funnel
        else if (y < 2.4 && xs >= tip + 0.45) u = {side * -0.8, -0.9, 0.0};                     // converging flank
        v.push_back(u);
        phi.push_back(y > 6.3 ? 0.05 : 0.6);  // the free board above the burden
      }
  }
};

}  // namespace

// ============================================================== SlabField

TEST_CASE("SlabField: one sample gives the mass-weighted velocity, volume fraction and temperature",
          "[analysis][fields]") {
  // 2 x 2 cells of 0.5 x 0.5 over a slab 0.5 deep: V_cell = 0.125 m^3
  analysis::SlabField f(2, 2, {0, 0, 0}, {1, 1, 0.5});
  REQUIRE(f.size() == 4);
  CHECK(f.cell_volume() == Approx(0.125).epsilon(1e-15));
  CHECK(f.dx() == 0.5);
  CHECK(f.depth() == 0.5);
  CHECK(f.index(1, 0) == 1);
  CHECK(f.index(0, 1) == 2);
  CHECK(f.ij(3) == std::array<int, 2>{1, 1});
  CHECK(f.centre(1).x == 0.75);
  CHECK(f.centre(1).y == 0.25);
  CHECK(f.centre(1).z == 0.25);
  Hot p;
  const double r = 0.1;  // each sphere well inside its cell: divided split = centre split
  add_hot(p, {0.15, 0.20, 0.25}, {1, 0, 0.5}, r, 2.0, 300.0, 1);
  add_hot(p, {0.35, 0.30, 0.10}, {0, -3, 0}, r, 1.0, 600.0, 2);
  add_hot(p, {0.70, 0.80, 0.40}, {0.2, -0.4, 0}, 0.05, 5.0, 1000.0, 3);
  add_hot(p, {2.00, 0.50, 0.25}, {9, 9, 9}, r, 1.0, 9999.0, 4);  // outside: left out
  f.add(p);
  CHECK(f.samples() == 1);
  CHECK(f.total_weight() == 1.0);
  CHECK(f.has_temperature());
  CHECK(f.mean_outside() == 1.0);
  const Vec3 u0 = f.velocity(0);
  CHECK(u0.x == Approx(2.0 / 3.0).epsilon(1e-14));
  CHECK(u0.y == Approx(-1.0).epsilon(1e-14));
  CHECK(u0.z == Approx(1.0 / 3.0).epsilon(1e-14));
  CHECK(f.speed(0) == Approx(std::hypot(2.0 / 3.0, 1.0)).epsilon(1e-14));  // in-plane: z left out
  CHECK(f.solid_fraction(0) == Approx(2 * ball(r) / 0.125).epsilon(1e-13));
  CHECK(f.temperature(0) == Approx(400.0).epsilon(1e-14));  // (2 x 300 + 600) / 3
  CHECK(f.mean_count(0) == 2.0);
  CHECK(f.centres(0) == 2);
  CHECK(f.mass(0) == 3.0);
  // the third particle alone in cell (1, 1)
  CHECK(f.velocity(3).x == Approx(0.2));
  CHECK(f.velocity(3).y == Approx(-0.4));
  CHECK(f.temperature(3) == 1000.0);
  CHECK(f.solid_fraction(3) == Approx(ball(0.05) / 0.125).epsilon(1e-13));
  // empty cells: NaN velocity and temperature, no solid
  for (std::size_t c : {std::size_t{1}, std::size_t{2}}) {
    CHECK(f.empty(c));
    CHECK(std::isnan(f.velocity(c).x));
    CHECK(std::isnan(f.speed(c)));
    CHECK(std::isnan(f.temperature(c)));
    CHECK(f.solid_fraction(c) == 0.0);
    CHECK(f.mean_count(c) == 0.0);
  }
  CHECK_FALSE(f.empty(0));
  // whole-field accessors agree with the per-cell ones
  CHECK(f.solid_fractions()[3] == f.solid_fraction(3));
  CHECK(f.temperatures()[0] == f.temperature(0));
  CHECK(f.velocities()[0].y == u0.y);
  CHECK(f.mean_counts()[0] == 2.0);
  // reset forgets the samples
  f.reset();
  CHECK(f.samples() == 0);
  CHECK(f.empty(0));
  CHECK(f.solid_fraction(0) == 0.0);
  CHECK_FALSE(f.has_temperature());
}

TEST_CASE("SlabField: time averages over samples, and weighted samples", "[analysis][fields]") {
  analysis::SlabField f(2, 1, {0, 0, 0}, {1, 0.5, 0.5});
  const double r = 0.1, vc = f.cell_volume();
  Hot p;
  add_hot(p, {0.25, 0.25, 0.25}, {0, -1, 0}, r, 1.0, 300.0, 1);
  f.add(p);
  // second sample: the particle moved into cell 1; a heavier one (m 3) now sits in cell 0
  p.x[0] = {0.75, 0.25, 0.25};
  p.v[0] = {0, -2, 0};
  add_hot(p, {0.25, 0.25, 0.25}, {0, -5, 0}, r, 3.0, 500.0, 2);
  f.add(p);
  CHECK(f.samples() == 2);
  // cell 0: sum m v / sum m over both samples = (1 x -1 + 3 x -5) / 4
  CHECK(f.velocity(0).y == Approx(-4.0).epsilon(1e-14));
  CHECK(f.temperature(0) == Approx((300.0 + 3 * 500.0) / 4).epsilon(1e-14));
  CHECK(f.solid_fraction(0) == Approx(ball(r) / vc).epsilon(1e-13));  // occupied in both samples
  CHECK(f.solid_fraction(1) == Approx(0.5 * ball(r) / vc).epsilon(1e-13));  // in one of two
  CHECK(f.mean_count(1) == 0.5);
  CHECK(f.mass(0) == 2.0);  // (1 + 3) / 2 per sample
  CHECK(f.velocity(1).y == -2.0);
  // weights: the first sample stands for 3 s, the second for 1 s
  analysis::SlabField g(2, 1, {0, 0, 0}, {1, 0.5, 0.5});
  Hot q;
  add_hot(q, {0.25, 0.25, 0.25}, {0, -1, 0}, r, 1.0, 300.0, 1);
  g.add(q, 3.0);
  q.v[0] = {0, -5, 0};
  q.x[0] = {0.75, 0.25, 0.25};
  g.add(q, 1.0);
  CHECK(g.total_weight() == 4.0);
  CHECK(g.solid_fraction(0) == Approx(0.75 * ball(r) / vc).epsilon(1e-13));
  CHECK(g.solid_fraction(1) == Approx(0.25 * ball(r) / vc).epsilon(1e-13));
  CHECK(g.mean_count(0) == 0.75);
  CHECK_THROWS_AS(g.add(q, 0.0), ParameterError);
  CHECK_THROWS_AS(g.add(q, -1.0), ParameterError);
}

TEST_CASE("SlabField: the divided split shares a sphere between the cells it overlaps", "[analysis][fields]") {
  const double r = 0.2;
  Cold p;
  p.push_back({0.5, 0.25, 0.1}, {0, -1, 0}, {}, r, 2.0, false, 0, 1);  // centred on the face x = 0.5
  SECTION("solid divided, velocity by centre (the defaults)") {
    analysis::SlabField f(2, 2, {0, 0, 0}, {1, 1, 0.2});
    f.add(p);
    CHECK(f.solid_fraction(0) == Approx(0.5 * ball(r) / f.cell_volume()).epsilon(1e-13));
    CHECK(f.solid_fraction(1) == Approx(0.5 * ball(r) / f.cell_volume()).epsilon(1e-13));
    CHECK(f.solid_fraction(2) == 0.0);
    // the centre x = 0.5 lies on the face: the cell above it (floor(0.5 / 0.5) = 1) holds it
    CHECK(f.empty(0));
    CHECK(f.mass(1) == 2.0);
    CHECK(f.velocity(1).y == -1.0);
    CHECK_FALSE(f.has_temperature());
    CHECK(std::isnan(f.temperature(1)));
  }
  SECTION("both by centre") {
    analysis::SlabField f(2, 2, {0, 0, 0}, {1, 1, 0.2}, {analysis::Split::centre, analysis::Split::centre});
    f.add(p);
    CHECK(f.solid_fraction(0) == 0.0);
    CHECK(f.solid_fraction(1) == Approx(ball(r) / f.cell_volume()).epsilon(1e-13));
  }
  SECTION("both divided: the mass is shared too; at a corner a quarter in each cell") {
    analysis::SlabField f(2, 2, {0, 0, 0}, {1, 1, 0.2}, {analysis::Split::divided, analysis::Split::divided});
    f.add(p);
    CHECK(f.mass(0) == Approx(1.0).epsilon(1e-14));
    CHECK(f.mass(1) == Approx(1.0).epsilon(1e-14));
    CHECK(f.velocity(0).y == Approx(-1.0).epsilon(1e-14));
    Cold q;
    q.push_back({0.5, 0.5, 0.1}, {0, 0, 0}, {}, r, 4.0, false, 0, 1);
    f.reset();
    f.add(q);
    for (std::size_t c = 0; c < 4; ++c) {
      CHECK(f.mass(c) == Approx(1.0).epsilon(1e-14));
      CHECK(f.solid_fraction(c) == Approx(0.25 * ball(r) / f.cell_volume()).epsilon(1e-13));
    }
  }
  SECTION("a sphere off-centre in its cell: the spherical cap beyond the face goes next door") {
    // centre 0.1 m left of the face x = 0.5: the cap beyond it is (1 - t)^2 (2 + t) / 4 of the
    // sphere with t = 0.1 / 0.2
    Cold q;
    q.push_back({0.4, 0.25, 0.1}, {0, 0, 0}, {}, r, 1.0, false, 0, 1);
    analysis::SlabField f(2, 2, {0, 0, 0}, {1, 1, 0.2});
    f.add(q);
    const double t = 0.5, cap = 0.25 * (1 - t) * (1 - t) * (2 + t);
    CHECK(f.solid_fraction(1) == Approx(cap * ball(r) / f.cell_volume()).epsilon(1e-12));
    CHECK(f.solid_fraction(0) == Approx((1 - cap) * ball(r) / f.cell_volume()).epsilon(1e-12));
  }
  SECTION("cells narrower than a radius cannot take the divided split") {
    analysis::SlabField f(10, 2, {0, 0, 0}, {1, 1, 0.2});  // dx = 0.1 < r
    CHECK_THROWS_AS(f.add(p), ParameterError);
    analysis::SlabField g(10, 2, {0, 0, 0}, {1, 1, 0.2}, {analysis::Split::centre, analysis::Split::centre});
    CHECK_NOTHROW(g.add(p));
  }
  CHECK_THROWS_AS(analysis::SlabField(0, 2, {0, 0, 0}, {1, 1, 1}), ParameterError);
  CHECK_THROWS_AS(analysis::SlabField(2, 2, {0, 0, 0}, {1, 0, 1}), ParameterError);
}

TEST_CASE("SlabField: a settled lattice has the solid fraction of its packing", "[analysis][fields]") {
  // simple cubic lattice of touching spheres, d = 0.06, 4 deep over a 0.96 x 0.96 slab: pi / 6
  // in every cell of 0.24 m (4 spheres across), by either split
  const double d = 0.06;
  Cold p;
  std::uint64_t id = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < 4; ++k) p.push_back({(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, {0, -0.1, 0}, {}, d / 2, 1.0, false, 0, id++);
  for (const auto split : {analysis::Split::centre, analysis::Split::divided}) {
    analysis::SlabField f(4, 4, {0, 0, 0}, {0.96, 0.96, 0.24}, {split, split});
    f.add(p);
    for (std::size_t c = 0; c < f.size(); ++c) {
      CHECK(f.solid_fraction(c) == Approx(std::numbers::pi / 6).epsilon(1e-12));
      CHECK(f.velocity(c).y == Approx(-0.1).epsilon(1e-14));
    }
    CHECK(f.descent_speed(0.0, 1.0) == Approx(0.1).epsilon(1e-14));
    CHECK(f.descent_speed(5.0, 6.0) == 0.0);  // no cells there
  }
}

TEST_CASE("SlabField: CSV rows, one per cell, read back", "[analysis][fields]") {
  analysis::SlabField f(3, 2, {0, 0, 0}, {1.5, 1, 0.3});
  Hot p;
  add_hot(p, {0.25, 0.25, 0.1}, {0.5, -1.25, 0}, 0.1, 2.0, 350.0, 1);
  f.add(p);
  const auto rows = f.csv_rows();
  const auto header = analysis::SlabField::csv_header();
  REQUIRE(rows.size() == 6);
  REQUIRE(rows[0].size() == header.size());
  CHECK(rows[0][4] == 0.5);
  CHECK(rows[0][5] == -1.25);
  CHECK(rows[0][9] == 350.0);
  CHECK(std::isnan(rows[1][4]));
  CHECK(rows[5][0] == 2.0);
  CHECK(rows[5][1] == 1.0);
  CHECK(rows[5][2] == 1.25);
  const auto dir = scratch("csv");
  const std::vector<double> zone{3, 0, 0, 0, 0, 0};
  f.write_csv((dir / "f.csv").string(), zone);
  std::istringstream in(slurp(dir / "f.csv"));
  std::string line;
  std::getline(in, line);
  CHECK(line == "i,j,x_m,y_m,vx_m_s,vy_m_s,vz_m_s,speed_m_s,solid_fraction,temperature_K,mean_count,mass_kg,zone");
  std::vector<std::vector<double>> back;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    back.push_back(row);
  }
  REQUIRE(back.size() == 6);
  REQUIRE(back[0].size() == 13);
  CHECK(back[0][7] == rows[0][7]);  // full precision
  CHECK(back[0][8] == rows[0][8]);
  CHECK(back[0][12] == 3.0);
  CHECK(std::isnan(back[1][9]));  // "nan" reads back as NaN
  CHECK_THROWS_AS(f.write_csv((dir / "g.csv").string(), std::vector<double>{1, 2}), ParameterError);
}

TEST_CASE("mean_temperature and temperature_map are mass-weighted", "[analysis][fields]") {
  Hot p;
  add_hot(p, {0.25, 0.25, 0.1}, {}, 0.05, 1.0, 300.0, 1);
  add_hot(p, {0.30, 0.30, 0.1}, {}, 0.05, 3.0, 700.0, 2);
  add_hot(p, {0.75, 0.75, 0.1}, {}, 0.05, 2.0, 1000.0, 3);
  CHECK(analysis::mean_temperature(p) == Approx((300.0 + 3 * 700.0 + 2 * 1000.0) / 6).epsilon(1e-14));
  CHECK(std::isnan(analysis::mean_temperature(Hot{})));
  const analysis::SlabField t = analysis::temperature_map(p, 2, 2, {0, 0, 0}, {1, 1, 0.2});
  CHECK(t.samples() == 1);
  CHECK(t.temperature(0) == Approx(600.0).epsilon(1e-14));  // (300 + 3 x 700) / 4
  CHECK(t.temperature(3) == 1000.0);
  CHECK(std::isnan(t.temperature(1)));
  static_assert(!analysis::detail::has_temperature<Cold>);
  static_assert(analysis::detail::has_temperature<Hot>);
}

// ============================================================== flow zones

TEST_CASE("FlowZones: each criterion on either side of its threshold", "[analysis][zones]") {
  const analysis::ZoneCriteria c;  // 0.05, 0.3, 1.5, 30 deg, phi 0.2
  const double v = 0.04, phi = 0.6;
  auto z = [&](double ux, double uy, double ph = 0.6) { return analysis::classify({ux * v, uy * v, 7.0}, ph, v, c); };
  CHECK(z(0, 0) == Zone::stagnant);
  CHECK(z(0, -0.049) == Zone::stagnant);
  CHECK(z(0.03, -0.03) == Zone::stagnant);  // speed 0.042
  CHECK(z(0, -0.051) == Zone::quasi_stagnant);
  CHECK(z(0.2, 0.1) == Zone::quasi_stagnant);  // any direction when that slow
  CHECK(z(0, -0.29) == Zone::quasi_stagnant);
  CHECK(z(0, -0.31) == Zone::plug);
  CHECK(z(0, -1.0) == Zone::plug);
  CHECK(z(0, -1.49) == Zone::plug);
  CHECK(z(0, -1.51) == Zone::funnel);
  const double t29 = std::tan(29.0 * std::numbers::pi / 180), t31 = std::tan(31.0 * std::numbers::pi / 180);
  CHECK(z(t29, -1.0) == Zone::plug);    // 29 deg off vertical (speed 1.14)
  CHECK(z(-t29, -1.0) == Zone::plug);   // either side
  CHECK(z(t31, -1.0) == Zone::funnel);  // 31 deg: converging
  CHECK(z(-t31, -1.0) == Zone::funnel);
  CHECK(z(1.0, 0.0) == Zone::funnel);   // sideways
  CHECK(z(0.0, 1.0) == Zone::funnel);   // upward
  CHECK(z(0, -1, 0.19) == Zone::empty);
  CHECK(z(0, -1, 0.21) == Zone::plug);
  CHECK(analysis::classify({NAN, NAN, NAN}, phi, v, c) == Zone::empty);
  CHECK(analysis::classify({0, -v, 0}, NAN, v, c) == Zone::plug);  // unknown phi: not checked
  // the z component (along the periodic depth) does not count
  CHECK(z(0, 0) == analysis::classify({0, 0, 100.0}, phi, v, c));
  CHECK(std::string(analysis::zone_name(Zone::quasi_stagnant)) == "quasi-stagnant");
}

TEST_CASE("FlowZones: synthetic fields with known answers", "[analysis][zones]") {
  const int nx = 6, ny = 8;
  const std::size_t n = nx * ny;
  const double v_ref = 0.0335;
  const std::vector<double> phi(n, 0.6);
  SECTION("uniform descent at v_ref: plug everywhere") {
    const std::vector<Vec3> u(n, Vec3{0, -v_ref, 0});
    const analysis::FlowZones z(nx, ny, u, phi, v_ref);
    CHECK(z.count(Zone::plug) == n);
    CHECK(z.fraction(Zone::plug) == 1.0);
    CHECK(z.fraction(Zone::empty) == 0.0);
    for (int v : z.map()) CHECK(v == static_cast<int>(Zone::plug));
  }
  SECTION("a field at rest: stagnant everywhere") {
    const std::vector<Vec3> u(n, Vec3{});
    const analysis::FlowZones z(nx, ny, u, phi, v_ref);
    CHECK(z.count(Zone::stagnant) == n);
  }
  SECTION("a fast central column: funnel there, plug around it") {
    std::vector<Vec3> u(n, Vec3{0, -v_ref, 0});
    for (int j = 0; j < ny; ++j)
      for (int i = 2; i <= 3; ++i) u[std::size_t(j * nx + i)] = {0, -3 * v_ref, 0};
    const analysis::FlowZones z(nx, ny, u, phi, v_ref);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) CHECK(z.at(i, j) == (i == 2 || i == 3 ? Zone::funnel : Zone::plug));
    CHECK(z.count(Zone::funnel) == 2 * ny);
    CHECK(z.fraction(Zone::funnel) == Approx(1.0 / 3.0));
  }
  SECTION("slow walls and an empty top row") {
    std::vector<Vec3> u(n, Vec3{0, -v_ref, 0});
    std::vector<double> ph = phi;
    for (int j = 0; j < ny; ++j) {
      u[std::size_t(j * nx)] = {0, -0.1 * v_ref, 0};
      u[std::size_t(j * nx + nx - 1)] = {0, -0.1 * v_ref, 0};
    }
    for (int i = 0; i < nx; ++i) ph[std::size_t((ny - 1) * nx + i)] = 0.0;
    const analysis::FlowZones z(nx, ny, u, ph, v_ref);
    CHECK(z.at(0, 3) == Zone::quasi_stagnant);
    CHECK(z.at(nx - 1, 3) == Zone::quasi_stagnant);
    CHECK(z.at(2, 3) == Zone::plug);
    CHECK(z.at(2, ny - 1) == Zone::empty);
    CHECK(z.count(Zone::empty) == std::size_t(nx));
    CHECK(z.fraction(Zone::quasi_stagnant) == Approx(2.0 * (ny - 1) / double(nx * (ny - 1))));
  }
  SECTION("the slot's expected picture (MODEL.md section 6) is classified region by region") {
    const SlotPattern s;
    const analysis::FlowZones z(s.nx, s.ny, s.v, s.phi, 1.0);
    auto at = [&](double x, double y) {
      return z.at(static_cast<int>(x / s.w * s.nx), static_cast<int>(y / s.h * s.ny));
    };
    CHECK(at(1.5, 5.0) == Zone::plug);           // top
    CHECK(at(1.5, 0.3) == Zone::stagnant);       // deadman, low in the centre
    CHECK(at(0.2, 0.5) == Zone::quasi_stagnant); // above the screw near the wall
    CHECK(at(2.8, 0.5) == Zone::quasi_stagnant);
    CHECK(at(0.9, 1.0) == Zone::funnel);         // above the tips
    CHECK(at(2.1, 1.0) == Zone::funnel);
    CHECK(at(1.5, 6.5) == Zone::empty);          // the free board
    for (const Zone k : {Zone::stagnant, Zone::quasi_stagnant, Zone::plug, Zone::funnel}) CHECK(z.count(k) > 0);
  }
  SECTION("bad input") {
    const std::vector<Vec3> u(n, Vec3{});
    CHECK_THROWS_AS(analysis::FlowZones(nx, ny, u, phi, 0.0), ParameterError);
    CHECK_THROWS_AS(analysis::FlowZones(nx + 1, ny, u, phi, v_ref), ParameterError);
    CHECK_THROWS_AS(analysis::FlowZones(nx, ny, u, std::vector<double>(3, 0.6), v_ref), ParameterError);
    analysis::ZoneCriteria c;
    c.quasi_stagnant = 0.01;  // below the stagnant threshold
    CHECK_THROWS_AS(analysis::FlowZones(nx, ny, u, phi, v_ref, c), ParameterError);
    c = {};
    c.funnel_angle = 0.0;
    CHECK_THROWS_AS(c.validate(), ParameterError);
  }
}

TEST_CASE("FlowZones from particles through a SlabField, and the mean descent speed", "[analysis][zones]") {
  // the thesis's ch. 4 case: 36.14 kg/s of rho 2500 through 3.0 m x 0.24 m at phi 0.6
  CHECK(analysis::mean_descent_speed(36.14, 2500, 3.0, 0.24, 0.6) == Approx(36.14 / (2500 * 0.6 * 0.72)).epsilon(1e-15));
  CHECK(analysis::mean_descent_speed(36.14, 2500, 3.0, 0.24, 0.6) == Approx(0.033463).epsilon(1e-4));
  CHECK_THROWS_AS(analysis::mean_descent_speed(0.0, 2500, 3.0, 0.24, 0.6), ParameterError);
  CHECK_THROWS_AS(analysis::mean_descent_speed(1.0, 2500, 3.0, 0.24, 1.2), ParameterError);
  // a 3 x 1 slab of 0.24 m cells holding a lattice: left column at rest, middle descending at
  // v_ref, right fast; 4 x 4 x 4 spheres of 0.06 m per cell (phi = pi / 6)
  const double d = 0.06, v_ref = 0.03;
  Cold p;
  std::uint64_t id = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const double vy = i < 4 ? 0.0 : (i < 8 ? -v_ref : -2.0 * v_ref);
        p.push_back({(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, {0, vy, 0}, {}, d / 2, 1.0, false, 0, id++);
      }
  analysis::SlabField f(3, 1, {0, 0, 0}, {0.72, 0.24, 0.24});
  for (int t = 0; t < 3; ++t) f.add(p);
  const analysis::FlowZones z(f, v_ref);
  CHECK(z.zone(0) == Zone::stagnant);
  CHECK(z.zone(1) == Zone::plug);
  CHECK(z.zone(2) == Zone::funnel);
  CHECK(z.reference_speed() == v_ref);
  CHECK(z.values()[2] == 4.0);
  CHECK(f.descent_speed(0, 1) == Approx(v_ref).epsilon(1e-14));  // mass-weighted over the band
}

// ============================================================== residence time

TEST_CASE("ResidenceTime: synthetic charge and discharge events", "[analysis][residence]") {
  analysis::ResidenceTime rt;
  Cold bed;
  for (std::uint64_t id = 1; id <= 4; ++id) bed.push_back({}, {}, {}, 0.03, 1.0, false, 0, id);
  rt.enter_all(bed, 10.0);
  CHECK(rt.in_bed() == 4);
  CHECK(rt.in_bed(3));
  // the screws take 1 and 2; they are charged again with the new ids 5 and 6 (TopCharger's way)
  struct Removed { std::uint64_t id; };
  CHECK(rt.leave_all(std::vector<Removed>{{1}, {2}}, 14.0) == 2);
  rt.enter(5, 14.0);
  rt.enter(6, 14.0);
  CHECK_FALSE(rt.in_bed(1));
  CHECK(rt.leave(3, 20.0));
  CHECK(rt.leave(5, 21.0));   // 7 s
  CHECK(rt.leave(6, 26.0));   // 12 s
  CHECK_FALSE(rt.leave(99, 26.0));  // never entered
  CHECK(rt.unknown() == 1);
  CHECK(rt.completed() == 5);
  CHECK(rt.in_bed() == 1);    // id 4
  CHECK(rt.mean_age(30.0) == 20.0);
  // all: 4, 4, 10, 7, 12
  const auto s = rt.stats();
  CHECK(s.count == 5);
  CHECK(s.mean == Approx(37.0 / 5).epsilon(1e-15));
  CHECK(s.min == 4.0);
  CHECK(s.max == 12.0);
  CHECK(s.p50 == 7.0);
  CHECK(s.p10 == Approx(4.0).epsilon(1e-15));               // sorted 4 4 7 10 12: h = 0.4
  CHECK(s.p90 == Approx(10.0 + 0.6 * 2.0).epsilon(1e-15));  // h = 3.6
  const double var = ((4 - 7.4) * (4 - 7.4) * 2 + (7 - 7.4) * (7 - 7.4) + (10 - 7.4) * (10 - 7.4) + (12 - 7.4) * (12 - 7.4)) / 4;
  CHECK(s.stddev == Approx(std::sqrt(var)).epsilon(1e-14));
  // cohorts: the charged ones (7, 12) and the initial fill (4, 4, 10)
  const auto c = rt.stats(analysis::Cohort::charged);
  CHECK(c.count == 2);
  CHECK(c.mean == 9.5);
  CHECK(c.p50 == 9.5);
  CHECK(rt.stats(analysis::Cohort::initial).count == 3);
  CHECK(rt.times(analysis::Cohort::initial) == std::vector<double>{4.0, 4.0, 10.0});
  CHECK(rt.quantile(1.0) == 12.0);
  CHECK(rt.quantile(0.0) == 4.0);
  // histogram over [0, 12] in 4 bins of 3 s: 4 4 | 7 | 10 12 (12 in the last bin)
  const auto h = rt.histogram(4);
  CHECK(h.width == 3.0);
  CHECK(h.counts == std::vector<std::size_t>{0, 2, 1, 2});
  CHECK(h.total() == 5);
  CHECK(h.centre(1) == 4.5);
  const auto h2 = rt.histogram(2, analysis::Cohort::all, 5.0, 11.0);
  CHECK(h2.below == 2);
  CHECK(h2.above == 1);
  CHECK(h2.counts == std::vector<std::size_t>{1, 1});
  // records
  CHECK(rt.records()[0].id == 1);
  CHECK(rt.records()[0].initial);
  CHECK(rt.records()[3].time() == 7.0);
  // an id may come back after it left; not while it is in the bed; nor leave before it entered
  CHECK_NOTHROW(rt.enter(1, 30.0));
  CHECK_THROWS_AS(rt.enter(1, 31.0), ParameterError);
  CHECK_THROWS_AS(rt.leave(1, 29.0), ParameterError);
  CHECK_THROWS_AS(rt.enter(7, NAN), ParameterError);
  rt.reset();
  CHECK(rt.completed() == 0);
  CHECK(rt.in_bed() == 0);
  CHECK(std::isnan(rt.stats().mean));
  CHECK(std::isnan(rt.mean_age(1.0)));
  CHECK(std::isnan(rt.quantile(0.5)));
}

TEST_CASE("ResidenceTime: a checkpoint holds the bed and the records, in a fixed order", "[analysis][residence]") {
  // the same events in two insertion orders give the same bytes; a loaded copy goes on as the original
  analysis::ResidenceTime a, b;
  for (std::uint64_t id = 0; id < 50; ++id) a.enter(id, 0.0, true);
  for (std::uint64_t id = 50; id-- > 0;) b.enter(id, 0.0, true);
  for (analysis::ResidenceTime* r : {&a, &b}) {
    for (std::uint64_t id = 0; id < 20; id += 3) r->leave(id, 1.0 + 0.1 * double(id));
    r->enter(100, 2.5);
    r->enter(101, 2.75);
    r->leave(100, 4.0);
    r->leave(999, 4.0);  // unknown
  }
  io::SectionOut oa, ob;
  a.save(oa);
  b.save(ob);
  CHECK(oa.bytes() == ob.bytes());
  analysis::ResidenceTime c;
  c.enter(7, 0.0);  // replaced by the load
  io::SectionIn in("mem", "residence", oa.bytes().data(), oa.bytes().size());
  c.load(in);
  CHECK_NOTHROW(in.finish());
  CHECK(c.in_bed() == a.in_bed());
  CHECK(c.completed() == a.completed());
  CHECK(c.unknown() == 1);
  CHECK(c.in_bed(101));
  CHECK_FALSE(c.in_bed(0));
  for (analysis::ResidenceTime* r : {&a, &c}) {
    r->leave(101, 6.0);
    r->leave(40, 6.5);
  }
  CHECK(c.times() == a.times());
  CHECK(c.times(analysis::Cohort::charged) == std::vector<double>{1.5, 3.25});
  CHECK(c.stats().p90 == a.stats().p90);
  CHECK(c.mean_age(10.0) == Approx(a.mean_age(10.0)).epsilon(1e-15));
  CHECK(c.records().back().id == 40);
  CHECK(c.records().back().initial);
  io::SectionIn cut("mem", "residence", oa.bytes().data(), oa.bytes().size() / 2);
  analysis::ResidenceTime d;
  CHECK_THROWS_WITH(d.load(cut), Catch::Contains("section 'residence'") && Catch::Contains("truncated"));
}

TEST_CASE("ResidenceTime: a bed turned over many times recovers its distribution", "[analysis][residence]") {
  // plug flow through a bed of N particles at one discharge per step: first in, first out, so
  // every charged particle stays exactly N steps; recycled particles get fresh ids
  analysis::ResidenceTime rt;
  Cold p;
  const int n = 200;
  const double dt = 0.5;
  std::uint64_t next = 0;
  for (int k = 0; k < n; ++k) p.push_back({0, double(k), 0}, {}, {}, 0.03, 1.0, false, 0, next++);
  rt.enter_all(p, 0.0);
  for (int step = 1; step <= 5 * n; ++step) {
    const double t = step * dt;
    // the lowest particle leaves (swap_remove moves the last one into its slot: indices change)
    std::size_t low = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
      if (p.x[i].y < p.x[low].y) low = i;
    REQUIRE(rt.leave(p.id[low], t));
    p.swap_remove(low);
    for (auto& x : p.x) x.y -= 1.0;
    p.push_back({0, double(n - 1), 0}, {}, {}, 0.03, 1.0, false, 0, next++);
    rt.enter(p.id.back(), t);
  }
  const auto s = rt.stats(analysis::Cohort::charged);
  CHECK(s.count == std::size_t(4 * n));
  CHECK(s.mean == Approx(n * dt).epsilon(1e-12));
  CHECK(s.stddev == Approx(0.0).margin(1e-9));
  CHECK(s.p10 == Approx(n * dt));
  // the initial fill: particle k leaves after k + 1 steps: uniform over (0, n dt]
  const auto si = rt.stats(analysis::Cohort::initial);
  CHECK(si.count == std::size_t(n));
  CHECK(si.mean == Approx((n + 1) * dt / 2).epsilon(1e-12));
  CHECK(si.p50 == Approx((n + 1) * dt / 2).epsilon(1e-12));
  CHECK(rt.in_bed() == std::size_t(n));
  CHECK(rt.unknown() == 0);
}

// ============================================================== PNG and VTK output

TEST_CASE("field maps: cells in their colours, no-data grey, arrows where the solid moves", "[analysis][io]") {
  const io::FieldGrid g{2, 2, 0.0, 1.0, 0.0, 2.0};
  const std::vector<double> vals{0.0, 1.0, NAN, 0.5};
  io::FieldMapStyle st;
  st.title = "test map";
  st.label = "phi (-)";
  st.pixels_per_metre = 100;  // plot area 100 x 200 px, cells 50 x 100
  const io::Image img = io::render_field_map(g, vals, st);
  const auto [x0, y0] = find_plot(img, 100, 200);
  auto cell_px = [&](const io::Image& im, int i, int j) { return im.at(x0 + 25 + 50 * i, y0 + 200 - 50 - 100 * j); };
  CHECK(cell_px(img, 0, 0) == io::viridis(0.0));
  CHECK(cell_px(img, 1, 0) == io::viridis(1.0));
  CHECK(cell_px(img, 0, 1) == st.no_data);
  CHECK(cell_px(img, 1, 1) == io::viridis(0.5));
  CHECK(img.width() > 100 + x0 + 40);  // room for the colour bar and its labels
  // a fixed colour range
  io::FieldMapStyle fixed = st;
  fixed.vmin = 0.0;
  fixed.vmax = 2.0;
  const io::Image img2 = io::render_field_map(g, vals, fixed);
  const auto [a0, b0] = find_plot(img2, 100, 200);
  CHECK(img2.at(a0 + 75, b0 + 150) == io::viridis(0.5));
  CHECK_THROWS_AS(io::render_field_map(g, std::vector<double>(3, 0.0), st), std::invalid_argument);
  CHECK_THROWS_AS(io::render_field_map(io::FieldGrid{0, 2, 0, 1, 0, 1}, vals, st), std::invalid_argument);

  // quiver: an arrow down through cell (0, 0)'s centre; none in the cell at rest
  const std::vector<double> speed{1.0, 0.0, 1.0, 1.0};
  const std::vector<Vec3> vel{{0, -1, 0}, {0, 0, 0}, {NAN, NAN, NAN}, {1, 0, 0}};
  const io::Image q = io::render_quiver_map(g, speed, vel, st);
  const auto [qx, qy] = find_plot(q, 100, 200);
  const io::Rgb fast = io::viridis(1.0), slow = io::viridis(0.0);
  // cell (0, 0): centre at (25, 150) px; the arrow spans 0.9 of the 50 px cell along y
  // (the shaft runs along a pixel edge: the pixels beside it are 3/4 covered, dark but not black)
  auto dark = [](io::Rgb c) { return c.r < 100 && c.g < 100 && c.b < 100; };
  CHECK(dark(q.at(qx + 25, qy + 150)));
  CHECK(dark(q.at(qx + 25, qy + 150 + 15)));
  CHECK(q.at(qx + 5, qy + 150) == fast);          // beside the shaft
  CHECK(q.at(qx + 25, qy + 150 - 40) == fast);    // beyond its tail
  CHECK(q.at(qx + 75, qy + 150) == slow);         // the cell at rest: no arrow
  CHECK(dark(q.at(qx + 75 + 15, qy + 50)));  // cell (1, 1): an arrow along +x
  CHECK(q.at(qx + 75, qy + 50 + 15) == fast);
  CHECK_THROWS_AS(io::render_quiver_map(g, speed, std::vector<Vec3>(2), st), std::invalid_argument);

  // categories
  const std::vector<io::Category> cats{{"a", {10, 200, 30}}, {"b", {200, 10, 30}}};
  const std::vector<int> k{0, 1, 1, 7};
  const io::Image c = io::render_category_map(g, k, cats, st);
  const auto [cx, cy] = find_plot(c, 100, 200);
  CHECK(c.at(cx + 25, cy + 150) == cats[0].colour);
  CHECK(c.at(cx + 75, cy + 150) == cats[1].colour);
  CHECK(c.at(cx + 25, cy + 50) == cats[1].colour);
  CHECK(c.at(cx + 75, cy + 50) == st.no_data);  // 7: no such category
  // the legend's swatches: each colour also appears right of the plot
  for (const auto& cat : cats) {
    bool seen = false;
    for (int y = 0; y < c.height() && !seen; ++y)
      for (int x = cx + 101; x < c.width() && !seen; ++x) seen = c.at(x, y) == cat.colour;
    CHECK(seen);
  }
}

TEST_CASE("field output: velocity, solid fraction, temperature and zone PNGs and a .vti read back",
          "[analysis][io]") {
  // a hot lattice over a 4 x 3 slab (0.24 m cells): the left column at rest, the others descending
  const double d = 0.06;
  Hot p;
  std::uint64_t id = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 10; ++j)  // 10 rows of 12 cover 2.5 cell rows: the top row is half full
      for (int k = 0; k < 4; ++k)
        add_hot(p, {(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, {0, i < 4 ? 0.0 : -0.03 * (1 + i / 8), 0}, d / 2, 1.0,
                300.0 + 10.0 * j, id++);
  analysis::SlabField f(4, 3, {0, 0, 0}, {0.96, 0.72, 0.24});
  f.add(p);
  f.add(p);
  const analysis::FlowZones z(f, 0.03);
  CHECK(z.at(0, 0) == Zone::stagnant);
  CHECK(z.at(1, 0) == Zone::plug);
  CHECK(z.at(3, 0) == Zone::funnel);  // lattice columns 8 .. 15 descend at 2 v_ref
  const auto dir = scratch("output");
  analysis::write_velocity_map((dir / "v.png").string(), f);
  analysis::write_solid_fraction_map((dir / "phi.png").string(), f);
  analysis::write_temperature_map((dir / "t.png").string(), f);
  analysis::write_zone_map((dir / "z.png").string(), f, z);
  for (const char* name : {"v.png", "phi.png", "t.png", "z.png"}) {
    INFO(name);
    const auto [w, h] = check_png_file(dir / name);
    CHECK(w > 200);
    CHECK(h > 200);
  }
  const io::Image zi = analysis::render_zone_map(f, z);
  const auto [w, h] = check_png_file(dir / "z.png");
  CHECK(w == std::uint32_t(zi.width()));
  CHECK(h == std::uint32_t(zi.height()));
  const analysis::FlowZones other(3, 3, std::vector<Vec3>(9), {}, 1.0);
  CHECK_THROWS_AS(analysis::render_zone_map(f, other), std::invalid_argument);

  analysis::write_field_vti((dir / "f.vti").string(), f, &z);
  const Vti v(dir / "f.vti");
  CHECK(v.xml.find("WholeExtent=\"0 4 0 3 0 1\"") != std::string::npos);
  CHECK(v.xml.find("<Piece Extent=\"0 4 0 3 0 1\">") != std::string::npos);
  CHECK(v.xml.find("Origin=\"0 0 0\"") != std::string::npos);
  {
    std::smatch m;
    REQUIRE(std::regex_search(v.xml, m, std::regex("<ImageData[^>]*>")));
    std::istringstream sp(attr(m[0].str(), "Spacing"));
    double hx = 0, hy = 0, hz = 0;
    sp >> hx >> hy >> hz;
    CHECK(hx == f.dx());  // written with 17 digits: read back exactly
    CHECK(hy == f.dy());
    CHECK(hz == f.depth());
  }
  for (const char* k : {"velocity", "speed", "solid_fraction", "temperature", "mean_count", "mass", "zone"}) {
    INFO(k);
    const auto& a = v.get(std::string("CellData/") + k);
    const std::size_t per = std::size_t(a.components) * (a.type == "Int32" ? 4 : 8);
    CHECK(a.bytes == 12 * per);
  }
  CHECK(v.get("CellData/velocity").components == 3);
  CHECK(v.get("CellData/zone").type == "Int32");
  CHECK(v.get("CellData/speed").type == "Float64");
  CHECK(v.value<double>("CellData/velocity", 3 * 5 + 1) == f.velocity(5).y);
  CHECK(v.value<double>("CellData/solid_fraction", 1) == f.solid_fraction(1));
  CHECK(v.value<double>("CellData/temperature", 4) == f.temperature(4));
  CHECK(v.value<std::int32_t>("CellData/zone", 0) == static_cast<int>(Zone::stagnant));
  CHECK(v.value<std::int32_t>("CellData/zone", 1) == static_cast<int>(Zone::plug));
  // a cold field has no temperature array; no zones, no zone array
  analysis::SlabField cold(2, 2, {0, 0, 0}, {1, 1, 0.2});
  analysis::write_field_vti((dir / "c.vti").string(), cold);
  const Vti vc(dir / "c.vti");
  CHECK(vc.arrays.count("CellData/temperature") == 0);
  CHECK(vc.arrays.count("CellData/zone") == 0);
  CHECK(std::isnan(vc.value<double>("CellData/speed", 0)));
  CHECK_THROWS_AS(analysis::write_field_vti((dir / "nodir" / "x.vti").string(), cold), std::runtime_error);
}

TEST_CASE("vtk_grid: ImageData with point and cell arrays, sizes checked", "[analysis][io]") {
  const auto dir = scratch("vti");
  std::vector<io::VtkGridArray> cells{{"a", 1, std::vector<double>{1, 2, 3, 4, 5, 6}},
                                      {"k", 2, std::vector<std::int32_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}}};
  std::vector<io::VtkGridArray> points{{"p", 1, std::vector<double>(24, 0.5)}};  // (3 + 1) x (2 + 1) x (1 + 1)
  io::write_image_data_vti((dir / "g.vti").string(), {3, 2, 1}, {-1, 0, 0.5}, {0.5, 0.25, 1}, cells, points);
  const Vti v(dir / "g.vti");
  CHECK(v.xml.find("WholeExtent=\"0 3 0 2 0 1\"") != std::string::npos);
  CHECK(v.xml.find("Origin=\"-1 0 0.5\"") != std::string::npos);
  CHECK(v.xml.find("Spacing=\"0.5 0.25 1\"") != std::string::npos);
  CHECK(v.get("PointData/p").bytes == 24 * 8);
  CHECK(v.get("CellData/a").bytes == 6 * 8);
  CHECK(v.get("CellData/k").components == 2);
  CHECK(v.value<std::int32_t>("CellData/k", 11) == 12);
  CHECK(v.value<double>("CellData/a", 5) == 6.0);
  cells[0].values = std::vector<double>{1, 2};
  CHECK_THROWS_AS(io::write_image_data_vti((dir / "h.vti").string(), {3, 2, 1}, {}, {1, 1, 1}, cells),
                  std::invalid_argument);
  CHECK_THROWS_AS(io::write_image_data_vti((dir / "h.vti").string(), {3, 0, 1}, {}, {1, 1, 1}, {}),
                  std::invalid_argument);
}

TEST_CASE("vtk_grid: read_image_data_vti reads back what it wrote, and refuses a cut-short file", "[analysis][io]") {
  const auto dir = scratch("vti_read");
  std::vector<io::VtkGridArray> cells{{"a", 1, std::vector<double>{1, 2, 3, 4, 5, 6}},
                                      {"k", 2, std::vector<std::int32_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}}};
  std::vector<io::VtkGridArray> points{{"p", 1, std::vector<double>(24, 0.5)}};
  const auto path = (dir / "g.vti").string();
  io::write_image_data_vti(path, {3, 2, 1}, {-1, 0, 0.5}, {0.5, 0.25, 1}, cells, points);
  const io::VtiGrid g = io::read_image_data_vti(path);
  CHECK(g.cells == std::array<int, 3>{3, 2, 1});
  CHECK(g.origin.x == -1.0);
  CHECK(g.spacing.y == 0.25);
  CHECK(g.values("a") == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(g.array("k").components == 2);
  CHECK(g.values("k")[11] == 12.0);
  CHECK_THROWS_AS(g.array("missing"), std::invalid_argument);
  // cut the file short: the reader says so instead of reading past its end
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 60);
  CHECK_THROWS_WITH(io::read_image_data_vti(path), Catch::Contains("truncated"));
  CHECK_THROWS_AS(io::read_image_data_vti((dir / "absent.vti").string()), std::runtime_error);
}

TEST_CASE("field maps of the slot's expected zones and flow read well (written for a look)", "[analysis][io]") {
  // Not a pixel test: the figures of a thesis-like field, for eyes (see the test's scratch folder).
  const SlotPattern s;
  const analysis::FlowZones z(s.nx, s.ny, s.v, s.phi, 1.0);
  const io::FieldGrid g{s.nx, s.ny, 0.0, s.w, 0.0, s.h};
  const auto dir = scratch("slot_maps");
  std::vector<double> speed(s.v.size());
  for (std::size_t c = 0; c < speed.size(); ++c) speed[c] = s.phi[c] < 0.2 ? NAN : std::hypot(s.v[c].x, s.v[c].y);
  io::FieldMapStyle st;
  st.title = "solid velocity";
  st.label = "|u| / v_ref";
  io::QuiverStyle q;
  q.unit = "v_ref";
  io::write_quiver_map((dir / "velocity.png").string(), g, speed, s.v, st, q);
  const std::vector<io::Category> cats = analysis::zone_categories();
  io::FieldMapStyle zs;
  zs.title = "flow zones";
  zs.label = "zone";
  io::write_category_map((dir / "zones.png").string(), g, z.map(), cats, zs);
  check_png_file(dir / "velocity.png");
  check_png_file(dir / "zones.png");
  WARN("slot maps in " << dir.string());
}
