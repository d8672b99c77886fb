// Tests of wheelset/taylor.hpp (eqs. 6–8). Each number has an independent source:
//  - the closed forms of the model notes: a01 = −E_r/(E_r − E_w), b10 = h r/d, c00 = r and the
//    corrected eq. (8) (linear_kinematics), α/ω = 0.176859 for a cone on a 0.3 m crown;
//  - the Klingel limit (cone on a knife edge): ψ̇ = −tan ϑ cos ψ exactly, so a01 = −1,
//    a03 = −1/3, a21 = 1/2, a05 = −2/15, a23 = 1/6, a41 = −1/24, and κ_K of the notes;
//  - a Ceres least-squares fit of model (6) to exact rates at solved poses (no AD of the rates);
//  - finite differences of the exact rates (solver + rolling_rates, double only);
//  - the same coefficients from splines sampled from the analytic curves;
//  - a least-squares solve of the six rate equations (tests/support) for the branch-free
//    rate formula used with the series scalar.
#include "wheelset/motion/taylor.hpp"
#include "wheelset/motion/taylor_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "../support/geometries.hpp"
#include "../support/least_squares_rates.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_taylor {

namespace {

using namespace wheelset;

using test_support::cone_on_crown;
using test_support::knife_edge;
using test_support::paper_polynomials;
using test_support::s1002_uic60;

// A spline through samples of `curve` every `step` on [lo, hi] (0 is a sample).
ProfileCurve sampled(const ProfileCurve& curve, double lo, double hi, double step) {
  ProfilePoints p;
  p.source = "sampled " + curve.name();
  const int n0 = static_cast<int>(std::lround(-lo / step)),
            n1 = static_cast<int>(std::lround(hi / step));
  for (int k = -n0; k <= n1; ++k) {
    p.lateral.push_back(k * step);
    p.vertical.push_back(curve.value(k * step));
  }
  return ProfileCurve::from_points(p);
}

double rel(double x, double ref) {
  return std::abs(x - ref) / std::abs(ref);
}

void print(const char* name, const TaylorCoefficients& t) {
  std::printf(
      "[%s] a01 %.10g a03 %.10g a21 %.10g | b10 %.10g b30 %.10g b12 %.10g | c00 %.10g c20 %.10g "
      "c02 %.10g\n  alpha/omega %.12g kappa %.8g beta_roll %.8g "
      "symmetry-zero max %.2g\n",
      name, t.a01(), t.a03(), t.a21(), t.b10(), t.b30(), t.b12(), t.c00(), t.c20(), t.c02(),
      t.frequency_ratio(), t.kappa(), t.beta_roll(), t.symmetry_zero_size());
}

TEST(Taylor, SeriesScalarArithmetic) {
  using S = BivariateSeries<5>;
  const S x = S::variable(0, 0.3), y = S::variable(1, -0.2);
  // sin² + cos² = 1, sqrt(f)² = f, f/f = 1, to all orders.
  const S f = x * y + 2.0 * x - y * y * y + 1.5;
  const S one = sin(f) * sin(f) + cos(f) * cos(f), root = sqrt(f), ratio = f / f;
  for (int k = 0; k < S::kSize; ++k) {
    EXPECT_NEAR(one[k], k == 0 ? 1.0 : 0.0, 1e-14);
    EXPECT_NEAR((root * root - f)[k], 0.0, 1e-14);
    EXPECT_NEAR(ratio[k], k == 0 ? 1.0 : 0.0, 1e-14);
  }
  // sin(x) about 0.3: coefficient of ψ³ is −cos(0.3)/6.
  EXPECT_NEAR(sin(x).coefficient(3, 0), -std::cos(0.3) / 6, 1e-16);
  EXPECT_NEAR((x * y).coefficient(1, 1), 1.0, 0.0);
}

TEST(Taylor, SeriesRateSolverMatchesRollingRates) {
  for (const auto& g : {paper_polynomials(), cone_on_crown(), s1002_uic60()}) {
    const ContactSolver solver(g);
    const ContactState s = solver.solve(0.002, 4e-5);
    ASSERT_TRUE(s.ok());
    const Rates<double> a = test_support::least_squares_rates(g, s),
                        b = rolling_rates<double>(g, s.yaw, s.roll, s.X);
    EXPECT_NEAR(a.yaw, b.yaw, 1e-15);
    EXPECT_NEAR(a.roll, b.roll, 1e-15);
    EXPECT_NEAR(a.forward, b.forward, 1e-15);
    EXPECT_NEAR(a.lateral, b.lateral, 1e-15);
    EXPECT_NEAR(a.vertical, b.vertical, 1e-15);
  }
}

TEST(Taylor, LinearCoefficientsAndFrequencyMatchClosedForms) {
  struct Case {
    const char* name;
    ContactGeometry g;
    double c2w, c2r;
  };
  const double h = 0.05, r = 0.46, d = 0.75;
  const double crown_c2r = -std::pow(1 + h * h, 1.5) / 0.3;  // z'' of the arc at slope h
  for (const Case& c : {Case{"cone on crown", cone_on_crown(), 0.0, crown_c2r},
                        Case{"paper polynomials", paper_polynomials(), -1.5, -3.5}}) {
    const TaylorCoefficients t = taylor_coefficients(c.g);
    print(c.name, t);
    const double Er = d * c.c2r - h * (1 + h * h), Ew = d * c.c2w - h * (1 + h * h);
    EXPECT_LT(rel(t.a01(), -Er / (Er - Ew)), 1e-12) << c.name;
    EXPECT_LT(rel(t.b10(), h * r / d), 1e-12) << c.name;
    EXPECT_LT(rel(t.c00(), r), 1e-14) << c.name;
    const LinearKinematics lk = linear_kinematics(r, d, h, c.c2w, c.c2r);
    EXPECT_LT(rel(t.frequency_ratio(), lk.frequency_ratio), 1e-10) << c.name;
    EXPECT_LT(rel(t.frequency_ratio(), closed_form_linear_kinematics(c.g).frequency_ratio), 1e-10);
    // Symmetry zeros: round-off relative to the largest coefficients (~1e5 for the polynomials).
    EXPECT_LT(t.symmetry_zero_size(3), 1e-9) << c.name;
    // β in the two normalisations: β_ϑ Θ² = κ A² on the linear orbit.
    const double A = 1e-3, theta = A / t.yaw_per_roll_amplitude();
    EXPECT_NEAR(t.beta_roll() * theta * theta, t.kappa() * A * A, 1e-14);
  }
  EXPECT_NEAR(taylor_coefficients(cone_on_crown()).frequency_ratio(), 0.176859, 5e-7);
}

TEST(Taylor, FifthOrderExtendsThirdOrder) {
  for (const auto& g : {paper_polynomials(), cone_on_crown()}) {
    const TaylorCoefficients t3 = taylor_coefficients(g, 3), t5 = taylor_coefficients(g, 5);
    EXPECT_EQ(t5.order, 5);
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; i + j <= 3; ++j) {
        EXPECT_NEAR(t5.a(i, j), t3.a(i, j), 1e-12 * (1 + std::abs(t3.a(i, j))) + 1e-10);
        EXPECT_NEAR(t5.b(i, j), t3.b(i, j), 1e-12 * (1 + std::abs(t3.b(i, j))) + 1e-10);
        EXPECT_NEAR(t5.c(i, j), t3.c(i, j), 1e-12 * (1 + std::abs(t3.c(i, j))) + 1e-10);
      }
    EXPECT_LT(t5.symmetry_zero_size(5), 1e-9 * std::abs(t5.a(0, 5)) + 1e-9);
  }
  EXPECT_THROW((void)taylor_coefficients(paper_polynomials(), 4), InputError);
}

