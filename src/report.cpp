#include "report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#ifndef WHEELSET_VERSION
#define WHEELSET_VERSION "unknown"
#endif

namespace wheelset::cli {
namespace {

constexpr double kDegree = 180.0 / std::numbers::pi;

// Rounds values that print as zero to +0, so the report never shows "-0.000".
double tidy(double v, double resolution = 5e-4) {
  return std::abs(v) < resolution ? 0.0 : v;
}

// Radius of curvature [mm] of a local profile with slope h and second derivative c2 (∞ if flat).
double curvature_radius_mm(double h, double c2) {
  return c2 == 0 ? std::numeric_limits<double>::infinity() : std::pow(1 + h * h, 1.5) / c2 * 1e3;
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// Significant digits two values share (how many digits of a result survive the change).
int shared_digits(double a, double b) {
  const double scale = std::max(std::abs(a), std::abs(b));
  if (scale == 0 || a == b) return 16;
  const double rel = std::abs(a - b) / scale;
  return std::clamp(static_cast<int>(std::floor(-std::log10(rel))), 0, 16);
}

// The noise level of each profile and the smoothing it got.
void print_profile_noise(const Result& res) {
  auto line = [](const char* name, const ProfileNoise& n) {
    fmt::print("{}  noise {}; smoothing {}\n", name,
               n.measured ? fmt::format("sigma {:.2f} um (measured)", n.sigma_mm * 1e3)
                          : std::string("none (generated or analytic profile)"),
               n.smoothing_mm > 0
                   ? fmt::format("{:.3g} mm{}", n.smoothing_mm,
                                 n.automatic ? " (default: discrepancy principle)" : "")
                   : std::string("off (the points interpolated)"));
  };
  line("wheel", res.wheel_noise);
  line("rail ", res.rail_noise);
  fmt::print("\n");
}

// JSON of the noise level and smoothing of each profile.
nlohmann::json profile_noise_json(const Result& res) {
  auto one = [](const ProfileNoise& n) {
    return nlohmann::json{
        {"noise_sigma_mm", n.sigma_mm},
        {"measured", n.measured},
        {"smoothing_mm", n.smoothing_mm},
        {"smoothing_rule",
         n.automatic ? "discrepancy principle" : (n.smoothing_mm > 0 ? "--smoothing" : "off")}};
  };
  return {{"wheel", one(res.wheel_noise)}, {"rail", one(res.rail_noise)}};
}

// How the orbits of local profiles treat the branches of the contact.
std::string local_model(const Result& res) {
  return res.single_branch
             ? "local model, single contact branch (--single-branch, the paper's): no global "
               "check, each orbit's domains grown as it needs"
             : "local model, global check on: an orbit ends where its contact leaves a domain or "
               "a second contact appears";
}

void print_setup(const Options& o, const Result& res) {
  if (res.local) {
    fmt::print("local profiles (the paper's setting, --local \"{}\")\n", res.local_spec.text);
    const auto& spec = res.local_spec;
    fmt::print("  wheel  {}, |chi| <= {:g} mm (wheel_extent={:g})\n", spec.wheel_description(),
               spec.wheel_extent * 1e3, spec.wheel_extent);
    if (spec.knife_edge)
      fmt::print("  rail   {}\n", spec.rail_description());
    else
      fmt::print("  rail   {}, |gamma| <= {:g} mm (rail_extent={:g})\n", spec.rail_description(),
                 spec.rail_extent * 1e3, spec.rail_extent);
    fmt::print("  model  {}\n\n", local_model(res));
    return;
  }
  const auto& s = res.track->setup();
  if (res.asymmetric) {
    fmt::print("left   wheel {}\n       rail  {}\n", o.wheel_file, o.rail_file);
    fmt::print(
        "right  wheel {}\n       rail  {}{}\n",
        o.wheel_right_file.empty() ? o.wheel_file : o.wheel_right_file,
        o.rail_right_file.empty() ? o.rail_file : o.rail_right_file,
        o.radius_right_mm > 0 ? fmt::format("\n       r0    {:.1f} mm", o.radius_right_mm) : "");
  } else {
    fmt::print("wheel  {}\nrail   {}\n", o.wheel_file, o.rail_file);
  }
  fmt::print(
      "track  gauge {:.2f} mm (at {:.0f} mm below top of rail), rail inclination {}, "
      "flange-back {:.1f} mm, r0 {:.1f} mm{}\n\n",
      s.gauge * 1e3, s.gauge_measuring_depth * 1e3,
      o.inclination > 0 ? fmt::format("1:{:g}", o.inclination)
                        : std::string("none (pre-inclined rail)"),
      s.flange_back * 1e3, s.nominal_radius * 1e3, "");
  print_profile_noise(res);
}

void print_centred_contact(const CentredContact& c, const Track* track, const char* heading) {
  fmt::print("{}\n", heading);
  fmt::print("  rolling radius r         {:12.4f} mm\n", c.rolling_radius * 1e3);
  fmt::print("  semi-gauge d             {:12.4f} mm  (contact to track centre line)\n",
             c.semi_gauge * 1e3);
  fmt::print("  conicity h               {:12.6f}     (contact angle {:.4f} deg)\n", c.conicity,
             c.contact_angle * kDegree);
  if (track != nullptr) {
    fmt::print("  on the wheel             s = {:+.3f} mm from the taping line\n",
               tidy(c.wheel_s * 1e3));
    fmt::print("  on the rail head         y = {:+.3f} mm from the rail axis (z = {:+.3f} mm)\n",
               tidy(c.rail_y * 1e3), tidy(c.rail_z * 1e3));
  }
  // Radii as seen from the rail: a crown (c2r < 0) is convex; a wheel with c2w < 0 is hollow,
  // curved the same way as the rail (conformal contact when c2r < c2w < 0).
  fmt::print("  curvature radius         rail crown {:.1f} mm; wheel tread {:.1f} mm ({})\n",
             curvature_radius_mm(c.conicity, -c.rail_c[2]),
             std::abs(curvature_radius_mm(c.conicity, -c.wheel_c[2])),
             c.wheel_c[2] < 0 ? "hollow, conformal with the rail" : "convex or conical");
  fmt::print("  local profile functions c_w(chi), c_r(gamma) (paper eq. 1), SI units:\n");
  fmt::print("             {:>12} {:>12} {:>12} {:>12}\n", "c1", "c2 [1/m]", "c3 [1/m^2]",
             "c4 [1/m^3]");
  fmt::print("    wheel    {:12.6g} {:12.6g} {:12.6g} {:12.6g}\n", c.wheel_c[1], c.wheel_c[2],
             c.wheel_c[3], c.wheel_c[4]);
  fmt::print("    rail     {:12.6g} {:12.6g} {:12.6g} {:12.6g}\n", c.rail_c[1], c.rail_c[2],
             c.rail_c[3], c.rail_c[4]);
  if (track == nullptr) {
    fmt::print("\n");
    return;
  }
  if (!c.other_minima.empty()) {
    const auto& m = c.other_minima.front();
    fmt::print("  nearest competing contact  wheel s = {:+.3f} mm, {:.3g} um from touching\n",
               (m.lateral - track->taping_line()) * 1e3, m.gap * 1e6);
  } else {
    fmt::print("  nearest competing contact  none: the gap has a single minimum\n");
  }
  fmt::print("  search check             NLopt DIRECT-L and the dense scan agree to {:.2g} mm\n\n",
             c.global_search_disagreement * 1e3);
}

void print_smoothing(const SmoothingCheck& s) {
  fmt::print("\nSmoothing sensitivity (the same quantities at two filter wavelengths)\n");
  fmt::print("  {:<18} {:>14} {:>14} {:>10} {:>7}\n", "",
             fmt::format("{:g} mm", s.used.wavelength_mm),
             fmt::format("{:g} mm", s.other.wavelength_mm), "change", "digits");
  auto row = [](const std::string& name, double a, double b) {
    const double change = a != 0 ? (b - a) / std::abs(a) * 100 : 0.0;
    fmt::print("  {:<18} {:14.6g} {:14.6g} {:9.2f}% {:7d}\n", name, a, b, change,
               shared_digits(a, b));
  };
  const char* names[3] = {"c2", "c3", "c4"};
  for (int n = 0; n < 3; ++n)
    row(fmt::format("wheel {}", names[n]), s.used.wheel_c[static_cast<std::size_t>(n)],
        s.other.wheel_c[static_cast<std::size_t>(n)]);
  for (int n = 0; n < 3; ++n)
    row(fmt::format("rail {}", names[n]), s.used.rail_c[static_cast<std::size_t>(n)],
        s.other.rail_c[static_cast<std::size_t>(n)]);
  row("alpha/omega", s.used.alpha, s.other.alpha);
  row("conicity at 3 mm", s.used.conicity_3mm, s.other.conicity_3mm);
  fmt::print(
      "  (\"digits\": significant digits the two levels share; trust no more than that; higher\n"
      "   derivatives of measured profiles are the first to go)\n");
}

void print_asymmetric(const Result& res) {
  print_centred_contact(res.contact, &*res.track, "Centred contact, left side");
  print_centred_contact(res.contact_right, &*res.track_right, "Centred contact, right side");
  fmt::print("EN 15302 rolling radius difference (independent wheels, no roll)\n");
  fmt::print("  {:>6} {:>12} {:>12} {:>12}\n", "y [mm]", "dr [mm]", "r_L [mm]", "r_R [mm]");
  for (const double y : {-6e-3, -4e-3, -2e-3, -1e-3, 0.0, 1e-3, 2e-3, 4e-3, 6e-3}) {
    const auto q = std::find_if(res.en15302.points.begin(), res.en15302.points.end(),
                                [&](const auto& p) { return std::abs(p.y - y) < 1e-9; });
    if (q == res.en15302.points.end()) continue;
    fmt::print("  {:6.1f} {:12.4f} {:12.4f} {:12.4f}\n", tidy(y * 1e3), q->delta_r * 1e3,
               q->r_left * 1e3, q->r_right * 1e3);
  }
  for (const auto& j : res.en15302.jumps)
    fmt::print("  jump at y = {:+8.4f} mm  {} wheel: s {:+8.3f} -> {:+8.3f} mm\n", j.lateral * 1e3,
               j.side == Side::kLeft ? "left " : "right", j.from_wheel_s * 1e3, j.to_wheel_s * 1e3);
  fmt::print("\nEquivalent conicity (from the {})\n", res.conicity_source);
  print_conicity(res.conicity);
  if (!res.warnings.empty()) {
    fmt::print("\nWarnings\n");
    for (const auto& w : res.warnings) fmt::print("  - {}\n", w);
  }
}

// The spreads of --uncertainty: each headline number as "value (p05 … p95)".
void print_uncertainty(const Result& res) {
  const Uncertainty& u = *res.uncertainty;
  const std::size_t n = u.replicas;
  fmt::print(
      "\nUncertainty from the measurement noise ({} replicas in {:.1f} s; value (5 % … 95 % "
      "quantiles of the replicas))\n",
      n, u.seconds);
  fmt::print(
      "  replica: each smoothed profile at its measured points plus noise of its sigma, {:.2f} "
      "um (wheel),\n  {:.2f} um (rail), through {} and the whole computation again\n",
      u.wheel_sigma_mm * 1e3, u.rail_sigma_mm * 1e3,
      u.smoothing_rechosen ? "the default smoothing rule" : "the same --smoothing");
  if (u.smoothing_rechosen)
    fmt::print("  smoothing [mm]   wheel {}   rail {}\n",
               format_with_spread(u.wheel_smoothing_mm * 1e-3, u.wheel_smoothing, n, 1e3),
               format_with_spread(u.rail_smoothing_mm * 1e-3, u.rail_smoothing, n, 1e3));
  if (u.failed == n) {
    fmt::print("  no replica gave numbers: {}\n", u.failure);
    return;
  }
  const auto& c = res.contact;
  fmt::print("  r [mm]           {}\n", format_with_spread(c.rolling_radius, u.r, n, 1e3));
  fmt::print("  d [mm]           {}\n", format_with_spread(c.semi_gauge, u.d, n, 1e3));
  fmt::print("  h                {}\n", format_with_spread(c.conicity, u.h, n));
  fmt::print("  c2w [1/m]        {}\n", format_with_spread(c.wheel_c[2], u.c2w, n));
  fmt::print("  c2r [1/m]        {}\n", format_with_spread(c.rail_c[2], u.c2r, n));
  fmt::print("  alpha/omega      {}\n", format_with_spread(res.linear.frequency_ratio, u.alpha, n));
  fmt::print("  equivalent conicity\n    {:>6}  {:<32} {}\n", "A [mm]", "EN 15302 nonlinear",
             "exact 3D");
  for (std::size_t i = 0; i < res.conicity.size() && i < u.conicity.size(); ++i) {
    const auto& ci = res.conicity[i];
    fmt::print("    {:6.1f}  {:<32} {}\n", ci.amplitude * 1e3,
               format_with_spread(ci.nonlinear, u.conicity[i], n),
               std::isnan(ci.exact_3d) || !u.exact_3d[i].valid()
                   ? std::string("-")
                   : format_with_spread(ci.exact_3d, u.exact_3d[i], n));
  }
  if (!res.backbone.empty())
    fmt::print("  orbits (exact 3D)\n    {:>9}  {:<32} {}\n", "amplitude", "L [m]", "tan ge");
  for (std::size_t i = 0; i < res.backbone.size() && i < u.wavelength.size(); ++i) {
    const auto& b = res.backbone[i];
    const std::string amplitude = b.kind == AmplitudeKind::kLateral
                                      ? fmt::format("{:.2f} mm", b.amplitude * 1e3)
                                      : fmt::format("{:.2f} mrad", b.amplitude * 1e3);
    if (!b.orbit.ok || !u.wavelength[i].valid()) {
      fmt::print("    {:>9}  {}\n", amplitude,
                 !b.orbit.ok ? "no nominal orbit"
                             : fmt::format("no replica closed its orbit without a missed jump"));
      continue;
    }
    fmt::print("    {:>9}  {:<32} {}\n", amplitude,
               format_with_spread(b.orbit.wavelength, u.wavelength[i], n),
               format_with_spread(b.orbit.equivalent_conicity, u.orbit_conicity[i], n));
  }
  fmt::print("  contact jumps within 6 mm: {} per replica (the nominal table has {})\n",
             format_with_spread(static_cast<double>(u.jumps.size()), u.jump_count, n),
             u.jumps.size());
  for (const auto& j : u.jumps)
    if (j.nominal > 0)
      fmt::print("    y [mm] {} wheel  {}\n", j.side == Side::kLeft ? "left " : "right",
                 j.lateral.valid()
                     ? format_with_spread(j.nominal, j.lateral, n, 1e3)
                     : fmt::format("{:+.4f} (in no replica within 0.5 mm)", j.nominal * 1e3));
  fmt::print(
      "  (the spread that noise of the estimated sigma gives each number: digits beyond it are "
      "noise;\n   \"(k of N)\": only k replicas gave the number, e.g. an orbit that missed a "
      "jump)\n");
}

nlohmann::json spread_json(const Spread& s, double scale = 1.0) {
  if (!s.valid()) return nullptr;
  return {
      {"p05", s.p05 * scale}, {"p50", s.p50 * scale}, {"p95", s.p95 * scale}, {"count", s.count}};
}

nlohmann::json uncertainty_json(const Result& res) {
  const Uncertainty& u = *res.uncertainty;
  nlohmann::json j;
  j["replicas"] = u.replicas;
  j["failed"] = u.failed;
  if (!u.failure.empty()) j["first_failure"] = u.failure;
  j["seconds"] = u.seconds;
  j["method"] =
      "parametric bootstrap: each smoothed profile at its measured points + N(0, sigma^2) noise, "
      "through the same estimator; quantiles 5/50/95 % of the replicas (Hyndman-Fan definition "
      "6: with 16 replicas the 5-95 % interval is their range)";
  j["noise_sigma_mm"] = {{"wheel", u.wheel_sigma_mm}, {"rail", u.rail_sigma_mm}};
  j["smoothing_mm"] = {{"wheel", u.wheel_smoothing_mm}, {"rail", u.rail_smoothing_mm}};
  j["smoothing_rechosen"] = u.smoothing_rechosen;
  j["replica_smoothing_mm"] = {{"wheel", spread_json(u.wheel_smoothing, 1e3)},
                               {"rail", spread_json(u.rail_smoothing, 1e3)}};
  j["nominal"] = {{"r_m", spread_json(u.r)},   {"d_m", spread_json(u.d)},
                  {"h", spread_json(u.h)},     {"c2w", spread_json(u.c2w)},
                  {"c2r", spread_json(u.c2r)}, {"alpha", spread_json(u.alpha)}};
  nlohmann::json conicity = nlohmann::json::array();
  for (std::size_t i = 0; i < u.conicity.size(); ++i)
    conicity.push_back({{"amplitude_mm", kConicityAmplitudes[i] * 1e3},
                        {"en15302_nonlinear", spread_json(u.conicity[i])},
                        {"exact_3d", spread_json(u.exact_3d[i])}});
  j["conicity"] = conicity;
  nlohmann::json backbone = nlohmann::json::array();
  for (std::size_t i = 0; i < res.backbone.size() && i < u.wavelength.size(); ++i) {
    const auto& b = res.backbone[i];
    const bool lateral = b.kind == AmplitudeKind::kLateral;
    backbone.push_back({{"given", lateral ? "lateral" : "yaw"},
                        {lateral ? "lateral_amplitude_mm" : "yaw_amplitude_rad",
                         lateral ? b.amplitude * 1e3 : b.amplitude},
                        {"wavelength_m", spread_json(u.wavelength[i])},
                        {"equivalent_conicity", spread_json(u.orbit_conicity[i])}});
  }
  j["backbone"] = backbone;
  nlohmann::json jumps = nlohmann::json::array();
  for (const auto& jp : u.jumps)
    jumps.push_back({{"y_mm", jp.nominal * 1e3},
                     {"side", to_string(jp.side)},
                     {"y_mm_spread", spread_json(jp.lateral, 1e3)}});
  j["jumps"] = jumps;
  j["jumps_within_6mm"] = spread_json(u.jump_count);
  return j;
}

nlohmann::json nominal_json(const CentredContact& c) {
  return {{"r_m", c.rolling_radius},
          {"d_m", c.semi_gauge},
          {"h", c.conicity},
          {"contact_angle_rad", c.contact_angle},
          {"wheel_s_mm", c.wheel_s * 1e3},
          {"rail_y_mm", c.rail_y * 1e3},
          {"c2w", c.wheel_c[2]},
          {"c3w", c.wheel_c[3]},
          {"c4w", c.wheel_c[4]},
          {"c2r", c.rail_c[2]},
          {"c3r", c.rail_c[3]},
          {"c4r", c.rail_c[4]},
          {"slope_mismatch", c.slope_mismatch},
          {"axle_height_mm", c.axle_height * 1e3}};
}

}  // namespace

void print_conicity(const std::vector<ConicityPoint>& table) {
  fmt::print("  {:>8} {:>14} {:>12} {:>10} {:>10}\n", "A [mm]", "EN15302 nonlin", "regression",
             "harmonic", "exact 3D");
  for (const auto& c : table)
    fmt::print("  {:8.1f} {:14.4f} {:12.4f} {:10.4f} {:>10}{}\n", c.amplitude * 1e3, c.nonlinear,
               c.regression, c.harmonic,
               std::isnan(c.exact_3d) ? std::string("-") : fmt::format("{:.4f}", c.exact_3d),
               c.extrapolated ? "  (orbit leaves the table)" : "");
  fmt::print(
      "  (EN 15302 nonlinear method: closed orbit of y'' + dr(y)/(2 e r0) = 0; exact 3D: "
      "4 pi^2 r d / L^2\n   from the wavelength of the exact rolling kinematics, CVODE; see "
      "docs/theory.md for why they differ)\n");
}

nlohmann::json conicity_json(const std::vector<ConicityPoint>& table) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : table)
    out.push_back({{"amplitude_mm", c.amplitude * 1e3},
                   {"en15302_nonlinear", c.nonlinear},
                   {"en15302_regression", c.regression},
                   {"harmonic", c.harmonic},
                   {"exact_3d", number_or_null(c.exact_3d)},
                   {"orbit_leaves_table", c.extrapolated}});
  return out;
}

