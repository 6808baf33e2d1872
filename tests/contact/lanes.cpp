// SPDX-License-Identifier: MIT
// The vector path of the contact laws (core/lanes.hpp) against the scalar one: every law of
// contact/ evaluated on thousands of random contact states, one contact at a time (double) and
// one contact per lane (lanes::Lane), must give the same force, torque and history to round-off,
// in every state the laws distinguish (sticking, sliding at the Coulomb cap, rolling at its cap,
// the rolling brake stopping a spin, cohesion on, a sintered neck growing and capped). Then the
// solver's two passes: the lane path against the one-pair-at-a-time path on a dense cluster, and
// the forces bit for bit the same on one thread and on two.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/contact/batch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "impact.hpp"

using namespace burden;
using lanes::Lane;

namespace {

constexpr std::size_t W = lanes::width<Lane>;

/// A random contact of two spheres (R 20-40 mm, 1.5-4 kg), in any state its law can be in.
contact::Geometry random_geometry(Random& rng) {
  contact::Geometry g;
  const double ri = rng.uniform(0.02, 0.04), rj = rng.uniform(0.02, 0.04);
  const double mi = rng.uniform(1.5, 4.0), mj = rng.uniform(1.5, 4.0);
  g.overlap = std::pow(10.0, rng.uniform(-6.5, -3.0));
  Vec3 n{rng.normal(), rng.normal(), rng.normal()};
  g.n = (1.0 / norm(n)) * n;
  g.r_eff = ri * rj / (ri + rj);
  g.m_eff = mi * mj / (mi + mj);
  g.inv_inertia = 2.5 / (mi * ri * ri) + 2.5 / (mj * rj * rj);
  const double speed = std::pow(10.0, rng.uniform(-4.0, 0.5));
  g.v_rel = speed * Vec3{rng.normal(), rng.normal(), rng.normal()};
  if (rng.uniform(0.0, 1.0) < 0.1) g.v_rel = Vec3{};  // at rest
  g.v_n = dot(g.v_rel, g.n);
  g.v_t = g.v_rel - g.v_n * g.n;
  const double spin = std::pow(10.0, rng.uniform(-5.0, 1.5));
  g.w_rel = spin * Vec3{rng.normal(), rng.normal(), rng.normal()};
  if (rng.uniform(0.0, 1.0) < 0.1) g.w_rel = Vec3{};  // no relative spin
  g.dt = 7.5e-5;
  g.temperature = rng.uniform(1100.0, 1400.0);  // either side of the bond's 1223 K
  return g;
}

/// A random vector in the plane normal to n, of length about `size` (zero now and then).
Vec3 in_plane(Random& rng, const Vec3& n, double size) {
  if (rng.uniform(0.0, 1.0) < 0.1) return {};
  Vec3 a{rng.normal(), rng.normal(), rng.normal()};
  a -= dot(a, n) * n;
  // a slightly tilted history: the contact plane turned since it was stored
  a += rng.uniform(-1e-4, 1e-4) * norm(a) * n;
  return (size / norm(a)) * a;
}

template <class H>
void fill_history(H& h, Random& rng, const contact::Geometry& g, const MaterialPair& m) {
  if constexpr (requires { h.tangential.disp; }) {
    const double s_max = m.friction * g.overlap * 1.5;
    h.tangential.disp = in_plane(rng, g.n, s_max * std::pow(10.0, rng.uniform(-2.0, 0.5)));
  }
  if constexpr (requires { h.rolling.torque; }) {
    const double cap = m.rolling * 1e7 * std::sqrt(g.r_eff) * std::pow(g.overlap, 1.5);
    h.rolling.torque = in_plane(rng, g.n, cap * std::pow(10.0, rng.uniform(-2.0, 0.5)));
  }
  if constexpr (requires { h.cohesion.neck; }) h.cohesion.neck = rng.uniform(0.0, 1.0) < 0.3 ? 0.0 : rng.uniform(0.0, 0.03) * g.r_eff;
}

/// Packs lanes l = 0..W-1 of a (scalar) field into one lane vector.
template <class F>
Lane pack(F&& f) {
  return lanes::generate<Lane>([&](std::size_t l) { return f(l); });
}
BasicVec3<Lane> pack3(const std::vector<contact::Geometry>& g, std::size_t k0, Vec3 contact::Geometry::*v) {
  return {pack([&](std::size_t l) { return (g[k0 + l].*v).x; }), pack([&](std::size_t l) { return (g[k0 + l].*v).y; }),
          pack([&](std::size_t l) { return (g[k0 + l].*v).z; })};
}
contact::BasicGeometry<Lane> pack_geometry(const std::vector<contact::Geometry>& g, std::size_t k0) {
  contact::BasicGeometry<Lane> o;
  auto s = [&](double contact::Geometry::*f) { return pack([&](std::size_t l) { return g[k0 + l].*f; }); };
  o.overlap = s(&contact::Geometry::overlap);
  o.n = pack3(g, k0, &contact::Geometry::n);
  o.r_eff = s(&contact::Geometry::r_eff);
  o.m_eff = s(&contact::Geometry::m_eff);
  o.inv_inertia = s(&contact::Geometry::inv_inertia);
  o.v_rel = pack3(g, k0, &contact::Geometry::v_rel);
  o.v_n = s(&contact::Geometry::v_n);
  o.v_t = pack3(g, k0, &contact::Geometry::v_t);
  o.w_rel = pack3(g, k0, &contact::Geometry::w_rel);
  o.dt = s(&contact::Geometry::dt);
  o.temperature = s(&contact::Geometry::temperature);
  return o;
}

struct Worst {
  double force = 0, torque = 0, history = 0;
};
/// |a - b| relative to scale (a physical size of the quantity in this contact).
double rel(const Vec3& a, const Vec3& b, double scale) { return norm(a - b) / scale; }

/// Evaluates law on n random states both ways; returns the worst relative differences. `state`
/// classifies each contact from its scalar result (the caller counts the classes).
template <class Law, class Classify>
Worst compare(const Law& law, const MaterialPair& m, std::size_t n, std::uint64_t seed, Classify&& state) {
  using H = typename Law::History;
  using HL = typename Law::template HistoryOf<Lane>;
  static_assert(Law::template runs_on<Lane>, "every law of contact/ runs on lanes");
  Random rng(seed);
  const auto pair = law.pair(m);
  std::vector<contact::Geometry> g(n);
  std::vector<H> h0(n), h1(n), hv(n);
  std::vector<contact::Result> r1(n);
  for (std::size_t k = 0; k < n; ++k) {
    g[k] = random_geometry(rng);
    fill_history(h0[k], rng, g[k], m);
    h1[k] = h0[k];
    r1[k] = law(pair, g[k], h1[k]);
    state(pair, g[k], h0[k], h1[k], r1[k]);
  }
  Worst w;
  for (std::size_t k0 = 0; k0 + W <= n; k0 += W) {
    const auto gl = pack_geometry(g, k0);
    HL hl;
    contact::load_lanes<Lane>(&h0[k0], W, hl);
    const contact::BasicResult<Lane> rl = law(pair, gl, hl);
    contact::store_lanes<Lane>(hl, Lane(1.0) > 0.0, W, &hv[k0]);
    for (std::size_t l = 0; l < W; ++l) {
      const std::size_t k = k0 + l;
      const contact::NormalForce nf = law.normal(pair.n, g[k]);
      const double f_scale = std::max(nf.elastic + std::abs(nf.total), 1e-300);
      auto lane3 = [l](const BasicVec3<Lane>& v) { return Vec3{lanes::lane(v.x, l), lanes::lane(v.y, l), lanes::lane(v.z, l)}; };
      w.force = std::max({w.force, rel(lane3(rl.force), r1[k].force, f_scale),
                          rel(lane3(rl.tangential), r1[k].tangential, f_scale)});
      w.torque = std::max(w.torque, rel(lane3(rl.torque), r1[k].torque, f_scale * g[k].r_eff));
      const double* a = reinterpret_cast<const double*>(&hv[k]);
      const double* b = reinterpret_cast<const double*>(&h1[k]);
      for (std::size_t c = 0; c < sizeof(H) / sizeof(double); ++c)
        w.history = std::max(w.history, std::abs(a[c] - b[c]) / std::max({std::abs(b[c]), 1e-30}));
    }
  }
  return w;
}

MaterialPair ore_pair(double cohesion = 0.0) {
  MaterialPair m;
  m.E_star = 1e7 / (2 * (1 - 0.25 * 0.25));
  m.G_star = 1e7 / (4 * (2 - 0.25) * (1 + 0.25));
  m.poisson = 0.25;
  m.friction = 0.5;
  m.rolling = 2e-3;
  m.restitution = 0.5;
  m.cohesion = cohesion;
  return m;
}

struct Counts {
  std::size_t stick = 0, slide = 0, roll_cap = 0, roll_elastic = 0, bonded = 0;
};

/// Sorts a contact by what its scalar evaluation did.
template <class Law>
auto classifier(const Law& law, Counts& c) {
  return [&law, &c](const auto& pair, const contact::Geometry& g, const auto& before, const auto& after,
                    const contact::Result& r) {
    const contact::NormalForce nf = law.normal(pair.n, g);
    if constexpr (!std::is_same_v<typename Law::tangential_type, contact::NoTangential>) {
      const double ft = norm(r.tangential);
      const double cap = std::is_same_v<typename Law::tangential_type, contact::ThesisTangential>
                             ? pair.t.mu * nf.elastic
                             : pair.t.mu * nf.total;
      if (ft > 0 && std::abs(ft - cap) <= 1e-9 * cap) ++c.slide;
      else if (ft > 0 && ft < 0.99 * cap) ++c.stick;
    }
    if constexpr (!std::is_same_v<typename Law::rolling_type, contact::NoRolling>) {
      const double t = norm(r.torque), t_cap = pair.r.mu_r * nf.elastic;
      if (t > 0 && std::abs(t - t_cap) <= 1e-9 * t_cap) ++c.roll_cap;
      else if (t > 0) ++c.roll_elastic;  // below the cap: the spring, or the brake stopping a spin
    }
    if constexpr (requires { after.cohesion.neck; })
      if (after.cohesion.neck > before.cohesion.neck) ++c.bonded;
    (void)before;
  };
}

template <class Law>
void check_law(const Law& law, const MaterialPair& m, bool friction, bool rolling, bool bond) {
  Counts c;
  const Worst w = compare(law, m, 4096, 42, classifier(law, c));
  INFO(Law::name() << ": worst force " << w.force << ", torque " << w.torque << ", history " << w.history
                   << "; stick " << c.stick << ", slide " << c.slide << ", rolling at cap " << c.roll_cap
                   << ", below cap " << c.roll_elastic << ", necks grown " << c.bonded);
  // FMA contraction may differ between the two instantiations: a few ulps, amplified by the
  // cancellations of the cap tests (1 - s/s_max), never more than 1e-11 of the contact's force
  CHECK(w.force < 1e-11);
  CHECK(w.torque < 1e-11);
  CHECK(w.history < 1e-11);
  if (friction) {
    CHECK(c.stick > 200);
    CHECK(c.slide > 200);
  }
  if (rolling) {
    CHECK(c.roll_cap > 200);
    CHECK(c.roll_elastic > 200);
  }
  if (bond) CHECK(c.bonded > 200);
}

}  // namespace

