// SPDX-License-Identifier: MIT
// The README's minimal example: a sphere dropped on a floor bounces and comes to rest.
#include <burden/burden.hpp>

#include <cmath>
#include <cstdio>
#ifdef BURDEN_CONSUMER_REPORT  // the burden::report component: the bounces as a PNG plot
#include <burden/report/plot.hpp>

#include <filesystem>
#include <vector>
#endif

struct Model {
  using contact = burden::contact::ThesisLaw;  // damped Hertz + thesis tangential + rolling
};

int main() {
  using namespace burden;
  MaterialTable materials;
  materials.add(Material{.name = "ore", .density = 2500, .youngs_modulus = 1e7, .poisson_ratio = 0.3,
                         .friction = 0.3, .rolling_friction = 1e-3, .restitution = 0.8});
  Walls walls;
  walls.add(PlaneWall{.point = {0, 0, 0}, .normal = {0, 1, 0}, .material = 0});
  Settings settings;
  settings.box = Box{{0, 0, 0}, {1, 1, 1}, {true, false, true}};  // periodic in x and z
  settings.dt = 5e-5;
  Solver<Model> solver(materials, walls, settings);
  solver.add_particle({.x = {0.5, 0.5, 0.5}, .radius = 0.03, .material = 0});
#ifdef BURDEN_CONSUMER_REPORT
  std::vector<double> t, h;
  for (int k = 0; k < 500; ++k) {
    solver.run(200);
    t.push_back(solver.time());
    h.push_back(solver.particles().x[0].y);
  }
  const auto png = std::filesystem::temp_directory_path() / "burden_consumer_bounces.png";
  io::LinePlot().title("bounces").x_label("t, s").y_label("y, m").add("sphere", t, h).write(png.string());
  if (!std::filesystem::exists(png) || std::filesystem::file_size(png) < 100) return 2;
  std::printf("wrote %s\n", png.string().c_str());
#else
  solver.run(100000);  // 5 s: the bounces (e = 0.8) die out after about 2.8 s
#endif
  const double y = solver.particles().x[0].y;
  std::printf("sphere at rest at y = %.5f m, speed %.2e m/s\n", y, norm(solver.particles().v[0]));
  // at rest the Hertz overlap carries the weight: 4/3 E* sqrt(R) d^1.5 = m g, d = 0.17 mm
  return (std::abs(y - 0.03) < 5e-4 && norm(solver.particles().v[0]) < 1e-3) ? 0 : 1;
}
