#include "conicity_map.hpp"
#include "subcommand.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <mutex>
#include <thread>

#include <unistd.h>

#include "csv_field.hpp"
#include "output_folder.hpp"
#include "plots.hpp"
#include "wheelset/en15302/tsi.hpp"
#include "wheelset/error.hpp"

namespace wheelset::cli {

namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

double parse_number(const std::string& option, const std::string& text, const std::string& part) {
  try {
    std::size_t used = 0;
    const double v = std::stod(part, &used);
    if (used == part.size() && std::isfinite(v)) return v;
  } catch (const std::logic_error&) {
  }
  throw InputError(option + " " + text + ": '" + part +
                   "' is not a number (use FROM:TO:STEP or a comma-separated list)");
}

// The grid of one quantity for the heat map (NaN where missing).
plots::HeatMap grid_of(const MapOptions& o, const MapResult& r, bool exact) {
  plots::HeatMap h;
  h.x = o.gauges_mm;
  h.y = o.inclinations;
  std::sort(h.x.begin(), h.x.end());
  std::sort(h.y.begin(), h.y.end());
  h.z.assign(h.x.size() * h.y.size(), kMissing);
  for (const auto& p : r.points) {
    const auto i = std::lower_bound(h.x.begin(), h.x.end(), p.gauge_mm) - h.x.begin();
    const auto j = std::lower_bound(h.y.begin(), h.y.end(), p.inclination) - h.y.begin();
    const double v = exact ? p.exact_3d.value_or(kMissing) : p.en15302;
    h.z[static_cast<std::size_t>(j) * h.x.size() + static_cast<std::size_t>(i)] = v;
  }
  h.z_label = "tan γe";
  for (double level = 0.05; level < 1.0; level += 0.05) h.contour_levels.push_back(level);
  h.limit_level = o.limit;
  return h;
}

void write_map_figure(const MapOptions& o, const MapResult& r, const std::string& stem) {
  plots::Figure f;
  const std::string rail = std::filesystem::path(o.rail_file).filename().string();
  f.title = o.tsi
                ? "Design conicity map on " + rail + ": maximum of the four TSI reference wheelsets"
                : "Conicity map: " + std::filesystem::path(o.wheel_file).filename().string() +
                      " on " + rail;
  f.columns = o.exact_3d ? 2 : 1;
  f.width_px = o.exact_3d ? 1400 : 800;
  f.height_px = 600;
  // The colour scale shared by both panels.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& p : r.points) {
    for (const double v : {p.en15302, p.exact_3d.value_or(kMissing)})
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  }
  const std::string amplitude = o.amplitude_mm
                                    ? fmt::format("at {:g} mm", *o.amplitude_mm)
                                    : std::string(o.tsi ? "at the TSI amplitude" : "at 3 mm");
  for (const bool exact : {false, true}) {
    if (exact && !o.exact_3d) continue;
    plots::Panel p;
    p.title = (exact ? "exact 3D (kinematic orbit) " : "EN 15302 (nonlinear method) ") + amplitude;
    p.x_label = "track gauge [mm]";
    p.y_label = "rail inclination 1:N";
    p.heat_map = grid_of(o, r, exact);
    if (std::isfinite(lo) && hi > lo) p.heat_map->z_range = std::array<double, 2>{lo, hi};
    f.panels.push_back(std::move(p));
  }
  plots::write_figure(f, stem);
}

}  // namespace

std::vector<double> parse_range_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t c; (c = text.find(':', start)) != std::string::npos; start = c + 1)
      parts.push_back(text.substr(start, c - start));
    parts.push_back(text.substr(start));
    if (parts.size() != 3)
      throw InputError(option + " " + text + ": use FROM:TO:STEP (three numbers)");
    const double from = parse_number(option, text, parts[0]),
                 to = parse_number(option, text, parts[1]),
                 step = parse_number(option, text, parts[2]);
    if (!(step > 0) || to < from)
      throw InputError(option + " " + text + ": need FROM <= TO and a positive STEP");
    const double n = std::floor((to - from) / step + 1e-9);
    if (n > 10000) throw InputError(option + " " + text + ": more than 10000 values");
    for (int k = 0; k <= static_cast<int>(n); ++k) out.push_back(from + k * step);
  } else {
    std::size_t start = 0;
    for (;;) {
      const std::size_t c = text.find(',', start);
      out.push_back(parse_number(option, text, text.substr(start, c - start)));
      if (c == std::string::npos) break;
      start = c + 1;
    }
  }
  std::sort(out.begin(), out.end());
  if (std::adjacent_find(out.begin(), out.end()) != out.end())
    throw InputError(option + " " + text + ": a value is repeated");
  return out;
}