TEST_CASE("every contact law gives the same results on lanes as one contact at a time", "[contact][lanes]") {
  INFO(W << " lanes");
  SECTION("the thesis's law: Hertz, the thesis's tangential law, constant rolling torque") {
    check_law(contact::ThesisLaw{}, ore_pair(), true, true, false);
  }
  SECTION("Hertz + Mindlin + the rolling spring + simplified JKR cohesion") {
    check_law(contact::Law<contact::HertzDamped, contact::MindlinTangential, contact::EpsdRolling, contact::SimplifiedJKR>{},
              ore_pair(2e4), true, true, false);
  }
  SECTION("linear spring-dashpot + linear-history tangential + constant rolling + a sintering bond") {
    contact::Law<contact::LinearSpringDashpot, contact::LinearHistoryTangential, contact::ConstantRolling,
                 contact::TemperatureBond>
        law;
    law.normal.stiffness = 2e5;
    law.tangential.stiffness = 2e5;
    law.tangential.hertz_scaled = false;
    law.cohesion.rate_prefactor = 1e-5;
    check_law(law, ore_pair(), true, true, true);
  }
  SECTION("LAMMPS's hertz/history law, frictionless Hertz") {
    check_law(contact::Law<contact::HertzScaledSpring, contact::LinearHistoryTangential>{}, ore_pair(), true, false, false);
    check_law(contact::Law<contact::HertzDamped>{}, ore_pair(), false, false, false);
  }
}

