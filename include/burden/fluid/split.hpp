// SPDX-License-Identifier: MIT
// burden: how a gas mesh is shared among ranks (the `Part` policy of fluid::GasSolver).
//
// WholeGrid (the default): one rank holds and solves the whole mesh; every hook is a constant or
// the identity, so the serial solver compiles to what it was.
//
// RowSplit<Comm>: the mesh's cell rows along y are cut into contiguous bands, one per rank (the
// particles' slabs are along y too). A rank owns the cells of its rows, the faces normal to x and
// z in them, the y-faces at their lower sides (the last rank also the top boundary's). It keeps
// the mesh's full arrays (their size is the mesh's: the memory is not split yet, the work is) but
// assembles, solves and updates only what it owns; two rows of cells and one of faces on either
// side (halos) are copied from its neighbours after each update, which is all the staggered
// stencil reads. Sums and maxima over ranks make every rank take the same branch.
// Units: none here (rows are cell counts, bytes are bytes).
#pragma once
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../parallel/comm.hpp"

namespace burden::fluid {

/// The whole mesh on this rank: no halos, no reductions.
struct WholeGrid {
  static constexpr bool split = false;
  constexpr void bind(int) const noexcept {}
  constexpr int lo() const noexcept { return 0; }
  constexpr double sum(double v) const noexcept { return v; }
  constexpr double max(double v) const noexcept { return v; }
};

/// What a split solve cost: the halo traffic and the reductions (this rank's share), and the
/// Krylov iterations of the linear solves (the same on every rank).
struct SplitStats {
  std::uint64_t halo_bytes = 0;       ///< bytes this rank sent to its neighbours
  std::uint64_t halo_exchanges = 0;   ///< neighbour exchanges (each: up to two sends and two receives)
  std::uint64_t reductions = 0;       ///< sums and maxima over all ranks
  std::uint64_t whole_bytes = 0;      ///< bytes of the mesh-sized reductions (GasSolver::make_whole)
  std::uint64_t momentum_iterations = 0;  ///< BiCGSTAB iterations, summed over the momentum solves
  std::uint64_t pressure_iterations = 0;  ///< CG iterations, summed over the pressure solves
  std::uint64_t momentum_solves = 0, pressure_solves = 0;
};

/// Cell rows along y in bands over the ranks of `comm` (a parallel::Comm: SerialComm, MpiComm).
/// `cuts`: size()+1 ascending rows from 0 to the mesh's rows, or empty for bands of equal rows
/// (the first ranks one more where they do not divide). Each band needs 2 rows at least (the
/// halo is 2 cells deep). The split keeps a copy of the comm.
template <parallel::Comm C>
class RowSplit {
 public:
  static constexpr bool split = true;

  RowSplit() = default;
  explicit RowSplit(C comm, std::vector<int> cuts = {}) : comm_(std::move(comm)), cuts_(std::move(cuts)) {}

  /// Fix the bands for a mesh of `rows` cell rows (the solver calls it); throws ParameterError.
  void bind(int rows) {
    if (!comm_) throw ParameterError("gas split comm", "parameter 'gas split comm' is missing; allowed: a communicator");
    const int n = comm_->size();
    if (cuts_.empty()) {
      cuts_.resize(n + 1);
      for (int r = 0; r <= n; ++r) cuts_[r] = static_cast<int>((static_cast<long long>(rows) * r) / n);
    }
    if (static_cast<int>(cuts_.size()) != n + 1)
      throw ParameterError("gas split cuts", "parameter 'gas split cuts' has " + std::to_string(cuts_.size()) +
                                                 " rows; allowed: one per rank plus one (" + std::to_string(n + 1) + ")");
    require("gas split cuts[0]", cuts_[0], Range::closed(0, 0), "cell rows");
    require("gas split cuts[last]", cuts_[n], Range::closed(rows, rows), "cell rows");
    for (int r = 0; r < n; ++r)
      require("gas split rows of rank " + std::to_string(r), cuts_[r + 1] - cuts_[r], Range::closed(2, rows), "cell rows");
  }

  int rank() const noexcept { return comm_->rank(); }
  int size() const noexcept { return comm_->size(); }
  int lo() const noexcept { return cuts_[comm_->rank()]; }       ///< first owned cell row
  int hi() const noexcept { return cuts_[comm_->rank() + 1]; }   ///< one past the last
  bool last() const noexcept { return comm_->rank() == comm_->size() - 1; }
  int below() const noexcept { return comm_->rank() > 0 ? comm_->rank() - 1 : -1; }
  int above() const noexcept { return last() ? -1 : comm_->rank() + 1; }
  const std::vector<int>& cuts() const noexcept { return cuts_; }

  double sum(double v) const { ++stats_.reductions; return comm_->sum(v); }
  double max(double v) const { ++stats_.reductions; return comm_->max(v); }
  void sum_in_place(std::vector<double>& v) const { ++stats_.reductions; comm_->sum_in_place(v); }

  /// Send `up` to the rank above and `down` to the rank below; returns what came from below and
  /// from above (empty where there is nobody).
  void swap(const std::vector<double>& up, const std::vector<double>& down, std::vector<double>& from_below,
            std::vector<double>& from_above) const {
    ++stats_.halo_exchanges;
    parallel::Buffer out, in;
    auto pack = [&](const std::vector<double>& v) {
      out.resize(v.size() * sizeof(double));
      if (!v.empty()) std::memcpy(out.data(), v.data(), out.size());
    };
    auto unpack = [&](std::vector<double>& v) {
      v.resize(in.size() / sizeof(double));
      if (!v.empty()) std::memcpy(v.data(), in.data(), in.size());
    };
    pack(up);
    if (above() >= 0) stats_.halo_bytes += out.size();
    comm_->sendrecv(out, above(), in, below());
    unpack(from_below);
    pack(down);
    if (below() >= 0) stats_.halo_bytes += out.size();
    comm_->sendrecv(out, below(), in, above());
    unpack(from_above);
  }

  SplitStats& stats() const noexcept { return stats_; }

 private:
  std::optional<C> comm_;  // a copy (MpiComm: the communicator's handle; it times its own calls)
  std::vector<int> cuts_;
  mutable SplitStats stats_;
};

}  // namespace burden::fluid
