// Unit tests of profile_formats.hpp: SIMPACK, MiniProf, GENSYS and Vampire readers on small
// synthetic files written to a temporary directory (one unique file name per test) or parsed
// from memory, the writers (round trips in every format), format detection and the
// plausibility checks. Expected values come from the constructed inputs (known by
// construction) or from the bundled CSV profiles read by the CSV reader.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/io/any.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/io/write.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_profile_formats {

namespace {

using namespace wheelset;

// A double written exactly (17 significant digits).
std::string num(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::filesystem::path temp_file(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / "wheelset_test_profile_formats";
  std::filesystem::create_directories(dir);
  return dir / (std::string(info->name()) + "_" + name);
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = temp_file(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  return path;
}

// A wheel-like curve in project coordinates [mm]: a flange bump near s = -50, flat tread.
double wheel_f(double s) {
  return 28.0 * std::exp(-((s + 50.0) * (s + 50.0)) / 60.0) - 0.02 * s;
}
// A rail crown [mm], z up.
double rail_z(double y) {
  return -y * y / 600.0;
}

std::string simpack(int type, const std::string& keywords, const std::string& rows) {
  return "! comment line\n  header.begin\n    version = 1\n    type = " + std::to_string(type) +
         "   ! 0 rail, 1 wheel\n  header.end\n  spline.begin\n" + keywords +
         "    point.begin\n    ! y z\n" + rows + "    point.end\n  spline.end\n";
}

bool has_note(const ProfileReadReport& r, const std::string& text) {
  for (const auto& n : r.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

std::string expect_error(const std::filesystem::path& path) {
  try {
    (void)read_profile_any(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

TEST(SimpackReader, WheelMirroredWithInversionAndUnits) {
  // Stored as in the Manchester benchmark: y mirrored (flange at +50), z down = F.
  std::string rows;
  for (int i = 60; i >= -60; --i) {
    const double s = i;  // file y = -s
    rows += num(-s) + "\t" + num(wheel_f(s)) + "\n";
  }
  const auto path = write("w.prw", simpack(1,
                                           "    mirror.y = 1\n    mirror.z = 0\n"
                                           "    inversion = 1\n    units.len.f = 1000.\n"
                                           "    bound.y.min = 1\n    bound.y.max = 0\n",
                                           rows));
  const ProfileReadReport r = read_simpack_profile(path);
  EXPECT_EQ(r.kind, ProfileKind::kWheel);
  EXPECT_EQ(r.format, "SIMPACK");
  ASSERT_EQ(r.points.size(), 121u);
  EXPECT_NEAR(r.points.lateral.front(), -0.060, 1e-9);
  EXPECT_NEAR(r.points.lateral.back(), 0.060, 1e-9);
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], wheel_f(r.points.lateral[i] * 1e3) * 1e-3, 1e-9);
  EXPECT_TRUE(has_note(r, "mirror.y = 1"));
  EXPECT_TRUE(has_note(r, "inversion = 1"));
  EXPECT_FALSE(has_note(r, "bound.y"));  // min > max: no bound
  EXPECT_FALSE(has_note(r, "mirrored so the flange"));
}

TEST(SimpackReader, RailShiftRotateBoundAndMetres) {
  // Rail in metres (units.len.f = 1), z down, a weight column; the file holds y - 1 mm, and
  // shift.y = 0.001 brings it back.
  std::string rows;
  for (int i = -30; i <= 30; ++i) {
    const double y = i;  // mm
    rows += num((y - 1.0) * 1e-3) + " " + num(-rail_z(y) * 1e-3) + " 1.0\n";
  }
  rows += "0.040 0.001\n";  // removed by bound.y.max
  const auto path =
      write("r.prr", simpack(0,
                             "    shift.y = 0.001\n    units.len.f = 1\n    rotate = 0\n"
                             "    bound.y.min = -0.035\n    bound.y.max = 0.035\n",
                             rows));
  const ProfileReadReport r = read_profile_any(path);
  EXPECT_EQ(r.kind, ProfileKind::kRail);
  ASSERT_EQ(r.points.size(), 61u);
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], rail_z(r.points.lateral[i] * 1e3) * 1e-3, 2e-9);
  EXPECT_NEAR(r.points.lateral.front(), -0.030, 1e-9);
  EXPECT_TRUE(has_note(r, "shift.y = 0.001"));
  EXPECT_TRUE(has_note(r, "bound.y [-0.035, 0.035] applied: dropped 1 point"));
  EXPECT_TRUE(has_note(r, "z_up = -z"));
}

TEST(SimpackReader, RotationAndMirrorZ) {
  // z stored up (mirror.z = 1 makes it SIMPACK's down) and rotated by -0.01 rad.
  const double a = 0.01;
  std::string rows;
  for (int i = -30; i <= 30; ++i) {
    // Wanted after reading: (y, z up) on the crown. SIMPACK rotates first, then mirror.z turns
    // the rotated z into SIMPACK's z (down), which the reader turns up: z_up = rotated z. So
    // the file holds the wanted point rotated by -a.
    const double y = i, z = rail_z(y);
    const double y0 = y * std::cos(a) + z * std::sin(a);
    const double z0 = -y * std::sin(a) + z * std::cos(a);
    rows += num(y0) + " " + num(z0) + "\n";
  }
  const auto path = write("rot.prr", simpack(0,
                                             "    rotate = 10\n    units.ang.f = 1000\n"
                                             "    mirror.z = 1\n",
                                             rows));
  const ProfileReadReport r = read_simpack_profile(path);
  ASSERT_EQ(r.points.size(), 61u);
  // rotate, then mirror.z (SIMPACK down → z → -z), then to z up (-z): z_up = zr.
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], rail_z(r.points.lateral[i] * 1e3) * 1e-3, 1e-8);
  EXPECT_TRUE(has_note(r, "rotate = 10 (0.01 rad)"));
  EXPECT_TRUE(has_note(r, "mirror.z = 1"));
}

TEST(SimpackReader, WheelFromBackFaceAndFoldBackTrimmed) {
  // Measured from the back of the flange (y = 0 .. 130), with the flange back folding back.
  std::string rows;
  for (int i = 130; i >= 10; --i) {
    const double s = i - 70.0;
    rows += num(i) + " " + num(wheel_f(s)) + "\n";
  }
  rows += "9.0 20.0\n9.5 15.0\n10.5 10.0\n";  // folds back under the flange
  const auto path = write("worn.prw", simpack(1, "    units.len.f = 1000.\n", rows));
  const ProfileReadReport r = read_simpack_profile(path);
  EXPECT_TRUE(has_note(r, "measured from the back of the flange"));
  EXPECT_TRUE(has_note(r, "after the strictly monotone part around the taping line"));
  EXPECT_NEAR(r.points.lateral.front(), -0.061, 1e-9);
  EXPECT_NEAR(r.points.lateral.back(), 0.060, 1e-9);
  for (std::size_t i = 1; i < r.points.size(); ++i)
    EXPECT_GT(r.points.lateral[i], r.points.lateral[i - 1]);
}

TEST(SimpackReader, FlangeAtHighEndMirroredAndPointDistMin) {
  // A wheel with its flange at +s (not mirrored in the header), points every 0.5 mm, with
  // point.dist.min = 0.9 mm (distance in the y-z plane) dropping points closer than that.
  std::string rows;
  for (int i = -120; i <= 120; ++i) {
    const double s = 0.5 * i;
    rows += num(-s) + " " + num(wheel_f(s)) + "\n";
  }
  const auto path = write("m.prw", simpack(1, "    point.dist.min = 0.9\n", rows));
  const ProfileReadReport r = read_simpack_profile(path);
  EXPECT_TRUE(has_note(r, "point.dist.min = 0.9: dropped "));
  EXPECT_TRUE(has_note(r, "mirrored so the flange is at negative s"));
  EXPECT_LT(r.points.size(), 150u);  // on the flat tread every other point is dropped
  for (std::size_t i = 1; i < r.points.size(); ++i)
    EXPECT_GE(std::hypot(r.points.lateral[i] - r.points.lateral[i - 1],
                         r.points.vertical[i] - r.points.vertical[i - 1]),
              0.9e-3 * (1 - 1e-12));
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], wheel_f(r.points.lateral[i] * 1e3) * 1e-3, 1e-9);
}

