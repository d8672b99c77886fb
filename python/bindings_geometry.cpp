// wheelset_kin._core, part 1 (the module definition): the exceptions, profiles (files, standard
// profiles, splines), the track, the centred contact, the contact solver and contact functions,
// the EN 15302 Δr and the equivalent conicity of a Δr table. SI units (metres, radians).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "local_profiles.hpp"
#include "wheelset/contact/functions.hpp"
#include "wheelset/contact/solver.hpp"
#include "wheelset/en15302/conicity.hpp"
#include "wheelset/en15302/delta_r.hpp"
#include "wheelset/error.hpp"
#include "wheelset/io/any.hpp"
#include "wheelset/profile/curve.hpp"
#include "wheelset/profile/en13674.hpp"
#include "wheelset/profile/en13715.hpp"
#include "wheelset/profile/standard.hpp"
#include "wheelset/track/centred_contact.hpp"
#include "wheelset/track/track.hpp"

namespace wheelset::python {
namespace {

// A profile as read from a file or sampled from a definition: the points in the project's
// conventions (metres), the breaks, what the reader applied.
struct Profile {
  ProfilePoints points;
  std::string kind;    // "wheel", "rail" or "" (not known)
  std::string format;  // "CSV", "SIMPACK", ... or "" (not from a file)
  std::vector<std::string> notes;
};

const char* kind_name(ProfileKind k) {
  return k == ProfileKind::kWheel ? "wheel" : "rail";
}

std::optional<ProfileKind> kind_of(const std::optional<std::string>& kind) {
  if (!kind) return std::nullopt;
  if (*kind == "wheel") return ProfileKind::kWheel;
  if (*kind == "rail") return ProfileKind::kRail;
  throw InputError("profile kind must be \"wheel\" or \"rail\", not \"" + *kind + "\"");
}

std::optional<ProfileFormat> format_of(const std::optional<std::string>& format) {
  if (!format) return std::nullopt;
  std::string f = *format;
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return std::tolower(c); });
  if (f == "csv") return ProfileFormat::kCsv;
  if (f == "simpack") return ProfileFormat::kSimpack;
  if (f == "miniprof") return ProfileFormat::kMiniprof;
  if (f == "gensys") return ProfileFormat::kGensys;
  if (f == "vampire") return ProfileFormat::kVampire;
  throw InputError("profile format must be one of csv, simpack, miniprof, gensys, vampire, not \"" +
                   *format + "\"");
}

Profile profile_of(ProfileReadReport report) {
  return {std::move(report.points), kind_name(report.kind), report.format, std::move(report.notes)};
}

ProfileFormatOptions format_options(const std::optional<std::string>& kind,
                                    const std::optional<std::string>& format) {
  ProfileFormatOptions options;
  options.kind = kind_of(kind);
  options.format = format_of(format);
  return options;
}

// f(x) for every element of x, in the shape of x.
template <typename F>
py::array_t<double> map(const DoubleArray& x, F f) {
  std::vector<double> out(static_cast<std::size_t>(x.size()));
  const double* in = x.data();
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = f(in[i]);
  }
  return shaped_like(x, out);
}

ProfileCurve curve_from_arrays(const DoubleArray& lateral, const DoubleArray& vertical,
                               const std::optional<DoubleArray>& breaks, const std::string& name) {
  ProfilePoints p;
  p.lateral = values_of(lateral);
  p.vertical = values_of(vertical);
  if (p.lateral.size() != p.vertical.size())
    throw InputError(name, 0, "lateral and vertical must have the same length");
  if (breaks) p.breaks = values_of(*breaks);
  p.source = name;
  return ProfileCurve::from_points(p);
}

// The standard profiles by name (case-insensitive, blanks and '_' as '-').
standard::AnalyticProfile standard_profile(const std::string& name) {
  std::string key;
  for (const char c : name)
    key += (c == ' ' || c == '_') ? '-'
                                  : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  using standard::En15302Wheel;
  if (key == "S1002") return standard::S1002Wheel();
  if (key == "S1002-PUBLISHED")
    return standard::S1002Wheel(standard::S1002Wheel::Variant::kPublished);
  if (key == "60E1" || key == "UIC60") return standard::Rail60E1();
  if (key == "60E1-10.228" || key == "UIC60-10228")
    return standard::Rail60E1(standard::Rail60E1::Layout::kJunction10_228);
  if (key == "54E1" || key == "UIC54") return standard::Rail54E1();
  if (key == "60E2") return standard::Rail60E2();
  if (key == "EN15302-A") return En15302Wheel(En15302Wheel::Variant::kA);
  if (key == "EN15302-B") return En15302Wheel(En15302Wheel::Variant::kB);
  if (key == "EN15302-H") return En15302Wheel(En15302Wheel::Variant::kH);
  if (key == "EN15302-I") return En15302Wheel(En15302Wheel::Variant::kI);
  if (key == "EN15302-C") return En15302Wheel(En15302Wheel::Variant::kC);
  if (key == "EN15302-RAIL-A" || key == "EN15302-RAILA") return standard::En15302RailA();
  throw InputError("unknown standard profile \"" + name +
                   "\": use one of standard_profile_names()");
}

const std::vector<std::string> kStandardNames = {
    "S1002",     "S1002-published", "60E1",      "60E1-10.228", "54E1",      "60E2",
    "EN15302-A", "EN15302-B",       "EN15302-H", "EN15302-I",   "EN15302-C", "EN15302-rail-A"};

standard::En13715Flange flange_of(double thickness, double height) {
  standard::En13715Flange f;
  f.thickness_mm = thickness * 1e3;
  f.height_mm = height * 1e3;
  return f;
}