TEST_CASE("a history's lanes round-trip, and lanes of opened contacts come back zero", "[contact][lanes]") {
  using Law = contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::EpsdRolling>;
  using H = Law::History;
  std::vector<H> h(W), back(W);
  for (std::size_t l = 0; l < W; ++l) {
    const double u = static_cast<double>(l);
    h[l].tangential.disp = {1.0 + u, 2.0 + u, 3.0 + u};
    h[l].rolling.torque = {-1.0 - u, -2.0 - u, -3.0 - u};
  }
  Law::HistoryOf<Lane> hl;
  contact::load_lanes<Lane>(h.data(), W, hl);
  const auto keep = lanes::generate<Lane>([](std::size_t l) { return static_cast<double>(l % 2); }) > 0.5;
  contact::store_lanes<Lane>(hl, keep, W, back.data());
  for (std::size_t l = 0; l < W; ++l) {
    const H want = l % 2 ? h[l] : H{};
    CHECK(back[l].tangential.disp == want.tangential.disp);
    CHECK(back[l].rolling.torque == want.rolling.torque);
  }
  // a short batch: lanes past `valid` read as zero and are never written
  std::vector<H> two(W, h[1]);
  contact::load_lanes<Lane>(h.data(), 1, hl);
  contact::store_lanes<Lane>(hl, Lane(1.0) > 0.0, 1, two.data());
  CHECK(two[0].tangential.disp == h[0].tangential.disp);
  for (std::size_t l = 1; l < W; ++l) CHECK(two[l].tangential.disp == h[1].tangential.disp);
}

