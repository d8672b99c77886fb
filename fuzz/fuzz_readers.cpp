// fuzz/fuzz_readers.cpp — the bodies of the fuzz targets (fuzz_readers.hpp).
#include "fuzz_readers.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "wheelset/io/any.hpp"
#include "wheelset/io/write.hpp"
#include "wheelset/profile/smoothing.hpp"

namespace wheelset_fuzz {

namespace {

using namespace wheelset;

std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A profile returned by a reader must be usable: finite, strictly increasing lateral coordinate.
void check(const ProfilePoints& p) {
  if (p.lateral.size() != p.vertical.size()) std::abort();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p.lateral[i]) || !std::isfinite(p.vertical[i])) std::abort();
    if (i > 0 && !(p.lateral[i] > p.lateral[i - 1])) std::abort();
  }
}

// Runs `parse(text, name)` for a wheel and a rail file name; only InputError may escape it.
template <typename Parse>
void run(std::string_view text, const char* wheel_name, const char* rail_name, Parse parse) {
  for (const char* name : {wheel_name, rail_name}) {
    try {
      check(parse(text, std::string(name)).points);
    } catch (const InputError&) {
    }
  }
}

}  // namespace

void fuzz_csv(const std::uint8_t* data, std::size_t size) {
  const std::string text(as_text(data, size));
  for (const double unit : {1e-3, 1.0}) {
    try {
      std::istringstream in(text);
      check(parse_profile_csv(in, "fuzz.csv", {unit, 10}));
    } catch (const InputError&) {
    }
  }
}

void fuzz_simpack(const std::uint8_t* data, std::size_t size) {
  run(as_text(data, size), "fuzz.prw", "fuzz.prr",
      [](std::string_view t, const std::string& n) { return parse_simpack_profile(t, n); });
}

void fuzz_miniprof(const std::uint8_t* data, std::size_t size) {
  run(as_text(data, size), "fuzz.whl", "fuzz.ban",
      [](std::string_view t, const std::string& n) { return parse_miniprof_profile(t, n); });
}

void fuzz_gensys(const std::uint8_t* data, std::size_t size) {
  run(as_text(data, size), "fuzz.wheel", "fuzz.rail",
      [](std::string_view t, const std::string& n) { return parse_gensys_profile(t, n); });
}

void fuzz_vampire(const std::uint8_t* data, std::size_t size) {
  run(as_text(data, size), "fuzz.whe", "fuzz.rai",
      [](std::string_view t, const std::string& n) { return parse_vampire_profile(t, n); });
}

// Format detection and parse_profile_any (the first byte picks the kind, side, zig-zag repair
// and the file name, hence the format by extension or by content), then what a caller does
// with the profile: the rail inclination check, cleaning (kinks, smoothing, resampling) and
// writing every format.
void fuzz_any(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t flags = data[0];
  const std::string_view text = as_text(data + 1, size - 1);
  static const char* const names[] = {"f.dat",   "f.csv",  "f.prw", "f.prr", "f.whl", "f.ban",
                                      "f.wheel", "f.rail", "f.whe", "f.rai", "f",     "f.WHE"};
  ProfileFormatOptions options;
  if (flags & 1) options.kind = (flags & 2) ? ProfileKind::kRail : ProfileKind::kWheel;
  if (flags & 4) options.side = Side::kRight;
  options.repair_zigzags = !(flags & 8);
  const char* name = names[(flags >> 4) % (sizeof names / sizeof names[0])];
  try {
    const ProfileReadReport r = parse_profile_any(text, name, options);
    check(r.points);
    (void)check_rail_inclination(r.points, 1.0 / 40);
    CleaningOptions cleaning;
    cleaning.filter_wavelength = (flags & 16) ? 0.005 : 0.0;
    cleaning.resample_spacing = (flags & 32) ? 0.5e-3 : 0.0;
    try {
      const CleaningReport c = clean_profile(r.points, cleaning);
      for (std::size_t i = 1; i < c.points.size(); ++i)
        if (!(c.points.lateral[i] > c.points.lateral[i - 1])) std::abort();
    } catch (const InputError&) {
    }
    for (const auto format :
         {ProfileFormat::kCsv, ProfileFormat::kSimpack, ProfileFormat::kMiniprof,
          ProfileFormat::kGensys, ProfileFormat::kVampire})
      (void)format_profile(r.points, r.kind, format, {"fuzz"});
  } catch (const InputError&) {
  }
}

}  // namespace wheelset_fuzz
