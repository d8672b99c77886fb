// wheelset/profile/smoothing_criterion.hpp — the default filter wavelength of a measured
// profile (default_smoothing): the discrepancy principle applied to clean_profile
// (profile/smoothing.hpp, Whittaker smoothing between kinks).
//
// Criterion (Morozov's discrepancy principle): the filter wavelength L is the one at which the
// RMS of the change the smoothing makes, over all points, equals the estimated noise level σ of
// the profile (profile/noise.hpp): the smoothing removes as much as the noise explains, and no
// more. Why this one: it needs only σ, which the profile's own fourth differences give robustly,
// and it cannot undersmooth: generalised cross-validation, the usual alternative, assumes
// independent errors and picks far too short a wavelength on data whose errors are correlated
// (measured profiles resampled or filtered by their instrument). The residual RMS grows
// monotonically with L, so L is found by bisection on log L, between twice the median point
// spacing and `longest`. A generated profile (σ below kGeneratedNoiseLevel) is left alone
// (wavelength 0). Units: metres.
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
  double residual_rms = 0.0;       // [m] RMS change of the points at that wavelength
};

// RMS of the change clean_profile makes to the points at filter wavelength L [m].
inline double smoothing_residual_rms(const ProfilePoints& points, double wavelength,
                                     CleaningOptions options = {}) {
  options.filter_wavelength = wavelength;
  options.resample_spacing = 0.0;
  const CleaningReport r = clean_profile(points, options);
  double sum = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = r.points.vertical[i] - points.vertical[i];
    sum += d * d;
  }
  return points.size() ? std::sqrt(sum / static_cast<double>(points.size())) : 0.0;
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
  if (smoothing_residual_rms(points, std::exp(hi), options) <= sigma) {
    out.filter_wavelength = std::exp(hi);
  } else {
    for (int it = 0; it < 30 && hi - lo > 1e-3; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (smoothing_residual_rms(points, std::exp(mid), options) < sigma)
        lo = mid;
      else
        hi = mid;
    }
    out.filter_wavelength = std::exp(0.5 * (lo + hi));
  }
  out.residual_rms = smoothing_residual_rms(points, out.filter_wavelength, options);
  return out;
}

// The default smoothing of a profile: σ from its own points, then the discrepancy principle.
inline SmoothingChoice default_smoothing(const ProfilePoints& points,
                                         const CleaningOptions& options = {}) {
  return discrepancy_smoothing(points, estimate_noise(points).sigma, options);
}

}  // namespace wheelset
