#include "batch_summary.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>

#include "csv_field.hpp"
#include "output_folder.hpp"
#include "plots.hpp"
#include "wheelset/error.hpp"

namespace wheelset::cli {
namespace {

namespace fs = std::filesystem;

std::string csv_number(const nlohmann::json& v, double scale = 1.0) {
  if (!v.is_number()) return "";
  return fmt::format("{:.12g}", v.get<double>() * scale);
}

std::string csv_text(const nlohmann::json& v) {
  return v.is_string() ? csv_field(v.get<std::string>()) : "";
}

// The conicity entry of a row at an amplitude [mm] (null when absent).
nlohmann::json conicity_value(const nlohmann::json& row, double amplitude_mm, const char* key) {
  if (!row.contains("conicity") || !row["conicity"].is_array()) return nullptr;
  for (const auto& c : row["conicity"])
    if (std::abs(c.value("amplitude_mm", 0.0) - amplitude_mm) < 1e-9 && c.contains(key))
      return c[key];
  return nullptr;
}

// The band's lower speed: the previous row's upper one.
std::string band_label(const ConicityLimits& limits, std::size_t k) {
  const double from = k == 0 ? 0.0 : limits.rows[k - 1].up_to_kmh;
  const double to = limits.rows[k].up_to_kmh;
  return std::isinf(to) ? fmt::format("above {:g} km/h", from)
                        : fmt::format("{:g}-{:g} km/h", from, to);
}

void figure_distribution(const fs::path& dir, const std::vector<nlohmann::json>& rows) {
  std::vector<double> en, exact;
  for (const auto& r : rows) {
    if (const auto v = conicity_value(r, 3, "en15302_nonlinear"); v.is_number())
      en.push_back(v.get<double>());
    if (const auto v = conicity_value(r, 3, "exact_3d"); v.is_number())
      exact.push_back(v.get<double>());
  }
  if (en.empty() && exact.empty()) return;
  double top = 0.0;
  for (const double v : en) top = std::max(top, v);
  for (const double v : exact) top = std::max(top, v);
  const double width = top > 0.5 ? 0.05 : 0.02;
  const int bins = std::max(1, static_cast<int>(std::ceil((top + 1e-12) / width)));
  // A histogram as a staircase line: counts per bin of `width` from 0.
  const auto stairs = [&](const std::vector<double>& values, const std::string& label,
                          plots::Series::Style style) {
    std::vector<int> counts(static_cast<std::size_t>(bins), 0);
    for (const double v : values)
      ++counts[static_cast<std::size_t>(std::clamp(static_cast<int>(v / width), 0, bins - 1))];
    plots::Series s;
    s.label = label;
    s.style = style;
    s.x.push_back(0.0);
    s.y.push_back(0.0);
    for (int b = 0; b < bins; ++b) {
      s.x.insert(s.x.end(), {b * width, (b + 1) * width});
      s.y.insert(s.y.end(), 2, counts[static_cast<std::size_t>(b)]);
    }
    s.x.push_back(bins * width);
    s.y.push_back(0.0);
    return s;
  };
  plots::Panel p;
  p.title = fmt::format("tan γe at 3 mm, {} pairs (bins of {:g})",
                        std::max(en.size(), exact.size()), width);
  p.x_label = "tan γe at 3 mm";
  p.y_label = "pairs";
  if (!en.empty())
    p.series.push_back(stairs(en, "EN 15302 (nonlinear)", plots::Series::Style::kLine));
  if (!exact.empty())
    p.series.push_back(stairs(exact, "exact 3D (orbit)", plots::Series::Style::kDashed));
  plots::Figure f;
  f.title = "Distribution of the equivalent conicity";
  f.panels.push_back(std::move(p));
  f.width_px = 900;
  f.height_px = 600;
  plots::write_figure(f, (dir / "conicity_distribution").string());
}

void figure_mileage(const fs::path& dir, const std::vector<nlohmann::json>& rows) {
  plots::Series s;
  s.label = "EN 15302 at 3 mm";
  s.style = plots::Series::Style::kPoints;
  for (const auto& r : rows)
    if (const auto c = row_conicity_3mm(r);
        c && r.contains("mileage_km") && r["mileage_km"].is_number()) {
      s.x.push_back(r["mileage_km"].get<double>());
      s.y.push_back(*c);
    }
  if (s.x.empty()) return;
  plots::Panel p;
  p.title = "tan γe at 3 mm against the wheels' mileage";
  p.x_label = "mileage [km]";
  p.y_label = "tan γe at 3 mm";
  p.series.push_back(std::move(s));
  plots::Figure f;
  f.title = "Equivalent conicity and mileage";
  f.panels.push_back(std::move(p));
  f.width_px = 900;
  f.height_px = 600;
  plots::write_figure(f, (dir / "conicity_mileage").string());
}

void figure_line(const fs::path& dir, const LineAnalysis& line, const ConicityLimits& limits) {
  if (line.points.empty()) return;
  plots::Series pairs, mean;
  pairs.label = "pairs (EN 15302 at 3 mm)";
  pairs.style = plots::Series::Style::kPoints;
  mean.label = fmt::format("moving mean over {:g} m", line.window_m);
  mean.style = plots::Series::Style::kLine;
  for (const auto& p : line.points) {
    pairs.x.push_back(p.chainage_m);
    pairs.y.push_back(p.conicity);
    mean.x.push_back(p.chainage_m);
    mean.y.push_back(p.moving_mean);
  }
  plots::Panel panel;
  panel.title = "tan γe along the line";
  panel.x_label = "chainage [m]";
  panel.y_label = "tan γe at 3 mm";
  const double x0 = line.points.front().chainage_m, x1 = line.points.back().chainage_m;
  panel.series.push_back(std::move(pairs));
  panel.series.push_back(std::move(mean));
  for (std::size_t k = 0; k < limits.rows.size(); ++k) {
    if (!limits.rows[k].limit) continue;
    plots::Series s;
    s.label = fmt::format("limit {:.2f} ({})", *limits.rows[k].limit, band_label(limits, k));
    s.style = plots::Series::Style::kDashed;
    s.x = {x0, x1 > x0 ? x1 : x0 + 1.0};
    s.y = {*limits.rows[k].limit, *limits.rows[k].limit};
    panel.series.push_back(std::move(s));
  }
  plots::Figure f;
  f.title = "Equivalent conicity along the line";
  f.panels.push_back(std::move(panel));
  f.width_px = 1200;
  f.height_px = 600;
  plots::write_figure(f, (dir / "conicity_line").string());
}

// The wheel × rail matrix of tan γe at 3 mm (rows: rails, columns: wheels).
std::string matrix_csv(const std::vector<nlohmann::json>& rows, const CrossGrid& grid,
                       std::vector<double>& z) {
  std::map<std::pair<std::string, std::string>, double> value;
  for (const auto& r : rows)
    if (const auto c = row_conicity_3mm(r)) value[{r.value("wheel", ""), r.value("rail", "")}] = *c;
  z.assign(grid.wheels.size() * grid.rails.size(), std::numeric_limits<double>::quiet_NaN());
  std::string s = "# tan γe at 3 mm (EN 15302 nonlinear; exact 3D where only that was computed)\n";
  s += "# columns: wheel_1 ... wheel_N as listed below; rows: rails\n";
  for (std::size_t i = 0; i < grid.wheels.size(); ++i)
    s += fmt::format("# wheel_{} = {}\n", i + 1, grid.wheels[i]);
  s += "rail";
  for (std::size_t i = 0; i < grid.wheels.size(); ++i) s += fmt::format(",wheel_{}", i + 1);
  s += "\n";
  for (std::size_t j = 0; j < grid.rails.size(); ++j) {
    s += csv_field(grid.rails[j]);
    for (std::size_t i = 0; i < grid.wheels.size(); ++i) {
      const auto it = value.find({grid.wheels[i], grid.rails[j]});
      s += ",";
      if (it != value.end()) {
        s += fmt::format("{:.6f}", it->second);
        z[j * grid.wheels.size() + i] = it->second;
      }
    }
    s += "\n";
  }
  return s;
}

void figure_matrix(const fs::path& dir, const CrossGrid& grid, const std::vector<double>& z) {
  if (std::none_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); })) return;
  plots::HeatMap h;
  for (std::size_t i = 0; i < grid.wheels.size(); ++i) h.x.push_back(static_cast<double>(i + 1));
  for (std::size_t j = 0; j < grid.rails.size(); ++j) h.y.push_back(static_cast<double>(j + 1));
  h.z = z;
  h.z_label = "tan γe at 3 mm";
  plots::Panel p;
  p.title = "tan γe at 3 mm of every wheel with every rail (names in conicity_matrix.csv)";
  p.x_label = "wheel (number)";
  p.y_label = "rail (number)";
  p.heat_map = std::move(h);
  plots::Figure f;
  f.title = "Wheel × rail";
  f.panels.push_back(std::move(p));
  f.width_px = 900;
  f.height_px = 700;
  plots::write_figure(f, (dir / "conicity_pairs").string());
}

}  // namespace

