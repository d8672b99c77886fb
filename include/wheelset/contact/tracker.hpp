// wheelset/contact/tracker.hpp — cheap tracking of the competing contacts along a trajectory
// (the jump events of the CVODE integration, integrator.hpp).
//
// The true contact of each side is the global minimum of the vertical wheel–rail gap
// G(χ, δ) = z_wheel − (−r + c_r(σ y_wheel − d)) (SideGap in contact.hpp). The contact jumps when
// another local minimum of G reaches zero. A whole-wheel check after every integration step
// (competing_contacts()) is exact to its 1 mm scan but costs far more than the step itself. This
// tracker gives the same answer for the minima that matter, at a fraction of the cost:
//
//  1. A fixed grid on each wheel (GlobalCheckOptions::scan_step, 1 mm) with the wheel profile
//     evaluated once; the rail under a grid point comes from a cubic Hermite table of c_r (20 µm,
//     error ~1e-14 m). A grid point then costs a few multiplications (no spline search, no
//     trigonometry): G and its δ-derivatives at the contact's δ, and the vertex of the parabola
//     in δ, i.e. the lowest point of that wheel circle. (Under yaw the lowest point of a flange
//     circle lies ~0.03 rad from the contact's δ; evaluating at the contact's δ alone would
//     overestimate a flange gap by (r/2)Δδ² ≈ 0.2 mm at 10 mrad of yaw and miss the jump onto
//     the S1002 flange face.)
//  2. A rigorous bound on how far the circle-minimum gap at a grid point can fall when the pose
//     changes. With w = R1(ϑ) R3(ψ) p̃(χ, δ) + (0, y, z) and the mean-value theorem on c_r,
//       |ΔG| ≤ |Δw_z| + S |Δw_y|,   |Δw_{y,z}| ≤ |Δ(y, z)| + E,
//       E = (|a| δm + ψm |p_y|) |Δψ| + |p| |Δϑ|,
//     for every δ with |δ| ≤ δm = 10 ψm + 0.01 (the lowest points of the circles: a contact lead
//     of up to 10 ψ for rail slopes up to 10), so also for the minimum over δ. S is the largest
//     rail slope |c_r'| within ±W of the rail point below the grid point, a = −r + c_w(χ),
//     p_y = σ(d + χ), |p| = √(a² + p_y²) (side maxima) and ψm bounds |ψ| over the change. The
//     lateral term carries the rail slope (≈ 10 on the gauge face, ≈ 0.05 on the crown); the yaw
//     moves the wheel points mostly along the track, which does not change G.
//  3. Each grid point keeps its value from its last evaluation and the bound summed over the
//     steps since. It is evaluated again only when that lower bound could be below the tracking
//     threshold, or its rail point could have moved more than W. A point whose rail point lies
//     beyond the rail's ends has no gap to bound (it can meet the rail's flank at its edge with
//     any gap): it is evaluated again as soon as its rail point can have travelled that far
//     (the S1002 flange face over the 60E1 flank's end at 1:40, where the jump back from the
//     flange was missed). The whole grid is evaluated at the start and after every switch.
//     The sums since an evaluation are differences of two running totals, and the points come in
//     blocks of 16 with a summary (lowest bounded gap, largest S, largest lateral sum, least
//     travel left to a rail end): a block whose summary shows every point safe is not visited.
//     On a measured profile's fine grid (900 points a side) a step then visits the few blocks
//     around the contact and the followed minima, not the whole wheel.
//  3b. The contact's own bowl: the grid points around the contact have gaps below the threshold
//     (½ G*'' Δχ², within 20 µm for several millimetres on a shallow pair), so the bound of 3
//     evaluates them at every step although they cannot hold a minimum while the gap descends
//     monotonically through them toward the contact. A point is skipped instead while a
//     certificate says that, evaluated now, it would be no candidate of select(): its gap is
//     above one neighbour's (the difference D = G*_{k+1} − G*_k of a pair keeps its sign) and
//     its G_χ keeps the sign that points to that neighbour. Each certificate is taken where the
//     points are evaluated (the pair: both at the same step) and holds while its margin exceeds
//     the bound of its change, kept with running totals like the keys of 3:
//       |ΔD| ≤ h sup|∂_χΔG| + |δ_a − δ_b| sup|∂_δΔG|,  |ΔG_χ| ≤ pose part + |G_χδ| |Δδ_c|,
//       |∂_χΔG| ≤ (1 + S) |Δ(R p_χ)| + C |Δu| |p_χ|,  |∂_δΔG| ≤ |a| ((ψc + 2ϑc + S(1 + δm + ψc))
//       (|Δψ| + |Δϑ|) + C (ψc + ϑc) |Δu|),
//     with ΔG the change of the gap at a fixed wheel point (χ, δ), h the grid step, S and C the
//     largest |c_r'| and |c_r''| within the window of the pair's rail points, |Δu| the lateral
//     bound of 2, ψc, ϑc caps on |ψ|, |ϑ| (raised, and every certificate dropped, when the pose
//     exceeds them), δ_a, δ_b the circles' lowest points (within their drift of the contact's δ,
//     bounded by ΔG_δ / G_δδ), and the parabola-vertex error of the grid values in the margin.
//     The vertical motion, the largest term of 2, cancels in D. A refreshed point beside a
//     skipped one reads the pair's certified order instead of the skipped point's old value; a
//     skipped point whose pair with a refreshed neighbour has no certificate is evaluated too.
//     The followed minima are then exactly those of the configuration without certificates.
//  4. The local minima of the grid (away from the contact, GlobalCheckOptions::exclusion) whose
//     gap is below the tracking threshold `track + 2 × (the bound of the next step)` are polished
//     by Newton in (χ, δ) with the exact profile derivatives, and followed (only points evaluated
//     at this step can be below it: the others are above it by their bound). The next step's bound
//     is the last step's times CVODE's growth of the step (up to 10 after a restart). Besides the
//     local minima of the grid values, a valley narrower than the grid is a candidate where G_χ
//     changes sign from − to + between neighbours, or where the gap falls toward a neighbour off
//     the rail (a valley at the rail's edge, as on the S1002 flange face against the 1:20 flank).
//     event_gap() returns the lowest polished gap of a side: continuous along a branch, so CVODE's
//     root finding locates the two-point contact exactly. A minimum whose gap cannot have come
//     within 0.1 mm of zero since it was last polished (by the same bound) is not polished again
//     inside the root function; below that the exact gap is returned, polished from a snapped
//     start, so that the root finding does not depend on the tracker's history (the tests compare
//     bit for bit).
//  5. fold_function(): the curvature of the circle-minimum gap at the contact, G_χχ − G_χδ²/G_δδ;
//     the branch folds where it reaches zero (ContactSolver::gap_curvature() is G_χχ alone,
//     which stays positive there under yaw).
//  6. overlap(): a grid point, away from the contact, whose exact gap is negative with no
//     followed minimum that deep: the wheel overlaps the rail where the gap has no minimum (the
//     integrator then checks for a valley narrower than the grid, or stops the orbit).
// A grid point is off the rail where the rail point below its circle's lowest point (at δ*) is:
// under yaw that point lies up to a millimetre beside the one at the contact's δ, and the parabola
// in δ takes the rail beyond its ends as continued by its end tangent.
//
// Every local minimum of the grid that is below the threshold is found exactly as a full scan at
// the same pose would find it: a far point is bounded below by its bound, which is above the
// threshold, so it cannot hide a lower neighbour. With `every_step` the whole grid is evaluated
// at every step (the reference configuration; the tests check that both find the same jumps).
// No allocation after construction.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#include "wheelset/contact/detail/golden_section.hpp"
#include "wheelset/contact/detail/pose_frame.hpp"
#include "wheelset/contact/global_check.hpp"

