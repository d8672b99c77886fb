// wheelset/io/detail/text.hpp — text helpers shared by the profile readers of io/: lines of a
// file, comments, fields, numbers with located errors.
#pragma once

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wheelset/detail/format.hpp"
#include "wheelset/error.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/io/format.hpp"

namespace wheelset {

namespace detail::formats {

struct RawPoint {
  double x = 0.0, z = 0.0;  // lateral, vertical
  int line = 0;
};

// Whitespace-separated fields: the CSV reader's splitter.
using wheelset::detail::split_whitespace;

inline std::string lower_ext(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// The lines of a text: a UTF-8 byte order mark and CR of CRLF endings removed. A text with CR
// but no LF (old Mac line endings) is split at the CRs.
inline std::vector<std::string> split_lines(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  const char eol = text.find('\n') == std::string_view::npos ? '\r' : '\n';
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find(eol, start);
    if (end == std::string_view::npos) end = text.size();
    std::string line(text.substr(start, end - start));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = end + 1;
  }
  return lines;
}

// The whole file at `path` (InputError if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw InputError(name, 0, "profile file not found: check the path");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(name, 0, "is a directory, not a profile file: check the path");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name, 0, "cannot open the profile file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(name, 0, "read error: check that the file is complete");
  return text.str();
}

inline std::vector<std::string> read_lines(const std::filesystem::path& path) {
  return split_lines(read_text(path));
}

inline double parse_value(const std::string& file, int line, std::string_view text,
                          const std::string& what) {
  double v = 0.0;
  if (parse_number(text, v) != NumberStatus::kOk || !std::isfinite(v))
    throw InputError(file, line,
                     what + " '" + std::string(text) +
                         "' is not a number: write a plain decimal number such as 12.5 or 1.2e-3");
  return v;
}

// The first two of the `fields` of a data row as numbers (`names` says which in messages: "y
// value", "z value"), the row checked first to have `min_fields` to `max_fields` fields; else
// InputError "<count><count_problem>", e.g. " columns in a point row; ... rows are 'y z'".
inline std::array<double, 2> parse_pair_row(const std::vector<std::string_view>& fields,
                                            std::size_t min_fields, std::size_t max_fields,
                                            const std::string& file, int line,
                                            std::string_view count_problem,
                                            const std::array<const char*, 2>& names) {
  if (fields.size() < min_fields || fields.size() > max_fields)
    throw InputError(file, line, std::to_string(fields.size()) + std::string(count_problem));
  const double first = parse_value(file, line, fields[0], names[0]);
  const double second = parse_value(file, line, fields[1], names[1]);
  return {first, second};
}

// A line `key = value` split at its first '=', both sides without blanks; none without a '='.
inline std::optional<std::pair<std::string_view, std::string_view>> split_key_value(
    std::string_view line) {
  const auto eq = line.find('=');
  if (eq == std::string_view::npos) return std::nullopt;
  return std::pair{trim_blanks(line.substr(0, eq)), trim_blanks(line.substr(eq + 1))};
}

inline std::string_view strip_comment(std::string_view line, char mark) {
  if (const auto pos = line.find(mark); pos != std::string_view::npos) line = line.substr(0, pos);
  return trim_blanks(line);
}

// Fields of a data row: separated by blanks, tabs or commas (Fortran free format).
inline std::vector<std::string_view> split_free(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (is_blank(line[i]) || line[i] == ',')) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_blank(line[i]) && line[i] != ',') ++i;
    if (i > start) fields.push_back(line.substr(start, i - start));
  }
  return fields;
}

inline std::string upper(std::string_view s) {
  std::string u(s);
  for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

inline bool is_number(std::string_view s) {
  double v = 0.0;
  return parse_number(s, v) == NumberStatus::kOk;
}

// The caller's kind against the one the file declares (its extension or header): a rail file
// given as the wheel (or the reverse) is an error that says so, not a profile read upside down.
inline void check_declared_kind(ProfileKind given, ProfileKind declared, std::string_view how,
                                const std::string& file, int line) {
  if (given == declared) return;
  const bool as_wheel = given == ProfileKind::kWheel;
  throw InputError(file, line,
                   std::string("the file is a ") + (as_wheel ? "rail" : "wheel") + " profile (" +
                       std::string(how) + ") but was given as the " +
                       (as_wheel ? "wheel" : "rail") +
                       ": swap the wheel and rail files (--profile/--rail, or the manifest's "
                       "wheel and rail columns)");
}

// Kind from the caller, else from the extension (`wheel_ext`, `rail_ext`), else an error.
inline ProfileKind kind_from(const ProfileFormatOptions& options, const std::filesystem::path& path,
                             std::string_view wheel_ext, std::string_view rail_ext,
                             std::vector<std::string>& notes, const std::string& file) {
  const std::string ext = lower_ext(path);
  if (options.kind) {
    if (ext == wheel_ext || ext == rail_ext)
      check_declared_kind(*options.kind,
                          ext == wheel_ext ? ProfileKind::kWheel : ProfileKind::kRail,
                          "extension " + ext, file, 0);
    notes.push_back("kind given by the caller");
    return *options.kind;
  }
  if (ext == wheel_ext) {
    notes.push_back("wheel (extension " + ext + ")");
    return ProfileKind::kWheel;
  }
  if (ext == rail_ext) {
    notes.push_back("rail (extension " + ext + ")");
    return ProfileKind::kRail;
  }
  throw InputError(file, 0,
                   "cannot tell wheel from rail (extension neither " + std::string(wheel_ext) +
                       " nor " + std::string(rail_ext) +
                       "): say which (ProfileFormatOptions::kind, --verbose shows what was read)");
}

}  // namespace detail::formats

}  // namespace wheelset
