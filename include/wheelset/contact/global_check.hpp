// wheelset/contact/global_check.hpp — does the wheel touch or penetrate its rail anywhere else?
//
// The true contact of each side is the global minimum of the vertical wheel–rail gap
// G(χ, δ) = z_wheel − (−r + c_r(σ y_wheel − d)) (SideGap). competing_contacts() scans the wheel
// (1 mm, refined near contact) for the lowest other local minimum: two-point contact, the contact
// point jumps (model notes, "Contact"). jump_guess() starts Newton on the competing branch.
// Units: SI. No allocation.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>

#include "wheelset/contact/detail/golden_section.hpp"
#include "wheelset/contact/detail/pose_frame.hpp"
#include "wheelset/contact/geometry.hpp"
#include "wheelset/contact/solver.hpp"

namespace wheelset {

// Vertical gap between wheel surface points of one side and the rail below them, for a fixed
// pose (its sines and cosines computed once): G(χ, δ) = z_wheel − (−r + c_r(σ y_wheel − d)).
// G = 0 at the contact point; G < 0 elsewhere means the wheel penetrates the rail there (the true
// contact has jumped).
class SideGap {
 public:
  SideGap(const ContactGeometry& g, const ContactState& s, Side side)
      : g_(g),
        s_(s),
        side_(side),
        sigma_(lateral_sign(side)),
        pose_(s.yaw, s.roll, s.lateral(), s.vertical()) {}

  double operator()(double chi, double delta) const {
    return gap(radius(chi), chi, Angle(delta), false);
  }

  // The smallest gap of the wheel circle χ over δ, and where: δ = 0 by symmetry when ψ = 0, else
  // the vertex of a parabola through three δ samples about `delta_guess`. The samples may lie
  // beyond the rail's ends, where the rail is continued by its end tangent; the vertex must lie
  // above the rail. (Under yaw a circle's lowest point lies up to a millimetre beside the point
  // at the contact's δ: on the S1002 flange face at 1:20, 12.15 mm, against the gauge-side end of
  // the placed 60E1, the circle minimum is on the rail while the point at the contact's δ is not.)
  // A scan passes the same `delta_guess` for every circle: the samples' sines and cosines are
  // kept from the last call (a SideGap is a temporary of one pose and one thread).
  std::pair<double, double> circle(double chi, double delta_guess) const {
    const double a = radius(chi);  // one wheel evaluation for the circle's samples
    if (s_.yaw == 0.0) return {gap(a, chi, Angle(0.0), false), 0.0};
    const double step = 0.02;
    if (!(delta_guess == samples_guess_)) {
      samples_guess_ = delta_guess;
      samples_ = {Angle(delta_guess - step), Angle(delta_guess), Angle(delta_guess + step)};
    }
    const double gm = gap(a, chi, samples_[0], true), g0 = gap(a, chi, samples_[1], true),
                 gp = gap(a, chi, samples_[2], true);
    const double curvature = gp - 2 * g0 + gm;
    if (!(curvature > 0) || !std::isfinite(curvature))
      return {gap(a, chi, samples_[1], false), delta_guess};
    const double delta = delta_guess + step * 0.5 * (gm - gp) / curvature;
    return {gap(a, chi, Angle(delta), false), delta};
  }

 private:
  // δ with its sine and cosine (the bottom of the circle, δ = 0, exactly: sin 0, cos 1).
  struct Angle {
    Angle() = default;
    explicit Angle(double delta)
        : bottom(delta == 0.0),
          sin(bottom ? 0.0 : std::sin(delta)),
          cos(bottom ? 1.0 : std::cos(delta)) {}
    bool bottom = true;
    double sin = 0.0, cos = 1.0;
  };

  // a = −r + c_w(χ): minus the radius of the wheel circle χ.
  double radius(double chi) const { return -g_.r + g_.wheel[index(side_)].value(chi); }