namespace wheelset {

// A local minimum of the gap of one side, polished.
struct TrackedMinimum {
  bool found = false;
  double chi = 0.0, delta = 0.0;                         // on the wheel
  double gap = std::numeric_limits<double>::infinity();  // [m]
};

struct ContactTrackerOptions {
  // [m] minima below this plus twice the bound of the next step (the last step's, times CVODE's
  // growth of the step) are followed. The doubled bound is what makes it safe; this is a margin
  // on top (a larger one only costs re-evaluations: docs/theory.md).
  double track = 2e-5;
  double window = 1e-3;      // [m] W: lateral travel of the rail point covered by the slope bound
  double table_step = 2e-5;  // [m] Hermite table of the rail
  bool every_step = false;   // evaluate the whole grid at every step (reference)
};

class ContactTracker {
 public:
  static constexpr int kTracked = 4;  // minima followed per side

  ContactTracker(const ContactGeometry& g, const GlobalCheckOptions& global,
                 ContactTrackerOptions options = {})
      : g_(g), global_(global), options_(options) {
    for (const Side side : kBothSides) build_side(side);
  }

  const ContactTrackerOptions& options() const { return options_; }
  ContactTrackerOptions& options() { return options_; }
  long full_scans() const { return full_scans_; }
  // Grid points evaluated by update(), and grid points update() skipped by their bowl
  // certificate (3b above), both sides since construction.
  long refreshes() const { return sides_[0].refresh_count + sides_[1].refresh_count; }
  long certified_skips() const { return sides_[0].skip_count + sides_[1].skip_count; }
  // The minima of `side` followed since the last update, lowest first.
  int followed_count(Side side) const { return sides_[index(side)].tracked_count; }
  const TrackedMinimum& followed(Side side, int i) const {
    return sides_[index(side)].tracked[static_cast<std::size_t>(i)].minimum;
  }

  // A full scan of both sides at the state s (start, after a switch).
  void reset(const ContactState& s) {
    for (const Side side : kBothSides) {
      SideGrid& d = sides_[index(side)];
      d.cap_yaw = std::max(kCapFloor, 2 * std::abs(s.yaw));
      d.cap_roll = std::max(kCapFloor, 2 * std::abs(s.roll));
      full_scan(d, s);
      d.last = pose_of(s, side);
      d.step = {};
      d.step_angle = 0.0;
      d.tracked_count = 0;
      growth_ = 1.0;
      select(d, s, side);
    }
  }

  // After an accepted step at the state s: re-evaluate the grid points the bound asks for, and
  // select and polish the minima to follow. Returns, per side, the polished gap of the
  // lowest followed minimum (negative: the events missed a two-point contact).
  std::array<double, 2> update(const ContactState& s, double growth = 1.0) {
    growth_ = std::max(1.0, growth);
    std::array<double, 2> lowest{};
    const detail::PoseFrame<double> pose(s.yaw, s.roll, s.lateral(), s.vertical());
    for (const Side side : kBothSides) {
      SideGrid& d = sides_[index(side)];
      const Pose p = pose_of(s, side);
      d.step = bound(d, d.last, p);
      if (options_.every_step) {
        full_scan(d, s);
      } else {
        // Point k is safe while G − ΔG(since its evaluation) ≥ track + 2 ΔG(last step), the
        // bound summed over the steps since (each step's is valid for that step). The sums are
        // differences of running totals, and a block of points whose summary shows all of them
        // safe is skipped (examine()).
        d.total_vertical += d.step.vertical;
        d.total_lateral += d.step.lateral;
        d.step_angle = std::abs(p.yaw - d.last.yaw) + std::abs(p.roll - d.last.roll) +
                       std::abs(p.delta - d.last.delta);
        d.total_angle += d.step_angle;
        if (std::abs(p.yaw) > d.cap_yaw || std::abs(p.roll) > d.cap_roll) raise_caps(d, p);
        ++d.update_id;
        d.refreshed.clear();
        const Frame f(pose, p);
        for (std::size_t b = 0; b < d.blocks.size(); ++b)
          if (!block_safe(d, d.blocks[b])) examine(d, f, b);
        complete(d, f);
        certify(d, f.delta);
      }
      d.last = p;
      select(d, s, side);
      lowest[index(side)] = lowest_followed(d, s, side);
    }
    return lowest;
  }

  // The event function of `side`: the lowest polished gap of the followed minima at the state s
  // (1 m if there are none). Nothing is stored.
  double event_gap(const ContactState& s, Side side) const {
    const SideGrid& d = sides_[index(side)];
    const Pose p = pose_of(s, side);
    double best = 1.0;
    for (int i = 0; i < d.tracked_count; ++i) {
      const Followed& m = d.tracked[static_cast<std::size_t>(i)];
      // Far from zero by the bound: a positive value keeps the sign. Below kExact the exact gap
      // is returned, so that CVODE's root finding (which interpolates the values) sees the same
      // function whatever the tracker's history.
      const double lower = m.minimum.gap - bound(d, m.at, p).at(m.slope);
      if (lower > kExact) {
        best = std::min(best, lower);
        continue;
      }
      const TrackedMinimum r = polish_snapped(s, side, m.minimum);
      if (!r.found || std::abs(r.chi - s.chi(side)) < global_.exclusion) continue;
      best = std::min(best, r.gap);
    }
    return best;
  }

  // The followed minimum of `side` with the lowest polished gap at s (the target of a jump).
  TrackedMinimum lowest(const ContactState& s, Side side) const {
    const SideGrid& d = sides_[index(side)];
    TrackedMinimum best;
    for (int i = 0; i < d.tracked_count; ++i) {
      const Followed& m = d.tracked[static_cast<std::size_t>(i)];
      const TrackedMinimum r = polish_snapped(s, side, m.minimum);
      if (r.found && std::abs(r.chi - s.chi(side)) >= global_.exclusion && r.gap < best.gap)
        best = r;
    }
    return best;
  }

