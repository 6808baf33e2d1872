// SPDX-License-Identifier: MIT
// burden: the MPI communication policy over the MPI C API (the only burden header that includes
// <mpi.h>; link burden::mpi). MpiComm wraps a communicator (MPI_COMM_WORLD by default) and times
// its own calls, so a run can report its communication share. MpiSession initialises and finalises
// MPI around main() where nobody else does.
#pragma once
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "comm.hpp"

namespace burden::parallel {

/// MPI_Init / MPI_Finalize in a scope (does nothing if MPI is already initialised).
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv) {
    int done = 0;
    MPI_Initialized(&done);
    if (!done) { MPI_Init(argc, argv); owner_ = true; }
  }
  ~MpiSession() {
    int fin = 0;
    MPI_Finalized(&fin);
    if (owner_ && !fin) MPI_Finalize();
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  bool owner_ = false;
};

/// A Comm over an MPI communicator. Reductions are MPI_Allreduce (the same result on every rank);
/// sendrecv sends the size first, then the bytes.
class MpiComm {
 public:
  explicit MpiComm(MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  int rank() const noexcept { return rank_; }
  int size() const noexcept { return size_; }
  double sum(double v) const { return reduce(v, MPI_DOUBLE, MPI_SUM); }
  double max(double v) const { return reduce(v, MPI_DOUBLE, MPI_MAX); }
  std::int64_t sum(std::int64_t v) const { return reduce(v, MPI_INT64_T, MPI_SUM); }
  std::int64_t max(std::int64_t v) const { return reduce(v, MPI_INT64_T, MPI_MAX); }
  void sum_in_place(std::vector<double>& v) const { reduce_vec(v.data(), v.size(), MPI_DOUBLE); }
  void sum_in_place(std::vector<std::int64_t>& v) const { reduce_vec(v.data(), v.size(), MPI_INT64_T); }

  void sendrecv(const Buffer& out, int dest, Buffer& in, int src) const {
    const Timer t(seconds_);
    dest = dest < 0 ? MPI_PROC_NULL : dest;  // -1: nobody (a bounded end of the slabs)
    src = src < 0 ? MPI_PROC_NULL : src;
    std::uint64_t n_out = out.size(), n_in = 0;
    check(MPI_Sendrecv(&n_out, 1, MPI_UINT64_T, dest, 71, &n_in, 1, MPI_UINT64_T, src, 71, comm_, MPI_STATUS_IGNORE),
          "MPI_Sendrecv (size)");
    in.resize(n_in);
    check(MPI_Sendrecv(out.data(), static_cast<int>(n_out), MPI_BYTE, dest, 72, in.data(), static_cast<int>(n_in),
                       MPI_BYTE, src, 72, comm_, MPI_STATUS_IGNORE),
          "MPI_Sendrecv (bytes)");
  }

  std::vector<Buffer> gather(const Buffer& mine) const {
    const Timer t(seconds_);
    const int n = static_cast<int>(mine.size());
    std::vector<int> counts(rank_ == 0 ? size_ : 0), displ(rank_ == 0 ? size_ : 0);
    check(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_), "MPI_Gather (sizes)");
    Buffer all;
    if (rank_ == 0) {
      int total = 0;
      for (int r = 0; r < size_; ++r) { displ[r] = total; total += counts[r]; }
      all.resize(static_cast<std::size_t>(total));
    }
    check(MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), displ.data(), MPI_BYTE, 0, comm_),
          "MPI_Gatherv");
    std::vector<Buffer> out;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r) out.emplace_back(all.begin() + displ[r], all.begin() + displ[r] + counts[r]);
    return out;
  }

  /// Rank `root`'s buffer to every rank: the size, then the bytes in pieces of at most 1 GiB (an
  /// MPI count is an int; a whole checkpoint may be larger).
  void broadcast(Buffer& b, int root) const {
    const Timer t(seconds_);
    std::uint64_t n = b.size();
    check(MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm_), "MPI_Bcast (size)");
    b.resize(n);
    constexpr std::uint64_t piece = std::uint64_t{1} << 30;
    for (std::uint64_t at = 0; at < n; at += piece)
      check(MPI_Bcast(b.data() + at, static_cast<int>(std::min(piece, n - at)), MPI_BYTE, root, comm_),
            "MPI_Bcast (bytes)");
  }

  void barrier() const {
    const Timer t(seconds_);
    MPI_Barrier(comm_);
  }
  /// Wall-clock seconds spent inside this communicator's calls (waiting included).
  double comm_seconds() const noexcept { return seconds_; }

 private:
  struct Timer {
    double& acc;
    std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
    explicit Timer(double& a) : acc(a) {}
    ~Timer() { acc += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  };
  static void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("burden: ") + what + " failed (code " + std::to_string(rc) + ")");
  }
  template <class T>
  T reduce(T v, MPI_Datatype type, MPI_Op op) const {
    const Timer t(seconds_);
    T r{};
    check(MPI_Allreduce(&v, &r, 1, type, op, comm_), "MPI_Allreduce");
    return r;
  }
  template <class T>
  void reduce_vec(T* v, std::size_t n, MPI_Datatype type) const {
    const Timer t(seconds_);
    check(MPI_Allreduce(MPI_IN_PLACE, v, static_cast<int>(n), type, MPI_SUM, comm_), "MPI_Allreduce");
  }

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  mutable double seconds_ = 0.0;
};
static_assert(Comm<MpiComm>);

}  // namespace burden::parallel
