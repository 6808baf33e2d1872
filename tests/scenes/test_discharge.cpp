// SPDX-License-Identifier: MIT
// ScrewDischarge + TopCharger on the settled 1500-sphere bed: a constant particle count, the set
// rate met when the bed can feed it, an honest shortfall (no backlog burst) when it cannot,
// charged spheres clear of the bed, rate <= 0 emptying the troughs at once, and a share of the
// rate taken along the screws (the removal profile) taken there.
#include <catch2/catch.hpp>

#include "slot_bed.hpp"

using namespace slot_test;

namespace {

const scenes::SlotGeometry& geometry() {
  static const auto g = slot(1.0, 1.2);
  return g;
}

/// The settled bed, poured and settled once per process.
const SlotSolver& settled() {
  static const SlotSolver bed = [] {
    SlotSolver s = poured(geometry(), 1500, 1);
    const double r = settle(s, 1e-4, 3.0);
    REQUIRE(r < 1e-4);
    return s;
  }();
  return bed;
}

/// Largest overlap / d of particle i with any other.
template <class S>
double overlap_with_others(const S& s, std::size_t i) {
  const auto& p = s.particles();
  double worst = -INFINITY;
  for (std::size_t j = 0; j < p.size(); ++j)
    if (j != i) worst = std::max(worst, (p.radius[i] + p.radius[j] - norm(s.settings().box.separation(p.x[i], p.x[j]))) / kD);
  return worst;
}

struct RunReport {
  double set_rate = 0, measured_rate = 0, seconds = 0;
  std::size_t removed = 0, max_removed_per_step = 0;
  double max_removed_mass_per_step = 0;
  double worst_insert_overlap = -INFINITY;
  bool count_constant = true;
  std::size_t below_at_start = 0;
  double mass_over_screws = 0;        ///< kg taken from the floor over the screws (along_screw)
  bool over_outside_screws = false;   ///< any of those not over a screw (between wall and opening)
};

RunReport discharge(double rate, double seconds, double along = 0.0) {
  SlotSolver s = settled();
  const std::size_t n = s.size();
  scenes::ScrewDischarge screws(geometry(), rate, along);
  const auto [tip1, tip2] = geometry().tips();
  const double half_opening = 0.5 * geometry().opening_width;
  scenes::TopCharger charger(geometry(), 2);
  RunReport r;
  r.set_rate = rate;
  for (std::size_t i = 0; i < n; ++i) r.below_at_start += s.particles().x[i].y < -kR;
  const double t0 = s.time();
  const auto steps = static_cast<std::uint64_t>(seconds / kDt + 0.5);
  for (std::uint64_t k = 0; k < steps; ++k) {
    s.step();
    // where the screws' candidates are before they are taken: above the floor is along a screw
    std::vector<std::pair<std::uint64_t, Vec3>> low;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (s.particles().x[i].y < 1.5 * kR) low.emplace_back(s.particles().id[i], s.particles().x[i]);
    const auto removed = screws.apply(s);
    double mass = 0;
    for (const auto& rm : removed) {
      mass += rm.mass;
      for (const auto& [id, x] : low)
        if (id == rm.id && x.y > 0.0) {
          r.mass_over_screws += rm.mass;
          r.over_outside_screws = r.over_outside_screws || (x.x > tip1 - half_opening && x.x < tip2 + half_opening);
        }
    }
    r.max_removed_per_step = std::max(r.max_removed_per_step, removed.size());
    r.max_removed_mass_per_step = std::max(r.max_removed_mass_per_step, mass);
    std::vector<std::uint64_t> added;
    charger.apply(s, removed, [&](std::uint64_t id, const scenes::Removed&) { added.push_back(id); });
    for (std::uint64_t id : added)
      for (std::size_t i = s.size(); i-- > 0;)
        if (s.particles().id[i] == id) { r.worst_insert_overlap = std::max(r.worst_insert_overlap, overlap_with_others(s, i)); break; }
    r.count_constant = r.count_constant && s.size() == n;
  }
  r.seconds = s.time() - t0;
  r.removed = screws.discharged_count();
  r.measured_rate = screws.discharged_mass() / r.seconds;
  return r;
}

}  // namespace

// The two openings (4 d = 0.24 m each, 0.24 m deep) pass about 140 kg/s (measured with the
// troughs empty, the far-above case below); 40 kg/s for 3 s takes 120 kg, twice what the troughs
// held when discharge began (about 60 kg), so the bed has to feed them.
TEST_CASE("ScrewDischarge at a moderate rate: the set rate is met, the count stays constant", "[scenes][discharge]") {
  const RunReport r = discharge(40.0, 3.0);
  const double m = settled().particles().mass[0];
  INFO("set " << r.set_rate << " kg/s, measured " << r.measured_rate << " kg/s over " << r.seconds << " s, "
              << r.removed << " spheres (" << r.below_at_start << " below the floor at the start)");
  INFO("worst overlap of a charged sphere on insertion " << r.worst_insert_overlap << " d");
  WARN("discharge moderate: set " << r.set_rate << " kg/s, measured " << r.measured_rate << " kg/s, "
                                  << r.removed << " spheres in " << r.seconds << " s, troughs held " << r.below_at_start
                                  << ", worst insert overlap " << r.worst_insert_overlap << " d");
  CHECK(r.count_constant);
  CHECK(r.removed > 3 * r.below_at_start / 2);  // the bed fed the troughs
  CHECK(r.measured_rate == Approx(r.set_rate).epsilon(0.05));
  CHECK(r.worst_insert_overlap < 0.01);
  CHECK(r.max_removed_mass_per_step <= r.set_rate * kDt + 2 * m + 1e-12);
}

