// Validation of wheelset/integrator.hpp on S1002/UIC60 at 1:40 (gauge 1435 mm, flange back
// 1360 mm, r0 460 mm): the full nonlinear kinematic orbits through the contact-point jumps.
// References: the rigid rolling wheelset's contact functions (contact_functions.hpp, an
// independent continuation in y with its own jump location) jump at ±0.2091 mm, ±4.85 mm and
// ±6.25 mm; under the yaw of the orbit the first jump moves by micrometres only. Reversibility
// closes every orbit through its jumps, and between jump thresholds the wavelength L(A) is a
// smooth function of the amplitude.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "wheelset/io/csv.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/profile/standard.hpp"
#include "wheelset/track/centred_contact.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_integrator_standard {

namespace {

using namespace wheelset;

ContactGeometry s1002_uic60_1to40() {
  const std::string dir = WHEELSET_PROFILE_DIR;
  TrackSetup setup;  // gauge 1.435, 1:40, flange back 1.360, r0 0.460
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), setup);
  return symmetric_geometry(find_centred_contact(track));
}

// The independent check of an orbit: at every recorded state (every `stride`-th) the whole-wheel
// global check (competing_contacts(), contact.hpp, with `options`) looks for a competing contact
// that penetrates. Returns the lowest competing gap found [m] (0 if none is below zero) and the
// number of states checked.
struct GlobalCheckResult {
  double worst = 0.0;
  std::size_t checked = 0;
};
GlobalCheckResult lowest_competing_gap(const KinematicIntegrator& it, const Orbit& o,
                                       const GlobalCheckOptions& options, std::size_t stride = 1) {
  GlobalCheckResult out;
  ContactState previous = o.start;
  for (std::size_t i = 0; i < o.trajectory.size(); ++i) {
    const OrbitSample& p = o.trajectory[i];
    // The sample's contact points, δ and ξ from the previous state (the samples are close).
    const ContactState s = it.solver().solve_at_lateral(p.y, p.yaw, [&] {
      ContactState g = previous;
      g.yaw = p.yaw;
      g.roll = p.roll;
      g.X[kLateral] = p.y;
      g.X[kVertical] = p.z;
      for (const Side side : kBothSides) {
        g.X[slot(kChi, side)] = p.chi[index(side)];
        g.X[slot(kGamma, side)] = p.gamma[index(side)];
      }
      return g;
    }());
    if (!s.ok()) continue;
    previous = s;
    if (i % stride != 0) continue;
    ++out.checked;
    for (const auto& c : competing_contacts(it.geometry(), s, options))
      if (c.found) out.worst = std::min(out.worst, c.gap);
  }
  return out;
}

TEST(IntegratorStandard, S1002OrbitsCloseThroughTheJumps) {
  KinematicIntegrator it(s1002_uic60_1to40());
  std::printf("  A [mm]   Omega/omega   L [m]      tan(ge)   yaw amp [mrad]  jumps  closure\n");
  for (const double a_mm : {0.1, 0.5, 1.0, 2.0, 3.0}) {
    const Orbit o = it.orbit(a_mm * 1e-3);
    ASSERT_TRUE(o.ok) << a_mm << " mm: " << o.message;
    std::printf("  %5.2f   %.9f   %.6f   %.5f   %.5f        %zu     %.1e\n", a_mm,
                o.frequency_ratio, o.wavelength, o.equivalent_conicity, o.yaw_amplitude * 1e3,
                o.jumps.size(), o.closure_error);
    for (const OrbitJump& j : o.jumps)
      std::printf(
          "      jump t = %.6f side %zu at y = %+.6f mm, psi = %+.4e: chi %.3f -> %.3f mm\n",
          j.time, index(j.side), j.lateral * 1e3, j.yaw, j.from_chi * 1e3, j.to_chi * 1e3);
    EXPECT_LT(o.closure_error, 1e-8) << a_mm;
    EXPECT_LT(o.closure_lateral, 1e-8) << a_mm;
    EXPECT_EQ(o.missed_jumps, 0);
    EXPECT_NEAR(o.lateral_amplitude, a_mm * 1e-3, 1e-9);
    // Below the first threshold no jump; above it each side jumps twice per period (out and
    // back), near the rigid wheelset's ±0.2091 mm.
    if (a_mm < 0.2) {
      EXPECT_TRUE(o.jumps.empty());
    } else {
      ASSERT_EQ(o.jumps.size(), 4u) << a_mm;
      for (const OrbitJump& j : o.jumps) {
        EXPECT_NEAR(std::abs(j.lateral), 0.2091e-3, 3e-6) << a_mm;
        EXPECT_GT(std::abs(j.to_chi - j.from_chi), 5e-3);  // a jump, not a slide
      }
    }
  }
}

