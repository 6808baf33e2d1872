// SPDX-License-Identifier: MIT
// burden::io: a uniform grid as a VTK XML ImageData file (.vti) for ParaView, with cell and point
// arrays. Values as given, in SI units. Same encoding as vtk.hpp: VTKFile version 1.0, header_type
// UInt64, raw appended data (each array a UInt64 byte count and its bytes). read_image_data_vti
// reads such a file back (what burden wrote; not every .vti ParaView can write), for analyses that
// compare runs.
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <sstream>
#include <fstream>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "../core/vec3.hpp"
#include "vtk.hpp"

namespace burden::io {

/// One array of a .vti: `components` values per cell (or point), in VTK's order (x fastest, then
/// y, then z), as Float64 or Int32.
struct VtkGridArray {
  std::string name;
  int components = 1;
  std::variant<std::vector<double>, std::vector<std::int32_t>> values;
};

/// Write an ImageData file of cells[0] x cells[1] x cells[2] cells (a 2-D slab: cells[2] = 1)
/// with the first point at `origin` and cell size `spacing`, m. cell_data arrays need
/// components x (number of cells) values, point_data arrays components x (cells + 1 per axis).
/// Throws std::invalid_argument for a bad size, std::runtime_error naming the path on failure.
inline void write_image_data_vti(const std::string& path, const std::array<int, 3>& cells, const Vec3& origin,
                                 const Vec3& spacing, const std::vector<VtkGridArray>& cell_data,
                                 const std::vector<VtkGridArray>& point_data = {}) {
  std::size_t nc = 1, np = 1;
  for (int a = 0; a < 3; ++a) {
    if (cells[std::size_t(a)] < 1 || !(spacing[a] > 0))
      throw std::invalid_argument("burden::io::write_image_data_vti: needs at least one cell and a positive spacing "
                                  "along each axis");
    nc *= std::size_t(cells[std::size_t(a)]);
    np *= std::size_t(cells[std::size_t(a)]) + 1;
  }
  detail::AppendedArrays a;
  auto section = [&](const std::vector<VtkGridArray>& arrays, std::size_t n, const char* what) {
    std::string xml;
    for (const VtkGridArray& arr : arrays) {
      const std::size_t want = n * std::size_t(std::max(arr.components, 0));
      std::visit(
          [&](const auto& v) {
            if (arr.components < 1 || v.size() != want)
              throw std::invalid_argument("burden::io::write_image_data_vti: " + std::string(what) + " array '" +
                                          arr.name + "' has " + std::to_string(v.size()) + " values for " +
                                          std::to_string(n) + " x " + std::to_string(arr.components));
            xml += a.add(arr.name, arr.components, v.data(), n);
          },
          arr.values);
    }
    return xml;
  };
  const std::string pd = section(point_data, np, "point");
  const std::string cd = section(cell_data, nc, "cell");
  const std::string extent = "0 " + std::to_string(cells[0]) + " 0 " + std::to_string(cells[1]) + " 0 " +
                             std::to_string(cells[2]);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("burden::io: cannot open '" + path + "' for writing");
  f << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"" << detail::byte_order()
    << "\" header_type=\"UInt64\">\n"
    << "<ImageData WholeExtent=\"" << extent << "\" Origin=\"" << detail::fmt17(origin.x) << ' '
    << detail::fmt17(origin.y) << ' ' << detail::fmt17(origin.z) << "\" Spacing=\"" << detail::fmt17(spacing.x)
    << ' ' << detail::fmt17(spacing.y) << ' ' << detail::fmt17(spacing.z) << "\">\n"
    << "<Piece Extent=\"" << extent << "\">\n"
    << "<PointData>\n" << pd << "</PointData>\n"
    << "<CellData>\n" << cd << "</CellData>\n"
    << "</Piece>\n</ImageData>\n<AppendedData encoding=\"raw\">\n_";
  f.write(a.blob().data(), static_cast<std::streamsize>(a.blob().size()));
  f << "\n</AppendedData>\n</VTKFile>\n";
  f.close();
  if (!f) throw std::runtime_error("burden::io: failed writing '" + path + "'");
}

/// A .vti read back: the grid and its Float64 cell arrays by name (Int32 arrays come as doubles).
struct VtiGrid {
  std::array<int, 3> cells{1, 1, 1};
  Vec3 origin{}, spacing{};
  std::vector<VtkGridArray> cell_data;

