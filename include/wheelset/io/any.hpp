// wheelset/io/any.hpp — the dispatcher of the profile readers: detect_profile_format (override,
// extension, content), parse_profile_any / read_profile_any, which add the plausibility checks
// every reader gets (units, wheel orientation, rail orientation and the tilt of a rail head).
//
// One reader per format, each normalised to the project's conventions (io/format.hpp) with notes
// on what was applied: io/csv.hpp (the project's CSV), io/simpack.hpp, io/miniprof.hpp,
// io/gensys.hpp, io/vampire.hpp; the writers of every format are in io/write.hpp. Measured
// profiles are repaired on the way (io/repair.hpp). Standard library only.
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

#include "wheelset/error.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/io/detail/text.hpp"
#include "wheelset/io/format.hpp"
#include "wheelset/io/gensys.hpp"
#include "wheelset/io/miniprof.hpp"
#include "wheelset/io/normalise.hpp"
#include "wheelset/io/simpack.hpp"
#include "wheelset/io/vampire.hpp"

namespace wheelset {

// The format of a profile: options.format, else the extension (.prw/.prr SIMPACK, .ban/.whl
// MiniProf, .wheel/.rail GENSYS, .whe/.rai Vampire, .csv CSV), else the content (SIMPACK:
// a point.begin or spline.begin line; MiniProf: MINIPROF on the first line or a ColumnDef=
// line; Vampire: a WHEELPROFILE or RAILPROFILE line), else CSV. A GENSYS file is two columns of
// numbers, like a whitespace CSV, so it is recognised by its extension only. `why` says how.
inline ProfileFormat detect_profile_format(std::string_view text, const std::string& source,
                                           const ProfileFormatOptions& options,
                                           std::string* why = nullptr) {
  auto say = [&](std::string s) {
    if (why) *why = std::move(s);
  };
  if (options.format) {
    say("format given by the caller");
    return *options.format;
  }
  const std::string ext = detail::formats::lower_ext(std::filesystem::path(source));
  const std::pair<const char*, ProfileFormat> by_ext[] = {
      {".prw", ProfileFormat::kSimpack},  {".prr", ProfileFormat::kSimpack},
      {".ban", ProfileFormat::kMiniprof}, {".whl", ProfileFormat::kMiniprof},
      {".wheel", ProfileFormat::kGensys}, {".rail", ProfileFormat::kGensys},
      {".whe", ProfileFormat::kVampire},  {".rai", ProfileFormat::kVampire},
      {".csv", ProfileFormat::kCsv}};
  for (const auto& [e, f] : by_ext)
    if (ext == e) {
      say("format from the extension " + ext);
      return f;
    }
  const std::vector<std::string> lines = detail::formats::split_lines(text.substr(0, 1 << 20));
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string_view line = detail::formats::strip_comment(lines[k], '!');
    const std::string where = " detected from the content (line " + std::to_string(k + 1) + ")";
    if (line == "point.begin" || line == "spline.begin") {
      say("SIMPACK format" + where);
      return ProfileFormat::kSimpack;
    }
    if ((k == 0 && line.substr(0, 8) == "MINIPROF") ||
        detail::trim_blanks(lines[k]).substr(0, 10) == "ColumnDef=") {
      say("MiniProf format" + where);
      return ProfileFormat::kMiniprof;
    }
    const auto f = detail::formats::split_free(line);
    if (!f.empty()) {
      const std::string word = detail::formats::upper(f.front());
      if (word == "WHEELPROFILE" || word == "RAILPROFILE") {
        say("Vampire format" + where);
        return ProfileFormat::kVampire;
      }
    }
  }
  say("no other format recognised: read as the project's CSV");
  return ProfileFormat::kCsv;
}

// Parses a profile held in `text`, in any supported format (detect_profile_format), and checks
// its plausibility: every reader's checks (finish_profile: units, orientation, fold-back,
// zig-zags, crossings), for CSV files (already in the project's conventions, nothing
// normalised; kind from options, wheel by default) the orientation checks of
// check_conventions when the kind is given, and for every rail the estimated tilt of its head.
inline ProfileReadReport parse_profile_any(std::string_view text, const std::string& source,
                                           const ProfileFormatOptions& options = {}) {
  std::string why;
  const ProfileFormat format = detect_profile_format(text, source, options, &why);
  ProfileReadReport r;
  switch (format) {
    case ProfileFormat::kSimpack:
      r = parse_simpack_profile(text, source, options);
      break;
    case ProfileFormat::kMiniprof:
      r = parse_miniprof_profile(text, source, options);
      break;
    case ProfileFormat::kGensys:
      r = parse_gensys_profile(text, source, options);
      break;
    case ProfileFormat::kVampire:
      r = parse_vampire_profile(text, source, options);
      break;
    case ProfileFormat::kCsv: {
      std::istringstream in{std::string(text)};
      r.points = parse_profile_csv(in, source, CsvOptions{1e-3, options.min_points});
      r.kind = options.kind.value_or(ProfileKind::kWheel);
      r.format = "CSV";
      r.notes.push_back("project CSV (profile_io.hpp): already in the project's conventions, mm");
      if (options.kind)
        detail::formats::check_conventions(r, r.notes);
      else
        r.notes.push_back("kind not given (wheel assumed): orientation not checked");
      break;
    }
  }
  r.notes.insert(r.notes.begin(), why);
  if (r.kind == ProfileKind::kRail) {
    const RailTilt t = estimate_rail_tilt(r.points);
    if (!t.determined)
      r.notes.push_back(
          "rail inclination already present: not determined (the file does not "
          "hold both sides of the head 1-8 mm below its top)");
    else if (std::abs(std::tan(t.tilt)) < 0.5 / 40.0)
      r.notes.push_back("rail inclination already present: none (head symmetric within " +
                        detail::format_approx(t.tilt * 1e3) + " mrad)");
    else
      r.notes.push_back(
          "rail inclination already present: the head tilts by " +
          detail::format_approx(t.tilt * 1e3) + " mrad (about 1:" +
          detail::format_approx(std::round(10.0 / std::abs(std::tan(t.tilt))) / 10.0) +
          (t.tilt > 0 ? ", toward the track centre: pre-inclined"
                      : ", away from the track centre: mirrored?") +
          ")");
  }
  return r;
}

// Reads a profile file in any supported format (parse_profile_any).
inline ProfileReadReport read_profile_any(const std::filesystem::path& path,
                                          const ProfileFormatOptions& options = {}) {
  if (detail::formats::lower_ext(path) == ".csv") {  // the CSV reader's own file messages
    std::error_code ec;
    if (!std::filesystem::exists(path, ec) || std::filesystem::is_directory(path, ec))
      (void)read_profile_csv(path);  // throws its InputError
  }
  return parse_profile_any(detail::formats::read_text(path), path.string(), options);
}

}  // namespace wheelset
