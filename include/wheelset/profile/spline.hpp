// wheelset/profile/spline.hpp — QuinticSpline: the C4 quintic interpolating spline of sampled
// profile points (not-a-knot ends), optionally split at curvature breaks and optionally after a
// penalised-least-squares (Whittaker) smoothing with a filter wavelength.
//
// Evaluation is a template on the scalar type (ceres::Jet, the Taylor series of motion/): the
// segment is chosen from the value part (value_of), the polynomial is evaluated in the scalar
// type. Units: SI (metres). Evaluation does not allocate; fitting does (Eigen sparse LU).
#pragma once

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/scalar.hpp"

namespace wheelset {

namespace detail {
// d-th derivative of the polynomial Σ a_k u^k (k = 0..5) at u, in the scalar type of u.
template <typename T>
T polynomial_derivative(const std::array<double, 6>& a, const T& u, int order) {
  static constexpr double kFalling[6][6] = {{1, 1, 1, 1, 1, 1},    {0, 1, 2, 3, 4, 5},
                                            {0, 0, 2, 6, 12, 20},  {0, 0, 0, 6, 24, 60},
                                            {0, 0, 0, 0, 24, 120}, {0, 0, 0, 0, 0, 120}};
  if (order > 5) return T(0.0);
  T result(0.0);
  for (int k = 5; k >= order; --k) result = result * u + T(a[k] * kFalling[order][k]);
  return result;
}
}  // namespace detail

// C4-continuous quintic spline through (x_i, y_i). Between knots it is the quintic Hermite
// polynomial of (y, y', y'') at both ends; y', y'' at the knots follow from continuity of y''' and
// y'''' at interior knots and the not-a-knot end conditions (y^(5) continuous at x_1, x_2,
// x_{n-2}, x_{n-1}). Interpolation error O(h^6) in value, O(h^(6-k)) in the k-th derivative.
class QuinticSpline {
 public:
  QuinticSpline() = default;

  // Interpolates the points (at least 6, lateral strictly increasing).
  QuinticSpline(const std::vector<double>& x, const std::vector<double>& y) { fit(x, y); }

  // The same, split at `breaks` (lateral positions, each one of the x): C0 and C1 there (to
  // rounding), and the curvature may jump. For curves joined with a jump of curvature (the arcs
  // and lines of standard profiles): one C4 spline across such a joint rings, with errors of the
  // order of the curvature itself next to the 60E1 R300/R80 junction. Each piece is fitted on
  // its own points (neighbours share the break's point) with not-a-knot ends; the slope of the
  // piece with the larger |y''| at the break is then matched to the other's by a quintic
  // correction on its segment next to the break (with_break_indices()). A value step of the
  // data at a break (published sections that do not quite meet) rings through the pieces. A
  // break that would leave a piece of fewer than 6 points is not used (breaks() lists the ones
  // used). At a break the spline evaluates to the piece on its right.
  QuinticSpline(const std::vector<double>& x, const std::vector<double>& y,
                const std::vector<double>& breaks);
  // The same with the breaks given as indices of the points.
  static QuinticSpline with_break_indices(const std::vector<double>& x,
                                          const std::vector<double>& y,
                                          std::vector<std::size_t> breaks);

  // Smoothing by penalised least squares before interpolation: minimises
  // Σ (y_i − z_i)² + λ Σ (h³ y'''_i)², with λ chosen so that a sinusoid of wavelength
  // `filter_wavelength` [m] keeps half its amplitude (the filter's 50 % cut-off); longer waves
  // pass, shorter ones are removed (gain 1 / (1 + (L_c / L)^6) for uniform sampling). 0:
  // interpolation.
  static QuinticSpline smoothed(const std::vector<double>& x, const std::vector<double>& y,
                                double filter_wavelength);

  template <typename T>
  T derivative(const T& x, int order) const {
    const std::size_t i = segment(value_of(x));
    return detail::polynomial_derivative(coefficients_[i], T(x - knots_[i]), order);
  }
  template <typename T>
  T value(const T& x) const {
    return derivative(x, 0);
  }
  // value(x[k]) for k < n, x non-decreasing (a scan): the segments are walked instead of
  // looked up, with the same segment and arithmetic as value(), so the results are identical.
  void values_increasing(const double* x, std::size_t n, double* out) const {
    if (n == 0) return;
    const std::size_t last = coefficients_.size() - 1;
    std::size_t i = segment(x[0]);
    for (std::size_t k = 0; k < n; ++k) {
      while (i < last && x[k] >= knots_[i + 1]) ++i;
      out[k] = detail::polynomial_derivative(coefficients_[i], x[k] - knots_[i], 0);
    }
  }

