// Taylor coefficients of eq. (6) for standard profile pairs (S1002 on UIC60 and UIC54 at 1:40
// and 1:20). References: the corrected eq. (8) from the centred contact's curvatures (an
// independent closed form), the symmetry a01 b10 < 0 (a centre), c00 = r, and a Ceres fit of the
// exact rates within a tenth of the validity radius (tolerance 1e-2: a quintic spline's fifth
// derivative jumps at every knot, so beyond the knot spacing the exact rates are not one analytic
// series, and the fit averages the profile's curvature variation over the region; small regions
// are round-off limited instead). The numbers are printed for the record.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "wheelset/io/csv.hpp"
#include "wheelset/motion/taylor.hpp"
#include "wheelset/motion/taylor_fit.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_taylor_standard {

namespace {

using namespace wheelset;

struct Pair {
  const char* rail;
  double inclination;  // 1:n
};

class TaylorStandard : public ::testing::TestWithParam<Pair> {};

TEST_P(TaylorStandard, CoefficientsAlphaKappaValidity) {
  const Pair p = GetParam();
  const std::string dir = WHEELSET_PROFILE_DIR;
  TrackSetup setup;
  setup.rail_inclination = 1.0 / p.inclination;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/" + p.rail + ".csv")),
                    setup);
  const ContactGeometry g = symmetric_geometry(find_centred_contact(track));
  const TaylorCoefficients t = taylor_coefficients(g, 3);
  const LinearKinematics lk = closed_form_linear_kinematics(g);
  const ValidityRadius v = validity_radius(g, t);
  std::printf(
      "[S1002/%s 1:%g] a01 %.8g a03 %.8g a21 %.8g b10 %.8g b30 %.8g b12 %.8g c00 %.8g c20 %.8g "
      "c02 %.8g\n  alpha/omega AD %.12g, eq. (8) %.12g; kappa %.6g; beta_roll %.6g; "
      "symmetry zeros %.2g; validity y %.3g mm (%s)\n",
      p.rail, p.inclination, t.a01(), t.a03(), t.a21(), t.b10(), t.b30(), t.b12(), t.c00(), t.c20(),
      t.c02(), t.frequency_ratio(), lk.frequency_ratio, t.kappa(), t.beta_roll(),
      t.symmetry_zero_size(), v.lateral * 1e3, v.message.c_str());
  EXPECT_LT(t.a01() * t.b10(), 0.0);
  EXPECT_NEAR(t.frequency_ratio(), lk.frequency_ratio, 1e-10 * lk.frequency_ratio);
  EXPECT_NEAR(t.c00(), g.r, 1e-14);
  EXPECT_GT(v.lateral, 0.0);
  EXPECT_EQ(v.warning, v.lateral < 1e-3);
  const TaylorFit fit = fit_taylor_coefficients(g, t, {0.1 * v.lateral, 31, 5});
  std::printf("  fit within %.3g mm: max relative difference of the cubic coefficients %.2g\n",
              0.1 * v.lateral * 1e3, fit.max_relative_cubic);
  EXPECT_TRUE(fit.converged);
  EXPECT_LT(fit.max_relative_cubic, 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Pairs, TaylorStandard,
                         ::testing::Values(Pair{"UIC60", 40}, Pair{"UIC60", 20}, Pair{"UIC54", 40},
                                           Pair{"UIC54", 20}));

}  // namespace

}  // namespace test_taylor_standard
