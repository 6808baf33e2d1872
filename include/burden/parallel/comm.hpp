// SPDX-License-Identifier: MIT
// burden: the communication policy of a domain-decomposed run, and its serial default.
// A Comm is what parallel/domain.hpp asks of the ranks: who am I, how many are we, sums and maxima
// over all ranks, a byte-buffer exchange with two partners, a gather and a broadcast, a barrier. SerialComm is rank 0 of 1:
// every reduction is the identity and it includes no MPI header (mpi_comm.hpp holds the MPI one).
#pragma once
#include <concepts>
#include <cstdint>
#include <vector>

namespace burden::parallel {

/// Bytes on the wire.
using Buffer = std::vector<unsigned char>;

/// What a communication policy provides. A partner rank of -1 in sendrecv means nobody.
template <class C>
concept Comm = requires(const C c, double d, std::int64_t i, std::vector<double>& vd, const Buffer& b, Buffer& r) {
  { c.rank() } -> std::convertible_to<int>;
  { c.size() } -> std::convertible_to<int>;
  { c.sum(d) } -> std::same_as<double>;
  { c.max(d) } -> std::same_as<double>;
  { c.sum(i) } -> std::same_as<std::int64_t>;
  { c.max(i) } -> std::same_as<std::int64_t>;
  c.sum_in_place(vd);
  c.sendrecv(b, 0, r, 0);
  { c.gather(b) } -> std::same_as<std::vector<Buffer>>;
  c.broadcast(r, 0);
  c.barrier();
  { c.comm_seconds() } -> std::convertible_to<double>;
};

/// One rank, no communication: rank 0 of 1, reductions are the identity, zero cost.
struct SerialComm {
  constexpr int rank() const noexcept { return 0; }
  constexpr int size() const noexcept { return 1; }
  constexpr double sum(double v) const noexcept { return v; }
  constexpr double max(double v) const noexcept { return v; }
  constexpr std::int64_t sum(std::int64_t v) const noexcept { return v; }
  constexpr std::int64_t max(std::int64_t v) const noexcept { return v; }
  /// Element-wise sum over ranks, in place.
  void sum_in_place(std::vector<double>&) const noexcept {}
  void sum_in_place(std::vector<std::int64_t>&) const noexcept {}
  /// Send `out` to rank `dest` and receive `in` from rank `src` (nobody: -1, then `in` comes back
  /// empty): with one rank both are 0 and what is sent comes back.
  void sendrecv(const Buffer& out, int dest, Buffer& in, int src) const {
    if (dest < 0 || src < 0) in.clear();
    else in = out;
  }
  /// Gather every rank's buffer on rank 0 (rank order); others get an empty list.
  std::vector<Buffer> gather(const Buffer& mine) const { return {mine}; }
  /// Rank `root`'s buffer to every rank (in place): with one rank nothing moves.
  void broadcast(Buffer&, int) const noexcept {}
  void barrier() const noexcept {}
  /// Wall-clock seconds spent communicating so far (none here).
  double comm_seconds() const noexcept { return 0.0; }
};
static_assert(Comm<SerialComm>);

}  // namespace burden::parallel
