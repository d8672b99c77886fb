// Tests of wheelset/conicity.hpp on Δr functions with known answers: a cone, Δr = 2 h y, has
// tan γe = h by every method at every amplitude; S(y) is exact for piecewise-linear Δr; an
// offset Δr (different wheel diameters) oscillates about its equilibrium with the same conicity.
#include "wheelset/en15302/conicity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_conicity {

namespace {

using namespace wheelset;

DeltaRFunction cone(double h, double offset = 0.0) {
  std::vector<double> y, dr;
  for (int i = -100; i <= 100; ++i) {
    y.push_back(i * 1e-4);
    dr.push_back(2 * h * y.back() + offset);
  }
  return DeltaRFunction(y, dr, "cone");
}

TEST(Conicity, ConeGivesItsConicityByEveryMethod) {
  const auto dr = cone(0.2);
  for (const double a : {1e-3, 3e-3, 6e-3}) {
    const ConicityPoint c = equivalent_conicity(dr, a);
    EXPECT_NEAR(c.nonlinear, 0.2, 2e-6) << a;
    EXPECT_NEAR(c.regression, 0.2, 1e-9) << a;
    EXPECT_NEAR(c.harmonic, 0.2, 1e-9) << a;
    EXPECT_NEAR(c.y_plus, a, 1e-12);
    EXPECT_NEAR(c.y_minus, -a, 1e-12);
    // Klingel: L = 2π √(e r0 / h), here e r0 = 1.
    EXPECT_NEAR(c.wavelength_factor, 2 * M_PI / std::sqrt(0.2), 1e-5);
  }
}

TEST(Conicity, OffsetDeltaROscillatesAboutItsEquilibrium) {
  const auto dr = cone(0.1, 1e-3);  // Δr(0) = 1 mm: equilibrium at y0 = −5 mm
  EXPECT_NEAR(dr.equilibrium(), -5e-3, 1e-12);
  const ConicityPoint c = equivalent_conicity(dr, 2e-3);
  EXPECT_NEAR(c.nonlinear, 0.1, 2e-6);
  EXPECT_NEAR(c.y_plus, -3e-3, 1e-12);
  EXPECT_NEAR(c.y_minus, -7e-3, 1e-12);
}

TEST(Conicity, IntegralIsExactForPiecewiseLinear) {
  const DeltaRFunction dr({-1.0, 0.0, 2.0}, {-3.0, 0.0, 1.0});
  EXPECT_DOUBLE_EQ(dr.integral(0.0), -1.5);        // ∫_{−1}^{0} 3y dy (a triangle below 0)
  EXPECT_DOUBLE_EQ(dr.integral(2.0), -1.5 + 1.0);  // + ∫_0^2 y/2 dy
  EXPECT_DOUBLE_EQ(dr(1.0), 0.5);
}

TEST(Conicity, ScanLookupsEqualTheSearchedOnes) {
  // Δr and S along a scan (the interval walked on from the last one) against the searched
  // lookups, bit for bit: non-uniform knots, a scan from below the table to beyond its end that
  // repeats values and hits every knot, and a hint from a larger y (searched again).
  std::vector<double> y, d;
  for (int i = 0; i < 40; ++i) {
    y.push_back(1e-3 * (i + 0.02 * i * i));
    d.push_back(std::sin(30.0 * y.back()) - 0.3);
  }
  const DeltaRFunction dr(y, d);
  std::vector<double> scan = {-1e-3, y.front()};
  for (std::size_t i = 0; i + 1 < y.size(); ++i) {
    scan.push_back(y[i]);
    scan.push_back(y[i]);
    scan.push_back(0.3 * y[i] + 0.7 * y[i + 1]);
  }
  scan.push_back(y.back());
  scan.push_back(y.back() + 5e-3);
  std::size_t at_value = 0, at_integral = 0;
  for (const double v : scan) {
    EXPECT_EQ(dr(v, at_value), dr(v)) << v;
    EXPECT_EQ(dr.integral(v, at_integral), dr.integral(v)) << v;
  }
  std::size_t from_above = y.size() - 2;
  EXPECT_EQ(dr.integral(y[3], from_above), dr.integral(y[3]));
  EXPECT_EQ(from_above, 3u);
}

TEST(Conicity, NoRestoringDeltaRIsRefused) {
  const DeltaRFunction dr({-1e-3, 0.0, 1e-3}, {1e-3, 2e-3, 3e-3});
  EXPECT_THROW(dr.equilibrium(), InputError);
}

}  // namespace

}  // namespace test_conicity
