// wheelset/contact/equations.hpp — the ten holonomic contact constraints g_i = 0 of eqs. (3)–(4),
// in any scalar type (double, ceres::Jet, the Taylor series of motion/series.hpp).
//
// Per side σ = ±1 (eqs. 1–3): the wheel point in the centred position
//   p̃ = [a sin δ, σ(d + χ), a cos δ],  a = −r + c_w(χ),
// mapped by u(p) = R1(ϑ) R3(ψ) p + (0, y, z) (eq. 2), equals the rail point
//   f_r = [ξ, σ(d + γ), −r + c_r(γ)]                                           (3 equations)
// and the wheel normal n = R1 R3 [σ sin δ, −c_w'(χ), σ cos δ] (∝ ∂χ p̃ × ∂δ p̃) is orthogonal to
// the rail tangents e1 and [0, σ, c_r'(γ)]                                     (2 equations).
// Units: SI. No allocation.
#pragma once

#include <cmath>

#include "wheelset/contact/detail/pose_frame.hpp"
#include "wheelset/contact/geometry.hpp"
#include "wheelset/scalar.hpp"

namespace wheelset {

// The ten residuals of eqs. (3)–(4) for pose (ψ, ϑ, y, z) and contact coordinates, in any scalar.
template <typename T>
Vector10<T> contact_residual(const ContactGeometry& g, const T& psi, const T& theta,
                             const Vector10<T>& X) {
  Vector10<T> F;
  using std::cos;
  using std::sin;
  const detail::PoseFrame<T> pose(psi, theta, X[kLateral], X[kVertical]);
  for (const Side side : kBothSides) {
    const double sigma = lateral_sign(side);
    const T& chi = X[slot(kChi, side)];
    const T& delta = X[slot(kDelta, side)];
    const T& xi = X[slot(kXi, side)];
    const T& gamma = X[slot(kGamma, side)];
    const LocalProfile& w = g.wheel[index(side)];
    const LocalProfile& rl = g.rail[index(side)];
    const T a = T(-g.r) + w.value(chi);
    const T cd = cos(delta), sd = sin(delta);
    // The wheel point p̃ in the track frame (eq. 2).
    const auto wp = pose.map(a * sd, T(sigma) * (T(g.d) + chi), a * cd);
    const int row = residual_row(side);
    F[row + 0] = wp[0] - xi;
    F[row + 1] = wp[1] - T(sigma) * (T(g.d) + gamma);
    F[row + 2] = wp[2] - (T(-g.r) + rl.value(gamma));
    // Normal in the body frame [σ sin δ, −c_w', σ cos δ], rotated.
    const auto n = pose.rotate(T(sigma) * sd, -w.derivative(chi, 1), T(sigma) * cd);
    F[row + 3] = n[0];                                              // n · e1
    F[row + 4] = T(sigma) * n[1] + rl.derivative(gamma, 1) * n[2];  // n · [0, σ, c_r']
  }
  return F;
}

}  // namespace wheelset
