// SPDX-License-Identifier: MIT
// burden: errors. Bad input throws ParameterError naming the parameter and its allowed range;
// a run whose state goes non-finite throws NonFiniteError naming the step and the particle (on
// the other ranks of a decomposed run RankFailureError, naming the rank too);
// a checkpoint that cannot be read into this solver throws CheckpointError naming the section.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace burden {

/// An input outside its allowed range. what() reads
/// "parameter 'material[0].density' = -1 is out of range; allowed: (0, inf)".
class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

/// The time step is larger than the integrator can take stably.
class UnstableTimeStepError : public ParameterError {
 public:
  UnstableTimeStepError(double dt, double largest_stable, const std::string& detail)
      : ParameterError("dt", make(dt, largest_stable, detail)), largest_stable_(largest_stable) {}
  double largest_stable_dt() const noexcept { return largest_stable_; }

 private:
  static std::string make(double dt, double lim, const std::string& detail) {
    std::ostringstream s;
    s << "parameter 'dt' = " << dt << " s is unstable; the largest stable dt is " << lim << " s ("
      << detail << ")";
    return s.str();
  }
  double largest_stable_;
};

/// The state went non-finite (NaN or inf) during a run. The solver has rolled back to the last
/// good state it kept; step() and particle_id() say where it broke.
class NonFiniteError : public std::runtime_error {
 public:
  NonFiniteError(std::uint64_t step, std::uint64_t particle_id, std::string field,
                 std::uint64_t restored_step)
      : std::runtime_error(make(step, particle_id, field, restored_step)),
        step_(step), particle_id_(particle_id), field_(std::move(field)), restored_step_(restored_step) {}
  std::uint64_t step() const noexcept { return step_; }
  std::uint64_t particle_id() const noexcept { return particle_id_; }
  const std::string& field() const noexcept { return field_; }
  std::uint64_t restored_step() const noexcept { return restored_step_; }

 private:
  static std::string make(std::uint64_t st, std::uint64_t id, const std::string& f, std::uint64_t r) {
    std::ostringstream s;
    s << "state went non-finite at step " << st << ": particle id " << id << ", field '" << f
      << "'; the solver was restored to the last good state (step " << r << ")";
    return s.str();
  }
  std::uint64_t step_, particle_id_;
  std::string field_;
  std::uint64_t restored_step_;
};

/// A run over several ranks (parallel/domain.hpp): another rank's state went non-finite, and
/// every rank, this one too, rolled back to the same last good state. rank() is the rank that
/// broke (the lowest, if several did), step(), particle_id() and field() what it saw there.
class RankFailureError : public NonFiniteError {
 public:
  RankFailureError(int rank, std::uint64_t step, std::uint64_t particle_id, std::string field, std::uint64_t restored_step)
      : NonFiniteError(step, particle_id, field, restored_step), rank_(rank),
        what_("the state of rank " + std::to_string(rank) + " went non-finite at step " + std::to_string(step) +
              ": particle id " + std::to_string(particle_id) + ", field '" + field +
              "'; every rank was restored to the last good state (step " + std::to_string(restored_step) + ")") {}
  int rank() const noexcept { return rank_; }
  const char* what() const noexcept override { return what_.c_str(); }

 private:
  int rank_;
  std::string what_;
};

/// An iterative solve (the gas phase's pressure-velocity coupling) did not converge. The solver
/// that threw has put its fields back to the last converged state; what() gives the residuals.
class ConvergenceError : public std::runtime_error {
 public:
  ConvergenceError(std::string solver, int iterations, double mass_residual, double velocity_residual,
                   double time)
      : std::runtime_error(make(solver, iterations, mass_residual, velocity_residual, time)),
        iterations_(iterations), mass_residual_(mass_residual), velocity_residual_(velocity_residual) {}
  int iterations() const noexcept { return iterations_; }
  double mass_residual() const noexcept { return mass_residual_; }
  double velocity_residual() const noexcept { return velocity_residual_; }

 private:
  static std::string make(const std::string& who, int it, double m, double u, double t) {
    std::ostringstream s;
    s << who << " did not converge at t = " << t << " s after " << it
      << " iterations: mass residual " << m << " (of the reference mass flow), velocity residual " << u
      << "; its fields were restored to the last converged state. Try a smaller gas time step "
         "(coupling interval), more iterations, or stronger under-relaxation";
    return s.str();
  }
  int iterations_;
  double mass_residual_, velocity_residual_;
};

/// A checkpoint that cannot be written, or cannot be read into this solver: another format
/// version or model, a truncated or corrupted file, a scene that does not match. section() names
/// the part of the file ("file", "header", "particles", ...); what() says what was expected and
/// what was found.
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(std::string path, std::string section, const std::string& message)
      : std::runtime_error("checkpoint '" + path + "'" + (section.empty() ? "" : ", section '" + section + "'") +
                           ": " + message),
        path_(std::move(path)), section_(std::move(section)) {}
  const std::string& path() const noexcept { return path_; }
  const std::string& section() const noexcept { return section_; }

 private:
  std::string path_, section_;
};

/// An interval of allowed values, open or closed at each end, for messages and checks.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true, hi_open = true;

  bool contains(double v) const noexcept {
    if (!std::isfinite(v)) return false;  // NaN and inf are never allowed
    const bool lo_ok = lo_open ? v > lo : v >= lo;
    const bool hi_ok = hi_open ? v < hi : v <= hi;
    return lo_ok && hi_ok;
  }
  std::string str() const {
    std::ostringstream s;
    s << (lo_open ? '(' : '[') << lo << ", " << hi << (hi_open ? ')' : ']');
    return s.str();
  }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false, true}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range left_open(double a, double b) { return {a, b, true, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range finite() { return {}; }
  /// Temperatures, K: positive and at most 1e5 K, far above any solid's melting point, so that
  /// radiation's T^4 and every enthalpy stay finite (1e300 K would make the heat update NaN).
  static Range temperature() { return {0.0, 1.0e5, true, false}; }
};

/// Throw ParameterError unless value lies in range.
inline void require(std::string_view parameter, double value, const Range& range,
                    std::string_view unit = "") {
  if (range.contains(value)) return;
  std::ostringstream s;
  s << "parameter '" << parameter << "' = " << value;
  if (!unit.empty()) s << ' ' << unit;
  s << " is out of range; allowed: " << range.str();
  if (!unit.empty()) s << ' ' << unit;
  throw ParameterError(std::string(parameter), s.str());
}

}  // namespace burden