TEST(SimpackReader, RailGaugeSideWarning) {
  // Deep face at +y: the gauge side is probably there; the reader warns and keeps the axis.
  std::string rows;
  for (int i = -30; i <= 30; ++i) rows += num(i) + " " + num(-rail_z(i)) + "\n";
  for (int k = 1; k <= 10; ++k) rows += num(30.0 + 0.1 * k) + " " + num(1.5 + k) + "\n";
  const auto path = write("g.prr", simpack(0, "", rows));
  const ProfileReadReport r = read_simpack_profile(path);
  EXPECT_TRUE(has_note(r, "warning: the rail reaches deeper at +y"));
  EXPECT_EQ(r.points.size(), 71u);
}

TEST(SimpackReader, Errors) {
  const auto bad_number = write("bad.prw", simpack(1, "", "1 2\n3 x4\n"));
  const std::string e1 = expect_error(bad_number);
  EXPECT_NE(e1.find(bad_number.string() + ":10: z value 'x4' is not a number"), std::string::npos)
      << e1;
  const auto bad_type = write("type.prw", simpack(3, "", "1 2\n"));
  EXPECT_NE(expect_error(bad_type).find(":4: type must be 0 (rail) or 1 (wheel)"),
            std::string::npos);
  const auto bad_flag = write("flag.prw", simpack(1, "    mirror.y = 2\n", "1 2\n"));
  EXPECT_NE(expect_error(bad_flag).find(":7: mirror.y must be 0 or 1"), std::string::npos);
  const auto no_end = write("noend.prr", "spline.begin\npoint.begin\n1 2\n");
  EXPECT_NE(expect_error(no_end).find("point.begin without point.end"), std::string::npos);
  const auto few = write("few.prr", simpack(0, "", "1 2\n2 3\n3 4\n"));
  EXPECT_NE(expect_error(few).find(":13: only 3 profile points found"), std::string::npos)
      << expect_error(few);
  const auto cols = write("cols.prr", simpack(0, "", "1 2 3 4\n"));
  EXPECT_NE(expect_error(cols).find(":9: 4 columns in a point row"), std::string::npos);
}