  double lower() const { return knots_.front(); }
  double upper() const { return knots_.back(); }
  const std::vector<double>& knots() const { return knots_; }
  // The knots where the spline is split (increasing; empty: one C4 spline).
  std::vector<double> breaks() const {
    std::vector<double> out;
    for (const std::size_t i : break_indices_) out.push_back(knots_[i]);
    return out;
  }
  // Indices into knots() of the breaks.
  const std::vector<std::size_t>& break_indices() const { return break_indices_; }
  // Polynomial coefficients of segment i in powers of (x − x_i).
  const std::array<double, 6>& segment_coefficients(std::size_t i) const {
    return coefficients_[i];
  }

  // Index of the segment that holds x (the end segments extend beyond the knots; NaN gives the
  // last). A table of uniform buckets over the knot range narrows the binary search to the
  // knots of one bucket: O(1) on average, for the contact solver's many evaluations.
  std::size_t segment(double x) const {
    const std::size_t last = coefficients_.size() - 1;
    if (!(x >= knots_.front())) return std::isnan(x) ? last : 0;
    if (x >= knots_.back()) return last;
    const auto b = std::min(static_cast<std::size_t>((x - knots_.front()) * bucket_scale_),
                            bucket_.size() - 2);
    // The last knot ≤ x in [bucket_[b], bucket_[b + 1] + 2), as std::upper_bound finds it; a
    // bucket of a few knots (one bucket per segment: the usual case) is walked, at a third of
    // the cost, a crowded one (clustered knots) searched.
    std::size_t i = bucket_[b];
    const std::size_t end = std::min(bucket_[b + 1] + 2, knots_.size());
    if (end - i > 16) {
      const auto at = std::upper_bound(knots_.begin() + static_cast<std::ptrdiff_t>(i),
                                       knots_.begin() + static_cast<std::ptrdiff_t>(end), x);
      const auto j = std::distance(knots_.begin(), at) - 1;
      return std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(j, 0)), last);
    }
    if (x < knots_[i]) return std::min(i > 0 ? i - 1 : 0, last);  // rounding of the bucket index
    while (i + 1 < end && !(x < knots_[i + 1])) ++i;
    return std::min(i, last);
  }

 private:
  void fit(const std::vector<double>& x, const std::vector<double>& y);
  void build_buckets();

  std::vector<double> knots_;
  std::vector<std::size_t> break_indices_;
  std::vector<std::array<double, 6>> coefficients_;
  std::vector<std::size_t> bucket_;  // bucket_[b]: the segment at knots_.front() + b / scale
  double bucket_scale_ = 0.0;        // buckets per metre
};

// ---------------------------------------------------------------------------------------------
// QuinticSpline fitting.

