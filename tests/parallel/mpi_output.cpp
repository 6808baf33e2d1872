// SPDX-License-Identifier: MIT
// The MPI output test (run by CTest with mpiexec -n 1 and -n 2): parallel/output.hpp's files of
// a run over the ranks of MPI_COMM_WORLD, read back on rank 0.
//   1. bed (DEM, slabs cut through the settling bed): two frames of DomainOutput; particles.pvd
//      lists both .pvtp files at the solver's times; each .pvtp lists one piece per rank and the
//      serial writer's point data arrays (same names, types, components as the pieces hold);
//      each piece holds that rank's owned particles only (no ghosts): the points over the pieces
//      number the whole domain's particles, the ids are exactly 0..N-1 once each, and each
//      particle's position and velocity are the gathered ones, bit for bit;
//   2. gas+heat bed: the same with temperature and fluid_force arrays, an extra scalar; the gas
//      .vti written once by rank 0 (gas.pvd), read back equal to the replica; a TotalsCsv
//      written by rank 0 only: one row per call (not one per rank), its values the reductions
//      (totals(), thermal_energy(), an extra column summed over ranks);
//   3. a folder that does not exist: every rank throws, none hangs;
//   4. DomainOutput in a checkpoint: a restart goes on with the next frame, the .pvd holds the
//      frames up to the checkpoint and the new one.
#include <burden/burden.hpp>
#include <burden/io/vtk_grid.hpp>
#include <burden/parallel/domain.hpp>
#include <burden/parallel/mpi_comm.hpp>
#include <burden/parallel/output.hpp>

#include "gas_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

using namespace burden;
using namespace burden::parallel;
namespace fs = std::filesystem;

