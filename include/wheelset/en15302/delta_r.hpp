// wheelset/en15302/delta_r.hpp — the rolling-radius difference Δr(y) of a laterally
// displaced wheelset with independent wheels (EN 15302).
//
// Owns the EN 15302 Δr function: each wheel, displaced laterally by y (no wheelset roll, no yaw),
// is lowered vertically onto its own rail, and its contact is the global minimum of the vertical
// wheel–rail gap on that side (a dense scan of every local minimum, then a safeguarded Newton
// polish of g' = 0, as in track.hpp). This is the standard's definition of its Δr tables (the
// EN 15302:2008 tables themselves take the contact at the best point of a 0.1 mm wheel grid, so
// they differ from the continuous contact by up to |F'(s)| · 0.05 mm per wheel; see
// tests/validation/test_en15302_delta_r.cpp). Owns
// SideContact, DeltaRPoint, ContactJump, DeltaRTable, independent_wheel_contact() (one side, one
// y) and independent_wheels_delta_r() (the table over y, with the contact jumps located). The
// table samples each wheel and rail once on a lattice that its steps in y fall on
// (detail::GapLattice): the same scan, a subtraction per scan point instead of two profile
// evaluations (tested against independent_wheel_contact() at every point).
//
// Conventions (as EN 15302 and README.md):
//  - y > 0 moves the wheelset toward the RIGHT rail; Δr = r_right − r_left.
//  - Each side is a Track of its own (wheel profile, rail profile, TrackSetup with its own nominal
//    radius), so different wheels (EN 15302 case E9) and different diameters (E5–E8) work. In
//    each Track's side frame q points outward from the track centre, so the wheel point s sits at
//    q = q_tape + s + y on the right side and at q = q_tape + s − y on the left side.
//  - Vertical gap, for a wheel shifted outward by u (u = +y right, u = −y left) with the axle at
//    Z = 0: g(q) = −R(q − u) − Z_rail(q), R the rolling radius r0 + F(s) of the centred wheel
//    (Track::wheel_radius). Its global minimum over the common lateral range is the contact.
//  - Contact angle: atan of the placed rail's slope dZ/dq at the contact (positive where the head
//    falls toward the track centre: tread with positive conicity, gauge corner, flange).
//  - Sides: wheelset/side.hpp (Side::kLeft, Side::kRight).
// Units: SI (metres, radians).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "wheelset/contact/jump.hpp"
#include "wheelset/detail/format.hpp"
#include "wheelset/en15302/conicity.hpp"
#include "wheelset/error.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/track/track.hpp"

