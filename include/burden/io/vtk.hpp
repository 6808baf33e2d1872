// SPDX-License-Identifier: MIT
// burden::io: VTK XML PolyData (.vtp) files of particles and walls, and a .pvd time series, for
// ParaView. Values are written as stored, in SI units (m, m/s, rad/s, N, s).
//
// Format: VTKFile version 1.0, header_type UInt64, binary "raw" appended data: after the '_' of
// <AppendedData> each array is a UInt64 byte count followed by its bytes, and each DataArray's
// offset is the position of its count, counted from just after the '_'.
#pragma once
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../boundary/box.hpp"
#include "../boundary/walls.hpp"
#include "../core/particles.hpp"
#include "../core/vec3.hpp"

namespace burden::io {

/// An extra per-particle scalar for the .vtp file (e.g. a colour band or a local packing fraction).
struct VtkScalar {
  std::string name;
  std::vector<double> values;  ///< one per particle slot
};

namespace detail {

inline std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  return o;
}

inline std::string fmt17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <class T> constexpr const char* vtk_type();
template <> constexpr const char* vtk_type<double>() { return "Float64"; }
template <> constexpr const char* vtk_type<float>() { return "Float32"; }
template <> constexpr const char* vtk_type<std::int64_t>() { return "Int64"; }
template <> constexpr const char* vtk_type<std::uint64_t>() { return "UInt64"; }
template <> constexpr const char* vtk_type<std::int32_t>() { return "Int32"; }
template <> constexpr const char* vtk_type<std::uint32_t>() { return "UInt32"; }
template <> constexpr const char* vtk_type<std::uint8_t>() { return "UInt8"; }

/// Collects DataArray tags (the XML) and their bytes (the appended block) side by side.
class AppendedArrays {
 public:
  /// Add an array of n tuples of `components` values of type T read from `data`.
  template <class T>
  std::string add(const std::string& name, int components, const T* data, std::size_t n) {
    const std::uint64_t bytes = static_cast<std::uint64_t>(n) * static_cast<std::uint64_t>(components) * sizeof(T);
    std::string tag = "<DataArray type=\"" + std::string(vtk_type<T>()) + "\" Name=\"" + xml_escape(name) +
                      "\" NumberOfComponents=\"" + std::to_string(components) +
                      "\" format=\"appended\" offset=\"" + std::to_string(blob_.size()) + "\"/>\n";
    const auto* hdr = reinterpret_cast<const char*>(&bytes);
    blob_.insert(blob_.end(), hdr, hdr + sizeof bytes);
    if (bytes > 0) {
      const auto* p = reinterpret_cast<const char*>(data);
      blob_.insert(blob_.end(), p, p + bytes);
    }
    return tag;
  }
  template <class T>
  std::string add(const std::string& name, const std::vector<T>& v) {
    return add(name, 1, v.data(), v.size());
  }
  std::string add(const std::string& name, const std::vector<Vec3>& v) {
    static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>,
                  "Vec3 must be three packed doubles to be written as one block");
    return add(name, 3, reinterpret_cast<const double*>(v.data()), v.size());
  }
  const std::vector<char>& blob() const noexcept { return blob_; }

 private:
  std::vector<char> blob_;
};

inline const char* byte_order() {
  return std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
}

/// Write `<VTKFile>` around one PolyData piece whose arrays live in `a`.
inline void write_polydata(const std::string& path, std::size_t points, std::size_t verts,
                           std::size_t polys, const std::string& point_data,
                           const std::string& cell_data, const std::string& points_xml,
                           const std::string& verts_xml, const std::string& polys_xml,
                           const AppendedArrays& a) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw std::runtime_error("burden::io: cannot open '" + path + "' for writing");
  f << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"" << byte_order()
    << "\" header_type=\"UInt64\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"" << verts
    << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" << polys << "\">\n"
    << "<PointData>\n" << point_data << "</PointData>\n"
    << "<CellData>\n" << cell_data << "</CellData>\n"
    << "<Points>\n" << points_xml << "</Points>\n";
  if (!verts_xml.empty()) f << "<Verts>\n" << verts_xml << "</Verts>\n";
  if (!polys_xml.empty()) f << "<Polys>\n" << polys_xml << "</Polys>\n";
  f << "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  f.write(a.blob().data(), static_cast<std::streamsize>(a.blob().size()));
  f << "\n</AppendedData>\n</VTKFile>\n";
  f.close();
  if (!f) throw std::runtime_error("burden::io: failed writing '" + path + "'");
}

}  // namespace detail

