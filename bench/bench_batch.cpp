// Benchmarks of `wheelset-kin batch` (issue targets on this 2-core machine: EN 15302 analysis
// only, >= 40 pairs per second; with the exact 3D backbone at 1 ... 6 mm, >= 4 pairs per second)
// over 100 generated pairs: the EN 15302 reference wheels A, B, C, H, I and S1002 on the
// EN 15302 rail A, 60E1 (UIC60), 60E2 and 54E1 (UIC54) at several gauges. The pairs_per_s
// counter is the rate; the stages of one pair (the serial compute() of a row) are counters of
// BM_BatchPairStages, in ms.
// Run: build/bench/bench_batch --benchmark_repetitions=3 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "batch.hpp"

namespace {

namespace fs = std::filesystem;
using namespace wheelset::cli;

const std::vector<std::string> kWheels = {"EN15302_WheelA", "EN15302_WheelB", "EN15302_WheelC",
                                          "EN15302_WheelH", "EN15302_WheelI", "S1002"};
const std::vector<std::string> kRails = {"EN15302_RailA", "UIC60", "60E2", "UIC54"};
const std::vector<double> kGauges = {1432, 1435, 1437, 1440, 1445};

// The manifest of the first `count` pairs of wheels × rails × gauges.
fs::path fleet_manifest(std::size_t count) {
  const fs::path dir = fs::temp_directory_path() / "wheelset_bench_batch";
  fs::create_directories(dir);
  const fs::path file = dir / ("pairs_" + std::to_string(count) + ".csv");
  std::ofstream out(file);
  out << "wheel,rail,gauge,id\n";
  std::size_t n = 0;
  for (const double g : kGauges)
    for (const auto& r : kRails)
      for (const auto& w : kWheels) {
        if (n++ == count) return file;
        out << WHEELSET_PROFILE_DIR << "/" << w << ".csv," << WHEELSET_PROFILE_DIR << "/" << r
            << ".csv," << g << "," << w << "@" << r << "@" << g << "\n";
      }
  return file;
}

void run_fleet(benchmark::State& state, bool exact_3d, std::size_t pairs) {
  BatchOptions o;
  o.manifest = fleet_manifest(pairs).string();
  o.out_dir = (fs::temp_directory_path() / "wheelset_bench_batch" / "out").string();
  o.exact_3d = exact_3d;
  o.no_plots = true;
  o.quiet = true;
  std::size_t failed = 0;
  for (auto _ : state) {
    fs::remove_all(o.out_dir);
    failed = run_batch(o, false).failed;
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(pairs), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["failed"] = static_cast<double>(failed);
  fs::remove_all(o.out_dir);
}

// --analyses en15302 over 100 pairs, on all cores.
void BM_BatchEn15302_100Pairs(benchmark::State& state) {
  run_fleet(state, false, 100);
}
BENCHMARK(BM_BatchEn15302_100Pairs)->Unit(benchmark::kMillisecond)->UseRealTime();

// --analyses all (EN 15302 and the exact 3D backbone at 1 ... 6 mm) over 100 pairs.
void BM_BatchAll_100Pairs(benchmark::State& state) {
  run_fleet(state, true, 100);
}
BENCHMARK(BM_BatchAll_100Pairs)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

// One row's stages (serial compute()), S1002/UIC60: Arg 0 EN 15302 only, 1 all.
void BM_BatchPairStages(benchmark::State& state) {
  BatchPair p;
  p.wheel = std::string(WHEELSET_PROFILE_DIR) + "/S1002.csv";
  p.rail = std::string(WHEELSET_PROFILE_DIR) + "/UIC60.csv";
  BatchOptions b;
  b.exact_3d = state.range(0) != 0;
  const Options o = pair_options(p, b);
  std::vector<std::pair<std::string, double>> sums;
  for (auto _ : state) {
    const Result r = compute(o);
    if (sums.empty())
      for (const auto& [stage, s] : r.timings) sums.emplace_back(stage, 0.0);
    for (std::size_t i = 0; i < r.timings.size() && i < sums.size(); ++i)
      sums[i].second += r.timings[i].second;
  }
  for (const auto& [stage, s] : sums)
    state.counters[stage + " [ms]"] = 1e3 * s / static_cast<double>(state.iterations());
}
BENCHMARK(BM_BatchPairStages)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