  // Where the wheel of `side` overlaps its rail by more than `depth` with no followed minimum
  // that deep, i.e. where the gap has no local minimum on the profiles (its valley's bottom lies
  // beyond the rail profile's end): from the lowest grid point evaluated at the last update,
  // away from the contact, if its exact gap (at its circle's lowest δ) is below −depth, the
  // deepest point within a grid step. Not found otherwise. A local minimum that deep is a jump
  // the events missed (update()).
  TrackedMinimum overlap(const ContactState& s, Side side, double depth) const {
    const SideGrid& d = sides_[index(side)];
    if (!(d.lowest_value < -depth) || lowest(s, side).gap < -depth) return {};
    const std::size_t k = d.lowest_point;
    const double delta = d.delta_star[k];
    const auto exact = [&](double chi) {
      const GapDerivatives g = gap_derivatives(s, side, chi, delta);
      return g.valid ? g.gap : std::numeric_limits<double>::infinity();
    };
    const double at_grid = exact(d.chi[k]);
    if (!(at_grid < -depth)) return {};
    // The deepest point within a grid step (golden section; toward the rail's end, where the
    // gap has no minimum, it is the last point above the rail): to 1e-9 m.
    const double h = d.chi.size() > 1 ? d.chi[1] - d.chi[0] : global_.scan_step;
    const double chi = detail::golden_section_midpoint(exact, d.chi[k] - h, d.chi[k] + h, 60, 1e-9);
    const double deepest = exact(chi);
    return deepest < at_grid ? TrackedMinimum{true, chi, delta, deepest}
                             : TrackedMinimum{true, d.chi[k], delta, at_grid};
  }

  // lowest() of both sides as the whole-wheel check reports them (competing_contacts(): not
  // found where no minimum is followed).
  std::array<CompetingContact, 2> competing(const ContactState& s) const {
    std::array<CompetingContact, 2> out{};
    for (const Side side : kBothSides) {
      const TrackedMinimum m = lowest(s, side);
      if (m.found) out[index(side)] = {true, m.chi, m.delta, m.gap};
    }
    return out;
  }

  // The gap G of `side` at the pose of s and the wheel point (χ, δ), with its gradient and
  // Hessian in (χ, δ), from the exact profile derivatives. Not valid off the profiles.
  struct GapDerivatives {
    bool valid = false;
    double gap = 0.0, d_chi = 0.0, d_delta = 0.0;              // G, G_χ, G_δ
    double chi_chi = 0.0, chi_delta = 0.0, delta_delta = 0.0;  // Hessian
  };
  GapDerivatives gap_derivatives(const ContactState& s, Side side, double chi, double delta) const {
    return gap_derivatives(detail::PoseFrame<double>(s.yaw, s.roll, s.lateral(), s.vertical()), s,
                           side, chi, delta);
  }
  // The same with the pose map of s at hand (polish() evaluates it once for its iterations).
  GapDerivatives gap_derivatives(const detail::PoseFrame<double>& pose, const ContactState& s,
                                 Side side, double chi, double delta) const {
    const std::size_t k = index(side);
    const LocalProfile& w = g_.wheel[k];
    const LocalProfile& rl = g_.rail[k];
    const double sg = lateral_sign(side);
    // (v_y, v_z) of the wheel frame vector v mapped by R1(ϑ) R3(ψ) (no translation).
    const auto map = [&](double vx, double vy, double vz) {
      const auto v = pose.rotate(vx, vy, vz);
      return std::pair<double, double>{v[1], v[2]};
    };
    GapDerivatives out;
    if (!(chi >= w.lower() && chi <= w.upper())) return out;
    double c[3], e[3];
    w.derivatives(chi, 3, c);
    const double sd = std::sin(delta), cd = std::cos(delta), a = -g_.r + c[0];
    const auto [wy0, wz0] = map(a * sd, sg * (g_.d + chi), a * cd);
    const double u = sg * (wy0 + s.lateral()) - g_.d;
    if (!(u >= rl.lower() && u <= rl.upper())) return out;
    rl.derivatives(u, 3, e);
    const auto [yc, zc] = map(c[1] * sd, sg, c[1] * cd);
    const auto [yd, zd] = map(a * cd, 0.0, -a * sd);
    const auto [ycc, zcc] = map(c[2] * sd, 0.0, c[2] * cd);
    const auto [ydd, zdd] = map(-a * sd, 0.0, -a * cd);
    const auto [ycd, zcd] = map(c[1] * cd, 0.0, -c[1] * sd);
    out.valid = true;
    out.gap = wz0 + s.vertical() + g_.r - e[0];
    out.d_chi = zc - sg * e[1] * yc;
    out.d_delta = zd - sg * e[1] * yd;
    out.chi_chi = zcc - e[2] * yc * yc - sg * e[1] * ycc;
    out.delta_delta = zdd - e[2] * yd * yd - sg * e[1] * ydd;
    out.chi_delta = zcd - e[2] * yc * yd - sg * e[1] * ycd;
    return out;
  }

  // The curvature along the wheel profile of the circle-minimum gap G*(χ) = min_δ G(χ, δ) at the
  // contact of `side`: G_χχ − G_χδ² / G_δδ (the Schur complement of the Hessian). The contact is
  // a strict minimum of the gap over the wheel surface while it is positive; the branch folds
  // where it reaches zero. At zero yaw G_χδ = 0 and it equals ContactSolver::gap_curvature();
  // under yaw (δ of the contact ≠ 0) the coupling matters: near the S1002 flange face it decides.
  double fold_function(const ContactState& s, Side side) const {
    const GapDerivatives d = gap_derivatives(s, side, s.chi(side), s.delta(side));
    if (!d.valid || !(d.delta_delta > 0)) return -1.0;
    return d.chi_chi - d.chi_delta * d.chi_delta / d.delta_delta;
  }

  // Newton in (χ, δ) on the gap G of `side` at the pose of s, with the exact profile derivatives,
  // from (chi, delta); trust region 0.5 mm in χ. Not found if it leaves the profiles.
  TrackedMinimum polish(const ContactState& s, Side side, double chi, double delta) const {
    const LocalProfile& w = g_.wheel[index(side)];
    const detail::PoseFrame<double> pose(s.yaw, s.roll, s.lateral(), s.vertical());
    TrackedMinimum out;
    const double trust = 5e-4;
    for (int it = 0; it < 12; ++it) {
      chi = std::clamp(chi, w.lower(), w.upper());
      const GapDerivatives d = gap_derivatives(pose, s, side, chi, delta);
      if (!d.valid) return {};
      const double gc = d.d_chi, gd = d.d_delta, hcc = d.chi_chi, hdd = d.delta_delta,
                   hcd = d.chi_delta, G = d.gap;
      const double det = hcc * hdd - hcd * hcd;
      double dc, dd;
      if (hcc > 0 && det > 0) {
        dc = -(hdd * gc - hcd * gd) / det;
        dd = -(hcc * gd - hcd * gc) / det;
      } else {  // not convex here: downhill in χ, Newton in δ alone
        dc = gc > 0 ? -trust : trust;
        dd = hdd > 0 ? -gd / hdd : 0.0;
      }
      const double scale = std::min(1.0, trust / std::max(std::abs(dc), 1e-300));
      dc *= scale;
      dd = std::clamp(dd * scale, -0.05, 0.05);
      out = {true, chi, delta, G};
      if (std::abs(dc) < 1e-10 && std::abs(dd) < 1e-10) {
        out.gap = G + 0.5 * (gc * dc + gd * dd);  // the quadratic model's minimum
        out.chi = chi + dc;
        out.delta = delta + dd;
        return out;
      }
      chi += dc;
      delta += dd;
    }
    return out;
  }

 private:
  static constexpr double kExact = 1e-4;  // [m]

  // Polish from the followed position snapped to 0.1 µm / 0.1 µrad: where the tracker last left
  // a minimum depends on its history (to ~1e-11), the converged value should not.
  TrackedMinimum polish_snapped(const ContactState& s, Side side, const TrackedMinimum& m) const {
    return polish(s, side, std::round(m.chi * 1e7) * 1e-7, std::round(m.delta * 1e7) * 1e-7);
  }

