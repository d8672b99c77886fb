// Tests of the two shortcuts of wheelset/motion/integrator.hpp that leave the orbits unchanged:
//  - IntegratorOptions::half_period: an orbit ended at its first half period by reversibility.
//    The reference is the same orbit integrated over its whole period (the integrator's default,
//    whose closure shows its accuracy): a second computation that shares the right-hand side but
//    not the shortcut. The mirror check of a symmetric pair (y(T/2) = −y(0)) is a property of
//    the exact orbit, not of the code.
//  - the continuation path to an orbit's start, kept between orbits: the start of an orbit must
//    be the same, bit for bit, as from a fresh integrator.
// And of the one-track shortcut of en15302/delta_r.hpp: Δr of a symmetric pair computed once per
// lateral position equals the table of two distinct (equal) tracks, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "../support/geometries.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_integrator_half_period {

namespace {

using namespace wheelset;

IntegratorOptions options(bool half, double rtol = 1e-10) {
  IntegratorOptions o;
  o.relative_tolerance = rtol;
  o.record_trajectory = false;
  o.half_period = half;
  return o;
}

double relative(double a, double b) {
  return std::abs(a - b) / std::abs(b);
}

// The jumps of a full-period orbit before its first half period.
std::size_t first_half_jumps(const Orbit& o, bool* fold) {
  std::size_t n = 0;
  for (const auto& j : o.jumps)
    if (j.time < o.half_period) {
      ++n;
      if (j.fold) *fold = true;
    }
  return n;
}

// P1 with a different wheel on the right side (c2w −1.0 instead of −1.5): not symmetric about
// the track centre.
ContactGeometry asymmetric_pair() {
  ContactGeometry g = test_support::paper_polynomials();
  g.wheel[index(Side::kRight)] = LocalProfile(
      ProfileCurve(TaylorPolynomial{{0, 0.05, -1.0, 4, 30}}, -0.05, 0.05, "wheel right"), 0.0, 1.0);
  return g;
}

TEST(HalfPeriod, S1002OrbitsThroughTheJumpsEqualTheirFullPeriods) {
  const ContactGeometry g = test_support::s1002_uic60();
  ASSERT_TRUE(mirror_symmetric(g));
  // The reference: the full period at rtol 1e-12. On the flange face (from 6.5 mm) the full
  // period at 1e-10 itself is off by up to 3e-8 there (FlangeFacePeriodsConvergeWithTheTolerance,
  // where CVODE restarts at every jump): the half period must be as good.
  KinematicIntegrator full(g, options(false)), half(g, options(true)),
      reference(g, options(false, 1e-12));
  int with_jumps = 0;
  for (const double a_mm : {0.5, 2.0, 5.0, 6.0, 6.5, 7.44, 9.0}) {
    const Orbit f = full.orbit(a_mm * 1e-3), h = half.orbit(a_mm * 1e-3),
                r = reference.orbit(a_mm * 1e-3);
    ASSERT_TRUE(f.ok && h.ok && r.ok) << a_mm << " mm: " << f.message << h.message << r.message;
    bool fold = false;
    const std::size_t jumps = first_half_jumps(f, &fold);
    const double error_half = relative(h.frequency_ratio, r.frequency_ratio),
                 error_full = relative(f.frequency_ratio, r.frequency_ratio);
    std::printf(
        "  %.2f mm: Omega error %.1e (half) %.1e (full), L %.1e / %.1e, jumps %zu / %zu%s, "
        "steps %ld / %ld, mirror %.1e m, closure %.1e m\n",
        a_mm, error_half, error_full, relative(h.wavelength, r.wavelength),
        relative(f.wavelength, r.wavelength), h.jumps.size(), f.jumps.size(), fold ? " (fold)" : "",
        h.steps, f.steps, h.closure_lateral, f.closure_lateral);
    if (fold) {  // not reversible: the whole period, as without the option
      EXPECT_FALSE(h.by_reversibility);
      EXPECT_EQ(h.frequency_ratio, f.frequency_ratio);
      continue;
    }
    EXPECT_TRUE(h.by_reversibility) << a_mm;
    const double allowed = std::max(1e-8, 2 * error_full);
    EXPECT_LT(error_half, allowed) << a_mm;
    EXPECT_LT(relative(h.wavelength, r.wavelength), allowed) << a_mm;
    EXPECT_LT(relative(h.equivalent_conicity, r.equivalent_conicity), 2 * allowed) << a_mm;
    EXPECT_EQ(h.jumps.size(), jumps) << a_mm;  // the first half's
    EXPECT_EQ(2 * jumps, f.jumps.size()) << a_mm;
    // The amplitudes are maxima over the steps: the first half's steps are the full orbit's.
    EXPECT_NEAR(h.lateral_amplitude, std::abs(h.start.lateral()), 1e-8) << a_mm;  // or at −A
    EXPECT_LE(h.yaw_amplitude, f.yaw_amplitude) << a_mm;
    EXPECT_GT(h.yaw_amplitude, (1 - 1e-3) * f.yaw_amplitude) << a_mm;
    // The mirror check: half a period later the wheelset is at −A (and −ϑ).
    EXPECT_LT(h.closure_lateral, 1e-8) << a_mm;
    EXPECT_LT(h.closure_error, 1e-7) << a_mm;
    EXPECT_LT(h.steps, 0.6 * static_cast<double>(f.steps)) << a_mm;
    if (jumps > 0) ++with_jumps;
  }
  EXPECT_GE(with_jumps, 5);  // the shortcut was tested through contact jumps
}

TEST(HalfPeriod, YawStartOfASymmetricPair) {
  const ContactGeometry g = test_support::paper_polynomials();
  ASSERT_TRUE(mirror_symmetric(g));
  KinematicIntegrator full(g, options(false)), half(g, options(true));
  const Orbit f = full.orbit(0.01, AmplitudeKind::kYaw), h = half.orbit(0.01, AmplitudeKind::kYaw);
  ASSERT_TRUE(f.ok && h.ok) << f.message << h.message;
  EXPECT_TRUE(h.by_reversibility);
  EXPECT_LT(relative(h.frequency_ratio, f.frequency_ratio), 1e-9);
  EXPECT_LT(relative(h.wavelength, f.wavelength), 1e-9);
  EXPECT_LT(h.closure_error, 1e-9);  // ψ(T/2) = −ψ(0)
  EXPECT_LT(h.closure_lateral, 1e-9);
}

TEST(HalfPeriod, AsymmetricPairLateralStartsOnlyAndNoMirrorCheck) {
  const ContactGeometry g = asymmetric_pair();
  ASSERT_FALSE(mirror_symmetric(g));
  KinematicIntegrator full(g, options(false)), half(g, options(true));
  // A lateral start: ψ = 0 is the fixed set of the x-mirror, which any pair has.
  for (const double a : {2e-3, -2e-3}) {
    const Orbit f = full.orbit(a), h = half.orbit(a);
    ASSERT_TRUE(f.ok && h.ok) << f.message << h.message;
    EXPECT_TRUE(h.by_reversibility);
    EXPECT_LT(relative(h.frequency_ratio, f.frequency_ratio), 1e-9) << a;
    EXPECT_LT(relative(h.wavelength, f.wavelength), 1e-9) << a;
    EXPECT_TRUE(std::isnan(h.closure_lateral) && std::isnan(h.closure_error));
    // Not mirror symmetric: the other turning point is not at −A.
    EXPECT_GT(std::abs(f.end.lateral() - f.start.lateral()), 0.0);
  }
  // A yaw start (y = 0) needs the lateral mirror: the whole period is run.
  const Orbit f = full.orbit(0.005, AmplitudeKind::kYaw),
              h = half.orbit(0.005, AmplitudeKind::kYaw);
  ASSERT_TRUE(f.ok && h.ok) << f.message << h.message;
  EXPECT_FALSE(h.by_reversibility);
  EXPECT_EQ(h.frequency_ratio, f.frequency_ratio);
  EXPECT_EQ(h.closure_error, f.closure_error);
}

TEST(StartPath, AnOrbitStartsTheSameWhateverOrbitsCameBefore) {
  const ContactGeometry g = test_support::s1002_uic60();
  for (const double a : {5e-3, -5e-3}) {
    KinematicIntegrator fresh(g, options(false)), used(g, options(false));
    for (const double before : {0.5e-3, 1e-3, 2e-3, 3e-3}) used.orbit(std::copysign(before, a));
    used.orbit(0.002, AmplitudeKind::kYaw);  // another kind between
    const Orbit f = fresh.orbit(a), u = used.orbit(a);
    ASSERT_TRUE(f.ok && u.ok);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(f.start.X[i], u.start.X[i]) << a << " X" << i;
    EXPECT_EQ(f.frequency_ratio, u.frequency_ratio) << a;
    EXPECT_EQ(f.jumps.size(), u.jumps.size()) << a;
    // A smaller amplitude after a larger one starts from the centre again: the same too.
    const Orbit small_fresh = KinematicIntegrator(g, options(false)).orbit(a / 5);
    const Orbit small_used = used.orbit(a / 5);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(small_fresh.start.X[i], small_used.start.X[i]);
  }
}

TEST(DeltaROneTrack, TheSameTableAsTwoEqualTracks) {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  const Track copy = track;  // another object: the two-sided computation
  const DeltaRTable one = independent_wheels_delta_r(track, track, 10e-3, 1e-4);
  const DeltaRTable two = independent_wheels_delta_r(track, copy, 10e-3, 1e-4);
  ASSERT_EQ(one.points.size(), two.points.size());
  for (std::size_t i = 0; i < one.points.size(); ++i) {
    EXPECT_EQ(one.points[i].delta_r, two.points[i].delta_r) << one.points[i].y;
    EXPECT_EQ(one.points[i].left.wheel_s, two.points[i].left.wheel_s);
    EXPECT_EQ(one.points[i].left.competing_gap, two.points[i].left.competing_gap);
    EXPECT_EQ(one.points[i].right.contact_angle, two.points[i].right.contact_angle);
  }
  ASSERT_EQ(one.jumps.size(), two.jumps.size());
  EXPECT_GE(one.jumps.size(), 2u);  // S1002/UIC60 jumps within ±10 mm
  for (std::size_t i = 0; i < one.jumps.size(); ++i)
    EXPECT_EQ(one.jumps[i].lateral, two.jumps[i].lateral);
}

}  // namespace

}  // namespace test_integrator_half_period
