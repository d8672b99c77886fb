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

namespace detail::simpack {

// The processing keywords of a spline block (the top of the file), as written.
struct Keywords {
  double dist_min = 0.0;                                      // 1. point.dist.min
  double shift_y = 0.0, shift_z = 0.0;                        // 2. shift.y, shift.z
  double rotate = 0.0, ang_f = 1.0;                           // 3. rotate, units.ang.f
  double bymin = 1.0, bymax = 0.0, bzmin = 1.0, bzmax = 0.0;  // 4. bound.*: min ≥ max is none
  bool mirror_y = false, mirror_z = false;                    // 5. mirror.y, mirror.z
  bool inversion = false;                                     // 6. inversion
  double len_f = 1000.0;                                      // 7. units.len.f
  bool len_f_given = false;
};

// What a SIMPACK file says: the header's type (if any), the keywords and the points as written.
struct Contents {
  std::optional<ProfileKind> kind;  // from `type` in the header
  int type_line = 0;
  Keywords keywords;
  std::vector<formats::RawPoint> points;  // y, z as in the file
  int last_line = 0;
};

// A point row `y z [weight]`.
inline formats::RawPoint parse_point_row(std::string_view line, const std::string& file,
                                         int line_no) {
  const auto [y, z] = formats::parse_pair_row(
      formats::split_whitespace(line), 2, 3, file, line_no,
      " columns in a point row; SIMPACK point rows are 'y z' or 'y z weight'",
      {"y value", "z value"});
  return {y, z, line_no};
}

// The value of `key` as a number, and as a flag (0 or 1).
inline double number(const std::string& key, std::string_view value, const std::string& file,
                     int line_no) {
  return formats::parse_value(file, line_no, value, "value of " + key);
}
inline bool flag(const std::string& key, std::string_view value, const std::string& file,
                 int line_no) {
  const double v = number(key, value, file, line_no);
  if (v != 0.0 && v != 1.0)
    throw InputError(file, line_no, key + " must be 0 or 1, not " + std::string(value));
  return v == 1.0;
}

// `type = 0|1` of the header; the other header keywords (version, ...) are not needed.
inline void read_header_keyword(const std::string& key, std::string_view value,
                                const std::string& file, int line_no, Contents& c) {
  if (key != "type") return;
  const double t = number(key, value, file, line_no);
  if (t != 0.0 && t != 1.0)
    throw InputError(file, line_no,
                     "type must be 0 (rail) or 1 (wheel), not " + std::string(value));
  c.kind = t == 1.0 ? ProfileKind::kWheel : ProfileKind::kRail;
  c.type_line = line_no;
}

// A processing keyword of a spline block. approx.smooth, file, comment, type (of the original
// data): not used.
inline void read_spline_keyword(const std::string& key, std::string_view value,
                                const std::string& file, int line_no, Keywords& k) {
  struct Number {
    const char* key;
    double Keywords::*field;
  };
  static constexpr Number kNumbers[] = {
      {"point.dist.min", &Keywords::dist_min}, {"shift.y", &Keywords::shift_y},
      {"shift.z", &Keywords::shift_z},         {"rotate", &Keywords::rotate},
      {"bound.y.min", &Keywords::bymin},       {"bound.y.max", &Keywords::bymax},
      {"bound.z.min", &Keywords::bzmin},       {"bound.z.max", &Keywords::bzmax}};
  struct Flag {
    const char* key;
    bool Keywords::*field;
  };
  static constexpr Flag kFlags[] = {{"mirror.y", &Keywords::mirror_y},
                                    {"mirror.z", &Keywords::mirror_z},
                                    {"inversion", &Keywords::inversion}};
  for (const Number& n : kNumbers)
    if (key == n.key) {
      k.*n.field = number(key, value, file, line_no);
      return;
    }
  for (const Flag& f : kFlags)
    if (key == f.key) {
      k.*f.field = flag(key, value, file, line_no);
      return;
    }
  if (key == "units.len.f") {
    k.len_f = number(key, value, file, line_no);
    k.len_f_given = true;
    if (!(k.len_f > 0.0))
      throw InputError(file, line_no, "units.len.f must be positive (1000 for mm)");
  } else if (key == "units.ang.f") {
    k.ang_f = number(key, value, file, line_no);
    if (!(k.ang_f > 0.0))
      throw InputError(file, line_no, "units.ang.f must be positive (1 for rad)");
  }
}

// The parse phase: the blocks, the keywords and the points of `text`, nothing applied yet.
inline Contents parse_contents(std::string_view text, const std::string& file) {
  enum class Block { kNone, kHeader, kSpline, kPoints } block = Block::kNone;
  Contents c;
  bool seen_points = false, seen_end = false;
  int line_no = 0;
  for (const std::string& raw : formats::split_lines(text)) {
    ++line_no;
    const std::string_view line = formats::strip_comment(raw, '!');
    if (line.empty()) continue;
    if (block == Block::kPoints) {
      if (line == "point.end") {
        block = Block::kSpline;
        seen_end = true;
        continue;
      }
      c.points.push_back(parse_point_row(line, file, line_no));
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
    const auto key_value = formats::split_key_value(line);
    if (!key_value)
      throw InputError(file, line_no,
                       "'" + std::string(line) +
                           "' is neither a keyword (key = value) nor a block marker: check the "
                           "SIMPACK file");
    const std::string key(key_value->first);
    const std::string_view value = key_value->second;
    if (block == Block::kHeader)
      read_header_keyword(key, value, file, line_no, c);
    else if (block == Block::kSpline)
      read_spline_keyword(key, value, file, line_no, c.keywords);
  }
  if (!seen_points)
    throw InputError(file, line_no,
                     "no point.begin ... point.end block found: not a SIMPACK profile file");
  if (!seen_end)
    throw InputError(file, line_no, "point.begin without point.end: the file is incomplete");
  c.last_line = line_no;
  return c;
}

// Wheel or rail: the caller's, else the header's type, else the extension.
inline ProfileKind resolve_kind(const Contents& c, const ProfileFormatOptions& options,
                                const std::string& file, std::vector<std::string>& notes) {
  if (options.kind) {
    const std::string ext = formats::lower_ext(std::filesystem::path(file));
    if (c.kind)
      formats::check_declared_kind(*options.kind, *c.kind,
                                   *c.kind == ProfileKind::kWheel ? "type = 1" : "type = 0", file,
                                   c.type_line);
    else if (ext == ".prw" || ext == ".prr")
      formats::check_declared_kind(*options.kind,
                                   ext == ".prw" ? ProfileKind::kWheel : ProfileKind::kRail,
                                   "extension " + ext, file, 0);
    notes.push_back("kind given by the caller");
    return *options.kind;
  }
  if (c.kind) {
    notes.push_back(std::string("type = ") +
                    (*c.kind == ProfileKind::kWheel ? "1 (wheel)" : "0 (rail)") + " (line " +
                    std::to_string(c.type_line) + ")");
    return *c.kind;
  }
  const std::string ext = formats::lower_ext(std::filesystem::path(file));
  ProfileKind kind = ProfileKind::kRail;
  if (ext == ".prw")
    kind = ProfileKind::kWheel;
  else if (ext != ".prr")
    throw InputError(file, 0,
                     "no 'type' in the header and the extension is neither .prw nor .prr: "
                     "say whether it is a wheel or a rail (ProfileFormatOptions::kind)");
  notes.push_back("no type in the header: kind from the extension " + ext);
  return kind;
}

// The seven steps, in SIMPACK's order (the top of the file); each adds its note when it applies.
using Points = std::vector<formats::RawPoint>;

// 1. point.dist.min: a point closer than d to the previous kept point is dropped.
inline void drop_close_points(Points& p, double dist_min, std::vector<std::string>& notes) {
  if (!(dist_min > 0.0)) return;
  Points kept;
  for (const auto& q : p)
    if (kept.empty() || std::hypot(q.x - kept.back().x, q.z - kept.back().z) >= dist_min)
      kept.push_back(q);
  notes.push_back("point.dist.min = " + format_exact(dist_min) + ": dropped " +
                  std::to_string(p.size() - kept.size()) + " point(s)");
  p = std::move(kept);
}

// 2. shift.y, shift.z: added to y and z.
inline void shift(Points& p, double shift_y, double shift_z, std::vector<std::string>& notes) {
  if (shift_y == 0.0 && shift_z == 0.0) return;
  for (auto& q : p) q.x += shift_y, q.z += shift_z;
  notes.push_back("shift.y = " + format_exact(shift_y) + ", shift.z = " + format_exact(shift_z) +
                  " applied");
}

// 3. rotate (angle units, units.ang.f = a[user]/a[rad]): (y, z) rotated about x.
inline void rotate(Points& p, double rotate, double ang_f, std::vector<std::string>& notes) {
  if (rotate == 0.0) return;
  const double a = rotate / ang_f, c = std::cos(a), s = std::sin(a);
  for (auto& q : p) {
    const double y = q.x, z = q.z;
    q.x = y * c - z * s;
    q.z = y * s + z * c;
  }
  notes.push_back("rotate = " + format_exact(rotate) + " (" + format_approx(a) +
                  " rad) applied: y' = y cos - z sin, z' = y sin + z cos");
}

// 4. bound.y.min/max, bound.z.min/max: points outside [min, max] are dropped (min ≥ max: none).
inline void bound(Points& p, bool on_y, double lo, double hi, std::vector<std::string>& notes) {
  if (!(lo < hi)) return;
  const std::size_t before = p.size();
  std::erase_if(p, [&](const formats::RawPoint& q) {
    const double v = on_y ? q.x : q.z;
    return v < lo || v > hi;
  });
  notes.push_back(std::string("bound.") + (on_y ? "y" : "z") + " [" + format_exact(lo) + ", " +
                  format_exact(hi) + "] applied: dropped " + std::to_string(before - p.size()) +
                  " point(s)");
}

// 5. mirror.y = 1: y → −y; mirror.z = 1: z → −z.
inline void mirror(Points& p, bool mirror_y, bool mirror_z, std::vector<std::string>& notes) {
  if (mirror_y) {
    for (auto& q : p) q.x = -q.x;
    notes.push_back("mirror.y = 1: y -> -y");
  }
  if (mirror_z) {
    for (auto& q : p) q.z = -q.z;
    notes.push_back("mirror.z = 1: z -> -z");
  }
}

// 6. inversion = 1: the order of the points is reversed.
inline void invert(Points& p, bool inversion, std::vector<std::string>& notes) {
  if (!inversion) return;
  std::reverse(p.begin(), p.end());
  notes.push_back(
      "inversion = 1: point order reversed (the result is ordered by lateral "
      "coordinate anyway)");
}

// 7. units.len.f f (l[user]/l[m]): metres = value / f.
inline void to_metres(Points& p, double len_f, bool given, std::vector<std::string>& notes) {
  for (auto& q : p) q.x /= len_f, q.z /= len_f;
  notes.push_back("units.len.f = " + format_exact(len_f) + (given ? "" : " (default)") +
                  ": metres = value / " + format_exact(len_f));
}

// SIMPACK's z points down: a rail's z up is −z, a wheel's F is z.
inline void z_up(Points& p, ProfileKind kind, std::vector<std::string>& notes) {
  if (kind == ProfileKind::kRail) {
    for (auto& q : p) q.z = -q.z;
    notes.push_back("rail: SIMPACK z points down, z_up = -z; gauge side kept at negative y");
  } else {
    notes.push_back("wheel: SIMPACK z points down (toward larger radius), F = z");
  }
}

}  // namespace detail::simpack

// Parses a SIMPACK .prw (wheel) or .prr (rail) profile held in `text`; `source` names it in
// messages (its extension tells wheel from rail when the header has no type). See the top of
// the file: the keywords are read first, then the seven steps are applied in order.
inline ProfileReadReport parse_simpack_profile(std::string_view text, const std::string& source,
                                               const ProfileFormatOptions& options = {}) {
  namespace sp = detail::simpack;
  sp::Contents c = sp::parse_contents(text, source);
  std::vector<std::string> notes;
  const ProfileKind kind = sp::resolve_kind(c, options, source, notes);
  const sp::Keywords& k = c.keywords;
  sp::Points& p = c.points;
  sp::drop_close_points(p, k.dist_min, notes);  // 1
  sp::shift(p, k.shift_y, k.shift_z, notes);    // 2
  sp::rotate(p, k.rotate, k.ang_f, notes);      // 3
  sp::bound(p, true, k.bymin, k.bymax, notes);  // 4
  sp::bound(p, false, k.bzmin, k.bzmax, notes);
  sp::mirror(p, k.mirror_y, k.mirror_z, notes);     // 5
  sp::invert(p, k.inversion, notes);                // 6
  sp::to_metres(p, k.len_f, k.len_f_given, notes);  // 7
  sp::z_up(p, kind, notes);
  return detail::formats::finish_profile(std::move(p), kind, source, "SIMPACK", std::move(notes),
                                         options, c.last_line);
}

// Reads a SIMPACK profile file (parse_simpack_profile).
inline ProfileReadReport read_simpack_profile(const std::filesystem::path& path,
                                              const ProfileFormatOptions& options = {}) {
  return parse_simpack_profile(detail::formats::read_text(path), path.string(), options);
}

}  // namespace wheelset
