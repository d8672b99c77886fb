// wheelset/profile/section.hpp — one analytic section of a standard profile (polynomial, circular
// arc, or a C4 blend of two), evaluated exactly with derivatives to the 4th order.
//
// Owns Section, the building block of standard::AnalyticProfile (profile/standard.hpp) and of the
// exact profile curve AnalyticCurve (profile/analytic_curve.hpp). Evaluation is a template on the
// scalar type (ceres::Jet flows through; branch choices look at the value part only) and does not
// allocate. Units: millimetres, as the standards publish the formulas.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/scalar.hpp"

namespace wheelset::standard {

// One analytic section of a profile, in millimetres: a polynomial z = sum c_k x^k, a circular
// arc z = zc + branch * sqrt(R^2 - (x - xc)^2) (branch +1: upper half, -1: lower half), or a blend
// z = (1 - b(t)) z_left(x) + b(t) z_right(x) of two sections across [begin, end], with
// t = (x - begin) / (end - begin) and b the degree-9 smoothstep (see smoothstep()): both formulas
// are evaluated (extended beyond their own ranges) across the window, and since the derivatives
// of b of order 1 to 4 vanish at t = 0 and t = 1, the blend joins z_left at begin and z_right at
// end with value and derivatives up to the 4th continuous (C4, what the quintic spline of the
// samples can follow).
// A polynomial moved by shifted() is evaluated at x - offset_mm in place of x.
struct Section {
  enum class Kind { kPolynomial, kArc, kBlend };

  Kind kind = Kind::kPolynomial;
  double begin_mm = 0.0;
  double end_mm = 0.0;
  std::vector<double> coefficients;  // polynomial: c0, c1, ... (ascending powers of x in mm)
  double centre_lateral_mm = 0.0;    // arc centre xc
  double centre_vertical_mm = 0.0;   // arc centre zc
  double radius_mm = 0.0;            // arc radius R
  int branch = 1;                    // arc: +1 upper half circle, -1 lower half circle
  std::vector<Section> blended;      // blend: {left, right}, each a polynomial or an arc
  double offset_mm = 0.0;            // polynomial: evaluated at x - offset (shifted())

  static Section polynomial(double begin, double end, std::vector<double> c) {
    Section s;
    s.kind = Kind::kPolynomial;
    s.begin_mm = begin;
    s.end_mm = end;
    s.coefficients = std::move(c);
    return s;
  }
  static Section arc(double begin, double end, double xc, double zc, double radius, int branch) {
    Section s;
    s.kind = Kind::kArc;
    s.begin_mm = begin;
    s.end_mm = end;
    s.centre_lateral_mm = xc;
    s.centre_vertical_mm = zc;
    s.radius_mm = radius;
    s.branch = branch >= 0 ? 1 : -1;
    return s;
  }
  // The blend of `left` into `right` across [begin, end] (see above). Both must be polynomials or
  // arcs defined across the whole window: an arc's radicand R^2 - (x - xc)^2 is concave in x, so it
  // is positive on the window if it is positive at both ends (checked; a vertical tangent inside
  // the window is refused as well).
  static Section blend(const Section& left, const Section& right, double begin, double end) {
    if (!(end > begin)) throw InputError("blend window is empty or reversed");
    for (const Section* part : {&left, &right}) {
      if (part->kind == Kind::kBlend) throw InputError("a blend cannot blend another blend");
      if (part->kind == Kind::kArc) {
        const double r2 = part->radius_mm * part->radius_mm;
        for (double x : {begin, end}) {
          const double u = x - part->centre_lateral_mm;
          if (!(r2 - u * u > 1e-9 * r2))
            throw InputError("blend window [" + std::to_string(begin) + ", " + std::to_string(end) +
                             "] mm leaves the arc of radius " + std::to_string(part->radius_mm) +
                             " mm (no real extension there)");
        }
      }
    }
    Section s;
    s.kind = Kind::kBlend;
    s.begin_mm = begin;
    s.end_mm = end;
    s.blended = {left, right};
    return s;
  }

  // The same section moved laterally by d_mm: its range, an arc's centre, a polynomial's offset
  // (the coefficients stay as published: z(x) = sum c_k (x - offset)^k) and a blend's parts. With
  // d_mm = 0 the copy evaluates bit for bit as the original.
  Section shifted(double d_mm) const {
    Section s = *this;
    s.begin_mm += d_mm;
    s.end_mm += d_mm;
    s.centre_lateral_mm += d_mm;
    s.offset_mm += d_mm;
    for (Section& part : s.blended) part = part.shifted(d_mm);
    return s;
  }

