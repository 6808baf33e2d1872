// SPDX-License-Identifier: MIT
// The ledger of the MPI tests (mpi_*.cpp: plain mains that CTest runs under mpiexec): a check
// that fails counts on its rank and rank 0 prints it; the verdict runs the test's body (a throw
// counts as a failure on the rank that threw) and fails every rank if any rank failed.
#pragma once
#include <burden/parallel/mpi_comm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>

namespace burden::test {

inline int failures = 0;

inline void check(bool ok, const std::string& what, int rank) {
  if (!ok) {
    ++failures;
    if (rank == 0) std::printf("FAILED: %s\n", what.c_str());
  }
}

/// |a - b| / |b|.
inline double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

/// Run `body`, then agree over every rank: prints "<name>: FAILED" or "<name>: all checks passed"
/// on rank 0; returns the exit status (1 if any rank failed).
template <class Body>
int verdict(const parallel::MpiComm& world, const char* name, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    std::printf("rank %d: exception: %s\n", world.rank(), e.what());
    ++failures;
  }
  const auto bad = world.max(static_cast<std::int64_t>(failures));
  if (world.rank() == 0) std::printf("%s: %s\n", name, bad ? "FAILED" : "all checks passed");
  return bad ? 1 : 0;
}

}  // namespace burden::test
