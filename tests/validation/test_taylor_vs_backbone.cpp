// κ of the Taylor expansion (automatic differentiation, taylor.hpp) against the slope of the
// CVODE backbone (integrator.hpp, an independent method: the full nonlinear orbits):
// Ω(A)/ω = α (1 + κ A² + c A⁴) fitted through three small yaw amplitudes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "wheelset/motion/integrator.hpp"
#include "wheelset/motion/taylor.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_taylor_vs_backbone {

namespace {

using namespace wheelset;

struct PairCase {
  const char* name;
  ContactGeometry geometry;
  double amplitude;  // smallest yaw amplitude [rad]
};

std::vector<PairCase> cases() {
  return {
      {"cone on crown",
       ContactGeometry::local(
           0.46, 0.75, ProfileCurve(Line{0.0, 0.05}, -0.05, 0.05, "cone"),
           ProfileCurve(CircularArc::through_origin(0.05, -0.3), -0.03, 0.03, "crown")),
       2e-3},
      {"paper polynomials",
       ContactGeometry::local(
           0.46, 0.75, ProfileCurve(TaylorPolynomial{{0, 0.05, -1.5, 4, 30}}, -0.05, 0.05, "wheel"),
           ProfileCurve(TaylorPolynomial{{0, 0.05, -3.5, -20, 400}}, -0.03, 0.03, "rail")),
       5e-4}};
}

TEST(TaylorVsBackbone, KappaIsTheSlopeOfTheNonlinearBackbone) {
  for (const auto& c : cases()) {
    const TaylorCoefficients t = taylor_coefficients(c.geometry, 3);
    KinematicIntegrator integrator(c.geometry);
    Eigen::Matrix3d m;
    Eigen::Vector3d omega;
    for (int k = 0; k < 3; ++k) {
      const double a = c.amplitude * (k + 1);
      const Orbit o = integrator.orbit(a, AmplitudeKind::kYaw);
      ASSERT_TRUE(o.ok) << c.name << ": " << o.message;
      m(k, 0) = 1.0;
      m(k, 1) = o.yaw_amplitude * o.yaw_amplitude;
      m(k, 2) = std::pow(o.yaw_amplitude, 4);
      omega[k] = o.frequency_ratio;
    }
    const Eigen::Vector3d p = m.lu().solve(omega);  // α, α κ, α c
    const double alpha = p[0], kappa = p[1] / p[0];
    std::printf("%s: alpha %.10f (AD %.10f), kappa %.6g (AD %.6g), relative %.2g\n", c.name, alpha,
                t.frequency_ratio(), kappa, t.kappa(), kappa / t.kappa() - 1);
    EXPECT_NEAR(alpha, t.frequency_ratio(), 1e-8 * alpha) << c.name;
    EXPECT_NEAR(kappa, t.kappa(), 1e-3 * std::abs(t.kappa())) << c.name;
  }
}

}  // namespace

}  // namespace test_taylor_vs_backbone