MapResult run_conicity_map(const MapOptions& o, bool show_progress) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  const ReadProfile rail = read_profile_for_check(o.rail_file, ProfileKind::kRail, o.smoothing_mm);
  std::optional<ReadProfile> wheel;
  if (!o.tsi) wheel = read_profile_for_check(o.wheel_file, ProfileKind::kWheel, o.smoothing_mm);
  // The four reference wheelsets (their profiles do not depend on the track).
  std::vector<ReferenceWheelset> references;
  std::vector<ProfileCurve> reference_curves;
  if (o.tsi) references = tsi_reference_wheelsets(o.sr_by);
  for (const auto& r : references) reference_curves.push_back(reference_wheel_curve(r));
  const ProfileNoise wheel_noise = wheel ? wheel->noise : ProfileNoise{};
  ConicityOptions co;
  co.exact_3d = o.exact_3d;
  co.jumps = o.exact_3d;  // EN 15302 alone: the fast map
  co.rtol = o.rtol;
  co.global = global_check(wheel_noise, rail.noise);
  co.functions = contact_options(wheel_noise, rail.noise);

  MapResult out;
  for (const double incl : o.inclinations)
    for (const double gauge : o.gauges_mm) {
      MapPoint p;
      p.gauge_mm = gauge;
      p.inclination = incl;
      out.points.push_back(p);
    }
  const auto compute = [&](MapPoint& p) {
    if (!o.tsi) {
      const Track track(wheel->curve, rail.curve,
                        track_setup(p.gauge_mm, p.inclination, o.flange_back_mm, o.radius_mm));
      const double a = o.amplitude_mm.value_or(3.0) * 1e-3;
      const ConicityAtAmplitude c = conicity_at(track, a, co);
      p.amplitude_mm = a * 1e3;
      p.en15302 = c.en15302;
      p.exact_3d = c.exact_3d;
      p.jumps = c.jumps.size();
      p.problem = c.exact_problem;
      return;
    }
    // The maximum over the reference wheelsets (EN 15302 decides which; the exact 3D column
    // is the maximum of the exact values, missing if any is).
    bool all_exact = o.exact_3d;
    double exact_max = 0.0;
    for (std::size_t k = 0; k < references.size(); ++k) {
      const Track track(
          reference_curves[k], rail.curve,
          track_setup(p.gauge_mm, p.inclination, references[k].flange_back_mm, o.radius_mm));
      const double a = o.amplitude_mm
                           ? *o.amplitude_mm * 1e-3
                           : tsi_amplitude(p.gauge_mm * 1e-3, references[k].sr_mm * 1e-3);
      const ConicityAtAmplitude c = conicity_at(track, a, co);
      if (k == 0 || c.en15302 > p.en15302) {
        p.en15302 = c.en15302;
        p.amplitude_mm = a * 1e3;
        p.wheelset = fmt::format("{} SR {:g}", to_string(references[k].wheel), references[k].sr_mm);
      }
      p.jumps += c.jumps.size();
      if (c.exact_3d)
        exact_max = std::max(exact_max, *c.exact_3d);
      else if (o.exact_3d) {
        all_exact = false;
        p.problem = fmt::format("{} SR {:g}: {}", to_string(references[k].wheel),
                                references[k].sr_mm, c.exact_problem);
      }
    }
    if (all_exact) p.exact_3d = exact_max;
  };
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progress_mutex;
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < out.points.size();) {
      try {
        compute(out.points[i]);
      } catch (const std::exception& e) {
        out.points[i].en15302 = kMissing;
        out.points[i].exact_3d.reset();
        out.points[i].problem = e.what();
      }
      const std::size_t finished = done.fetch_add(1) + 1;
      if (show_progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        std::cerr << fmt::format("\rmap: {} of {} points", finished, out.points.size())
                  << (finished == out.points.size() ? "\n" : "") << std::flush;
      }
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), out.points.size());
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

std::string map_csv(const MapOptions& o, const MapResult& r) {
  std::string s = "gauge_mm,inclination,amplitude_mm,en15302_conicity,exact_3d_conicity,jumps";
  if (o.tsi) s += ",wheelset";
  s += ",problem\n";
  for (const auto& p : r.points) {
    s += fmt::format("{:g},{:g},{:.6g},{},{},{}", p.gauge_mm, p.inclination, p.amplitude_mm,
                     std::isfinite(p.en15302) ? fmt::format("{:.6f}", p.en15302) : "",
                     p.exact_3d ? fmt::format("{:.6f}", *p.exact_3d) : "", p.jumps);
    if (o.tsi) s += "," + csv_field(p.wheelset);
    s += "," + csv_field(p.problem) + "\n";
  }
  return s;
}

