// An independent second method for the rates of eq. (5), for the tests only: the six velocity
// equations v(P±) = ẋ_c + Ω × ρ± = 0, in the unknowns (ẋ, ẏ, ż, ψ̇, ϑ̇) with φ̇ = 1, assembled
// as a 6 × 5 system of rank 5 and solved by column-pivoting Householder QR (the least-squares
// solution of a consistent system is the exact one). The library's rolling_rates() solves a
// reduced 3 × 3 system by Cramer's rule instead.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <cmath>
#include <cstddef>

#include "wheelset/contact/solver.hpp"
#include "wheelset/motion/rates.hpp"

namespace wheelset::test_support {

inline Rates<double> least_squares_rates(const ContactGeometry& g, const ContactState& s) {
  const double ct = std::cos(s.roll), st = std::sin(s.roll), cp = std::cos(s.yaw),
               sp = std::sin(s.yaw);
  const Eigen::Vector3d yaw_axis(0.0, -st, ct), spin_axis(-sp, ct * cp, st * cp), e1(1.0, 0.0, 0.0);
  Eigen::Matrix<double, 6, 5> A;
  Eigen::Matrix<double, 6, 1> b;
  for (const Side side : kBothSides) {
    const double sigma = lateral_sign(side);
    const Eigen::Vector3d rho(s.xi(side), sigma * (g.d + s.gamma(side)) - s.lateral(),
                              -g.r + g.rail[index(side)].value(s.gamma(side)) - s.vertical());
    const Eigen::Vector3d by_yaw = yaw_axis.cross(rho), by_roll = e1.cross(rho),
                          by_spin = spin_axis.cross(rho);
    for (int i = 0; i < 3; ++i) {
      const int row = 3 * static_cast<int>(index(side)) + i;
      for (int j = 0; j < 3; ++j) A(row, j) = i == j ? 1.0 : 0.0;  // ẋ, ẏ, ż
      A(row, 3) = by_yaw[i];
      A(row, 4) = by_roll[i];
      b[row] = -by_spin[i];
    }
  }
  const Eigen::Matrix<double, 5, 1> u = A.colPivHouseholderQr().solve(b);
  return {u[3], u[4], u[0], u[1], u[2]};
}

}  // namespace wheelset::test_support
