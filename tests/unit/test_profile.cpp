// Tests of wheelset/profile.hpp: spline accuracy against analytic curves (closed-form derivatives),
// the smoothing filter's transfer function, analytic profile types, Jet evaluation.
#include "wheelset/profile/curve.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_profile {

namespace {

using wheelset::CircularArc;
using wheelset::ProfileCurve;
using wheelset::QuinticSpline;
using wheelset::TaylorPolynomial;

// Samples f on [a, b] at spacing h (last point at b).
template <typename F>
void sample(F&& f, double a, double b, double h, std::vector<double>& x, std::vector<double>& y) {
  x.clear();
  y.clear();
  const int n = static_cast<int>(std::round((b - a) / h));
  for (int i = 0; i <= n; ++i) {
    x.push_back(a + (b - a) * i / n);
    y.push_back(f(x.back()));
  }
}

// Worst errors of derivative orders 0, 2, 4 over the interior (`margin` from the ends), checked
// between and at knots. Relative errors for 2 and 4 are relative to max |f^(k)| on the interval.
struct Errors {
  double value = 0, second = 0, fourth = 0;
};
template <typename Exact>
Errors spline_errors(const QuinticSpline& s, const Exact& exact, double a, double b,
                     double margin) {
  Errors e;
  double scale2 = 0, scale4 = 0;
  const int probes = 20000;
  for (int i = 0; i <= probes; ++i) {
    const double x = a + margin + (b - a - 2 * margin) * i / probes;
    scale2 = std::max(scale2, std::abs(exact.derivative(x, 2)));
    scale4 = std::max(scale4, std::abs(exact.derivative(x, 4)));
  }
  for (int i = 0; i <= probes; ++i) {
    const double x = a + margin + (b - a - 2 * margin) * (i + 0.37) / (probes + 1);
    e.value = std::max(e.value, std::abs(s.value(x) - exact.derivative(x, 0)));
    // Pointwise relative error (floored at 1 % of the interval's largest value, for zero
    // crossings).
    const double d2 = exact.derivative(x, 2), d4 = exact.derivative(x, 4);
    e.second = std::max(e.second,
                        std::abs(s.derivative(x, 2) - d2) / std::max(std::abs(d2), 0.01 * scale2));
    e.fourth = std::max(e.fourth,
                        std::abs(s.derivative(x, 4) - d4) / std::max(std::abs(d4), 0.01 * scale4));
  }
  return e;
}

class ArcAccuracy : public ::testing::TestWithParam<double> {};

// Issue requirement: arcs of radius 13, 80, 300 mm sampled at 0.1 mm: value error < 1e-9 mm,
// 2nd derivative relative error < 1e-6, 4th derivative relative error < 1e-3 away from the ends.
TEST_P(ArcAccuracy, MeetsInterpolationTolerances) {
  const double radius = GetParam();
  const CircularArc arc{0.0, -radius, -radius};  // crown: centre below, apex at the origin
  // Slopes up to 0.75 on the small arcs; ±30 mm on R300 (the UIC60 crown spans ±10.5 mm).
  const double half_width = std::min(0.6 * radius, 0.030);
  std::vector<double> x, y;
  sample([&](double t) { return arc.derivative(t, 0); }, -half_width, half_width, 1e-4, x, y);
  const QuinticSpline spline(x, y);
  const Errors e = spline_errors(spline, arc, -half_width, half_width, 2e-3);
  EXPECT_LT(e.value, 1e-12) << "value error [m] for R = " << radius;  // 1e-9 mm
  EXPECT_LT(e.second, 1e-6) << "relative y'' error for R = " << radius;
  EXPECT_LT(e.fourth, 1e-3) << "relative y'''' error for R = " << radius;
  // Exactly interpolating at the knots.
  for (std::size_t i = 0; i < x.size(); i += 37) EXPECT_NEAR(spline.value(x[i]), y[i], 1e-15);
}

INSTANTIATE_TEST_SUITE_P(Radii, ArcAccuracy, ::testing::Values(0.013, 0.080, 0.300));

TEST(QuinticSpline, ReproducesQuinticPolynomialExactly) {
  // A degree-5 polynomial is in the spline space and satisfies the not-a-knot conditions.
  const auto f = [](double t) {
    return 1e-3 + 0.03 * t - 2.0 * t * t + 40 * t * t * t + 900 * std::pow(t, 4) -
           5e3 * std::pow(t, 5);
  };
  std::vector<double> x, y;
  sample(f, -0.03, 0.04, 1.3e-3, x, y);
  const QuinticSpline s(x, y);
  for (double t = -0.029; t < 0.039; t += 1.1e-3) {
    EXPECT_NEAR(s.value(t), f(t), 1e-15);
    const double f4 = 900 * 24 - 5e3 * 120 * t;
    EXPECT_NEAR(s.derivative(t, 4), f4, 1e-6 * std::abs(f4) + 1e-6);
    EXPECT_NEAR(s.derivative(t, 5), -5e3 * 120, 1e-7 * 5e3 * 120);
  }
}

TEST(QuinticSpline, IsC4AtInteriorKnots) {
  const CircularArc arc{0.0, -0.08, -0.08};
  std::vector<double> x, y;
  // Non-uniform spacing on purpose.
  for (double t = -0.03; t <= 0.03; t += 1e-4 * (1.0 + 0.5 * std::sin(t * 400))) {
    x.push_back(t);
    y.push_back(arc.derivative(t, 0));
  }
  const QuinticSpline s(x, y);
  for (std::size_t k = 1; k + 1 < x.size(); k += 11) {
    // Both adjacent segment polynomials evaluated exactly at the knot.
    for (int order = 0; order <= 4; ++order) {
      const double left = wheelset::detail::polynomial_derivative(s.segment_coefficients(k - 1),
                                                                  x[k] - x[k - 1], order);
      const double right =
          wheelset::detail::polynomial_derivative(s.segment_coefficients(k), 0.0, order);
      const double scale = std::abs(arc.derivative(x[k], order)) + 1.0;
      // Continuity up to rounding: the k-th derivative carries cancellation of order eps / h^k.
      const double tolerance[5] = {1e-15, 1e-13, 1e-10, 1e-7, 1e-4};
      EXPECT_NEAR(left, right, tolerance[order] * scale) << "order " << order << " at knot " << k;
    }
  }
}

TEST(QuinticSpline, PolynomialProfileAccuracy) {
  const TaylorPolynomial p{{0.0, 0.05, -3.5, -20.0, 400.0}};
  std::vector<double> x, y;
  sample([&](double t) { return p.derivative(t, 0); }, -0.03, 0.03, 1e-4, x, y);
  const QuinticSpline s(x, y);
  const Errors e = spline_errors(s, p, -0.03, 0.03, 2e-3);
  EXPECT_LT(e.value, 1e-12);
  EXPECT_LT(e.second, 1e-6);
  EXPECT_LT(e.fourth, 1e-3);
}

TEST(QuinticSpline, SegmentLookupAgreesWithABinarySearch) {
  // The bucket table of segment() against std::upper_bound over all knots, on strongly
  // non-uniform knots (clustered as on a steep flange, then sparse), at every knot, between
  // knots, next to them by one ulp, outside the range and at NaN.
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) x.push_back(1e-3 * i * i * i / 1600.0);
  for (int i = 1; i < 30; ++i) x.push_back(x.back() + 2e-3 * i);
  for (const double v : x) y.push_back(std::sin(40 * v));
  const QuinticSpline spline(x, y);
  const auto reference = [&](double at) {
    const auto it = std::upper_bound(x.begin(), x.end(), at);
    const std::ptrdiff_t i = std::distance(x.begin(), it) - 1;
    return static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(x.size()) - 2));
  };
  std::vector<double> probes = {-1.0, x.front() - 1e-9, x.back(), x.back() + 1.0,
                                std::numeric_limits<double>::quiet_NaN()};
  for (std::size_t i = 0; i < x.size(); ++i) {
    probes.push_back(x[i]);
    probes.push_back(std::nextafter(x[i], -1.0));
    probes.push_back(std::nextafter(x[i], 2.0));
    if (i + 1 < x.size()) probes.push_back(0.5 * (x[i] + x[i + 1]));
  }
  for (int k = 0; k <= 1000; ++k) probes.push_back(x.front() + (x.back() - x.front()) * k / 1000.0);
  for (const double at : probes) EXPECT_EQ(spline.segment(at), reference(at)) << at;
}