std::string miniprof_rail(bool y_down) {
  std::string text =
      "Filename=test.ban\nXYPoints=61\nXOffset=0.0000\n\"ColumnDef=X,Y\"\nColumnDef=A,X,Y\n\n";
  for (int i = 30; i >= -30; --i) {  // X = -y from the gauge side (+X) to the field side
    const double y = -i;
    const double z = y_down ? -rail_z(y) : rail_z(y);
    if (i == 5) text += "\" 9 " + std::to_string(i) + " 99.0\n";  // commented-out row
    text += "0.1 " + num(i) + " " + num(z) + "\n";
  }
  return text;
}

TEST(MiniProfReader, ColumnDefQuotedRowsAndAxes) {
  for (bool down : {false, true}) {
    const auto path = write(down ? "down.ban" : "up.ban", miniprof_rail(down));
    const ProfileReadReport r = read_profile_any(path);
    EXPECT_EQ(r.kind, ProfileKind::kRail);
    EXPECT_EQ(r.format, "MiniProf");
    ASSERT_EQ(r.points.size(), 61u);
    for (std::size_t i = 0; i < r.points.size(); ++i)
      EXPECT_NEAR(r.points.vertical[i], rail_z(r.points.lateral[i] * 1e3) * 1e-3, 1e-9);
    EXPECT_TRUE(has_note(r, "X is column 2, Y column 3"));
    EXPECT_TRUE(has_note(r, "skipped 1 data row"));
    EXPECT_TRUE(has_note(r, "y = -X"));
    EXPECT_TRUE(has_note(r, down ? "Y points down" : "Y points up"));
  }
}

TEST(MiniProfReader, Old101WheelWithVerticalFieldFace) {
  std::string text =
      "MINIPROF 101 148 1994 3 24\navg.prd\nStock.......: \n32.58 37.11 14.71  "
      "(Sd/Sh/qR)\n\n";
  for (int i = 2; i <= 130; ++i) text += num(i) + " " + num(wheel_f(i - 70.0)) + " 0.000\n";
  text += "130.0 -5.0 0.000\n130.0 -10.0 0.000\n";  // the rim's vertical field face
  const auto path = write("w.whl", text);
  const ProfileReadReport r = read_profile_any(path);
  EXPECT_EQ(r.kind, ProfileKind::kWheel);
  EXPECT_EQ(r.format, "MiniProf 101");
  ASSERT_EQ(r.points.size(), 129u);
  EXPECT_NEAR(r.points.lateral.front(), -0.068, 1e-12);
  EXPECT_NEAR(r.points.lateral.back(), 0.060, 1e-12);
  EXPECT_NEAR(r.points.vertical[68], wheel_f(0.0) * 1e-3, 1e-9);
  EXPECT_TRUE(has_note(r, "measured from the back of the flange"));
  EXPECT_TRUE(has_note(
      r, "dropped 2 point(s) stepping back (or repeating the lateral value) by less than"));
}

