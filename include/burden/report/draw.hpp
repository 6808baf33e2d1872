// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::io: raster drawing on an Image: anti-aliased discs and lines, rectangles, a 5x7 bitmap
// font, colormaps and a colour bar. Coordinates are pixels (x right, y down, pixel (i, j) covers
// [i, i+1) x [j, j+1)); physical units only enter through the labels the caller writes.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "png.hpp"

namespace burden::io {

// ---------------------------------------------------------------- shapes

/// Filled disc of radius r (px) centred at (cx, cy). Edge pixels get coverage r - d + 1/2
/// (clamped), which is a good area estimate: the disc's summed coverage matches pi r^2.
inline void fill_disc(Image& img, double cx, double cy, double r, Rgb c, double alpha = 1.0) {
  if (!(r > 0) || !std::isfinite(cx) || !std::isfinite(cy)) return;
  // Entirely off the image: return before any double -> int cast can overflow.
  if (cx + r + 1 < 0 || cy + r + 1 < 0 || cx - r - 1 > img.width() || cy - r - 1 > img.height()) return;
  if (r < 0.5) {
    // Sub-pixel disc: one pixel at its area's opacity, so tiny particles stay visible.
    img.blend(static_cast<int>(std::floor(cx)), static_cast<int>(std::floor(cy)), c,
              alpha * 3.14159265358979 * r * r);
    return;
  }
  const int x0 = std::max(0, static_cast<int>(std::floor(cx - r - 1)));
  const int x1 = std::min(img.width() - 1, static_cast<int>(std::ceil(cx + r + 1)));
  const int y0 = std::max(0, static_cast<int>(std::floor(cy - r - 1)));
  const int y1 = std::min(img.height() - 1, static_cast<int>(std::ceil(cy + r + 1)));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      const double cov = std::clamp(r - std::sqrt(dx * dx + dy * dy) + 0.5, 0.0, 1.0);
      if (cov > 0) img.blend(x, y, c, alpha * cov);
    }
}

/// Disc with an outline ring of width `outline` (px) in colour `edge`, so touching discs of the
/// same colour stay distinguishable.
inline void fill_disc_outlined(Image& img, double cx, double cy, double r, Rgb fill, Rgb edge,
                               double outline) {
  if (outline <= 0 || r <= outline) {
    fill_disc(img, cx, cy, r, outline > 0 ? edge : fill);
    return;
  }
  fill_disc(img, cx, cy, r, edge);
  fill_disc(img, cx, cy, r - outline, fill);
}

/// Line segment of the given width (px) with round caps, anti-aliased by distance to the segment.
inline void draw_line(Image& img, double xa, double ya, double xb, double yb, double width, Rgb c,
                      double alpha = 1.0) {
  if (img.width() == 0 || img.height() == 0) return;
  if (!std::isfinite(xa) || !std::isfinite(ya) || !std::isfinite(xb) || !std::isfinite(yb)) return;
  const double h = 0.5 * std::max(width, 0.0);
  // Clip to the image grown by the half width (Liang-Barsky), so a plane's trace or any very long
  // line costs no more than one across the picture and its squared length cannot overflow.
  {
    const double m = h + 2, dx = xb - xa, dy = yb - ya;
    double t0 = 0, t1 = 1;
    const double pq[4][2] = {{-dx, xa + m}, {dx, img.width() + m - xa}, {-dy, ya + m}, {dy, img.height() + m - ya}};
    for (const auto& e : pq) {
      if (e[0] == 0) {
        if (e[1] < 0) return;  // parallel to this edge and outside it
      } else {
        const double t = e[1] / e[0];
        if (e[0] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
      }
    }
    if (t0 > t1) return;
    const double ax = xa, ay = ya;
    xa = ax + t0 * dx;
    ya = ay + t0 * dy;
    xb = ax + t1 * dx;
    yb = ay + t1 * dy;
  }
  const double ex = xb - xa, ey = yb - ya, l2 = ex * ex + ey * ey;
  const double W = img.width(), H = img.height();  // clamp in double: no int overflow on long lines
  const int x0 = static_cast<int>(std::clamp(std::floor(std::min(xa, xb) - h - 1), 0.0, W));
  const int x1 = static_cast<int>(std::clamp(std::ceil(std::max(xa, xb) + h + 1), 0.0, W - 1));
  const int y0 = static_cast<int>(std::clamp(std::floor(std::min(ya, yb) - h - 1), 0.0, H));
  const int y1 = static_cast<int>(std::clamp(std::ceil(std::max(ya, yb) + h + 1), 0.0, H - 1));
  // Hairlines thinner than a pixel are drawn one pixel wide but fainter (keeps their "ink").
  const double eff = std::max(h, 0.5), fade = std::min(1.0, width);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5 - xa, py = y + 0.5 - ya;
      const double t = l2 > 0 ? std::clamp((px * ex + py * ey) / l2, 0.0, 1.0) : 0.0;
      const double dx = px - t * ex, dy = py - t * ey;
      const double cov = std::clamp(eff - std::sqrt(dx * dx + dy * dy) + 0.5, 0.0, 1.0);
      if (cov > 0) img.blend(x, y, c, alpha * cov * fade);
    }
}