namespace wheelset {

// The contact of one independently lowered wheel.
struct SideContact {
  double rolling_radius = 0.0;  // [m] r0 + F(s) at the contact
  double wheel_s = 0.0;         // [m] contact on the wheel, s from the taping line
  double lateral = 0.0;         // [m] q of the contact in the side frame (outward from the centre)
  double rail_y = 0.0, rail_z = 0.0;  // [m] contact on the rail head, rail coordinates
  double contact_angle = 0.0;         // [rad] atan(dZ_rail/dq) at the contact
  bool flange_contact = false;        // contact angle above DeltaROptions::flange_angle
  // The nearest competing local minimum of the gap (another valley, 0.05 mm or more away):
  // how far it is from touching [m] (+infinity if there is none) and where it is on the wheel.
  double competing_gap = std::numeric_limits<double>::infinity();
  double competing_wheel_s = std::numeric_limits<double>::quiet_NaN();
};

// One point of the Δr table.
struct DeltaRPoint {
  double y = 0.0;        // [m] lateral displacement, > 0 toward the right rail
  double r_left = 0.0;   // [m]
  double r_right = 0.0;  // [m]
  double delta_r = 0.0;  // [m] r_right − r_left
  SideContact left, right;
  const SideContact& side(Side s) const { return s == Side::kLeft ? left : right; }
};

// Jumps (ContactJump, contact_jump.hpp): at `lateral` the gap's two lowest minima are equally
// low (bisection in y to DeltaROptions::jump_tolerance, then the zero of the two branches' gap
// difference inside the final interval); from/to are taken at the ends of that interval.

struct DeltaRTable {
  std::vector<DeltaRPoint> points;  // y = −y_max … y_max, increasing
  std::vector<ContactJump> jumps;   // increasing y
};

struct DeltaROptions {
  double scan_step = 2e-5;                    // [m] dense scan of the gap for every local minimum
  double jump_tolerance = 1e-5;               // [m] bisection of a jump in y
  double flange_angle = kFlangeContactAngle;  // [rad] contact angles above this: flange
  double end_margin = 1e-4;       // [m] a contact this close to the end of the common range
                                  // means the profiles do not reach the contact zone
  double distinct_minima = 5e-5;  // [m] minima closer than this are the same valley
  // Locate the jumps by bisection (DeltaRTable::jumps). The conicities (conicity.hpp) need only
  // the points: false skips the bisections (about 20 scans per jump).
  bool locate_jumps = true;
};

// The contact of the wheel of `track` on side `side` at displacement y.
// Throws InputError when the profiles leave no contact at this y.
SideContact independent_wheel_contact(const Track& track, Side side, double y,
                                      const DeltaROptions& options = {});

// Δr(y) on y = k · step for |k · step| ≤ y_max (symmetric about 0, which is included), plus ±y_max
// themselves when y_max is not a multiple of step. Jumps between consecutive points (the contact
// moving by more than 3 · step + 0.5 mm on a wheel) are located by bisection.
DeltaRTable independent_wheels_delta_r(const Track& left, const Track& right, double y_max,
                                       double step, const DeltaROptions& options = {});

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace detail {
// g(q) = −R(q − u) − Z_rail(q), the vertical gap of a wheel shifted outward by u.
struct ShiftedGap {
  const Track& track;
  double shift;
  double operator()(double q, int order = 0) const {
    return -track.wheel_radius(q - shift, order) - track.rail().derivative(q, order);
  }
};

// The minimum of g in [a, b] around the scan point q0: safeguarded Newton on g' = 0 when g'
// changes sign across [a, b], golden section otherwise (a kink, a flat part).
inline double polish_shifted_minimum(const ShiftedGap& gap, double q0, double a, double b) {
  const double ga = gap(a, 1), gb = gap(b, 1);
  if (ga < 0.0 && gb > 0.0) {
    double q = q0;
    for (int it = 0; it < 100 && b - a > 1e-15; ++it) {
      const double g1 = gap(q, 1), g2 = gap(q, 2);
      if (g1 == 0.0) return q;
      (g1 < 0.0 ? a : b) = q;
      double next = g2 > 0.0 ? q - g1 / g2 : 0.5 * (a + b);
      if (!(next > a && next < b)) next = 0.5 * (a + b);
      if (std::abs(next - q) < 1e-15) return next;
      q = next;
    }
    return q;
  }
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double g1 = gap(x1), g2 = gap(x2);
  for (int it = 0; it < 80 && b - a > 1e-14; ++it) {
    if (g1 < g2) {
      b = x2;
      x2 = x1;
      g2 = g1;
      x1 = b - phi * (b - a);
      g1 = gap(x1);
    } else {
      a = x1;
      x1 = x2;
      g1 = g2;
      x2 = a + phi * (b - a);
      g2 = gap(x2);
    }
  }
  const double q = 0.5 * (a + b);
  return gap(q) <= gap(q0) ? q : q0;
}
}  // namespace detail

namespace detail {
// The lateral range [lo, hi] (side frame) where the wheel of `track`, shifted outward by `shift`,
// and its rail overlap. Throws InputError (naming `where`) if they do not.
struct ScanRange {
  double lo = 0.0, hi = 0.0;
};
inline ScanRange scan_range(const Track& track, double shift, const std::string& where) {
  const double q_tape = track.taping_line();
  const ProfileCurve& wheel = track.wheel_profile();
  const double lo = std::max(q_tape + wheel.lower() + shift, track.rail().lower());
  const double hi = std::min(q_tape + wheel.upper() + shift, track.rail().upper());
  if (!(hi - lo > 1e-3))
    throw InputError(wheel.name(), 0,
                     where + " and its rail do not overlap laterally (wheel from " +
                         detail::format_mm(q_tape + wheel.lower() + shift) + " to " +
                         detail::format_mm(q_tape + wheel.upper() + shift) +
                         " mm, rail head from " + detail::format_mm(track.rail().lower()) + " to " +
                         detail::format_mm(track.rail().upper()) +
                         " mm from the track centre): reduce the displacement range, or check "
                         "gauge, rail placement and flange-back spacing");
  return {lo, hi};
}

inline std::string wheel_at(Side side, double y) {
  return std::string("the ") + to_string(side) + " wheel at y = " + detail::format_mm(y) + " mm";
}

// The contact from a dense scan of the gap over `range`: gs[i] the gap at qs[i], q increasing,
// qs[0] and qs[count − 1] at (or within a scan step of) the range's ends. Every local minimum
// wider than the scan step is polished; the lowest is the contact.
inline SideContact contact_from_scan(const Track& track, double shift, const ScanRange& range,
                                     const double* qs, const double* gs, std::size_t count,
                                     const DeltaROptions& options, const std::string& where) {
  const ShiftedGap gap{track, shift};
  struct Minimum {
    double q, g;
  };
  std::vector<Minimum> minima;
  for (std::size_t i = 0; i < count; ++i) {
    const bool left_ok = i == 0 || gs[i] <= gs[i - 1];
    const bool right_ok = i + 1 == count || gs[i] < gs[i + 1];
    if (!(left_ok && right_ok)) continue;
    if (i == 0 || i + 1 == count) {  // at an end of the range: not polished
      minima.push_back({qs[i], gs[i]});
      continue;
    }
    const double q = polish_shifted_minimum(gap, qs[i], qs[i - 1], qs[i + 1]);
    minima.push_back({q, gap(q)});
  }
  std::sort(minima.begin(), minima.end(),
            [](const Minimum& a, const Minimum& b) { return a.g < b.g; });
  std::vector<Minimum> distinct;
  for (const auto& m : minima) {
    bool seen = false;
    for (const auto& d : distinct) seen = seen || std::abs(d.q - m.q) < options.distinct_minima;
    if (!seen) distinct.push_back(m);
  }
  const Minimum best = distinct.front();
  auto at_end = [&](double q) {
    return q - range.lo < options.end_margin || range.hi - q < options.end_margin;
  };
  const ProfileCurve& wheel = track.wheel_profile();
  const double q_tape = track.taping_line();
  if (at_end(best.q))
    throw InputError(wheel.name(), 0,
                     "no contact for " + where + ": the smallest wheel-rail gap lies at the end " +
                         "of the profiles' common range (q = " + detail::format_mm(best.q) +
                         " mm from the track centre), so the profiles do not reach the contact "
                         "zone; reduce the displacement range, extend the wheel or rail profile, "
                         "or check the rail placement and flange-back spacing");

  SideContact out;
  out.lateral = best.q;
  out.wheel_s = best.q - shift - q_tape;
  out.rolling_radius = track.wheel_radius(best.q - shift);
  const double z = track.rail().value(best.q);
  const auto rail_point = track.to_rail_coordinates(best.q, z);
  out.rail_y = rail_point[0];
  out.rail_z = rail_point[1];
  out.contact_angle = std::atan(track.rail().derivative(best.q, 1));
  out.flange_contact = out.contact_angle > options.flange_angle;
  for (std::size_t i = 1; i < distinct.size(); ++i) {
    if (at_end(distinct[i].q)) continue;  // the end of the range is no contact candidate
    out.competing_gap = distinct[i].g - best.g;
    out.competing_wheel_s = distinct[i].q - shift - q_tape;
    break;
  }
  return out;
}

// The wheel and the rail of a track sampled once on one lattice of step h, for the table of
// independent_wheels_delta_r(): with y a multiple of h the shifted wheel's scan points fall on
// the wheel's lattice, so a scan at y costs a subtraction per point instead of two profile
// evaluations. Rail point i is q = q0 + i h; wheel point j is s = s0 + j h with
// s0 = q0 − q_tape + m h, so that at the shift n h rail point i meets wheel point i − m − n.
struct GapLattice {
  double h = 0.0, q0 = 0.0;
  long m = 0;
  std::vector<double> rail_z, wheel_f;  // Z_rail(q0 + i h), F(s0 + j h)