namespace {

/// A dense, sheared, polydisperse cluster of 14^3 spheres in a periodic box (as the momentum
/// test's), with `materials` materials assigned at random so that batches mix material pairs.
template <class Law>
Solver<burden_test::ModelOf<Law>> cluster(int threads, bool simd, int materials, double compact_below = 0.6,
                                          bool group_materials = true) {
  MaterialTable mt;
  for (int k = 0; k < materials; ++k) {
    Material mat = burden_test::material(1e7 * (1 + k), 2500, 0.5 + 0.1 * k, 0.5);
    mat.rolling_friction = 1e-3;
    mt.add(mat);
  }
  const int n = 14;
  const double R0 = 0.01, spacing = 2 * R0 * 0.98;
  Settings s = burden_test::cluster_settings(n, threads);
  s.simd = simd;
  s.compact_below = compact_below;
  s.group_materials = group_materials;
  Solver<burden_test::ModelOf<Law>> sol(mt, Walls{}, s);
  Random rng(11);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Vec3 x{(i + 0.5) * spacing + rng.uniform(-1e-4, 1e-4), (j + 0.5) * spacing + rng.uniform(-1e-4, 1e-4),
                     (k + 0.5) * spacing + rng.uniform(-1e-4, 1e-4)};
        const auto mat = static_cast<std::uint32_t>(rng.uniform(0.0, materials - 1e-9));
        sol.add_particle({x, R0 * rng.uniform(0.97, 1.03), mat, {0.5 * rng.normal(), 0.5 * rng.normal(), 0.5 * rng.normal()},
                          {50 * rng.normal(), 50 * rng.normal(), 50 * rng.normal()}});
      }
  return sol;
}

template <class S>
double max_rel_diff(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double scale) {
  double w = 0;
  for (std::size_t i = 0; i < a.size(); ++i) w = std::max(w, norm(a[i] - b[i]) / scale);
  return w;
}

}  // namespace

TEST_CASE("the solver's lane path follows the one-pair path to round-off", "[contact][lanes][solver]") {
  using Law = contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::EpsdRolling, contact::SimplifiedJKR>;
  for (const int materials : {1, 3}) {
    auto vec = cluster<Law>(1, true, materials);
    auto one = cluster<Law>(1, false, materials);
    double worst_f = 0;
    std::size_t opened = 0, contacts = 0;
    for (int step = 0; step < 200; ++step) {
      vec.step();
      one.step();
      double f_scale = 0;
      for (const Vec3& f : one.particles().f) f_scale = std::max(f_scale, norm(f));
      worst_f = std::max(worst_f, max_rel_diff<void>(vec.particles().f, one.particles().f, f_scale));
      contacts += one.contact_stats().contacts;
      opened += one.neighbors().pair_count() - one.contact_stats().contacts;
    }
    const double x_diff = max_rel_diff<void>(vec.particles().x, one.particles().x, 0.01);
    INFO(materials << " materials, " << W << " lanes: worst force difference " << worst_f
                   << " of the largest force, positions " << x_diff << " of a radius after 200 steps; "
                   << contacts / 200 << " contacts, " << opened / 200 << " listed pairs apart a step");
    CHECK(vec.contact_stats().contacts == one.contact_stats().contacts);
    CHECK(opened > 1000);  // batches hold pairs that are apart, and contacts that open
    // a dense cluster is chaotic: round-off grows, but not within 200 steps to a visible size
    CHECK(worst_f < 1e-8);
    CHECK(x_diff < 1e-10);
  }
}