/// Filled axis-aligned rectangle [x0, x1) x [y0, y1) in whole pixels.
inline void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c, double alpha = 1.0) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, img.width());
  y1 = std::min(y1, img.height());
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) img.blend(x, y, c, alpha);
}

/// Rectangle outline `thickness` pixels wide, drawn inside [x0, x1) x [y0, y1).
inline void draw_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c, int thickness = 1) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  fill_rect(img, x0, y0, x1, y0 + thickness, c);
  fill_rect(img, x0, y1 - thickness, x1, y1, c);
  fill_rect(img, x0, y0, x0 + thickness, y1, c);
  fill_rect(img, x1 - thickness, y0, x1, y1, c);
}

// ---------------------------------------------------------------- text

namespace detail {
/// Classic 5x7 font, ASCII 32..126: 5 columns per glyph, bit k of a column is row k (top = 0);
/// row 7 holds the descenders of g, j, p, q, y.
inline constexpr std::array<std::uint8_t, 95 * 5> font5x7 = {
    0x00, 0x00, 0x00, 0x00, 0x00,  // space
    0x00, 0x00, 0x5F, 0x00, 0x00,  // !
    0x00, 0x07, 0x00, 0x07, 0x00,  // "
    0x14, 0x7F, 0x14, 0x7F, 0x14,  // #
    0x24, 0x2A, 0x7F, 0x2A, 0x12,  // $
    0x23, 0x13, 0x08, 0x64, 0x62,  // %
    0x36, 0x49, 0x55, 0x22, 0x50,  // &
    0x00, 0x05, 0x03, 0x00, 0x00,  // '
    0x00, 0x1C, 0x22, 0x41, 0x00,  // (
    0x00, 0x41, 0x22, 0x1C, 0x00,  // )
    0x14, 0x08, 0x3E, 0x08, 0x14,  // *
    0x08, 0x08, 0x3E, 0x08, 0x08,  // +
    0x00, 0x50, 0x30, 0x00, 0x00,  // ,
    0x08, 0x08, 0x08, 0x08, 0x08,  // -
    0x00, 0x60, 0x60, 0x00, 0x00,  // .
    0x20, 0x10, 0x08, 0x04, 0x02,  // /
    0x3E, 0x51, 0x49, 0x45, 0x3E,  // 0
    0x00, 0x42, 0x7F, 0x40, 0x00,  // 1
    0x42, 0x61, 0x51, 0x49, 0x46,  // 2
    0x21, 0x41, 0x45, 0x4B, 0x31,  // 3
    0x18, 0x14, 0x12, 0x7F, 0x10,  // 4
    0x27, 0x45, 0x45, 0x45, 0x39,  // 5
    0x3C, 0x4A, 0x49, 0x49, 0x30,  // 6
    0x01, 0x71, 0x09, 0x05, 0x03,  // 7
    0x36, 0x49, 0x49, 0x49, 0x36,  // 8
    0x06, 0x49, 0x49, 0x29, 0x1E,  // 9
    0x00, 0x36, 0x36, 0x00, 0x00,  // :
    0x00, 0x56, 0x36, 0x00, 0x00,  // ;
    0x08, 0x14, 0x22, 0x41, 0x00,  // <
    0x14, 0x14, 0x14, 0x14, 0x14,  // =
    0x00, 0x41, 0x22, 0x14, 0x08,  // >
    0x02, 0x01, 0x51, 0x09, 0x06,  // ?
    0x32, 0x49, 0x79, 0x41, 0x3E,  // @
    0x7E, 0x11, 0x11, 0x11, 0x7E,  // A
    0x7F, 0x49, 0x49, 0x49, 0x36,  // B
    0x3E, 0x41, 0x41, 0x41, 0x22,  // C
    0x7F, 0x41, 0x41, 0x22, 0x1C,  // D
    0x7F, 0x49, 0x49, 0x49, 0x41,  // E
    0x7F, 0x09, 0x09, 0x09, 0x01,  // F
    0x3E, 0x41, 0x49, 0x49, 0x7A,  // G
    0x7F, 0x08, 0x08, 0x08, 0x7F,  // H
    0x00, 0x41, 0x7F, 0x41, 0x00,  // I
    0x20, 0x40, 0x41, 0x3F, 0x01,  // J
    0x7F, 0x08, 0x14, 0x22, 0x41,  // K
    0x7F, 0x40, 0x40, 0x40, 0x40,  // L
    0x7F, 0x02, 0x0C, 0x02, 0x7F,  // M
    0x7F, 0x04, 0x08, 0x10, 0x7F,  // N
    0x3E, 0x41, 0x41, 0x41, 0x3E,  // O
    0x7F, 0x09, 0x09, 0x09, 0x06,  // P
    0x3E, 0x41, 0x51, 0x21, 0x5E,  // Q
    0x7F, 0x09, 0x19, 0x29, 0x46,  // R
    0x46, 0x49, 0x49, 0x49, 0x31,  // S
    0x01, 0x01, 0x7F, 0x01, 0x01,  // T
    0x3F, 0x40, 0x40, 0x40, 0x3F,  // U
    0x1F, 0x20, 0x40, 0x20, 0x1F,  // V
    0x3F, 0x40, 0x38, 0x40, 0x3F,  // W
    0x63, 0x14, 0x08, 0x14, 0x63,  // X
    0x07, 0x08, 0x70, 0x08, 0x07,  // Y
    0x61, 0x51, 0x49, 0x45, 0x43,  // Z
    0x00, 0x7F, 0x41, 0x41, 0x00,  // [
    0x02, 0x04, 0x08, 0x10, 0x20,  // backslash
    0x00, 0x41, 0x41, 0x7F, 0x00,  // ]
    0x04, 0x02, 0x01, 0x02, 0x04,  // ^
    0x40, 0x40, 0x40, 0x40, 0x40,  // _
    0x00, 0x01, 0x02, 0x04, 0x00,  // `
    0x20, 0x54, 0x54, 0x54, 0x78,  // a
    0x7F, 0x48, 0x44, 0x44, 0x38,  // b
    0x38, 0x44, 0x44, 0x44, 0x20,  // c
    0x38, 0x44, 0x44, 0x48, 0x7F,  // d
    0x38, 0x54, 0x54, 0x54, 0x18,  // e
    0x08, 0x7E, 0x09, 0x01, 0x02,  // f
    0x18, 0xA4, 0xA4, 0xA4, 0x7C,  // g
    0x7F, 0x08, 0x04, 0x04, 0x78,  // h
    0x00, 0x44, 0x7D, 0x40, 0x00,  // i
    0x40, 0x80, 0x84, 0x7D, 0x00,  // j
    0x7F, 0x10, 0x28, 0x44, 0x00,  // k
    0x00, 0x41, 0x7F, 0x40, 0x00,  // l
    0x7C, 0x04, 0x18, 0x04, 0x78,  // m
    0x7C, 0x08, 0x04, 0x04, 0x78,  // n
    0x38, 0x44, 0x44, 0x44, 0x38,  // o
    0xFC, 0x24, 0x24, 0x24, 0x18,  // p
    0x18, 0x24, 0x24, 0x18, 0xFC,  // q
    0x7C, 0x08, 0x04, 0x04, 0x08,  // r
    0x48, 0x54, 0x54, 0x54, 0x20,  // s
    0x04, 0x3F, 0x44, 0x40, 0x20,  // t
    0x3C, 0x40, 0x40, 0x20, 0x7C,  // u
    0x1C, 0x20, 0x40, 0x20, 0x1C,  // v
    0x3C, 0x40, 0x30, 0x40, 0x3C,  // w
    0x44, 0x28, 0x10, 0x28, 0x44,  // x
    0x1C, 0xA0, 0xA0, 0xA0, 0x7C,  // y
    0x44, 0x64, 0x54, 0x4C, 0x44,  // z
    0x00, 0x08, 0x36, 0x41, 0x00,  // {
    0x00, 0x00, 0x7F, 0x00, 0x00,  // |
    0x00, 0x41, 0x36, 0x08, 0x00,  // }
    0x08, 0x04, 0x08, 0x10, 0x08,  // ~
};
}  // namespace detail