// The contact states of a solver over arrays of poses, as a dict of arrays.
py::dict states_dict(const std::vector<ContactState>& states) {
  const std::size_t n = states.size();
  std::vector<double> yaw(n), roll(n), lateral(n), vertical(n), residual(n);
  std::vector<std::array<double, 2>> chi(n), delta(n), xi(n), gamma(n);
  std::vector<bool> ok(n);
  std::vector<int> iterations(n);
  py::list status;
  py::array_t<double> X({static_cast<py::ssize_t>(n), py::ssize_t{10}});
  double* x = X.mutable_data();
  for (std::size_t i = 0; i < n; ++i) {
    const ContactState& s = states[i];
    yaw[i] = s.yaw;
    roll[i] = s.roll;
    lateral[i] = s.lateral();
    vertical[i] = s.vertical();
    residual[i] = s.residual;
    for (const Side side : kBothSides) {
      chi[i][index(side)] = s.chi(side);
      delta[i][index(side)] = s.delta(side);
      xi[i][index(side)] = s.xi(side);
      gamma[i][index(side)] = s.gamma(side);
    }
    ok[i] = s.ok();
    iterations[i] = s.iterations;
    status.append(to_string(s.status));
    for (int k = 0; k < 10; ++k) x[10 * i + static_cast<std::size_t>(k)] = s.X[k];
  }
  py::dict d;
  d["yaw"] = to_array(yaw);
  d["roll"] = to_array(roll);
  d["lateral"] = to_array(lateral);
  d["vertical"] = to_array(vertical);
  d["chi"] = to_array(chi);
  d["delta"] = to_array(delta);
  d["xi"] = to_array(xi);
  d["gamma"] = to_array(gamma);
  d["X"] = X;
  d["ok"] = to_array(ok);
  d["status"] = status;
  d["iterations"] = to_array(iterations);
  d["residual"] = to_array(residual);
  return d;
}

// Solves at each pose (a, b) of two broadcast arrays, warm-started from the previous solution if
// `continuation` and it converged.
template <typename Solve>
py::dict solve_poses(const DoubleArray& a, const DoubleArray& b, bool continuation, Solve solve) {
  const py::tuple pair = py::module_::import("numpy").attr("broadcast_arrays")(a, b);
  const std::vector<double> first = values_of(DoubleArray::ensure(pair[0]));
  const std::vector<double> second = values_of(DoubleArray::ensure(pair[1]));
  std::vector<ContactState> states(first.size());
  {
    py::gil_scoped_release release;
    ContactState guess;
    for (std::size_t i = 0; i < first.size(); ++i) {
      states[i] = solve(first[i], second[i], guess);
      guess = continuation && states[i].ok() ? states[i] : ContactState{};
    }
  }
  return states_dict(states);
}

// Contact-function points as a dict of arrays (metres, radians; y toward the right rail).
py::dict points_dict(const std::vector<ContactFunctionPoint>& points) {
  const std::size_t n = points.size();
  std::vector<double> lateral(n), yaw(n), roll(n), vertical(n), delta_r(n), residual(n);
  std::vector<std::array<double, 2>> radius(n), angle(n), wheel_s(n), rail_y(n), rail_z(n),
      track_x(n), track_y(n), track_z(n), lead(n), competing_gap(n), competing_s(n);
  std::vector<std::array<bool, 2>> flange(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ContactFunctionPoint& p = points[i];
    lateral[i] = p.lateral;
    yaw[i] = p.yaw;
    roll[i] = p.roll;
    vertical[i] = p.vertical;
    delta_r[i] = p.delta_r;
    residual[i] = p.residual;
    radius[i] = p.rolling_radius;
    angle[i] = p.contact_angle;
    wheel_s[i] = p.wheel_s;
    rail_y[i] = p.rail_y;
    rail_z[i] = p.rail_z;
    track_x[i] = p.track_x;
    track_y[i] = p.track_y;
    track_z[i] = p.track_z;
    lead[i] = p.lead;
    competing_gap[i] = p.competing_gap;
    competing_s[i] = p.competing_s;
    flange[i] = p.flange;
  }
  py::dict d;
  d["lateral"] = to_array(lateral);
  d["yaw"] = to_array(yaw);
  d["roll"] = to_array(roll);
  d["vertical"] = to_array(vertical);
  d["rolling_radius"] = to_array(radius);
  d["delta_r"] = to_array(delta_r);
  d["contact_angle"] = to_array(angle);
  d["wheel_s"] = to_array(wheel_s);
  d["rail_y"] = to_array(rail_y);
  d["rail_z"] = to_array(rail_z);
  d["track_x"] = to_array(track_x);
  d["track_y"] = to_array(track_y);
  d["track_z"] = to_array(track_z);
  d["lead"] = to_array(lead);
  d["competing_gap"] = to_array(competing_gap);
  d["competing_s"] = to_array(competing_s);
  d["flange"] = to_array(flange);
  d["residual"] = to_array(residual);
  return d;
}

