// tests/support/geometries.hpp — the contact geometries the unit tests share (SI units): local
// pairs of the paper's form, c_w(χ) and c_r(γ) with c(0) = 0 and c'(0) = h on both sides, and
// S1002 on UIC60 (60E1) placed on the default track (1:40; WHEELSET_PROFILE_DIR, set by the test
// target, holds the bundled profiles).
#pragma once

#include <string>

#include "wheelset/contact/geometry.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace wheelset::test_support {

// The paper's polynomial pair P1 (model notes; the --local example of the issue), on
// |χ| ≤ wheel_extent and |γ| ≤ rail_extent [m] (the defaults of --local).
inline ContactGeometry paper_polynomials(double wheel_extent = 0.05, double rail_extent = 0.03) {
  return ContactGeometry::local(
      0.46, 0.75,
      ProfileCurve(TaylorPolynomial{{0, 0.05, -1.5, 4, 30}}, -wheel_extent, wheel_extent, "wheel"),
      ProfileCurve(TaylorPolynomial{{0, 0.05, -3.5, -20, 400}}, -rail_extent, rail_extent, "rail"));
}

// A cone of conicity h on a rail crown of radius `crown` [m].
inline ContactGeometry cone_on_crown(double h = 0.05, double crown = 0.3) {
  return ContactGeometry::local(
      0.46, 0.75, ProfileCurve(Line{0.0, h}, -0.05, 0.05, "cone"),
      ProfileCurve(CircularArc::through_origin(h, -crown), -0.03, 0.03, "crown"));
}

// A cone of conicity h on a knife edge (a crown radius of 1 µm stands in for the edge).
inline ContactGeometry knife_edge(double h = 0.05) {
  return ContactGeometry::local(
      0.46, 0.75, ProfileCurve(Line{0.0, h}, -0.05, 0.05, "cone"),
      ProfileCurve(CircularArc::through_origin(h, -1e-6), -4e-7, 4e-7, "knife"));
}

// The bundled S1002 wheel on the bundled UIC60 rail, TrackSetup's defaults.
inline ContactGeometry s1002_uic60() {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  return symmetric_geometry(find_centred_contact(track));
}

}  // namespace wheelset::test_support
