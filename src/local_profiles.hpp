// The --local specification: the paper's own setting, local profile functions c_w(χ), c_r(γ)
// given directly instead of measured profiles placed on a track.
//
// "r=0.46,d=0.75,h=0.05,c2w=-1.5,c3w=4,c4w=30,c2r=-3.5,c3r=-20,c4r=400" (SI: m, 1/m, 1/m², 1/m³)
//   c_w(χ) = h χ + c2w χ²/2 + c3w χ³/6 + c4w χ⁴/24, c_r(γ) likewise (missing c-coefficients: 0);
//   χ and γ point outward (away from the track centre) on both sides; the wheel radius at χ is
//   r − c_w(χ), the rail surface is at height c_r(γ) above the contact (model notes, eq. 1).
//   A convex rail head has c2r < 0; a cone has c2w = 0; a hollow (conformal) tread c2r < c2w < 0.
// Instead of the polynomials:
//   wheel_radius=R (or rw=R)  the wheel is a circular arc of signed radius R [m] through the
//                             contact with slope h: c_w'' = (1 + h²)^{3/2} / R there, so R < 0 is
//                             curved like a rail crown (c2w < 0), R > 0 the other way;
//   rail_radius=R (or rr=R)   the rail head is such an arc (a crown of radius 0.3 m: rr=-0.3);
//   rail=knife                a knife-edge rail (a crown of radius 1 µm: the contact stays on
//                             the edge, Klingel's setting).
// The domains of the local functions:
//   wheel_extent=E            χ in [−E, E] (0.05 m; an arc: where it is a graph, at most that)
//   rail_extent=E             γ in [−E, E] (0.03 m; not for rail=knife, whose edge is ±0.4 µm)
// With the global check (the default) an orbit ends where its contact leaves a domain or where
// the local functions touch a second time (KinematicIntegrator's jumps_end_orbit); with
// --single-branch (the paper's model, one branch, no global check) each orbit's domains grow as
// it needs (grow_extent()).
#pragma once

#include <string>

#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/refine.hpp"

namespace wheelset::cli {

struct LocalSpecification {
  double r = 0.0, d = 0.0, h = 0.0;  // [m], [m], [-]
  double c2w = 0.0, c3w = 0.0, c4w = 0.0, c2r = 0.0, c3r = 0.0, c4r = 0.0;
  double wheel_radius = 0.0;  // ≠ 0: the wheel is a circular arc of this signed radius [m]
  double rail_radius = 0.0;   // ≠ 0: the rail is a circular arc of this signed radius [m]
  bool knife_edge = false;    // the rail is a knife edge
  double wheel_extent = kDefaultWheelExtent;  // [m] χ in [−wheel_extent, wheel_extent]
  double rail_extent = kDefaultRailExtent;    // [m] γ in [−rail_extent, rail_extent]
  std::string text;                           // as given

  // Local coordinate ranges of the local profiles [m] unless given: wide enough for lateral
  // amplitudes of about 20 mm (P1 of the paper to a yaw amplitude of 0.01 rad), narrow enough
  // that the far parts of the quartics do not touch.
  static constexpr double kDefaultWheelExtent = 0.05, kDefaultRailExtent = 0.03;

  std::string wheel_description() const;
  std::string rail_description() const;
};

// Parses the specification; throws std::invalid_argument with a message naming the key or value
// and what to write instead.
LocalSpecification parse_local_specification(const std::string& text);

// The contact geometry of the specification (both sides alike).
ContactGeometry local_geometry(const LocalSpecification& spec);

// Doubles the wheel's (or the rail's) extent, up to the semi-gauge d (beyond it the wheel
// would cross the track's centre line). False if that changes nothing: already at d, a knife
// edge, or an arc already as wide as it is a graph.
bool grow_extent(LocalSpecification& spec, bool wheel);

}  // namespace wheelset::cli
