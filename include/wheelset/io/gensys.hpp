// wheelset/io/gensys.hpp — the GENSYS (KPF) profile reader (.wheel, .rail).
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

// Parses a GENSYS (KPF) profile, `.wheel` or `.rail`, held in `text`. The format, as the GENSYS
// KPF manual describes it: text, '#' starts a comment, one point a line, two numbers in mm
// (free format: blanks, tabs or commas between them), Y lateral and Z vertical.
//  - wheel: Y positive toward the track centre (toward the flange), Z positive downward (toward
//    larger radius), origin at the nominal running circle (the taping line): s = -Y, F = Z;
//  - rail: Y positive toward the track centre (toward the gauge side), Z positive downward,
//    origin on the top of the rail (GENSYS puts it 32.5 mm from the gauge point; the track
//    places a rail by its own gauge point, so the lateral origin is kept): y = -Y, z = -Z.
// Kind: ProfileFormatOptions::kind, else the extension (.wheel, .rail).
inline ProfileReadReport parse_gensys_profile(std::string_view text, const std::string& source,
                                              const ProfileFormatOptions& options = {}) {
  const std::vector<std::string> lines = detail::formats::split_lines(text);
  std::vector<std::string> notes;
  const ProfileKind kind = detail::formats::kind_from(options, std::filesystem::path(source),
                                                      ".wheel", ".rail", notes, source);
  std::vector<detail::formats::RawPoint> p;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    const std::string_view line = detail::formats::strip_comment(lines[i], '#');
    if (line.empty()) continue;
    const auto [y, z] = detail::formats::parse_pair_row(
        detail::formats::split_free(line), 2, 2, source, line_no,
        " values in a row; GENSYS profile rows are 'Y Z' in mm (comments start with '#'): check "
        "the row",
        {"Y value", "Z value"});
    p.push_back({-y * 1e-3, (kind == ProfileKind::kWheel ? z : -z) * 1e-3, line_no});
  }
  notes.push_back("units: mm");
  notes.push_back(kind == ProfileKind::kWheel
                      ? "wheel: GENSYS Y points toward the track centre (flange), Z down: s = -Y, "
                        "F = Z; origin on the nominal running circle (taping line)"
                      : "rail: GENSYS Y points toward the track centre (gauge side), Z down: "
                        "y = -Y, z = -Z; lateral origin kept (the rail is placed by its gauge "
                        "point)");
  return detail::formats::finish_profile(std::move(p), kind, source, "GENSYS", std::move(notes),
                                         options, static_cast<int>(lines.size()));
}

// Reads a GENSYS profile file (parse_gensys_profile).
inline ProfileReadReport read_gensys_profile(const std::filesystem::path& path,
                                             const ProfileFormatOptions& options = {}) {
  return parse_gensys_profile(detail::formats::read_text(path), path.string(), options);
}

}  // namespace wheelset
