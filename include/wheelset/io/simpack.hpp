// wheelset/io/simpack.hpp — the SIMPACK profile reader (.prw wheel, .prr rail).
//
// SIMPACK (.prw/.prr). Lines: '!' starts a comment; `header.begin … header.end` holds `type`
// (0 rail, 1 wheel); `spline.begin … spline.end` holds processing keywords `key = value` and the
// points between `point.begin` and `point.end`, one per line: y z [weight] in length units.
// The keywords are numbered in SIMPACK's own file comments ("1: Minimum point distance",
// "2: shift", "3: rotation", "4: boundary", "5: mirror", "6: inversion", "7: units"); this
// reader applies them in that order, which is an assumption (the files at hand only exercise
// mirror.y, inversion and units, where the order does not matter):
//   1. point.dist.min d > 0: a point closer than d to the previous kept point is dropped;
//   2. shift.y, shift.z: added to y and z;
//   3. rotate a (angle units, units.ang.f = a[user]/a[rad]): (y, z) rotated by a about x,
//      y' = y cos a − z sin a, z' = y sin a + z cos a (sense assumed);
//   4. bound.y.min/max, bound.z.min/max: points outside [min, max] are dropped; min ≥ max means
//      "no bound" (SIMPACK writes min = 1, max = 0 for that);
//   5. mirror.y = 1: y → −y; mirror.z = 1: z → −z;
//   6. inversion = 1: the order of the points is reversed (no effect here: the points are
//      returned ordered by the lateral coordinate anyway);
//   7. units.len.f f (l[user]/l[m], 1000 for mm; default 1000): metres = value / f.
// SIMPACK's profile z axis points down (toward the rail for a wheel, into the rail for a rail):
// the wheel's F is z, the rail's z (up) is −z. The SIMPACK lateral axis is kept (wheel: the
// flange must then lie at the low end, rail: the gauge side at negative y, as in the Manchester
// benchmark files); the wheel's orientation and origin are checked as described below.
//
// The points then go through the normaliser (io/normalise.hpp). Errors: InputError
// "FILE:LINE: problem; what to do".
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
#include "wheelset/io/normalise.hpp"

