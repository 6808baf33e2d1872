// SPDX-License-Identifier: MIT
// burden: Eigen's thread count held to the solver's own for a scope. Eigen's parallel kernels
// (sparse products, conjugate gradients) run on all of OpenMP's threads unless told otherwise, a
// process-wide setting: a run given Settings::threads = 1 must not use both cores behind its back
// (measured 15-50 % slower on a loaded 2-core machine). No units.
#pragma once
#include <Eigen/Core>

namespace burden {

/// Sets Eigen's thread count to n (n > 0) for the object's lifetime, then puts the old one back.
struct EigenThreads {
  int before = Eigen::nbThreads();
  explicit EigenThreads(int n) {
    if (n > 0) Eigen::setNbThreads(n);
  }
  ~EigenThreads() { Eigen::setNbThreads(before); }
  EigenThreads(const EigenThreads&) = delete;
  EigenThreads& operator=(const EigenThreads&) = delete;
};

}  // namespace burden