/// Glyph cell: 5x7 ink above the baseline (descenders one row below), one column of spacing;
/// all times `scale`.
constexpr int glyph_advance(int scale = 1) noexcept { return 6 * scale; }
constexpr int text_height(int scale = 1) noexcept { return 7 * scale; }
inline int text_width(std::string_view s, int scale = 1) noexcept {
  return s.empty() ? 0 : static_cast<int>(s.size()) * glyph_advance(scale) - scale;
}

/// Draw text with its top-left corner at (x, y); each font pixel becomes a scale x scale block.
/// Characters outside ASCII 32..126 are drawn as '?'.
namespace detail {
/// fn(col, row) for each set pixel of character ch's 5 x 7 glyph ('?' outside ASCII 32..126).
template <class Fn>
void for_each_glyph_pixel(char ch, Fn&& fn) {
  int code = static_cast<unsigned char>(ch);
  if (code < 32 || code > 126) code = '?';
  const std::size_t g = static_cast<std::size_t>(code - 32) * 5;
  for (int col = 0; col < 5; ++col) {
    const std::uint8_t bits = font5x7[g + static_cast<std::size_t>(col)];
    for (int row = 0; row < 8; ++row)
      if (bits & (1u << row)) fn(col, row);
  }
}
}  // namespace detail

