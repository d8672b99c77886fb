// Validation of the SIMPACK and MiniProf readers (profile_formats.hpp) with the Manchester
// contact benchmark files of ../shared/refdata/profiles (read in place, never copied): S1002
// (.prw) on the pre-inclined UIC60 (.prr and .ban) with no extra inclination must give the same
// centred contact and independent-wheel Δr as the project's generated S1002.csv + UIC60.csv at
// 1:40. The worn wheel and the MiniProf wheel/rail must read, place and give a centred contact.
// Every file written by the project's writers in every format reads back unchanged. The tilt of
// the pre-inclined benchmark rail (1:40, the benchmark's definition) and of the EN 15302 rail A
// (60E1 inclined 1:20, profiles.md) is found from the head's shape.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/io/any.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/io/write.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_benchmark_profiles {

namespace {

using namespace wheelset;

std::filesystem::path refdir() {
  return std::filesystem::path(WHEELSET_SHARED_DIR) / "refdata" / "profiles";
}

bool have(const std::string& name) {
  return std::filesystem::exists(refdir() / name);
}

void print_notes(const ProfileReadReport& r) {
  std::printf("%s (%s):\n", r.points.source.c_str(), r.format.c_str());
  for (const auto& n : r.notes) std::printf("  - %s\n", n.c_str());
}

TrackSetup pre_inclined() {
  TrackSetup s;
  s.rail_inclination = 0.0;
  s.gauge = 1.435;
  s.flange_back = 1.360;
  s.nominal_radius = 0.460;
  return s;
}

Track reference_track() {
  const std::filesystem::path dir(WHEELSET_PROFILE_DIR);
  return Track(ProfileCurve::from_points(read_profile_csv(dir / "S1002.csv")),
               ProfileCurve::from_points(read_profile_csv(dir / "UIC60.csv")), TrackSetup{});
}

bool near_jump(double y, const DeltaRTable& a, const DeltaRTable& b, double margin) {
  for (const auto* t : {&a, &b})
    for (const auto& j : t->jumps)
      if (std::abs(y - j.lateral) <= margin) return true;
  return false;
}

void compare_with_reference(const std::string& rail_file) {
  if (!have("MBench_S1002_v3.prw") || !have(rail_file))
    GTEST_SKIP() << "refdata not present in " << refdir();
  const ProfileReadReport wheel = read_profile_any(refdir() / "MBench_S1002_v3.prw");
  const ProfileReadReport rail = read_profile_any(refdir() / rail_file);
  print_notes(wheel);
  print_notes(rail);
  ASSERT_EQ(wheel.kind, ProfileKind::kWheel);
  ASSERT_EQ(rail.kind, ProfileKind::kRail);
  const Track bench(ProfileCurve::from_points(wheel.points), ProfileCurve::from_points(rail.points),
                    pre_inclined());
  const Track ref = reference_track();
  const CentredContact cb = find_centred_contact(bench);
  const CentredContact cr = find_centred_contact(ref);
  std::printf(
      "centred contact, benchmark (%s) vs generated: wheel_s %.5f / %.5f mm (diff %.5f), "
      "semi_gauge %.5f / %.5f mm (diff %.5f), r %.5f / %.5f mm (diff %.5f)\n",
      rail_file.c_str(), cb.wheel_s * 1e3, cr.wheel_s * 1e3, (cb.wheel_s - cr.wheel_s) * 1e3,
      cb.semi_gauge * 1e3, cr.semi_gauge * 1e3, (cb.semi_gauge - cr.semi_gauge) * 1e3,
      cb.rolling_radius * 1e3, cr.rolling_radius * 1e3,
      (cb.rolling_radius - cr.rolling_radius) * 1e3);
  EXPECT_NEAR(cb.wheel_s, cr.wheel_s, 5e-5);
  EXPECT_NEAR(cb.semi_gauge, cr.semi_gauge, 5e-5);
  EXPECT_NEAR(cb.rolling_radius, cr.rolling_radius, 5e-5);

  const double y_max = 0.004, step = 1e-4;
  const DeltaRTable tb = independent_wheels_delta_r(bench, bench, y_max, step);
  const DeltaRTable tr = independent_wheels_delta_r(ref, ref, y_max, step);
  for (const auto& j : tb.jumps)
    std::printf("  jump (benchmark): y = %.4f mm, side %zu, s %.3f -> %.3f mm\n", j.lateral * 1e3,
                index(j.side), j.from_wheel_s * 1e3, j.to_wheel_s * 1e3);
  for (const auto& j : tr.jumps)
    std::printf("  jump (generated): y = %.4f mm, side %zu, s %.3f -> %.3f mm\n", j.lateral * 1e3,
                index(j.side), j.from_wheel_s * 1e3, j.to_wheel_s * 1e3);
  ASSERT_EQ(tb.points.size(), tr.points.size());
  double worst = 0.0, worst_y = 0.0;
  int excluded = 0;
  for (std::size_t i = 0; i < tb.points.size(); ++i) {
    const double y = tb.points[i].y;
    if (near_jump(y, tb, tr, 2e-4)) {
      ++excluded;
      continue;
    }
    const double d = std::abs(tb.points[i].delta_r - tr.points[i].delta_r);
    if (d > worst) worst = d, worst_y = y;
    EXPECT_LT(d, 1e-5) << "at y = " << y * 1e3 << " mm";
  }
  std::printf(
      "  max |delta_r difference| = %.6f mm at y = %.2f mm (%d of %zu points near jumps "
      "excluded)\n",
      worst * 1e3, worst_y * 1e3, excluded, tb.points.size());
}

TEST(BenchmarkProfiles, S1002OnPreInclinedUic60Prr) {
  compare_with_reference("MBench_UIC60_v3.prr");
}

TEST(BenchmarkProfiles, S1002OnPreInclinedUic60Ban) {
  compare_with_reference("MBench_UIC60_v3.ban");
}

void check_places(const std::string& wheel_file, const std::string& rail_file, bool rail_csv) {
  const ProfileReadReport wheel = read_profile_any(refdir() / wheel_file);
  print_notes(wheel);
  ASSERT_EQ(wheel.kind, ProfileKind::kWheel);
  ProfileCurve rail_curve;
  TrackSetup setup;
  if (rail_csv) {
    rail_curve = ProfileCurve::from_points(
        read_profile_csv(std::filesystem::path(WHEELSET_PROFILE_DIR) / rail_file));
  } else {
    const ProfileReadReport rail = read_profile_any(refdir() / rail_file);
    print_notes(rail);
    ASSERT_EQ(rail.kind, ProfileKind::kRail);
    rail_curve = ProfileCurve::from_points(rail.points);
    setup = pre_inclined();
  }
  const Track track(ProfileCurve::from_points(wheel.points), rail_curve, setup);
  const CentredContact c = find_centred_contact(track);
  std::printf("%s on %s: wheel_s %.3f mm, semi_gauge %.3f mm, r %.3f mm, angle %.4f rad\n",
              wheel_file.c_str(), rail_file.c_str(), c.wheel_s * 1e3, c.semi_gauge * 1e3,
              c.rolling_radius * 1e3, c.contact_angle);
  EXPECT_GT(c.wheel_s, -0.045);
  EXPECT_LT(c.wheel_s, 0.045);
  EXPECT_NEAR(c.rolling_radius, 0.46, 0.01);
}

TEST(BenchmarkProfiles, WornWheelOnUic60AndBenchmarkRail) {
  if (!have("worn_high_mileage.prw") || !have("MBench_UIC60_v3.prr"))
    GTEST_SKIP() << "refdata not present in " << refdir();
  check_places("worn_high_mileage.prw", "UIC60.csv", true);
  check_places("worn_high_mileage.prw", "MBench_UIC60_v3.prr", false);
}

TEST(BenchmarkProfiles, MiniProfWheelAndRail) {
  if (!have("avg_wheel.whl") || !have("avg_HR.BAN") || !have("MBench_UIC60_v3.prr"))
    GTEST_SKIP() << "refdata not present in " << refdir();
  check_places("avg_wheel.whl", "UIC60.csv", true);
  check_places("avg_wheel.whl", "MBench_UIC60_v3.prr", false);
  // The measured rail (no gauge-face data below its head? it is placed by gauge as any rail).
  const ProfileReadReport rail = read_profile_any(refdir() / "avg_HR.BAN");
  print_notes(rail);
  EXPECT_EQ(rail.kind, ProfileKind::kRail);
  const std::filesystem::path dir(WHEELSET_PROFILE_DIR);
  const Track track(ProfileCurve::from_points(read_profile_csv(dir / "S1002.csv")),
                    ProfileCurve::from_points(rail.points), TrackSetup{});
  const CentredContact c = find_centred_contact(track);
  std::printf("S1002.csv on avg_HR.BAN (1:40): wheel_s %.3f mm, semi_gauge %.3f mm, r %.3f mm\n",
              c.wheel_s * 1e3, c.semi_gauge * 1e3, c.rolling_radius * 1e3);
  EXPECT_NEAR(c.rolling_radius, 0.46, 0.01);
}

TEST(BenchmarkProfiles, PreInclinedRailsDetected) {
  // Published inclinations: the Manchester UIC60 is canted 1:40, EN 15302 rail A is 1:20.
  const ProfilePoints rail_a =
      read_profile_csv(std::filesystem::path(WHEELSET_PROFILE_DIR) / "EN15302_RailA.csv");
  const RailTilt ta = estimate_rail_tilt(rail_a);
  ASSERT_TRUE(ta.determined);
  EXPECT_NEAR(ta.tilt, std::atan(1.0 / 20), 1e-3);
  EXPECT_NE(check_rail_inclination(rail_a, 1.0 / 40), "");
  const ProfilePoints uic60 =
      read_profile_csv(std::filesystem::path(WHEELSET_PROFILE_DIR) / "UIC60.csv");
  EXPECT_EQ(check_rail_inclination(uic60, 1.0 / 40), "");
  for (const char* file : {"MBench_UIC60_v3.prr", "MBench_UIC60_v3.ban"}) {
    if (!have(file)) GTEST_SKIP() << "refdata not present in " << refdir();
    const ProfileReadReport r = read_profile_any(refdir() / file);
    const RailTilt t = estimate_rail_tilt(r.points);
    ASSERT_TRUE(t.determined) << file;
    std::printf("%s: head tilt %.4f mrad (1:40 is %.4f mrad)\n", file, t.tilt * 1e3,
                std::atan(1.0 / 40) * 1e3);
    EXPECT_NEAR(t.tilt, std::atan(1.0 / 40), 1e-3) << file;
    const std::string warning = check_rail_inclination(r.points, 1.0 / 40);
    EXPECT_NE(warning.find("already inclined by about 1:40"), std::string::npos) << warning;
    EXPECT_EQ(check_rail_inclination(r.points, 0.0), "");
  }
}

TEST(BenchmarkProfiles, RoundTripsInEveryFormat) {
  const std::pair<ProfileFormat, std::array<const char*, 2>> formats[] = {
      {ProfileFormat::kCsv, {".csv", ".csv"}},
      {ProfileFormat::kSimpack, {".prw", ".prr"}},
      {ProfileFormat::kMiniprof, {".whl", ".ban"}},
      {ProfileFormat::kGensys, {".wheel", ".rail"}},
      {ProfileFormat::kVampire, {".whe", ".rai"}}};
  const auto dir = std::filesystem::temp_directory_path() / "wheelset_test_benchmark_profiles";
  std::filesystem::create_directories(dir);
  int files = 0;
  for (const char* file : {"MBench_S1002_v3.prw", "MBench_UIC60_v3.prr", "MBench_UIC60_v3.ban",
                           "worn_high_mileage.prw", "avg_wheel.whl", "avg_HR.BAN"}) {
    if (!have(file)) continue;
    ++files;
    const ProfileReadReport original = read_profile_any(refdir() / file);
    for (const auto& [format, exts] : formats) {
      const auto path =
          dir / (std::string(file) + exts[original.kind == ProfileKind::kWheel ? 0 : 1]);
      write_profile(path, original.points, original.kind, format,
                    {"round trip of " + std::string(file)});
      ProfileFormatOptions options;
      options.kind = original.kind;
      const ProfileReadReport back = read_profile_any(path, options);
      ASSERT_EQ(back.points.size(), original.points.size()) << path;
      for (std::size_t i = 0; i < back.points.size(); ++i) {
        EXPECT_NEAR(back.points.lateral[i], original.points.lateral[i], 1e-15) << path << i;
        EXPECT_NEAR(back.points.vertical[i], original.points.vertical[i], 1e-15) << path << i;
      }
    }
  }
  if (files == 0) GTEST_SKIP() << "refdata not present in " << refdir();
}
}  // namespace

}  // namespace test_benchmark_profiles
