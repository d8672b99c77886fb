// Tests of the paper's local model in wheelset/motion/integrator.hpp: how an orbit of the
// polynomial pair P1 (r = 0.46, d = 0.75, h = 0.05, c2w = −1.5, c3w = 4, c4w = 30, c2r = −3.5,
// c3r = −20, c4r = 400) ends where the local functions stop describing a contact, and the
// single-branch model (IntegratorOptions::single_branch) beyond the default domains.
// References, each independent of the integrator:
//  - where an orbit leaves a domain: the domain's end (an input), and the contact solver at the
//    reported pose on a wider domain;
//  - a second contact: a brute-force scan of the wheel–rail gap at the reported pose;
//  - the end of the branch (a fold): the contact solver's continuation in y at the reported yaw;
//  - single-branch periods and wavelengths: a plain fixed-step RK4 of the same ODE in the
//    paper's coordinates (ψ, ϑ), written here (plain_rk4_orbit(), which says why it is
//    independent), Richardson-extrapolated;
//  - the small-amplitude limit: the corrected eq. (8) in closed form (linear_kinematics()).
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <string>
#include <utility>

#include "../support/geometries.hpp"
#include "../support/least_squares_rates.hpp"
#include "wheelset/contact/equations.hpp"
#include "wheelset/contact/global_check.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/motion/linear.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_integrator_local_model {

namespace {

using namespace wheelset;
using test_support::paper_polynomials;

// Domains far wider than any orbit below reaches (|χ| < 92 mm, |γ| < 57 mm at the fold): with
// single_branch nothing looks at them but the "on the profile" test.
constexpr double kWide = 0.3;

IntegratorOptions default_local() {
  IntegratorOptions o;
  o.jumps_end_orbit = true;  // as the CLI's --local without --single-branch
  return o;
}
IntegratorOptions single_branch() {
  IntegratorOptions o;
  o.single_branch = true;
  return o;
}

bool mentions(const std::string& text, const char* what) {
  return text.find(what) != std::string::npos;
}

// The reference: the orbit from the yaw turning point (ψ, ϑ) = (A, 0) integrated by the classic
// fixed-step RK4 over the spin angle, in the paper's coordinates (ψ, ϑ, x). Independent of the
// integrator in every part but the ten contact equations themselves (contact_residual(), eqs.
// 3–4) and the profile polynomials:
//  - the state is (ψ, ϑ), not the integrator's (ψ, y), so the contact is solved for a given roll
//    (the paper's pose problem), not for a given lateral position;
//  - the contact by Newton with a Jacobian from ceres::Jet automatic differentiation of
//    contact_residual() and a full-pivot LU, from the last stage's solution (not the solver's
//    hand Jacobian, nor the integrator's chord iteration);
//  - the rates of eq. (5) from the six velocity equations by least squares
//    (tests/support/least_squares_rates.hpp), not rolling_rates()' reduced Cramer system;
//  - fixed steps, no error control, no events: the period is where ϑ crosses zero the second
//    time (ψ = A again, by reversibility), found by a secant on the length of the last RK4
//    step; the wavelength is x there.
// With `steps` per period its error is O(steps⁻⁴) (checked below: the differences fall 16-fold
// per halving); reference() removes that term by Richardson extrapolation.
struct Rk4Result {
  double period = 0.0, wavelength = 0.0;
};

class PlainRk4 {
 public:
  explicit PlainRk4(ContactGeometry g) : g_(std::move(g)) {}

