// wheelset/io/csv.hpp — the project's own profile CSV format: reading and writing.
//
// Owns CsvOptions, parse_profile_csv, read_profile_csv, write_profile_csv (ProfilePoints is in
// profile/points.hpp).
// Files are in millimetres (the CSV `units` option allows metres); everything in memory is metres.
//
// Coordinate conventions of profile files (see README, "Conventions"):
//  - wheel: first column s, lateral position from the taping line, positive toward the field side
//    (away from the flange); second column F(s), positive toward larger radius (flange points up);
//    the rolling radius is r0 + F(s).
//  - rail: first column y, lateral, positive toward the field side (gauge side at negative y);
//    second column z, vertical, up; origin on the rail's axis at the top of the head. A rail file
//    is un-inclined unless the user says it is pre-inclined.
//
// Profile CSV format (read_profile_csv / parse_profile_csv):
//  - Text, one point per line: exactly two numeric columns, lateral then vertical, in millimetres
//    (or in metres with `units=m`, i.e. CsvOptions::unit_to_metre = 1; any factor is allowed).
//  - Separator, chosen per line: a semicolon if the line has one, else a comma if it has one, else
//    whitespace (tabs and/or spaces, runs count as one). Spaces and tabs around a comma or
//    semicolon are ignored. The decimal separator is always '.'; a decimal comma is an error.
//  - Numbers: decimal or scientific notation as in C (12.5, -0.75, .5, 1.2e-3, 4E+2), with an
//    optional leading '+'. Parsing does not depend on the locale. No thousands separators, quotes,
//    hexadecimal, NaN or infinity.
//  - '#' starts a comment, on a line of its own or after the values; blank lines are ignored.
//  - Breaks: a comment line `# breaks: v1, v2, ...` (lateral values in the file's units,
//    separated by commas or blanks; several such lines add up) lists points where the curve is
//    only C1 or C0 (ProfilePoints::breaks; the spline is split there). Each value must repeat
//    the lateral value of a point of the file (to 1e-9 of its unit). AnalyticProfile::sample(
//    step, true) gives the junctions of a standard profile where the curvature jumps (the
//    bundled profiles/ do not carry them yet: README, "Known limits").
//  - Header: the first line that is not blank or a comment is a header, and is skipped, if none of
//    its fields is a number, not even one with a decimal comma (e.g. `s_mm,F_mm`). Only that line
//    may be a header.
//  - A UTF-8 byte order mark at the start of the file and CRLF (Windows) line endings are accepted.
//    Files with CR-only (old Mac) line endings are rejected.
//  - Exactly two columns: a line with one column, an empty column (`1,,2`, `1,2,`) or with three or
//    more columns is an error. A third column is deliberately not tolerated: silently dropping data
//    hides files with a leading index column, swapped columns or several profiles side by side.
//  - The lateral coordinate must be strictly monotone: strictly increasing, or strictly decreasing
//    over the whole file (a decreasing file is reversed, so ProfilePoints are always increasing;
//    the line numbers travel with the points). Two consecutive points with the same lateral value
//    are a "duplicate point" error; a change of direction is a "profile loops back" error.
//  - At least CsvOptions::min_points points (default 10; values below 2 count as 2).
//  - Plausible size, after unit conversion: lateral extent (|last - first|) from 5 to 500 mm and
//    vertical extent (max - min) at most 500 mm; anything else almost always means wrong units.
// Every problem throws InputError with a message "FILE:LINE: problem; what to do", values quoted in
// the file's own units. The line of the whole-file errors: "too few points" reports the last line
// of the file, the extent errors the line of the first point.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "wheelset/detail/format.hpp"
#include "wheelset/error.hpp"
#include "wheelset/profile/points.hpp"

namespace wheelset {

// Options of the CSV reader.
struct CsvOptions {
  double unit_to_metre = 1e-3;  // metres per file unit: 1e-3 for millimetres (default), 1.0 for m
  std::size_t min_points = 10;  // fewer points than this is an error (values below 2 count as 2)
};

namespace detail {

inline bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

inline std::string_view trim_blanks(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

enum class NumberStatus { kOk, kNotANumber, kOutOfRange };

// Parses the whole of `text` as a double (locale-independent), with an optional leading '+'.
inline NumberStatus parse_number(std::string_view text, double& value) {
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '+' || text.front() == '-'))
      return NumberStatus::kNotANumber;
  }
  if (text.empty()) return NumberStatus::kNotANumber;
  const char* const end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec == std::errc::invalid_argument || ptr != end) return NumberStatus::kNotANumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  return NumberStatus::kOk;
}

