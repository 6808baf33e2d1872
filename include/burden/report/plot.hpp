// SPDX-License-Identifier: MIT
// In the burden::report component (link burden::report): reporting, not the simulator.
// burden::io: a small line plot to PNG (named series, linear or log axes, nice ticks, legend) for
// work-precision and curve figures. Data are whatever SI quantities the caller plots.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "draw.hpp"
#include "png.hpp"

namespace burden::io {

enum class Scale { linear, log };
enum class Style { line, markers, line_and_markers };
/// Where the legend goes; `automatic` (the default) takes the corner its box hides the fewest
/// data in (top right, top left, bottom right, bottom left first on a tie).
enum class Corner { top_right, top_left, bottom_right, bottom_left, automatic };

struct Series {
  std::string name;
  std::vector<double> x, y;
  Style style = Style::line;
  std::optional<Rgb> colour;  ///< default: the categorical palette, by series index
  double width = 2.0;         ///< line width, px
  double marker_radius = 4.0; ///< px
};

/// A tick: its position in data units, its label (empty for a minor tick).
struct Tick {
  double value;
  std::string label;
};

namespace detail {

/// "1e-05" -> "1e-5", "2e+06" -> "2e6": shorter exponent labels.
inline std::string tidy_exponent(std::string s) {
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  if (mant.find('.') != std::string::npos) {  // "3.0" -> "3", "2.50" -> "2.5"
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  std::string sign;
  if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
    if (ex[0] == '-') sign = "-";
    ex.erase(0, 1);
  }
  while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
  return mant + "e" + sign + ex;
}

inline double nice_step(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/// Label for a linear tick: fixed decimals set by the step (0.0, 0.2, ... 1.0) for moderate
/// values, exponent notation with the step's precision otherwise.
inline std::string tick_label(double v, double step) {
  if (std::abs(v) < 1e-9 * step) v = 0;  // no "-0.0" from round-off
  const int sd = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double big = std::abs(v);
  char buf[48];
  if (big == 0 || (big >= 1e-4 && big < 1e6 && sd >= -6)) {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -sd), v);
    return buf;
  }
  const int digits = std::clamp(static_cast<int>(std::floor(std::log10(big) + 1e-9)) - sd + 1, 1, 15);
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return tidy_exponent(buf);
}

}  // namespace detail

/// Range [lo, hi] widened to whole multiples of a 1-2-5 step (~target intervals), and its ticks.
inline std::vector<Tick> linear_ticks(double& lo, double& hi, int target = 6, bool widen = true) {
  if (!(hi > lo)) {
    const double d = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= d;
    hi += d;
  }
  const double step = detail::nice_step(hi - lo, target);
  if (widen) {
    lo = std::floor(lo / step + 1e-9) * step;
    hi = std::ceil(hi / step - 1e-9) * step;
  }
  std::vector<Tick> t;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1) {
    const double v = k * step;
    t.push_back({v, detail::tick_label(v, step)});
  }
  return t;
}

/// Log axis: range widened to whole decades; labels on decades (every n-th when there are many),
/// also on 2 and 5 when the axis spans two decades or fewer; unlabelled minor ticks at 2..9.
inline std::vector<Tick> log_ticks(double& lo, double& hi, bool widen = true) {
  if (!(lo > 0)) lo = hi > 0 ? hi / 10 : 1.0;
  if (!(hi > lo)) hi = lo * 10;
  int d0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  int d1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  if (d1 <= d0) d1 = d0 + 1;
  if (widen) {
    lo = std::pow(10.0, d0);
    hi = std::pow(10.0, d1);
  }
  const int decades = d1 - d0;
  const int every = std::max(1, (decades + 7) / 8);
  std::vector<Tick> t;
  for (int d = d0; d <= d1; ++d) {
    const double base = std::pow(10.0, d);
    for (int m = 1; m <= 9; ++m) {
      const double v = m * base;
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      const bool major = m == 1 ? (d % every == 0) : (decades <= 2 && (m == 2 || m == 5));
      char buf[32];
      // One notation per axis: plain numbers only while every decade is within 1e-3 .. 1e4.
      if (d0 >= -3 && d1 <= 4)
        std::snprintf(buf, sizeof buf, "%g", v);
      else
        std::snprintf(buf, sizeof buf, "%.0e", v);
      t.push_back({v, major ? detail::tidy_exponent(buf) : std::string()});
      if (d == d1) break;  // only 10^d1 itself in the last decade
    }
  }
  return t;
}

