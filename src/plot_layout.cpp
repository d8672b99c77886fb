// The geometry of the figures (plot_layout.hpp): text widths, ticks, the data in the viewport,
// the panel layout, the legend's place, the grid of panels.
#include "plot_layout.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace wheelset::cli::plots::layout {

namespace {

constexpr double kEmPerHeight = 1.31;  // font size / PLplot character height (measured)

std::u32string decode_utf8(const std::string& s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80           ? 1
                  : (c >> 5) == 0x6  ? 2
                  : (c >> 4) == 0xE  ? 3
                  : (c >> 3) == 0x1E ? 4
                                     : 1;
    char32_t cp = n == 1 ? c : n == 2 ? (c & 0x1F) : n == 3 ? (c & 0x0F) : (c & 0x07);
    for (int k = 1; k < n && i + k < s.size(); ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += static_cast<std::size_t>(n);
  }
  return out;
}

// Advance width in em of DejaVu Sans (PLplot's cairo "sans" font on Debian), approximately.
double advance_em(char32_t c) {
  static constexpr std::string_view kLower = "abcdefghijklmnopqrstuvwxyz";
  static constexpr double kLowerEm[] = {
      0.613, 0.635, 0.550, 0.635, 0.615, 0.352, 0.635, 0.634, 0.278, 0.278, 0.579, 0.278, 0.974,
      0.634, 0.612, 0.635, 0.635, 0.411, 0.521, 0.392, 0.634, 0.592, 0.818, 0.592, 0.592, 0.525};
  if (c >= 'a' && c <= 'z') return kLowerEm[kLower.find(static_cast<char>(c))];
  if (c >= '0' && c <= '9') return 0.636;
  if (c == 'I' || c == 'J') return 0.3;
  if (c == 'M' || c == 'W') return 0.9;
  if (c >= 'A' && c <= 'Z') return 0.70;
  if (c == ' ' || c == '.' || c == ',' || c == ':' || c == ';' || c == '!' || c == '\'')
    return 0.318;
  if (c == '(' || c == ')' || c == '[' || c == ']' || c == '{' || c == '}' || c == '/' ||
      c == '|' || c == '-')
    return 0.37;
  if (c == '+' || c == '=' || c == '<' || c == '>' || c == 0x2212 || c == 0xD7 || c == '~')
    return 0.838;
  if (c >= 0x2070 && c <= 0x209F) return 0.40;  // superscripts and subscripts
  if (c == 0xB2 || c == 0xB3 || c == 0xB9) return 0.40;
  if (c == 0x2014 || c == 0x2026) return 1.0;
  return 0.65;  // Greek and everything else
}

std::string superscript(int n) {
  static const char* const kDigits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out = n < 0 ? "⁻" : "";
  const std::string digits = std::to_string(std::abs(n));
  for (const char d : digits) out += kDigits[d - '0'];
  return out;
}

Ticks make_ticks(const Range& r, double step) {
  Ticks t;
  t.step = step;
  const double mag = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double mantissa = step / mag;
  t.minor = mantissa < 1.5 ? 5 : mantissa < 3.0 ? 4 : 5;
  const auto decimals = [](double s) {
    return std::max(0, static_cast<int>(-std::floor(std::log10(s) + 1e-9)));
  };
  t.decimals = decimals(step);
  const double first = std::ceil(r.lo / step - 1e-9), last = std::floor(r.hi / step + 1e-9);
  for (double k = first; k <= last && t.values.size() < 100; k += 1.0) t.values.push_back(k * step);
  double biggest = 0.0;
  for (const double v : t.values) biggest = std::max(biggest, std::abs(v));
  if (t.decimals > 5 || biggest >= 1e6) {
    t.exponent = static_cast<int>(std::floor(std::log10(std::max(biggest, step)) + 1e-9));
    t.decimals = decimals(step / std::pow(10.0, t.exponent));
  }
  return t;
}

double nice_step(double raw) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double m = raw / mag;
  return (m < 1.41 ? 1.0 : m < 3.16 ? 2.0 : m < 7.07 ? 5.0 : 10.0) * mag;  // nearest, geometrically
}

