// wheelset/track/track.hpp — placing wheel and rail profiles on the track.
//
// Owns TrackSetup (gauge, rail inclination, flange-back spacing, nominal radius) and Track (the
// profiles placed in the side frame). The centred contact that defines the paper's r, d, h and
// local functions is in track/centred_contact.hpp.
//
// Side frame (one side; the set-up is mirror-symmetric): q lateral, measured outward from the
// track centre line (q = ±e2 component), Z vertical, up, Z = 0 at the top of rail. The wheel's
// lowest line in the centred pose is Z = Z_axle − (r0 + F(q − q_tape)), with F the wheel profile
// (positive toward larger radius) and q_tape the taping line. Units: SI (metres, radians).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/error.hpp"
#include "wheelset/profile/curve.hpp"

namespace wheelset {

struct TrackSetup {
  double gauge = 1.435;                  // [m] between the gauge faces ...
  double gauge_measuring_depth = 0.014;  // [m] ... measured this far below the top of rail
  double rail_inclination = 1.0 / 40.0;  // tan of the rail cant (1/40 for 1:40); 0: none
  double flange_back = 1.360;            // [m] flange-back (back-to-back) spacing
  double back_to_taping_line = 0.070;    // [m] wheel back face to taping line
  double nominal_radius = 0.460;         // [m] rolling radius at the taping line, r0
  // If set, the rail profile's origin is placed at this lateral position q [m] instead of
  // placing the rail by gauge (needed for rails without a gauge face, e.g. analytic crowns).
  std::optional<double> rail_origin_lateral;
  // Parts of the placed rail steeper than this slope |dZ/dq| are dropped (the contact zone ends
  // well before: the S1002 flange flank is at 70°, slope 2.75).
  double max_rail_slope = 10.0;

  double taping_line() const { return 0.5 * flange_back + back_to_taping_line; }
};

// Wheel and rail profiles placed in the side frame.
class Track {
 public:
  // `wheel`: F(s) in wheel coordinates; `rail`: z(y) in rail coordinates (field side at +y, top
  // of the head at its highest point, un-inclined unless the set-up's inclination is 0).
  Track(ProfileCurve wheel, ProfileCurve rail, TrackSetup setup)
      : wheel_(std::move(wheel)), rail_input_(std::move(rail)), setup_(setup) {
    if (!(setup_.nominal_radius > 0.05 && setup_.nominal_radius < 2.0))
      throw InputError("nominal wheel radius " + std::to_string(setup_.nominal_radius * 1e3) +
                       " mm is implausible: give it in mm, e.g. --radius 460");
    place_rail();
  }

  const TrackSetup& setup() const { return setup_; }
  const ProfileCurve& wheel_profile() const { return wheel_; }
  // The placed rail head Z(q) in the side frame.
  const ProfileCurve& rail() const { return rail_placed_; }
  double taping_line() const { return setup_.taping_line(); }
  double rail_cant() const { return std::atan(setup_.rail_inclination); }
  // Lateral position q of the gauge point (NaN if the rail was placed by rail_origin_lateral).
  double gauge_point() const { return gauge_point_; }

  // Rolling radius of the wheel at lateral position q of the centred wheelset: r0 + F(q − q_tape).
  template <typename T>
  T wheel_radius(const T& q, int order = 0) const {
    const T f = wheel_.derivative(T(q - taping_line()), order);
    return order == 0 ? T(f + setup_.nominal_radius) : f;
  }

  // Rail coordinates (y along the head, z up) of a point (q, Z) of the side frame, and back.
  std::array<double, 2> to_rail_coordinates(double q, double z) const {
    const double qr = q - offset_q_, zr = z - offset_z_;
    const double c = std::cos(rail_cant()), s = std::sin(rail_cant());
    return {qr * c + zr * s, -qr * s + zr * c};
  }
  std::array<double, 2> to_track(double y, double z) const {
    const double c = std::cos(rail_cant()), s = std::sin(rail_cant());
    return {y * c - z * s + offset_q_, y * s + z * c + offset_z_};
  }

  // The lateral interval where wheel and placed rail both exist.
  std::array<double, 2> overlap() const {
    return {std::max(taping_line() + wheel_.lower(), rail_placed_.lower()),
            std::min(taping_line() + wheel_.upper(), rail_placed_.upper())};
  }

 private:
  void place_rail();