  // G(χ, δ) on that circle; where no rail lies below the point, +∞, or with `extended` the gap
  // to the rail's end tangent continued.
  double gap(double a, double chi, const Angle& delta, bool extended) const {
    const std::size_t k = index(side_);
    const double px = delta.bottom ? 0.0 : a * delta.sin, pz = delta.bottom ? a : a * delta.cos;
    const auto w = pose_.map(px, sigma_ * (g_.d + chi), pz);
    const double wy = w[1], wz = w[2];
    const LocalProfile& rail = g_.rail[k];
    const double gamma = sigma_ * wy - g_.d;
    if (gamma >= rail.lower() && gamma <= rail.upper()) return wz - (-g_.r + rail.value(gamma));
    if (!extended) return std::numeric_limits<double>::infinity();  // no rail below this point
    const double end = gamma < rail.lower() ? rail.lower() : rail.upper();
    return wz - (-g_.r + rail.value(end) + rail.derivative(end, 1) * (gamma - end));
  }

  const ContactGeometry& g_;
  const ContactState& s_;
  Side side_;
  double sigma_;
  detail::PoseFrame<double> pose_;
  mutable double samples_guess_ = std::numeric_limits<double>::quiet_NaN();  // circle()'s
  mutable std::array<Angle, 3> samples_{};
};

inline double wheel_rail_gap(const ContactGeometry& g, const ContactState& s, Side side, double chi,
                             double delta) {
  return SideGap(g, s, side)(chi, delta);
}

// A competing contact candidate on one side: the lowest other local minimum of the gap.
struct CompetingContact {
  bool found = false;
  double chi = 0.0, delta = 0.0;                         // where on the wheel (local coordinates)
  double gap = std::numeric_limits<double>::infinity();  // [m]; < 0: penetration
};

struct GlobalCheckOptions {
  double scan_step = 1e-3;    // [m] wheel scan; valleys narrower than this may be missed
  double exclusion = 1.5e-3;  // [m] minima this close to the contact are the contact itself
  // Candidates whose scan gap is below this are refined (golden section); the others keep the
  // scan value, an upper bound. A refined minimum lies at most ~g''·step²/8 (≈ 10 µm for the
  // sharpest flange arcs at a 1 mm step) below the scan, so nothing near contact is missed.
  double refine_below = 2e-4;  // [m]
  bool operator==(const GlobalCheckOptions&) const = default;

  // The same check at a fine step with every minimum polished: for locating the target of a
  // jump, where it can be a shallow dent beside the contact's own valley.
  GlobalCheckOptions fine() const {
    GlobalCheckOptions f = *this;
    f.refine_below = std::numeric_limits<double>::infinity();
    f.scan_step = 5e-5;
    f.exclusion = 5e-4;
    return f;
  }

