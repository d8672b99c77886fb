// Tests of wheelset/integrator.hpp: the full nonlinear kinematic oscillation (eq. 5) with CVODE.
// References, each independent of the integrator:
//  - small-amplitude Ω/ω against the corrected eq. (8) in closed form (linear_kinematics()), and
//    for a cone on a knife edge against Klingel's √(h r/d), for a cone on a crown against the
//    model notes' 0.176859;
//  - the amplitude coefficient κ of Ω(A) = α(1 + κA²) for a cone on a knife edge against the
//    closed form of the model notes, κ = (−3d²h + 7dh²r + dr + 3hr²)/(16 d r);
//  - Klingel's closed form ψ̇ = −tan ϑ cos ψ along the orbit;
//  - reversibility: the orbit closes, and its period does not depend on where it starts.
// Amplitudes are small (yaw 2e-4 and 4e-4 rad) and Ω is extrapolated in A² (Richardson), so the
// remaining O(A⁴) term is ~1e-14 relative; the integrator (rtol 1e-10) leaves ~1e-9.
#include "wheelset/motion/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "../support/geometries.hpp"
#include "../support/least_squares_rates.hpp"
#include "wheelset/contact/tracker.hpp"
#include "wheelset/motion/linear.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_integrator {

namespace {

using namespace wheelset;

constexpr double kR = 0.46, kD = 0.75, kH = 0.05;

// The shared local pairs have r = kR, d = kD (tests/support/geometries.hpp).
ContactGeometry cone_on_knife_edge() {
  return test_support::knife_edge(kH);
}
ContactGeometry cone_on_crown() {
  return test_support::cone_on_crown(kH, 0.3);
}
ContactGeometry arc_on_arc() {
  return ContactGeometry::local(
      kR, kD, ProfileCurve(CircularArc::through_origin(kH, -0.5), -0.05, 0.05, "wheel arc"),
      ProfileCurve(CircularArc::through_origin(kH, -0.3), -0.03, 0.03, "rail arc"));
}

// α/ω of eq. (8) from the geometry's own curvatures at the centred contact.
double eq8(const ContactGeometry& g) {
  return linear_kinematics(g.r, g.d, kH, g.wheel[0].derivative(0.0, 2),
                           g.rail[0].derivative(0.0, 2))
      .frequency_ratio;
}

// Ω/ω at zero amplitude: Richardson extrapolation in A² from yaw amplitudes A and 2A.
double small_amplitude_frequency(KinematicIntegrator& it, double a = 2e-4) {
  const Orbit o1 = it.orbit(a, AmplitudeKind::kYaw), o2 = it.orbit(2 * a, AmplitudeKind::kYaw);
  EXPECT_TRUE(o1.ok) << o1.message;
  EXPECT_TRUE(o2.ok) << o2.message;
  return (4 * o1.frequency_ratio - o2.frequency_ratio) / 3;
}

TEST(Integrator, ConeOnKnifeEdgeSmallAmplitudeIsKlingel) {
  // The 1 µm crown has c2r ≈ −1e6 /m: eq. (8) then differs from Klingel's √(h r/d) by the factor
  // √(1 + h(1+h²)/(|c2r| d)) − 1 ≈ 3.3e-8, below the 1e-7 tolerance, so both references apply.
  KinematicIntegrator it(cone_on_knife_edge());
  const double alpha = small_amplitude_frequency(it);
  const double klingel = std::sqrt(kH * kR / kD);
  EXPECT_NEAR(alpha / eq8(it.geometry()) - 1, 0.0, 1e-7);
  EXPECT_NEAR(alpha / klingel - 1, 0.0, 1e-7);
  std::printf("cone/knife edge: Omega/omega = %.12f, eq. 8 %.12f (rel %.2e), Klingel %.12f\n",
              alpha, eq8(it.geometry()), alpha / eq8(it.geometry()) - 1, klingel);
}

TEST(Integrator, ConeOnCrownSmallAmplitudeIsCorrectedEq8) {
  KinematicIntegrator it(cone_on_crown());
  const double alpha = small_amplitude_frequency(it);
  EXPECT_NEAR(alpha / eq8(it.geometry()) - 1, 0.0, 1e-7);
  EXPECT_NEAR(alpha, 0.176859, 5e-7);  // model notes (6 digits)
  std::printf("cone/crown: Omega/omega = %.12f, eq. 8 %.12f (rel %.2e)\n", alpha,
              eq8(it.geometry()), alpha / eq8(it.geometry()) - 1);
}

TEST(Integrator, ArcOnArcSmallAmplitudeIsCorrectedEq8) {
  KinematicIntegrator it(arc_on_arc());
  const double alpha = small_amplitude_frequency(it);
  EXPECT_NEAR(alpha / eq8(it.geometry()) - 1, 0.0, 1e-7);
  std::printf("arc/arc: Omega/omega = %.12f, eq. 8 %.12f (rel %.2e)\n", alpha, eq8(it.geometry()),
              alpha / eq8(it.geometry()) - 1);
}

TEST(Integrator, KnifeEdgeAmplitudeCoefficientMatchesClosedForm) {
  // Ω(A) = α(1 + κA² + O(A⁴)), A = max|ψ|; α from eq. (8) for the 1 µm crown (Klingel's value
  // is 3.3e-8 lower, which would bias κ by 3.3e-8/A²). From A = 5 and 10 mrad (κA² ≈ 1.4e-6 and
  // 5.4e-6), Richardson removes the A⁴ term.
  KinematicIntegrator it(cone_on_knife_edge());
  const double alpha = eq8(it.geometry());
  const double a1 = 5e-3, a2 = 1e-2;
  const Orbit o1 = it.orbit(a1, AmplitudeKind::kYaw), o2 = it.orbit(a2, AmplitudeKind::kYaw);
  ASSERT_TRUE(o1.ok && o2.ok) << o1.message << o2.message;
  const double k1 = (o1.frequency_ratio / alpha - 1) / (a1 * a1),
               k2 = (o2.frequency_ratio / alpha - 1) / (a2 * a2);
  const double kappa = (4 * k1 - k2) / 3;
  const double d = kD, r = kR, h = kH;
  const double closed = (-3 * d * d * h + 7 * d * h * h * r + d * r + 3 * h * r * r) / (16 * d * r);
  EXPECT_NEAR(kappa / closed - 1, 0.0, 5e-4);
  std::printf("knife edge kappa = %.6f, closed form %.6f\n", kappa, closed);
}

TEST(Integrator, KlingelClosedFormAlongTheOrbit) {
  // ψ̇ = −tan ϑ cos ψ for a cone on a knife edge (to O(1e-6) relative for the 1 µm crown).
  KinematicIntegrator it(cone_on_knife_edge());
  const Orbit o = it.orbit(5e-3, AmplitudeKind::kYaw);
  ASSERT_TRUE(o.ok) << o.message;
  ASSERT_GT(o.trajectory.size(), 50u);
  for (const OrbitSample& p : o.trajectory)
    EXPECT_NEAR(p.yaw_rate, -std::tan(p.roll) * std::cos(p.yaw), 2e-6 * o.roll_amplitude)
        << "t = " << p.time;
  // The half-period turning point: ψ = −A (reversibility).
  EXPECT_NEAR(o.yaw_amplitude, 5e-3, 1e-12);
}

TEST(Integrator, OrbitsCloseAfterOnePeriod) {
  for (const auto& g : {cone_on_knife_edge(), cone_on_crown(), arc_on_arc()}) {
    KinematicIntegrator it(g);
    for (const double a : {1e-3, 4e-3}) {  // lateral amplitude [m]
      const Orbit o = it.orbit(a, AmplitudeKind::kLateral);
      ASSERT_TRUE(o.ok) << o.message;
      EXPECT_LT(o.closure_error, 1e-8);
      EXPECT_LT(o.closure_lateral, 1e-8 * a / 1e-3);
      EXPECT_TRUE(o.jumps.empty());
      EXPECT_NEAR(o.lateral_amplitude, a, 1e-9);
      // Wavelength = ⟨ẋ⟩ T ≈ r T; equivalent conicity from its definition.
      EXPECT_NEAR(o.wavelength / (g.r * o.period), 1.0, 1e-3);
      EXPECT_NEAR(o.equivalent_conicity,
                  4 * M_PI * M_PI * g.r * g.d / (o.wavelength * o.wavelength), 1e-15);
      EXPECT_NEAR(o.half_period, 0.5 * o.period, 1e-8 * o.period);
    }
  }
}

TEST(Integrator, PeriodIndependentOfStartingPhaseAndCoordinate) {
  // Start at the turning point of y (ψ = 0, y = A), then at the turning point of ψ of the same
  // orbit (ψ = its yaw amplitude, y = 0), and in the paper's coordinates (ψ, ϑ).
  KinematicIntegrator it(arc_on_arc());
  const Orbit a = it.orbit(3e-3, AmplitudeKind::kLateral);
  ASSERT_TRUE(a.ok) << a.message;
  const Orbit b = it.orbit(a.yaw_amplitude, AmplitudeKind::kYaw);
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_NEAR(b.period / a.period - 1, 0.0, 1e-8);
  EXPECT_NEAR(b.lateral_amplitude, 3e-3, 1e-9);

  IntegratorOptions roll;
  roll.coordinate = OrbitCoordinate::kRoll;
  KinematicIntegrator paper(arc_on_arc(), roll);
  const Orbit c = paper.orbit(3e-3, AmplitudeKind::kLateral);
  ASSERT_TRUE(c.ok) << c.message;
  EXPECT_NEAR(c.period / a.period - 1, 0.0, 1e-8);
  EXPECT_LT(c.closure_error, 1e-8);
}

TEST(Integrator, SeveralPeriodsAndBackbone) {
  KinematicIntegrator it(cone_on_crown());
  const Orbit one = it.orbit(2e-3), ten = it.orbit(2e-3, AmplitudeKind::kLateral, 10);
  ASSERT_TRUE(one.ok && ten.ok);
  EXPECT_NEAR(ten.period / one.period - 1, 0.0, 1e-8);
  EXPECT_NEAR(ten.wavelength / one.wavelength - 1, 0.0, 1e-8);
  EXPECT_LT(ten.closure_error, 1e-7);

  std::size_t calls = 0;
  const auto bb = it.backbone({1e-3, 2e-3, 4e-3}, AmplitudeKind::kLateral,
                              [&](std::size_t i, std::size_t n, const Orbit& o) {
                                EXPECT_EQ(i, calls);
                                EXPECT_EQ(n, 3u);
                                EXPECT_TRUE(o.ok);
                                ++calls;
                              });
  EXPECT_EQ(calls, 3u);
  ASSERT_EQ(bb.size(), 3u);
  EXPECT_NEAR(bb[1].orbit.period, one.period, 1e-9 * one.period);
  EXPECT_TRUE(bb[0].orbit.trajectory.empty());
  // A crowned rail on a cone: the frequency rises with the amplitude here? Only check monotone
  // continuity of the backbone (no jumps for this convex pair).
  for (const auto& p : bb) EXPECT_TRUE(p.orbit.jumps.empty());

  // The plain progress indicator: (done, total) after each amplitude.
  std::vector<std::pair<std::size_t, std::size_t>> seen;
  const auto plain =
      it.backbone({1e-3, 2e-3}, AmplitudeKind::kLateral,
                  [&](std::size_t done, std::size_t total) { seen.emplace_back(done, total); });
  ASSERT_EQ(plain.size(), 2u);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0], std::make_pair(std::size_t{1}, std::size_t{2}));
  EXPECT_EQ(seen[1], std::make_pair(std::size_t{2}, std::size_t{2}));
  EXPECT_NEAR(plain[1].orbit.period, one.period, 1e-9 * one.period);
}

