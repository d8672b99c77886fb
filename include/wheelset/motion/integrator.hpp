// wheelset/motion/integrator.hpp — the full nonlinear kinematic oscillation (eq. 5) integrated with
// SUNDIALS CVODE, through the contact-point jumps.
//
// The rolling-without-slip rates of eq. (5) (kinematics.hpp) are integrated over the spin angle
// φ = ω t with ω = 1, so "time" is the spin angle [rad] and the frequency ratio Ω/ω = 2π/T. The
// state is (ψ, q, x): yaw, one coordinate of the lateral motion, forward position. Two choices
// of q (IntegratorOptions::coordinate):
//   kLateral (default): q = y, the lateral displacement toward +e2 [m]; the roll ϑ, z and the
//     contact points come from ContactSolver::solve_at_lateral(y, ψ). Robust for real profiles:
//     on S1002/UIC60 (1:20, and within fractions of a millimetre at 1:40) ϑ(y) is nearly flat
//     (nearly conformal contact), so ϑ is a poor coordinate (tiny ϑ changes move y by
//     millimetres), while y(t) is smooth and well scaled.
//   kRoll: q = ϑ, the paper's own coordinates (ψ, ϑ); the contact comes from solve(ψ, ϑ).
// The right-hand side solves the ten contact equations warm-started from the last state (kept in
// the wrapper; a chord iteration, see solve_state(); no heap allocation, tested) and returns
// (ψ̇, q̇, ẋ) per unit ω from the rates of motion/rates.hpp. If Newton fails (or the
// solution is no longer a gap minimum) it returns a recoverable error and CVODE retries with a
// smaller step. Adams–Moulton with fixed-point iteration (the problem is smooth and non-stiff).
//
// Events (CVodeRootInit), see ../shared/docs/model.md ("The full nonlinear motion"):
//   g0 = ψ           turning points of y and ϑ (ϑ̇ is odd in ψ and y is even in ψ): half periods
//                    of an orbit started at ψ = 0;
//   g1 = q           turning points of ψ (ψ̇ is odd in ϑ): half periods of an orbit started at
//                    q = 0 (a yaw amplitude);
//   g2, g3           the competing gap of each side (decreasing through 0): two-point contact,
//                    the contact point jumps. ContactTracker (contact_tracker.hpp) finds the
//                    competing minima of each side on a wheel grid, re-evaluated where a bound
//                    on the pose change says a gap could be small, and follows them inside the
//                    root function by Newton in (χ, δ), so the event function is continuous on a
//                    branch, exact and cheap (the same jumps as a whole-wheel scan after every
//                    step: IntegratorOptions::tracker.every_step, tested);
//   g4, g5           the curvature of the circle-minimum gap at each contact minus a small
//                    margin (ContactTracker::fold_function(), decreasing through 0): a fold, the
//                    branch ends. The margin is needed: past a fold the right-hand side has no
//                    solution, so CVODE never accepts a step beyond a root at zero.
// At a jump or fold the integration stops exactly there, the contact is moved to the competing
// point (jump_guess() and a re-solve at the same state), CVODE is re-initialised and the
// integration continues. Every switch is reported (OrbitJump). By reversibility
// ((ψ, ϑ, t) → (ψ, −ϑ, −t)) the orbit is closed: the return map after one period gives back
// the start to integrator tolerance (Orbit::closure_error).
//
// Orbit start: lateral amplitude A → (ψ = 0, y = A) (a turning point of y and ϑ); yaw amplitude
// A → (ψ = A, y = 0, ϑ = 0). Wavelength L = x(T) − x(0) = ⟨ẋ⟩ T, equivalent conicity
// tan γe = 4π² r d / L².
//
// Where an orbit cannot go on, it ends with ok = false and says why (Orbit::stop, Orbit::message)
// instead of leaving it to CVODE's failure: the contact point reaches the end of a profile's
// domain (a right-hand side that fails off the profile is how CVODE meets it; the last rejected
// state names the profile and the side), or, with IntegratorOptions::jumps_end_orbit, a second
// contact appears (a gap event, or a penetration the tracker finds), or, with
// IntegratorOptions::single_branch (the paper's model: one branch of the contact, no global
// check, no events), the branch ends in a fold.
#pragma once

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wheelset/contact/global_check.hpp"
#include "wheelset/contact/solver.hpp"
#include "wheelset/contact/tracker.hpp"
#include "wheelset/detail/format.hpp"
#include "wheelset/error.hpp"
#include "wheelset/motion/detail/cvode_workspace.hpp"
#include "wheelset/motion/detail/lu_solve.hpp"
#include "wheelset/motion/rates.hpp"