  struct Pose {
    double y = 0.0, z = 0.0, yaw = 0.0, roll = 0.0, delta = 0.0, chi = 0.0;
  };
  // The bound of the gap change from pose `from` to pose `to`: ΔG ≤ vertical + S · lateral.
  struct Bound {
    double vertical = 0.0, lateral = 0.0;
    double at(double slope) const { return vertical + slope * lateral; }
  };
  // The summary of kBlock consecutive grid points when they were last examined (at the running
  // totals at_vertical, at_lateral): the lowest bound G − ΔG of their gaps, the largest rail
  // slope S, the largest lateral bound since an evaluation, and the least lateral travel left
  // before a point whose rail point was off the rail must be evaluated again.
  struct Block {
    double lowest = 0.0, slope = 0.0, since_lateral = 0.0;
    double off_rail = std::numeric_limits<double>::infinity();
    double at_vertical = 0.0, at_lateral = 0.0;
  };
  static constexpr std::size_t kBlock = 16;
  static constexpr double kRounding = 1e-12;  // [m] covers the rounding of the block summaries
  // The bowl certificates (3b): the least margin left (m for a pair's D, 1 for G_χ), the
  // largest angle travel Σ(|Δψ| + |Δϑ| + |Δδ_c|) over which one holds (it bounds the drift of the
  // circles' lowest points), and the least caps on |ψ|, |ϑ|.
  static constexpr double kCertMargin = 1e-12;
  static constexpr double kCertAngle = 2e-3;  // [rad]
  static constexpr double kCapFloor = 1e-3;   // [rad]

  // The running totals of the bowl certificates at the end of the next step (its bound: the
  // last step's times twice CVODE's growth, as in examine()).
  struct Ahead {
    double angle = 0.0, lateral = 0.0;
  };
  // A certificate holds while key − angle T_A − lateral T_L ≥ 0 (T: the running totals).
  struct Certificate {
    double key = -std::numeric_limits<double>::infinity(), angle = 0.0, lateral = 0.0;
    bool holds(const Ahead& t) const { return key - angle * t.angle - lateral * t.lateral >= 0; }
  };
  // The conjunction of conditions r_i − a_i (T_A − T_A0) − l_i (T_L − T_L0) ≥ 0, each with its
  // margin r_i > 0 at the totals (T_A0, T_L0), as one certificate: all hold while
  // 1 − max(a_i / r_i)(T_A − T_A0) − max(l_i / r_i)(T_L − T_L0) ≥ 0.
  class Conjunction {
   public:
    Conjunction(double angle_total, double lateral_total)
        : angle_total_(angle_total), lateral_total_(lateral_total) {}
    // A condition with margin r now, falling at the rates a and l of the totals.
    void add(double r, double a, double l) {
      if (!(r > 0)) {
        ok_ = false;
        return;
      }
      angle_ = std::max(angle_, a / r);
      lateral_ = std::max(lateral_, l / r);
    }
    void add(const Certificate& c) {
      add(c.key - c.angle * angle_total_ - c.lateral * lateral_total_, c.angle, c.lateral);
    }
    Certificate certificate() const {
      if (!ok_) return {};
      return {1 + angle_ * angle_total_ + lateral_ * lateral_total_, angle_, lateral_};
    }

   private:
    double angle_total_, lateral_total_, angle_ = 0.0, lateral_ = 0.0;
    bool ok_ = true;
  };
  struct Followed {
    TrackedMinimum minimum;  // polished at `at`
    Pose at;
    double slope = 0.0;  // S around it
  };
  struct SideGrid {
    Side side = Side::kLeft;
    std::vector<double> chi, a, py, radius;        // grid, −r + c_w, σ(d + χ), |p̃|
    std::vector<double> wheel_slope, d_chi;        // c_w' and G_χ of the circle minimum
    std::vector<double> value, slope, delta_star;  // the grid's circle minima and their δ
    std::vector<double> at_lateral;                // T_l when each was evaluated
    std::vector<double> key, off_key;              // examine()'s (refresh())
    std::vector<double> off_rail;  // how far beyond the rail's ends its rail point was (0: on)
    // The bowl certificates (3b). Per point: C around its rail point, whether its grid value is
    // a parabola vertex that a certificate may use, the update that evaluated it and the one
    // that skipped it by its certificate, and its G_χ certificate (key, coefficients of the angle
    // and lateral totals, the angle total at its evaluation).
    std::vector<double> rail_curvature;
    std::vector<unsigned char> certifiable;
    std::vector<long> stamp, skip_stamp;
    std::vector<Certificate> point;  // skipped while it holds
    // Per pair (k, k + 1): the largest |c_w'| and |a| between them (build_side()), the order of
    // their gaps (+1: k + 1 is higher, −1: lower, 0: no certificate), its key, coefficients and
    // the totals when it was taken.
    std::vector<double> pair_wheel_slope, pair_a;
    std::vector<double> pair_sign;
    std::vector<Certificate> pair;
    long update_id = 0, refresh_count = 0, skip_count = 0;
    double total_angle = 0.0, step_angle = 0.0;  // Σ(|Δψ| + |Δϑ| + |Δδ_c|), the last step's
    double cap_yaw = kCapFloor, cap_roll = kCapFloor;
    Bound step;  // the bound of the last step
    // The bound summed over all steps since the last full scan (the bound since point k was
    // evaluated is total − at[k]).
    double total_vertical = 0.0, total_lateral = 0.0;
    std::vector<Block> blocks;           // kBlock points each
    std::vector<std::size_t> refreshed;  // the points evaluated at this step, ascending
    double a_max = 0.0, py_max = 0.0, radius_max = 0.0;
    Pose last;
    std::array<Followed, kTracked> tracked{};
    int tracked_count = 0;
    // The lowest value among the points evaluated at the last update, away from the contact.
    double lowest_value = std::numeric_limits<double>::infinity();
    std::size_t lowest_point = 0;
  };
  // The pose map (contact/detail/pose_frame.hpp) and the contact's δ of one side.
  struct Frame : detail::PoseFrame<double> {
    explicit Frame(const Pose& p) : Frame(detail::PoseFrame<double>(p.yaw, p.roll, p.y, p.z), p) {}
    // With the pose map of p at hand (both sides share it).
    Frame(const detail::PoseFrame<double>& pose, const Pose& p)
        : detail::PoseFrame<double>(pose),
          sd(std::sin(p.delta)),
          cd(std::cos(p.delta)),
          delta(p.delta) {}
    double sd, cd, delta;
  };

  static Pose pose_of(const ContactState& s, Side side) {
    return {s.lateral(), s.vertical(), s.yaw, s.roll, s.delta(side), s.chi(side)};
  }

