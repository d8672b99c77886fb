// Tests of wheelset/profile/analytic_curve.hpp and section.hpp's derivatives to the 4th order:
// against central differences of the order below (a second method), against the closed forms of a
// rotated circle and a rotated line (CircularArc and Line of curve.hpp, written independently),
// against the rotation of the sections' own points, and against ceres::Jet.
#include "wheelset/profile/analytic_curve.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "../support/profile_probes.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/profile/standard.hpp"
#include "wheelset/track/track.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_analytic_curve {

namespace {

using namespace wheelset;
using standard::Section;

constexpr double mm = 1e-3;

using test_support::central_difference;

// Each derivative of order 1 … 4 against the central difference of the order below, at points
// `step` apart in [lower, upper] that keep 2h away from the junctions in `avoid`.
void expect_consistent_derivatives(const ProfileCurve& curve, double lower, double upper,
                                   double step, const std::vector<double>& avoid) {
  const double h = 5e-6;  // [m]
  int checked = 0;
  for (double x = lower; x <= upper; x += step) {
    bool near_junction = false;
    for (const double j : avoid) near_junction = near_junction || std::abs(x - j) < 3 * h;
    if (near_junction) continue;
    for (int order = 1; order <= 4; ++order) {
      const double exact = curve.derivative(x, order);
      const double difference =
          central_difference([&](double u) { return curve.derivative(u, order - 1); }, x, h);
      // truncation h^4 f^(5) / 30 and rounding eps |f| / h
      const double scale = 1.0 + std::abs(exact) + std::abs(curve.derivative(x, order - 1)) / h;
      EXPECT_NEAR(difference, exact, 1e-7 * scale)
          << curve.name() << " x = " << x / mm << " mm, order " << order;
    }
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(Smoothstep, DerivativesThreeAndFour) {
  // b''' and b'''' against central differences of b'' and b''' (the closed forms in section.hpp)
  for (double t = 0.03; t < 0.98; t += 0.05) {
    const double h = 1e-4;
    EXPECT_NEAR(central_difference([](double u) { return Section::smoothstep(u, 2); }, t, h),
                Section::smoothstep(t, 3), 1e-7)
        << t;
    EXPECT_NEAR(central_difference([](double u) { return Section::smoothstep(u, 3); }, t, h),
                Section::smoothstep(t, 4), 1e-6)
        << t;
  }
  // they vanish at both ends and outside, as all orders 1 … 4 must for a C4 blend
  for (const double t : {0.0, 1.0, -0.5, 1.5}) {
    EXPECT_EQ(Section::smoothstep(t, 3), 0.0);
    EXPECT_EQ(Section::smoothstep(t, 4), 0.0);
  }
  EXPECT_THROW(Section::smoothstep(0.5, 5), InputError);
}

TEST(AnalyticCurve, S1002DerivativesToTheFourthAgreeWithDifferences) {
  // The whole tread and flange, the two C4 blend windows (-37 … -33, -28 … -24 mm: the Leibniz
  // rule's terms of order 3 and 4) included; the back face's arc is steep near -70 mm.
  const standard::S1002Wheel wheel;
  const ProfileCurve exact = wheel.exact_curve();
  std::vector<double> junctions = wheel.junctions();
  for (const auto& blend : wheel.blends()) {
    junctions.push_back((blend.at_mm - blend.half_width_mm) * mm);
    junctions.push_back((blend.at_mm + blend.half_width_mm) * mm);
  }
  expect_consistent_derivatives(exact, -60 * mm, 59 * mm, 0.37 * mm, junctions);
  expect_consistent_derivatives(exact, -37 * mm, -24 * mm, 0.13 * mm, junctions);
  // the exact curve is the definition: value, slope, F'' as AnalyticProfile gives them
  for (double s = -69 * mm; s < 60 * mm; s += 0.5 * mm) {
    EXPECT_EQ(exact.value(s), wheel.height(s)) << s;
    EXPECT_EQ(exact.derivative(s, 1), wheel.slope(s)) << s;
    EXPECT_NEAR(exact.derivative(s, 2), wheel.second_derivative(s),
                1e-13 * std::abs(wheel.second_derivative(s)))
        << s;
  }
}

TEST(AnalyticCurve, ARotatedCircleIsACircle) {
  // The 60E1-like crown z = -300 + √(300² − y²) mm, moved by (2, -1) mm and rotated by the cant
  // atan(1/20), is the circle of radius 300 mm about the moved and rotated centre:
  // CircularArc (curve.hpp) gives its derivatives in closed form.
  const double theta = std::atan(1.0 / 20), c = std::cos(theta), s = std::sin(theta);
  const AnalyticCurve crown(std::vector<Section>{Section::arc(-40, 40, 0, -300, 300, +1)});
  const double ty = 2 * mm, tz = -1 * mm;
  const AnalyticCurve placed = crown.placed(ty, tz, theta);
  const double yc = ty, zc = -300 * mm + tz;
  const CircularArc circle{yc * c - zc * s, yc * s + zc * c, -300 * mm};
  for (double q = -35 * mm; q <= 35 * mm; q += 0.7 * mm) {
    for (int order = 0; order <= 4; ++order) {
      const double expected = circle.derivative(q, order);
      EXPECT_NEAR(placed.derivative(q, order), expected, 1e-12 * (1 + std::abs(expected)))
          << "q = " << q / mm << " mm, order " << order;
    }
  }
  // beyond the rotated circle's vertical tangent there is no point: NaN, not a number made up
  EXPECT_TRUE(std::isnan(placed.derivative(0.31, 0)));
}

TEST(AnalyticCurve, ARotatedLineIsALine) {
  // z = 5 - 20 y mm (a 1:20 flank) rotated by θ: slope (sin θ + cos θ k)/(cos θ − sin θ k), k = -20
  const double theta = std::atan(1.0 / 40), c = std::cos(theta), s = std::sin(theta), k = -20.0;
  const AnalyticCurve flank(std::vector<Section>{Section::polynomial(-5, 5, {5.0, k})});
  const AnalyticCurve placed = flank.placed(0.0, 0.0, theta);
  const double slope = (s + c * k) / (c - s * k);
  for (double p = -4 * mm; p <= 4 * mm; p += 0.5 * mm) {
    const double z = 5 * mm + k * p, q = p * c - z * s, expected = p * s + z * c;
    EXPECT_NEAR(placed.derivative(q, 0), expected, 1e-15);
    EXPECT_NEAR(placed.derivative(q, 1), slope, 1e-12);
    for (int order = 2; order <= 4; ++order) EXPECT_NEAR(placed.derivative(q, order), 0.0, 1e-9);
  }
}

TEST(AnalyticCurve, RotatedRailThroughTheSectionsPoints) {
  // 60E1 at 1:20: each point (y, z(y)) of the sections, rotated, lies on the placed curve, whose
  // curvature there equals the sections' (curvature does not change under rotation); orders 3 and
  // 4 against differences of the orders below.
  const standard::Rail60E1 rail;
  const double theta = std::atan(1.0 / 20), c = std::cos(theta), s = std::sin(theta);
  const AnalyticCurve placed(rail.sections());
  const ProfileCurve curve(placed.placed(0, 0, theta), -30 * mm, 30 * mm, "60E1 at 1:20");
  for (double y = -25 * mm; y <= 33 * mm; y += 0.31 * mm) {
    const double z = rail.height(y), z1 = rail.slope(y), z2 = rail.second_derivative(y);
    const double q = y * c - z * s;
    EXPECT_NEAR(curve.value(q), y * s + z * c, 1e-15) << y / mm;
    const double slope = curve.derivative(q, 1);
    EXPECT_NEAR(slope, (s + c * z1) / (c - s * z1), 1e-12 * (1 + std::abs(slope))) << y / mm;
    const double kappa_rotated = curve.derivative(q, 2) / std::pow(1 + slope * slope, 1.5);
    const double kappa = z2 / std::pow(1 + z1 * z1, 1.5);
    EXPECT_NEAR(kappa_rotated, kappa, 1e-11 * std::abs(kappa) + 1e-12) << y / mm;
  }
  std::vector<double> junctions;
  for (const double j : rail.junctions()) {
    const double z = rail.height(j);
    junctions.push_back(j * c - z * s);
  }
  expect_consistent_derivatives(curve, -28 * mm, 30 * mm, 0.29 * mm, junctions);
}

TEST(AnalyticCurve, JetsCarryTheFirstDerivative) {
  using Jet = ceres::Jet<double, 1>;
  const ProfileCurve wheel = standard::S1002Wheel().exact_curve();
  const AnalyticCurve rail =
      AnalyticCurve(standard::Rail60E1().sections()).placed(1 * mm, -2 * mm, std::atan(1.0 / 40));
  for (double x = -38 * mm; x <= 30 * mm; x += 0.23 * mm) {
    for (int order = 0; order < 4; ++order) {
      const Jet w = wheel.derivative(Jet(x, 0), order), r = rail.derivative(Jet(x, 0), order);
      EXPECT_NEAR(w.a, wheel.derivative(x, order), 1e-14 * (1 + std::abs(w.a)));
      // The flange root's degree-7 polynomial cancels by 1e5 at s = -35 mm, and its 4th
      // derivative is up to 4e7 1/m^3 there: rounding 1e-9 of that, also where the blend's
      // 4th derivative is small.
      const double floor = order + 1 == 4 ? 4e7 : 1.0;
      EXPECT_NEAR(w.v[0], wheel.derivative(x, order + 1), 1e-9 * (floor + std::abs(w.v[0])))
          << x / mm << " " << order;
      EXPECT_NEAR(r.a, rail.derivative(x, order), 1e-15 * (1 + std::abs(r.a)));
      EXPECT_NEAR(r.v[0], rail.derivative(x, order + 1), 1e-10 * (1 + std::abs(r.v[0])))
          << x / mm << " " << order;
    }
  }
}

TEST(AnalyticCurve, TrackPlacesAnAnalyticRailExactly) {
  // The placed exact 60E1 at 1:40: a point of the sections, taken to the side frame by the track's
  // own transform, lies on the placed rail; gauge 1435 mm at 14 mm below the top; the placed
  // spline of the bundled-resolution samples lies within 10 nm of it (the two tops of rail, taken
  // from samples, differ by nanometres).
  TrackSetup setup;
  const standard::Rail60E1 rail;
  const Track exact(standard::S1002Wheel().exact_curve(), rail.exact_curve(), setup);
  ASSERT_TRUE(std::holds_alternative<AnalyticCurve>(exact.rail().shape()));
  const Track sampled(ProfileCurve::from_points(standard::S1002Wheel().sample(1e-4, true)),
                      ProfileCurve::from_points(rail.sample(1e-4, true)), setup);
  // the kept parts end within a sample spacing of each other
  EXPECT_NEAR(exact.rail().lower(), sampled.rail().lower(), 1e-4);
  EXPECT_NEAR(exact.rail().upper(), sampled.rail().upper(), 1e-4);
  for (double y = -20 * mm; y <= 30 * mm; y += 0.5 * mm) {
    const auto [q, z] = exact.to_track(y, rail.height(y));
    EXPECT_NEAR(exact.rail().value(q), z, 2e-15) << y / mm;
    EXPECT_NEAR(sampled.rail().value(q), z, 1e-8) << y / mm;
  }
  // the gauge point is 14 mm below the top of rail on the placed curve
  EXPECT_NEAR(exact.rail().value(0.7175), -0.014, 1e-9);
}

}  // namespace

}  // namespace test_analytic_curve
