#include "local_profiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>
#include <utility>

namespace wheelset::cli {
namespace {

// A knife edge: a crown of radius 1 µm, defined on ±0.4 µm around the contact.
constexpr double kKnifeRadius = 1e-6, kKnifeHalfWidth = 4e-7;

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

double parse_number(const std::string& key, const std::string& value) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v))
    throw std::invalid_argument(fmt::format(
        "--local: {}={} is not a number (write e.g. {}=0.05, SI units)", key, value, key));
  return v;
}

// The arc through the contact with slope h, on the part of [−half, half] where it is a graph.
ProfileCurve arc_curve(double h, double radius, double half, const char* name) {
  const CircularArc arc = CircularArc::through_origin(h, radius);
  const double reach = 0.999 * std::abs(radius);
  const double lo = std::max(-half, arc.centre_x - reach),
               hi = std::min(half, arc.centre_x + reach);
  return ProfileCurve(arc, lo, hi, name);
}

}  // namespace

LocalSpecification parse_local_specification(const std::string& text) {
  LocalSpecification spec;
  spec.text = text;
  std::map<std::string, std::string> values;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(',', begin), text.size());
    const std::string item = trim(std::string_view(text).substr(begin, end - begin));
    begin = end + 1;
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument(fmt::format(
          "--local: '{}' is not key=value (write e.g. \"r=0.46,d=0.75,h=0.05,c2r=-3.5\")", item));
    const std::string key = trim(std::string_view(item).substr(0, eq));
    const std::string value = trim(std::string_view(item).substr(eq + 1));
    if (!values.emplace(key, value).second)
      throw std::invalid_argument(fmt::format("--local: {} is given twice", key));
  }
  const std::map<std::string, double*> numbers = {{"r", &spec.r},
                                                  {"d", &spec.d},
                                                  {"h", &spec.h},
                                                  {"c2w", &spec.c2w},
                                                  {"c3w", &spec.c3w},
                                                  {"c4w", &spec.c4w},
                                                  {"c2r", &spec.c2r},
                                                  {"c3r", &spec.c3r},
                                                  {"c4r", &spec.c4r},
                                                  {"rw", &spec.wheel_radius},
                                                  {"wheel_radius", &spec.wheel_radius},
                                                  {"rr", &spec.rail_radius},
                                                  {"rail_radius", &spec.rail_radius},
                                                  {"wheel_extent", &spec.wheel_extent},
                                                  {"rail_extent", &spec.rail_extent}};
  for (const auto& [key, value] : values) {
    if (key == "rail") {
      if (value != "knife")
        throw std::invalid_argument(
            fmt::format("--local: rail={} is unknown (rail=knife for a knife-edge rail; "
                        "rr=R for a circular crown; c2r=... for a polynomial)",
                        value));
      spec.knife_edge = true;
      continue;
    }
    const auto target = numbers.find(key);
    if (target == numbers.end())
      throw std::invalid_argument(fmt::format(
          "--local: unknown key '{}' (known: r, d, h, c2w, c3w, c4w, c2r, c3r, c4r, rw, rr, "
          "rail=knife, wheel_extent, rail_extent)",
          key));
    *target->second = parse_number(key, value);
  }
  if (values.count("rw") && values.count("wheel_radius"))
    throw std::invalid_argument("--local: give rw or wheel_radius, not both");
  if (values.count("rr") && values.count("rail_radius"))
    throw std::invalid_argument("--local: give rr or rail_radius, not both");
  for (const char* key : {"r", "d", "h"})
    if (!values.count(key))
      throw std::invalid_argument(fmt::format(
          "--local: {} is missing (r and d in m, h the conicity; e.g. r=0.46,d=0.75,h=0.05)", key));
  if (!(spec.r > 0.05 && spec.r < 2.0))
    throw std::invalid_argument(fmt::format(
        "--local: r={} m is not a wheel radius (0.05 … 2 m; SI units: r=0.46)", spec.r));
  if (!(spec.d > 0.1 && spec.d < 2.0))
    throw std::invalid_argument(
        fmt::format("--local: d={} m is not a semi-gauge (0.1 … 2 m; SI units: d=0.75)", spec.d));
  if (!(spec.h > 0.0 && spec.h < 1.0))
    throw std::invalid_argument(fmt::format(
        "--local: h={} must be a conicity in (0, 1) (the centred contact slope)", spec.h));
  const bool wheel_poly = values.count("c2w") || values.count("c3w") || values.count("c4w");
  const bool rail_poly = values.count("c2r") || values.count("c3r") || values.count("c4r");
  const int rail_kinds =
      (rail_poly ? 1 : 0) + (spec.rail_radius != 0 ? 1 : 0) + (spec.knife_edge ? 1 : 0);
  if (wheel_poly && spec.wheel_radius != 0)
    throw std::invalid_argument(
        "--local: the wheel is either a polynomial (c2w, c3w, c4w) or an arc (rw), not both");
  if (rail_kinds > 1)
    throw std::invalid_argument(
        "--local: the rail is one of a polynomial (c2r, c3r, c4r), an arc (rr) or rail=knife");
  if (values.count("rw") + values.count("wheel_radius") && std::abs(spec.wheel_radius) < 1e-3)
    throw std::invalid_argument(
        fmt::format("--local: wheel arc radius {} m is below 1 mm (signed radius in m: rw=-0.5)",
                    spec.wheel_radius));
  if (values.count("rr") + values.count("rail_radius") && std::abs(spec.rail_radius) < 1e-3)
    throw std::invalid_argument(
        fmt::format("--local: rail arc radius {} m is below 1 mm (signed radius in m: rr=-0.3; "
                    "rail=knife for a knife edge)",
                    spec.rail_radius));
  for (const auto& [key, extent] :
       {std::pair<const char*, double>{"wheel_extent", spec.wheel_extent},
        std::pair<const char*, double>{"rail_extent", spec.rail_extent}})
    if (!(extent >= 1e-3 && extent <= spec.d))
      throw std::invalid_argument(fmt::format(
          "--local: {}={} m is not a half-width of the local domain (1 mm ... d; SI units: "
          "{}={})",
          key, extent, key,
          key == std::string_view("wheel_extent") ? LocalSpecification::kDefaultWheelExtent
                                                  : LocalSpecification::kDefaultRailExtent));
  if (spec.knife_edge && values.count("rail_extent"))
    throw std::invalid_argument(
        "--local: rail_extent does not apply to rail=knife (the edge is a 1 um crown)");
  return spec;
}

