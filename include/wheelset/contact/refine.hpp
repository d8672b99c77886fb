// wheelset/contact/refine.hpp — derivatives of the contact coordinates X with respect to the pose
// by implicit differentiation of eq. (4): Newton steps in a scalar type that carries derivatives
// (ceres::Jet, the Taylor series of motion/series.hpp) from a converged double solution.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include "wheelset/contact/equations.hpp"
#include "wheelset/contact/solver.hpp"

namespace wheelset {

// Newton steps in the scalar type T from a converged double solution, with the Jacobian frozen
// at that solution: each step adds one correct order of derivatives of X with respect to the
// inputs carried by T (yaw and roll as Jets, or the series of motion/series.hpp for higher orders).
// Used for the Taylor coefficients of eq. (6) by implicit differentiation of eq. (4).
template <typename T>
Vector10<T> refine_contact(const ContactSolver& solver, const T& yaw, const T& roll,
                           const ContactState& converged, int steps) {
  Vector10<double> F;
  Eigen::Matrix<double, 10, 10> J;
  solver.evaluate(converged, false, F, J);
  const Eigen::PartialPivLU<Eigen::Matrix<double, 10, 10>> lu(J);
  Vector10<T> X;
  for (int i = 0; i < 10; ++i) X[i] = T(converged.X[i]);
  for (int k = 0; k < steps; ++k) {
    const Vector10<T> R = contact_residual(solver.geometry(), yaw, roll, X);
    // X ← X − J⁻¹ R, applied to every component of the scalar type.
    Vector10<T> correction;
    for (int i = 0; i < 10; ++i) correction[i] = T(0.0);
    const Eigen::Matrix<double, 10, 10> inverse = lu.inverse();
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) correction[i] += T(inverse(i, j)) * R[j];
    for (int i = 0; i < 10; ++i) X[i] -= correction[i];
  }
  return X;
}

}  // namespace wheelset
