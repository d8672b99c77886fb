// wheelset/motion/taylor.hpp — the Taylor coefficients of eq. (6) for any profile pair, by
// automatic differentiation through the implicit contact constraints (eq. 4), the normal form of
// eq. (7) and the frequency–amplitude relation (eq. 8).
//
// Eq. (6), per unit spin rate ω:
//   ψ̇ = Σ a_ij ψ^i ϑ^j,  ϑ̇ = Σ b_ij ψ^i ϑ^j,  ẋ = Σ c_ij ψ^i ϑ^j   (i + j ≤ 3, or ≤ 5)
// The symmetries of the set-up (mirror (ψ, ϑ) → (−ψ, −ϑ), reversibility (ψ, ϑ, t) → (ψ, −ϑ, −t))
// leave a_ij only for i even, j odd; b_ij only for i odd, j even; c_ij only for i, j even: up to
// third order a01, a03, a21, b10, b30, b12, c00, c20, c02. All coefficients are computed and
// stored; the ones symmetry makes zero are reported with their size (symmetry_zero_size()).
//
// Method: a truncated bivariate Taylor-series scalar (BivariateSeries<N>, order N in (ψ, ϑ))
// flows through refine_contact (Newton steps with the Jacobian frozen at the exact solution X = 0
// of the origin; each step adds one correct order, N + 1 steps are taken) and then through the
// rolling-without-slip equations (eq. 5, motion/rates.hpp, branch-free and so valid for the
// series). Nested ceres::Jet cannot be used with the library as it is: contact_residual,
// refine_contact, rolling_rates and the profile curves construct the scalar as T(double), which
// Jet<Jet<double, 2>, 2> does not allow (its constructor takes the inner Jet, explicitly);
// BivariateSeries<N> is constructible from double, so every formula is used unchanged.
//
// Linear frequency (model notes): α² = −a01 b10 ω², with a01 = −E_r/(E_r − E_w), b10 = h r/d,
// E_r = d c2r − h(1+h²), E_w = d c2w − h(1+h²); the corrected eq. (8) is linear_kinematics().
//
// Nonlinear frequency. With A = max|ψ| the yaw amplitude of an orbit,
//   Ω(A) = α (1 + κ A² + O(A⁴)),  κ = (3/8)(b30/b10 − a03 b10/a01²) + (a21 − b12)/(8 a01).
// Two normalisations of the normal form (7), ż = iα(1 + β|z|²) z with z = u + i v:
//  - "yaw" normalisation: u = ψ + O(3), v = (α/b10) ϑ + O(3); then |z| = A and β = κ.
//  - "roll" normalisation: v = ϑ + O(3), u = (b10/α) ψ + O(3); then |z| = Θ = max|ϑ| and, since
//    Θ = (b10/α) A on the linear orbit, α(1 + κA²) = α(1 + κ (α/b10)² Θ²), so
//    β_ϑ = κ (α/b10)² = −κ a01/b10  (Ω = α (1 + β_ϑ Θ²)).
// The linear orbit is the ellipse ψ = A cos τ, ϑ = Θ sin τ with A = √(−a01/b10) Θ.
//
// Also here: the validity radius of the cubic model (lateral amplitude where its rates depart by
// 1 % from the exact ones). The independent least-squares check is in taylor_fit.hpp. Units SI;
// rates per unit ω; angles in rad.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/refine.hpp"
#include "wheelset/contact/solver.hpp"
#include "wheelset/error.hpp"
#include "wheelset/motion/linear.hpp"
#include "wheelset/motion/rates.hpp"
#include "wheelset/motion/series.hpp"

namespace wheelset {

// ---------------------------------------------------------------------------------------------
// The coefficients of eq. (6).

inline constexpr int kMaxTaylorOrder = 5;

struct TaylorCoefficients {
  using Table = std::array<std::array<double, kMaxTaylorOrder + 1>, kMaxTaylorOrder + 1>;
  int order = 3;    // highest total degree i + j computed (3 or 5)
  Table yaw{};      // a_ij: ψ̇/ω = Σ a_ij ψ^i ϑ^j   ([i][j], zero above the order)
  Table roll{};     // b_ij: ϑ̇/ω
  Table forward{};  // c_ij: ẋ/ω
  Table lateral{};  // y(ψ, ϑ) [m], the lateral displacement of the holonomic solution

