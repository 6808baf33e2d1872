// SPDX-License-Identifier: MIT
// Stages (stage/stage.hpp): the list a model's slots give (none for a DEM-only model, heat before
// gas), a model's own stage run on its schedule, checkpointed, kept and restored with the last
// good state, and named in the checkpoint's composition; the conversion stage (stage/conversion.hpp)
// against its closed forms, at any interval, by material and by each particle's temperature, and
// its parameters refused by name.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>
#include <burden/io/checkpoint.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>

using namespace burden;

namespace {

/// A stage with state of its own: how often it ran, kept, restored and checkpointed.
struct Counter {
  static constexpr std::string_view name = "counter";
  int every = 3;
  std::uint64_t runs = 0;
  template <class Host>
  bool due(const Host& h) const noexcept {
    return h.step() % static_cast<std::uint64_t>(every) == 0;
  }
  template <class Host>
  void run(Host&) {
    ++runs;
  }
  std::uint64_t keep() const noexcept { return runs; }
  void restore(std::uint64_t kept) noexcept { runs = kept; }
  template <class W>
  void save(W& w) const {
    w.section("counter").put(runs);
  }
  template <class R>
  void load(const R& r) {
    auto s = r.section("counter");
    s.get(runs);
    s.finish();
  }
};

struct Dem {
  using contact = contact::ThesisLaw;
};
struct Counted {
  using contact = contact::ThesisLaw;
  using stages = type_list<Counter>;
};
struct Reacting {
  using contact = contact::ThesisLaw;
  using stages = type_list<stage::Conversion>;
};
struct HotReacting {
  using contact = contact::ThesisLaw;
  using heat = heat::Transfer<heat::StaticConduction>;
  using stages = type_list<stage::Conversion>;
};
struct HotGas {
  using contact = contact::ThesisLaw;
  using drag = drag::DiFelice;
  using grid = fluid::Cartesian<2>;
  using heat = heat::Transfer<heat::NusseltThesis>;
};

MaterialTable two_materials() {
  MaterialTable t;
  Material ore;
  ore.name = "ore";
  ore.density = 4300;
  ore.heat_capacity = 600;
  ore.conductivity = 5;
  Material coke = ore;
  coke.name = "coke";
  coke.density = 1100;
  t.add(ore);
  t.add(coke);
  return t;
}

Settings free_space() {
  Settings s;
  s.gravity = {0, 0, 0};
  s.dt = 1e-3;
  s.check_time_step = false;
  return s;
}

/// Spheres far apart (no contact, so a model with heat keeps their temperatures).
template <class S>
void add_spheres(S& s, int n, std::uint32_t material = 0, double T = std::numeric_limits<double>::quiet_NaN()) {
  for (int k = 0; k < n; ++k) {
    const std::size_t i = s.size();  // the next place on a 4 x 4 grid
    ParticleSpec p{{0.1 + 0.2 * static_cast<double>(i % 4), 0.1 + 0.2 * static_cast<double>(i / 4 % 4), 0.5}, 0.02,
                   material};
    p.temperature = T;
    s.add_particle(p);
  }
}

}  // namespace

TEST_CASE("stages: a model's slots give its stage list, heat before gas, and none without gas or heat", "[stage]") {
  STATIC_REQUIRE(std::is_same_v<Solver<Dem>::stages_type, type_list<>>);
  STATIC_REQUIRE(std::tuple_size_v<typename stage::tuple_of<Solver<Dem>::stages_type>::stages> == 0);
  using G = Solver<HotGas>;
  STATIC_REQUIRE(std::is_same_v<G::stages_type, type_list<G::heat_stage, G::gas_stage>>);
  using R = Solver<HotReacting>;
  STATIC_REQUIRE(std::is_same_v<R::stages_type, type_list<R::heat_stage, stage::Conversion>>);
  // a stage's fields join the particle store, and a DEM-only store has none of them
  STATIC_REQUIRE(Solver<Reacting>::particles_type::has<field::Conversion>);
  STATIC_REQUIRE(!Solver<Dem>::particles_type::has<field::Conversion>);
  // the composition of a model without stages of its own is that of earlier builds
  CHECK(Solver<Dem>::checkpoint_composition().ends_with("; no gas; no heat"));
  CHECK(Solver<Counted>::checkpoint_composition().ends_with("; no gas; no heat; stage counter"));
  CHECK(Solver<HotReacting>::checkpoint_composition().ends_with("; no gas; heat static; stage conversion"));
}

