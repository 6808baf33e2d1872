// SPDX-License-Identifier: MIT
// burden: compile-time type lists, used to join the per-particle fields that policies declare.
#pragma once
#include <cstddef>
#include <type_traits>

namespace burden {

template <class... T>
struct type_list {};

namespace detail {
template <class T, class List>
struct contains;
template <class T, class... U>
struct contains<T, type_list<U...>> : std::bool_constant<(std::is_same_v<T, U> || ...)> {};

template <class Acc, class... Lists>
struct unique_concat;
template <class Acc>
struct unique_concat<Acc> {
  using type = Acc;
};
template <class... A, class... Rest>
struct unique_concat<type_list<A...>, type_list<>, Rest...> {
  using type = typename unique_concat<type_list<A...>, Rest...>::type;
};
template <class... A, class H, class... T, class... Rest>
struct unique_concat<type_list<A...>, type_list<H, T...>, Rest...> {
  using next = std::conditional_t<contains<H, type_list<A...>>::value, type_list<A...>, type_list<A..., H>>;
  using type = typename unique_concat<next, type_list<T...>, Rest...>::type;
};
}  // namespace detail

/// True if T is one of the list's types.
template <class T, class List>
inline constexpr bool contains_v = detail::contains<T, List>::value;

/// The union of several type lists, first appearance order kept, duplicates dropped.
template <class... Lists>
using join_t = typename detail::unique_concat<type_list<>, Lists...>::type;

namespace detail {
template <class T, class List>
struct index_of;
template <class T, class... U>
struct index_of<T, type_list<T, U...>> : std::integral_constant<std::size_t, 0> {};
template <class T, class H, class... U>
struct index_of<T, type_list<H, U...>>
    : std::integral_constant<std::size_t, 1 + index_of<T, type_list<U...>>::value> {};
}  // namespace detail

/// Position of T in the list (T must be in it).
template <class T, class List>
inline constexpr std::size_t index_of_v = detail::index_of<T, List>::value;

/// A policy's declared per-particle fields (P::fields), or none.
template <class P>
struct fields_of {
  using type = type_list<>;
};
template <class P>
  requires requires { typename P::fields; }
struct fields_of<P> {
  using type = typename P::fields;
};
template <class P>
using fields_of_t = typename fields_of<P>::type;

}  // namespace burden