// True if `field` would be a number with its one comma read as a decimal point ("1,5").
inline bool is_decimal_comma_number(std::string_view field) {
  const auto comma = field.find(',');
  if (comma == std::string_view::npos || field.find(',', comma + 1) != std::string_view::npos)
    return false;
  std::string dotted(field);
  dotted[comma] = '.';
  double ignored = 0.0;
  return parse_number(dotted, ignored) == NumberStatus::kOk;
}

// Whitespace-separated fields (runs of blanks count as one).
inline std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

// Splits a trimmed, non-empty line into fields; `separator` is set to ';', ',' or ' '
// (whitespace).
inline std::vector<std::string_view> split_fields(std::string_view line, char& separator) {
  std::vector<std::string_view> fields;
  if (line.find(';') != std::string_view::npos) {
    separator = ';';
  } else if (line.find(',') != std::string_view::npos) {
    separator = ',';
  } else {
    separator = ' ';
    return split_whitespace(line);
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t pos = line.find(separator, start);
    if (pos == std::string_view::npos) {
      fields.push_back(trim_blanks(line.substr(start)));
      break;
    }
    fields.push_back(trim_blanks(line.substr(start, pos - start)));
    start = pos + 1;
  }
  return fields;
}

inline const char* separator_name(char separator) {
  switch (separator) {
    case ';':
      return "semicolons";
    case ',':
      return "commas";
    default:
      return "whitespace";
  }
}

// Name of the file's unit in messages.
inline std::string unit_name(double unit_to_metre) {
  if (unit_to_metre == 1e-3) return "mm";
  if (unit_to_metre == 1.0) return "m";
  return "file units (1 unit = " + format_exact(unit_to_metre) + " m)";
}

}  // namespace detail

namespace detail::csv {

// The rows of a profile CSV as read: file units, file order, with their lines and the breaks.
struct Rows {
  std::vector<double> lateral, vertical;
  std::vector<int> lines;
  std::vector<double> breaks;  // in file units
  std::vector<int> break_lines;
  int direction = 0;  // +1 increasing, -1 decreasing, 0 not known yet
  int last_line = 0;
};

// The line without a UTF-8 byte order mark (line 1) and the CR of a CRLF ending; a CR inside
// the line (old Mac line endings) is an error.
inline std::string_view strip_line_ending(std::string_view line, int line_no,
                                          const std::string& source) {
  if (line_no == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.find('\r') != std::string_view::npos)
    throw InputError(source, line_no,
                     "carriage return inside the line: the file has old Mac (CR-only) line "
                     "endings; convert it to LF or CRLF line endings");
  return line;
}

// The values of a comment line `# breaks: v1, v2, ...` (commas or blanks between them).
inline void read_breaks(std::string_view list_text, int line_no, const std::string& source,
                        Rows& rows) {
  std::string list(list_text);
  std::replace(list.begin(), list.end(), ',', ' ');
  for (const std::string_view field : split_whitespace(list)) {
    double v = 0.0;
    if (parse_number(field, v) != NumberStatus::kOk || !std::isfinite(v))
      throw InputError(source, line_no,
                       "break value '" + std::string(field) +
                           "' is not a number: write '# breaks:' followed by lateral "
                           "values of points, such as '# breaks: -10.5, 10.5'");
    rows.breaks.push_back(v);
    rows.break_lines.push_back(line_no);
  }
}

// The line without its comment; a `# breaks:` comment on a line of its own adds its values.
inline std::string_view strip_comment(std::string_view line, int line_no, const std::string& source,
                                      Rows& rows) {
  const auto hash = line.find('#');
  if (hash == std::string_view::npos) return line;
  const std::string_view comment = trim_blanks(line.substr(hash + 1));
  constexpr std::string_view kBreaks = "breaks:";
  if (trim_blanks(line.substr(0, hash)).empty() && comment.substr(0, kBreaks.size()) == kBreaks)
    read_breaks(comment.substr(kBreaks.size()), line_no, source, rows);
  return line.substr(0, hash);
}

// The two values of a data line (trimmed, not empty). False for the header: the first line with
// content (`first_content`) when none of its fields is a number, not even with a decimal comma.
inline bool parse_values(std::string_view line, int line_no, const std::string& source,
                         bool first_content, std::array<double, 2>& out) {
  char separator = ' ';
  const std::vector<std::string_view> fields = split_fields(line, separator);
  std::vector<double> values(fields.size(), 0.0);
  std::vector<NumberStatus> status(fields.size());
  bool any_number = false;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    status[k] = parse_number(fields[k], values[k]);
    if (status[k] != NumberStatus::kNotANumber || is_decimal_comma_number(fields[k]))
      any_number = true;
  }
  if (first_content && !any_number) return false;  // the header line

