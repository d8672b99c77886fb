// wheelset/io/normalise.hpp — the one normaliser every profile reader of io/ ends with, and the
// plausibility checks of a profile in the project's conventions.
//
// finish_profile(): the points of a file, already turned to the project's axes by their reader,
// are repaired (io/repair.hpp: zig-zags, self-crossings), trimmed to a graph over the lateral
// coordinate and checked:
// Wheel checks (all formats): the flange tip (maximum F) must lie nearer the low lateral end; if
// not, s is mirrored. If the flange tip lies at s > −20 mm the origin is not the taping line: if
// the profile starts within 10 mm of 0 it is taken as measured from the back of the flange and
// s = x − back_to_taping_line (70 mm); otherwise a note says the origin was left.
//
// Rail check (all formats): the gauge face is measured deeper than the field side; if the +y end
// of a rail lies more than 3 mm lower than the -y end, a warning note says so (nothing changed).
//
// Fold-back: measured profiles are parametric and can fold back (the flange back, a rail's gauge
// face under the head, repeated lateral values of a vertical face). Every reader keeps the maximal
// run of consecutive points, in file order, whose lateral coordinate is strictly monotone and
// which contains the anchor point: the taping line (the point nearest s = 0) for a wheel, the top
// of the head (highest point) for a rail. A point stepping back (or repeating the lateral value)
// by less than ProfileFormatOptions::fold_noise (0.05 mm) from the last kept point is taken as
// measurement noise and dropped alone (avg_HR.BAN has one at line 136: 29.27 then 29.26 mm); a
// larger step back ends the run. The notes say which lines were dropped.
//
//
// estimate_rail_tilt() / check_rail_inclination(): the tilt of a rail head, and the warning for a
// pre-inclined rail inclined again. check_conventions(): the orientation checks of a CSV file.
// Errors: InputError "FILE:LINE: problem; what to do".
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wheelset/detail/format.hpp"
#include "wheelset/error.hpp"
#include "wheelset/io/detail/text.hpp"
#include "wheelset/io/format.hpp"
#include "wheelset/io/repair.hpp"
#include "wheelset/profile/points.hpp"

