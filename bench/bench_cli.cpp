// Benchmarks of the wheelset-kin default job (issue target: the default run on S1002/UIC60
// within 1 s on 2 cores, plots included): the computation (compute(), its stages in parallel),
// the output folder (JSON, CSV, the four figures) and one large figure alone.
// Run: build/bench/bench_cli --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "analysis.hpp"
#include "output_folder.hpp"
#include "plots.hpp"

namespace {

using namespace wheelset::cli;

Options bundled() {
  Options o;
  o.wheel_file = std::string(WHEELSET_PROFILE_DIR) + "/S1002.csv";
  o.rail_file = std::string(WHEELSET_PROFILE_DIR) + "/UIC60.csv";
  return o;
}

void BM_DefaultComputation(benchmark::State& state) {
  const Options o = bundled();
  for (auto _ : state) benchmark::DoNotOptimize(compute(o).backbone.size());
}
BENCHMARK(BM_DefaultComputation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DefaultComputationWithOutputFolder(benchmark::State& state) {
  Options o = bundled();
  o.out_dir = (std::filesystem::temp_directory_path() / "wheelset_bench_cli_out").string();
  for (auto _ : state) {
    const Result res = compute(o);
    write_output_folder(o, res);
  }
  std::filesystem::remove_all(o.out_dir);
}
BENCHMARK(BM_DefaultComputationWithOutputFolder)->Unit(benchmark::kMillisecond)->UseRealTime();

// --uncertainty on the bundled measured pair (MiniProf): the default run with its 16 replicas
// against the same run without them (Arg 0). Issue target: at most 3 times the single run on
// 2 cores; compare the two medians of one run.
void BM_MeasuredPairUncertainty(benchmark::State& state) {
  Options o;
  o.wheel_file = std::string(WHEELSET_SHARED_DIR) + "/refdata/profiles/avg_wheel.whl";
  o.rail_file = std::string(WHEELSET_SHARED_DIR) + "/refdata/profiles/avg_HR.BAN";
  o.uncertainty = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(compute(o).backbone.size());
}
BENCHMARK(BM_MeasuredPairUncertainty)
    ->Arg(0)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_LargeFigure(benchmark::State& state) {
  plots::Figure f;
  f.columns = 2;
  for (int p = 0; p < 4; ++p) {
    plots::Panel panel;
    for (int s = 0; s < 10; ++s) {
      plots::Series series;
      for (int i = 0; i < 2000; ++i) {
        series.x.push_back(i);
        series.y.push_back(std::sin(1e-2 * i + 0.3 * s));
      }
      panel.series.push_back(series);
    }
    f.panels.push_back(panel);
  }
  const std::string stem =
      (std::filesystem::temp_directory_path() / "wheelset_bench_figure").string();
  for (auto _ : state) plots::write_figure(f, stem);
  std::filesystem::remove(stem + ".png");
  std::filesystem::remove(stem + ".svg");
}
BENCHMARK(BM_LargeFigure)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
