// Tests of wheelset/track.hpp: placement and the centred contact on profile pairs whose contact is
// known in closed form (a cone on a circular crown; two circular arcs in conformal contact).
#include "wheelset/track/centred_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "wheelset/profile/standard.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_track {

namespace {

using namespace wheelset;

TrackSetup analytic_setup() {
  TrackSetup setup;
  setup.rail_inclination = 0.0;
  setup.rail_origin_lateral = 0.75;  // rail crown axis under the taping line
  return setup;
}

// Cone F(s) = −h s on a crown of radius R with its apex at q = 0.75: the contact is where the
// crown's slope equals h, w = q − 0.75 = −h R / √(1 + h²); r = r0 − h s; the local rail function is
// the arc: with S = √(R² − w²), z'' = −R²/S³, z''' = −3R²w/S⁵, so c2r = −(1+h²)^{3/2}/R,
// c3r = 3h(1+h²)²/R²; c2w = c3w = c4w = 0.
TEST(CentredContact, ConeOnCircularCrown) {
  const double h = 0.05, R = 0.3, r0 = 0.46;
  const Track track(ProfileCurve(Line{0.0, -h}, -0.07, 0.06, "cone"),
                    ProfileCurve(CircularArc{0.0, -R, -R}, -0.03, 0.03, "crown"), analytic_setup());
  const CentredContact c = find_centred_contact(track);
  const double root = std::sqrt(1 + h * h);
  const double w = -h * R / root;
  EXPECT_NEAR(c.semi_gauge, 0.75 + w, 1e-12);
  EXPECT_NEAR(c.wheel_s, w, 1e-12);
  EXPECT_NEAR(c.rolling_radius, r0 - h * w, 1e-12);
  EXPECT_NEAR(c.conicity, h, 1e-12);
  EXPECT_NEAR(c.contact_angle, std::atan(h), 1e-12);
  EXPECT_NEAR(c.rail_y, w, 1e-12);
  EXPECT_NEAR(c.wheel_c[1], h, 1e-14);
  EXPECT_NEAR(c.wheel_c[2], 0.0, 1e-14);
  EXPECT_NEAR(c.rail_c[2], -std::pow(root, 3) / R, 1e-9);
  EXPECT_NEAR(c.rail_c[3], 3 * h * std::pow(root, 4) / (R * R), 1e-8);
  // c4 of a circle graph at slope h: −3(1+h²)^{5/2}(1 + 5h²)/R³.
  EXPECT_NEAR(c.rail_c[4], -3 * std::pow(root, 5) * (1 + 5 * h * h) / (R * R * R), 1e-6);
  EXPECT_LT(c.slope_mismatch, 1e-12);
  EXPECT_LT(c.global_search_disagreement, 1e-9);
  EXPECT_TRUE(c.other_minima.empty());
  EXPECT_TRUE(c.warnings.empty());
}

// Conformal contact of two circles: wheel bottom arc (radius Rw, centre lateral 0.75 + s0) around
// a rail crown (radius Rr < Rw, centre lateral 0.75). Internal tangency puts the contact on the
// line of centres: q = qw + Rw (qr − qw)/(Rw − Rr).
TEST(CentredContact, TwoCircularArcs) {
  const double Rw = 0.5, Rr = 0.3, s0 = 0.005, r0 = 0.46;
  // F(s) = Rw − √(Rw² − (s − s0)²): the wheel bottom −F is a crown of radius Rw.
  const Track track(ProfileCurve(CircularArc{s0, Rw, Rw}, -0.07, 0.06, "hollow wheel"),
                    ProfileCurve(CircularArc{0.0, -Rr, -Rr}, -0.03, 0.03, "crown"),
                    analytic_setup());
  const CentredContact c = find_centred_contact(track);
  const double qw = 0.75 + s0, qr = 0.75;
  const double q = qw + Rw * (qr - qw) / (Rw - Rr);
  EXPECT_NEAR(c.semi_gauge, q, 1e-11);
  const double sc = q - 0.75;
  EXPECT_NEAR(c.rolling_radius, r0 + Rw - std::sqrt(Rw * Rw - (sc - s0) * (sc - s0)), 1e-12);
  const double wr = q - qr;
  EXPECT_NEAR(c.conicity, -wr / std::sqrt(Rr * Rr - wr * wr), 1e-10);
  const double sw = std::sqrt(Rw * Rw - (sc - s0) * (sc - s0));
  EXPECT_NEAR(c.wheel_c[2], -Rw * Rw / (sw * sw * sw), 1e-9);
  const double srr = std::sqrt(Rr * Rr - wr * wr);
  EXPECT_NEAR(c.rail_c[2], -Rr * Rr / (srr * srr * srr), 1e-9);
  EXPECT_LT(c.rail_c[2], c.wheel_c[2]);  // c2r < c2w < 0: conformal, as the model notes say
  EXPECT_LT(c.wheel_c[2], 0.0);
}

// Inclination rotates the rail: a crown of radius R tilted by the cant angle β is still a circle,
// so a cone of conicity h then touches where the untilted crown has slope tan(atan h − β).
TEST(CentredContact, InclinedCrownMatchesRotatedCircle) {
  const double h = 0.05, R = 0.3;
  TrackSetup setup = analytic_setup();
  setup.rail_inclination = 1.0 / 40.0;
  const Track track(ProfileCurve(Line{0.0, -h}, -0.07, 0.06, "cone"),
                    ProfileCurve(CircularArc{0.0, -R, -R}, -0.03, 0.03, "crown"), setup);
  const CentredContact c = find_centred_contact(track);
  const double beta = std::atan(1.0 / 40.0);
  const double slope_in_rail = std::tan(std::atan(h) - beta);
  const double w = -slope_in_rail * R / std::sqrt(1 + slope_in_rail * slope_in_rail);
  EXPECT_NEAR(c.rail_y, w, 1e-9);  // the contact on the rail head, in rail coordinates
  EXPECT_NEAR(c.conicity, h, 1e-9);
  EXPECT_NEAR(c.rail_c[2], -std::pow(1 + h * h, 1.5) / R, 1e-6);  // curvature is rotation-invariant
}

TEST(CentredContact, SecondMinimumIsReported) {
  // A rail with two equal crests, z(y) = −k (y² − b²)², under a cylindrical wheel: it touches both
  // crests (y = ±b) at once, the textbook two-point contact.
  const double b = 0.003, k = 1e5;
  const TaylorPolynomial twin{{-k * b * b * b * b, 0.0, 4 * k * b * b, 0.0, -24 * k}};
  const Track track(ProfileCurve(Line{0.0, 0.0}, -0.07, 0.06, "cylinder"),
                    ProfileCurve(twin, -0.006, 0.006, "twin crest"), analytic_setup());
  const CentredContact c = find_centred_contact(track);
  ASSERT_EQ(c.other_minima.size(), 1u);
  EXPECT_NEAR(std::abs(c.semi_gauge - 0.75), b, 1e-9);
  EXPECT_NEAR(std::abs(c.other_minima.front().lateral - 0.75), b, 1e-9);
  EXPECT_NEAR(c.semi_gauge + c.other_minima.front().lateral, 1.5, 1e-9);  // one on each crest
  EXPECT_LT(c.other_minima.front().gap, 1e-15);
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings.front().find("imminent contact jump"), std::string::npos);
}