int run_map(int argc, char** argv) {
  MapOptions o;
  std::string gauges = "1430:1440:0.5", inclinations = "20,30,40", analyses = "all",
              sr_by = "flange-back";
  double amplitude = 0.0, limit = 0.0, speed = 0.0;
  CLI::App app{
      "wheelset-kin map: the equivalent conicity over track gauge x rail inclination (the\n"
      "conicity map of CEN/TR 17792), EN 15302 and exact 3D side by side. With --tsi: the\n"
      "maximum over the four TSI reference wheelsets (S1002, GV 1/40 at SR 1420, 1426 mm) at\n"
      "the TSI amplitude, instead of --profile. Writes conicity_map.csv and conicity_map.png/.svg.",
      "wheelset-kin map"};
  auto* wheel = app.add_option("--profile,-w", o.wheel_file, "wheel profile file (any format)");
  app.add_option("--rail,-r", o.rail_file, "rail profile file (any format)")->required();
  app.add_option("--gauges", gauges, "track gauges [mm]: FROM:TO:STEP or a list")
      ->capture_default_str();
  app.add_option("--inclinations", inclinations,
                 "rail inclinations 1:N: a list (0: the rail file is already inclined)")
      ->capture_default_str();
  auto* amplitude_option = app.add_option("--amplitude", amplitude,
                                          "lateral amplitude [mm] (default 3; --tsi: TSI rule)")
                               ->check(CLI::Range(0.1, 12.0));
  auto* tsi = app.add_flag("--tsi", o.tsi, "the four TSI reference wheelsets instead of --profile");
  app.add_option("--sr-by", sr_by, "with --tsi: flange-back or flange-thickness")
      ->capture_default_str()
      ->check(CLI::IsMember({"flange-back", "flange-thickness"}));
  auto* limit_option = app.add_option("--limit", limit, "conicity limit drawn as a thick contour")
                           ->check(CLI::Range(0.0, 1.0));
  auto* speed_option =
      app.add_option("--speed", speed, "line speed [km/h]: the TSI design limit as --limit")
          ->check(CLI::Range(0.0, 1000.0));
  limit_option->excludes(speed_option);
  app.add_option("--analyses", analyses, "all (EN 15302 and exact 3D) or en15302 (fast)")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "en15302"}));
  app.add_option("--flange-back", o.flange_back_mm, "flange-back [mm] (not with --tsi)")
      ->capture_default_str()
      ->check(CLI::Range(900.0, 1700.0));
  app.add_option("--radius", o.radius_mm, "nominal wheel radius [mm]")
      ->capture_default_str()
      ->check(CLI::Range(100.0, 1500.0));
  app.add_option("--smoothing", o.smoothing_mm, "filter wavelength [mm] of measured profiles")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--out", o.out_dir, "write conicity_map.csv, the heat map and results.json")
      ->required();
  app.add_flag("--force-replace", o.force_replace,
               "move a folder that is not a wheelset-kin map result aside");
  app.add_flag("--no-plots", o.no_plots, "the CSV and JSON only");
  app.add_flag("--quiet,-q", o.quiet, "no progress on stderr");
  wheel->excludes(tsi);
  try {
    app.parse(argc, argv);
    if (!o.tsi && o.wheel_file.empty()) throw CLI::RequiredError("--profile (or --tsi)");
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return run_reporting_errors("map", [&] {
    o.gauges_mm = parse_range_list("--gauges", gauges);
    o.inclinations = parse_range_list("--inclinations", inclinations);
    for (const double g : o.gauges_mm)
      if (!(g >= 1000 && g <= 1700))
        throw InputError(
            fmt::format("--gauges {}: {:g} mm is not a track gauge (1000 ... 1700)", gauges, g));
    for (const double n : o.inclinations)
      if (!(n == 0 || (n >= 5 && n <= 1000)))
        throw InputError(
            fmt::format("--inclinations {}: 1:{:g} is not a rail inclination (5 ... 1000, or 0)",
                        inclinations, n));
    if (amplitude_option->count() > 0) o.amplitude_mm = amplitude;
    if (limit_option->count() > 0) o.limit = limit;
    if (speed_option->count() > 0) o.limit = ConicityLimits::tsi_design().row_for(speed).limit;
    o.exact_3d = analyses == "all";
    o.sr_by = parse_sr_realisation(sr_by);
    check_replaceable(o.out_dir, o.force_replace, Expected{"map", ""});
    const MapResult r = run_conicity_map(o, !o.quiet && isatty(fileno(stderr)));
    nlohmann::json json = {{"schema", "wheelset-kin-map/1"},
                           {"version", WHEELSET_VERSION},
                           {"wheel", o.tsi ? "TSI reference wheelsets" : o.wheel_file},
                           {"rail", o.rail_file},
                           {"tsi", o.tsi},
                           {"sr_by", to_string(o.sr_by)},
                           {"analyses", analyses},
                           {"limit", o.limit ? nlohmann::json(*o.limit) : nlohmann::json(nullptr)},
                           {"seconds", r.seconds},
                           {"points", r.points.size()}};
    write_result_folder(o.out_dir, o.force_replace, "map", [&](const std::filesystem::path& d) {
      write_text_file(d / "conicity_map.csv", map_csv(o, r));
      write_text_file(d / "results.json", json.dump(2) + "\n");
      if (!o.no_plots) write_map_figure(o, r, (d / "conicity_map").string());
    });
    std::size_t missing = 0;
    for (const auto& p : r.points)
      if (!std::isfinite(p.en15302) || (o.exact_3d && !p.exact_3d)) ++missing;
    if (!o.quiet)
      std::cerr << fmt::format("map: {} points in {:.2f} s into {}{}\n", r.points.size(), r.seconds,
                               o.out_dir,
                               missing ? fmt::format(" ({} with a value missing: see the problem "
                                                     "column of conicity_map.csv)",
                                                     missing)
                                       : std::string());
    return 0;
  });
}

}  // namespace wheelset::cli
