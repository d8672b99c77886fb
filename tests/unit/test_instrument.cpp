// Unit tests of profile/instrument.hpp: the statistics of the simulated noise (mean 0, the
// given σ, deterministic per seed) and the geometry of offset, rotation and resampling, checked
// against the closed forms of a straight line and a parabola.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "wheelset/io/csv.hpp"
#include "wheelset/profile/instrument.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_instrument {

namespace {

using namespace wheelset;

ProfilePoints parabola(double from, double to, double step) {
  ProfilePoints p;
  p.source = "parabola";
  const int n = static_cast<int>(std::lround((to - from) / step));
  for (int i = 0; i <= n; ++i) {
    const double x = from + step * i;
    p.lateral.push_back(x);
    p.vertical.push_back(2.0 * x * x);  // curvature 4 1/m
  }
  return p;
}

TEST(Instrument, NoiseStatistics) {
  const ProfilePoints p = parabola(-0.05, 0.05, 1e-5);  // 10001 points
  InstrumentErrors errors;
  errors.noise_sigma = 5e-6;
  errors.seed = 3;
  const ProfilePoints q = simulate_measurement(p, errors);
  ASSERT_EQ(q.size(), p.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(q.lateral[i], p.lateral[i]);
    const double d = q.vertical[i] - p.vertical[i];
    sum += d;
    sum2 += d * d;
  }
  const double n = static_cast<double>(p.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  // Standard error of the mean σ/√n = 5e-8 m: 4 of them. The sample σ has a relative standard
  // error of 1/√(2n) = 0.7 %: 3 % is 4 of them.
  EXPECT_NEAR(mean, 0.0, 4 * 5e-6 / std::sqrt(n));
  EXPECT_NEAR(sd / 5e-6, 1.0, 0.03);
  // Deterministic per seed, different across seeds.
  const ProfilePoints again = simulate_measurement(p, errors);
  EXPECT_EQ(again.vertical, q.vertical);
  errors.seed = 4;
  EXPECT_NE(simulate_measurement(p, errors).vertical, q.vertical);
}

TEST(Instrument, OffsetAndRotationExactly) {
  const ProfilePoints p = parabola(-0.02, 0.02, 1e-4);
  InstrumentErrors errors;
  errors.lateral_offset = 0.3e-3;
  errors.rotation = 2e-3;
  const ProfilePoints q = simulate_measurement(p, errors);
  ASSERT_EQ(q.size(), p.size());
  const double c = std::cos(2e-3), s = std::sin(2e-3);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(q.lateral[i], c * p.lateral[i] - s * p.vertical[i] + 0.3e-3, 1e-16);
    EXPECT_NEAR(q.vertical[i], s * p.lateral[i] + c * p.vertical[i], 1e-16);
  }
}

// Resampling a parabola at 0.25 mm with phase 0.1 mm: samples at x = 0.1 mm + k 0.25 mm, on
// the curve (the quintic spline reproduces a parabola to rounding); with an offset the samples
// follow z = 2 (x − offset)².
TEST(Instrument, ResamplingStepAndPhase) {
  const ProfilePoints p = parabola(-0.02, 0.02, 1e-4);
  InstrumentErrors errors;
  errors.step = 0.25e-3;
  errors.phase = 0.1e-3;
  errors.lateral_offset = -0.05e-3;
  const ProfilePoints q = simulate_measurement(p, errors);
  ASSERT_GT(q.size(), 150u);
  EXPECT_GE(q.lateral.front(), -0.02 - 0.05e-3);
  EXPECT_LT(q.lateral.front(), -0.02 - 0.05e-3 + 0.25e-3);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double k = (q.lateral[i] - 0.1e-3) / 0.25e-3;
    EXPECT_NEAR(k, std::round(k), 1e-9);
    const double x = q.lateral[i] + 0.05e-3;
    EXPECT_NEAR(q.vertical[i], 2.0 * x * x, 1e-13);
  }
}

TEST(Instrument, BoxMullerMoments) {
  GaussianNoise g(11);
  const int n = 200000;
  double s1 = 0, s2 = 0, s4 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = g();
    s1 += v;
    s2 += v * v;
    s4 += v * v * v * v;
  }
  EXPECT_NEAR(s1 / n, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 4.0 * std::sqrt(96.0 / n));  // E x⁴ = 3, Var x⁴ = 105 − 9
}

TEST(Instrument, RejectsLargeRotation) {
  const ProfilePoints p = parabola(-0.02, 0.02, 1e-4);
  InstrumentErrors errors;
  errors.rotation = 0.5;
  EXPECT_THROW(simulate_measurement(p, errors), InputError);
}

}  // namespace

}  // namespace test_instrument
