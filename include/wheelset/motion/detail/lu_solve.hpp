// wheelset/motion/detail/lu_solve.hpp — a fixed-size LU for repeated solves, unrolled (the chord
// iteration of the integrator's right-hand side).
#pragma once

#include <Eigen/LU>

namespace wheelset {

namespace detail {
// The partial-pivoting LU of a fixed-size A (P A = L U, L unit lower, Eigen's PartialPivLU)
// with what its solves need at hand: the reciprocals of U's diagonal and the permutation as row
// indices. solve() is forward and back substitution on a plain array, unrolled in full (GCC
// leaves the triangular loops rolled at -O3, with a load and a store per operation), in the
// order that keeps the latency chain short: each unknown enters its successors' sums last and
// is scaled by a multiplication, not a division (a solve is latency-bound: 10 dependent
// divisions were half its time). It agrees with PartialPivLU::solve to ~1e-13 relative. The
// chord iteration of the right-hand side solves two or three times per call (measurements:
// docs/theory.md, "Cost").
template <int N>
class LuFactors {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;

  void compute(const Matrix& a) {
    lu_.compute(a);
    const Matrix& m = lu_.matrixLU();
    for (int i = 0; i < N; ++i) inverse_diagonal_[i] = 1.0 / m(i, i);
    // P b puts b_i at row indices(i).
    const auto& p = lu_.permutationP().indices();
    for (int i = 0; i < N; ++i) source_row_[p[i]] = i;
  }
  const Eigen::PartialPivLU<Matrix>& lu() const { return lu_; }

  // x = A⁻¹ b.
  Vector solve(const Vector& b) const {
    const Matrix& m = lu_.matrixLU();
    double x[N];
#pragma GCC unroll 16
    for (int i = 0; i < N; ++i) x[i] = b[source_row_[i]];
#pragma GCC unroll 16
    for (int i = 1; i < N; ++i)
#pragma GCC unroll 16
      for (int j = 0; j < i; ++j) x[i] -= m(i, j) * x[j];
#pragma GCC unroll 16
    for (int i = N - 1; i >= 0; --i) {
#pragma GCC unroll 16
      for (int j = N - 1; j > i; --j) x[i] -= m(i, j) * x[j];
      x[i] *= inverse_diagonal_[i];
    }
    return Eigen::Map<const Vector>(x);
  }

 private:
  Eigen::PartialPivLU<Matrix> lu_;
  double inverse_diagonal_[N] = {};
  int source_row_[N] = {};
};
}  // namespace detail

}  // namespace wheelset
