#include "analysis.hpp"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <future>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "wheelset/io/any.hpp"
#include "wheelset/io/write.hpp"
#include "wheelset/profile/noise.hpp"
#include "wheelset/profile/smoothing.hpp"
#include "wheelset/profile/smoothing_criterion.hpp"

namespace wheelset::cli {
namespace {

Track place(const Result& res, const Options& o, double wheel_smoothing_mm,
            double rail_smoothing_mm) {
  return Track(ProfileCurve::from_points(smoothed_points(res.wheel_points, wheel_smoothing_mm)),
               ProfileCurve::from_points(smoothed_points(res.rail_points, rail_smoothing_mm)),
               track_setup(o));
}

// The EN 15302 part for different left and right profiles (or diameters).
void compute_asymmetric(const Options& o, Result& res,
                        const std::function<ProfilePoints(const std::string&, ProfileKind)>& read) {
  res.asymmetric = true;
  const ProfilePoints wheel_right =
      o.wheel_right_file.empty() ? res.wheel_points : read(o.wheel_right_file, ProfileKind::kWheel);
  const ProfilePoints rail_right =
      o.rail_right_file.empty() ? res.rail_points : read(o.rail_right_file, ProfileKind::kRail);
  if (!o.rail_right_file.empty()) {
    const std::string tilt = check_rail_inclination(rail_right, track_setup(o).rail_inclination);
    if (!tilt.empty()) res.warnings.push_back("right side: " + tilt);
  }
  TrackSetup right = track_setup(o);
  if (o.radius_right_mm > 0) right.nominal_radius = o.radius_right_mm * 1e-3;
  res.track_right.emplace(ProfileCurve::from_points(smoothed_points(
                              wheel_right, profile_noise(wheel_right, o).smoothing_mm)),
                          ProfileCurve::from_points(smoothed_points(
                              rail_right, profile_noise(rail_right, o).smoothing_mm)),
                          right);
  res.contact_right = find_centred_contact(*res.track_right);
  for (const auto& w : res.contact_right.warnings) res.warnings.push_back("right side: " + w);
  res.en15302 = independent_wheels_delta_r(*res.track, *res.track_right, kTableHalfWidth, 1e-4);
  res.conicity_source =
      "EN 15302 dr (independent wheels, no roll; left and right profiles as given)";
  res.conicity = conicity_table(delta_r_function(res.en15302));
  res.warnings.push_back(
      "different left and right profiles: only the EN 15302 dr and conicity are computed; the "
      "exact 3D kinematics (contact functions, Taylor, CVODE) assume a symmetric pair");
}

// The centred contact of the local profiles: r, d, h and c_n as given (c(0) = 0, c'(0) = h).
CentredContact local_contact(const ContactGeometry& g) {
  CentredContact c;
  c.rolling_radius = g.r;
  c.semi_gauge = g.d;
  for (int n = 0; n < 5; ++n) {
    c.wheel_c[static_cast<std::size_t>(n)] = n == 0 ? 0.0 : g.wheel[0].derivative(0.0, n);
    c.rail_c[static_cast<std::size_t>(n)] = n == 0 ? 0.0 : g.rail[0].derivative(0.0, n);
  }
  c.conicity = c.wheel_c[1];
  c.contact_angle = std::atan(c.conicity);
  c.slope_mismatch = std::abs(c.wheel_c[1] - c.rail_c[1]);
  c.axle_height = g.r;
  c.wheel_local = g.wheel[0];
  c.rail_local = g.rail[0];
  return c;
}

// Δr of the rigid rolling wheelset from its contact-function table (for local profiles, which
// have no EN 15302 set-up with independent wheels).
DeltaRFunction rigid_delta_r(const ContactFunctionTable& t) {
  std::vector<double> y, dr;
  for (const auto& p : t.points) {
    y.push_back(p.lateral);
    dr.push_back(p.delta_r);
  }
  if (y.size() < 3) throw InputError("contact functions: fewer than 3 points (" + t.stopped + ")");
  return DeltaRFunction(std::move(y), std::move(dr), "rigid wheelset");
}

SmoothingLevel smoothing_level(const CentredContact& c, double smoothing_mm, double conicity_3mm) {
  SmoothingLevel s;
  s.wavelength_mm = smoothing_mm;
  for (int n = 0; n < 3; ++n) {
    s.wheel_c[static_cast<std::size_t>(n)] = c.wheel_c[static_cast<std::size_t>(n + 2)];
    s.rail_c[static_cast<std::size_t>(n)] = c.rail_c[static_cast<std::size_t>(n + 2)];
  }
  s.alpha = linear_kinematics(c.rolling_radius, c.semi_gauge, c.conicity, c.wheel_c[2], c.rail_c[2])
                .frequency_ratio;
  s.conicity_3mm = conicity_3mm;
  return s;
}

// The level of a second smoothing: the EN 15302 Δr over ±4 mm suffices for the 3 mm conicity.
SmoothingLevel smoothing_level(const Track& track, const CentredContact& c, double smoothing_mm) {
  const DeltaRTable dr =
      independent_wheels_delta_r(track, track, 4e-3, 1e-4, DeltaROptions{.locate_jumps = false});
  return smoothing_level(c, smoothing_mm,
                         equivalent_conicity(delta_r_function(dr), 3e-3).nonlinear);
}

// The number of replicas of --uncertainty (uncertainty.hpp): by default 16 for a measured pair,
// none for generated profiles; local profiles and different left and right sides have none.
int replica_count(const Options& o, Result& res) {
  if (res.local || res.asymmetric) {
    if (o.uncertainty > 0)
      res.warnings.push_back(
          "--uncertainty: replicas are made of the profiles of a symmetric pair only; none "
          "computed");
    return 0;
  }
  const bool measured = res.wheel_noise.measured || res.rail_noise.measured;
  return o.uncertainty >= 0 ? o.uncertainty : (measured ? 16 : 0);
}

// The spreads of the replicas started by compute(), once the nominal run is complete.
void finish_uncertainty(const Options& o, Result& res,
                        std::future<std::vector<ReplicaNumbers>>& replicas,
                        std::chrono::steady_clock::time_point started) {
  if (!replicas.valid()) return;
  Options replica_options = o;
  const std::vector<ReplicaNumbers> numbers = replicas.get();
  replica_options.uncertainty = static_cast<int>(numbers.size());
  res.uncertainty = summarize_replicas(
      replica_options, res, numbers,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  const Uncertainty& u = *res.uncertainty;
  if (u.failed > 0)
    res.warnings.push_back(fmt::format(
        "--uncertainty: {} of {} replicas gave no numbers (first: {}); the spreads are over the "
        "others",
        u.failed, u.replicas, u.failure));
}

// The futures of the stages that run in parallel (std::async) beside compute()'s thread. Their
// order is that of the locals they replace: destroyed (and so waited for) in reverse.
// The contact-function table's stage. For a local pair at zero yaw it also gives the conicity of
// its rigid wheelset's dr (from that table, on the table's thread: the main thread then has
// nothing left to compute for it).
struct FunctionsStage {
  ContactFunctionTable table;
  std::optional<std::vector<ConicityPoint>> conicity;
};
struct NominalStages {
  std::future<FunctionsStage> functions;
  std::optional<std::vector<ConicityPoint>> local_conicity;  // FunctionsStage::conicity
  std::future<DeltaRTable> en15302;
  std::future<std::vector<ReplicaNumbers>> replicas;
  std::chrono::steady_clock::time_point replicas_started;
  std::future<std::optional<SmoothingLevel>> smoothing;
  double other_smoothing = 0.0;
};

// How the independent stages run: on their own threads, or (a batch pair) deferred to the
// thread that waits for them.
std::launch stage_policy(const Options& o) {
  return o.parallel_stages ? std::launch::async : std::launch::deferred;
}

// Reading a profile file: CSV, SIMPACK, MiniProf, ... normalised to the project's conventions.
ProfilePoints read_measured_profile(const Options& o, const std::string& file, ProfileKind kind) {
  ProfileFormatOptions options;
  options.kind = kind;
  ProfileReadReport r = read_profile_any(file, options);
  if (o.verbose)
    for (const auto& note : r.notes) std::cerr << file << ": " << note << '\n';
  return std::move(r.points);
}

// Local profiles: the geometry and centred contact as given; the contact functions started.
void start_local_stages(const Options& o, Result& res, NominalStages& stages) {
  res.local = true;
  res.single_branch = o.single_branch;
  res.local_spec = parse_local_specification(o.local);  // validated by the CLI already
  res.geometry = local_geometry(res.local_spec);
  res.contact = local_contact(res.geometry);
  stages.functions = std::async(stage_policy(o), [&res] {
    FunctionsStage f{ContactFunctions(res.geometry).table(kTableHalfWidth, kTableStep, res.yaw),
                     std::nullopt};
    if (res.yaw.at_zero == 0.0 && res.yaw.per_metre == 0.0)
      f.conicity = conicity_table(rigid_delta_r(f.table));
    return f;
  });
  res.conicity_source = "rigid rolling wheelset dr (local profiles: no EN 15302 set-up)";
}

// The measured pair prepared: read, tilt check, noise, smoothing, placement, centred contact.
template <class Report>
void prepare_measured_pair(const Options& o, Result& res, const Report& report) {
  res.wheel_points = read_measured_profile(o, o.wheel_file, ProfileKind::kWheel);
  res.rail_points = read_measured_profile(o, o.rail_file, ProfileKind::kRail);
  // A rail head that is already inclined, inclined again (or mirrored): say so.
  const std::string tilt = check_rail_inclination(res.rail_points, track_setup(o).rail_inclination);
  if (!tilt.empty()) res.warnings.push_back(tilt);
  report("placing the profiles, centred contact", 0, 1);
  res.wheel_noise = profile_noise(res.wheel_points, o);
  res.rail_noise = profile_noise(res.rail_points, o);
  std::vector<std::string> smoothing_notes;
  res.wheel_smoothed =
      smoothed_points(res.wheel_points, res.wheel_noise.smoothing_mm, &smoothing_notes);
  res.rail_smoothed =
      smoothed_points(res.rail_points, res.rail_noise.smoothing_mm, &smoothing_notes);
  res.track.emplace(ProfileCurve::from_points(res.wheel_smoothed),
                    ProfileCurve::from_points(res.rail_smoothed), track_setup(o));
  if (o.verbose)
    for (const auto& n : smoothing_notes) std::cerr << n << '\n';
  res.contact = find_centred_contact(*res.track);
  res.geometry = symmetric_geometry(res.contact);
  res.warnings.insert(res.warnings.end(), res.contact.warnings.begin(), res.contact.warnings.end());
}

// The parallel stages of a measured pair started: the replicas of --uncertainty, the contact
// functions, the EN 15302 dr and the smoothing check.
void start_measured_stages(const Options& o, Result& res, NominalStages& stages) {
  // The replicas of --uncertainty run on all cores beside the nominal stages: they need only
  // the smoothed points, the noise and the yaw law, which are known from here on.
  if (const int n = replica_count(o, res); n > 0) {
    stages.replicas_started = std::chrono::steady_clock::now();
    Options replica_options = o;
    replica_options.uncertainty = n;
    stages.replicas = std::async(std::launch::async, [&res, replica_options] {
      return run_replicas(replica_options, res, {});
    });
  }
  if (o.exact_3d)
    stages.functions = std::async(stage_policy(o), [&res] {
      return FunctionsStage{ContactFunctions(*res.track, res.contact,
                                             contact_options(res.wheel_noise, res.rail_noise))
                                .table(kTableHalfWidth, kTableStep, res.yaw),
                            std::nullopt};
    });
  if (o.en15302)
    stages.en15302 = std::async(stage_policy(o), [&res] {
      return independent_wheels_delta_r(*res.track, *res.track, kTableHalfWidth, 1e-4);
    });
  res.conicity_source =
      o.en15302 ? "EN 15302 dr (independent wheels, no roll)" : "exact 3D orbits only";
  // The effect of smoothing: the same quantities at a second smoothing level.
  // Automatic smoothing: twice each profile's wavelength (the level reported is the wheel's).
  const double used = res.wheel_noise.smoothing_mm;
  const bool automatic = o.smoothing_check_mm < 0 && o.smoothing_mm < 0 &&
                         (res.wheel_noise.smoothing_mm > 0 || res.rail_noise.smoothing_mm > 0);
  const double other_smoothing =
      o.smoothing_check_mm >= 0 ? o.smoothing_check_mm : (used > 0 ? 2 * used : 1.0);
  stages.other_smoothing = other_smoothing;
  const double other_rail = automatic ? 2 * res.rail_noise.smoothing_mm : other_smoothing;
  if (other_smoothing > 0 && (other_smoothing != used || automatic))
    stages.smoothing =
        std::async(stage_policy(o),
                   [&res, &o, other_smoothing, other_rail]() -> std::optional<SmoothingLevel> {
                     try {
                       const Track t2 = place(res, o, other_smoothing, other_rail);
                       return smoothing_level(t2, find_centred_contact(t2), other_smoothing);
                     } catch (const InputError&) {
                       return std::nullopt;
                     }
                   });
}

// The backbone: the nonlinear oscillation (CVODE), one orbit per amplitude.
// One orbit of the backbone. --local: where the contact leaves a domain, the message says what
// to change; --single-branch: the orbit is run again on a domain grown (doubled) until it no
// longer reaches its end or cannot grow (grow_extent()), and `integrator` keeps the grown one.
Orbit local_orbit(const Result& res, LocalSpecification& spec,
                  std::unique_ptr<KinematicIntegrator>& integrator, double amplitude,
                  AmplitudeKind kind) {
  Orbit orbit = integrator->orbit(amplitude, kind);
  if (!res.local) return orbit;
  while (res.single_branch && orbit.stop.reason == OrbitEnd::kProfileEnd &&
         grow_extent(spec, orbit.stop.on_wheel)) {
    integrator = std::make_unique<KinematicIntegrator>(local_geometry(spec), integrator->options());
    orbit = integrator->orbit(amplitude, kind);
  }
  if (orbit.stop.reason == OrbitEnd::kProfileEnd) {
    const bool wheel = orbit.stop.on_wheel;
    const char* key = wheel ? "wheel_extent" : "rail_extent";
    const double extent = wheel ? spec.wheel_extent : spec.rail_extent;
    orbit.message +=
        res.single_branch
            ? fmt::format("; --single-branch grew {} to {:g} m, and it cannot grow further", key,
                          extent)
            : fmt::format(
                  "; {}={:g} m: widen it (--local \"...,{}={:g}\") or follow the paper's "
                  "model on one contact branch (--single-branch)",
                  key, extent, key, std::min(std::ceil(extent * 150) / 100, spec.d));
  } else if (orbit.stop.reason == OrbitEnd::kSecondContact ||
             orbit.stop.reason == OrbitEnd::kOverlap) {
    orbit.message +=
        "; the local functions touch the rail a second time (their far parts are no profile): "
        "--single-branch follows the paper's model on one branch";
  }
  return orbit;
}

template <class Report>
void compute_backbone(const Options& o, Result& res, const Report& report) {
  IntegratorOptions io;
  io.relative_tolerance = o.rtol;
  io.record_trajectory = !o.out_dir.empty();
  io.half_period = o.half_periods;
  io.global = global_check(res.wheel_noise, res.rail_noise);  // default for generated profiles
  // --local: a second contact of the local functions ends the orbit (their far parts are no
  // profile); --single-branch: one branch, no global check, each orbit's domains grown by
  // local_orbit().
  io.jumps_end_orbit = res.local && !res.single_branch;
  io.single_branch = res.single_branch;
  LocalSpecification spec = res.local_spec;
  auto integrator = std::make_unique<KinematicIntegrator>(res.geometry, io);
  std::vector<std::pair<AmplitudeKind, double>> amplitudes;
  for (const double a : o.amplitudes_mm) amplitudes.emplace_back(AmplitudeKind::kLateral, a * 1e-3);
  for (const double a : o.yaw_amplitudes_rad) amplitudes.emplace_back(AmplitudeKind::kYaw, a);
  for (std::size_t i = 0; i < amplitudes.size(); ++i) {
    report("nonlinear orbits (CVODE)", i, amplitudes.size());
    const auto [kind, a] = amplitudes[i];
    res.backbone.push_back({kind, a, local_orbit(res, spec, integrator, a, kind)});
  }
  report("nonlinear orbits (CVODE)", amplitudes.size(), amplitudes.size());
}

// The rough-profile marking. A measured profile interpolated without smoothing: the noise makes
// many tiny contact jumps between its bumps; an orbit whose events missed some of them has a
// closure that cannot be trusted. Such orbits are marked not ok, and the smoothing suggested.
void mark_rough_orbits(Result& res) {
  const bool rough =
      !res.local && ((res.wheel_noise.measured && res.wheel_noise.smoothing_mm <= 0) ||
                     (res.rail_noise.measured && res.rail_noise.smoothing_mm <= 0));
  if (!rough) return;
  int marked = 0;
  for (auto& b : res.backbone)
    if (b.orbit.ok && b.orbit.missed_jumps > 0) {
      b.orbit.ok = false;
      b.orbit.message = fmt::format(
          "the profile is too rough for exact kinematics: {} contact jump(s) between the bumps "
          "of the noise were missed (closure {:.1e}); smooth the profile",
          b.orbit.missed_jumps, b.orbit.closure_error);
      ++marked;
    }
  res.warnings.push_back(fmt::format(
      "a measured profile (noise sigma {:.2f} um wheel, {:.2f} um rail) is interpolated without "
      "smoothing: its noise makes tiny contact jumps and noise-driven curvature{}; leave "
      "--smoothing out for the default smoothing (the discrepancy principle)",
      res.wheel_noise.sigma_mm * 1e3, res.rail_noise.sigma_mm * 1e3,
      marked ? fmt::format(" ({} orbit(s) missed some of the jumps and are marked not ok)", marked)
             : ""));
}

// --poses: the full contact state of each pose.
template <class Report>
void compute_poses(Result& res, const std::vector<std::pair<double, double>>& poses,
                   const Report& report) {
  const ContactFunctions cf =
      res.track ? ContactFunctions(*res.track, res.contact,
                                   contact_options(res.wheel_noise, res.rail_noise))
                : ContactFunctions(res.geometry);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    report("poses", i, poses.size());
    PoseResult pose;
    pose.lateral = poses[i].first;
    pose.yaw = poses[i].second;
    pose.point = cf.at_pose(pose.lateral, pose.yaw, 1e-4, &pose.jumps);
    res.poses.push_back(std::move(pose));
  }
  report("poses", poses.size(), poses.size());
}

// The conicity: of the rigid wheelset's dr (local profiles), or waited for the EN 15302 dr and
// the smoothing check.
void finish_conicity(Result& res, NominalStages& stages) {
  if (res.local) {
    // The conicity is a yaw-0 property: from the table's thread where the table is at yaw 0
    // (start_local_stages()), else from a yaw-0 table of its own.
    res.conicity = stages.local_conicity
                       ? std::move(*stages.local_conicity)
                       : conicity_table(rigid_delta_r(
                             ContactFunctions(res.geometry).table(kTableHalfWidth, kTableStep)));
    return;
  }
  if (stages.en15302.valid()) {
    res.en15302 = stages.en15302.get();
    res.conicity = conicity_table(delta_r_function(res.en15302));
  } else {  // exact 3D only: the amplitudes, their EN 15302 values not computed (NaN)
    for (const double a : kConicityAmplitudes) {
      ConicityPoint c;
      c.amplitude = a;
      c.nonlinear = c.regression = c.harmonic = std::numeric_limits<double>::quiet_NaN();
      res.conicity.push_back(c);
    }
  }
  if (stages.smoothing.valid()) {
    std::optional<SmoothingLevel> other = stages.smoothing.get();
    if (other)
      res.smoothing = SmoothingCheck{
          smoothing_level(res.contact, res.wheel_noise.smoothing_mm, res.conicity[2].nonlinear),
          *other};
    else
      res.warnings.push_back(fmt::format(
          "the smoothing check at {:g} mm failed: the digits' sensitivity to smoothing is "
          "unknown",
          stages.other_smoothing));
  }
}

// The exact 3D conicity from the orbit of the same lateral amplitude.
void set_exact_conicity(Result& res) {
  for (auto& c : res.conicity)
    for (const auto& b : res.backbone)
      if (b.kind == AmplitudeKind::kLateral && std::abs(b.amplitude - c.amplitude) < 1e-12 &&
          b.orbit.ok)
        c.exact_3d = b.orbit.equivalent_conicity;
}

// The warnings of the nominal run: missed jumps, a tiny Taylor range, a short table.
void add_result_warnings(Result& res) {
  for (const auto& b : res.backbone)
    if (b.orbit.ok && b.orbit.missed_jumps > 0)
      res.warnings.push_back(fmt::format(
          "the orbit at {} {} crossed {} contact jump(s) that the events missed (found after the "
          "fact by a rescan); its closure error is {:.1e}: trust its digits accordingly",
          b.kind == AmplitudeKind::kLateral ? "lateral amplitude" : "yaw amplitude",
          b.kind == AmplitudeKind::kLateral ? fmt::format("{:g} mm", b.amplitude * 1e3)
                                            : fmt::format("{:g} rad", b.amplitude),
          b.orbit.missed_jumps, b.orbit.closure_error));
  // Over a whole period the orbit of a symmetric pair folds alike on both sides. A fold on one
  // side only is a branch at the verge of ending, decided by the integration's own asymmetry
  // (docs/theory.md, "Half periods": 1.3e-7 in L on the MiniProf sample at 3 mm).
  for (const auto& b : res.backbone) {
    if (!b.orbit.ok || b.orbit.by_reversibility) continue;
    std::array<int, 2> folds{};
    for (const auto& j : b.orbit.jumps)
      if (j.fold) ++folds[index(j.side)];
    if (folds[0] != folds[1])
      res.warnings.push_back(fmt::format(
          "the orbit at {} {} folds {} time(s) on the left and {} on the right: on a symmetric "
          "pair a contact branch that barely ends decides this by rounding, so its period and "
          "wavelength are ill-conditioned (--half-periods gives the other answer; they differ "
          "by up to about 1e-6 relative on a measured MiniProf pair)",
          b.kind == AmplitudeKind::kLateral ? "lateral amplitude" : "yaw amplitude",
          b.kind == AmplitudeKind::kLateral ? fmt::format("{:g} mm", b.amplitude * 1e3)
                                            : fmt::format("{:g} rad", b.amplitude),
          folds[0], folds[1]));
  }
  if (res.validity.warning)
    res.warnings.push_back(fmt::format(
        "the cubic Taylor model holds only up to a lateral amplitude of {:.3f} mm: kappa and "
        "beta describe a tiny range",
        res.validity.lateral * 1e3));
  if (!res.functions.stopped.empty())
    res.warnings.push_back("the contact-function table ends early: " + res.functions.stopped);
}

}  // namespace

TrackSetup track_setup(double gauge_mm, double inclination, double flange_back_mm,
                       double radius_mm) {
  TrackSetup setup;
  setup.gauge = gauge_mm * 1e-3;
  setup.rail_inclination = inclination > 0 ? 1.0 / inclination : 0.0;
  setup.flange_back = flange_back_mm * 1e-3;
  setup.nominal_radius = radius_mm * 1e-3;
  return setup;
}

TrackSetup track_setup(const Options& o) {
  return track_setup(o.gauge_mm, o.inclination, o.flange_back_mm, o.radius_mm);
}

ProfilePoints smoothed_points(const ProfilePoints& points, double smoothing_mm,
                              std::vector<std::string>* notes) {
  if (smoothing_mm <= 0) return points;
  CleaningOptions options;
  options.filter_wavelength = smoothing_mm * 1e-3;
  CleaningReport cleaned = clean_profile(points, options);
  if (notes != nullptr)
    for (auto& n : cleaned.notes) notes->push_back(points.source + ": " + n);
  return std::move(cleaned.points);
}

GlobalCheckOptions global_check(const ProfileNoise& wheel, const ProfileNoise& rail) {
  double shortest = 0.0;
  for (const double l : {wheel.smoothing_mm, rail.smoothing_mm})
    if (l > 0 && (shortest == 0.0 || l < shortest)) shortest = l;
  return GlobalCheckOptions::for_smoothing(shortest * 1e-3);
}

ContactFunctionOptions contact_options(const ProfileNoise& wheel, const ProfileNoise& rail) {
  ContactFunctionOptions options;
  options.global = global_check(wheel, rail);
  return options;
}

ProfileNoise profile_noise(const ProfilePoints& points, const Options& o) {
  ProfileNoise n;
  const NoiseEstimate e = estimate_noise(points);
  n.sigma_mm = e.sigma * 1e3;
  n.measured = !e.is_generated();
  if (o.smoothing_mm >= 0) {
    n.smoothing_mm = o.smoothing_mm;
  } else if (n.measured) {
    n.smoothing_mm = discrepancy_smoothing(points, e.sigma).filter_wavelength * 1e3;
    n.automatic = true;
  }
  return n;
}

std::vector<std::pair<double, double>> read_poses(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError("--poses: cannot open " + file);
  std::vector<std::pair<double, double>> poses;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream fields(line);
    double y = 0.0, yaw = 0.0;
    std::string rest;
    if (!(fields >> y)) {
      if (line.find_first_not_of(' ') == std::string::npos) continue;  // blank
      throw InputError(fmt::format("--poses: {}:{}: expected y_mm, yaw_mrad", file, number));
    }
    if (!(fields >> yaw) || (fields >> rest))
      throw InputError(
          fmt::format("--poses: {}:{}: expected two numbers y_mm, yaw_mrad", file, number));
    if (!std::isfinite(y) || !std::isfinite(yaw) || std::abs(y) > 30.0 || std::abs(yaw) > 200.0)
      throw InputError(
          fmt::format("--poses: {}:{}: |y| <= 30 mm and |yaw| <= 200 mrad expected", file, number));
    poses.emplace_back(y * 1e-3, yaw * 1e-3);
  }
  if (poses.empty()) throw InputError("--poses " + file + ": no poses");
  return poses;
}

