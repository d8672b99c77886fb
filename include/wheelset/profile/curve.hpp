// wheelset/profile/curve.hpp — profile curves: lateral coordinate → height, with derivatives to
// 4th order.
//
// Owns the curve types that wheels and rails are built from (eq. 1 of the paper extrudes or
// revolves such a curve c_r, c_w):
//  - Line (a cone for a wheel), CircularArc (signed radius), TaylorPolynomial (h, c2, c3, c4);
//  - ProfileCurve, a value type holding any of them, a QuinticSpline (profile/spline.hpp) or an
//    AnalyticCurve (the standards' sections evaluated exactly, profile/analytic_curve.hpp);
//  - LocalProfile, the paper's local function c(χ) = σ (P(x0 + χ) − P(x0)) about a contact point.
// Every evaluation is a template on the scalar type, so ceres::Jet flows through: piecewise choices
// (the spline segment) look at the value part only, the arithmetic stays in the scalar type.
// Units: SI (metres). Evaluation does not allocate.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/profile/analytic_curve.hpp"
#include "wheelset/profile/points.hpp"
#include "wheelset/profile/spline.hpp"
#include "wheelset/scalar.hpp"

namespace wheelset {

// Highest derivative order the curves provide (c_n up to n = 4 enter β, eq. 8).
inline constexpr int kMaxProfileDerivative = 4;

// z(x) = value_at_zero + slope·x. As a wheel profile F(s) = −h s it is a cone of conicity h.
struct Line {
  double value_at_zero = 0.0;
  double slope = 0.0;

  template <typename T>
  T derivative(const T& x, int order) const {
    if (order == 0) return T(value_at_zero) + T(slope) * x;
    return order == 1 ? T(slope) : T(0.0);
  }
};

// A circular arc of signed radius: radius > 0 has its centre above the curve (concave up, z'' > 0);
// radius < 0 has its centre below (a convex crown, z'' < 0, as a rail head). z(x) is
// centre_z − sign(radius)·√(radius² − (x − centre_x)²), defined for |x − centre_x| < |radius|.
struct CircularArc {
  double centre_x = 0.0;
  double centre_z = 0.0;
  double radius = 1.0;

  // The arc through the origin with slope `slope` there (the paper's local form c(0) = 0, c'(0) =
  // h).
  static CircularArc through_origin(double slope, double radius) {
    const double root = std::sqrt(1.0 + slope * slope);
    return {-radius * slope / root, radius / root, radius};
  }

  template <typename T>
  T derivative(const T& x, int order) const {
    const double sigma = radius > 0 ? 1.0 : -1.0;
    const double r2 = radius * radius;
    const T w = x - T(centre_x);
    using std::sqrt;
    const T root = sqrt(T(r2) - w * w);  // S(w) = √(R² − w²)
    switch (order) {                     // derivatives of S: −w/S, −R²/S³, −3R²w/S⁵, ...
      // R − S = w² / (|R| + S) avoids the cancellation of centre_z − σ S near the apex.
      case 0:
        return T(centre_z - radius) + T(sigma) * w * w / (T(std::abs(radius)) + root);
      case 1:
        return T(sigma) * w / root;
      case 2:
        return T(sigma * r2) / (root * root * root);
      case 3:
        return T(3.0 * sigma * r2) * w / pow5(root);
      case 4:
        return T(3.0 * sigma * r2) * (root * root + T(5.0) * w * w) / (pow5(root) * root * root);
      default:
        return T(0.0);
    }
  }

 private:
  template <typename T>
  static T pow5(const T& s) {
    const T s2 = s * s;
    return s2 * s2 * s;
  }
};

// c(x) = Σ_{n=0..4} c_n x^n / n! — the paper's local profile expansion with c_1 = h.
struct TaylorPolynomial {
  std::array<double, 5> c{};  // c_0 … c_4 (derivatives at x = 0)

  template <typename T>
  T derivative(const T& x, int order) const {
    static constexpr double kFactorial[5] = {1, 1, 2, 6, 24};
    T result(0.0);
    // Horner on Σ_{n ≥ order} c_n x^(n−order) / (n−order)!, the order-th derivative.
    for (int n = 4; n >= order; --n) result = result * x + T(c[n] / kFactorial[n - order]);
    return result;
  }
};

// Any profile curve, with the lateral interval where it is defined (data range or geometry).
class ProfileCurve {
 public:
  using Shape = std::variant<QuinticSpline, Line, CircularArc, TaylorPolynomial, AnalyticCurve>;

  ProfileCurve() = default;
  ProfileCurve(Shape shape, double lower, double upper, std::string name)
      : shape_(std::move(shape)), lower_(lower), upper_(upper), name_(std::move(name)) {}