namespace detail {

/// The point data of the first n particle slots (see write_particles_vtp), added to `a`; returns
/// the DataArray tags.
template <class P>
std::string particle_point_data(AppendedArrays& a, const P& p, std::size_t n, const std::vector<VtkScalar>& extra) {
  auto add = [&](const std::string& name, const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, Vec3>) {
      static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>,
                    "Vec3 must be three packed doubles to be written as one block");
      return a.add(name, 3, reinterpret_cast<const double*>(v.data()), n);
    } else {
      return a.add(name, 1, v.data(), n);
    }
  };
  std::string pd;
  pd += add("id", p.id);
  pd += add("radius", p.radius);
  pd += add("material", p.material);
  pd += add("velocity", p.v);
  pd += add("angular_velocity", p.w);
  pd += add("force", p.f);
  if constexpr (requires { p.mass; }) pd += add("mass", p.mass);
  // Policy-declared fields, only where the store has them (a cold scene has no temperature).
  if constexpr (requires { P::template has<field::Temperature>; }) {
    if constexpr (P::template has<field::Temperature>) pd += add("temperature", p.template get<field::Temperature>());
    if constexpr (P::template has<field::HeatFlow>) pd += add("heat_flow", p.template get<field::HeatFlow>());
    if constexpr (P::template has<field::FluidForce>) pd += add("fluid_force", p.template get<field::FluidForce>());
  }
  for (const VtkScalar& s : extra) pd += add(s.name, s.values);
  return pd;
}

}  // namespace detail

/// Write the first n particle slots as points with one vertex cell each (so ParaView's "Points"
/// and "Point Gaussian" representations both work; use a Glyph filter scaled by "radius" for
/// spheres). Point data: id (UInt64), radius, material (UInt32), velocity, angular_velocity,
/// force, mass if the store has it, the policy fields temperature / heat_flow / fluid_force where
/// declared, then every `extra` scalar (each must have n values). n = p.size() writes them all;
/// a rank of a decomposed run writes its owned slots (parallel/output.hpp).
template <class P>
void write_particles_vtp(const std::string& path, const P& p, std::size_t n, const std::vector<VtkScalar>& extra = {}) {
  if (n > p.x.size())
    throw std::invalid_argument("burden::io::write_particles_vtp: " + std::to_string(n) + " slots asked of a store of " +
                                std::to_string(p.x.size()));
  for (const VtkScalar& s : extra)
    if (s.values.size() != n)
      throw std::invalid_argument("burden::io::write_particles_vtp: array '" + s.name + "' has " +
                                  std::to_string(s.values.size()) + " values for " + std::to_string(n) +
                                  " particles");
  detail::AppendedArrays a;
  const std::string pd = detail::particle_point_data(a, p, n, extra);
  const std::string pts = a.add("Points", 3, reinterpret_cast<const double*>(p.x.data()), n);
  std::vector<std::int64_t> conn(n), offs(n);
  std::iota(conn.begin(), conn.end(), std::int64_t{0});
  std::iota(offs.begin(), offs.end(), std::int64_t{1});
  std::string verts = a.add("connectivity", conn);
  verts += a.add("offsets", offs);
  detail::write_polydata(path, n, n, 0, pd, "", pts, verts, "", a);
}

/// Write every particle (see above).
template <class P>
void write_particles_vtp(const std::string& path, const P& p, const std::vector<VtkScalar>& extra = {}) {
  write_particles_vtp(path, p, p.x.size(), extra);
}