namespace wheelset {

namespace detail {
struct KinematicIntegratorAccess;
}  // namespace detail

enum class OrbitCoordinate {
  kLateral,  // state (ψ, y, x), ϑ from solve_at_lateral (default; robust for real profiles)
  kRoll      // state (ψ, ϑ, x) as in the paper, y from solve
};

enum class AmplitudeKind {
  kLateral,  // amplitude of y [m]; start at ψ = 0, y = A
  kYaw       // amplitude of ψ [rad]; start at ψ = A, y = ϑ = 0
};

struct IntegratorOptions {
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-14;  // [rad or m] per component (x has its own, 1e-12 m)
  OrbitCoordinate coordinate = OrbitCoordinate::kLateral;
  bool record_trajectory = true;  // one sample per internal CVODE step (and every event)
  bool detect_jumps = true;       // competing-gap and gap-curvature events
  double max_time = 1e5;          // [rad of spin] give up after this
  long max_steps = 1'000'000;     // accepted steps per orbit
  double min_step = 1e-10;        // [rad of spin] smaller steps needed: the branch ends there
  int max_order = 0;              // highest Adams order (0: CVODE's default, 12)
  int max_jumps = 100'000;
  double min_jump = 1e-4;     // [m] a smaller move of the contact point is not a switch
  GlobalCheckOptions global;  // competing-contact scan (start, switches, the tracker's grid)
  // The gap events follow the competing minima of each side (contact_tracker.hpp): a grid of the
  // wheel re-evaluated where a gap could be small, a full scan when a bound on the pose change
  // says a minimum could have appeared, and after every switch. A penetration the events missed
  // switches at once and is counted in Orbit::missed_jumps. tracker.every_step = true scans the
  // whole grid after every step (the reference configuration). Read at construction.
  ContactTrackerOptions tracker;
  double start_step = 5e-5;  // [m or rad] continuation step from the centre to the start
  // The paper's model: the contact stays on the branch it starts on (the centred one, continued
  // to the start without the global check), with no gap or fold events (detect_jumps is then
  // off). The orbit ends where the branch does: a fold or the end of a profile (Orbit::stop).
  // Read at construction.
  bool single_branch = false;
  // With the global check on: a second contact (a competing minimum of the gap reaching zero,
  // at the start or along the orbit) or a fold of the branch ends the orbit (ok = false,
  // Orbit::stop) instead of a switch of the branch. For local profile functions, whose far
  // parts are not a profile (the CLI's --local).
  bool jumps_end_orbit = false;
  // Half the integration by reversibility (docs/theory.md, "Half periods"). The motion is
  // reversible under R1: (ψ, x, t) → (−ψ, −x, −t) for any pair (the mirror x → −x of extruded
  // rails and revolved wheels), and for a pair symmetric about the track centre also under
  // R2: (y, ϑ, x, t) → (−y, −ϑ, −x, −t). An orbit that starts on the fixed set of one of them (a
  // lateral amplitude: ψ = 0; a yaw amplitude of a symmetric pair: y = 0) and meets it again is
  // periodic, with twice that time as its period. With half_period a one-period orbit ends
  // there: T = 2 T½ and L = 2 x(T½). The closure is then the mirror check of a symmetric pair
  // (the state at T½ against the start mirrored, y → −y, ϑ → −ϑ, ψ → −ψ: R1 R2 maps the orbit
  // onto itself); NaN for another pair. Not where the first half has a fold (a branch end is not
  // reversible: backwards, the contact would stay on the other branch) or a missed jump: the
  // orbit then runs its full period, as without the option (Orbit::by_reversibility says which).
  bool half_period = false;
  // Time the right-hand sides, the root functions and the tracker's updates (Orbit::stages),
  // for the benchmarks' overhead per step above CVODE. Off by default: the clock costs about
  // 1 % of a step.
  bool time_stages = false;
};

// Where an orbit's time went (IntegratorOptions::time_stages) [s of wall time]: the CVODE
// callbacks and the tracker. The rest of the orbit is CVODE's own work and the switches.
struct OrbitStages {
  double right_hand_sides = 0.0;  // contact solves and rates (eq. 5)
  double root_functions = 0.0;    // contact solves at the step ends and the event values
  double tracker = 0.0;           // the competing minima's updates after each step (track())
  double total = 0.0;             // the whole orbit
};

// Why an orbit ended before it closed, where the integrator can tell (Orbit::stop).
enum class OrbitEnd {
  kNone,           // closed, or a failure Orbit::message describes alone
  kProfileEnd,     // the contact point reached the end of a profile's domain
  kSecondContact,  // a second contact appeared (IntegratorOptions::jumps_end_orbit)
  kBranchEnd,      // the contact branch ends (a fold) and the orbit may not leave it
  kOverlap         // the wheel overlaps its rail where the gap has no minimum on the profiles
};

struct OrbitStop {
  OrbitEnd reason = OrbitEnd::kNone;
  Side side = Side::kLeft;  // the side whose contact ends its branch
  bool on_wheel = true;     // kProfileEnd: the wheel's profile ends (else the rail's)
  bool at_start = false;    // on the way from the centred state to the orbit's start
  double time = 0.0;        // [rad of spin]
  double yaw = 0.0, roll = 0.0, lateral = 0.0;  // the last state on the branch (y toward +e2)
  double chi = 0.0, gamma = 0.0;                // its contact on `side`, local coordinates [m]
  double lower = 0.0, upper = 0.0;  // kProfileEnd, kOverlap: that profile's domain, local [m]
  double competing_chi = 0.0;       // kSecondContact, kOverlap: where the wheel touches again [m]
  double competing_gap = 0.0;       // kSecondContact, kOverlap: its gap there (≤ 0) [m]
};

struct OrbitSample {
  double time = 0.0;                     // spin angle φ = ω t [rad]
  double yaw = 0.0, roll = 0.0;          // ψ, ϑ [rad]
  double x = 0.0, y = 0.0, z = 0.0;      // wheelset centre [m] (y toward +e2)
  std::array<double, 2> chi{}, gamma{};  // contact points, local wheel / rail coordinates [m]
  double yaw_rate = 0.0, roll_rate = 0.0, forward_rate = 0.0;  // ψ̇, ϑ̇, ẋ per unit ω (eq. 5)
};

struct OrbitJump {
  double time = 0.0;        // [rad of spin]
  Side side = Side::kLeft;  // the side whose contact switched
  bool fold = false;  // the branch ended (gap curvature → 0) rather than a two-point contact
  double yaw = 0.0, roll = 0.0, lateral = 0.0;  // pose at the switch (after it)
  double from_chi = 0.0, to_chi = 0.0;          // contact on the wheel, local coordinates [m]
  double from_gamma = 0.0, to_gamma = 0.0;      // contact on the rail, local coordinates [m]
};

struct Orbit {
  bool ok = false;
  std::string message;  // why it failed (empty if ok)
  int periods = 1;
  double period = 0.0;               // T [rad of spin] (mean over `periods`)
  double half_period = 0.0;          // first half period
  double frequency_ratio = 0.0;      // Ω/ω = 2π/T
  double wavelength = 0.0;           // L = (x(end) − x(0)) / periods [m]
  double equivalent_conicity = 0.0;  // tan γe = 4π² r d / L²
  double yaw_amplitude = 0.0, roll_amplitude = 0.0, lateral_amplitude = 0.0;  // max |·|
  // State after the periods minus the start: max(|Δψ|, |Δϑ|) [rad] and |Δy| [m].
  double closure_error = 0.0, closure_lateral = 0.0;
  ContactState start, end;
  std::vector<OrbitSample> trajectory;
  std::vector<OrbitJump> jumps;
  long steps = 0, rhs_evaluations = 0, rhs_failures = 0;
  long full_scans = 0;  // whole-grid scans of the competing-contact tracker
  // The tracker's grid points evaluated after the steps, and those skipped by their bowl
  // certificate (ContactTracker, contact/tracker.hpp), both sides.
  long grid_refreshes = 0, certified_skips = 0;
  // Two-point contacts the events did not see during a step (a competing minimum born and
  // crossed inside it) but the tracker found after it, located inside the step on CVODE's
  // interpolant and switched there: as exact as an event (see track()).
  int located_jumps = 0;
  int missed_jumps = 0;  // penetrations that could not be located inside the step (should be 0)
  OrbitStop stop;        // why it ended without closing (reason kNone if it closed)
  // The largest |χ| and |γ| of the contact points along the orbit (both sides) [m]: how much
  // of the profiles' domains it used.
  double wheel_reach = 0.0, rail_reach = 0.0;
  // Ended after half its period (IntegratorOptions::half_period): `jumps`, the counters and the
  // trajectory are the first half's; the closure is the mirror check (NaN if not symmetric).
  bool by_reversibility = false;
  OrbitStages stages;  // with IntegratorOptions::time_stages (else zeros)
};

struct BackbonePoint {
  double amplitude = 0.0;  // as given (m or rad)
  Orbit orbit;             // without trajectory
};

// CVODE workspace for one contact geometry; one orbit at a time (not thread-safe: one integrator
// per thread).
class KinematicIntegrator {
 public:
  explicit KinematicIntegrator(ContactGeometry geometry, IntegratorOptions options = {},
                               ContactSolverOptions solver_options = {})
      : solver_(std::move(geometry), solver_options),
        options_(options),
        tracker_(solver_.geometry(), options_.global, options_.tracker),
        start_tracker_(solver_.geometry(), options_.global, options_.tracker),
        tolerance_(solver_options.tolerance),
        mirror_symmetric_(mirror_symmetric(solver_.geometry())),
        cvode_(3, &KinematicIntegrator::rhs, this) {
    if (options_.single_branch) options_.detect_jumps = false;  // one branch: no events
    void* mem = cvode_.memory();
    cvode_.check(CVodeSetErrHandlerFn(mem, &KinematicIntegrator::error_handler, this),
                 "CVodeSetErrHandlerFn");
    cvode_.check(CVodeSetMaxNumSteps(mem, options_.max_steps), "CVodeSetMaxNumSteps");
    cvode_.check(CVodeSetMinStep(mem, options_.min_step), "CVodeSetMinStep");
    // CVODE's default step-growth threshold (1.5) is kept: growing from 1.2 halves the steps of
    // smooth orbits but gives error bursts on the S1002 flange face (docs/theory.md).
    if (options_.max_order > 0)
      cvode_.check(CVodeSetMaxOrd(mem, options_.max_order), "CVodeSetMaxOrd");
    set_tolerances();
    const int n_roots = options_.detect_jumps ? 6 : 2;
    cvode_.check(CVodeRootInit(mem, n_roots, &KinematicIntegrator::roots), "CVodeRootInit");
    int direction[6] = {0, 0, -1, -1, -1, -1};
    cvode_.check(CVodeSetRootDirection(mem, direction), "CVodeSetRootDirection");
    cvode_.check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
  }
  KinematicIntegrator(const KinematicIntegrator&) = delete;
  KinematicIntegrator& operator=(const KinematicIntegrator&) = delete;

  const ContactGeometry& geometry() const { return solver_.geometry(); }
  const ContactSolver& solver() const { return solver_; }
  IntegratorOptions& options() { return options_; }

  // Changes the relative tolerance (the absolute one is kept).
  void set_relative_tolerance(double rtol) {
    options_.relative_tolerance = rtol;
    set_tolerances();
  }

  // One orbit (`periods` of them) from a turning point of amplitude `amplitude`.
  Orbit orbit(double amplitude, AmplitudeKind kind = AmplitudeKind::kLateral, int periods = 1) {
    Orbit out;
    out.periods = periods;
    OrbitStop stop;
    const ContactState start = continue_to_start(amplitude, kind, &stop);
    if (stop.reason != OrbitEnd::kNone) {
      out.stop = stop;
      out.message = describe(stop) + " before the orbit's start";
      return out;
    }
    if (!start.ok()) {
      out.message = "no contact at the start (" + std::string(to_string(start.status)) + ")";
      return out;
    }
    run(start, kind == AmplitudeKind::kLateral ? 0 : 1, periods, out);
    return out;
  }

  // The reason of `stop` in words: which side, where on which profile, the lateral position.
  std::string describe(const OrbitStop& stop) const {
    using detail::format_approx;
    using detail::format_mm;
    const std::string side = to_string(stop.side);
    const std::string where =
        " at a lateral displacement of " + format_mm(std::abs(stop.lateral)) + " mm" +
        (stop.lateral == 0.0 ? ""
         : stop.lateral > 0  ? " toward the left rail"
                             : " toward the right rail") +
        (!stop.at_start    ? " (t = " + format_approx(stop.time) + " rad of spin)"
         : stop.yaw != 0.0 ? " and a yaw of " + format_approx(stop.yaw) + " rad"
                           : "");
    switch (stop.reason) {
      case OrbitEnd::kProfileEnd:
        return "the contact point on the " + side + (stop.on_wheel ? " wheel" : " rail") +
               " reaches the end of its profile's domain, " +
               (stop.on_wheel ? "chi = " + format_mm(stop.chi)
                              : "gamma = " + format_mm(stop.gamma)) +
               " mm (the domain: " + format_mm(stop.lower) + " ... " + format_mm(stop.upper) +
               " mm)," + where;
      case OrbitEnd::kSecondContact:
        return "a second contact appears on the " + side +
               " wheel at chi = " + format_mm(stop.competing_chi) + " mm (gap " +
               format_approx(stop.competing_gap * 1e6) +
               " um; the contact is at chi = " + format_mm(stop.chi) + " mm)," + where;
      case OrbitEnd::kBranchEnd:
        return "the contact branch ends on the " + side + " wheel at chi = " + format_mm(stop.chi) +
               " mm, gamma = " + format_mm(stop.gamma) +
               " mm (a fold: beyond it the contact equations have no solution on this branch)," +
               where;
      case OrbitEnd::kOverlap: {
        // Within 1 mm of the rail profile's nearer end: the valley's bottom lies beyond it.
        const double end = std::abs(stop.gamma - stop.lower) < std::abs(stop.gamma - stop.upper)
                               ? stop.lower
                               : stop.upper;
        return "the " + side + " wheel overlaps its rail by " +
               format_approx(-stop.competing_gap * 1e6) +
               " um at chi = " + format_mm(stop.competing_chi) +
               " mm over the rail at gamma = " + format_mm(stop.gamma) +
               " mm, where the gap has no local minimum on the profiles" +
               (std::abs(stop.gamma - end) < 1e-3
                    ? " (the rail, as placed on the track, ends at " + format_mm(end) +
                          " mm: the contact lies beyond it; extend the rail profile there, or "
                          "keep more of its steep part, TrackSetup::max_rail_slope)"
                    : "") +
               " (the contact is at chi = " + format_mm(stop.chi) + " mm)," + where;
      }
      case OrbitEnd::kNone:
        break;
    }
    return "the orbit ended";
  }