  Rk4Result orbit(double yaw_amplitude, double period_guess, int steps) const {
    using State = Eigen::Vector3d;  // ψ, ϑ, x
    Vector10<double> X = Vector10<double>::Zero();
    for (int k = 1; k <= 400; ++k)  // continued from the centred contact in yaw at ϑ = 0
      EXPECT_TRUE(solve(yaw_amplitude * k / 400, 0.0, X)) << k;
    const double h = period_guess / steps;
    State u(yaw_amplitude, 0.0, 0.0);
    double t = 0.0;
    int crossings = 0;
    for (int n = 0; n < 4 * steps; ++n) {
      Vector10<double> next_X = X;
      const State v = step(u, h, next_X);
      if (n > 0 && (u[1] > 0) != (v[1] > 0) && ++crossings == 2) {
        // ϑ(τ) = 0 on [0, h] for the RK4 step of length τ from u: secant iteration.
        double a = 0.0, b = h, fa = u[1], fb = v[1];
        State w = v;
        for (int i = 0; i < 40 && std::abs(fb) > 1e-18 && fb != fa; ++i) {
          const double c = b - fb * (b - a) / (fb - fa);
          Vector10<double> scratch = X;
          w = step(u, c, scratch);
          a = b;
          fa = fb;
          b = c;
          fb = w[1];
        }
        return {t + b, w[2]};
      }
      u = v;
      X = next_X;
      t += h;
    }
    ADD_FAILURE() << "no period within 4 guesses";
    return {};
  }

  // Richardson extrapolation of the period and wavelength from `steps` and 2 × `steps`.
  Rk4Result reference(double yaw_amplitude, double period_guess, int steps) const {
    const Rk4Result coarse = orbit(yaw_amplitude, period_guess, steps),
                    fine = orbit(yaw_amplitude, period_guess, 2 * steps);
    return {(16 * fine.period - coarse.period) / 15,
            (16 * fine.wavelength - coarse.wavelength) / 15};
  }

 private:
  // Newton on contact_residual() for the pose (ψ, ϑ), Jacobian by automatic differentiation;
  // converged when a step is below 1e-12 (then one more, quadratic convergence: at rounding).
  bool solve(double psi, double theta, Vector10<double>& X) const {
    using Jet = ceres::Jet<double, 10>;
    bool last = false;
    for (int it = 0; it < 30; ++it) {
      Vector10<Jet> unknowns;
      for (int i = 0; i < 10; ++i) unknowns[i] = Jet(X[i], i);
      const Vector10<Jet> F = contact_residual<Jet>(g_, Jet(psi), Jet(theta), unknowns);
      Vector10<double> f;
      Eigen::Matrix<double, 10, 10> J;
      for (int i = 0; i < 10; ++i) {
        f[i] = F[i].a;
        J.row(i) = F[i].v.transpose();
      }
      const Vector10<double> dx = J.fullPivLu().solve(f);
      X -= dx;
      if (last) return true;
      last = dx.cwiseAbs().maxCoeff() < 1e-12;
    }
    return false;
  }
  // (ψ̇, ϑ̇, ẋ) per unit spin rate at the state u; X is the warm start and the solution.
  Eigen::Vector3d rates(const Eigen::Vector3d& u, Vector10<double>& X) const {
    EXPECT_TRUE(solve(u[0], u[1], X)) << "psi " << u[0] << " theta " << u[1];
    ContactState s;
    s.yaw = u[0];
    s.roll = u[1];
    s.X = X;
    const Rates<double> r = test_support::least_squares_rates(g_, s);
    return {r.yaw, r.roll, r.forward};
  }
  Eigen::Vector3d step(const Eigen::Vector3d& u, double h, Vector10<double>& X) const {
    Vector10<double> stage = X;
    const Eigen::Vector3d k1 = rates(u, stage);
    X = stage;  // the warm start of the next step: the solution at its start
    const Eigen::Vector3d k2 = rates(u + 0.5 * h * k1, stage);
    const Eigen::Vector3d k3 = rates(u + 0.5 * h * k2, stage);
    const Eigen::Vector3d k4 = rates(u + h * k3, stage);
    return u + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }

