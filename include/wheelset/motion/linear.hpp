// wheelset/motion/linear.hpp — the linear kinematic frequency in closed form (eq. 8).
//
// α/ω from the nominal r, d, h and the profile curvatures c2w, c2r at the centred contact:
//   α = ω √( c2r/(c2r − c2w) · (h r/d) · (1 − h(1+h²)/(c2r d)) )        (corrected eq. 8)
// The paper prints "1 +" in the last factor; with its own sign convention (c2r < 0 for a convex
// rail) the correct sign is "−" (see docs/theory.md and ../shared/docs/model.md): a crowned rail
// raises the frequency of a conical wheelset. Klingel's limit (knife-edge rail, c2r → −∞) is
// α = ω √(h r/d). The kinematic wavelength is L = 2π r / (α/ω) (forward speed r ω per period).
#pragma once

#include <cmath>
#include <limits>
#include <numbers>

namespace wheelset {

struct LinearKinematics {
  double frequency_ratio = 0.0;          // α/ω, corrected eq. (8); NaN if not oscillatory
  double frequency_ratio_printed = 0.0;  // α/ω with eq. (8) as printed (sign error), for reference
  double klingel_frequency_ratio = 0.0;  // √(h r/d)
  double wavelength = 0.0;               // L0 = 2π r/(α/ω) [m]
  double klingel_wavelength = 0.0;       // 2π √(r d/h) [m]
  bool oscillatory = false;              // α² > 0: the centred rolling is a centre, not a saddle
};

// r, d in metres, h dimensionless, c2w, c2r in 1/m (second derivatives of c_w, c_r at 0).
inline LinearKinematics linear_kinematics(double r, double d, double h, double c2w, double c2r) {
  LinearKinematics out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double base = h * r / d;
  const double ratio = c2r / (c2r - c2w);
  const double corrected = ratio * base * (1.0 - h * (1.0 + h * h) / (c2r * d));
  const double printed = ratio * base * (1.0 + h * (1.0 + h * h) / (c2r * d));
  out.oscillatory = corrected > 0.0;
  out.frequency_ratio = out.oscillatory ? std::sqrt(corrected) : nan;
  out.frequency_ratio_printed = printed > 0.0 ? std::sqrt(printed) : nan;
  out.klingel_frequency_ratio = base > 0.0 ? std::sqrt(base) : nan;
  out.wavelength = 2.0 * std::numbers::pi * r / out.frequency_ratio;
  out.klingel_wavelength = 2.0 * std::numbers::pi * r / out.klingel_frequency_ratio;
  return out;
}

}  // namespace wheelset