  double a(int i, int j) const { return at(yaw, i, j); }
  double b(int i, int j) const { return at(roll, i, j); }
  double c(int i, int j) const { return at(forward, i, j); }
  double y(int i, int j) const { return at(lateral, i, j); }
  double a01() const { return a(0, 1); }
  double a03() const { return a(0, 3); }
  double a21() const { return a(2, 1); }
  double b10() const { return b(1, 0); }
  double b30() const { return b(3, 0); }
  double b12() const { return b(1, 2); }
  double c00() const { return c(0, 0); }
  double c20() const { return c(2, 0); }
  double c02() const { return c(0, 2); }

  // Which coefficients symmetry allows (0: ψ̇, 1: ϑ̇, 2: ẋ).
  static bool allowed(int rate, int i, int j) {
    if (rate == 0) return i % 2 == 0 && j % 2 == 1;
    if (rate == 1) return i % 2 == 1 && j % 2 == 0;
    return i % 2 == 0 && j % 2 == 0;
  }
  // Largest |coefficient| among those symmetry makes zero, up to total degree `up_to`.
  double symmetry_zero_size(int up_to = 3) const {
    double worst = 0.0;
    const Table* tables[3] = {&yaw, &roll, &forward};
    for (int rate = 0; rate < 3; ++rate)
      for (int i = 0; i <= up_to; ++i)
        for (int j = 0; i + j <= up_to; ++j)
          if (!allowed(rate, i, j)) worst = std::max(worst, std::abs(at(*tables[rate], i, j)));
    return worst;
  }

  // α/ω = √(−a01 b10) (NaN when a01 b10 ≥ 0: the origin is a saddle, not a centre).
  double frequency_ratio() const {
    const double p = -a01() * b10();
    return p > 0 ? std::sqrt(p) : std::numeric_limits<double>::quiet_NaN();
  }
  // κ of Ω(A) = α (1 + κ A² + O(A⁴)), A = max|ψ| (= β of eq. 7 in the yaw normalisation).
  double kappa() const {
    const double a1 = a01(), b1 = b10();
    return 0.375 * (b30() / b1 - a03() * b1 / (a1 * a1)) + (a21() - b12()) / (8.0 * a1);
  }
  // β of eq. (7) in the roll normalisation v = ϑ + O(3): Ω = α (1 + β_ϑ Θ²), Θ = max|ϑ|.
  double beta_roll() const { return -kappa() * a01() / b10(); }
  // Yaw amplitude over roll amplitude on the linear orbit, A/Θ = √(−a01/b10).
  double yaw_per_roll_amplitude() const { return std::sqrt(-a01() / b10()); }
  // Ω(A)/ω to second order in the yaw amplitude A [rad].
  double frequency_ratio_at(double yaw_amplitude) const {
    return frequency_ratio() * (1.0 + kappa() * yaw_amplitude * yaw_amplitude);
  }