ConicityLimits in_service_limits() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{{60, std::nullopt}, {120, 0.40}, {160, 0.35}, {230, 0.30}, {inf, 0.25}},
          "in-service practice: 0.40 (60-120 km/h), 0.35 (120-160), 0.30 (160-230), 0.25 above"};
}

std::optional<double> row_conicity_3mm(const nlohmann::json& row) {
  if (row.value("status", "") != "ok") return std::nullopt;
  for (const char* key : {"en15302_nonlinear", "exact_3d"})
    if (const auto v = conicity_value(row, 3, key); v.is_number()) return v.get<double>();
  return std::nullopt;
}

std::string summary_csv_header() {
  std::string s =
      "id,status,message,wheel,rail,wheel_right,rail_right,gauge_mm,inclination,flange_back_mm,"
      "radius_mm,chainage_m,mileage_km,r_mm,d_mm,h";
  for (const double a : kBatchAmplitudesMm) s += fmt::format(",en15302_{:g}mm", a);
  for (const double a : kBatchAmplitudesMm) s += fmt::format(",exact3d_{:g}mm", a);
  return s + ",jumps_within_6mm,first_jump_y_mm,flange_contact_from_mm,warnings";
}

std::string summary_csv_line(const nlohmann::json& r) {
  const nlohmann::json& nominal = r.contains("nominal") ? r["nominal"] : nlohmann::json(nullptr);
  const auto nominal_value = [&](const char* key) {
    return nominal.is_object() && nominal.contains(key) ? nominal[key] : nlohmann::json(nullptr);
  };
  std::string s = fmt::format(
      "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", csv_text(r["id"]), csv_text(r["status"]),
      csv_text(r.value("message", nlohmann::json(""))), csv_text(r["wheel"]), csv_text(r["rail"]),
      csv_text(r.value("wheel_right", nlohmann::json(nullptr))),
      csv_text(r.value("rail_right", nlohmann::json(nullptr))), csv_number(r["gauge_mm"]),
      csv_number(r["inclination"]), csv_number(r["flange_back_mm"]), csv_number(r["radius_mm"]),
      csv_number(r.value("chainage_m", nlohmann::json(nullptr))),
      csv_number(r.value("mileage_km", nlohmann::json(nullptr))),
      csv_number(nominal_value("r_m"), 1e3), csv_number(nominal_value("d_m"), 1e3),
      csv_number(nominal_value("h")));
  for (const double a : kBatchAmplitudesMm)
    s += "," + csv_number(conicity_value(r, a, "en15302_nonlinear"));
  for (const double a : kBatchAmplitudesMm) s += "," + csv_number(conicity_value(r, a, "exact_3d"));
  std::string jumps, first, warnings;
  if (r.contains("jumps") && r["jumps"].is_array()) {
    jumps = std::to_string(r["jumps"].size());
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& j : r["jumps"])
      if (std::abs(j.value("y_mm", nearest)) < std::abs(nearest)) nearest = j["y_mm"];
    if (std::isfinite(nearest)) first = fmt::format("{:.6g}", nearest);
  }
  if (r.contains("warnings") && r["warnings"].is_array())
    for (const auto& w : r["warnings"])
      warnings += (warnings.empty() ? "" : " | ") + w.get<std::string>();
  s += fmt::format(",{},{},{},{}", jumps, first,
                   csv_number(r.value("flange_contact_from_mm", nlohmann::json(nullptr))),
                   csv_field(warnings));
  return s;
}

