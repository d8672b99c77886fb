// wheelset/profile/analytic_curve.hpp — a profile curve given by its analytic sections, evaluated
// exactly (no sampling), optionally moved and rotated (a rail placed at its cant).
//
// Owns AnalyticCurve, a shape of ProfileCurve (profile/curve.hpp) built from the standard's
// sections (standard::Section, profile/section.hpp; standard::AnalyticProfile::exact_curve()
// makes one). Orbits on it are the reference for orbits on the sampled splines of the bundled
// files (issue 15 §1).
// Rotation: the curve point (p + t_y, z(p) + t_z) of parameter p [m] is rotated by θ to
//   (q, Z) = ((p + t_y) cos θ − (z(p) + t_z) sin θ, (p + t_y) sin θ + (z(p) + t_z) cos θ),
// a graph Z(q) where dq/dp = cos θ − z'(p) sin θ > 0 (Track::place_rail keeps that part). At a
// given q the parameter p is found by Newton on the value part; a last Newton step in the scalar
// type carries the derivatives of ceres::Jet. The derivatives of Z(q) to the 4th order follow
// from those of q(p) and Z(p) by the inverse-function rule and Faà di Bruno's formula.
// Units: SI (metres) outside, millimetres inside the sections. Evaluation does not allocate.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/profile/section.hpp"
#include "wheelset/scalar.hpp"

namespace wheelset {

class AnalyticCurve {
 public:
  AnalyticCurve() = default;
  // Sections in mm, contiguous, in increasing lateral order (as standard::AnalyticProfile).
  explicit AnalyticCurve(std::vector<standard::Section> sections) : sections_(std::move(sections)) {
    if (sections_.empty()) throw InputError("an analytic curve needs at least one section");
  }

  // The same curve translated by (t_y, t_z) [m] and then rotated by `angle` [rad] about the origin
  // (see the header); composes with an earlier rotation only if that one was zero.
  AnalyticCurve placed(double t_y, double t_z, double angle) const {
    if (rotation_ != 0.0)
      throw InputError("an analytic curve can be rotated once (it already is, by " +
                       std::to_string(rotation_) + " rad)");
    AnalyticCurve out = *this;
    out.translate_y_ += t_y;
    out.translate_z_ += t_z;
    out.rotation_ = angle;
    out.cos_ = std::cos(angle);
    out.sin_ = std::sin(angle);
    return out;
  }

  double rotation() const { return rotation_; }
  const std::vector<standard::Section>& sections() const { return sections_; }

  // d^order Z / dq^order at q [m], order 0 … 4 (SI: m^(1 − order)); NaN where the rotated curve
  // has no point (the parameter's Newton iteration did not converge).
  template <typename T>
  T derivative(const T& x, int order) const {
    if (order < 0 || order > 4) return T(0.0);
    if (identity()) return own_derivative(x, order);
    T out[5];
    derivatives(x, order + 1, out);
    return out[order];
  }

  // Z(q) and its derivatives 1 … count − 1 at q, with one solve for the parameter (orders above
  // the 4th are not provided: 0).
  template <typename T>
  void derivatives(const T& x, int count, T* out) const {
    for (int k = 5; k < count; ++k) out[k] = T(0.0);
    count = std::min(count, 5);
    if (identity()) {
      for (int k = 0; k < count; ++k) out[k] = own_derivative(x, k);
      return;
    }
    const double p0 = parameter_at(value_of(x));
    if (!std::isfinite(p0)) {
      for (int k = 0; k < count; ++k) out[k] = T(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    // one Newton step in T: exact value (p0 converged), first-order parts of a Jet
    const double residual = lateral_at(p0) - value_of(x);
    const T p = p0 + (x - value_of(x) - residual) / (cos_ - sin_ * own_derivative(p0, 1));
    out[0] = (p + translate_y_) * sin_ + (own_derivative(p, 0) + translate_z_) * cos_;
    if (count < 2) return;
    T z[5];  // z^(k)(p), k = 1 … count − 1
    for (int k = 1; k < count; ++k) z[k] = own_derivative(p, k);
    // q(p): q' = cos − sin z', q^(k) = −sin z^(k); Z(p): Z' = sin + cos z', Z^(k) = cos z^(k)
    const T q1 = cos_ - sin_ * z[1], z1 = sin_ + cos_ * z[1];
    const T p1 = 1.0 / q1;  // dp/dq and its derivatives (inverse-function rule)
    out[1] = z1 * p1;
    if (count < 3) return;
    const T q2 = -sin_ * z[2], z2 = cos_ * z[2];
    const T p2 = -q2 * p1 * p1 * p1;
    out[2] = z2 * p1 * p1 + z1 * p2;
    if (count < 4) return;
    const T q3 = -sin_ * z[3], z3 = cos_ * z[3];
    const T p1_4 = p1 * p1 * p1 * p1;
    const T p3 = -q3 * p1_4 + 3.0 * q2 * q2 * p1_4 * p1;
    out[3] = z3 * p1 * p1 * p1 + 3.0 * z2 * p1 * p2 + z1 * p3;
    if (count < 5) return;
    const T q4 = -sin_ * z[4], z4 = cos_ * z[4];
    const T p4 = -q4 * p1_4 * p1 + 10.0 * q2 * q3 * p1_4 * p1 * p1 -
                 15.0 * q2 * q2 * q2 * p1_4 * p1 * p1 * p1;
    out[4] = z4 * p1_4 + 6.0 * z3 * p1 * p1 * p2 + z2 * (3.0 * p2 * p2 + 4.0 * p1 * p3) + z1 * p4;
  }

 private:
  // Neither moved nor rotated: the sections' own curve.
  bool identity() const { return rotation_ == 0.0 && translate_y_ == 0.0 && translate_z_ == 0.0; }
  // The section that holds y [mm]: sections are [begin, end), the last one closed; beyond the
  // ends the end sections are continued.
  const standard::Section& section_at(double y_mm) const {
    for (std::size_t i = 0; i + 1 < sections_.size(); ++i)
      if (y_mm < sections_[i].end_mm) return sections_[i];
    return sections_.back();
  }
  // The sections' own z^(order)(y) in SI, y [m].
  template <typename T>
  T own_derivative(const T& y, int order) const {
    const T y_mm = 1000.0 * y;
    const T d = section_at(value_of(y_mm)).derivative_mm(y_mm, order);
    if (order == 0) return d / 1000.0;
    double scale = 1.0;  // z_m^(n) = 1000^(n − 1) z_mm^(n)
    for (int k = 1; k < order; ++k) scale *= 1000.0;
    return d * scale;
  }
  // q(p) of the placed curve [m].
  double lateral_at(double p) const {
    return (p + translate_y_) * cos_ - (own_derivative(p, 0) + translate_z_) * sin_;
  }
  // The parameter p with lateral_at(p) = q (Newton from the un-rotated guess); NaN if it fails.
  double parameter_at(double q) const {
    double p = (q + translate_z_ * sin_) / cos_ - translate_y_;
    for (int iteration = 0; iteration < 60; ++iteration) {
      const double slope = cos_ - sin_ * own_derivative(p, 1);
      if (!(slope > 0.0)) break;
      const double step = (lateral_at(p) - q) / slope;
      p -= step;
      if (std::abs(step) <= 1e-15 * (1.0 + std::abs(p))) return p;
    }
    return std::numeric_limits<double>::quiet_NaN();
  }

  std::vector<standard::Section> sections_;
  double translate_y_ = 0.0, translate_z_ = 0.0;  // [m], applied before the rotation
  double rotation_ = 0.0, cos_ = 1.0, sin_ = 0.0;
};

}  // namespace wheelset