namespace detail {
// A linear form Σ w_j u_j + constant over the unknowns (y'_i, y''_i, y'_{i+1}, y''_{i+1}) of one
// segment.
struct SegmentForm {
  std::array<double, 4> w{};
  double constant = 0.0;
};

// The coefficients a3, a4, a5 of a segment [0, h] as linear forms of its end derivatives, from the
// Hermite conditions at u = h: with r0 = Δy − y'_0 h − y''_0 h²/2, r1 = (y'_1 − y'_0 − y''_0 h) h,
// r2 = (y''_1 − y''_0) h²: a3 h³ = 10 r0 − 4 r1 + r2/2, a4 h⁴ = −15 r0 + 7 r1 − r2,
// a5 h⁵ = 6 r0 − 3 r1 + r2/2.
inline std::array<SegmentForm, 3> high_coefficients(double h, double dy) {
  const std::array<double, 4> r0{-h, -h * h / 2, 0, 0}, r1{-h, -h * h, h, 0},
      r2{0, -h * h, 0, h * h};
  const double mix[3][3] = {{10, -4, 0.5}, {-15, 7, -1}, {6, -3, 0.5}};
  std::array<SegmentForm, 3> out{};
  for (int k = 0; k < 3; ++k) {
    const double scale = 1.0 / std::pow(h, 3 + k);
    for (int j = 0; j < 4; ++j)
      out[k].w[j] = (mix[k][0] * r0[j] + mix[k][1] * r1[j] + mix[k][2] * r2[j]) * scale;
    out[k].constant = mix[k][0] * dy * scale;
  }
  return out;
}

// Linear form of the `order`-th derivative (3, 4 or 5) of a segment at local position u.
inline SegmentForm derivative_form(const std::array<SegmentForm, 3>& a, int order, double u) {
  // a3, a4, a5 enter the 3rd..5th derivatives with weights from d^k/du^k of u^3, u^4, u^5.
  double c3 = 0, c4 = 0, c5 = 0;
  if (order == 3) c3 = 6, c4 = 24 * u, c5 = 60 * u * u;
  if (order == 4) c4 = 24, c5 = 120 * u;
  if (order == 5) c5 = 120;
  SegmentForm f;
  for (int j = 0; j < 4; ++j) f.w[j] = c3 * a[0].w[j] + c4 * a[1].w[j] + c5 * a[2].w[j];
  f.constant = c3 * a[0].constant + c4 * a[1].constant + c5 * a[2].constant;
  return f;
}
}  // namespace detail

inline void QuinticSpline::fit(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t points = x.size();
  if (points < 6 || y.size() != points)
    throw InputError("quintic spline needs at least 6 points and as many heights as positions");
  for (std::size_t i = 1; i < points; ++i)
    if (!(x[i] > x[i - 1]))
      throw InputError("quintic spline: lateral positions must increase strictly");

  const std::size_t n = points - 1;         // segments
  const std::size_t unknowns = 2 * points;  // y'_i, y''_i
  std::vector<std::array<detail::SegmentForm, 3>> forms(n);
  for (std::size_t i = 0; i < n; ++i)
    forms[i] = detail::high_coefficients(x[i + 1] - x[i], y[i + 1] - y[i]);

  // Unknowns are scaled to the units of y (y'·H, y''·H² with H the mean spacing) and each
  // condition on the k-th derivative is multiplied by h^k, so the matrix entries are O(1).
  const double mean_spacing = (x.back() - x.front()) / static_cast<double>(n);
  const double column_scale[4] = {1.0 / mean_spacing, 1.0 / (mean_spacing * mean_spacing),
                                  1.0 / mean_spacing, 1.0 / (mean_spacing * mean_spacing)};
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(unknowns));
  Eigen::Index row = 0;
  // Adds "(order-th derivative of segment sl at u_l) − (that of segment sr at u_r) = 0".
  auto add_condition = [&](std::size_t sl, double ul, std::size_t sr, double ur, int order,
                           double spacing) {
    const double scale = std::pow(spacing, order);
    const auto left = detail::derivative_form(forms[sl], order, ul);
    const auto right = detail::derivative_form(forms[sr], order, ur);
    for (int j = 0; j < 4; ++j) {
      triplets.emplace_back(row, static_cast<Eigen::Index>(2 * sl + j),
                            scale * left.w[j] * column_scale[j]);
      triplets.emplace_back(row, static_cast<Eigen::Index>(2 * sr + j),
                            -scale * right.w[j] * column_scale[j]);
    }
    rhs[row] = -scale * (left.constant - right.constant);
    ++row;
  };
  for (std::size_t j = 1; j < n; ++j) {  // C3 and C4 at interior knot j
    const double h = 0.5 * (x[j + 1] - x[j - 1]);
    add_condition(j - 1, x[j] - x[j - 1], j, 0.0, 3, h);
    add_condition(j - 1, x[j] - x[j - 1], j, 0.0, 4, h);
  }
  for (const std::size_t j : {std::size_t{1}, std::size_t{2}, n - 2, n - 1}) {  // not-a-knot
    const double h = 0.5 * (x[j + 1] - x[j - 1]);
    add_condition(j - 1, x[j] - x[j - 1], j, 0.0, 5, h);
  }
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(unknowns),
                                     static_cast<Eigen::Index>(unknowns));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(matrix);
  if (lu.info() != Eigen::Success)
    throw InputError("quintic spline: the interpolation system is singular (points too close?)");
  Eigen::VectorXd d = lu.solve(rhs);
  for (std::size_t i = 0; i < unknowns; ++i) d[static_cast<Eigen::Index>(i)] *= column_scale[i % 2];

  knots_ = x;
  coefficients_.resize(n);
  build_buckets();
  for (std::size_t i = 0; i < n; ++i) {
    const double* u = d.data() + 2 * i;
    auto& a = coefficients_[i];
    a[0] = y[i];
    a[1] = u[0];
    a[2] = 0.5 * u[1];
    for (int k = 0; k < 3; ++k) {
      double v = forms[i][k].constant;
      for (int j = 0; j < 4; ++j) v += forms[i][k].w[j] * u[j];
      a[3 + k] = v;
    }
  }
}

