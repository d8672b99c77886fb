// wheelset_kin._core, part 2: the linear kinematics (corrected eq. 8), the Taylor coefficients of
// eq. (6), the CVODE orbits and the backbone (motion/integrator.hpp), and analyse(), the CLI's
// whole computation (src/analysis.hpp) returned as its JSON document (src/report.hpp); the pairs
// of a batch manifest and one batch row (src/batch.hpp), for wheelset_kin.batch().
// SI units (metres, radians); rates per unit spin rate; time is the spin angle [rad].
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analysis.hpp"
#include "batch.hpp"
#include "bindings.hpp"
#include "local_profiles.hpp"
#include "report.hpp"
#include "wheelset/error.hpp"
#include "wheelset/motion/integrator.hpp"
#include "wheelset/motion/linear.hpp"
#include "wheelset/motion/taylor.hpp"

namespace wheelset::python {
namespace {

py::dict linear_dict(const LinearKinematics& k) {
  py::dict d;
  d["frequency_ratio"] = k.frequency_ratio;
  d["frequency_ratio_printed"] = k.frequency_ratio_printed;
  d["klingel_frequency_ratio"] = k.klingel_frequency_ratio;
  d["wavelength"] = k.wavelength;
  d["klingel_wavelength"] = k.klingel_wavelength;
  d["oscillatory"] = k.oscillatory;
  return d;
}

AmplitudeKind amplitude_kind(const std::string& kind) {
  if (kind == "lateral") return AmplitudeKind::kLateral;
  if (kind == "yaw") return AmplitudeKind::kYaw;
  throw py::value_error("kind must be \"lateral\" or \"yaw\", not \"" + kind + "\"");
}

OrbitCoordinate orbit_coordinate(const std::string& coordinate) {
  if (coordinate == "lateral") return OrbitCoordinate::kLateral;
  if (coordinate == "roll") return OrbitCoordinate::kRoll;
  throw py::value_error("coordinate must be \"lateral\" or \"roll\", not \"" + coordinate + "\"");
}

py::dict trajectory_dict(const std::vector<OrbitSample>& samples) {
  const std::size_t n = samples.size();
  std::vector<double> time(n), yaw(n), roll(n), x(n), y(n), z(n), yaw_rate(n), roll_rate(n),
      forward_rate(n);
  std::vector<std::array<double, 2>> chi(n), gamma(n);
  for (std::size_t i = 0; i < n; ++i) {
    const OrbitSample& s = samples[i];
    time[i] = s.time;
    yaw[i] = s.yaw;
    roll[i] = s.roll;
    x[i] = s.x;
    y[i] = s.y;
    z[i] = s.z;
    chi[i] = s.chi;
    gamma[i] = s.gamma;
    yaw_rate[i] = s.yaw_rate;
    roll_rate[i] = s.roll_rate;
    forward_rate[i] = s.forward_rate;
  }
  py::dict d;
  d["time"] = to_array(time);
  d["yaw"] = to_array(yaw);
  d["roll"] = to_array(roll);
  d["x"] = to_array(x);
  d["y"] = to_array(y);
  d["z"] = to_array(z);
  d["chi"] = to_array(chi);
  d["gamma"] = to_array(gamma);
  d["yaw_rate"] = to_array(yaw_rate);
  d["roll_rate"] = to_array(roll_rate);
  d["forward_rate"] = to_array(forward_rate);
  return d;
}

py::dict orbit_dict(const Orbit& o) {
  py::dict d;
  d["ok"] = o.ok;
  d["message"] = o.message;
  d["periods"] = o.periods;
  d["period"] = o.period;
  d["half_period"] = o.half_period;
  d["frequency_ratio"] = o.frequency_ratio;
  d["wavelength"] = o.wavelength;
  d["equivalent_conicity"] = o.equivalent_conicity;
  d["yaw_amplitude"] = o.yaw_amplitude;
  d["roll_amplitude"] = o.roll_amplitude;
  d["lateral_amplitude"] = o.lateral_amplitude;
  d["closure_error"] = o.closure_error;
  d["closure_lateral"] = o.closure_lateral;
  d["steps"] = o.steps;
  d["rhs_evaluations"] = o.rhs_evaluations;
  d["located_jumps"] = o.located_jumps;
  d["missed_jumps"] = o.missed_jumps;
  d["by_reversibility"] = o.by_reversibility;
  py::list jumps;
  for (const OrbitJump& j : o.jumps) {
    py::dict jd;
    jd["time"] = j.time;
    jd["side"] = to_string(j.side);
    jd["fold"] = j.fold;
    jd["yaw"] = j.yaw;
    jd["roll"] = j.roll;
    jd["lateral"] = j.lateral;
    jd["from_chi"] = j.from_chi;
    jd["to_chi"] = j.to_chi;
    jd["from_gamma"] = j.from_gamma;
    jd["to_gamma"] = j.to_gamma;
    jumps.append(jd);
  }
  d["jumps"] = jumps;
  d["trajectory"] = trajectory_dict(o.trajectory);
  return d;
}

IntegratorOptions integrator_options(double rtol, const std::string& coordinate, bool trajectory,
                                     double max_time) {
  IntegratorOptions options;
  options.relative_tolerance = rtol;
  options.coordinate = orbit_coordinate(coordinate);
  options.record_trajectory = trajectory;
  options.max_time = max_time;
  return options;
}

py::dict backbone_dict(const std::vector<BackbonePoint>& points) {
  const std::size_t n = points.size();
  std::vector<double> amplitude(n), frequency(n), period(n), wavelength(n), conicity(n), yaw(n),
      roll(n), lateral(n), closure(n);
  std::vector<int> jumps(n), missed(n);
  std::vector<bool> ok(n);
  py::list messages;
  for (std::size_t i = 0; i < n; ++i) {
    const Orbit& o = points[i].orbit;
    amplitude[i] = points[i].amplitude;
    ok[i] = o.ok;
    frequency[i] = o.frequency_ratio;
    period[i] = o.period;
    wavelength[i] = o.wavelength;
    conicity[i] = o.equivalent_conicity;
    yaw[i] = o.yaw_amplitude;
    roll[i] = o.roll_amplitude;
    lateral[i] = o.lateral_amplitude;
    closure[i] = o.closure_error;
    jumps[i] = static_cast<int>(o.jumps.size());
    missed[i] = o.missed_jumps;
    messages.append(o.message);
  }
  py::dict d;
  d["amplitude"] = to_array(amplitude);
  d["ok"] = to_array(ok);
  d["frequency_ratio"] = to_array(frequency);
  d["period"] = to_array(period);
  d["wavelength"] = to_array(wavelength);
  d["equivalent_conicity"] = to_array(conicity);
  d["yaw_amplitude"] = to_array(yaw);
  d["roll_amplitude"] = to_array(roll);
  d["lateral_amplitude"] = to_array(lateral);
  d["closure_error"] = to_array(closure);
  d["jumps"] = to_array(jumps);
  d["missed_jumps"] = to_array(missed);
  d["message"] = messages;
  return d;
}

py::array_t<double> table_array(const TaylorCoefficients::Table& t) {
  const auto n = static_cast<py::ssize_t>(t.size());
  py::array_t<double> out({n, n});
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = 0; j < t.size(); ++j) out.mutable_at(i, j) = t[i][j];
  return out;
}

// A value of analyse() in SI units checked against the CLI's range for it (in its units).
void check_range(const char* name, double value, double lo, double hi, const char* unit,
                 const char* caller = "analyse") {
  if (!(value >= lo && value <= hi))
    throw InputError(std::string(caller) + ": " + std::string(name) + " = " +
                     std::to_string(value) + " " + unit + " is outside " + std::to_string(lo) +
                     " ... " + std::to_string(hi) + " " + unit + " (SI units: metres, radians)");
}

struct AnalyseArguments {
  std::optional<std::string> wheel, rail, local, wheel_right, rail_right, poses;
  double gauge = 1.435, inclination = 40.0, flange_back = 1.360, radius = 0.460;
  std::optional<double> radius_right, smoothing, smoothing_check;
  std::optional<int> uncertainty;
  std::optional<std::vector<double>> amplitudes;
  std::vector<double> yaw_amplitudes;
  double yaw = 0.0, yaw_per_metre = 0.0, pose_gap = 5e-4, rtol = 1e-10;
};

// The CLI's Options of analyse()'s arguments (SI to the CLI's millimetres), with the CLI's
// checks.
cli::Options options_of(const AnalyseArguments& a) {
  cli::Options o;
  if (a.local) {
    if (a.wheel || a.rail || a.wheel_right || a.rail_right || a.radius_right)
      throw InputError("analyse: local= excludes the wheel, rail and right-side profiles");
    o.local = *a.local;
    try {
      (void)cli::parse_local_specification(o.local);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  } else if (!a.wheel || !a.rail) {
    throw InputError("analyse: give wheel= and rail= (profile files), or local=");
  }
  o.wheel_file = a.wheel.value_or("");
  o.rail_file = a.rail.value_or("");
  o.wheel_right_file = a.wheel_right.value_or("");
  o.rail_right_file = a.rail_right.value_or("");
  check_range("gauge", a.gauge, 1.0, 1.7, "m");
  check_range("inclination", a.inclination, 0.0, 1000.0, "(1:N)");
  check_range("flange_back", a.flange_back, 0.9, 1.7, "m");
  check_range("radius", a.radius, 0.1, 1.5, "m");
  o.gauge_mm = a.gauge * 1e3;
  o.inclination = a.inclination;
  o.flange_back_mm = a.flange_back * 1e3;
  o.radius_mm = a.radius * 1e3;
  if (a.radius_right) {
    check_range("radius_right", *a.radius_right, 0.1, 1.5, "m");
    o.radius_right_mm = *a.radius_right * 1e3;
  }
  if (a.smoothing) {
    check_range("smoothing", *a.smoothing, 0.0, 0.05, "m");
    o.smoothing_mm = *a.smoothing * 1e3;
  }
  if (a.smoothing_check) {
    check_range("smoothing_check", *a.smoothing_check, 0.0, 0.05, "m");
    o.smoothing_check_mm = *a.smoothing_check * 1e3;
  }
  if (a.uncertainty) {
    check_range("uncertainty", *a.uncertainty, 0, 1000, "replicas");
    o.uncertainty = *a.uncertainty;
  }
  if (a.amplitudes) {
    o.amplitudes_mm.clear();
    for (const double v : *a.amplitudes) {
      check_range("amplitude", v, 1e-6, 0.03, "m");
      o.amplitudes_mm.push_back(v * 1e3);
    }
  } else if (!a.yaw_amplitudes.empty()) {
    o.amplitudes_mm.clear();  // as the CLI: yaw amplitudes alone unless amplitudes are given
  }
  for (const double v : a.yaw_amplitudes) check_range("yaw amplitude", v, 1e-6, 0.2, "rad");
  o.yaw_amplitudes_rad = a.yaw_amplitudes;
  check_range("yaw", a.yaw, -0.1, 0.1, "rad");
  check_range("yaw_per_metre", a.yaw_per_metre, -20.0, 20.0, "rad/m");
  o.yaw_mrad = a.yaw * 1e3;
  o.yaw_per_mm_mrad = a.yaw_per_metre;  // rad/m = mrad/mm
  if (o.is_asymmetric() && (a.yaw != 0.0 || a.yaw_per_metre != 0.0 || a.poses))
    throw InputError(
        "analyse: yaw, yaw_per_metre and poses are of the symmetric pair: they exclude the "
        "right-side profiles");
  o.poses_file = a.poses.value_or("");
  check_range("pose_gap", a.pose_gap, 0.0, 0.01, "m");
  o.pose_gap_mm = a.pose_gap * 1e3;
  check_range("rtol", a.rtol, 1e-13, 1e-3, "");
  o.rtol = a.rtol;
  o.format = "json";
  o.quiet = true;
  return o;
}

py::object analyse(const AnalyseArguments& a) {
  const cli::Options o = options_of(a);
  std::string text;
  {
    py::gil_scoped_release release;
    const cli::Result result = cli::compute(o);
    text = cli::to_json(o, result).dump();
  }
  return py::module_::import("json").attr("loads")(text);
}

// A nlohmann document as Python objects (through the json module: the same numbers).
py::object python_of(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}
nlohmann::json json_of(const py::object& o) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(o).cast<std::string>());
}