 private:
  static double at(const Table& t, int i, int j) {
    if (i < 0 || j < 0 || i + j > kMaxTaylorOrder) return 0.0;
    return t[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  }
};

// The corrected eq. (8) for the geometry (its h, c2w, c2r at the centred contact, side "+").
inline LinearKinematics closed_form_linear_kinematics(const ContactGeometry& g) {
  const double h = g.wheel[0].derivative(0.0, 1);
  return linear_kinematics(g.r, g.d, h, g.wheel[0].derivative(0.0, 2),
                           g.rail[0].derivative(0.0, 2));
}

namespace detail {
template <int N>
TaylorCoefficients taylor_coefficients_of_order(const ContactGeometry& g) {
  using S = BivariateSeries<N>;
  const ContactSolver solver(g);
  const ContactState origin = solver.solve(0.0, 0.0);
  if (!origin.ok() || origin.X.cwiseAbs().maxCoeff() > 1e-12)
    throw InputError(std::string("Taylor coefficients: the centred contact X = 0 is not a solution "
                                 "of the contact equations (") +
                     to_string(origin.status) + "); is the geometry symmetric and tangent?");
  ContactState exact = origin;
  exact.X.setZero();  // exact by symmetry
  const S psi = S::variable(0), theta = S::variable(1);
  const Vector10<S> X = refine_contact<S>(solver, psi, theta, exact, N + 1);
  const Rates<S> r = rolling_rates<S>(g, psi, theta, X);
  TaylorCoefficients out;
  out.order = N;
  for (int i = 0; i <= N; ++i)
    for (int j = 0; i + j <= N; ++j) {
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      out.yaw[ui][uj] = r.yaw.coefficient(i, j);
      out.roll[ui][uj] = r.roll.coefficient(i, j);
      out.forward[ui][uj] = r.forward.coefficient(i, j);
      out.lateral[ui][uj] = X[kLateral].coefficient(i, j);
    }
  return out;
}
}  // namespace detail

// All coefficients of eq. (6) up to total degree `order` (3 or 5) about the centred contact.
inline TaylorCoefficients taylor_coefficients(const ContactGeometry& g, int order = 3) {
  if (order == 3) return detail::taylor_coefficients_of_order<3>(g);
  if (order == 5) return detail::taylor_coefficients_of_order<5>(g);
  throw InputError("Taylor coefficients: order must be 3 or 5, not " + std::to_string(order));
}

// Exact rates at a pose: solve the contact (warm start `guess`), polish with two Newton steps to
// round-off, then eq. (5). Returns false if the solve fails.
inline bool exact_rates(const ContactSolver& solver, double yaw, double roll, ContactState& state,
                        Rates<double>& rates) {
  state = solver.solve(yaw, roll, state);
  if (!state.ok()) return false;
  state.X = refine_contact<double>(solver, yaw, roll, state, 2);
  rates = rolling_rates(solver.geometry(), state);
  return true;
}

// Rates of the cubic model (6) (all coefficients up to third order).
inline Rates<double> cubic_model_rates(const TaylorCoefficients& t, double yaw, double roll) {
  Rates<double> out{0, 0, 0, 0, 0};
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; i + j <= 3; ++j) {
      const double m = std::pow(yaw, i) * std::pow(roll, j);
      out.yaw += t.a(i, j) * m;
      out.roll += t.b(i, j) * m;
      out.forward += t.c(i, j) * m;
    }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Validity radius of the cubic model: the largest yaw amplitude A such that on the linear orbit
// ψ = A cos τ, ϑ = Θ sin τ (Θ = A √(−b10/a01)) the cubic model's ψ̇ and ϑ̇ depart from the exact
// rates (solver) by at most `tolerance` of their amplitudes |a01| Θ and |b10| A, no contact
// jumps (global check) and the solver succeeds. Reported as the largest |y| of the exact
// solutions on that orbit; `warning` below 1 mm. Geometric growth by 4 from y ≈ 0.1 µm, then
// bisection to 1e-5 relative or 0.1 µm of y (the report prints micrometres). Each trial
// amplitude costs nine contact solves and nine whole-wheel checks: the growth by 1.5 and the
// bisection to 1e-6 of before took about 50 trials on the paper's polynomial pair (its radius
// at 23.85 mm), more time than the orbits of five yaw amplitudes; now about 28.

enum class ValidityLimit {
  kAccuracy,      // the cubic model's rates depart by `tolerance` from the exact ones
  kContactJump,   // a contact point jumps (two-point contact) before that
  kSolverFailed,  // the contact solver fails (not a minimum, no convergence) before that
  kProfileEnd     // the contact reaches the end of a profile's domain before that
};

struct ValidityOptions {
  double tolerance = 0.01;      // relative departure of the rates (1 %)
  double warn_below = 1e-3;     // [m] warn when the radius in y is below this
  int samples_per_quarter = 9;  // poses on the quarter of the linear orbit ellipse
  double max_lateral = 0.02;    // [m] search no further (in the linear estimate of y)
  bool check_jumps = true;      // global check for competing contacts (contact jumps)
};

struct ValidityRadius {
  double lateral = 0.0;       // [m] max |y| on the orbit at the radius (exact solution)
  double yaw_amplitude = 0;   // A [rad]
  double roll_amplitude = 0;  // Θ [rad]
  double departure = 0.0;     // the relative departure reached there (≤ tolerance)
  ValidityLimit limit = ValidityLimit::kAccuracy;
  bool warning = false;  // lateral < warn_below: the cubic model (and κ) is of little use
  std::string message;
};

namespace detail {
// Departure of the cubic rates from the exact ones on the linear orbit ellipse ψ = A cos τ,
// ϑ = Θ sin τ (τ ∈ [0, π/2], enough by the two symmetries), relative to the rate amplitudes
// |a01| Θ and |b10| A. Returns false (and the reason) if a pose fails or a contact jumps.
inline bool orbit_departure(const ContactSolver& solver, const TaylorCoefficients& t, double A,
                            const ValidityOptions& o, double& departure, double& lateral,
                            ValidityLimit& reason) {
  const double theta_amp = A / t.yaw_per_roll_amplitude();
  departure = 0.0;
  lateral = 0.0;
  ContactState state;
  for (int k = 0; k < o.samples_per_quarter; ++k) {
    const double tau = 0.5 * 3.14159265358979323846 * k / (o.samples_per_quarter - 1);
    const double psi = A * std::cos(tau), theta = theta_amp * std::sin(tau);
    Rates<double> exact{};
    if (!exact_rates(solver, psi, theta, state, exact)) {
      reason = state.status == ContactStatus::kOffProfile ? ValidityLimit::kProfileEnd
                                                          : ValidityLimit::kSolverFailed;
      return false;
    }
    if (o.check_jumps) {
      const auto competing = competing_contacts(solver.geometry(), state);
      for (const auto& c : competing)
        if (c.found && c.gap < 0.0) {
          reason = ValidityLimit::kContactJump;
          return false;
        }
    }
    const Rates<double> model = cubic_model_rates(t, psi, theta);
    departure =
        std::max({departure, std::abs(model.yaw - exact.yaw) / (std::abs(t.a01()) * theta_amp),
                  std::abs(model.roll - exact.roll) / (std::abs(t.b10()) * A)});
    lateral = std::max(lateral, std::abs(state.lateral()));
  }
  return true;
}
}  // namespace detail

inline ValidityRadius validity_radius(const ContactGeometry& g, const TaylorCoefficients& t,
                                      const ValidityOptions& o = {}) {
  ValidityRadius out;
  const ContactSolver solver(g);
  const double ratio = t.yaw_per_roll_amplitude();
  if (!(ratio > 0) || !std::isfinite(ratio)) {
    out.warning = true;
    out.message = "a01 b10 >= 0: the centred rolling is not a centre";
    return out;
  }
  // A per metre of y, linear estimate: y ≈ y01 Θ = y01 A / ratio.
  const double dy_dA = std::abs(t.y(0, 1)) / ratio;
  double lo = 1e-7 / dy_dA, hi = lo;  // lo valid, hi not (once found)
  double dep = 0, lat = 0;
  ValidityLimit reason = ValidityLimit::kAccuracy;
  bool bracketed = false;
  while (hi * dy_dA < o.max_lateral) {
    hi = lo * 4.0;
    const bool ok = detail::orbit_departure(solver, t, hi, o, dep, lat, reason);
    if (!ok || dep > o.tolerance) {
      if (ok) reason = ValidityLimit::kAccuracy;
      bracketed = true;
      break;
    }
    lo = hi;
  }
  ValidityLimit limit = reason;
  if (bracketed)
    for (int it = 0; it < 40 && hi - lo > std::max(1e-5 * lo, 1e-7 / dy_dA); ++it) {
      const double mid = 0.5 * (lo + hi);
      const bool ok = detail::orbit_departure(solver, t, mid, o, dep, lat, reason);
      if (ok && dep <= o.tolerance) {
        lo = mid;
      } else {
        hi = mid;
        limit = ok ? ValidityLimit::kAccuracy : reason;
      }
    }
  detail::orbit_departure(solver, t, lo, o, dep, lat, reason);
  out.yaw_amplitude = lo;
  out.roll_amplitude = lo / ratio;
  out.lateral = lat;
  out.departure = dep;
  out.limit = limit;
  out.warning = out.lateral < o.warn_below;
  const char* why = limit == ValidityLimit::kAccuracy      ? "1 % departure of the rates"
                    : limit == ValidityLimit::kContactJump ? "a contact-point jump"
                    : limit == ValidityLimit::kProfileEnd  ? "the end of a profile's domain"
                                                           : "the contact solver failing";
  out.message = bracketed ? std::string("limited by ") + why
                          : "no limit found up to the search bound of " +
                                std::to_string(o.max_lateral * 1e3) + " mm";
  if (out.warning) out.message += " (warning: below 1 mm of y)";
  return out;
}

}  // namespace wheelset
