// wheelset/motion/detail/lu_solve.hpp — the solve with a stored fixed-size LU, unrolled (the
// chord iteration of the integrator's right-hand side).
#pragma once

#include <Eigen/LU>

namespace wheelset {

namespace detail {
// x = A⁻¹ b from the partial-pivoting LU of a fixed-size A (P A = L U, L unit lower): forward
// and back substitution in plain row order (Eigen's PartialPivLU::solve takes its general
// triangular-solve kernels at this size and agrees to ~1e-13 relative), unrolled in full. The
// chord iteration of the right-hand side solves two or three times per call (measurements:
// docs/theory.md, "Cost").
template <int N>
Eigen::Matrix<double, N, 1> lu_solve(const Eigen::PartialPivLU<Eigen::Matrix<double, N, N>>& lu,
                                     const Eigen::Matrix<double, N, 1>& b) {
  const Eigen::Matrix<double, N, N>& m = lu.matrixLU();
  const Eigen::Matrix<double, N, 1> pb = lu.permutationP() * b;
  // On a plain array that stays in registers, every loop unrolled (GCC leaves the triangular
  // loops rolled at -O3, with a load and a store per operation: twice the instructions).
  double x[N];
#pragma GCC unroll 16
  for (int i = 0; i < N; ++i) x[i] = pb[i];
#pragma GCC unroll 16
  for (int i = 1; i < N; ++i)
#pragma GCC unroll 16
    for (int j = 0; j < i; ++j) x[i] -= m(i, j) * x[j];
#pragma GCC unroll 16
  for (int i = N - 1; i >= 0; --i) {
#pragma GCC unroll 16
    for (int j = i + 1; j < N; ++j) x[i] -= m(i, j) * x[j];
    x[i] /= m(i, i);
  }
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(x);
}
}  // namespace detail

}  // namespace wheelset
