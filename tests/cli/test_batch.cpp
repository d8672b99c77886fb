// The batch and merge subcommands (src/batch.cpp, batch_manifest.cpp, batch_summary.cpp): the
// manifest and its errors, shards, the line analysis, and end to end through the executable.
// Every number asserted comes from outside the code under test: single runs of the main command
// of the same pair (a batch row must equal them), the closed form of a cone (EN 15302 reference
// wheel B, a 1:40 cone, on rail A at 1:40: Δr = 2 y / 40, tan γe = 0.025), hand-computed moving
// means, and the outputs of the same batch run otherwise (threads, shards, an interruption).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_runner.hpp"
#include "batch_manifest.hpp"
#include "batch_summary.hpp"
#include "csv_field.hpp"
#include "wheelset/error.hpp"

namespace test_batch {

namespace fs = std::filesystem;
using wheelset::InputError;
using wheelset::test_support::run_cli;
using namespace wheelset::cli;

const std::string kProfiles = WHEELSET_PROFILE_DIR;
const std::string kMeasured = std::string(WHEELSET_SHARED_DIR) + "/refdata/profiles";

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("wheelset_batch_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<nlohmann::json> rows_of(const fs::path& dir) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(dir / "summary.jsonl");
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(nlohmann::json::parse(line));
  return rows;
}

// The error message of reading a manifest, or "" when it reads.
std::string manifest_error(const std::string& text) {
  const fs::path dir = scratch("manifest_error");
  write(dir / "pairs.csv", text);
  try {
    read_batch_manifest((dir / "pairs.csv").string(), {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Manifest, ColumnsDefaultsQuotesAndRelativePaths) {
  const fs::path dir = scratch("manifest");
  write(dir / "pairs.csv",
        "# a fleet\n"
        "ID, Wheel ,rail,gauge,inclination,chainage_m,mileage_km\n"
        "a,w1.csv,/abs/r1.csv,1437,20,12.5,1000\n"
        "\n"
        "\"b, quoted\",\"sub/w 2.csv\",r2.csv,,,,\n"
        ",w3.whl,r3.ban,,,,\n");
  PairDefaults d;
  d.gauge_mm = 1432;
  d.inclination = 30;
  const auto pairs = read_batch_manifest((dir / "pairs.csv").string(), d);
  ASSERT_EQ(pairs.size(), 3u);
  EXPECT_EQ(pairs[0].id, "a");
  EXPECT_EQ(pairs[0].wheel, (dir / "w1.csv").string());
  EXPECT_EQ(pairs[0].rail, "/abs/r1.csv");
  EXPECT_EQ(pairs[0].gauge_mm, 1437);
  EXPECT_EQ(pairs[0].inclination, 20);
  EXPECT_EQ(pairs[0].chainage_m, 12.5);
  EXPECT_EQ(pairs[0].mileage_km, 1000);
  EXPECT_EQ(pairs[0].line, 3);
  EXPECT_EQ(pairs[1].id, "b, quoted");
  EXPECT_EQ(pairs[1].wheel, (dir / "sub/w 2.csv").string());
  EXPECT_EQ(pairs[1].gauge_mm, 1432);  // the default where the column is empty
  EXPECT_EQ(pairs[1].inclination, 30);
  EXPECT_FALSE(pairs[1].chainage_m.has_value());
  EXPECT_EQ(pairs[2].id, "w3@r3");  // the stems when no id is given
  EXPECT_EQ(pairs[2].index, 2u);
}

// The CSV outputs' fields (batch summaries, the conicity map: csv_field.hpp) follow RFC 4180,
// and the manifest reader, written separately, reads them back: plain fields as they are, a
// comma or a quote quoted (its quotes doubled), a line break as a blank.
TEST(Manifest, CsvFieldsOfTheOutputsReadBack) {
  using wheelset::cli::csv_field;
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a, b"), "\"a, b\"");
  EXPECT_EQ(csv_field("the \"S1002\""), "\"the \"\"S1002\"\"\"");
  const std::vector<std::string> ids{"plain", "a, b", "the \"S1002\" wheel", "two\nlines"};
  const fs::path dir = scratch("manifest_fields");
  std::string text = "id,wheel,rail\n";
  for (const auto& id : ids) text += csv_field(id) + ",w.csv,r.csv\n";
  write(dir / "pairs.csv", text);
  const auto pairs = read_batch_manifest((dir / "pairs.csv").string(), {});
  ASSERT_EQ(pairs.size(), ids.size());
  EXPECT_EQ(pairs[0].id, "plain");
  EXPECT_EQ(pairs[1].id, "a, b");
  EXPECT_EQ(pairs[2].id, "the \"S1002\" wheel");
  EXPECT_EQ(pairs[3].id, "two lines");
}

TEST(Manifest, ErrorsNameTheLineAndWhatToDo) {
  EXPECT_NE(manifest_error("wheel,rail,speed\nw,r,100\n").find(":1: unknown column 'speed'"),
            std::string::npos);
  EXPECT_NE(manifest_error("wheel,id\nw,a\n").find("no 'rail' column"), std::string::npos);
  EXPECT_NE(manifest_error("wheel,rail,gauge\nw,r,1435\nw,r,wide\n")
                .find(":3: column gauge: 'wide' is not a number"),
            std::string::npos);
  EXPECT_NE(manifest_error("wheel,rail,gauge\nw,r,1.435\n").find("check the units"),
            std::string::npos);
  EXPECT_NE(manifest_error("wheel,rail\nw,r,extra\n").find(":2: 3 fields, the header has 2"),
            std::string::npos);
  EXPECT_NE(manifest_error("wheel,rail\n\"w,r\n").find(":2: a quoted field is not closed"),
            std::string::npos);
  EXPECT_NE(manifest_error("id,wheel,rail\nx,w,r\ny,w,r\nx,w2,r2\n")
                .find(":4: duplicate id 'x' (first at line 2)"),
            std::string::npos);
  EXPECT_NE(manifest_error("wheel,rail\nw,\n").find(":2: no rail file given"), std::string::npos);
  EXPECT_NE(manifest_error("# only a comment\n").find("empty"), std::string::npos);
  EXPECT_NE(manifest_error("wheel,rail\n").find("lists no pairs"), std::string::npos);
}

TEST(Shard, SpecsAndAPartitionOfThePairs) {
  EXPECT_EQ(parse_shard("3/8").index, 3u);
  EXPECT_EQ(parse_shard("3/8").count, 8u);
  for (const char* bad : {"3/2", "0/2", "2", "a/b", "1/0", "-1/2", "1/2/3", ""})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  std::vector<BatchPair> pairs(11);
  for (std::size_t i = 0; i < pairs.size(); ++i) pairs[i].index = i;
  std::vector<int> seen(pairs.size(), 0);
  for (std::size_t k = 1; k <= 3; ++k)
    for (const auto& p : shard_pairs(pairs, {k, 3})) ++seen[p.index];
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
}

// Rows at chainages 600, 500, ..., 0 m (given in reverse: the analysis sorts them) with tan γe
// 0.10, 0.20, 0.30, 0.50, 0.50, 0.50, 0.26: a 250 m window holds a point and its two neighbours,
// so the means are those of three consecutive values (two at the ends), computed here by hand.
TEST(LineAnalysis, MovingMeanExceedancesAndPermissibleSpeed) {
  const std::vector<double> c = {0.10, 0.20, 0.30, 0.50, 0.50, 0.50, 0.26};
  std::vector<nlohmann::json> rows;
  for (std::size_t i = 0; i < c.size(); ++i)
    rows.push_back({{"id", "p" + std::to_string(i)},
                    {"status", "ok"},
                    {"chainage_m", 600.0 - 100.0 * static_cast<double>(i)},
                    {"conicity", {{{"amplitude_mm", 3.0}, {"en15302_nonlinear", c[i]}}}}});
  const LineAnalysis line = line_analysis(rows, 250.0, in_service_limits());
  ASSERT_EQ(line.points.size(), 7u);
  const std::vector<double> by_chainage = {0.26, 0.50, 0.50, 0.50, 0.30, 0.20, 0.10};
  // Means: 0.38, 0.42, 0.50, 0.433, 0.333, 0.20, 0.15.
  for (std::size_t i = 0; i < 7; ++i) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = (i == 0 ? 0 : i - 1); k <= std::min<std::size_t>(6, i + 1); ++k, ++n)
      sum += by_chainage[k];
    EXPECT_NEAR(line.points[i].moving_mean, sum / n, 1e-15) << i;
    EXPECT_EQ(line.points[i].chainage_m, 100.0 * static_cast<double>(i));
    EXPECT_EQ(line.points[i].conicity, by_chainage[i]);
  }
  const auto band = [&](double up_to) {
    std::vector<Exceedance> out;
    for (const auto& e : line.exceedances)
      if (e.up_to_kmh == up_to) out.push_back(e);
    return out;
  };
  struct Expected {
    double up_to_kmh, from_m, to_m, max_mean;
    std::size_t points;
  };
  for (const Expected& e : {Expected{120, 100, 300, 0.50, 3}, Expected{160, 0, 300, 0.50, 4},
                            Expected{230, 0, 400, 0.50, 5}, Expected{INFINITY, 0, 400, 0.50, 5}}) {
    SCOPED_TRACE(e.up_to_kmh);
    ASSERT_EQ(band(e.up_to_kmh).size(), 1u);
    const Exceedance x = band(e.up_to_kmh)[0];
    EXPECT_EQ(x.from_m, e.from_m);
    EXPECT_EQ(x.to_m, e.to_m);
    EXPECT_NEAR(x.max_mean, e.max_mean, 1e-15);
    EXPECT_EQ(x.points, e.points);
  }
  EXPECT_EQ(line.exceedances.size(), 4u);
  // Permissible: 0.38 meets 0.40 but not 0.35 → 120 km/h; 0.50 meets none → 60 (no limit up to
  // 60); 0.333 → 160; 0.20 and 0.15 meet every band.
  EXPECT_EQ(line.points[0].permissible_kmh, 120.0);
  EXPECT_EQ(line.points[2].permissible_kmh, 60.0);
  EXPECT_EQ(line.points[4].permissible_kmh, 160.0);
  EXPECT_TRUE(std::isinf(line.points[5].permissible_kmh));
  EXPECT_TRUE(std::isinf(line.points[6].permissible_kmh));
}

// ---- end to end ----------------------------------------------------------------------------

// Three generated pairs (two with a closed form or a published design) and the measured MiniProf
// pair, along a line.
std::string fleet_manifest() {
  return "id,wheel,rail,gauge,inclination,chainage_m,mileage_km\n"
         "s1002," +
         kProfiles + "/S1002.csv," + kProfiles +
         "/UIC60.csv,1435,40,0,1000\n"
         "coneB," +
         kProfiles + "/EN15302_WheelB.csv," + kProfiles +
         "/EN15302_RailA.csv,1435,40,40,2000\n"
         "s1002_1:20," +
         kProfiles + "/S1002.csv," + kProfiles +
         "/UIC60.csv,1437,20,80,3000\n"
         "measured," +
         kMeasured + "/avg_wheel.whl," + kMeasured + "/avg_HR.BAN,1435,40,120,4000\n";
}

const nlohmann::json& by_id(const std::vector<nlohmann::json>& rows, const std::string& id) {
  static const nlohmann::json none;
  for (const auto& r : rows)
    if (r["id"] == id) return r;
  ADD_FAILURE() << "no row " << id;
  return none;
}

// A batch row equals the single run of its pair: nominal r, d, h; tan γe at 1 … 6 mm by both
// methods; the jumps within 6 mm. (The single run computes more: its replicas and Taylor do not
// change these numbers.)
TEST(Batch, RowsEqualTheSingleRunsOfTheirPairs) {
  const fs::path dir = scratch("equal");
  write(dir / "pairs.csv", fleet_manifest());
  const auto r = run_cli("batch --manifest " + (dir / "pairs.csv").string() + " --out " +
                         (dir / "out").string() + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4 pairs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 failed"), std::string::npos) << r.out;
  const auto rows = rows_of(dir / "out");
  ASSERT_EQ(rows.size(), 4u);
  struct Case {
    std::string id, wheel, rail, args;
  };
  for (const Case& c : {Case{"s1002", kProfiles + "/S1002.csv", kProfiles + "/UIC60.csv", ""},
                        Case{"s1002_1:20", kProfiles + "/S1002.csv", kProfiles + "/UIC60.csv",
                             "--gauge 1437 --inclination 20"},
                        Case{"measured", kMeasured + "/avg_wheel.whl", kMeasured + "/avg_HR.BAN",
                             "--uncertainty 0"}}) {
    SCOPED_TRACE(c.id);
    // The rows' orbits run over half periods (a row has no closure): the single run with
    // --half-periods is the same computation.
    const auto single = run_cli("--profile " + c.wheel + " --rail " + c.rail +
                                " --format json --half-periods " + c.args);
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const nlohmann::json s = nlohmann::json::parse(single.out);
    const nlohmann::json& row = by_id(rows, c.id);
    ASSERT_EQ(row["status"], "ok") << row["message"];
    for (const char* k : {"r_m", "d_m", "h"})
      EXPECT_DOUBLE_EQ(row["nominal"][k].get<double>(), s["nominal"][k].get<double>()) << k;
    ASSERT_EQ(row["conicity"].size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
      const auto& a = row["conicity"][i];
      const auto& b = s["conicity"][i];
      EXPECT_EQ(a["amplitude_mm"], b["amplitude_mm"]);
      EXPECT_DOUBLE_EQ(a["en15302_nonlinear"].get<double>(), b["en15302_nonlinear"].get<double>());
      ASSERT_TRUE(b["exact_3d"].is_number()) << b;
      EXPECT_NEAR(a["exact_3d"].get<double>(), b["exact_3d"].get<double>(),
                  1e-9 * b["exact_3d"].get<double>());
    }
    std::vector<double> single_jumps, row_jumps;
    for (const auto& j : s["jumps"])
      if (std::abs(j["y_mm"].get<double>()) <= 6.0) single_jumps.push_back(j["y_mm"]);
    for (const auto& j : row["jumps"]) row_jumps.push_back(j["y_mm"]);
    EXPECT_EQ(row_jumps, single_jumps);
  }
  // With the exact 3D orbits too, the rows do not depend on the threads.
  const auto serial = run_cli("batch --manifest " + (dir / "pairs.csv").string() + " --out " +
                              (dir / "serial").string() + " --no-plots --jobs 1 -q");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  EXPECT_EQ(read(dir / "serial/summary.jsonl"), read(dir / "out/summary.jsonl"));
  // The cone: EN 15302's closed form, and the exact 3D orbit beside it.
  const nlohmann::json& cone = by_id(rows, "coneB");
  for (const auto& c : cone["conicity"]) {
    EXPECT_NEAR(c["en15302_nonlinear"].get<double>(), 0.025, 1e-6) << c;
    EXPECT_NEAR(c["exact_3d"].get<double>(), 0.025, 2e-4) << c;
  }
  EXPECT_TRUE(cone["jumps"].empty());
  // summary.csv: a header and one line per row, in the manifest's order.
  std::istringstream csv(read(dir / "out/summary.csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("id,status,message,wheel,rail,", 0), 0u);
  std::vector<std::string> ids;
  while (std::getline(csv, line)) ids.push_back(line.substr(0, line.find(',')));
  EXPECT_EQ(ids, (std::vector<std::string>{"s1002", "coneB", "s1002_1:20", "measured"}));
  // The line analysis with four points over 120 m: the 100 m window holds the neighbours.
  EXPECT_TRUE(fs::exists(dir / "out/line.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/exceedances.csv"));
  EXPECT_TRUE(fs::exists(dir / "out/.wheelset-kin-output.json"));
}

// The rows do not depend on the threads or on sharding: the same summary bytes.
TEST(Batch, RowsDoNotDependOnJobsOrShards) {
  const fs::path dir = scratch("jobs");
  write(dir / "pairs.csv", fleet_manifest());
  const std::string manifest = " --manifest " + (dir / "pairs.csv").string();
  for (const char* jobs : {"1", "2"}) {
    const auto r =
        run_cli("batch" + manifest + " --out " + (dir / ("j" + std::string(jobs))).string() +
                " --jobs " + jobs + " --analyses en15302 --no-plots -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string whole = read(dir / "j1/summary.jsonl");
  EXPECT_EQ(rows_of(dir / "j1").size(), 4u);
  EXPECT_EQ(read(dir / "j2/summary.jsonl"), whole);
  EXPECT_EQ(read(dir / "j2/summary.csv"), read(dir / "j1/summary.csv"));
  for (const char* k : {"1", "2", "3"}) {
    const auto r =
        run_cli("batch" + manifest + " --out " + (dir / ("s" + std::string(k))).string() +
                " --shard " + k + "/3 --analyses en15302 --no-plots -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(rows_of(dir / "s1").size(), 2u);  // pairs 1 and 4
  // Two shards merged: incomplete, says which pair is missing, exit 1.
  const auto partial = run_cli("merge " + (dir / "s1").string() + " " + (dir / "s2").string() +
                               " --out " + (dir / "m12").string() + " --no-plots -q");
  EXPECT_EQ(partial.exit_code, 1);
  EXPECT_NE(partial.err.find("1 pair(s) missing (pair numbers 3"), std::string::npos)
      << partial.err;
  const auto merged =
      run_cli("merge " + (dir / "s3").string() + " " + (dir / "s1").string() + " " +
              (dir / "s2").string() + " --out " + (dir / "m").string() + " --no-plots -q");
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(read(dir / "m/summary.jsonl"), whole);
  // Shards of different splits of the batch, or of another batch, are refused.
  const auto split = run_cli("merge " + (dir / "s1").string() + " " + (dir / "j1").string() +
                             " --out " + (dir / "m2").string() + " -q");
  EXPECT_EQ(split.exit_code, 1);
  EXPECT_NE(split.err.find("split into 1"), std::string::npos) << split.err;
  const auto other_run = run_cli("batch" + manifest + " --out " + (dir / "o1").string() +
                                 " --shard 2/3 --smoothing 1 --analyses en15302 --no-plots -q");
  ASSERT_EQ(other_run.exit_code, 0) << other_run.err;
  const auto other = run_cli("merge " + (dir / "s1").string() + " " + (dir / "o1").string() +
                             " --out " + (dir / "m3").string() + " -q");
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("another batch"), std::string::npos) << other.err;
}

// Interrupted after its first row (the test hook ends the process there, as a kill would): the
// row is kept, the folder is not marked complete, --resume computes only the rest, and the result
// equals an uninterrupted run. Without --resume the folder is refused.
TEST(Batch, ResumeCompletesAnInterruptedRun) {
  const fs::path dir = scratch("resume");
  write(dir / "pairs.csv", fleet_manifest());
  const std::string args = "batch --manifest " + (dir / "pairs.csv").string() +
                           " --analyses en15302 --no-plots --jobs 1";
  ASSERT_EQ(run_cli(args + " --out " + (dir / "full").string() + " -q").exit_code, 0);
  const auto cut =
      run_cli(args + " --out " + (dir / "cut").string(), "WHEELSET_KIN_TEST_CRASH_AT=batch-row");
  ASSERT_EQ(cut.exit_code, 99) << cut.err;
  EXPECT_EQ(rows_of(dir / "cut").size(), 1u);
  EXPECT_FALSE(fs::exists(dir / "cut/.wheelset-kin-output.json"));
  // A line cut in the middle by the interruption is dropped on resume.
  std::ofstream(dir / "cut/summary.jsonl", std::ios::app) << "{\"schema\":\"wheelset-kin-batch";
  const auto again = run_cli(args + " --out " + (dir / "cut").string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("add --resume"), std::string::npos) << again.err;
  const auto resumed = run_cli(args + " --resume --out " + (dir / "cut").string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("3 computed, 1 kept"), std::string::npos) << resumed.out;
  EXPECT_EQ(read(dir / "cut/summary.jsonl"), read(dir / "full/summary.jsonl"));
  EXPECT_TRUE(fs::exists(dir / "cut/.wheelset-kin-output.json"));
  // Other settings in the same folder: another batch, refused even with --resume.
  const auto other = run_cli(args + " --resume --smoothing 1 --out " + (dir / "cut").string());
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("another batch"), std::string::npos) << other.err;
}

// Bad files become error rows (the batch runs on, exit 0, --strict 1); a bad manifest, a bad
// shard or a foreign folder stop it before anything runs.
TEST(Batch, BadInputGetsClearMessages) {
  const fs::path dir = scratch("bad");
  write(dir / "pairs.csv",
        "id,wheel,rail\n"
        "ok," +
            kProfiles + "/S1002.csv," + kProfiles +
            "/UIC60.csv\n"
            "missing,nowhere.csv," +
            kProfiles +
            "/UIC60.csv\n"
            "swapped," +
            kMeasured + "/avg_HR.BAN," + kMeasured +
            "/avg_wheel.whl\n"
            "swapped_csv," +
            kProfiles + "/S1002.csv," + kProfiles + "/S1002.csv\n");
  const std::string base =
      "batch --manifest " + (dir / "pairs.csv").string() + " --analyses en15302 --no-plots";
  const auto r = run_cli(base + " --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 failed"), std::string::npos) << r.out;
  const auto rows = rows_of(dir / "out");
  EXPECT_EQ(by_id(rows, "ok")["status"], "ok");
  EXPECT_EQ(by_id(rows, "missing")["status"], "error");
  EXPECT_NE(by_id(rows, "missing")["message"].get<std::string>().find(
                (dir / "nowhere.csv").string() + ": profile file not found"),
            std::string::npos)
      << by_id(rows, "missing");
  EXPECT_NE(by_id(rows, "swapped")["message"].get<std::string>().find(
                "is a rail profile (extension .ban) but was given as the wheel"),
            std::string::npos)
      << by_id(rows, "swapped");
  EXPECT_NE(by_id(rows, "swapped_csv")["message"].get<std::string>().find(
                "the rail profile looks like a wheel"),
            std::string::npos)
      << by_id(rows, "swapped_csv");
  EXPECT_EQ(run_cli(base + " --strict -q --out " + (dir / "strict").string()).exit_code, 1);
  // The manifest's own errors: exit 1, the line, nothing written.
  write(dir / "dup.csv", "id,wheel,rail\na,w,r\na,w,r\n");
  const auto dup = run_cli("batch --manifest " + (dir / "dup.csv").string() + " --out " +
                           (dir / "dup").string());
  EXPECT_EQ(dup.exit_code, 1);
  EXPECT_NE(dup.err.find("dup.csv:3: duplicate id 'a'"), std::string::npos) << dup.err;
  EXPECT_FALSE(fs::exists(dir / "dup"));
  const auto shard = run_cli(base + " --shard 3/2 --out " + (dir / "shard").string());
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_NE(shard.err.find("--shard '3/2': expected K/N with 1 <= K <= N"), std::string::npos)
      << shard.err;
  fs::create_directories(dir / "foreign");
  write(dir / "foreign/notes.txt", "mine");
  const auto foreign = run_cli(base + " --out " + (dir / "foreign").string());
  EXPECT_EQ(foreign.exit_code, 1);
  EXPECT_NE(foreign.err.find("holds no batch"), std::string::npos) << foreign.err;
  EXPECT_EQ(read(dir / "foreign/notes.txt"), "mine");
  EXPECT_EQ(fs::directory_entry(dir / "foreign").exists() &&
                std::distance(fs::directory_iterator(dir / "foreign"), fs::directory_iterator{}),
            1);
  const auto none = run_cli("batch --wheels '" + (dir / "*.whl").string() + "' --rails '" +
                            kProfiles + "/UIC60.csv' --out " + (dir / "none").string());
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("no file matches"), std::string::npos) << none.err;
}

// Every wheel with every rail from two patterns: W × R rows, the matrix and its heat map.
TEST(Batch, CrossPairingOfFilePatterns) {
  const fs::path dir = scratch("cross");
  for (const char* w : {"EN15302_WheelA.csv", "EN15302_WheelB.csv", "S1002.csv"})
    fs::copy_file(kProfiles + "/" + w, dir / w);
  fs::create_directories(dir / "rails");
  for (const char* r : {"EN15302_RailA.csv", "UIC60.csv"})
    fs::copy_file(kProfiles + "/" + r, dir / "rails" / r);
  const auto r = run_cli("batch --wheels '" + (dir / "*.csv").string() + "' --rails '" +
                         (dir / "rails/*.csv").string() + "' --analyses en15302 --out " +
                         (dir / "out").string() + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = rows_of(dir / "out");
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0]["id"], "EN15302_WheelA@EN15302_RailA");
  EXPECT_EQ(rows[5]["id"], "S1002@UIC60");
  for (const char* f : {"conicity_matrix.csv", "conicity_pairs.png", "conicity_pairs.svg",
                        "conicity_distribution.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "out/line.csv"));  // no chainage
  // The cone on rail A in the matrix: row "rails/EN15302_RailA.csv", the wheel B column.
  const std::string matrix = read(dir / "out/conicity_matrix.csv");
  EXPECT_NE(matrix.find("EN15302_RailA.csv,"), std::string::npos) << matrix;
  EXPECT_NE(matrix.find(",0.025000,"), std::string::npos) << matrix;
}

// An asymmetric pair (wheel_right): EN 15302 only, as the single run with --profile-right.
TEST(Batch, AsymmetricPairEqualsTheSingleRun) {
  const fs::path dir = scratch("asymmetric");
  const std::string wheel = kProfiles + "/S1002.csv", rail = kProfiles + "/UIC60.csv",
                    right = kProfiles + "/EN15302_WheelA.csv";
  write(dir / "pairs.csv",
        "id,wheel,rail,wheel_right\nasym," + wheel + "," + rail + "," + right + "\n");
  ASSERT_EQ(run_cli("batch --manifest " + (dir / "pairs.csv").string() + " --no-plots -q --out " +
                    (dir / "out").string())
                .exit_code,
            0);
  const nlohmann::json row = rows_of(dir / "out").at(0);
  const auto single = run_cli("--profile " + wheel + " --rail " + rail + " --profile-right " +
                              right + " --format json");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const nlohmann::json s = nlohmann::json::parse(single.out);
  ASSERT_EQ(row["status"], "ok") << row;
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(row["conicity"][i]["en15302_nonlinear"], s["conicity"][i]["en15302_nonlinear"]);
    EXPECT_TRUE(row["conicity"][i]["exact_3d"].is_null());
  }
  EXPECT_EQ(row["jumps_source"], "EN 15302 dr (independent wheels)");
  std::vector<double> a, b;
  for (const auto& j : row["jumps"]) a.push_back(j["y_mm"]);
  for (const auto& j : s["en15302_jumps"])
    if (std::abs(j["y_mm"].get<double>()) <= 6.0) b.push_back(j["y_mm"]);
  EXPECT_EQ(a, b);
}

// --detail: each pair's single-run results.json beside its row, with the same numbers.
TEST(Batch, DetailWritesEachPairsResults) {
  const fs::path dir = scratch("detail");
  write(dir / "pairs.csv",
        "id,wheel,rail\n"
        "a/b," +
            kProfiles + "/S1002.csv," + kProfiles + "/UIC60.csv\n");
  const auto r = run_cli("batch --manifest " + (dir / "pairs.csv").string() + " --detail " +
                         "--no-plots -q --out " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path file = dir / "out/pairs/a_b/results.json";  // '/' is not a folder
  ASSERT_TRUE(fs::exists(file));
  const nlohmann::json detail = nlohmann::json::parse(read(file));
  const nlohmann::json row = rows_of(dir / "out").at(0);
  EXPECT_EQ(detail["schema"], "wheelset-kin/1");
  EXPECT_TRUE(detail["taylor"]["alpha"].is_number());
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_EQ(detail["conicity"][i]["en15302_nonlinear"], row["conicity"][i]["en15302_nonlinear"]);
}

}  // namespace test_batch