namespace wheelset {

namespace detail::formats {

// Keeps the maximal strictly monotone run around `anchor`, ordered increasingly. A point that
// steps back (or repeats the lateral value) by less than `noise` from the last kept point is
// measurement noise: it is dropped and the run goes on; a larger step back ends the run.
inline std::vector<RawPoint> trim_monotone(const std::vector<RawPoint>& p, std::size_t anchor,
                                           double noise, const std::string& what,
                                           std::vector<std::string>& notes) {
  const std::size_t n = p.size();
  // Direction at the anchor: from the first neighbour farther than `noise` (then any).
  int dir = 0;
  for (const double tol : {noise, 0.0}) {
    for (std::size_t k = anchor + 1; k < n && dir == 0; ++k)
      if (std::abs(p[k].x - p[anchor].x) > tol) dir = p[k].x > p[anchor].x ? 1 : -1;
    for (std::size_t k = anchor; k > 0 && dir == 0; --k)
      if (std::abs(p[k - 1].x - p[anchor].x) > tol) dir = p[k - 1].x < p[anchor].x ? 1 : -1;
    if (dir != 0) break;
  }
  std::vector<std::size_t> forward{anchor}, backward;
  std::vector<int> noisy;
  std::size_t stop_after = n, stop_before = n;  // first point not kept at each end
  for (std::size_t k = anchor + 1; k < n; ++k) {
    const double step = (p[k].x - p[forward.back()].x) * dir;
    if (step > 0) {
      forward.push_back(k);
    } else if (-step < noise) {
      noisy.push_back(p[k].line);
    } else {
      stop_after = k;
      break;
    }
  }
  double lowest = p[anchor].x;
  for (std::size_t k = anchor; k > 0; --k) {
    const double step = (lowest - p[k - 1].x) * dir;
    if (step > 0) {
      backward.push_back(k - 1);
      lowest = p[k - 1].x;
    } else if (-step < noise) {
      noisy.push_back(p[k - 1].line);
    } else {
      stop_before = k - 1;
      break;
    }
  }
  if (stop_before < n)
    notes.push_back("dropped " + std::to_string(stop_before + 1) + " point(s), lines " +
                    std::to_string(p.front().line) + "-" + std::to_string(p[stop_before].line) +
                    ", before the strictly monotone part around the " + what +
                    " (the profile folds back at line " + std::to_string(p[stop_before].line) +
                    ")");
  if (stop_after < n)
    notes.push_back("dropped " + std::to_string(n - stop_after) + " point(s), lines " +
                    std::to_string(p[stop_after].line) + "-" + std::to_string(p.back().line) +
                    ", after the strictly monotone part around the " + what +
                    " (the profile folds back at line " + std::to_string(p[stop_after].line) + ")");
  if (!noisy.empty()) {
    std::sort(noisy.begin(), noisy.end());
    std::string list;
    for (std::size_t k = 0; k < noisy.size() && k < 8; ++k)
      list += (k ? ", " : "") + std::to_string(noisy[k]);
    if (noisy.size() > 8) list += ", ...";
    notes.push_back("dropped " + std::to_string(noisy.size()) +
                    " point(s) stepping back (or repeating the lateral value) by less than " +
                    format_approx(noise * 1e3) + " mm (measurement noise), lines " + list);
  }
  std::vector<RawPoint> out;
  for (auto it = backward.rbegin(); it != backward.rend(); ++it) out.push_back(p[*it]);
  for (std::size_t k : forward) out.push_back(p[k]);
  if (dir < 0) std::reverse(out.begin(), out.end());
  return out;
}

// Points in metres, already in the project's axes (wheel: s, F; rail: y, z up) up to the wheel
// orientation/origin checks; trims fold-back and builds the report.
inline ProfileReadReport finish_profile(std::vector<RawPoint> p, ProfileKind kind,
                                        const std::string& file, std::string format,
                                        std::vector<std::string> notes,
                                        const ProfileFormatOptions& options, int last_line) {
  const std::size_t min_points = std::max<std::size_t>(options.min_points, 6);
  if (p.size() < min_points)
    throw InputError(file, last_line,
                     "only " + std::to_string(p.size()) + " profile points found; at least " +
                         std::to_string(min_points) +
                         " are needed: check that this is the complete profile file");
  for (const auto& q : p)
    if (!std::isfinite(q.x) || !std::isfinite(q.z))
      throw InputError(file, q.line,
                       "the point is not finite after the file's transformations (units, "
                       "shift, rotation): check the values and the header");
  {
    // Units: a file in metres read as millimetres spans less than 1 (mm).
    double largest = 0.0, xmin = p.front().x, xmax = p.front().x;
    for (const auto& q : p)
      largest = std::max({largest, std::abs(q.x), std::abs(q.z)}), xmin = std::min(xmin, q.x),
      xmax = std::max(xmax, q.x);
    const double extent = xmax - xmin;
    if (largest < 1e-3 && extent * 1e3 >= 5e-3 && extent * 1e3 <= 0.5)
      throw InputError(file, p.front().line,
                       "every value is below 1 (the largest magnitude is " +
                           detail::format_mm(largest) + " as read in mm, lateral extent " +
                           detail::format_mm(extent) +
                           " mm): the file is in metres, this format is read in millimetres; "
                           "convert the values to mm (SIMPACK: set units.len.f = 1)");
  }
  {
    // Zig-zags of stitched measurements repaired, then crossings rejected (profile_cleaning).
    ProfilePoints raw;
    raw.source = file;
    for (const auto& q : p) {
      raw.lateral.push_back(q.x);
      raw.vertical.push_back(q.z);
      raw.lines.push_back(q.line);
    }
    ZigzagOptions zigzag;
    zigzag.noise = options.fold_noise;
    zigzag.max_depth = options.zigzag_max_depth;
    if (options.repair_zigzags) {
      ProfilePoints repaired = repair_zigzags(raw, zigzag, notes);
      if (repaired.size() != raw.size() || repaired.lines != raw.lines) {
        p.clear();
        for (std::size_t i = 0; i < repaired.size(); ++i)
          p.push_back({repaired.lateral[i], repaired.vertical[i], repaired.lines[i]});
        raw = std::move(repaired);
      }
    }
    check_self_intersection(raw, options.fold_noise);
  }
  auto by_z = [](const RawPoint& a, const RawPoint& b) { return a.z < b.z; };
  std::size_t anchor = 0;
  if (kind == ProfileKind::kWheel) {
    const auto [lo_it, hi_it] = std::minmax_element(
        p.begin(), p.end(), [](const RawPoint& a, const RawPoint& b) { return a.x < b.x; });
    const double xmin = lo_it->x, xmax = hi_it->x;
    const double tip = std::max_element(p.begin(), p.end(), by_z)->x;
    if (tip - xmin > xmax - tip) {
      for (auto& q : p) q.x = -q.x;
      notes.push_back("warning: the flange (highest point, at " + detail::format_mm(tip) +
                      " mm) lies at the high lateral end: lateral coordinate mirrored so the "
                      "flange is at negative s");
    }
    const double tip2 = std::max_element(p.begin(), p.end(), by_z)->x;
    const double xmin2 =
        std::min_element(p.begin(), p.end(), [](const RawPoint& a, const RawPoint& b) {
          return a.x < b.x;
        })->x;
    if (tip2 > -0.020) {
      if (xmin2 > -0.010 && xmin2 < 0.010) {
        for (auto& q : p) q.x -= options.back_to_taping_line;
        notes.push_back("the flange tip lies at " + detail::format_mm(tip2) +
                        " mm and the profile starts at " + detail::format_mm(xmin2) +
                        " mm: taken as measured from the back of the flange; s = x - " +
                        detail::format_mm(options.back_to_taping_line) + " mm (taping line)");
      } else {
        notes.push_back("warning: the flange tip lies at s = " + detail::format_mm(tip2) +
                        " mm, not where it would be for an origin on the taping line; origin "
                        "left as in the file");
      }
    }
    double best = std::abs(p[0].x);
    for (std::size_t i = 1; i < p.size(); ++i)
      if (std::abs(p[i].x) < best) best = std::abs(p[i].x), anchor = i;
  } else {
    anchor = static_cast<std::size_t>(std::max_element(p.begin(), p.end(), by_z) - p.begin());
  }
  if (kind == ProfileKind::kRail) {
    // The gauge face is measured deeper than the field side: warn if the +y end is deeper.
    const auto [lo_it, hi_it] = std::minmax_element(
        p.begin(), p.end(), [](const RawPoint& a, const RawPoint& b) { return a.x < b.x; });
    if (hi_it->z < lo_it->z - 0.003)
      notes.push_back("warning: the rail reaches deeper at +y (" + detail::format_mm(hi_it->z) +
                      " mm) than at -y (" + detail::format_mm(lo_it->z) +
                      " mm): check that the gauge side is at negative y");
  }
  const std::vector<RawPoint> kept =
      trim_monotone(p, anchor, options.fold_noise,
                    kind == ProfileKind::kWheel ? "taping line" : "top of the head", notes);
  if (kept.size() < min_points)
    throw InputError(file, p[anchor].line,
                     "only " + std::to_string(kept.size()) +
                         " points form a strictly monotone profile around line " +
                         std::to_string(p[anchor].line) + "; at least " +
                         std::to_string(min_points) + " are needed: check the order of the points");
  const double extent = kept.back().x - kept.front().x;
  if (!(extent >= 5e-3 && extent <= 0.5))
    throw InputError(file, kept.front().line,
                     "implausible lateral extent " + detail::format_mm(extent) +
                         " mm after unit conversion; a profile spans 5 to 500 mm: check the "
                         "units");
  ProfileReadReport report;
  report.kind = kind;
  report.format = std::move(format);
  report.points.source = file;
  for (const auto& q : kept) {
    report.points.lateral.push_back(q.x);
    report.points.vertical.push_back(q.z);
    report.points.lines.push_back(q.line);
  }
  if (kind == ProfileKind::kWheel) {
    // Report F at the taping line (the rolling radius there is r0 + F(0)).
    const auto& s = report.points.lateral;
    if (s.front() <= 0.0 && s.back() >= 0.0) {
      const auto it = std::lower_bound(s.begin(), s.end(), 0.0);
      const auto i = static_cast<std::size_t>(it - s.begin());
      notes.push_back("F at the taping line (nearest point, s = " + detail::format_mm(s[i]) +
                      " mm): " + detail::format_mm(report.points.vertical[i]) +
                      " mm (not shifted)");
    } else {
      notes.push_back("warning: the wheel profile does not contain the taping line s = 0");
    }
  }
  notes.push_back(std::to_string(kept.size()) + " points kept, lateral " +
                  detail::format_mm(kept.front().x) + " to " + detail::format_mm(kept.back().x) +
                  " mm");
  report.notes = std::move(notes);
  return report;
}

}  // namespace detail::formats

// Estimated tilt of a rail head (rail coordinates, z up): the angle that makes the head
// symmetric, from the midpoints of its horizontal width 1 to 8 mm below the top (iterated with
// the head rotated back by the estimate). Positive: tilted as a track inclination tilts it
// (toward the track centre, the field side, +y, up). Not determined if the profile does not
// hold both sides of the head over that depth.
struct RailTilt {
  bool determined = false;
  double tilt = 0.0;  // [rad]
};

inline RailTilt estimate_rail_tilt(const ProfilePoints& rail) {
  RailTilt result;
  const std::size_t n = std::min(rail.lateral.size(), rail.vertical.size());
  if (n < 6) return result;
  std::vector<double> y(n), z(n);
  // Slope d(midpoint)/d(depth) of the head rotated back by theta (0 when it is symmetric);
  // NaN if the head is not covered. The crown arc alone cannot show a tilt (a circle looks the
  // same at any angle), so the response to theta is far from 1: solved by bracketing.
  auto asymmetry = [&](double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = rail.lateral[i] * c + rail.vertical[i] * s;
      z[i] = -rail.lateral[i] * s + rail.vertical[i] * c;
    }
    const auto top = static_cast<std::size_t>(std::max_element(z.begin(), z.end()) - z.begin());
    double sd = 0, sm = 0, sdd = 0, sdm = 0;
    int count = 0;
    for (int k = 1; k <= 8; ++k) {
      const double level = z[top] - k * 1e-3;
      double yl = 0, yr = 0;
      bool left = false, right = false;
      for (std::size_t i = top; i > 0 && !left; --i)
        if (z[i - 1] <= level) {
          yl = y[i - 1] + (level - z[i - 1]) / (z[i] - z[i - 1]) * (y[i] - y[i - 1]);
          left = true;
        }
      for (std::size_t i = top; i + 1 < n && !right; ++i)
        if (z[i + 1] <= level) {
          yr = y[i + 1] + (level - z[i + 1]) / (z[i] - z[i + 1]) * (y[i] - y[i + 1]);
          right = true;
        }
      if (!left || !right) return std::nan("");
      const double d = k * 1e-3, m = 0.5 * (yl + yr);
      sd += d, sm += m, sdd += d * d, sdm += d * m, ++count;
    }
    return (count * sdm - sd * sm) / (count * sdd - sd * sd);
  };
  // The sign change nearest to theta = 0 within +-0.15 rad (1:6.7), then bisection.
  const double step = 0.005;
  double f0 = asymmetry(0.0);
  if (!std::isfinite(f0)) return result;
  if (f0 == 0.0) {
    result.determined = true;
    return result;
  }
  for (int k = 1; k <= 30; ++k) {
    for (const double sign : {1.0, -1.0}) {
      const double a = sign * (k - 1) * step, b = sign * k * step;
      const double fa = asymmetry(a), fb = asymmetry(b);
      if (!std::isfinite(fa) || !std::isfinite(fb) || (fa > 0) == (fb > 0)) continue;
      double lo = a, hi = b, flo = fa;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi), fm = asymmetry(mid);
        if (!std::isfinite(fm)) return result;
        if ((fm > 0) == (flo > 0))
          lo = mid, flo = fm;
        else
          hi = mid;
      }
      result.determined = true;
      result.tilt = 0.5 * (lo + hi);
      return result;
    }
  }
  return result;
}

