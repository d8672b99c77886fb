// Validation of the default smoothing of measured profiles (profile/smoothing_criterion.hpp)
// against the clean profiles: S1002 on UIC60 (1:40) resampled at 0.2 mm with σ = 5 µm of noise
// (profile/instrument.hpp) must give, at the default smoothing, the centred contact of the clean
// pair within the spread a sweep over seeds showed (docs/theory.md, "Measured profiles"); the
// bundled MiniProf pair must give curvature radii of tens to hundreds of millimetres (the
// interpolated points give a "tread radius" of 3.9 mm).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "wheelset/io/any.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/profile/instrument.hpp"
#include "wheelset/profile/noise.hpp"
#include "wheelset/profile/smoothing_criterion.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_measured_profiles {

namespace {

using namespace wheelset;

const std::filesystem::path kProfiles(WHEELSET_PROFILE_DIR);
std::filesystem::path refdir() {
  return std::filesystem::path(WHEELSET_SHARED_DIR) / "refdata" / "profiles";
}

ProfileCurve smoothed_curve(const ProfilePoints& p, double wavelength) {
  if (!(wavelength > 0)) return ProfileCurve::from_points(p);
  CleaningOptions options;
  options.filter_wavelength = wavelength;
  return ProfileCurve::from_points(clean_profile(p, options).points);
}

CentredContact default_contact(const ProfilePoints& wheel, const ProfilePoints& rail,
                               const TrackSetup& setup, double* wheel_l = nullptr,
                               double* rail_l = nullptr) {
  const SmoothingChoice w = default_smoothing(wheel), r = default_smoothing(rail);
  if (wheel_l) *wheel_l = w.filter_wavelength;
  if (rail_l) *rail_l = r.filter_wavelength;
  return find_centred_contact(Track(smoothed_curve(wheel, w.filter_wavelength),
                                    smoothed_curve(rail, r.filter_wavelength), setup));
}

TEST(MeasuredProfiles, GeneratedProfilesAreNotSmoothed) {
  EXPECT_EQ(default_smoothing(read_profile_csv(kProfiles / "S1002.csv")).filter_wavelength, 0.0);
  EXPECT_EQ(default_smoothing(read_profile_csv(kProfiles / "UIC60.csv")).filter_wavelength, 0.0);
}

// Tolerances: a sweep over seeds 1-24 (wheel; rail 1001-1024; σ = 5 µm, 0.2 mm; default
// smoothing wheel 2.1-4.9 mm, rail 1.2-3.5 mm; docs/theory.md, "Measured profiles") gave
// h 0.0179 … 0.0683 (clean 0.0243; the clean pair has a competing contact 8 µm from touching, so
// the contact point itself can move), c2w −4.9 … 8.9 1/m (clean −2.58), c2r −55 … −2.3 1/m
// (clean −3.34); the interpolated noisy points give h −0.014 … 0.050 and c2w −61 … 1213 1/m. The
// bounds are those spreads rounded up: |Δh| < 0.045, |Δc2w| < 12 1/m, |Δc2r| < 55 1/m.
TEST(MeasuredProfiles, DefaultSmoothingRecoversTheCleanContact) {
  const ProfilePoints wheel = read_profile_csv(kProfiles / "S1002.csv");
  const ProfilePoints rail = read_profile_csv(kProfiles / "UIC60.csv");
  const CentredContact clean = find_centred_contact(
      Track(ProfileCurve::from_points(wheel), ProfileCurve::from_points(rail), TrackSetup{}));
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    InstrumentErrors e;
    e.noise_sigma = 5e-6;
    e.step = 2e-4;
    e.seed = seed;
    const ProfilePoints w = simulate_measurement(wheel, e);
    e.seed = seed + 1000;
    const ProfilePoints r = simulate_measurement(rail, e);
    double lw = 0, lr = 0;
    const CentredContact c = default_contact(w, r, TrackSetup{}, &lw, &lr);
    std::printf("seed %llu: smoothing wheel %.2f mm, rail %.2f mm: h %.4f, c2w %.2f, c2r %.2f\n",
                static_cast<unsigned long long>(seed), lw * 1e3, lr * 1e3, c.conicity, c.wheel_c[2],
                c.rail_c[2]);
    EXPECT_GT(lw, 1e-3);
    EXPECT_GT(lr, 1e-3);
    EXPECT_NEAR(c.conicity, clean.conicity, 0.045) << "seed " << seed;
    EXPECT_NEAR(c.wheel_c[2], clean.wheel_c[2], 12.0) << "seed " << seed;
    EXPECT_NEAR(c.rail_c[2], clean.rail_c[2], 55.0) << "seed " << seed;
  }
}

// The MiniProf pair at 1:40: interpolated, the "wheel tread radius" is 3.9 mm (c2w = 258 1/m);
// a worn wheel tread and rail crown have radii of tens to hundreds of millimetres.
TEST(MeasuredProfiles, MiniProfPairHasPlausibleRadii) {
  if (!std::filesystem::exists(refdir() / "avg_wheel.whl") ||
      !std::filesystem::exists(refdir() / "avg_HR.BAN"))
    GTEST_SKIP() << "refdata not present in " << refdir();
  ProfileFormatOptions wo, ro;
  wo.kind = ProfileKind::kWheel;
  ro.kind = ProfileKind::kRail;
  const ProfilePoints wheel = read_profile_any(refdir() / "avg_wheel.whl", wo).points;
  const ProfilePoints rail = read_profile_any(refdir() / "avg_HR.BAN", ro).points;
  EXPECT_FALSE(estimate_noise(wheel).is_generated());
  EXPECT_FALSE(estimate_noise(rail).is_generated());
  double lw = 0, lr = 0;
  const CentredContact c = default_contact(wheel, rail, TrackSetup{}, &lw, &lr);
  const double rw = 1.0 / std::abs(c.wheel_c[2]), rr = 1.0 / std::abs(c.rail_c[2]);
  std::printf(
      "MiniProf pair: sigma wheel %.2f um, rail %.2f um; smoothing %.2f mm, %.2f mm; "
      "h %.4f; radii wheel %.1f mm, rail %.1f mm\n",
      estimate_noise(wheel).sigma * 1e6, estimate_noise(rail).sigma * 1e6, lw * 1e3, lr * 1e3,
      c.conicity, rw * 1e3, rr * 1e3);
  EXPECT_GT(rw, 0.010);
  EXPECT_LT(rw, 1.0);
  EXPECT_GT(rr, 0.010);
  EXPECT_LT(rr, 1.0);
}

}  // namespace

}  // namespace test_measured_profiles