LineAnalysis line_analysis(const std::vector<nlohmann::json>& rows, double window_m,
                           const ConicityLimits& limits) {
  LineAnalysis out;
  out.window_m = window_m;
  for (const auto& r : rows)
    if (const auto c = row_conicity_3mm(r);
        c && r.contains("chainage_m") && r["chainage_m"].is_number())
      out.points.push_back({r["chainage_m"].get<double>(), r["id"].get<std::string>(), *c});
  std::stable_sort(
      out.points.begin(), out.points.end(),
      [](const LinePoint& a, const LinePoint& b) { return a.chainage_m < b.chainage_m; });
  // The centred moving mean: every point within ± window/2 (a two-pointer sweep).
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  for (auto& p : out.points) {
    while (hi < out.points.size() && out.points[hi].chainage_m <= p.chainage_m + 0.5 * window_m)
      sum += out.points[hi++].conicity;
    while (out.points[lo].chainage_m < p.chainage_m - 0.5 * window_m)
      sum -= out.points[lo++].conicity;
    p.in_window = hi - lo;
    p.moving_mean = sum / static_cast<double>(p.in_window);
    // The highest speed up to which every band's limit is met (the limits fall with the speed).
    p.permissible_kmh = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < limits.rows.size(); ++k)
      if (limits.rows[k].limit && p.moving_mean > *limits.rows[k].limit) {
        p.permissible_kmh = k == 0 ? 0.0 : limits.rows[k - 1].up_to_kmh;
        break;
      }
  }
  for (const auto& band : limits.rows) {
    if (!band.limit) continue;
    std::optional<Exceedance> run;
    const auto close = [&] {
      if (run) out.exceedances.push_back(*run);
      run.reset();
    };
    for (const auto& p : out.points) {
      if (p.moving_mean <= *band.limit) {
        close();
        continue;
      }
      if (!run) run = Exceedance{band.up_to_kmh, *band.limit, p.chainage_m, p.chainage_m, 0.0, 0};
      run->to_m = p.chainage_m;
      run->max_mean = std::max(run->max_mean, p.moving_mean);
      ++run->points;
    }
    close();
  }
  return out;
}

