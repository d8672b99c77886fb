// wheelset/motion/rates.hpp — rolling without slip at both contact points (eq. 5): the rates.
//
// The wheelset's material velocity v = ẋ_c + Ω × (P − x_c) vanishes at both contact points P±,
// with x_c = (x, y, z) and Ω = ϑ̇ e1 + ψ̇ R1(ϑ) e3 + φ̇ R1(ϑ) R3(ψ) e2 (angular velocity of
// R = R1(ϑ) R3(ψ) R2(φ), eq. 2). With φ̇ = ω these are 6 linear equations of rank 5 in
// (ẋ, ẏ, ż, ψ̇, ϑ̇): the wheelset turns about the line through the two contact points. Their
// solution gives ψ̇ = −f_ψ ω, ϑ̇ = −f_ϑ ω, ẋ = −f_x ω (eq. 5); ẏ and ż agree with differentiating
// the holonomic solution y(ψ, ϑ), z(ψ, ϑ).
// Rates are per unit spin rate ω (set ω = 1). Templated on the scalar type (ceres::Jet for the
// Taylor coefficients of eq. 6). No allocation.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/QR>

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

// Rates for the pose (ψ, ϑ) whose contact coordinates X solve eqs. (3)–(4). The contact points
// are the rail points P± = [ξ±, ±(d + γ±), −r + c_r(γ±)] relative to x = 0 (x is absorbed in ξ).
template <typename T>
Rates<T> rolling_rates(const ContactGeometry& g, const T& psi, const T& theta,
                       const Vector10<T>& X) {
  using std::cos;
  using std::sin;
  const T ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
  // Axes of Ω: ψ̇ about R1 e3, φ̇ about R1 R3 e2.
  const Eigen::Matrix<T, 3, 1> yaw_axis(T(0.0), -st, ct);
  const Eigen::Matrix<T, 3, 1> spin_axis(-sp, ct * cp, st * cp);
  const Eigen::Matrix<T, 3, 1> e1(T(1.0), T(0.0), T(0.0));
  Eigen::Matrix<T, 6, 5> A;
  Eigen::Matrix<T, 6, 1> b;
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    const T gamma = X[kGamma + side];
    const Eigen::Matrix<T, 3, 1> rho(
        X[kXi + side], T(sigma) * (T(g.d) + gamma) - X[kLateral],
        T(-g.r) + g.rail[static_cast<std::size_t>(side)].value(gamma) - X[kVertical]);
    const Eigen::Matrix<T, 3, 1> by_yaw = yaw_axis.cross(rho), by_roll = e1.cross(rho),
                                 by_spin = spin_axis.cross(rho);
    for (int i = 0; i < 3; ++i) {
      const int row = 3 * side + i;
      for (int j = 0; j < 3; ++j) A(row, j) = T(i == j ? 1.0 : 0.0);  // ẋ, ẏ, ż
      A(row, 3) = by_yaw[i];
      A(row, 4) = by_roll[i];
      b[row] = -by_spin[i];  // ω = 1
    }
  }
  // Consistent system of rank 5: the least-squares solution is the exact one.
  const Eigen::Matrix<T, 5, 1> u = A.colPivHouseholderQr().solve(b);
  return {u[3], u[4], u[0], u[1], u[2]};
}

// Rates at a solved contact state (double).
inline Rates<double> rolling_rates(const ContactGeometry& g, const ContactState& s) {
  return rolling_rates<double>(g, s.yaw, s.roll, s.X);
}

// Residual of the six velocity equations at the returned rates (a consistency check: zero when
// the contact state is exact).
inline double rolling_rates_residual(const ContactGeometry& g, const ContactState& s,
                                     const Rates<double>& r) {
  const double ct = std::cos(s.roll), st = std::sin(s.roll), cp = std::cos(s.yaw),
               sp = std::sin(s.yaw);
  const Eigen::Vector3d omega = r.roll * Eigen::Vector3d(1, 0, 0) +
                                r.yaw * Eigen::Vector3d(0, -st, ct) +
                                Eigen::Vector3d(-sp, ct * cp, st * cp);
  double worst = 0.0;
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d rho(
        s.xi(side), sigma * (g.d + s.gamma(side)) - s.lateral(),
        -g.r + g.rail[static_cast<std::size_t>(side)].value(s.gamma(side)) - s.vertical());
    const Eigen::Vector3d v = Eigen::Vector3d(r.forward, r.lateral, r.vertical) + omega.cross(rho);
    worst = std::max(worst, v.cwiseAbs().maxCoeff());
  }
  return worst;
}