nlohmann::json backbone_json(const BackboneEntry& b) {
  const Orbit& o = b.orbit;
  nlohmann::json jumps_on_orbit = nlohmann::json::array();
  for (const auto& jp : o.jumps)
    jumps_on_orbit.push_back({{"time_rad", jp.time},
                              {"side", jp.side == Side::kLeft ? "left" : "right"},
                              {"y_mm", -jp.lateral * 1e3},
                              {"fold", jp.fold}});
  auto value = [&](double v) { return o.ok ? number_or_null(v) : nlohmann::json(nullptr); };
  const bool lateral = b.kind == AmplitudeKind::kLateral;
  return {{"given", lateral ? "lateral" : "yaw"},
          {"lateral_amplitude_mm",
           lateral ? nlohmann::json(b.amplitude * 1e3) : value(o.lateral_amplitude * 1e3)},
          {"ok", o.ok},
          {"message", o.message},
          {"yaw_amplitude_rad", lateral ? value(o.yaw_amplitude) : nlohmann::json(b.amplitude)},
          {"roll_amplitude_rad", value(o.roll_amplitude)},
          {"frequency", value(o.frequency_ratio)},
          {"period_rad", value(o.period)},
          {"wavelength_m", value(o.wavelength)},
          {"equivalent_conicity", value(o.equivalent_conicity)},
          {"closure_error", value(o.closure_error)},
          {"by_reversibility", o.by_reversibility},
          {"missed_jumps", o.missed_jumps},
          {"located_jumps", o.located_jumps},
          {"wheel_reach_mm", o.wheel_reach * 1e3},
          {"rail_reach_mm", o.rail_reach * 1e3},
          {"jumps", jumps_on_orbit}};
}