  for (std::size_t k = 0; k < fields.size(); ++k)
    if (fields[k].empty())
      throw InputError(source, line_no,
                       "column " + std::to_string(k + 1) +
                           " is empty (two separators in a row, or one at the start or end of "
                           "the line); write exactly two values per line, lateral and vertical");
  if (fields.size() == 1)
    throw InputError(source, line_no,
                     "only 1 column found ('" + std::string(fields[0]) +
                         "'); two are expected, lateral and vertical, separated by a comma, "
                         "semicolon, tab or spaces");
  if (fields.size() > 2)
    throw InputError(source, line_no,
                     std::to_string(fields.size()) + " columns found (separated by " +
                         separator_name(separator) +
                         "); two are expected, lateral and vertical: remove the extra columns");
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string field(fields[k]);
    const std::string column = "column " + std::to_string(k + 1);
    if (status[k] == NumberStatus::kNotANumber) {
      std::string hint;
      if (is_decimal_comma_number(field))
        hint = " (a decimal comma is not accepted)";
      else if (!any_number)
        hint = " (only the first non-comment line may be a header)";
      throw InputError(source, line_no,
                       column + " value '" + field + "' is not a number" + hint +
                           ": write plain decimal numbers with a '.', such as 12.5, -0.75 or "
                           "1.2e-3");
    }
    if (status[k] == NumberStatus::kOutOfRange)
      throw InputError(
          source, line_no,
          column + " value '" + field + "' is out of the range of a double: check the number");
    if (!std::isfinite(values[k]))
      throw InputError(source, line_no,
                       column + " value '" + field +
                           "' is not a finite number (NaN or infinity): replace it with the "
                           "measured value or delete the line");
  }
  out = {values[0], values[1]};
  return true;
}

// Appends a point; the lateral coordinate must stay strictly monotone (no duplicate point, no
// change of direction).
inline void append_point(Rows& rows, const std::array<double, 2>& values, int line_no,
                         const std::string& source) {
  if (!rows.lateral.empty()) {
    const double previous = rows.lateral.back();
    const double current = values[0];
    if (current == previous)
      throw InputError(source, line_no,
                       "duplicate point: lateral coordinate " + format_exact(current) +
                           " on line " + std::to_string(line_no) + " repeats line " +
                           std::to_string(rows.lines.back()) +
                           "; delete one of the two lines (the lateral coordinate must be "
                           "strictly monotone)");
    const int step = current > previous ? 1 : -1;
    if (rows.direction == 0) {
      rows.direction = step;
    } else if (step != rows.direction) {
      throw InputError(source, line_no,
                       "profile loops back at line " + std::to_string(line_no) +
                           " (lateral coordinate goes back from " + format_exact(previous) +
                           " to " + format_exact(current) +
                           "): a profile must be a graph over the lateral coordinate; it " +
                           (rows.direction > 0 ? "increases" : "decreases") + " from line " +
                           std::to_string(rows.lines.front()) + " to line " +
                           std::to_string(rows.lines.back()) +
                           ", so check the order of the points or delete the part that folds back");
    }
  }
  rows.lateral.push_back(values[0]);
  rows.vertical.push_back(values[1]);
  rows.lines.push_back(line_no);
}

// The reading phase: every line of `in`, checked line by line.
inline Rows read_rows(std::istream& in, const std::string& source) {
  Rows rows;
  bool seen_content = false;
  std::string raw;
  int line_no = 0;
  while (std::getline(in, raw)) {
    ++line_no;
    std::string_view line = strip_line_ending(raw, line_no, source);
    line = trim_blanks(strip_comment(line, line_no, source, rows));
    if (line.empty()) continue;
    const bool first_content = !seen_content;
    seen_content = true;
    std::array<double, 2> values{};
    if (!parse_values(line, line_no, source, first_content, values)) continue;  // the header
    append_point(rows, values, line_no, source);
  }
  if (in.bad())
    throw InputError(source, line_no,
                     "read error after this line: check that the file is complete and readable");
  rows.last_line = line_no;
  return rows;
}

