// wheelset/contact/functions.hpp — contact functions of a rigid rolling wheelset over lateral
// displacement: rolling radii, Δr, contact angles, roll angle, contact positions on wheel and rail,
// the longitudinal contact lead under yaw, and the contact-point jumps.
//
// For each lateral displacement the ten contact equations (eqs. 3–4) are solved with the roll ϑ
// unknown (ContactSolver::solve_at_lateral), continued from the previous point. After each solve
// the whole wheel profile of both sides is checked for a competing contact; where one would
// penetrate, the jump is located by bisection on the old branch (where the competing gap is zero),
// reported, and the table continues on the new branch. No penetrating state enters the table.
// With ContactFunctionOptions::tracked the whole-wheel check between table points is a
// ContactTracker (tracker.hpp) instead, as along an orbit: the same minima below its threshold,
// bounded from point to point, at a fraction of the cost (the replicas of --uncertainty).
//
// Practitioner convention (EN 15302): `lateral` is the displacement toward the RIGHT rail
// (−e2 in the paper's frame), Δr = r_right − r_left; per-side arrays are indexed by index(Side),
// left first (wheelset/side.hpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/jump.hpp"
#include "wheelset/contact/solver.hpp"
#include "wheelset/contact/tracker.hpp"
#include "wheelset/error.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace wheelset {

struct ContactFunctionPoint {
  double lateral = 0.0;                    // y toward the right rail [m]
  double yaw = 0.0;                        // ψ [rad]
  double roll = 0.0;                       // ϑ [rad] (paper's sign: about e1)
  double vertical = 0.0;                   // z of the wheelset centre [m]
  std::array<double, 2> rolling_radius{};  // [m], by index(Side)
  std::array<double, 2> contact_angle{};   // atan of the rail slope at the contact [rad]
  std::array<double, 2> wheel_s{};         // contact on the wheel, s from the taping line [m]
  std::array<double, 2> rail_y{};          // contact on the rail head, rail coordinates [m]
  std::array<double, 2> rail_z{};          // height on the rail head, rail coordinates [m]
  // The contact point in the track frame (conventions: docs/conventions.md): x along the track
  // (forward, e1; the paper's ξ), y toward the RIGHT rail from the track centre line (as
  // `lateral`; the left contact has y < 0), z up, from the height of the centred contact [m].
  std::array<double, 2> track_x{}, track_y{}, track_z{};
  // Longitudinal contact lead: position of the contact along the track relative to the wheel's
  // vertical plane through the axle, −(r − c_w(χ)) sin δ cos ψ [m]; ≈ r tan(contact angle) ψ.
  std::array<double, 2> lead{};
  std::array<double, 2> competing_gap{};  // gap of the nearest competing contact [m]
  std::array<double, 2> competing_s{};    // where it is on the wheel (as wheel_s) [m]
  std::array<bool, 2> flange{};           // contact angle above the flange threshold
  double delta_r = 0.0;                   // r_right − r_left [m]
  double residual = 0.0;                  // max |g_i| of the solve
  ContactState state;                     // the solved state (a warm start for further solves)
};

struct ContactFunctionTable {
  std::vector<ContactFunctionPoint> points;  // sorted by lateral
  std::vector<ContactJump> jumps;            // sorted by lateral
  std::string stopped;                       // why the table ends before ±y_max ("" if complete)
};

// The yaw of a table as a function of the lateral position: ψ(y) = at_zero + per_metre · y, with
// ψ in the paper's sense (about e3 up: positive turns the leading end toward the LEFT rail) and
// y the practitioner lateral (toward the right rail). per_metre = 0 is a constant yaw. The
// Manchester benchmark case A-2.2 (CONTACT's yaw +2.4 mrad per mm) is per_metre = −2.4 rad/m:
// CONTACT's yaw is the negative of ours (docs/conventions.md).
struct YawLaw {
  double at_zero = 0.0;    // [rad]
  double per_metre = 0.0;  // [rad/m]
  double at(double lateral) const { return at_zero + per_metre * lateral; }
};