TEST(QuinticSpline, RejectsTooFewOrUnsortedPoints) {
  EXPECT_THROW(QuinticSpline({0, 1, 2}, {0, 1, 2}), wheelset::InputError);
  EXPECT_THROW(QuinticSpline({0, 1, 2, 2, 3, 4, 5}, {0, 1, 2, 3, 4, 5, 6}), wheelset::InputError);
}

// The smoothing parameter is a filter wavelength: a sinusoid of that wavelength keeps half of its
// amplitude, a ten times longer one passes, a three times shorter one is removed. The reference
// is the Whittaker smoother's analytic transfer function 1/(1 + (2 sin(πh/L)/(2 sin(πh/Lc)))^6).
TEST(QuinticSpline, SmoothingFilterWavelength) {
  const double cutoff = 2e-3, h = 1e-4;
  for (const double wavelength : {cutoff, 10 * cutoff, cutoff / 3}) {
    std::vector<double> x, y;
    sample([&](double t) { return 1e-4 * std::sin(2 * std::numbers::pi * t / wavelength); }, 0.0,
           0.2, h, x, y);
    const QuinticSpline s = QuinticSpline::smoothed(x, y, cutoff);
    // Amplitude in the middle (away from boundary effects), by projection on the sinusoid.
    double num = 0, den = 0;
    for (std::size_t i = x.size() / 4; i < 3 * x.size() / 4; ++i) {
      const double basis = std::sin(2 * std::numbers::pi * x[i] / wavelength);
      num += s.value(x[i]) * basis;
      den += 1e-4 * basis * basis;
    }
    const double gain = num / den;
    const double ratio =
        std::sin(std::numbers::pi * h / wavelength) / std::sin(std::numbers::pi * h / cutoff);
    EXPECT_NEAR(gain, 1.0 / (1.0 + std::pow(ratio, 6)), 2e-3) << "wavelength " << wavelength;
  }
}