TEST(CentredContact, ProfilesThatDoNotOverlapAreRefused) {
  TrackSetup setup = analytic_setup();
  setup.rail_origin_lateral = 1.2;  // rail far outside the wheel
  const Track track(ProfileCurve(Line{0.0, -0.05}, -0.07, 0.06, "cone"),
                    ProfileCurve(CircularArc{0.0, -0.3, -0.3}, -0.03, 0.03, "crown"), setup);
  EXPECT_THROW(find_centred_contact(track), InputError);
}

TEST(CentredContact, ContactAtTheEndOfTheProfileIsRefused) {
  // A steep cone on a narrow crown: the tangent point would lie beyond the crown's end.
  const Track track(ProfileCurve(Line{0.0, -0.5}, -0.07, 0.06, "steep cone"),
                    ProfileCurve(CircularArc{0.0, -0.3, -0.3}, -0.01, 0.01, "narrow crown"),
                    analytic_setup());
  try {
    find_centred_contact(track);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not reach the contact zone"), std::string::npos);
  }
}

TEST(Track, GaugePointIsPlacedAtHalfGauge) {
  // A rail head whose gauge face is a vertical-ish line: an arc of radius 13 mm at the corner.
  // With the un-inclined crown arc of radius 40 mm spanning ±35 mm, the point 14 mm below its top
  // lies at y = −√(R² − (R − 14 mm)²) on the gauge side, and must land at q = gauge / 2.
  const double R = 0.040;
  TrackSetup setup;
  setup.rail_inclination = 0.0;
  const Track track(ProfileCurve(Line{0.0, -0.05}, -0.07, 0.06, "cone"),
                    ProfileCurve(CircularArc{0.0, -R, -R}, -0.035, 0.035, "round head"), setup);
  const double y14 = -std::sqrt(R * R - (R - 0.014) * (R - 0.014));
  EXPECT_NEAR(track.to_track(y14, -0.014)[0], 0.7175, 1e-12);
  EXPECT_NEAR(track.gauge_point(), 0.7175, 1e-15);
  EXPECT_NEAR(track.rail().value(0.7175), -0.014, 1e-9);
}

// The rail inclined by 1:40 is a new spline through the rotated knots; it keeps the breaks of
// the input spline (the 60E1 arc junctions, a rotation keeps a jump of curvature): on each side
// of every break the placed rail's curvature κ = |z''| / (1 + z'²)^{3/2} (invariant under the
// rotation) is that of one of the 60E1 arcs R300, R80, R13 or of the 1:20 flank, and differs
// from the other side.
TEST(Track, InclinedRailKeepsTheBreaksOfItsSpline) {
  const wheelset::standard::Rail60E1 rail60;
  const ProfileCurve rail = ProfileCurve::from_points(rail60.sample(1e-4, true));
  const Track track(ProfileCurve(Line{0.0, -0.05}, -0.07, 0.06, "cone"), rail, TrackSetup{});
  const auto* spline = std::get_if<QuinticSpline>(&track.rail().shape());
  ASSERT_NE(spline, nullptr);
  ASSERT_GE(spline->breaks().size(), 4u);
  const auto radius_mm = [&](double q) {
    const double d1 = track.rail().derivative(q, 1), d2 = track.rail().derivative(q, 2);
    return 1e3 * std::pow(1 + d1 * d1, 1.5) / std::abs(d2);  // [mm]: 1/κ
  };
  for (const double b : spline->breaks()) {
    const double q = b + track.rail().lateral_shift();
    const double left = radius_mm(q - 2e-6), right = radius_mm(q + 2e-6);
    const auto is_arc = [](double r) {
      for (const double expected : {300.0, 80.0, 13.0})
        if (std::abs(r - expected) < 1e-4 * expected) return true;
      return r > 1e5;  // the flank
    };
    EXPECT_TRUE(is_arc(left)) << b << ": " << left;
    EXPECT_TRUE(is_arc(right)) << b << ": " << right;
    EXPECT_GT(std::abs(left - right), 1.0) << b;
  }
}

}  // namespace

}  // namespace test_track
