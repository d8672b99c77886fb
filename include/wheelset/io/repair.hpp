// wheelset/io/repair.hpp — repairing measured profiles in measurement order, before they are
// trimmed to a graph over the lateral coordinate (used by every reader of io/).
//
// On points in measurement order (as the file holds them; the lateral coordinate need not be
// monotone):
//  - repair_zigzags: a stitched measurement (two passes of the instrument that overlap) makes
//    the lateral coordinate go back locally and then pass its turning point again. Such a
//    zig-zag, going back by more than the measurement noise and by at most
//    ZigzagOptions::max_depth, is repaired: the points of the overlap (both passes) are
//    reordered by the lateral coordinate, and points of the two passes closer laterally than
//    the noise are merged (averaged). It is a zig-zag only if the first pass runs forward over
//    the whole overlap and the second pass lies on it (within ZigzagOptions::max_mismatch,
//    vertically): a step back that never passes its turning point again (a vertical face, the
//    flange back) or a U-turn onto another branch is a fold-back and is left alone (the
//    readers then keep the monotone part around the taping line or the top of the head).
//  - check_self_intersection: a profile that crosses itself is rejected with an InputError
//    naming the file, the lines and the crossing (mm). Loops smaller than the noise (a single
//    noisy point stepping back) are not crossings.
//
// Standard library only (no spline, no solver). Units: metres (ProfilePoints).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "wheelset/detail/format.hpp"
#include "wheelset/error.hpp"
#include "wheelset/profile/points.hpp"

