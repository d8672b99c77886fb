// The wheelset-kin command line: options (CLI11) and the order of work. The computation is in
// analysis.cpp, the report in report.cpp, the output folder in output_folder.cpp; every number
// comes from include/wheelset/.
#include "cli.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "analysis.hpp"
#include "batch.hpp"
#include "conicity_map.hpp"
#include "output_folder.hpp"
#include "perturb.hpp"
#include "report.hpp"
#include "tsi.hpp"

#ifndef WHEELSET_VERSION
#define WHEELSET_VERSION "unknown"
#endif

namespace wheelset::cli {
namespace {

// Progress lines on stderr, for work that takes over about a second, on a terminal only.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled), start_(Clock::now()) {}
  ~Progress() { clear(); }
  void operator()(const std::string& stage, std::size_t done, std::size_t total) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (elapsed < 0.8) return;
    std::string line =
        total > 1 ? fmt::format("wheelset-kin: {} {}/{} ({:.1f} s)", stage, done, total, elapsed)
                  : fmt::format("wheelset-kin: {} ({:.1f} s)", stage, elapsed);
    fmt::print(stderr, "\r{:<78}", line);
    std::fflush(stderr);
    shown_ = true;
  }
  void clear() {
    if (shown_) fmt::print(stderr, "\r{:78}\r", "");
    shown_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_, shown_ = false;
  Clock::time_point start_;
};

int input_error(const std::string& what) {
  std::cerr << "wheelset-kin: error: " << what << '\n';
  return 1;
}

// The options whose counts parse_options() needs after parsing.
struct OptionHandles {
  CLI::Option* yaw;
  CLI::Option* amplitudes;
};

constexpr const char* kDescription =
    "wheelset-kin: exact nonlinear kinematics of a railway wheelset on straight track.\n"
    "Places the wheel and rail profiles on the track, finds the centred contact globally and\n"
    "reports r, d, h and the local profile derivatives; the linear frequency (corrected eq. 8)\n"
    "and Klingel's; the Taylor coefficients of eq. (6), kappa and beta; the contact functions\n"
    "with their jumps; the nonlinear oscillation through the jumps (CVODE) and the equivalent\n"
    "conicity (EN 15302 methods beside the exact 3D value).";

// The option definitions: the CLI11 options of an Options, their checks and exclusions. Returns
// the options whose counts the validation needs.
OptionHandles define_options(CLI::App& app, Options& o) {
  app.footer(
      "Examples:\n"
      "  wheelset-kin --profile profiles/S1002.csv --rail profiles/UIC60.csv\n"
      "  wheelset-kin --profile profiles/S1002.csv --rail profiles/UIC60.csv --inclination 20\n"
      "  wheelset-kin --profile W.csv --rail R.csv --format json > result.json\n"
      "  wheelset-kin --profile W.prw --rail R.prr --out results/   (CSV tables, plots)\n"
      "  wheelset-kin --local \"r=0.46,d=0.75,h=0.05,c2w=-1.5,c3w=4,c4w=30,c2r=-3.5,c3r=-20,"
      "c4r=400\"\n"
      "  wheelset-kin --local \"r=0.46,d=0.75,h=0.05,rail=knife\"   (Klingel's cone)\n"
      "  wheelset-kin --dr-table dr.csv   (equivalent conicity of a delta-r table)\n"
      "Profile files: CSV (two columns in mm), SIMPACK .prw/.prr, MiniProf .whl/.ban; see README.\n"
      "CSV wheel: s from the taping line (+ toward the field side), F positive toward larger\n"
      "radius. CSV rail: y (+ toward the field side), z up, origin at the top of the head,\n"
      "un-inclined unless --inclination 0.\n"
      "--local: SI units (m, 1/m, ...); c_w(chi) = h chi + c2w chi^2/2 + c3w chi^3/6 + c4w "
      "chi^4/24,\n"
      "chi and gamma outward, wheel radius r - c_w(chi); rw=R / rr=R: circular arcs of signed\n"
      "radius R [m] (R < 0 curved like a rail crown, c'' < 0); rail=knife: a knife-edge rail;\n"
      "wheel_extent=E, rail_extent=E: the domains |chi|, |gamma| <= E [m] (0.05, 0.03).\n"
      "Exit codes: 0 done, 1 input or computation failure, 2 usage error.");
  auto* wheel_option = app.add_option("--profile,-w", o.wheel_file,
                                      "wheel profile file (CSV s_mm,F_mm; .prw; .whl)");
  auto* rail_option =
      app.add_option("--rail,-r", o.rail_file, "rail profile file (CSV y_mm,z_mm; .prr; .ban)");
  auto* wheel_right_option = app.add_option(
      "--profile-right", o.wheel_right_file,
      "a different right wheel (EN 15302 dr and conicity only; default: as --profile)");
  auto* rail_right_option =
      app.add_option("--rail-right", o.rail_right_file,
                     "a different right rail (EN 15302 dr and conicity only; default: as --rail)");
  auto* radius_right_option =
      app.add_option("--radius-right", o.radius_right_mm,
                     "a different right wheel radius at the taping line [mm] (EN 15302 only)")
          ->check(CLI::Range(100.0, 1500.0));
  auto* local_option = app.add_option(
      "--local", o.local,
      "local profile functions instead of files, e.g. \"r=0.46,d=0.75,h=0.05,c2r=-3.5\"");
  auto* dr_option = app.add_option(
      "--dr-table", o.dr_table,
      "evaluate a delta-r table alone: two columns y, delta r in mm (y > 0 toward the right rail)");
  auto* single_branch_option = app.add_flag(
      "--single-branch", o.single_branch,
      "with --local: the paper's model, orbits on one contact branch of the local functions (no "
      "global check; the domains grow as an orbit needs)");
  single_branch_option->needs(local_option);
  app.add_flag("--half-periods", o.half_periods,
               "end each orbit at its first half period, where reversibility makes the rest its "
               "mirror image: half the integration time; the closure column is then the mirror "
               "check (y and roll at T/2 against -A and the start's -roll) and the jumps those of "
               "the first half; an orbit with a fold runs its whole period");
  wheel_option->excludes(dr_option)->excludes(local_option);
  rail_option->excludes(dr_option)->excludes(local_option);
  local_option->excludes(dr_option);
  for (auto* right : {wheel_right_option, rail_right_option, radius_right_option}) {
    right->excludes(dr_option)->excludes(local_option);
    right->needs(wheel_option)->needs(rail_option);
  }
  app.add_option("--gauge", o.gauge_mm, "track gauge [mm], 14 mm below the top of rail")
      ->capture_default_str()
      ->check(CLI::Range(1000.0, 1700.0));
  app.add_option("--inclination", o.inclination,
                 "rail inclination 1:N (40 means 1:40); 0 if the rail file is already inclined")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--flange-back", o.flange_back_mm, "flange-back (back-to-back) spacing [mm]")
      ->capture_default_str()
      ->check(CLI::Range(900.0, 1700.0));
  app.add_option("--radius", o.radius_mm, "nominal rolling radius at the taping line [mm]")
      ->capture_default_str()
      ->check(CLI::Range(100.0, 1500.0));
  app.add_option("--smoothing", o.smoothing_mm,
                 "profile smoothing: filter wavelength [mm] for both profiles (0: interpolate "
                 "the points; default: off for generated profiles, for measured ones the "
                 "wavelength at which the change the smoothing makes matches the noise level)")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--smoothing-check", o.smoothing_check_mm,
                 "second smoothing level [mm] whose effect on c2..c4, alpha and the 3 mm "
                 "conicity is reported (default: twice --smoothing, or 1 mm; 0: off)")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--uncertainty", o.uncertainty,
                 "replicas of the measurement (noise at each profile's estimated sigma, run on "
                 "threads) that give every headline number its 5-95 % spread (default: 16 for "
                 "measured profiles, 0 for generated ones; 0: off)")
      ->check(CLI::Range(0, 1000));
  auto* amplitudes_option =
      app.add_option("--amplitudes", o.amplitudes_mm,
                     "lateral amplitudes of the nonlinear orbits [mm], comma separated")
          ->delimiter(',')
          ->capture_default_str()
          ->check(CLI::Range(1e-3, 30.0));
  auto* yaw_option =
      app.add_option("--yaw-amplitudes", o.yaw_amplitudes_rad,
                     "yaw amplitudes of further orbits [rad], comma separated (the paper's "
                     "measure; alone unless --amplitudes is given too)")
          ->delimiter(',')
          ->check(CLI::Range(1e-6, 0.2));
  auto* table_yaw_option =
      app.add_option(
             "--yaw", o.yaw_mrad,
             "constant yaw of the contact-function table [mrad] (positive turns the leading "
             "end toward the LEFT rail; CONTACT's yaw is the negative: docs/conventions.md)")
          ->check(CLI::Range(-100.0, 100.0));
  auto* yaw_per_mm_option =
      app.add_option("--yaw-per-mm", o.yaw_per_mm_mrad,
                     "yaw proportional to the shift y [mrad per mm], added to --yaw (Manchester "
                     "benchmark A-2.2: -2.4, CONTACT's +2.4)")
          ->check(CLI::Range(-20.0, 20.0));
  auto* poses_option =
      app.add_option("--poses", o.poses_file,
                     "file of poses \"y_mm, yaw_mrad\" per line: the full contact state of each")
          ->check(CLI::ExistingFile);
  app.add_option("--pose-gap", o.pose_gap_mm,
                 "with --poses: report competing contacts within this gap [mm]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  // The contact functions and poses are of the symmetric pair (the exact 3D kinematics).
  for (auto* pose_option : {table_yaw_option, yaw_per_mm_option, poses_option}) {
    pose_option->excludes(dr_option);
    for (auto* right : {wheel_right_option, rail_right_option, radius_right_option})
      pose_option->excludes(right);
  }
  app.add_option("--rtol", o.rtol, "relative tolerance of the CVODE integration")
      ->capture_default_str()
      ->check(CLI::Range(1e-13, 1e-3));
  app.add_option("--out", o.out_dir,
                 "write results.json, CSV tables and plots (PNG, SVG) into this folder "
                 "(created; replaced only if it holds exactly an earlier wheelset-kin result, as "
                 "its manifest .wheelset-kin-output.json lists it)");
  app.add_flag("--force-replace", o.force_replace,
               "with --out: move a folder that is not a wheelset-kin result aside to "
               "DIR.old-<time> instead of refusing it (nothing is deleted)");
  app.add_flag("--no-plots", o.no_plots, "with --out: CSV and JSON only, no plots");
  app.add_option("--format", o.format, "report format on stdout")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json"}));
  app.add_flag("--quiet,-q", o.quiet, "print nothing but errors (exit code tells the result)");
  app.add_flag("--verbose,-v", o.verbose,
               "say on stderr what the profile readers applied (mirror, units, trimming)");
  app.set_version_flag("--version", std::string("wheelset-kin ") + WHEELSET_VERSION);
  return {yaw_option, amplitudes_option};
}

