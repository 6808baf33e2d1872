// SPDX-License-Identifier: MIT
// burden: stages, the per-step physics beside the DEM step (the gas coupling, heat transfer, and
// whatever a model adds). SI units throughout.
//
// The solver's step is the DEM's velocity Verlet step followed by its stages, a compile-time list
// (Solver::stages_type): the built-in ones from the model's slots (stage::Heat with heat
// mechanisms, then stage::Gas with a drag law) and then the model's own (`using stages =
// type_list<...>`). A model that names neither heat nor drag nor stages has an empty list: its
// step compiles no stage at all.
//
// A stage is a value type. What it must have:
//   template <class Host> bool due(const Host&) const;   // whether it runs at the step just counted
//   template <class Host> void run(Host&);               // what it does then
// and what it may have (each optional; without it the stage has no such part):
//   template <class Host> void prepare(Host&);   // at Solver::prepare, after the first forces
//   template <class Host> void loaded(Host&);    // after a prepared checkpoint loaded: derive what
//                                                // prepare derives, without touching the state
//   kept_type keep() const; void restore(const kept_type&);   // its part of the last good state
//   template <class W> void save(W&) const; template <class R> void load(const R&);
//                                                // its checkpoint sections (io/checkpoint.hpp)
//   static std::string composition();            // what a checkpoint's composition must match
//   static constexpr std::string_view name;      // for messages and the composition
//
// The Host (Solver::StageHost) is what a stage may read and touch of the solver: the particles,
// the scene (materials, walls, settings), the contact lists, the clock, the threads, the other
// built-in stages' state it reads (the gas at a point, the heat capacities), and the restore to the
// last good state that a failing stage calls before it throws. A stage runs after the step's
// second half kick, on the step's final state; a stage that writes a force field (the gas's
// FluidForce) has it read by the next steps' kicks.
#pragma once
#include <cstdint>
#include <string>
#include <tuple>
#include <utility>
#include <type_traits>
#include <variant>

#include "../core/type_list.hpp"

namespace burden::stage {

/// The two members every stage has.
template <class S, class Host>
concept Stage = requires(S& s, const S& cs, Host& h, const Host& ch) {
  { cs.due(ch) } -> std::convertible_to<bool>;
  s.run(h);
};

/// Whether every type of a type_list is a stage for Host.
template <class List, class Host>
inline constexpr bool all_stages = false;
template <class... S, class Host>
inline constexpr bool all_stages<type_list<S...>, Host> = (Stage<S, Host> && ...);

/// A stage's part of the last good state: its keep() type, or nothing.
template <class S>
struct kept_of {
  using type = std::monostate;
};
template <class S>
  requires requires(const S& s) { s.keep(); }
struct kept_of<S> {
  using type = std::decay_t<decltype(std::declval<const S&>().keep())>;
};
template <class S>
using kept_t = typename kept_of<S>::type;

/// The optional members, called where a stage has them.
template <class S, class Host>
void prepare(S& s, Host& h) {
  if constexpr (requires { s.prepare(h); }) s.prepare(h);
}
template <class S, class Host>
void loaded(S& s, Host& h) {
  if constexpr (requires { s.loaded(h); }) s.loaded(h);
}
template <class S>
kept_t<S> keep(const S& s) {
  if constexpr (requires { s.keep(); }) return s.keep();
  else return {};
}
template <class S>
void restore(S& s, const kept_t<S>& k) {
  if constexpr (requires { s.restore(k); }) s.restore(k);
}
template <class S, class W>
void save(const S& s, W& w) {
  if constexpr (requires { s.save(w); }) s.save(w);
}
template <class S, class R>
void load(S& s, const R& r) {
  if constexpr (requires { s.load(r); }) s.load(r);
}
template <class S>
std::string composition() {
  if constexpr (requires { { S::composition() } -> std::convertible_to<std::string>; }) return S::composition();
  else if constexpr (requires { std::string(S::name); }) return "; stage " + std::string(S::name);
  else return "";
}

/// Tuples of a list's stages and of their kept parts.
template <class List>
struct tuple_of;
template <class... S>
struct tuple_of<type_list<S...>> {
  using stages = std::tuple<S...>;
  using kept = std::tuple<kept_t<S>...>;
};

/// fn(stage) for each stage of a tuple, in list order.
template <class Tuple, class Fn>
void for_each(Tuple& t, Fn&& fn) {
  std::apply([&](auto&... s) { (fn(s), ...); }, t);
}
/// fn(stage, its kept part) for each stage, in list order.
template <class Tuple, class Kept, class Fn>
void for_each_kept(Tuple& t, Kept& k, Fn&& fn) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (fn(std::get<I>(t), std::get<I>(k)), ...);
  }(std::make_index_sequence<std::tuple_size_v<std::remove_const_t<Tuple>>>{});
}

/// fn.template operator()<S>() for each type S of a type_list, in order.
template <class List, class Fn>
void for_each_type(Fn&& fn) {
  [&]<class... S>(type_list<S...>*) { (fn.template operator()<S>(), ...); }(static_cast<List*>(nullptr));
}

}  // namespace burden::stage
