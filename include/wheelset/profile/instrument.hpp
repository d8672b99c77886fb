// wheelset/profile/instrument.hpp — a measuring-instrument simulator (simulate_measurement):
// turns a profile into what a measuring system would record, with the error kinds EN 15302
// considers for measuring systems: a small rotation, a small lateral offset, resampling at a
// given step and phase, and random Gaussian noise of a given σ.
//
// Method, in this order: each point (x, z) is rotated by `rotation` about the origin,
// (x cos θ − z sin θ, x sin θ + z cos θ), then shifted laterally by `lateral_offset`; if `step`
// > 0 the transformed curve is resampled at x = phase + k·step (all k inside its range) through
// its quintic spline, split at the profile's breaks (profile/spline.hpp); then independent
// N(0, σ²) noise is added to each vertical coordinate. The noise comes from std::mt19937_64
// seeded with `seed` and a Box–Muller transform written here, so a seed gives the same profile
// with every standard library. Units: metres and radians (ProfilePoints).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/profile/points.hpp"
#include "wheelset/profile/spline.hpp"

namespace wheelset {

struct InstrumentErrors {
  double noise_sigma = 0.0;     // [m] standard deviation of the vertical noise; 0: none
  double step = 0.0;            // [m] lateral resampling step; 0: keep the points
  double phase = 0.0;           // [m] lateral position of one sample (x = phase + k·step)
  double lateral_offset = 0.0;  // [m] added to every lateral coordinate
  double rotation = 0.0;        // [rad] counter-clockwise in the (lateral, vertical) plane
  std::uint64_t seed = 1;       // of the noise
};

// Standard normal numbers from a 64-bit Mersenne twister by Box–Muller (portable: the standard
// distributions are implementation-defined).
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1], u2 in [0, 1) from 53 random bits each.
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// The profile as the simulated instrument records it (see the top of the file). The result has
// no breaks (a measured profile does not know them) and no source lines.
inline ProfilePoints simulate_measurement(const ProfilePoints& profile,
                                          const InstrumentErrors& errors) {
  const std::size_t n = profile.size();
  if (n < 2) throw InputError(profile.source, 0, "the instrument simulator needs 2 points or more");
  if (!(errors.noise_sigma >= 0) || !(errors.step >= 0) || !std::isfinite(errors.phase) ||
      !std::isfinite(errors.lateral_offset) || !std::isfinite(errors.rotation) ||
      std::abs(errors.rotation) > 0.1)
    throw InputError(profile.source, 0,
                     "instrument errors: sigma and step must be >= 0, the rotation small "
                     "(|rotation| <= 0.1 rad)");
  ProfilePoints out;
  out.source = profile.source + " (simulated measurement)";
  const double c = std::cos(errors.rotation), s = std::sin(errors.rotation);
  std::vector<double> x(n), z(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = c * profile.lateral[i] - s * profile.vertical[i] + errors.lateral_offset;
    z[i] = s * profile.lateral[i] + c * profile.vertical[i];
  }
  for (std::size_t i = 0; i + 1 < n; ++i)
    if (!(x[i + 1] > x[i]))
      throw InputError(profile.source, 0,
                       "the rotated profile is no longer a function of the lateral coordinate: "
                       "use a smaller rotation");
  if (errors.step > 0) {
    if ((x.back() - x.front()) / errors.step > 1e6)
      throw InputError(profile.source, 0, "the resampling step gives more than a million points");
    std::vector<std::size_t> breaks;
    for (double b : profile.breaks)
      for (std::size_t i = 0; i < n; ++i)
        if (profile.lateral[i] == b) breaks.push_back(i);
    const QuinticSpline spline =
        n >= 6 ? QuinticSpline::with_break_indices(x, z, breaks) : QuinticSpline();
    const double first =
        errors.phase + std::ceil((x.front() - errors.phase) / errors.step) * errors.step;
    for (double k = 0;; ++k) {
      const double xv = first + k * errors.step;
      if (xv > x.back()) break;
      if (xv < x.front()) continue;
      double zv;
      if (n >= 6) {
        zv = spline.value(xv);
      } else {
        std::size_t i = 0;
        while (i + 2 < n && x[i + 1] < xv) ++i;
        zv = z[i] + (xv - x[i]) / (x[i + 1] - x[i]) * (z[i + 1] - z[i]);
      }
      out.lateral.push_back(xv);
      out.vertical.push_back(zv);
    }
  } else {
    out.lateral = x;
    out.vertical = z;
  }
  if (errors.noise_sigma > 0) {
    GaussianNoise gauss(errors.seed);
    for (double& v : out.vertical) v += errors.noise_sigma * gauss();
  }
  return out;
}

}  // namespace wheelset
