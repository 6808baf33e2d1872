// SPDX-License-Identifier: MIT
// burden: composing a contact law from its four slots, in a fixed order: normal first (the others
// need the normal force), then tangential, rolling and cohesion. Each slot defaults to "none",
// which compiles to nothing; the composed history is the join of the slots' histories.
#pragma once
#include <concepts>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "cohesion.hpp"
#include "geometry.hpp"
#include "normal.hpp"
#include "rolling.hpp"
#include "tangential.hpp"

namespace burden::contact {

template <class L>
concept NormalLaw = std::copy_constructible<L> && requires(const L law, const MaterialPair& mp,
                                                           const typename L::Pair& p, const Geometry& g) {
  { L::name } -> std::convertible_to<std::string_view>;
  { law.pair(mp) } -> std::same_as<typename L::Pair>;
  { law(p, g) } -> std::same_as<NormalForce>;
  { law.contact_time(p, 1.0, 1.0, 1.0) } -> std::convertible_to<double>;
  { law.max_stable_dt(p, 1.0, 1.0, 1.0) } -> std::convertible_to<double>;
};

/// Tangential and rolling laws share a shape: they read the normal force and own a history.
template <class L>
concept TangentialLaw = std::copy_constructible<L> &&
    requires(const L law, const MaterialPair& mp, const typename L::Pair& p, const Geometry& g,
             const NormalForce& nf, typename L::History& h) {
  { L::name } -> std::convertible_to<std::string_view>;
  { law.pair(mp) } -> std::same_as<typename L::Pair>;
  { law(p, g, nf, h) } -> std::same_as<Vec3>;
  { std::as_const(h).flipped() } -> std::same_as<typename L::History>;  // the pair seen from j
};
template <class L>
concept RollingLaw = TangentialLaw<L>;

/// A cohesion law returns an attractive normal force magnitude. It either keeps no memory,
///   double operator()(const Pair&, const Geometry&, const NormalForce&) const,
/// or owns a per-contact `History` (a sintered neck, a liquid bridge...) that it updates in place,
///   double operator()(const Pair&, const Geometry&, const NormalForce&, History&) const,
/// with the same rules as the tangential histories: trivially copyable, all-zero bytes meaning
/// "fresh contact" (the neighbour list drops zero histories and the solver zeroes a history
/// when its contact opens), and `flipped()` giving the pair as seen from the other particle.
template <class L>
concept CohesionWithHistory = requires { typename L::History; };

template <class L>
concept CohesionLaw = std::copy_constructible<L> &&
    requires(const L law, const MaterialPair& mp) {
      { L::name } -> std::convertible_to<std::string_view>;
      { law.pair(mp) } -> std::same_as<typename L::Pair>;
    } &&
    ((!CohesionWithHistory<L> &&
      requires(const L law, const typename L::Pair& p, const Geometry& g, const NormalForce& nf) {
        { law(p, g, nf) } -> std::convertible_to<double>;
      }) ||
     (CohesionWithHistory<L> && std::is_trivially_copyable_v<typename L::History> &&
      requires(const L law, const typename L::Pair& p, const Geometry& g, const NormalForce& nf,
               typename L::History& h) {
        { law(p, g, nf, h) } -> std::convertible_to<double>;
        { std::as_const(h).flipped() } -> std::same_as<typename L::History>;
      }));

namespace detail {
/// The cohesion history a composed law stores: the law's History, or void when it has none or an
/// empty one (then JoinedHistory has no cohesion member at all, and the law's layout is what it
/// was before cohesion could remember anything).
template <class C, class R>
struct stored_cohesion_history { using type = void; };
template <class C, class R>
  requires CohesionWithHistory<C> && (!std::is_empty_v<typename C::History>) && requires { typename history_of_t<C, R>; }
struct stored_cohesion_history<C, R> { using type = history_of_t<C, R>; };
}  // namespace detail
template <class C, class R = double>
using stored_cohesion_history_t = typename detail::stored_cohesion_history<C, R>::type;

/// The per-contact history of a composed law: the tangential and rolling slots' histories side by
/// side, and the cohesion slot's where it has one (C not void). Empty slots take no room
/// ([[no_unique_address]]); a law with no history at all stores nothing per contact
/// (Law::has_history is false and the pair list keeps no history array). The cohesion member is
/// left out, not merely empty, when the cohesion law keeps no history: two [[no_unique_address]]
/// members of one empty type (NoHistory) must have distinct addresses, which would pad the
/// history of a law with a tangential history (24 bytes) to 32.
template <class T, class R, class C = void>
struct JoinedHistory {
  [[no_unique_address]] T tangential{};
  [[no_unique_address]] R rolling{};
  C cohesion{};
  constexpr JoinedHistory flipped() const noexcept {
    return {tangential.flipped(), rolling.flipped(), cohesion.flipped()};
  }
};
template <class T, class R>
struct JoinedHistory<T, R, void> {
  [[no_unique_address]] T tangential{};
  [[no_unique_address]] R rolling{};
  constexpr JoinedHistory flipped() const noexcept { return {tangential.flipped(), rolling.flipped()}; }
};

/// A composed contact law. Value type: holds the laws' own parameters (a linear stiffness, a
/// tangential damping...). Material-dependent parameters are mixed once per material pair by
/// pair() and looked up per contact.
template <NormalLaw N, TangentialLaw T = NoTangential, RollingLaw R = NoRolling, CohesionLaw C = NoCohesion>
struct Law {
  using normal_type = N;
  using tangential_type = T;
  using rolling_type = R;
  using cohesion_type = C;
  using History = JoinedHistory<typename T::History, typename R::History, stored_cohesion_history_t<C>>;
  /// The history for number type L (core/lanes.hpp); History is HistoryOf<double>.
  template <class L>
  using HistoryOf = JoinedHistory<history_of_t<T, L>, history_of_t<R, L>, stored_cohesion_history_t<C, L>>;
  /// Whether the cohesion slot keeps a (non-empty) history of its own.
  static constexpr bool has_cohesion_history = !std::is_void_v<stored_cohesion_history_t<C>>;
  static constexpr bool has_history = has_cohesion_history ||
      !(std::is_empty_v<typename T::History> && std::is_empty_v<typename R::History>);

