// wheelset/motion/detail/lu_solve.hpp — the solve with a stored fixed-size LU, unrolled (the
// chord iteration of the integrator's right-hand side).
#pragma once

#include <Eigen/LU>

namespace wheelset {

namespace detail {
// x = A⁻¹ b from the partial-pivoting LU of a fixed-size A (P A = L U, L unit lower): the same
// arithmetic as Eigen's PartialPivLU::solve, written out so that the compiler unrolls it (Eigen
// takes its general triangular-solve kernels at this size). The chord iteration of the
// right-hand side solves two or three times per call (measurements: docs/theory.md, "Cost").
template <int N>
Eigen::Matrix<double, N, 1> lu_solve(const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>>& lu,
                                     const Eigen::Matrix<double, N, 1>& b) {
  const Eigen::Matrix<double, N, N>& m = lu.matrixLU();
  Eigen::Matrix<double, N, 1> x = lu.permutationP() * b;
  for (int i = 1; i < N; ++i)
    for (int j = 0; j < i; ++j) x[i] -= m(i, j) * x[j];
  for (int i = N - 1; i >= 0; --i) {
    for (int j = i + 1; j < N; ++j) x[i] -= m(i, j) * x[j];
    x[i] /= m(i, i);
  }
  return x;
}
}  // namespace detail

}  // namespace wheelset