// Liang–Barsky: clips segment a–b to the box; false if nothing is left.
bool clip(Point& a, Point& b, double x0, double x1, double y0, double y1) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const Point a0 = a;
  if (t0 > 0.0) a = {a0.x + t0 * dx, a0.y + t0 * dy};
  if (t1 < 1.0) b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

// Ramer–Douglas–Peucker on a polyline in millimetres: drops points closer than `tol` to the line.
std::vector<Point> simplify(const std::vector<Point>& p, double tol) {
  if (p.size() < 3) return p;
  std::vector<char> keep(p.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack = {{0, p.size() - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const double dx = p[j].x - p[i].x, dy = p[j].y - p[i].y;
    const double len = std::hypot(dx, dy);
    double worst = -1.0;
    std::size_t at = i;
    for (std::size_t k = i + 1; k < j; ++k) {
      const double ex = p[k].x - p[i].x, ey = p[k].y - p[i].y;
      const double d = len > 0.0 ? std::abs(ex * dy - ey * dx) / len : std::hypot(ex, ey);
      if (d > worst) worst = d, at = k;
    }
    if (worst > tol) {
      keep[at] = 1;
      if (at - i > 1) stack.push_back({i, at});
      if (j - at > 1) stack.push_back({at, j});
    }
  }
  std::vector<Point> out;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (keep[k]) out.push_back(p[k]);
  return out;
}

}  // namespace

double text_width_mm(const std::string& s, double height_mm) {
  double em = 0.0;
  for (const char32_t c : decode_utf8(s)) em += advance_em(c);
  return em * kEmPerHeight * height_mm;
}

// A degenerate range (constant data, or a span lost in rounding) becomes a padded one.
Range padded(double lo, double hi) {
  const double mid = 0.5 * (lo + hi);
  if (hi - lo > 1e-12 * std::max(1.0, std::abs(mid))) return {lo, hi};
  const double pad = mid != 0.0 ? 0.05 * std::abs(mid) : 1.0;
  return {mid - pad, mid + pad};
}

Range data_range(const Panel& panel, bool x_axis) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : panel.series)
    for (const double v : x_axis ? s.x : s.y)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!(lo <= hi)) return {0.0, 1.0};  // no finite data
  const Range r = padded(lo, hi);
  if (r.lo != lo || r.hi != hi) return r;
  const double margin = 0.04 * (hi - lo);
  return {lo - margin, hi + margin};
}

std::string tick_label(double v, const Ticks& t) {
  if (std::abs(v) < 1e-9 * t.step) v = 0.0;  // no "-0.0"
  if (v == 0.0 && t.exponent != 0) return "0";
  std::array<char, 64> buf{};
  std::string s;
  if (t.exponent != 0) {
    std::snprintf(buf.data(), buf.size(), "%.*f", t.decimals, v / std::pow(10.0, t.exponent));
    s = std::string(buf.data()) + "×10" + superscript(t.exponent);
  } else {
    std::snprintf(buf.data(), buf.size(), "%.*f", t.decimals, v);
    s = buf.data();
  }
  if (!s.empty() && s[0] == '-') s = "−" + s.substr(1);  // typographic minus
  return s;
}

double max_label_width(const Ticks& t, double height_mm) {
  double w = 0.0;
  for (const double v : t.values) w = std::max(w, text_width_mm(tick_label(v, t), height_mm));
  return w;
}

// Ticks about every `spacing_mm` along an axis of `length_mm`; on the x axis (`horizontal`)
// widened until the labels do not touch.
Ticks choose_ticks(const Range& r, double length_mm, double spacing_mm, bool horizontal,
                   double height_mm) {
  const double target = std::clamp(length_mm / spacing_mm, 1.0, 10.0);
  double step = nice_step(r.span() / target);
  Ticks t = make_ticks(r, step);
  for (int i = 0; horizontal && i < 6; ++i) {
    const double room = length_mm * step / r.span();
    if (max_label_width(t, height_mm) + 2.0 * height_mm <= room) break;
    step = nice_step(step * 1.5);
    t = make_ticks(r, step);
  }
  return t;
}

