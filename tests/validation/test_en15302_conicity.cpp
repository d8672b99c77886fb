// Validation of the EN 15302 nonlinear method (Annex B, wheelset/conicity.hpp) on the standard's
// reference cases: from the standard's own Δr tables (EN 15302:2008, ../shared/refdata/), the
// equivalent conicity must lie within the standard's tolerance window at every amplitude whose
// orbit stays inside the table, and within ±0.002 where the result is smooth (the reference changes
// by less than 0.01 per 0.1 mm of amplitude, i.e. away from the jumps), for every case whose Δr
// table is smooth (all but E5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wheelset/en15302/conicity.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/track/track.hpp"

// One namespace per file: the folder is compiled as one unity translation unit.
namespace test_en15302_conicity {

namespace {

using namespace wheelset;

struct Case {
  const char* name;
  double first_mm, last_mm;  // y range of the Δr table (0.1 mm steps)
  // E5's Δr is a staircase (the standard computed it on linearly interpolated sample profiles,
  // see test_en15302_delta_r.cpp), not smooth anywhere: only the tolerance window applies.
  bool smooth_delta_r = true;
};

const Case kCases[] = {{"E1", -6.8, 6.8}, {"E2", -6.8, 6.8},        {"E3", -6.8, 6.8},
                       {"E4", -7.1, 7.1}, {"E5", -6.8, 6.8, false}, {"E6", -6.9, 6.8},
                       {"E7", -6.8, 6.7}, {"E8", -7.1, 7.0},        {"E9", -6.8, 6.8}};

std::vector<std::vector<double>> read_columns(const std::filesystem::path& p) {
  std::vector<std::vector<double>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> row;
    double v;
    while (ls >> v) row.push_back(v);
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

class En15302Conicity : public ::testing::TestWithParam<Case> {};

TEST_P(En15302Conicity, NonlinearMethodFromTheStandardsDeltaR) {
  const Case c = GetParam();
  const std::filesystem::path dir =
      std::filesystem::path(WHEELSET_SHARED_DIR) / "refdata/en15302-2008";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no reference data at " << dir;
  const auto dr_rows = read_columns(dir / (std::string("dr_ce_") + c.name + ".dat"));
  const auto bench = read_columns(dir / (std::string("dr_ce_") + c.name + "_bench.dat"));
  const int n = static_cast<int>(std::round((c.last_mm - c.first_mm) / 0.1)) + 1;
  ASSERT_EQ(static_cast<int>(dr_rows.size()), n) << c.name;
  std::vector<double> y, dr;
  for (int i = 0; i < n; ++i) {
    y.push_back((c.first_mm + 0.1 * i) * 1e-3);
    dr.push_back(dr_rows[static_cast<std::size_t>(i)][0] * 1e-3);
  }
  const DeltaRFunction f(y, dr, c.name);
  int checked = 0, smooth = 0;
  double worst_smooth = 0;
  for (std::size_t k = 0; k < bench.size(); ++k) {
    const double a = bench[k][0] * 1e-3, ref = bench[k][1];
    const ConicityPoint p = equivalent_conicity(f, a);
    if (p.extrapolated) continue;  // the orbit leaves the table
    ++checked;
    const double tolerance = std::min(0.05, 0.5 * ref);
    EXPECT_NEAR(p.nonlinear, ref, tolerance) << c.name << " at " << bench[k][0] << " mm";
    const bool is_smooth = k > 0 && k + 1 < bench.size() &&
                           std::abs(bench[k + 1][1] - ref) < 0.01 &&
                           std::abs(ref - bench[k - 1][1]) < 0.01;
    if (is_smooth) {
      ++smooth;
      worst_smooth = std::max(worst_smooth, std::abs(p.nonlinear - ref));
    }
  }
  if (c.smooth_delta_r) {
    EXPECT_LT(worst_smooth, 0.002) << c.name;
  }
  std::printf("%s: %d amplitudes within tolerance, %d smooth ones within %.4f\n", c.name, checked,
              smooth, worst_smooth);
  EXPECT_GT(checked, 40);
}

INSTANTIATE_TEST_SUITE_P(Cases, En15302Conicity, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

// End to end: from the project's generated reference profiles (profiles/EN15302_*.csv), through
// the independent-wheel Δr (rolling_radius_difference.hpp), to the conicity: within the
// standard's tolerance window of the reference conicity at every amplitude up to 6 mm.
struct EndToEndCase {
  const char* name;
  const char* left_wheel;
  const char* right_wheel;
};

Track en15302_track(const std::string& wheel) {
  auto profile = [](const std::string& name) {
    return ProfileCurve::from_points(
        read_profile_csv(std::filesystem::path(WHEELSET_PROFILE_DIR) / (name + ".csv")));
  };
  TrackSetup setup;
  setup.rail_inclination = 0.0;      // rail A is pre-inclined 1:20
  setup.rail_origin_lateral = 0.75;  // gauge 1435.16 mm
  setup.nominal_radius = 0.46;
  return Track(profile("EN15302_Wheel" + wheel), profile("EN15302_RailA"), setup);
}

class En15302EndToEnd : public ::testing::TestWithParam<EndToEndCase> {};

TEST_P(En15302EndToEnd, ConicityFromGeneratedProfiles) {
  const EndToEndCase c = GetParam();
  const std::filesystem::path dir =
      std::filesystem::path(WHEELSET_SHARED_DIR) / "refdata/en15302-2008";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no reference data at " << dir;
  const auto bench = read_columns(dir / (std::string("dr_ce_") + c.name + "_bench.dat"));
  const Track left = en15302_track(c.left_wheel), right = en15302_track(c.right_wheel);
  const DeltaRFunction f = delta_r_function(independent_wheels_delta_r(left, right, 0.0075, 1e-4));
  double worst = 0;
  for (const auto& row : bench) {
    if (row[0] > 6.0) break;
    const double ref = row[1];
    const ConicityPoint p = equivalent_conicity(f, row[0] * 1e-3);
    worst = std::max(worst, std::abs(p.nonlinear - ref));
    EXPECT_NEAR(p.nonlinear, ref, std::min(0.05, 0.5 * ref)) << c.name << " at " << row[0] << " mm";
  }
  std::printf("%s end to end: largest difference to the reference up to 6 mm: %.4f\n", c.name,
              worst);
}

INSTANTIATE_TEST_SUITE_P(Cases, En15302EndToEnd,
                         ::testing::Values(EndToEndCase{"E1", "A", "A"},
                                           EndToEndCase{"E2", "B", "B"},
                                           EndToEndCase{"E3", "H", "H"},
                                           EndToEndCase{"E4", "I", "I"},
                                           EndToEndCase{"E9", "B", "A"}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace

}  // namespace test_en15302_conicity
