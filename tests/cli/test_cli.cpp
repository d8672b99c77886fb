// End-to-end tests of the wheelset-kin executable: the report on the bundled profiles agrees with
// the library, JSON holds the documented keys, bad input gives the documented exit codes and a
// message naming the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <unistd.h>

#include "../support/cli_runner.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace {

using wheelset::test_support::CliRun;
using wheelset::test_support::run_cli;

const std::string kProfiles = std::string(WHEELSET_PROFILE_DIR);
const std::string kBundled =
    "--profile " + kProfiles + "/S1002.csv --rail " + kProfiles + "/UIC60.csv";

TEST(Cli, JsonReportOnBundledProfilesAgreesWithLibrary) {
  const CliRun r = run_cli(kBundled + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("schema"), "wheelset-kin/1");
  for (const char* key : {"r_m", "d_m", "h", "contact_angle_rad", "wheel_s_mm", "rail_y_mm", "c2w",
                          "c3w", "c4w", "c2r", "c3r", "c4r"})
    EXPECT_TRUE(j.at("nominal").contains(key)) << key;
  for (const char* key : {"alpha", "wavelength_m", "klingel_alpha", "klingel_wavelength_m"})
    EXPECT_TRUE(j.at("linear").contains(key)) << key;
  // The backbone (CVODE): tan γe = 4π² r d / L² from the reported r, d, L; orbits close; the
  // conicity table's exact 3D column is the backbone's value at the same amplitude.
  ASSERT_TRUE(j.at("backbone").is_array());
  const double r_nominal = j["nominal"]["r_m"].get<double>();
  const double d_nominal = j["nominal"]["d_m"].get<double>();
  int closed = 0;
  for (const auto& b : j["backbone"]) {
    for (const char* key :
         {"lateral_amplitude_mm", "yaw_amplitude_rad", "roll_amplitude_rad", "frequency",
          "wavelength_m", "equivalent_conicity", "closure_error", "jumps"})
      EXPECT_TRUE(b.contains(key)) << key;
    if (!b["ok"].get<bool>()) continue;
    ++closed;
    const double L = b["wavelength_m"].get<double>();
    EXPECT_NEAR(b["equivalent_conicity"].get<double>(),
                4 * M_PI * M_PI * r_nominal * d_nominal / (L * L), 1e-12);
    EXPECT_LT(b["closure_error"].get<double>(), 1e-8);
    for (const auto& c : j["conicity"]) {
      const double da = c["amplitude_mm"].get<double>() - b["lateral_amplitude_mm"].get<double>();
      if (std::abs(da) < 1e-9) {
        EXPECT_DOUBLE_EQ(c["exact_3d"].get<double>(), b["equivalent_conicity"].get<double>());
      }
    }
  }
  EXPECT_GE(closed, 6);  // 0.5 … 6 mm close through the jumps
  // Taylor coefficients (AD): α from √(−a01 b10) equals the closed-form corrected eq. (8).
  for (const char* key : {"a01", "a03", "a21", "b10", "b30", "b12", "c00", "c20", "c02", "kappa",
                          "validity_lateral_mm"})
    EXPECT_TRUE(j.at("taylor").contains(key)) << key;
  EXPECT_NEAR(j["taylor"]["alpha"].get<double>(), j["linear"]["alpha"].get<double>(),
              1e-10 * j["linear"]["alpha"].get<double>());
  EXPECT_NEAR(j["taylor"]["c00"].get<double>(), j["nominal"]["r_m"].get<double>(), 1e-12);
  ASSERT_EQ(j.at("conicity").size(), 7u);
  for (const char* key :
       {"amplitude_mm", "en15302_nonlinear", "en15302_regression", "harmonic", "exact_3d"})
    EXPECT_TRUE(j["conicity"][0].contains(key)) << key;

  // Contact functions and jumps (keys of the README's JSON schema).
  ASSERT_TRUE(j.at("contact_functions").is_array());
  ASSERT_EQ(j["contact_functions"].size(), 201u);  // ±10 mm every 0.1 mm
  for (const char* key : {"y_mm", "roll_rad", "delta_r_mm", "r_left_mm", "r_right_mm",
                          "contact_angle_left_rad", "contact_angle_right_rad", "wheel_s_left_mm",
                          "wheel_s_right_mm", "rail_y_left_mm", "rail_y_right_mm"})
    EXPECT_TRUE(j["contact_functions"][0].contains(key)) << key;
  // Δr = r_right − r_left in every row, and odd in y.
  const auto& rows = j["contact_functions"];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_NEAR(rows[i]["delta_r_mm"].get<double>(),
                rows[i]["r_right_mm"].get<double>() - rows[i]["r_left_mm"].get<double>(), 1e-9);
    EXPECT_NEAR(rows[i]["delta_r_mm"].get<double>(),
                -rows[rows.size() - 1 - i]["delta_r_mm"].get<double>(), 1e-8);
  }
  ASSERT_TRUE(j.at("jumps").is_array());
  EXPECT_FALSE(j["jumps"].empty());  // S1002/UIC60 at 1:40 jumps (model notes)
  for (const char* key : {"y_mm", "side", "from_wheel_s_mm", "to_wheel_s_mm"})
    EXPECT_TRUE(j["jumps"][0].contains(key)) << key;

  // The same computation through the library.
  using namespace wheelset;
  const Track track(ProfileCurve::from_points(read_profile_csv(kProfiles + "/S1002.csv")),
                    ProfileCurve::from_points(read_profile_csv(kProfiles + "/UIC60.csv")),
                    TrackSetup{});
  const CentredContact c = find_centred_contact(track);
  EXPECT_DOUBLE_EQ(j["nominal"]["r_m"].get<double>(), c.rolling_radius);
  EXPECT_DOUBLE_EQ(j["nominal"]["d_m"].get<double>(), c.semi_gauge);
  EXPECT_DOUBLE_EQ(j["nominal"]["h"].get<double>(), c.conicity);
  EXPECT_DOUBLE_EQ(j["nominal"]["c2r"].get<double>(), c.rail_c[2]);
  // Klingel's α from the reported r, d, h (closed form √(h r/d)).
  EXPECT_NEAR(j["linear"]["klingel_alpha"].get<double>(),
              std::sqrt(c.conicity * c.rolling_radius / c.semi_gauge), 1e-15);
}