  // The backbone: one orbit per amplitude, continued in order; `progress(i, n, orbit)` after each.
  std::vector<BackbonePoint> backbone(
      const std::vector<double>& amplitudes, AmplitudeKind kind = AmplitudeKind::kLateral,
      const std::function<void(std::size_t, std::size_t, const Orbit&)>& progress = {}) {
    std::vector<BackbonePoint> out;
    out.reserve(amplitudes.size());
    const bool record = options_.record_trajectory;
    options_.record_trajectory = false;
    for (std::size_t i = 0; i < amplitudes.size(); ++i) {
      out.push_back({amplitudes[i], orbit(amplitudes[i], kind)});
      if (progress) progress(i, amplitudes.size(), out.back().orbit);
    }
    options_.record_trajectory = record;
    return out;
  }
  // The same with a plain progress indicator: progress(done, total) after each amplitude.
  std::vector<BackbonePoint> backbone(
      const std::vector<double>& amplitudes, AmplitudeKind kind,
      const std::function<void(std::size_t, std::size_t)>& progress) {
    return backbone(amplitudes, kind, [&](std::size_t i, std::size_t n, const Orbit&) {
      if (progress) progress(i + 1, n);
    });
  }

  // The true contact at the start of an orbit: continued from the centred state in small steps,
  // with the global check after each (switching to a competing contact that would penetrate):
  // a ContactTracker along the path, the same minima as a whole-wheel check at each state.
  // Not ContactFunctions' continuation (contact/functions.hpp), although both continue along y
  // with a global check, a jump guess and step halving: the start states, and so every orbit,
  // depend on how this one differs. Here the step (start_step) halves after a failure, down to
  // 1e-4 of it, and doubles back to full after each success (ContactFunctions bisects a failed
  // table step recursively, 10 levels deep, and never grows it); a penetration (below −1e-12 m,
  // not penetration_tolerance) or a failed solve switches branches at the end of the step, from
  // the penetrating state or from the last good one, without locating the jump by bisection,
  // without the min_jump test of a steep slide, the retries further along, the test for a fold
  // hopped between two points (hopped_a_fold) or a record of the jump; a yaw amplitude is
  // continued in ψ at y = 0, which the tables never do. Shared: the choice of the side
  // (lowest_side) and jump_guess.
  // With single_branch, no global check and no competing contact is tried: the branch of the
  // centred contact is continued, and a failure is the end of that branch. With jumps_end_orbit,
  // a penetration found by the global check is not switched to: continue_to_start() reports it.
  ContactState start_state(double amplitude, AmplitudeKind kind) const {
    return continue_to_start(amplitude, kind, nullptr);
  }

 private:
  // start_state(); `stop` (if given) receives why the continuation ended before the start
  // amplitude: the end of a profile, a second contact (jumps_end_orbit), or the end of the
  // branch (single_branch, jumps_end_orbit). Its state is then the last one on the branch.
  ContactState continue_to_start(double amplitude, AmplitudeKind kind, OrbitStop* stop) const {
    const bool one_branch = options_.single_branch;
    const double full = std::copysign(options_.start_step, amplitude);
    ContactPath& path = start_paths_[kind == AmplitudeKind::kLateral ? 0 : 1][amplitude < 0];
    if (!path.continues(amplitude, options_)) path = ContactPath{};  // from the centre
    ContactState s = path.valid ? path.state : solver_.solve_at_lateral(0.0, 0.0);
    double at = path.valid ? path.at : 0.0, step = path.valid ? path.step : full;
    const auto solve_at = [&](double a, const ContactState& guess) {
      return kind == AmplitudeKind::kLateral ? solver_.solve_at_lateral(a, 0.0, guess)
                                             : solver_.solve_at_lateral(0.0, a, guess);
    };
    // The global check along the path: a ContactTracker, as along an orbit (the same minima
    // below its threshold, bounded from state to state), reset at the path's first state and at
    // every switch. Its bound holds over any sequence of states, the rejected trials too; the
    // step at most doubles, so the next step's bound is within 4 times this one's.
    const auto penetrating = [&](const ContactState& st, bool fresh) {
      if (fresh)
        start_tracker_.reset(st);
      else
        start_tracker_.update(st, 4.0);
      return lowest_side(start_tracker_.competing(st),
                         [](const CompetingContact& c) { return c.gap < -1e-12; });
    };
    if (s.ok() && !one_branch) start_tracker_.reset(s);
    while (s.ok() && std::abs(at) < std::abs(amplitude)) {
      const bool last_step = std::abs(amplitude - at) <= std::abs(step);
      if (last_step && std::abs(at) > std::abs(path.at))
        path.keep(amplitude, at, step, s, options_);
      const double a = last_step ? amplitude : at + step;
      ContactState next = solve_at(a, s);
      if (!next.ok() && !one_branch) {
        // A fold (the branch ends) or a step too long where the contact slides fast (flange
        // root): try the nearest competing contact, else halve the step (as
        // contact_functions.hpp does).
        const auto cc = competing_contacts(solver_.geometry(), s, options_.global.fine());
        const std::optional<Side> side =
            lowest_side(cc, [](const CompetingContact& c) { return c.found && c.gap < 1e-4; });
        if (side && !options_.jumps_end_orbit)
          next = solve_at(a, jump_guess(solver_.geometry(), s, *side, cc[index(*side)]));
      }
      if (!next.ok()) {
        if (std::abs(step) < std::abs(full) * 1e-4) {  // give up: report the failure
          const OrbitStop end = branch_end(s, next, 0.0, true);
          if (stop &&
              (end.reason == OrbitEnd::kProfileEnd || one_branch || options_.jumps_end_orbit))
            *stop = end;
          return next;
        }
        step *= 0.5;
        continue;
      }
      // The global check: switch to a competing contact that would penetrate.
      for (int round = 0; round < 4 && next.ok() && !one_branch; ++round) {
        const std::optional<Side> side = penetrating(next, round > 0);
        if (!side) break;
        const auto cc = competing_contacts(solver_.geometry(), next, options_.global.fine());
        if (options_.jumps_end_orbit) {  // no switch: the orbit ends here
          if (stop) *stop = second_contact(next, *side, cc[index(*side)], 0.0, true);
          return next;
        }
        next = solve_at(a, jump_guess(solver_.geometry(), next, *side, cc[index(*side)]));
      }
      if (!next.ok()) {
        if (std::abs(step) < std::abs(full) * 1e-4) return next;
        step *= 0.5;
        continue;
      }
      s = next;
      at = a;
      step = std::min(std::abs(full), 2 * std::abs(step)) * (amplitude < 0 ? -1 : 1);
    }
    return s;
  }

  // The OrbitStop of a branch that ends at the state `last` (the last one solved on it), as the
  // state `failed` beyond it shows: off a profile (kProfileEnd, which profile from `failed`), or
  // a fold (kBranchEnd, the side whose circle-minimum gap curvature is the smaller at `last`).
  OrbitStop branch_end(const ContactState& last, const ContactState& failed, double t,
                       bool at_start) const {
    OrbitStop stop;
    stop.reason = OrbitEnd::kBranchEnd;
    stop.time = t;
    stop.at_start = at_start;
    const auto& g = solver_.geometry();
    bool found = false;
    if (failed.status == ContactStatus::kOffProfile) {
      for (const Side side : kBothSides) {
        const LocalProfile& w = g.wheel[index(side)];
        const LocalProfile& rl = g.rail[index(side)];
        const bool wheel_off = !(failed.chi(side) >= w.lower() && failed.chi(side) <= w.upper());
        const bool rail_off =
            !(failed.gamma(side) >= rl.lower() && failed.gamma(side) <= rl.upper());
        if (!wheel_off && !rail_off) continue;
        stop.reason = OrbitEnd::kProfileEnd;
        stop.side = side;
        stop.on_wheel = wheel_off;
        stop.lower = wheel_off ? w.lower() : rl.lower();
        stop.upper = wheel_off ? w.upper() : rl.upper();
        found = true;
        break;
      }
    }
    if (!found)
      stop.side =
          tracker_.fold_function(last, Side::kLeft) <= tracker_.fold_function(last, Side::kRight)
              ? Side::kLeft
              : Side::kRight;
    stop.yaw = last.yaw;
    stop.roll = last.roll;
    stop.lateral = last.lateral();
    stop.chi = last.chi(stop.side);
    stop.gamma = last.gamma(stop.side);
    return stop;
  }

  // The OrbitStop of a second contact of `side` at the state s (jumps_end_orbit).
  static OrbitStop second_contact(const ContactState& s, Side side, const CompetingContact& c,
                                  double t, bool at_start) {
    OrbitStop stop;
    stop.reason = OrbitEnd::kSecondContact;
    stop.side = side;
    stop.at_start = at_start;
    stop.time = t;
    stop.yaw = s.yaw;
    stop.roll = s.roll;
    stop.lateral = s.lateral();
    stop.chi = s.chi(side);
    stop.gamma = s.gamma(side);
    stop.competing_chi = c.chi;
    stop.competing_gap = c.gap;
    return stop;
  }

  friend struct detail::KinematicIntegratorAccess;  // the test hooks below

  // Test hooks (motion/detail/integrator_access.hpp, for the tests and benchmarks only): the
  // CVODE callbacks on the current branch (the right-hand side must not allocate). `state` is
  // (ψ, q, x); returns CVODE's flag (0, or 1 if the contact cannot be solved). The warm start is
  // the last solved contact, as during an orbit; begin() sets it.
  void begin(const ContactState& s) {
    current_ = s;
    tracker_.reset(s);
  }
  int evaluate_rhs(double t, N_Vector state, N_Vector rates) { return rhs(t, state, rates, this); }
  int evaluate_roots(double t, N_Vector state, double* g) { return roots(t, state, g, this); }
  SUNContext context() const { return cvode_.context(); }

