// SPDX-License-Identifier: MIT
// Drawing primitives, colormaps and the particle snapshot: areas, colours and draw order.
#include <catch2/catch.hpp>

#include <burden/core/particles.hpp>
#include <burden/report/draw.hpp>
#include <burden/report/snapshot.hpp>

#include <cmath>
#include <cstdlib>

using namespace burden::io;

namespace {

// Ink on white, in pixel units: 1 for a black pixel, fractional for anti-aliased edges.
double ink(const Image& img) {
  double s = 0;
  for (const Rgb& p : img.pixels()) s += 1.0 - p.r / 255.0;
  return s;
}

bool near(Rgb a, Rgb b, int tol) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

}  // namespace

TEST_CASE("draw: a disc's anti-aliased area is pi r^2 within 1 %", "[io][draw]") {
  for (double r : {3.3, 10.5, 24.25}) {
    Image img(64, 64);
    fill_disc(img, 31.7, 30.2, r, {0, 0, 0});
    const double a = M_PI * r * r;
    INFO("r = " << r);
    CHECK(std::abs(ink(img) - a) < 0.01 * a);
  }
  // The centre is solid, a point beyond the rim untouched.
  Image img(40, 40);
  fill_disc(img, 20, 20, 8, {10, 20, 30});
  CHECK(img.at(20, 20) == Rgb{10, 20, 30});
  CHECK(img.at(20, 30) == Rgb{255, 255, 255});
}

TEST_CASE("draw: discs off the image or with absurd coordinates are harmless", "[io][draw]") {
  Image img(10, 10);
  fill_disc(img, -100, 5, 3, {0, 0, 0});
  fill_disc(img, 1e300, -1e300, 1e10, {0, 0, 0});
  fill_disc(img, NAN, 5, 3, {0, 0, 0});
  draw_line(img, -1e300, 5, 1e300, 5, 2, {0, 0, 0});  // no overflow (precision is lost here)
  draw_line(img, -1e7, 5, 1e7, 5, 2, {0, 0, 0});      // clipped, still drawn across
  CHECK(img.at(5, 5) == Rgb{0, 0, 0});
  CHECK(img.at(5, 0) == Rgb{255, 255, 255});
}

TEST_CASE("draw: a thick line has area length x width plus its round caps", "[io][draw]") {
  Image img(140, 40);
  draw_line(img, 20, 20.5, 120, 20.5, 4, {0, 0, 0});
  const double a = 100 * 4 + M_PI * 2 * 2;
  CHECK(std::abs(ink(img) - a) < 0.03 * a);
  // Diagonal: same area (anti-aliasing by distance keeps it orientation-independent).
  Image d(140, 140);
  draw_line(d, 20, 20, 20 + 100 / std::sqrt(2.0), 20 + 100 / std::sqrt(2.0), 4, {0, 0, 0});
  CHECK(std::abs(ink(d) - a) < 0.03 * a);
}

TEST_CASE("draw: rectangles fill exactly their pixels", "[io][draw]") {
  Image img(20, 20);
  fill_rect(img, 2, 3, 7, 9, {0, 0, 0});
  CHECK(ink(img) == Approx(5 * 6));
  Image o(20, 20);
  draw_rect(o, 0, 0, 10, 10, {0, 0, 0});
  CHECK(ink(o) == Approx(36));
}

TEST_CASE("draw: text is the 5x7 font, scaled, with the advertised width", "[io][draw]") {
  CHECK(text_width("", 1) == 0);
  CHECK(text_width("ab", 1) == 11);
  CHECK(text_width("ab", 3) == 33);
  Image img(20, 12);
  draw_text(img, 1, 1, "I", {0, 0, 0}, 1);
  CHECK(ink(img) == Approx(7 + 2 + 2));  // the stem plus the serifs
  // Every glyph the labels need has ink (a missing one would be a blank cell).
  for (char c : std::string("0123456789.,-+:/()%=abcxyzABCXYZ")) {
    Image g(8, 10);
    draw_text(g, 1, 1, std::string(1, c), {0, 0, 0});
    INFO(c);
    CHECK(ink(g) >= 2);
  }
  // Scale 2 has four times the ink; everything stays inside the text box.
  Image a(40, 20), b(40, 20);
  draw_text(a, 0, 0, "8%", {0, 0, 0}, 1);
  draw_text(b, 0, 0, "8%", {0, 0, 0}, 2);
  CHECK(ink(b) == Approx(4 * ink(a)));
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x)
      if (x >= text_width("8%", 2) || y >= text_height(2)) CHECK(b.at(x, y) == Rgb{255, 255, 255});
  // Vertical text has the same ink, turned.
  Image v(20, 40);
  draw_text_vertical(v, 10, 20, "8%", {0, 0, 0}, 1);
  CHECK(ink(v) == Approx(ink(a)));
}