// The EN 15302 Δr table as a dict of arrays.
py::dict delta_r_dict(const DeltaRTable& t) {
  const std::size_t n = t.points.size();
  std::vector<double> y(n), r_left(n), r_right(n), dr(n);
  std::vector<std::array<double, 2>> wheel_s(n), rail_y(n), rail_z(n), lateral(n), angle(n),
      competing_gap(n), competing_s(n);
  std::vector<std::array<bool, 2>> flange(n);
  for (std::size_t i = 0; i < n; ++i) {
    const DeltaRPoint& p = t.points[i];
    y[i] = p.y;
    r_left[i] = p.r_left;
    r_right[i] = p.r_right;
    dr[i] = p.delta_r;
    for (const Side side : kBothSides) {
      const SideContact& c = p.side(side);
      const std::size_t k = index(side);
      wheel_s[i][k] = c.wheel_s;
      rail_y[i][k] = c.rail_y;
      rail_z[i][k] = c.rail_z;
      lateral[i][k] = c.lateral;
      angle[i][k] = c.contact_angle;
      competing_gap[i][k] = c.competing_gap;
      competing_s[i][k] = c.competing_wheel_s;
      flange[i][k] = c.flange_contact;
    }
  }
  py::dict d;
  d["y"] = to_array(y);
  d["r_left"] = to_array(r_left);
  d["r_right"] = to_array(r_right);
  d["delta_r"] = to_array(dr);
  d["wheel_s"] = to_array(wheel_s);
  d["rail_y"] = to_array(rail_y);
  d["rail_z"] = to_array(rail_z);
  d["track_lateral"] = to_array(lateral);
  d["contact_angle"] = to_array(angle);
  d["flange"] = to_array(flange);
  d["competing_gap"] = to_array(competing_gap);
  d["competing_wheel_s"] = to_array(competing_s);
  d["jumps"] = jump_list(t.jumps);
  return d;
}

py::dict conicity_dict(const DeltaRFunction& dr, const std::vector<double>& amplitudes) {
  std::vector<ConicityPoint> points(amplitudes.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < amplitudes.size(); ++i)
      points[i] = equivalent_conicity(dr, amplitudes[i]);
  }
  const std::size_t n = points.size();
  std::vector<double> amplitude(n), nonlinear(n), regression(n), harmonic(n), y_minus(n), y_plus(n),
      factor(n);
  std::vector<bool> extrapolated(n);
  for (std::size_t i = 0; i < n; ++i) {
    amplitude[i] = points[i].amplitude;
    nonlinear[i] = points[i].nonlinear;
    regression[i] = points[i].regression;
    harmonic[i] = points[i].harmonic;
    y_minus[i] = points[i].y_minus;
    y_plus[i] = points[i].y_plus;
    factor[i] = points[i].wavelength_factor;
    extrapolated[i] = points[i].extrapolated;
  }
  py::dict d;
  d["amplitude"] = to_array(amplitude);
  d["nonlinear"] = to_array(nonlinear);
  d["regression"] = to_array(regression);
  d["harmonic"] = to_array(harmonic);
  d["y_minus"] = to_array(y_minus);
  d["y_plus"] = to_array(y_plus);
  d["wavelength_factor"] = to_array(factor);
  d["extrapolated"] = to_array(extrapolated);
  return d;
}

const char* shape_name(const ProfileCurve& c) {
  switch (c.shape().index()) {
    case 0:
      return "spline";
    case 1:
      return "line";
    case 2:
      return "arc";
    case 3:
      return "taylor";
    default:
      return "analytic";
  }
}