TEST(IntegratorStandard, S1002FlangeRootJumpsAtLargeAmplitude) {
  // At 5 mm the orbit also crosses the flange-root jump near ±4.85 mm.
  KinematicIntegrator it(s1002_uic60_1to40());
  const Orbit o = it.orbit(5e-3);
  ASSERT_TRUE(o.ok) << o.message;
  int flange_root = 0;
  for (const OrbitJump& j : o.jumps)
    if (std::abs(std::abs(j.lateral) - 4.85e-3) < 0.05e-3) ++flange_root;
  EXPECT_EQ(flange_root, 4);
  EXPECT_EQ(o.jumps.size(), 8u);
  EXPECT_LT(o.closure_error, 1e-8);
  std::printf("  5 mm: Omega/omega = %.9f, L = %.6f m, %zu jumps, closure %.1e\n",
              o.frequency_ratio, o.wavelength, o.jumps.size(), o.closure_error);
}

TEST(IntegratorStandard, S1002WavelengthContinuousBetweenJumpThresholds) {
  // Between the 0.21 mm and 4.85 mm thresholds the same jumps occur at every amplitude, so L(A)
  // is smooth: on a 0.1 mm grid from 1 to 3 mm the second differences are small against the
  // first differences (no step).
  KinematicIntegrator it(s1002_uic60_1to40());
  std::vector<double> amplitudes;
  for (int i = 0; i <= 20; ++i) amplitudes.push_back(1e-3 + 1e-4 * i);
  const auto bb = it.backbone(amplitudes);
  std::printf("  backbone A [mm], Omega/omega, L [m], tan(ge)\n");
  for (const auto& p : bb) {
    ASSERT_TRUE(p.orbit.ok) << p.amplitude << ": " << p.orbit.message;
    EXPECT_EQ(p.orbit.jumps.size(), 4u);
    std::printf("  %.2f  %.9f  %.6f  %.5f\n", p.amplitude * 1e3, p.orbit.frequency_ratio,
                p.orbit.wavelength, p.orbit.equivalent_conicity);
  }
  double max_first = 0.0, max_second = 0.0;
  for (std::size_t i = 1; i + 1 < bb.size(); ++i) {
    const double l0 = bb[i - 1].orbit.wavelength, l1 = bb[i].orbit.wavelength,
                 l2 = bb[i + 1].orbit.wavelength;
    max_first = std::max(max_first, std::abs(l2 - l0) / 2);
    max_second = std::max(max_second, std::abs(l2 - 2 * l1 + l0));
  }
  std::printf("  max |dL| per 0.1 mm %.4f m, max |d2L| %.4f m\n", max_first, max_second);
  EXPECT_LT(max_second, 0.25 * max_first);
}

}  // namespace

