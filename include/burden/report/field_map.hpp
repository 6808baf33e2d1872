// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::io: maps of 2-D cell fields as PNG: a scalar through a colour map (with a colour bar
// and ticked axes in metres), the same with velocity arrows over it (quiver), and a categorical map
// (e.g. flow zones) with a legend. The grid is nx x ny cells over [x_min, x_max] x [y_min, y_max]
// (m), values in cell order i + nx j with row j = 0 at y_min (drawn at the bottom). Cells are drawn
// flat, as the cell averages they are; NaN cells get the no-data colour.
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "../core/vec3.hpp"
#include "draw.hpp"
#include "plot.hpp"
#include "png.hpp"

namespace burden::io {

/// nx x ny cells over [x_min, x_max] x [y_min, y_max], m.
struct FieldGrid {
  int nx = 1, ny = 1;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;

  std::size_t size() const noexcept { return std::size_t(nx) * std::size_t(ny); }
  double dx() const noexcept { return (x_max - x_min) / nx; }
  double dy() const noexcept { return (y_max - y_min) / ny; }
  void validate() const {
    if (nx < 1 || ny < 1 || !(x_max > x_min) || !(y_max > y_min) || !std::isfinite(x_max - x_min) ||
        !std::isfinite(y_max - y_min))
      throw std::invalid_argument("burden::io::FieldGrid: needs nx, ny >= 1 and x_max > x_min, y_max > y_min");
  }
};

struct FieldMapStyle {
  std::string title;
  std::string label;                  ///< colour bar (or legend) title: the quantity and unit, e.g. "|u| (m/s)"
  std::string x_label = "x (m)", y_label = "y (m)";
  std::function<Rgb(double)> map = viridis;  ///< t in [0, 1]
  std::optional<double> vmin, vmax;   ///< colour range; default: the range of the finite values
  double pixels_per_metre = 0;        ///< 0: the longer side of the map gets about 720 px
  int text_scale = 2;                 ///< font pixel size
  Rgb no_data{205, 205, 205};         ///< NaN cells (or categories out of range)
  Rgb background{255, 255, 255};
  bool cell_lines = false;            ///< thin lines between the cells
};

struct QuiverStyle {
  int stride = 1;            ///< an arrow in every stride-th cell along x and y
  double scale = 0;          ///< arrow length per speed, m per (m/s); 0: the fastest arrow is 0.9 stride cells
  Rgb colour{0, 0, 0};
  Rgb halo{255, 255, 255};   ///< a rim round each arrow, so it reads on dark and light cells
  double width = 1.5;        ///< px
  std::string unit = "m/s";  ///< of the key's reference arrow
  bool key = true;           ///< a reference arrow under the colour bar
};

/// One class of a categorical map.
struct Category {
  std::string name;
  Rgb colour;
};

namespace detail {

/// The layout of a map: plot area, axes and a panel on the right for a colour bar or a legend.
struct MapFrame {
  int W = 0, H = 0;        ///< plot area, px
  int left = 0, top = 0;   ///< its top-left corner in the image
  int panel_x = 0;         ///< left edge of the right-hand panel
  double ppm = 0;          ///< px per metre
  FieldGrid g;
  /// Plot-area pixel coordinates of a point in metres (y up in the world, down in the image).
  double px(double x) const noexcept { return (x - g.x_min) / (g.x_max - g.x_min) * W; }
  double py(double y) const noexcept { return H - (y - g.y_min) / (g.y_max - g.y_min) * H; }
};

/// Draw the frame around `canvas` (the plot area), the ticks in metres, the axis titles and the
/// title; the caller draws its panel (panel_w x panel_h) at (f.panel_x, f.top).
inline Image frame_map(const Image& canvas, MapFrame& f, const FieldMapStyle& st, int panel_w, int panel_h) {
  const int s = std::max(1, st.text_scale);
  const Rgb ink{0, 0, 0};
  const int th = text_height(s), pad = 6 * s, tick = 3 * s;
  double xl = f.g.x_min, xh = f.g.x_max, yl = f.g.y_min, yh = f.g.y_max;
  const std::vector<Tick> xt = linear_ticks(xl, xh, std::max(2, f.W / (40 * s)), false);
  const std::vector<Tick> yt = linear_ticks(yl, yh, std::max(2, f.H / (30 * s)), false);
  int ytw = 0;
  for (const Tick& t : yt) ytw = std::max(ytw, text_width(t.label, s));
  f.left = pad + (st.y_label.empty() ? 0 : th + pad) + ytw + tick + 2 * s;
  f.top = st.title.empty() ? pad + th : th + 3 * pad;
  const int bottom = tick + 2 * s + th + (st.x_label.empty() ? 0 : th + 2 * pad) + pad;
  const int xtw = xt.empty() ? 0 : text_width(xt.back().label, s) / 2;
  f.panel_x = f.left + f.W + std::max(2 * pad, xtw + pad);
  const int width = f.panel_x + panel_w + 2 * pad;
  const int height = std::max(f.top + f.H + bottom, f.top + panel_h + pad);
  const int title_w = text_width(st.title, s) + 2 * pad;
  Image img(std::max(width, title_w), height, st.background);
  for (int y = 0; y < f.H; ++y)
    for (int x = 0; x < f.W; ++x) img.set(f.left + x, f.top + y, canvas.at(x, y));
  draw_rect(img, f.left - 1, f.top - 1, f.left + f.W + 1, f.top + f.H + 1, ink);
  for (const Tick& t : xt) {
    const int x = f.left + std::min(f.W - 1, static_cast<int>(std::round(f.px(t.value))));
    fill_rect(img, x, f.top + f.H, x + 1, f.top + f.H + tick, ink);
    draw_text(img, x - text_width(t.label, s) / 2, f.top + f.H + tick + 2 * s, t.label, ink, s);
  }
  for (const Tick& t : yt) {
    const int y = f.top + std::min(f.H - 1, static_cast<int>(std::round(f.py(t.value))));
    fill_rect(img, f.left - tick, y, f.left, y + 1, ink);
    draw_label(img, f.left - tick - 2 * s, y, t.label, ink, s, Align::right);
  }
  if (!st.title.empty()) draw_label(img, pad, pad + th / 2, st.title, ink, s);
  if (!st.x_label.empty())
    draw_label(img, f.left + f.W / 2, f.top + f.H + tick + 2 * s + th + pad + th / 2, st.x_label, ink, s, Align::center);
  if (!st.y_label.empty()) draw_text_vertical(img, pad + th / 2, f.top + f.H / 2, st.y_label, ink, s);
  return img;
}

inline MapFrame map_frame(const FieldGrid& g, const FieldMapStyle& st) {
  g.validate();
  const double lx = g.x_max - g.x_min, ly = g.y_max - g.y_min;
  MapFrame f;
  f.g = g;
  f.ppm = st.pixels_per_metre > 0 ? st.pixels_per_metre : 720.0 / std::max(lx, ly);
  const double wd = std::round(lx * f.ppm), hd = std::round(ly * f.ppm);
  if (!(wd <= 8192 && hd <= 8192))
    throw std::invalid_argument("burden::io: field map larger than 8192 px; lower pixels_per_metre");
  f.W = std::max(1, static_cast<int>(wd));
  f.H = std::max(1, static_cast<int>(hd));
  return f;
}

/// The plot area with each cell in colour(c) (c = i + nx j), optional cell lines.
template <class ColourOf>
Image paint_cells(const MapFrame& f, const FieldMapStyle& st, ColourOf&& colour) {
  Image canvas(f.W, f.H, st.background);
  const FieldGrid& g = f.g;
  std::vector<Rgb> c(g.size());
  for (std::size_t k = 0; k < c.size(); ++k) c[k] = colour(k);
  for (int y = 0; y < f.H; ++y) {
    const int j = g.ny - 1 - std::min(g.ny - 1, static_cast<int>((y + 0.5) * g.ny / f.H));
    for (int x = 0; x < f.W; ++x) {
      const int i = std::min(g.nx - 1, static_cast<int>((x + 0.5) * g.nx / f.W));
      canvas.set(x, y, c[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)]);
    }
  }
  if (st.cell_lines) {
    const Rgb line{255, 255, 255};
    for (int i = 1; i < g.nx; ++i) {
      const int x = static_cast<int>(std::round(double(i) * f.W / g.nx));
      fill_rect(canvas, x, 0, x + 1, f.H, line, 0.35);
    }
    for (int j = 1; j < g.ny; ++j) {
      const int y = static_cast<int>(std::round(double(j) * f.H / g.ny));
      fill_rect(canvas, 0, y, f.W, y + 1, line, 0.35);
    }
  }
  return canvas;
}

/// The colour range: the style's, else the finite values' (widened when flat).
inline void value_range(std::span<const double> v, const FieldMapStyle& st, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (double x : v)
    if (std::isfinite(x)) { lo = std::min(lo, x); hi = std::max(hi, x); }
  if (!(lo <= hi)) { lo = 0.0; hi = 1.0; }
  if (st.vmin) lo = *st.vmin;
  if (st.vmax) hi = *st.vmax;
  if (!(hi > lo)) {
    const double d = lo == 0.0 ? 1.0 : 0.05 * std::abs(lo);
    lo -= d;
    hi += d;
  }
}

/// Width and height of a ticked colour bar's panel (bar, ticks, labels, title above).
inline void colorbar_size(double lo, double hi, const std::string& label, int s, int bar_h, int& w, int& h) {
  double a = lo, b = hi;
  int lw = 0;
  for (const Tick& t : linear_ticks(a, b, std::max(2, bar_h / (25 * s)), false)) lw = std::max(lw, text_width(t.label, s));
  w = std::max(6 * s + 3 * s + 2 * s + lw, text_width(label, s));
  h = (label.empty() ? 0 : text_height(s) * 3 / 2 + 4 * s) + bar_h + text_height(s);
}

/// A vertical colour bar with ticks at round values, its title above; top-left at (x, y).
/// Returns the y below it.
template <class Map>
int draw_colorbar_ticked(Image& img, int x, int y, int bar_h, Map&& map, double lo, double hi,
                         const std::string& label, int s) {
  const Rgb ink{0, 0, 0};
  const int th = text_height(s), bw = 6 * s;
  if (!label.empty()) {
    draw_label(img, x, y + th / 2, label, ink, s);
    y += th * 3 / 2 + 4 * s;  // clear of the top tick's label, centred on the bar's top
  }
  for (int j = 0; j < bar_h; ++j) {
    const double t = 1.0 - (j + 0.5) / bar_h;
    fill_rect(img, x, y + j, x + bw, y + j + 1, map(t));
  }
  draw_rect(img, x - 1, y - 1, x + bw + 1, y + bar_h + 1, ink);
  double a = lo, b = hi;
  for (const Tick& t : linear_ticks(a, b, std::max(2, bar_h / (25 * s)), false)) {
    const int ty = y + static_cast<int>(std::round((1.0 - (t.value - lo) / (hi - lo)) * (bar_h - 1)));
    fill_rect(img, x + bw, ty, x + bw + 3 * s, ty + 1, ink);
    draw_label(img, x + bw + 5 * s, ty, t.label, ink, s);
  }
  return y + bar_h + th;
}

/// A round number at most v (1, 2 or 5 times a power of ten), for a reference arrow.
inline double round_down_125(double v) {
  if (!(v > 0) || !std::isfinite(v)) return 0.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  const double m = v / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

/// An arrow from (xa, ya) to (xb, yb), px, with a two-stroke head.
inline void draw_arrow(Image& img, double xa, double ya, double xb, double yb, double width, Rgb c) {
  const double ex = xb - xa, ey = yb - ya, l = std::hypot(ex, ey);
  if (!(l > 0)) return;
  const double ux = ex / l, uy = ey / l, hl = std::min(0.45 * l, 3.0 + 2.0 * width);
  const double ca = std::cos(0.5), sa = std::sin(0.5);  // head strokes 29 degrees off the shaft
  draw_line(img, xa, ya, xb, yb, width, c);
  draw_line(img, xb, yb, xb - hl * (ca * ux - sa * uy), yb - hl * (sa * ux + ca * uy), width, c);
  draw_line(img, xb, yb, xb - hl * (ca * ux + sa * uy), yb - hl * (-sa * ux + ca * uy), width, c);
}

inline void require_size(const char* who, const char* what, std::size_t n, std::size_t want) {
  if (n != want)
    throw std::invalid_argument(std::string("burden::io::") + who + ": " + what + " has " + std::to_string(n) +
                                " values for " + std::to_string(want) + " cells");
}

}  // namespace detail

/// A scalar field as a colour map with a ticked colour bar. values: one per cell (NaN: no data).
/// Throws std::invalid_argument for a bad grid or the wrong number of values.
inline Image render_field_map(const FieldGrid& g, std::span<const double> values, const FieldMapStyle& st) {
  detail::MapFrame f = detail::map_frame(g, st);
  detail::require_size("render_field_map", "values", values.size(), g.size());
  double lo, hi;
  detail::value_range(values, st, lo, hi);
  const auto& map = st.map ? st.map : std::function<Rgb(double)>(viridis);
  const Image canvas = detail::paint_cells(f, st, [&](std::size_t c) {
    return std::isnan(values[c]) ? st.no_data : map((values[c] - lo) / (hi - lo));
  });
  const int s = std::max(1, st.text_scale);
  const int bar_h = std::clamp(f.H - 6 * text_height(s), 40, 320);
  int pw, ph;
  detail::colorbar_size(lo, hi, st.label, s, bar_h, pw, ph);
  Image img = detail::frame_map(canvas, f, st, pw, ph);
  detail::draw_colorbar_ticked(img, f.panel_x, f.top, bar_h, map, lo, hi, st.label, s);
  return img;
}

/// A scalar field (colour) with a vector field over it (arrows of the x-y components, centred on
/// the cells; NaN or zero vectors get none) and a key arrow under the colour bar.
inline Image render_quiver_map(const FieldGrid& g, std::span<const double> values, std::span<const Vec3> vectors,
                               const FieldMapStyle& st, const QuiverStyle& q = {}) {
  detail::MapFrame f = detail::map_frame(g, st);
  detail::require_size("render_quiver_map", "values", values.size(), g.size());
  detail::require_size("render_quiver_map", "vectors", vectors.size(), g.size());
  if (q.stride < 1) throw std::invalid_argument("burden::io::render_quiver_map: stride must be >= 1");
  double lo, hi;
  detail::value_range(values, st, lo, hi);
  const auto& map = st.map ? st.map : std::function<Rgb(double)>(viridis);
  Image canvas = detail::paint_cells(f, st, [&](std::size_t c) {
    return std::isnan(values[c]) ? st.no_data : map((values[c] - lo) / (hi - lo));
  });
  // arrows: the cells on the stride, from the middle outwards so the pattern is centred
  const int i0 = (g.nx - 1) % q.stride / 2, j0 = (g.ny - 1) % q.stride / 2;
  double vmax = 0.0;
  for (int j = j0; j < g.ny; j += q.stride)
    for (int i = i0; i < g.nx; i += q.stride) {
      const Vec3& v = vectors[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)];
      const double sp = std::hypot(v.x, v.y);
      if (std::isfinite(sp)) vmax = std::max(vmax, sp);
    }
  const double cell = std::min(g.dx(), g.dy()) * q.stride;
  const double scale = q.scale > 0 ? q.scale : (vmax > 0 ? 0.9 * cell / vmax : 0.0);  // m per (m/s)
  for (int pass = 0; pass < 2; ++pass)
    for (int j = j0; j < g.ny; j += q.stride)
      for (int i = i0; i < g.nx; i += q.stride) {
        const Vec3& v = vectors[std::size_t(j) * std::size_t(g.nx) + std::size_t(i)];
        if (!std::isfinite(v.x) || !std::isfinite(v.y)) continue;
        const double cx = f.px(g.x_min + (i + 0.5) * g.dx()), cy = f.py(g.y_min + (j + 0.5) * g.dy());
        const double ax = 0.5 * scale * v.x * f.ppm, ay = -0.5 * scale * v.y * f.ppm;
        if (std::hypot(ax, ay) < 0.5) continue;  // under a pixel long: no arrow
        if (pass == 0) detail::draw_arrow(canvas, cx - ax, cy - ay, cx + ax, cy + ay, q.width + 2.0, q.halo);
        else detail::draw_arrow(canvas, cx - ax, cy - ay, cx + ax, cy + ay, q.width, q.colour);
      }
  const int s = std::max(1, st.text_scale);
  const int bar_h = std::clamp(f.H - 12 * text_height(s), 40, 320);
  int pw, ph;
  detail::colorbar_size(lo, hi, st.label, s, bar_h, pw, ph);
  const double ref = detail::round_down_125(vmax);
  const std::string key = format_number(ref) + " " + q.unit;
  const double key_px = scale * ref * f.ppm;
  const bool with_key = q.key && ref > 0 && key_px >= 1.0;
  if (with_key) {
    pw = std::max({pw, static_cast<int>(key_px) + 4 * s, text_width(key, s), text_width("arrows:", s)});
    ph += 4 * text_height(s) + 16 * s;
  }
  Image img = detail::frame_map(canvas, f, st, pw, ph);
  int y = detail::draw_colorbar_ticked(img, f.panel_x, f.top, bar_h, map, lo, hi, st.label, s);
  if (with_key) {
    const int th = text_height(s);
    y += 3 * th;
    draw_label(img, f.panel_x, y, "arrows:", {0, 0, 0}, s);
    y += th + 6 * s;
    const double xa = f.panel_x + s, xb = xa + key_px;
    detail::draw_arrow(img, xa, y, xb, y, q.width + 2.0, q.halo);
    detail::draw_arrow(img, xa, y, xb, y, q.width, q.colour);
    y += th + 2 * s;
    draw_label(img, f.panel_x, y, key, {0, 0, 0}, s);
  }
  return img;
}