namespace wheelset {

// Parses a SIMPACK .prw (wheel) or .prr (rail) profile held in `text`; `source` names it in
// messages (its extension tells wheel from rail when the header has no type). See the top of
// the file.
inline ProfileReadReport parse_simpack_profile(std::string_view text, const std::string& source,
                                               const ProfileFormatOptions& options = {}) {
  using detail::formats::parse_value;
  const std::string& file = source;
  const std::filesystem::path path(source);
  const std::vector<std::string> lines = detail::formats::split_lines(text);
  std::optional<ProfileKind> kind;
  int type_line = 0;
  double dist_min = 0.0, shift_y = 0.0, shift_z = 0.0, rotate = 0.0, len_f = 1000.0, ang_f = 1.0;
  double bymin = 1.0, bymax = 0.0, bzmin = 1.0, bzmax = 0.0;
  bool mirror_y = false, mirror_z = false, inversion = false, len_f_given = false;
  enum class Block { kNone, kHeader, kSpline, kPoints } block = Block::kNone;
  std::vector<detail::formats::RawPoint> p;
  bool seen_points = false, seen_end = false;
  int line_no = 0;
  for (const std::string& raw : lines) {
    ++line_no;
    const std::string_view line = detail::formats::strip_comment(raw, '!');
    if (line.empty()) continue;
    if (block == Block::kPoints) {
      if (line == "point.end") {
        block = Block::kSpline;
        seen_end = true;
        continue;
      }
      const auto f = detail::formats::split_whitespace(line);
      if (f.size() < 2 || f.size() > 3)
        throw InputError(file, line_no,
                         std::to_string(f.size()) +
                             " columns in a point row; SIMPACK point rows are 'y z' or "
                             "'y z weight'");
      const double y = parse_value(file, line_no, f[0], "y value");
      const double z = parse_value(file, line_no, f[1], "z value");
      p.push_back({y, z, line_no});
      continue;
    }
    if (line == "header.begin") {
      block = Block::kHeader;
      continue;
    }
    if (line == "header.end" || line == "spline.end") {
      block = Block::kNone;
      continue;
    }
    if (line == "spline.begin") {
      block = Block::kSpline;
      continue;
    }
    if (line == "point.begin") {
      if (block != Block::kSpline)
        throw InputError(file, line_no,
                         "point.begin outside a spline.begin ... spline.end block: check the "
                         "file structure");
      block = Block::kPoints;
      seen_points = true;
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos)
      throw InputError(file, line_no,
                       "'" + std::string(line) +
                           "' is neither a keyword (key = value) nor a block marker: check the "
                           "SIMPACK file");
    const std::string key(detail::trim_blanks(line.substr(0, eq)));
    const std::string_view value = detail::trim_blanks(line.substr(eq + 1));
    auto number = [&] { return parse_value(file, line_no, value, "value of " + key); };
    auto flag = [&] {
      const double v = number();
      if (v != 0.0 && v != 1.0)
        throw InputError(file, line_no, key + " must be 0 or 1, not " + std::string(value));
      return v == 1.0;
    };
    if (block == Block::kHeader) {
      if (key == "type") {
        const double t = number();
        if (t != 0.0 && t != 1.0)
          throw InputError(file, line_no,
                           "type must be 0 (rail) or 1 (wheel), not " + std::string(value));
        kind = t == 1.0 ? ProfileKind::kWheel : ProfileKind::kRail;
        type_line = line_no;
      }
      continue;  // version and others: not needed
    }
    if (block != Block::kSpline) continue;
    if (key == "point.dist.min")
      dist_min = number();
    else if (key == "shift.y")
      shift_y = number();
    else if (key == "shift.z")
      shift_z = number();
    else if (key == "rotate")
      rotate = number();
    else if (key == "bound.y.min")
      bymin = number();
    else if (key == "bound.y.max")
      bymax = number();
    else if (key == "bound.z.min")
      bzmin = number();
    else if (key == "bound.z.max")
      bzmax = number();
    else if (key == "mirror.y")
      mirror_y = flag();
    else if (key == "mirror.z")
      mirror_z = flag();
    else if (key == "inversion")
      inversion = flag();
    else if (key == "units.len.f") {
      len_f = number();
      len_f_given = true;
      if (!(len_f > 0.0))
        throw InputError(file, line_no, "units.len.f must be positive (1000 for mm)");
    } else if (key == "units.ang.f") {
      ang_f = number();
      if (!(ang_f > 0.0))
        throw InputError(file, line_no, "units.ang.f must be positive (1 for rad)");
    }
    // approx.smooth, file, comment, type (of the original data): not used.
  }
  if (!seen_points)
    throw InputError(file, line_no,
                     "no point.begin ... point.end block found: not a SIMPACK profile file");
  if (!seen_end)
    throw InputError(file, line_no, "point.begin without point.end: the file is incomplete");
  std::vector<std::string> notes;
  if (options.kind) {
    kind = options.kind;
    notes.push_back("kind given by the caller");
  } else if (kind) {
    notes.push_back(std::string("type = ") +
                    (*kind == ProfileKind::kWheel ? "1 (wheel)" : "0 (rail)") + " (line " +
                    std::to_string(type_line) + ")");
  } else {
    const std::string ext = detail::formats::lower_ext(path);
    if (ext == ".prw")
      kind = ProfileKind::kWheel;
    else if (ext == ".prr")
      kind = ProfileKind::kRail;
    else
      throw InputError(file, 0,
                       "no 'type' in the header and the extension is neither .prw nor .prr: "
                       "say whether it is a wheel or a rail (ProfileFormatOptions::kind)");
    notes.push_back("no type in the header: kind from the extension " + ext);
  }
  const int last_line = line_no;
  // 1. minimum point distance
  if (dist_min > 0.0) {
    std::vector<detail::formats::RawPoint> kept;
    for (const auto& q : p)
      if (kept.empty() || std::hypot(q.x - kept.back().x, q.z - kept.back().z) >= dist_min)
        kept.push_back(q);
    notes.push_back("point.dist.min = " + detail::format_exact(dist_min) + ": dropped " +
                    std::to_string(p.size() - kept.size()) + " point(s)");
    p = std::move(kept);
  }
  // 2. shift
  if (shift_y != 0.0 || shift_z != 0.0) {
    for (auto& q : p) q.x += shift_y, q.z += shift_z;
    notes.push_back("shift.y = " + detail::format_exact(shift_y) +
                    ", shift.z = " + detail::format_exact(shift_z) + " applied");
  }
  // 3. rotation
  if (rotate != 0.0) {
    const double a = rotate / ang_f, c = std::cos(a), s = std::sin(a);
    for (auto& q : p) {
      const double y = q.x, z = q.z;
      q.x = y * c - z * s;
      q.z = y * s + z * c;
    }
    notes.push_back("rotate = " + detail::format_exact(rotate) + " (" + detail::format_approx(a) +
                    " rad) applied: y' = y cos - z sin, z' = y sin + z cos");
  }
  // 4. bounds
  auto bound = [&](bool on_y, double lo, double hi) {
    if (!(lo < hi)) return;
    const std::size_t before = p.size();
    std::erase_if(p, [&](const detail::formats::RawPoint& q) {
      const double v = on_y ? q.x : q.z;
      return v < lo || v > hi;
    });
    notes.push_back(std::string("bound.") + (on_y ? "y" : "z") + " [" + detail::format_exact(lo) +
                    ", " + detail::format_exact(hi) + "] applied: dropped " +
                    std::to_string(before - p.size()) + " point(s)");
  };
  bound(true, bymin, bymax);
  bound(false, bzmin, bzmax);
  // 5. mirror
  if (mirror_y) {
    for (auto& q : p) q.x = -q.x;
    notes.push_back("mirror.y = 1: y -> -y");
  }
  if (mirror_z) {
    for (auto& q : p) q.z = -q.z;
    notes.push_back("mirror.z = 1: z -> -z");
  }
  // 6. inversion
  if (inversion) {
    std::reverse(p.begin(), p.end());
    notes.push_back(
        "inversion = 1: point order reversed (the result is ordered by lateral "
        "coordinate anyway)");
  }
  // 7. units
  for (auto& q : p) q.x /= len_f, q.z /= len_f;
  notes.push_back("units.len.f = " + detail::format_exact(len_f) +
                  (len_f_given ? "" : " (default)") + ": metres = value / " +
                  detail::format_exact(len_f));
  // SIMPACK z points down.
  if (*kind == ProfileKind::kRail) {
    for (auto& q : p) q.z = -q.z;
    notes.push_back("rail: SIMPACK z points down, z_up = -z; gauge side kept at negative y");
  } else {
    notes.push_back("wheel: SIMPACK z points down (toward larger radius), F = z");
  }
  return detail::formats::finish_profile(std::move(p), *kind, file, "SIMPACK", std::move(notes),
                                         options, last_line);
}

// Reads a SIMPACK profile file (parse_simpack_profile).
inline ProfileReadReport read_simpack_profile(const std::filesystem::path& path,
                                              const ProfileFormatOptions& options = {}) {
  return parse_simpack_profile(detail::formats::read_text(path), path.string(), options);
}

}  // namespace wheelset
