// SPDX-License-Identifier: MIT
// analysis::ThermalHistory: the highest temperature, the time above set temperatures and the
// residence of each particle from its entry to its discharge, against a bed heated at a known rate.
#include <catch2/catch.hpp>

#include <burden/analysis/thermal_history.hpp>
#include <burden/io/checkpoint.hpp>

#include <cmath>
#include <vector>

using namespace burden;

namespace {
/// The part of a particle store that ThermalHistory reads.
struct Store {
  std::vector<std::uint64_t> id;
  std::vector<std::uint32_t> material;
  std::vector<double> T;
  std::size_t size() const { return id.size(); }
  template <class F>
  const std::vector<double>& get() const { return T; }
};
}  // namespace

TEST_CASE("ThermalHistory: T_max, time above thresholds and residence of a bed heated at 10 K/s", "[analysis][thermal_history]") {
  analysis::ThermalHistory th({350.0, 390.0, 500.0});
  Store p{{7, 8}, {0, 1}, {300, 300}};
  const double dt = 0.05;
  std::vector<analysis::ThermalStay> out;
  for (int k = 0; k <= 200; ++k) {  // t = 0 .. 10 s
    const double t = k * dt;
    if (k == 40) {  // a charged particle enters at t = 2 s
      p.id.push_back(9);
      p.material.push_back(0);
      p.T.push_back(300);
    }
    for (std::size_t i = 0; i < p.size(); ++i) p.T[i] = p.id[i] == 9 ? 300 + 20 * (t - 2) : 300 + 10 * t;
    th.observe(p, t);
    if (k == 120) {  // particle 8 leaves at t = 6 s, 360 K
      out.push_back(th.leave(8, 1, t, 360));
      p.id.erase(p.id.begin() + 1);
      p.material.erase(p.material.begin() + 1);
      p.T.erase(p.T.begin() + 1);
    }
  }
  out.push_back(th.leave(7, 0, 10, 400));
  out.push_back(th.leave(9, 0, 10, 460));
  CHECK(th.tracked() == 0);
  const auto& s8 = out[0];
  CHECK(s8.initial_fill);
  CHECK(s8.material == 1);
  CHECK(s8.residence() == Approx(6.0));
  CHECK(s8.T_max == Approx(360.0));
  // above 350 K from t = 5 s: 1 s, to one sampling interval
  CHECK(std::abs(s8.time_above[0] - 1.0) <= dt + 1e-12);
  CHECK(s8.time_above[1] == 0.0);
  const auto& s7 = out[1];
  CHECK(s7.T_max == Approx(400.0));
  CHECK(std::abs(s7.time_above[0] - 5.0) <= dt + 1e-12);  // from 5 s
  CHECK(std::abs(s7.time_above[1] - 1.0) <= dt + 1e-12);  // from 9 s
  CHECK(s7.time_above[2] == 0.0);
  const auto& s9 = out[2];
  CHECK_FALSE(s9.initial_fill);
  CHECK(s9.t_enter == Approx(2.0));
  CHECK(s9.residence() == Approx(8.0));
  CHECK(s9.T_max == Approx(460.0));
  CHECK(std::abs(s9.time_above[0] - 5.5) <= dt + 1e-12);  // 350 K at t = 4.5 s
  CHECK(std::abs(s9.time_above[1] - 3.5) <= dt + 1e-12);  // 390 K at t = 6.5 s

  const auto all = analysis::summarise(out, 3, [](const analysis::ThermalStay&) { return true; });
  CHECK(all.count == 3);
  CHECK(all.T_max_mean == Approx((360.0 + 400.0 + 460.0) / 3));
  CHECK(all.share_above[0] == Approx(1.0));
  CHECK(all.share_above[1] == Approx(2.0 / 3));
  CHECK(all.share_above[2] == 0.0);
  const auto charged = analysis::summarise(out, 3, [](const analysis::ThermalStay& s) { return !s.initial_fill; });
  CHECK(charged.count == 1);
  CHECK(charged.residence_mean == Approx(8.0));
}

TEST_CASE("ThermalHistory: a particle gone between observations, and one never seen", "[analysis][thermal_history]") {
  analysis::ThermalHistory th({400.0});
  Store p{{1}, {0}, {450}};
  th.observe(p, 0.0);
  const auto s = th.leave(2, 3, 0.5, 420);
  CHECK(s.residence() == 0.0);
  CHECK(s.material == 3);
  CHECK(s.T_max == 420.0);
  CHECK(s.time_above[0] == 0.0);
  // the discharge temperature counts toward T_max
  const auto s1 = th.leave(1, 0, 0.5, 470);
  CHECK(s1.T_max == 470.0);
}

TEST_CASE("ThermalHistory: checkpoint round trip, and bad input named", "[analysis][thermal_history]") {
  analysis::ThermalHistory a({350.0, 400.0});
  Store p{{1, 2, 3}, {0, 1, 0}, {360, 410, 300}};
  a.observe(p, 0.0);
  a.observe(p, 0.1);
  io::CheckpointWriter w("test");
  a.save(w.section("app:th"));
  const io::CheckpointReader r("memory", w.bytes());
  analysis::ThermalHistory b({350.0, 400.0});
  auto in = r.section("app:th");
  b.load(in);
  in.finish();
  p.T = {300, 300, 300};
  a.observe(p, 0.2);
  b.observe(p, 0.2);
  for (std::uint64_t id : {1, 2, 3}) {
    const auto x = a.leave(id, 0, 0.3, 300), y = b.leave(id, 0, 0.3, 300);
    CHECK(x.T_max == y.T_max);
    CHECK(x.time_above == y.time_above);
    CHECK(x.initial_fill == y.initial_fill);
    CHECK(x.material == y.material);
  }
  analysis::ThermalHistory c({350.0});
  auto in2 = r.section("app:th");
  CHECK_THROWS_WITH(c.load(in2), Catch::Contains("thermal_history.thresholds"));

  CHECK_THROWS_WITH(analysis::ThermalHistory({400.0, 350.0}), Catch::Contains("thermal_history.thresholds[1]"));
  CHECK_THROWS_WITH(analysis::ThermalHistory({NAN}), Catch::Contains("thermal_history.thresholds[0]"));
  CHECK_THROWS_WITH(analysis::ThermalHistory({-1.0}), Catch::Contains("thermal_history.thresholds[0]"));
  CHECK_THROWS_WITH(a.observe(p, 0.1), Catch::Contains("thermal_history.observe t"));
}