// The visible pieces of a series as polylines in millimetres: broken at non-finite values,
// clipped to the viewport, simplified below a third of a pixel.
std::vector<std::vector<Point>> polylines(const Series& s, const Frame& f, double tol_mm) {
  std::vector<std::vector<Point>> pieces;
  std::vector<Point> cur;
  auto flush = [&] {
    if (cur.size() >= 2) pieces.push_back(simplify(cur, tol_mm));
    cur.clear();
  };
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    Point a{s.x[i], s.y[i]}, b{s.x[i + 1], s.y[i + 1]};
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) {
      flush();
      continue;
    }
    a = f.to_mm(a), b = f.to_mm(b);
    if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) {
      flush();  // beyond the double range at this scale
      continue;
    }
    const Point a0 = a;
    if (!clip(a, b, 0.0, f.width_mm, 0.0, f.height_mm)) {
      flush();
      continue;
    }
    if (a.x != a0.x || a.y != a0.y) flush();  // entered the viewport
    if (cur.empty()) cur.push_back(a);
    cur.push_back(b);
    if (b.x != f.to_mm({s.x[i + 1], s.y[i + 1]}).x || b.y != f.to_mm({s.x[i + 1], s.y[i + 1]}).y)
      flush();  // left the viewport
  }
  flush();
  return pieces;
}

// The visible markers in millimetres; a marker closer than `min_gap_mm` to the last one drawn is
// left out (it would hide under it).
std::vector<Point> markers(const Series& s, const Frame& f, double min_gap_mm) {
  std::vector<Point> out;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
    const Point p = f.to_mm({s.x[i], s.y[i]});
    if (p.x < -1e-9 || p.x > f.width_mm + 1e-9 || p.y < -1e-9 || p.y > f.height_mm + 1e-9) continue;
    if (!out.empty() && std::hypot(p.x - out.back().x, p.y - out.back().y) < min_gap_mm) continue;
    out.push_back(p);
  }
  return out;
}

PanelLayout layout_panel(const Panel& panel, const Box& cell, const Metrics& st) {
  const double ht = st.text_mm;
  Range xr = data_range(panel, true), yr = data_range(panel, false);
  if (panel.limits) {
    const auto& l = *panel.limits;
    for (const double v : l)
      if (!std::isfinite(v)) throw std::runtime_error("panel limits must be finite");
    xr = padded(std::min(l[0], l[1]), std::max(l[0], l[1]));
    yr = padded(std::min(l[2], l[3]), std::max(l[2], l[3]));
  }

  // Margins: tick labels and axis labels outside, titles above.
  const double top = panel.title.empty() ? 1.0 * ht : 2.6 * st.title_mm;
  const double bottom = (panel.x_label.empty() ? 2.6 : 4.4) * ht;
  double vw = cell.x1 - cell.x0 - 8.0 * ht, vh = cell.y1 - cell.y0 - top - bottom;
  Ticks yt = choose_ticks(yr, std::max(vh, 1.0), 3.2 * ht, false, ht);
  double ylab_w = max_label_width(yt, ht);
  double left = 0.8 * ht + ylab_w + 0.8 * ht + (panel.y_label.empty() ? 0.0 : 2.0 * ht);
  const double right = 2.0 * ht;
  vw = std::max(cell.x1 - cell.x0 - left - right, 1.0);
  vh = std::max(vh, 1.0);

  Box vp{cell.x0 + left, cell.x0 + left + vw, cell.y0 + bottom, cell.y0 + bottom + vh};
  if (panel.equal_aspect) {
    const double sx = vw / xr.span(), sy = vh / yr.span();  // mm per data unit
    if (panel.limits) {                                     // shrink the box
      const double s = std::min(sx, sy);
      const double w = xr.span() * s, h = yr.span() * s;
      const double cx = 0.5 * (vp.x0 + vp.x1), cy = 0.5 * (vp.y0 + vp.y1);
      vp = {cx - 0.5 * w, cx + 0.5 * w, cy - 0.5 * h, cy + 0.5 * h};
    } else if (sx < sy) {  // widen the y range
      const double c = 0.5 * (yr.lo + yr.hi), half = 0.5 * vh / sx;
      yr = {c - half, c + half};
    } else {
      const double c = 0.5 * (xr.lo + xr.hi), half = 0.5 * vw / sy;
      xr = {c - half, c + half};
    }
  }
  vw = vp.x1 - vp.x0, vh = vp.y1 - vp.y0;
  yt = choose_ticks(yr, vh, 3.2 * ht, false, ht);
  const Ticks xt = choose_ticks(xr, vw, 6.0 * ht, true, ht);
  ylab_w = max_label_width(yt, ht);
  return {xr, yr, vp, xt, yt, ylab_w};
}

