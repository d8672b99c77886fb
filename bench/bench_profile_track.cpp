// Benchmarks of the foundation: spline evaluation (double and ceres::Jet), the exact definitions'
// evaluation (AnalyticCurve: S1002 as is, 60E1 rotated by 1:40), reading and fitting a profile,
// and the global centred-contact search on the bundled S1002/UIC60.
// Run: build/bench/bench_profile_track --benchmark_repetitions=10
// --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <string>

#include "wheelset/io/csv.hpp"
#include "wheelset/profile/standard.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace {

using namespace wheelset;

const std::string kDir = WHEELSET_PROFILE_DIR;

const ProfileCurve& s1002() {
  static const ProfileCurve curve =
      ProfileCurve::from_points(read_profile_csv(kDir + "/S1002.csv"));
  return curve;
}

// The value and 4 derivatives of a curve over 40 mm of the tread from `from`.
void derivatives_over_the_tread(benchmark::State& state, const ProfileCurve& w, double from) {
  double s = from;
  for (auto _ : state) {
    double sum = 0;
    for (int k = 0; k <= 4; ++k) sum += w.derivative(s, k);
    benchmark::DoNotOptimize(sum);
    s = s > from + 0.04 ? from : s + 1.3e-5;
  }
}
void BM_SplineDerivativesDouble(benchmark::State& state) {
  derivatives_over_the_tread(state, s1002(), -0.01);
}
BENCHMARK(BM_SplineDerivativesDouble);

void BM_ExactS1002Derivatives(benchmark::State& state) {
  static const ProfileCurve exact = standard::S1002Wheel().exact_curve();
  derivatives_over_the_tread(state, exact, -0.01);
}
BENCHMARK(BM_ExactS1002Derivatives);
void BM_ExactPlaced60E1Derivatives(benchmark::State& state) {  // a Newton solve per derivative
  static const Track track(standard::S1002Wheel().exact_curve(), standard::Rail60E1().exact_curve(),
                           TrackSetup{});
  derivatives_over_the_tread(state, track.rail(), 0.73);
}
BENCHMARK(BM_ExactPlaced60E1Derivatives);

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