TEST(Taylor, KlingelLimitOnKnifeEdge) {
  // The knife edge is a crown of radius ρ = 1 µm: c2r ≈ −1/ρ, and the coefficients approach
  // Klingel's with relative corrections of order h(1+h²)/(d |c2r|) ≈ 7e-8 (a01 = −1 − E_w/E_r).
  // Tolerance 1e-6: ten times that correction, far below any other effect.
  const TaylorCoefficients t = taylor_coefficients(knife_edge(), 5);
  print("knife edge", t);
  const double d = 0.75, h = 0.05, r = 0.46, tol = 1e-6;
  EXPECT_LT(rel(t.a01(), -1.0), tol);
  EXPECT_LT(rel(t.a03(), -1.0 / 3), tol);
  EXPECT_LT(rel(t.a21(), 0.5), tol);
  EXPECT_LT(rel(t.a(0, 5), -2.0 / 15), tol);  // −tan ϑ cos ψ to fifth order
  EXPECT_LT(rel(t.a(2, 3), 1.0 / 6), tol);
  EXPECT_LT(rel(t.a(4, 1), -1.0 / 24), tol);
  const double kappa_k =
      (-3 * d * d * h + 7 * d * h * h * r + d * r + 3 * h * r * r) / (16 * d * r);
  EXPECT_LT(rel(t.kappa(), kappa_k), tol);
  EXPECT_LT(rel(t.frequency_ratio(), std::sqrt(h * r / d)), tol);
}

