// SPDX-License-Identifier: MIT
// Must NOT compile: a DEM-only solver has no temperature field to read (static_assert in
// Particles::get). temperature_control.cpp compiles this same file with a model that declares it.
#include <burden/burden.hpp>

#ifdef BURDEN_CONTROL
struct Model {
  using contact = burden::contact::ThesisLaw;
  using extra_fields = burden::type_list<burden::field::Temperature>;
};
#else
struct Model {
  using contact = burden::contact::ThesisLaw;
};
#endif

int main() {
  burden::MaterialTable mt;
  mt.add(burden::Material{});
  burden::Solver<Model> solver(mt, burden::Walls{}, burden::Settings{});
  solver.add_particle({{0.5, 0.5, 0.5}});
  auto& t = solver.particles().get<burden::field::Temperature>();
  return t.size() == 1 ? 0 : 1;
}