TEST(MiniProfReader, SmallStepBackIsNoiseLargeIsFold) {
  std::string text = "ColumnDef=X,Y\n\n";
  for (int i = -30; i <= 30; ++i) {
    text += num(-i) + " " + num(rail_z(i)) + "\n";
    if (i == 0) text += "0.01 0.0\n";  // 0.01 mm back: noise
  }
  text += "-29.0 -2.0\n-28.0 -5.0\n";  // folds back by 1 mm and more: trimmed
  const auto path = write("noise.ban", text);
  const ProfileReadReport r = read_profile_any(path);
  ASSERT_EQ(r.points.size(), 61u);
  EXPECT_TRUE(has_note(r,
                       "stepping back (or repeating the lateral value) by less than 0.05 mm "
                       "(measurement noise), lines 34"));
  EXPECT_TRUE(has_note(r, "dropped 2 point(s), lines 65-66"));
}

TEST(MiniProfReader, Errors) {
  const auto no_data = write("nodata.ban", "Filename=x\nColumnDef=X,Y\n");
  EXPECT_NE(expect_error(no_data).find(":2: no blank line ending the header"), std::string::npos);
  const auto bad = write("bad.ban", "ColumnDef=X,Y\n\n1.0 2.0\n1,5 2.0\n");
  EXPECT_NE(expect_error(bad).find(bad.string() + ":4: X value '1,5' is not a number"),
            std::string::npos)
      << expect_error(bad);
  const auto nocol = write("nocol.ban", "ColumnDef=A,B\n\n1 2\n");
  EXPECT_NE(expect_error(nocol).find(":1: ColumnDef=A,B names no X"), std::string::npos);
  const auto short_row = write("short.ban", "ColumnDef=X,Y,A\n\n1 2 3\n4 5\n");
  EXPECT_NE(expect_error(short_row).find(":4: 2 columns in a data row, 3 expected"),
            std::string::npos);
  const auto header = write("header.ban", "Filename=x\njunk line\n\n1 2\n");
  EXPECT_NE(expect_error(header).find(":2: header line 'junk line' is not key=value"),
            std::string::npos);
  const auto missing = temp_file("missing.ban");
  EXPECT_NE(expect_error(missing).find("profile file not found"), std::string::npos);
}

TEST(ReadProfileAny, DetectsFormatFromContent) {
  std::string rows;
  for (int i = -30; i <= 30; ++i) rows += num(i) + " " + num(-rail_z(i)) + "\n";
  const auto sp = write("rail.txt", simpack(0, "", rows));
  const ProfileReadReport r = read_profile_any(sp);
  EXPECT_EQ(r.format, "SIMPACK");
  EXPECT_TRUE(has_note(r, "SIMPACK format detected from the content"));
  const auto mp = write("rail.dat", miniprof_rail(false));
  ProfileFormatOptions options;
  options.kind = ProfileKind::kRail;
  const ProfileReadReport m = read_profile_any(mp, options);
  EXPECT_EQ(m.format, "MiniProf");
  EXPECT_TRUE(has_note(m, "MiniProf format detected from the content"));
  const auto csv = write(
      "rail.csv", "y_mm,z_mm\n" + [] {
        std::string t;
        for (int i = -30; i <= 30; ++i) t += num(i) + "," + num(rail_z(i)) + "\n";
        return t;
      }());
  const ProfileReadReport c = read_profile_any(csv);
  EXPECT_EQ(c.format, "CSV");
  EXPECT_EQ(c.points.size(), 61u);
}

// --- GENSYS ----------------------------------------------------------------------------------

TEST(GensysReader, WheelAxesFromTheManual) {
  // GENSYS: Y toward the track centre (the flange), Z down (toward larger radius), origin on the
  // nominal running circle; rows from the field side (Y = -60) to the flange back.
  std::string text = "# S1002-like test wheel\n";
  for (int i = -60; i <= 68; ++i) {
    const double s = -i;  // Y = -s
    text += "  " + num(i) + "   " + num(wheel_f(s)) + (i == 0 ? "   # origin\n" : "\n");
  }
  const ProfileReadReport r = parse_profile_any(text, "test.wheel");
  EXPECT_EQ(r.format, "GENSYS");
  EXPECT_EQ(r.kind, ProfileKind::kWheel);
  ASSERT_EQ(r.points.size(), 129u);
  EXPECT_NEAR(r.points.lateral.front(), -0.068, 1e-12);
  EXPECT_NEAR(r.points.lateral.back(), 0.060, 1e-12);
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], wheel_f(r.points.lateral[i] * 1e3) * 1e-3, 1e-12);
  EXPECT_TRUE(has_note(r, "s = -Y, F = Z"));
  EXPECT_TRUE(has_note(r, "format from the extension .wheel"));
  EXPECT_FALSE(has_note(r, "mirrored"));
}