struct ContactFunctionOptions {
  // A symmetric pair (mirror_symmetric()) at zero yaw: the table's side y < 0 is the mirror
  // image of its side y > 0 (ContactFunctions::mirrored()), not solved again. Off: both solved.
  bool mirror = true;
  double flange_angle = kFlangeContactAngle;  // contact angle that counts as flange contact
  double jump_resolution = 1e-6;              // [m] bisection stops below this
  double penetration_tolerance = 1e-10;       // [m] competing gap below −this is a jump
  double min_jump = 5e-4;  // [m] a smaller move of the contact point is a steep slide, not a jump
  GlobalCheckOptions global;
  // Follow the competing minima from table point to table point with a ContactTracker instead
  // of a whole-wheel check at each point: the same jumps (every minimum that can reach zero
  // within a step is followed), at a fraction of the cost. A point's competing_gap is then the
  // lowest followed minimum's (+infinity where none is within the tracker's threshold).
  bool tracked = false;
};

class ContactFunctions {
 public:
  ContactFunctions(const Track& track, const CentredContact& centred,
                   ContactFunctionOptions options = {})
      : track_(&track), solver_(symmetric_geometry(centred)), options_(options) {}
  // Local profiles alone (the paper's setting, no track): wheel_s is χ and rail_y is γ, the
  // local coordinates from the centred contact.
  explicit ContactFunctions(const ContactGeometry& geometry, ContactFunctionOptions options = {})
      : track_(nullptr), solver_(geometry), options_(options) {}

  const ContactSolver& solver() const { return solver_; }

  // The mirror image (about the track centre) of a state of a symmetric pair at zero yaw: y and
  // the roll change sign and the sides are exchanged; the local coordinates χ, δ, ξ, γ of each
  // contact are unchanged (at zero yaw δ = ξ = 0).
  static ContactState mirrored(const ContactState& s) {
    ContactState m = s;
    m.yaw = -s.yaw;
    m.roll = -s.roll;
    m.X[kLateral] = -s.X[kLateral];
    for (const ContactIndex first : {kChi, kDelta, kXi, kGamma})
      for (const Side side : kBothSides) m.X[slot(first, side)] = s.X[slot(first, opposite(side))];
    return m;
  }

  // Table over lateral ∈ [−y_max, y_max] in steps of `step` at yaw ψ.
  ContactFunctionTable table(double y_max, double step, double yaw = 0.0) const {
    return table(y_max, step, YawLaw{yaw, 0.0});
  }
  // The same with the yaw a function of the lateral position (every solve, the bisections of
  // the jumps too, is at the yaw of its own lateral position).
  ContactFunctionTable table(double y_max, double step, const YawLaw& yaw) const {
    ContactFunctionTable out;
    const ContactState start = solver_.solve_at_lateral(0.0, yaw.at(0.0));
    if (!start.ok())
      throw InputError("contact functions: no contact at the centred position (" +
                       std::string(to_string(start.status)) + ")");
    const int n = static_cast<int>(std::round(y_max / step));
    // A symmetric pair at zero yaw: the side y < 0 is the mirror image of y > 0 (mirrored()),
    // half the solves, unless the table stops early on the side y > 0.
    const bool mirror = options_.mirror && yaw.at_zero == 0.0 && yaw.per_metre == 0.0 &&
                        mirror_symmetric(solver_.geometry());
    std::vector<ContactFunctionPoint> left, mirrored_left;
    std::vector<ContactJump> mirrored_jumps;
    std::optional<ContactTracker> tracker;
    if (options_.tracked) tracker.emplace(solver_.geometry(), options_.global);
    Continuation path{tracker ? &*tracker : nullptr, step};
    for (const int direction : {+1, -1}) {
      if (direction < 0 && mirror && out.stopped.empty()) {
        left = std::move(mirrored_left);
        out.jumps.insert(out.jumps.end(), mirrored_jumps.begin(), mirrored_jumps.end());
        break;
      }
      ContactState state = start;
      std::array<CompetingContact, 2> check{};  // the global check of the accepted state
      path.restart(state);
      for (int k = (direction < 0 ? 1 : 0); k <= n; ++k) {
        const double lateral = direction * k * step;
        std::string why;
        const std::size_t jumps_before = out.jumps.size();
        if (!advance_adaptive(state, check, lateral, yaw, out.jumps, why, 0, path)) {
          out.stopped += (out.stopped.empty() ? "" : "; ") + why;
          break;
        }
        (direction < 0 ? left : out.points).push_back(point(state, lateral, check));
        if (direction < 0 || !mirror) continue;
        if (k > 0) mirrored_left.push_back(point(mirrored(state), -lateral, {check[1], check[0]}));
        for (std::size_t j = jumps_before; j < out.jumps.size(); ++j) {
          ContactJump m = out.jumps[j];
          m.lateral = -m.lateral;
          m.side = opposite(m.side);
          mirrored_jumps.push_back(m);
        }
      }
    }
    out.points.insert(out.points.begin(), left.rbegin(), left.rend());
    std::sort(out.jumps.begin(), out.jumps.end(),
              [](const ContactJump& a, const ContactJump& b) { return a.lateral < b.lateral; });
    return out;
  }

