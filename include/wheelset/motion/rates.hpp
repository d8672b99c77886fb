// wheelset/motion/rates.hpp — rolling without slip at both contact points (eq. 5): the rates.
//
// The wheelset's material velocity v = ẋ_c + Ω × (P − x_c) vanishes at both contact points P±,
// with x_c = (x, y, z) and Ω = ϑ̇ e1 + ψ̇ R1(ϑ) e3 + φ̇ R1(ϑ) R3(ψ) e2 (angular velocity of
// R = R1(ϑ) R3(ψ) R2(φ), eq. 2). With φ̇ = ω these are 6 linear equations of rank 5 in
// (ẋ, ẏ, ż, ψ̇, ϑ̇): the wheelset turns about the line through the two contact points. Their
// solution gives ψ̇ = −f_ψ ω, ϑ̇ = −f_ϑ ω, ẋ = −f_x ω (eq. 5); ẏ and ż agree with differentiating
// the holonomic solution y(ψ, ϑ), z(ψ, ϑ).
//
// One formula, rolling_rates<T>(), used everywhere (the integrator's right-hand side, the
// trajectory, the Taylor coefficients of eq. 6 with the series scalar, the exact rates of the
// fit): subtracting the two velocity conditions gives Ω × D = 0 with D = ρ+ − ρ−, so
// ϑ̇ e1 + ψ̇ a_ψ − λ D = −a_φ, three linear equations in (ϑ̇, ψ̇, λ) solved by Cramer's rule; then
// the centre's velocity is −Ω × ρ+. It is branch-free (no pivoting), so it works for any scalar
// type whose value part gives a nonzero determinant (D is never parallel to the yaw axis: the
// contact points are ±(d + γ) apart laterally). rolling_rates_residual() checks the six
// equations themselves at a solution (the tests use it, and a least-squares solve of the 6 × 5
// system, as independent checks).
// Rates are per unit spin rate ω (set ω = 1). Any scalar type. No allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "wheelset/contact/geometry.hpp"
#include "wheelset/contact/solver.hpp"

namespace wheelset {

template <typename T>
struct Rates {
  T yaw;       // ψ̇ / ω
  T roll;      // ϑ̇ / ω
  T forward;   // ẋ / ω  (≈ r)
  T lateral;   // ẏ / ω
  T vertical;  // ż / ω
};

// The lever arms ρ± = P± − x_c from the wheelset centre to the contact points, by index(Side)
// (the "+" side, Side::kLeft, first). The contact points are the rail points P± = [ξ±, ±(d + γ±),
// −r + c_r(γ±)] relative to x = 0 (x is absorbed in ξ).
template <typename T>
std::array<std::array<T, 3>, 2> lever_arms(const ContactGeometry& g, const Vector10<T>& X) {
  std::array<std::array<T, 3>, 2> rho;
  for (const Side side : kBothSides) {
    const double sigma = lateral_sign(side);
    const T gamma = X[slot(kGamma, side)];
    auto& r = rho[index(side)];
    r[0] = X[slot(kXi, side)];
    r[1] = T(sigma) * (T(g.d) + gamma) - X[kLateral];
    r[2] = T(-g.r) + g.rail[index(side)].value(gamma) - X[kVertical];
  }
  return rho;
}

// Rates for the pose (ψ, ϑ) whose contact coordinates X solve eqs. (3)–(4).
template <typename T>
Rates<T> rolling_rates(const ContactGeometry& g, const T& psi, const T& theta,
                       const Vector10<T>& X) {
  using std::cos;
  using std::sin;
  const T ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
  const T ay[3] = {T(0.0), -st, ct};        // yaw axis R1 e3
  const T as[3] = {-sp, ct * cp, st * cp};  // spin axis R1 R3 e2
  const auto rho = lever_arms(g, X);
  const T D[3] = {rho[0][0] - rho[1][0], rho[0][1] - rho[1][1], rho[0][2] - rho[1][2]};
  // Columns e1, a_y, −D; right-hand side −a_s. det = e1 · (a_y × (−D)) = −(a_y1 D2 − a_y2 D1).
  const T det = -(ay[1] * D[2] - ay[2] * D[1]);
  const T b[3] = {-as[0], -as[1], -as[2]};
  // Cramer: ϑ̇ = b · (a_y × (−D)) / det, ψ̇ = e1 · (b × (−D)) / det (λ is not needed).
  const T c1[3] = {-(ay[1] * D[2] - ay[2] * D[1]), -(ay[2] * D[0] - ay[0] * D[2]),
                   -(ay[0] * D[1] - ay[1] * D[0])};
  const T roll = (b[0] * c1[0] + b[1] * c1[1] + b[2] * c1[2]) / det;
  const T yaw = -(b[1] * D[2] - b[2] * D[1]) / det;
  const T omega[3] = {roll + as[0], yaw * ay[1] + as[1], yaw * ay[2] + as[2]};
  // v_c = −Ω × ρ+.
  const auto& r = rho[0];
  const T vx = -(omega[1] * r[2] - omega[2] * r[1]), vy = -(omega[2] * r[0] - omega[0] * r[2]),
          vz = -(omega[0] * r[1] - omega[1] * r[0]);
  return {yaw, roll, vx, vy, vz};
}

// Rates at a solved contact state (double).
inline Rates<double> rolling_rates(const ContactGeometry& g, const ContactState& s) {
  return rolling_rates<double>(g, s.yaw, s.roll, s.X);
}

// The largest component of the wheelset's material velocity v = ẋ_c + Ω × ρ at either contact
// point for the rates `r` (all six equations of eq. 5, not only the ones the formula solves):
// zero when the rates and the contact state are exact.
inline double rolling_rates_residual(const ContactGeometry& g, const ContactState& s,
                                     const Rates<double>& r) {
  const double ct = std::cos(s.roll), st = std::sin(s.roll), cp = std::cos(s.yaw),
               sp = std::sin(s.yaw);
  const double omega[3] = {r.roll - sp, r.yaw * -st + ct * cp, r.yaw * ct + st * cp};
  const double vc[3] = {r.forward, r.lateral, r.vertical};
  double worst = 0.0;
  for (const auto& rho : lever_arms(g, s.X)) {
    const double cross[3] = {omega[1] * rho[2] - omega[2] * rho[1],
                             omega[2] * rho[0] - omega[0] * rho[2],
                             omega[0] * rho[1] - omega[1] * rho[0]};
    for (int i = 0; i < 3; ++i) worst = std::max(worst, std::abs(vc[i] + cross[i]));
  }
  return worst;
}

}  // namespace wheelset