TEST_CASE("the forces do not depend on the thread count", "[contact][lanes][solver][openmp]") {
  using Law = contact::ThesisLaw;
  for (const bool simd : {true, false}) {
    auto a = cluster<Law>(1, simd, 2);
    auto b = cluster<Law>(2, simd, 2);
    for (int step = 0; step < 100; ++step) {
      a.step();
      b.step();
    }
    INFO((simd ? "lanes" : "one pair at a time") << ", " << b.threads() << " threads against 1");
    bool same = true;
    for (std::size_t i = 0; i < a.size(); ++i)
      same = same && a.particles().x[i] == b.particles().x[i] && a.particles().f[i] == b.particles().f[i] &&
             a.particles().torque[i] == b.particles().torque[i];
    CHECK(same);  // bit for bit
  }
}

namespace {

/// Whether two solvers hold the same state to the bit: motion, forces and every pair's history.
template <class S>
bool same_state(const S& a, const S& b) {
  const auto &pa = a.particles(), &pb = b.particles();
  bool same = a.size() == b.size() && a.neighbors().pair_count() == b.neighbors().pair_count() &&
              a.contact_stats().contacts == b.contact_stats().contacts;
  for (std::size_t i = 0; same && i < a.size(); ++i)
    same = pa.x[i] == pb.x[i] && pa.v[i] == pb.v[i] && pa.w[i] == pb.w[i] && pa.f[i] == pb.f[i] &&
           pa.torque[i] == pb.torque[i];
  if constexpr (S::law_type::has_history)
    for (std::size_t k = 0; same && k < a.neighbors().pair_count(); ++k)
      same = std::memcmp(&a.neighbors().history.data[k], &b.neighbors().history.data[k], sizeof(a.neighbors().history.data[k])) == 0;
  return same;
}

template <class Law>
void check_compaction(const char* law) {
  for (const bool simd : {true, false})
    for (const int materials : {1, 3})
      for (const int threads : {1, 2}) {
        auto in_place = cluster<Law>(threads, simd, materials, 0.0, false);  // never compacts
        auto packed = cluster<Law>(threads, simd, materials, 2.0, false);    // always, in list order
        auto grouped = cluster<Law>(threads, simd, materials, 0.0);          // by material pair (3 materials)
        std::size_t apart = 0, listed = 0;
        bool same = true, same_grouped = true;
        for (int step = 0; step < 150 && same && same_grouped; ++step) {
          in_place.step();
          packed.step();
          grouped.step();
          same = same_state(in_place, packed);
          same_grouped = same_state(in_place, grouped);
          listed += packed.neighbors().pair_count();
          apart += packed.neighbors().pair_count() - packed.contact_stats().contacts;
        }
        INFO(law << ", " << (simd ? "lanes" : "one pair at a time") << ", " << materials << " materials, "
                 << in_place.threads() << " threads: " << apart << " of " << listed << " listed pairs apart");
        CHECK(same);
        CHECK(same_grouped);
        CHECK(apart > listed / 20);  // half the in-place batches hold a pair that is apart
      }
}

}  // namespace

TEST_CASE("the compacted force pass gives the in-place forces and histories to the bit",
          "[contact][lanes][solver][openmp]") {
  // sticking, sliding, contacts opening in a batch; rolling springs at their cap and cohesion
  // (JKR), and the constant rolling torque; mixed material pairs in one batch
  check_compaction<contact::Law<contact::HertzDamped, contact::ThesisTangential, contact::EpsdRolling,
                                contact::SimplifiedJKR>>("thesis tangential, EPSD rolling, JKR");
  check_compaction<contact::Law<contact::HertzDamped, contact::MindlinTangential, contact::ConstantRolling>>(
      "Hertz, Mindlin, constant rolling");
  check_compaction<contact::Law<contact::HertzDamped>>("Hertz alone, no history");
}
