// SPDX-License-Identifier: MIT
// burden: a policy's name as text (checkpoint compositions, messages). No units.
#pragma once
#include <concepts>
#include <string>

namespace burden {

/// A policy's `name` (a string_view constant, or a function returning text), "?" for one without.
template <class T>
std::string policy_name() {
  if constexpr (requires { { T::name() } -> std::convertible_to<std::string>; }) return T::name();
  else if constexpr (requires { std::string(T::name); }) return std::string(T::name);
  else return "?";
}

}  // namespace burden