TEST_CASE("ScrewDischarge far above what the openings pass: an honest shortfall, no backlog burst", "[scenes][discharge]") {
  const RunReport r = discharge(2000.0, 1.0);
  const double m = settled().particles().mass[0];
  INFO("set " << r.set_rate << " kg/s, measured " << r.measured_rate << " kg/s over " << r.seconds << " s, "
              << r.removed << " spheres, at most " << r.max_removed_per_step << " in one step");
  WARN("discharge far above: set " << r.set_rate << " kg/s, measured " << r.measured_rate << " kg/s, "
                                   << r.removed << " spheres in " << r.seconds << " s, at most "
                                   << r.max_removed_per_step << " per step, worst insert overlap "
                                   << r.worst_insert_overlap << " d");
  CHECK(r.count_constant);
  CHECK(r.measured_rate < 0.25 * r.set_rate);
  CHECK(r.measured_rate > 50.0);  // the openings do pass a good deal
  // each screw holds at most one sphere's worth of budget when its trough runs dry: one sphere per
  // screw per step at most (0.5 * 2000 kg/s * dt = 0.075 kg < m), never a burst of the backlog
  CHECK(r.max_removed_per_step <= 2);
  CHECK(r.max_removed_mass_per_step <= r.set_rate * kDt + 2 * m + 1e-12);
  CHECK(r.worst_insert_overlap < 0.01);
}

TEST_CASE("ScrewDischarge with rate <= 0 takes every sphere below the floor at once", "[scenes][discharge]") {
  for (double rate : {0.0, -1.0}) {
    SlotSolver s = settled();
    const std::size_t n = s.size();
    std::size_t below = 0;
    for (std::size_t i = 0; i < n; ++i) below += s.particles().x[i].y < -s.particles().radius[i];
    REQUIRE(below > 50);
    scenes::ScrewDischarge screws(geometry(), rate);
    const auto removed = screws.apply(s);
    CHECK(removed.size() == below);
    CHECK(s.size() == n - below);
    for (std::size_t i = 0; i < s.size(); ++i) CHECK_FALSE(s.particles().x[i].y < -s.particles().radius[i]);
    CHECK(screws.discharged_mass() == Approx(static_cast<double>(below) * s.particles().mass[0]).epsilon(1e-12));
    // all of them charged again at once, clear of the bed and of one another
    scenes::TopCharger charger(geometry(), 3);
    std::vector<std::uint64_t> added;
    charger.apply(s, removed, [&](std::uint64_t id, const scenes::Removed&) { added.push_back(id); });
    CHECK(s.size() == n);
    double worst = -INFINITY, highest = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (std::find(added.begin(), added.end(), s.particles().id[i]) != added.end()) {
        worst = std::max(worst, overlap_with_others(s, i));
        highest = std::max(highest, s.particles().x[i].y);
      }
    WARN("rate " << rate << ": " << below << " spheres taken at once, charged up to y = " << highest
                 << " m, worst overlap " << worst << " d");
    CHECK(worst < 0.01);
    s.run(200);  // and the scene runs on
    CHECK(s.size() == n);
  }
}

TEST_CASE("ScrewDischarge along the screws: the set share of the rate taken from the floor over them", "[scenes][discharge]") {
  // half of 20 kg/s from the spheres resting on the floor between each wall and its opening, the
  // other half through the openings; 3 s takes 60 kg, about the troughs' stock, so neither part
  // starves and each share is met to a sphere's mass
  const RunReport r = discharge(20.0, 3.0, 0.5);
  const double m = settled().particles().mass[0];
  const double total = r.measured_rate * r.seconds;
  WARN("discharge along the screws: set 20 kg/s (half along), measured " << r.measured_rate << " kg/s, "
       << r.mass_over_screws << " of " << total << " kg from the floor over the screws");
  CHECK(r.count_constant);
  CHECK(r.measured_rate == Approx(20.0).epsilon(0.02));
  CHECK(r.mass_over_screws == Approx(0.5 * total).margin(2 * m));
  CHECK_FALSE(r.over_outside_screws);
  CHECK(r.worst_insert_overlap < 0.01);
  // and none along them when the share is 0 (the default, the thesis's)
  CHECK(discharge(20.0, 0.5).mass_over_screws == 0.0);
  CHECK_THROWS_WITH(scenes::ScrewDischarge(geometry(), 20.0, 1.5), Catch::Matchers::Contains("discharge.along_screw"));
}