TEST(Integrator, ClosedFormRatesEqualTheLeastSquaresSolution) {
  // rolling_rates() (Ω parallel to the line through the contact points, Cramer's rule) against
  // the six velocity equations of eq. 5 solved by least squares (tests/support), at solved
  // contacts of three pairs, including large yaw and roll.
  for (const auto& g : {cone_on_crown(), arc_on_arc(), cone_on_knife_edge()}) {
    const ContactSolver solver(g);
    ContactState s = solver.solve_at_lateral(0.0, 0.0);
    for (const double y : {-4e-3, -1e-3, 0.0, 2e-3, 5e-3}) {
      for (const double yaw : {-2e-2, -1e-3, 0.0, 3e-3, 2e-2}) {
        s = solver.solve_at_lateral(y, yaw, s);
        ASSERT_TRUE(s.ok()) << y << " " << yaw;
        const Rates<double> a = rolling_rates(g, s.yaw, s.roll, s.X),
                            b = test_support::least_squares_rates(g, s);
        EXPECT_NEAR(a.yaw, b.yaw, 1e-13);
        EXPECT_NEAR(a.roll, b.roll, 1e-13);
        EXPECT_NEAR(a.forward, b.forward, 1e-13);
        EXPECT_NEAR(a.lateral, b.lateral, 1e-13);
        EXPECT_NEAR(a.vertical, b.vertical, 1e-13);
        EXPECT_LT(rolling_rates_residual(g, s, a), 1e-12);
      }
    }
  }
}

