// SPDX-License-Identifier: MIT
// burden: output of a run over MPI ranks (DomainSolver, parallel/domain.hpp), for ParaView and
// for time series. SI units as the serial writers' (m, m/s, rad/s, N, kg, K, J, s).
//   * particles: each rank writes its owned particles (never its ghosts) as its own .vtp piece,
//     "<stem>_r<rank>.vtp" next to the .pvtp, with the serial writer's point data (io/vtk.hpp:
//     id, radius, material, velocity, angular_velocity, force, mass, temperature... where the
//     model has them); rank 0 writes "<stem>.pvtp" (VTK's parallel PolyData) listing every
//     rank's piece, so ParaView opens the whole domain as one dataset. No particle data moves
//     between ranks: one file per rank, no gather on rank 0.
//   * gas: the mesh is replicated on every rank (the same bits), so rank 0 writes it once with
//     the serial writer (io/vtk_gas.hpp).
//   * CSV: RootCsv is a CsvWriter on rank 0 only; TotalsCsv writes rows of reductions over the
//     ranks (DomainSolver::totals(), thermal_energy() with heat, and the caller's own sums).
//   * DomainOutput ties these into .pvd time series (particles.pvd of .pvtp files, gas.pvd), which
//     a checkpoint carries (save/load in DomainSolver::save/load's extra sections).
// Every call here is collective (each rank calls it, in the same order). A write that fails on
// any rank throws on every rank: the failing rank its own exception, the others a
// std::runtime_error naming the failing rank and its message (one max reduction per file
// written, a broadcast only on failure), so no rank is left waiting in the next collective call.
// With one rank the files are the same: one piece listed in the .pvtp.
#pragma once
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../io/csv.hpp"
#include "../io/vtk.hpp"
#include "../io/vtk_gas.hpp"
#include "domain.hpp"

namespace burden::parallel {

namespace detail {

/// Every rank learns of a failure on any: the failing rank (the lowest, if several) rethrows its
/// own exception, the others throw std::runtime_error with its message and rank. Collective.
template <Comm C>
void agree_output(const C& comm, const std::exception_ptr& e) {
  const int n = comm.size(), me = comm.rank();
  if (n == 1) {
    if (e) std::rethrow_exception(e);
    return;
  }
  const int first = n - static_cast<int>(comm.max(static_cast<std::int64_t>(e ? n - me : 0)));
  if (first == n) return;
  Buffer msg;
  if (me == first) {
    std::string text;
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      text = x.what();
    } catch (...) {
      text = "an exception of unknown type";
    }
    msg.assign(text.begin(), text.end());
  }
  comm.broadcast(msg, first);
  if (e) std::rethrow_exception(e);
  throw std::runtime_error("burden::parallel output failed on rank " + std::to_string(first) + ": " +
                           std::string(msg.begin(), msg.end()));
}

/// Run fn, catching what it throws, then agree (collective).
template <Comm C, class Fn>
void collective(const C& comm, Fn&& fn) {
  std::exception_ptr e;
  try {
    fn();
  } catch (...) {
    e = std::current_exception();
  }
  agree_output(comm, e);
}

/// A piece's DataArray tags as a .pvtp's PDataArray tags (the same names, types, components).
inline std::string parallel_tags(const std::string& tags) {
  std::string o;
  std::size_t at = 0;
  while (at < tags.size()) {
    const std::size_t b = tags.find("<DataArray ", at);
    if (b == std::string::npos) {
      o += tags.substr(at);
      break;
    }
    o += tags.substr(at, b - at) + "<PDataArray ";
    const std::size_t f = tags.find(" format=\"appended\"", b), e = tags.find("/>", b);
    o += tags.substr(b + 11, (f < e ? f : e) - (b + 11)) + "/>";
    at = e + 2;
  }
  return o;
}

}  // namespace detail

/// The piece of rank `rank` for a .pvtp path: "out/p_7.pvtp" -> "out/p_7_r<rank>.vtp".
inline std::string piece_path(const std::string& pvtp, int rank) {
  namespace fs = std::filesystem;
  fs::path p(pvtp);
  const std::string stem = p.stem().string();
  return (p.parent_path() / (stem + "_r" + std::to_string(rank) + ".vtp")).string();
}