  // The contact state at one pose (lateral y, yaw ψ): continued from the centred position at
  // the constant yaw ψ in steps of at most `step`, so that the contact is on the branch a
  // rolling wheelset reaches (jumps on the way are handled as in table() and returned in
  // `jumps` if given). Throws ComputationError if the contact cannot be continued.
  ContactFunctionPoint at_pose(double lateral, double yaw, double step = 1e-4,
                               std::vector<ContactJump>* jumps = nullptr) const {
    ContactState state = solver_.solve_at_lateral(0.0, yaw);
    if (!state.ok())
      throw ComputationError("contact at y = 0, yaw " + std::to_string(yaw * 1e3) +
                             " mrad: " + to_string(state.status));
    std::vector<ContactJump> passed;
    std::array<CompetingContact, 2> check{};
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(lateral) / step)));
    if (lateral != 0.0)
      for (int k = 1; k <= n; ++k) {
        std::string why;
        if (!advance_adaptive(state, check, lateral * k / n, YawLaw{yaw, 0.0}, passed, why, 0,
                              Continuation{}))
          throw ComputationError("contact at y = " + std::to_string(lateral * 1e3) + " mm, yaw " +
                                 std::to_string(yaw * 1e3) + " mrad: " + why);
      }
    if (jumps != nullptr) *jumps = passed;
    return point(state, lateral);
  }

  // The table point of a solved state at practitioner lateral position `lateral`.
  ContactFunctionPoint point(const ContactState& s, double lateral) const {
    return point(s, lateral, competing_contacts(solver_.geometry(), s, options_.global));
  }
  ContactFunctionPoint point(const ContactState& s, double lateral,
                             const std::array<CompetingContact, 2>& cc) const {
    const auto& g = solver_.geometry();
    ContactFunctionPoint p;
    p.lateral = lateral;
    p.yaw = s.yaw;
    p.roll = s.roll;
    p.vertical = s.vertical();
    p.residual = s.residual;
    p.state = s;
    for (const Side side : kBothSides) {
      const std::size_t k = index(side);
      p.rolling_radius[k] = g.r - g.wheel[k].value(s.chi(side));
      p.contact_angle[k] = std::atan(g.rail[k].derivative(s.gamma(side), 1));
      p.wheel_s[k] = wheel_s(side, s.chi(side));
      const auto rail = rail_yz(side, s.gamma(side));
      p.rail_y[k] = rail[0];
      p.rail_z[k] = rail[1];
      const double sigma = lateral_sign(side);
      p.track_x[k] = s.xi(side);
      p.track_y[k] = -sigma * (g.d + s.gamma(side));
      p.track_z[k] = g.rail[k].value(s.gamma(side));
      p.lead[k] =
          -(g.r - g.wheel[k].value(s.chi(side))) * std::sin(s.delta(side)) * std::cos(s.yaw);
      p.competing_gap[k] = cc[k].gap;
      p.competing_s[k] = cc[k].found ? wheel_s(side, cc[k].chi) : 0.0;
      p.flange[k] = p.contact_angle[k] > options_.flange_angle;
    }
    p.delta_r = p.rolling_radius[1] - p.rolling_radius[0];
    return p;
  }

 private:
  double wheel_s(Side side, double chi) const {
    return solver_.geometry().wheel[index(side)].origin() + chi;
  }
  double rail_y(Side side, double gamma) const { return rail_yz(side, gamma)[0]; }
  std::array<double, 2> rail_yz(Side side, double gamma) const {
    const auto& rail = solver_.geometry().rail[index(side)];
    if (track_ == nullptr) return {gamma, rail.value(gamma)};
    const double q = rail.origin() + gamma;
    return track_->to_rail_coordinates(q, track_->rail().value(q));
  }

  // How a continuation checks for competing contacts at its accepted states: the whole-wheel
  // check (competing_contacts()), or a ContactTracker updated at every state solved, whose
  // bound of the next step is this step's times step / (this step's lateral move), doubled.
  struct Continuation {
    ContactTracker* tracker = nullptr;
    double step = 0.0;  // [m] the table step (the largest move)
    void restart(const ContactState& s) const {
      if (tracker != nullptr) tracker->reset(s);
    }
  };
  std::array<CompetingContact, 2> competing(const ContactState& from, const ContactState& to,
                                            const Continuation& path) const {
    if (path.tracker == nullptr) return competing_contacts(solver_.geometry(), to, options_.global);
    const double moved = std::abs(to.lateral() - from.lateral());
    path.tracker->update(to, std::min(1e6, 2 * path.step / std::max(moved, 1e-12)));
    return path.tracker->competing(to);
  }

  // advance() with step subdivision: where the contact moves fast across the profile (flange
  // root) a full step may be too long for Newton; halve it (from the last good state) up to
  // 10 times.
  bool advance_adaptive(ContactState& state, std::array<CompetingContact, 2>& check, double lateral,
                        const YawLaw& yaw, std::vector<ContactJump>& jumps, std::string& why,
                        int depth, const Continuation& path) const {
    ContactState saved = state;
    const std::size_t jumps_before = jumps.size();
    if (advance(state, check, lateral, yaw, jumps, why, path)) return true;
    if (depth >= 10) return false;
    state = saved;
    path.restart(state);
    jumps.resize(jumps_before);
    const double middle = 0.5 * (-saved.lateral() + lateral);
    return advance_adaptive(state, check, middle, yaw, jumps, why, depth + 1, path) &&
           advance_adaptive(state, check, lateral, yaw, jumps, why, depth + 1, path);
  }

  // Solves at `lateral` from `state`; handles jumps on the way. Two kinds of jump end a branch:
  // (a) another point of the wheel comes into contact (it would penetrate past the jump), and
  // (b) a fold: the contact point slides ever faster until the local minimum of the gap that it
  // follows vanishes (Newton finds no solution past it); the contact then continues at the
  // competing point. Both are located by bisection to jump_resolution. False (with a reason) if
  // the contact cannot be continued.
  // `check` receives the global check of the accepted state.
  bool advance(ContactState& state, std::array<CompetingContact, 2>& check, double lateral,
               const YawLaw& yaw, std::vector<ContactJump>& jumps, std::string& why,
               const Continuation& path) const {
    const auto& g = solver_.geometry();
    for (int round = 0; round < 4; ++round) {
      const ContactState trial = solver_.solve_at_lateral(-lateral, yaw.at(lateral), state);
      std::array<CompetingContact, 2> cc{};
      std::optional<Side> side;
      if (trial.ok()) {
        cc = competing(state, trial, path);
        side = lowest_side(
            cc, [&](const CompetingContact& c) { return c.gap < -options_.penetration_tolerance; });
        if (!side) {
          if (!hopped_a_fold(state, check, trial, lateral, yaw, jumps)) {
            state = trial;
            check = cc;
          } else {
            path.restart(state);  // on the new branch
          }
          return true;
        }
      } else {
        // Possibly a fold: the side whose competing contact is nearest at the last good state
        // (fine scan: near a fold the target is a shallow dent beside the contact's valley).
        const auto before = competing_contacts(g, state, options_.global.fine());
        side =
            lowest_side(before, [](const CompetingContact& c) { return c.found && c.gap < 1e-4; });
        if (!side) {
          why = "no contact beyond y = " + std::to_string(-state.lateral() * 1e3) + " mm (" +
                to_string(trial.status) + ")";
          return false;
        }
      }
      // Bisection between the last good state (lo) and `lateral` (hi, past the jump).
      const Side jumping = *side;
      const std::size_t k = index(jumping);
      double lo = -state.lateral(), hi = lateral;
      ContactState at_lo = state;
      // The competitor's gap at a bisection state: a tracked competitor is followed by Newton
      // from where the tracker found it (the same minimum, however narrow its valley), else the
      // whole-wheel check.
      TrackedMinimum followed{cc[k].found, cc[k].chi, cc[k].delta, cc[k].gap};
      const auto competitor_gap = [&](const ContactState& m) {
        if (path.tracker != nullptr && followed.found) {
          const TrackedMinimum r = path.tracker->polish(m, jumping, followed.chi, followed.delta);
          if (r.found && std::abs(r.chi - m.chi(jumping)) >= options_.global.exclusion) {
            followed = r;
            return r.gap;
          }
        }
        return competing_contacts(g, m, options_.global)[k].gap;
      };
      while (std::abs(hi - lo) > options_.jump_resolution) {
        const double mid = 0.5 * (lo + hi);
        const ContactState m = solver_.solve_at_lateral(-mid, yaw.at(mid), at_lo);
        const bool past = !m.ok() || competitor_gap(m) < 0;
        (past ? hi : lo) = mid;
        if (!past) at_lo = m;
      }
      // The competing point at the end of the old branch, polished, starts the new branch.
      const CompetingContact target = competing_contacts(g, at_lo, options_.global.fine())[k];
      ContactState switched;
      if (target.found) {
        const ContactState guess = jump_guess(g, at_lo, jumping, target);
        switched = solver_.solve_at_lateral(-hi, yaw.at(hi), guess);
        // Just past a fold the new branch can be hard to reach from the old pose: try a little
        // further along.
        for (int extra = 1; !switched.ok() && extra <= 4; ++extra) {
          const double further = hi + (hi - lo) * 10 * extra;
          switched = solver_.solve_at_lateral(-further, yaw.at(further), guess);
        }
      }
      if (!target.found || !switched.ok()) {
        why = "the contact jumps at y = " + std::to_string(0.5 * (lo + hi) * 1e3) +
              " mm but the new branch cannot be solved";
        return false;
      }
      // A contact point that moved less than min_jump across the bisection interval slid steeply
      // (Newton lost it from the warm start, not a discontinuity): continue without a jump.
      if (std::abs(switched.chi(jumping) - at_lo.chi(jumping)) < options_.min_jump) {
        state = switched;
        path.restart(state);
        continue;
      }
      jumps.push_back(make_jump(0.5 * (lo + hi), jumping, at_lo, switched));
      state = switched;  // continue from the new branch toward `lateral`
      path.restart(state);
    }
    why = "more than 4 contact jumps within one step at y = " + std::to_string(lateral * 1e3) +
          " mm: reduce the step";
    return false;
  }

  // The jump of `side` at `lateral` from the contact `from` to `to`.
  ContactJump make_jump(double lateral, Side side, const ContactState& from,
                        const ContactState& to) const {
    ContactJump jump;
    jump.lateral = lateral;
    jump.side = side;
    jump.from_wheel_s = wheel_s(side, from.chi(side));
    jump.to_wheel_s = wheel_s(side, to.chi(side));
    jump.from_rail_y = rail_y(side, from.gamma(side));
    jump.to_rail_y = rail_y(side, to.gamma(side));
    return jump;
  }

  // Newton from the warm start can land beyond a fold on the competing branch when the competing
  // minimum existed only between two table points (a shallow dent that touches and vanishes
  // within the step, as where the S1002 flange root meets the 60E1 gauge corner at 1:20): no
  // penetration is seen at either point, but the contact has moved by more than min_jump. Then
  // the move is bisected to jump_resolution: if it stays above min_jump over that interval it
  // is a jump (reported; `state` is left at the new branch at `lateral`), else it was a steep
  // slide (false: the caller takes `trial`).
  bool hopped_a_fold(ContactState& state, std::array<CompetingContact, 2>& check,
                     const ContactState& trial, double lateral, const YawLaw& yaw,
                     std::vector<ContactJump>& jumps) const {
    std::optional<Side> moved;  // the right side if both moved
    for (const Side sd : kBothSides)
      if (std::abs(trial.chi(sd) - state.chi(sd)) >= options_.min_jump) moved = sd;
    if (!moved) return false;
    const Side side = *moved;
    double lo = -state.lateral(), hi = lateral;
    ContactState at_lo = state, at_hi = trial;
    // Finer than jump_resolution: next to a fold the contact slides as √(y_fold − y), fast
    // enough to move min_jump within a micrometre.
    const double resolution = std::min(options_.jump_resolution, 1e-10);
    while (std::abs(hi - lo) > resolution) {
      const double mid = 0.5 * (lo + hi);
      const ContactState m = solver_.solve_at_lateral(-mid, yaw.at(mid), at_lo);
      if (m.ok() && std::abs(m.chi(side) - at_lo.chi(side)) < options_.min_jump) {
        lo = mid;
        at_lo = m;
      } else {
        hi = mid;
        if (m.ok()) at_hi = m;
      }
    }
    if (std::abs(at_hi.chi(side) - at_lo.chi(side)) < options_.min_jump) return false;
    jumps.push_back(make_jump(0.5 * (lo + hi), side, at_lo, at_hi));
    state = trial;
    check = competing_contacts(solver_.geometry(), trial, options_.global);
    return true;
  }

  const Track* track_;  // null for local profiles
  ContactSolver solver_;
  ContactFunctionOptions options_;
};

}  // namespace wheelset