// The validation of the option combinations (after CLI11's own checks). Returns the exit code
// when the run ends here (help, version, usage error), nothing when it goes on.
std::optional<int> parse_options(CLI::App& app, const OptionHandles& handles, int argc, char** argv,
                                 Options& o) {
  try {
    app.parse(argc, argv);
    if (o.dr_table.empty() && o.local.empty() && (o.wheel_file.empty() || o.rail_file.empty()))
      throw CLI::RequiredError("--profile and --rail (or --local, or --dr-table)");
    if (handles.yaw->count() > 0 && handles.amplitudes->count() == 0) o.amplitudes_mm.clear();
    if (!o.local.empty()) (void)parse_local_specification(o.local);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "wheelset-kin: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  }
  return std::nullopt;
}

// Dispatch, --dr-table: the equivalent conicity of a delta-r table alone.
int run_dr_table(const Options& o) {
  const auto table = conicity_table(DeltaRFunction::read(o.dr_table));
  if (o.quiet) return 0;
  if (o.format == "json") {
    nlohmann::json j;
    j["schema"] = "wheelset-kin/1";
    j["input"] = {{"dr_table", o.dr_table}};
    j["conicity"] = conicity_json(table);
    std::cout << j.dump(2) << '\n';
  } else {
    fmt::print("Equivalent conicity of {}\n", o.dr_table);
    print_conicity(table);
  }
  return 0;
}

// Output: the notes on stderr (--force-replace, a kept earlier result, --verbose timings).
void print_run_notes(const Options& o, const Result& res, const ReplaceOutcome& outcome,
                     std::chrono::steady_clock::time_point before_output) {
  if (!outcome.moved_aside.empty() && !o.quiet)
    fmt::print(stderr, "wheelset-kin: --force-replace: the earlier {} was moved to {}\n", o.out_dir,
               outcome.moved_aside.string());
  if (!outcome.old_kept.empty())
    fmt::print(stderr,
               "wheelset-kin: warning: the earlier result changed during the run and was kept "
               "at {}; delete it when it is not needed\n",
               outcome.old_kept.string());
  if (o.verbose) {
    for (const auto& [stage, seconds] : res.timings)
      fmt::print(stderr, "wheelset-kin: {:<36} {:7.3f} s\n", stage, seconds);
    if (!o.out_dir.empty())
      fmt::print(
          stderr, "wheelset-kin: {:<36} {:7.3f} s\n", "output folder",
          std::chrono::duration<double>(std::chrono::steady_clock::now() - before_output).count());
  }
}

// Dispatch, the main job: compute, the --out folder, then the report (text or JSON) on stdout.
int run_analysis(const Options& o) {
  if (!o.out_dir.empty()) check_output_folder(o);
  Progress progress(o.progress);
  const auto report = [&](const std::string& stage, std::size_t done, std::size_t total) {
    progress(stage, done, total);
  };
  const Result res = compute(o, report);
  const auto before_output = std::chrono::steady_clock::now();
  ReplaceOutcome outcome;
  if (!o.out_dir.empty()) outcome = write_output_folder(o, res, report);
  progress.clear();
  print_run_notes(o, res, outcome, before_output);
  if (o.quiet) return 0;
  if (o.format == "json")
    std::cout << to_json(o, res).dump(2) << '\n';
  else
    print_text(o, res);
  return 0;
}

// Dispatch of a validated Options (--dr-table or the main job), its errors as exit codes.
int run_validated(const Options& o) {
  try {
    if (!o.dr_table.empty()) return run_dr_table(o);
    return run_analysis(o);
  } catch (const InputError& e) {
    return input_error(e.what());
  } catch (const OutputError& e) {
    return input_error(e.what());
  } catch (const ComputationError& e) {
    std::cerr << "wheelset-kin: the computation failed: " << e.what()
              << " (not a problem of the input files; please report it with them)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "wheelset-kin: internal error: " << e.what()
              << " (please report this with the input files)\n";
    return 1;
  }
}

}  // namespace

int run_cli(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "perturb") return run_perturb(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "tsi") return run_tsi(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "map") return run_map(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "batch") return run_batch_command(argc - 1, argv + 1);
  if (argc > 1 && std::string(argv[1]) == "merge") return run_merge_command(argc - 1, argv + 1);
  Options o;
  CLI::App app{kDescription, "wheelset-kin"};
  const OptionHandles handles = define_options(app, o);
  if (const auto exit_code = parse_options(app, handles, argc, argv, o)) return *exit_code;
  o.progress = !o.quiet && isatty(fileno(stderr));
  return run_validated(o);
}

}  // namespace wheelset::cli