namespace {

// The table's yaw in words (sign: docs/conventions.md).
std::string yaw_description(const YawLaw& yaw) {
  if (yaw.at_zero == 0.0 && yaw.per_metre == 0.0) return "yaw 0";
  if (yaw.per_metre == 0.0) return fmt::format("yaw {:+.4g} mrad", yaw.at_zero * 1e3);
  return fmt::format("yaw {:+.4g} mrad {:+.4g} mrad/mm * y", yaw.at_zero * 1e3, yaw.per_metre);
}

// --poses: the full contact state of each pose.
void print_poses(const Result& res) {
  fmt::print(
      "\nPoses (rigid wheelset on both rails; y > 0 toward the right rail, yaw > 0 turns the "
      "leading end toward the left rail, roll > 0 lifts the left wheel; track frame: x forward, "
      "y toward the right rail, z up from the centred contact)\n");
  for (const auto& pose : res.poses) {
    const auto& p = pose.point;
    fmt::print(
        "  y = {:+.4f} mm, yaw = {:+.4f} mrad: roll {:+.6f} mrad, wheelset height z {:+.5f} "
        "mm, dr {:+.5f} mm\n",
        pose.lateral * 1e3, pose.yaw * 1e3, p.roll * 1e3, p.vertical * 1e3, p.delta_r * 1e3);
    for (int side = 0; side < 2; ++side) {
      const auto k = static_cast<std::size_t>(side);
      fmt::print(
          "    {} wheel s {:+9.4f} mm | rail y {:+9.4f} z {:+8.4f} mm | track x {:+8.4f} y "
          "{:+10.4f} z {:+8.4f} mm | lead {:+8.5f} mm | r {:9.4f} mm, angle {:8.4f} deg{}\n",
          side == 0 ? "left " : "right", p.wheel_s[k] * 1e3, p.rail_y[k] * 1e3, p.rail_z[k] * 1e3,
          p.track_x[k] * 1e3, p.track_y[k] * 1e3, p.track_z[k] * 1e3, p.lead[k] * 1e3,
          p.rolling_radius[k] * 1e3, p.contact_angle[k] * kDegree, p.flange[k] ? " (flange)" : "");
      if (p.competing_gap[k] <= res.pose_gap)
        fmt::print("          competing contact at wheel s {:+9.4f} mm, {:.4f} mm from touching\n",
                   p.competing_s[k] * 1e3, p.competing_gap[k] * 1e3);
    }
    for (const auto& j : pose.jumps)
      fmt::print("    (passed a jump at y = {:+.4f} mm, {} wheel)\n", j.lateral * 1e3,
                 j.side == Side::kLeft ? "left" : "right");
  }
}

nlohmann::json pose_json(const Result& res, const PoseResult& pose) {
  const auto& p = pose.point;
  nlohmann::json j = {{"y_mm", pose.lateral * 1e3},
                      {"yaw_mrad", pose.yaw * 1e3},
                      {"roll_rad", p.roll},
                      {"z_mm", p.vertical * 1e3},
                      {"delta_r_mm", p.delta_r * 1e3}};
  for (int side = 0; side < 2; ++side) {
    const auto k = static_cast<std::size_t>(side);
    nlohmann::json w = {{"wheel_s_mm", p.wheel_s[k] * 1e3},
                        {"rail_y_mm", p.rail_y[k] * 1e3},
                        {"rail_z_mm", p.rail_z[k] * 1e3},
                        {"track_x_mm", p.track_x[k] * 1e3},
                        {"track_y_mm", p.track_y[k] * 1e3},
                        {"track_z_mm", p.track_z[k] * 1e3},
                        {"contact_lead_mm", p.lead[k] * 1e3},
                        {"rolling_radius_mm", p.rolling_radius[k] * 1e3},
                        {"contact_angle_rad", p.contact_angle[k]},
                        {"flange", p.flange[k]},
                        {"competing", nullptr}};
    if (p.competing_gap[k] <= res.pose_gap)
      w["competing"] = {{"wheel_s_mm", p.competing_s[k] * 1e3},
                        {"gap_mm", p.competing_gap[k] * 1e3}};
    j[side == 0 ? "left" : "right"] = w;
  }
  nlohmann::json jumps = nlohmann::json::array();
  for (const auto& jp : pose.jumps)
    jumps.push_back(
        {{"y_mm", jp.lateral * 1e3}, {"side", jp.side == Side::kLeft ? "left" : "right"}});
  j["jumps_passed"] = jumps;
  return j;
}

// print_text, linear section: the closed-form linear kinematics and Klingel's.
void print_linear(const Result& res) {
  const auto& c = res.contact;
  const auto& k = res.linear;
  fmt::print("Linear kinematics (closed form, corrected eq. 8)\n");
  const bool jump_close = !c.other_minima.empty() && c.other_minima.front().gap < 1e-4;
  if (jump_close)
    fmt::print(
        "  NOTE: a competing contact is {:.3g} um from touching; these linear values hold\n"
        "        only until the contact jumps (a lateral displacement well below 1 mm)\n",
        c.other_minima.front().gap * 1e6);
  if (k.oscillatory) {
    fmt::print("  alpha/omega              {:12.6f}\n", k.frequency_ratio);
    fmt::print("  wavelength L0            {:12.3f} m\n", k.wavelength);
  } else {
    fmt::print("  alpha^2 < 0: the centred rolling is not a centre (check c2w < c2r)\n");
  }
  fmt::print("  Klingel alpha/omega      {:12.6f}  (cone on knife-edge rails: sqrt(h r/d))\n",
             k.klingel_frequency_ratio);
  fmt::print("  Klingel wavelength       {:12.3f} m   (difference {:+.2f} %)\n",
             k.klingel_wavelength, (k.wavelength / k.klingel_wavelength - 1) * 100);
}

// print_text, Taylor section: the coefficients of eq. (6), kappa, beta and the validity radius.
void print_taylor(const Result& res) {
  const auto& tc = res.taylor;
  fmt::print("\nTaylor expansion (eq. 6, per unit spin rate, automatic differentiation)\n");
  fmt::print("  yaw rate    a01 {:12.6g}   a03 {:12.6g}   a21 {:12.6g}\n", tc.a01(), tc.a03(),
             tc.a21());
  fmt::print("  roll rate   b10 {:12.6g}   b30 {:12.6g}   b12 {:12.6g}\n", tc.b10(), tc.b30(),
             tc.b12());
  fmt::print("  forward     c00 {:12.6g}   c20 {:12.6g}   c02 {:12.6g}\n", tc.c00(), tc.c20(),
             tc.c02());
  fmt::print("  alpha/omega {:.9f} from sqrt(-a01 b10) (corrected eq. 8: {:.9f})\n",
             tc.frequency_ratio(), res.linear.frequency_ratio);
  fmt::print(
      "  kappa {:.6g} (Omega = alpha (1 + kappa A^2), A = yaw amplitude [rad]); beta in the "
      "roll normalisation {:.6g}\n",
      tc.kappa(), tc.beta_roll());
  fmt::print("  the cubic model holds to 1 % up to a lateral amplitude of {:.3f} mm{}\n",
             res.validity.lateral * 1e3,
             res.validity.message.empty() ? "" : " (" + res.validity.message + ")");
  if (res.validity.warning)
    fmt::print(
        "  WARNING: below 1 mm: the Taylor coefficients and kappa describe a tiny range only\n");
}

// print_text, contact-function section: the jumps, the flange contact and the sampled table.
void print_contact_functions(const Result& res) {
  const auto& t = res.functions;
  fmt::print(
      "\nContact functions (rigid wheelset rolling on both rails, {}; y > 0 toward the "
      "right rail)\n",
      yaw_description(res.yaw));
  if (t.jumps.empty()) fmt::print("  no contact jumps within +-{:.0f} mm\n", kTableHalfWidth * 1e3);
  for (const auto& j : t.jumps)
    if (j.lateral > 0)
      fmt::print(
          "  jump at y = {:+8.4f} mm  {} wheel: s {:+8.3f} -> {:+8.3f} mm, rail y {:+7.3f} "
          "-> {:+7.3f} mm\n",
          j.lateral * 1e3, j.side == Side::kLeft ? "left " : "right", j.from_wheel_s * 1e3,
          j.to_wheel_s * 1e3, j.from_rail_y * 1e3, j.to_rail_y * 1e3);
  const auto flange = std::find_if(t.points.begin(), t.points.end(),
                                   [](const auto& p) { return p.lateral > 0 && p.flange[1]; });
  if (flange != t.points.end())
    fmt::print("  flange contact (contact angle > 60 deg) from y = {:+.3f} mm\n",
               flange->lateral * 1e3);
  if (!t.stopped.empty()) fmt::print("  table ends early: {}\n", t.stopped);
  const char* position = res.local ? "chi_R [mm]" : "s_R [mm]";
  const char* rail_position = res.local ? "gamma_R" : "rail y_R";
  fmt::print("  {:>6} {:>12} {:>12} {:>12} {:>10} {:>10} {:>10}\n", "y [mm]", "dr [mm]",
             res.local ? "" : "EN15302 dr", "roll [mrad]", "angle R", position, rail_position);
  for (const double y : {0.5e-3, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 6e-3, 7e-3, 8e-3}) {
    const auto p = std::find_if(t.points.begin(), t.points.end(),
                                [&](const auto& q) { return std::abs(q.lateral - y) < 1e-9; });
    const auto q = std::find_if(res.en15302.points.begin(), res.en15302.points.end(),
                                [&](const auto& r) { return std::abs(r.y - y) < 1e-9; });
    if (p == t.points.end()) continue;
    fmt::print("  {:6.1f} {:12.4f} {:>12} {:12.4f} {:9.2f}d {:10.3f} {:10.3f}\n", y * 1e3,
               p->delta_r * 1e3,
               q != res.en15302.points.end() ? fmt::format("{:.4f}", q->delta_r * 1e3)
                                             : std::string(res.local ? "" : "-"),
               p->roll * 1e3, p->contact_angle[1] * kDegree, p->wheel_s[1] * 1e3,
               p->rail_y[1] * 1e3);
  }
  if (!res.local)
    fmt::print(
        "  (dr with the wheelset rolling; EN 15302 dr with each wheel lowered onto its rail, "
        "no roll)\n");
}

// print_text, nonlinear section: one row per orbit of the backbone (CVODE).
void print_backbone(const Result& res) {
  fmt::print("\nNonlinear kinematic oscillation (CVODE, rtol {:.0e}, {})\n", res.rtol,
             res.single_branch ? "local model, single contact branch"
             : res.local       ? "local model, global check on"
                               : "through the contact jumps");
  // The amplitude as given: lateral [mm], or yaw [mrad] (a column only when yaw ones are given).
  const bool any_yaw = std::any_of(res.backbone.begin(), res.backbone.end(),
                                   [](const auto& b) { return b.kind == AmplitudeKind::kYaw; });
  fmt::print("  {:>7}{} {:>10} {:>11} {:>11} {:>10} {:>9} {:>6} {:>9}\n", "A [mm]",
             any_yaw ? fmt::format(" {:>10}", "psi0[mrad]") : "", "Omega/w", "L [m]", "yaw [mrad]",
             "roll[mrad]", "tan ge", "jumps", "closure");
  for (const auto& b : res.backbone) {
    const Orbit& ob = b.orbit;
    const std::string yaw_column = !any_yaw ? ""
                                   : b.kind == AmplitudeKind::kYaw
                                       ? fmt::format(" {:10.3f}", b.amplitude * 1e3)
                                       : fmt::format(" {:>10}", "");
    const std::string given =
        (b.kind == AmplitudeKind::kLateral ? fmt::format("{:7.2f}", b.amplitude * 1e3)
                                           : fmt::format("{:>7}", "")) +
        yaw_column;
    if (!ob.ok) {
      fmt::print("  {}  no closed orbit: {}\n", given, ob.message);
      continue;
    }
    fmt::print("  {} {:10.6f} {:11.4f} {:11.4f} {:10.4f} {:9.4f} {:6d} {:9.1e}{}{}\n", given,
               ob.frequency_ratio, ob.wavelength, ob.yaw_amplitude * 1e3, ob.roll_amplitude * 1e3,
               ob.equivalent_conicity, static_cast<int>(ob.jumps.size()), ob.closure_error,
               ob.by_reversibility ? "*" : "",
               b.kind == AmplitudeKind::kYaw
                   ? fmt::format("  (lateral {:.3f} mm)", ob.lateral_amplitude * 1e3)
                   : "");
  }
  const bool any_half = std::any_of(res.backbone.begin(), res.backbone.end(),
                                    [](const auto& b) { return b.orbit.by_reversibility; });
  fmt::print("  (tan ge = 4 pi^2 r d / L^2; closure: state after one period minus the start{})\n",
             any_half ? "; *: half a period by reversibility, jumps of the first half, closure the "
                        "mirror check, the state at T/2 against the start mirrored"
                      : "");
}

// print_text, last section: the warnings collected by compute().
void print_warnings(const Result& res) {
  if (!res.warnings.empty()) {
    fmt::print("\nWarnings\n");
    for (const auto& w : res.warnings) fmt::print("  - {}\n", w);
  }
}

// to_json, "input" (and "profiles" for files): what was computed, from what.
void add_input_json(nlohmann::json& j, const Options& o, const Result& res) {
  if (res.local) {
    const auto& s = res.local_spec;
    j["input"] = {
        {"local", s.text},
        {"wheel", s.wheel_description()},
        {"rail", s.rail_description()},
        {"wheel_extent_m", s.wheel_extent},
        {"rail_extent_m", s.knife_edge ? nlohmann::json(nullptr) : nlohmann::json(s.rail_extent)},
        {"single_branch", res.single_branch},
        {"model", local_model(res)},
        {"rtol", res.rtol},
        {"half_periods", o.half_periods}};
  } else {
    const auto& s = res.track->setup();
    j["input"] = {{"wheel_file", o.wheel_file},
                  {"rail_file", o.rail_file},
                  {"gauge_mm", s.gauge * 1e3},
                  {"rail_inclination", s.rail_inclination},
                  {"flange_back_mm", s.flange_back * 1e3},
                  {"nominal_radius_mm", s.nominal_radius * 1e3},
                  {"smoothing_wavelength_mm",
                   o.smoothing_mm >= 0 ? o.smoothing_mm : res.wheel_noise.smoothing_mm},
                  {"rtol", res.rtol},
                  {"half_periods", o.half_periods}};
    j["profiles"] = profile_noise_json(res);
  }
}

// to_json of different left and right profiles: the right side, the EN 15302 dr and its jumps
// (the exact 3D sections empty).
void add_asymmetric_json(nlohmann::json& j, const Options& o, const Result& res) {
  j["input"]["wheel_right_file"] = o.wheel_right_file.empty() ? o.wheel_file : o.wheel_right_file;
  j["input"]["rail_right_file"] = o.rail_right_file.empty() ? o.rail_file : o.rail_right_file;
  j["input"]["nominal_radius_right_mm"] = res.track_right->setup().nominal_radius * 1e3;
  j["nominal_right"] = nominal_json(res.contact_right);
  j["linear"] = nullptr;
  j["taylor"] = nullptr;
  j["backbone"] = nlohmann::json::array();
  j["contact_functions"] = nlohmann::json::array();
  j["jumps"] = nlohmann::json::array();
  nlohmann::json en = nlohmann::json::array();
  for (const auto& p : res.en15302.points)
    en.push_back({{"y_mm", p.y * 1e3},
                  {"delta_r_mm", p.delta_r * 1e3},
                  {"r_left_mm", p.r_left * 1e3},
                  {"r_right_mm", p.r_right * 1e3}});
  j["en15302_delta_r"] = en;
  nlohmann::json en_jumps = nlohmann::json::array();
  for (const auto& jp : res.en15302.jumps)
    en_jumps.push_back({{"y_mm", jp.lateral * 1e3},
                        {"side", jp.side == Side::kLeft ? "left" : "right"},
                        {"from_wheel_s_mm", jp.from_wheel_s * 1e3},
                        {"to_wheel_s_mm", jp.to_wheel_s * 1e3}});
  j["en15302_jumps"] = en_jumps;
}

// to_json, "linear": the closed-form linear kinematics and Klingel's.
nlohmann::json linear_json(const LinearKinematics& k) {
  return {{"alpha", number_or_null(k.frequency_ratio)},
          {"wavelength_m", number_or_null(k.wavelength)},
          {"klingel_alpha", number_or_null(k.klingel_frequency_ratio)},
          {"klingel_wavelength_m", number_or_null(k.klingel_wavelength)},
          {"alpha_eq8_as_printed", number_or_null(k.frequency_ratio_printed)}};
}

// to_json, "competing_contacts": the other minima of the centred contact (profile files only).
nlohmann::json competing_contacts_json(const Result& res) {
  nlohmann::json competing = nlohmann::json::array();
  if (!res.local)
    for (const auto& m : res.contact.other_minima)
      competing.push_back(
          {{"wheel_s_mm", (m.lateral - res.track->taping_line()) * 1e3}, {"gap_mm", m.gap * 1e3}});
  return competing;
}

// to_json, "contact_functions": the table, every 0.1 mm.
nlohmann::json contact_functions_json(const ContactFunctionTable& t) {
  nlohmann::json table = nlohmann::json::array();
  for (std::size_t i = 0; i < t.points.size(); i += 10) {  // every 0.1 mm
    const auto& p = t.points[i];
    table.push_back({{"y_mm", p.lateral * 1e3},
                     {"yaw_rad", p.yaw},
                     {"roll_rad", p.roll},
                     {"z_mm", p.vertical * 1e3},
                     {"contact_lead_left_mm", p.lead[0] * 1e3},
                     {"contact_lead_right_mm", p.lead[1] * 1e3},
                     {"delta_r_mm", p.delta_r * 1e3},
                     {"r_left_mm", p.rolling_radius[0] * 1e3},
                     {"r_right_mm", p.rolling_radius[1] * 1e3},
                     {"contact_angle_left_rad", p.contact_angle[0]},
                     {"contact_angle_right_rad", p.contact_angle[1]},
                     {"wheel_s_left_mm", p.wheel_s[0] * 1e3},
                     {"wheel_s_right_mm", p.wheel_s[1] * 1e3},
                     {"rail_y_left_mm", p.rail_y[0] * 1e3},
                     {"rail_y_right_mm", p.rail_y[1] * 1e3},
                     {"flange_left", p.flange[0]},
                     {"flange_right", p.flange[1]}});
  }
  return table;
}

// to_json, "jumps": the contact jumps of the contact-function table.
nlohmann::json contact_jumps_json(const ContactFunctionTable& t) {
  nlohmann::json jumps = nlohmann::json::array();
  for (const auto& jp : t.jumps)
    jumps.push_back({{"y_mm", jp.lateral * 1e3},
                     {"side", jp.side == Side::kLeft ? "left" : "right"},
                     {"from_wheel_s_mm", jp.from_wheel_s * 1e3},
                     {"to_wheel_s_mm", jp.to_wheel_s * 1e3},
                     {"from_rail_y_mm", jp.from_rail_y * 1e3},
                     {"to_rail_y_mm", jp.to_rail_y * 1e3}});
  return jumps;
}

// to_json, "taylor": the coefficients of eq. (6), kappa, beta and the validity radius.
nlohmann::json taylor_json(const Result& res) {
  const auto& tc = res.taylor;
  return {{"a01", tc.a01()},
          {"a03", tc.a03()},
          {"a21", tc.a21()},
          {"b10", tc.b10()},
          {"b30", tc.b30()},
          {"b12", tc.b12()},
          {"c00", tc.c00()},
          {"c20", tc.c20()},
          {"c02", tc.c02()},
          {"alpha", number_or_null(tc.frequency_ratio())},
          {"kappa", tc.kappa()},
          {"beta_roll", tc.beta_roll()},
          {"symmetry_zero_size", tc.symmetry_zero_size()},
          {"validity_lateral_mm", res.validity.lateral * 1e3},
          {"validity_warning", res.validity.warning},
          {"validity_note", res.validity.message}};
}

// to_json, "smoothing_check": one smoothing level.
nlohmann::json smoothing_level_json(const SmoothingLevel& l) {
  return nlohmann::json{{"wavelength_mm", l.wavelength_mm},
                        {"c2w", l.wheel_c[0]},
                        {"c3w", l.wheel_c[1]},
                        {"c4w", l.wheel_c[2]},
                        {"c2r", l.rail_c[0]},
                        {"c3r", l.rail_c[1]},
                        {"c4r", l.rail_c[2]},
                        {"alpha", number_or_null(l.alpha)},
                        {"conicity_3mm", number_or_null(l.conicity_3mm)}};
}

// to_json, the sections of the exact 3D kinematics of a symmetric pair.
void add_symmetric_json(nlohmann::json& j, const Result& res) {
  j["linear"] = linear_json(res.linear);
  j["competing_contacts"] = competing_contacts_json(res);
  j["contact_functions"] = contact_functions_json(res.functions);
  j["contact_functions_yaw"] = {{"yaw_mrad", res.yaw.at_zero * 1e3},
                                {"yaw_per_mm_mrad", res.yaw.per_metre}};
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& pose : res.poses) poses.push_back(pose_json(res, pose));
  j["poses"] = poses;
  if (res.local)
    j["contact_functions_positions"] =
        "local profiles: wheel_s_* is chi and rail_y_* is gamma, from the centred contact";
  j["jumps"] = contact_jumps_json(res.functions);
  nlohmann::json en = nlohmann::json::array();
  for (const auto& p : res.en15302.points)
    en.push_back({{"y_mm", p.y * 1e3}, {"delta_r_mm", p.delta_r * 1e3}});
  j["en15302_delta_r"] = en;
  if (!res.functions.stopped.empty()) j["contact_functions_note"] = res.functions.stopped;
  nlohmann::json backbone = nlohmann::json::array();
  for (const auto& b : res.backbone) backbone.push_back(backbone_json(b));
  j["backbone"] = backbone;
  j["taylor"] = taylor_json(res);
  if (res.smoothing)
    j["smoothing_check"] = {{"used", smoothing_level_json(res.smoothing->used)},
                            {"other", smoothing_level_json(res.smoothing->other)}};
}

}  // namespace

