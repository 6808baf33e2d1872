// SPDX-License-Identifier: MIT
// burden: the particle store, structure of arrays. SI units: m, m/s, rad/s, N, N m, kg.
// The core fields every DEM scene needs are always there; any other field exists only if some
// chosen policy declares it (a field tag), so a cold scene has no temperature array at all.
#pragma once
#include <cstdint>
#include <numeric>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <vector>

#include "type_list.hpp"
#include "vec3.hpp"

namespace burden {

/// Field tags: what a policy may declare in `using fields = type_list<...>`.
namespace field {
struct Temperature {
  using value_type = double;  ///< K
  static constexpr std::string_view name = "temperature";
};
struct HeatFlow {
  using value_type = double;  ///< W, summed over mechanisms each step
  static constexpr std::string_view name = "heat_flow";
};
struct GasHeat {
  using value_type = double;  ///< W, the heat flow from the gas, held over a coupling interval
  static constexpr std::string_view name = "gas_heat";
};
struct FluidForce {
  using value_type = Vec3;  ///< N, drag + pressure gradient from the gas
  static constexpr std::string_view name = "fluid_force";
};
}  // namespace field

template <class FieldList>
class Particles;

/// Structure-of-arrays particle storage. Index i is a local, transient slot (it changes when
/// particles are sorted, added or removed); `id` is the particle's permanent identity.
template <class... Extra>
class Particles<type_list<Extra...>> {
 public:
  using extra_fields = type_list<Extra...>;
  template <class F>
  static constexpr bool has = contains_v<F, extra_fields>;

  std::vector<Vec3> x;          ///< position, m
  std::vector<Vec3> v;          ///< velocity, m/s
  std::vector<Vec3> w;          ///< angular velocity, rad/s
  std::vector<Vec3> f;          ///< force, N
  std::vector<Vec3> torque;     ///< torque, N m
  std::vector<double> radius;   ///< m
  std::vector<double> inv_mass; ///< 1/kg; 0 for a frozen particle (it never moves)
  std::vector<double> inv_inertia; ///< 1/(kg m^2), 1/I = 2.5/(m R^2); 0 when frozen
  std::vector<double> mass;     ///< kg (also for frozen particles)
  std::vector<std::uint32_t> material;
  std::vector<std::uint64_t> id;

  std::size_t size() const noexcept { return x.size(); }
  bool empty() const noexcept { return x.empty(); }

  /// The array of a policy-declared field. Asking for a field no policy declared is a compile
  /// error: a DEM-only solver has no temperature to read.
  template <class F>
  auto& get() {
    static_assert(has<F>, "this solver's policies declare no such particle field (e.g. temperature "
                          "needs a heat policy)");
    if constexpr (has<F>) return std::get<index_of_v<F, extra_fields>>(extra_);
  }
  template <class F>
  const auto& get() const {
    static_assert(has<F>, "this solver's policies declare no such particle field (e.g. temperature "
                          "needs a heat policy)");
    if constexpr (has<F>) return std::get<index_of_v<F, extra_fields>>(extra_);
  }

  /// Append one particle; extra fields get their value-initialised default.
  std::size_t push_back(const Vec3& pos, const Vec3& vel, const Vec3& omega, double r, double m,
                        bool frozen, std::uint32_t mat, std::uint64_t ident) {
    x.push_back(pos); v.push_back(vel); w.push_back(omega);
    f.push_back({}); torque.push_back({});
    radius.push_back(r); mass.push_back(m); inv_mass.push_back(frozen ? 0.0 : 1.0 / m);
    inv_inertia.push_back(frozen ? 0.0 : 2.5 / (m * r * r));
    material.push_back(mat); id.push_back(ident);
    std::apply([](auto&... a) { (a.emplace_back(), ...); }, extra_);
    return size() - 1;
  }

  /// Remove slot i by moving the last particle into it (O(1); the moved particle changes index).
  void swap_remove(std::size_t i) {
    for_each_array([i](auto& a) { a[i] = a.back(); a.pop_back(); });
  }

  /// Reorder all arrays so that new slot k holds old slot order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    for_each_array([&order](auto& a) {
      std::remove_reference_t<decltype(a)> b(a.size());
      for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
      a.swap(b);
    });
  }

  void reserve(std::size_t n) {
    for_each_array([n](auto& a) { a.reserve(n); });
  }

  /// Visit every array (core and extra) with one generic callable.
  template <class Fn>
  void for_each_array(Fn&& fn) {
    fn(x); fn(v); fn(w); fn(f); fn(torque); fn(radius); fn(inv_mass); fn(inv_inertia); fn(mass); fn(material); fn(id);
    std::apply([&fn](auto&... a) { (fn(a), ...); }, extra_);
  }
  template <class Fn>
  void for_each_array(Fn&& fn) const {
    fn(x); fn(v); fn(w); fn(f); fn(torque); fn(radius); fn(inv_mass); fn(inv_inertia); fn(mass); fn(material); fn(id);
    std::apply([&fn](const auto&... a) { (fn(a), ...); }, extra_);
  }
  /// The declared fields' names and value sizes, "temperature:8,fluid_force:24" (a checkpoint
  /// records them: its particle section must be read into a store with the same arrays).
  static std::string field_names() {
    std::string s;
    [[maybe_unused]] auto add = [&s](std::string_view name, std::size_t bytes) {  // appends only: g++ 12 warns falsely (-Wrestrict) on "," + string
      if (!s.empty()) s += ',';
      s += name;
      s += ':';
      s += std::to_string(bytes);
    };
    (add(Extra::name, sizeof(typename Extra::value_type)), ...);
    return s;
  }

  /// Bytes of particle data per particle (for the memory-bandwidth floor of the benchmarks).
  static constexpr std::size_t bytes_per_particle() {
    return 5 * sizeof(Vec3) + 4 * sizeof(double) + sizeof(std::uint32_t) + sizeof(std::uint64_t) +
           (0 + ... + sizeof(typename Extra::value_type));
  }

 private:
  std::tuple<std::vector<typename Extra::value_type>...> extra_;
};

}  // namespace burden