TEST(Cli, TextReportOnBundledProfiles) {
  const CliRun r = run_cli(kBundled);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("rolling radius r"), std::string::npos);
  EXPECT_NE(r.out.find("alpha/omega"), std::string::npos);
  EXPECT_TRUE(r.err.empty()) << r.err;
}

// --half-periods: the same orbits over half their periods (reversibility). The default run
// integrates the second half too, an independent check: the wavelengths agree to 1e-8, the
// mirror check stands in for the closure, and the first half holds half the jumps.
TEST(Cli, HalfPeriodsGiveTheOrbitsOfTheWholePeriods) {
  const std::string args = kBundled + " --format json --amplitudes 1,3,6";
  const CliRun full = run_cli(args), half = run_cli(args + " --half-periods");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  ASSERT_EQ(half.exit_code, 0) << half.err;
  const nlohmann::json f = nlohmann::json::parse(full.out), h = nlohmann::json::parse(half.out);
  EXPECT_EQ(f["input"]["half_periods"], false);
  EXPECT_EQ(h["input"]["half_periods"], true);
  ASSERT_EQ(f["backbone"].size(), 3u);
  ASSERT_EQ(h["backbone"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto &a = h["backbone"][i], &b = f["backbone"][i];
    ASSERT_TRUE(a["ok"] && b["ok"]) << a["message"] << b["message"];
    EXPECT_TRUE(a["by_reversibility"].get<bool>());
    EXPECT_FALSE(b["by_reversibility"].get<bool>());
    EXPECT_NEAR(a["wavelength_m"].get<double>(), b["wavelength_m"].get<double>(),
                1e-8 * b["wavelength_m"].get<double>());
    EXPECT_LT(a["closure_error"].get<double>(), 1e-8);
    EXPECT_EQ(2 * a["jumps"].size(), b["jumps"].size());
  }
  for (const auto& w : f["warnings"])  // S1002/UIC60 folds nowhere
    EXPECT_EQ(w.get<std::string>().find("barely ends"), std::string::npos) << w;
  const CliRun text = run_cli(kBundled + " --amplitudes 1 --half-periods");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("half a period by reversibility"), std::string::npos) << text.out;
}

// A fold is not reversible: an orbit whose first half holds one runs its whole period with
// --half-periods too (the same numbers as without it). The MiniProf pair at 1:40 has two folds
// of its contact branch at the verge, at |y| ≈ 1.9252 and 1.9258 mm: the gap curvature G*'' of
// the branch dips to zero there within ~1e-4 /m (against ~5 /m elsewhere), so whether a turning
// of the orbit folds, and on which side, is decided by rounding (a change of the chord's LU
// solve at the last bit moves the folds between the halves and the sides, and the whole
// period's L by up to 4.4e-7 at 3 mm where neither folds). The test asserts what holds whatever
// rounding decides: every orbit closes (at 1.95 and 2.6 mm the branch used to end within
// CVODE's last step after a fold event that found no minimum to move to, and CVODE stopped);
// a first-half fold runs the whole period; elsewhere the half period agrees with the whole one
// to that ill-conditioning (measured: up to 1.1e-6 where the whole period folds in its second
// half, 5.2e-7 where it passes the verges); and the warning of a one-sided fold count is given
// exactly where the jump lists show one.
TEST(Cli, HalfPeriodsRunTheWholePeriodThroughAFold) {
  const std::string dir = std::string(WHEELSET_SHARED_DIR) + "/refdata/profiles";
  const std::string args = "--profile " + dir + "/avg_wheel.whl --rail " + dir +
                           "/avg_HR.BAN --uncertainty 0 --format json --amplitudes "
                           "1.95,2,2.1,2.6,3,4,5";
  const CliRun full = run_cli(args), half = run_cli(args + " --half-periods");
  ASSERT_EQ(full.exit_code, 0) << full.err;
  ASSERT_EQ(half.exit_code, 0) << half.err;
  const nlohmann::json f = nlohmann::json::parse(full.out), h = nlohmann::json::parse(half.out);
  // The "barely ends" warnings of a run, by amplitude (the warning names it: "amplitude 3 mm").
  const auto one_sided_warning = [](const nlohmann::json& run, const nlohmann::json& orbit) {
    std::ostringstream name;
    name << "amplitude " << orbit["lateral_amplitude_mm"].get<double>() << " mm folds";
    for (const auto& w : run["warnings"]) {
      const std::string text = w.get<std::string>();
      if (text.find("barely ends") != std::string::npos &&
          text.find(name.str()) != std::string::npos)
        return true;
    }
    return false;
  };
  int whole = 0, halved = 0;
  for (std::size_t i = 0; i < f["backbone"].size(); ++i) {
    const auto &a = h["backbone"][i], &b = f["backbone"][i];
    SCOPED_TRACE(b["lateral_amplitude_mm"].dump());
    ASSERT_TRUE(a["ok"] && b["ok"]) << a["message"] << b["message"];
    EXPECT_EQ(b["missed_jumps"].get<int>(), 0);
    EXPECT_LT(b["closure_error"].get<double>(), 1e-8);
    bool fold_in_first_half = false;
    int folds[2] = {0, 0};
    for (const auto& j : b["jumps"]) {
      if (!j["fold"].get<bool>()) continue;
      ++folds[j["side"].get<std::string>() == "left" ? 0 : 1];
      fold_in_first_half =
          fold_in_first_half || j["time_rad"].get<double>() < 0.5 * b["period_rad"].get<double>();
    }
    EXPECT_EQ(a["by_reversibility"].get<bool>(), !fold_in_first_half);
    const double relative =
        std::abs(a["wavelength_m"].get<double>() / b["wavelength_m"].get<double>() - 1);
    if (fold_in_first_half) {
      ++whole;
      EXPECT_EQ(a["wavelength_m"], b["wavelength_m"]);  // the same whole-period integration
      EXPECT_EQ(a["closure_error"], b["closure_error"]);
    } else {
      ++halved;
      EXPECT_LT(relative, 3e-6);                          // the verges' ill-conditioning
      EXPECT_LT(a["closure_error"].get<double>(), 1e-8);  // the mirror check
    }
    // The whole period warns where its folds are one-sided; the half period where it ran the
    // whole period and that says so.
    EXPECT_EQ(one_sided_warning(f, b), folds[0] != folds[1]);
    EXPECT_EQ(one_sided_warning(h, a), fold_in_first_half && folds[0] != folds[1]);
  }
  EXPECT_GE(whole, 1);  // the fallback was exercised
  EXPECT_GE(halved, 2);
}