void bind_profiles(py::module_& m) {
  py::class_<Profile>(m, "Profile",
                      "A sampled profile: lateral -> vertical coordinate [m], in the project's "
                      "conventions (wheel: s from the taping line, positive toward the field "
                      "side, F toward larger radius; rail: y toward the field side, z up), with "
                      "its breaks [m] and the notes of the reader.")
      .def(py::init([](const DoubleArray& lateral, const DoubleArray& vertical,
                       const std::optional<DoubleArray>& breaks, const std::string& source,
                       const std::optional<std::string>& kind) {
             Profile p;
             p.points.lateral = values_of(lateral);
             p.points.vertical = values_of(vertical);
             if (p.points.lateral.size() != p.points.vertical.size())
               throw InputError(source, 0, "lateral and vertical must have the same length");
             if (breaks) p.points.breaks = values_of(*breaks);
             p.points.source = source;
             if (kind) p.kind = kind_name(*kind_of(kind));
             return p;
           }),
           py::arg("lateral"), py::arg("vertical"), py::arg("breaks") = py::none(),
           py::arg("source") = "", py::arg("kind") = py::none(),
           "A profile from arrays of points [m] (lateral strictly increasing).")
      .def_property_readonly(
          "lateral", [](const Profile& p) { return to_array(p.points.lateral); },
          "lateral coordinates [m]")
      .def_property_readonly(
          "vertical", [](const Profile& p) { return to_array(p.points.vertical); },
          "vertical coordinates [m]")
      .def_property_readonly(
          "breaks", [](const Profile& p) { return to_array(p.points.breaks); },
          "lateral positions [m] where the curve is only C1 (the spline is split there)")
      .def_property_readonly(
          "lines", [](const Profile& p) { return to_array(p.points.lines); },
          "source line of each point (empty if not from a file)")
      .def_property_readonly(
          "source", [](const Profile& p) { return p.points.source; }, "file name or description")
      .def_property_readonly(
          "kind",
          [](const Profile& p) -> py::object {
            return p.kind.empty() ? py::object(py::none()) : py::object(py::str(p.kind));
          },
          "\"wheel\", \"rail\" or None")
      .def_readonly("format", &Profile::format, "the file format (\"CSV\", \"SIMPACK\", ...)")
      .def_readonly("notes", &Profile::notes, "what the reader applied and dropped, in order")
      .def("__len__", [](const Profile& p) { return p.points.size(); })
      .def(
          "curve",
          [](const Profile& p, double smoothing) {
            return ProfileCurve::from_points(p.points, smoothing);
          },
          py::arg("smoothing") = 0.0,
          "The C4 quintic spline through the points, split at the breaks; smoothed when "
          "smoothing (a filter wavelength [m]) > 0.")
      .def("__repr__", [](const Profile& p) {
        return "<wheelset_kin.Profile " + p.points.source + ": " + std::to_string(p.points.size()) +
               " points>";
      });

  m.def(
      "read_profile",
      [](const std::string& path, const std::optional<std::string>& kind,
         const std::optional<std::string>& format) {
        const ProfileFormatOptions options = format_options(kind, format);
        py::gil_scoped_release release;
        return profile_of(read_profile_any(std::filesystem::path(path), options));
      },
      py::arg("path"), py::arg("kind") = py::none(), py::arg("format") = py::none(),
      "Reads a profile file in any supported format (CSV in mm, SIMPACK .prw/.prr, MiniProf "
      ".whl/.ban, GENSYS .wheel/.rail, Vampire .whe/.rai), detected from the extension and the "
      "content unless `format` is given; kind \"wheel\" or \"rail\" (default: from the file, a "
      "wheel for CSV) enables the orientation checks. Returns the points in metres. Raises "
      "InputError (file:line: problem) for a file that cannot be used.");
  m.def(
      "parse_profile",
      [](const std::string& text, const std::string& source, const std::optional<std::string>& kind,
         const std::optional<std::string>& format) {
        const ProfileFormatOptions options = format_options(kind, format);
        py::gil_scoped_release release;
        return profile_of(parse_profile_any(text, source, options));
      },
      py::arg("text"), py::arg("source") = "<text>", py::arg("kind") = py::none(),
      py::arg("format") = py::none(),
      "Parses the text of a profile file as read_profile() reads a file (`source` names it in "
      "messages and selects the format by its extension). Points in metres.");

  py::class_<standard::AnalyticProfile>(
      m, "StandardProfile",
      "A standard profile from its published analytic definition (sections of polynomials, "
      "lines and arcs). Lateral and vertical coordinates in metres.")
      .def_property_readonly("name", &standard::AnalyticProfile::name)
      .def_property_readonly("lower", &standard::AnalyticProfile::lower, "start of the domain [m]")
      .def_property_readonly("upper", &standard::AnalyticProfile::upper, "end of the domain [m]")
      .def_property_readonly(
          "junctions", [](const standard::AnalyticProfile& p) { return to_array(p.junctions()); },
          "interior section boundaries [m]")
      .def_property_readonly(
          "curvature_breaks",
          [](const standard::AnalyticProfile& p) { return to_array(p.curvature_breaks()); },
          "junctions [m] where the curve is C1 and its curvature jumps")
      .def(
          "height",
          [](const standard::AnalyticProfile& p, const DoubleArray& x) {
            return map(x, [&](double v) { return p.height(v); });
          },
          py::arg("lateral"), "Exact height [m] at lateral positions [m]; NaN outside.")
      .def(
          "slope",
          [](const standard::AnalyticProfile& p, const DoubleArray& x) {
            return map(x, [&](double v) { return p.slope(v); });
          },
          py::arg("lateral"), "Exact first derivative (dimensionless) at lateral positions [m].")
      .def(
          "second_derivative",
          [](const standard::AnalyticProfile& p, const DoubleArray& x) {
            return map(x, [&](double v) { return p.second_derivative(v); });
          },
          py::arg("lateral"), "Exact second derivative [1/m] at lateral positions [m].")
      .def(
          "sample",
          [](const standard::AnalyticProfile& p, double step, bool with_breaks) {
            Profile out;
            out.points = p.sample(step, with_breaks);
            return out;
          },
          py::arg("step") = 1e-4, py::arg("with_breaks") = false,
          "Points at most `step` [m] apart along the curve, every junction included; with_breaks: "
          "the curvature breaks become the points' breaks (the spline is split there).")
      .def(
          "exact_curve",
          [](const standard::AnalyticProfile& p, std::optional<double> lower,
             std::optional<double> upper) {
            return p.exact_curve(lower.value_or(p.lower()), upper.value_or(p.upper()));
          },
          py::arg("lower") = py::none(), py::arg("upper") = py::none(),
          "The profile as a Curve evaluated exactly from its sections (no sampling; derivatives "
          "to the 4th), on [lower, upper] [m] (default: the whole domain). A Track places such a "
          "rail exactly at its inclination.")
      .def("__repr__", [](const standard::AnalyticProfile& p) {
        return "<wheelset_kin.StandardProfile " + p.name() + ">";
      });
  m.def("standard_profile", &standard_profile, py::arg("name"),
        "A standard profile by name (standard_profile_names()): S1002 (EN 13715, value jumps "
        "blended; \"S1002-published\": the published sections), 60E1 = UIC60 (R300/R80 at "
        "10.5 mm; \"60E1-10.228\"), 54E1, 60E2 (EN 13674-1), the EN 15302 reference wheels "
        "A, B, H, I, C and rail A. Rails un-inclined. Coordinates in metres.");
  m.def(
      "standard_profile_names", [] { return kStandardNames; },
      "The names standard_profile() takes.");
  m.def(
      "s1002_family",
      [](double thickness, double height, bool published) -> standard::AnalyticProfile {
        return standard::S1002FamilyWheel(flange_of(thickness, height),
                                          published ? standard::S1002Wheel::Variant::kPublished
                                                    : standard::S1002Wheel::Variant::kBlended);
      },
      py::arg("thickness") = 0.0325, py::arg("height") = 0.028, py::arg("published") = false,
      "The EN 13715 S1002 wheel for flange thickness e (0.0285 ... 0.0325 m) and height h "
      "(0.028 ... 0.032 m), in metres.");
  m.def(
      "gv140",
      [](double thickness, double height) -> standard::AnalyticProfile {
        return standard::Gv140Wheel(flange_of(thickness, height));
      },
      py::arg("thickness") = 0.0325, py::arg("height") = 0.028,
      "The EN 13715 GV 1/40 wheel for flange thickness e and height h [m].");

  py::class_<ProfileCurve>(
      m, "Curve",
      "A profile curve z(x) with derivatives to the 4th: a C4 quintic spline, a line, a circular "
      "arc, a Taylor polynomial or a standard profile evaluated exactly "
      "(StandardProfile.exact_curve), "
      "defined on [lower, upper]. x and z in metres.")
      .def_static(
          "from_points",
          [](const Profile& p, double smoothing) {
            return ProfileCurve::from_points(p.points, smoothing);
          },
          py::arg("profile"), py::arg("smoothing") = 0.0,
          "The spline through a Profile's points, split at its breaks (smoothed when the filter "
          "wavelength `smoothing` [m] > 0).")
      .def_static("from_arrays", &curve_from_arrays, py::arg("lateral"), py::arg("vertical"),
                  py::arg("breaks") = py::none(), py::arg("name") = "points",
                  "The spline through points [m] (lateral strictly increasing), split at breaks.")
      .def_static(
          "line",
          [](double value_at_zero, double slope, double lower, double upper,
             const std::string& name) {
            return ProfileCurve(Line{value_at_zero, slope}, lower, upper, name);
          },
          py::arg("value_at_zero"), py::arg("slope"), py::arg("lower"), py::arg("upper"),
          py::arg("name") = "line",
          "z = value_at_zero + slope x [m] on [lower, upper] (a wheel F(s) = -h s is a cone).")
      .def_static(
          "arc",
          [](double centre_x, double centre_z, double radius, double lower, double upper,
             const std::string& name) {
            return ProfileCurve(CircularArc{centre_x, centre_z, radius}, lower, upper, name);
          },
          py::arg("centre_x"), py::arg("centre_z"), py::arg("radius"), py::arg("lower"),
          py::arg("upper"), py::arg("name") = "arc",
          "A circular arc of signed radius [m]: > 0 centre above (z'' > 0), < 0 a convex crown.")
      .def_static(
          "arc_through_origin",
          [](double slope, double radius, double lower, double upper, const std::string& name) {
            return ProfileCurve(CircularArc::through_origin(slope, radius), lower, upper, name);
          },
          py::arg("slope"), py::arg("radius"), py::arg("lower"), py::arg("upper"),
          py::arg("name") = "arc", "The arc of signed radius [m] through (0, 0) with this slope.")
      .def_static(
          "taylor",
          [](const std::vector<double>& c, double lower, double upper, const std::string& name) {
            if (c.size() > 5) throw InputError(name + ": at most 5 coefficients c0 ... c4");
            TaylorPolynomial t;
            std::copy(c.begin(), c.end(), t.c.begin());
            return ProfileCurve(t, lower, upper, name);
          },
          py::arg("c"), py::arg("lower"), py::arg("upper"), py::arg("name") = "taylor",
          "z = sum c_n x^n / n!, n = 0 ... 4 (c_n in m^(1-n)), on [lower, upper] [m].")
      .def(
          "__call__",
          [](const ProfileCurve& c, const DoubleArray& x, int derivative) {
            if (derivative < 0 || derivative > kMaxProfileDerivative)
              throw py::value_error("derivative must be 0 ... 4");
            return map(x, [&](double v) { return c.derivative(v, derivative); });
          },
          py::arg("x"), py::arg("derivative") = 0,
          "The value [m] (derivative = 0) or the derivative of that order [m^(1-n)] at x [m], "
          "elementwise.")
      .def(
          "derivatives",
          [](const ProfileCurve& c, const DoubleArray& x, int count) {
            if (count < 1 || count > kMaxProfileDerivative + 1)
              throw py::value_error("count must be 1 ... 5");
            std::vector<py::ssize_t> shape(x.shape(), x.shape() + x.ndim());
            shape.push_back(count);
            py::array_t<double> out(shape);
            double* o = out.mutable_data();
            const double* in = x.data();
            const auto n = static_cast<std::size_t>(x.size());
            py::gil_scoped_release release;
            for (std::size_t i = 0; i < n; ++i)
              c.derivatives(in[i], count, o + i * static_cast<std::size_t>(count));
            return out;
          },
          py::arg("x"), py::arg("count") = 5,
          "Value and derivatives 1 ... count-1 at x [m]: an array of shape x.shape + (count,).")
      .def("shifted", &ProfileCurve::shifted, py::arg("dx"), py::arg("dz"),
           "The same curve moved by (dx, dz) [m].")
      .def_property_readonly("lower", &ProfileCurve::lower, "start of the domain [m]")
      .def_property_readonly("upper", &ProfileCurve::upper, "end of the domain [m]")
      .def_property_readonly("name", &ProfileCurve::name)
      .def_property_readonly("shape", &shape_name,
                             "\"spline\", \"line\", \"arc\", \"taylor\" or \"analytic\"")
      .def("__repr__", [](const ProfileCurve& c) {
        return "<wheelset_kin.Curve " + std::string(shape_name(c)) + " " + c.name() + ">";
      });
}

