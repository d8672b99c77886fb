// wheelset/io/format.hpp — what every profile reader of io/ returns and takes: the profile kinds
// and formats, ProfileReadReport (the points in the project's conventions, metres, plus notes on
// what was applied) and ProfileFormatOptions.
//
// The project's conventions (README, "Conventions"):
//  - metres;
//  - wheel: s from the taping line, positive toward the field side (flange at negative s), F
//    positive toward larger radius;
//  - rail: y positive toward the field side (gauge side at negative y), z up.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/profile/points.hpp"
#include "wheelset/side.hpp"

namespace wheelset {

enum class ProfileKind { kWheel, kRail };
enum class ProfileFormat { kCsv, kSimpack, kMiniprof, kGensys, kVampire };

inline const char* profile_format_name(ProfileFormat f) {
  switch (f) {
    case ProfileFormat::kSimpack:
      return "SIMPACK";
    case ProfileFormat::kMiniprof:
      return "MiniProf";
    case ProfileFormat::kGensys:
      return "GENSYS";
    case ProfileFormat::kVampire:
      return "Vampire";
    default:
      return "CSV";
  }
}

struct ProfileReadReport {
  ProfilePoints points;  // normalised, metres, lateral strictly increasing
  ProfileKind kind = ProfileKind::kWheel;
  std::string format;  // "SIMPACK", "MiniProf", "MiniProf 101", "GENSYS", "Vampire", "CSV"
  std::vector<std::string> notes;  // what was applied and dropped, in order
};

struct ProfileFormatOptions {
  std::optional<ProfileKind> kind;     // overrides the kind from the file (type, extension)
  double back_to_taping_line = 0.070;  // [m] used when a wheel is measured from its back face
  std::size_t min_points = 10;         // after trimming
  double fold_noise = 5e-5;            // [m] smaller steps back of the lateral coordinate are noise
  std::optional<ProfileFormat> format;  // overrides the format detection (extension, content)
  std::optional<Side> side;             // the side read from a file with both (Vampire); left
  bool repair_zigzags = true;           // repair zig-zags of stitched measurements
  double zigzag_max_depth = 1e-3;       // [m] deeper steps back are fold-backs (trimmed)
};

}  // namespace wheelset
