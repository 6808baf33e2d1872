// SPDX-License-Identifier: MIT
// Test 10: composition. Particle fields follow from the model; a law without history stores none.
#include <catch2/catch.hpp>

#include <burden/burden.hpp>

#include <type_traits>

using namespace burden;

namespace {
struct DemOnly {
  using contact = contact::ThesisLaw;
};
struct Warm {
  using contact = contact::ThesisLaw;
  using extra_fields = type_list<field::Temperature>;
};
struct Frictionless {
  using contact = contact::Law<contact::HertzDamped>;
};

using NoHist = contact::Law<contact::HertzDamped>;
using RollOnly = contact::Law<contact::HertzDamped, contact::NoTangential, contact::ConstantRolling, contact::SimplifiedJKR>;
using Linear = contact::Law<contact::LinearSpringDashpot>;
using Thesis = contact::ThesisLaw;
using Mindlin = contact::Law<contact::HertzDamped, contact::MindlinTangential, contact::NoRolling, contact::SimplifiedJKR>;
}  // namespace

// ---- compile-time facts ----
static_assert(!Solver<DemOnly>::particles_type::has<field::Temperature>);
static_assert(!Solver<DemOnly>::particles_type::has<field::HeatFlow>);
static_assert(!Solver<DemOnly>::particles_type::has<field::FluidForce>);
static_assert(Solver<Warm>::particles_type::has<field::Temperature>);
static_assert(!Solver<Warm>::particles_type::has<field::FluidForce>);
static_assert(std::is_same_v<Solver<DemOnly>::particles_type::extra_fields, type_list<>>);
static_assert(std::is_same_v<Solver<Warm>::particles_type::extra_fields, type_list<field::Temperature>>);
static_assert(Solver<Warm>::particles_type::bytes_per_particle() ==
              Solver<DemOnly>::particles_type::bytes_per_particle() + sizeof(double));

static_assert(!NoHist::has_history && std::is_empty_v<NoHist::History>);
static_assert(!RollOnly::has_history && std::is_empty_v<RollOnly::History>);
static_assert(!Linear::has_history && std::is_empty_v<Linear::History>);
static_assert(!NeighborList<NoHist::History>::has_history);
static_assert(!HistoryArray<NoHist::History>::stored);
static_assert(Thesis::has_history && sizeof(Thesis::History) == sizeof(contact::TangentialHistory));
static_assert(Mindlin::has_history && sizeof(Mindlin::History) == 3 * sizeof(double));
static_assert(NeighborList<Thesis::History>::has_history && HistoryArray<Thesis::History>::stored);
static_assert(contact::ContactLaw<Thesis> && contact::ContactLaw<NoHist>);
// empty slots take no room in the law object either
static_assert(std::is_empty_v<NoHist>);

TEST_CASE("Composition: names, fields and history storage", "[core][composition]") {
  CHECK(Thesis::name() == "hertz_damped+thesis_tangential+constant_rolling+no_cohesion");
  CHECK(NoHist::name() == "hertz_damped+frictionless+no_rolling+no_cohesion");

  MaterialTable mt;
  mt.add(Material{});
  Settings s;
  s.gravity = {0, 0, 0};
  s.sort_every = 1;
  s.skin = 0.002;
  // a warm model: the temperature array exists, is sized with the particles and follows sorting
  Solver<Warm> warm(mt, Walls{}, s);
  Random rng(3);
  for (int i = 0; i < 50; ++i)
    warm.add_particle({{rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9), rng.uniform(0.1, 0.9)}, 0.01, 0,
                       {rng.normal(), rng.normal(), rng.normal()}});
  auto& T = warm.particles().get<field::Temperature>();
  REQUIRE(T.size() == 50);
  for (std::size_t i = 0; i < T.size(); ++i) T[i] = 300.0 + static_cast<double>(warm.particles().id[i]);
  warm.run(2000);  // many rebuilds, each with a sort
  CHECK(warm.neighbors().builds() > 5);
  bool moved = false;
  for (std::size_t i = 0; i < T.size(); ++i) {
    CHECK(T[i] == 300.0 + static_cast<double>(warm.particles().id[i]));
    moved = moved || warm.particles().id[i] != i;
  }
  CHECK(moved);  // the sort did reorder

  // a history-free law keeps no history: nothing is carried over at rebuilds
  Solver<Frictionless> cold(mt, Walls{}, s);
  for (int i = 0; i < 20; ++i)
    cold.add_particle({{0.1 + 0.021 * i, 0.5, 0.5}, 0.0105, 0, {i % 2 ? 0.1 : -0.1, 0, 0}});
  cold.run(200);
  CHECK(cold.neighbors().carried_over() == 0);
}