nlohmann::json limits_json(const ConicityLimits& limits) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& r : limits.rows)
    rows.push_back({{"up_to_kmh",
                     std::isinf(r.up_to_kmh) ? nlohmann::json("inf") : nlohmann::json(r.up_to_kmh)},
                    {"limit", r.limit ? nlohmann::json(*r.limit) : nlohmann::json(nullptr)}});
  return {{"source", limits.source}, {"rows", rows}};
}

ConicityLimits limits_from_json(const nlohmann::json& j) {
  ConicityLimits limits;
  limits.source = j.value("source", "");
  for (const auto& r : j.at("rows")) {
    ConicityLimitRow row;
    row.up_to_kmh = r.at("up_to_kmh").is_string() ? std::numeric_limits<double>::infinity()
                                                  : r.at("up_to_kmh").get<double>();
    if (r.at("limit").is_number()) row.limit = r.at("limit").get<double>();
    limits.rows.push_back(row);
  }
  return limits;
}

void write_file_atomically(const fs::path& path, const std::string& content) {
  const fs::path temporary = path.parent_path() / ("." + path.filename().string() + ".partial-" +
                                                   std::to_string(::getpid()));
  write_text_file(temporary, content);
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw OutputError(fmt::format("cannot write {}: {}", path.string(), ec.message()));
  }
}

std::vector<std::string> write_batch_summaries(const fs::path& dir,
                                               std::vector<nlohmann::json> rows, double window_m,
                                               const ConicityLimits& limits,
                                               const std::optional<CrossGrid>& grid,
                                               bool no_plots) {
  std::stable_sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.value("index", 0) < b.value("index", 0);
  });
  std::vector<std::string> written;
  std::string jsonl, csv = summary_csv_header() + "\n";
  for (const auto& r : rows) {
    jsonl += r.dump() + "\n";
    csv += summary_csv_line(r) + "\n";
  }
  write_file_atomically(dir / "summary.jsonl", jsonl);
  write_file_atomically(dir / "summary.csv", csv);
  written.insert(written.end(), {"summary.jsonl", "summary.csv"});
  const LineAnalysis line = line_analysis(rows, window_m, limits);
  if (!line.points.empty()) {
    std::string s = fmt::format(
        "# tan γe at 3 mm along the line; moving mean over ±{:g} m; limits: {}\n"
        "chainage_m,id,tan_ge_3mm,moving_mean,pairs_in_window,permissible_up_to_kmh\n",
        0.5 * window_m, limits.source);
    for (const auto& p : line.points)
      s += fmt::format(
          "{:.6f},{},{:.6f},{:.6f},{},{}\n", p.chainage_m, csv_field(p.id), p.conicity,
          p.moving_mean, p.in_window,
          std::isinf(p.permissible_kmh) ? "inf" : fmt::format("{:g}", p.permissible_kmh));
    write_file_atomically(dir / "line.csv", s);
    std::string e = fmt::format(
        "# stretches where the moving mean of tan γe at 3 mm exceeds a band's limit ({})\n"
        "band_up_to_kmh,limit,from_chainage_m,to_chainage_m,max_moving_mean,pairs\n",
        limits.source);
    for (const auto& x : line.exceedances)
      e += fmt::format("{},{:.3f},{:.6f},{:.6f},{:.6f},{}\n",
                       std::isinf(x.up_to_kmh) ? "inf" : fmt::format("{:g}", x.up_to_kmh), x.limit,
                       x.from_m, x.to_m, x.max_mean, x.points);
    write_file_atomically(dir / "exceedances.csv", e);
    written.insert(written.end(), {"line.csv", "exceedances.csv"});
  }
  std::vector<double> z;
  if (grid) {
    write_file_atomically(dir / "conicity_matrix.csv", matrix_csv(rows, *grid, z));
    written.push_back("conicity_matrix.csv");
  }
  if (!no_plots) {
    try {
      figure_distribution(dir, rows);
      figure_mileage(dir, rows);
      figure_line(dir, line, limits);
      if (grid) figure_matrix(dir, *grid, z);
    } catch (const std::runtime_error& e) {
      throw OutputError(fmt::format("the batch figures: {}", e.what()));
    }
  }
  return written;
}

}  // namespace wheelset::cli
