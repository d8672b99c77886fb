// wheelset/profile/smoothing.hpp — smoothing measured profiles between their kinks, before they
// become curves.
//
// On a profile whose lateral coordinate is strictly increasing (what the readers of io/ return):
//  - find_kinks: genuine corners (a measured worn flange root, the edge of a chamfer): points
//    where the direction of the profile turns by more than CleaningOptions::kink_angle between
//    the chords of length kink_baseline on either side, the local maximum of that turn. A
//    circular arc of radius R turns by about 2·baseline/R there: the R12/R13 arcs of standard
//    wheels and rails turn by 9°-10° over a 1 mm baseline, well below the default 25°.
//  - clean_profile: kinks, then the Whittaker smoothing of profile/spline.hpp
//  (QuinticSpline::smoothed,
//    filter wavelength) applied separately between kinks, so it does not round them, then an
//    optional resampling to a uniform lateral spacing (each piece between kinks through its own
//    quintic spline; the kinks themselves are kept as samples). A single spline through a corner
//    still overshoots slightly next to it: keep the kink list to split curves there if needed.
// Units: metres (ProfilePoints).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "wheelset/detail/format.hpp"
#include "wheelset/error.hpp"
#include "wheelset/io/repair.hpp"
#include "wheelset/profile/points.hpp"
#include "wheelset/profile/spline.hpp"

