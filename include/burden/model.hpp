// SPDX-License-Identifier: MIT
// burden: what a model is. A model is a plain struct naming its policy types:
//
//   struct SlotDem { using contact = contact::ThesisLaw; };
//   struct SlotGas { using contact = contact::ThesisLaw; using drag = drag::DiFelice;
//                    using grid = fluid::Cartesian<2>; using porosity = fluid::DividedVolume; };
//
// Slots a model leaves out default to their null policy, which adds no field and no loop. The
// particle fields are the union of what the chosen policies declare. A model may add per-step
// physics of its own as stages (stage/stage.hpp): `using stages = type_list<stage::Conversion>;`.
#pragma once
#include "contact/law.hpp"
#include "core/particles.hpp"
#include "core/type_list.hpp"

namespace burden {

// Null policies are named No<what they leave out>, in the slot's namespace, as the contact
// slots' are (contact::NoTangential, NoRolling, NoCohesion).
namespace heat {
/// No heat transfer: no temperature field, no thermal loop.
struct NoHeat {};
using None [[deprecated("heat::None is heat::NoHeat")]] = NoHeat;
}  // namespace heat
namespace drag {
/// No gas-particle drag: no fluid force field, no coupling loop.
struct NoDrag {};
using None [[deprecated("drag::None is drag::NoDrag")]] = NoDrag;
}  // namespace drag

namespace detail {
template <class M> struct heat_of { using type = heat::NoHeat; };
template <class M> requires requires { typename M::heat; } struct heat_of<M> { using type = typename M::heat; };
template <class M> struct drag_of { using type = drag::NoDrag; };
template <class M> requires requires { typename M::drag; } struct drag_of<M> { using type = typename M::drag; };
template <class M> struct grid_of { using type = void; };
template <class M> requires requires { typename M::grid; } struct grid_of<M> { using type = typename M::grid; };
template <class M> struct porosity_of { using type = void; };
template <class M> requires requires { typename M::porosity; } struct porosity_of<M> { using type = typename M::porosity; };
template <class M> struct gas_part_of { using type = void; };
template <class M> requires requires { typename M::gas_part; } struct gas_part_of<M> { using type = typename M::gas_part; };
template <class M> struct model_stages_of { using type = type_list<>; };
template <class M> requires requires { typename M::stages; } struct model_stages_of<M> { using type = typename M::stages; };
template <class List> struct fields_of_each;
template <class... S> struct fields_of_each<type_list<S...>> { using type = join_t<fields_of_t<S>...>; };
template <class M> struct extra_of { using type = type_list<>; };
template <class M> requires requires { typename M::extra_fields; } struct extra_of<M> { using type = typename M::extra_fields; };
}  // namespace detail

/// The resolved policies of a model.
template <class M>
struct ModelTraits {
  using contact = typename M::contact;
  static_assert(::burden::contact::ContactLaw<contact>,
                "Model::contact must be a contact law, e.g. contact::Law<contact::HertzDamped>");
  using heat = typename detail::heat_of<M>::type;
  using drag = typename detail::drag_of<M>::type;
  static constexpr bool has_gas = !std::is_same_v<drag, ::burden::drag::NoDrag>;
  /// The gas mesh and the porosity map: only a scene with gas names them.
  using grid = typename detail::grid_of<M>::type;
  using porosity = typename detail::porosity_of<M>::type;
  /// How the gas mesh is shared among ranks (fluid/split.hpp): void (the default) is the whole
  /// mesh on each rank; fluid::RowSplit<Comm> splits it in bands of rows (its coupling then
  /// takes the split as its last constructor argument).
  using gas_part = typename detail::gas_part_of<M>::type;
  static_assert(!has_gas || !std::is_void_v<grid>,
                "a model with a drag law needs a gas mesh: using grid = fluid::Cartesian<2> (or <3>)");
  static_assert(has_gas || std::is_void_v<grid>, "a model with a gas mesh needs a drag law (using drag = ...)");
  using gas_fields = std::conditional_t<has_gas, type_list<field::FluidForce>, type_list<>>;
  /// The model's own stages (stage/stage.hpp), run after the built-in heat and gas stages.
  using stages = typename detail::model_stages_of<M>::type;
  using fields = join_t<fields_of_t<contact>, fields_of_t<heat>, fields_of_t<drag>, gas_fields,
                        typename detail::extra_of<M>::type, typename detail::fields_of_each<stages>::type>;
  using particles = Particles<fields>;
  static constexpr bool has_heat = !std::is_same_v<heat, ::burden::heat::NoHeat>;
};

}  // namespace burden
