// wheelset/contact/detail/golden_section.hpp — the golden-section search of the gap scans, written
// once: the whole-wheel check refines its candidates with it (global_check.hpp), the tracker
// locates the deepest point of an overlap (tracker.hpp). Each iteration evaluates f at both
// interior points, as the scans always have (the results are part of their contract).
#pragma once

namespace wheelset::detail {

// The midpoint of [a, b] after golden-section steps toward the lower of f's values at the two
// interior points, until `iterations` steps are done or b − a ≤ tolerance. f need not be finite
// (+∞ off a profile).
template <typename F>
double golden_section_midpoint(const F& f, double a, double b, int iterations,
                               double tolerance = 0.0) {
  constexpr double kRatio = 0.6180339887498949;
  for (int it = 0; it < iterations && b - a > tolerance; ++it) {
    const double x1 = b - kRatio * (b - a), x2 = a + kRatio * (b - a);
    if (f(x1) < f(x2))
      b = x2;
    else
      a = x1;
  }
  return 0.5 * (a + b);
}

}  // namespace wheelset::detail