inline void draw_text(Image& img, int x, int y, std::string_view s, Rgb c, int scale = 1) {
  for (char ch : s) {
    detail::for_each_glyph_pixel(ch, [&](int col, int row) {
      fill_rect(img, x + col * scale, y + row * scale, x + (col + 1) * scale, y + (row + 1) * scale, c);
    });
    x += glyph_advance(scale);
  }
}

enum class Align { left, center, right };

/// Draw text anchored horizontally at x (left / centre / right) and vertically centred on y.
inline void draw_label(Image& img, int x, int y, std::string_view s, Rgb c, int scale = 1,
                       Align align = Align::left) {
  const int w = text_width(s, scale);
  const int xl = align == Align::left ? x : (align == Align::center ? x - w / 2 : x - w);
  draw_text(img, xl, y - text_height(scale) / 2, s, c, scale);
}

/// Text rotated 90 degrees counter-clockwise (reads bottom to top, for y-axis titles), centred on
/// (x, y).
inline void draw_text_vertical(Image& img, int x, int y, std::string_view s, Rgb c, int scale = 1) {
  const int w = text_width(s, scale), h = text_height(scale);
  int base = y + w / 2;  // text starts at the bottom
  const int left = x - h / 2;
  for (char ch : s) {
    detail::for_each_glyph_pixel(ch, [&](int col, int row) {
      // (col, row) -> image (row, -col): glyph top faces left.
      const int px = left + row * scale, py = base - (col + 1) * scale;
      fill_rect(img, px, py, px + scale, py + scale, c);
    });
    base -= glyph_advance(scale);
  }
}