/// A line plot: add series, set axes, render to an Image or write a PNG.
class LinePlot {
 public:
  explicit LinePlot(int width = 800, int height = 560) : w_(width), h_(height) {}

  LinePlot& title(std::string s) { title_ = std::move(s); return *this; }
  LinePlot& x_label(std::string s) { xl_ = std::move(s); return *this; }
  LinePlot& y_label(std::string s) { yl_ = std::move(s); return *this; }
  LinePlot& x_scale(Scale s) { xs_ = s; return *this; }
  LinePlot& y_scale(Scale s) { ys_ = s; return *this; }
  /// Fixed axis ranges (otherwise from the data, widened to nice ticks).
  LinePlot& x_range(double lo, double hi) { xr_ = {lo, hi}; return *this; }
  LinePlot& y_range(double lo, double hi) { yr_ = {lo, hi}; return *this; }
  LinePlot& legend(Corner c) { legend_ = c; return *this; }
  LinePlot& show_legend(bool on) { show_legend_ = on; return *this; }
  LinePlot& text_scale(int s) { ts_ = std::max(1, s); return *this; }

  LinePlot& add(Series s) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument("burden::io::LinePlot::add: series '" + s.name +
                                  "' has x and y of different lengths");
    series_.push_back(std::move(s));
    return *this;
  }
  LinePlot& add(std::string name, std::vector<double> x, std::vector<double> y,
                Style style = Style::line) {
    Series s;
    s.name = std::move(name);
    s.x = std::move(x);
    s.y = std::move(y);
    s.style = style;
    return add(std::move(s));
  }
  const std::vector<Series>& series() const noexcept { return series_; }

  Image render() const {
    const int s = ts_;
    const Rgb ink{0, 0, 0}, grid{225, 225, 225}, minor_grid{242, 242, 242};

    // Axis ranges and ticks.
    auto [xlo, xhi] = range(true);
    auto [ylo, yhi] = range(false);
    const std::vector<Tick> xt = xs_ == Scale::log ? log_ticks(xlo, xhi, !xr_) : linear_ticks(xlo, xhi, 6, !xr_);
    const std::vector<Tick> yt = ys_ == Scale::log ? log_ticks(ylo, yhi, !yr_) : linear_ticks(ylo, yhi, 6, !yr_);

    // Layout from the text sizes.
    const int th = text_height(s), pad = 5 * s, tick = 3 * s;
    int ytw = 0;
    for (const Tick& t : yt) ytw = std::max(ytw, text_width(t.label, s));
    const int left = pad + (yl_.empty() ? 0 : th + pad) + ytw + tick + 2 * s;
    const int top = title_.empty() ? 2 * pad : th + 3 * pad;
    const int bottom = tick + 2 * s + th + (xl_.empty() ? 0 : th + 2 * pad) + pad;
    const int right = 2 * pad + text_width(xt.empty() ? "" : xt.back().label, s) / 2;
    const int pw = w_ - left - right, ph = h_ - top - bottom;
    if (pw < 20 || ph < 20) throw std::invalid_argument("burden::io::LinePlot: image too small for its labels");

    const auto fx = [this](double v) { return xs_ == Scale::log ? std::log10(v) : v; };
    const auto fy = [this](double v) { return ys_ == Scale::log ? std::log10(v) : v; };
    const double ax = fx(xlo), bx = fx(xhi), ay = fy(ylo), by = fy(yhi);
    // Canvas coordinates (plot area), then image = canvas + (left, top).
    const auto X = [&](double v) { return (fx(v) - ax) / (bx - ax) * pw; };
    const auto Y = [&](double v) { return ph - (fy(v) - ay) / (by - ay) * ph; };

    // Grid and data on their own canvas: lines are clipped to the plot area for free.
    Image canvas(pw, ph);
    for (const Tick& t : xt) {
      const double px = std::round(X(t.value)) + 0.5;
      draw_line(canvas, px - 0.5, 0, px - 0.5, ph, 1.0, t.label.empty() ? minor_grid : grid);
    }
    for (const Tick& t : yt) {
      const double py = std::round(Y(t.value));
      draw_line(canvas, 0, py, pw, py, 1.0, t.label.empty() ? minor_grid : grid);
    }
    for (std::size_t k = 0; k < series_.size(); ++k) {
      const Series& sr = series_[k];
      const Rgb c = sr.colour.value_or(category(k));
      walk(sr, X, Y, [](double, double) {},
           [&](double qx, double qy, double px, double py) { draw_line(canvas, qx, qy, px, py, sr.width, c); });
      if (sr.style != Style::line) {
        const auto marker = [&](double px, double py) {
          fill_disc_outlined(canvas, px, py, sr.marker_radius, c, darker(c, 0.5), 1.0);
        };
        walk(sr, X, Y, marker, [&](double, double, double px, double py) { marker(px, py); });
      }
    }

    Image img(w_, h_);
    for (int y = 0; y < ph; ++y)
      for (int x = 0; x < pw; ++x) img.set(left + x, top + y, canvas.at(x, y));
    draw_rect(img, left - 1, top - 1, left + pw + 1, top + ph + 1, ink);

    // Ticks and labels.
    for (const Tick& t : xt) {
      const int px = left + static_cast<int>(std::round(X(t.value)));
      const int len = t.label.empty() ? tick / 2 : tick;
      fill_rect(img, px, top + ph, px + 1, top + ph + len, ink);
      if (!t.label.empty()) draw_text(img, px - text_width(t.label, s) / 2, top + ph + tick + 2 * s, t.label, ink, s);
    }
    for (const Tick& t : yt) {
      const int py = top + static_cast<int>(std::round(Y(t.value)));
      const int len = t.label.empty() ? tick / 2 : tick;
      fill_rect(img, left - len, py, left, py + 1, ink);
      if (!t.label.empty()) draw_label(img, left - tick - 2 * s, py, t.label, ink, s, Align::right);
    }
    if (!title_.empty()) {  // over the plot area, but moved left (then right) to stay in the image
      const int tw = text_width(title_, s);
      const int cx = std::max(pad + tw / 2, std::min(left + pw / 2, w_ - pad - (tw - tw / 2)));
      draw_label(img, cx, top / 2, title_, ink, s, Align::center);
    }
    if (!xl_.empty()) draw_label(img, left + pw / 2, h_ - pad - th / 2, xl_, ink, s, Align::center);
    if (!yl_.empty()) draw_text_vertical(img, pad + th / 2, top + ph / 2, yl_, ink, s);
    if (show_legend_) {
      const auto [bw, bh] = legend_size();
      Corner corner = legend_;
      if (corner == Corner::automatic && bw > 0) corner = emptiest_corner(bw, bh, pw, ph, X, Y);
      draw_legend(img, left, top, pw, ph, corner);
    }
    return img;
  }

  void write(const std::string& path) const { write_png(path, render()); }

 private:
  static bool usable(double v, Scale sc) noexcept { return std::isfinite(v) && (sc == Scale::linear || v > 0); }

  /// Visits a series' usable points in canvas coordinates, as render() draws them: `start(px, py)`
  /// for a point that begins a line (the first, one after a gap, every marker-only point) and
  /// `join(qx, qy, px, py)` for one joined to its predecessor. Unusable points (NaN, or <= 0 on a log
  /// axis) break the line.
  template <class FX, class FY, class Start, class Join>
  void walk(const Series& sr, const FX& X, const FY& Y, Start&& start, Join&& join) const {
    bool have_prev = false;
    double qx = 0, qy = 0;
    for (std::size_t i = 0; i < sr.x.size(); ++i) {
      if (!usable(sr.x[i], xs_) || !usable(sr.y[i], ys_)) {
        have_prev = false;
        continue;
      }
      const double px = X(sr.x[i]), py = Y(sr.y[i]);
      if (sr.style != Style::markers && have_prev)
        join(qx, qy, px, py);
      else
        start(px, py);
      qx = px;
      qy = py;
      have_prev = true;
    }
  }

  /// Data range of x (or y) over all usable points, or the fixed range.
  std::pair<double, double> range(bool is_x) const {
    const auto& fixed = is_x ? xr_ : yr_;
    if (fixed) return *fixed;
    const Scale sc = is_x ? xs_ : ys_;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Series& sr : series_)
      for (std::size_t i = 0; i < sr.x.size(); ++i)
        if (usable(sr.x[i], xs_) && usable(sr.y[i], ys_)) {
          const double v = is_x ? sr.x[i] : sr.y[i];
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
    if (!(lo <= hi)) return sc == Scale::log ? std::pair{1.0, 10.0} : std::pair{0.0, 1.0};
    return {lo, hi};
  }

  std::vector<const Series*> named_series() const {
    std::vector<const Series*> named;
    for (const Series& sr : series_)
      if (!sr.name.empty()) named.push_back(&sr);
    return named;
  }
  /// The legend box's width and height in pixels (0 x 0 without named series).
  std::pair<int, int> legend_size() const {
    const auto named = named_series();
    if (named.empty()) return {0, 0};
    const int s = ts_, th = text_height(s), row = th + 4 * s, sample = 10 * s, pad = 4 * s;
    int tw = 0;
    for (const Series* sr : named) tw = std::max(tw, text_width(sr->name, s));
    return {pad + sample + pad + tw + pad, pad + static_cast<int>(named.size()) * row - 4 * s + pad};
  }
  /// The legend box's top-left corner in the plot area's coordinates.
  std::pair<int, int> legend_origin(Corner c, int bw, int bh, int pw, int ph) const {
    const int m = 3 * ts_;
    const bool at_right = c == Corner::top_right || c == Corner::bottom_right;
    const bool at_top = c == Corner::top_right || c == Corner::top_left;
    return {at_right ? pw - m - bw : m, at_top ? m : ph - m - bh};
  }
  /// The corner whose legend box covers the fewest data: points, and lines sampled every 2 px.
  template <class FX, class FY>
  Corner emptiest_corner(int bw, int bh, int pw, int ph, const FX& X, const FY& Y) const {
    const Corner order[4] = {Corner::top_right, Corner::top_left, Corner::bottom_right, Corner::bottom_left};
    std::array<double, 4> hidden{};
    for (int k = 0; k < 4; ++k) {
      const auto [x0, y0] = legend_origin(order[k], bw, bh, pw, ph);
      const auto inside = [&](double px, double py) { return px >= x0 && px <= x0 + bw && py >= y0 && py <= y0 + bh; };
      for (const Series& sr : series_)
        walk(sr, X, Y, [&](double px, double py) { hidden[k] += inside(px, py); },
             [&](double qx, double qy, double px, double py) {
               const int n = std::max(1, static_cast<int>(std::hypot(px - qx, py - qy) / 2));
               for (int j = 1; j <= n; ++j) {
                 const double w = double(j) / n;
                 hidden[k] += inside(qx + w * (px - qx), qy + w * (py - qy));
               }
             });
    }
    return order[std::min_element(hidden.begin(), hidden.end()) - hidden.begin()];
  }

  void draw_legend(Image& img, int left, int top, int pw, int ph, Corner corner) const {
    const auto named = named_series();
    if (named.empty()) return;
    const int s = ts_, th = text_height(s), row = th + 4 * s, sample = 10 * s, pad = 4 * s;
    const auto [bw, bh] = legend_size();
    if (corner == Corner::automatic) corner = Corner::top_right;
    const auto [cx0, cy0] = legend_origin(corner, bw, bh, pw, ph);
    const int x0 = left + cx0, y0 = top + cy0;
    fill_rect(img, x0, y0, x0 + bw, y0 + bh, {255, 255, 255}, 0.92);
    draw_rect(img, x0, y0, x0 + bw, y0 + bh, {160, 160, 160});
    for (std::size_t k = 0; k < named.size(); ++k) {
      const Series& sr = *named[k];
      const std::size_t idx = static_cast<std::size_t>(&sr - series_.data());
      const Rgb c = sr.colour.value_or(category(idx));
      const int cy = y0 + pad + static_cast<int>(k) * row + th / 2;
      if (sr.style != Style::markers)
        draw_line(img, x0 + pad, cy + 0.5, x0 + pad + sample, cy + 0.5, sr.width, c);
      if (sr.style != Style::line)
        fill_disc_outlined(img, x0 + pad + sample / 2.0, cy + 0.5, sr.marker_radius, c, darker(c, 0.5), 1.0);
      draw_label(img, x0 + 2 * pad + sample, cy, sr.name, {0, 0, 0}, s);
    }
  }

  int w_, h_;
  std::string title_, xl_, yl_;
  Scale xs_ = Scale::linear, ys_ = Scale::linear;
  std::optional<std::pair<double, double>> xr_, yr_;
  Corner legend_ = Corner::automatic;
  bool show_legend_ = true;
  int ts_ = 2;
  std::vector<Series> series_;
};

}  // namespace burden::io
