// Tests of wheelset/contact.hpp: the ten contact equations and the Newton solver.
// References: X = 0 at ψ = ϑ = 0 (exact by symmetry); the Jacobian against central differences;
// the mirror symmetry (−ψ, −ϑ); the linear relation dy/dϑ = (d − h r)/h, which holds for any
// profile pair (linearise the contact equations at the origin); a cone on a knife-edge rail, whose
// contact equations reduce to four scalar equations solved here independently.
#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/refine.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../support/geometries.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_contact {

namespace {

using namespace wheelset;

using test_support::cone_on_crown;
using test_support::paper_polynomials;
using test_support::s1002_uic60;

TEST(Contact, OriginIsTheTrivialSolution) {
  for (const auto& g : {cone_on_crown(), paper_polynomials(), s1002_uic60()}) {
    const ContactSolver solver(g);
    ContactState guess;
    guess.X << 1e-3, -2e-4, 1e-3, -1e-3, 1e-3, 2e-3, 1e-4, 1e-4, 5e-4, -5e-4;
    const ContactState s = solver.solve(0.0, 0.0, guess);
    ASSERT_TRUE(s.ok()) << to_string(s.status);
    EXPECT_LT(s.X.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT(s.residual, 1e-12);
  }
}

TEST(Contact, JacobianMatchesCentralDifferences) {
  const ContactSolver solver(paper_polynomials());
  ContactState s = solver.solve(0.004, 5e-5);  // yaw 4 mrad, roll 50 µrad (y of about 1 mm)
  ASSERT_TRUE(s.ok()) << to_string(s.status);
  s.X[kChi] += 1e-4;  // away from the solution, too
  for (const bool lateral_given : {false, true}) {
    Vector10<double> F;
    Eigen::Matrix<double, 10, 10> J;
    solver.evaluate(s, lateral_given, F, J);
    for (int j = 0; j < 10; ++j) {
      const double e = 1e-7;
      ContactState plus = s, minus = s;
      if (lateral_given && j == kLateral) {
        plus.roll += e;
        minus.roll -= e;
      } else {
        plus.X[j] += e;
        minus.X[j] -= e;
      }
      Vector10<double> Fp, Fm;
      Eigen::Matrix<double, 10, 10> unused;
      solver.evaluate(plus, lateral_given, Fp, unused);
      solver.evaluate(minus, lateral_given, Fm, unused);
      const Vector10<double> fd = (Fp - Fm) / (2 * e);
      for (int i = 0; i < 10; ++i) EXPECT_NEAR(J(i, j), fd[i], 1e-6) << i << "," << j;
    }
    // The hand-derived Jacobian equals automatic differentiation of the residual.
    Vector10<double> Fad;
    Eigen::Matrix<double, 10, 10> Jad;
    solver.evaluate_ad(s, lateral_given, Fad, Jad);
    EXPECT_LT((F - Fad).cwiseAbs().maxCoeff(), 1e-16);
    EXPECT_LT((J - Jad).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Contact, GapCurvatureOnRequestMatchesSecondDifferences) {
  // The gap curvatures evaluate() gives on request equal gap_curvature() and a central second
  // difference of the vertical gap along the wheel profile at fixed δ (SideGap), both sides, at
  // a solved contact under yaw and roll (where the rail point below the wheel point is γ).
  const ContactSolver solver(paper_polynomials());
  const ContactState s = solver.solve(0.004, 5e-5);
  ASSERT_TRUE(s.ok()) << to_string(s.status);
  Vector10<double> F;
  Eigen::Matrix<double, 10, 10> J;
  std::array<double, 2> curvature{};
  solver.evaluate(s, false, F, J, &curvature);
  for (const Side side : kBothSides) {
    const auto k = index(side);
    EXPECT_NEAR(curvature[k], solver.gap_curvature(s, side), 1e-12 * std::abs(curvature[k]));
    const SideGap gap(solver.geometry(), s, side);
    const double h = 1e-5, chi = s.chi(side), delta = s.delta(side);
    const double fd = (gap(chi + h, delta) - 2 * gap(chi, delta) + gap(chi - h, delta)) / (h * h);
    EXPECT_NEAR(curvature[k], fd, 1e-5 * std::abs(curvature[k])) << index(side);
  }
}

TEST(Contact, CircleMinimumDoesNotDependOnTheCallBefore) {
  // SideGap::circle keeps the sines and cosines of its δ samples from the call before: the
  // results equal those of a fresh SideGap whatever came before, and the vertex of the parabola
  // through the gaps of its three samples (operator(), on the rail here).
  const ContactSolver solver(paper_polynomials());
  const ContactState s = solver.solve(0.004, 5e-5);
  ASSERT_TRUE(s.ok()) << to_string(s.status);
  for (const Side side : kBothSides) {
    const SideGap kept(solver.geometry(), s, side);
    const double chi = s.chi(side) + 3e-3;
    for (const double guess : {s.delta(side), 0.01, s.delta(side), -0.02, 0.01}) {
      const auto [value, delta] = kept.circle(chi, guess);
      const auto fresh = SideGap(solver.geometry(), s, side).circle(chi, guess);
      EXPECT_EQ(value, fresh.first) << guess;
      EXPECT_EQ(delta, fresh.second) << guess;
      const double step = 0.02, gm = kept(chi, guess - step), g0 = kept(chi, guess),
                   gp = kept(chi, guess + step);
      EXPECT_EQ(delta, guess + step * 0.5 * (gm - gp) / (gp - 2 * g0 + gm)) << guess;
      EXPECT_EQ(value, kept(chi, delta)) << guess;
    }
  }
}

TEST(Contact, MirrorSymmetry) {
  // Reflection e2 → −e2 maps (ψ, ϑ) to (−ψ, −ϑ), y to −y and exchanges the sides.
  for (const auto& g : {cone_on_crown(), paper_polynomials(), s1002_uic60()}) {
    const ContactSolver solver(g);
    const ContactState a = solver.solve(0.003, 4e-6);
    const ContactState b = solver.solve(-0.003, -4e-6);
    ASSERT_TRUE(a.ok() && b.ok()) << to_string(a.status) << ", " << to_string(b.status);
    EXPECT_NEAR(b.lateral(), -a.lateral(), 1e-13);
    EXPECT_NEAR(b.vertical(), a.vertical(), 1e-13);
    for (const Side side : kBothSides) {
      EXPECT_NEAR(b.chi(side), a.chi(opposite(side)), 1e-13);
      EXPECT_NEAR(b.delta(side), a.delta(opposite(side)), 1e-13);
      EXPECT_NEAR(b.xi(side), a.xi(opposite(side)), 1e-13);
      EXPECT_NEAR(b.gamma(side), a.gamma(opposite(side)), 1e-13);
    }
  }
}

TEST(Contact, LinearLateralRollRelationForAnyPair) {
  // dy/dϑ = (d − h r)/h at ψ = 0, for any profile pair.
  for (const auto& g : {cone_on_crown(), paper_polynomials(), s1002_uic60()}) {
    const ContactSolver solver(g);
    const double h = g.wheel[0].derivative(0.0, 1);
    // Central differences at e and e/2, Richardson-extrapolated (S1002 has a strong cubic term).
    auto slope = [&](double e) {
      const ContactState p = solver.solve(0.0, e), m = solver.solve(0.0, -e);
      EXPECT_TRUE(p.ok() && m.ok());
      return (p.lateral() - m.lateral()) / (2 * e);
    };
    const double dy_dtheta = (4 * slope(5e-7) - slope(1e-6)) / 3;
    EXPECT_NEAR(dy_dtheta, (g.d - h * g.r) / h, 1e-6 * std::abs((g.d - h * g.r) / h));
  }
}

TEST(Contact, SolveAtLateralInvertsSolve) {
  const ContactSolver solver(paper_polynomials());
  const ContactState a = solver.solve(0.002, 4e-5);
  const ContactState b = solver.solve_at_lateral(a.lateral(), 0.002);
  ASSERT_TRUE(a.ok() && b.ok()) << to_string(b.status);
  EXPECT_NEAR(b.roll, 4e-5, 1e-15);
  EXPECT_LT((b.X - a.X).cwiseAbs().maxCoeff(), 1e-13);
}

// A cone on knife-edge rails at ψ = 0: the lowest generator of each cone, z = −r + hχ at lateral
// σ(d + χ), rotated by ϑ and shifted by (y, z), passes through the knife edge (σd, −r). Four
// scalar equations in (χ+, χ−, z, y) for given ϑ; for fixed ϑ they are linear in χ±, and y, z
// follow from a 2×2 linear solve. The knife edge is approximated by a crown of radius 1 µm.
TEST(Contact, ConeOnKnifeEdgeClosedForm) {
  const double h = 0.05, r = 0.46, d = 0.75;
  const ContactSolver solver(ContactGeometry::local(
      r, d, ProfileCurve(Line{0.0, h}, -0.05, 0.05, "cone"),
      ProfileCurve(CircularArc::through_origin(h, -1e-6), -4e-7, 4e-7, "knife edge")));
  for (const double theta : {2e-5, 1e-4, 4e-4}) {
    const ContactState s = solver.solve(0.0, theta);
    ASSERT_TRUE(s.ok()) << to_string(s.status);
    // Side σ: cosϑ σ(d+χ) − sinϑ(−r+hχ) + y = σd and sinϑ σ(d+χ) + cosϑ(−r+hχ) + z = −r.
    // Eliminating χ from each pair gives a linear equation in (y, z); solve both sides together.
    const double c = std::cos(theta), sn = std::sin(theta);
    Eigen::Matrix2d A;
    Eigen::Vector2d b;
    for (const Side side : kBothSides) {
      const double sg = lateral_sign(side);
      // χ from the first: χ (σc − h sn) = σd − y − σ d c − r sn  ⇒ χ = (k0 − y)/k1.
      const double k1 = sg * c - h * sn, k0 = sg * d - sg * d * c - r * sn;
      // second: sn σ d + sn σ χ − c r + c h χ + z + r = 0 ⇒ (sn σ + c h) χ + z = −sn σ d + c r − r.
      const double m = sg * sn + c * h, rhs = -sn * sg * d + c * r - r;
      const auto row = static_cast<Eigen::Index>(index(side));
      A(row, 0) = -m / k1;  // coefficient of y
      A(row, 1) = 1.0;      // coefficient of z
      b[row] = rhs - m * k0 / k1;
    }
    const Eigen::Vector2d yz = A.lu().solve(b);
    EXPECT_NEAR(s.lateral(), yz[0], 2e-9) << theta;  // knife approximated to O(1 µm)·angle
    EXPECT_NEAR(s.vertical(), yz[1], 2e-9) << theta;
  }
}

TEST(Contact, JetRefinementGivesDerivatives) {
  using Jet = ceres::Jet<double, 2>;
  const ContactSolver solver(paper_polynomials());
  const double psi = 0.001, theta = 3e-5;
  const ContactState s = solver.solve(psi, theta);
  ASSERT_TRUE(s.ok());
  const Vector10<Jet> X = refine_contact(solver, Jet(psi, 0), Jet(theta, 1), s, 2);
  const double e = 1e-7;
  const ContactState sp = solver.solve(psi + e, theta, s), sm = solver.solve(psi - e, theta, s);
  const ContactState tp = solver.solve(psi, theta + e, s), tm = solver.solve(psi, theta - e, s);
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(X[i].a, s.X[i], 1e-15);
    EXPECT_NEAR(X[i].v[0], (sp.X[i] - sm.X[i]) / (2 * e), 1e-6) << i;
    EXPECT_NEAR(X[i].v[1], (tp.X[i] - tm.X[i]) / (2 * e), 1e-6) << i;
  }
}

TEST(Contact, OffProfileIsReportedNotHidden) {
  const ContactSolver solver(ContactGeometry::local(
      0.46, 0.75, ProfileCurve(Line{0.0, 0.05}, -0.002, 0.002, "narrow cone"),
      ProfileCurve(CircularArc::through_origin(0.05, -0.3), -0.03, 0.03, "crown")));
  const ContactState s = solver.solve(0.0, 4e-4);  // roll of ~6 mm lateral: χ beyond ±2 mm
  EXPECT_EQ(s.status, ContactStatus::kOffProfile);
  EXPECT_FALSE(s.ok());
}

TEST(Contact, S1002OnUic60ContinuationInLateralDisplacement) {
  // On S1002/UIC60 the roll ϑ(y) flattens within a fraction of a millimetre (nearly conformal
  // contact before a jump), so the branch is followed in y: every step converges, to 1e-12.
  const ContactSolver solver(s1002_uic60());
  ContactState s;
  for (double y = 0.0; y <= 3e-4; y += 2e-5) {
    s = solver.solve_at_lateral(y, 1e-3, s);
    ASSERT_TRUE(s.ok()) << to_string(s.status) << " at y = " << y;
    EXPECT_LT(s.residual, 1e-12);
    EXPECT_LE(s.iterations, 8);
  }
  // The same pose solved by roll gives the same state (both parametrisations agree).
  const ContactState t = solver.solve(1e-3, s.roll, s);
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t.lateral(), s.lateral(), 1e-10);
}

}  // namespace

}  // namespace test_contact