TEST(AnalyticProfiles, ArcDerivativesMatchFiniteDifferences) {
  const CircularArc arc = CircularArc::through_origin(0.05, -0.3);
  EXPECT_NEAR(arc.derivative(0.0, 0), 0.0, 1e-15);
  EXPECT_NEAR(arc.derivative(0.0, 1), 0.05, 1e-14);
  // Curvature of the graph z''/(1+z'^2)^(3/2) equals 1/radius.
  EXPECT_NEAR(arc.derivative(0.0, 2) / std::pow(1 + 0.05 * 0.05, 1.5), -1 / 0.3, 1e-12);
  for (int order = 0; order < 4; ++order) {
    for (double t : {-0.02, 0.0, 0.013}) {
      const double e = 1e-5;
      const double fd = (arc.derivative(t + e, order) - arc.derivative(t - e, order)) / (2 * e);
      EXPECT_NEAR(fd, arc.derivative(t, order + 1), 1e-6 * (std::abs(fd) + 1)) << order;
    }
  }
}

TEST(AnalyticProfiles, TaylorPolynomialDerivatives) {
  const TaylorPolynomial p{{0.0, 0.05, -1.5, 4.0, 30.0}};
  const double x = 0.01;
  EXPECT_DOUBLE_EQ(p.derivative(x, 0),
                   0.05 * x - 1.5 * x * x / 2 + 4 * x * x * x / 6 + 30 * std::pow(x, 4) / 24);
  EXPECT_DOUBLE_EQ(p.derivative(x, 1), 0.05 - 1.5 * x + 4 * x * x / 2 + 30 * x * x * x / 6);
  EXPECT_DOUBLE_EQ(p.derivative(x, 2), -1.5 + 4 * x + 30 * x * x / 2);
  EXPECT_DOUBLE_EQ(p.derivative(x, 3), 4 + 30 * x);
  EXPECT_DOUBLE_EQ(p.derivative(x, 4), 30.0);
}

// Jets flow through every curve: the dual part equals the next derivative.
TEST(ProfileCurve, JetEvaluationGivesDerivatives) {
  using Jet = ceres::Jet<double, 1>;
  std::vector<double> x, y;
  const CircularArc arc{0.0, -0.08, -0.08};
  sample([&](double t) { return arc.derivative(t, 0); }, -0.02, 0.02, 1e-4, x, y);
  const std::vector<ProfileCurve> curves = {
      ProfileCurve(QuinticSpline(x, y), -0.02, 0.02, "spline"),
      ProfileCurve(arc, -0.02, 0.02, "arc"),
      ProfileCurve(TaylorPolynomial{{0, 0.05, -3, 10, 200}}, -1, 1, "taylor"),
      ProfileCurve(wheelset::Line{0.001, -0.04}, -1, 1, "cone")};
  for (const auto& c : curves) {
    for (int order = 0; order < 4; ++order) {
      const Jet j = c.derivative(Jet(0.0071, 0), order);
      EXPECT_DOUBLE_EQ(j.a, c.derivative(0.0071, order)) << c.name();
      EXPECT_NEAR(j.v[0], c.derivative(0.0071, order + 1), 1e-9 * (1 + std::abs(j.v[0])))
          << c.name();
    }
  }
}