// A batch pair as a dict (the manifest's columns in its units, mm and 1:N) and back.
nlohmann::json pair_json(const cli::BatchPair& p) {
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  return {{"index", p.index},
          {"id", p.id},
          {"wheel", p.wheel},
          {"rail", p.rail},
          {"wheel_right", p.wheel_right},
          {"rail_right", p.rail_right},
          {"gauge_mm", p.gauge_mm},
          {"inclination", p.inclination},
          {"flange_back_mm", p.flange_back_mm},
          {"radius_mm", p.radius_mm},
          {"chainage_m", optional(p.chainage_m)},
          {"mileage_km", optional(p.mileage_km)},
          {"line", p.line}};
}
cli::BatchPair pair_of(const nlohmann::json& j) {
  cli::BatchPair p;
  try {
    p.index = j.at("index").get<std::size_t>();
    p.id = j.at("id").get<std::string>();
    p.wheel = j.at("wheel").get<std::string>();
    p.rail = j.at("rail").get<std::string>();
    p.wheel_right = j.value("wheel_right", "");
    p.rail_right = j.value("rail_right", "");
    p.gauge_mm = j.at("gauge_mm").get<double>();
    p.inclination = j.at("inclination").get<double>();
    p.flange_back_mm = j.at("flange_back_mm").get<double>();
    p.radius_mm = j.at("radius_mm").get<double>();
    if (j.contains("chainage_m") && j["chainage_m"].is_number()) p.chainage_m = j["chainage_m"];
    if (j.contains("mileage_km") && j["mileage_km"].is_number()) p.mileage_km = j["mileage_km"];
    p.line = j.value("line", 0);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("batch pair: ") + e.what() +
                     " (a pair as batch_pairs() gives it: index, id, wheel, rail, gauge_mm, "
                     "inclination, flange_back_mm, radius_mm)");
  }
  return p;
}