// The whole-file checks: enough points, a plausible lateral and vertical extent.
inline void check_rows(const Rows& rows, const CsvOptions& options, std::size_t min_points,
                       const std::string& unit, const std::string& source) {
  const std::size_t n = rows.lateral.size();
  if (n < min_points)
    throw InputError(source, rows.last_line,
                     "only " + std::to_string(n) + (n == 1 ? " point" : " points") +
                         " found; a profile needs at least " + std::to_string(min_points) +
                         ": check that this is the complete profile file");

  const std::vector<double>& lateral = rows.lateral;
  const std::vector<double>& vertical = rows.vertical;
  const std::vector<int>& lines = rows.lines;
  const bool in_mm = options.unit_to_metre == 1e-3;
  const bool in_m = options.unit_to_metre == 1.0;
  const double lateral_extent = std::abs(lateral.back() - lateral.front());
  const double lateral_extent_m = lateral_extent * options.unit_to_metre;
  if (!(lateral_extent_m >= 5e-3 && lateral_extent_m <= 0.5)) {
    const bool small = lateral_extent_m < 5e-3;
    std::string advice;
    if (small && in_mm && lateral_extent_m * 1e3 >= 5e-3 && lateral_extent_m * 1e3 <= 0.5)
      advice = "if the file is in metres, pass units=m (CsvOptions::unit_to_metre = 1)";
    else if (!small && in_m && lateral_extent_m * 1e-3 >= 5e-3 && lateral_extent_m * 1e-3 <= 0.5)
      advice =
          "if the file is in millimetres, do not pass units=m (CsvOptions::unit_to_metre = "
          "0.001)";
    else
      advice = "check the units (read as " + unit + ") and that the file holds one whole profile";
    throw InputError(
        source, lines.front(),
        "implausible lateral extent " + format_approx(lateral_extent) + " " + unit + " (from " +
            format_exact(lateral.front()) + " on line " + std::to_string(lines.front()) + " to " +
            format_exact(lateral.back()) + " on line " + std::to_string(lines.back()) +
            "); a profile spans 5 to 500 mm, so the units are probably wrong: " + advice);
  }
  const auto [min_it, max_it] = std::minmax_element(vertical.begin(), vertical.end());
  const double vertical_extent = *max_it - *min_it;
  if (!(vertical_extent * options.unit_to_metre <= 0.5)) {
    const auto i_min = static_cast<std::size_t>(min_it - vertical.begin());
    const auto i_max = static_cast<std::size_t>(max_it - vertical.begin());
    throw InputError(
        source, lines.front(),
        "implausible vertical extent " + format_approx(vertical_extent) + " " + unit + " (from " +
            format_exact(*min_it) + " on line " + std::to_string(lines[i_min]) + " to " +
            format_exact(*max_it) + " on line " + std::to_string(lines[i_max]) +
            "); a profile is at most 500 mm high, so the units are probably wrong or a "
            "value is mistyped: check the units (read as " +
            unit + ") and these two lines");
  }
}

// The rows as ProfilePoints: increasing, in metres, each break on one of the points.
inline ProfilePoints to_points(Rows rows, const CsvOptions& options, const std::string& unit,
                               const std::string& source) {
  if (rows.direction < 0) {
    std::reverse(rows.lateral.begin(), rows.lateral.end());
    std::reverse(rows.vertical.begin(), rows.vertical.end());
    std::reverse(rows.lines.begin(), rows.lines.end());
  }
  const std::size_t n = rows.lateral.size();
  ProfilePoints points;
  points.source = source;
  points.lateral.reserve(n);
  points.vertical.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    points.lateral.push_back(rows.lateral[i] * options.unit_to_metre);
    points.vertical.push_back(rows.vertical[i] * options.unit_to_metre);
  }
  for (std::size_t k = 0; k < rows.breaks.size(); ++k) {
    const double b = rows.breaks[k];
    const auto at = std::find_if(rows.lateral.begin(), rows.lateral.end(), [&](double x) {
      return std::abs(x - b) <= 1e-9 * std::max(1.0, std::abs(b));
    });
    if (at == rows.lateral.end())
      throw InputError(source, rows.break_lines[k],
                       "break at " + format_exact(b) + " " + unit +
                           " is not one of the profile's points: a break must repeat the "
                           "lateral value of a point; correct it or delete it");
    points.breaks.push_back(*at * options.unit_to_metre);
  }
  std::sort(points.breaks.begin(), points.breaks.end());
  points.lines = std::move(rows.lines);
  return points;
}

}  // namespace detail::csv