TEST(GensysReader, RailAxesAndCommas) {
  std::string text;
  for (int i = -30; i <= 30; ++i) text += num(-i) + ", " + num(-rail_z(i)) + "\n";  // Y=-y, Z=-z
  const ProfileReadReport r = parse_profile_any(text, "head.rail");
  EXPECT_EQ(r.kind, ProfileKind::kRail);
  ASSERT_EQ(r.points.size(), 61u);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_NEAR(r.points.lateral[i], (i - 30.0) * 1e-3, 1e-12);
    EXPECT_NEAR(r.points.vertical[i], rail_z(r.points.lateral[i] * 1e3) * 1e-3, 1e-12);
  }
  EXPECT_TRUE(has_note(r, "y = -Y, z = -Z"));
}

TEST(GensysReader, ErrorsAndKind) {
  std::string rows;
  for (int i = -30; i <= 30; ++i) rows += num(i) + " " + num(rail_z(i)) + "\n";
  try {
    (void)parse_profile_any(rows + "1 2 3\n", "x.rail");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.rail:62: 3 values in a row; GENSYS profile rows are"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)parse_profile_any("1 2\n3 4,5\n", "y.wheel");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("y.wheel:2: 3 values in a row"), std::string::npos)
        << e.what();
  }
  ProfileFormatOptions options;
  options.format = ProfileFormat::kGensys;
  try {
    (void)parse_profile_any(rows, "profile.txt", options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot tell wheel from rail"), std::string::npos);
  }
  options.kind = ProfileKind::kRail;
  const ProfileReadReport r = parse_profile_any(rows, "profile.txt", options);
  EXPECT_EQ(r.format, "GENSYS");
  EXPECT_TRUE(has_note(r, "format given by the caller"));
}

// --- Vampire ---------------------------------------------------------------------------------

TEST(VampireReader, WheelFourColumnsTreadDatum) {
  // Lateral from the flange back (at 0) toward the field side, tread datum at 70, z down.
  std::string text = "Test wheel, new\nWHEELPROFILE\nFLANGEBACK 0.0\nTREADDATUM = 70.0\n129\n";
  for (int i = 2; i <= 130; ++i) {
    const double s = i - 70.0;
    text += num(i) + " " + num(wheel_f(s)) + " " + num(i) + " " + num(wheel_f(s) + 0.25) + "\n";
  }
  const ProfileReadReport r = parse_profile_any(text, "w.whe");
  EXPECT_EQ(r.format, "Vampire");
  EXPECT_EQ(r.kind, ProfileKind::kWheel);
  ASSERT_EQ(r.points.size(), 129u);
  EXPECT_NEAR(r.points.lateral.front(), -0.068, 1e-12);
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], wheel_f(r.points.lateral[i] * 1e3) * 1e-3, 1e-12);
  EXPECT_TRUE(has_note(r, "title: Test wheel, new"));
  EXPECT_TRUE(
      has_note(r, "left side read (4 columns, the default); the sides differ by up to 0.25"));
  EXPECT_TRUE(has_note(r, "s = lateral - TREADDATUM"));
  EXPECT_TRUE(has_note(r, "ignored: the single number 129 (line 5)"));

  ProfileFormatOptions options;
  options.side = Side::kRight;
  const ProfileReadReport right = parse_profile_any(text, "w.whe", options);
  for (std::size_t i = 0; i < right.points.size(); ++i)
    EXPECT_NEAR(right.points.vertical[i], (wheel_f(right.points.lateral[i] * 1e3) + 0.25) * 1e-3,
                1e-12);
}

TEST(VampireReader, WheelFlangeBackOnlyZUpAndMirrored) {
  // Flange at the high end (lateral -x), z up (F = -z), origin from FLANGEBACK only.
  std::string text = "wheelprofile\nFLANGEBACK -5\n";
  for (int i = 2; i <= 130; ++i) {
    const double s = i - 70.0;  // x = -(s + 70 + 5) with the flange back at x = -5
    text += num(-(i + 5.0)) + " " + num(-wheel_f(s)) + "\n";
  }
  // The flange back is at file lateral -5, i.e. +5 once the axis is reversed.
  const ProfileReadReport r = parse_profile_any(text, "w2.dat");
  EXPECT_EQ(r.format, "Vampire");
  EXPECT_TRUE(has_note(r, "Vampire format detected from the content (line 1)"));
  ASSERT_EQ(r.points.size(), 129u);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_NEAR(r.points.lateral[i], (i - 68.0) * 1e-3, 1e-12);
    EXPECT_NEAR(r.points.vertical[i], wheel_f(r.points.lateral[i] * 1e3) * 1e-3, 1e-12);
  }
  EXPECT_TRUE(has_note(r, "warning: the vertical axis points up"));
  EXPECT_TRUE(has_note(r, "warning: the flange lies at the high lateral end"));
  EXPECT_TRUE(has_note(r, "no TREADDATUM: s = lateral - FLANGEBACK - 70 mm"));
}