// The rates of eq. (5) in closed form. Rolling without slip at both contact points P± means that
// the angular velocity Ω = ϑ̇ e1 + ψ̇ R1(ϑ) e3 + ω R1(ϑ) R3(ψ) e2 is parallel to D = P+ − P−:
// ϑ̇ e1 + ψ̇ a_ψ − λ D = −a_φ, three linear equations in (ϑ̇, ψ̇, λ), solved by Cramer's rule; then
// the centre's velocity is −Ω × (P+ − x_c). The same solution as rolling_rates() (a 6 × 5
// least-squares solve of the same equations, kinematics.hpp; the tests compare them), about ten
// times cheaper. Per unit ω; any scalar.
template <typename T>
Rates<T> axis_rates(const ContactGeometry& g, const T& psi, const T& theta, const Vector10<T>& X) {
  using std::cos;
  using std::sin;
  const T ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
  const T ay[3] = {T(0.0), -st, ct};        // yaw axis R1 e3
  const T as[3] = {-sp, ct * cp, st * cp};  // spin axis R1 R3 e2
  T rho[2][3];                              // P − x_c per side
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    const T gamma = X[kGamma + side];
    rho[side][0] = X[kXi + side];
    rho[side][1] = T(sigma) * (T(g.d) + gamma) - X[kLateral];
    rho[side][2] = T(-g.r) + g.rail[static_cast<std::size_t>(side)].value(gamma) - X[kVertical];
  }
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
  const T* r = rho[0];
  const T vx = -(omega[1] * r[2] - omega[2] * r[1]), vy = -(omega[2] * r[0] - omega[0] * r[2]),
          vz = -(omega[0] * r[1] - omega[1] * r[0]);
  return {yaw, roll, vx, vy, vz};
}

// ---------------------------------------------------------------------------------------------
// The rates of eq. (5) by a branch-free elimination (any scalar, including BivariateSeries).
// Subtracting the two contact conditions v(P±) = ẋ_c + Ω × ρ± = 0 gives Ω × Δ = 0 with
// Δ = ρ+ − ρ−: Ω = ϑ̇ e1 + ψ̇ a + s (a the yaw axis, s the spin axis, φ̇ = 1) is parallel to Δ.
// The three equations ϑ̇ (e1 × Δ) + ψ̇ (a × Δ) = −s × Δ have rank 2; their normal equations
// (2×2, Cramer) give ϑ̇, ψ̇ exactly for a consistent system; then ẋ_c = −Ω × ρ+. The same solution
// as rolling_rates() (which uses QR on the 6×5 system).
template <typename T>
Rates<T> rolling_rates_series(const ContactGeometry& g, const T& psi, const T& theta,
                              const Vector10<T>& X) {
  using V = std::array<T, 3>;
  auto cross = [](const V& u, const V& v) {
    return V{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  };
  auto dot = [](const V& u, const V& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  const T ct = cos(theta), st = sin(theta), cp = cos(psi), sp = sin(psi);
  const V yaw_axis{T(0.0), -st, ct}, spin_axis{-sp, ct * cp, st * cp}, e1{T(1.0), T(0.0), T(0.0)};
  std::array<V, 2> rho;
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    const T& gamma = X[kGamma + side];
    rho[static_cast<std::size_t>(side)] =
        V{X[kXi + side], T(sigma) * (T(g.d) + gamma) - X[kLateral],
          T(-g.r) + g.rail[static_cast<std::size_t>(side)].value(gamma) - X[kVertical]};
  }
  const V delta{rho[0][0] - rho[1][0], rho[0][1] - rho[1][1], rho[0][2] - rho[1][2]};
  const V m1 = cross(e1, delta), m2 = cross(yaw_axis, delta), s = cross(spin_axis, delta);
  const T m11 = dot(m1, m1), m12 = dot(m1, m2), m22 = dot(m2, m2);
  const T r1 = -dot(m1, s), r2 = -dot(m2, s);
  const T det = m11 * m22 - m12 * m12;
  const T roll_rate = (r1 * m22 - r2 * m12) / det, yaw_rate = (m11 * r2 - m12 * r1) / det;
  V omega;
  for (std::size_t i = 0; i < 3; ++i)
    omega[i] = roll_rate * e1[i] + yaw_rate * yaw_axis[i] + spin_axis[i];
  const V w = cross(omega, rho[0]);
  return {yaw_rate, roll_rate, -w[0], -w[1], -w[2]};
}

}  // namespace wheelset