  GapLattice(const Track& track, double step) : h(step), q0(track.rail().lower()) {
    const ProfileCurve& wheel = track.wheel_profile();
    const double base = q0 - track.taping_line();
    m = static_cast<long>(std::ceil((wheel.lower() - base) / h - 1e-9));
    while (base + static_cast<double>(m) * h < wheel.lower()) ++m;
    const double s0 = base + static_cast<double>(m) * h;
    const auto samples = [&](const ProfileCurve& curve, double origin, std::vector<double>& out) {
      const auto n = static_cast<std::size_t>(std::floor((curve.upper() - origin) / h)) + 1;
      std::vector<double> x(n), local(n);
      for (std::size_t i = 0; i < n; ++i) x[i] = origin + static_cast<double>(i) * h;
      while (!x.empty() && x.back() > curve.upper()) x.pop_back();
      out.resize(x.size());
      curve.values_increasing(x.data(), x.size(), local.data(), out.data());
    };
    samples(track.rail(), q0, rail_z);
    samples(wheel, s0, wheel_f);
  }
};

// independent_wheel_contact() at the shift n h of a lattice (the scan on the lattice's points).
inline SideContact lattice_contact(const Track& track, const GapLattice& lattice, Side side,
                                   double y, long n, const DeltaROptions& options,
                                   std::vector<double>& qs, std::vector<double>& gs) {
  const double shift = side == Side::kRight ? y : -y;
  const std::string where = wheel_at(side, y);
  const ScanRange range = scan_range(track, shift, where);
  const long rails = static_cast<long>(lattice.rail_z.size()),
             wheels = static_cast<long>(lattice.wheel_f.size());
  const long offset = lattice.m + n;  // rail point i meets wheel point i − offset
  const long first = std::max(0L, offset), last = std::min(rails - 1, wheels - 1 + offset);
  const std::size_t count = static_cast<std::size_t>(std::max(0L, last - first + 1));
  if (count < 21) return independent_wheel_contact(track, side, y, options);  // a coarse scan
  qs.resize(count);
  gs.resize(count);
  const double r0 = track.setup().nominal_radius;
  for (std::size_t k = 0; k < count; ++k) {
    const long i = first + static_cast<long>(k);
    qs[k] = lattice.q0 + static_cast<double>(i) * lattice.h;
    gs[k] = -(lattice.wheel_f[static_cast<std::size_t>(i - offset)] + r0) -
            lattice.rail_z[static_cast<std::size_t>(i)];
  }
  return contact_from_scan(track, shift, range, qs.data(), gs.data(), count, options, where);
}
}  // namespace detail

inline SideContact independent_wheel_contact(const Track& track, Side side, double y,
                                             const DeltaROptions& options) {
  const double shift = side == Side::kRight ? y : -y;
  const double q_tape = track.taping_line();
  const ProfileCurve& wheel = track.wheel_profile();
  const std::string where = detail::wheel_at(side, y);
  const detail::ScanRange range = detail::scan_range(track, shift, where);
  const double lo = range.lo, hi = range.hi;

  // Dense scan: every local minimum wider than the scan step, polished.
  // The scan evaluates both curves along increasing q (ProfileCurve::values_increasing, the
  // same numbers as gap(q), without a segment lookup per point).
  const int n = std::max(20, static_cast<int>(std::ceil((hi - lo) / options.scan_step)));
  const std::size_t count = static_cast<std::size_t>(n) + 1;
  std::vector<double> qs(count), gs(count), wheel_at(count), wheel_radius(count), rail_z(count),
      scratch(count);
  for (std::size_t i = 0; i < count; ++i) {
    qs[i] = i + 1 == count ? hi : lo + (hi - lo) * static_cast<double>(i) / n;
    wheel_at[i] = qs[i] - shift - q_tape;  // Track::wheel_radius's argument
  }
  wheel.values_increasing(wheel_at.data(), count, scratch.data(), wheel_radius.data());
  track.rail().values_increasing(qs.data(), count, scratch.data(), rail_z.data());
  const double r0 = track.setup().nominal_radius;
  for (std::size_t i = 0; i < count; ++i) gs[i] = -(wheel_radius[i] + r0) - rail_z[i];
  return detail::contact_from_scan(track, shift, range, qs.data(), gs.data(), count, options,
                                   where);
}

inline DeltaRTable independent_wheels_delta_r(const Track& left, const Track& right, double y_max,
                                              double step, const DeltaROptions& options) {
  if (!(step > 0.0) || !(y_max >= 0.0) || !std::isfinite(y_max))
    throw InputError("independent_wheels_delta_r: the step (" + detail::format_mm(step) +
                     " mm) must be positive and y_max (" + detail::format_mm(y_max) +
                     " mm) non-negative, in metres");
  if (y_max / step > 1e6)
    throw InputError("independent_wheels_delta_r: " + detail::format_mm(y_max) +
                     " mm in steps of " + detail::format_mm(step) +
                     " mm is more than a million points: give both in metres");
  const std::array<const Track*, 2> tracks{&left, &right};
  const long half = static_cast<long>(std::floor(y_max / step * (1.0 + 1e-12)));
  std::vector<double> ys;
  if (static_cast<double>(half) * step < y_max * (1.0 - 1e-12)) ys.push_back(-y_max);
  for (long k = -half; k <= half; ++k) ys.push_back(static_cast<double>(k) * step);
  if (static_cast<double>(half) * step < y_max * (1.0 - 1e-12)) ys.push_back(y_max);

  DeltaRTable table;
  table.points.reserve(ys.size());
  // One track for both sides (a symmetric pair): the left wheel at y is the right one at −y
  // (the same shift, so the same numbers), and ys is symmetric: half the contacts.
  const bool one_track = &left == &right;
  // The points y = k · step scan on a lattice of step h = step / per_step ≤ scan_step
  // (detail::GapLattice), the same scan resolution without evaluating the profiles at each y.
  // ±y_max off the multiples of step, and steps much finer than the scan, scan directly.
  const long per_step = static_cast<long>(std::ceil(step / options.scan_step - 1e-9));
  const bool on_lattice = step >= 0.25 * options.scan_step;
  const double h = step / static_cast<double>(per_step);
  std::vector<detail::GapLattice> lattices;
  if (on_lattice) {
    lattices.emplace_back(left, h);
    if (!one_track) lattices.emplace_back(right, h);
  }
  std::vector<double> qs, gs;  // the lattice scans' buffers
  const auto contact = [&](Side side, double y) {
    const Track& track = *tracks[index(side)];
    const double k = std::round(y / step);
    if (!on_lattice || static_cast<double>(k) * step != y)
      return independent_wheel_contact(track, side, y, options);
    const long n = (side == Side::kRight ? 1 : -1) * static_cast<long>(k) * per_step;
    return detail::lattice_contact(track, lattices[one_track ? 0 : index(side)], side, y, n,
                                   options, qs, gs);
  };
  std::vector<SideContact> right_contacts;
  if (one_track)
    for (const double y : ys) right_contacts.push_back(contact(Side::kRight, y));
  for (std::size_t i = 0; i < ys.size(); ++i) {
    const double y = ys[i];
    DeltaRPoint p;
    p.y = y;
    p.left = one_track ? right_contacts[ys.size() - 1 - i] : contact(Side::kLeft, y);
    p.right = one_track ? right_contacts[i] : contact(Side::kRight, y);
    p.r_left = p.left.rolling_radius;
    p.r_right = p.right.rolling_radius;
    p.delta_r = p.r_right - p.r_left;
    table.points.push_back(p);
  }

  // Jumps: the contact on a wheel moves by more than a continuous slide would between
  // neighbouring points. Bisection in y keeps the interval where the contact changes branch (the
  // end whose contact lies nearer the start's is on the start's branch); within the final
  // interval the two branches' gap difference is linear in y, and the jump is where it vanishes.
  if (!options.locate_jumps) return table;
  const double threshold = 3.0 * step + 5e-4;
  for (std::size_t i = 0; i + 1 < table.points.size(); ++i) {
    for (const Side side : kBothSides) {
      const SideContact& first = table.points[i].side(side);
      const SideContact& second = table.points[i + 1].side(side);
      if (!(std::abs(second.wheel_s - first.wheel_s) > threshold)) continue;
      double ya = table.points[i].y, yb = table.points[i + 1].y;
      SideContact ca = first, cb = second;
      // Below the tolerance, go on while the contact still moves by more than 1 µm: a jump keeps
      // that move however small the interval, a continuous slide (even 1000 times faster than
      // the wheel) loses it before the interval reaches 1e-9 m.
      while (yb - ya > options.jump_tolerance ||
             (yb - ya > 1e-9 && std::abs(cb.wheel_s - ca.wheel_s) > 1e-6)) {
        const double ym = 0.5 * (ya + yb);
        const SideContact cm = independent_wheel_contact(*tracks[index(side)], side, ym, options);
        if (std::abs(cm.wheel_s - ca.wheel_s) <= std::abs(cm.wheel_s - cb.wheel_s)) {
          ya = ym;
          ca = cm;
        } else {
          yb = ym;
          cb = cm;
        }
      }
      if (!(std::abs(cb.wheel_s - ca.wheel_s) > 1e-6)) continue;  // a continuous slide
      double y_jump = 0.5 * (ya + yb);
      // Each end's competing minimum is the other branch when it lies nearer that branch.
      const auto other_branch = [](const SideContact& c, double own_s, double other_s) {
        return std::isfinite(c.competing_gap) &&
               std::abs(c.competing_wheel_s - other_s) < std::abs(c.competing_wheel_s - own_s);
      };
      if (other_branch(ca, ca.wheel_s, cb.wheel_s) && other_branch(cb, cb.wheel_s, ca.wheel_s) &&
          ca.competing_gap + cb.competing_gap > 0.0)
        y_jump = ya + (yb - ya) * ca.competing_gap / (ca.competing_gap + cb.competing_gap);
      table.jumps.push_back({y_jump, side, ca.wheel_s, cb.wheel_s, ca.rail_y, cb.rail_y});
    }
  }
  std::sort(table.jumps.begin(), table.jumps.end(),
            [](const ContactJump& a, const ContactJump& b) { return a.lateral < b.lateral; });
  return table;
}

// The Δr table as a function (piecewise linear, exact ∫Δr) for the conicity methods of
// en15302/conicity.hpp.
inline DeltaRFunction delta_r_function(const DeltaRTable& table) {
  std::vector<double> y, dr;
  for (const auto& p : table.points) {
    y.push_back(p.y);
    dr.push_back(p.delta_r);
  }
  return DeltaRFunction(std::move(y), std::move(dr), "computed delta-r table");
}

}  // namespace wheelset
