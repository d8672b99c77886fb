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

// A wheel that curls down below a rail cut short: c_w = h χ + 2.5 χ² − 12500 χ⁴ (c2 = 5,
// c4 = −3e5) on a crown c_r = h γ (c2 = 0) on |γ| ≤ rail_extent. At the centred pose the gap
// G(χ) = c_w(χ) − c_r(χ) = 2.5 χ² − 12500 χ⁴ rises to 125 µm at |χ| = 10 mm, falls through zero
// at |χ| = √2 · 10 mm and keeps falling to the rail's end: with rail_extent = 20 mm the wheel
// overlaps the rail by up to 1 mm where the gap has no local minimum on the profiles.
inline ContactGeometry wheel_over_short_rail(double rail_extent = 0.02, double h = 0.05) {
  return ContactGeometry::local(
      0.46, 0.75, ProfileCurve(TaylorPolynomial{{0, h, 5.0, 0, -3e5}}, -0.05, 0.05, "curled wheel"),
      ProfileCurve(Line{0.0, h}, -rail_extent, rail_extent, "short rail"));
}

// The bundled S1002 wheel on the bundled UIC60 rail, TrackSetup's defaults.
inline ContactGeometry s1002_uic60() {
  const std::string dir = WHEELSET_PROFILE_DIR;
  const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")), TrackSetup{});
  return symmetric_geometry(find_centred_contact(track));
}

}  // namespace wheelset::test_support