inline void QuinticSpline::build_buckets() {
  const std::vector<double>& x = knots_;
  const std::size_t n = x.size() - 1;
  const std::size_t buckets = std::max<std::size_t>(1, n);
  bucket_scale_ = static_cast<double>(buckets) / (x.back() - x.front());
  bucket_.resize(buckets + 1);
  for (std::size_t b = 0; b <= buckets; ++b) {
    const double at = x.front() + static_cast<double>(b) / bucket_scale_;
    const auto i = std::distance(x.begin(), std::upper_bound(x.begin(), x.end(), at)) - 1;
    bucket_[b] = std::min(static_cast<std::size_t>(std::max<std::ptrdiff_t>(i, 0)), n - 1);
  }
}

inline QuinticSpline::QuinticSpline(const std::vector<double>& x, const std::vector<double>& y,
                                    const std::vector<double>& breaks) {
  std::vector<std::size_t> indices;
  for (const double b : breaks) {
    const auto it = std::lower_bound(x.begin(), x.end(), b);
    std::size_t i = static_cast<std::size_t>(std::distance(x.begin(), it));
    if (i > 0 && (i == x.size() || std::abs(x[i - 1] - b) < std::abs(x[i] - b))) --i;
    if (i >= x.size() || !(std::abs(x[i] - b) <= 1e-12 * std::max(1.0, std::abs(b))))
      throw InputError("quintic spline: the break at " + std::to_string(b * 1e3) +
                       " mm is not one of the points; a break must be a sample point");
    indices.push_back(i);
  }
  *this = with_break_indices(x, y, std::move(indices));
}

inline QuinticSpline QuinticSpline::with_break_indices(const std::vector<double>& x,
                                                       const std::vector<double>& y,
                                                       std::vector<std::size_t> breaks) {
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  // Keep a break only if it leaves at least 6 points on both sides of it (to the last kept one;
  // the break's point belongs to both).
  std::vector<std::size_t> used;
  std::size_t start = 0;
  for (const std::size_t b : breaks)
    if (b >= start + 5 && b + 5 < x.size()) {
      used.push_back(b);
      start = b;
    }
  if (used.empty()) return QuinticSpline(x, y);
  // Each piece is fitted on its own points, from the last kept break (or the first point) to the
  // next (or the last point); neighbours share the break's point (C0). Segment i of the result
  // starts at knot i, as for one spline.
  QuinticSpline out;
  out.knots_ = x;
  out.break_indices_ = used;
  std::size_t first = 0;
  used.push_back(x.size() - 1);
  for (const std::size_t last : used) {
    const QuinticSpline piece(
        std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(first),
                            x.begin() + static_cast<std::ptrdiff_t>(last + 1)),
        std::vector<double>(y.begin() + static_cast<std::ptrdiff_t>(first),
                            y.begin() + static_cast<std::ptrdiff_t>(last + 1)));
    out.coefficients_.insert(out.coefficients_.end(), piece.coefficients_.begin(),
                             piece.coefficients_.end());
    first = last;
  }
  // C1: the two pieces' slopes at a break differ by their interpolation errors. The piece with
  // the smaller |y''| there (the line next to an arc, the larger radius of two arcs: its end
  // slope is the more accurate) is the reference; the segment of the other piece next to the
  // break gets the quintic c with c = c'' = 0 at both of its knots, c' = 0 at the far one and c'
  // = the slope difference δ at the break. Values at the knots, the curvature at the break and
  // C2 at the segment's other knot are kept. c = δ h q(t), q(t) = t − 6t³ + 8t⁴ − 3t⁵, t the
  // distance from the break over the segment length h.
  constexpr double kQ[6] = {0.0, 1.0, 0.0, -6.0, 8.0, -3.0};
  for (const std::size_t b : out.break_indices_) {
    std::array<double, 6>& left = out.coefficients_[b - 1];  // segment [x_{b-1}, x_b]
    std::array<double, 6>& right = out.coefficients_[b];     // segment [x_b, x_{b+1}]
    const double hl = x[b] - x[b - 1], hr = x[b + 1] - x[b];
    const double delta = detail::polynomial_derivative(left, hl, 1) - right[1];
    if (std::abs(detail::polynomial_derivative(left, hl, 2)) <= std::abs(2.0 * right[2])) {
      // The right piece, u = t hr: c(u) = δ Σ_j kQ[j] u^j / hr^(j−1).
      for (int j = 1; j < 6; ++j)
        right[static_cast<std::size_t>(j)] += delta * kQ[j] / std::pow(hr, j - 1);
    } else {
      // The left piece, t = (hl − u) / hl, slope correction −δ: c(u) = δ Σ_j kQ[j] (hl − u)^j /
      // hl^(j−1) = δ Σ_j kQ[j] Σ_i C(j, i) (−1)^i hl^(1−i) u^i.
      for (int j = 1; j < 6; ++j) {
        double binomial = 1.0;  // C(j, i)
        for (int i = 0; i <= j; ++i) {
          left[static_cast<std::size_t>(i)] +=
              delta * kQ[j] * binomial * ((i % 2) ? -1.0 : 1.0) * std::pow(hl, 1 - i);
          binomial = binomial * (j - i) / (i + 1);
        }
      }
    }
  }
  out.build_buckets();
  return out;
}

