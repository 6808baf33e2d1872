// SPDX-License-Identifier: MIT
// LAMMPS's granular chute benchmark, run in burden: the same 32,000 particles (31,088 flowing on
// 912 frozen ones), gravity tilted 26 degrees, periodic in x and y, dt 1e-4, skin 0.1, 5,000 steps,
// in LAMMPS's reduced units. Prints ns per particle-step per contact law, to be compared with
// LAMMPS run right before or after on the same machine (docs/performance.md says how).
//
//   bench_chute [data.chute] [steps] [law...]   laws: lammps-hertz thesis hertz-mindlin-rolling
// BURDEN_BENCH_COMPACT_BELOW sets Settings::compact_below (0: pairs in place, 2: always compacted).
#include <burden/burden.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef BURDEN_CHUTE_DATA
#define BURDEN_CHUTE_DATA "../shared/anchors/lammps-chute/data.chute"
#endif

namespace {

using namespace burden;

struct Atom {
  int type;
  double d, rho;
  Vec3 x, v, w;
};

std::vector<Atom> read_chute(const std::string& path, Box& box) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (pass the path of data.chute)");
  std::string line;
  std::map<long, Atom> atoms;
  enum { none, atoms_sec, vel_sec } sec = none;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    double a, b;
    std::string w1, w2;
    if (line.find("xlo xhi") != std::string::npos) { s >> a >> b; box.lo.x = a; box.hi.x = b; continue; }
    if (line.find("ylo yhi") != std::string::npos) { s >> a >> b; box.lo.y = a; box.hi.y = b; continue; }
    if (line.find("zlo zhi") != std::string::npos) { s >> a >> b; box.lo.z = a; box.hi.z = b; continue; }
    if (line.rfind("Atoms", 0) == 0) { sec = atoms_sec; continue; }
    if (line.rfind("Velocities", 0) == 0) { sec = vel_sec; continue; }
    long id;
    if (!(s >> id)) continue;
    if (sec == atoms_sec) {
      Atom t{};
      s >> t.type >> t.d >> t.rho >> t.x.x >> t.x.y >> t.x.z;
      atoms[id] = t;
    } else if (sec == vel_sec) {
      Atom& t = atoms[id];
      s >> t.v.x >> t.v.y >> t.v.z >> t.w.x >> t.w.y >> t.w.z;
    }
  }
  std::vector<Atom> out;
  for (auto& [id, t] : atoms) out.push_back(t);
  return out;
}

template <class Model>
void race(const char* label, const std::vector<Atom>& atoms, Box box, typename Model::contact law, int steps) {
  MaterialTable mats;
  Material m;
  m.density = 1.0;                          // lj units: mass pi/6 for d = 1
  m.youngs_modulus = 0.75 * 2e5 * 2 * (1 - 0.09);  // E* = 3/4 k_n: the same Hertz stiffness as LAMMPS
  m.poisson_ratio = 0.3;
  m.friction = 0.5;
  m.restitution = 0.5;
  m.rolling_friction = 0.1 * 0.25;          // LAMMPS pair granular rolling sds mu_roll 0.1 x R*
  mats.add(m);
  Settings s;
  s.box = box;
  s.gravity = {std::sin(26.0 * M_PI / 180.0), 0.0, -std::cos(26.0 * M_PI / 180.0)};
  s.dt = 1e-4;
  s.skin = 0.1;
  s.threads = 1;
  s.max_initial_overlap = 1.0;  // a snapshot of a flowing chute
  s.check_time_step = false;    // lj units, LAMMPS's own dt
  s.keep_state_every = 0;
  // LAMMPS's kinematics: its dashpots read the half-step velocity and its torque arm is R - d/2
  // (docs/model.md); burden's second-order damping would be other physics in the race
  s.legacy_contact_kinematics = true;
  if (const char* c = std::getenv("BURDEN_BENCH_COMPACT_BELOW")) s.compact_below = std::atof(c);  // 0 never, 2 always
  Solver<Model> solver(mats, Walls{}, s, law);
  for (const Atom& a : atoms) solver.add_particle({a.x, 0.5 * a.d, 0, a.type == 2 ? Vec3{} : a.v, a.type == 2 ? Vec3{} : a.w, a.type == 2});
  solver.prepare();
  const auto t0 = std::chrono::steady_clock::now();
  solver.run(static_cast<std::uint64_t>(steps));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double n = static_cast<double>(solver.size());
  std::printf("%-24s %8.1f ns/particle-step  (%.2f s, %lu list builds, %.2f pairs/particle, %.2f contacts/particle, KE %.6g, rot KE %.6g)\n",
              label, wall * 1e9 / (n * steps), wall, static_cast<unsigned long>(solver.neighbors().builds()),
              static_cast<double>(solver.neighbors().pair_count()) / n,
              static_cast<double>(solver.contact_stats().contacts) / n,
              [&] { double e = 0; for (std::size_t i = 0; i < solver.size(); ++i) e += 0.5 * solver.particles().mass[i] * norm2(solver.particles().v[i]); return e; }(),
              [&] { double e = 0; for (std::size_t i = 0; i < solver.size(); ++i) e += 0.2 * solver.particles().mass[i] * 0.25 * norm2(solver.particles().w[i]); return e; }());
}

struct LammpsHertz {
  using contact = contact::Law<contact::HertzScaledSpring, contact::LinearHistoryTangential>;
};
struct Thesis {
  using contact = contact::ThesisLaw;
};
struct HertzMindlinRolling {
  using contact = contact::Law<contact::HertzDamped, contact::MindlinTangential, contact::ConstantRolling>;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : BURDEN_CHUTE_DATA;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 5000;
  std::vector<std::string> laws;
  for (int k = 3; k < argc; ++k) laws.push_back(argv[k]);
  if (laws.empty()) laws = {"lammps-hertz", "thesis", "hertz-mindlin-rolling"};
  Box box;
  const auto atoms = read_chute(path, box);
  box.periodic = {true, true, false};
  double zmax = box.hi.z;
  for (const auto& a : atoms) zmax = std::max(zmax, a.x.z);
  box.hi.z = zmax + 10.0;  // LAMMPS shrink-wraps the open top; a bounded box with room does the same
  std::printf("chute: %zu particles, box %.0f x %.0f x %.1f, %d steps, one thread\n", atoms.size(), box.length(0),
              box.length(1), box.length(2), steps);
  for (const auto& l : laws) {
    if (l == "lammps-hertz") race<LammpsHertz>("lammps-hertz (gran/hertz/history)", atoms, box, {}, steps);
    else if (l == "thesis") race<Thesis>("thesis law", atoms, box, {}, steps);
    else if (l == "hertz-mindlin-rolling") race<HertzMindlinRolling>("hertz+mindlin+rolling", atoms, box, {}, steps);
    else { std::cerr << "unknown law " << l << "\n"; return 2; }
  }
}