void bind_track(py::module_& m) {
  py::class_<TrackSetup>(m, "TrackSetup",
                         "The track: gauge, rail inclination, flange-back spacing, nominal wheel "
                         "radius. Lengths in metres; rail_inclination is the tangent of the rail "
                         "cant (1/40 for 1:40, 0 for a rail profile already inclined).")
      .def(py::init([](double gauge, double rail_inclination, double flange_back,
                       double nominal_radius, double back_to_taping_line,
                       double gauge_measuring_depth, std::optional<double> rail_origin_lateral,
                       double max_rail_slope) {
             TrackSetup s;
             s.gauge = gauge;
             s.rail_inclination = rail_inclination;
             s.flange_back = flange_back;
             s.nominal_radius = nominal_radius;
             s.back_to_taping_line = back_to_taping_line;
             s.gauge_measuring_depth = gauge_measuring_depth;
             s.rail_origin_lateral = rail_origin_lateral;
             s.max_rail_slope = max_rail_slope;
             return s;
           }),
           py::kw_only(), py::arg("gauge") = 1.435, py::arg("rail_inclination") = 1.0 / 40.0,
           py::arg("flange_back") = 1.360, py::arg("nominal_radius") = 0.460,
           py::arg("back_to_taping_line") = 0.070, py::arg("gauge_measuring_depth") = 0.014,
           py::arg("rail_origin_lateral") = py::none(), py::arg("max_rail_slope") = 10.0)
      .def_readwrite("gauge", &TrackSetup::gauge, "[m] between the gauge faces")
      .def_readwrite("gauge_measuring_depth", &TrackSetup::gauge_measuring_depth,
                     "[m] below the top of rail")
      .def_readwrite("rail_inclination", &TrackSetup::rail_inclination,
                     "tan of the rail cant (1/40)")
      .def_readwrite("flange_back", &TrackSetup::flange_back, "[m]")
      .def_readwrite("back_to_taping_line", &TrackSetup::back_to_taping_line, "[m]")
      .def_readwrite("nominal_radius", &TrackSetup::nominal_radius,
                     "[m] rolling radius at the taping line")
      .def_readwrite("rail_origin_lateral", &TrackSetup::rail_origin_lateral,
                     "[m] place the rail origin here instead of by gauge (None: by gauge)")
      .def_readwrite("max_rail_slope", &TrackSetup::max_rail_slope)
      .def_property_readonly("taping_line", &TrackSetup::taping_line,
                             "[m] lateral position of the taping lines");

  py::class_<Track>(m, "Track",
                    "Wheel and rail profiles placed on the track (side frame: q outward from "
                    "the track centre line, Z up from the top of rail; metres).")
      .def(py::init<ProfileCurve, ProfileCurve, TrackSetup>(), py::arg("wheel"), py::arg("rail"),
           py::arg("setup") = TrackSetup{},
           "wheel: F(s) [m] from the taping line; rail: z(y) [m], un-inclined unless "
           "setup.rail_inclination is 0. Raises InputError for a set-up that cannot be placed.")
      .def(py::init([](const Profile& wheel, const Profile& rail, const TrackSetup& setup) {
             return Track(ProfileCurve::from_points(wheel.points),
                          ProfileCurve::from_points(rail.points), setup);
           }),
           py::arg("wheel"), py::arg("rail"), py::arg("setup") = TrackSetup{},
           "The same from profiles (interpolated by splines, split at their breaks).")
      .def_property_readonly("setup", &Track::setup, "the TrackSetup (metres)")
      .def_property_readonly("wheel_profile", &Track::wheel_profile,
                             "the wheel profile F(s) [m], s from the taping line")
      .def_property_readonly("rail", &Track::rail, "the placed rail head Z(q) [m]")
      .def_property_readonly("taping_line", &Track::taping_line, "[m]")
      .def_property_readonly("rail_cant", &Track::rail_cant, "[rad]")
      .def_property_readonly("gauge_point", &Track::gauge_point,
                             "[m] q of the gauge point (NaN if placed by rail_origin_lateral)")
      .def_property_readonly("overlap", &Track::overlap,
                             "(lower, upper) [m]: where wheel and placed rail both exist")
      .def(
          "wheel_radius",
          [](const Track& t, const DoubleArray& q, int order) {
            return map(q, [&](double v) { return t.wheel_radius(v, order); });
          },
          py::arg("q"), py::arg("order") = 0,
          "Rolling radius r0 + F(q - q_tape) [m] of the centred wheel at q [m] (or its "
          "derivative of that order).");

  py::class_<CentredContact>(m, "CentredContact",
                             "The contact of the centred wheelset (y = yaw = roll = 0): the "
                             "paper's r, d, h and the local profile functions. SI units.")
      .def_readonly("rolling_radius", &CentredContact::rolling_radius, "r [m]")
      .def_readonly("semi_gauge", &CentredContact::semi_gauge, "d [m]")
      .def_readonly("conicity", &CentredContact::conicity, "h (dimensionless)")
      .def_readonly("contact_angle", &CentredContact::contact_angle, "[rad]")
      .def_readonly("wheel_s", &CentredContact::wheel_s, "[m] on the wheel from the taping line")
      .def_readonly("rail_y", &CentredContact::rail_y, "[m] on the rail head, rail coordinates")
      .def_readonly("rail_z", &CentredContact::rail_z, "[m]")
      .def_readonly("axle_height", &CentredContact::axle_height, "[m] above the top of rail")
      .def_property_readonly(
          "wheel_c",
          [](const CentredContact& c) {
            return to_array(std::vector<double>(c.wheel_c.begin(), c.wheel_c.end()));
          },
          "c_w^(n)(0), n = 0 ... 4 [m^(1-n)]")
      .def_property_readonly(
          "rail_c",
          [](const CentredContact& c) {
            return to_array(std::vector<double>(c.rail_c.begin(), c.rail_c.end()));
          },
          "c_r^(n)(0), n = 0 ... 4 [m^(1-n)]")
      .def_readonly("slope_mismatch", &CentredContact::slope_mismatch)
      .def_readonly("global_search_disagreement", &CentredContact::global_search_disagreement,
                    "[m]")
      .def_property_readonly(
          "other_minima",
          [](const CentredContact& c) {
            py::list out;
            for (const auto& g : c.other_minima) out.append(py::make_tuple(g.lateral, g.gap));
            return out;
          },
          "competing contacts (q [m], gap [m]), nearest in gap first")
      .def_readonly("warnings", &CentredContact::warnings)
      .def("geometry", &symmetric_geometry,
           "The symmetric ContactGeometry (r, d, c_w, c_r on both sides) of this contact.");

  m.def(
      "centred_contact",
      [](const Track& track, double scan_step) {
        CentredContactOptions options;
        options.scan_step = scan_step;
        py::gil_scoped_release release;
        return find_centred_contact(track, options);
      },
      py::arg("track"), py::arg("scan_step") = 1e-5,
      "The centred contact by a global search of the wheel-rail gap (dense scan every "
      "scan_step [m], NLopt DIRECT-L, Newton polish). Raises InputError when wheel and rail "
      "leave no contact.");
}