namespace detail {
// The smoothed values of QuinticSpline::smoothed at the points: the Whittaker smoother with third
// differences, (I + λ DᵀD) z = y, solved by a sparse LDLᵀ factorisation (the matrix is symmetric
// positive definite and banded).
inline std::vector<double> whittaker_values(const std::vector<double>& x,
                                            const std::vector<double>& y,
                                            double filter_wavelength) {
  const std::size_t m = x.size();
  if (m < 6) throw InputError("smoothing needs at least 6 points");
  std::vector<double> spacing(m - 1);
  for (std::size_t i = 0; i + 1 < m; ++i) spacing[i] = x[i + 1] - x[i];
  std::nth_element(spacing.begin(),
                   spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2),
                   spacing.end());
  const double h = spacing[spacing.size() / 2];
  // Whittaker smoother with third differences: gain 1/(1 + λ (2 sin(π h / L))^6) for uniform h.
  const double half_gain = 2.0 * std::sin(std::numbers::pi * std::min(h / filter_wavelength, 0.5));
  const double lambda = 1.0 / std::pow(half_gain, 6);
  // Rows: h³ · 6 · f[x_j, …, x_{j+3}] (third divided difference, equals Δ³ for uniform spacing).
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t j = 0; j + 3 < m; ++j) {
    for (std::size_t k = 0; k < 4; ++k) {
      double denominator = 1.0;
      for (std::size_t l = 0; l < 4; ++l)
        if (l != k) denominator *= x[j + k] - x[j + l];
      triplets.emplace_back(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j + k),
                            6.0 * h * h * h / denominator);
    }
  }
  Eigen::SparseMatrix<double> diff(static_cast<Eigen::Index>(m - 3), static_cast<Eigen::Index>(m));
  diff.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::SparseMatrix<double> system =
      lambda * Eigen::SparseMatrix<double>(diff.transpose() * diff);
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(m); ++i) system.coeffRef(i, i) += 1.0;
  // Natural ordering: the band needs no fill-reducing permutation.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>
      ldlt(system);
  if (ldlt.info() != Eigen::Success)
    throw InputError("smoothing: linear system could not be solved");
  const Eigen::VectorXd z =
      ldlt.solve(Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(m)));
  return std::vector<double>(z.data(), z.data() + m);
}
}  // namespace detail

inline QuinticSpline QuinticSpline::smoothed(const std::vector<double>& x,
                                             const std::vector<double>& y,
                                             double filter_wavelength) {
  if (!(filter_wavelength > 0)) return QuinticSpline(x, y);
  return QuinticSpline(x, detail::whittaker_values(x, y, filter_wavelength));
}

}  // namespace wheelset