  // The event functions of CVodeRootInit (the top of the file): the two phases, then the gap
  // events of both sides (by index(Side)), then the fold events.
  static constexpr int kPhaseYaw = 0, kPhaseCoordinate = 1;
  static constexpr std::size_t kGapEvent = 2, kFoldEvent = 4;
  // [1/m] The fold event fires when the contact's gap curvature G*'' (fold_function()) falls
  // below this, not at zero: past a fold the contact equations have no solution nearby, so the
  // right-hand side fails there and CVODE never accepts a step on the far side of the root. Near
  // a fold G*'' ∝ √(t_fold − t) (about 100 √rad/m on S1002), so this is ~1e-7 rad of spin early.
  static constexpr double kFoldMargin = 0.05;

  void set_tolerances() {
    double* a = N_VGetArrayPointer(cvode_.absolute_tolerances());
    a[0] = a[1] = options_.absolute_tolerance;
    a[2] = std::max(options_.absolute_tolerance, 1e-12);
    CVodeSVtolerances(cvode_.memory(), options_.relative_tolerance, cvode_.absolute_tolerances());
  }

  double coordinate_of(const ContactState& s) const {
    return options_.coordinate == OrbitCoordinate::kLateral ? s.lateral() : s.roll;
  }
  // The contact at state (ψ, q) warm-started from `guess`. Along a trajectory consecutive calls
  // are close, so a chord iteration (the LU of an earlier Jacobian, refactorised only when the
  // residual stops falling fast) reaches the solver's tolerance with about one factorisation per
  // step instead of one per Newton iteration. It accepts exactly what ContactSolver's Newton
  // accepts (residual below its tolerance, on the profiles, gap minima on both sides) and hands
  // anything else to it (far starts, line search, failures).
  ContactState solve_state(double psi, double q, const ContactState& guess) {
    const bool lateral = options_.coordinate == OrbitCoordinate::kLateral;
    const auto full = [&] {
      return lateral ? solver_.solve_at_lateral(q, psi, guess) : solver_.solve(psi, q, guess);
    };
    ContactState s = guess;
    s.yaw = psi;
    if (lateral)
      s.X[kLateral] = q;
    else
      s.roll = q;
    Vector10<double> F;
    Eigen::Matrix<double, 10, 10> J;
    ContactSolver::Linearisation terms;  // J is formed only for a fresh factorisation
    double previous = std::numeric_limits<double>::infinity();
    std::array<double, 2> curvature{};
    bool refreshed = false;  // a fresh Jacobian after a stale one failed to contract
    const auto apply = [&](const Vector10<double>& step) {  // X −= step (with y given, slot 0 is ϑ)
      s.X -= step;
      if (lateral) {
        s.X[kLateral] = q;
        s.roll -= step[kLateral];
      }
    };
    for (s.iterations = 0; s.iterations < 8; ++s.iterations) {
      solver_.residual(s, F, terms, &curvature);
      s.residual = F.cwiseAbs().maxCoeff();
      if (!std::isfinite(s.residual) || s.residual > 1e-3) return full();  // far
      bool fresh = !chord_valid_ || s.residual > 1e-2 * previous;          // slow: a fresh Jacobian
      if (s.residual >= previous) {
        // Not contracting: the LU is from a state too far away (the contact point has slid
        // since, or the branch has changed). Newton from here with the Jacobian at hand, once.
        if (refreshed) return full();
        refreshed = fresh = true;
      }
      if (s.residual < tolerance_) {
        // One more chord step from the residual at hand: a linear iteration stops just below
        // the tolerance (Newton's last quadratic step lands near rounding), and the rates need
        // the contact far more accurately than 1e-12 at rtol 1e-10 of small amplitudes.
        if (chord_valid_) {
          const Vector10<double> step = chord_.solve(F);
          if (step.allFinite()) apply(step);
        }
        // The gap curvature (a minimum, not a maximum) at the state before that last step: it
        // moved by less than the solver's tolerance.
        s.status = !solver_.on_profiles(s)                  ? ContactStatus::kOffProfile
                   : (curvature[0] > 0 && curvature[1] > 0) ? ContactStatus::kConverged
                                                            : ContactStatus::kNotMinimum;
        return s;
      }
      if (fresh) {
        ContactSolver::jacobian(terms, lateral, J);
        chord_.compute(J);
        chord_valid_ = true;
      }
      previous = s.residual;
      const Vector10<double> step = chord_.solve(F);
      if (!step.allFinite()) return full();
      apply(step);
    }
    return full();
  }
  bool usable(const ContactState& s) const { return s.ok(); }
  // The solve converged to another minimum than the followed contact's (a nearly conformal
  // valley, where the gap is within micrometres over millimetres of the wheel and Newton's
  // steps are long): the contact point moved farther than a continuous branch moves in one
  // trial step. Rejected like a failed solve, so CVODE shortens the step and the jump (an event,
  // or the tracker's located crossing) is found where it happens.
  // The allowance: kBranchJump (at most the scan step), or ten times the move at the contact
  // point's speed over the last plain step (chi_rate_) in the step being tried (the local
  // polynomial models slide the contact tens of millimetres per period).
  bool left_branch(const ContactState& s) const {
    double h = 0.0;
    CVodeGetCurrentStep(cvode_.memory(), &h);
    return left_branch(s, current_, h);
  }
  // The same test of s against the contact `from`, a time h earlier.
  bool left_branch(const ContactState& s, const ContactState& from, double h) const {
    if (!options_.detect_jumps) return false;
    const double jump = std::min(kBranchJump, options_.global.scan_step);
    const double allowed = std::max(jump, 10 * chi_rate_ * std::abs(h));
    for (const Side side : kBothSides) {
      if (!(std::abs(s.chi(side) - from.chi(side)) > allowed)) continue;
      // Left only if the followed minimum still exists next to where it was (a fast slide of
      // the contact along its own branch, or the end of the branch at a fold, polishes onto the
      // new contact or finds nothing).
      const TrackedMinimum m = tracker_.polish(s, side, from.chi(side), from.delta(side));
      if (m.found && std::abs(m.chi - from.chi(side)) < kBranchJump &&
          std::abs(m.chi - s.chi(side)) >= options_.global.exclusion)
        return true;
      if (std::abs(s.chi(side) - from.chi(side)) > kFarJump) return true;
    }
    return false;
  }

  // The contact at the end (t, u) of an accepted step. It is solved from the warm start of the
  // root function or of CVODE's last trial, which in a nearly conformal valley can converge to
  // another minimum than the followed contact, although every trial of the step stayed on the
  // branch (the rhs rejects those that do not). Such a state (left_branch() against the step's
  // start) is solved again by continuation along CVODE's interpolant from the step's start, so
  // that the contact stays on its branch and a jump to the other minimum is found where it
  // happens (an event or a located crossing), not switched back as a missed one (S1002/UIC60
  // with σ = 5 µm, seed 6, 1:40, 6 mm: two such states, at a dent 0.37 mm beside the contact
  // within 2 nm). The state is unchanged where the continuation fails.
  ContactState end_of_step_state(double t_before, double t, double* u, ContactState s) {
    if (!options_.detect_jumps || !s.ok() || !(t > t_before) ||
        !left_branch(s, accepted_, t - t_before))
      return s;
    constexpr int kPieces = 8;
    ContactState followed = accepted_;
    for (int k = 1; k <= kPieces; ++k) {
      const double tau = k == kPieces ? t : t_before + (t - t_before) * k / kPieces;
      if (CVodeGetDky(cvode_.memory(), tau, 0, cvode_.state()) < 0) break;
      const ContactState next = solve_state(u[0], u[1], followed);
      if (!next.ok()) break;
      followed = next;
      if (k == kPieces) return followed;  // u is the state at t again
    }
    CVodeGetDky(cvode_.memory(), t, 0, cvode_.state());
    return s;
  }

  // Adds the wall time of its scope to *total (nothing if total is null).
  class StageClock {
   public:
    explicit StageClock(double* total)
        : total_(total),
          start_(total ? std::chrono::steady_clock::now()
                       : std::chrono::steady_clock::time_point{}) {}
    ~StageClock() {
      if (total_)
        *total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    StageClock(const StageClock&) = delete;
    StageClock& operator=(const StageClock&) = delete;

   private:
    double* total_;
    std::chrono::steady_clock::time_point start_;
  };
  double* stage(double OrbitStages::*member) {
    return options_.time_stages ? &(stages_.*member) : nullptr;
  }

  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<KinematicIntegrator*>(data);
    const StageClock clock(self->stage(&OrbitStages::right_hand_sides));
    const double* u = N_VGetArrayPointer(y);
    double* du = N_VGetArrayPointer(ydot);
    const ContactState s = self->solve_state(u[0], u[1], self->current_);
    const bool left = self->usable(s) && self->left_branch(s);
    if (!self->usable(s) || left) {
      ++self->rhs_failures_;
      self->rejected_left_branch_ = left;
      self->rejected_ = s;  // what lies beyond, if CVODE cannot step past (failure_stop())
      self->rejected_time_ = t;
      return 1;  // recoverable: CVODE retries with a smaller step
    }
    self->current_ = s;
    const Rates<double> r = rolling_rates(self->solver_.geometry(), s.yaw, s.roll, s.X);
    du[0] = r.yaw;
    du[1] = self->options_.coordinate == OrbitCoordinate::kLateral ? r.lateral : r.roll;
    du[2] = r.forward;
    return 0;
  }