std::string LocalSpecification::wheel_description() const {
  if (wheel_radius != 0) return fmt::format("circular arc, signed radius {:g} m", wheel_radius);
  if (c2w == 0 && c3w == 0 && c4w == 0) return fmt::format("cone, h = {:g}", h);
  return fmt::format("polynomial c2w = {:g}, c3w = {:g}, c4w = {:g}", c2w, c3w, c4w);
}

std::string LocalSpecification::rail_description() const {
  if (knife_edge) return "knife edge";
  if (rail_radius != 0) return fmt::format("circular crown, signed radius {:g} m", rail_radius);
  return fmt::format("polynomial c2r = {:g}, c3r = {:g}, c4r = {:g}", c2r, c3r, c4r);
}

ContactGeometry local_geometry(const LocalSpecification& s) {
  const ProfileCurve wheel =
      s.wheel_radius != 0 ? arc_curve(s.h, s.wheel_radius, s.wheel_extent, "local wheel arc")
                          : ProfileCurve(TaylorPolynomial{{0.0, s.h, s.c2w, s.c3w, s.c4w}},
                                         -s.wheel_extent, s.wheel_extent, "local wheel polynomial");
  const ProfileCurve rail =
      s.knife_edge         ? arc_curve(s.h, -kKnifeRadius, kKnifeHalfWidth, "knife-edge rail")
      : s.rail_radius != 0 ? arc_curve(s.h, s.rail_radius, s.rail_extent, "local rail arc")
                           : ProfileCurve(TaylorPolynomial{{0.0, s.h, s.c2r, s.c3r, s.c4r}},
                                          -s.rail_extent, s.rail_extent, "local rail polynomial");
  return ContactGeometry::local(s.r, s.d, wheel, rail);
}

bool grow_extent(LocalSpecification& spec, bool wheel) {
  if (!wheel && spec.knife_edge) return false;
  double& extent = wheel ? spec.wheel_extent : spec.rail_extent;
  const auto domain = [&] {
    const ContactGeometry g = local_geometry(spec);
    const LocalProfile& p = wheel ? g.wheel[0] : g.rail[0];
    return std::pair<double, double>{p.lower(), p.upper()};
  };
  const auto before = domain();
  const double old = extent;
  extent = std::min(2 * extent, spec.d);
  if (extent > old && domain() != before) return true;
  extent = old;
  return false;
}

}  // namespace wheelset::cli