// Reads a profile CSV (format above) from `in`; `source_name` names the input in messages and
// becomes ProfilePoints::source. Throws InputError on any problem. In phases: the options, the
// lines one by one (detail::csv::read_rows), the whole-file checks, the points in metres.
inline ProfilePoints parse_profile_csv(std::istream& in, const std::string& source_name,
                                       const CsvOptions& options = {}) {
  if (!(options.unit_to_metre > 0.0) || !std::isfinite(options.unit_to_metre))
    throw InputError(source_name, 0,
                     "CsvOptions::unit_to_metre is " + detail::format_exact(options.unit_to_metre) +
                         ": it must be a positive number of metres per file unit (0.001 for "
                         "millimetres, 1 for metres)");
  const std::size_t min_points = std::max<std::size_t>(options.min_points, 2);
  const std::string unit = detail::unit_name(options.unit_to_metre);
  detail::csv::Rows rows = detail::csv::read_rows(in, source_name);
  detail::csv::check_rows(rows, options, min_points, unit, source_name);
  return detail::csv::to_points(std::move(rows), options, unit, source_name);
}

// Reads the profile CSV file at `path` (format above); ProfilePoints::source is the path.
inline ProfilePoints read_profile_csv(const std::filesystem::path& path,
                                      const CsvOptions& options = {}) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(name, 0,
                     "profile file not found: check the path (relative paths start from the "
                     "current directory " +
                         std::filesystem::current_path(ec).string() + ")");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(name, 0, "is a directory, not a profile file: check the path");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(name, 0,
                     "cannot open the profile file for reading: check the path and the file's "
                     "permissions");
  return parse_profile_csv(in, name, options);
}

namespace detail {
// Writes `text` to path.tmp and renames it over `path`: a failed write leaves the old file (or
// none) and no partial one. Errors name `path` and say what to do.
inline void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::string name = path.string();
  const std::filesystem::path tmp = name + ".tmp";
  std::error_code ignored;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw InputError(name, 0,
                       "cannot open " + tmp.string() + " for writing: check the directory");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(tmp, ignored);
      throw InputError(name, 0, "write failed (disk full?): nothing written");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ignored);
    throw InputError(name, 0, "cannot replace the file (" + ec.message() + "): nothing written");
  }
}
}  // namespace detail

// Writes `points` as a two-column CSV in millimetres with 15 significant digits (so reading it
// back gives the values to about 1e-15 relative, while round values stay short: 12.5, not
// 12.500000000000002), each line of each entry of `comments` as a `# ` line first, then a header
// line. Numbers are written in the "C" locale. Writes to a temporary file and renames it, so a
// failure never leaves a half-written file behind (nor the temporary file).
inline void write_profile_csv(const std::filesystem::path& path, const ProfilePoints& points,
                              const std::vector<std::string>& comments,
                              const std::string& lateral_name = "lateral_mm",
                              const std::string& vertical_name = "vertical_mm") {
  const std::string name = path.string();
  if (points.lateral.size() != points.vertical.size())
    throw InputError(name, 0,
                     "not written: the profile has " + std::to_string(points.lateral.size()) +
                         " lateral but " + std::to_string(points.vertical.size()) +
                         " vertical values");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points.lateral[i]) || !std::isfinite(points.vertical[i]))
      throw InputError(name, 0,
                       "not written: point " + std::to_string(i) + " of the profile is not finite");
  std::ostringstream out;
  out.imbue(std::locale::classic());
  for (const auto& c : comments) {
    std::istringstream comment_lines(c);
    std::string comment_line;
    bool any = false;
    while (std::getline(comment_lines, comment_line)) {
      out << "# " << comment_line << '\n';
      any = true;
    }
    if (!any) out << "#\n";
  }
  out << std::setprecision(15);
  if (!points.breaks.empty()) {
    out << "# breaks:";
    for (std::size_t k = 0; k < points.breaks.size(); ++k)
      out << (k ? ", " : " ") << points.breaks[k] * 1e3;
    out << '\n';
  }
  out << lateral_name << ',' << vertical_name << '\n';
  for (std::size_t i = 0; i < points.size(); ++i)
    out << points.lateral[i] * 1e3 << ',' << points.vertical[i] * 1e3 << '\n';
  detail::write_file_atomically(path, out.str());
}

}  // namespace wheelset