TEST(Taylor, CeresFitAgreesWithAutomaticDifferentiation) {
  // Paper polynomials: the cubic terms are a few 1e-6 of the linear ones within 2 mm; the fit
  // reaches 1e-6 on a 31 × 31 grid with the fifth-order model at 1.5 mm, and better with the
  // seventh-order terms at 2 mm. Cone on crown: nearly linear, so a wide region (15 mm).
  struct Case {
    const char* name;
    ContactGeometry g;
    TaylorFitOptions o;
  };
  for (const Case& c : {Case{"paper, order 5", paper_polynomials(), {1.5e-3, 31, 5}},
                        Case{"paper, order 7", paper_polynomials(), {2e-3, 31, 7}},
                        Case{"cone on crown", cone_on_crown(), {15e-3, 31, 5}},
                        Case{"knife edge", knife_edge(), {10e-3, 31, 5}}}) {
    const TaylorCoefficients ad = taylor_coefficients(c.g, 5);
    const TaylorFit fit = fit_taylor_coefficients(c.g, ad, c.o);
    std::printf(
        "[fit %s] samples %d, yaw range %.3g rad, roll range %.3g rad, rms %.2g, max "
        "relative difference of the cubic coefficients %.2g\n",
        c.name, fit.samples, fit.yaw_range, fit.roll_range, fit.rms_residual,
        fit.max_relative_cubic);
    EXPECT_TRUE(fit.converged);
    EXPECT_EQ(fit.samples, 31 * 31);
    EXPECT_LT(fit.max_relative_cubic, 1e-6) << c.name;
  }
}

// Odd-series coefficients c1, c3 of f(x) = c1 x + c3 x³ + c5 x⁵ + … from f(±h), f(±2h), f(±3h).
std::array<double, 2> odd_coefficients(const std::function<double(double)>& f, double h) {
  Eigen::Matrix3d M;
  Eigen::Vector3d v;
  for (int k = 1; k <= 3; ++k) {
    const double x = k * h;
    M.row(k - 1) << x, x * x * x, std::pow(x, 5);
    v[k - 1] = 0.5 * (f(x) - f(-x));
  }
  const Eigen::Vector3d c = M.partialPivLu().solve(v);
  return {c[0], c[1]};
}
// Even-series coefficients e0, e2 of f(x) = e0 + e2 x² + e4 x⁴ + … from f(0), f(±h), f(±2h).
std::array<double, 2> even_coefficients(const std::function<double(double)>& f, double h) {
  Eigen::Matrix3d M;
  Eigen::Vector3d v;
  for (int k = 0; k <= 2; ++k) {
    const double x = k * h;
    M.row(k) << 1, x * x, std::pow(x, 4);
    v[k] = k == 0 ? f(0.0) : 0.5 * (f(x) + f(-x));
  }
  const Eigen::Vector3d c = M.partialPivLu().solve(v);
  return {c[0], c[1]};
}