void bind_contact(py::module_& m) {
  py::class_<ContactGeometry>(m, "ContactGeometry",
                              "The paper's local geometry (eq. 1): nominal r, d [m] and the "
                              "local profile functions c_w(chi), c_r(gamma) of each side.")
      .def_readonly("r", &ContactGeometry::r, "nominal rolling radius [m]")
      .def_readonly("d", &ContactGeometry::d, "nominal semi-gauge [m]")
      .def_static("local", &ContactGeometry::local, py::arg("r"), py::arg("d"), py::arg("wheel"),
                  py::arg("rail"),
                  "The paper's own setting: c_w, c_r given directly as curves with c(0) = 0, "
                  "c'(0) = h (chi, gamma outward; SI).")
      .def_static(
          "from_spec",
          [](const std::string& spec) {
            try {
              return cli::local_geometry(cli::parse_local_specification(spec));
            } catch (const std::invalid_argument& e) {
              throw InputError(e.what());
            }
          },
          py::arg("spec"),
          "The CLI's --local specification, e.g. \"r=0.46,d=0.75,h=0.05,rail=knife\" (SI: m, "
          "1/m, 1/m^2, 1/m^3; rw=R, rr=R arcs of signed radius R [m]). Raises InputError.")
      .def(
          "wheel_function",
          [](const ContactGeometry& g, const DoubleArray& chi, int derivative,
             const std::string& side) {
            const LocalProfile& p = g.wheel[index(side_of(side))];
            return map(chi, [&](double v) { return p.derivative(v, derivative); });
          },
          py::arg("chi"), py::arg("derivative") = 0, py::arg("side") = "left",
          "c_w(chi) [m] or its derivative, chi [m] outward from the centred contact.")
      .def(
          "rail_function",
          [](const ContactGeometry& g, const DoubleArray& gamma, int derivative,
             const std::string& side) {
            const LocalProfile& p = g.rail[index(side_of(side))];
            return map(gamma, [&](double v) { return p.derivative(v, derivative); });
          },
          py::arg("gamma"), py::arg("derivative") = 0, py::arg("side") = "left",
          "c_r(gamma) [m] or its derivative, gamma [m] outward from the centred contact.");

  py::class_<ContactSolver>(
      m, "ContactSolver",
      "Newton on the ten contact equations (eqs. 3-4) with the exact Jacobian. Poses in the "
      "paper's frame: lateral y toward +e2 (the LEFT rail), yaw psi about e3 up, roll theta "
      "about e1 (the left wheel rises). Radians and metres.")
      .def(py::init([](const ContactGeometry& g, double tolerance, int max_iterations) {
             return ContactSolver(g, ContactSolverOptions{tolerance, max_iterations});
           }),
           py::arg("geometry"), py::arg("tolerance") = 1e-12, py::arg("max_iterations") = 40)
      .def_property_readonly("geometry", &ContactSolver::geometry)
      .def(
          "solve",
          [](const ContactSolver& s, const DoubleArray& yaw, const DoubleArray& roll,
             bool continuation) {
            return solve_poses(yaw, roll, continuation,
                               [&](double a, double b, const ContactState& guess) {
                                 return s.solve(a, b, guess);
                               });
          },
          py::arg("yaw"), py::arg("roll"), py::arg("continuation") = true,
          "The pose problem: given yaw and roll [rad] (arrays, broadcast), the contact X. Each "
          "solve starts from the previous solution if `continuation` (else from X = 0). Returns "
          "a dict of arrays: yaw, roll, lateral, vertical [m], chi, delta, xi, gamma (n, 2: "
          "left, right) [m or rad], X (n, 10), ok, status, iterations, residual.")
      .def(
          "solve_at_lateral",
          [](const ContactSolver& s, const DoubleArray& lateral, const DoubleArray& yaw,
             bool continuation) {
            return solve_poses(lateral, yaw, continuation,
                               [&](double a, double b, const ContactState& guess) {
                                 return s.solve_at_lateral(a, b, guess);
                               });
          },
          py::arg("lateral"), py::arg("yaw"), py::arg("continuation") = true,
          "The contact-function problem: given lateral y [m] toward +e2 and yaw [rad] (arrays, "
          "broadcast), the roll, z and contact points; the same dict as solve(). A rigid "
          "wheelset: the contact is the one Newton reaches (no global check; "
          "ContactFunctions.at_poses continues from the centre and checks).");

  py::class_<ContactFunctions>(
      m, "ContactFunctions",
      "Contact functions of a rigid rolling wheelset over lateral displacement y (toward the "
      "RIGHT rail, EN 15302; Delta r = r_right - r_left): radii, contact angles, roll, contact "
      "positions, the lead under yaw, and every contact jump located. SI units.")
      .def(py::init([](const Track& track, const std::optional<CentredContact>& centred) {
             py::gil_scoped_release release;
             return ContactFunctions(track, centred ? *centred : find_centred_contact(track));
           }),
           py::arg("track"), py::arg("centred") = py::none(), py::keep_alive<1, 2>(),
           "Real profiles placed on a track (the centred contact is found if not given).")
      .def(py::init<const ContactGeometry&>(), py::arg("geometry"),
           "Local profiles alone: wheel_s is chi and rail_y is gamma.")
      .def_property_readonly("solver", &ContactFunctions::solver)
      .def(
          "table",
          [](const ContactFunctions& f, double y_max, double step, double yaw,
             double yaw_per_metre) {
            ContactFunctionTable t;
            {
              py::gil_scoped_release release;
              t = f.table(y_max, step, YawLaw{yaw, yaw_per_metre});
            }
            py::dict d = points_dict(t.points);
            d["jumps"] = jump_list(t.jumps);
            d["stopped"] = t.stopped;
            return d;
          },
          py::arg("y_max") = 0.010, py::arg("step") = 1e-5, py::arg("yaw") = 0.0,
          py::arg("yaw_per_metre") = 0.0,
          "The table over y in [-y_max, y_max] [m] in steps of `step` [m], at yaw(y) = yaw + "
          "yaw_per_metre * y [rad]. A dict of arrays (per-side ones (n, 2), left first): "
          "lateral, yaw, roll, vertical, rolling_radius, delta_r, contact_angle, wheel_s, "
          "rail_y, rail_z, track_x, track_y, track_z, lead, competing_gap, competing_s, flange, "
          "residual; jumps (list of dicts); stopped (why it ends early, or \"\").")
      .def(
          "at_poses",
          [](const ContactFunctions& f, const DoubleArray& lateral, const DoubleArray& yaw,
             double step) {
            const py::tuple pair =
                py::module_::import("numpy").attr("broadcast_arrays")(lateral, yaw);
            const std::vector<double> y = values_of(DoubleArray::ensure(pair[0]));
            const std::vector<double> psi = values_of(DoubleArray::ensure(pair[1]));
            std::vector<ContactFunctionPoint> points(y.size());
            std::vector<std::vector<ContactJump>> jumps(y.size());
            {
              py::gil_scoped_release release;
              for (std::size_t i = 0; i < y.size(); ++i)
                points[i] = f.at_pose(y[i], psi[i], step, &jumps[i]);
            }
            py::dict d = points_dict(points);
            py::list passed;
            for (const auto& j : jumps) passed.append(jump_list(j));
            d["jumps"] = passed;
            return d;
          },
          py::arg("lateral"), py::arg("yaw") = 0.0, py::arg("step") = 1e-4,
          "The contact at each pose (y [m] toward the right rail, yaw [rad]; arrays, broadcast), "
          "continued from the centred position at that yaw in steps of at most `step` [m], "
          "with the jumps on the way (a list per pose). The same keys as table(). Raises "
          "ComputationError if the contact cannot be continued.");
}