TEST(VampireReader, RailThreeColumnsAndErrors) {
  std::string text = "RAILPROFILE\nGAUGEPOINT -35.0\n";
  for (int i = -30; i <= 30; ++i)
    text += num(i) + " " + num(-rail_z(i)) + " " + num(-rail_z(i)) + "\n";
  const ProfileReadReport r = parse_profile_any(text, "r.rai");
  EXPECT_EQ(r.kind, ProfileKind::kRail);
  ASSERT_EQ(r.points.size(), 61u);
  for (std::size_t i = 0; i < r.points.size(); ++i)
    EXPECT_NEAR(r.points.vertical[i], rail_z(r.points.lateral[i] * 1e3) * 1e-3, 1e-12);
  EXPECT_TRUE(has_note(r, "GAUGEPOINT = -35.0 mm (line 2)"));
  EXPECT_TRUE(has_note(r, "the sides differ by up to 0 mm"));
  EXPECT_TRUE(has_note(r, "z_up = -z"));

  auto error = [](const std::string& t, const std::string& name) {
    try {
      (void)parse_profile_any(t, name);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("1 2\n3 4\n", "a.rai").find("a.rai:2: no WHEELPROFILE or RAILPROFILE line"),
            std::string::npos);
  EXPECT_NE(error("RAILPROFILE\n1 2\n3 4 5\n", "b.rai")
                .find("b.rai:3: 3 values in a data row, but 2 in the first one (line 2)"),
            std::string::npos);
  EXPECT_NE(
      error("RAILPROFILE\n1 2\nGAUGEPOINT 3\n", "c.rai").find("c.rai:3: 'GAUGEPOINT 3' after"),
      std::string::npos);
  EXPECT_NE(error("RAILPROFILE\nGAUGEPOINT\n", "d.rai").find("d.rai:2: GAUGEPOINT without a value"),
            std::string::npos);
  EXPECT_NE(error("RAILPROFILE\n1 2 3 4 5\n", "e.rai").find("e.rai:2: 5 values in a data row"),
            std::string::npos);
  // Found by fuzz_vampire: a line of separators only (it used to read an empty field list).
  EXPECT_NE(error("title\nWHEELPRO,,,,\n,,,,\nRAILPROFILE\n1 2\n", "f.rai")
                .find("f.rai:5: only 1 profile points found"),
            std::string::npos);
}

// --- writers: round trips --------------------------------------------------------------------

void expect_same(const ProfilePoints& a, const ProfilePoints& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // 15 significant digits of values up to a few hundred mm.
    EXPECT_NEAR(a.lateral[i], b.lateral[i], 1e-15 + 1e-14 * std::abs(b.lateral[i])) << what << i;
    EXPECT_NEAR(a.vertical[i], b.vertical[i], 1e-15 + 1e-14 * std::abs(b.vertical[i])) << what << i;
  }
}

TEST(ProfileWriters, RoundTripEveryFormat) {
  const std::filesystem::path dir(WHEELSET_PROFILE_DIR);
  struct Case {
    const char* file;
    ProfileKind kind;
  };
  const std::pair<ProfileFormat, std::array<const char*, 2>> formats[] = {
      {ProfileFormat::kCsv, {".csv", ".csv"}},
      {ProfileFormat::kSimpack, {".prw", ".prr"}},
      {ProfileFormat::kMiniprof, {".whl", ".ban"}},
      {ProfileFormat::kGensys, {".wheel", ".rail"}},
      {ProfileFormat::kVampire, {".whe", ".rai"}}};
  for (const Case c :
       {Case{"S1002.csv", ProfileKind::kWheel}, Case{"UIC60.csv", ProfileKind::kRail},
        Case{"EN15302_WheelB.csv", ProfileKind::kWheel},
        Case{"EN15302_RailA.csv", ProfileKind::kRail}}) {
    const ProfilePoints original = read_profile_csv(dir / c.file);
    for (const auto& [format, exts] : formats) {
      const std::string ext = exts[c.kind == ProfileKind::kWheel ? 0 : 1];
      const std::string what = std::string(c.file) + " as " + profile_format_name(format) + ": ";
      const std::string text = format_profile(original, c.kind, format, {"round trip", "test"});
      ProfileFormatOptions options;
      options.kind = c.kind;
      const ProfileReadReport back = parse_profile_any(text, std::string("rt") + ext, options);
      EXPECT_EQ(back.format.substr(0, 3), std::string(profile_format_name(format)).substr(0, 3));
      expect_same(back.points, original, what);
      // Also through a file, with the kind from the file (extension or header).
      const auto path = temp_file(std::string(c.file) + ext);
      write_profile(path, original, c.kind, format, {"written by the test"});
      const ProfileReadReport file_back = read_profile_any(path, options);
      expect_same(file_back.points, original, what + "(file) ");
      if (format != ProfileFormat::kCsv) {
        const ProfileReadReport own = read_profile_any(path);
        EXPECT_EQ(own.kind, c.kind) << what;
        expect_same(own.points, original, what + "(own kind) ");
      }
    }
  }
}