namespace {

TEST(IntegratorStandard, FastTrackingFindsTheSameJumpsAsScanningEveryStep) {
  // The reference configuration evaluates the tracker's whole wheel grid after every accepted step
  // (what competing_contacts() does); the default re-evaluates only where a bound on the pose
  // change says a gap could be small. Both must switch at the same instants to the same points.
  // The integration itself does not depend on the scans, so the times agree to rounding.
  IntegratorOptions fast_options, every_options;
  fast_options.record_trajectory = every_options.record_trajectory = false;
  every_options.tracker.every_step = true;
  KinematicIntegrator fast(s1002_uic60_1to40(), fast_options),
      every(s1002_uic60_1to40(), every_options);
  for (const double a_mm : {0.5, 3.0, 5.0, 6.0}) {
    const Orbit f = fast.orbit(a_mm * 1e-3, AmplitudeKind::kLateral, 2);
    const Orbit e = every.orbit(a_mm * 1e-3, AmplitudeKind::kLateral, 2);
    ASSERT_TRUE(f.ok) << a_mm << ": " << f.message;
    ASSERT_TRUE(e.ok) << a_mm << ": " << e.message;
    EXPECT_EQ(f.missed_jumps, 0) << a_mm;
    EXPECT_EQ(e.missed_jumps, 0) << a_mm;
    ASSERT_EQ(f.jumps.size(), e.jumps.size()) << a_mm;
    EXPECT_GE(f.jumps.size(), 8u) << a_mm;  // two periods, each side out and back
    for (std::size_t i = 0; i < f.jumps.size(); ++i) {
      EXPECT_NEAR(f.jumps[i].time, e.jumps[i].time, 1e-9) << a_mm << " mm, jump " << i;
      EXPECT_EQ(f.jumps[i].side, e.jumps[i].side);
      EXPECT_NEAR(f.jumps[i].to_chi, e.jumps[i].to_chi, 1e-9);
    }
    EXPECT_NEAR(f.period, e.period, 1e-9);
    EXPECT_LT(f.full_scans, e.full_scans);
    std::printf("  %.1f mm: %zu jumps, %ld steps, %ld full scans (every step: %ld)\n", a_mm,
                f.jumps.size(), f.steps, f.full_scans, e.full_scans);
  }
}

TEST(IntegratorStandard, TrackedMinimaAgreeWithTheGlobalCheck) {
  // The tracker's polished competing minimum (Newton in (χ, δ) with exact derivatives) against
  // competing_contacts() at its fine setting (golden section on a 50 µm scan of the circle
  // minima, contact.hpp), at states of the orbits.
  const ContactGeometry g = s1002_uic60_1to40();
  KinematicIntegrator it(g);
  ContactTracker tracker(it.geometry(), GlobalCheckOptions{});
  int compared = 0;
  for (const double a_mm : {0.0, 0.1, 0.15, 0.2, 4.8}) {
    for (const double yaw : {0.0, 1e-3, -2e-3}) {
      const ContactState s = it.solver().solve_at_lateral(
          a_mm * 1e-3, yaw, it.start_state(a_mm * 1e-3, AmplitudeKind::kLateral));
      ASSERT_TRUE(s.ok()) << a_mm;
      tracker.reset(s);
      const auto cc = competing_contacts(it.geometry(), s, GlobalCheckOptions{}.fine());
      for (const Side side : kBothSides) {
        const TrackedMinimum m = tracker.lowest(s, side);
        const CompetingContact& c = cc[index(side)];
        if (!m.found || m.gap > 5e-5) continue;  // followed only when near contact
        ASSERT_TRUE(c.found);
        EXPECT_NEAR(m.gap, c.gap, 2e-9) << a_mm << " mm, yaw " << yaw << ", side " << index(side);
        EXPECT_NEAR(m.chi, c.chi, 2e-5) << a_mm << " mm, yaw " << yaw << ", side " << index(side);
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 6);
}

}  // namespace

namespace {

TEST(IntegratorStandard, S1002OrbitsOntoTheFlangeFace) {
  // Beyond ±6.25 mm the contact jumps onto the flange face (contact angle ~67°, the third jump
  // of the contact functions). Under the orbit's yaw (10–20 mrad here) the lowest point of a
  // flange circle lies ~0.03 rad away from the contact's δ; the competing contact is found there.
  // Independent check: at every recorded state of the orbit the whole-wheel global check
  // (competing_contacts(), contact.hpp) finds no penetration anywhere else.
  KinematicIntegrator it(s1002_uic60_1to40());
  for (const double a_mm : {6.5, 7.0, 8.0}) {
    const Orbit o = it.orbit(a_mm * 1e-3);
    ASSERT_TRUE(o.ok) << a_mm << ": " << o.message;
    EXPECT_EQ(o.missed_jumps, 0) << a_mm;
    EXPECT_LT(o.closure_error, 1e-8) << a_mm;
    EXPECT_LT(o.closure_lateral, 1e-8) << a_mm;
    EXPECT_NEAR(o.lateral_amplitude, a_mm * 1e-3, 1e-9);
    // Each side: tread → flange root → flange face and back: 12 jumps, 4 onto or off the face.
    ASSERT_EQ(o.jumps.size(), 12u) << a_mm;
    int face = 0;
    for (const OrbitJump& j : o.jumps)
      if (std::min(j.from_chi, j.to_chi) < -0.040) ++face;
    EXPECT_EQ(face, 4) << a_mm;
    const GlobalCheckResult check = lowest_competing_gap(it, o, GlobalCheckOptions{});
    const double worst = check.worst;
    EXPECT_GT(check.checked, o.trajectory.size() * 9 / 10) << a_mm;
    EXPECT_GT(worst, -1e-9) << a_mm;
    std::printf(
        "  %.1f mm: Omega/omega = %.6f, L = %.4f m, yaw amplitude %.2f mrad, roll %.2f "
        "mrad, closure %.1e, lowest competing gap %.1e m\n",
        a_mm, o.frequency_ratio, o.wavelength, o.yaw_amplitude * 1e3, o.roll_amplitude * 1e3,
        o.closure_error, worst);
  }
}

TEST(IntegratorStandard, S1002NarrowFlangeFaceValleysAreFoundByTheEvents) {
  // Near 6.35 mm and 11-12 mm the return jump onto the flange face goes to a valley of the gap
  // narrower than the tracker's 1 mm wheel grid, at the edge of the rail profile (the 1:20
  // flank, γ ≈ −35.07 mm of a domain ending at −35.78 mm): the grid values fall monotonically
  // toward the contact and show no minimum there. The tracker also follows grid points next to
  // the rail's edge and slope sign changes between grid points, so these jumps are events, not
  // found after the step. Independent check: the global check at its fine setting (a 50 µm scan
  // of the circle minima, every minimum refined) finds no penetration at any fifth recorded state.
  KinematicIntegrator it(s1002_uic60_1to40());
  for (const double a_mm : {6.35, 11.5}) {
    const Orbit o = it.orbit(a_mm * 1e-3);
    ASSERT_TRUE(o.ok) << a_mm << ": " << o.message;
    EXPECT_EQ(o.missed_jumps, 0) << a_mm;
    ASSERT_EQ(o.jumps.size(), 12u) << a_mm;
    EXPECT_LT(o.closure_error, 1e-8) << a_mm;
    EXPECT_LT(o.closure_lateral, 1e-8) << a_mm;
    const GlobalCheckResult check = lowest_competing_gap(it, o, GlobalCheckOptions{}.fine(), 5);
    EXPECT_GT(check.worst, -1e-9) << a_mm;
    EXPECT_GT(check.checked, o.trajectory.size() / 6) << a_mm;
    std::printf("  %.2f mm: %zu jumps, closure %.1e, lowest competing gap %.1e m (%zu states)\n",
                a_mm, o.jumps.size(), o.closure_error, check.worst, check.checked);
  }
}

// The bundled S1002 on 60E1 (UIC60.csv), which carry their breaks (the splines split at the
// curvature jumps: issue 15), at 1:40 and 1:20. Every jump must be an event or a crossing
// located inside its step (missed_jumps = 0), and the orbit must close to 1e-9 at rtol 1e-11 (the
// closure follows the tolerance: 1e-9 at 1e-10 for the largest amplitudes). The amplitudes
// include the cases that failed before: 6.3 mm at 1:40 (the contact solve slid to another
// minimum of the conformal flange-root valley inside a step), 7.05 and 9.05 mm at 1:20 (a
// minimum born inside a step under the one whose root fired: switched late at the root, closure
// 1e-5), 12.3 mm at 1:20 (grid points over the rail's end not re-evaluated: a penetration found
// after the step) and 12.15 and 12.2 mm at 1:20 (the flange-face minimum 0.7 mm from the
// gauge-side end of the placed 60E1, where its R13 arc reaches TrackSetup::max_rail_slope: its
// circle's lowest point lies on the rail while the point at the contact's δ does not, and the
// scans took it for off the rail until it penetrated). Independent
// check: the whole-wheel global check at every fifth recorded state finds no competing contact
// below -1e-9 m. scripts/orbit-sweep runs every 0.05 mm from 0.05 to 12.5 mm.
ContactGeometry s1002_60e1_with_breaks(double inclination) {
  TrackSetup setup;
  setup.rail_inclination = inclination;
  const std::string dir = WHEELSET_PROFILE_DIR;
  const ProfilePoints wheel = read_profile_csv(dir + "/S1002.csv"),
                      rail = read_profile_csv(dir + "/UIC60.csv");
  // The files' breaks are the definitions' curvature breaks.
  const auto near = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-12) return false;
    return true;
  };
  EXPECT_TRUE(near(wheel.breaks, standard::S1002Wheel().curvature_breaks()));
  EXPECT_TRUE(near(rail.breaks, standard::Rail60E1().curvature_breaks()));
  const Track track(ProfileCurve::from_points(wheel), ProfileCurve::from_points(rail), setup);
  return symmetric_geometry(find_centred_contact(track));
}

TEST(IntegratorStandard, ProfilesWithBreaksEveryJumpAnEvent) {
  IntegratorOptions options;
  options.relative_tolerance = 1e-11;
  struct Case {
    double inclination;
    std::vector<double> amplitudes_mm;
  };
  for (const Case& c : {Case{1.0 / 40, {0.05, 1.0, 4.0, 6.3, 6.55, 8.3, 12.5}},
                        Case{1.0 / 20, {0.5, 3.0, 7.05, 9.05, 12.15, 12.2, 12.3}}}) {
    KinematicIntegrator it(s1002_60e1_with_breaks(c.inclination), options);
    for (const double a_mm : c.amplitudes_mm) {
      SCOPED_TRACE(std::to_string(a_mm) + " mm at 1:" + std::to_string(1 / c.inclination));
      const Orbit o = it.orbit(a_mm * 1e-3);
      ASSERT_TRUE(o.ok) << o.message;
      EXPECT_EQ(o.missed_jumps, 0);
      EXPECT_LT(o.closure_error, 1e-9);
      EXPECT_EQ(o.jumps.size() % 2, 0u);  // a symmetric orbit jumps alike on both sides
      const GlobalCheckResult check = lowest_competing_gap(it, o, GlobalCheckOptions{}, 5);
      EXPECT_GT(check.worst, -1e-9);
      std::printf("  1:%.0f %5.2f mm: %2zu jumps (%d located), closure %.1e, lowest gap %.1e m\n",
                  1 / c.inclination, a_mm, o.jumps.size(), o.located_jumps, o.closure_error,
                  check.worst);
    }
  }
}

TEST(IntegratorStandard, BundledSplinesAgreeWithTheExactDefinitions) {
  // Issue 15 §1: orbits on the spline files agree with orbits on the analytic definitions,
  // evaluated exactly (AnalyticProfile::exact_curve(): the sections themselves, the rail rotated
  // exactly by its cant, AnalyticCurve), to 1e-6 relative in Ω and L wherever the two have the same
  // jumps. rtol 1e-11 keeps the integration's own error below 1e-9.
  IntegratorOptions options;
  options.relative_tolerance = 1e-11;
  options.record_trajectory = false;
  struct Case {
    double inclination;
    std::vector<double> amplitudes_mm;
  };
  for (const Case& c :
       {Case{1.0 / 40, {0.1, 0.5, 1, 2, 3, 4, 5, 5.5, 6}}, Case{1.0 / 20, {0.5, 1, 2, 4}}}) {
    TrackSetup setup;
    setup.rail_inclination = c.inclination;
    const Track exact(standard::S1002Wheel().exact_curve(), standard::Rail60E1().exact_curve(),
                      setup);
    KinematicIntegrator files(s1002_60e1_with_breaks(c.inclination), options),
        definitions(symmetric_geometry(find_centred_contact(exact)), options);
    for (const double a_mm : c.amplitudes_mm) {
      SCOPED_TRACE(std::to_string(a_mm) + " mm at 1:" + std::to_string(1 / c.inclination));
      const Orbit a = files.orbit(a_mm * 1e-3), b = definitions.orbit(a_mm * 1e-3);
      ASSERT_TRUE(a.ok && b.ok) << a.message << b.message;
      ASSERT_EQ(a.jumps.size(), b.jumps.size());
      EXPECT_EQ(b.missed_jumps, 0);
      EXPECT_LT(b.closure_error, 1e-9);
      EXPECT_NEAR(a.frequency_ratio / b.frequency_ratio, 1.0, 1e-6);
      EXPECT_NEAR(a.wavelength / b.wavelength, 1.0, 1e-6);
      std::printf("  1:%.0f %4.1f mm: %2zu jumps, Omega %.1e, L %.1e relative\n", 1 / c.inclination,
                  a_mm, a.jumps.size(), std::abs(a.frequency_ratio / b.frequency_ratio - 1),
                  std::abs(a.wavelength / b.wavelength - 1));
    }
  }
}

TEST(IntegratorStandard, FlangeFacePeriodsConvergeWithTheTolerance) {
  // On the flange face the default rtol 1e-10 gives the period to a few 1e-8 relative of the
  // same orbit at rtol 1e-12 (measured 2.9e-8 at 7.44 mm and 6e-9 at 8.3 mm; at rtol 1e-11 both
  // agree with 1e-12 to 1e-10). How close depends on where CVODE restarts: the tracker's
  // re-evaluation of the grid points over the rail's end (tracker.hpp) moved the 7.44 mm orbit
  // from 4e-10 to 2.9e-8. A step-size policy that lets Adams run at high order with large steps
  // (CVodeSetEtaFixedStepBounds(0, 1.2), tried) broke this: 6.4e-8 at 7.44 mm and 3.7e-8 at
  // 8.3 mm (2.2e-7 at 8.2999999999999865 mm).
  const ContactGeometry g = s1002_uic60_1to40();
  IntegratorOptions loose, tight;
  loose.record_trajectory = tight.record_trajectory = false;
  tight.relative_tolerance = 1e-12;
  KinematicIntegrator a(g, loose), b(g, tight);
  for (const double a_mm : {7.44, 8.3}) {
    const Orbit o = a.orbit(a_mm * 1e-3), reference = b.orbit(a_mm * 1e-3);
    ASSERT_TRUE(o.ok && reference.ok) << a_mm;
    EXPECT_NEAR(o.period / reference.period, 1.0, 4e-8) << a_mm;
    EXPECT_LT(o.closure_error, 6e-9) << a_mm;
    std::printf("  %.2f mm: period %.12f (rtol 1e-12: %.12f), closure %.1e\n", a_mm, o.period,
                reference.period, o.closure_error);
  }
}

}  // namespace

}  // namespace test_integrator_standard
