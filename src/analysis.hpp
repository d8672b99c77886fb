// The CLI's computation: composes the library calls of one wheelset-kin run into a Result that
// the report (text, JSON) and the output folder (CSV, plots) only format.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "local_profiles.hpp"
#include "uncertainty.hpp"
#include "wheelset/contact/functions.hpp"
#include "wheelset/en15302/conicity.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/io/csv.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/motion/linear.hpp"
#include "wheelset/motion/taylor.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace wheelset::cli {

struct Options {
  std::string wheel_file, rail_file;  // real profiles (any supported format); the left side
  // A different right side (EN 15302 Δr and conicity only): empty means as the left one.
  std::string wheel_right_file, rail_right_file;
  double radius_right_mm = 0.0;  // 0: as --radius
  std::string local;             // --local specification (instead of the files)
  bool single_branch = false;    // --single-branch: --local orbits on one branch, no global check
  // --half-periods: each orbit ends at its first half period by reversibility (IntegratorOptions::
  // half_period): half the integration, the mirror check in place of the closure. The batch's
  // rows (which carry no closure) always do.
  bool half_periods = false;
  std::string dr_table;  // evaluate a Δr table alone
  std::string out_dir;   // --out: results.json, CSV tables, plots
  double gauge_mm = 1435.0;
  double inclination = 40.0;  // 40 means 1:40; 0: the rail file is already inclined
  double flange_back_mm = 1360.0;
  double radius_mm = 460.0;
  // Filter wavelength [mm] for both profiles; < 0 (the default): per profile, 0 for a generated
  // profile, the discrepancy principle for a measured one (profile/smoothing_criterion.hpp).
  double smoothing_mm = -1.0;
  double smoothing_check_mm = -1.0;  // second smoothing level; < 0: automatic; 0: off
  // Replicas of the measurement for the spread of the headline numbers (uncertainty.hpp);
  // < 0 (the default): 16 for a measured pair, 0 for generated profiles; 0: off.
  int uncertainty = -1;
  std::vector<double> amplitudes_mm = {0.5, 1, 2, 3, 4, 5, 6};  // lateral backbone amplitudes
  std::vector<double> yaw_amplitudes_rad;                       // yaw backbone amplitudes
  // The contact-function table's yaw: psi(y) = yaw + yaw_per_mm * y (docs/conventions.md: the
  // paper's sense, positive turns the leading end toward the left rail; y toward the right rail).
  double yaw_mrad = 0.0;
  double yaw_per_mm_mrad = 0.0;  // [mrad/mm]
  std::string poses_file;        // --poses: y_mm, yaw_mrad per line
  double pose_gap_mm = 0.5;      // competing contacts within this gap are reported per pose
  double rtol = 1e-10;
  std::string format = "text";
  bool quiet = false, verbose = false, no_plots = false;
  bool force_replace = false;  // --force-replace: move a foreign --out folder aside, delete nothing
  bool progress = false;       // progress lines on stderr (set when stderr is a terminal)
  // What a batch row (batch.hpp) leaves out: the exact 3D part (contact functions, Taylor,
  // orbits), the Taylor coefficients alone, and the stages' own threads (a batch runs its pairs
  // on threads; the stages then run one after the other on the pair's thread).
  bool exact_3d = true;
  bool en15302 = true;  // the EN 15302 Δr and its conicity (a batch's --analyses exact3d: off)
  bool taylor = true;
  bool parallel_stages = true;

  bool is_local() const { return !local.empty(); }
  bool is_asymmetric() const {
    return !wheel_right_file.empty() || !rail_right_file.empty() || radius_right_mm > 0;
  }
};

// One orbit of the backbone, with the amplitude as the user gave it.
struct BackboneEntry {
  AmplitudeKind kind = AmplitudeKind::kLateral;
  double amplitude = 0.0;  // [m] (lateral) or [rad] (yaw)
  Orbit orbit;             // with its trajectory when an output folder is written
};

// How much the local derivatives, α and the 3 mm conicity change between two smoothing levels.
struct SmoothingLevel {
  double wavelength_mm = 0.0;
  std::array<double, 3> wheel_c{}, rail_c{};  // c2, c3, c4 of wheel and rail
  double alpha = 0.0;                         // α/ω, corrected eq. (8)
  double conicity_3mm = 0.0;                  // EN 15302 nonlinear method at 3 mm
};
struct SmoothingCheck {
  SmoothingLevel used, other;
};