  ProfileCurve wheel_;
  ProfileCurve rail_input_;
  ProfileCurve rail_placed_;
  TrackSetup setup_;
  double offset_q_ = 0.0, offset_z_ = 0.0;  // side frame = rotated rail frame + offset
  double gauge_point_ = std::nan("");
};

namespace detail {
// Points (x, z) representing a curve: the spline's own knots (and the indices of its breaks),
// or samples every 0.05 mm.
inline void curve_points(const ProfileCurve& curve, std::vector<double>& x, std::vector<double>& z,
                         std::vector<std::size_t>& breaks) {
  x.clear();
  z.clear();
  breaks.clear();
  if (const auto* spline = std::get_if<QuinticSpline>(&curve.shape())) {
    for (double k : spline->knots()) {
      x.push_back(k + curve.lateral_shift());
      z.push_back(curve.value(x.back()));
    }
    breaks = spline->break_indices();
    return;
  }
  const double step = 5e-5;
  const int n = std::max(6, static_cast<int>(std::ceil((curve.upper() - curve.lower()) / step)));
  for (int i = 0; i <= n; ++i) {
    x.push_back(curve.lower() + (curve.upper() - curve.lower()) * i / n);
    z.push_back(curve.value(x.back()));
  }
}
}  // namespace detail

inline void Track::place_rail() {
  const double cant = rail_cant();
  const double c = std::cos(cant), s = std::sin(cant);
  // Rotate the rail by the cant (the field side, +y, rises) and keep the part that is a graph
  // over q with slope below the limit, around the top of the head.
  std::vector<double> y, z;
  std::vector<std::size_t> breaks;
  detail::curve_points(rail_input_, y, z, breaks);
  std::vector<double> q(y.size()), zr(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) {
    q[i] = y[i] * c - z[i] * s;
    zr[i] = y[i] * s + z[i] * c;
  }
  const std::size_t top =
      static_cast<std::size_t>(std::distance(zr.begin(), std::max_element(zr.begin(), zr.end())));
  auto acceptable = [&](std::size_t i) {  // segment i → i+1
    const double dq = q[i + 1] - q[i];
    return dq > 0 && std::abs(zr[i + 1] - zr[i]) <= setup_.max_rail_slope * dq;
  };
  std::size_t first = top, last = top;
  while (first > 0 && acceptable(first - 1)) --first;
  while (last + 1 < q.size() && acceptable(last)) ++last;
  if (last - first < 10)
    throw InputError(rail_input_.name(), 0,
                     "the rail head has too few points that form a graph over the lateral "
                     "coordinate after inclination: check the rail file and --inclination");
  std::vector<double> qh(q.begin() + first, q.begin() + last + 1);
  std::vector<double> zh(zr.begin() + first, zr.begin() + last + 1);
  const double top_z = zr[top];

  if (setup_.rail_origin_lateral) {
    offset_q_ = *setup_.rail_origin_lateral;
  } else {
    // Gauge point: going from the top toward the gauge side (−y), the first point
    // gauge_measuring_depth below the top of rail; found on the full (untrimmed) rotated curve.
    const double target = top_z - setup_.gauge_measuring_depth;
    std::optional<double> gauge_q;
    for (std::size_t i = top; i > 0; --i) {
      if (zr[i - 1] <= target && zr[i] > target) {
        // Refine on the curve itself: bisection in the rail's own parameter y.
        double lo = y[i - 1], hi = y[i];
        auto rotated_z = [&](double yy) { return yy * s + rail_input_.value(yy) * c; };
        for (int it = 0; it < 80; ++it) {
          const double mid = 0.5 * (lo + hi);
          (rotated_z(mid) > target ? hi : lo) = mid;
        }
        const double yg = 0.5 * (lo + hi);
        gauge_q = yg * c - rail_input_.value(yg) * s;
        break;
      }
    }
    if (!gauge_q)
      throw InputError(rail_input_.name(), 0,
                       "the rail profile does not reach " +
                           std::to_string(setup_.gauge_measuring_depth * 1e3) +
                           " mm below the top of rail on the gauge side (negative y), so the "
                           "gauge cannot be measured: use a complete rail head profile, or place "
                           "the rail by its origin instead of by gauge");
    offset_q_ = 0.5 * setup_.gauge - *gauge_q;
    gauge_point_ = 0.5 * setup_.gauge;
  }
  offset_z_ = -top_z;
  for (auto& v : qh) v += offset_q_;
  for (auto& v : zh) v += offset_z_;
  // An analytic rail is placed exactly: its sections, moved and rotated (AnalyticCurve::placed),
  // on the kept part of the samples.
  if (const auto* analytic = std::get_if<AnalyticCurve>(&rail_input_.shape())) {
    rail_placed_ = ProfileCurve(analytic->placed(rail_input_.lateral_shift(),
                                                 rail_input_.vertical_shift(), cant),
                                q[first], q[last], rail_input_.name())
                       .shifted(offset_q_, offset_z_);
    return;
  }
  const bool exact_shape = cant == 0.0 && first == 0 && last + 1 == q.size();
  // The rotated knots keep the spline's breaks (a jump of curvature stays one under rotation).
  std::vector<std::size_t> kept_breaks;
  for (const std::size_t b : breaks)
    if (b > first && b < last) kept_breaks.push_back(b - first);
  rail_placed_ = exact_shape ? rail_input_.shifted(offset_q_, offset_z_)
                             : ProfileCurve(QuinticSpline::with_break_indices(qh, zh, kept_breaks),
                                            qh.front(), qh.back(), rail_input_.name());
}

}  // namespace wheelset