  static int roots(sunrealtype, N_Vector y, sunrealtype* g, void* data) {
    auto* self = static_cast<KinematicIntegrator*>(data);
    const StageClock clock(self->stage(&OrbitStages::root_functions));
    const double* u = N_VGetArrayPointer(y);
    g[kPhaseYaw] = u[0];
    g[kPhaseCoordinate] = u[1];
    if (!self->options_.detect_jumps) return 0;
    ContactState s = self->solve_state(u[0], u[1], self->current_);
    self->root_state_ = s;  // the main loop reuses it at the same state
    self->root_key_ = {u[0], u[1]};
    if (!s.ok() && s.status != ContactStatus::kNotMinimum) s = self->current_;
    for (const Side side : kBothSides) {
      g[kGapEvent + index(side)] = self->tracker_.event_gap(s, side);
      g[kFoldEvent + index(side)] = self->tracker_.fold_function(s, side) - kFoldMargin;
    }
    return 0;
  }

  static void error_handler(int code, const char*, const char* function, char* msg, void* data) {
    auto* self = static_cast<KinematicIntegrator*>(data);
    if (code < 0)
      self->last_error_ = std::string(function) + ": " + msg;  // kept for Orbit::message
  }

  // Moves the contact of `side` to its competing point at the state (ψ, q). False if the new
  // branch cannot be solved.
  bool switch_branch(double t, double psi, double q, Side side, bool fold, Orbit& out,
                     const CompetingContact* target_given = nullptr) {
    const ContactState old = [&] {
      ContactState s = solve_state(psi, q, current_);
      return s.ok() || s.status == ContactStatus::kNotMinimum ? s : current_;
    }();
    const auto& g = solver_.geometry();
    const auto distinct = [&](const ContactState& f) {
      return f.ok() && std::abs(f.chi(side) - old.chi(side)) >= options_.min_jump;
    };
    ContactState fresh;
    fresh.status = ContactStatus::kNotConverged;
    if (!fold) {  // two-point contact: the followed minimum that reached zero is the target
      TrackedMinimum m = target_given ? TrackedMinimum{target_given->found, target_given->chi,
                                                       target_given->delta, target_given->gap}
                                      : tracker_.lowest(old, side);
      // Snapped to 1 nm / 1 nrad: the polish converges to ~1e-11 from wherever the tracker last
      // left it, and the new branch should not depend on that rounding (Newton from the snapped
      // guess converges to the same contact, bit for bit).
      m.chi = std::round(m.chi * 1e9) * 1e-9;
      m.delta = std::round(m.delta * 1e9) * 1e-9;
      if (m.found)
        fresh = solve_state(psi, q, jump_guess(g, old, side, {true, m.chi, m.delta, m.gap}));
    }
    if (!distinct(fresh)) {  // a fold, or no followed target: a fine whole-wheel scan
      const CompetingContact target =
          competing_contacts(g, old, options_.global.fine())[index(side)];
      if (target.found) fresh = solve_state(psi, q, jump_guess(g, old, side, target));
    }
    if (fold && !distinct(fresh)) fresh = past_fold(psi, q, old, side);
    if (!distinct(fresh) &&
        !(fold && fresh.ok() && std::abs(fresh.chi(side) - old.chi(side)) >= kFoldJump))
      return false;
    OrbitJump j;
    j.time = t;
    j.side = side;
    j.fold = fold;
    j.yaw = fresh.yaw;
    j.roll = fresh.roll;
    j.lateral = fresh.lateral();
    j.from_chi = old.chi(side);
    j.to_chi = fresh.chi(side);
    j.from_gamma = old.gamma(side);
    j.to_gamma = fresh.gamma(side);
    out.jumps.push_back(j);
    current_ = fresh;
    root_key_[0] = std::numeric_limits<double>::quiet_NaN();  // the cache is on the old branch
    chord_valid_ = false;                                     // and so is the chord's LU
    return true;
  }

  // [m] Past a fold the contact can land on a noise dent next to the merged minimum, closer than
  // min_jump (measured profiles); any distinct minimum ends the branch's failure there.
  static constexpr double kFoldJump = 1e-5;
  // [m] A minimum this far into penetration after a switch at a gap root crossed zero before the
  // root (at a two-point contact the pose does not move, so nothing else can put it there).
  static constexpr double kCascadeDepth = 1e-8;
  // [m] An overlap of wheel and rail without a minimum of the gap this deep stops the orbit
  // (resolve_overlap()).
  static constexpr double kOverlapDepth = 1e-6;
  // [m] A contact point that moves this far in one trial step has left its branch (the grid
  // step of the tracker's scan, finer on smoothed measured profiles: a continuous branch moves
  // far less between the steps).
  static constexpr double kBranchJump = 1e-3;
  // [m] Farther than this in one trial step, a solve has left the branch whatever the polish
  // from the old point finds (the flat flange-root valley of S1002 on 60E1: 4 mm).
  static constexpr double kFarJump = 3e-3;

  // At a fold of `side` (the contact's minimum merges with a maximum and vanishes) with no
  // distinct target further away: past the fold the gap falls from the contact over the
  // vanishing maximum into the valley the contact goes to. Walked along the circle-minimum gap
  // G*(χ) = min_δ G (SideGap::circle()) up to kBranchJump on either side, in
  // kFoldWalk steps near the contact and steps of a tenth of the distance beyond 10 µm (some 60
  // evaluations a side): up to the first maximum (the hump) and down to the bottom beyond it,
  // which is polished. The side whose hump is nearer is the fold's (its maximum is the one merging
  // with the contact). (polish() alone, from beside the contact, takes its 0.5 mm trust steps where
  // the gap is not convex and can end on a slope: on the MiniProf pair at 1:40, 2 mm, 0.52 mm
  // away, with no minimum there.)
  ContactState past_fold(double psi, double q, const ContactState& old, Side side) {
    const auto& g = solver_.geometry();
    const SideGap gap(g, old, side);
    const LocalProfile& wheel = g.wheel[index(side)];
    const auto circle_minimum = [&](double chi) {
      return chi >= wheel.lower() && chi <= wheel.upper() ? gap.circle(chi, old.delta(side)).first
                                                          : std::numeric_limits<double>::infinity();
    };
    const double chi0 = old.chi(side);
    TrackedMinimum best;
    double nearest_hump = std::numeric_limits<double>::infinity();
    for (const double direction : {-1.0, 1.0}) {
      double previous = circle_minimum(chi0), hump = -1.0, bottom = -1.0, distance = 0.0;
      double step = kFoldWalk, bottom_step = kFoldWalk;
      while (distance + step <= kBranchJump) {
        distance += step;
        const double value = circle_minimum(chi0 + direction * distance);
        if (!std::isfinite(value) || (hump < 0 && distance > nearest_hump)) break;  // no nearer
        if (hump < 0 && value < previous) hump = distance - step;  // past the maximum
        if (hump >= 0 && !(value < previous)) break;               // past the bottom
        if (hump >= 0) {
          bottom = distance;
          bottom_step = step;
        }
        previous = value;
        step = std::max(kFoldWalk, 0.1 * distance);  // 1 µm steps near the contact, then 10 %
      }
      if (bottom < 0 || !(hump < nearest_hump)) continue;
      const TrackedMinimum m =
          tracker_.polish(old, side, chi0 + direction * bottom, old.delta(side));
      if (m.found && std::abs(m.chi - (chi0 + direction * bottom)) <= 2 * bottom_step &&
          std::abs(m.chi - chi0) >= kFoldJump) {
        best = m;
        nearest_hump = hump;
      }
    }
    ContactState fresh;
    fresh.status = ContactStatus::kNotConverged;
    if (best.found)  // a fresh Newton: the chord's LU is from the folding branch (singular)
    {
      const ContactState guess = jump_guess(g, old, side, {true, best.chi, best.delta, best.gap});
      fresh = options_.coordinate == OrbitCoordinate::kLateral
                  ? solver_.solve_at_lateral(q, psi, guess)
                  : solver_.solve(psi, q, guess);
    }
    return fresh;
  }
  static constexpr double kFoldWalk = 1e-6;  // [m] past_fold()'s step along the wheel

  void record(double t, const double* u, const ContactState& s, Orbit& out) const {
    out.yaw_amplitude = std::max(out.yaw_amplitude, std::abs(s.yaw));
    out.roll_amplitude = std::max(out.roll_amplitude, std::abs(s.roll));
    out.lateral_amplitude = std::max(out.lateral_amplitude, std::abs(s.lateral()));
    for (const Side side : kBothSides) {
      out.wheel_reach = std::max(out.wheel_reach, std::abs(s.chi(side)));
      out.rail_reach = std::max(out.rail_reach, std::abs(s.gamma(side)));
    }
    if (!options_.record_trajectory) return;
    OrbitSample p;
    p.time = t;
    p.yaw = s.yaw;
    p.roll = s.roll;
    p.x = u[2];
    p.y = s.lateral();
    p.z = s.vertical();
    const Rates<double> r = rolling_rates(solver_.geometry(), s);
    p.yaw_rate = r.yaw;
    p.roll_rate = r.roll;
    p.forward_rate = r.forward;
    for (const Side side : kBothSides) {
      p.chi[index(side)] = s.chi(side);
      p.gamma[index(side)] = s.gamma(side);
    }
    out.trajectory.push_back(p);
  }