  /// The cell array `name`; throws std::invalid_argument when the file has none.
  const VtkGridArray& array(const std::string& name) const {
    for (const VtkGridArray& a : cell_data)
      if (a.name == name) return a;
    throw std::invalid_argument("burden::io::VtiGrid: no cell array '" + name + "'");
  }
  const std::vector<double>& values(const std::string& name) const {
    return std::get<std::vector<double>>(array(name).values);
  }
  std::size_t size() const noexcept { return std::size_t(cells[0]) * std::size_t(cells[1]) * std::size_t(cells[2]); }
};

/// Reads the cell data of an ImageData file written by write_image_data_vti (raw appended,
/// UInt64 headers, this machine's byte order). Throws std::runtime_error naming the path and
/// what is wrong for anything else, a truncated file included.
inline VtiGrid read_image_data_vti(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("burden::io::read_image_data_vti: cannot open '" + path + "'");
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  auto fail = [&](const std::string& why) {
    return std::runtime_error("burden::io::read_image_data_vti: '" + path + "': " + why);
  };
  auto attribute = [&](std::size_t from, std::size_t to, const std::string& key) {
    const std::string k = " " + key + "=\"";
    const std::size_t a = text.find(k, from);
    if (a == std::string::npos || a >= to) throw fail("no attribute " + key);
    const std::size_t b = text.find('"', a + k.size());
    if (b == std::string::npos) throw fail("unterminated attribute " + key);
    return text.substr(a + k.size(), b - a - k.size());
  };
  const std::size_t data_at = text.find("<AppendedData encoding=\"raw\">");
  if (data_at == std::string::npos) throw fail("no raw appended data (not written by burden?)");
  const std::size_t blob = text.find('_', data_at);
  if (blob == std::string::npos) throw fail("no '_' before the appended data");
  if (text.find("header_type=\"UInt64\"") == std::string::npos) throw fail("header_type is not UInt64");
  if (text.find("byte_order=\"" + std::string(detail::byte_order()) + "\"") == std::string::npos)
    throw fail("byte order differs from this machine's");
  VtiGrid g;
  const std::size_t img = text.find("<ImageData ");
  if (img == std::string::npos) throw fail("no ImageData element");
  const std::size_t img_end = text.find('>', img);
  {
    std::istringstream e(attribute(img, img_end, "WholeExtent")), o(attribute(img, img_end, "Origin")),
        sp(attribute(img, img_end, "Spacing"));
    std::array<int, 6> ext{};
    for (int& v : ext) e >> v;
    o >> g.origin.x >> g.origin.y >> g.origin.z;
    sp >> g.spacing.x >> g.spacing.y >> g.spacing.z;
    if (!e || !o || !sp) throw fail("bad WholeExtent, Origin or Spacing");
    for (int a = 0; a < 3; ++a) g.cells[std::size_t(a)] = ext[std::size_t(2 * a + 1)] - ext[std::size_t(2 * a)];
  }
  const std::size_t cd = text.find("<CellData>"), cd_end = text.find("</CellData>");
  if (cd == std::string::npos || cd_end == std::string::npos) throw fail("no CellData");
  for (std::size_t at = text.find("<DataArray ", cd); at != std::string::npos && at < cd_end;
       at = text.find("<DataArray ", at + 1)) {
    const std::size_t end = text.find('>', at);
    VtkGridArray arr;
    arr.name = attribute(at, end, "Name");
    arr.components = std::stoi(attribute(at, end, "NumberOfComponents"));
    const std::string type = attribute(at, end, "type");
    const std::size_t offset = std::stoull(attribute(at, end, "offset"));
    const std::size_t start = blob + 1 + offset;
    std::uint64_t bytes = 0;
    if (start + sizeof bytes > text.size()) throw fail("array '" + arr.name + "' lies past the end (truncated?)");
    std::memcpy(&bytes, text.data() + start, sizeof bytes);
    const std::size_t width = type == "Float64" ? 8 : type == "Int32" ? 4 : 0;
    if (!width) throw fail("array '" + arr.name + "' has type " + type + "; burden writes Float64 and Int32");
    if (bytes != g.size() * std::size_t(arr.components) * width)
      throw fail("array '" + arr.name + "' holds " + std::to_string(bytes) + " bytes for " +
                 std::to_string(g.size()) + " cells x " + std::to_string(arr.components));
    if (start + sizeof bytes + bytes > text.size()) throw fail("array '" + arr.name + "' is cut short (truncated?)");
    std::vector<double> v(bytes / width);
    const char* p = text.data() + start + sizeof bytes;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (width == 8) std::memcpy(&v[k], p + 8 * k, 8);
      else { std::int32_t i; std::memcpy(&i, p + 4 * k, 4); v[k] = i; }
    }
    arr.values = std::move(v);
    g.cell_data.push_back(std::move(arr));
  }
  return g;
}

}  // namespace burden::io
