// wheelset/en15302/conicity.hpp — equivalent conicity from a rolling-radius difference function
// Δr(y).
//
// Owns DeltaRFunction (Δr(y) piecewise linear between tabulated points, with its exact integral
// S(y) = ∫Δr dy) and three ways to an equivalent conicity tan γe at lateral amplitude ŷ:
//  - nonlinear (EN 15302 Annex B): the closed orbit of the kinematic equation
//    y'' + Δr(y)/(2 e r0) = 0 (derivatives along the track). Energy: y'²/2 + S(y)/(2 e r0) is
//    constant, so the turning points y− < y+ have S(y−) = S(y+) (for an asymmetric pair too) and
//    the wavelength is L = 2 ∫ dy / √((S(y+) − S(y))/(e r0)) over [y−, y+]; tan γe = 4π² e r0/L²
//    (independent of e r0). The amplitude is half the peak-to-peak motion, ŷ = (y+ − y−)/2.
//  - regression: the least-squares line Δr ≈ a + 2 tan γe y over [y0 − ŷ, y0 + ŷ] (y0: the
//    equilibrium Δr(y0) = 0);
//  - harmonic linearisation: tan γe = Δr₁/(2ŷ), Δr₁ the first harmonic of Δr(y0 + ŷ sin θ).
// The nonlinear method is validated against the EN 15302:2008 reference cases; the other two
// are the plain definitions above (they agree for a cone, differ where Δr is nonlinear).
// Units: SI (metres).
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/io/csv.hpp"

namespace wheelset {

class DeltaRFunction {
 public:
  DeltaRFunction(std::vector<double> y, std::vector<double> delta_r, std::string source = "")
      : y_(std::move(y)), dr_(std::move(delta_r)), source_(std::move(source)) {
    if (y_.size() < 3 || y_.size() != dr_.size())
      throw InputError(source_, 0, "a delta-r table needs at least 3 points (y, delta r)");
    for (std::size_t i = 1; i < y_.size(); ++i)
      if (!(y_[i] > y_[i - 1]))
        throw InputError(source_, 0, "delta-r table: y must increase strictly");
    // S at the knots (trapezoids are exact for a piecewise-linear function).
    s_.assign(y_.size(), 0.0);
    for (std::size_t i = 1; i < y_.size(); ++i)
      s_[i] = s_[i - 1] + 0.5 * (dr_[i] + dr_[i - 1]) * (y_[i] - y_[i - 1]);
  }

  // A two-column file (y, Δr) in mm, as the CSV profile reader takes it (comma, semicolon or
  // whitespace separated, `#` comments, optional header).
  static DeltaRFunction read(const std::filesystem::path& path) {
    CsvOptions options;
    options.min_points = 3;
    const ProfilePoints p = read_profile_csv(path, options);
    return DeltaRFunction(p.lateral, p.vertical, path.string());
  }

  double lower() const { return y_.front(); }
  double upper() const { return y_.back(); }
  const std::string& source() const { return source_; }

  // Δr(y): linear between points, linearly extrapolated beyond the ends.
  double operator()(double y) const { return value_in(y, interval(y)); }
  // S(y) = ∫_{y_0}^{y} Δr, exact for the piecewise-linear Δr.
  double integral(double y) const { return integral_in(y, interval(y)); }
  // The same two along a scan (y not decreasing from one call to the next; `at` starts at 0):
  // the interval is walked on from the last one instead of searched, with the same result.
  double operator()(double y, std::size_t& at) const { return value_in(y, at = walk(y, at)); }
  double integral(double y, std::size_t& at) const { return integral_in(y, at = walk(y, at)); }
  // The equilibrium y0 with Δr(y0) = 0 nearest to y = 0 (bisection on a sign change).
  double equilibrium() const {
    double best = 0.0, best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < y_.size(); ++i) {
      if ((dr_[i] <= 0 && dr_[i + 1] >= 0) && dr_[i + 1] > dr_[i]) {
        const double y0 = y_[i] - dr_[i] * (y_[i + 1] - y_[i]) / (dr_[i + 1] - dr_[i]);
        if (std::abs(y0) < best_distance) best = y0, best_distance = std::abs(y0);
      }
    }
    if (!std::isfinite(best_distance))
      throw InputError(source_, 0,
                       "delta r has no restoring zero crossing: there is no kinematic oscillation");
    return best;
  }

 private:
  // The interval [y_i, y_i+1] of y: the last i ≤ n − 2 with y_i ≤ y (0 below the table).
  std::size_t interval(double y) const {
    const auto it = std::upper_bound(y_.begin(), y_.end(), y);
    const std::ptrdiff_t i = std::distance(y_.begin(), it) - 1;
    return static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(y_.size()) - 2));
  }
  // interval(y) walked on from the interval i of an earlier y ≤ this one (searched otherwise).
  std::size_t walk(double y, std::size_t i) const {
    if (i > y_.size() - 2 || (i > 0 && y < y_[i])) return interval(y);
    while (i + 2 < y_.size() && !(y < y_[i + 1])) ++i;
    return i;
  }
  double value_in(double y, std::size_t i) const {
    const double t = (y - y_[i]) / (y_[i + 1] - y_[i]);
    return dr_[i] + t * (dr_[i + 1] - dr_[i]);
  }
  double integral_in(double y, std::size_t i) const {
    const double u = y - y_[i];
    const double slope = (dr_[i + 1] - dr_[i]) / (y_[i + 1] - y_[i]);
    return s_[i] + dr_[i] * u + 0.5 * slope * u * u;
  }

  std::vector<double> y_, dr_, s_;
  std::string source_;
};