  // One orbit from `start`, in three phases: start_orbit() puts CVODE on the event surface of
  // `phase_root`; then one CVODE step at a time, each accepted step either an event (switches of
  // the contact branch, half-period crossings: handle_events()) or a plain step (the tracker:
  // track()); finish() evaluates the period, wavelength and closure.
  // run() times it where IntegratorOptions::time_stages asks (Orbit::stages); run_steps() runs it.
  void run(const ContactState& start, int phase_root, int periods, Orbit& out) {
    stages_ = {};
    {
      const StageClock clock(stage(&OrbitStages::total));
      run_steps(start, phase_root, periods, out);
    }
    out.stages = stages_;
  }
  void run_steps(const ContactState& start, int phase_root, int periods, Orbit& out) {
    double* u = N_VGetArrayPointer(cvode_.state());
    if (!start_orbit(start, phase_root, u, out)) return;
    const int needed = 2 * periods;
    int crossings = 0;
    double t = 0.0, t_before = 0.0;  // the time CVODE returned at, and the one before
    for (long step = 0;; ++step) {
      if (step >= options_.max_steps) {
        out.message = "more than max_steps steps at t = " + std::to_string(t);
        break;
      }
      const int flag = CVode(cvode_.memory(), options_.max_time, cvode_.state(), &t, CV_ONE_STEP);
      if (flag < 0 && fold_at_branch_end(t, u, out)) continue;
      if (flag < 0) {
        out.stop = failure_stop(t);
        out.message =
            out.stop.reason != OrbitEnd::kNone ? describe(out.stop) : failure_message(flag, t, u);
        break;
      }
      // The root function has usually just solved this state from the same warm start.
      ContactState s =
          end_of_step_state(t_before, t, u,
                            options_.detect_jumps && root_key_[0] == u[0] && root_key_[1] == u[1]
                                ? root_state_
                                : solve_state(u[0], u[1], current_));
      if (s.ok()) current_ = s;
      if (flag == CV_ROOT_RETURN) {
        bool half_period = false;
        if (!handle_events(t_before, t, u, phase_root, s, half_period, out)) break;
        if (half_period && t > 0.0) {
          ++crossings;
          if (crossings == 1) out.half_period = t;
          if (crossings == 1 && periods == 1 && reversible_half(phase_root, out)) {
            out.end = s;
            finish_half(out, t, u);
            return;
          }
          if (crossings == needed) {
            out.end = s;
            finish(out, t, u, periods, true);
            return;
          }
        }
      } else {
        const std::size_t jumps = out.jumps.size();
        const bool tracked = [&] {
          const StageClock clock(stage(&OrbitStages::tracker));
          return !(options_.detect_jumps && s.ok()) || track(t_before, t, u, s, out);
        }();
        if (!tracked) {
          finish(out, t, u, periods, false);
          return;
        }
        if (s.ok() && out.jumps.size() == jumps && t > t_before)
          chi_rate_ = std::max(std::abs(s.chi(Side::kLeft) - accepted_.chi(Side::kLeft)),
                               std::abs(s.chi(Side::kRight) - accepted_.chi(Side::kRight))) /
                      (t - t_before);
        record(t, u, s, out);
      }
      if (s.ok()) accepted_ = s;
      t_before = t;
      if (t >= options_.max_time) {
        out.message = "no period within max_time";
        break;
      }
    }
    finish(out, t, u, periods, false);
  }

  // Resets the per-orbit state (an orbit does not depend on the one before) and CVODE at the
  // start, exactly on the event surface of `phase_root`. False (with the message) on failure.
  bool start_orbit(const ContactState& start, int phase_root, double* u, Orbit& out) {
    out.start = start;
    current_ = accepted_ = start;
    chi_rate_ = 0.0;
    root_key_[0] = std::numeric_limits<double>::quiet_NaN();
    chord_valid_ = false;
    rhs_failures_ = 0;
    rejected_time_ = -std::numeric_limits<double>::infinity();
    rejected_left_branch_ = false;
    branch_end_folds_ = 0;
    last_error_.clear();
    u[0] = phase_root == kPhaseYaw ? 0.0 : start.yaw;
    u[1] = phase_root == kPhaseCoordinate ? 0.0 : coordinate_of(start);
    u[2] = 0.0;
    if (CVodeReInit(cvode_.memory(), 0.0, cvode_.state()) < 0) {
      out.message = "CVodeReInit failed";
      return false;
    }
    record(0.0, u, start, out);
    scan_base_ = tracker_.full_scans();
    refresh_base_ = tracker_.refreshes();
    skip_base_ = tracker_.certified_skips();
    tracker_.options().every_step = options_.tracker.every_step;
    if (options_.detect_jumps) tracker_.reset(start);
    return true;
  }

  // CVODE could not step past t, the end of a branch that the fold events did not switch at:
  // - every solve beyond t landed on another minimum (left_branch()): the branch's curvature
  //   falls to zero within CVODE's last, tiny step, and no fold event fired;
  // - or no solve beyond t converged while the contact of a side is within the fold event's
  //   margin (G*'' < kFoldMargin): the event fired earlier and found no valley to move to while
  //   the branch still held its minimum, and the branch folds within CVODE's last step (the
  //   measured MiniProf pair at 1:40, 2 mm: G*'' ∝ √(t_fold − t) is 2e-4 /m at the stop, a
  //   fold some 5e-12 rad ahead; the build before stopped the orbit there).
  // Switched as at a fold event from the state at t, and counted as located (it is bracketed by
  // that step). False if it is neither case, or no distinct branch is found (the failure then
  // stands, with its message).
  bool fold_at_branch_end(double t, double* u, Orbit& out) {
    if (!options_.detect_jumps || options_.jumps_end_orbit || !(rejected_time_ >= t) ||
        ++branch_end_folds_ > 8)
      return false;
    current_ = accepted_;
    CVodeGetDky(cvode_.memory(), t, 0, cvode_.state());
    const auto ends_here = [&](Side side) {
      return rejected_left_branch_
                 ? std::abs(rejected_.chi(side) - accepted_.chi(side)) > kBranchJump
                 : tracker_.fold_function(accepted_, side) < kFoldMargin;
    };
    for (const Side side : kBothSides)
      if (ends_here(side) && switch_branch(t, u[0], u[1], side, true, out)) {
        ++out.located_jumps;
        rejected_left_branch_ = false;
        if (!restart_after_switch(t, u, out)) return false;
        accepted_ = current_;
        record(t, u, current_, out);
        return true;
      }
    return false;
  }

  // Where CVODE could not step past the state at t (accepted_): the right-hand side failed
  // beyond it (rejected_, after t). Off a profile: the contact reached the end of its domain
  // (kProfileEnd). Otherwise, with single_branch, the branch ends there (kBranchEnd: a fold).
  // Anything else: kNone (failure_message() says what CVODE said).
  OrbitStop failure_stop(double t) const {
    if (!(rejected_time_ >= t)) return {};  // the right-hand side did not fail on this step
    const OrbitStop stop = branch_end(accepted_, rejected_, t, false);
    if (stop.reason == OrbitEnd::kProfileEnd || options_.single_branch) return stop;
    return {};
  }

  // Why CVODE stopped with `flag` < 0 at t.
  std::string failure_message(int flag, double t, const double* u) {
    std::string message = "CVODE failed at t = " + std::to_string(t) + " (flag " +
                          std::to_string(flag) + ", " + last_error_ + ")";
    if (flag == CV_REPTD_RHSFUNC_ERR || flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE ||
        flag == CV_FIRST_RHSFUNC_ERR)
      message +=
          "; CVODE cannot step past this point: the contact branch ends here (a fold the "
          "gap-curvature events did not catch, or the contact leaves the profile; contact "
          "at the stop: " +
          std::string(to_string(solve_state(u[0], u[1], current_).status)) + ")";
    return message;
  }

  // At a root of the event functions: switches the branch of every side whose gap or fold event
  // fired (re-initialising CVODE there), records the state, and says whether the phase event of
  // `phase_root` (a half period) fired. False (with the message) if CVODE cannot restart.
  //
  // A switch that leaves another minimum clearly penetrating (settle() switches again at once)
  // means that minimum crossed zero earlier in the step, unfollowed (born inside it): switching
  // at the root would be late. The root's switch is then undone and that crossing located on the
  // interpolant in [t_before, t] (located_cascade()); where it cannot be, the late switch stands
  // and is counted in Orbit::missed_jumps.
  bool handle_events(double t_before, double& t, double* u, int phase_root, ContactState& s,
                     bool& half_period, Orbit& out) {
    int info[6] = {0, 0, 0, 0, 0, 0};
    CVodeGetRootInfo(cvode_.memory(), info);
    const ContactState before = current_;
    const std::size_t jumps_before = out.jumps.size();
    bool ended = false;  // jumps_end_orbit: the orbit stops at a second contact
    const auto switch_fired = [&] {
      bool switched = false;
      for (const Side side : kBothSides) {
        if (!options_.detect_jumps) break;
        const bool gap = info[kGapEvent + index(side)] != 0,
                   fold = info[kFoldEvent + index(side)] != 0;
        if (!gap && !fold) continue;
        if (options_.jumps_end_orbit) {
          if (end_instead_of_switch(t, u, side, !gap, out)) {
            ended = true;
            return false;
          }
          continue;
        }
        if (static_cast<int>(out.jumps.size()) >= options_.max_jumps ||
            !switch_branch(t, u[0], u[1], side, !gap, out)) {
          // A competing minimum touches, or the gap curvature is merely small (a nearly
          // conformal contact), but there is no distinct branch to move to: go on. A true end
          // of the branch stops CVODE later, with its message.
          continue;
        }
        switched = true;
      }
      return switched;
    };
    const bool fold_fired = info[kFoldEvent] != 0 || info[kFoldEvent + 1] != 0;
    const bool switched = switch_fired();
    if (ended) return false;
    if (switched) {
      // After a fold the pose jumps, and a cascade at the same instant is the true one.
      if (settle(t, u, out) < -kCascadeDepth && !fold_fired) {
        out.jumps.resize(jumps_before);  // undone: the cascade's minimum came first
        current_ = before;
        root_key_[0] = std::numeric_limits<double>::quiet_NaN();
        chord_valid_ = false;
        if (located_cascade(t_before, t, u, s, out)) return true;
        switch_fired();  // not located: the late switch, counted
        settle(t, u, out);
        ++out.missed_jumps;
      }
      s = current_;
      count_work(out);
      if (CVodeReInit(cvode_.memory(), t, cvode_.state()) < 0) {
        out.message = "CVodeReInit failed after a jump";
        return false;
      }
    }
    record(t, u, s, out);
    half_period = info[phase_root] != 0;
    return true;
  }