TEST(Integrator, FoldFunctionIsTheCurvatureOfTheCircleMinimumGap) {
  // ContactTracker::fold_function() = G_χχ − G_χδ²/G_δδ at the contact: at zero yaw it must equal
  // ContactSolver::gap_curvature() (contact.hpp, derived separately); under yaw it must equal the
  // second difference of the circle-minimum gap G*(χ) = min_δ G(χ, δ) (SideGap::circle, a
  // parabola in δ through three samples), which is what decides whether the contact is a minimum.
  for (const auto& g : {arc_on_arc(), cone_on_crown()}) {
    const ContactSolver solver(g);
    const ContactTracker tracker(g, GlobalCheckOptions{});
    ContactState s = solver.solve_at_lateral(2e-3, 0.0);
    ASSERT_TRUE(s.ok());
    for (const Side side : kBothSides)
      EXPECT_NEAR(tracker.fold_function(s, side), solver.gap_curvature(s, side),
                  1e-9 * std::abs(solver.gap_curvature(s, side)));
    s = solver.solve_at_lateral(2e-3, 2e-2, s);
    ASSERT_TRUE(s.ok());
    for (const Side side : kBothSides) {
      const SideGap gap(g, s, side);
      const double h = 2e-4, c = s.chi(side), d = s.delta(side);
      const double second =
          (gap.circle(c + h, d).first - 2 * gap.circle(c, d).first + gap.circle(c - h, d).first) /
          (h * h);
      const double fold = tracker.fold_function(s, side);
      EXPECT_NEAR(fold / second, 1.0, 1e-5) << index(side);
      // The coupling is real at this yaw: G_χχ alone differs.
      std::printf("side %zu: fold function %.6f, circle-minimum curvature %.6f, G_chichi %.6f\n",
                  index(side), fold, second, solver.gap_curvature(s, side));
    }
  }
}

