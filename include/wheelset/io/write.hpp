// wheelset/io/write.hpp — the profile writers of every format (format_profile, write_profile);
// each reader of io/ reads its writer's output back unchanged (to the 15 significant digits
// written). Files are written atomically (a temporary file renamed).
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <iomanip>
#include <locale>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/io/format.hpp"

namespace wheelset {

// --- writers ---------------------------------------------------------------------------------

// `points` (project conventions, metres) as the text of a profile file in `format`, in mm with
// 15 significant digits; `comments` go where the format has comments (CSV '#', SIMPACK '!',
// MiniProf quoted header lines, GENSYS '#', Vampire title lines). Each format's axes are those
// its reader undoes (see the readers):
//  - CSV: as write_profile_csv (header lateral_mm,vertical_mm);
//  - SIMPACK: header type 0/1, units.len.f = 1000; wheel y = s, z = F; rail y, z = -z_up;
//  - MiniProf (key=value generation, ColumnDef=X,Y): wheel X = s (origin on the taping line,
//    not the back of the flange), Y = F; rail X = -y, Y = z_up;
//  - GENSYS: wheel Y = -s, Z = F; rail Y = -y, Z = -z_up;
//  - Vampire: WHEELPROFILE with TREADDATUM 0 and FLANGEBACK at -back_to_taping_line, or
//    RAILPROFILE; rows y_left z_left y_right z_right with both sides the same, z downward.
inline std::string format_profile(const ProfilePoints& points, ProfileKind kind,
                                  ProfileFormat format,
                                  const std::vector<std::string>& comments = {},
                                  double back_to_taping_line = 0.070) {
  if (points.lateral.size() != points.vertical.size())
    throw InputError(points.source, 0,
                     "not written: the profile has " + std::to_string(points.lateral.size()) +
                         " lateral but " + std::to_string(points.vertical.size()) +
                         " vertical values");
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!std::isfinite(points.lateral[i]) || !std::isfinite(points.vertical[i]))
      throw InputError(points.source, 0,
                       "not written: point " + std::to_string(i) + " of the profile is not finite");
  std::ostringstream out;
  out.imbue(std::locale::classic());
  const bool wheel = kind == ProfileKind::kWheel;
  std::vector<std::string> comment_lines;
  for (const auto& c : comments) {
    std::istringstream in(c);
    std::string line;
    bool any = false;
    while (std::getline(in, line)) comment_lines.push_back(line), any = true;
    if (!any) comment_lines.emplace_back();
  }
  auto rows = [&](auto&& write_row) {
    out << std::setprecision(15);
    for (std::size_t i = 0; i < points.size(); ++i)
      write_row(points.lateral[i] * 1e3, points.vertical[i] * 1e3);
  };
  switch (format) {
    case ProfileFormat::kCsv:
      for (const auto& c : comment_lines) out << (c.empty() ? "#" : "# " + c) << '\n';
      out << "lateral_mm,vertical_mm\n";
      rows([&](double y, double z) { out << y << ',' << z << '\n'; });
      break;
    case ProfileFormat::kSimpack:
      for (const auto& c : comment_lines) out << "! " << c << '\n';
      out << "header.begin\n  version = 1\n  type = " << (wheel ? 1 : 0)
          << "   ! 0 = rail, 1 = wheel\nheader.end\nspline.begin\n  units.len.f = 1000.\n"
             "  point.begin\n";
      rows([&](double y, double z) { out << "    " << y << ' ' << (wheel ? z : -z) << '\n'; });
      out << "  point.end\nspline.end\n";
      break;
    case ProfileFormat::kMiniprof: {
      std::string filename = std::filesystem::path(points.source).filename().string();
      std::erase_if(filename, [](char c) { return c == '\n' || c == '\r'; });
      out << "Filename=" << filename << '\n';
      for (const auto& c : comment_lines) out << "\"Comment=" << c << "\"\n";
      out << "XYPoints=" << points.size() << "\nColumnDef=X,Y\n\n";
      rows([&](double y, double z) { out << (wheel ? y : -y) << ' ' << z << '\n'; });
      break;
    }
    case ProfileFormat::kGensys:
      for (const auto& c : comment_lines) out << (c.empty() ? "#" : "# " + c) << '\n';
      out << (wheel ? "# GENSYS wheel profile: Y toward the track centre, Z down, mm\n"
                    : "# GENSYS rail profile: Y toward the track centre, Z down, mm\n");
      rows([&](double y, double z) { out << -y << ' ' << (wheel ? z : -z) << '\n'; });
      break;
    case ProfileFormat::kVampire: {
      if (comment_lines.empty()) comment_lines.push_back(wheel ? "wheel profile" : "rail profile");
      for (const auto& c : comment_lines) out << (c.empty() ? "-" : c) << '\n';
      out << (wheel ? "WHEELPROFILE\n" : "RAILPROFILE\n");
      if (wheel) {
        out << std::setprecision(15) << "TREADDATUM 0\nFLANGEBACK " << -back_to_taping_line * 1e3
            << '\n';
      }
      rows([&](double y, double z) {
        const double zd = wheel ? z : -z;
        out << y << ' ' << zd << ' ' << y << ' ' << zd << '\n';
      });
      break;
    }
  }
  return out.str();
}

// Writes format_profile(...) to `path` through a temporary file that is renamed, so a failure
// never leaves a half-written file (nor the temporary one).
inline void write_profile(const std::filesystem::path& path, const ProfilePoints& points,
                          ProfileKind kind, ProfileFormat format,
                          const std::vector<std::string>& comments = {},
                          double back_to_taping_line = 0.070) {
  detail::write_file_atomically(
      path, format_profile(points, kind, format, comments, back_to_taping_line));
}

}  // namespace wheelset