TEST(Taylor, FiniteDifferencesOfExactRates) {
  // Polynomial extraction from exact rates along lines (Richardson-type, three step sizes).
  // Tolerances: truncation O(h⁴) relative to the cubic terms and round-off ~1e-17/h³; 1e-4
  // for the coefficients along the axes, 1e-3 for the mixed a21, b12 (nested differences).
  // Steps: a quarter of the region of 1 mm in y for the strongly nonlinear polynomials, of
  // 15 mm for the nearly linear cone on crown (whose cubic terms would drown in round-off).
  for (const auto& [g, lateral] :
       {std::pair{cone_on_crown(), 15e-3}, {paper_polynomials(), 1e-3}}) {
    const TaylorCoefficients t = taylor_coefficients(g);
    const ContactSolver solver(g);
    auto rates = [&](double psi, double theta) {
      ContactState s;
      Rates<double> r{};
      EXPECT_TRUE(exact_rates(solver, psi, theta, s, r));
      return r;
    };
    const double theta_h = lateral / 14.54 / 4, psi_h = theta_h * t.yaw_per_roll_amplitude();
    const auto a = odd_coefficients([&](double v) { return rates(0.0, v).yaw; }, theta_h);
    EXPECT_LT(rel(a[0], t.a01()), 1e-8);
    EXPECT_LT(rel(a[1], t.a03()), 1e-4);
    const auto b = odd_coefficients([&](double u) { return rates(u, 0.0).roll; }, psi_h);
    EXPECT_LT(rel(b[0], t.b10()), 1e-8);
    EXPECT_LT(rel(b[1], t.b30()), 1e-4);
    const auto cp = even_coefficients([&](double u) { return rates(u, 0.0).forward; }, psi_h);
    const auto ct = even_coefficients([&](double v) { return rates(0.0, v).forward; }, theta_h);
    EXPECT_LT(rel(cp[0], t.c00()), 1e-12);
    EXPECT_LT(rel(cp[1], t.c20()), 1e-4);
    EXPECT_LT(rel(ct[1], t.c02()), 1e-4);
    // Mixed: the ϑ-slope of ψ̇ at fixed ψ is a01 + a21 ψ² + …; of ϑ̇'s ψ-slope, b10 + b12 ϑ² + ….
    const double k = theta_h / 20, kp = psi_h / 20;
    const auto a21 = even_coefficients(
        [&](double u) { return (rates(u, k).yaw - rates(u, -k).yaw) / (2 * k); }, psi_h);
    EXPECT_LT(rel(a21[1], t.a21()), 1e-3);
    const auto b12 = even_coefficients(
        [&](double v) { return (rates(kp, v).roll - rates(-kp, v).roll) / (2 * kp); }, theta_h);
    EXPECT_LT(rel(b12[1], t.b12()), 1e-3);
  }
}

TEST(Taylor, SplinesSampledFromAnalyticCurvesReproduceTheCoefficients) {
  // Quintic splines through samples every 0.1 mm: exact for the quartic polynomials, O(step²) in
  // the fourth derivative for the arc. The cone stays a Line: a spline through samples of a
  // straight line has round-off curvature, c4 ~ 1e-18 m / step⁴ ≈ 1e-2 m⁻³ at 0.1 mm, and a03
  // of a cone pair depends on c4w with weight ~1 (measured: 5 % at 0.1 mm, 1e-4 at 0.5 mm) — a
  // limit of sampled data, not of the method.
  const double step = 1e-4;
  const auto paper = paper_polynomials();
  const auto crown = cone_on_crown();
  struct Case {
    const char* name;
    ContactGeometry analytic, spline;
  };
  for (const Case& c :
       {Case{"paper polynomials", paper,
             ContactGeometry::local(0.46, 0.75, sampled(paper.wheel[0].curve(), -0.05, 0.05, step),
                                    sampled(paper.rail[0].curve(), -0.03, 0.03, step))},
        Case{"cone on sampled crown", crown,
             ContactGeometry::local(0.46, 0.75, crown.wheel[0].curve(),
                                    sampled(crown.rail[0].curve(), -0.03, 0.03, step))}}) {
    const TaylorCoefficients a = taylor_coefficients(c.analytic), s = taylor_coefficients(c.spline);
    for (const auto& [x, y] : {std::pair{s.a01(), a.a01()},
                               {s.a03(), a.a03()},
                               {s.a21(), a.a21()},
                               {s.b10(), a.b10()},
                               {s.b30(), a.b30()},
                               {s.b12(), a.b12()},
                               {s.c00(), a.c00()},
                               {s.c20(), a.c20()},
                               {s.c02(), a.c02()}})
      EXPECT_LT(rel(x, y), 1e-5) << c.name;
    EXPECT_LT(rel(s.kappa(), a.kappa()), 1e-5) << c.name;
  }
}