void bind_en15302(py::module_& m) {
  m.def(
      "delta_r",
      [](const Track& left, const Track* right, double y_max, double step, double scan_step) {
        DeltaROptions options;
        options.scan_step = scan_step;
        DeltaRTable t;
        {
          py::gil_scoped_release release;
          t = independent_wheels_delta_r(left, right ? *right : left, y_max, step, options);
        }
        return delta_r_dict(t);
      },
      py::arg("left"), py::arg("right") = nullptr, py::arg("y_max") = 0.010, py::arg("step") = 1e-4,
      py::arg("scan_step") = 2e-5,
      "The EN 15302 rolling-radius difference: each wheel displaced by y (toward the RIGHT "
      "rail, no roll, no yaw) and lowered onto its own rail; y = -y_max ... y_max [m] in steps "
      "of `step` [m]. `right`: a different right side (default: as the left). A dict of arrays: "
      "y, r_left, r_right, delta_r [m]; per side (n, 2), left first: wheel_s, rail_y, rail_z, "
      "track_lateral [m], contact_angle [rad], flange, competing_gap, competing_wheel_s [m]; "
      "jumps (list of dicts).");

  m.def(
      "equivalent_conicity",
      [](const DoubleArray& y, const DoubleArray& delta_r, const DoubleArray& amplitudes) {
        const DeltaRFunction dr(values_of(y), values_of(delta_r), "delta-r table");
        return conicity_dict(dr, values_of(amplitudes));
      },
      py::arg("y"), py::arg("delta_r"), py::arg("amplitudes"),
      "The equivalent conicity tan(gamma_e) of a Delta r table (y [m] increasing, toward the "
      "right rail; Delta r [m], linear between points) at lateral amplitudes [m] by each "
      "method: nonlinear (EN 15302 Annex B), regression, harmonic (linearisation). A dict of "
      "arrays: amplitude [m], nonlinear, regression, harmonic, y_minus, y_plus [m] (turning "
      "points), wavelength_factor (L / sqrt(e r0)), extrapolated. Raises InputError for a table "
      "without a restoring zero crossing.");
}

}  // namespace
}  // namespace wheelset::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace wheelset::python;
  m.doc() =
      "wheelset_kin._core: exact wheel/rail contact kinematics of a railway wheelset (the C++ "
      "library wheelset-kin). SI units in and out: metres and radians.";
  m.attr("__version__") = WHEELSET_VERSION;
  // Input errors are ValueErrors; failed computations RuntimeErrors; the messages are the
  // library's.
  py::register_exception<wheelset::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<wheelset::ComputationError>(m, "ComputationError", PyExc_RuntimeError);
  bind_profiles(m);
  bind_track(m);
  bind_contact(m);
  bind_en15302(m);
  bind_motion(m);
}