/// Write the whole domain's particles: each rank its owned ones as piece_path(pvtp, rank), then
/// rank 0 the .pvtp listing the pieces of every rank (written only once every piece is).
/// `extra`: per-particle scalars, one value per OWNED slot of this rank (every rank the same
/// names, in the same order). Collective; see the header for failures.
template <class Model, Comm C>
void write_particles_pvtp(const DomainSolver<Model, C>& dom, const std::string& pvtp,
                          const std::vector<io::VtkScalar>& extra = {}) {
  const C& comm = dom.comm();
  const auto& p = dom.local().particles();
  detail::collective(comm, [&] { io::write_particles_vtp(piece_path(pvtp, comm.rank()), p, dom.owned(), extra); });
  detail::collective(comm, [&] {
    if (comm.rank() != 0) return;
    // the arrays' names and types, as the pieces hold them
    std::vector<io::VtkScalar> names;
    for (const io::VtkScalar& s : extra) names.push_back({s.name, {}});
    io::detail::AppendedArrays a;
    const std::string pd = detail::parallel_tags(io::detail::particle_point_data(a, p, 0, names));
    const std::string pts = detail::parallel_tags(a.add("Points", 3, static_cast<const double*>(nullptr), 0));
    std::ofstream f(pvtp, std::ios::trunc);
    if (!f) throw std::runtime_error("burden::parallel::write_particles_pvtp: cannot open '" + pvtp + "' for writing");
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PPolyData\" version=\"1.0\" byte_order=\""
      << io::detail::byte_order() << "\" header_type=\"UInt64\">\n<PPolyData GhostLevel=\"0\">\n"
      << "<PPointData>\n" << pd << "</PPointData>\n<PPoints>\n" << pts << "</PPoints>\n";
    for (int r = 0; r < comm.size(); ++r)  // pieces lie next to the .pvtp: names relative to it
      f << "<Piece Source=\""
        << io::detail::xml_escape(std::filesystem::path(piece_path(pvtp, r)).filename().string()) << "\"/>\n";
    f << "</PPolyData>\n</VTKFile>\n";
    f.close();
    if (!f) throw std::runtime_error("burden::parallel::write_particles_pvtp: failed writing '" + pvtp + "'");
  });
}

/// The gas mesh (replicated: every rank holds the same bits) written once, by rank 0, with the
/// serial writer. Collective.
template <class Model, Comm C>
void write_gas_vti(const DomainSolver<Model, C>& dom, const std::string& path)
  requires(Solver<Model>::has_gas)
{
  detail::collective(dom.comm(), [&] {
    if (dom.comm().rank() == 0) io::write_gas_vti(path, dom.local().gas());
  });
}

/// A CsvWriter on rank 0 only: the other ranks open nothing and write nothing. Every rank passes
/// the same rows (values already reduced over the ranks); a failure on rank 0 throws everywhere.
template <Comm C>
class RootCsv {
 public:
  /// A new file; with `resume`, the file of a checkpointed run, cut back to what it held then
  /// (io::CsvWriter's Resume; its bytes are rank 0's bytes() at the checkpoint).
  RootCsv(const C& comm, const std::string& path, std::vector<std::string> header,
          std::optional<io::CsvWriter::Resume> resume = {})
      : comm_(comm) {
    detail::collective(comm_, [&] {
      if (comm_.rank() == 0) csv_.emplace(path, std::move(header), resume);
    });
  }
  /// One row of numbers (collective: rank 0 writes it).
  void row_values(const std::vector<double>& values) {
    detail::collective(comm_, [&] {
      if (csv_) {
        csv_->row_values(values);
        csv_->flush();
      }
    });
  }
  /// Rank 0's writer (empty elsewhere).
  const std::optional<io::CsvWriter>& writer() const noexcept { return csv_; }
  /// What rank 0's file holds now, bytes (a checkpoint's Resume); 0 on the other ranks.
  std::uintmax_t bytes() { return csv_ ? csv_->bytes() : 0; }

 private:
  C comm_;
  std::optional<io::CsvWriter> csv_;
};

/// A time series of the whole domain's totals, one row per call, written by rank 0: time_s,
/// step, particles, contacts, mass_kg, momentum_{x,y,z}_kg_m_s, kinetic_energy_J, with heat
/// thermal_energy_J (sum m c T), then the caller's columns, each value summed over the ranks
/// (pass this rank's part). Cost per row: totals()'s three reductions, thermal_energy()'s one,
/// one for the caller's columns.
template <class Model, Comm C>
class TotalsCsv {
 public:
  static constexpr bool has_heat = Solver<Model>::has_heat;

  /// `resume`: go on with the file of a checkpointed run (RootCsv's).
  TotalsCsv(const DomainSolver<Model, C>& dom, const std::string& path, std::vector<std::string> extra_columns = {},
            std::optional<io::CsvWriter::Resume> resume = {})
      : extra_(extra_columns.size()), csv_(dom.comm(), path, header(std::move(extra_columns)), resume) {}

  /// Append the row of `dom` now (collective); `extra`: this rank's part of each extra column.
  void row(const DomainSolver<Model, C>& dom, std::vector<double> extra = {}) {
    if (extra.size() != extra_)
      throw std::invalid_argument("burden::parallel::TotalsCsv: " + std::to_string(extra.size()) + " extra values for " +
                                  std::to_string(extra_) + " extra columns");
    const Totals t = dom.totals();
    std::vector<double> v{dom.local().time(),        static_cast<double>(dom.local().step_count()),
                          static_cast<double>(t.particles), static_cast<double>(t.contacts),
                          t.mass,                     t.momentum.x,
                          t.momentum.y,               t.momentum.z,
                          t.kinetic_energy};
    if constexpr (has_heat) v.push_back(dom.thermal_energy());
    if (!extra.empty()) dom.comm().sum_in_place(extra);
    v.insert(v.end(), extra.begin(), extra.end());
    csv_.row_values(v);
  }
  const std::optional<io::CsvWriter>& writer() const noexcept { return csv_.writer(); }
  /// What rank 0's file holds now, bytes (a checkpoint's Resume); 0 on the other ranks.
  std::uintmax_t bytes() { return csv_.bytes(); }