namespace {
struct Dem {
  using contact = contact::ThesisLaw;
};

int failures = 0;
void check(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    std::printf("FAILED: %s\n", what.c_str());
  }
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// An attribute's value in an XML tag's text ("" when absent).
std::string attr(const std::string& tag, const std::string& key) {
  const std::string k = " " + key + "=\"";
  const auto b = tag.find(k);
  if (b == std::string::npos) return "";
  const auto e = tag.find('"', b + k.size());
  return tag.substr(b + k.size(), e - b - k.size());
}

/// Every tag `<name ...>` of an XML text, as text.
std::vector<std::string> tags(const std::string& xml, const std::string& name) {
  std::vector<std::string> out;
  for (std::size_t at = xml.find("<" + name + " "); at != std::string::npos; at = xml.find("<" + name + " ", at + 1))
    out.push_back(xml.substr(at, xml.find('>', at) - at + 1));
  return out;
}

/// A .vtp piece as burden writes it: its arrays (type, components) and their raw bytes.
struct Piece {
  std::size_t points = 0;
  struct Array {
    std::string type;
    int components = 1;
    std::string bytes;
  };
  std::map<std::string, Array> arrays;
  std::vector<std::string> point_data;  ///< names in order
  template <class T>
  std::vector<T> values(const std::string& name) const {
    const auto& b = arrays.at(name).bytes;
    std::vector<T> v(b.size() / sizeof(T));
    std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
    return v;
  }
};

Piece read_piece(const fs::path& path) {
  const std::string s = slurp(path);
  Piece p;
  const auto head_end = s.find("<AppendedData encoding=\"raw\">\n_");
  if (head_end == std::string::npos) throw std::runtime_error("no appended data in " + path.string());
  const std::string xml = s.substr(0, head_end);
  const std::size_t base = head_end + std::strlen("<AppendedData encoding=\"raw\">\n_");
  p.points = std::stoul(attr(tags(xml, "Piece").at(0), "NumberOfPoints"));
  const auto pd0 = xml.find("<PointData>"), pd1 = xml.find("</PointData>");
  for (const std::string& t : tags(xml, "DataArray")) {
    Piece::Array a;
    a.type = attr(t, "type");
    a.components = std::stoi(attr(t, "NumberOfComponents"));
    const std::size_t off = base + std::stoul(attr(t, "offset"));
    std::uint64_t n = 0;
    std::memcpy(&n, s.data() + off, sizeof n);
    a.bytes = s.substr(off + sizeof n, n);
    const std::string name = attr(t, "Name");
    const auto at = xml.find(t);
    if (at > pd0 && at < pd1) p.point_data.push_back(name);
    p.arrays[name] = a;
  }
  return p;
}

/// Read one frame's .pvtp and its pieces on rank 0 and check them against the gathered state.
/// Returns the pieces' point data names (every piece's the same).
template <class D>
void check_frame(const std::string& what, const fs::path& pvtp, const D& dom, const std::vector<GatheredParticle>& g,
                 std::size_t total, int np, const std::vector<std::string>& must_have) {
  const std::string x = slurp(pvtp);
  check(x.find("type=\"PPolyData\"") != std::string::npos, what + ": the .pvtp is PPolyData");
  const auto pieces = tags(x, "Piece");
  check(static_cast<int>(pieces.size()) == np, what + ": the .pvtp lists one piece per rank");
  std::vector<std::string> pnames;
  std::map<std::string, std::string> ptypes;
  const auto pd0 = x.find("<PPointData>"), pd1 = x.find("</PPointData>");
  for (const std::string& t : tags(x, "PDataArray")) {
    const auto at = x.find(t);
    if (at > pd0 && at < pd1) pnames.push_back(attr(t, "Name"));
    ptypes[attr(t, "Name")] = attr(t, "type") + "/" + attr(t, "NumberOfComponents");
  }
  for (const std::string& n : must_have)
    check(std::find(pnames.begin(), pnames.end(), n) != pnames.end(), what + ": the .pvtp lists array '" + n + "'");
  std::size_t points = 0;
  std::vector<int> seen(total, 0);
  bool same_state = true, same_arrays = true;
  for (int r = 0; r < np; ++r) {
    const std::string src = r < static_cast<int>(pieces.size()) ? attr(pieces[r], "Source") : "";
    const fs::path file = pvtp.parent_path() / src;
    check(src == fs::path(piece_path(pvtp.string(), r)).filename().string() && fs::exists(file),
          what + ": piece of rank " + std::to_string(r) + " exists (" + src + ")");
    if (!fs::exists(file)) continue;
    const Piece p = read_piece(file);
    same_arrays = same_arrays && p.point_data == pnames;
    for (const auto& [name, a] : p.arrays)
      if (ptypes.count(name)) same_arrays = same_arrays && ptypes[name] == a.type + "/" + std::to_string(a.components);
    points += p.points;
    const auto ids = p.values<std::uint64_t>("id");
    const auto xs = p.values<double>("Points"), vs = p.values<double>("velocity");
    check(ids.size() == p.points && xs.size() == 3 * p.points, what + ": piece array sizes");
    for (std::size_t k = 0; k < ids.size(); ++k) {
      if (ids[k] >= total) {
        same_state = false;
        continue;
      }
      ++seen[ids[k]];
      const GatheredParticle& q = g[ids[k]];
      const Vec3 xk = dom.local().settings().box.wrap(Vec3{xs[3 * k], xs[3 * k + 1], xs[3 * k + 2]});
      const Vec3 gx = q.x;
      same_state = same_state && xk.x == gx.x && xk.y == gx.y && xk.z == gx.z && vs[3 * k] == q.v.x &&
                   vs[3 * k + 1] == q.v.y && vs[3 * k + 2] == q.v.z;
    }
    std::printf("  %s: piece %d: %zu points, %zu arrays (%zu bytes)\n", what.c_str(), r, p.points, p.arrays.size(),
                static_cast<std::size_t>(fs::file_size(file)));
  }
  const bool once = std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; });
  check(points == total, what + ": points over the pieces (" + std::to_string(points) + ") = particles (" +
                             std::to_string(total) + ")");
  check(once, what + ": every id exactly once over the pieces");
  check(same_state, what + ": positions and velocities as gathered, bit for bit");
  check(same_arrays, what + ": every piece holds the .pvtp's arrays, names, types and components");
}

/// The .pvd's entries: (timestep, file).
std::vector<std::pair<double, std::string>> read_pvd(const fs::path& pvd) {
  std::vector<std::pair<double, std::string>> out;
  for (const std::string& t : tags(slurp(pvd), "DataSet")) out.push_back({std::stod(attr(t, "timestep")), attr(t, "file")});
  return out;
}

/// 9 layers of 6 x 6 spheres falling onto a floor (x-z periodic), as mpi_bed.cpp's bed.
struct Bed {
  MaterialTable mt;
  Walls walls;
  Settings s;
  std::vector<ParticleSpec> specs;
  Bed() {
    Material m;
    m.youngs_modulus = 1e6;
    m.friction = 0.4;
    m.rolling_friction = 1e-4;
    mt.add(m);
    walls.add(PlaneWall{{0, 0, 0}, {0, 1, 0}, 0});
    s.box.lo = {0, 0, 0};
    s.box.hi = {0.08, 0.21, 0.08};
    s.box.periodic = {true, false, true};
    s.dt = 4e-5;
    Random rng(7);
    for (int l = 0; l < 9; ++l)
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
          specs.push_back({{0.0067 + 0.0133 * a, 0.02 + 0.02 * l, 0.0067 + 0.0133 * b}, 0.004 + 0.001 * rng.uniform(0, 1), 0,
                           {0.3 * rng.normal(), -0.5 + 0.3 * rng.normal(), 0.3 * rng.normal()}});
  }
};