  // The crossing, in [t_before, t], of the minimum that penetrates at the state s of the root at
  // t (found by a full scan there), located and switched as in track(). True if so (t, u and s
  // are then where the orbit goes on; the root is found again after the restart if still ahead).
  bool located_cascade(double t_before, double& t, double* u, ContactState& s, Orbit& out) {
    tracker_.reset(s);
    double t_cross = t;
    std::optional<Side> first;
    for (const Side side : kBothSides) {
      const TrackedMinimum m = tracker_.lowest(s, side);
      double when = t;
      if (m.found && m.gap < -kCascadeDepth && locate_crossing(t_before, t, s, side, when) &&
          when < t_cross) {
        t_cross = when;
        first = side;
      }
    }
    CVodeGetDky(cvode_.memory(), first ? t_cross : t, 0, cvode_.state());
    if (!first) return false;
    const ContactState at = solve_state(u[0], u[1], s);
    if (at.ok()) current_ = at;
    if (!switch_branch(t_cross, u[0], u[1], *first, false, out)) {
      CVodeGetDky(cvode_.memory(), t, 0, cvode_.state());
      current_ = s;
      return false;
    }
    t = t_cross;
    ++out.located_jumps;
    restart_after_switch(t, u, out);
    s = current_;
    record(t, u, s, out);
    return true;
  }

  // After an accepted step from t_before to t: update the followed minima. A minimum that
  // already penetrates was born and crossed zero inside the step, before the events followed it.
  // Its gap is continuous in time along CVODE's interpolant (the state between steps, at the
  // integration's own accuracy), positive at t_before and negative at t: the crossing is found
  // there by Illinois regula falsi (to 1e-13 m), the state is moved back to it and the branch
  // switched as at an event (Orbit::located_jumps). Only a minimum that cannot be bracketed so
  // switches at t itself (Orbit::missed_jumps). On return t, u and s are where the orbit goes on.
  bool track(double t_before, double& t, double* u, ContactState& s, Orbit& out) {
    double h_last = 0.0, h_next = 0.0;
    CVodeGetLastStep(cvode_.memory(), &h_last);
    CVodeGetCurrentStep(cvode_.memory(), &h_next);
    const std::array<double, 2> lowest = tracker_.update(s, h_last > 0 ? h_next / h_last : 1.0);
    // A followed minimum whose polish did not converge (ContactTracker::polish() stops after
    // its iterations) can report a penetration where polishing it again finds no minimum: no
    // jump, but perhaps an overlap without a minimum (resolve_overlap()).
    const auto penetrating = [&](Side side) {
      return lowest[index(side)] < -1e-9 && tracker_.lowest(s, side).gap < -1e-9;
    };
    const std::array<bool, 2> penetrates{penetrating(Side::kLeft), penetrating(Side::kRight)};
    if (!penetrates[0] && !penetrates[1]) return resolve_overlap(t, u, s, out);  // the usual step
    const ContactState end = s;
    const double t_end = t;
    if (options_.jumps_end_orbit) {  // no switch: the orbit ends where the gap reached zero
      const Side side = penetrates[0] ? Side::kLeft : Side::kRight;
      double when = t_end;
      if (locate_crossing(t_before, t_end, end, side, when)) {
        CVodeGetDky(cvode_.memory(), when, 0, cvode_.state());
        t = when;
        const ContactState at = solve_state(u[0], u[1], end);
        if (at.ok()) current_ = at;
      } else {
        CVodeGetDky(cvode_.memory(), t_end, 0, cvode_.state());
        current_ = end;
      }
      s = current_;
      end_at_penetration(t, u, side, out);
      return false;
    }
    // The earliest crossing of the sides that penetrate; the other side, if it still
    // penetrates after the switch, is found again after the next step.
    double t_cross = t_end;
    bool located = false;
    Side located_side = Side::kLeft;
    for (const Side side : kBothSides) {
      if (!penetrates[index(side)]) continue;
      double when = t_end;
      if (locate_crossing(t_before, t_end, end, side, when) && (!located || when < t_cross)) {
        located = true;
        t_cross = when;
        located_side = side;
      }
    }
    const auto restart = [&] {
      restart_after_switch(t, u, out);
      s = current_;
    };
    if (located) {
      CVodeGetDky(cvode_.memory(), t_cross, 0, cvode_.state());  // u = the state at t_cross
      t = t_cross;
      const ContactState at = solve_state(u[0], u[1], end);
      if (at.ok()) current_ = at;
      if (switch_branch(t, u[0], u[1], located_side, false, out)) {
        ++out.located_jumps;
        restart();
        return true;
      }
      t = t_end;  // no distinct branch at the crossing after all: back to the end of the step
    }
    // Not located: switch at the end of the step (late, counted).
    CVodeGetDky(cvode_.memory(), t_end, 0, cvode_.state());
    current_ = end;
    bool switched = false;
    for (const Side side : kBothSides) {
      if (!penetrates[index(side)]) continue;
      ++out.missed_jumps;
      if (!switch_branch(t, u[0], u[1], side, false, out)) {
        out.message = "the tracker found penetration on side " + std::to_string(index(side)) +
                      " at t = " + std::to_string(t) + " and the new branch cannot be solved";
        return false;
      }
      switched = true;
    }
    if (switched) restart();
    return true;
  }

  // After a step at whose end (t, u, state s) no followed minimum penetrates: does the wheel
  // overlap its rail elsewhere by more than kOverlapDepth (ContactTracker::overlap())? Where the
  // fine whole-wheel check finds a penetrating minimum there with a contact branch to switch to,
  // it is a valley narrower than the tracker's grid (the noise of an unsmoothed measured
  // profile): switched to at the step's end and counted in Orbit::missed_jumps (with
  // jumps_end_orbit, the second contact ends the orbit). Where there is none, the gap has no
  // minimum on the profiles (its valley's bottom lies beyond the rail profile's end, where the
  // scan sees the end as a minimum): the orbit stops there (OrbitEnd::kOverlap, with the
  // message) rather than go on with the wheel inside the rail.
  // False if the orbit stops; on return t, u and s are where it goes on.
  bool resolve_overlap(double t, double* u, ContactState& s, Orbit& out) {
    for (const Side side : kBothSides) {
      const TrackedMinimum m = tracker_.overlap(s, side, kOverlapDepth);
      if (!m.found) continue;
      const ContactGeometry& g = solver_.geometry();
      const CompetingContact valley = competing_contacts(g, s, options_.global.fine())[index(side)];
      if (valley.found && valley.gap < -1e-9 &&
          switch_branch(t, u[0], u[1], side, false, out, &valley)) {
        if (options_.jumps_end_orbit) {  // a second contact ends the orbit
          out.jumps.pop_back();
          out.stop = second_contact(s, side, valley, t, false);
          out.message = describe(out.stop);
          return false;
        }
        ++out.missed_jumps;
        restart_after_switch(t, u, out);
        s = current_;
        return true;
      }
      const ContactState at = jump_guess(g, s, side, {true, m.chi, m.delta, m.gap});
      out.stop = second_contact(s, side, {true, m.chi, m.delta, m.gap}, t, false);
      out.stop.reason = OrbitEnd::kOverlap;
      out.stop.gamma = at.gamma(side);
      out.stop.lower = g.rail[index(side)].lower();
      out.stop.upper = g.rail[index(side)].upper();
      out.message = describe(out.stop);
      return false;
    }
    return true;
  }

  // The time in [t_before, t] where the lowest followed minimum of `side` (penetrating at the
  // state `end` at t) crosses zero, on CVODE's interpolant. False if it cannot be bracketed:
  // no such minimum, it does not polish all the way back, or it already penetrated at t_before.
  // Uses the state vector as scratch (the caller sets it afterwards).
  bool locate_crossing(double t_before, double t, const ContactState& end, Side side,
                       double& when) {
    const TrackedMinimum target = tracker_.lowest(end, side);
    if (!target.found || !(target.gap < 0) || !(t > t_before)) return false;
    const double* u = N_VGetArrayPointer(cvode_.state());
    ContactState guess = end;
    TrackedMinimum followed = target;
    // The polished gap of the minimum at time tau on the interpolant (NaN if it is lost).
    const auto gap_at = [&](double tau) {
      if (CVodeGetDky(cvode_.memory(), tau, 0, cvode_.state()) < 0)
        return std::numeric_limits<double>::quiet_NaN();
      const ContactState st = solve_state(u[0], u[1], guess);
      if (!st.ok()) return std::numeric_limits<double>::quiet_NaN();
      const TrackedMinimum m = tracker_.polish(st, side, followed.chi, followed.delta);
      if (!m.found || std::abs(m.chi - st.chi(side)) < options_.global.exclusion ||
          std::abs(m.chi - followed.chi) > 1e-3)
        return std::numeric_limits<double>::quiet_NaN();
      guess = st;
      followed = m;
      return m.gap;
    };
    // Walk back from the end of the step to its start, so the minimum is followed continuously.
    double b = t, fb = target.gap, a = t_before, fa = std::numeric_limits<double>::quiet_NaN();
    for (int k = 1; k <= 8; ++k) {
      const double tau = t - (t - t_before) * k / 8.0;
      const double f = gap_at(tau);
      if (!std::isfinite(f)) return false;
      if (f > 0) {
        a = tau;
        fa = f;
        break;
      }
      b = tau;
      fb = f;
    }
    if (!(fa > 0)) return false;
    // Illinois regula falsi on [a, b] (fa > 0 > fb), following the minimum from b's side.
    int kept = 0;  // which end stayed twice in a row
    for (int it = 0; it < 60 && b - a > 1e-14 * std::max(1.0, std::abs(t)); ++it) {
      const double c = std::clamp(b - fb * (b - a) / (fb - fa), a, b);
      const double fc = gap_at(c);
      if (!std::isfinite(fc)) return false;
      if (std::abs(fc) < 1e-13) {
        b = c;
        break;
      }
      if (fc > 0) {
        a = c;
        fa = fc;
        if (kept == -1) fb *= 0.5;
        kept = -1;
      } else {
        b = c;
        fb = fc;
        if (kept == 1) fa *= 0.5;
        kept = 1;
      }
    }
    when = b;  // on the penetrating side of the crossing, within 1e-13 m of it
    return true;
  }