TEST(Integrator, AnOverlapWithoutAMinimumStopsTheOrbit) {
  // The wheel overlaps the short rail of test_support::wheel_over_short_rail() where the gap
  // has no minimum on the profiles (test_contact_tracker.cpp checks the overlap itself): the
  // orbit must not go on with the wheel inside the rail, and the message says where and why.
  KinematicIntegrator integrator(test_support::wheel_over_short_rail(0.02), IntegratorOptions{});
  const Orbit o = integrator.orbit(1e-4, AmplitudeKind::kLateral);
  EXPECT_FALSE(o.ok);
  EXPECT_EQ(o.stop.reason, OrbitEnd::kOverlap);
  EXPECT_NE(o.message.find("overlaps its rail by"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("the rail, as placed on the track, ends at"), std::string::npos)
      << o.message;
  EXPECT_LT(o.stop.competing_gap, -0.5e-3);
  // A rail ending at 12 mm has no overlap: the orbit closes.
  KinematicIntegrator clear(test_support::wheel_over_short_rail(0.012), IntegratorOptions{});
  const Orbit c = clear.orbit(1e-4, AmplitudeKind::kLateral);
  EXPECT_TRUE(c.ok) << c.message;
  EXPECT_EQ(c.stop.reason, OrbitEnd::kNone);
}

TEST(Integrator, TimedStagesLeaveTheOrbitUnchanged) {
  // IntegratorOptions::time_stages (the benchmarks' overhead per step) only reads the clock: the
  // orbit is the same bit for bit, the stages are positive and within the orbit's total, and
  // they are zeros without the option.
  const ContactGeometry g = test_support::s1002_uic60();
  IntegratorOptions plain;
  plain.relative_tolerance = 1e-9;
  IntegratorOptions timed = plain;
  timed.time_stages = true;
  const Orbit a = KinematicIntegrator(g, plain).orbit(3e-3);
  const Orbit b = KinematicIntegrator(g, timed).orbit(3e-3);
  ASSERT_TRUE(a.ok) << a.message;
  ASSERT_TRUE(b.ok) << b.message;
  EXPECT_GT(a.jumps.size(), 0u);
  EXPECT_EQ(a.period, b.period);
  EXPECT_EQ(a.wavelength, b.wavelength);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.jumps.size(), b.jumps.size());
  EXPECT_EQ(a.stages.total, 0.0);
  EXPECT_EQ(a.stages.right_hand_sides + a.stages.root_functions + a.stages.tracker, 0.0);
  const OrbitStages& t = b.stages;
  EXPECT_GT(t.right_hand_sides, 0.0);
  EXPECT_GT(t.root_functions, 0.0);
  EXPECT_GT(t.tracker, 0.0);
  EXPECT_LE(t.right_hand_sides + t.root_functions + t.tracker, t.total);
}