void bed(const MpiComm& world, const fs::path& dir) {
  const int rank = world.rank(), np = world.size();
  Bed c;
  DomainOptions opt;
  if (np == 2) opt.cuts = {0.0, 0.06, c.s.box.hi.y};
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs, opt);
  DomainOutput<Dem, MpiComm> out(world, dir.string());
  std::vector<fs::path> frames;
  std::vector<double> times;
  std::vector<std::vector<GatheredParticle>> states;
  double write_s = 0;
  const std::string ck = (dir / "ck.bin").string();
  for (int k = 0; k < 2; ++k) {
    if (k == 1)  // a checkpoint between the frames: the restart below goes on with frame 1
      dom.save(ck, [&](io::CheckpointWriter& w) { out.save(w.section("app:out")); });
    dom.run(1000);
    const auto t0 = std::chrono::steady_clock::now();
    frames.push_back(out.particles(dom));
    write_s = std::max(write_s, world.max(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
    times.push_back(dom.local().time());
    states.push_back(dom.gather());
  }
  const auto ghosts = world.sum(static_cast<std::int64_t>(dom.ghosts()));
  const auto owned = dom.owned_counts();
  if (rank == 0) {
    std::printf("bed: ranks %d, %zu particles, owned", np, c.specs.size());
    for (double n : owned) std::printf(" %.0f", n);
    std::printf(", ghosts %lld; a frame written in %.1f ms at most (.pvtp %zu bytes)\n", (long long)ghosts, 1e3 * write_s,
                static_cast<std::size_t>(fs::file_size(frames[0])));
    if (np > 1) check(ghosts > 0 && *std::min_element(owned.begin(), owned.end()) > 0, "bed: both ranks own particles, ghosts exist");
    const auto pvd = read_pvd(dir / "particles.pvd");
    check(pvd.size() == 2, "bed: particles.pvd lists both frames");
    for (std::size_t k = 0; k < pvd.size() && k < frames.size(); ++k)
      check(pvd[k].second == frames[k].filename().string() && pvd[k].first == times[k],
            "bed: particles.pvd frame " + std::to_string(k) + " at the solver's time");
    for (std::size_t k = 0; k < frames.size(); ++k)
      check_frame("bed frame " + std::to_string(k), frames[k], dom, states[k], c.specs.size(), np,
                  {"id", "radius", "material", "velocity", "angular_velocity", "force", "mass"});
    // the state moved between the frames: the files are not one frame written twice
    check(states[0][0].x.y != states[1][0].x.y, "bed: the frames differ");
  }
  // a restart from the checkpoint (after the checks above: it writes frame 1 again)
  {
    DomainSolver<Dem, MpiComm> again(world, c.mt, c.walls, c.s, {}, opt);
    DomainOutput<Dem, MpiComm> out2(world, dir.string());
    again.load(ck, [&](const io::CheckpointReader& r) {
      auto in = r.section("app:out");
      out2.load(in);
      in.finish();
    });
    again.run(1000);
    const fs::path f1 = out2.particles(again);
    const auto g1 = again.gather();
    if (rank == 0) {
      const auto pvd = read_pvd(dir / "particles.pvd");
      check(pvd.size() == 2 && pvd[0].second == frames[0].filename().string() && pvd[0].first == times[0] &&
                f1 == frames[1] && pvd[1].second == frames[1].filename().string() && pvd[1].first == again.local().time(),
            "bed: after a restart the .pvd holds frame 0 from the checkpoint and frame 1 written again");
      check_frame("bed frame 1 after the restart", f1, again, g1, c.specs.size(), np, {"id", "velocity"});
    }
  }
}

void gas_heat(const MpiComm& world, const fs::path& dir) {
  using M = test::GasHeatDem;
  const int rank = world.rank(), np = world.size();
  test::GasBed c(4);
  c.make_hot();
  DomainOptions opt;
  if (np == 2) opt.cuts = {0.0, 0.04, c.s.box.hi.y};
  DomainSolver<M, MpiComm> dom(world, c.mt, c.walls, c.s, c.template coupling<M>(), c.specs, opt);
  DomainOutput<M, MpiComm> out(world, dir.string());
  TotalsCsv<M, MpiComm> csv(dom, (dir / "history.csv").string(), {"owned_slots"});
  std::vector<Totals> totals;
  std::vector<double> thermal;
  fs::path frame, gas;
  std::vector<GatheredParticle> g;
  for (int k = 0; k < 3; ++k) {
    dom.run(100);
    csv.row(dom, {static_cast<double>(dom.owned())});
    totals.push_back(dom.totals());
    thermal.push_back(dom.thermal_energy());
  }
  // an extra scalar: each particle's rank
  std::vector<double> rk(dom.owned(), static_cast<double>(rank));
  frame = out.particles(dom, {{"rank", rk}});
  gas = out.gas(dom);
  g = dom.gather();
  if (rank != 0) return;
  check_frame("gas+heat", frame, dom, g, c.specs.size(), np,
              {"id", "velocity", "temperature", "fluid_force", "rank"});
  // the extra scalar of piece r is r
  bool ranks_ok = true;
  for (int r = 0; r < np; ++r) {
    const Piece p = read_piece(frame.parent_path() / fs::path(piece_path(frame.string(), r)).filename());
    for (double v : p.values<double>("rank")) ranks_ok = ranks_ok && v == r;
  }
  check(ranks_ok, "gas+heat: the extra scalar of each piece is its rank's");
  // the gas: written once, equal to the replica
  const auto pvd = read_pvd(dir / "gas.pvd");
  check(pvd.size() == 1 && pvd[0].second == gas.filename().string(), "gas+heat: gas.pvd lists the gas frame");
  const auto vti = io::read_image_data_vti(gas.string());
  check(vti.values("pressure") == dom.local().gas().pressure(), "gas+heat: the .vti's pressure is the replica's, bit for bit");
  // the CSV: one row per call, the reductions
  const auto t = io::read_csv((dir / "history.csv").string());
  check(t.rows.size() == totals.size(), "gas+heat: history.csv holds one row per call (" + std::to_string(t.rows.size()) + ")");
  bool same = t.rows.size() == totals.size();
  for (std::size_t r = 0; same && r < totals.size(); ++r)
    same = t.number(r, "particles") == static_cast<double>(totals[r].particles) &&
           t.number(r, "contacts") == static_cast<double>(totals[r].contacts) && t.number(r, "mass_kg") == totals[r].mass &&
           t.number(r, "momentum_y_kg_m_s") == totals[r].momentum.y &&
           t.number(r, "kinetic_energy_J") == totals[r].kinetic_energy &&
           t.number(r, "thermal_energy_J") == thermal[r] && t.number(r, "owned_slots") == static_cast<double>(c.specs.size());
  check(same, "gas+heat: history.csv rows are the totals over the ranks, bit for bit");
  std::printf("gas+heat: ranks %d, %zu particles, csv %zu rows, thermal energy %.6e J, gas .vti %zu bytes\n", np,
              c.specs.size(), t.rows.size(), thermal.back(), static_cast<std::size_t>(fs::file_size(gas)));
}

void refusal(const MpiComm& world, const fs::path& dir) {
  Bed c;
  DomainSolver<Dem, MpiComm> dom(world, c.mt, c.walls, c.s, c.specs);
  bool thrown = false;
  std::string msg;
  try {
    write_particles_pvtp(dom, (dir / "no_such_folder" / "p.pvtp").string());
  } catch (const std::exception& e) {
    thrown = true;
    msg = e.what();
  }
  const bool everywhere = world.max(static_cast<std::int64_t>(!thrown)) == 0;
  if (world.rank() == 0) std::printf("refusal: %s\n", msg.c_str());
  check(everywhere, "refusal: a write into a missing folder throws on every rank");
  dom.run(10);  // and the ranks still step together
}
}  // namespace

int main(int argc, char** argv) {
  MpiSession session(&argc, &argv);
  MpiComm world;
  const int rank = world.rank(), np = world.size();
  const fs::path dir = fs::absolute("mpi_output_np" + std::to_string(np));
  try {
    if (rank == 0) {
      fs::remove_all(dir);
      fs::create_directories(dir / "bed");
    }
    world.barrier();
    bed(world, dir / "bed");
    gas_heat(world, dir / "gas");
    refusal(world, dir);
  } catch (const std::exception& e) {
    std::printf("rank %d: exception: %s\n", rank, e.what());
    ++failures;
  }
  const auto bad = world.max(static_cast<std::int64_t>(failures));
  if (rank == 0) {
    if (!bad) fs::remove_all(dir);
    std::printf("%s\n", bad ? "mpi_output: FAILED" : "mpi_output: all checks passed");
  }
  return bad ? 1 : 0;
}