namespace detail {

/// The polygon where plane (point q, unit normal nrm) cuts the box, vertices in order; empty if
/// the plane misses it.
inline std::vector<Vec3> clip_plane_to_box(const Vec3& q, const Vec3& nrm, const Box& b) {
  std::vector<Vec3> pts;
  const Vec3 c[8] = {{b.lo.x, b.lo.y, b.lo.z}, {b.hi.x, b.lo.y, b.lo.z}, {b.lo.x, b.hi.y, b.lo.z},
                     {b.hi.x, b.hi.y, b.lo.z}, {b.lo.x, b.lo.y, b.hi.z}, {b.hi.x, b.lo.y, b.hi.z},
                     {b.lo.x, b.hi.y, b.hi.z}, {b.hi.x, b.hi.y, b.hi.z}};
  const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                            {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  const double scale = norm(b.hi - b.lo);
  for (const auto& e : edges) {
    const double da = dot(c[e[0]] - q, nrm), db = dot(c[e[1]] - q, nrm);
    if ((da > 0 && db > 0) || (da < 0 && db < 0)) continue;
    if (da == db) {  // edge lies in the plane: both ends count
      pts.push_back(c[e[0]]);
      pts.push_back(c[e[1]]);
      continue;
    }
    const double t = da / (da - db);
    pts.push_back(c[e[0]] + t * (c[e[1]] - c[e[0]]));
  }
  // Drop duplicates (the plane through a corner hits three edges there).
  std::vector<Vec3> u;
  for (const Vec3& x : pts) {
    bool dup = false;
    for (const Vec3& y : u) dup = dup || norm(x - y) <= 1e-12 * scale;
    if (!dup) u.push_back(x);
  }
  if (u.size() < 3) return {};
  // Order by angle around the centroid in an in-plane basis (the cut of a box is convex).
  Vec3 m{};
  for (const Vec3& x : u) m += x;
  m = (1.0 / static_cast<double>(u.size())) * m;
  const Vec3 helper = std::abs(nrm.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  Vec3 e1 = cross(nrm, helper);
  e1 = (1.0 / norm(e1)) * e1;
  const Vec3 e2 = cross(nrm, e1);
  std::sort(u.begin(), u.end(), [&](const Vec3& a, const Vec3& bb) {
    return std::atan2(dot(a - m, e2), dot(a - m, e1)) < std::atan2(dot(bb - m, e2), dot(bb - m, e1));
  });
  return u;
}

}  // namespace detail

/// Write the walls as polygons: each polyline segment extruded over [box.lo.z, box.hi.z] as a
/// quad, each plane clipped to the box. Cell data: material (UInt32) and wall (the index in
/// Walls: planes first, then segments, as in Walls::hit).
inline void write_walls_vtp(const std::string& path, const Walls& walls, const Box& box) {
  std::vector<Vec3> pts;
  std::vector<std::int64_t> conn, offs;
  std::vector<std::uint32_t> mat, index;
  std::uint32_t k = 0;
  for (const PlaneWall& pl : walls.planes()) {
    const std::vector<Vec3> poly = detail::clip_plane_to_box(pl.point, pl.normal, box);
    if (!poly.empty()) {
      for (const Vec3& x : poly) {
        conn.push_back(static_cast<std::int64_t>(pts.size()));
        pts.push_back(x);
      }
      offs.push_back(static_cast<std::int64_t>(conn.size()));
      mat.push_back(pl.material);
      index.push_back(k);
    }
    ++k;
  }
  for (const Walls::Segment& s : walls.segments()) {
    const Vec3 q[4] = {{s.ax, s.ay, box.lo.z}, {s.bx, s.by, box.lo.z}, {s.bx, s.by, box.hi.z}, {s.ax, s.ay, box.hi.z}};
    for (const Vec3& x : q) {
      conn.push_back(static_cast<std::int64_t>(pts.size()));
      pts.push_back(x);
    }
    offs.push_back(static_cast<std::int64_t>(conn.size()));
    mat.push_back(s.material);
    index.push_back(k++);
  }
  detail::AppendedArrays a;
  std::string cd = a.add("material", mat);
  cd += a.add("wall", index);
  const std::string p = a.add("Points", pts);
  std::string polys = a.add("connectivity", conn);
  polys += a.add("offsets", offs);
  detail::write_polydata(path, pts.size(), 0, offs.size(), "", cd, p, "", polys, a);
}

/// A ParaView .pvd collection: each add() appends (time, file) and rewrites the whole .pvd
/// (via a temporary file and a rename), so the series stays readable if the run dies. File names
/// are stored relative to the .pvd's folder, so the output folder can be moved as a whole.
/// An existing .pvd at the path is replaced, not extended.
class VtkSeries {
 public:
  explicit VtkSeries(std::string pvd_path) : path_(std::move(pvd_path)) {}

  /// Register `file` (already written; a path as usable from the current directory) at `time`, s.
  /// `part` distinguishes datasets of the same time (e.g. 0 = particles, 1 = walls).
  void add(double time, const std::string& file, int part = 0) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::absolute(fs::path(path_)).parent_path();
    fs::path rel = fs::absolute(fs::path(file)).lexically_normal().lexically_relative(dir.lexically_normal());
    if (rel.empty()) rel = fs::path(file);
    entries_.push_back({time, rel.generic_string(), part});
    write();
  }
  const std::string& path() const noexcept { return path_; }
  std::size_t size() const noexcept { return entries_.size(); }
  /// Checkpoints (io/checkpoint.hpp): the entries so far (a restarted run adds to them).
  template <class Out>
  void save(Out& out) const {
    out.put(static_cast<std::uint64_t>(entries_.size()));
    for (const Entry& e : entries_) out.put(e.time, e.file, e.part);
  }
  template <class In>
  void load(In& in) {
    const auto n = in.template read<std::uint64_t>();
    if (n > in.left()) in.fail("truncated: " + std::to_string(n) + " series entries do not fit the section");
    entries_.resize(n);
    for (Entry& e : entries_) in.get(e.time, e.file, e.part);
    write();
  }

 private:
  struct Entry {
    double time;
    std::string file;
    int part;
  };
  void write() const {
    const std::string tmp = path_ + ".tmp";
    {
      std::ofstream f(tmp, std::ios::trunc);
      if (!f) throw std::runtime_error("burden::io::VtkSeries: cannot open '" + tmp + "' for writing");
      f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\""
        << detail::byte_order() << "\">\n<Collection>\n";
      for (const Entry& e : entries_)
        f << "<DataSet timestep=\"" << detail::fmt17(e.time) << "\" group=\"\" part=\"" << e.part
          << "\" file=\"" << detail::xml_escape(e.file) << "\"/>\n";
      f << "</Collection>\n</VTKFile>\n";
      f.close();
      if (!f) throw std::runtime_error("burden::io::VtkSeries: failed writing '" + tmp + "'");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path_, ec);
    if (ec) throw std::runtime_error("burden::io::VtkSeries: cannot replace '" + path_ + "': " + ec.message());
  }

  std::string path_;
  std::vector<Entry> entries_;
};

}  // namespace burden::io