  // Degree-9 smoothstep b(t) = 126 t^5 - 420 t^6 + 540 t^7 - 315 t^8 + 70 t^9 on [0, 1] (constant
  // 0 below, 1 above) and its derivatives of order 1 to 4 (u = 1 - t):
  //   b' = 630 t^4 u^4,  b'' = 2520 t^3 u^3 (1 - 2t),  b''' = 2520 t^2 u^2 (3 - 14 t u),
  //   b'''' = 15120 t u (1 - 2t) (1 - 7 t u).
  // b(0) = 0, b(1) = 1, b(1 - t) = 1 - b(t), and the derivatives of order 1 to 4 vanish at t = 0
  // and t = 1. Largest |b'| = 630 / 256 = 2.46 (t = 1/2), largest |b''| = 9.37 (t = 1/2 -+ 0.189).
  // b is evaluated as 1 - b(1 - t) for t > 1/2: the polynomial cancels to 1 near t = 1 (126 - 125),
  // the mirrored form is accurate to the last bits there and makes the symmetry exact.
  template <typename T>
  static T smoothstep(T t, int order = 0) {
    if (order < 0 || order > 4) throw InputError("smoothstep: only the orders 0 to 4 are provided");
    if (value_of(t) <= 0.0) return T(0.0);  // constant outside [0, 1]
    if (value_of(t) >= 1.0) return T(order == 0 ? 1.0 : 0.0);
    const T u = 1.0 - t, t3 = t * t * t, u3 = u * u * u;
    const auto rising = [](const T& v) {
      return v * v * v * v * v * (126.0 + v * (-420.0 + v * (540.0 + v * (-315.0 + 70.0 * v))));
    };
    switch (order) {
      case 0:
        return value_of(t) > 0.5 ? T(1.0 - rising(u)) : rising(t);
      case 1:
        return 630.0 * t3 * t * u3 * u;
      case 2:
        return 2520.0 * t3 * u3 * (1.0 - 2.0 * t);
      case 3:
        return 2520.0 * t * t * u * u * (3.0 - 14.0 * t * u);
      default:
        return 15120.0 * t * u * (1.0 - 2.0 * t) * (1.0 - 7.0 * t * u);
    }
  }

  // R^2 - (x - xc)^2, with rounding below zero at a vertical tangent (x = xc ± R) set to zero.
  template <typename T>
  T arc_radicand(const T& x) const {
    const T u = x - centre_lateral_mm;
    const double r2 = radius_mm * radius_mm;
    const T q = r2 - u * u;
    return (value_of(q) < 0.0 && value_of(q) > -1e-12 * r2) ? T(0.0) : q;
  }

  // d^order z / dx^order at x [mm], order 0 … 4 (in mm^(1 - order)); ±infinity at a vertical
  // tangent of an arc. Polynomials and arcs are evaluated beyond their range as well (a blend
  // needs both formulas across its window).
  template <typename T>
  T derivative_mm(const T& x, int order) const {
    using std::sqrt;
    if (kind == Kind::kArc) {
      // z = zc + β √Q, Q = R² − u², u = x − xc: z' = −β u / √Q, z'' = −β R² / Q^(3/2),
      // z''' = −3 β R² u / Q^(5/2), z'''' = −3 β R² (Q + 5 u²) / Q^(7/2)
      const T q = arc_radicand(x);
      const T root = sqrt(q);
      const T u = x - centre_lateral_mm;
      const double r2 = radius_mm * radius_mm, beta = branch;
      switch (order) {
        case 0:
          return centre_vertical_mm + beta * root;
        case 1:
          return -beta * u / root;
        case 2:
          return -branch * radius_mm * radius_mm / (q * root);
        case 3:
          return -3.0 * branch * r2 * u / (q * q * root);
        case 4:
          return -3.0 * branch * r2 * (q + 5.0 * u * u) / (q * q * q * root);
        default:
          return T(0.0);
      }
    }
    if (kind == Kind::kBlend) {
      // Leibniz: z^(n) = (1 − b) zl^(n) + b zr^(n) + Σ_{k=1..n} C(n, k) b^(k) (zr − zl)^(n−k),
      // b^(k) = smoothstep^(k)(t) / w^k
      static constexpr double kBinomial[5][5] = {
          {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
      if (order < 0 || order > 4) return T(0.0);
      const double w = end_mm - begin_mm;
      const T t = (x - begin_mm) / w;
      const T b = smoothstep(t);
      const Section &l = blended[0], &r = blended[1];
      T result = (1.0 - b) * l.derivative_mm(x, order) + b * r.derivative_mm(x, order);
      double wk = 1.0;
      for (int k = 1; k <= order; ++k) {
        wk *= w;
        const T bk = smoothstep(t, k) / wk;
        result = result + kBinomial[order][k] * bk *
                              (r.derivative_mm(x, order - k) - l.derivative_mm(x, order - k));
      }
      return result;
    }
    // polynomial: Horner on Σ_{k ≥ n} k!/(k − n)! c_k u^(k − n), u = x − offset
    const T u = x - offset_mm;
    T v(0.0);
    for (std::size_t k = coefficients.size(); k-- > static_cast<std::size_t>(order);) {
      std::size_t falling = 1;
      for (int j = 0; j < order; ++j) falling *= k - static_cast<std::size_t>(j);
      v = v * u + static_cast<double>(falling) * coefficients[k];
    }
    return v;
  }

  double height_mm(double x) const { return derivative_mm(x, 0); }
  // dz/dx (dimensionless); ±infinity at a vertical tangent of an arc.
  double slope(double x) const { return derivative_mm(x, 1); }
  // d2z/dx2 in 1/mm.
  double second_derivative_mm(double x) const { return derivative_mm(x, 2); }
};

}  // namespace wheelset::standard