  // The per-side maxima of |a|, |p_y|, |p̃| are used (they differ from the grid point's by a few
  // per cent).
  static Bound bound(const SideGrid& d, const Pose& from, const Pose& to) {
    // The grid values are minima over δ; the lowest point of a circle lies within |δ| ≤ δm
    // (a contact lead of up to 10 ψ for rail slopes up to 10, plus a margin).
    const double psi_m = std::max(std::abs(from.yaw), std::abs(to.yaw)),
                 delta_m = 10 * psi_m + 0.01;
    const double e = (d.a_max * delta_m + psi_m * d.py_max) * std::abs(to.yaw - from.yaw) +
                     d.radius_max * std::abs(to.roll - from.roll);
    return {std::abs(to.z - from.z) + e, std::abs(to.y - from.y) + e};
  }

  void build_side(Side side) {
    const std::size_t k = index(side);
    SideGrid& d = sides_[k];
    d.side = side;
    const LocalProfile& w = g_.wheel[k];
    const double sg = lateral_sign(side);
    const int n =
        std::max(8, static_cast<int>(std::ceil((w.upper() - w.lower()) / global_.scan_step)));
    const double h = (w.upper() - w.lower()) / n;
    for (int i = 0; i <= n; ++i) {
      const double chi = w.lower() + h * i;
      d.chi.push_back(chi);
      d.a.push_back(-g_.r + w.value(chi));
      d.wheel_slope.push_back(w.derivative(chi, 1));
      d.py.push_back(sg * (g_.d + chi));
      d.radius.push_back(std::hypot(d.a.back(), d.py.back()));
      d.a_max = std::max(d.a_max, std::abs(d.a.back()));
      d.py_max = std::max(d.py_max, std::abs(d.py.back()));
      d.radius_max = std::max(d.radius_max, d.radius.back());
    }
    d.value.assign(d.chi.size(), 0.0);
    d.slope.assign(d.chi.size(), 0.0);
    d.delta_star.assign(d.chi.size(), 0.0);
    d.d_chi.assign(d.chi.size(), 0.0);
    d.at_lateral.assign(d.chi.size(), 0.0);
    d.key.assign(d.chi.size(), 0.0);
    d.off_key.assign(d.chi.size(), std::numeric_limits<double>::infinity());
    d.blocks.assign((d.chi.size() + kBlock - 1) / kBlock, Block{});
    d.refreshed.reserve(d.chi.size());
    d.off_rail.assign(d.chi.size(), 0.0);
    const std::size_t np = d.chi.size();
    d.rail_curvature.assign(np, 0.0);
    d.certifiable.assign(np, 0);
    d.stamp.assign(np, -1);
    d.skip_stamp.assign(np, -1);
    d.point.assign(np, Certificate{});
    d.pair_sign.assign(np, 0.0);
    d.pair.assign(np, Certificate{});
    // The largest |c_w'| between neighbours: nine samples and half a sample spacing of the
    // largest |c_w''| among them (doubled); |a| = |−r + c_w| changes by at most |c_w'| h.
    d.pair_wheel_slope.assign(np, 0.0);
    d.pair_a.assign(np, 0.0);
    for (std::size_t i = 0; i + 1 < np; ++i) {
      double c1 = 0.0, c2 = 0.0;
      for (int j = 0; j <= 8; ++j) {
        double e[3];
        w.derivatives(d.chi[i] + (d.chi[i + 1] - d.chi[i]) * j / 8.0, 2, e);
        c1 = std::max(c1, std::abs(e[1]));
        c2 = std::max(c2, std::abs(e[2]));
      }
      d.pair_wheel_slope[i] = c1 + (d.chi[i + 1] - d.chi[i]) / 8.0 * c2;
      d.pair_a[i] = std::max(std::abs(d.a[i]), std::abs(d.a[i + 1])) +
                    (d.chi[i + 1] - d.chi[i]) * d.pair_wheel_slope[i];
    }
    // The rail: Hermite table (value, slope) and the largest slope per block of `window`.
    const LocalProfile& rl = g_.rail[k];
    Table& t = tables_[k];
    t.lower = rl.lower();
    t.upper = rl.upper();
    const int m =
        std::max(8, static_cast<int>(std::ceil((t.upper - t.lower) / options_.table_step)));
    t.step = (t.upper - t.lower) / m;
    for (int i = 0; i <= m; ++i) {
      double e[2];
      rl.derivatives(t.lower + t.step * i, 2, e);
      t.value.push_back(e[0]);
      t.slope.push_back(e[1] * t.step);  // per table step
    }
    const int per_block = std::max(1, static_cast<int>(options_.window / t.step));
    for (int i = 0; i <= m; i += per_block) {
      double s = 0.0;
      for (int j = std::max(0, i - 1); j <= std::min(m, i + per_block + 1); ++j)
        s = std::max(s, std::abs(t.slope[static_cast<std::size_t>(j)] / t.step));
      t.block_slope.push_back(1.05 * s + 1e-3);  // the Hermite slope between samples, margin
    }
    t.per_block = per_block;
    // |c_r''| of the Hermite interpolant is linear on each table interval: its largest at the
    // ends of the intervals that touch a block (beyond the rail's ends the continued tangent has
    // none).
    const auto end_curvatures = [&](int i) {  // |e2| at both ends of interval i
      const double v0 = t.value[static_cast<std::size_t>(i)],
                   v1 = t.value[static_cast<std::size_t>(i + 1)],
                   m0 = t.slope[static_cast<std::size_t>(i)],
                   m1 = t.slope[static_cast<std::size_t>(i + 1)];
      return std::max(std::abs(-6 * (v0 - v1) - 4 * m0 - 2 * m1),
                      std::abs(6 * (v0 - v1) + 2 * m0 + 4 * m1)) /
             (t.step * t.step);
    };
    for (int i = 0; i <= m; i += per_block) {
      double c = 0.0;
      for (int j = std::max(0, i - 1); j <= std::min(m - 1, i + per_block); ++j)
        c = std::max(c, end_curvatures(j));
      t.block_curvature.push_back(c * (1 + 1e-9) + 1e-9);
    }
    // The maxima over three neighbouring blocks b − 1, b, b + 1 for b = −1 … nb
    // (window_maxima()).
    const long nb = static_cast<long>(t.block_slope.size());
    for (long b = -1; b <= nb; ++b) {
      double s = 0.0, c = 0.0;
      for (long j = std::max(0L, b - 1); j <= std::min(nb - 1, b + 1); ++j) {
        s = std::max(s, t.block_slope[static_cast<std::size_t>(j)]);
        c = std::max(c, t.block_curvature[static_cast<std::size_t>(j)]);
      }
      t.window_slope.push_back(s);
      t.window_curvature.push_back(c);
    }
  }

