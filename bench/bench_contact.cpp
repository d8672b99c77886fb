// Benchmarks of the contact (issue targets: warm-started pose solve ≤ 1 µs; a contact-function
// table of 2001 lateral positions with global checks ≤ 20 ms).
// Run: build/bench/bench_contact --benchmark_repetitions=10 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <string>

#include "wheelset/contact/functions.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/io/csv.hpp"

namespace {

using namespace wheelset;

const std::string kDir = WHEELSET_PROFILE_DIR;

struct S1002Setup {
  Track track{ProfileCurve::from_points(read_profile_csv(kDir + "/S1002.csv")),
              ProfileCurve::from_points(read_profile_csv(kDir + "/UIC60.csv")), TrackSetup{}};
  CentredContact centred = find_centred_contact(track);
};
const S1002Setup& s1002() {
  static const S1002Setup s;
  return s;
}

ContactGeometry analytic() {
  return ContactGeometry::local(
      0.46, 0.75, ProfileCurve(TaylorPolynomial{{0, 0.05, -1.5, 4, 30}}, -0.05, 0.05, "wheel"),
      ProfileCurve(TaylorPolynomial{{0, 0.05, -3.5, -20, 400}}, -0.03, 0.03, "rail"));
}

// Warm start from the solution at a neighbouring pose (as along an orbit: Δψ = 1e-6 rad).
void pose_solve(benchmark::State& state, const ContactGeometry& g, double roll) {
  const ContactSolver solver(g);
  ContactState previous = solver.solve(1e-3, roll);
  double yaw = 1e-3;
  for (auto _ : state) {
    yaw = yaw > 2e-3 ? 1e-3 : yaw + 1e-6;
    const ContactState s = solver.solve(yaw, roll, previous);
    benchmark::DoNotOptimize(s.X);
    previous = s;
  }
}
void BM_PoseSolveWarmS1002(benchmark::State& state) {
  pose_solve(state, symmetric_geometry(s1002().centred), 2e-6);
}
BENCHMARK(BM_PoseSolveWarmS1002);
void BM_PoseSolveWarmAnalytic(benchmark::State& state) {
  pose_solve(state, analytic(), 2e-5);
}
BENCHMARK(BM_PoseSolveWarmAnalytic);

void BM_ResidualAndJacobianS1002(benchmark::State& state) {
  const ContactSolver solver(symmetric_geometry(s1002().centred));
  const ContactState s = solver.solve(1e-3, 2e-6);
  Vector10<double> F;
  Eigen::Matrix<double, 10, 10> J;
  for (auto _ : state) {
    solver.evaluate(s, false, F, J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_ResidualAndJacobianS1002);

void BM_GlobalCheckS1002(benchmark::State& state) {
  const ContactGeometry g = symmetric_geometry(s1002().centred);
  const ContactSolver solver(g);
  const ContactState s = solver.solve_at_lateral(-3e-3, 0.0);
  for (auto _ : state) benchmark::DoNotOptimize(competing_contacts(g, s));
}
BENCHMARK(BM_GlobalCheckS1002);

void BM_ContactFunctionTable2001S1002(benchmark::State& state) {
  const ContactFunctions functions(s1002().track, s1002().centred);
  for (auto _ : state) benchmark::DoNotOptimize(functions.table(0.010, 1e-5));
}
BENCHMARK(BM_ContactFunctionTable2001S1002)->Unit(benchmark::kMillisecond);

// The same table with the competing minima tracked between its points (ContactFunctionOptions::
// tracked, as the --uncertainty replicas use it).
void BM_ContactFunctionTable2001S1002Tracked(benchmark::State& state) {
  ContactFunctionOptions options;
  options.tracked = true;
  const ContactFunctions functions(s1002().track, s1002().centred, options);
  for (auto _ : state) benchmark::DoNotOptimize(functions.table(0.010, 1e-5));
}
BENCHMARK(BM_ContactFunctionTable2001S1002Tracked)->Unit(benchmark::kMillisecond);

// EN 15302 Δr of S1002/UIC60 over ±10 mm every 0.1 mm: /0 the table (points on the lattice,
// jumps bisected), /1 its points only (locate_jumps = false), /2 the same 201 points by the
// direct scan of independent_wheel_contact() (what the table cost before the lattice).
void BM_DeltaRTableS1002(benchmark::State& state) {
  const Track& track = s1002().track;
  for (auto _ : state) {
    if (state.range(0) == 0) {
      benchmark::DoNotOptimize(independent_wheels_delta_r(track, track, 0.010, 1e-4));
    } else if (state.range(0) == 1) {
      benchmark::DoNotOptimize(independent_wheels_delta_r(track, track, 0.010, 1e-4,
                                                          DeltaROptions{.locate_jumps = false}));
    } else {
      for (int k = -100; k <= 100; ++k)
        benchmark::DoNotOptimize(independent_wheel_contact(track, Side::kRight, k * 1e-4));
    }
  }
}
BENCHMARK(BM_DeltaRTableS1002)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
