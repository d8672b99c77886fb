// Tests of wheelset/linear_kinematics.hpp against the reference values of the model notes
// (../shared/docs/model.md: symbolic implicit differentiation and high-precision numerics) and
// Klingel's closed form.
#include "wheelset/motion/linear.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_linear_kinematics {

namespace {

TEST(LinearKinematics, ConeOnCrownReferenceValue) {
  // Cone h = 0.05 on a rail of crown radius 0.3 m, r = 0.46, d = 0.75: c2w = 0 and
  // c2r = −(1+h²)^{3/2}/0.3 (the graph curvature of the crown at slope h).
  const double h = 0.05, c2r = -std::pow(1 + h * h, 1.5) / 0.3;
  const auto k = wheelset::linear_kinematics(0.46, 0.75, h, 0.0, c2r);
  EXPECT_NEAR(k.frequency_ratio, 0.176859, 5e-7);          // model notes
  EXPECT_NEAR(k.klingel_frequency_ratio, 0.175119, 5e-7);  // Klingel: √(h r/d)
  // Eq. (8) as printed is "2 % low" according to the notes.
  EXPECT_NEAR(k.frequency_ratio_printed / k.frequency_ratio, 0.98, 0.005);
  EXPECT_TRUE(k.oscillatory);
}

TEST(LinearKinematics, KlingelLimitAndWavelength) {
  const double r = 0.46, d = 0.75, h = 0.05;
  const auto k = wheelset::linear_kinematics(r, d, h, 0.0, -1e12);  // knife-edge rail
  EXPECT_NEAR(k.frequency_ratio, std::sqrt(h * r / d), 1e-9);
  EXPECT_NEAR(k.klingel_wavelength, 2 * std::numbers::pi * std::sqrt(r * d / h), 1e-12);
  EXPECT_NEAR(k.wavelength, k.klingel_wavelength, 1e-7);
}

TEST(LinearKinematics, ConformalContactIsFaster) {
  // A hollow (worn) wheel, c2r < c2w < 0, raises the frequency above the cone's value (worn
  // wheels run with higher equivalent conicity).
  const double h = 0.05, c2r = -3.5;
  const auto cone = wheelset::linear_kinematics(0.46, 0.75, h, 0.0, c2r);
  const auto hollow = wheelset::linear_kinematics(0.46, 0.75, h, -1.5, c2r);
  EXPECT_GT(hollow.frequency_ratio, cone.frequency_ratio);
  // The factor c2r/(c2r − c2w) = 3.5/2 enters α² directly.
  EXPECT_NEAR(std::pow(hollow.frequency_ratio / cone.frequency_ratio, 2), 3.5 / 2.0, 1e-12);
}

TEST(LinearKinematics, PenetratingCurvatureOrderIsNotOscillatory) {
  // c2w < c2r would put the wheel inside the rail next to the contact (no valid contact): α² < 0.
  const auto k = wheelset::linear_kinematics(0.46, 0.75, 0.05, -5.0, -3.0);
  EXPECT_FALSE(k.oscillatory);
  EXPECT_TRUE(std::isnan(k.frequency_ratio));
}

}  // namespace

}  // namespace test_linear_kinematics