  struct Table {
    double lower = 0.0, upper = 0.0, step = 1.0;
    std::vector<double> value, slope, block_slope;
    std::vector<double> window_slope;  // [b + 1]: the largest block_slope of blocks b − 1 … b + 1
    std::vector<double> block_curvature, window_curvature;  // the same for |c_r''|
    int per_block = 1;
    // c_r, c_r', c_r'' of the cubic Hermite interpolant at u; beyond the ends, the end tangent.
    void evaluate(double u, double* e) const {
      if (u < lower || u > upper) {
        const std::size_t i = u < lower ? 0 : value.size() - 1;
        e[1] = slope[i] / step;
        e[0] = value[i] + e[1] * (u - (u < lower ? lower : upper));
        e[2] = 0.0;
        return;
      }
      const double x = (u - lower) / step;
      const auto i = static_cast<std::size_t>(
          std::clamp(static_cast<long>(x), 0L, static_cast<long>(value.size()) - 2));
      const double t = x - static_cast<double>(i), t2 = t * t, t3 = t2 * t;
      const double v0 = value[i], m0 = slope[i], v1 = value[i + 1], m1 = slope[i + 1];
      e[0] = (2 * t3 - 3 * t2 + 1) * v0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * v1 +
             (t3 - t2) * m1;
      e[1] =
          ((6 * t2 - 6 * t) * (v0 - v1) + (3 * t2 - 4 * t + 1) * m0 + (3 * t2 - 2 * t) * m1) / step;
      e[2] = ((12 * t - 6) * (v0 - v1) + (6 * t - 4) * m0 + (6 * t - 2) * m1) / (step * step);
    }
    // The largest |c_r'| and |c_r''| within ±window of u (block maxima, three blocks; 0 beyond
    // them, where the tangent is continued).
    std::pair<double, double> window_maxima(double u) const {
      const long b = static_cast<long>((u - lower) / step) / per_block;
      const long nb = static_cast<long>(block_slope.size());
      if (b < -1 || b > nb) return {0.0, 0.0};
      const auto i = static_cast<std::size_t>(b + 1);
      return {window_slope[i], window_curvature[i]};
    }
  };

  // The smallest gap of the wheel circle of grid point k over δ: G and its δ-derivatives at the
  // contact's δ, then the vertex of the parabola in δ (under yaw the lowest point of a circle on
  // the flange lies several 0.01 rad from the contact's δ, which would overestimate its gap by
  // (r/2) Δδ² ≈ 0.1 mm). Stores the vertex's δ.
  double grid_gap(SideGrid& d, const Frame& f, std::size_t k) const {
    const double sg = lateral_sign(d.side);
    const double a = d.a[k], px = a * f.sd, pz = a * f.cd;
    const auto w = f.map(px, d.py[k], pz);
    const double wy = w[1], wz = w[2];
    const double u = sg * wy - g_.d;
    const Table& t = tables_[index(d.side)];
    d.delta_star[k] = f.delta;
    d.d_chi[k] = 0.0;
    double e[3];
    t.evaluate(u, e);  // beyond the rail's ends: its end tangent continued
    // ∂p/∂δ = (a cos δ, 0, −a sin δ), ∂²p/∂δ² = −(p_x, 0, p_z).
    const double qyd = f.sp * a * f.cd, qzd = -px, qydd = -f.sp * px, qzdd = -pz;
    const double yd = f.ct * qyd - f.st * qzd, zd = f.st * qyd + f.ct * qzd;
    const double ydd = f.ct * qydd - f.st * qzdd, zdd = f.st * qydd + f.ct * qzdd;
    const double gd = zd - sg * e[1] * yd, gdd = zdd - e[2] * yd * yd - sg * e[1] * ydd;
    double gap = wz + g_.r - e[0];
    {  // G_χ at the contact's δ: ∂p/∂χ = (c' sin δ, σ, c' cos δ)
      const double c1 = d.wheel_slope[k];
      const double qyc = f.sp * c1 * f.sd + f.cp * sg, qzc = c1 * f.cd;
      const double yc = f.ct * qyc - f.st * qzc, zc = f.st * qyc + f.ct * qzc;
      d.d_chi[k] = zc - sg * e[1] * yc;
    }
    double u_star = u;  // the rail point below the circle's lowest point
    // A certificate (3b) bounds the vertex's error with G_δδ ≥ |a| / 2 (the circle's curvature).
    d.certifiable[k] = gdd >= 0.5 * std::abs(a) && std::abs(gd) < 0.1 * gdd;
    if (gdd > 0) {
      const double step = std::clamp(-gd / gdd, -0.1, 0.1);
      gap += 0.5 * gd * step;
      d.delta_star[k] = f.delta + step;
      u_star += sg * (yd + 0.5 * ydd * step) * step;
    }
    // No rail below the lowest point (under yaw it lies up to a millimetre beside the point at
    // the contact's δ: the S1002 flange face at 1:20 against the gauge-side end of the placed
    // 60E1, where its R13 arc reaches TrackSetup::max_rail_slope).
    d.off_rail[k] = std::max({0.0, t.lower - u_star, u_star - t.upper});
    if (d.off_rail[k] > 0) {
      d.certifiable[k] = 0;
      return std::numeric_limits<double>::infinity();
    }
    return gap;
  }

  // Evaluates grid point k at the pose of f: its gap, the rail slope bound around the rail point
  // below it, and resets its accumulated bound: the keys of examine()'s tests, in which the
  // bound since this evaluation, ΔG ≤ (T_v − T_v,k) + S (T_l − T_l,k) with the running totals T
  // now and at k's evaluation, enters as G − ΔG ≥ key − S T_l − T_v.
  void refresh(SideGrid& d, const Frame& f, std::size_t k) const {
    const double sg = lateral_sign(d.side);
    const Table& t = tables_[index(d.side)];
    d.value[k] = grid_gap(d, f, k);
    const double qy = f.sp * d.a[k] * f.sd + f.cp * d.py[k], qz = d.a[k] * f.cd;
    std::tie(d.slope[k], d.rail_curvature[k]) =
        t.window_maxima(sg * (f.ct * qy - f.st * qz + f.y) - g_.d);
    d.stamp[k] = d.update_id;
    ++d.refresh_count;
    d.at_lateral[k] = d.total_lateral;
    d.key[k] = d.value[k] + d.total_vertical + d.slope[k] * d.total_lateral;
    d.off_key[k] = d.off_rail[k] > 0 ? d.total_lateral + d.off_rail[k]
                                     : std::numeric_limits<double>::infinity();
    d.refreshed.push_back(k);
  }

  void full_scan(SideGrid& d, const ContactState& s) {
    ++full_scans_;
    ++d.update_id;
    const Frame f(pose_of(s, d.side));
    d.refreshed.clear();
    for (std::size_t b = 0; b < d.blocks.size(); ++b) {
      for (std::size_t k = b * kBlock; k < block_end(d, b); ++k) refresh(d, f, k);
      summarise(d, b);
    }
    if (!options_.every_step) certify(d, f.delta);
  }

  // One past the last grid point of block b.
  static std::size_t block_end(const SideGrid& d, std::size_t b) {
    return std::min(d.chi.size(), (b + 1) * kBlock);
  }

  // True if no point of block b can need an evaluation at this step (the tests of examine(),
  // bounded over the block).
  bool block_safe(const SideGrid& d, const Block& b) const {
    const double dv = d.total_vertical - b.at_vertical, dl = d.total_lateral - b.at_lateral;
    const double next_lateral = 2 * growth_ * d.step.lateral;
    return b.since_lateral + dl + kRounding <= options_.window &&
           dl + next_lateral + kRounding < b.off_rail &&
           b.lowest - (dv + b.slope * dl) >=
               options_.track + 2 * growth_ * d.step.at(b.slope) + kRounding;
  }

