// Tests of wheelset/kinematics.hpp (eq. 5). References: the forward speed r ω at the origin;
// the Klingel closed form ψ̇ = −ω tan ϑ cos ψ for a cone on knife-edge rails (model notes);
// ẏ, ż against finite differences of the holonomic solution y(ψ, ϑ), z(ψ, ϑ) (pose solver);
// the linear coefficients a01 = −E_r/(E_r − E_w) and b10 = h r/d of the model notes.
#include "wheelset/motion/rates.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../support/geometries.hpp"
#include "wheelset/contact/refine.hpp"
#include "wheelset/io/csv.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_kinematics {

namespace {

using namespace wheelset;

using test_support::knife_edge;
using test_support::paper_polynomials;

TEST(Kinematics, SteadyRollingAtTheOrigin) {
  const auto g = paper_polynomials();
  const ContactSolver solver(g);
  const auto r = rolling_rates(g, solver.solve(0.0, 0.0));
  EXPECT_NEAR(r.forward, 0.46, 1e-15);  // c00 = r
  EXPECT_NEAR(r.yaw, 0.0, 1e-15);
  EXPECT_NEAR(r.roll, 0.0, 1e-15);
  EXPECT_NEAR(r.lateral, 0.0, 1e-15);
  EXPECT_NEAR(r.vertical, 0.0, 1e-15);
}

TEST(Kinematics, KlingelClosedFormOnKnifeEdge) {
  // ψ̇ = −ω tan ϑ cos ψ exactly for a cone on knife-edge rails (the knife edge is a 1 µm crown,
  // so agreement is to O(1e-6) relative).
  const auto g = knife_edge();
  const ContactSolver solver(g);
  for (const double psi : {0.0, 0.002, -0.004}) {
    for (const double theta : {2e-5, -6e-5, 1e-4}) {
      const ContactState s = solver.solve(psi, theta);
      ASSERT_TRUE(s.ok());
      const auto r = rolling_rates(g, s);
      EXPECT_NEAR(r.yaw, -std::tan(theta) * std::cos(psi), 2e-6 * std::abs(theta))
          << psi << " " << theta;
      EXPECT_LT(rolling_rates_residual(g, s, r), 1e-14);
    }
  }
}

TEST(Kinematics, LateralAndVerticalRatesMatchHolonomicSolution) {
  for (const auto& g : {paper_polynomials(), knife_edge()}) {
    const ContactSolver solver(g);
    const double psi = 0.002, theta = 3e-5, e = 1e-7;
    const ContactState s = solver.solve(psi, theta);
    ASSERT_TRUE(s.ok());
    const auto r = rolling_rates(g, s);
    const auto sp = solver.solve(psi + e, theta, s), sm = solver.solve(psi - e, theta, s);
    const auto tp = solver.solve(psi, theta + e, s), tm = solver.solve(psi, theta - e, s);
    const double dy_dpsi = (sp.lateral() - sm.lateral()) / (2 * e);
    const double dy_dtheta = (tp.lateral() - tm.lateral()) / (2 * e);
    const double dz_dpsi = (sp.vertical() - sm.vertical()) / (2 * e);
    const double dz_dtheta = (tp.vertical() - tm.vertical()) / (2 * e);
    EXPECT_NEAR(r.lateral, dy_dpsi * r.yaw + dy_dtheta * r.roll, 1e-8);
    EXPECT_NEAR(r.vertical, dz_dpsi * r.yaw + dz_dtheta * r.roll, 1e-8);
  }
}

TEST(Kinematics, LinearCoefficientsOfTheModelNotes) {
  // a01 = ∂ψ̇/∂ϑ = −E_r/(E_r − E_w), b10 = ∂ϑ̇/∂ψ = h r/d at the origin, with
  // E_r = d c2r − h(1+h²), E_w = d c2w − h(1+h²).
  const auto g = paper_polynomials();
  const ContactSolver solver(g);
  const double h = 0.05, r0 = 0.46, d = 0.75, c2w = -1.5, c2r = -3.5, e = 1e-7;
  const double Er = d * c2r - h * (1 + h * h), Ew = d * c2w - h * (1 + h * h);
  const auto tp = rolling_rates(g, solver.solve(0.0, e)),
             tm = rolling_rates(g, solver.solve(0.0, -e));
  const auto pp = rolling_rates(g, solver.solve(e, 0.0)),
             pm = rolling_rates(g, solver.solve(-e, 0.0));
  EXPECT_NEAR((tp.yaw - tm.yaw) / (2 * e), -Er / (Er - Ew), 1e-6);
  EXPECT_NEAR((pp.roll - pm.roll) / (2 * e), h * r0 / d, 1e-6);
  // Symmetry: ψ̇ does not depend on ψ to first order, nor ϑ̇ on ϑ.
  EXPECT_NEAR((pp.yaw - pm.yaw) / (2 * e), 0.0, 1e-8);
  EXPECT_NEAR((tp.roll - tm.roll) / (2 * e), 0.0, 1e-8);
}

TEST(Kinematics, JetsFlowThrough) {
  using Jet = ceres::Jet<double, 2>;
  const auto g = paper_polynomials();
  const ContactSolver solver(g);
  const ContactState s = solver.solve(0.001, 2e-5);
  const Vector10<Jet> X = refine_contact(solver, Jet(0.001, 0), Jet(2e-5, 1), s, 2);
  const Rates<Jet> r = rolling_rates(g, Jet(0.001, 0), Jet(2e-5, 1), X);
  const double e = 1e-7;
  const auto up = rolling_rates(g, solver.solve(0.001, 2e-5 + e, s));
  const auto um = rolling_rates(g, solver.solve(0.001, 2e-5 - e, s));
  EXPECT_NEAR(r.yaw.a, rolling_rates(g, s).yaw, 1e-15);
  EXPECT_NEAR(r.yaw.v[1], (up.yaw - um.yaw) / (2 * e), 1e-6);
}

}  // namespace

}  // namespace test_kinematics
