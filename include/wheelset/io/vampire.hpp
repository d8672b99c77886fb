// wheelset/io/vampire.hpp — the Vampire-style profile reader (.whe wheel, .rai rail); its
// assumptions are listed at parse_vampire_profile().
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

// Parses a Vampire-style profile, `.whe` (wheel) or `.rai` (rail), held in `text`. The public
// descriptions of this format are incomplete; this reader accepts what they agree on and
// documents its choices (each is also said in the notes):
//  - lines before the header keyword are a title (kept in the notes); '#' and '!' start comments;
//  - the header keyword WHEELPROFILE or RAILPROFILE (case-insensitive, first word of a line)
//    says the kind (ProfileFormatOptions::kind overrides it);
//  - keyword lines `KEY value` (or `KEY = value`, `KEY, value`) up to the first data row:
//    TREADDATUM (wheel: lateral coordinate of the tread datum, the taping line), FLANGEBACK
//    (wheel: lateral coordinate of the flange back; used when TREADDATUM is missing, with the
//    taping line ProfileFormatOptions::back_to_taping_line further toward the field side),
//    GAUGEPOINT (rail: lateral coordinate of the gauge point; reported, not applied, since the
//    track places the rail by its own gauge point); other keywords (and a single number, such
//    as a point count) are listed in the notes and ignored;
//  - data rows, mm: `y z` (both sides), `y z_left z_right`, or `y_left z_left y_right z_right`;
//    the side read is ProfileFormatOptions::side (default left); if the sides differ the notes
//    say by how much;
//  - assumed axes: lateral positive toward the field side, vertical positive downward (toward
//    larger radius for a wheel, into the rail for a rail), as in SIMPACK. Because this is an
//    assumption, the vertical sense is also checked from the shape (a wheel's flange is its
//    largest radius; a rail's head top is the vertical extreme next to the middle) and the
//    lateral sense from the flange side, and corrected with a note.
inline ProfileReadReport parse_vampire_profile(std::string_view text, const std::string& source,
                                               const ProfileFormatOptions& options = {}) {
  using detail::formats::parse_value;
  const std::vector<std::string> lines = detail::formats::split_lines(text);
  std::vector<std::string> notes;
  std::optional<ProfileKind> kind;
  int header_line = 0;
  std::optional<double> tread_datum, flange_back, gauge_point;
  int columns = 0, first_data = 0;
  std::vector<std::array<double, 4>> rows;
  std::vector<int> row_lines;
  std::string title;
  std::vector<std::string> ignored;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    std::string_view line = lines[i];
    if (const auto pos = line.find_first_of("#!"); pos != std::string_view::npos)
      line = line.substr(0, pos);
    line = detail::trim_blanks(line);
    if (line.empty()) continue;
    const auto f = detail::formats::split_free(line);
    if (f.empty()) continue;  // only separators
    if (header_line == 0) {
      const std::string word = detail::formats::upper(f.front());
      if (word == "WHEELPROFILE" || word == "RAILPROFILE") {
        header_line = line_no;
        kind = word == "WHEELPROFILE" ? ProfileKind::kWheel : ProfileKind::kRail;
      } else if (title.size() < 200) {
        title += (title.empty() ? "" : " / ") + std::string(line.substr(0, 200));
      }
      continue;
    }
    if (!detail::formats::is_number(f.front())) {
      if (first_data > 0)
        throw InputError(source, line_no,
                         "'" + std::string(line.substr(0, 60)) +
                             "' after the data rows (from line " + std::to_string(first_data) +
                             "): keywords come before the data; data rows are numbers only");
      const std::string key = detail::formats::upper(f.front());
      std::size_t v = 1;
      if (v < f.size() && f[v] == "=") ++v;
      std::string_view value = v < f.size() ? f[v] : std::string_view{};
      if (!value.empty() && value.front() == '=') value.remove_prefix(1);
      if (key == "TREADDATUM" || key == "FLANGEBACK" || key == "GAUGEPOINT") {
        if (value.empty())
          throw InputError(source, line_no, key + " without a value: write '" + key + " 0.0' (mm)");
        const double x = parse_value(source, line_no, value, "value of " + key) * 1e-3;
        (key == "TREADDATUM" ? tread_datum : key == "FLANGEBACK" ? flange_back : gauge_point) = x;
        notes.push_back(key + " = " + std::string(value) + " mm (line " + std::to_string(line_no) +
                        ")");
      } else {
        ignored.push_back(std::string(f.front().substr(0, 40)) + " (line " +
                          std::to_string(line_no) + ")");
      }
      continue;
    }
    if (first_data == 0 && f.size() == 1) {  // a point count, or another single number
      ignored.push_back("the single number " + std::string(f.front().substr(0, 40)) + " (line " +
                        std::to_string(line_no) + ")");
      continue;
    }
    if (f.size() < 2 || f.size() > 4)
      throw InputError(source, line_no,
                       std::to_string(f.size()) +
                           " values in a data row; Vampire profile rows are 'y z', 'y z_left "
                           "z_right' or 'y_left z_left y_right z_right' (mm): check the row");
    if (columns == 0) {
      columns = static_cast<int>(f.size());
      first_data = line_no;
    } else if (static_cast<int>(f.size()) != columns) {
      throw InputError(source, line_no,
                       std::to_string(f.size()) + " values in a data row, but " +
                           std::to_string(columns) + " in the first one (line " +
                           std::to_string(first_data) + "): every row needs the same columns");
    }
    std::array<double, 4> r{};
    for (std::size_t k = 0; k < f.size(); ++k)
      r[k] = parse_value(source, line_no, f[k], "column " + std::to_string(k + 1) + " value");
    rows.push_back(r);
    row_lines.push_back(line_no);
  }
  if (header_line == 0)
    throw InputError(source, static_cast<int>(lines.size()),
                     "no WHEELPROFILE or RAILPROFILE line: not a Vampire profile; if it is "
                     "another format, give it (ProfileFormatOptions::format)");
  if (!title.empty()) notes.insert(notes.begin(), "title: " + title);
  if (options.kind) {
    detail::formats::check_declared_kind(
        *options.kind, *kind, *kind == ProfileKind::kWheel ? "WHEELPROFILE" : "RAILPROFILE", source,
        header_line);
    kind = options.kind;
    notes.push_back("kind given by the caller");
  } else {
    notes.push_back(std::string(*kind == ProfileKind::kWheel ? "WHEELPROFILE" : "RAILPROFILE") +
                    " (line " + std::to_string(header_line) + ")");
  }
  if (!ignored.empty()) {
    std::string list;
    for (std::size_t k = 0; k < ignored.size() && k < 6; ++k) list += (k ? ", " : "") + ignored[k];
    if (ignored.size() > 6) list += ", ...";
    notes.push_back("ignored: " + list);
  }
  const bool right = options.side == Side::kRight;
  std::vector<detail::formats::RawPoint> p;
  double side_difference = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    double y = r[0], z = r[1];
    if (columns == 3) {
      z = right ? r[2] : r[1];
      side_difference = std::max(side_difference, std::abs(r[2] - r[1]));
    } else if (columns == 4) {
      y = right ? r[2] : r[0];
      z = right ? r[3] : r[1];
      side_difference =
          std::max(side_difference, std::max(std::abs(r[2] - r[0]), std::abs(r[3] - r[1])));
    }
    p.push_back({y * 1e-3, z * 1e-3, row_lines[k]});
  }
  if (columns >= 3)
    notes.push_back(
        std::string(right ? "right" : "left") + " side read (" + std::to_string(columns) +
        " columns" + (options.side ? ", side given by the caller" : ", the default") +
        "); the sides differ by up to " + detail::format_mm(side_difference * 1e-3) + " mm");
  notes.push_back("units: mm; assumed axes: lateral toward the field side, vertical downward");
  if (p.size() >= 2 && *kind == ProfileKind::kWheel) {
    // Vertical sense from the shape: the flange is far from the tread's median radius.
    std::vector<double> zs;
    for (const auto& q : p) zs.push_back(q.z);
    std::nth_element(zs.begin(), zs.begin() + static_cast<std::ptrdiff_t>(zs.size() / 2), zs.end());
    const double median = zs[zs.size() / 2];
    const auto [lo, hi] = std::minmax_element(
        p.begin(), p.end(), [](const auto& a, const auto& b) { return a.z < b.z; });
    if (median - lo->z > hi->z - median) {
      for (auto& q : p) q.z = -q.z;
      notes.push_back(
          "warning: the vertical axis points up in this file (the flange is the "
          "lowest part): F = -z");
    } else {
      notes.push_back("wheel: F = z (vertical down = toward larger radius)");
    }
    // Lateral sense from the flange side, then the origin from the datum keywords.
    const auto [xlo, xhi] = std::minmax_element(
        p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
    const double tip = std::max_element(p.begin(), p.end(), [](const auto& a, const auto& b) {
                         return a.z < b.z;
                       })->x;
    double sign = 1.0;
    if (tip - xlo->x > xhi->x - tip) {
      sign = -1.0;
      for (auto& q : p) q.x = -q.x;
      notes.push_back(
          "warning: the flange lies at the high lateral end: lateral axis reversed "
          "(s = -y) so the flange is at negative s");
    }
    if (tread_datum) {
      for (auto& q : p) q.x -= sign * *tread_datum;
      notes.push_back("s = lateral - TREADDATUM (taping line at the tread datum)");
      if (flange_back &&
          std::abs(sign * (*tread_datum - *flange_back) - options.back_to_taping_line) > 5e-4)
        notes.push_back("warning: the tread datum lies " +
                        detail::format_mm(sign * (*tread_datum - *flange_back)) +
                        " mm from the flange back, not " +
                        detail::format_mm(options.back_to_taping_line) + " mm");
    } else if (flange_back) {
      for (auto& q : p) q.x -= sign * *flange_back + options.back_to_taping_line;
      notes.push_back("no TREADDATUM: s = lateral - FLANGEBACK - " +
                      detail::format_mm(options.back_to_taping_line) +
                      " mm (taping line from the flange back)");
    } else {
      notes.push_back("no TREADDATUM or FLANGEBACK: lateral origin as in the file");
    }
  } else if (p.size() >= 2) {
    // Rail: up or down from the shape; Vampire's own sense (its writer's) is down.
    if (detail::formats::rail_axis_points_down(p, /*if_even=*/true)) {
      for (auto& q : p) q.z = -q.z;
      notes.push_back("rail: vertical down, z_up = -z");
    } else {
      notes.push_back(
          "warning: the vertical axis points up in this file (the head's top is the "
          "highest value): z_up = z");
    }
    if (gauge_point)
      notes.push_back(
          "GAUGEPOINT reported, not applied: the track places the rail by its own "
          "gauge point");
  }
  return detail::formats::finish_profile(std::move(p), *kind, source, "Vampire", std::move(notes),
                                         options, static_cast<int>(lines.size()));
}

// Reads a Vampire profile file (parse_vampire_profile).
inline ProfileReadReport read_vampire_profile(const std::filesystem::path& path,
                                              const ProfileFormatOptions& options = {}) {
  return parse_vampire_profile(detail::formats::read_text(path), path.string(), options);
}

}  // namespace wheelset
