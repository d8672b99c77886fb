// --uncertainty (src/uncertainty.hpp): the quantiles against their definition, the text format,
// the defaults (on for measured pairs, off for generated ones), reproducibility, and the
// calibration of the intervals on S1002/UIC60 measured with σ = 5 µm at 0.2 mm: the 5–95 %
// interval of the EN 15302 conicity at 3 mm contains the clean profiles' value, and its width
// agrees with the seed-to-seed scatter of the nominal values (a second, independent estimate of
// the same spread). scripts/calibrate-uncertainty checks the coverage over 50 seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include <unistd.h>

#include "analysis.hpp"
#include "uncertainty.hpp"
#include "wheelset/contact/functions.hpp"
#include "wheelset/contact/global_check.hpp"
#include "wheelset/io/any.hpp"
#include "wheelset/io/write.hpp"
#include "wheelset/profile/instrument.hpp"

namespace test_uncertainty {

using namespace wheelset;
using namespace wheelset::cli;

const std::string kProfiles = WHEELSET_PROFILE_DIR;
const std::string kRefdata = std::string(WHEELSET_SHARED_DIR) + "/refdata/profiles";

TEST(Spread, QuantilesFollowThePlottingPositionsKOverNPlusOne) {
  // Hyndman and Fan's definition 6: quantile q at position q (n + 1) of the sorted values
  // (1-based), linear between neighbours, clamped to the extremes. 1 … 40 shuffled: q = 0.05 at
  // 2.05, q = 0.95 at 38.95; failed replicas (NaN) left out.
  std::vector<double> v;
  for (int i = 0; i < 40; ++i) v.push_back((i * 17) % 40 + 1);
  v.push_back(std::numeric_limits<double>::quiet_NaN());
  const Spread s = spread_of(v);
  EXPECT_EQ(s.count, 40u);
  EXPECT_DOUBLE_EQ(s.p05, 2.05);
  EXPECT_DOUBLE_EQ(s.p50, 20.5);
  EXPECT_DOUBLE_EQ(s.p95, 38.95);
  // 16 values: positions 0.85 and 16.15 lie outside: the smallest and largest value.
  const Spread sixteen = spread_of({16, 3, 9, 1, 12, 5, 14, 7, 2, 10, 6, 15, 8, 11, 4, 13});
  EXPECT_DOUBLE_EQ(sixteen.p05, 1.0);
  EXPECT_DOUBLE_EQ(sixteen.p50, 8.5);
  EXPECT_DOUBLE_EQ(sixteen.p95, 16.0);
  EXPECT_FALSE(spread_of({std::numeric_limits<double>::quiet_NaN()}).valid());
  const Spread one = spread_of({0.25});
  EXPECT_EQ(one.count, 1u);
  EXPECT_DOUBLE_EQ(one.p05, 0.25);
  EXPECT_DOUBLE_EQ(one.p95, 0.25);
}

TEST(Spread, TextShowsTheDigitsTheIntervalResolves) {
  Spread s;
  s.p05 = 0.176;
  s.p50 = 0.181;
  s.p95 = 0.186;
  s.count = 16;
  EXPECT_EQ(format_with_spread(0.181, s, 16), "0.181 (0.176 … 0.186)");
  s.count = 12;
  EXPECT_EQ(format_with_spread(0.181, s, 16), "0.181 (0.176 … 0.186) (12 of 16)");
  s.count = 7;  // fewer than half: no interval
  EXPECT_EQ(format_with_spread(0.181, s, 16),
            "0.181 (only 7 of 16 replicas gave a value: no spread)");
  // Metres shown in millimetres: a width of 0.06 mm, two significant digits of it.
  Spread r;
  r.p05 = 0.45991;
  r.p95 = 0.45997;
  r.count = 16;
  EXPECT_EQ(format_with_spread(0.45994, r, 16, 1e3), "459.940 (459.910 … 459.970)");
}

// Runs the CLI's computation on two profile files with the given options.
Result run(const std::string& wheel, const std::string& rail, Options o = {}) {
  o.wheel_file = wheel;
  o.rail_file = rail;
  return compute(o);
}

TEST(Uncertainty, OffForGeneratedProfilesOnForMeasuredOnes) {
  Options o;
  o.amplitudes_mm = {};
  const Result generated = run(kProfiles + "/S1002.csv", kProfiles + "/UIC60.csv", o);
  EXPECT_FALSE(generated.uncertainty.has_value());

  const Result measured = run(kRefdata + "/avg_wheel.whl", kRefdata + "/avg_HR.BAN", o);
  ASSERT_TRUE(measured.uncertainty.has_value());
  const Uncertainty& u = *measured.uncertainty;
  EXPECT_EQ(u.replicas, 16u);
  EXPECT_EQ(u.failed, 0u) << u.failure;
  EXPECT_DOUBLE_EQ(u.wheel_sigma_mm, measured.wheel_noise.sigma_mm);
  EXPECT_DOUBLE_EQ(u.rail_sigma_mm, measured.rail_noise.sigma_mm);
  EXPECT_TRUE(u.smoothing_rechosen);
  ASSERT_EQ(u.conicity.size(), kConicityAmplitudes.size());
  for (std::size_t i = 0; i < u.conicity.size(); ++i) {
    EXPECT_EQ(u.conicity[i].count, 16u);
    EXPECT_LE(u.conicity[i].p05, u.conicity[i].p50);
    EXPECT_LE(u.conicity[i].p50, u.conicity[i].p95);
    EXPECT_LT(u.conicity[i].p05, u.conicity[i].p95) << "noise of some um must move the conicity";
  }

  o.uncertainty = 0;  // --uncertainty 0 turns it off
  EXPECT_FALSE(
      run(kRefdata + "/avg_wheel.whl", kRefdata + "/avg_HR.BAN", o).uncertainty.has_value());
}

TEST(Uncertainty, ReplicasAreReproducible) {
  // Seeds follow from the replica numbers, so the threads' order does not matter.
  Options o;
  o.amplitudes_mm = {2.0};
  o.uncertainty = 6;
  const Result a = run(kRefdata + "/avg_wheel.whl", kRefdata + "/avg_HR.BAN", o);
  const Result b = run(kRefdata + "/avg_wheel.whl", kRefdata + "/avg_HR.BAN", o);
  ASSERT_TRUE(a.uncertainty && b.uncertainty);
  EXPECT_EQ(a.uncertainty->h.p05, b.uncertainty->h.p05);
  EXPECT_EQ(a.uncertainty->h.p95, b.uncertainty->h.p95);
  EXPECT_EQ(a.uncertainty->conicity[2].p50, b.uncertainty->conicity[2].p50);
  EXPECT_EQ(a.uncertainty->wavelength[0].count, b.uncertainty->wavelength[0].count);
  if (a.uncertainty->wavelength[0].valid()) {
    EXPECT_EQ(a.uncertainty->wavelength[0].p50, b.uncertainty->wavelength[0].p50);
  }
}

// S1002 and UIC60 as an instrument records them: resampled at 0.2 mm, noise of σ = 5 µm
// (independent seeds for wheel and rail), written as CSV files.
std::pair<std::string, std::string> measured_pair(std::uint64_t seed,
                                                  const std::string& wheel_name = "S1002",
                                                  const std::string& rail_name = "UIC60") {
  const auto folder = std::filesystem::temp_directory_path() /
                      ("wheelset_uncertainty_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  InstrumentErrors errors;
  errors.noise_sigma = 5e-6;
  errors.step = 2e-4;
  auto one = [&](const std::string& file, ProfileKind kind, std::uint64_t s) {
    ProfileFormatOptions options;
    options.kind = kind;
    errors.seed = s;
    const ProfilePoints p = simulate_measurement(read_profile_any(file, options).points, errors);
    const auto path = folder / (std::string(kind == ProfileKind::kWheel ? "wheel_" : "rail_") +
                                std::to_string(seed) + ".csv");
    write_profile(path, p, kind, ProfileFormat::kCsv);
    return path.string();
  };
  return {one(kProfiles + "/" + wheel_name + ".csv", ProfileKind::kWheel, seed),
          one(kProfiles + "/" + rail_name + ".csv", ProfileKind::kRail, 1'000'000 + seed)};
}

// No missed jumps on measured profiles at the default smoothing: the competing-contact check
// resolves the valleys the smoothed noise leaves (GlobalCheckOptions::for_smoothing), a minimum
// born and crossed inside one step is located inside it on CVODE's interpolant, a switch that
// brings a third minimum into penetration switches again at once, and a fold onto a dent beside
// the contact finds it (integrator.hpp: track(), settle(), past_fold()). Every orbit of the
// default backbone closes with every jump located (seeds 1 … 8 at 1:40, 1 … 4 at 1:20).
void expect_every_orbit_closes(const Result& r, const std::string& what) {
  ASSERT_EQ(r.backbone.size(), 7u) << what;
  for (const auto& b : r.backbone) {
    EXPECT_TRUE(b.orbit.ok) << what << " at " << b.amplitude * 1e3 << " mm: " << b.orbit.message;
    EXPECT_EQ(b.orbit.missed_jumps, 0) << what << " at " << b.amplitude * 1e3 << " mm";
    EXPECT_LT(b.orbit.closure_error, 1e-8) << what << " at " << b.amplitude * 1e3 << " mm";
  }
}

TEST(MeasuredOrbits, NoMissedJumpsAtTheDefaultSmoothing) {
  for (const double inclination : {40.0, 20.0}) {
    for (std::uint64_t seed = 1; seed <= (inclination == 40.0 ? 8u : 4u); ++seed) {
      const auto [wheel, rail] = measured_pair(seed);
      Options o;
      o.uncertainty = 0;
      o.inclination = inclination;
      expect_every_orbit_closes(run(wheel, rail, o), "seed " + std::to_string(seed) + " at 1:" +
                                                         std::to_string(int(inclination)));
      std::filesystem::remove(wheel);
      std::filesystem::remove(rail);
    }
  }
}

// The EN 15302 reference wheels A, B, H and I on rail A as an instrument records them (0.2 mm,
// σ = 5 µm, seeds 1 … 3), at 1:40 and 1:20: every orbit of the default backbone closes with
// every jump located (with `perturb`, seeds 1 … 6: 336 orbits).
TEST(MeasuredOrbits, En15302PairsHaveNoMissedJumps) {
  for (const char* wheel : {"A", "B", "H", "I"})
    for (const double inclination : {40.0, 20.0})
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const auto [w, r] =
            measured_pair(seed, std::string("EN15302_Wheel") + wheel, "EN15302_RailA");
        Options o;
        o.uncertainty = 0;
        o.inclination = inclination;
        expect_every_orbit_closes(run(w, r, o), std::string("wheel ") + wheel + " seed " +
                                                    std::to_string(seed) +
                                                    " at 1:" + std::to_string(int(inclination)));
        std::filesystem::remove(w);
        std::filesystem::remove(r);
      }
}

// The bundled measured samples: the MiniProf pair at 1:40 and 1:20 (before the fold search, its
// 2 and 5 mm orbits stopped in CVODE at a fold onto a dent 0.1 mm beside the contact), and the
// worn wheel on the benchmark rail.
TEST(MeasuredOrbits, BundledMeasuredSamplesHaveNoMissedJumps) {
  for (const double inclination : {40.0, 20.0}) {
    Options o;
    o.uncertainty = 0;
    o.inclination = inclination;
    expect_every_orbit_closes(run(kRefdata + "/avg_wheel.whl", kRefdata + "/avg_HR.BAN", o),
                              "MiniProf pair at 1:" + std::to_string(int(inclination)));
  }
  Options o;
  o.uncertainty = 0;
  expect_every_orbit_closes(
      run(kRefdata + "/worn_high_mileage.prw", kRefdata + "/MBench_UIC60_v3.prr", o),
      "worn_high_mileage.prw on MBench_UIC60_v3.prr");
}

// The replicas' contact-function tables follow the competing minima with a ContactTracker
// (ContactFunctionOptions::tracked) instead of the whole-wheel check at every point, and bisect
// a jump on the tracked minimum. On the measured pairs whose noise leaves the most valleys (the
// MiniProf pair; S1002/UIC60 with σ = 5 µm, two seeds), at 1:40 and 1:20:
//  - the jumps are those of the whole-wheel check, on the same sides, within 5 µm (that check
//    sees a narrow valley only once it penetrates a little: it is the later of the two);
//  - each tracked jump is where two contacts touch, by a scan of the whole wheel at 1 µm: the
//    old branch 2 µm before it does not penetrate, 2 µm after it it does;
//  - the points away from the jumps are the same.
double dense_min_gap(const ContactGeometry& g, const ContactState& s, Side side, double exclusion) {
  double best = std::numeric_limits<double>::infinity();
  const auto& w = g.wheel[index(side)];
  for (double chi = w.lower(); chi <= w.upper(); chi += 1e-6)
    if (std::abs(chi - s.chi(side)) >= exclusion)
      best = std::min(best, wheel_rail_gap(g, s, side, chi, 0.0));
  return best;
}

TEST(Uncertainty, TrackedTablesFindTheJumpsOfTheWholeWheelCheck) {
  int jumps = 0, checked = 0;
  const auto compare = [&](const Result& r, const std::string& what) {
    ASSERT_TRUE(r.track.has_value()) << what;
    ContactFunctionOptions checking = contact_options(r.wheel_noise, r.rail_noise);
    ContactFunctionOptions tracking = checking;
    tracking.tracked = true;
    const ContactFunctions tracked_functions(*r.track, r.contact, tracking);
    const ContactFunctionTable a =
        ContactFunctions(*r.track, r.contact, checking).table(6e-3, 2e-5, r.yaw);
    const ContactFunctionTable b = tracked_functions.table(6e-3, 2e-5, r.yaw);
    EXPECT_EQ(a.stopped.empty(), b.stopped.empty()) << what << ": " << a.stopped << b.stopped;
    ASSERT_EQ(a.jumps.size(), b.jumps.size()) << what;
    jumps += static_cast<int>(b.jumps.size());
    const auto near_jump = [&](double y) {
      for (const auto& t : {a, b})
        for (const auto& j : t.jumps)
          if (std::abs(j.lateral - y) < 3e-5) return true;
      return false;
    };
    for (std::size_t j = 0; j < a.jumps.size(); ++j) {
      EXPECT_NEAR(a.jumps[j].lateral, b.jumps[j].lateral, 5e-6) << what;
      EXPECT_EQ(a.jumps[j].side, b.jumps[j].side) << what;
      EXPECT_NEAR(a.jumps[j].to_wheel_s, b.jumps[j].to_wheel_s, 2e-4) << what;
    }
    ASSERT_EQ(a.points.size(), b.points.size()) << what;
    for (std::size_t k = 0; k < a.points.size(); ++k) {
      if (near_jump(a.points[k].lateral)) continue;
      EXPECT_NEAR(a.points[k].roll, b.points[k].roll, 1e-12) << what << a.points[k].lateral;
      EXPECT_NEAR(a.points[k].wheel_s[1], b.points[k].wheel_s[1], 1e-9) << what;
    }
    const ContactGeometry& g = tracked_functions.solver().geometry();
    const double exclusion = checking.global.exclusion;
    for (const auto& j : b.jumps) {
      const auto before = std::find_if(b.points.rbegin(), b.points.rend(),
                                       [&](const auto& p) { return p.lateral < j.lateral; });
      if (j.lateral < 0 || before == b.points.rend()) continue;
      const double ya = j.lateral - 2e-6, yb = j.lateral + 2e-6;
      const ContactState at_a =
          tracked_functions.solver().solve_at_lateral(-ya, 0.0, before->state);
      ASSERT_TRUE(at_a.ok()) << what;
      EXPECT_GT(dense_min_gap(g, at_a, j.side, exclusion), -1e-11) << what << j.lateral;
      const ContactState at_b = tracked_functions.solver().solve_at_lateral(-yb, 0.0, at_a);
      if (!at_b.ok()) continue;  // a fold: the old branch ends
      EXPECT_LT(dense_min_gap(g, at_b, j.side, exclusion), 0.0) << what << j.lateral;
      ++checked;
    }
  };
  for (const double inclination : {40.0, 20.0}) {
    Options o;
    o.uncertainty = 0;
    o.amplitudes_mm = {};
    o.yaw_amplitudes_rad = {};
    o.inclination = inclination;
    const std::string at = " at 1:" + std::to_string(int(inclination));
    compare(run(kRefdata + "/avg_wheel.whl", kRefdata + "/avg_HR.BAN", o), "MiniProf pair" + at);
    for (const std::uint64_t seed : {1u, 2u}) {
      const auto [wheel, rail] = measured_pair(seed);
      compare(run(wheel, rail, o), "seed " + std::to_string(seed) + at);
      std::filesystem::remove(wheel);
      std::filesystem::remove(rail);
    }
  }
  EXPECT_GE(jumps, 8);
  EXPECT_GE(checked, 4);
  std::printf("tracked tables: %d jumps, %d checked by the dense scan\n", jumps, checked);
}

TEST(UncertaintyCalibration, IntervalsOfTheConicityAt3mmContainTheCleanValue) {
  Options o;
  o.amplitudes_mm = {};  // the EN 15302 conicity needs no orbits
  const Result clean = run(kProfiles + "/S1002.csv", kProfiles + "/UIC60.csv", o);
  const double truth = clean.conicity[2].nonlinear;  // 3 mm
  ASSERT_NEAR(clean.conicity[2].amplitude, 3e-3, 1e-12);
  const std::vector<std::uint64_t> seeds = {1, 2, 3, 4, 5};
  int inside = 0;
  std::vector<double> nominal, width;
  for (const auto seed : seeds) {
    const auto [wheel, rail] = measured_pair(seed);
    const Result r = run(wheel, rail, o);
    ASSERT_TRUE(r.uncertainty.has_value());
    const Spread& s = r.uncertainty->conicity[2];
    ASSERT_EQ(s.count, 16u) << r.uncertainty->failure;
    inside += s.p05 <= truth && truth <= s.p95;
    nominal.push_back(r.conicity[2].nonlinear);
    width.push_back(s.p95 - s.p05);
    std::cout << "seed " << seed << ": " << format_with_spread(r.conicity[2].nonlinear, s, 16)
              << " (clean " << truth << ")\n";
    std::filesystem::remove(wheel);
    std::filesystem::remove(rail);
  }
  EXPECT_GE(inside, 4) << "of 5 seeds; clean value " << truth;
  // The replicas' spread against the seed-to-seed scatter of the nominal values. With 16
  // replicas the interval is their range, whose expected width for a Gaussian is 3.53 σ. Five
  // seeds estimate σ to about ±35 %: a factor 2 either way.
  const double mean = std::accumulate(nominal.begin(), nominal.end(), 0.0) / 5;
  double ss = 0;
  for (const double v : nominal) ss += (v - mean) * (v - mean);
  const double scatter = std::sqrt(ss / 4);
  const double replica_sigma = std::accumulate(width.begin(), width.end(), 0.0) / 5 / 3.53;
  std::cout << "replica sigma " << replica_sigma << ", seed-to-seed scatter " << scatter << '\n';
  EXPECT_GT(replica_sigma, scatter / 2) << "scatter " << scatter;
  EXPECT_LT(replica_sigma, scatter * 2) << "scatter " << scatter;
}

}  // namespace test_uncertainty