  // jumps_end_orbit, at a gap or fold event of `side` at (t, u): where switch_branch() would
  // move the contact to another branch, the orbit ends instead (true, with Orbit::stop and the
  // message). False where it would not (no distinct branch: the orbit goes on).
  bool end_instead_of_switch(double t, const double* u, Side side, bool fold, Orbit& out) {
    if (!switch_branch(t, u[0], u[1], side, fold, out)) return false;
    const OrbitJump j = out.jumps.back();
    out.jumps.pop_back();
    OrbitStop& stop = out.stop;
    stop.reason = fold ? OrbitEnd::kBranchEnd : OrbitEnd::kSecondContact;
    stop.side = side;
    stop.time = t;
    stop.yaw = j.yaw;
    stop.roll = j.roll;
    stop.lateral = j.lateral;
    stop.chi = j.from_chi;
    stop.gamma = j.from_gamma;
    stop.competing_chi = j.to_chi;
    stop.competing_gap = 0.0;  // an event: the gap is zero there
    out.message = describe(stop);
    return true;
  }

  // jumps_end_orbit, after a step at whose end (t, u) the wheel of `side` penetrates its rail
  // away from the contact: the orbit ends there (Orbit::stop and the message).
  void end_at_penetration(double t, const double* u, Side side, Orbit& out) {
    ContactState s = solve_state(u[0], u[1], current_);
    if (!s.ok()) s = current_;
    TrackedMinimum m = tracker_.lowest(s, side);
    if (!m.found) {
      const CompetingContact c =
          competing_contacts(solver_.geometry(), s, options_.global.fine())[index(side)];
      m = {c.found, c.chi, c.delta, c.gap};
    }
    out.stop = second_contact(s, side, {m.found, m.chi, m.delta, m.gap}, t, false);
    out.message = describe(out.stop);
  }

  // After a switch at (t, u): a new contact moves the wheelset (z and the roll or the lateral
  // position change at the given (ψ, q)), which can bring a third minimum into penetration on
  // either side. Such a cascade belongs to the same instant: switch again (a few rounds) until
  // no followed minimum penetrates, then the tracker starts from the settled state.
  double settle(double t, const double* u, Orbit& out) {
    double deepest_switched = 0.0;
    for (int round = 0; round < 4; ++round) {
      tracker_.reset(current_);
      std::optional<Side> deepest;
      double gap = -1e-9;
      for (const Side side : kBothSides) {
        const TrackedMinimum m = tracker_.lowest(current_, side);
        if (m.found && m.gap < gap) {
          gap = m.gap;
          deepest = side;
        }
      }
      if (!deepest || !switch_branch(t, u[0], u[1], *deepest, false, out)) return deepest_switched;
      deepest_switched = std::min(deepest_switched, gap);
    }
    tracker_.reset(current_);
    return deepest_switched;
  }

  // After a switch of the branch at (t, u), located or not: the cascade it may bring
  // (settle()), CVODE's counters so far, and CVODE restarted there. False if it cannot restart.
  bool restart_after_switch(double t, const double* u, Orbit& out) {
    settle(t, u, out);
    count_work(out);
    return CVodeReInit(cvode_.memory(), t, cvode_.state()) >= 0;
  }

  // Adds CVODE's counters (since the last (re)initialisation) to the orbit's.
  void count_work(Orbit& out) const {
    long steps = 0, nfe = 0;
    CVodeGetNumSteps(cvode_.memory(), &steps);
    CVodeGetNumRhsEvals(cvode_.memory(), &nfe);
    out.steps += steps;
    out.rhs_evaluations += nfe;
  }

  void finish(Orbit& out, double t, const double* u, int periods, bool ok) {
    count_work(out);
    out.full_scans = tracker_.full_scans() - scan_base_;
    out.grid_refreshes = tracker_.refreshes() - refresh_base_;
    out.certified_skips = tracker_.certified_skips() - skip_base_;
    out.rhs_failures = rhs_failures_;
    out.ok = ok;
    if (!ok) return;
    const auto& g = solver_.geometry();
    out.period = t / periods;
    out.frequency_ratio = 2.0 * std::numbers::pi / out.period;
    out.wavelength = u[2] / periods;
    out.equivalent_conicity =
        4.0 * std::numbers::pi * std::numbers::pi * g.r * g.d / (out.wavelength * out.wavelength);
    out.closure_error =
        std::max(std::abs(out.end.yaw - out.start.yaw), std::abs(out.end.roll - out.start.roll));
    out.closure_lateral = std::abs(out.end.lateral() - out.start.lateral());
  }

  // The continuation from the centre to an orbit's start (continue_to_start()) follows the same
  // path for every amplitude of one kind and sign. Its loop state before the first shortened
  // step is kept, and a larger amplitude goes on from there: the same steps and solves as from
  // the centre, so the same start, bit for bit, whatever orbits came before.
  struct ContactPath {
    bool valid = false;
    double amplitude = 0.0;       // the amplitude whose continuation left this state
    double at = 0.0, step = 0.0;  // the loop state: position reached and next step
    ContactState state;           // the contact at `at`
    double start_step = 0.0;      // the options the path depends on
    bool single_branch = false, jumps_end_orbit = false;
    GlobalCheckOptions global;
    bool continues(double a, const IntegratorOptions& o) const {
      return valid && std::abs(a) >= std::abs(amplitude) && start_step == o.start_step &&
             single_branch == o.single_branch && jumps_end_orbit == o.jumps_end_orbit &&
             global == o.global;
    }
    void keep(double a, double at_now, double step_now, const ContactState& s,
              const IntegratorOptions& o) {
      *this = {true,    a, at_now, step_now, s, o.start_step, o.single_branch, o.jumps_end_orbit,
               o.global};
    }
  };
  mutable std::array<std::array<ContactPath, 2>, 2> start_paths_{};  // [kind][amplitude < 0]

  // Whether an orbit of `phase_root` may end at its first half period (IntegratorOptions::
  // half_period): a lateral start (R1, any pair) or a yaw start of a symmetric pair (R2), with
  // no fold and no missed jump so far.
  bool reversible_half(int phase_root, const Orbit& out) const {
    if (!options_.half_period || out.missed_jumps > 0) return false;
    if (phase_root != kPhaseYaw && !mirror_symmetric_) return false;
    return std::none_of(out.jumps.begin(), out.jumps.end(),
                        [](const OrbitJump& j) { return j.fold; });
  }

  // finish() of an orbit ended at its first half period t (reversible_half()).
  void finish_half(Orbit& out, double t, const double* u) {
    finish(out, 2.0 * t, u, 1, true);
    out.by_reversibility = true;
    out.wavelength = 2.0 * u[2];
    out.equivalent_conicity = 4.0 * std::numbers::pi * std::numbers::pi * geometry().r *
                              geometry().d / (out.wavelength * out.wavelength);
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    out.closure_error = mirror_symmetric_ ? std::max(std::abs(out.end.yaw + out.start.yaw),
                                                     std::abs(out.end.roll + out.start.roll))
                                          : kNaN;
    out.closure_lateral =
        mirror_symmetric_ ? std::abs(out.end.lateral() + out.start.lateral()) : kNaN;
  }

  ContactSolver solver_;
  IntegratorOptions options_;
  ContactTracker tracker_;                // competing minima of both sides (the gap events)
  mutable ContactTracker start_tracker_;  // the same along the start path (continue_to_start)
  double tolerance_;                      // the contact solver's
  bool mirror_symmetric_;                 // both sides' profiles alike (mirror_symmetric())
  detail::CvodeWorkspace cvode_;          // owns every CVODE resource
  ContactState current_;                  // warm start of every contact solve (the current branch)
  long rhs_failures_ = 0;
  long scan_base_ = 0;                     // tracker_.full_scans() at the start of the orbit
  long refresh_base_ = 0, skip_base_ = 0;  // refreshes(), certified_skips() then
  OrbitStages stages_;                     // this orbit's, with options_.time_stages
  detail::LuFactors<10> chord_;            // solve_state()'s LU
  bool chord_valid_ = false;
  ContactState root_state_;  // the last contact solved by the root function, at (ψ, q) =
  std::array<double, 2> root_key_{std::numeric_limits<double>::quiet_NaN(), 0.0};
  ContactState accepted_;  // the contact at the last step CVODE accepted
  double chi_rate_ = 0.0;  // [m/rad] the contact points' speed over the last plain step
  ContactState rejected_;  // the last contact the right-hand side could not use, at
  double rejected_time_ = -std::numeric_limits<double>::infinity();
  bool rejected_left_branch_ = false;  // the last rejection was left_branch()'s
  int branch_end_folds_ = 0;           // fold_at_branch_end() switches in this orbit
  std::string last_error_;
};

}  // namespace wheelset