// A warning when a rail whose head is already inclined (a pre-inclined file such as the
// Manchester benchmark UIC60) gets `applied_inclination` (tan of the cant, 1/40 for 1:40) on top,
// or when the head tilts away from the track centre (a mirrored or wrongly inclined file).
// Empty if nothing is wrong or the tilt cannot be determined. A worn rail (gauge corner wear)
// looks slightly tilted too; the threshold is half of 1:40.
inline std::string check_rail_inclination(const ProfilePoints& rail, double applied_inclination) {
  const RailTilt t = estimate_rail_tilt(rail);
  if (!t.determined) return {};
  const double threshold = 0.5 / 40.0;
  auto ratio = [](double tan_angle) {
    return "1:" + detail::format_approx(std::round(1.0 / std::abs(tan_angle) * 10.0) / 10.0);
  };
  const double tilt = std::tan(t.tilt);
  if (tilt < -threshold)
    return "warning: the rail head in " + rail.source + " tilts by about " + ratio(tilt) +
           " away from the track centre (the field side is lower): check that the rail is not "
           "mirrored (gauge side at negative y) and how it was inclined";
  if (tilt > threshold && applied_inclination > 0.0) {
    const double total = std::tan(t.tilt + std::atan(applied_inclination));
    return "warning: the rail head in " + rail.source + " is already inclined by about " +
           ratio(tilt) +
           " (the symmetry axis of its head tilts toward the track centre), and an "
           "inclination of " +
           ratio(applied_inclination) + " is applied on top, about " + ratio(total) +
           " in total: a pre-inclined rail file needs no further inclination "
           "(--inclination 0, TrackSetup::rail_inclination = 0)";
  }
  return {};
}

