// Unit tests of profile/noise.hpp: Gaussian noise of a known σ injected into the bundled
// S1002 and UIC60 (generated to 15 digits, so their own noise is ~1e-12 m) is recovered from the
// points; the generated files themselves are recognised as generated.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "wheelset/io/csv.hpp"
#include "wheelset/profile/instrument.hpp"
#include "wheelset/profile/noise.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_noise {

namespace {

using namespace wheelset;

const std::string kDir = WHEELSET_PROFILE_DIR;

TEST(Noise, GeneratedProfilesAreRecognised) {
  for (const char* name : {"S1002.csv", "UIC60.csv", "EN15302_WheelA.csv", "EN15302_RailA.csv"}) {
    const NoiseEstimate e = estimate_noise(read_profile_csv(kDir + "/" + name));
    EXPECT_TRUE(e.is_generated()) << name << ": sigma " << e.sigma;
    EXPECT_GT(e.combinations, 500u) << name;
  }
}

// The injected σ (1, 5, 20 µm; the instrument's own noise, a known level) is recovered within
// 15 %, on the points as generated and resampled at 0.2 mm (uniform spacing).
TEST(Noise, InjectedSigmaIsRecovered) {
  for (const char* name : {"S1002.csv", "UIC60.csv"}) {
    const ProfilePoints clean = read_profile_csv(kDir + "/" + name);
    for (const double sigma : {1e-6, 5e-6, 20e-6})
      for (const double step : {0.0, 2e-4})
        for (std::uint64_t seed = 1; seed <= 2; ++seed) {
          InstrumentErrors errors;
          errors.noise_sigma = sigma;
          errors.step = step;
          errors.seed = seed;
          const NoiseEstimate e = estimate_noise(simulate_measurement(clean, errors));
          EXPECT_NEAR(e.sigma / sigma, 1.0, 0.15)
              << name << " sigma " << sigma << " step " << step << " seed " << seed;
          EXPECT_FALSE(e.is_generated());
        }
  }
}

// A straight line with a corner: the fourth differences of a piecewise line vanish except at
// the corner, so without noise the estimate is zero, and with noise the corner does not count.
TEST(Noise, RobustToAKink) {
  ProfilePoints p;
  for (int i = 0; i <= 400; ++i) {
    const double x = -0.04 + 2e-4 * i;
    p.lateral.push_back(x);
    p.vertical.push_back(x < 0 ? 0.05 * x : 1.0 * x);
  }
  EXPECT_LT(estimate_noise(p).sigma, 1e-12);
  InstrumentErrors errors;
  errors.noise_sigma = 5e-6;
  errors.seed = 7;
  EXPECT_NEAR(estimate_noise(simulate_measurement(p, errors)).sigma / 5e-6, 1.0, 0.15);
}

TEST(Noise, TooFewPoints) {
  ProfilePoints p;
  p.lateral = {0.0, 1e-3, 2e-3, 3e-3};
  p.vertical = {0.0, 1e-6, -1e-6, 0.0};
  const NoiseEstimate e = estimate_noise(p);
  EXPECT_EQ(e.combinations, 0u);
  EXPECT_EQ(e.sigma, 0.0);
}

}  // namespace

}  // namespace test_noise