/// Compact number for labels: %.*g with the given significant digits.
inline std::string format_number(double v, int digits = 3) {
  char buf[32];
  if (v == 0) v = 0;  // no "-0"
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// ---------------------------------------------------------------- colours

namespace detail {
inline std::uint8_t unit_to_byte(double v) noexcept {
  return static_cast<std::uint8_t>(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5);
}
inline double clamp01(double t) noexcept { return std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.0; }
}  // namespace detail

/// Matplotlib's viridis (perceptually uniform, colour-blind safe), degree-6 polynomial fit
/// (error below 1/255 per channel). t in [0, 1] (clamped; NaN gives the t = 0 colour).
inline Rgb viridis(double t) noexcept {
  t = detail::clamp01(t);
  static constexpr double c[7][3] = {
      {0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
      {0.1050930431085774, 1.404613529898575, 1.384590162594685},
      {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
      {-4.634230498983486, -5.799100973351585, -19.33244095627987},
      {6.228269936347081, 14.17993336680509, 56.69055260068105},
      {4.776384997670288, -13.74514537774601, -65.35303263337234},
      {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
  double v[3];
  for (int k = 0; k < 3; ++k) {
    double s = c[6][k];
    for (int d = 5; d >= 0; --d) s = s * t + c[d][k];
    v[k] = s;
  }
  return {detail::unit_to_byte(v[0]), detail::unit_to_byte(v[1]), detail::unit_to_byte(v[2])};
}

/// Google's Turbo rainbow (polynomial approximation by its author): high contrast for speeds and
/// other sequential fields where fine differences matter more than uniformity.
inline Rgb turbo(double t) noexcept {
  t = detail::clamp01(t);
  static constexpr double r[6] = {0.13572138, 4.61539260, -42.66032258, 132.13108234, -152.94239396, 59.28637943};
  static constexpr double g[6] = {0.09140261, 2.19418839, 4.84296658, -14.18503333, 4.27729857, 2.82956604};
  static constexpr double b[6] = {0.10667330, 12.64194608, -60.58204836, 110.36276771, -89.90310912, 27.34824973};
  auto poly = [t](const double* a) {
    double s = a[5];
    for (int d = 4; d >= 0; --d) s = s * t + a[d];
    return s;
  };
  return {detail::unit_to_byte(poly(r)), detail::unit_to_byte(poly(g)), detail::unit_to_byte(poly(b))};
}

/// Diverging blue - light grey - red (after Moreland's cool-warm) for signed fields; t = 0.5 is 0.
inline Rgb coolwarm(double t) noexcept {
  t = detail::clamp01(t);
  static constexpr Rgb nodes[9] = {{59, 76, 192},   {98, 130, 234},  {141, 176, 254},
                                   {184, 208, 249}, {221, 221, 221}, {245, 196, 173},
                                   {244, 154, 123}, {222, 96, 77},   {180, 4, 38}};
  const double s = t * 8;
  const int k = std::min(7, static_cast<int>(s));
  return mix(nodes[k], nodes[k + 1], s - k);
}

/// Categorical palette (matplotlib tab10) for bands and series; index wraps around.
inline Rgb category(std::size_t i) noexcept {
  static constexpr Rgb tab10[10] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                    {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                                    {188, 189, 34},  {23, 190, 207}};
  return tab10[i % 10];
}

/// Scale a colour towards black (f < 1) for outlines and edges.
constexpr Rgb darker(Rgb c, double f = 0.6) noexcept { return mix({0, 0, 0}, c, f); }

/// A vertical colour bar in [x, x + w) x [y, y + h): vmax at the top, vmin at the bottom, labels
/// right of the bar and an optional title above it. `map` takes t in [0, 1].
template <class Map>
void draw_colorbar(Image& img, int x, int y, int w, int h, Map&& map, double vmin, double vmax,
                   std::string_view title = {}, Rgb text = {0, 0, 0}, int scale = 1) {
  if (h <= 1 || w <= 0) return;
  for (int j = 0; j < h; ++j) {
    const double t = 1.0 - static_cast<double>(j) / (h - 1);
    fill_rect(img, x, y + j, x + w, y + j + 1, map(t));
  }
  draw_rect(img, x - 1, y - 1, x + w + 1, y + h + 1, text);
  const int lx = x + w + 3 * scale;
  draw_label(img, lx, y + text_height(scale) / 2, format_number(vmax), text, scale);
  draw_label(img, lx, y + h - text_height(scale) / 2, format_number(vmin), text, scale);
  if (!title.empty()) draw_label(img, x, y - 3 * scale - text_height(scale) / 2 - 2, title, text, scale);
}

}  // namespace burden::io
