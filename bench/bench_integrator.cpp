// Benchmarks of the nonlinear orbit integration (issue target: 100 periods at 1 mm lateral
// amplitude, relative tolerance 1e-10, ≤ 25 ms). S1002/UIC60 at 1:40 (four contact jumps per
// period) and an analytic pair (the paper's polynomials), with and without the jump events; the
// reference configuration that scans the whole wheel after every step; the parts of one step;
// the overhead per step by stage (*_Stages) and CVODE alone (BM_CvodeAlone_*), the floor the
// orbits' cost per step is measured against (issue 15: at most 2.5 ×).
// Each benchmark reports the median of its repetitions (with mean, stddev, cv).
// Run: build/bench/bench_integrator
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>

#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "wheelset/io/csv.hpp"
#include "wheelset/motion/detail/integrator_access.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace {

using namespace wheelset;
using Access = wheelset::detail::KinematicIntegratorAccess;

const std::string kDir = WHEELSET_PROFILE_DIR;

ContactGeometry s1002() {
  const Track track(ProfileCurve::from_points(read_profile_csv(kDir + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(kDir + "/UIC60.csv")), TrackSetup{});
  return symmetric_geometry(find_centred_contact(track));
}

ContactGeometry analytic() {
  return ContactGeometry::local(
      0.46, 0.75, ProfileCurve(TaylorPolynomial{{0, 0.05, -1.5, 4, 30}}, -0.05, 0.05, "wheel"),
      ProfileCurve(TaylorPolynomial{{0, 0.05, -3.5, -20, 400}}, -0.03, 0.03, "rail"));
}

void periods(benchmark::State& state, const ContactGeometry& g, bool jumps, double amplitude, int n,
             bool scan_every_step = false, bool time_stages = false) {
  IntegratorOptions o;
  o.relative_tolerance = 1e-10;
  o.record_trajectory = false;
  o.detect_jumps = jumps;
  o.tracker.every_step = scan_every_step;
  o.time_stages = time_stages;
  KinematicIntegrator it(g, o);
  Orbit last;
  for (auto _ : state) {
    Orbit orbit = it.orbit(amplitude, AmplitudeKind::kLateral, n);
    if (!orbit.ok) state.SkipWithError(orbit.message.c_str());
    benchmark::DoNotOptimize(orbit.period);
    last = std::move(orbit);
  }
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rhs"] = static_cast<double>(last.rhs_evaluations);
  state.counters["jumps"] = static_cast<double>(last.jumps.size());
  state.counters["scans"] = static_cast<double>(last.full_scans);
  // The tracker's grid points evaluated, and skipped by their bowl certificate, per step.
  state.counters["refreshes_per_step"] =
      static_cast<double>(last.grid_refreshes) / static_cast<double>(last.steps);
  state.counters["skips_per_step"] =
      static_cast<double>(last.certified_skips) / static_cast<double>(last.steps);
  if (!time_stages) return;
  // Seconds per step of the last orbit (printed with an SI prefix: 2u is 2 µs): the contact
  // solves and rates of the right-hand sides, the root functions (a contact solve at each step's
  // end and the event values), the tracker's update after each step, and the rest (CVODE's own
  // work and the switches), to set against CVODE alone (BM_CvodeAlone_*, time_per_step).
  const OrbitStages& t = last.stages;
  const double steps = static_cast<double>(last.steps);
  state.counters["rhs_per_step"] = t.right_hand_sides / steps;
  state.counters["roots_per_step"] = t.root_functions / steps;
  state.counters["tracker_per_step"] = t.tracker / steps;
  state.counters["rest_per_step"] =
      (t.total - t.right_hand_sides - t.root_functions - t.tracker) / steps;
  state.counters["total_per_step"] = t.total / steps;
}
void hundred_periods(benchmark::State& state, const ContactGeometry& g, bool jumps) {
  periods(state, g, jumps, 1e-3, 100);
}

void BM_S1002_100Periods(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  hundred_periods(state, g, true);
}
void BM_Analytic_100Periods(benchmark::State& state) {
  static const ContactGeometry g = analytic();
  hundred_periods(state, g, true);
}
void BM_Analytic_100Periods_NoJumpEvents(benchmark::State& state) {
  static const ContactGeometry g = analytic();
  hundred_periods(state, g, false);
}

// The same two orbits with their stages timed (IntegratorOptions::time_stages): the overhead per
// step above CVODE, by stage (the counters *_per_step).
void BM_S1002_100Periods_Stages(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  periods(state, g, true, 1e-3, 100, false, true);
}
void BM_Analytic_100Periods_Stages(benchmark::State& state) {
  static const ContactGeometry g = analytic();
  periods(state, g, true, 1e-3, 100, false, true);
}

// The reference configuration: the whole tracker grid after every step.
void BM_S1002_100Periods_ScanEveryStep(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  periods(state, g, true, 1e-3, 100, true);
}
// Ten periods at 5 mm: the flange-root jumps too (8 per period).
void BM_S1002_10Periods_5mm(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  periods(state, g, true, 5e-3, 10);
}

// The CLI's default backbone (lateral amplitudes 0.5, 1, 2, 3, 4, 5, 6 mm, one period each, one
// integrator: the continuation to each start goes on from the last, continue_to_start()), over
// whole periods (argument 0) or half periods by reversibility (1, IntegratorOptions::
// half_period). The ratio of the two medians is the gain of the half periods.
void BM_S1002_Backbone(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  IntegratorOptions o;
  o.relative_tolerance = 1e-10;
  o.record_trajectory = false;
  o.half_period = state.range(0) != 0;
  long steps = 0, jumps = 0;
  for (auto _ : state) {
    KinematicIntegrator it(g, o);
    steps = jumps = 0;
    for (const double a : {0.5e-3, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3}) {
      const Orbit orbit = it.orbit(a);
      if (!orbit.ok) state.SkipWithError(orbit.message.c_str());
      steps += orbit.steps;
      jumps += static_cast<long>(orbit.jumps.size());
    }
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["jumps"] = static_cast<double>(jumps);
}

// One right-hand side (warm-started contact solve and the rates), as CVODE calls it.
void BM_S1002_RightHandSide(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  KinematicIntegrator it(g);
  const ContactState s = it.start_state(1e-3, AmplitudeKind::kLateral);
  Access::begin(it, s);
  N_Vector y = N_VNew_Serial(3, Access::context(it)), dy = N_VNew_Serial(3, Access::context(it));
  double* u = N_VGetArrayPointer(y);
  u[0] = 1e-4;
  u[2] = 0.0;
  double step = 1e-7;
  for (auto _ : state) {
    u[1] = s.lateral() - step;  // a small move, as between CVODE's stages
    step = -step;
    benchmark::DoNotOptimize(Access::evaluate_rhs(it, 0.0, y, dy));
  }
  N_VDestroy(y);
  N_VDestroy(dy);
}
void BM_S1002_RatesClosedForm(benchmark::State& state) {
  static const ContactGeometry g = s1002();
  const ContactSolver solver(g);
  const ContactState s = solver.solve_at_lateral(-1e-4, 1e-4);
  for (auto _ : state) benchmark::DoNotOptimize(rolling_rates(g, s.yaw, s.roll, s.X));
}

// CVODE alone: the same configuration as KinematicIntegrator (Adams, fixed-point corrector,
// three components, two root functions, rtol 1e-10, atol 1e-14) on a harmonic oscillator of
// amplitude 1 mm, 100 periods, one CVode call per step. A right-hand side that costs nothing:
// what remains is CVODE's own work per step, the floor under every orbit benchmark.
//   Oscillator_100Periods: the period of the analytic pair's orbit (26.864 rad of spin), no
//     restart: the floor under BM_Analytic_100Periods.
//   Oscillator_S1002Period_400Restarts: the period of the S1002/UIC60 orbit at 1 mm (13.324 rad)
//     and CVodeReInit four times a period, as at its 400 contact jumps (after a jump the
//     right-hand side is discontinuous and Adams restarts at order 1): the floor under
//     BM_S1002_100Periods, for an orbit as smooth as a sine and a contact solve that costs
//     nothing.
struct Oscillator {
  static inline double omega = 0.0;  // [1/rad of spin]
  static int rhs(sunrealtype, N_Vector y, N_Vector ydot, void*) {
    const double* u = N_VGetArrayPointer(y);
    double* d = N_VGetArrayPointer(ydot);
    d[0] = -omega * u[1];
    d[1] = omega * u[0];
    d[2] = 0.46 + 1e-3 * u[0] * u[0];
    return 0;
  }
  static int roots(sunrealtype, N_Vector y, sunrealtype* g, void*) {
    g[0] = N_VGetArrayPointer(y)[0];
    g[1] = N_VGetArrayPointer(y)[1];
    return 0;
  }
};
void cvode_alone(benchmark::State& state, double period, int restarts_per_period) {
  Oscillator::omega = 2 * 3.14159265358979323846 / period;
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  N_Vector y = N_VNew_Serial(3, ctx), atol = N_VNew_Serial(3, ctx);
  N_VConst(1e-14, atol);
  N_VGetArrayPointer(atol)[2] = 1e-12;
  void* mem = CVodeCreate(CV_ADAMS, ctx);
  N_VConst(0.0, y);
  CVodeInit(mem, &Oscillator::rhs, 0.0, y);
  CVodeSVtolerances(mem, 1e-10, atol);
  SUNNonlinearSolver nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
  CVodeSetNonlinearSolver(mem, nls);
  CVodeSetMaxNumSteps(mem, 1'000'000);
  CVodeRootInit(mem, 2, &Oscillator::roots);
  const double end = 100 * period;
  // Restarts off the roots (at 0.37 of each interval), so that they do not coincide with them.
  const double every = restarts_per_period > 0 ? period / restarts_per_period : 0.0;
  long steps = 0;
  for (auto _ : state) {
    double* u = N_VGetArrayPointer(y);
    u[0] = 1e-3;
    u[1] = u[2] = 0.0;
    CVodeReInit(mem, 0.0, y);
    double t = 0.0, next = every > 0 ? 0.37 * every : end;
    steps = 0;
    while (t < end) {
      CVodeSetStopTime(mem, next);
      const int flag = CVode(mem, end, y, &t, CV_ONE_STEP);
      if (flag < 0) state.SkipWithError("CVode failed");
      if (flag == CV_TSTOP_RETURN && t < end) {  // (then every > 0)
        long n = 0;
        CVodeGetNumSteps(mem, &n);
        steps += n;
        CVodeReInit(mem, t, y);
        next = std::min(next + every, end);
      }
    }
    long n = 0;
    CVodeGetNumSteps(mem, &n);
    steps += n;
    benchmark::DoNotOptimize(t);
  }
  state.counters["steps"] = static_cast<double>(steps);
  // Seconds per step (printed with an SI prefix: 2u is 2 µs).
  state.counters["time_per_step"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
  CVodeFree(&mem);
  SUNNonlinSolFree(nls);
  N_VDestroy(y);
  N_VDestroy(atol);
  SUNContext_Free(&ctx);
}
void BM_CvodeAlone_Oscillator_100Periods(benchmark::State& state) {
  cvode_alone(state, 26.864, 0);
}
void BM_CvodeAlone_Oscillator_S1002Period_400Restarts(benchmark::State& state) {
  cvode_alone(state, 13.324, 4);
}

// Medians of 5 repetitions (the mean, stddev and cv are printed too).
BENCHMARK(BM_S1002_100Periods)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_S1002_100Periods_ScanEveryStep)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_S1002_10Periods_5mm)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_S1002_Backbone)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_Analytic_100Periods)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_Analytic_100Periods_NoJumpEvents)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_S1002_100Periods_Stages)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_Analytic_100Periods_Stages)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_CvodeAlone_Oscillator_100Periods)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_CvodeAlone_Oscillator_S1002Period_400Restarts)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_S1002_RightHandSide)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_S1002_RatesClosedForm)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