 private:
  static std::vector<std::string> header(std::vector<std::string> extra) {
    std::vector<std::string> h{"time_s",        "step",          "particles",         "contacts",        "mass_kg",
                               "momentum_x_kg_m_s", "momentum_y_kg_m_s", "momentum_z_kg_m_s", "kinetic_energy_J"};
    if constexpr (has_heat) h.push_back("thermal_energy_J");
    h.insert(h.end(), extra.begin(), extra.end());
    return h;
  }
  std::size_t extra_;
  RootCsv<C> csv_;
};

/// ParaView time series of a decomposed run in folder `dir` (created if missing): frame k's
/// particles as "<name>_<k>.pvtp" with one piece per rank, listed in "<name>.pvd"; with gas,
/// "gas_<k>.vti" listed in "gas.pvd" (rank 0's files). The .pvd files are rewritten at each frame
/// (readable if the run dies). Collective.
template <class Model, Comm C>
class DomainOutput {
 public:
  DomainOutput(const C& comm, std::string dir, std::string name = "particles")
      : comm_(comm), dir_(std::move(dir)), name_(std::move(name)) {
    detail::collective(comm_, [&] {
      if (comm_.rank() != 0) return;
      std::filesystem::create_directories(dir_);
      particles_.emplace((std::filesystem::path(dir_) / (name_ + ".pvd")).string());
      if constexpr (Solver<Model>::has_gas) gas_.emplace((std::filesystem::path(dir_) / "gas.pvd").string());
    });
  }

  /// Frame of the particles at the solver's time; returns the .pvtp path. `extra` as in
  /// write_particles_pvtp.
  std::string particles(const DomainSolver<Model, C>& dom, const std::vector<io::VtkScalar>& extra = {}) {
    const std::string f = (std::filesystem::path(dir_) / (name_ + "_" + std::to_string(frames_) + ".pvtp")).string();
    write_particles_pvtp(dom, f, extra);
    detail::collective(comm_, [&] {
      if (particles_) particles_->add(dom.local().time(), f);
    });
    ++frames_;
    return f;
  }
  /// Frame of the gas at the solver's time (rank 0 writes it); returns the .vti path.
  std::string gas(const DomainSolver<Model, C>& dom)
    requires(Solver<Model>::has_gas)
  {
    const std::string f = (std::filesystem::path(dir_) / ("gas_" + std::to_string(gas_frames_) + ".vti")).string();
    write_gas_vti(dom, f);
    detail::collective(comm_, [&] {
      if (gas_) gas_->add(dom.local().time(), f);
    });
    ++gas_frames_;
    return f;
  }
  const std::string& dir() const noexcept { return dir_; }
  std::size_t frames() const noexcept { return frames_; }

  /// Checkpoints: the frame counts and the .pvd entries, in a section of the program's own. Put
  /// save() in DomainSolver::save's `extra` (rank 0 runs it) and load() in DomainSolver::load's
  /// (every rank runs it): a restarted run goes on with the next frame, its .pvd files rewritten
  /// with the entries up to the checkpoint (rank 0; the other ranks read past them).
  template <class Out>
  void save(Out& out) const {
    out.put(static_cast<std::uint64_t>(frames_), static_cast<std::uint64_t>(gas_frames_));
    if (!particles_)
      throw std::logic_error("burden::parallel::DomainOutput::save: rank 0 writes the checkpoint; this is rank " +
                             std::to_string(comm_.rank()));
    particles_->save(out);
    if constexpr (Solver<Model>::has_gas) gas_->save(out);
  }
  template <class In>
  void load(In& in) {
    std::uint64_t f = 0, g = 0;
    in.get(f, g);
    if (particles_) {
      particles_->load(in);
      if constexpr (Solver<Model>::has_gas) gas_->load(in);
    } else {
      skip_series(in);
      if constexpr (Solver<Model>::has_gas) skip_series(in);
    }
    frames_ = static_cast<std::size_t>(f);
    gas_frames_ = static_cast<std::size_t>(g);
  }

 private:
  /// Past one io::VtkSeries::save() (its layout: a count, then time, file, part per entry).
  template <class In>
  static void skip_series(In& in) {
    const auto n = in.template read<std::uint64_t>();
    if (n > in.left()) in.fail("truncated: " + std::to_string(n) + " series entries do not fit the section");
    for (std::uint64_t k = 0; k < n; ++k) {
      double t;
      std::string file;
      int part;
      in.get(t, file, part);
    }
  }

  C comm_;
  std::string dir_, name_;
  std::optional<io::VtkSeries> particles_, gas_;  ///< rank 0 only
  std::size_t frames_ = 0, gas_frames_ = 0;
};

}  // namespace burden::parallel