void print_text(const Options& o, const Result& res) {
  fmt::print("wheelset-kin {} — exact kinematics of a wheelset on straight track\n\n",
             WHEELSET_VERSION);
  print_setup(o, res);
  if (res.asymmetric) {
    print_asymmetric(res);
    return;
  }
  print_centred_contact(res.contact, res.local ? nullptr : &*res.track,
                        "Centred contact (y = yaw = roll = 0), each side");
  print_linear(res);
  print_taylor(res);
  print_contact_functions(res);
  if (!res.poses.empty()) print_poses(res);
  print_backbone(res);
  fmt::print("\nEquivalent conicity (from the {})\n", res.conicity_source);
  print_conicity(res.conicity);
  if (res.smoothing) print_smoothing(*res.smoothing);
  if (res.uncertainty) print_uncertainty(res);
  print_warnings(res);
}

nlohmann::json to_json(const Options& o, const Result& res) {
  nlohmann::json j;
  j["schema"] = "wheelset-kin/1";
  j["version"] = WHEELSET_VERSION;
  add_input_json(j, o, res);
  j["nominal"] = nominal_json(res.contact);
  if (res.asymmetric)
    add_asymmetric_json(j, o, res);
  else
    add_symmetric_json(j, res);
  j["conicity"] = conicity_json(res.conicity);
  j["conicity_source"] = res.conicity_source;
  j["uncertainty"] = res.uncertainty ? uncertainty_json(res) : nlohmann::json(nullptr);
  j["warnings"] = res.warnings;
  return j;
}

}  // namespace wheelset::cli
