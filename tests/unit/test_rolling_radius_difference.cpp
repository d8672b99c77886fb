// Tests of wheelset/rolling_radius_difference.hpp on profile pairs whose Δr(y) is known in closed
// form: a cone on a circular crown (Δr = 2 h y, whatever the rail), a hollow circular tread on the
// crown (contact on the line of the two centres), and a double-crowned rail under a hollow tread,
// whose contact jumps between the crowns where the tread's lowest point passes the middle.

// GCC 12 at -O2 with the sanitizers reports a false -Wmaybe-uninitialized in std::variant's move
// of a ProfileCurve built from an analytic shape (the inactive QuinticSpline alternative's
// vectors); test_track.cpp shows it too. Silenced for this file only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include "wheelset/en15302/delta_r.hpp"

#include <gtest/gtest.h>

#include "wheelset/io/csv.hpp"

#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_rolling_radius_difference {

namespace {

using namespace wheelset;

TrackSetup analytic_setup(double r0 = 0.46) {
  TrackSetup setup;
  setup.rail_inclination = 0.0;
  setup.rail_origin_lateral = 0.75;  // rail axis under the taping line
  setup.nominal_radius = r0;
  return setup;
}

const double kCrownRadius = 0.3;
ProfileCurve crown() {
  return ProfileCurve(CircularArc{0.0, -kCrownRadius, -kCrownRadius}, -0.03, 0.03, "crown");
}

// A cone F(s) = −h s touches any rail where the rail's slope is h, a rail point that does not
// depend on y; so s = const ∓ y and r = r0 − h s = const ± h y on the right (left) wheel.
TEST(DeltaR, ConeIsTwoHY) {
  const double h = 0.05;
  const Track track(ProfileCurve(Line{0.0, -h}, -0.07, 0.06, "cone"), crown(), analytic_setup());
  const DeltaRTable table = independent_wheels_delta_r(track, track, 0.008, 1e-4);
  ASSERT_EQ(table.points.size(), 161u);
  EXPECT_NEAR(table.points.front().y, -0.008, 1e-15);
  EXPECT_NEAR(table.points.back().y, 0.008, 1e-15);
  const double w = -h * kCrownRadius / std::sqrt(1 + h * h);  // contact on the crown, rail y
  for (const DeltaRPoint& p : table.points) {
    EXPECT_NEAR(p.delta_r, 2 * h * p.y, 1e-12) << "y = " << p.y;
    EXPECT_EQ(p.delta_r, p.r_right - p.r_left);
    EXPECT_NEAR(p.right.rail_y, w, 1e-12);
    EXPECT_NEAR(p.left.rail_y, w, 1e-12);
    EXPECT_NEAR(p.right.wheel_s, w - p.y, 1e-12);  // right wheel point s at q = q_tape + s + y
    EXPECT_NEAR(p.left.wheel_s, w + p.y, 1e-12);   // left wheel point s at q = q_tape + s − y
    EXPECT_NEAR(p.right.rolling_radius, 0.46 - h * (w - p.y), 1e-12);
    EXPECT_NEAR(p.right.contact_angle, std::atan(h), 1e-12);
    EXPECT_FALSE(p.right.flange_contact);
    EXPECT_TRUE(std::isinf(p.right.competing_gap));  // a single valley
  }
  EXPECT_TRUE(table.jumps.empty());
}

// Different nominal radii shift Δr by their difference only: lowering each wheel vertically, the
// contact point does not depend on r0 (EN 15302 E5–E8, Ø 920/918).
TEST(DeltaR, DiameterDifferenceIsAConstantShift) {
  const double h = 0.05;
  const ProfileCurve cone(Line{0.0, -h}, -0.07, 0.06, "cone");
  const Track right(cone, crown(), analytic_setup(0.460));
  const Track left(cone, crown(), analytic_setup(0.459));
  const DeltaRTable table = independent_wheels_delta_r(left, right, 0.005, 5e-4);
  for (const DeltaRPoint& p : table.points) EXPECT_NEAR(p.delta_r, 0.001 + 2 * h * p.y, 1e-12);
}

// A hollow circular tread F(s) = zc − √(Rw² − (s − xc)²) (Rw > R) on the crown: the wheel circle
// contains the rail circle and touches it on the line of the centres, so the wheel point is
// s = xc − Rw/(Rw − R) · (xc + u) for a wheel shifted outward by u (u = y right, −y left).
TEST(DeltaR, HollowTreadOnCrownClosedForm) {
  const double rw = 1.0;  // the contact sits at rail x = −0.43 (xc + u), on the crown
  const CircularArc tread = CircularArc::through_origin(-0.05, rw);
  const Track track(ProfileCurve(tread, -0.07, 0.06, "hollow tread"), crown(), analytic_setup());
  const DeltaRTable table = independent_wheels_delta_r(track, track, 0.006, 2e-4);
  const ProfileCurve f(tread, -0.07, 0.06, "tread");
  auto contact_s = [&](double u) {
    return tread.centre_x - rw / (rw - kCrownRadius) * (tread.centre_x + u);
  };
  for (const DeltaRPoint& p : table.points) {
    const double s_right = contact_s(p.y), s_left = contact_s(-p.y);
    EXPECT_NEAR(p.right.wheel_s, s_right, 1e-11) << "y = " << p.y;
    EXPECT_NEAR(p.left.wheel_s, s_left, 1e-11) << "y = " << p.y;
    EXPECT_NEAR(p.delta_r, f.value(s_right) - f.value(s_left), 1e-12) << "y = " << p.y;
  }
  EXPECT_TRUE(table.jumps.empty());
}

// A symmetric pair gives an odd Δr: the left wheel at y is the right wheel at −y.
TEST(DeltaR, OddForASymmetricPair) {
  const Track track(ProfileCurve(CircularArc::through_origin(-0.03, 1.0), -0.07, 0.06, "tread"),
                    crown(), analytic_setup());
  const DeltaRTable table = independent_wheels_delta_r(track, track, 0.005, 1e-4);
  const std::size_t n = table.points.size();
  ASSERT_EQ(n % 2, 1u);
  EXPECT_EQ(table.points[n / 2].y, 0.0);
  EXPECT_NEAR(table.points[n / 2].delta_r, 0.0, 1e-15);
  for (std::size_t i = 0; i < n; ++i) {
    const DeltaRPoint &a = table.points[i], &b = table.points[n - 1 - i];
    EXPECT_NEAR(a.y, -b.y, 1e-15);
    EXPECT_NEAR(a.delta_r, -b.delta_r, 1e-12) << "y = " << a.y;
    EXPECT_NEAR(a.right.wheel_s, b.left.wheel_s, 1e-12);
  }
}

// A rail with two crowns z = −k (x² − a²)², tops at x = ±a, under a hollow tread whose lowest
// point (largest gap) is at s = s0: each crown gives a local minimum of the gap, and the lower one
// is the crown farther from the tread's lowest point. They are equally low when the tread's
// lowest point lies over the middle of the rail, s0 + u = 0 (mirror symmetry), so the right wheel
// jumps at y = −s0 and the left one at y = +s0.
TEST(DeltaR, JumpBetweenTwoCrownsLocated) {
  const double a = 0.01, k = 5e4, s0 = 0.0023, rw = 0.5;
  const ProfileCurve rail(TaylorPolynomial{{-k * a * a * a * a, 0.0, 4 * k * a * a, 0.0, -24 * k}},
                          -0.02, 0.02, "double crown");
  const ProfileCurve tread(CircularArc{s0, rw, rw}, -0.07, 0.06, "hollow tread");
  const Track track(tread, rail, analytic_setup());
  const DeltaRTable table = independent_wheels_delta_r(track, track, 0.005, 1e-4);
  ASSERT_EQ(table.jumps.size(), 2u);
  const ContactJump& right = table.jumps[0];
  const ContactJump& left = table.jumps[1];
  EXPECT_EQ(right.side, Side::kRight);
  EXPECT_EQ(left.side, Side::kLeft);
  EXPECT_NEAR(right.lateral, -s0, 1e-8);
  EXPECT_NEAR(left.lateral, s0, 1e-8);
  // The right wheel moves outward with y: its contact leaves the outer crown for the inner one;
  // the left wheel moves inward and does the opposite.
  EXPECT_NEAR(right.from_wheel_s - right.to_wheel_s, 2 * a, 2e-3);
  EXPECT_NEAR(left.to_wheel_s - left.from_wheel_s, 2 * a, 2e-3);
  // The competing crown's gap grows from zero at the jump: F' = ±a/Rw at the two crowns, so
  // about 2a/Rw · |y ∓ s0|.
  for (const DeltaRPoint& p : table.points) {
    for (const Side side : kBothSides) {
      const double distance = std::abs(p.y - (side == Side::kRight ? -s0 : s0));
      const double gap = p.side(side).competing_gap;
      ASSERT_TRUE(std::isfinite(gap));
      EXPECT_NEAR(gap, 2 * a / rw * distance, 0.1 * 2 * a / rw * distance + 1e-9)
          << "side " << index(side) << ", y = " << p.y;
    }
  }
}

// The table's points scan on a lattice (the wheel and the rail sampled once); each point must be
// the contact that the direct scan of independent_wheel_contact() finds at that y, whatever the
// ratio of the table step to the scan step (1e-4: 5 lattice steps; 5e-5: 3; 1e-5: 1), at the
// ±y_max that are no multiple of the step, with one track for both sides and with two.
TEST(DeltaR, TablePointsAreTheDirectContacts) {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  const Track copy = track;  // two tracks: each side scans its own lattice
  for (const auto& [y_max, step] : {std::pair{8e-3, 1e-4}, {2.02e-3, 5e-5}, {1e-4, 1e-5}})
    for (const Track* right : {&track, &copy}) {
      const DeltaRTable table = independent_wheels_delta_r(track, *right, y_max, step);
      EXPECT_NEAR(table.points.back().y, y_max, 1e-15);
      for (const DeltaRPoint& p : table.points)
        for (const Side side : kBothSides) {
          const SideContact direct = independent_wheel_contact(track, side, p.y);
          const SideContact& c = p.side(side);
          EXPECT_NEAR(c.wheel_s, direct.wheel_s, 1e-12) << "y = " << p.y << ", step " << step;
          EXPECT_NEAR(c.rolling_radius, direct.rolling_radius, 1e-13);
          EXPECT_NEAR(c.contact_angle, direct.contact_angle, 1e-10);
          if (std::isfinite(direct.competing_gap))
            EXPECT_NEAR(c.competing_gap, direct.competing_gap, 1e-12) << "y = " << p.y;
          else
            EXPECT_FALSE(std::isfinite(c.competing_gap));
        }
    }
}

// locate_jumps = false: the same points, and no bisection (no jumps), for the conicities.
TEST(DeltaR, PointsOnlyTableHasTheSamePoints) {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  const DeltaRTable full = independent_wheels_delta_r(track, track, 7e-3, 1e-4);
  const DeltaRTable points =
      independent_wheels_delta_r(track, track, 7e-3, 1e-4, DeltaROptions{.locate_jumps = false});
  EXPECT_GE(full.jumps.size(), 4u);  // S1002/UIC60 jumps at ±0.21 and ±5.0 mm
  EXPECT_TRUE(points.jumps.empty());
  ASSERT_EQ(points.points.size(), full.points.size());
  for (std::size_t i = 0; i < full.points.size(); ++i) {
    EXPECT_EQ(points.points[i].y, full.points[i].y);
    EXPECT_EQ(points.points[i].delta_r, full.points[i].delta_r);
  }
}

TEST(DeltaR, FlangeContactFlagged) {
  // A cone of 70° (slope 2.75) on a crown that reaches that slope: contact angle 70° > 60°.
  const double h = 2.75;
  const Track track(ProfileCurve(Line{0.0, -h}, -0.07, 0.06, "steep cone"),
                    ProfileCurve(CircularArc{0.0, -0.01, -0.01}, -0.0099, 0.0099, "small crown"),
                    analytic_setup());
  const SideContact c = independent_wheel_contact(track, Side::kRight, 0.0);
  EXPECT_NEAR(c.contact_angle, std::atan(h), 1e-9);
  EXPECT_TRUE(c.flange_contact);
}

TEST(DeltaR, NoContactIsAnInputError) {
  // Profiles that no longer overlap: the message names the side and the displacement.
  const Track track(ProfileCurve(Line{0.0, -0.05}, -0.07, 0.06, "cone"), crown(), analytic_setup());
  try {
    independent_wheels_delta_r(track, track, 0.2, 0.1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("wheel at y = -200 mm"), std::string::npos) << m;
    EXPECT_NE(m.find("do not overlap"), std::string::npos) << m;
  }
  // A cone steeper than the crown ever gets: the smallest gap sits at the end of the rail.
  const Track steep(ProfileCurve(Line{0.0, -0.2}, -0.07, 0.06, "cone"), crown(), analytic_setup());
  try {
    independent_wheel_contact(steep, Side::kRight, 0.001);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("right wheel at y = 1 mm"), std::string::npos) << m;
    EXPECT_NE(m.find("end of the profiles' common range"), std::string::npos) << m;
  }
  EXPECT_THROW(independent_wheels_delta_r(track, track, 0.005, 0.0), InputError);
  // A side other than left or right cannot be passed: Side is an enum class, not an int.
  static_assert(!std::is_convertible_v<int, Side>);
}

}  // namespace

}  // namespace test_rolling_radius_difference