// A rail whose shape does not tell up from down (a straight line: the point at the middle lies
// exactly halfway between the lowest and the highest) is read in the format's own vertical
// sense, the one its writer uses: MiniProf's Y up, Vampire's z down. So it reads back unchanged.
TEST(ProfileWriters, StraightRailKeepsEachFormatsVerticalSense) {
  ProfilePoints line;
  line.source = "straight";
  for (int i = -30; i <= 30; ++i) {
    line.lateral.push_back(i * 1e-3);
    line.vertical.push_back(i * 0.25e-3);
  }
  for (const auto& [format, file] : {std::pair{ProfileFormat::kMiniprof, "straight.ban"},
                                     std::pair{ProfileFormat::kVampire, "straight.rai"}}) {
    ProfileFormatOptions options;
    options.kind = ProfileKind::kRail;
    const ProfileReadReport back =
        parse_profile_any(format_profile(line, ProfileKind::kRail, format), file, options);
    expect_same(back.points, line, std::string(profile_format_name(format)) + ": ");
  }
}

TEST(ProfileWriters, RejectsNonFinite) {
  ProfilePoints p;
  p.lateral = {0.0, 1.0};
  p.vertical = {0.0, std::nan("")};
  EXPECT_THROW((void)format_profile(p, ProfileKind::kRail, ProfileFormat::kGensys), InputError);
}

// --- plausibility ----------------------------------------------------------------------------

std::string csv_of(const std::vector<std::pair<double, double>>& pts) {
  std::string t = "lateral_mm,vertical_mm\n";
  for (const auto& [x, z] : pts) t += num(x) + "," + num(z) + "\n";
  return t;
}

TEST(Plausibility, CsvWheelFlangeOnTheWrongSideOrUpsideDown) {
  std::vector<std::pair<double, double>> mirrored, upside_down, good;
  for (int i = -60; i <= 68; ++i) {
    good.push_back({-i * 1.0, wheel_f(-i)});
    mirrored.push_back({i * 1.0, wheel_f(-i)});
    upside_down.push_back({-i * 1.0, -wheel_f(-i)});
  }
  ProfileFormatOptions options;
  options.kind = ProfileKind::kWheel;
  EXPECT_NO_THROW((void)parse_profile_any(csv_of(good), "good.csv", options));
  try {
    (void)parse_profile_any(csv_of(mirrored), "m.csv", options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    // Flange tip at s = +50 mm, line 112 (the header is line 1, s = -60 line 2).
    EXPECT_NE(std::string(e.what()).find("m.csv:112: the flange (highest point, s = 50 mm) lies on "
                                         "the field side"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)parse_profile_any(csv_of(upside_down), "u.csv", options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("looks upside down"), std::string::npos) << e.what();
  }
}

// A file given as the other kind than it declares (extension or header), or a CSV wheel given
// as the rail, is an error that says to swap the files.
TEST(Plausibility, WrongKindIsNamed) {
  std::vector<std::pair<double, double>> wheel;
  for (int i = -60; i <= 68; ++i) wheel.push_back({-i * 1.0, wheel_f(-i)});
  ProfileFormatOptions as_rail;
  as_rail.kind = ProfileKind::kRail;
  try {
    (void)parse_profile_any(csv_of(wheel), "w.csv", as_rail);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    // The flange tip of wheel_f at s = -50 mm: line 112 (s = 60 on line 2, falling by 1 mm).
    EXPECT_NE(std::string(e.what()).find("w.csv:112: the rail profile looks like a wheel"),
              std::string::npos)
        << e.what();
  }
  std::string rows;
  for (int i = -30; i <= 30; ++i) rows += "      " + num(i) + " " + num(-rail_z(i)) + "\n";
  ProfileFormatOptions as_wheel;
  as_wheel.kind = ProfileKind::kWheel;
  try {
    (void)read_profile_any(write("rail.prr", simpack(0, "", rows)), as_wheel);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":4: the file is a rail profile (type = 0) but was given "
                                         "as the wheel: swap the wheel and rail files"),
              std::string::npos)
        << e.what();
  }
}