TEST(Cli, VersionAndHelp) {
  EXPECT_EQ(run_cli("--version").exit_code, 0);
  const CliRun help = run_cli("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Examples"), std::string::npos);
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(run_cli("--no-such-option").exit_code, 2);
  EXPECT_EQ(run_cli("--profile " + kProfiles + "/S1002.csv").exit_code, 2);  // --rail missing
  EXPECT_EQ(run_cli(kBundled + " --format xml").exit_code, 2);
  EXPECT_EQ(run_cli(kBundled + " --gauge 1.435").exit_code, 2);  // metres instead of mm
  // The yawed table and the poses are of the symmetric pair.
  EXPECT_EQ(run_cli(kBundled + " --rail-right " + kProfiles + "/UIC60.csv --yaw 1").exit_code, 2);
  EXPECT_EQ(run_cli(kBundled + " --yaw 500").exit_code, 2);  // beyond ±100 mrad
}

class CliInputErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("wheelset_cli_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::filesystem::path dir_;
};

TEST_F(CliInputErrors, MissingFile) {
  const CliRun r = run_cli("--profile /nonexistent/wheel.csv --rail " + kProfiles + "/UIC60.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent/wheel.csv"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CliInputErrors, MalformedCsvNamesFileAndLine) {
  std::string text = "s_mm,F_mm\n";
  for (int i = 0; i < 20; ++i) text += std::to_string(-50 + 5 * i) + ",0\n";
  text += "60,abc\n";
  const std::string bad = write("bad.csv", text);
  const CliRun r = run_cli("--profile " + bad + " --rail " + kProfiles + "/UIC60.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.csv:22"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CliInputErrors, ProfileInMetresIsCaught) {
  std::string text;
  for (int i = 0; i <= 130; ++i) text += std::to_string((-70 + i) * 1e-3) + ",0.0\n";
  const std::string metres = write("metres.csv", text);
  const CliRun r = run_cli("--profile " + metres + " --rail " + kProfiles + "/UIC60.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("units"), std::string::npos) << r.err;
}

TEST_F(CliInputErrors, SettingsWithoutContact) {
  // A flange-back spacing that puts the wheels far outside the rails: no contact zone.
  const CliRun r = run_cli(kBundled + " --flange-back 1600");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(CliInputErrors, DeltaRTableAloneGivesTheConeConicity) {
  // A cone's Δr = 2 h y: every method gives tan γe = h (closed form).
  std::string text = "y_mm,dr_mm\n";
  for (int i = -80; i <= 80; ++i)
    text += std::to_string(i / 10.0) + "," + std::to_string(0.3 * i / 10.0) + "\n";
  const std::string table = write("cone_dr.csv", text);
  const CliRun r = run_cli("--dr-table " + table + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("conicity").size(), 7u);
  for (const auto& c : j["conicity"]) {
    EXPECT_NEAR(c["en15302_nonlinear"].get<double>(), 0.15, 1e-5);
    EXPECT_NEAR(c["en15302_regression"].get<double>(), 0.15, 1e-9);
    EXPECT_NEAR(c["harmonic"].get<double>(), 0.15, 1e-9);
    EXPECT_TRUE(c.contains("exact_3d"));
  }
  // Mixing --dr-table with profiles is a usage error.
  EXPECT_EQ(run_cli("--dr-table " + table + " " + kBundled).exit_code, 2);
}

TEST(Cli, ReadsSimpackBenchmarkProfiles) {
  const std::string dir = std::string(WHEELSET_SHARED_DIR) + "/refdata/profiles";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no reference profiles at " << dir;
  // The Manchester benchmark rail is pre-inclined 1:40: --inclination 0.
  const CliRun r = run_cli("--profile " + dir + "/MBench_S1002_v3.prw --rail " + dir +
                           "/MBench_UIC60_v3.prr --inclination 0 --format json --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  // The same centred contact as the generated S1002/UIC60 at 1:40, within 0.05 mm.
  const CliRun generated = run_cli(kBundled + " --format json");
  const auto g = nlohmann::json::parse(generated.out);
  EXPECT_NEAR(j["nominal"]["wheel_s_mm"].get<double>(), g["nominal"]["wheel_s_mm"].get<double>(),
              0.05);
  EXPECT_NEAR(j["nominal"]["r_m"].get<double>(), g["nominal"]["r_m"].get<double>(), 1e-6);
  EXPECT_FALSE(r.err.empty());  // --verbose says what the reader applied (mirror.y, units)
}

// ---------------------------------------------------------------------------------------------
// --local: the paper's own setting. References: Klingel's closed form (cone on a knife edge),
// the corrected eq. (8) of the model notes evaluated here, and the value for a cone on a
// 300 mm crown (Ω/ω → 0.176859).

nlohmann::json run_json(const std::string& args) {
  const CliRun r = run_cli(args + " --format json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

// α/ω of the corrected eq. (8): α² = −a01 b10, a01 = −E_r/(E_r − E_w), b10 = h r/d,
// E_r = d c2r − h(1 + h²), E_w = d c2w − h(1 + h²) (model notes).
double corrected_eq8(double r, double d, double h, double c2w, double c2r) {
  const double er = d * c2r - h * (1 + h * h), ew = d * c2w - h * (1 + h * h);
  return std::sqrt(er / (er - ew) * h * r / d);
}

TEST(CliLocal, ConeOnKnifeEdgeGivesKlingel) {
  const double r = 0.46, d = 0.75, h = 0.05;
  const auto j = run_json("--local \"r=0.46,d=0.75,h=0.05,rail=knife\" --amplitudes 1,3");
  ASSERT_FALSE(j.is_null());
  const double klingel = std::sqrt(h * r / d);
  EXPECT_NEAR(j["linear"]["alpha"].get<double>(), klingel, 1e-6 * klingel);
  EXPECT_NEAR(j["linear"]["klingel_alpha"].get<double>(), klingel, 1e-15);
  EXPECT_NEAR(j["taylor"]["alpha"].get<double>(), klingel, 1e-6 * klingel);
  ASSERT_EQ(j["backbone"].size(), 2u);
  for (const auto& b : j["backbone"]) {
    ASSERT_TRUE(b["ok"].get<bool>()) << b["message"];
    // Klingel's motion is isochronous: Ω/ω = √(h r/d) at every amplitude.
    EXPECT_NEAR(b["frequency"].get<double>(), klingel, 1e-6 * klingel);
    EXPECT_NEAR(b["equivalent_conicity"].get<double>(), h, 1e-6 * h);
  }
  // The conicity of the rolling wheelset's Δr overstates h by 1/(1 − r h/d) (issue 6: the exact
  // lateral velocity is v ψ (1 − r h/d)); the exact 3D value is h.
  for (const auto& c : j["conicity"]) {
    EXPECT_NEAR(c["en15302_nonlinear"].get<double>(), h / (1 - r * h / d), 1e-4 * h);
    if (!c["exact_3d"].is_null()) {
      EXPECT_NEAR(c["exact_3d"].get<double>(), h, 1e-6 * h);
    }
  }
}

// --yaw, --yaw-per-mm and --poses on a cone (h) on knife-edge rails, whose contact lead is known
// in closed form: the edge is a line along the track, so the wheel normal at the contact is
// orthogonal to it, sin δ = −σ h tan ψ, and the lead −ρ sin δ cos ψ is σ h ρ sin ψ (σ = +1 left,
// −1 right; ρ the rolling radius). In the track frame the contact is at x = lead − σ (d + χ) sin ψ
// and on the edge, y = ∓d. ψ > 0 turns the leading end toward the left rail.
TEST_F(CliInputErrors, YawedTableAndPosesOnAConeOnKnifeEdges) {
  const double r = 0.46, d = 0.75, h = 0.05;
  const std::string poses = write("poses.txt", "# y_mm, yaw_mrad\n0, 5\n1.5 -3\n\n-2, 0\n");
  const auto j = run_json(
      "--local \"r=0.46,d=0.75,h=0.05,rail=knife\" --amplitudes 1 --yaw 4 "
      "--yaw-per-mm -2.4 --poses " +
      poses);
  ASSERT_FALSE(j.is_null());
  ASSERT_FALSE(j["contact_functions"].empty());
  for (const auto& row : j["contact_functions"]) {
    const double y = row["y_mm"].get<double>() * 1e-3;
    const double psi = 4e-3 - 2.4 * y;
    EXPECT_NEAR(row["yaw_rad"].get<double>(), psi, 1e-12);
    EXPECT_TRUE(row.contains("z_mm"));
    EXPECT_NEAR(row["contact_lead_left_mm"].get<double>(),
                h * row["r_left_mm"].get<double>() * std::sin(psi), 1e-9);
    EXPECT_NEAR(row["contact_lead_right_mm"].get<double>(),
                -h * row["r_right_mm"].get<double>() * std::sin(psi), 1e-9);
  }
  // The conicity is the yaw-0 one: h / (1 − r h/d) (the rolling wheelset's Δr).
  EXPECT_NEAR(j["conicity"][0]["en15302_nonlinear"].get<double>(), h / (1 - r * h / d), 1e-4 * h);
  ASSERT_EQ(j["poses"].size(), 3u);
  const double expected[3][2] = {{0.0, 5e-3}, {1.5e-3, -3e-3}, {-2e-3, 0.0}};
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& p = j["poses"][i];
    EXPECT_NEAR(p["y_mm"].get<double>() * 1e-3, expected[i][0], 1e-15);
    const double psi = expected[i][1];
    EXPECT_NEAR(p["yaw_mrad"].get<double>() * 1e-3, psi, 1e-15);
    for (const char* side : {"left", "right"}) {
      const double sigma = std::string(side) == "left" ? 1.0 : -1.0;
      const auto& w = p[side];
      const double rho = w["rolling_radius_mm"].get<double>() * 1e-3;
      const double chi = w["wheel_s_mm"].get<double>() * 1e-3;  // local: χ
      EXPECT_NEAR(rho, r - h * chi, 1e-12);
      EXPECT_NEAR(w["contact_lead_mm"].get<double>() * 1e-3, sigma * h * rho * std::sin(psi),
                  1e-12);
      EXPECT_NEAR(w["track_x_mm"].get<double>() * 1e-3,
                  sigma * h * rho * std::sin(psi) - sigma * (d + chi) * std::sin(psi), 1e-12);
      EXPECT_NEAR(w["track_y_mm"].get<double>() * 1e-3, -sigma * d, 5e-7);
      EXPECT_TRUE(w["competing"].is_null());  // a cone has no second contact
    }
  }
  // Δr at y = −2 mm, yaw 0: the rolling wheelset's 2 y h/(1 − r h/d).
  EXPECT_NEAR(j["poses"][2]["delta_r_mm"].get<double>() * 1e-3, 2 * -2e-3 * h / (1 - r * h / d),
              1e-6 * 4e-3 * h);
  // A malformed pose list names the file and line.
  const std::string bad = write("bad_poses.txt", "0, 1\n2, x\n");
  const CliRun e =
      run_cli("--local \"r=0.46,d=0.75,h=0.05,rail=knife\" --amplitudes 1 --poses " + bad);
  EXPECT_EQ(e.exit_code, 1);
  EXPECT_NE(e.err.find("bad_poses.txt:2"), std::string::npos) << e.err;
}

TEST(CliLocal, ConeOnCrownMatchesTheReferenceFrequency) {
  const auto j = run_json("--local \"r=0.46,d=0.75,h=0.05,rr=-0.3\" --yaw-amplitudes 0.0001");
  ASSERT_FALSE(j.is_null());
  EXPECT_NEAR(j["linear"]["alpha"].get<double>(), 0.176859, 5e-7);
  ASSERT_EQ(j["backbone"].size(), 1u);  // --yaw-amplitudes alone: no lateral amplitudes
  EXPECT_EQ(j["backbone"][0]["given"], "yaw");
  EXPECT_NEAR(j["backbone"][0]["yaw_amplitude_rad"].get<double>(), 1e-4, 1e-15);
  EXPECT_NEAR(j["backbone"][0]["frequency"].get<double>(), 0.176859, 5e-7);
}

TEST(CliLocal, ConeOnCrownConicityFromTheRollingWheelset) {
  // docs/theory.md: 4π² r d / L² = λ (1 − r h/d), λ the slope of the rolling wheelset's Δr; with
  // the closed-form α (0.176859) the exact value is α² d/r.
  const double r = 0.46, d = 0.75, h = 0.05, alpha = 0.176859;
  const auto j = run_json("--local \"r=0.46,d=0.75,h=0.05,rr=-0.3\" --amplitudes 1");
  ASSERT_FALSE(j.is_null());
  const double exact = alpha * alpha * d / r;
  const auto& c = j["conicity"][0];
  ASSERT_EQ(c["amplitude_mm"].get<double>(), 1.0);
  EXPECT_NEAR(c["exact_3d"].get<double>(), exact, 2e-4 * exact);
  EXPECT_NEAR(c["en15302_nonlinear"].get<double>(), exact / (1 - r * h / d), 2e-4 * exact);
}

TEST(CliLocal, PaperPolynomialsFollowTheCorrectedEquation8) {
  const auto j = run_json(
      "--local \"r=0.46,d=0.75,h=0.05,c2w=-1.5,c3w=4,c4w=30,c2r=-3.5,c3r=-20,c4r=400\" "
      "--amplitudes 0.5");
  ASSERT_FALSE(j.is_null());
  const double alpha = corrected_eq8(0.46, 0.75, 0.05, -1.5, -3.5);
  EXPECT_NEAR(j["linear"]["alpha"].get<double>(), alpha, 1e-12);
  EXPECT_NEAR(j["taylor"]["alpha"].get<double>(), alpha, 1e-10);
  EXPECT_DOUBLE_EQ(j["nominal"]["c4r"].get<double>(), 400.0);
  EXPECT_DOUBLE_EQ(j["nominal"]["c3w"].get<double>(), 4.0);
  // The orbit at 0.5 mm: Ω/ω = α (1 + κ A²) to the next order (A the reported yaw amplitude).
  const auto& b = j["backbone"][0];
  ASSERT_TRUE(b["ok"].get<bool>());
  const double a = b["yaw_amplitude_rad"].get<double>();
  const double kappa = j["taylor"]["kappa"].get<double>();
  EXPECT_NEAR(b["frequency"].get<double>(), alpha * (1 + kappa * a * a), 1e-3 * kappa * a * a);
}

TEST(CliLocal, BadSpecificationsAreUsageErrors) {
  for (const std::string spec : {"r=0.46,d=0.75", "r=0.46,d=0.75,h=0.05,c5w=1",
                                 "r=460,d=0.75,h=0.05", "r=0.46,d=0.75,h=0.05,rw=-0.5,c2w=1",
                                 "r=0.46,d=0.75,h=abc", "r=0.46,d=0.75,h=0.05,rail=x"}) {
    const CliRun r = run_cli("--local \"" + spec + "\"");
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_NE(r.err.find("--local"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  EXPECT_EQ(run_cli("--local \"r=0.46,d=0.75,h=0.05\" " + kBundled).exit_code, 2);  // both
  for (const std::string spec :
       {"r=0.46,d=0.75,h=0.05,wheel_extent=0", "r=0.46,d=0.75,h=0.05,rail_extent=50",
        "r=0.46,d=0.75,h=0.05,rail=knife,rail_extent=0.01"}) {
    const CliRun r = run_cli("--local \"" + spec + "\"");
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_NE(r.err.find("extent"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run_cli(kBundled + " --single-branch").exit_code, 2);  // only with --local
}

// The local model at any amplitude (issue 15): the paper's pair P1 on its default domains
// (|chi| <= 50 mm, |gamma| <= 30 mm) closes at a yaw amplitude of 0.01 rad; at 0.02 rad the left
// wheel's contact runs off the wheel's domain, and the row says so and what to change, not that
// CVODE failed (tests/unit/test_integrator_local_model.cpp checks where, against the solver).
const std::string kP1 = "r=0.46,d=0.75,h=0.05,c2w=-1.5,c3w=4,c4w=30,c2r=-3.5,c3r=-20,c4r=400";

TEST(CliLocal, AnOrbitLeavingADomainSaysWhereAndWhatToChange) {
  const auto j = run_json("--local \"" + kP1 + "\" --yaw-amplitudes 0.01,0.02");
  ASSERT_FALSE(j.is_null());
  EXPECT_DOUBLE_EQ(j["input"]["wheel_extent_m"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(j["input"]["rail_extent_m"].get<double>(), 0.03);
  EXPECT_FALSE(j["input"]["single_branch"].get<bool>());
  ASSERT_EQ(j["backbone"].size(), 2u);
  const auto& inside = j["backbone"][0];
  ASSERT_TRUE(inside["ok"].get<bool>()) << inside["message"];
  EXPECT_LT(inside["closure_error"].get<double>(), 1e-9);
  EXPECT_LT(inside["wheel_reach_mm"].get<double>(), 50.0);
  const auto& outside = j["backbone"][1];
  EXPECT_FALSE(outside["ok"].get<bool>());
  const std::string message = outside["message"];
  for (const char* part : {"left wheel", "chi = -50 mm", "lateral displacement",
                           "wheel_extent=0.05", "wheel_extent=0.08", "--single-branch"})
    EXPECT_NE(message.find(part), std::string::npos) << part << " in: " << message;
  EXPECT_EQ(message.find("CVODE"), std::string::npos) << message;
  EXPECT_EQ(message.find("convergence"), std::string::npos) << message;
  EXPECT_TRUE(outside["frequency"].is_null());

  // Given extents are reported (text and JSON) and used: on 80/50 mm the contact leaves at 80 mm.
  const auto w = run_json("--local \"" + kP1 +
                          ",wheel_extent=0.08,rail_extent=0.05\" "
                          "--amplitudes 1 --yaw-amplitudes 0.02");
  ASSERT_FALSE(w.is_null());
  EXPECT_DOUBLE_EQ(w["input"]["wheel_extent_m"].get<double>(), 0.08);
  EXPECT_DOUBLE_EQ(w["input"]["rail_extent_m"].get<double>(), 0.05);
  const std::string wider = w["backbone"][1]["message"];
  EXPECT_NE(wider.find("chi = -80 mm"), std::string::npos) << wider;
  EXPECT_NE(wider.find("wheel_extent=0.12"), std::string::npos) << wider;
  const CliRun text = run_cli("--local \"" + kP1 + ",wheel_extent=0.08\" --amplitudes 1");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("|chi| <= 80 mm (wheel_extent=0.08)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("|gamma| <= 30 mm (rail_extent=0.03)"), std::string::npos);
  EXPECT_NE(text.out.find("global check on"), std::string::npos);
}

TEST(CliLocal, SingleBranchIsThePapersModel) {
  // --single-branch: one branch, no global check, the domains grown as each orbit needs. P1
  // closes at 0.02 rad with its contact at |chi| ~ 88 mm, and its period is the one of the
  // library's single-branch integrator on domains wider than the orbit needs (so the growth
  // changes nothing but the reach; the unit test checks that orbit against an RK4). At 0.03 rad
  // the branch folds before the orbit's lateral turning point: the row says so.
  const auto j =
      run_json("--local \"" + kP1 + "\" --single-branch --yaw-amplitudes 0.01,0.02,0.03");
  ASSERT_FALSE(j.is_null());
  EXPECT_TRUE(j["input"]["single_branch"].get<bool>());
  EXPECT_NE(j["input"]["model"].get<std::string>().find("single contact branch"),
            std::string::npos);
  ASSERT_EQ(j["backbone"].size(), 3u);
  wheelset::IntegratorOptions options;
  options.single_branch = true;
  options.record_trajectory = false;
  wheelset::KinematicIntegrator wide(
      wheelset::ContactGeometry::local(
          0.46, 0.75,
          wheelset::ProfileCurve(wheelset::TaylorPolynomial{{0, 0.05, -1.5, 4, 30}}, -0.3, 0.3,
                                 "wheel"),
          wheelset::ProfileCurve(wheelset::TaylorPolynomial{{0, 0.05, -3.5, -20, 400}}, -0.3, 0.3,
                                 "rail")),
      options);
  for (int i = 0; i < 2; ++i) {
    const auto& b = j["backbone"][i];
    ASSERT_TRUE(b["ok"].get<bool>()) << b["message"];
    EXPECT_LT(b["closure_error"].get<double>(), 1e-9);
    const double a = b["yaw_amplitude_rad"].get<double>();
    const wheelset::Orbit o = wide.orbit(a, wheelset::AmplitudeKind::kYaw);
    ASSERT_TRUE(o.ok) << o.message;
    EXPECT_NEAR(b["period_rad"].get<double>(), o.period, 1e-12 * o.period);
    EXPECT_NEAR(b["wavelength_m"].get<double>(), o.wavelength, 1e-12 * o.wavelength);
  }
  EXPECT_GT(j["backbone"][1]["wheel_reach_mm"].get<double>(), 50.0);
  const auto& folded = j["backbone"][2];
  EXPECT_FALSE(folded["ok"].get<bool>());
  const std::string message = folded["message"];
  EXPECT_NE(message.find("fold"), std::string::npos) << message;
  EXPECT_EQ(message.find("CVODE"), std::string::npos) << message;

  const CliRun text = run_cli("--local \"" + kP1 + "\" --single-branch --yaw-amplitudes 0.02");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("local model, single contact branch"), std::string::npos) << text.out;
}

// ---------------------------------------------------------------------------------------------
// --out DIR: results.json, CSV tables, PNG and SVG plots, written atomically.

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Width and height from a PNG's IHDR chunk (0, 0 if it is not a PNG).
std::array<unsigned, 2> png_size(const std::string& bytes) {
  static const std::string signature = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, signature) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    return {0, 0};
  auto be32 = [&](std::size_t i) {
    unsigned v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[i + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

class CliOut : public CliInputErrors {};

TEST_F(CliOut, WritesResultsTablesAndPlots) {
  const auto out = dir_ / "result";
  const CliRun r = run_cli(kBundled + " --amplitudes 1,3 --format json --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // results.json is the stdout document.
  const auto stdout_json = nlohmann::json::parse(r.out);
  const auto file_json = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(file_json, stdout_json);
  // CSV tables: a header and one row per table entry.
  EXPECT_EQ(count_lines(slurp(out / "contact_functions.csv")), 1u + 2001u);  // ±10 mm, 0.01 mm
  EXPECT_EQ(count_lines(slurp(out / "backbone.csv")), 1u + 2u);
  EXPECT_EQ(count_lines(slurp(out / "conicity.csv")), 1u + 7u);
  EXPECT_EQ(count_lines(slurp(out / "jumps.csv")), 1u + stdout_json["jumps"].size());
  EXPECT_EQ(count_lines(slurp(out / "en15302_delta_r.csv")), 1u + 201u);
  for (const char* name : {"trajectory_lateral_1mm.csv", "trajectory_lateral_3mm.csv"}) {
    std::ifstream in(out / name);
    ASSERT_TRUE(in) << name;
    std::string header, first, line, last;
    std::getline(in, header);
    EXPECT_EQ(header.rfind("spin_rad,yaw_rad,roll_rad,x_m,y_m", 0), 0u) << header;
    std::getline(in, first);
    while (std::getline(in, line)) last = line;
    // The practitioner's lateral amplitude at the start: |y| = A (y column, metres).
    auto field = [](const std::string& row, int index) {
      std::stringstream ss(row);
      std::string cell;
      for (int i = 0; i <= index; ++i) std::getline(ss, cell, ',');
      return std::stod(cell);
    };
    const double amplitude = std::string(name).find("1mm") != std::string::npos ? 1e-3 : 3e-3;
    EXPECT_NEAR(std::abs(field(first, 4)), amplitude, 1e-9);
    EXPECT_NEAR(field(last, 4), field(first, 4), 1e-8);  // the orbit closes
  }
  // Plots: valid PNG of the documented size, and SVG documents.
  for (const char* stem : {"profiles", "contact_functions", "phase_portrait", "backbone"}) {
    const auto size = png_size(slurp(out / (std::string(stem) + ".png")));
    EXPECT_GT(size[0], 600u) << stem;
    EXPECT_GT(size[1], 400u) << stem;
    const std::string svg = slurp(out / (std::string(stem) + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << stem;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << stem;
  }
  // No temporary folder is left beside the result.
  for (const auto& e : std::filesystem::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST_F(CliOut, NoPlotsAndReplacingAnEarlierResult) {
  const auto out = dir_ / "result";
  ASSERT_EQ(run_cli(kBundled + " --amplitudes 1 -q --out " + out.string()).exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(out / "profiles.png"));
  // A second run into the same folder replaces it.
  const CliRun r = run_cli(kBundled + " --amplitudes 2 -q --no-plots --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());  // --quiet
  EXPECT_FALSE(std::filesystem::exists(out / "profiles.png"));
  EXPECT_FALSE(std::filesystem::exists(out / "trajectory_lateral_1mm.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "trajectory_lateral_2mm.csv"));
}

TEST_F(CliOut, FailedRunLeavesNoFolder) {
  const auto out = dir_ / "result";
  const CliRun r = run_cli("--profile /nonexistent/wheel.csv --rail " + kProfiles +
                           "/UIC60.csv --out " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(CliOut, RefusesAFolderThatIsNotAResult) {
  const auto out = dir_ / "precious";
  std::filesystem::create_directories(out);
  write("precious/notes.txt", "keep me");
  const CliRun r = run_cli(kBundled + " --amplitudes 1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(slurp(out / "notes.txt"), "keep me");
  EXPECT_FALSE(std::filesystem::exists(out / "results.json"));
}

TEST_F(CliOut, LocalProfilesToo) {
  const auto out = dir_ / "local";
  const CliRun r =
      run_cli("--local \"r=0.46,d=0.75,h=0.05,rr=-0.3\" --amplitudes 2 -q --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(png_size(slurp(out / "profiles.png"))[0], 0u);
  EXPECT_TRUE(std::filesystem::exists(out / "trajectory_lateral_2mm.csv"));
  EXPECT_FALSE(std::filesystem::exists(out / "en15302_delta_r.csv"));  // no EN 15302 set-up
}

TEST(Cli, SmoothingCheckIsReported) {
  const auto j = run_json(kBundled + " --amplitudes 1 --smoothing-check 2");
  ASSERT_FALSE(j.is_null());
  ASSERT_TRUE(j.contains("smoothing_check"));
  EXPECT_EQ(j["smoothing_check"]["used"]["wavelength_mm"].get<double>(), 0.0);
  EXPECT_EQ(j["smoothing_check"]["other"]["wavelength_mm"].get<double>(), 2.0);
  // The used level repeats the report's own values.
  EXPECT_DOUBLE_EQ(j["smoothing_check"]["used"]["c2r"].get<double>(),
                   j["nominal"]["c2r"].get<double>());
  EXPECT_DOUBLE_EQ(j["smoothing_check"]["used"]["alpha"].get<double>(),
                   j["linear"]["alpha"].get<double>());
  // A 2 mm filter changes the wheel's c4 (the S1002 tread has knots 5 mm apart or less) but
  // keeps c2 of the rail's R300 crown to better than 1 %.
  const double c2r0 = j["smoothing_check"]["used"]["c2r"].get<double>();
  EXPECT_NEAR(j["smoothing_check"]["other"]["c2r"].get<double>(), c2r0, 0.01 * std::abs(c2r0));
  EXPECT_NE(j["smoothing_check"]["other"]["c4w"].get<double>(),
            j["smoothing_check"]["used"]["c4w"].get<double>());
  EXPECT_FALSE(
      run_json(kBundled + " --amplitudes 1 --smoothing-check 0").contains("smoothing_check"));
}

// ---------------------------------------------------------------------------------------------
// Different left and right profiles: the EN 15302 part. References: the symmetric run (the
// same profiles given as the right side take the asymmetric path), and a right wheel radius
// 1 mm smaller, which lowers every independent-wheel Δr by exactly 1 mm (the wheel's profile
// function and so its contact point are unchanged).

TEST(CliAsymmetric, SameProfilesOnTheRightReproduceTheSymmetricResult) {
  const auto sym = run_json(kBundled + " --amplitudes 1");
  const auto asym = run_json(kBundled + " --profile-right " + kProfiles + "/S1002.csv");
  ASSERT_FALSE(sym.is_null());
  ASSERT_FALSE(asym.is_null());
  ASSERT_TRUE(asym.contains("nominal_right"));
  EXPECT_DOUBLE_EQ(asym["nominal_right"]["r_m"].get<double>(), sym["nominal"]["r_m"].get<double>());
  ASSERT_EQ(asym["en15302_delta_r"].size(), sym["en15302_delta_r"].size());
  for (std::size_t i = 0; i < sym["en15302_delta_r"].size(); ++i)
    EXPECT_NEAR(asym["en15302_delta_r"][i]["delta_r_mm"].get<double>(),
                sym["en15302_delta_r"][i]["delta_r_mm"].get<double>(), 1e-12);
  ASSERT_EQ(asym["conicity"].size(), sym["conicity"].size());
  for (std::size_t i = 0; i < sym["conicity"].size(); ++i)
    EXPECT_NEAR(asym["conicity"][i]["en15302_nonlinear"].get<double>(),
                sym["conicity"][i]["en15302_nonlinear"].get<double>(), 1e-12);
  EXPECT_TRUE(asym["backbone"].empty());  // the 3D kinematics need a symmetric pair ...
  bool said = false;                      // ... and the report says so
  for (const auto& w : asym["warnings"])
    said = said || w.get<std::string>().find("symmetric pair") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(CliAsymmetric, SmallerRightWheelShiftsDeltaR) {
  const auto sym = run_json(kBundled + " --amplitudes 1");
  const auto asym = run_json(kBundled + " --radius-right 459");
  ASSERT_FALSE(asym.is_null());
  EXPECT_NEAR(asym["nominal_right"]["r_m"].get<double>(),
              sym["nominal"]["r_m"].get<double>() - 1e-3, 1e-12);
  EXPECT_NEAR(asym["input"]["nominal_radius_right_mm"].get<double>(), 459.0, 1e-12);
  const auto& a = asym["en15302_delta_r"];
  const auto& b = sym["en15302_delta_r"];
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i]["y_mm"].get<double>(), b[i]["y_mm"].get<double>(), 1e-12);
    EXPECT_NEAR(a[i]["delta_r_mm"].get<double>(), b[i]["delta_r_mm"].get<double>() - 1.0, 1e-9);
  }
}

TEST_F(CliOut, AsymmetricPairWritesTheConicityFigure) {
  const auto out = dir_ / "asym";
  const CliRun r = run_cli(kBundled + " --radius-right 459 -q --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(png_size(slurp(out / "conicity.png"))[0], 0u);
  EXPECT_TRUE(std::filesystem::exists(out / "en15302_delta_r.csv"));
  EXPECT_TRUE(nlohmann::json::parse(slurp(out / "results.json")).contains("nominal_right"));
  EXPECT_EQ(run_cli("--local \"r=0.46,d=0.75,h=0.05\" --radius-right 459").exit_code, 2);
}

TEST(Cli, PreInclinedRailInclinedAgainWarns) {
  // EN 15302 rail A is pre-inclined 1:20 (docs: profiles.md); inclining it by 1:40 again is
  // almost certainly a mistake, and the report says so. With --inclination 0 it does not.
  const std::string pair =
      "--profile " + kProfiles + "/EN15302_WheelA.csv --rail " + kProfiles + "/EN15302_RailA.csv";
  auto warned = [](const nlohmann::json& j) {
    for (const auto& w : j["warnings"])
      if (w.get<std::string>().find("already inclined") != std::string::npos) return true;
    return false;
  };
  const auto again = run_json(pair + " --amplitudes 1 --inclination 40");
  ASSERT_FALSE(again.is_null());
  EXPECT_TRUE(warned(again)) << again["warnings"];
  const auto once = run_json(pair + " --amplitudes 1 --inclination 0");
  ASSERT_FALSE(once.is_null());
  EXPECT_FALSE(warned(once)) << once["warnings"];
}

// Measured profiles (README, "Measured profiles"): `perturb` writes S1002 and UIC60 as an
// instrument with σ = 5 µm at 0.2 mm records them (the injected, known level); the run
// recognises them as measured, recovers σ within 15 % (profile/noise.hpp's tolerance on this
// pair) and smooths them by default; the bundled generated files are left alone; unsmoothed,
// the run says the profiles are too rough and reports no orbit with missed jumps as ok.
TEST(Cli, PerturbedProfilesAreMeasuredAndSmoothedByDefault) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("wheelset_cli_perturb_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string wheel = (dir / "wheel.csv").string(), rail = (dir / "rail.csv").string();
  ASSERT_EQ(run_cli("perturb --profile " + kProfiles + "/S1002.csv --out " + wheel +
                    " --sigma-um 5 --step-mm 0.2 --seed 3")
                .exit_code,
            0);
  ASSERT_EQ(run_cli("perturb --rail " + kProfiles + "/UIC60.csv --out " + rail +
                    " --sigma-um 5 --step-mm 0.2 --seed 4")
                .exit_code,
            0);
  const std::string pair = "--profile " + wheel + " --rail " + rail;
  // 4 replicas of --uncertainty (16 by default): the JSON keys of the spreads (uncertainty.hpp).
  const auto j = run_json(pair + " --amplitudes 3 --uncertainty 4");
  ASSERT_FALSE(j.is_null());
  for (const char* side : {"wheel", "rail"}) {
    const auto& p = j["profiles"][side];
    EXPECT_TRUE(p["measured"].get<bool>()) << side;
    EXPECT_NEAR(p["noise_sigma_mm"].get<double>() / 5e-3, 1.0, 0.15) << side;
    EXPECT_EQ(p["smoothing_rule"].get<std::string>(), "discrepancy principle") << side;
    EXPECT_GT(p["smoothing_mm"].get<double>(), 1.0) << side;
    EXPECT_EQ(j["uncertainty"]["noise_sigma_mm"][side].get<double>(),
              p["noise_sigma_mm"].get<double>())
        << side;
  }
  const auto& u = j["uncertainty"];
  ASSERT_TRUE(u.is_object()) << j["warnings"];
  EXPECT_EQ(u["replicas"].get<int>(), 4);
  for (const char* key : {"r_m", "d_m", "h", "c2w", "c2r", "alpha"}) {
    const auto& s = u["nominal"][key];
    ASSERT_TRUE(s.is_object()) << key;
    EXPECT_LE(s["p05"].get<double>(), s["p50"].get<double>()) << key;
    EXPECT_LE(s["p50"].get<double>(), s["p95"].get<double>()) << key;
  }
  ASSERT_EQ(u["conicity"].size(), j["conicity"].size());
  EXPECT_EQ(u["conicity"][2]["amplitude_mm"].get<double>(), 3.0);
  EXPECT_EQ(u["conicity"][2]["en15302_nonlinear"]["count"].get<int>(), 4);
  ASSERT_EQ(u["backbone"].size(), 1u);
  EXPECT_EQ(u["backbone"][0]["lateral_amplitude_mm"].get<double>(), 3.0);
  const CliRun text = run_cli(pair + " --amplitudes 3 --uncertainty 4");
  EXPECT_NE(text.out.find("Uncertainty from the measurement noise (4 replicas"), std::string::npos);
  EXPECT_NE(text.out.find(" … "), std::string::npos) << text.out;
  // Unsmoothed: the rough-profile warning (no replicas: they are not what this checks).
  const auto off = run_json(pair + " --amplitudes 3 --smoothing 0 --uncertainty 0");
  ASSERT_FALSE(off.is_null());
  bool warned = false;
  for (const auto& w : off["warnings"])
    if (w.get<std::string>().find("without smoothing") != std::string::npos) warned = true;
  EXPECT_TRUE(warned) << off["warnings"];
  for (const auto& b : off["backbone"]) {
    if (b["ok"].get<bool>()) {
      EXPECT_EQ(b["missed_jumps"].get<int>(), 0) << b;
    }
  }
  EXPECT_EQ(off["profiles"]["wheel"]["smoothing_mm"].get<double>(), 0.0);
  std::filesystem::remove_all(dir);

  const auto generated = run_json(kBundled + " --amplitudes 1");
  ASSERT_FALSE(generated.is_null());
  for (const char* side : {"wheel", "rail"}) {
    EXPECT_FALSE(generated["profiles"][side]["measured"].get<bool>()) << side;
    EXPECT_EQ(generated["profiles"][side]["smoothing_mm"].get<double>(), 0.0) << side;
  }
}

}  // namespace