  [[no_unique_address]] N normal{};
  [[no_unique_address]] T tangential{};
  [[no_unique_address]] R rolling{};
  [[no_unique_address]] C cohesion{};

  struct Pair {
    typename N::Pair n;
    [[no_unique_address]] typename T::Pair t;
    [[no_unique_address]] typename R::Pair r;
    [[no_unique_address]] typename C::Pair c;
  };

  Pair pair(const MaterialPair& m) const { return {normal.pair(m), tangential.pair(m), rolling.pair(m), cohesion.pair(m)}; }

  /// Whether every slot runs on number type L: with L a lane type, the solver evaluates a vector
  /// of contacts at once; a slot written for double only keeps the whole law one contact at a time.
  template <class L>
  static constexpr bool runs_on = requires(const N& n, const T& t, const R& r, const C& c, const Pair& p,
                                           const BasicGeometry<L>& g, const BasicNormalForce<L>& nf,
                                           history_of_t<T, L>& ht, history_of_t<R, L>& hr) {
    { n(p.n, g) } -> std::same_as<BasicNormalForce<L>>;
    { t(p.t, g, nf, ht) } -> std::same_as<BasicVec3<L>>;
    { r(p.r, g, nf, hr) } -> std::same_as<BasicVec3<L>>;
  } && (!CohesionWithHistory<C> ? requires(const C& c, const Pair& p, const BasicGeometry<L>& g,
                                           const BasicNormalForce<L>& nf) {
    { c(p.c, g, nf) } -> std::same_as<L>;
  } : requires(const C& c, const Pair& p, const BasicGeometry<L>& g, const BasicNormalForce<L>& nf,
               history_of_t<C, L>& hc) {
    { c(p.c, g, nf, hc) } -> std::same_as<L>;
  });

  /// Force and torques on i for one contact (L = double), or for one contact per lane (L a lane
  /// type, where runs_on<L>); h is updated in place.
  template <class L>
    requires(std::is_same_v<L, double> || runs_on<L>)
  BURDEN_INLINE BasicResult<L> operator()(const Pair& p, const BasicGeometry<L>& g, HistoryOf<L>& h) const noexcept {
    const BasicNormalForce<L> nf = normal(p.n, g);
    const L fn = nf.total - cohesion_force(p.c, g, nf, h);
    const BasicVec3<L> ft = tangential(p.t, g, nf, h.tangential);
    const BasicVec3<L> tr = rolling(p.r, g, nf, h.rolling);
    return {ft - fn * g.n, ft, tr};
  }

  /// The cohesion slot's attraction, N, with its history where it keeps one (updated in place).
  template <class L>
  BURDEN_INLINE L cohesion_force(const typename C::Pair& pc, const BasicGeometry<L>& g, const BasicNormalForce<L>& nf,
                                 HistoryOf<L>& h) const noexcept {
    if constexpr (!CohesionWithHistory<C>) {
      return cohesion(pc, g, nf);
    } else if constexpr (has_cohesion_history) {
      return cohesion(pc, g, nf, h.cohesion);
    } else {
      history_of_t<C, L> none{};  // an empty history: nothing to keep
      return cohesion(pc, g, nf, none);
    }
  }

  /// "hertz_damped+thesis_tangential+constant_rolling+no_cohesion"
  static std::string name() {
    return std::string(N::name) + "+" + std::string(T::name) + "+" + std::string(R::name) + "+" + std::string(C::name);
  }
};

template <class L>
concept ContactLaw = requires { typename L::Pair; typename L::History; L::has_history; } &&
    requires(const L law, const typename L::Pair& p, const Geometry& g, typename L::History& h) {
  { law(p, g, h) } -> std::same_as<Result>;
};

/// Damped Hertz, Mindlin-Deresiewicz partial slip and a constant rolling torque: the thesis's law
/// (Table 3.1), by its physics and by the thesis's name.
using HertzMindlinDeresiewicz = Law<HertzDamped, MindlinDeresiewicz, ConstantRolling, NoCohesion>;
using ThesisLaw = HertzMindlinDeresiewicz;

}  // namespace burden::contact