// The settings of a batch in the CLI's units, from SI arguments.
cli::BatchOptions batch_options(const std::string& analyses, std::optional<double> smoothing,
                                double rtol) {
  cli::BatchOptions b;
  if (analyses != "all" && analyses != "en15302" && analyses != "exact3d")
    throw InputError("batch: analyses must be \"all\", \"en15302\" or \"exact3d\", not \"" +
                     analyses + "\"");
  b.exact_3d = analyses != "en15302";
  b.en15302 = analyses != "exact3d";
  if (smoothing) {
    check_range("smoothing", *smoothing, 0.0, 0.05, "m", "batch");
    b.defaults.smoothing_mm = *smoothing * 1e3;
  }
  check_range("rtol", rtol, 1e-13, 1e-3, "", "batch");
  b.defaults.rtol = rtol;
  return b;
}

}  // namespace

void bind_motion(py::module_& m) {
  m.def(
      "batch_pairs",
      [](std::optional<std::string> manifest, std::optional<std::string> wheels,
         std::optional<std::string> rails, const std::string& pairing, double gauge,
         double inclination, double flange_back, double radius) {
        cli::PairDefaults d;
        check_range("gauge", gauge, 1.0, 1.7, "m", "batch");
        check_range("inclination", inclination, 0.0, 1000.0, "(1:N)", "batch");
        check_range("flange_back", flange_back, 0.9, 1.7, "m", "batch");
        check_range("radius", radius, 0.1, 1.5, "m", "batch");
        d.gauge_mm = gauge * 1e3;
        d.inclination = inclination;
        d.flange_back_mm = flange_back * 1e3;
        d.radius_mm = radius * 1e3;
        if (pairing != "cross" && pairing != "zip")
          throw InputError("batch: pairing must be \"cross\" or \"zip\", not \"" + pairing + "\"");
        std::vector<cli::BatchPair> pairs;
        if (manifest) {
          if (wheels || rails) throw InputError("batch: give a manifest, or wheels and rails");
          pairs = cli::read_batch_manifest(*manifest, d);
        } else if (wheels && rails) {
          pairs = cli::pair_files(*wheels, *rails,
                                  pairing == "zip" ? cli::Pairing::kZip : cli::Pairing::kCross, d);
        } else {
          throw InputError("batch: give a manifest (CSV), or wheels and rails (file patterns)");
        }
        nlohmann::json out = nlohmann::json::array();
        for (const auto& p : pairs) out.push_back(pair_json(p));
        return python_of(out);
      },
      py::arg("manifest") = py::none(), py::kw_only(), py::arg("wheels") = py::none(),
      py::arg("rails") = py::none(), py::arg("pairing") = "cross", py::arg("gauge") = 1.435,
      py::arg("inclination") = 40.0, py::arg("flange_back") = 1.360, py::arg("radius") = 0.460,
      "The pairs of a batch (wheelset-kin batch --manifest, or --wheels/--rails with pairing "
      "\"cross\" or \"zip\"): a list of dicts (index, id, wheel, rail, wheel_right, "
      "rail_right, gauge_mm, inclination (1:N), flange_back_mm, radius_mm, chainage_m, "
      "mileage_km, line), the manifest's columns in its units. gauge, flange_back, radius [m] "
      "and inclination (1:N) are the defaults of the columns left out. Raises InputError naming "
      "the manifest's line.");
  m.def(
      "batch_settings",
      [](const std::string& analyses, std::optional<double> smoothing, double rtol) {
        return cli::batch_settings_text(batch_options(analyses, smoothing, rtol));
      },
      py::kw_only(), py::arg("analyses") = "all", py::arg("smoothing") = py::none(),
      py::arg("rtol") = 1e-10,
      "The settings of batch_row() checked (InputError otherwise) and described as the CLI's "
      "batch records them (batch.json's settings).");
  m.def(
      "batch_row",
      [](const py::object& pair, const std::string& analyses, std::optional<double> smoothing,
         double rtol) {
        const cli::BatchPair p = pair_of(json_of(pair));
        const cli::BatchOptions b = batch_options(analyses, smoothing, rtol);
        nlohmann::json row;
        {
          py::gil_scoped_release release;
          row = cli::batch_row(p, b);
        }
        return python_of(row);
      },
      py::arg("pair"), py::kw_only(), py::arg("analyses") = "all",
      py::arg("smoothing") = py::none(), py::arg("rtol") = 1e-10,
      "One pair's row of the batch, as a line of the CLI's summary.jsonl (schema "
      "wheelset-kin-batch-row/1; its keys name their units): status \"ok\" or \"error\" with "
      "the message (a bad file is a row, not an exception), nominal, conicity at 1 ... 6 mm, "
      "jumps within 6 mm, flange_contact_from_mm, warnings. analyses: \"all\", \"en15302\" or "
      "\"exact3d\"; smoothing [m] (default: the single run's rule); rtol (CVODE). Releases "
      "the GIL.");

  m.def(
      "linear_kinematics",
      [](double r, double d, double h, double c2w, double c2r) {
        return linear_dict(linear_kinematics(r, d, h, c2w, c2r));
      },
      py::arg("r"), py::arg("d"), py::arg("h"), py::arg("c2w"), py::arg("c2r"),
      "alpha/omega of the corrected eq. (8) from r, d [m], h and c2w, c2r [1/m]; Klingel's "
      "sqrt(h r / d); the wavelengths [m]. A dict: frequency_ratio, frequency_ratio_printed "
      "(eq. 8 as printed), klingel_frequency_ratio, wavelength, klingel_wavelength, "
      "oscillatory.");
  m.def(
      "linear_kinematics",
      [](const ContactGeometry& g) { return linear_dict(closed_form_linear_kinematics(g)); },
      py::arg("geometry"), "The same from a ContactGeometry's r, d, h, c2w, c2r.");

  py::class_<TaylorCoefficients>(
      m, "TaylorCoefficients",
      "The coefficients of eq. (6) per unit spin rate: yaw_rate = sum a_ij psi^i theta^j, "
      "roll_rate = sum b_ij ..., forward_rate = sum c_ij ... [m], lateral y = sum y_ij ... [m] "
      "(psi, theta in rad; tables indexed [i, j]).")
      .def_readonly("order", &TaylorCoefficients::order)
      .def_property_readonly(
          "yaw", [](const TaylorCoefficients& t) { return table_array(t.yaw); }, "a_ij")
      .def_property_readonly(
          "roll", [](const TaylorCoefficients& t) { return table_array(t.roll); }, "b_ij")
      .def_property_readonly(
          "forward", [](const TaylorCoefficients& t) { return table_array(t.forward); }, "c_ij [m]")
      .def_property_readonly(
          "lateral", [](const TaylorCoefficients& t) { return table_array(t.lateral); },
          "y_ij [m] (y toward +e2)")
      .def("a", &TaylorCoefficients::a, py::arg("i"), py::arg("j"),
           "a_ij of the yaw rate [1/rad^(i+j-1)]")
      .def("b", &TaylorCoefficients::b, py::arg("i"), py::arg("j"), "b_ij of the roll rate")
      .def("c", &TaylorCoefficients::c, py::arg("i"), py::arg("j"),
           "c_ij of the forward rate [m/rad^(i+j)]")
      .def("y", &TaylorCoefficients::y, py::arg("i"), py::arg("j"),
           "y_ij of the lateral displacement [m/rad^(i+j)]")
      .def_property_readonly("a01", &TaylorCoefficients::a01)
      .def_property_readonly("a03", &TaylorCoefficients::a03)
      .def_property_readonly("a21", &TaylorCoefficients::a21)
      .def_property_readonly("b10", &TaylorCoefficients::b10)
      .def_property_readonly("b30", &TaylorCoefficients::b30)
      .def_property_readonly("b12", &TaylorCoefficients::b12)
      .def_property_readonly("c00", &TaylorCoefficients::c00)
      .def_property_readonly("c20", &TaylorCoefficients::c20)
      .def_property_readonly("c02", &TaylorCoefficients::c02)
      .def_property_readonly("frequency_ratio", &TaylorCoefficients::frequency_ratio,
                             "alpha/omega = sqrt(-a01 b10)")
      .def_property_readonly("kappa", &TaylorCoefficients::kappa,
                             "kappa of Omega(A) = alpha (1 + kappa A^2), A = max|psi| [1/rad^2]")
      .def_property_readonly("beta_roll", &TaylorCoefficients::beta_roll,
                             "beta of eq. (7) in the roll normalisation [1/rad^2]")
      .def("frequency_ratio_at", &TaylorCoefficients::frequency_ratio_at, py::arg("yaw_amplitude"),
           "Omega/omega to second order in the yaw amplitude [rad]")
      .def("symmetry_zero_size", &TaylorCoefficients::symmetry_zero_size, py::arg("up_to") = 3,
           "largest |coefficient| among those the symmetries make zero");

  m.def(
      "taylor_coefficients",
      [](const ContactGeometry& g, int order) {
        py::gil_scoped_release release;
        return taylor_coefficients(g, order);
      },
      py::arg("geometry"), py::arg("order") = 3,
      "The coefficients of eq. (6) to total degree 3 or 5 about the centred contact, by "
      "automatic differentiation through the contact constraints. Raises InputError if the "
      "centred contact X = 0 does not solve the contact equations.");
  m.def(
      "validity_radius",
      [](const ContactGeometry& g, const TaylorCoefficients& t) {
        ValidityRadius v;
        {
          py::gil_scoped_release release;
          v = validity_radius(g, t);
        }
        py::dict d;
        d["lateral"] = v.lateral;
        d["yaw_amplitude"] = v.yaw_amplitude;
        d["roll_amplitude"] = v.roll_amplitude;
        d["departure"] = v.departure;
        d["limit"] = v.limit == ValidityLimit::kAccuracy      ? "accuracy"
                     : v.limit == ValidityLimit::kContactJump ? "contact jump"
                     : v.limit == ValidityLimit::kProfileEnd  ? "profile end"
                                                              : "solver failed";
        d["warning"] = v.warning;
        d["message"] = v.message;
        return d;
      },
      py::arg("geometry"), py::arg("taylor"),
      "Where the cubic model holds: the orbit whose cubic rates depart by 1 % from the exact "
      "ones. A dict: lateral [m], yaw_amplitude, roll_amplitude [rad], departure, limit "
      "(\"accuracy\", \"contact jump\", \"profile end\" or \"solver failed\"), warning, "
      "message.");

  m.def(
      "orbit",
      [](const ContactGeometry& g, double amplitude, const std::string& kind, int periods,
         double rtol, bool trajectory, const std::string& coordinate, double max_time,
         bool half_period) {
        const AmplitudeKind k = amplitude_kind(kind);
        IntegratorOptions options = integrator_options(rtol, coordinate, trajectory, max_time);
        options.half_period = half_period;
        Orbit o;
        {
          py::gil_scoped_release release;
          KinematicIntegrator integrator(g, options);
          o = integrator.orbit(amplitude, k, periods);
        }
        return orbit_dict(o);
      },
      py::arg("geometry"), py::arg("amplitude"), py::arg("kind") = "lateral",
      py::arg("periods") = 1, py::arg("rtol") = 1e-10, py::arg("trajectory") = true,
      py::arg("coordinate") = "lateral", py::arg("max_time") = 1e5, py::arg("half_period") = false,
      "One orbit of the full nonlinear kinematic oscillation (eq. 5, CVODE), through the "
      "contact jumps, from a turning point: kind \"lateral\" (amplitude of y [m], start at "
      "psi = 0, y = A toward +e2) or \"yaw\" (amplitude of psi [rad]). Time is the spin angle "
      "[rad]. A dict: ok, message, period [rad], frequency_ratio (Omega/omega), wavelength [m], "
      "equivalent_conicity (4 pi^2 r d / L^2), yaw/roll_amplitude [rad], lateral_amplitude "
      "[m], closure_error, jumps (list of dicts), steps, ..., trajectory (a dict of arrays, "
      "one sample per CVODE step: time, yaw, roll [rad], x, y, z [m], chi, gamma (n, 2) [m], "
      "yaw_rate, roll_rate, forward_rate per unit spin rate). A failed orbit has ok False and "
      "its message. half_period: end a one-period orbit at its first half period by "
      "reversibility where that holds (by_reversibility True; closure_error and "
      "closure_lateral are then the mirror check of a symmetric pair, NaN otherwise).");
  m.def(
      "backbone",
      [](const ContactGeometry& g, const std::vector<double>& amplitudes, const std::string& kind,
         double rtol, const std::string& coordinate) {
        const AmplitudeKind k = amplitude_kind(kind);
        const IntegratorOptions options = integrator_options(rtol, coordinate, false, 1e5);
        std::vector<BackbonePoint> points;
        {
          py::gil_scoped_release release;
          KinematicIntegrator integrator(g, options);
          points = integrator.backbone(amplitudes, k);
        }
        return backbone_dict(points);
      },
      py::arg("geometry"), py::arg("amplitudes"), py::arg("kind") = "lateral",
      py::arg("rtol") = 1e-10, py::arg("coordinate") = "lateral",
      "The backbone: one orbit per amplitude ([m] for kind \"lateral\", [rad] for \"yaw\"). A "
      "dict of arrays: amplitude, ok, frequency_ratio, period [rad], wavelength [m], "
      "equivalent_conicity, yaw_amplitude, roll_amplitude [rad], lateral_amplitude [m], "
      "closure_error, jumps, missed_jumps (counts), message.");

  m.def(
      "analyse",
      [](std::optional<std::string> wheel, std::optional<std::string> rail,
         std::optional<std::string> local, double gauge, double inclination, double flange_back,
         double radius, std::optional<std::string> wheel_right,
         std::optional<std::string> rail_right, std::optional<double> radius_right,
         std::optional<double> smoothing, std::optional<double> smoothing_check,
         std::optional<int> uncertainty, std::optional<std::vector<double>> amplitudes,
         std::vector<double> yaw_amplitudes, double yaw, double yaw_per_metre,
         std::optional<std::string> poses, double pose_gap, double rtol) {
        AnalyseArguments a;
        a.wheel = std::move(wheel);
        a.rail = std::move(rail);
        a.local = std::move(local);
        a.gauge = gauge;
        a.inclination = inclination;
        a.flange_back = flange_back;
        a.radius = radius;
        a.wheel_right = std::move(wheel_right);
        a.rail_right = std::move(rail_right);
        a.radius_right = radius_right;
        a.smoothing = smoothing;
        a.smoothing_check = smoothing_check;
        a.uncertainty = uncertainty;
        a.amplitudes = std::move(amplitudes);
        a.yaw_amplitudes = std::move(yaw_amplitudes);
        a.yaw = yaw;
        a.yaw_per_metre = yaw_per_metre;
        a.poses = std::move(poses);
        a.pose_gap = pose_gap;
        a.rtol = rtol;
        return analyse(a);
      },
      py::arg("wheel") = py::none(), py::arg("rail") = py::none(), py::kw_only(),
      py::arg("local") = py::none(), py::arg("gauge") = 1.435, py::arg("inclination") = 40.0,
      py::arg("flange_back") = 1.360, py::arg("radius") = 0.460,
      py::arg("wheel_right") = py::none(), py::arg("rail_right") = py::none(),
      py::arg("radius_right") = py::none(), py::arg("smoothing") = py::none(),
      py::arg("smoothing_check") = py::none(), py::arg("uncertainty") = py::none(),
      py::arg("amplitudes") = py::none(), py::arg("yaw_amplitudes") = std::vector<double>{},
      py::arg("yaw") = 0.0, py::arg("yaw_per_metre") = 0.0, py::arg("poses") = py::none(),
      py::arg("pose_gap") = 5e-4, py::arg("rtol") = 1e-10,
      "The CLI's whole computation (wheelset-kin --profile WHEEL --rail RAIL ...) returned as "
      "its JSON document (--format json, schema wheelset-kin/1) as a dict. Arguments in SI "
      "units: wheel, rail (profile files, any supported format) or local (the --local "
      "specification); gauge, flange_back, radius [m]; inclination N of the rail inclination "
      "1:N (40; 0: the rail file is already inclined); wheel_right, rail_right, radius_right "
      "[m]: a different right side (EN 15302 only); smoothing, smoothing_check [m] (filter "
      "wavelengths); uncertainty (replicas); amplitudes [m] (default 0.5, 1, 2, 3, 4, 5, 6 mm) "
      "and yaw_amplitudes [rad] of the orbits; yaw [rad] and yaw_per_metre [rad/m] of the "
      "contact-function table; poses (a file of \"y_mm, yaw_mrad\" lines), pose_gap [m]; rtol "
      "(CVODE). The dict's keys are the CLI's, which name their units (_mm, _m, _rad). Raises "
      "InputError or ComputationError with the CLI's messages.");
}

}  // namespace wheelset::python