TEST(LocalProfile, WheelAndRailLocalForms) {
  // Wheel F(s) = −h s (a cone): c_w(χ) = F(s_c) − F(s_c + χ) = h χ.
  const ProfileCurve cone(wheelset::Line{0.0, -0.05}, -0.07, 0.06, "cone");
  const wheelset::LocalProfile cw(cone, 0.004, -1.0);
  EXPECT_NEAR(cw.value(0.0), 0.0, 1e-18);
  EXPECT_NEAR(cw.value(0.002), 0.05 * 0.002, 1e-17);
  EXPECT_NEAR(cw.derivative(0.0, 1), 0.05, 1e-17);
  EXPECT_NEAR(cw.lower(), -0.074, 1e-15);
  EXPECT_NEAR(cw.upper(), 0.056, 1e-15);
}

}  // namespace

// --- breaks -----------------------------------------------------------------------------------

namespace {
// A line of slope 0.05 for x < 0 and the parabola 0.05 x + x² / (2 R) for x ≥ 0: C1 at 0, the
// curvature jumps from 0 to 1/R (as where a tangent line meets an arc).
constexpr double kJumpRadius = 0.08;
double line_then_parabola(double x) {
  return 0.05 * x + (x > 0 ? x * x / (2 * kJumpRadius) : 0.0);
}
}  // namespace

TEST(QuinticSpline, BreakFollowsAJumpOfCurvature) {
  std::vector<double> x, y;
  sample(line_then_parabola, -0.01, 0.01, 1e-4, x, y);  // 0 is the 101st point
  const QuinticSpline split(x, y, {0.0}), single(x, y);
  ASSERT_EQ(split.breaks().size(), 1u);
  EXPECT_EQ(split.breaks()[0], 0.0);
  double split_error = 0.0, single_error = 0.0;
  for (double at = -0.0099; at < 0.0099; at += 1e-6) {
    const double exact = at >= 0 ? 1.0 / kJumpRadius : 0.0;
    split_error = std::max(split_error, std::abs(split.derivative(at, 2) - exact));
    single_error = std::max(single_error, std::abs(single.derivative(at, 2) - exact));
  }
  // Each piece is a polynomial of degree ≤ 2, which the not-a-knot quintic reproduces.
  EXPECT_LT(split_error, 1e-6 / kJumpRadius);
  EXPECT_GT(single_error, 0.05 / kJumpRadius);  // the single C4 spline rings
  // C0 at the break exactly, C1 to interpolation accuracy; the right piece at the break itself.
  const double left = std::nextafter(0.0, -1.0);
  EXPECT_NEAR(split.value(left), split.value(0.0), 1e-18);
  EXPECT_NEAR(split.derivative(left, 1), 0.05, 1e-12);
  EXPECT_NEAR(split.derivative(0.0, 1), 0.05, 1e-12);
  EXPECT_NEAR(split.derivative(left, 2), 0.0, 1e-9);
  EXPECT_NEAR(split.derivative(0.0, 2), 1.0 / kJumpRadius, 1e-9);
}

TEST(QuinticSpline, BreaksThatLeaveFewerThanSixPointsAreNotUsed) {
  std::vector<double> x, y;
  sample([](double v) { return std::sin(40 * v); }, 0.0, 0.019, 1e-3, x, y);  // 20 points
  const auto split = QuinticSpline::with_break_indices(x, y, {17, 3, 10, 10});
  ASSERT_EQ(split.break_indices().size(), 1u);  // 3 and 17 would leave 4 and 3 points
  EXPECT_EQ(split.break_indices()[0], 10u);
  EXPECT_EQ(split.breaks()[0], x[10]);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(split.value(x[i]), y[i], 1e-15) << i;
}

TEST(QuinticSpline, BreakMustBeOneOfThePoints) {
  std::vector<double> x, y;
  sample([](double v) { return v * v; }, 0.0, 0.019, 1e-3, x, y);
  EXPECT_THROW(QuinticSpline(x, y, {0.0105}), wheelset::InputError);
  EXPECT_NO_THROW(QuinticSpline(x, y, {x[9]}));
}

}  // namespace test_profile
