// tests/support/profile_probes.hpp — small probes of the analytic profiles for the dimension
// tests: the height in millimetres, the root of a function by bisection, and a central
// difference.
#pragma once

#include <functional>

#include "wheelset/profile/standard.hpp"

namespace wheelset::test_support {

// F(s) [mm] of an analytic profile at s [mm].
inline double F(const standard::AnalyticProfile& p, double s_mm) {
  return p.height(s_mm * 1e-3) * 1e3;
}

// Root of f on [a, b] by bisection (f(a), f(b) of opposite sign), to 1e-13.
inline double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200 && b - a > 1e-13; ++i) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Fourth-order central difference of f at x with step h (truncation ~h^4, so steep arcs need no
// special care).
inline double central_difference(const std::function<double(double)>& f, double x, double h) {
  return (8.0 * (f(x + h) - f(x - h)) - (f(x + 2 * h) - f(x - 2 * h))) / (12.0 * h);
}

}  // namespace wheelset::test_support
