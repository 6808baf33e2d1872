// SPDX-License-Identifier: MIT
// Line plots: tick choice, axis widening, and that the series ink lands in the plot.
#include <catch2/catch.hpp>

#include <burden/report/plot.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../io/io_test_util.hpp"

using namespace burden::io;

namespace {
std::vector<std::string> labels(const std::vector<Tick>& t) {
  std::vector<std::string> o;
  for (const Tick& k : t)
    if (!k.label.empty()) o.push_back(k.label);
  return o;
}
int count_colour(const Image& img, Rgb c) {
  int n = 0;
  for (const Rgb& p : img.pixels()) n += p == c;
  return n;
}
}  // namespace

TEST_CASE("plot: linear ticks are 1-2-5 steps and widen the range to them", "[io][plot]") {
  double lo = 0.013, hi = 0.97;
  const auto t = linear_ticks(lo, hi);
  CHECK(lo == 0.0);
  CHECK(hi == Approx(1.0));
  CHECK(labels(t) == std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"});

  double a = -37, b = 112;
  const auto u = linear_ticks(a, b);
  CHECK(a == -40);  // 149 / 6 ~ 25 -> step 20
  CHECK(b == 120);
  CHECK(labels(u).front() == "-40");
  CHECK(labels(u).back() == "120");
  CHECK(u.size() == 9);

  double c = 5, d = 5;  // degenerate range still gives an axis
  CHECK(linear_ticks(c, d).size() >= 2);
  CHECK(d > c);
  double e = 1e-7, f = 3e-7;
  const auto v = linear_ticks(e, f);
  CHECK(labels(v).back() == "3e-7");
}

TEST_CASE("plot: log ticks sit on decades and use one notation", "[io][plot]") {
  double lo = 3e-5, hi = 0.2;
  const auto t = log_ticks(lo, hi);
  CHECK(lo == Approx(1e-5));
  CHECK(hi == Approx(1.0));
  CHECK(labels(t) == std::vector<std::string>{"1e-5", "1e-4", "1e-3", "1e-2", "1e-1", "1e0"});
  CHECK(t.size() == 5 * 9 + 1);  // minor ticks 2..9 in every decade

  double a = 2, b = 80;
  CHECK(labels(log_ticks(a, b)) == std::vector<std::string>{"1", "2", "5", "10", "20", "50", "100"});
}

TEST_CASE("plot: renders series, legend and labels; writes a PNG", "[io][plot]") {
  std::vector<double> x, y;
  for (int i = 1; i <= 20; ++i) {
    x.push_back(i * 0.05);
    y.push_back(std::sin(i * 0.3));
  }
  const Rgb c{200, 30, 170};
  Series s;
  s.name = "sin";
  s.x = x;
  s.y = y;
  s.colour = c;
  s.style = Style::line_and_markers;
  LinePlot p(640, 400);
  p.title("A title").x_label("t (s)").y_label("y (m)").add(s);
  const Image img = p.render();
  CHECK(img.width() == 640);
  CHECK(img.height() == 400);
  CHECK(count_colour(img, c) > 200);  // line and markers

  LinePlot empty(300, 200);
  CHECK(count_colour(empty.render(), c) == 0);

  const auto dir = burden_test::scratch_dir("plot");
  p.write((dir / "p.png").string());
  CHECK(std::filesystem::file_size(dir / "p.png") > 100);
}

TEST_CASE("plot: log axes skip non-positive and non-finite points", "[io][plot]") {
  LinePlot p(500, 350);
  p.x_scale(Scale::log).y_scale(Scale::log);
  p.add("a", {0.0, 1e-3, 1e-2, NAN, 1e-1}, {1.0, 0.5, -1.0, 0.2, 0.1}, Style::markers);
  CHECK_NOTHROW(p.render());
  CHECK_THROWS_AS(p.add("bad", {1, 2}, {1}), std::invalid_argument);
  LinePlot tiny(60, 40);
  tiny.title("too small").y_label("y");
  CHECK_THROWS_AS(tiny.render(), std::invalid_argument);
}

TEST_CASE("plot: the automatic legend takes the corner with the fewest data", "[io][plot]") {
  // the legend box's frame colour (plot.hpp) and where it lands: left or right half, top or bottom
  const Rgb frame{160, 160, 160};
  const auto legend_at = [&](const Image& img) {
    long sx = 0, sy = 0, n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x)
        if (img.at(x, y) == frame) { sx += x; sy += y; ++n; }
    REQUIRE(n > 0);
    return std::pair<bool, bool>{sx / n > img.width() / 2, sy / n < img.height() / 2};  // right, top
  };
  // curves that rise to a plateau (as the bed temperature does) fill the top right
  std::vector<double> t, a, b;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(i);
    a.push_back(1 - std::exp(-i / 15.0));
    b.push_back(0.9 * (1 - std::exp(-i / 15.0)));
  }
  LinePlot rising(640, 400);
  rising.add("a", t, a).add("b", t, b);
  const auto [right, top] = legend_at(rising.render());
  CHECK_FALSE((right && top));  // not over the plateau (top left and bottom right are free)
  // falling curves leave the top right free
  for (double& v : a) v = 1 - v;
  for (double& v : b) v = 1 - v;
  LinePlot falling(640, 400);
  falling.add("a", t, a).add("b", t, b);
  const auto [right2, top2] = legend_at(falling.render());
  CHECK(right2);
  CHECK(top2);
  // a fixed corner stays where it is told
  LinePlot fixed(640, 400);
  fixed.add("a", t, a).legend(Corner::top_left);
  const auto [right3, top3] = legend_at(fixed.render());
  CHECK_FALSE(right3);
  CHECK(top3);
}

TEST_CASE("plot: a title longer than the plot area stays inside the image", "[io][plot]") {
  Series s;
  s.x = {0.0, 1.0};
  s.y = {0.0, 1.0};
  LinePlot p(560, 300);
  // 44 glyphs of 12 px: centred over the plot area (right of the y axis' labels) it would run
  // past the right edge
  const std::string title = "change of the averaged solid velocity fields";
  p.title(title).y_label("relative change").add(s);
  const Image img = p.render();
  const Rgb ink{0, 0, 0};
  int first = img.width(), last = -1;
  for (int y = 0; y < 40; ++y)  // the title's band: above the plot area
    for (int x = 0; x < img.width(); ++x)
      if (img.at(x, y) == ink) {
        first = std::min(first, x);
        last = std::max(last, x);
      }
  REQUIRE(last >= 0);
  CHECK(first >= 4);                                       // not cut on the left ...
  CHECK(last <= img.width() - 5);                          // ... nor on the right: the margin kept
  CHECK(last - first + 1 >= text_width(title, 2) - 4);    // and it is the whole title
}
