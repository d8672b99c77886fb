// wheelset/profile/smoothing_criterion.hpp — the default filter wavelength of a measured
// profile (default_smoothing): the discrepancy principle applied to clean_profile
// (profile/smoothing.hpp, Whittaker smoothing between kinks).
//
// Criterion (Morozov's discrepancy principle, in a robust form): the filter wavelength L is the
// one at which the robust scale of the change the smoothing makes to the points, 1.4826 × the
// median of |smoothed − measured| (the MAD scale of a Gaussian), equals the estimated noise level
// σ of the profile (profile/noise.hpp): the smoothing removes as much as the noise explains, and
// no more. Why this one: it needs only σ, which the profile's own fourth differences give
// robustly, and it cannot undersmooth: generalised cross-validation, the usual alternative,
// assumes independent errors and picks far too short a wavelength on data whose errors are
// correlated (measured profiles resampled or filtered by their instrument). Why robust: the RMS
// form is dominated by the few points where no smoother follows the profile (the vertical
// tangent of a wheel's back face, a steep flange face) and stops at about 0.6 mm on S1002 with
// σ = 5 µm at 0.2 mm, where the curvature is still pure noise (radii of 3 mm); the median form
// gives 2-3.5 mm there, and curvature radii of hundreds of millimetres. The residual scale grows
// with L, so L is found by bisection on log L, between twice the median point spacing and
// `longest`. A generated profile (σ below kGeneratedNoiseLevel) is left alone (wavelength 0).
// Units: metres.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "wheelset/profile/noise.hpp"
#include "wheelset/profile/points.hpp"
#include "wheelset/profile/smoothing.hpp"

namespace wheelset {

struct SmoothingChoice {
  double filter_wavelength = 0.0;  // [m]; 0: not smoothed (a generated profile)
  double noise_sigma = 0.0;        // [m] the σ it was chosen for
  double residual_scale = 0.0;     // [m] robust scale of the change at that wavelength
};

// Robust scale of the change clean_profile makes to the points at filter wavelength L [m]:
// 1.4826 × the median of |smoothed − measured|.
inline double smoothing_residual_scale(const ProfilePoints& points, double wavelength,
                                       CleaningOptions options = {}) {
  if (points.size() == 0) return 0.0;
  options.filter_wavelength = wavelength;
  options.resample_spacing = 0.0;
  const CleaningReport r = clean_profile(points, options);
  std::vector<double> d(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    d[i] = std::abs(r.points.vertical[i] - points.vertical[i]);
  const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
  std::nth_element(d.begin(), mid, d.end());
  return 1.482602218505602 * *mid;
}

// The discrepancy-principle wavelength for noise level `sigma` [m] (see the top of the file).
inline SmoothingChoice discrepancy_smoothing(const ProfilePoints& points, double sigma,
                                             const CleaningOptions& options = {},
                                             double longest = 0.020) {
  SmoothingChoice out;
  out.noise_sigma = sigma;
  if (!(sigma >= kGeneratedNoiseLevel) || points.size() < 6) return out;
  std::vector<double> spacing;
  for (std::size_t i = 0; i + 1 < points.size(); ++i)
    spacing.push_back(points.lateral[i + 1] - points.lateral[i]);
  std::nth_element(spacing.begin(),
                   spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2),
                   spacing.end());
  double lo = std::log(2.0 * spacing[spacing.size() / 2]);
  double hi = std::log(longest);
  if (!(hi > lo)) hi = lo + 1.0;
  if (smoothing_residual_scale(points, std::exp(hi), options) <= sigma) {
    out.filter_wavelength = std::exp(hi);
  } else {
    for (int it = 0; it < 30 && hi - lo > 1e-3; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (smoothing_residual_scale(points, std::exp(mid), options) < sigma)
        lo = mid;
      else
        hi = mid;
    }
    out.filter_wavelength = std::exp(0.5 * (lo + hi));
  }
  out.residual_scale = smoothing_residual_scale(points, out.filter_wavelength, options);
  return out;
}

// The default smoothing of a profile: σ from its own points, then the discrepancy principle.
inline SmoothingChoice default_smoothing(const ProfilePoints& points,
                                         const CleaningOptions& options = {}) {
  return discrepancy_smoothing(points, estimate_noise(points).sigma, options);
}

}  // namespace wheelset