struct ConicityPoint {
  double amplitude = 0.0;  // ŷ [m]
  double nonlinear = 0.0;  // EN 15302 Annex B
  double regression = 0.0;
  double harmonic = 0.0;
  double exact_3d = std::numeric_limits<double>::quiet_NaN();  // filled by callers with orbits
  double y_minus = 0.0, y_plus = 0.0;                          // turning points of the orbit [m]
  double wavelength_factor = 0.0;  // L/√(e r0): the wavelength for e r0 = 1 m²
  bool extrapolated = false;       // the orbit leaves the Δr table
};

namespace detail {
constexpr int kConicitySamples = 4000;  // the midpoint rules of equivalent_conicity()
// The sines and cosines of the n midpoints of those rules, the same for every amplitude, by the
// loops' own expressions: half period θ = −π/2 + (k + ½) π / n, first harmonic θ = 2π (k + ½) / n.
struct ConicityAngles {
  std::vector<double> half_sin, half_cos, full_sin;
};
inline ConicityAngles conicity_angles(int n) {
  ConicityAngles a;
  for (int k = 0; k < n; ++k) {
    const double half = -0.5 * std::numbers::pi + (k + 0.5) * std::numbers::pi / n;
    a.half_sin.push_back(std::sin(half));
    a.half_cos.push_back(std::cos(half));
    a.full_sin.push_back(std::sin(2 * std::numbers::pi * (k + 0.5) / n));
  }
  return a;
}
// Those of kConicitySamples, computed once.
inline const ConicityAngles& default_conicity_angles() {
  static const ConicityAngles angles = conicity_angles(kConicitySamples);
  return angles;
}
}  // namespace detail

// Turning points y− < y+ with y+ − y− = 2ŷ and S(y+) = S(y−) (energy conservation).
inline std::pair<double, double> turning_points(const DeltaRFunction& dr, double amplitude) {
  const double y0 = dr.equilibrium();
  double lo = y0, hi = y0 + 2 * amplitude;  // y+ ∈ [y0, y0 + 2ŷ]
  auto f = [&](double yp) { return dr.integral(yp) - dr.integral(yp - 2 * amplitude); };
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? hi : lo) = mid;
  }
  const double yp = 0.5 * (lo + hi);
  return {yp - 2 * amplitude, yp};
}

// The wavelength of the kinematic equation for e r0 = 1 (so tan γe = 4π²/L²): the half-period
// integral with y = c + w sin θ, which removes the inverse square-root singularities at the
// turning points (midpoint rule, `samples` points).
inline double kinematic_wavelength_factor(const DeltaRFunction& dr, double y_minus, double y_plus,
                                          int samples = detail::kConicitySamples) {
  const double c = 0.5 * (y_minus + y_plus), w = 0.5 * (y_plus - y_minus);
  const double top = dr.integral(y_plus);
  const bool usual = samples == detail::kConicitySamples;
  const detail::ConicityAngles other =
      usual ? detail::ConicityAngles{} : detail::conicity_angles(samples);
  const detail::ConicityAngles& angles = usual ? detail::default_conicity_angles() : other;
  double half = 0.0;
  std::size_t at = 0;  // y rises with θ: the table is walked
  for (std::size_t k = 0; k < angles.half_sin.size(); ++k) {
    const double energy = top - dr.integral(c + w * angles.half_sin[k], at);
    if (energy > 0) half += w * angles.half_cos[k] / std::sqrt(energy);
  }
  half *= std::numbers::pi / samples;
  return 2.0 * half;
}

inline ConicityPoint equivalent_conicity(const DeltaRFunction& dr, double amplitude) {
  ConicityPoint out;
  out.amplitude = amplitude;
  const auto [ym, yp] = turning_points(dr, amplitude);
  out.y_minus = ym;
  out.y_plus = yp;
  out.extrapolated = ym < dr.lower() || yp > dr.upper();
  out.wavelength_factor = kinematic_wavelength_factor(dr, ym, yp);
  // Δr ≡ 0 over the orbit (a cylindrical tread): no restoring force, an infinite wavelength.
  if (!(out.wavelength_factor > 0)) out.wavelength_factor = std::numeric_limits<double>::infinity();
  out.nonlinear =
      4 * std::numbers::pi * std::numbers::pi / (out.wavelength_factor * out.wavelength_factor);
  // Regression and harmonic linearisation about the equilibrium.
  const double y0 = dr.equilibrium();
  const int n = detail::kConicitySamples;
  const std::vector<double>& sines = detail::default_conicity_angles().full_sin;  // 2π (k + ½)/n
  double sy = 0, sd = 0, syy = 0, syd = 0, first_harmonic = 0;
  std::size_t at = 0;  // the regression's y rises with k: the table is walked
  for (int k = 0; k < n; ++k) {
    const double y = y0 - amplitude + (k + 0.5) * 2 * amplitude / n;
    const double d = dr(y, at);
    sy += y;
    sd += d;
    syy += y * y;
    syd += y * d;
    const double sin_theta = sines[static_cast<std::size_t>(k)];
    first_harmonic += dr(y0 + amplitude * sin_theta) * sin_theta;
  }
  const double slope = (n * syd - sy * sd) / (n * syy - sy * sy);
  out.regression = 0.5 * slope;
  out.harmonic = (2.0 * first_harmonic / n) / (2 * amplitude);
  return out;
}

}  // namespace wheelset