// The noise level of a profile as read, and the smoothing applied to it.
struct ProfileNoise {
  double sigma_mm = 0.0;      // estimated from the points (profile/noise.hpp)
  bool measured = false;      // sigma above the generated level (about 1e-6 mm)
  double smoothing_mm = 0.0;  // filter wavelength used; 0: interpolated
  bool automatic = false;     // chosen by the discrepancy principle (no --smoothing given)
};

// One pose of --poses: its full contact state, continued from the centred position at the
// pose's yaw.
struct PoseResult {
  double lateral = 0.0, yaw = 0.0;  // as given [m], [rad]
  ContactFunctionPoint point;
  std::vector<ContactJump> jumps;  // passed on the way from y = 0 at this yaw
};

// Reads a pose list: "y_mm, yaw_mrad" per line (comma or blanks), '#' comments, blank lines.
std::vector<std::pair<double, double>> read_poses(const std::string& file);

struct Result {
  bool local = false;
  bool single_branch = false;  // --single-branch (local profiles): the paper's one-branch model
  // Different left and right profiles: only the EN 15302 part (Δr with independent wheels,
  // conicity) is computed, and the centred contact of each side; the exact 3D kinematics of the
  // paper assume a symmetric pair.
  bool asymmetric = false;
  std::optional<Track> track_right;
  CentredContact contact_right;
  LocalSpecification local_spec;
  std::optional<Track> track;                   // real profiles only
  ProfilePoints wheel_points, rail_points;      // as read (real profiles only)
  ProfileNoise wheel_noise, rail_noise;         // real profiles only
  ProfilePoints wheel_smoothed, rail_smoothed;  // the points after smoothing (as read if none)
  CentredContact contact;                       // for --local: r, d, h and the given c-coefficients
  ContactGeometry geometry;
  LinearKinematics linear;
  ContactFunctionTable functions;  // rigid rolling wheelset, ±10 mm, 0.01 mm steps, at `yaw`
  YawLaw yaw;                      // of the table (--yaw, --yaw-per-mm)
  std::vector<PoseResult> poses;   // --poses
  double pose_gap = 5e-4;          // [m] competing contacts reported below this gap
  DeltaRTable en15302;             // independent wheels (EN 15302 Δr), ±10 mm (real profiles)
  std::string conicity_source;     // which Δr the conicity table uses
  std::vector<ConicityPoint> conicity;  // amplitudes 1 … 7 mm
  TaylorCoefficients taylor;            // eq. (6), third order, by automatic differentiation
  ValidityRadius validity;              // where the cubic model holds
  std::vector<BackboneEntry> backbone;
  std::optional<SmoothingCheck> smoothing;
  std::optional<Uncertainty> uncertainty;  // --uncertainty (measured pairs by default)
  std::vector<std::string> warnings;
  double rtol = 1e-10;
  std::vector<std::pair<std::string, double>> timings;  // wall seconds per stage (--verbose)
};

inline const std::vector<double> kConicityAmplitudes = {1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3};
constexpr double kTableHalfWidth = 0.010, kTableStep = 1e-5;

std::vector<ConicityPoint> conicity_table(const DeltaRFunction& dr);

// The steps of a run that the replicas of uncertainty.cpp repeat.
// The same from the user's units: gauge, flange-back and radius [mm], inclination 1:N (0: the
// rail file is already inclined).
TrackSetup track_setup(double gauge_mm, double inclination, double flange_back_mm,
                       double radius_mm);
TrackSetup track_setup(const Options& options);
// The noise level of a profile and the smoothing it gets: --smoothing if given (>= 0), else 0
// for a generated profile and the discrepancy principle for a measured one.
ProfileNoise profile_noise(const ProfilePoints& points, const Options& options);
// The competing-contact check for the profiles as smoothed: finer for a smoothed (measured)
// profile, GlobalCheckOptions::for_smoothing at the shorter of the two wavelengths.
GlobalCheckOptions global_check(const ProfileNoise& wheel, const ProfileNoise& rail);
// The contact-function options with that check.
ContactFunctionOptions contact_options(const ProfileNoise& wheel, const ProfileNoise& rail);
// The points smoothed by the filter wavelength between the kinks the profile has (a flange-root
// corner stays a corner; profile/smoothing.hpp); as given for smoothing_mm <= 0.
ProfilePoints smoothed_points(const ProfilePoints& points, double smoothing_mm,
                              std::vector<std::string>* notes = nullptr);

// Runs everything. `progress(stage, done, total)` reports long stages (may be empty).
// Throws InputError for bad input or a computation that fails.
Result compute(
    const Options& options,
    const std::function<void(const std::string&, std::size_t, std::size_t)>& progress = {});

}  // namespace wheelset::cli