  // Evaluates again the points of block b that the bound asks for, and summarises the block.
  // Point k is evaluated again if its lower bound G − ΔG could fall below the threshold within
  // the next step, key − S (T_l + 2g ΔT_l) < track + T_v + 2g ΔT_v (ΔT: the last step's bound,
  // g: CVODE's growth of the step), or if its rail point can have moved farther than the window
  // W. A point whose rail point was off the rail has no gap to bound: it is evaluated again as
  // soon as its rail point can have reached the rail's end (its gap there can be anything: the
  // flange face meets the rail's flank at its edge).
  // A point whose gap the bound no longer keeps above the threshold is skipped while its bowl
  // certificate (3b) holds.
  void examine(SideGrid& d, const Frame& f, std::size_t b) {
    const Ahead ahead = ahead_of(d);
    const double lateral_ahead = ahead.lateral;
    const double vertical_ahead = options_.track + d.total_vertical + 2 * growth_ * d.step.vertical;
    const double window_start = d.total_lateral - options_.window;
    for (std::size_t k = b * kBlock; k < block_end(d, b); ++k) {
      if (d.at_lateral[k] < window_start || d.off_key[k] <= lateral_ahead) {
        refresh(d, f, k);
      } else if (d.key[k] - d.slope[k] * lateral_ahead < vertical_ahead) {
        if (d.point[k].holds(ahead)) {
          d.skip_stamp[k] = d.update_id;
          ++d.skip_count;
        } else {
          refresh(d, f, k);
        }
      }
    }
    summarise(d, b);
  }

  Ahead ahead_of(const SideGrid& d) const {
    return {d.total_angle + 2 * growth_ * d.step_angle,
            d.total_lateral + 2 * growth_ * d.step.lateral};
  }
  // The order of the pair (k, k + 1) is certified through the next step.
  bool pair_holds(const SideGrid& d, std::size_t k, const Ahead& t) const {
    return d.pair_sign[k] != 0 && d.pair[k].holds(t);
  }
  bool skipped(const SideGrid& d, std::size_t k) const {
    return d.skip_stamp[k] == d.update_id && d.stamp[k] != d.update_id;
  }

  // After examine(): a point skipped by its certificate beside a refreshed one whose pair with it
  // has no certificate is evaluated too (select() compares the two). Its other pair is the one
  // its certificate rests on, so this does not spread.
  void complete(SideGrid& d, const Frame& f) {
    const Ahead t = ahead_of(d);
    const std::size_t n = d.chi.size(), evaluated = d.refreshed.size();
    for (std::size_t i = 0; i < d.refreshed.size(); ++i) {
      const std::size_t j = d.refreshed[i];
      if (j > 0 && skipped(d, j - 1) && !pair_holds(d, j - 1, t)) refresh(d, f, j - 1);
      if (j + 1 < n && skipped(d, j + 1) && !pair_holds(d, j, t)) refresh(d, f, j + 1);
    }
    if (d.refreshed.size() == evaluated) return;
    std::sort(d.refreshed.begin(), d.refreshed.end());
    for (std::size_t i = evaluated; i < d.refreshed.size(); ++i)
      summarise(d, d.refreshed[i] / kBlock);
  }

  // The caps on |ψ| and |ϑ| that the certificates' coefficients assume: raised to twice the
  // pose's, and every certificate dropped.
  static void raise_caps(SideGrid& d, const Pose& p) {
    d.cap_yaw = std::max(d.cap_yaw, 2 * std::abs(p.yaw));
    d.cap_roll = std::max(d.cap_roll, 2 * std::abs(p.roll));
    std::fill(d.point.begin(), d.point.end(), Certificate{});
    std::fill(d.pair_sign.begin(), d.pair_sign.end(), 0.0);
  }

  // The certificates of the pairs evaluated together at this update and of the points evaluated
  // (3b), at the contact's δ `delta_c`. A point's rests on the pair toward which its G_χ points.
  void certify(SideGrid& d, double delta_c) const {
    const std::size_t n = d.chi.size();
    const double psi = d.cap_yaw, theta = d.cap_roll, dm = 10 * psi + 0.01;
    const double window = options_.window;
    // Per unit of angle travel: |Δ(R p_χ)| (1 + S) of a wheel tangent p_χ = (c_w' sin δ, σ,
    // c_w' cos δ), |p_χ| ≤ 1 + |c_w'|; and |∂_δΔG| / |a| (header, 3b).
    const auto tangent = [&](double slope, double wheel_slope) {
      return (1 + slope) * (wheel_slope * dm + psi + 1 + wheel_slope);
    };
    const auto along_circle = [&](double slope) {
      return psi + 2 * theta + slope * (1 + dm + psi);
    };
    // The drift of a circle's lowest point over a certificate: ΔG_δ / G_δδ with G_δδ ≥ |a| / 2
    // and the bound of |∂_δΔG| over kCertAngle and the window, plus the contact's own δ.
    const auto drift = [&](double slope, double curvature) {
      return 2 * (along_circle(slope) * kCertAngle + curvature * (psi + theta) * window) +
             kCertAngle;
    };
    // Only a point that the bound may soon no longer keep above the threshold needs one.
    const auto needed = [&](std::size_t k) {
      return d.value[k] < 2 * (options_.track + 2 * growth_ * d.step.at(d.slope[k]));
    };
    for (const std::size_t k : d.refreshed) {
      const std::size_t j = k + 1;
      // A pair with one point evaluated keeps its certificate (it bounds the true gaps).
      if (j >= n || d.stamp[j] != d.update_id) continue;
      d.pair_sign[k] = 0.0;
      if (!d.certifiable[k] || !d.certifiable[j] || !(needed(k) || needed(j))) continue;
      const double S = std::max(d.slope[k], d.slope[j]),
                   C = std::max(d.rail_curvature[k], d.rail_curvature[j]);
      const double c1 = d.pair_wheel_slope[k], a = d.pair_a[k], h = d.chi[j] - d.chi[k];
      // The lowest points' distances from the contact's δ over the certificate.
      const double sk = std::abs(d.delta_star[k] - delta_c) + drift(S, C),
                   sj = std::abs(d.delta_star[j] - delta_c) + drift(S, C);
      // Their rail points lie within |a| (ψc + ϑc) |s| of the contact δ's: half the window for
      // that, half for the travel.
      if (a * (psi + theta) * (sk + sj) > 0.5 * window) continue;
      // The parabola vertex against the circle's minimum: |G_δδδ| |s|³ / 6, doubled.
      const double m3 = 2 * a * (2 * dm + theta + S * (psi + theta)) +
                        6 * C * a * a * (psi + theta) * (psi + theta);
      const double vertex_error = m3 * (sk * sk * sk + sj * sj * sj) / 3;
      const double diff = d.value[j] - d.value[k];
      // |ΔD| ≤ h sup|∂_χΔG| + |δ_a − δ_b| sup|∂_δΔG| (header, 3b).
      Conjunction all(d.total_angle, d.total_lateral);
      all.add(std::abs(diff) - 2 * vertex_error - kCertMargin,
              h * tangent(S, c1) + (sk + sj) * a * along_circle(S),
              h * C * (1 + c1) + (sk + sj) * a * C * (psi + theta));
      all.add(kCertAngle, 1.0, 0.0);
      all.add(0.5 * window, 0.0, 1.0);
      d.pair[k] = all.certificate();
      if (d.pair[k].holds({d.total_angle, d.total_lateral})) d.pair_sign[k] = diff > 0 ? 1.0 : -1.0;
    }
    for (const std::size_t k : d.refreshed) {
      d.point[k] = {};
      if (!d.certifiable[k] || !(d.d_chi[k] != 0) || k == 0 || k + 1 >= n || !needed(k)) continue;
      // The pair toward which G_χ points, in that order.
      const std::size_t p = d.d_chi[k] > 0 ? k - 1 : k;
      if (d.pair_sign[p] != (d.d_chi[k] > 0 ? 1.0 : -1.0)) continue;
      // |ΔG_χ| at the grid point and the contact's δ: (1 + S)|Δ(R p_χ)| + C |Δu| |p_χ| for the
      // pose, |G_χδ| ≤ (1 + S)|c_w'| + C |p_χ| |a| (ψc + ϑc) for the contact's δ.
      const double S = d.slope[k], C = d.rail_curvature[k], c1 = std::abs(d.wheel_slope[k]),
                   a = std::abs(d.a[k]);
      Conjunction all(d.total_angle, d.total_lateral);
      all.add(std::abs(d.d_chi[k]) - kCertMargin,
              tangent(S, c1) + (1 + S) * c1 + C * (1 + c1) * a * (psi + theta), C * (1 + c1));
      all.add(kCertAngle, 1.0, 0.0);
      all.add(window, 0.0, 1.0);
      all.add(d.pair[p]);
      d.point[k] = all.certificate();
    }
  }

