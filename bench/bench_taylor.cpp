// Benchmark of the Taylor coefficients of eq. (6) by automatic differentiation (issue target: the
// full coefficient set for S1002/UIC60 ≤ 5 ms).
// Run: build/bench/bench_taylor --benchmark_repetitions=10 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <string>

#include "wheelset/io/csv.hpp"
#include "wheelset/motion/taylor.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace {

using namespace wheelset;

const ContactGeometry& s1002() {
  static const ContactGeometry g = [] {
    const std::string dir = WHEELSET_PROFILE_DIR;
    const Track track(ProfileCurve::from_points(read_profile_csv(dir + "/S1002.csv")),
                      ProfileCurve::from_points(read_profile_csv(dir + "/UIC60.csv")),
                      TrackSetup{});
    return symmetric_geometry(find_centred_contact(track));
  }();
  return g;
}

// Third order: all a_ij, b_ij, c_ij with i + j ≤ 3, κ and β.
void BM_TaylorCoefficientsS1002Order3(benchmark::State& state) {
  for (auto _ : state) {
    const TaylorCoefficients t = taylor_coefficients(s1002(), 3);
    double k = t.kappa();
    benchmark::DoNotOptimize(k);
  }
}
BENCHMARK(BM_TaylorCoefficientsS1002Order3)->Unit(benchmark::kMillisecond);

// Fifth order (optional in the issue).
void BM_TaylorCoefficientsS1002Order5(benchmark::State& state) {
  for (auto _ : state) {
    const TaylorCoefficients t = taylor_coefficients(s1002(), 5);
    double k = t.kappa();
    benchmark::DoNotOptimize(k);
  }
}
BENCHMARK(BM_TaylorCoefficientsS1002Order5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
