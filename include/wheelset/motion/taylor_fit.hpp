// wheelset/motion/taylor_fit.hpp — a least-squares fit (Ceres) of model (6) with fifth-order terms
// to exact rates at solved poses: an independent check of the automatic-differentiation
// coefficients of taylor.hpp. Kept apart from taylor.hpp so that only its users compile
// ceres/ceres.h. Units SI; rates per unit ω; angles in rad.
#pragma once

#include <ceres/ceres.h>

#include <array>
#include <cmath>
#include <vector>

#include "wheelset/contact/solver.hpp"
#include "wheelset/error.hpp"
#include "wheelset/motion/rates.hpp"
#include "wheelset/motion/taylor.hpp"

namespace wheelset {

// ---------------------------------------------------------------------------------------------
// Least-squares fit of model (6) with fifth-order terms (the symmetry-allowed ones; optionally
// seventh-order ones too) to exact rates at solved poses, with ceres::AutoDiffCostFunction: an
// independent check of the AD coefficients. The samples fill the rectangle |ψ| ≤ A, |ϑ| ≤ Θ
// with Θ = lateral_amplitude/|∂y/∂ϑ| and A = √(−a01/b10) Θ (the shape of the linear orbit).
// The fit is linear in the coefficients; it is posed in the scaled variables p = ψ/A, q = ϑ/Θ
// (a well-conditioned design matrix) and scaled back. The accuracy of the cubic coefficients is
// limited by the neglected higher orders (large regions), by the round-off of the exact rates,
// ~1e-17 absolute (small regions), and by aliasing on coarse grids (31 × 31 by default): choose
// the region per pair (tests: 1.5–2 mm for the paper's polynomials, 10–15 mm for a cone on a
// crown, a tenth of the validity radius for spline profiles).

struct TaylorFitOptions {
  double lateral_amplitude = 1e-3;  // [m] half-width of the sampled region in y (via ∂y/∂ϑ)
  int grid = 31;                    // samples per axis (odd: includes the axes)
  int order = 5;                    // highest total degree fitted: 5 (eq. 6 + fifth order) or 7
};

struct TaylorFit {
  TaylorCoefficients fitted;  // order 5; symmetry-forbidden entries are 0 (not fitted)
  double yaw_range = 0.0;     // A [rad]: ψ ∈ [−A, A]
  double roll_range = 0.0;    // Θ [rad]
  double max_relative_cubic =
      0;  // max |fit − AD|/|AD| over a01, a03, a21, b10, b30, b12, c00, c20, c02
  double rms_residual = 0.0;  // rms of the fit residuals relative to the rate amplitudes
  int samples = 0;
  bool converged = false;
};

namespace detail {
// The allowed monomials (i, j) of each rate up to total degree `order`.
inline std::vector<std::array<int, 2>> allowed_monomials(int rate, int order) {
  std::vector<std::array<int, 2>> out;
  for (int n = 0; n <= order; ++n)
    for (int j = 0; j <= n; ++j)
      if (TaylorCoefficients::allowed(rate, n - j, j)) out.push_back({n - j, j});
  return out;
}

// One rate sample: (model − exact)/scale, the model Σ θ_k p^i_k q^j_k in scaled variables.
template <int K>
struct RateSampleResidual {
  std::array<double, K> basis;  // p^i_k q^j_k
  double value, scale;
  template <typename T>
  bool operator()(const T* const coefficients, T* residual) const {
    T model(0.0);
    for (int k = 0; k < K; ++k) model += coefficients[k] * basis[static_cast<std::size_t>(k)];
    residual[0] = (model - T(value)) / scale;
    return true;
  }
};

template <int K>
void add_rate_samples(ceres::Problem& problem, const std::vector<std::array<int, 2>>& monomials,
                      const std::vector<std::array<double, 5>>& samples, int rate, double scale,
                      double* parameters) {
  for (const auto& s : samples) {
    auto* functor = new RateSampleResidual<K>{};
    for (int k = 0; k < K; ++k)
      functor->basis[static_cast<std::size_t>(k)] =
          std::pow(s[0], monomials[static_cast<std::size_t>(k)][0]) *
          std::pow(s[1], monomials[static_cast<std::size_t>(k)][1]);
    functor->value = s[static_cast<std::size_t>(2 + rate)];
    functor->scale = scale;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RateSampleResidual<K>, 1, K>(functor),
                             nullptr, parameters);
  }
}
}  // namespace detail

