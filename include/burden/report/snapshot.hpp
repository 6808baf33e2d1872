// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::io: a picture of the particles seen along z (x right, y up), with walls, a title and a
// colour bar, as an Image or a PNG. Positions and the view are in metres (SI); pixels only inside.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../boundary/walls.hpp"
#include "../core/vec3.hpp"
#include "draw.hpp"
#include "png.hpp"

namespace burden::io {

/// The part of the x-y plane to show, m.
struct ViewRect {
  double x_min = 0, y_min = 0, x_max = 1, y_max = 1;
};

/// A colour bar beside the picture: `map` takes t in [0, 1], labels show vmin and vmax.
struct ColorBarSpec {
  std::function<Rgb(double)> map = viridis;
  double vmin = 0, vmax = 1;
  std::string label;  ///< the quantity and its unit, e.g. "|v| (m/s)"
};

struct SnapshotStyle {
  ViewRect view;
  double pixels_per_metre = 1000;  ///< px/m; the picture is (x_max - x_min) * this wide
  std::string title;
  std::optional<ColorBarSpec> colorbar;
  bool draw_walls = true;
  Rgb background{255, 255, 255};
  Rgb wall_colour{35, 35, 35};
  double wall_width_px = 2.5;
  double outline_px = -1;  ///< dark rim on each disc; < 0: automatic (thin, only on big discs)
  int text_scale = 2;      ///< font pixel size of the title and colour-bar labels
};

namespace detail {

/// Canvas pixel coordinates of a point in metres (y flipped: y up in the world, down in images).
struct ViewMap {
  double x_min, y_max, ppm;
  double px(double x) const noexcept { return (x - x_min) * ppm; }
  double py(double y) const noexcept { return (y_max - y) * ppm; }
};

inline void draw_walls(Image& canvas, const Walls& walls, const ViewMap& m, const ViewRect& v,
                       Rgb c, double width) {
  const double cx = 0.5 * (v.x_min + v.x_max), cy = 0.5 * (v.y_min + v.y_max);
  const double diag = std::hypot(v.x_max - v.x_min, v.y_max - v.y_min);
  for (const PlaneWall& p : walls.planes()) {
    const double nl = std::hypot(p.normal.x, p.normal.y);
    if (nl < 1e-12 * norm(p.normal)) continue;  // a plane facing z lies in the picture: not a line
    // The plane's trace in x-y runs along (-ny, nx); long enough to cross the whole view.
    const double dx = -p.normal.y / nl, dy = p.normal.x / nl;
    const double L = std::hypot(p.point.x - cx, p.point.y - cy) + diag;
    draw_line(canvas, m.px(p.point.x - L * dx), m.py(p.point.y - L * dy), m.px(p.point.x + L * dx),
              m.py(p.point.y + L * dy), width, c);
  }
  for (const Walls::Segment& s : walls.segments())
    draw_line(canvas, m.px(s.ax), m.py(s.ay), m.px(s.bx), m.py(s.by), width, c);
}

}  // namespace detail

/// Render the particles: `colour(i)` returns the Rgb of particle slot i. Particles are drawn in
/// increasing z, so the layer nearest the viewer (largest z) ends on top. Pass walls (or nullptr)
/// to draw them as dark lines over the particles.
template <class P, class ColourFn>
Image render_snapshot(const P& particles, ColourFn&& colour, const SnapshotStyle& style,
                      const Walls* walls = nullptr) {
  const ViewRect& v = style.view;
  if (!(v.x_max > v.x_min) || !(v.y_max > v.y_min) || !(style.pixels_per_metre > 0))
    throw std::invalid_argument("burden::io::render_snapshot: empty view or pixels_per_metre <= 0");
  const double wd = std::ceil((v.x_max - v.x_min) * style.pixels_per_metre);
  const double hd = std::ceil((v.y_max - v.y_min) * style.pixels_per_metre);
  if (wd > 16384 || hd > 16384)
    throw std::invalid_argument("burden::io::render_snapshot: picture larger than 16384 px; lower "
                                "pixels_per_metre");
  const int W = std::max(1, static_cast<int>(wd)), H = std::max(1, static_cast<int>(hd));

  // Particles and walls go on their own canvas, so nothing spills into the title or the bar.
  Image canvas(W, H, style.background);
  const detail::ViewMap m{v.x_min, v.y_max, style.pixels_per_metre};
  const std::size_t n = particles.x.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return particles.x[a].z < particles.x[b].z; });
  for (std::size_t i : order) {
    const Vec3& x = particles.x[i];
    const double r = particles.radius[i] * style.pixels_per_metre;
    const Rgb c = colour(i);
    const double rim = style.outline_px >= 0 ? style.outline_px : (r >= 4 ? std::min(1.0, 0.1 * r) : 0.0);
    fill_disc_outlined(canvas, m.px(x.x), m.py(x.y), r, c, darker(c, 0.55), rim);
  }
  if (walls && style.draw_walls)
    detail::draw_walls(canvas, *walls, m, v, style.wall_colour, style.wall_width_px);

  // Layout: margin, title band on top, colour bar column on the right.
  const int s = std::max(1, style.text_scale);
  const int pad = 6 * s;
  const int top = style.title.empty() ? pad : text_height(s) + 2 * pad;
  int right = pad;
  if (style.colorbar) {
    // Bar (6 s) + gap (3 s) + the wider number, or the label above the bar if that is wider.
    const int numbers = std::max(text_width(format_number(style.colorbar->vmin), s),
                                 text_width(format_number(style.colorbar->vmax), s));
    right = 2 * pad + std::max(9 * s + numbers, text_width(style.colorbar->label, s)) + pad;
  }
  Image img(pad + W + right, top + H + pad, style.background);
  const int ox = pad, oy = top;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) img.set(ox + x, oy + y, canvas.at(x, y));
  draw_rect(img, ox - 1, oy - 1, ox + W + 1, oy + H + 1, {120, 120, 120});
  if (!style.title.empty()) draw_label(img, ox, top / 2, style.title, {0, 0, 0}, s);
  if (style.colorbar) {
    const ColorBarSpec& cb = *style.colorbar;
    // Leave room above the bar for its label, and keep it at most 300 px tall.
    const int label_h = cb.label.empty() ? 0 : text_height(s) + 4 * s;
    const int bh = std::max(20, std::min(H - label_h, 300));
    draw_colorbar(img, ox + W + 2 * pad, oy + label_h, 6 * s, bh, cb.map, cb.vmin, cb.vmax, cb.label,
                  {0, 0, 0}, s);
  }
  return img;
}

/// render_snapshot, then write_png.
template <class P, class ColourFn>
void write_snapshot(const std::string& path, const P& particles, ColourFn&& colour,
                    const SnapshotStyle& style, const Walls* walls = nullptr) {
  write_png(path, render_snapshot(particles, std::forward<ColourFn>(colour), style, walls));
}

/// Colour by a scalar through a colormap: t = (value(i) - vmin) / (vmax - vmin).
template <class ValueFn, class Map = Rgb (*)(double)>
auto colour_by(ValueFn value, double vmin, double vmax, Map map = viridis) {
  const double span = vmax > vmin ? vmax - vmin : 1.0;
  return [value, vmin, span, map](std::size_t i) { return map((value(i) - vmin) / span); };
}

}  // namespace burden::io