std::vector<ConicityPoint> conicity_table(const DeltaRFunction& dr) {
  std::vector<ConicityPoint> out;
  for (const double a : kConicityAmplitudes) out.push_back(equivalent_conicity(dr, a));
  return out;
}

Result compute(const Options& o,
               const std::function<void(const std::string&, std::size_t, std::size_t)>& progress) {
  Result res;
  res.rtol = o.rtol;
  auto report = [&](const std::string& stage, std::size_t done, std::size_t total) {
    if (progress) progress(stage, done, total);
  };
  using Clock = std::chrono::steady_clock;
  Clock::time_point lap = Clock::now();
  auto timed = [&](const char* stage) {
    const Clock::time_point now = Clock::now();
    res.timings.emplace_back(stage, std::chrono::duration<double>(now - lap).count());
    lap = now;
  };
  // Independent stages run in parallel (std::async): the contact functions, the EN 15302 Δr
  // with the smoothing check, and (on this thread) Taylor and the CVODE orbits. Progress is
  // reported from this thread only.
  res.yaw = YawLaw{o.yaw_mrad * 1e-3, o.yaw_per_mm_mrad};  // mrad/mm = rad/m
  res.pose_gap = o.pose_gap_mm * 1e-3;
  const std::vector<std::pair<double, double>> poses =
      o.poses_file.empty() ? std::vector<std::pair<double, double>>{} : read_poses(o.poses_file);
  NominalStages stages;
  if (o.is_local()) {
    start_local_stages(o, res, stages);
  } else {
    prepare_measured_pair(o, res, report);
    if (o.is_asymmetric()) {
      compute_asymmetric(o, res, [&o](const std::string& file, ProfileKind kind) {
        return read_measured_profile(o, file, kind);
      });
      replica_count(o, res);  // none: says so if they were asked for
      timed("asymmetric pair: centred contacts, EN 15302 dr");
      return res;
    }
    timed("reading, placing, centred contact");
    start_measured_stages(o, res, stages);
  }
  res.linear =
      linear_kinematics(res.contact.rolling_radius, res.contact.semi_gauge, res.contact.conicity,
                        res.contact.wheel_c[2], res.contact.rail_c[2]);
  if (o.exact_3d && o.taylor) {
    res.taylor = taylor_coefficients(res.geometry, 3);
    res.validity = validity_radius(res.geometry, res.taylor);
    timed("linear, Taylor, validity radius");
  }
  if (o.exact_3d) {
    compute_backbone(o, res, report);
    timed("nonlinear orbits (CVODE)");
    mark_rough_orbits(res);
  }
  if (stages.functions.valid()) {
    FunctionsStage functions = stages.functions.get();
    res.functions = std::move(functions.table);
    stages.local_conicity = std::move(functions.conicity);
    timed("contact functions");
  }
  if (!poses.empty()) {
    compute_poses(res, poses, report);
    timed("poses");
  }
  finish_conicity(res, stages);
  timed("conicity (waiting for EN 15302 dr, smoothing check)");
  set_exact_conicity(res);
  add_result_warnings(res);
  if (res.local) replica_count(o, res);  // none: says so if they were asked for
  report("uncertainty (replicas)", 0, 1);
  finish_uncertainty(o, res, stages.replicas, stages.replicas_started);
  timed("waiting for the replicas of --uncertainty");
  return res;
}

}  // namespace wheelset::cli
