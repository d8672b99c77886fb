// Unit tests of profile_cleaning.hpp on constructed profiles whose answer is known by
// construction: two straight lines meeting at a known corner, stitched passes of a known curve,
// a polyline crossing itself at a known point.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "wheelset/profile/smoothing.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_profile_cleaning {

namespace {

using namespace wheelset;

bool has_note(const std::vector<std::string>& notes, const std::string& text) {
  for (const auto& n : notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// A corner at x0 = -30 mm between slopes 0.05 (left) and 1.0 (right): turn 42.6 deg [m].
constexpr double kCorner = -0.030;
double corner(double x) {
  return x < kCorner ? 0.05 * (x - kCorner) : 1.0 * (x - kCorner);
}

// Deterministic pseudo-noise of amplitude a [m] (a sum of incommensurate sines).
double noise(double x, double a) {
  return a * 0.5 * (std::sin(7919.0 * x * 1e3) + std::sin(104729.0 * x * 1e3 + 1.0));
}

ProfilePoints sampled(double from, double to, double step, double (*f)(double), double amplitude) {
  ProfilePoints p;
  p.source = "constructed";
  const int n = static_cast<int>(std::lround((to - from) / step));
  for (int i = 0; i <= n; ++i) {
    const double x = from + i * step;
    p.lateral.push_back(x);
    p.vertical.push_back(f(x) + noise(x, amplitude));
    p.lines.push_back(i + 1);
  }
  return p;
}

double parabola(double x) {
  return -x * x / 0.6;
}

TEST(RepairZigzags, StitchedPassesReordered) {
  // Pass 1: x = 0 .. 10 mm step 0.5; pass 2: 9.25 .. 20 mm step 0.5, both on the parabola.
  ProfilePoints raw;
  raw.source = "stitched";
  int line = 1;
  for (int i = 0; i <= 20; ++i) raw.lateral.push_back(i * 0.5e-3);
  for (int i = 0; i <= 21; ++i) raw.lateral.push_back(9.25e-3 + i * 0.5e-3);
  for (double x : raw.lateral) raw.vertical.push_back(parabola(x)), raw.lines.push_back(line++);
  std::vector<std::string> notes;
  const ProfilePoints out = repair_zigzags(raw, ZigzagOptions{}, notes);
  ASSERT_EQ(out.size(), raw.size());  // nothing closer than the noise: nothing merged
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_GT(out.lateral[i], out.lateral[i - 1]);
  for (std::size_t i = 0; i < out.size(); ++i)
    EXPECT_EQ(out.vertical[i], parabola(out.lateral[i]));  // points moved with their values
  // The overlap [9.25, 10] mm holds 9.5 and 10 (lines 20, 21) and 9.25, 9.75 (lines 22, 23).
  EXPECT_TRUE(has_note(notes, "zig-zag (stitched measurement) at lines 20-23"));
  EXPECT_TRUE(has_note(notes, "goes back by 0.75 mm from 10 mm"));
  EXPECT_TRUE(has_note(notes, "4 points reordered"));
  EXPECT_EQ(out.lines[19], 22);  // 9.25 mm
  EXPECT_EQ(out.lines[20], 20);  // 9.5 mm
}

TEST(RepairZigzags, CoincidentPointsMerged) {
  // The second pass repeats 9.0 .. 10.0 mm (plus 1e-6 mm laterally, 0.002 mm higher).
  ProfilePoints raw;
  for (int i = 0; i <= 20; ++i) raw.lateral.push_back(i * 0.5e-3), raw.vertical.push_back(0.0);
  for (int i = 0; i <= 10; ++i)
    raw.lateral.push_back(9e-3 + 1e-9 + i * 0.5e-3), raw.vertical.push_back(2e-6);
  std::vector<std::string> notes;
  const ProfilePoints out = repair_zigzags(raw, ZigzagOptions{}, notes);
  // 3 coincident pairs (9, 9.5, 10 mm) merge: 32 - 3 points.
  ASSERT_EQ(out.size(), 29u);
  EXPECT_TRUE(has_note(notes, "3 pair(s) closer than 0.05 mm merged"));
  EXPECT_NEAR(out.vertical[18], 1e-6, 1e-15);  // 9 mm: the average of 0 and 0.002 mm
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_GT(out.lateral[i], out.lateral[i - 1]);
}

TEST(RepairZigzags, FoldBacksAndUTurnsLeftAlone) {
  std::vector<std::string> notes;
  // A fold deeper than 1 mm (a flange back): unchanged.
  ProfilePoints fold;
  for (int i = 0; i <= 20; ++i) fold.lateral.push_back(i * 1e-3), fold.vertical.push_back(0.0);
  for (int i = 1; i <= 5; ++i)
    fold.lateral.push_back(20e-3 - i * 0.4e-3), fold.vertical.push_back(-i * 1e-3);
  const ProfilePoints a = repair_zigzags(fold, ZigzagOptions{}, notes);
  EXPECT_EQ(a.lateral, fold.lateral);
  // A shallow U-turn onto another branch 1 mm lower (not a second pass of the same curve).
  ProfilePoints turn;
  for (int i = 0; i <= 20; ++i) turn.lateral.push_back(i * 1e-3), turn.vertical.push_back(0.0);
  turn.lateral.push_back(19.5e-3), turn.vertical.push_back(-1e-3);
  turn.lateral.push_back(21e-3), turn.vertical.push_back(-1e-3);
  const ProfilePoints b = repair_zigzags(turn, ZigzagOptions{}, notes);
  EXPECT_EQ(b.lateral, turn.lateral);
  EXPECT_TRUE(notes.empty());
}

TEST(SelfIntersection, CrossingReportedWithLocation) {
  // (0,0) -> (4,4) -> (4,0) -> (0,4) mm: the last segment crosses the first at (2, 2) mm.
  ProfilePoints p;
  p.source = "cross.txt";
  p.lateral = {0.0, 4e-3, 4e-3, 0.0};
  p.vertical = {0.0, 4e-3, 0.0, 4e-3};
  p.lines = {11, 12, 13, 14};
  try {
    check_self_intersection(p);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("cross.txt:13: the profile crosses itself at lateral 2 mm, vertical 2 mm"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("from line 11 to line 12 crosses the one from line 13 to line 14"),
              std::string::npos)
        << m;
  }
  // A single point stepping back by 0.01 mm makes a loop far below the noise: accepted.
  ProfilePoints q;
  for (int i = -10; i <= 10; ++i) {
    q.lateral.push_back(i * 1e-3);
    q.vertical.push_back(parabola(i * 1e-3));
    if (i == 0) q.lateral.push_back(-1e-5), q.vertical.push_back(0.0);
  }
  EXPECT_NO_THROW(check_self_intersection(q));
}

TEST(Kinks, CornerFoundArcsNot) {
  const ProfilePoints p = sampled(-0.040, -0.020, 1e-4, corner, 0.0);
  CleaningOptions options;
  const std::vector<std::size_t> k = find_kinks(p, options);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_NEAR(p.lateral[k[0]], kCorner, 1e-12);
  // An R13 arc (the UIC60 gauge corner radius) turns 8.8 deg over 1 mm: no kink.
  ProfilePoints arc;
  for (int i = -100; i <= 100; ++i) {
    const double x = i * 1e-4;
    arc.lateral.push_back(x);
    arc.vertical.push_back(std::sqrt(0.013 * 0.013 - x * x));
  }
  EXPECT_TRUE(find_kinks(arc, options).empty());
}

TEST(CleanProfile, SmoothingKeepsTheCornerAndReports) {
  const double amplitude = 5e-6;  // 0.005 mm of measurement noise
  const ProfilePoints p = sampled(-0.040, -0.020, 1e-4, corner, amplitude);
  CleaningOptions options;
  options.filter_wavelength = 0.005;
  const CleaningReport kept = clean_profile(p, options);
  options.keep_kinks = false;
  const CleaningReport rounded = clean_profile(p, options);
  ASSERT_EQ(kept.kinks.size(), 1u);
  EXPECT_NEAR(kept.kinks[0], kCorner, 1e-12);
  const std::size_t i0 = 100;  // x = -30 mm
  ASSERT_NEAR(p.lateral[i0], kCorner, 1e-12);
  // Between kinks the smoother sees straight lines plus noise: the corner stays within the noise.
  EXPECT_LT(std::abs(kept.points.vertical[i0] - corner(kCorner)), 2 * amplitude);
  // Across the corner the same filter rounds it by far more.
  EXPECT_GT(std::abs(rounded.points.vertical[i0] - corner(kCorner)), 0.05e-3);
  // Away from the corner both follow the line and remove most of the noise.
  for (const std::size_t i : {30u, 170u}) {
    EXPECT_LT(std::abs(kept.points.vertical[i] - corner(p.lateral[i])), amplitude);
    EXPECT_LT(std::abs(rounded.points.vertical[i] - corner(p.lateral[i])), amplitude);
  }
  EXPECT_TRUE(has_note(kept.notes, "kinks kept (turn above 25 deg over 1 mm): -30 mm (line 101)"));
  EXPECT_TRUE(has_note(kept.notes, "smoothed with filter wavelength 5 mm in 2 piece(s)"));
  EXPECT_TRUE(has_note(rounded.notes, "kinks: not looked for"));
}

TEST(CleanProfile, ResamplesUniformlyKeepingTheCorner) {
  // Unevenly spaced samples of the exact corner; the quintic pieces reproduce each line exactly.
  ProfilePoints p;
  p.source = "uneven";
  for (int i = 0; i <= 200; ++i) {
    const double x = -0.040 + 0.020 * std::pow(i / 200.0, 1.3);
    p.lateral.push_back(x);
    p.vertical.push_back(corner(x));
  }
  // Make the corner itself a sample.
  std::size_t nearest = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.lateral[i] - kCorner) < std::abs(p.lateral[nearest] - kCorner)) nearest = i;
  p.lateral[nearest] = kCorner;
  p.vertical[nearest] = 0.0;
  CleaningOptions options;
  options.resample_spacing = 0.25e-3;
  const CleaningReport r = clean_profile(p, options);
  ASSERT_EQ(r.kinks.size(), 1u);
  bool corner_kept = false;
  for (std::size_t i = 0; i < r.points.size(); ++i) {
    EXPECT_NEAR(r.points.vertical[i], corner(r.points.lateral[i]), 1e-12) << i;
    if (r.points.lateral[i] == kCorner) corner_kept = true;
    if (i > 0) {
      EXPECT_GT(r.points.lateral[i], r.points.lateral[i - 1]);
    }
  }
  EXPECT_TRUE(corner_kept);
  // Uniform grid from -40 mm: 80 steps to -20 mm; the corner at -30 is a grid point too.
  EXPECT_EQ(r.points.size(), 81u);
  EXPECT_TRUE(has_note(r.notes, "resampled at a uniform spacing of 0.25 mm: 201 -> 81 points"));
}

TEST(CleanProfile, Errors) {
  ProfilePoints p;
  p.source = "bad";
  p.lateral = {0.0, 1e-3, 1e-3};
  p.vertical = {0.0, 0.0, 0.0};
  p.lines = {1, 2, 3};
  EXPECT_THROW((void)clean_profile(p, CleaningOptions{}), InputError);
  ProfilePoints q = sampled(-0.040, -0.020, 1e-4, corner, 0.0);
  CleaningOptions options;
  options.resample_spacing = 1e-12;
  EXPECT_THROW((void)clean_profile(q, options), InputError);
  options.resample_spacing = -1.0;
  EXPECT_THROW((void)clean_profile(q, options), InputError);
}

}  // namespace

}  // namespace test_profile_cleaning