TEST_CASE("draw: colormaps hit their reference colours", "[io][draw]") {
  CHECK(near(viridis(0.0), {68, 1, 84}, 3));
  CHECK(near(viridis(0.5), {33, 145, 140}, 3));
  CHECK(near(viridis(1.0), {253, 231, 37}, 5));  // the fit is off most at the yellow end
  CHECK(viridis(-1) == viridis(0));
  CHECK(viridis(NAN) == viridis(0));
  // Viridis gets monotonically lighter.
  double last = -1;
  for (int k = 0; k <= 50; ++k) {
    const Rgb c = viridis(k / 50.0);
    const double lum = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    CHECK(lum > last);
    last = lum;
  }
  // Turbo (polynomial fit): dark ends, blue low, bright green-yellow middle, red high.
  const auto lum = [](Rgb c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; };
  CHECK(lum(turbo(0.0)) < 60);
  CHECK(lum(turbo(1.0)) < 60);
  CHECK(lum(turbo(0.5)) > 200);
  CHECK(turbo(0.1).b > 180);
  CHECK(turbo(0.1).b > turbo(0.1).r);
  CHECK(turbo(0.5).g > 230);
  CHECK(turbo(0.9).r > 150);
  CHECK(turbo(0.9).b < 40);
  CHECK(coolwarm(0.5) == Rgb{221, 221, 221});
  CHECK(coolwarm(0.0).b > coolwarm(0.0).r);
  CHECK(coolwarm(1.0).r > coolwarm(1.0).b);
  CHECK(category(0) == category(10));
  CHECK(!(category(0) == category(1)));
}

TEST_CASE("draw: colour bar runs from vmin at the bottom to vmax at the top", "[io][draw]") {
  Image img(120, 140);
  draw_colorbar(img, 10, 20, 12, 100, viridis, 0.0, 2.5, "v (m/s)");
  CHECK(near(img.at(15, 20), viridis(1.0), 1));
  CHECK(near(img.at(15, 119), viridis(0.0), 1));
  // Labels to the right of the bar.
  bool label = false;
  for (int x = 25; x < 120; ++x) label = label || !(img.at(x, 23) == Rgb{255, 255, 255});
  CHECK(label);
}

TEST_CASE("snapshot: particles land where the view puts them, front layer on top", "[io][snapshot]") {
  burden::Particles<burden::type_list<>> p;
  // Same x-y, the nearer one (larger z) added first: only sorting by z shows it on top.
  p.push_back({0.05, 0.02, 0.01}, {}, {}, 0.005, 1, false, 0, 0);
  p.push_back({0.05, 0.02, 0.00}, {}, {}, 0.008, 1, false, 0, 1);
  p.push_back({0.01, 0.08, 0.00}, {}, {}, 0.004, 1, false, 0, 2);
  const Rgb red{220, 0, 0}, blue{0, 0, 220}, green{0, 160, 0};
  SnapshotStyle st;
  st.view = {0, 0, 0.1, 0.1};
  st.pixels_per_metre = 1000;  // 100 x 100 px canvas
  st.outline_px = 0;
  st.text_scale = 1;
  const Image img = render_snapshot(p, [&](std::size_t i) { return i == 0 ? red : (i == 1 ? blue : green); }, st);
  const int pad = 6;  // margin of text_scale 1, no title
  const auto canvas = [&](double x, double y) {  // metres -> image pixel
    return img.at(pad + static_cast<int>(x * 1000), pad + static_cast<int>((0.1 - y) * 1000));
  };
  CHECK(canvas(0.05, 0.02) == red);     // front disc covers the back one's centre
  CHECK(canvas(0.0565, 0.02) == blue);  // back disc's ring is still visible
  CHECK(canvas(0.01, 0.08) == green);   // y up: high y is near the top of the picture
  CHECK(canvas(0.09, 0.09) == Rgb{255, 255, 255});
  CHECK(img.width() == 100 + 2 * pad);
  CHECK(img.height() == 100 + 2 * pad);
}

TEST_CASE("snapshot: walls, title and colour bar", "[io][snapshot]") {
  burden::Particles<burden::type_list<>> p;  // no particles at all is fine
  burden::Walls w;
  w.add(burden::PlaneWall{{0, 0.03, 0}, {0, 1, 0}, 0});                      // horizontal line y = 0.03
  w.add(burden::PolylineWall{{{0.07, 0.0}, {0.07, 0.1}}, 0});                // vertical line x = 0.07
  w.add(burden::PlaneWall{{0, 0, 0.01}, {0, 0, 1}, 0});                      // faces the viewer: not drawn
  SnapshotStyle st;
  st.view = {0, 0, 0.1, 0.1};
  st.pixels_per_metre = 1000;
  st.text_scale = 1;
  st.wall_width_px = 3;
  const Image plain = render_snapshot(p, [](std::size_t) { return Rgb{}; }, st, &w);
  const int pad = 6;
  CHECK(plain.at(pad + 20, pad + 70) == st.wall_colour);  // on y = 0.03
  CHECK(plain.at(pad + 70, pad + 20) == st.wall_colour);  // on x = 0.07
  CHECK(plain.at(pad + 20, pad + 20) == st.background);

  st.title = "Title";
  st.colorbar = ColorBarSpec{viridis, 0, 1, "phi"};
  const Image full = render_snapshot(p, [](std::size_t) { return Rgb{}; }, st, &w);
  CHECK(full.width() > plain.width());   // room for the bar and its labels
  CHECK(full.height() > plain.height()); // room for the title
  SnapshotStyle flat;
  flat.view = {0, 0, 0, 1};  // zero width
  CHECK_THROWS_AS(render_snapshot(p, [](std::size_t) { return Rgb{}; }, flat), std::invalid_argument);
}