TEST(Taylor, ValidityRadius) {
  // Paper polynomials: the cubic model holds to 1 % over many millimetres (until the rail
  // polynomial's range ends); the cone on a crown is nearly cubic everywhere.
  const auto g = paper_polynomials();
  const TaylorCoefficients t = taylor_coefficients(g);
  const ValidityRadius v = validity_radius(g, t);
  std::printf(
      "[validity paper polynomials] y %.4g mm, yaw amplitude %.4g rad, departure %.3g, %s\n",
      v.lateral * 1e3, v.yaw_amplitude, v.departure, v.message.c_str());
  EXPECT_GT(v.lateral, 5e-3);
  EXPECT_FALSE(v.warning);
  EXPECT_LE(v.departure, 0.01);
  // The cubic model's rates there differ from the exact ones by at most 1 % (checked again).
  const ContactSolver solver(g);
  ContactState s;
  Rates<double> exact{};
  ASSERT_TRUE(exact_rates(solver, v.yaw_amplitude, 0.0, s, exact));
  EXPECT_LT(std::abs(cubic_model_rates(t, v.yaw_amplitude, 0.0).roll - exact.roll),
            0.01 * t.b10() * v.yaw_amplitude);
}

TEST(Taylor, S1002OnUic60At1To40) {
  const auto g = s1002_uic60();
  const TaylorCoefficients t = taylor_coefficients(g, 5);
  print("S1002/UIC60 1:40", t);
  std::printf("  fifth order: a05 %.6g a23 %.6g a41 %.6g b50 %.6g b32 %.6g b14 %.6g\n", t.a(0, 5),
              t.a(2, 3), t.a(4, 1), t.b(5, 0), t.b(3, 2), t.b(1, 4));
  EXPECT_LT(t.a01() * t.b10(), 0.0);
  EXPECT_LT(rel(t.frequency_ratio(), closed_form_linear_kinematics(g).frequency_ratio), 1e-10);
  EXPECT_NEAR(t.c00(), g.r, 1e-14);
  const ValidityRadius v = validity_radius(g, t);
  std::printf("[validity S1002/UIC60] y %.4g mm, yaw amplitude %.4g rad, departure %.3g, %s\n",
              v.lateral * 1e3, v.yaw_amplitude, v.departure, v.message.c_str());
  EXPECT_GT(v.lateral, 0.0);
  EXPECT_TRUE(v.warning);  // the contact jumps at a fraction of a millimetre (model notes)
  const TaylorFit fit = fit_taylor_coefficients(g, t, {0.25 * v.lateral, 31, 5});
  std::printf(
      "[fit S1002/UIC60 within %.3g mm] max relative difference of the cubic coefficients "
      "%.3g, a03 %.6g a21 %.6g b30 %.6g b12 %.6g\n",
      0.25 * v.lateral * 1e3, fit.max_relative_cubic, fit.fitted.a03(), fit.fitted.a21(),
      fit.fitted.b30(), fit.fitted.b12());
  EXPECT_TRUE(fit.converged);
}

}  // namespace

}  // namespace test_taylor