/// A categorical map: value k in cell c is drawn in categories[k].colour (out of range: no data),
/// with a legend of the categories (and st.label as its title).
inline Image render_category_map(const FieldGrid& g, std::span<const int> values, std::span<const Category> categories,
                                 const FieldMapStyle& st) {
  detail::MapFrame f = detail::map_frame(g, st);
  detail::require_size("render_category_map", "values", values.size(), g.size());
  const Image canvas = detail::paint_cells(f, st, [&](std::size_t c) {
    const int k = values[c];
    return k >= 0 && std::size_t(k) < categories.size() ? categories[std::size_t(k)].colour : st.no_data;
  });
  const int s = std::max(1, st.text_scale), th = text_height(s), row = th + 6 * s, sw = 10 * s;
  int pw = text_width(st.label, s), ph = st.label.empty() ? 0 : th + 6 * s;
  for (const Category& c : categories) pw = std::max(pw, sw + 4 * s + text_width(c.name, s));
  ph += static_cast<int>(categories.size()) * row;
  Image img = detail::frame_map(canvas, f, st, pw, ph);
  int y = f.top;
  if (!st.label.empty()) {
    draw_label(img, f.panel_x, y + th / 2, st.label, {0, 0, 0}, s);
    y += th + 6 * s;
  }
  for (const Category& c : categories) {
    const int yc = y + th / 2;
    fill_rect(img, f.panel_x, yc - sw / 2, f.panel_x + sw, yc - sw / 2 + sw, c.colour);
    draw_rect(img, f.panel_x, yc - sw / 2, f.panel_x + sw, yc - sw / 2 + sw, {90, 90, 90});
    draw_label(img, f.panel_x + sw + 4 * s, yc, c.name, {0, 0, 0}, s);
    y += row;
  }
  return img;
}

/// render_field_map, then write_png (throws std::runtime_error naming the path on failure).
inline void write_field_map(const std::string& path, const FieldGrid& g, std::span<const double> values,
                            const FieldMapStyle& st) {
  write_png(path, render_field_map(g, values, st));
}
inline void write_quiver_map(const std::string& path, const FieldGrid& g, std::span<const double> values,
                             std::span<const Vec3> vectors, const FieldMapStyle& st, const QuiverStyle& q = {}) {
  write_png(path, render_quiver_map(g, values, vectors, st, q));
}
inline void write_category_map(const std::string& path, const FieldGrid& g, std::span<const int> values,
                               std::span<const Category> categories, const FieldMapStyle& st) {
  write_png(path, render_category_map(g, values, categories, st));
}

}  // namespace burden::io