namespace detail::formats {

// Checks the points of a file in the project's conventions (CSV), which are not normalised:
// a wheel whose flange lies at positive s or that is upside down is an error; a rail that
// looks mirrored or tilted gets a warning note.
inline void check_conventions(const ProfileReadReport& r, std::vector<std::string>& notes) {
  const ProfilePoints& p = r.points;
  const std::size_t n = p.size();
  if (n < 2) return;
  if (r.kind == ProfileKind::kWheel) {
    const auto [lo, hi] = std::minmax_element(p.vertical.begin(), p.vertical.end());
    std::vector<double> zs = p.vertical;
    std::nth_element(zs.begin(), zs.begin() + static_cast<std::ptrdiff_t>(n / 2), zs.end());
    const double median = zs[n / 2];
    const auto i_lo = static_cast<std::size_t>(lo - p.vertical.begin());
    const auto i_hi = static_cast<std::size_t>(hi - p.vertical.begin());
    if (median - *lo > 2.0 * (*hi - median) && median - *lo > 0.010)
      throw InputError(p.source, p.lines.empty() ? 0 : p.lines[i_lo],
                       "the wheel profile looks upside down: its lowest point (s = " +
                           detail::format_mm(p.lateral[i_lo]) + " mm) lies " +
                           detail::format_mm(median - *lo) +
                           " mm below the median, as a flange would if F pointed toward smaller "
                           "radius; F must grow toward larger radius (the flange up): negate the "
                           "second column");
    const double tip = p.lateral[i_hi];
    if (*hi - median > 0.010 && tip > 0.5 * (p.lateral.front() + p.lateral.back()))
      throw InputError(p.source, p.lines.empty() ? 0 : p.lines[i_hi],
                       "the flange (highest point, s = " + detail::format_mm(tip) +
                           " mm) lies on the field side: the project's wheel convention has s "
                           "positive toward the field side, the flange at negative s; negate the "
                           "first column (s -> -s)");
  } else {
    // A wheel given as the rail: its flange stands far above the other points at one end, where
    // a rail head's highest point is its crown, inside the profile and a few mm above the rest.
    const auto top = std::max_element(p.vertical.begin(), p.vertical.end());
    const auto i_top = static_cast<std::size_t>(top - p.vertical.begin());
    std::vector<double> zs = p.vertical;
    std::nth_element(zs.begin(), zs.begin() + static_cast<std::ptrdiff_t>(n / 2), zs.end());
    const double span = p.lateral.back() - p.lateral.front();
    const double from_end =
        std::min(p.lateral[i_top] - p.lateral.front(), p.lateral.back() - p.lateral[i_top]);
    if (*top - zs[n / 2] > 0.015 && from_end < 0.25 * span)
      throw InputError(p.source, p.lines.empty() ? 0 : p.lines[i_top],
                       "the rail profile looks like a wheel: its highest point (y = " +
                           detail::format_mm(p.lateral[i_top]) + " mm) lies " +
                           detail::format_mm(*top - zs[n / 2]) +
                           " mm above the median of the points, near the end of the profile, as "
                           "a flange would; a rail head's highest point is its crown: check that "
                           "the wheel and rail files are not swapped");
    const std::size_t lo = 0, hi = n - 1;
    if (p.vertical[hi] < p.vertical[lo] - 0.003)
      notes.push_back("warning: the rail reaches deeper at +y (" +
                      detail::format_mm(p.vertical[hi]) + " mm) than at -y (" +
                      detail::format_mm(p.vertical[lo]) +
                      " mm): check that the gauge side is at negative y");
  }
}

}  // namespace detail::formats

}  // namespace wheelset