inline TaylorFit fit_taylor_coefficients(const ContactGeometry& g, const TaylorCoefficients& ad,
                                         const TaylorFitOptions& o = {}) {
  if (o.order != 5 && o.order != 7) throw InputError("Taylor fit: order must be 5 or 7");
  TaylorFit fit;
  const double dy_droll = std::abs(ad.y(0, 1)) > 0 ? std::abs(ad.y(0, 1)) : 1.0;
  fit.roll_range = o.lateral_amplitude / dy_droll;
  fit.yaw_range = std::sqrt(std::abs(ad.a01() / ad.b10())) * fit.roll_range;
  const ContactSolver solver(g);
  std::vector<std::array<double, 5>> samples;  // p, q, ψ̇, ϑ̇, ẋ
  ContactState state;
  for (int k = 0; k < o.grid; ++k) {
    const double p = -1.0 + 2.0 * k / (o.grid - 1);
    for (int l = 0; l < o.grid; ++l) {
      const double q = -1.0 + 2.0 * l / (o.grid - 1);
      Rates<double> r{};
      if (!exact_rates(solver, p * fit.yaw_range, q * fit.roll_range, state, r)) {
        state = ContactState{};
        continue;
      }
      samples.push_back({p, q, r.yaw, r.roll, r.forward});
    }
  }
  fit.samples = static_cast<int>(samples.size());
  const double scales[3] = {std::abs(ad.a01()) * fit.roll_range, std::abs(ad.b10()) * fit.yaw_range,
                            std::abs(ad.c00())};
  std::array<std::vector<std::array<int, 2>>, 3> monomials;
  std::array<std::array<double, 10>, 3> parameters{};
  ceres::Problem problem;
  for (int rate = 0; rate < 3; ++rate) {
    const auto u = static_cast<std::size_t>(rate);
    monomials[u] = detail::allowed_monomials(rate, o.order);
    if (o.order == 5)
      detail::add_rate_samples<6>(problem, monomials[u], samples, rate, scales[rate],
                                  parameters[u].data());
    else
      detail::add_rate_samples<10>(problem, monomials[u], samples, rate, scales[rate],
                                   parameters[u].data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.function_tolerance = 1e-20;
  options.gradient_tolerance = 1e-30;
  options.parameter_tolerance = 1e-20;
  options.max_num_iterations = 50;
  // The problem is linear: a huge trust region makes the first Levenberg–Marquardt step the
  // Gauss–Newton (least-squares) solution.
  options.initial_trust_region_radius = 1e30;
  options.max_trust_region_radius = 1e32;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  fit.converged = summary.IsSolutionUsable();
  fit.rms_residual = std::sqrt(2.0 * summary.final_cost / std::max(1, 3 * fit.samples));
  fit.fitted.order = 5;
  TaylorCoefficients::Table* tables[3] = {&fit.fitted.yaw, &fit.fitted.roll, &fit.fitted.forward};
  for (int rate = 0; rate < 3; ++rate) {
    const auto& m = monomials[static_cast<std::size_t>(rate)];
    for (std::size_t k = 0; k < m.size(); ++k) {
      if (m[k][0] + m[k][1] > kMaxTaylorOrder) continue;  // seventh order: not stored
      (*tables[rate])[static_cast<std::size_t>(m[k][0])][static_cast<std::size_t>(m[k][1])] =
          parameters[static_cast<std::size_t>(rate)][k] /
          (std::pow(fit.yaw_range, m[k][0]) * std::pow(fit.roll_range, m[k][1]));
    }
  }
  auto rel = [](double x, double ref) { return std::abs(x - ref) / std::abs(ref); };
  const TaylorCoefficients& f = fit.fitted;
  fit.max_relative_cubic =
      std::max({rel(f.a01(), ad.a01()), rel(f.a03(), ad.a03()), rel(f.a21(), ad.a21()),
                rel(f.b10(), ad.b10()), rel(f.b30(), ad.b30()), rel(f.b12(), ad.b12()),
                rel(f.c00(), ad.c00()), rel(f.c20(), ad.c20()), rel(f.c02(), ad.c02())});
  return fit;
}

}  // namespace wheelset