LegendLayout layout_legend(const std::vector<PlacedSeries>& series, const Frame& f,
                           const Metrics& st) {
  LegendLayout out;
  for (const auto& s : series)
    if (!s.label.empty()) out.items.push_back(&s);
  if (out.items.empty()) return out;

  const double h = st.text_mm * 0.92;
  const double pad = 0.7 * h, row = 1.7 * h, sample = 3.2 * h, gap = 0.7 * h;
  double text_w = 0.0;
  for (const auto* s : out.items) text_w = std::max(text_w, text_width_mm(s->label, h));
  // As many columns as needed to fit the panel's height.
  const double inset = 1.0 * h;
  const double column_w = pad + sample + gap + text_w;
  const std::size_t n = out.items.size();
  std::size_t columns = 1, rows = n;
  while (columns < n && pad + row * static_cast<double>(rows) + 2.0 * inset > f.height_mm &&
         static_cast<double>(columns + 1) * column_w + pad + 2.0 * inset <= f.width_mm) {
    ++columns;
    rows = (n + columns - 1) / columns;
  }
  const double w = static_cast<double>(columns) * column_w + pad;
  const double bh = pad + row * static_cast<double>(rows);
  if (w + 2.0 * inset > f.width_mm || bh + 2.0 * inset > f.height_mm) return out;  // tiny panel

  // Data samples every ~1 mm along the lines, and every marker.
  std::vector<Point> samples;
  for (const auto& s : series) {
    for (const auto& line : s.lines)
      for (std::size_t i = 0; i + 1 < line.size(); ++i) {
        const double len = std::hypot(line[i + 1].x - line[i].x, line[i + 1].y - line[i].y);
        const int n = std::max(1, static_cast<int>(len));
        for (int k = 0; k < n; ++k) {
          const double t = static_cast<double>(k) / n;
          samples.push_back({line[i].x + t * (line[i + 1].x - line[i].x),
                             line[i].y + t * (line[i + 1].y - line[i].y)});
        }
        if (i + 2 == line.size()) samples.push_back(line.back());
      }
    samples.insert(samples.end(), s.points.begin(), s.points.end());
  }
  const double left = inset, right = f.width_mm - inset - w, mid_x = 0.5 * (f.width_mm - w);
  const double top = f.height_mm - inset - bh, bottom = inset, mid_y = 0.5 * (f.height_mm - bh);
  const Point candidates[] = {{right, top}, {left, top},     {right, bottom}, {left, bottom},
                              {mid_x, top}, {mid_x, bottom}, {right, mid_y},  {left, mid_y}};
  Point best = candidates[0];
  std::size_t best_count = std::numeric_limits<std::size_t>::max();
  for (const Point& c : candidates) {
    std::size_t count = 0;
    for (const Point& p : samples)
      if (p.x >= c.x - 1.0 && p.x <= c.x + w + 1.0 && p.y >= c.y - 1.0 && p.y <= c.y + bh + 1.0)
        ++count;
    if (count < best_count) best_count = count, best = c;
  }
  out.fits = true;
  out.text_mm = h;
  out.pad = pad;
  out.row = row;
  out.sample = sample;
  out.gap = gap;
  out.column_width = column_w;
  out.rows = rows;
  out.corner = best;
  out.width = w;
  out.height = bh;
  return out;
}

double title_band(const Figure& fig, const Metrics& st) {
  return fig.title.empty() ? 0.0 : 2.4 * st.title_mm;
}

std::vector<Box> panel_cells(const Figure& fig, double band, double page_w, double page_h) {
  const int columns = std::max(1, fig.columns);
  const int n = static_cast<int>(fig.panels.size());
  const int rows = std::max(1, (n + columns - 1) / columns);
  const double cw = page_w / columns, ch = (page_h - band) / rows;
  std::vector<Box> cells;
  cells.reserve(fig.panels.size());
  for (int i = 0; i < n; ++i) {
    const int r = i / columns, c = i % columns;
    cells.push_back({c * cw, (c + 1) * cw, page_h - band - (r + 1) * ch, page_h - band - r * ch});
  }
  return cells;
}

}  // namespace wheelset::cli::plots::layout
