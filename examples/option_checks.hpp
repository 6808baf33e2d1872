// SPDX-License-Identifier: MIT
// option_checks.hpp: how the example drivers check their numeric options. Every numeric option
// carries a CLI11 check (allowed() below) whose range --help states and whose refusal names the
// option ("--rate: -5 kg/s is out of range; allowed: > 0 kg/s"). Options that default from a
// preset are std::optional: a value the user gives is used or refused, never read as "use the
// preset". Ranges that depend on other options can only be checked once the preset has filled
// in the rest (slot_checks.hpp: the slot's): they refuse by the name of an option the user gave
// (Setting, refuse), with the range that option may take while the others stay as they are.
// --check-options (each driver) parses, checks and prints the resolved settings without running
// (print_settings).
#pragma once
#include <CLI/CLI.hpp>

#include <burden/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace examples {

/// A number as the messages and --check-options print it (up to 10 significant digits: a value
/// the user typed as 0.601 reads back as 0.601).
inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

/// "> 0 kg/s", ">= 0 s", "in [0, 1]", "in (0, 100000] K": a range as --help and refusals state it
/// (`whole`: its ends as whole numbers, "in [1, 2147483647]").
inline std::string describe(const burden::Range& r, const std::string& unit = {}, bool whole = false) {
  const auto n = [whole](double v) {
    if (!whole) return num(v);
    char b[32];
    std::snprintf(b, sizeof b, "%.0f", v);
    return std::string(b);
  };
  const std::string u = unit.empty() ? "" : " " + unit;
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo && !hi) return (r.lo_open ? "> " : ">= ") + n(r.lo) + u;
  if (!lo && hi) return (r.hi_open ? "< " : "<= ") + n(r.hi) + u;
  if (!lo && !hi) return "finite" + u;
  return std::string("in ") + (r.lo_open ? "(" : "[") + n(r.lo) + ", " + n(r.hi) + (r.hi_open ? ")" : "]") + u;
}

/// A CLI11 check: the value is a number in `r` (NaN and inf never are), and for an integer T a
/// whole number that T holds. Its description (--help: "FLOAT:> 0 kg/s") is the range.
template <class T = double>
CLI::Validator allowed(burden::Range r, const std::string& unit = {}) {
  constexpr bool whole = std::is_integral_v<T>;
  const std::string what = (whole ? std::string("whole number ") : std::string()) + describe(r, unit, whole);
  return CLI::Validator(
      [r, unit, what](std::string& s) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(s, v)) return "'" + s + "' is not a number; allowed: " + what;
        if (!r.contains(v)) return s + (unit.empty() ? "" : " " + unit) + " is out of range; allowed: " + what;
        if constexpr (whole) {
          T t{};
          if (v != std::floor(v) || !CLI::detail::lexical_cast(s, t))
            return s + " is not a whole number; allowed: " + what;
          // the ends again in T: the double may have rounded the value onto them (2^53 + 1)
          if (std::isfinite(r.hi) && (r.hi_open ? t >= static_cast<T>(r.hi) : t > static_cast<T>(r.hi)))
            return s + " is out of range; allowed: " + what;
        }
        return {};
      },
      what);
}
inline CLI::Validator positive(const std::string& unit = {}) { return allowed(burden::Range::positive(), unit); }
inline CLI::Validator non_negative(const std::string& unit = {}) { return allowed(burden::Range::non_negative(), unit); }
/// Whole numbers from `lo` up to what T holds, at most 2^53 (the check reads the value as a
/// double, which holds every whole number up to there): counts, seeds, intervals in steps.
template <class T>
CLI::Validator at_least(double lo) {
  return allowed<T>(burden::Range::closed(lo, std::min(9007199254740992.0, static_cast<double>(std::numeric_limits<T>::max()))));
}

/// One value behind a range that depends on other options: the option that sets it, its value,
/// whether the user gave it, and where it came from otherwise ("the tiny preset's", "0.3 x width").
struct Setting {
  std::string option;
  double value;
  bool given;
  std::string origin;

  /// "--width 0.75 m" (given), or `noun` "width 0.75 m, the tiny preset's".
  std::string str(const std::string& noun, const std::string& unit) const {
    return given ? option + " " + num(value) + " " + unit : noun + " " + num(value) + " " + unit + ", " + origin;
  }
};

/// A refusal naming `s`'s option: "--width 0.01 m <why>; allowed: <range>".
[[noreturn]] inline void refuse(const Setting& s, const std::string& unit, const std::string& why,
                                const std::string& range) {
  throw burden::ParameterError(s.option.substr(2), s.option + " " + num(s.value) + " " + unit + " " + why +
                                                       "; allowed: " + range);
}

/// --check-options: the settings a run would use, one option a line with where each came from
/// (given; default: the option's fixed default; derived: from the preset or the rule --help
/// gives), as "  --width 0.75  (derived)", under `header`. `values`: (option, resolved value).
inline void print_settings(std::ostream& out, const CLI::App& app, const std::string& header,
                           const std::vector<std::pair<std::string, std::string>>& values,
                           const std::set<std::string>& chosen = {}) {
  out << header << "\n";
  for (const auto& [name, value] : values) {
    const CLI::Option* opt = app.get_option_no_throw(name);
    const char* how = opt && opt->count() > 0 ? "given"
                      : chosen.count(name)    ? "chosen by the error budget"
                      : opt && !opt->get_default_str().empty() ? "default"
                                                               : "derived";
    out << "  " << name << " " << value << "  (" << how << ")\n";
  }
}
/// The header of a simulation driver's settings: what --check-options cannot check before a run.
inline std::string checked_before_pour(const std::string& program) {
  return program + ": options checked (the time step's stability and whether the spheres fit the domain are "
                   "checked as the run pours them); the settings:";
}

/// The options given on the command line, by name ("--width").
inline std::set<std::string> named_options(const CLI::App& app) {
  std::set<std::string> out;
  for (const CLI::Option* opt : app.get_options())
    if (opt->count() > 0) out.insert(opt->get_name());
  return out;
}

/// A list of numbers as --check-options prints it: "4.518,5".
inline std::string nums(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';  // appended apart: g++ 12 warns (-Wrestrict, falsely) on "," + string
    s += num(x);
  }
  return s;
}

}  // namespace examples
