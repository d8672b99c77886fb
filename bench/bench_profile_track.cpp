// Benchmarks of the foundation: spline evaluation (double and ceres::Jet), reading and fitting a
// profile, and the global centred-contact search on the bundled S1002/UIC60.
// Run: build/bench/bench_profile_track --benchmark_repetitions=10
// --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <string>

#include "wheelset/io/csv.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace {

using namespace wheelset;

const std::string kDir = WHEELSET_PROFILE_DIR;

const ProfileCurve& s1002() {
  static const ProfileCurve curve =
      ProfileCurve::from_points(read_profile_csv(kDir + "/S1002.csv"));
  return curve;
}

void BM_SplineDerivativesDouble(benchmark::State& state) {
  const ProfileCurve& w = s1002();
  double s = -0.01;
  for (auto _ : state) {
    double sum = 0;
    for (int k = 0; k <= 4; ++k) sum += w.derivative(s, k);
    benchmark::DoNotOptimize(sum);
    s = s > 0.03 ? -0.01 : s + 1.3e-5;
  }
}
BENCHMARK(BM_SplineDerivativesDouble);

void BM_SplineValueJet(benchmark::State& state) {
  using Jet = ceres::Jet<double, 10>;
  const ProfileCurve& w = s1002();
  Jet s(0.0031, 3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(w.value(s));
    s.a = s.a > 0.03 ? -0.01 : s.a + 1.3e-5;
  }
}
BENCHMARK(BM_SplineValueJet);

void BM_ReadAndFitS1002(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(ProfileCurve::from_points(read_profile_csv(kDir + "/S1002.csv")));
}
BENCHMARK(BM_ReadAndFitS1002)->Unit(benchmark::kMillisecond);

void BM_CentredContactS1002UIC60(benchmark::State& state) {
  const Track track(s1002(), ProfileCurve::from_points(read_profile_csv(kDir + "/UIC60.csv")),
                    TrackSetup{});
  for (auto _ : state) benchmark::DoNotOptimize(find_centred_contact(track));
}
BENCHMARK(BM_CentredContactS1002UIC60)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