namespace wheelset {

struct ZigzagOptions {
  double noise = 5e-5;           // [m] steps back smaller than this are noise, not zig-zags
  double max_depth = 1e-3;       // [m] deeper steps back are fold-backs, not zig-zags
  std::size_t max_points = 400;  // a zig-zag returns past its turning point within this many
  double max_mismatch = 2e-4;    // [m] the two passes of a zig-zag agree this well vertically
};

namespace detail::cleaning {

inline int line_of(const ProfilePoints& p, std::size_t i) {
  return i < p.lines.size() ? p.lines[i] : 0;
}

inline std::string where(const ProfilePoints& p, std::size_t i) {
  const int line = line_of(p, i);
  return line > 0 ? "line " + std::to_string(line) : "point " + std::to_string(i + 1);
}

}  // namespace detail::cleaning

// Repairs zig-zags of stitched measurements (see the top of the file); `raw` in measurement
// order. Appends a note per zig-zag to `notes`.
inline ProfilePoints repair_zigzags(const ProfilePoints& raw, const ZigzagOptions& options,
                                    std::vector<std::string>& notes) {
  const std::size_t n = raw.size();
  if (n < 3 || raw.vertical.size() != n) return raw;
  const bool with_lines = raw.lines.size() == n;
  // Main direction: the overall trend of the lateral coordinate.
  const double dir = raw.lateral.back() >= raw.lateral.front() ? 1.0 : -1.0;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::vector<bool> merged_away(n, false);
  std::vector<double> z = raw.vertical, x = raw.lateral;
  auto u = [&](std::size_t i) { return dir * raw.lateral[i]; };
  std::size_t repaired = 0;
  std::size_t t = 0;  // index of the running maximum of u (the turning point)
  std::size_t k = 1;
  while (k < n) {
    if (u(k) >= u(t)) {
      t = k++;
      continue;
    }
    if (u(t) - u(k) < options.noise) {  // noise: the fold-back trimming drops it
      ++k;
      continue;
    }
    // A step back from the turning point t: does the profile pass u(t) again, not too deep?
    double lowest = u(k);
    std::size_t r = k;
    bool ok = false;
    for (; r < n && r - t <= options.max_points; ++r) {
      if (u(r) > u(t)) {
        ok = true;
        break;
      }
      lowest = std::min(lowest, u(r));
      if (u(t) - lowest > options.max_depth) break;
    }
    // The first pass must run forward over the whole overlap [lowest, u(t)] ...
    std::size_t a = t;
    if (ok) {
      while (a > 0 && u(a - 1) < u(a) && u(a - 1) >= lowest - options.noise) --a;
      ok = a > 0 && u(a - 1) < u(a);
      if (ok) --a;  // the first point of the first pass below the overlap
    }
    // ... and the second pass must lie on it (a U-turn of a fold has two different branches).
    double mismatch = 0.0;
    for (std::size_t j = t + 1; ok && j < r; ++j) {
      std::size_t i = a;
      while (i + 1 < t && u(i + 1) < u(j)) ++i;
      const double w = (u(j) - u(i)) / (u(i + 1) - u(i));
      const double zi = raw.vertical[i] + w * (raw.vertical[i + 1] - raw.vertical[i]);
      mismatch = std::max(mismatch, std::abs(raw.vertical[j] - zi));
      if (mismatch > options.max_mismatch) ok = false;
    }
    if (!ok) {  // a fold-back (or worse): left to the trimming and the crossing check
      t = k++;
      continue;
    }
    ++a;  // the window: the points of both passes inside the overlap (give or take the noise)
    while (r < n && u(r) < u(t) + options.noise) ++r;
    std::vector<std::size_t> window(order.begin() + static_cast<std::ptrdiff_t>(a),
                                    order.begin() + static_cast<std::ptrdiff_t>(r));
    std::stable_sort(window.begin(), window.end(),
                     [&](std::size_t i, std::size_t j) { return u(i) < u(j); });
    // Merge neighbours closer laterally than the noise (one from each pass: average them).
    std::size_t merged = 0;
    for (std::size_t w = 0; w + 1 < window.size(); ++w) {
      const std::size_t i = window[w], j = window[w + 1];
      if (merged_away[i] || merged_away[j]) continue;
      if (u(j) - u(i) < options.noise) {
        x[i] = 0.5 * (x[i] + x[j]);
        z[i] = 0.5 * (z[i] + z[j]);
        merged_away[j] = true;
        ++merged;
      }
    }
    std::copy(window.begin(), window.end(), order.begin() + static_cast<std::ptrdiff_t>(a));
    ++repaired;
    const std::string lines =
        with_lines
            ? "lines " + std::to_string(raw.lines[a]) + "-" + std::to_string(raw.lines[r - 1])
            : "points " + std::to_string(a + 1) + "-" + std::to_string(r);
    notes.push_back(
        "zig-zag (stitched measurement) at " + lines + ": the lateral coordinate goes back by " +
        detail::format_mm(u(t) - lowest) + " mm from " + detail::format_mm(raw.lateral[t]) +
        " mm and passes it again (the passes agree within " + detail::format_mm(mismatch) +
        " mm); " + std::to_string(r - a) + " points reordered by the lateral coordinate" +
        (merged ? ", " + std::to_string(merged) + " pair(s) closer than " +
                      detail::format_mm(options.noise) + " mm merged (averaged)"
                : ""));
    t = r;
    k = r + 1;
  }
  if (repaired == 0) return raw;
  ProfilePoints out;
  out.source = raw.source;
  for (std::size_t i : order) {
    if (merged_away[i]) continue;
    out.lateral.push_back(x[i]);
    out.vertical.push_back(z[i]);
    if (with_lines) out.lines.push_back(raw.lines[i]);
  }
  return out;
}

// Throws InputError if the polyline through `raw` (measurement order) crosses itself; loops
// spanning less than `noise` in both directions are ignored (a single noisy point).
inline void check_self_intersection(const ProfilePoints& raw, double noise = 5e-5) {
  const std::size_t n = std::min(raw.lateral.size(), raw.vertical.size());
  if (n < 4) return;
  const auto& x = raw.lateral;
  const auto& z = raw.vertical;
  // Segments i = (i, i+1), swept by their lowest lateral coordinate.
  std::vector<std::size_t> seg(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) seg[i] = i;
  auto lo = [&](std::size_t i) { return std::min(x[i], x[i + 1]); };
  auto hi = [&](std::size_t i) { return std::max(x[i], x[i + 1]); };
  std::sort(seg.begin(), seg.end(), [&](std::size_t a, std::size_t b) {
    return lo(a) < lo(b) || (lo(a) == lo(b) && a < b);
  });
  auto cross = [](double ax, double az, double bx, double bz, double cx, double cz) {
    return (bx - ax) * (cz - az) - (bz - az) * (cx - ax);
  };
  std::vector<std::size_t> active;
  for (std::size_t s : seg) {
    std::erase_if(active, [&](std::size_t a) { return hi(a) < lo(s); });
    for (std::size_t a : active) {
      const std::size_t i = std::min(a, s), j = std::max(a, s);
      if (j == i + 1) continue;  // neighbours share a point
      if (std::max(z[i], z[i + 1]) < std::min(z[j], z[j + 1]) ||
          std::max(z[j], z[j + 1]) < std::min(z[i], z[i + 1]))
        continue;
      const double d1 = cross(x[i], z[i], x[i + 1], z[i + 1], x[j], z[j]);
      const double d2 = cross(x[i], z[i], x[i + 1], z[i + 1], x[j + 1], z[j + 1]);
      const double d3 = cross(x[j], z[j], x[j + 1], z[j + 1], x[i], z[i]);
      const double d4 = cross(x[j], z[j], x[j + 1], z[j + 1], x[i + 1], z[i + 1]);
      if (d1 * d2 > 0 || d3 * d4 > 0 || (d1 == 0 && d2 == 0))
        continue;  // apart, or collinear (a repeated point, a straight retrace)
      // The loop between the two segments: ignore it if it is smaller than the noise.
      double xmin = x[i + 1], xmax = x[i + 1], zmin = z[i + 1], zmax = z[i + 1];
      for (std::size_t k = i + 1; k <= j; ++k) {
        xmin = std::min(xmin, x[k]), xmax = std::max(xmax, x[k]);
        zmin = std::min(zmin, z[k]), zmax = std::max(zmax, z[k]);
      }
      if (xmax - xmin < noise && zmax - zmin < noise) continue;
      const double t = d1 == d2 ? 0.0 : d1 / (d1 - d2);
      const double px = x[j] + t * (x[j + 1] - x[j]), pz = z[j] + t * (z[j + 1] - z[j]);
      using detail::cleaning::where;
      throw InputError(
          raw.source, detail::cleaning::line_of(raw, j),
          "the profile crosses itself at lateral " + detail::format_mm(px) + " mm, vertical " +
              detail::format_mm(pz) + " mm (the segment from " + where(raw, i) + " to " +
              where(raw, i + 1) + " crosses the one from " + where(raw, j) + " to " +
              where(raw, j + 1) +
              "): a profile is one curve that does not cross itself; check the order of the "
              "points there or delete the points of the loop");
    }
    active.push_back(s);
  }
}

}  // namespace wheelset