TEST_CASE("stages: a model's own stage runs on its schedule, is checkpointed and restored with the good state", "[stage]") {
  Settings st = free_space();
  st.keep_state_every = 10;
  Solver<Counted> s(two_materials(), Walls{}, st);
  add_spheres(s, 4);
  s.run(10);
  CHECK(s.stage<Counter>().runs == 3);  // steps 3, 6, 9
  const auto file = std::filesystem::temp_directory_path() / "burden_stage_counter.bin";
  io::save_checkpoint(file.string(), s);
  s.run(5);
  CHECK(s.stage<Counter>().runs == 5);  // 12, 15
  Solver<Counted> t(two_materials(), Walls{}, st);
  io::load_checkpoint(file.string(), t);
  CHECK(t.stage<Counter>().runs == 3);
  t.run(5);
  CHECK(t.stage<Counter>().runs == 5);
  // a failure restores the good state of step 10, the stage's count with it
  auto& p = s.particles();
  p.v[0].x = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(s.step(), NonFiniteError);
  CHECK(s.step_count() == 10);
  CHECK(s.stage<Counter>().runs == 3);
  // a checkpoint of a model without the stage is another composition
  Solver<Dem> d(two_materials(), Walls{}, st);
  CHECK_THROWS_AS(io::load_checkpoint(file.string(), d), CheckpointError);
  std::filesystem::remove(file);
}

TEST_CASE("conversion: first order and the shrinking core against their closed forms", "[stage][conversion]") {
  const double A = 500.0, E = 50e3, T = 1000.0;
  const double k = A * std::exp(-E / (stage::Conversion::gas_constant * T));
  for (const int interval : {1, 7}) {
    for (const double n : {1.0, 2.0 / 3.0, 2.0}) {
      Solver<Reacting> s(two_materials(), Walls{}, free_space());
      auto& c = s.stage<stage::Conversion>();
      c.pre_exponential = A;
      c.activation_energy = E;
      c.temperature = T;
      c.order = n;
      c.interval = interval;
      add_spheres(s, 3);
      const auto& X = s.particles().get<field::Conversion>();
      for (const std::uint64_t steps : {70, 700, 2100}) {
        s.run(steps - s.step_count());
        const double t = s.time();
        double expect = 0;
        if (n == 1.0) expect = 1.0 - std::exp(-k * t);
        else if (n == 2.0) expect = 1.0 - 1.0 / (1.0 + k * t);
        else expect = k * t >= 3.0 ? 1.0 : 1.0 - std::pow(1.0 - k * t / 3.0, 3.0);  // t / tau = 1 - (1 - X)^(1/3)
        INFO("n " << n << ", interval " << interval << ", t " << t << " s, k t " << k * t);
        for (double x : X) CHECK(x == Approx(expect).epsilon(1e-12).margin(1e-14));
      }
    }
  }
}

TEST_CASE("conversion: by material, and at each particle's own temperature in a model with heat", "[stage][conversion]") {
  Settings st = free_space();
  st.heat.interval = 5;
  Solver<HotReacting> s(two_materials(), Walls{}, st);
  auto& c = s.stage<stage::Conversion>();
  c.pre_exponential = 50.0;
  c.activation_energy = 40e3;
  c.materials = {0};  // the ore converts, the coke does not
  add_spheres(s, 2, 0, 900.0);
  add_spheres(s, 2, 0, 1200.0);
  add_spheres(s, 2, 1, 1200.0);
  s.run(1000);
  const auto& p = s.particles();
  const auto& X = p.get<field::Conversion>();
  const auto& Tp = p.get<field::Temperature>();
  double cool = 1, hot = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    INFO("material " << p.material[i] << ", T " << Tp[i] << " K");
    const bool is_cool = std::abs(Tp[i] - 900.0) < 1e-9;
    REQUIRE((is_cool || std::abs(Tp[i] - 1200.0) < 1e-9));  // apart: no heat flows
    const double expect = p.material[i] == 1 ? 0.0 : 1.0 - std::exp(-c.rate(Tp[i]) * s.time());
    CHECK(X[i] == Approx(expect).epsilon(1e-12).margin(1e-15));
    if (p.material[i] == 0) (is_cool ? cool : hot) = X[i];
  }
  CHECK(hot > 1.5 * cool);  // hotter converts faster
  CHECK(cool > 0.01);
}

TEST_CASE("conversion: parameters out of range are refused by name", "[stage][conversion][errors]") {
  auto refused = [](auto&& set, const std::string& name) {
    Solver<Reacting> s(two_materials(), Walls{}, free_space());
    add_spheres(s, 2);
    set(s.stage<stage::Conversion>());
    try {
      s.prepare();
      FAIL("accepted " << name);
    } catch (const ParameterError& e) {
      CHECK_THAT(e.what(), Catch::Contains(name));
    }
  };
  refused([](stage::Conversion& c) { c.order = -0.5; }, "conversion.order");
  refused([](stage::Conversion& c) { c.pre_exponential = -1; }, "conversion.pre_exponential");
  refused([](stage::Conversion& c) { c.activation_energy = std::nan(""); }, "conversion.activation_energy");
  refused([](stage::Conversion& c) { c.temperature = 0; }, "conversion.temperature");
  refused([](stage::Conversion& c) { c.interval = 0; }, "conversion.interval");
  refused([](stage::Conversion& c) { c.materials = {2}; }, "conversion.materials");
  // and a change mid-run is checked before it is used
  Solver<Reacting> s(two_materials(), Walls{}, free_space());
  add_spheres(s, 2);
  s.run(3);
  s.stage<stage::Conversion>().order = 11;
  CHECK_THROWS_AS(s.step(), ParameterError);
}
