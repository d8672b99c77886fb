// wheelset/io/miniprof.hpp — the MiniProf profile reader (.ban rail, .whl wheel).
//
// MiniProf (.ban rail, .whl wheel), two header generations:
//  - key=value lines (Filename=, XYPoints=, ColumnDef=X,Y[,A,C…] …) up to the first blank line;
//    header lines starting with '"' are commented out and ignored; the data follow, one point a
//    line in the columns named by ColumnDef (X lateral, Y vertical); data rows starting with '"'
//    are skipped (counted in the notes).
//  - "MINIPROF 101 …" on the first line, a few text lines (file name, stock, an Sd/Sh/qR line)
//    up to the first blank line, then rows X Y third-column.
//  Units mm. MiniProf's X of a rail points toward the gauge side (both files at hand), so
//  y = −X; Y of a rail is detected as up or down from the shape (the head's top is the extreme
//  next to the middle of the lateral range) and made up. X of a wheel runs from the back of the
//  flange toward the field side and Y is toward larger radius (F = Y).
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
#include "wheelset/io/detail/orientation.hpp"
#include "wheelset/io/detail/text.hpp"
#include "wheelset/io/format.hpp"
#include "wheelset/io/normalise.hpp"

namespace wheelset {

// Parses a MiniProf .ban (rail) or .whl (wheel) profile held in `text`; `source` names it in
// messages (its extension tells wheel from rail). See the top of the file.
inline ProfileReadReport parse_miniprof_profile(std::string_view text, const std::string& source,
                                                const ProfileFormatOptions& options = {}) {
  using detail::formats::parse_value;
  const std::string& file = source;
  const std::filesystem::path path(source);
  const std::vector<std::string> lines = detail::formats::split_lines(text);
  std::vector<std::string> notes;
  std::size_t i = 0;
  while (i < lines.size() && detail::trim_blanks(lines[i]).empty()) ++i;
  if (i == lines.size()) throw InputError(file, 0, "the file is empty");
  const bool old_format = detail::trim_blanks(lines[i]).substr(0, 8) == "MINIPROF";
  std::size_t col_x = 0, col_y = 1, min_cols = 2;
  bool wheel_hint = false;
  int columndef_line = 0;
  double x_offset = 0.0, y_offset = 0.0;
  for (; i < lines.size(); ++i) {
    const std::string_view line = detail::trim_blanks(lines[i]);
    if (line.empty()) break;  // end of the header
    const int line_no = static_cast<int>(i) + 1;
    if (old_format) {
      if (line.find("Sd/Sh/qR") != std::string_view::npos) wheel_hint = true;
      continue;
    }
    if (line.front() == '"') continue;  // commented-out header line
    const auto key_value = detail::formats::split_key_value(line);
    if (!key_value)
      throw InputError(file, line_no,
                       "header line '" + std::string(line) +
                           "' is not key=value: the MiniProf header ends at the first blank "
                           "line");
    const auto [key, value] = *key_value;
    if (key == "ColumnDef") {
      std::vector<std::string> cols;
      std::string cur;
      for (char c : value) {
        if (c == ',') {
          cols.push_back(std::string(detail::trim_blanks(cur)));
          cur.clear();
        } else {
          cur += c;
        }
      }
      cols.push_back(std::string(detail::trim_blanks(cur)));
      const auto fx = std::find(cols.begin(), cols.end(), "X");
      const auto fy = std::find(cols.begin(), cols.end(), "Y");
      if (fx == cols.end() || fy == cols.end())
        throw InputError(file, line_no,
                         "ColumnDef=" + std::string(value) +
                             " names no X or no Y column: X (lateral) and Y (vertical) are "
                             "needed");
      col_x = static_cast<std::size_t>(fx - cols.begin());
      col_y = static_cast<std::size_t>(fy - cols.begin());
      min_cols = cols.size();
      columndef_line = line_no;
    } else if (key == "XOffset" && !value.empty()) {
      x_offset = parse_value(file, line_no, value, "XOffset");
    } else if (key == "YOffset" && !value.empty()) {
      y_offset = parse_value(file, line_no, value, "YOffset");
    }
  }
  if (i == lines.size())
    throw InputError(file, static_cast<int>(lines.size()),
                     "no blank line ending the header, so no data: not a MiniProf profile");
  if (old_format) {
    notes.push_back("MiniProf 101 header (lines 1-" + std::to_string(i) +
                    "), columns X Y (the third ignored)");
  } else if (columndef_line > 0) {
    notes.push_back("ColumnDef (line " + std::to_string(columndef_line) + "): X is column " +
                    std::to_string(col_x + 1) + ", Y column " + std::to_string(col_y + 1));
  } else {
    notes.push_back("no ColumnDef: X Y taken from columns 1 and 2");
  }
  if (x_offset != 0.0 || y_offset != 0.0)
    notes.push_back(
        "warning: XOffset/YOffset are not zero and were not applied (their meaning "
        "is not established)");
  std::vector<detail::formats::RawPoint> p;
  std::size_t skipped = 0;
  int first_skipped = 0;
  for (++i; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    const std::string_view line = detail::trim_blanks(lines[i]);
    if (line.empty()) continue;
    if (line.front() == '"') {
      if (skipped++ == 0) first_skipped = line_no;
      continue;
    }
    const auto f = detail::formats::split_whitespace(line);
    if (f.size() < std::max(min_cols, std::max(col_x, col_y) + 1))
      throw InputError(file, line_no,
                       std::to_string(f.size()) + " columns in a data row, " +
                           std::to_string(std::max(min_cols, std::max(col_x, col_y) + 1)) +
                           " expected (ColumnDef): check the row");
    const double x = parse_value(file, line_no, f[col_x], "X value");
    const double y = parse_value(file, line_no, f[col_y], "Y value");
    p.push_back({x * 1e-3, y * 1e-3, line_no});
  }
  if (skipped > 0)
    notes.push_back("skipped " + std::to_string(skipped) +
                    " data row(s) starting with '\"' (first at line " +
                    std::to_string(first_skipped) + ")");
  notes.push_back("units: mm");
  ProfileKind kind = ProfileKind::kRail;
  const std::string ext = detail::formats::lower_ext(path);
  if (options.kind) {
    kind = *options.kind;
    if (ext == ".whl" || ext == ".ban")
      detail::formats::check_declared_kind(kind,
                                           ext == ".whl" ? ProfileKind::kWheel : ProfileKind::kRail,
                                           "extension " + ext, file, 0);
    notes.push_back("kind given by the caller");
  } else if (ext == ".whl") {
    kind = ProfileKind::kWheel;
    notes.push_back("wheel (extension .whl)");
  } else if (ext == ".ban") {
    notes.push_back("rail (extension .ban)");
  } else if (wheel_hint) {
    kind = ProfileKind::kWheel;
    notes.push_back("wheel (Sd/Sh/qR line in the header)");
  } else {
    throw InputError(file, 0,
                     "cannot tell wheel from rail (extension neither .whl nor .ban): say which "
                     "(ProfileFormatOptions::kind)");
  }
  if (p.size() >= 2 && kind == ProfileKind::kRail) {
    for (auto& q : p) q.x = -q.x;
    notes.push_back("rail: MiniProf X points toward the gauge side, y = -X");
    // Up or down from the shape; MiniProf's own sense (its writer's) is up.
    if (detail::formats::rail_axis_points_down(p, /*if_even=*/false)) {
      for (auto& q : p) q.z = -q.z;
      notes.push_back("rail: Y points down (the head's top is the lowest value), z = -Y");
    } else {
      notes.push_back("rail: Y points up, z = Y");
    }
  } else if (kind == ProfileKind::kWheel) {
    notes.push_back("wheel: s = X, F = Y (toward larger radius)");
  }
  return detail::formats::finish_profile(std::move(p), kind, file,
                                         old_format ? "MiniProf 101" : "MiniProf", std::move(notes),
                                         options, static_cast<int>(lines.size()));
}

// Reads a MiniProf profile file (parse_miniprof_profile).
inline ProfileReadReport read_miniprof_profile(const std::filesystem::path& path,
                                               const ProfileFormatOptions& options = {}) {
  return parse_miniprof_profile(detail::formats::read_text(path), path.string(), options);
}

}  // namespace wheelset