  // The spline through sampled points, split at points.breaks (smoothed when
  // filter_wavelength > 0: then one smoothed spline, without breaks; profile_cleaning.hpp smooths
  // between kinks), defined on their range.
  static ProfileCurve from_points(const ProfilePoints& points, double filter_wavelength = 0.0) {
    if (points.size() < 6)
      throw InputError(points.source, 0, "a profile needs at least 6 points for a quintic spline");
    QuinticSpline spline =
        filter_wavelength > 0
            ? QuinticSpline::smoothed(points.lateral, points.vertical, filter_wavelength)
            : QuinticSpline(points.lateral, points.vertical, points.breaks);
    const double lo = spline.lower(), hi = spline.upper();
    return ProfileCurve(std::move(spline), lo, hi, points.source);
  }

  template <typename T>
  T derivative(const T& x, int order) const {
    const T local = x - T(shift_x_);
    const T d = std::visit([&](const auto& s) { return s.derivative(local, order); }, shape_);
    return order == 0 ? T(d + shift_z_) : d;
  }

  // Value and derivatives 1 … count−1 at x in one call (one segment lookup for a spline).
  void derivatives(double x, int count, double* out) const {
    const double local = x - shift_x_;
    std::visit(
        [&](const auto& shape) {
          using S = std::decay_t<decltype(shape)>;
          if constexpr (std::is_same_v<S, QuinticSpline>) {
            const std::size_t i = shape.segment(local);
            const double u = local - shape.knots()[i];
            for (int k = 0; k < count; ++k)
              out[k] = detail::polynomial_derivative(shape.segment_coefficients(i), u, k);
          } else if constexpr (std::is_same_v<S, AnalyticCurve>) {
            shape.derivatives(local, count, out);  // one parameter solve for all orders
          } else {
            for (int k = 0; k < count; ++k) out[k] = shape.derivative(local, k);
          }
        },
        shape_);
    out[0] += shift_z_;
  }

  // value(x[k]) for k < n, x non-decreasing: identical results, faster for a spline (its
  // segments are walked, not looked up). `local` is a caller's buffer of n values.
  void values_increasing(const double* x, std::size_t n, double* local, double* out) const {
    for (std::size_t k = 0; k < n; ++k) local[k] = x[k] - shift_x_;
    if (const auto* spline = std::get_if<QuinticSpline>(&shape_)) {
      spline->values_increasing(local, n, out);
    } else {
      std::visit(
          [&](const auto& shape) {
            for (std::size_t k = 0; k < n; ++k) out[k] = shape.derivative(local[k], 0);
          },
          shape_);
    }
    for (std::size_t k = 0; k < n; ++k) out[k] = out[k] + shift_z_;
  }

  // The same curve moved by (dx, dz): value(x) = old value(x − dx) + dz. Exact for every shape.
  ProfileCurve shifted(double dx, double dz) const {
    ProfileCurve moved = *this;
    moved.shift_x_ += dx;
    moved.shift_z_ += dz;
    moved.lower_ += dx;
    moved.upper_ += dx;
    return moved;
  }
  template <typename T>
  T value(const T& x) const {
    return derivative(x, 0);
  }

  double lower() const { return lower_; }
  double upper() const { return upper_; }
  bool contains(double x) const { return x >= lower_ && x <= upper_; }
  const std::string& name() const { return name_; }
  const Shape& shape() const { return shape_; }
  // How far the shape has been moved laterally and vertically (see shifted()).
  double lateral_shift() const { return shift_x_; }
  double vertical_shift() const { return shift_z_; }

 private:
  Shape shape_{Line{}};
  double lower_ = -1.0, upper_ = 1.0;
  double shift_x_ = 0.0, shift_z_ = 0.0;
  std::string name_ = "line";
};

// The paper's local profile function about a contact point x0:
// c(χ) = sign·(P(x0 + χ) − P(x0)), so c(0) = 0. For a wheel with F(s) toward larger radius,
// c_w(χ) = F(s_c) − F(s_c + χ) (sign −1); for a placed rail Z(q), c_r(γ) = Z(d + γ) − Z(d).
class LocalProfile {
 public:
  LocalProfile() = default;
  LocalProfile(ProfileCurve curve, double origin, double sign)
      : curve_(std::move(curve)), origin_(origin), sign_(sign), offset_(curve_.value(origin)) {}

  template <typename T>
  T derivative(const T& chi, int order) const {
    const T p = curve_.derivative(T(chi + origin_), order);
    return T(sign_) * (order == 0 ? T(p - offset_) : p);
  }
  template <typename T>
  T value(const T& chi) const {
    return derivative(chi, 0);
  }
  // c(χ), c'(χ), … (count values) in one call.
  void derivatives(double chi, int count, double* out) const {
    curve_.derivatives(chi + origin_, count, out);
    out[0] -= offset_;
    for (int k = 0; k < count; ++k) out[k] *= sign_;
  }
  // The local coordinate range where the underlying curve is defined.
  double lower() const { return curve_.lower() - origin_; }
  double upper() const { return curve_.upper() - origin_; }
  double origin() const { return origin_; }
  const ProfileCurve& curve() const { return curve_; }

 private:
  ProfileCurve curve_;
  double origin_ = 0.0;
  double sign_ = 1.0;
  double offset_ = 0.0;
};

}  // namespace wheelset