namespace wheelset {

struct CleaningOptions {
  double kink_angle = 25.0 * std::numbers::pi / 180.0;  // [rad] smallest turn that is a kink
  double kink_baseline = 1e-3;     // [m] chord length on either side of a kink candidate
  bool keep_kinks = true;          // smooth and resample between kinks (false: across them)
  double filter_wavelength = 0.0;  // [m] Whittaker filter wavelength; 0: no smoothing
  double resample_spacing = 0.0;   // [m] uniform lateral spacing; 0: keep the points
};

struct CleaningReport {
  ProfilePoints points;            // lateral strictly increasing
  std::vector<double> kinks;       // lateral positions of the kinks kept [m]
  std::vector<std::string> notes;  // what each step did
};

// Lateral indices of the kinks of a profile with strictly increasing lateral coordinate.
inline std::vector<std::size_t> find_kinks(const ProfilePoints& p, const CleaningOptions& options) {
  std::vector<std::size_t> kinks;
  const std::size_t n = p.size();
  if (n < 3 || !(options.kink_baseline > 0) || !(options.kink_angle > 0)) return kinks;
  const auto& x = p.lateral;
  const auto& z = p.vertical;
  const double b = options.kink_baseline;
  std::vector<double> turn(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    // Farthest points within the baseline on each side (at least the neighbour).
    std::size_t l = i - 1, r = i + 1;
    while (l > 0 && x[i] - x[l - 1] <= b) --l;
    while (r + 1 < n && x[r + 1] - x[i] <= b) ++r;
    if (x[i] - x[l] < 0.25 * b || x[r] - x[i] < 0.25 * b) continue;  // baseline not covered
    const double left = std::atan2(z[i] - z[l], x[i] - x[l]);
    const double right = std::atan2(z[r] - z[i], x[r] - x[i]);
    turn[i] = std::abs(right - left);
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (turn[i] <= options.kink_angle) continue;
    // The local maximum of the turn within the baseline.
    bool is_max = true;
    for (std::size_t k = i; k > 0 && x[i] - x[k - 1] <= b && is_max; --k)
      if (turn[k - 1] > turn[i]) is_max = false;
    for (std::size_t k = i + 1; k < n && x[k] - x[i] <= b && is_max; ++k)
      if (turn[k] >= turn[i]) is_max = false;
    if (is_max) kinks.push_back(i);
  }
  return kinks;
}

// Kinks, smoothing between kinks, resampling (see the top of the file). `points` must have a
// strictly increasing lateral coordinate.
inline CleaningReport clean_profile(const ProfilePoints& points, const CleaningOptions& options) {
  const std::size_t n = points.size();
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (!(points.lateral[i + 1] > points.lateral[i]))
      throw InputError(points.source, detail::cleaning::line_of(points, i + 1),
                       "clean_profile needs a strictly increasing lateral coordinate (" +
                           detail::format_mm(points.lateral[i]) + " then " +
                           detail::format_mm(points.lateral[i + 1]) +
                           " mm): read the profile with a reader of profile_formats.hpp first");
  if (options.filter_wavelength < 0 || options.resample_spacing < 0 ||
      !std::isfinite(options.filter_wavelength) || !std::isfinite(options.resample_spacing))
    throw InputError(points.source, 0,
                     "the filter wavelength and the resampling spacing must be 0 (off) or a "
                     "positive length");
  CleaningReport report;
  report.points = points;
  std::vector<std::size_t> kinks;
  if (options.keep_kinks) kinks = find_kinks(points, options);
  for (std::size_t k : kinks) report.kinks.push_back(points.lateral[k]);
  if (!options.keep_kinks) {
    report.notes.push_back("kinks: not looked for (smoothing and resampling across them)");
  } else if (kinks.empty()) {
    report.notes.push_back("kinks: none (no turn above " +
                           detail::format_approx(options.kink_angle * 180 / std::numbers::pi) +
                           " deg over " + detail::format_mm(options.kink_baseline) + " mm)");
  } else {
    std::string list;
    for (std::size_t k = 0; k < kinks.size() && k < 10; ++k)
      list += (k ? ", " : "") + detail::format_mm(points.lateral[kinks[k]]) + " mm (" +
              detail::cleaning::where(points, kinks[k]) + ")";
    if (kinks.size() > 10) list += ", ...";
    report.notes.push_back("kinks kept (turn above " +
                           detail::format_approx(options.kink_angle * 180 / std::numbers::pi) +
                           " deg over " + detail::format_mm(options.kink_baseline) +
                           " mm): " + list);
  }
  // Pieces between kinks, sharing the kink points: [0, k1], [k1, k2], ..., [km, n-1].
  std::vector<std::size_t> bounds{0};
  for (std::size_t k : kinks) bounds.push_back(k);
  bounds.push_back(n == 0 ? 0 : n - 1);

  if (options.filter_wavelength > 0 && n >= 2) {
    std::vector<double> z = points.vertical;
    std::vector<double> kink_sum(n, 0.0);
    std::vector<int> kink_count(n, 0);
    std::size_t smoothed_pieces = 0, short_pieces = 0;
    double largest = 0.0;
    for (std::size_t p = 0; p + 1 < bounds.size(); ++p) {
      const std::size_t a = bounds[p], e = bounds[p + 1];
      if (e - a + 1 < 6) {
        ++short_pieces;
        continue;
      }
      const std::vector<double> xs(points.lateral.begin() + static_cast<std::ptrdiff_t>(a),
                                   points.lateral.begin() + static_cast<std::ptrdiff_t>(e + 1));
      const std::vector<double> zs(points.vertical.begin() + static_cast<std::ptrdiff_t>(a),
                                   points.vertical.begin() + static_cast<std::ptrdiff_t>(e + 1));
      // The smoothed values at the points (the smoothed spline of QuinticSpline::smoothed
      // interpolates them).
      const std::vector<double> smooth =
          detail::whittaker_values(xs, zs, options.filter_wavelength);
      for (std::size_t i = a; i <= e; ++i) {
        const double v = smooth[i - a];
        largest = std::max(largest, std::abs(v - points.vertical[i]));
        const bool shared = (i == a && p > 0) || (i == e && p + 2 < bounds.size());
        if (shared) {
          kink_sum[i] += v;
          ++kink_count[i];
        } else {
          z[i] = v;
        }
      }
      ++smoothed_pieces;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (kink_count[i] > 0) z[i] = kink_sum[i] / kink_count[i];
    report.points.vertical = z;
    report.notes.push_back(
        "smoothed with filter wavelength " + detail::format_mm(options.filter_wavelength) +
        " mm in " + std::to_string(smoothed_pieces) + " piece(s) between kinks" +
        (short_pieces ? " (" + std::to_string(short_pieces) + " piece(s) under 6 points left)"
                      : "") +
        "; largest change " + detail::format_mm(largest) + " mm");
  }

  if (options.resample_spacing > 0 && n >= 2) {
    const ProfilePoints& q = report.points;
    const double h = options.resample_spacing;
    const double span = q.lateral.back() - q.lateral.front();
    if (span / h > 1e6)
      throw InputError(points.source, 0,
                       "resampling at " + detail::format_mm(h) +
                           " mm would give more than a million points: "
                           "choose a larger spacing");
    ProfilePoints out;
    out.source = q.source;
    for (std::size_t p = 0; p + 1 < bounds.size(); ++p) {
      const std::size_t a = bounds[p], e = bounds[p + 1];
      const double x0 = q.lateral[a], x1 = q.lateral[e];
      const bool spline = e - a + 1 >= 6;
      QuinticSpline s;
      if (spline)
        s = QuinticSpline(
            std::vector<double>(q.lateral.begin() + static_cast<std::ptrdiff_t>(a),
                                q.lateral.begin() + static_cast<std::ptrdiff_t>(e + 1)),
            std::vector<double>(q.vertical.begin() + static_cast<std::ptrdiff_t>(a),
                                q.vertical.begin() + static_cast<std::ptrdiff_t>(e + 1)));
      auto eval = [&](double xv) {
        if (spline) return s.value(xv);
        std::size_t i = a;
        while (i + 1 < e && q.lateral[i + 1] < xv) ++i;
        const double w = (xv - q.lateral[i]) / (q.lateral[i + 1] - q.lateral[i]);
        return q.vertical[i] + w * (q.vertical[i + 1] - q.vertical[i]);
      };
      // Uniform grid x = x_first + k h inside the piece, plus the piece's end points.
      if (p == 0) {
        out.lateral.push_back(x0);
        out.vertical.push_back(q.vertical[a]);
      }
      const double origin = q.lateral.front();
      for (double k = std::floor((x0 - origin) / h) + 1; origin + k * h < x1 - 1e-3 * h; ++k) {
        const double xv = origin + k * h;
        if (xv <= out.lateral.back() + 1e-3 * h) continue;
        out.lateral.push_back(xv);
        out.vertical.push_back(eval(xv));
      }
      out.lateral.push_back(x1);
      out.vertical.push_back(q.vertical[e]);
    }
    report.notes.push_back("resampled at a uniform spacing of " + detail::format_mm(h) +
                           " mm: " + std::to_string(q.size()) + " -> " +
                           std::to_string(out.size()) + " points (end points and kinks kept)");
    report.points = std::move(out);
  }
  return report;
}

}  // namespace wheelset