  // The summary of block b at the running totals, from its points as they are now.
  static void summarise(SideGrid& d, std::size_t b) {
    const double inf = std::numeric_limits<double>::infinity();
    double lowest = inf, slope = 0.0, first = inf, off_rail = inf;
    for (std::size_t k = b * kBlock; k < block_end(d, b); ++k) {
      lowest = std::min(lowest, d.key[k] - d.slope[k] * d.total_lateral);
      slope = std::max(slope, d.slope[k]);
      first = std::min(first, d.at_lateral[k]);
      off_rail = std::min(off_rail, d.off_key[k]);
    }
    Block& s = d.blocks[b];
    s.at_vertical = d.total_vertical;
    s.at_lateral = d.total_lateral;
    s.lowest = lowest - d.total_vertical;
    s.slope = slope;
    s.since_lateral = d.total_lateral - first;
    s.off_rail = off_rail - d.total_lateral;
  }

  // Picks the grid minima below the threshold (lowest kTracked) and polishes them, warm-started
  // from a followed minimum close by.
  void select(SideGrid& d, const ContactState& s, Side side) {
    std::array<Followed, kTracked> next{};
    int count = 0;
    const std::size_t n = d.chi.size();
    const double inf = std::numeric_limits<double>::infinity();
    const double h = n > 1 ? d.chi[1] - d.chi[0] : global_.scan_step;  // grid step
    // A point not evaluated at this step is above the threshold by its bound (update() checks
    // it), so it is no candidate, and as a neighbour its true value is above any candidate's;
    // or it was skipped by its bowl certificate (3b): no candidate, and as a neighbour of an
    // evaluated point the order of the two is certified (complete()).
    const double high = std::numeric_limits<double>::max();
    const auto neighbour = [&](std::size_t k, std::size_t j) {  // the value of j beside k
      if (!skipped(d, j)) return d.value[j];
      const bool higher = j > k ? d.pair_sign[k] > 0 : d.pair_sign[j] < 0;
      return higher ? high : -high;
    };
    d.lowest_value = inf;
    for (const std::size_t k : d.refreshed) {
      const double v = d.value[k];
      if (v < d.lowest_value && std::abs(d.chi[k] - s.chi(side)) > global_.exclusion) {
        d.lowest_value = v;
        d.lowest_point = k;
      }
      if (!(v < options_.track + 2 * growth_ * d.step.at(d.slope[k]))) continue;
      const double before = k > 0 ? neighbour(k, k - 1) : inf,
                   after = k + 1 < n ? neighbour(k, k + 1) : inf;
      // A local minimum of the grid values, or one between grid points that the values do not
      // show: G_χ rises through zero before the next point, or the gap falls toward a neighbour
      // that is off the rail (a shallow valley at the rail's edge).
      const bool value_minimum = v <= before && v < after;
      const bool slope_minimum =
          (d.d_chi[k] < 0 && k + 1 < n && d.d_chi[k + 1] > 0 && v <= after) ||
          (d.d_chi[k] > 0 && k > 0 && d.d_chi[k - 1] < 0 && v < before);
      double start = d.chi[k];
      if (!value_minimum && !slope_minimum) {
        if (after == inf && k + 1 < n)
          start += 0.5 * h;
        else if (before == inf && k > 0)
          start -= 0.5 * h;
        else
          continue;
      }
      if (std::abs(d.chi[k] - s.chi(side)) <= global_.exclusion) continue;
      Followed c;
      c.minimum = {true, start, d.delta_star[k], v};
      c.slope = d.slope[k];
      // Insert into the sorted list of the lowest.
      if (count < kTracked) {
        next[static_cast<std::size_t>(count++)] = c;
      } else if (v < next[kTracked - 1].minimum.gap) {
        next[kTracked - 1] = c;
      } else {
        continue;
      }
      for (int i = count - 1; i > 0 && next[static_cast<std::size_t>(i)].minimum.gap <
                                           next[static_cast<std::size_t>(i - 1)].minimum.gap;
           --i)
        std::swap(next[static_cast<std::size_t>(i)], next[static_cast<std::size_t>(i - 1)]);
    }
    const Pose p = pose_of(s, side);
    for (int i = 0; i < count; ++i) {
      Followed& c = next[static_cast<std::size_t>(i)];
      double chi = c.minimum.chi, delta = c.minimum.delta;
      bool keep = false;
      for (int j = 0; j < d.tracked_count; ++j) {  // warm start from the same minimum
        const Followed& old = d.tracked[static_cast<std::size_t>(j)];
        if (std::abs(old.minimum.chi - chi) <= 1.5 * h) {
          chi = old.minimum.chi;
          delta = old.minimum.delta;
          // Still far from zero by the bound: keep it as polished (event_gap() uses the bound).
          keep = old.minimum.gap - bound(d, old.at, p).at(old.slope) > 0.5 * old.minimum.gap;
          if (keep) c = old;
          break;
        }
      }
      if (keep) continue;
      const TrackedMinimum r = polish(s, side, chi, delta);
      if (r.found) c.minimum = r;
      c.at = p;
    }
    d.tracked = next;
    d.tracked_count = count;
  }

  double lowest_followed(const SideGrid& d, const ContactState& s, Side side) const {
    double best = 1.0;
    for (int i = 0; i < d.tracked_count; ++i) {
      const TrackedMinimum& m = d.tracked[static_cast<std::size_t>(i)].minimum;
      if (m.found && std::abs(m.chi - s.chi(side)) >= global_.exclusion)
        best = std::min(best, m.gap);
    }
    return best;
  }

  const ContactGeometry& g_;
  GlobalCheckOptions global_;
  ContactTrackerOptions options_;
  std::array<SideGrid, 2> sides_{};
  std::array<Table, 2> tables_{};
  long full_scans_ = 0;
  double growth_ = 1.0;
};

}  // namespace wheelset
