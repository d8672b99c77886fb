#include "design_conicity.hpp"

#include <fmt/format.h>

#include <cmath>

#include "wheelset/contact/functions.hpp"
#include "wheelset/en15302/conicity.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/error.hpp"
#include "wheelset/io/any.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/profile/en13715.hpp"
#include "wheelset/track/centred_contact.hpp"

namespace wheelset::cli {

const char* to_string(SrRealisation r) {
  return r == SrRealisation::kFlangeBack ? "flange-back" : "flange-thickness";
}

SrRealisation parse_sr_realisation(const std::string& text) {
  if (text == "flange-back") return SrRealisation::kFlangeBack;
  if (text == "flange-thickness") return SrRealisation::kFlangeThickness;
  throw InputError("--sr-by " + text + ": use flange-back or flange-thickness");
}

const char* to_string(ReferenceWheel w) {
  return w == ReferenceWheel::kS1002 ? "S1002" : "GV 1/40";
}

ReferenceWheelset reference_wheelset(ReferenceWheel wheel, double sr_mm, SrRealisation asked,
                                     double flange_height_mm) {
  using standard::En13715Flange;
  ReferenceWheelset w;
  w.wheel = wheel;
  w.sr_mm = sr_mm;
  w.flange_height_mm = flange_height_mm;
  w.realisation = asked;
  constexpr double kFlangeBackMm = 1360.0;  // EN 13715 / TSI nominal flange-back
  if (asked == SrRealisation::kFlangeThickness) {
    const double e = (sr_mm - kFlangeBackMm) / 2;
    if (e >= En13715Flange::kMinThicknessMm - 1e-9 && e <= En13715Flange::kMaxThicknessMm + 1e-9) {
      w.flange_thickness_mm =
          std::clamp(e, En13715Flange::kMinThicknessMm, En13715Flange::kMaxThicknessMm);
      w.flange_back_mm = kFlangeBackMm;
      return w;
    }
    w.note = fmt::format(
        "SR {:g} mm by the flange thickness needs e = {:g} mm, outside the EN 13715 family "
        "({:g} ... {:g} mm): realised by the flange-back instead",
        sr_mm, e, En13715Flange::kMinThicknessMm, En13715Flange::kMaxThicknessMm);
    w.realisation = SrRealisation::kFlangeBack;
  }
  w.flange_thickness_mm = En13715Flange::kMaxThicknessMm;  // the nominal flange, 32.5 mm
  w.flange_back_mm = sr_mm - 2 * w.flange_thickness_mm;
  return w;
}

std::vector<ReferenceWheelset> tsi_reference_wheelsets(SrRealisation asked) {
  std::vector<ReferenceWheelset> out;
  for (const ReferenceWheel wheel : {ReferenceWheel::kS1002, ReferenceWheel::kGv140})
    for (const double sr : {1420.0, 1426.0}) out.push_back(reference_wheelset(wheel, sr, asked));
  return out;
}

ProfileCurve reference_wheel_curve(const ReferenceWheelset& w) {
  const standard::En13715Flange flange{w.flange_thickness_mm, w.flange_height_mm};
  if (w.wheel == ReferenceWheel::kS1002)
    return ProfileCurve::from_points(standard::S1002FamilyWheel(flange).sample(1e-4, true));
  return ProfileCurve::from_points(standard::Gv140Wheel(flange).sample(1e-4, true));
}

ReadProfile read_profile_for_check(const std::string& file, ProfileKind kind, double smoothing_mm) {
  ProfileFormatOptions format;
  format.kind = kind;
  ProfilePoints points = read_profile_any(file, format).points;
  Options o;
  o.smoothing_mm = smoothing_mm;
  const ProfileNoise noise = profile_noise(points, o);
  ProfileCurve curve = ProfileCurve::from_points(smoothed_points(points, noise.smoothing_mm));
  return {std::move(points), noise, std::move(curve)};
}

ConicityAtAmplitude conicity_at(const Track& track, double amplitude, const ConicityOptions& o) {
  ConicityAtAmplitude out;
  out.amplitude = amplitude;
  // EN 15302: Δr of the independent wheels every 0.1 mm, 1 mm beyond the amplitude.
  const DeltaRTable dr = independent_wheels_delta_r(track, track, amplitude + 1e-3, 1e-4,
                                                    DeltaROptions{.locate_jumps = false});
  out.en15302 = equivalent_conicity(delta_r_function(dr), amplitude).nonlinear;
  if (!o.jumps && !o.exact_3d) return out;
  const CentredContact contact = find_centred_contact(track);
  if (o.jumps) {  // the contact-function jumps within the amplitude (a single run's 0.02 mm)
    const ContactFunctionTable table =
        ContactFunctions(track, contact, o.functions).table(amplitude, 2e-5);
    for (const auto& j : table.jumps)
      if (std::abs(j.lateral) <= amplitude + 1e-12) out.jumps.push_back(j);
  }
  if (!o.exact_3d) return out;
  IntegratorOptions io;
  io.relative_tolerance = o.rtol;
  io.record_trajectory = false;
  io.global = o.global;
  KinematicIntegrator integrator(symmetric_geometry(contact), io);
  const Orbit orbit = integrator.orbit(amplitude, AmplitudeKind::kLateral);
  out.closure_error = orbit.closure_error;
  if (!orbit.ok) {
    out.exact_problem = "no orbit: " + orbit.message;
    return out;
  }
  out.exact_3d = orbit.equivalent_conicity;
  if (orbit.missed_jumps > 0)
    out.exact_problem = fmt::format("{} contact jumps found late (closure {:.1e} rad)",
                                    orbit.missed_jumps, orbit.closure_error);
  return out;
}

}  // namespace wheelset::cli
