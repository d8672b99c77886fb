// wheelset/profile/noise.hpp — the noise level of a sampled profile, estimated from its own
// points (estimate_noise), and whether a profile is generated/analytic rather than measured
// (NoiseEstimate::is_generated).
//
// Method: for every run of five consecutive points, the fourth divided difference
// Σ_j w_j z_j, w_j = 1 / Π_{l≠j} (x_j − x_l), annihilates every cubic, so on a smooth profile it
// holds only the noise (plus f''''·h⁴/√70 of the curve, below 1e-9 m at 0.2 mm spacing even on a
// 10 mm flange-root arc). Divided by ‖w‖ it has, for independent noise of standard deviation σ,
// the variance σ² exactly, whatever the (non-uniform) spacing. σ is then the median absolute
// value of these combinations times 1.4826 (the MAD of a Gaussian): robust, so the few
// combinations that straddle a kink, a curvature break or a steep flange face do not count.
// Units: metres (ProfilePoints); the estimate is in metres.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "wheelset/profile/points.hpp"

namespace wheelset {

// Below this noise level [m] a profile is treated as generated or analytic (written from
// formulas to 1e-5 mm or finer): 1e-5 mm. The bundled CSV files have about 1e-9 mm, the
// Manchester benchmark's SIMPACK files 3e-6 mm; measured profiles (MiniProf, laser) have
// micrometres.
constexpr double kGeneratedNoiseLevel = 1e-8;

struct NoiseEstimate {
  double sigma = 0.0;            // [m] estimated standard deviation of the vertical noise
  std::size_t combinations = 0;  // number of fourth differences used (0: too few points)
  bool is_generated() const { return sigma < kGeneratedNoiseLevel; }
};

// The noise level of `points` (lateral strictly increasing, as the readers return it). Fewer
// than 5 points: sigma 0, combinations 0.
inline NoiseEstimate estimate_noise(const ProfilePoints& points) {
  NoiseEstimate out;
  const std::size_t n = points.size();
  if (n < 5 || points.vertical.size() != n) return out;
  const auto& x = points.lateral;
  const auto& z = points.vertical;
  std::vector<double> e;
  e.reserve(n - 4);
  for (std::size_t i = 0; i + 4 < n; ++i) {
    double w[5];
    double norm2 = 0.0, sum = 0.0;
    bool ok = true;
    for (std::size_t j = 0; j < 5; ++j) {
      double d = 1.0;
      for (std::size_t l = 0; l < 5; ++l)
        if (l != j) d *= x[i + j] - x[i + l];
      if (!(d != 0.0) || !std::isfinite(d)) {
        ok = false;
        break;
      }
      w[j] = 1.0 / d;
    }
    if (!ok) continue;
    // Scale the weights to avoid overflow (only their direction matters).
    double largest = 0.0;
    for (double v : w) largest = std::max(largest, std::abs(v));
    for (std::size_t j = 0; j < 5; ++j) {
      const double v = w[j] / largest;
      norm2 += v * v;
      sum += v * z[i + j];
    }
    if (norm2 > 0 && std::isfinite(sum)) e.push_back(std::abs(sum) / std::sqrt(norm2));
  }
  if (e.empty()) return out;
  const auto mid = e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2);
  std::nth_element(e.begin(), mid, e.end());
  out.sigma = 1.482602218505602 * *mid;
  out.combinations = e.size();
  return out;
}

}  // namespace wheelset