TEST(Plausibility, UnitsInMetres) {
  std::string rows;
  for (int i = -30; i <= 30; ++i) rows += num(i * 1e-3) + " " + num(-rail_z(i) * 1e-3) + "\n";
  try {
    (void)parse_profile_any(simpack(0, "    units.len.f = 1000.\n", rows), "metres.prr");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("metres.prr:10: every value is below 1"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("the file is in metres"), std::string::npos);
  }
}

TEST(Plausibility, RailInclination) {
  // The bundled UIC60 (un-inclined by construction) turned by a known 1:40 and -1:40.
  const ProfilePoints rail =
      read_profile_csv(std::filesystem::path(WHEELSET_PROFILE_DIR) / "UIC60.csv");
  auto turned = [&](double tan_angle) {
    const double a = std::atan(tan_angle), c = std::cos(a), s = std::sin(a);
    ProfilePoints q = rail;
    for (std::size_t i = 0; i < q.size(); ++i) {
      q.lateral[i] = rail.lateral[i] * c - rail.vertical[i] * s;
      q.vertical[i] = rail.lateral[i] * s + rail.vertical[i] * c;
    }
    q.source = "turned";
    return q;
  };
  const RailTilt flat = estimate_rail_tilt(rail);
  ASSERT_TRUE(flat.determined);
  EXPECT_NEAR(flat.tilt, 0.0, 1e-6);
  EXPECT_EQ(check_rail_inclination(rail, 1.0 / 40), "");
  const ProfilePoints inclined = turned(1.0 / 40);
  const RailTilt t = estimate_rail_tilt(inclined);
  ASSERT_TRUE(t.determined);
  EXPECT_NEAR(t.tilt, std::atan(1.0 / 40), 1e-6);
  const std::string w = check_rail_inclination(inclined, 1.0 / 40);
  EXPECT_NE(w.find("already inclined by about 1:40"), std::string::npos) << w;
  EXPECT_NE(w.find("about 1:20 in total"), std::string::npos) << w;
  EXPECT_EQ(check_rail_inclination(inclined, 0.0), "");
  const std::string away = check_rail_inclination(turned(-1.0 / 40), 0.0);
  EXPECT_NE(away.find("away from the track centre"), std::string::npos) << away;
  // read_profile_any says it in the notes.
  ProfileFormatOptions options;
  options.kind = ProfileKind::kRail;
  const ProfileReadReport r =
      parse_profile_any(format_profile(inclined, ProfileKind::kRail, ProfileFormat::kGensys),
                        "inclined.rail", options);
  EXPECT_TRUE(has_note(r, "toward the track centre: pre-inclined"));
}

TEST(Cleaning, ReadersRepairZigzagsAndRejectCrossings) {
  // MiniProf rail: two passes overlapping from y = 4.3 to 5 mm (X = -y): the first pass ends at
  // y = 5 (line 38), the second starts at 4.3 (line 39); the window holds these two points.
  std::string text = "ColumnDef=X,Y\n\n";
  for (int i = -30; i <= 5; ++i) text += num(-i) + " " + num(rail_z(i)) + "\n";
  for (int k = 0; k <= 26; ++k) {
    const double y = 4.3 + 1.0 * k;
    text += num(-y) + " " + num(rail_z(y)) + "\n";
  }
  const ProfileReadReport r = parse_profile_any(text, "stitched.ban");
  EXPECT_TRUE(has_note(r,
                       "zig-zag (stitched measurement) at lines 38-39: the lateral coordinate goes "
                       "back by 0.7 mm from 5 mm and passes it again"))
      << [&] {
           std::string all;
           for (const auto& n : r.notes) all += n + "\n";
           return all;
         }();
  ASSERT_EQ(r.points.size(), 36u + 27u);
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(r.points.lateral[i], r.points.lateral[i - 1]);
    }
    EXPECT_NEAR(r.points.vertical[i], rail_z(r.points.lateral[i] * 1e3) * 1e-3, 1e-12);
  }
  // A loop: the profile goes on, comes back across itself and goes on again.
  std::string rows;
  for (int i = -30; i <= 10; ++i) rows += num(i) + " " + num(-rail_z(i)) + "\n";
  rows += "5.5 -2\n5.5 2\n";  // back above the head, straight down through it (z down)
  for (int i = 11; i <= 30; ++i) rows += num(i) + " " + num(-rail_z(i)) + "\n";
  try {
    (void)parse_profile_any(simpack(0, "", rows), "loop.prr");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("loop.prr:50: the profile crosses itself at lateral 5.5 mm"),
        std::string::npos)
        << e.what();
  }
}
}  // namespace

}  // namespace test_profile_formats