TEST(Integrator, UnrolledLuSolveEqualsEigens) {
  // detail::LuFactors::solve (the chord iteration's solve) against PartialPivLU::solve on random
  // 10 × 10 systems that need pivoting, and on a contact Jacobian.
  std::srand(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix<double, 10, 10> a = Eigen::Matrix<double, 10, 10>::Random();
    const Vector10<double> b = Vector10<double>::Random();
    detail::LuFactors<10> lu;
    lu.compute(a);
    const Vector10<double> x = lu.solve(b), reference = lu.lu().solve(b);
    EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff());
    EXPECT_LT((a * x - b).cwiseAbs().maxCoeff(), 1e-11);
  }
  const ContactSolver solver(cone_on_crown());
  const ContactState s = solver.solve(0.002, 1e-5);
  ASSERT_TRUE(s.ok());
  Vector10<double> F;
  Eigen::Matrix<double, 10, 10> J;
  solver.evaluate(s, true, F, J);
  detail::LuFactors<10> lu;
  lu.compute(J);
  const Vector10<double> b = Vector10<double>::Random();
  const Vector10<double> x = lu.solve(b), reference = lu.lu().solve(b);
  EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), 1e-12 * reference.cwiseAbs().maxCoeff());
}

}  // namespace

}  // namespace test_integrator
