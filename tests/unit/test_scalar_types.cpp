// Every scalar type the docs promise (scalar.hpp) is instantiated here: double,
// ceres::Jet<double, N> and BivariateSeries<N> through the profile curves, the contact equations,
// the derivative refinement and the rates of eq. (5). Each instantiation is also checked against
// an independent method: a Jet's derivative part against central finite differences of the
// double version; the series' value part against the double version.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "wheelset/contact/equations.hpp"
#include "wheelset/contact/refine.hpp"
#include "wheelset/contact/solver.hpp"
#include "wheelset/motion/rates.hpp"
#include "wheelset/motion/series.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/profile/spline.hpp"

// Explicit instantiations: a template that does not compile for a promised scalar type fails
// the build here.
using Jet2 = ceres::Jet<double, 2>;
using Jet10 = ceres::Jet<double, 10>;
using Series3 = wheelset::BivariateSeries<3>;
#define WHEELSET_INSTANTIATE(T)                                                                \
  template T wheelset::ProfileCurve::derivative<T>(const T&, int) const;                       \
  template T wheelset::LocalProfile::derivative<T>(const T&, int) const;                       \
  template T wheelset::QuinticSpline::derivative<T>(const T&, int) const;                      \
  template T wheelset::CircularArc::derivative<T>(const T&, int) const;                        \
  template T wheelset::Line::derivative<T>(const T&, int) const;                               \
  template T wheelset::TaylorPolynomial::derivative<T>(const T&, int) const;                   \
  template wheelset::Vector10<T> wheelset::contact_residual<T>(                                \
      const wheelset::ContactGeometry&, const T&, const T&, const wheelset::Vector10<T>&);     \
  template wheelset::Vector10<T> wheelset::refine_contact<T>(                                  \
      const wheelset::ContactSolver&, const T&, const T&, const wheelset::ContactState&, int); \
  template wheelset::Rates<T> wheelset::rolling_rates<T>(                                      \
      const wheelset::ContactGeometry&, const T&, const T&, const wheelset::Vector10<T>&);
WHEELSET_INSTANTIATE(double)
WHEELSET_INSTANTIATE(Jet2)
WHEELSET_INSTANTIATE(Jet10)
WHEELSET_INSTANTIATE(Series3)
#undef WHEELSET_INSTANTIATE

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_scalar_types {

using namespace wheelset;

// The paper's polynomial pair P1 (model notes), both sides alike.
ContactGeometry paper_pair() {
  return ContactGeometry::local(
      0.46, 0.75, ProfileCurve(TaylorPolynomial{{0.0, 0.05, -1.5, 4.0, 30.0}}, -0.05, 0.05, "w"),
      ProfileCurve(TaylorPolynomial{{0.0, 0.05, -3.5, -20.0, 400.0}}, -0.03, 0.03, "r"));
}

TEST(ScalarTypes, JetDerivativesOfTheRatesMatchFiniteDifferences) {
  const ContactGeometry g = paper_pair();
  const ContactSolver solver(g);
  const double yaw = 1e-3, roll = 2e-5;
  const ContactState s = solver.solve(yaw, roll);
  ASSERT_TRUE(s.ok());
  const Vector10<Jet2> X = refine_contact<Jet2>(solver, Jet2(yaw, 0), Jet2(roll, 1), s, 3);
  const Rates<Jet2> r = rolling_rates<Jet2>(g, Jet2(yaw, 0), Jet2(roll, 1), X);
  const double e = 1e-7;
  const auto rate = [&](double p, double t) { return rolling_rates(g, solver.solve(p, t, s)).yaw; };
  EXPECT_NEAR(r.yaw.v[0], (rate(yaw + e, roll) - rate(yaw - e, roll)) / (2 * e), 1e-6);
  EXPECT_NEAR(r.yaw.v[1], (rate(yaw, roll + e) - rate(yaw, roll - e)) / (2 * e), 1e-6);
  EXPECT_NEAR(r.yaw.a, rolling_rates(g, s).yaw, 1e-15);
}

TEST(ScalarTypes, JetResidualDerivativeMatchesTheHandJacobian) {
  // contact_residual<Jet10> is the independent check of ContactSolver::evaluate's Jacobian.
  const ContactGeometry g = paper_pair();
  const ContactSolver solver(g);
  const ContactState s = solver.solve(2e-3, -1e-4);
  ASSERT_TRUE(s.ok());
  Vector10<double> F, Fad;
  Eigen::Matrix<double, 10, 10> J, Jad;
  solver.evaluate(s, false, F, J);
  solver.evaluate_ad(s, false, Fad, Jad);
  EXPECT_LT((J - Jad).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((F - Fad).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ScalarTypes, SeriesValuePartEqualsTheDoubleComputation) {
  const ContactGeometry g = paper_pair();
  const ContactSolver solver(g);
  const ContactState origin = solver.solve(0.0, 0.0);
  ASSERT_TRUE(origin.ok());
  const Series3 psi = Series3::variable(0), theta = Series3::variable(1);
  const Vector10<Series3> X = refine_contact<Series3>(solver, psi, theta, origin, 4);
  const Rates<Series3> r = rolling_rates<Series3>(g, psi, theta, X);
  const Rates<double> d = rolling_rates(g, origin);
  EXPECT_NEAR(r.forward.value(), d.forward, 1e-15);
  EXPECT_NEAR(r.yaw.value(), d.yaw, 1e-15);
  // And the first-order coefficient b10 = h r / d of the model notes.
  EXPECT_NEAR(r.roll.coefficient(1, 0), 0.05 * 0.46 / 0.75, 1e-12);
}

TEST(ScalarTypes, SplineJetDerivativeMatchesItsOwnSlope) {
  std::vector<double> x, y;
  for (int i = 0; i <= 60; ++i) {
    x.push_back(-0.03 + 1e-3 * i);
    y.push_back(0.3 - std::sqrt(0.09 - x.back() * x.back()));  // an R300 arc
  }
  const QuinticSpline spline(x, y);
  const Jet2 at(0.0123, 0);
  const Jet2 v = spline.derivative(at, 0);
  EXPECT_NEAR(v.v[0], spline.derivative(0.0123, 1), 1e-13);
  // The arc's own slope, a closed form: x / sqrt(R² − x²).
  EXPECT_NEAR(v.v[0], 0.0123 / std::sqrt(0.09 - 0.0123 * 0.0123), 1e-8);
}

}  // namespace test_scalar_types