  // The check for profiles smoothed at filter wavelength L (measured profiles,
  // profile/smoothing_criterion.hpp): the bumps the noise leaves make gap valleys about L/2 wide
  // and as close to the contact, which a 1 mm scan with a 1.5 mm exclusion does not see (S1002/
  // UIC60 with σ = 5 µm, L ≈ 2.5 mm: 2-6 jumps per orbit found only after the step). The scan
  // step is L/12, between 0.1 mm and the default 1 mm, and the exclusion one step: a noise dent
  // 1.5 steps beside the contact, nearly as deep (gaps within 10 nm over 0.3 mm: a nearly
  // conformal contact), otherwise leaves the exclusion already penetrating, which no event can
  // locate (the MiniProf pair's replicas: 12 such jumps in 112 orbits at 1.5 steps, none at
  // 1). L ≤ 0: the default.
  static GlobalCheckOptions for_smoothing(double filter_wavelength) {
    GlobalCheckOptions g;
    if (!(filter_wavelength > 0)) return g;
    g.scan_step = std::clamp(filter_wavelength / 12, 1e-4, g.scan_step);
    g.exclusion = g.scan_step;
    return g;
  }
};

// The interval of wheel coordinates χ of `side` that lies above its rail in the pose of `s`:
// χ ≈ γ − σ y (small roll), widened by a margin that covers the roll and the yaw. Empty
// (lo ≥ hi) if the wheel is off the rail.
inline std::array<double, 2> wheel_above_rail(const ContactGeometry& g, const ContactState& s,
                                              Side side) {
  const std::size_t k = index(side);
  const double sigma = lateral_sign(side), margin = 2e-3;
  return {std::max(g.wheel[k].lower(), g.rail[k].lower() - sigma * s.lateral() - margin),
          std::min(g.wheel[k].upper(), g.rail[k].upper() - sigma * s.lateral() + margin)};
}

// Scans the wheel profile of each side, where it lies above its rail, for competing contacts
// (two-point contact and jumps).
inline std::array<CompetingContact, 2> competing_contacts(const ContactGeometry& g,
                                                          const ContactState& s,
                                                          const GlobalCheckOptions& o = {}) {
  std::array<CompetingContact, 2> out{};
  for (const Side side : kBothSides) {
    const std::size_t k = index(side);
    const SideGap gap(g, s, side);
    const auto [lo, hi] = wheel_above_rail(g, s, side);
    if (!(hi > lo)) continue;
    const int n = std::max(8, static_cast<int>((hi - lo) / o.scan_step));
    const double h = (hi - lo) / n, dguess = s.delta(side);
    double g_prev2 = std::numeric_limits<double>::infinity(), g_prev = g_prev2;
    for (int i = 0; i <= n + 1; ++i) {
      const double gi =
          i <= n ? gap.circle(lo + h * i, dguess).first : std::numeric_limits<double>::infinity();
      const double chi_prev = lo + h * (i - 1);
      // A local minimum of the scan at i − 1, away from the contact.
      if (i >= 1 && g_prev <= g_prev2 && g_prev < gi &&
          std::abs(chi_prev - s.chi(side)) > o.exclusion && g_prev < out[k].gap) {
        double chi_min = chi_prev, g_min = g_prev, delta = dguess;
        if (g_prev < o.refine_below) {  // golden section on [χ − h, χ + h]
          chi_min = detail::golden_section_midpoint(
              [&](double x) { return gap.circle(x, dguess).first; }, std::max(lo, chi_prev - h),
              std::min(hi, chi_prev + h), 24);  // 2h · 0.618^24 ≈ 5e-9 m
          std::tie(g_min, delta) = gap.circle(chi_min, dguess);
        }
        if (g_min < out[k].gap) out[k] = {true, chi_min, delta, g_min};
      }
      g_prev2 = g_prev;
      g_prev = gi;
    }
  }
  return out;
}

// The side whose candidate in `cc` is the lowest of those `qualifies` accepts (the left one when
// both are equally low), or none.
template <typename Predicate>
std::optional<Side> lowest_side(const std::array<CompetingContact, 2>& cc, Predicate qualifies) {
  std::optional<Side> lowest;
  for (const Side side : kBothSides) {
    const CompetingContact& c = cc[index(side)];
    if (qualifies(c) && (!lowest || c.gap < cc[index(*lowest)].gap)) lowest = side;
  }
  return lowest;
}

// A start for Newton on the competing branch of `side`: the contact coordinates moved to the
// candidate point, the rail coordinates below it.
inline ContactState jump_guess(const ContactGeometry& g, const ContactState& s, Side side,
                               const CompetingContact& c) {
  ContactState t = s;
  const double sigma = lateral_sign(side);
  const detail::PoseFrame<double> pose(s.yaw, s.roll, s.lateral(), s.vertical());
  const double a = -g.r + g.wheel[index(side)].value(c.chi);
  const auto w = pose.map(a * std::sin(c.delta), sigma * (g.d + c.chi), a * std::cos(c.delta));
  t.X[slot(kChi, side)] = c.chi;
  t.X[slot(kDelta, side)] = c.delta;
  t.X[slot(kXi, side)] = w[0];
  t.X[slot(kGamma, side)] = sigma * w[1] - g.d;
  return t;
}

}  // namespace wheelset