  ContactGeometry g_;
};

// The last lateral position (toward +e2 for direction 1) where the contact solver, continued
// from the centre at the yaw ψ in steps of 0.1 mm refined to 1 µm, still finds the contact of
// the centred branch: the fold of that branch in y.
double fold_lateral(const ContactGeometry& g, double yaw, double direction) {
  const ContactSolver solver(g);
  ContactState s = solver.solve_at_lateral(0.0, yaw);
  double y = 0.0;
  for (double step = 1e-4; step >= 1e-6;) {
    const ContactState next = solver.solve_at_lateral(y + direction * step, yaw, s);
    if (next.ok()) {
      y += direction * step;
      s = next;
    } else {
      step *= 0.1;
    }
  }
  return y;
}

TEST(IntegratorLocalModel, DefaultDomainsEndTheOrbitWhereTheContactLeavesThem) {
  // P1 on the default domains (|χ| ≤ 50 mm, |γ| ≤ 30 mm) closes at a yaw amplitude of 0.01 rad
  // (the contact reaches |χ| ≈ 37 mm); at 0.02 rad the left wheel's contact runs off the wheel's
  // domain on the way to the lateral turning point. The orbit must end there with that reason,
  // not as a CVODE failure: the contact is at the domain's end (an input), and the contact
  // solver on a wider domain at the reported pose puts it there too.
  KinematicIntegrator it(paper_polynomials(), default_local());
  const Orbit inside = it.orbit(0.01, AmplitudeKind::kYaw);
  ASSERT_TRUE(inside.ok) << inside.message;
  EXPECT_LT(inside.closure_error, 1e-9);
  EXPECT_LT(inside.wheel_reach, 0.05);
  EXPECT_EQ(inside.stop.reason, OrbitEnd::kNone);

  const Orbit outside = it.orbit(0.02, AmplitudeKind::kYaw);
  ASSERT_FALSE(outside.ok);
  EXPECT_EQ(outside.stop.reason, OrbitEnd::kProfileEnd) << outside.message;
  EXPECT_TRUE(outside.stop.on_wheel);
  EXPECT_EQ(outside.stop.side, Side::kLeft);
  EXPECT_NEAR(outside.stop.chi, -0.05, 1e-6);
  EXPECT_DOUBLE_EQ(outside.stop.lower, -0.05);
  EXPECT_DOUBLE_EQ(outside.stop.upper, 0.05);
  EXPECT_TRUE(mentions(outside.message, "left wheel")) << outside.message;
  EXPECT_TRUE(mentions(outside.message, "end of its profile's domain")) << outside.message;
  EXPECT_TRUE(mentions(outside.message, "lateral displacement")) << outside.message;
  EXPECT_FALSE(mentions(outside.message, "CVODE")) << outside.message;
  EXPECT_FALSE(mentions(outside.message, "convergence")) << outside.message;

  const ContactSolver wide(paper_polynomials(kWide, kWide));
  ContactState s = wide.solve_at_lateral(0.0, 0.0);
  for (int k = 1; k <= 200; ++k)
    s = wide.solve_at_lateral(outside.stop.lateral * k / 200, outside.stop.yaw * k / 200, s);
  ASSERT_TRUE(s.ok()) << to_string(s.status);
  EXPECT_NEAR(s.chi(Side::kLeft), -0.05, 1e-6);
  EXPECT_NEAR(s.gamma(Side::kLeft), outside.stop.gamma, 1e-6);
  std::printf("P1 at 0.02 rad, default domains: %s\n", outside.message.c_str());

  // The same without jumps_end_orbit (the library's default, real profiles): the end of a
  // domain is the same stop.
  KinematicIntegrator plain(paper_polynomials());
  const Orbit p = plain.orbit(0.02, AmplitudeKind::kYaw);
  ASSERT_FALSE(p.ok);
  EXPECT_EQ(p.stop.reason, OrbitEnd::kProfileEnd) << p.message;
  EXPECT_NEAR(p.stop.lateral, outside.stop.lateral, 1e-9);
}

TEST(IntegratorLocalModel, SecondContactEndsTheOrbit) {
  // On wider domains (|χ| ≤ 120 mm, |γ| ≤ 80 mm) the far parts of the quartics reach each other:
  // the left wheel at χ ≈ −113 mm comes down onto the end of the rail's domain, where the gap
  // has no minimum (its valley's bottom lies beyond the rail's end): an overlap, which ends the
  // orbit whatever jumps_end_orbit says. Reference: a brute-force scan of the gap over the left
  // wheel (10 µm in χ, the lowest point of each wheel circle by golden section in δ) at the
  // reported pose finds a point away from the contact that touches or penetrates.
  const ContactGeometry g = paper_polynomials(0.12, 0.08);
  KinematicIntegrator it(g, default_local());
  const Orbit o = it.orbit(0.02, AmplitudeKind::kYaw);
  ASSERT_FALSE(o.ok);
  ASSERT_EQ(o.stop.reason, OrbitEnd::kOverlap) << o.message;
  EXPECT_TRUE(mentions(o.message, "overlaps its rail")) << o.message;
  EXPECT_TRUE(mentions(o.message, "the rail, as placed on the track, ends at -80 mm")) << o.message;
  EXPECT_FALSE(mentions(o.message, "CVODE")) << o.message;
  EXPECT_TRUE(o.jumps.empty());

  const ContactSolver solver(g);
  ContactState s = solver.solve_at_lateral(0.0, 0.0);
  for (int k = 1; k <= 200; ++k)
    s = solver.solve_at_lateral(o.stop.lateral * k / 200, o.stop.yaw * k / 200, s);
  ASSERT_TRUE(s.ok()) << to_string(s.status);
  const Side side = o.stop.side;
  double lowest = 1.0, where = 0.0;
  for (double chi = -0.12; chi <= 0.12; chi += 1e-5) {
    if (std::abs(chi - s.chi(side)) < 5e-3) continue;  // the contact's own valley
    double a = -0.1, b = 0.1;
    for (int i = 0; i < 60; ++i) {
      const double x1 = b - 0.618034 * (b - a), x2 = a + 0.618034 * (b - a);
      if (wheel_rail_gap(g, s, side, chi, x1) < wheel_rail_gap(g, s, side, chi, x2))
        b = x2;
      else
        a = x1;
    }
    const double gap = wheel_rail_gap(g, s, side, chi, 0.5 * (a + b));
    if (gap < lowest) {
      lowest = gap;
      where = chi;
    }
  }
  EXPECT_LT(lowest, 1e-7);
  EXPECT_NEAR(where, o.stop.competing_chi, 5e-4);
  std::printf("P1 at 0.02 rad on 120/80 mm: %s; scan: gap %.3g um at chi = %.3f mm\n",
              o.message.c_str(), lowest * 1e6, where * 1e3);
}

TEST(IntegratorLocalModel, SingleBranchAgreesWithAPlainRk4) {
  // The paper's model on P1: one branch, no global check. At 0.01 rad the orbit is the one of
  // the default domains; at 0.02 rad it reaches χ ≈ −88 mm, beyond the default 50 mm, and
  // closes. Period and wavelength against the RK4 reference (Richardson from 1500 and 3000
  // steps per period); the integrator runs at its default rtol 1e-10.
  const PlainRk4 rk4(paper_polynomials(kWide, kWide));
  KinematicIntegrator it(paper_polynomials(kWide, kWide), single_branch());
  KinematicIntegrator bounded(paper_polynomials(), default_local());
  for (const double a : {0.01, 0.02}) {
    const Orbit o = it.orbit(a, AmplitudeKind::kYaw);
    ASSERT_TRUE(o.ok) << a << ": " << o.message;
    EXPECT_LT(o.closure_error, 1e-9);
    EXPECT_NEAR(o.yaw_amplitude, a, 1e-9);  // max |ψ| over the orbit: A to the closure
    const Rk4Result ref = rk4.reference(a, o.period, 1500);
    EXPECT_NEAR(o.period / ref.period - 1, 0.0, 1e-8) << a;
    EXPECT_NEAR(o.wavelength / ref.wavelength - 1, 0.0, 1e-8) << a;
    std::printf(
        "P1 single branch, yaw %.3f rad: Omega/omega %.10f (RK4 %.10f, rel %.1e), L %.8f m (RK4 "
        "%.8f, rel %.1e), lateral %.3f mm, wheel reach %.2f mm, closure %.1e\n",
        a, o.frequency_ratio, 2 * M_PI / ref.period, ref.period / o.period - 1, o.wavelength,
        ref.wavelength, o.wavelength / ref.wavelength - 1, o.lateral_amplitude * 1e3,
        o.wheel_reach * 1e3, o.closure_error);
    if (a == 0.01) {  // inside the default domains: the same orbit as with the global check
      const Orbit b = bounded.orbit(a, AmplitudeKind::kYaw);
      ASSERT_TRUE(b.ok) << b.message;
      EXPECT_NEAR(b.period / o.period - 1, 0.0, 1e-12);
    } else {
      EXPECT_GT(o.wheel_reach, 0.05);
    }
  }
  // The reference's own convergence: fourth order (differences fall ~16-fold per halving).
  const double t1 = rk4.orbit(0.02, 22.36, 750).period, t2 = rk4.orbit(0.02, 22.36, 1500).period,
               t3 = rk4.orbit(0.02, 22.36, 3000).period;
  EXPECT_NEAR((t2 - t1) / (t3 - t2), 16.0, 2.0);
}

TEST(IntegratorLocalModel, SingleBranchEndsAtTheFold) {
  // Beyond about 0.0205 rad the orbit of P1 would pass the lateral position where its branch
  // folds (about 34.2 mm at small yaw, the left wheel at χ ≈ −92 mm): the local functions give no
  // contact on that branch beyond. The orbit ends there with that reason. Reference: the contact
  // solver continued in y at the reported yaw (1 µm steps at the end) fails within 10 µm of the
  // reported lateral position.
  const ContactGeometry g = paper_polynomials(kWide, kWide);
  KinematicIntegrator it(g, single_branch());
  for (const double a : {0.03, 0.05}) {
    const Orbit o = it.orbit(a, AmplitudeKind::kYaw);
    ASSERT_FALSE(o.ok) << a;
    ASSERT_EQ(o.stop.reason, OrbitEnd::kBranchEnd) << o.message;
    EXPECT_EQ(o.stop.side, Side::kLeft);
    EXPECT_TRUE(mentions(o.message, "fold")) << o.message;
    EXPECT_FALSE(mentions(o.message, "CVODE")) << o.message;
    const double last_good = fold_lateral(g, o.stop.yaw, o.stop.lateral > 0 ? 1.0 : -1.0);
    EXPECT_NEAR(o.stop.lateral, last_good, 1e-5) << a;
    std::printf("P1 single branch at %.2f rad: %s; continuation fails beyond %.4f mm\n", a,
                o.message.c_str(), std::abs(last_good) * 1e3);
  }
}

TEST(IntegratorLocalModel, SingleBranchSmallAmplitudeIsCorrectedEq8) {
  // Ω/ω → α/ω of the corrected eq. (8) as A → 0 (Richardson in A² from 2e-4 and 4e-4 rad),
  // from the given r, d, h, c2w, c2r in closed form.
  KinematicIntegrator it(paper_polynomials(kWide, kWide), single_branch());
  const Orbit o1 = it.orbit(2e-4, AmplitudeKind::kYaw), o2 = it.orbit(4e-4, AmplitudeKind::kYaw);
  ASSERT_TRUE(o1.ok && o2.ok) << o1.message << o2.message;
  const double alpha = (4 * o1.frequency_ratio - o2.frequency_ratio) / 3;
  const double eq8 = linear_kinematics(0.46, 0.75, 0.05, -1.5, -3.5).frequency_ratio;
  EXPECT_NEAR(alpha / eq8 - 1, 0.0, 1e-7);
  std::printf("P1 single branch: Omega/omega -> %.12f, corrected eq. 8 %.12f (rel %.1e)\n", alpha,
              eq8, alpha / eq8 - 1);
}

TEST(IntegratorLocalModel, SingleBranchStartBeyondTheFoldSaysSo) {
  // A lateral amplitude of 40 mm, beyond the fold: the continuation to the start ends on the way,
  // where the contact solver's own continuation in y (fold_lateral()) ends.
  const ContactGeometry g = paper_polynomials(kWide, kWide);
  KinematicIntegrator it(g, single_branch());
  const Orbit o = it.orbit(0.04, AmplitudeKind::kLateral);
  ASSERT_FALSE(o.ok);
  EXPECT_EQ(o.stop.reason, OrbitEnd::kBranchEnd) << o.message;
  EXPECT_TRUE(o.stop.at_start);
  EXPECT_TRUE(mentions(o.message, "before the orbit's start")) << o.message;
  EXPECT_NEAR(o.stop.lateral, fold_lateral(g, 0.0, 1.0), 1e-5);
  std::printf("P1 single branch, lateral 40 mm: %s\n", o.message.c_str());
}

}  // namespace

}  // namespace test_integrator_local_model
