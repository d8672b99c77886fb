// wheelset/motion/detail/jacobian_lu.hpp — the LU of the contact Jacobian by its structure (the
// chord iteration of the integrator's right-hand side, motion/integrator.hpp).
//
// In the ten equations of contact/equations.hpp the rail coordinates of each side enter few rows:
// ξ± only its side's first position row (F = w_x − ξ, coefficient −1) and γ± its side's rows
// but the first, with the coefficient −σ in the lateral position row (F = w_y − σ(d + γ)).
// Eliminating ξ± and γ± with those exact pivots (of magnitude one) leaves a 6 × 6 system in
// (y or ϑ, z, χ±, δ±), the slots 0 … 5 of X, factorised with partial pivoting. The solve then
// costs about half the dense 10 × 10 one, the factorisation a third. A Jacobian without that
// structure (checked entry by entry) is factorised densely instead, so the result is always
// J⁻¹ F.
#pragma once

#include <Eigen/LU>
#include <cmath>

#include "wheelset/contact/geometry.hpp"
#include "wheelset/motion/detail/lu_solve.hpp"

namespace wheelset {

namespace detail {

class ContactJacobianLU {
 public:
  using Matrix10 = Eigen::Matrix<double, 10, 10>;

  // Factorises J. True if by the structure (false: densely).
  bool compute(const Matrix10& J) {
    structured_ = has_structure(J);
    if (!structured_) {
      dense_.compute(J);
      return false;
    }
    J_ = J;
    Eigen::Matrix<double, 6, 6> S;
    for (const Side side : kBothSides) {
      const int r = residual_row(side), gamma = slot(kGamma, side);
      const int k = index(side);
      inverse_xi_[k] = 1.0 / J(r, slot(kXi, side));
      inverse_gamma_[k] = 1.0 / J(r + 1, gamma);
      for (int b = 0; b < 3; ++b) {  // rows r+2 … r+4: γ eliminated with row r+1
        const int i = r + 2 + b;
        const double m = J(i, gamma) * inverse_gamma_[k];
        multiplier_[3 * k + b] = m;
        for (int j = 0; j < 6; ++j) S(3 * k + b, j) = J(i, j) - m * J(r + 1, j);
      }
    }
    reduced_.compute(S);
    return true;
  }

  Vector10<double> solve(const Vector10<double>& F) const {
    if (!structured_) return lu_solve(dense_, F);
    Eigen::Matrix<double, 6, 1> b;
    for (const Side side : kBothSides) {
      const int r = residual_row(side), k = index(side);
      for (int i = 0; i < 3; ++i) b[3 * k + i] = F[r + 2 + i] - multiplier_[3 * k + i] * F[r + 1];
    }
    const Eigen::Matrix<double, 6, 1> kept = lu_solve(reduced_, b);
    Vector10<double> x;
    x.head<6>() = kept;
    for (const Side side : kBothSides) {
      const int r = residual_row(side), k = index(side);
      double xi = F[r], gamma = F[r + 1];
      for (int j = 0; j < 6; ++j) {
        xi -= J_(r, j) * kept[j];
        gamma -= J_(r + 1, j) * kept[j];
      }
      x[slot(kXi, side)] = xi * inverse_xi_[k];
      x[slot(kGamma, side)] = gamma * inverse_gamma_[k];
    }
    return x;
  }

  // The structure compute() uses: ξ of each side only in its first row, γ only in its own rows
  // but the first, both pivots nonzero (and finite).
  static bool has_structure(const Matrix10& J) {
    for (const Side side : kBothSides) {
      const int r = residual_row(side), xi = slot(kXi, side), gamma = slot(kGamma, side);
      for (int i = 0; i < 10; ++i) {
        if (i != r && J(i, xi) != 0.0) return false;
        if ((i < r + 1 || i > r + 4) && J(i, gamma) != 0.0) return false;
      }
      if (!(std::abs(J(r, xi)) > 0.0) || !(std::abs(J(r + 1, gamma)) > 0.0)) return false;
      if (!std::isfinite(J(r, xi)) || !std::isfinite(J(r + 1, gamma))) return false;
    }
    return true;
  }

 private:
  bool structured_ = false;
  Matrix10 J_ = Matrix10::Zero();
  double inverse_xi_[2] = {}, inverse_gamma_[2] = {}, multiplier_[6] = {};
  Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>> reduced_;
  Eigen::PartialPivLU<Matrix10> dense_;
};

}  // namespace detail

}  // namespace wheelset
