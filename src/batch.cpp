#include "batch.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "batch_summary.hpp"
#include "output_folder.hpp"
#include "report.hpp"
#include "subcommand.hpp"
#include "tsi.hpp"

#ifndef WHEELSET_VERSION
#define WHEELSET_VERSION "unknown"
#endif

namespace wheelset::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kRowJumpRange = 6e-3;  // [m] the jumps a row lists: |y| <= 6 mm

nlohmann::json row_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

template <class T>
nlohmann::json row_optional(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The row's identity and settings (every row, errors too).
nlohmann::json row_head(const BatchPair& p, const BatchOptions& o) {
  return {
      {"schema", kBatchRowSchema},
      {"id", p.id},
      {"index", p.index},
      {"wheel", p.wheel},
      {"rail", p.rail},
      {"wheel_right",
       p.wheel_right.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.wheel_right)},
      {"rail_right", p.rail_right.empty() ? nlohmann::json(nullptr) : nlohmann::json(p.rail_right)},
      {"gauge_mm", p.gauge_mm},
      {"inclination", p.inclination},
      {"flange_back_mm", p.flange_back_mm},
      {"radius_mm", p.radius_mm},
      {"chainage_m", row_optional(p.chainage_m)},
      {"mileage_km", row_optional(p.mileage_km)},
      {"analyses", !o.exact_3d ? "en15302"
                   : o.en15302 ? "all"
                               : "exact3d"}};
}

nlohmann::json row_jump(const ContactJump& j) {
  return {{"y_mm", j.lateral * 1e3},
          {"side", j.side == Side::kLeft ? "left" : "right"},
          {"from_wheel_s_mm", j.from_wheel_s * 1e3},
          {"to_wheel_s_mm", j.to_wheel_s * 1e3}};
}

// The folder name of a pair's --detail output: its id with anything but [A-Za-z0-9._@-] as '_'.
std::string detail_folder_name(const std::string& id) {
  std::string s = id;
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ||
          c == '@'))
      c = '_';
  if (s.empty() || s == "." || s == "..") s = "_" + s;
  return s;
}

// Progress on a terminal: a bar with the rate and the time left.
class ProgressBar {
 public:
  ProgressBar(bool enabled, std::size_t total, std::size_t already)
      : enabled_(enabled), total_(total), already_(already), start_(Clock::now()) {}
  void update(std::size_t done, std::size_t failed) {
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    if (done < total_ && now - shown_ < std::chrono::milliseconds(100)) return;
    shown_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::size_t here = done - already_, left = total_ - done;
    const double rate = elapsed > 0 ? static_cast<double>(here) / elapsed : 0.0;
    const int width = 28;
    const int filled = total_ ? static_cast<int>(width * done / total_) : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(static_cast<std::size_t>(width), '-');
    const std::string eta =
        rate > 0 ? fmt::format("ETA {:.0f} s", static_cast<double>(left) / rate) : "ETA -";
    fmt::print(stderr, "\rbatch [{}] {}/{}  {:.1f} pairs/s  {}{}   ", bar, done, total_, rate, eta,
               failed ? fmt::format("  {} failed", failed) : "");
    if (done == total_) fmt::print(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::size_t total_, already_;
  Clock::time_point start_, shown_{};
};

// An append-only line file whose every line is flushed as written: an interrupted batch keeps
// every finished row.
class StreamFile {
 public:
  explicit StreamFile(const fs::path& path) : path_(path), f_(std::fopen(path.c_str(), "a")) {
    if (f_ == nullptr)
      throw OutputError(
          fmt::format("cannot write {}: check the folder's permissions", path.string()));
  }
  ~StreamFile() {
    if (f_) std::fclose(f_);
  }
  StreamFile(const StreamFile&) = delete;
  StreamFile& operator=(const StreamFile&) = delete;
  void line(const std::string& text) {
    const std::string l = text + "\n";
    if (std::fwrite(l.data(), 1, l.size(), f_) != l.size() || std::fflush(f_) != 0)
      throw OutputError(fmt::format("cannot write {}: check the free space", path_.string()));
  }

 private:
  fs::path path_;
  std::FILE* f_;
};

// The rows of an earlier run of the same batch (summary.jsonl): a last line cut by an
// interruption is dropped.
std::vector<nlohmann::json> read_rows(const fs::path& file) {
  std::vector<nlohmann::json> rows;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
    if (row.is_discarded() || !row.is_object() || row.value("schema", "") != kBatchRowSchema)
      continue;  // a line cut by an interruption
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json read_batch_info(const fs::path& dir) {
  std::ifstream in(dir / "batch.json");
  if (!in) return nullptr;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("schema", "") != kBatchSchema) return nullptr;
  return j;
}

struct BatchPlan {
  std::vector<BatchPair> all, mine;
  std::string settings, hash;
  ConicityLimits limits;
  std::optional<CrossGrid> grid;
};

BatchPlan plan_batch(const BatchOptions& o) {
  BatchPlan plan;
  plan.all = !o.manifest.empty() ? read_batch_manifest(o.manifest, o.defaults)
                                 : pair_files(o.wheels_glob, o.rails_glob, o.pairing, o.defaults);
  plan.mine = shard_pairs(plan.all, o.shard);
  plan.settings = batch_settings_text(o);
  plan.hash = pairs_hash(plan.all, plan.settings);
  plan.limits = o.limits_file.empty() ? in_service_limits() : read_conicity_limits(o.limits_file);
  plan.grid = cross_grid(plan.all);
  return plan;
}

std::string shard_text(const Shard& s) {
  return fmt::format("{}/{}", s.index, s.count);
}

// The folder of the batch: created, or an earlier run of the same batch and shard to complete
// (--resume). Returns the rows kept from that run.
std::vector<nlohmann::json> prepare_folder(const fs::path& dir, const BatchOptions& o,
                                           const BatchPlan& plan) {
  std::error_code ec;
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw OutputError(fmt::format("--out {}: exists and is not a folder", dir.string()));
  std::vector<nlohmann::json> kept;
  if (fs::is_directory(dir) && !fs::is_empty(dir)) {
    const nlohmann::json info = read_batch_info(dir);
    if (info.is_null())
      throw OutputError(fmt::format(
          "--out {}: the folder is not empty and holds no batch (batch.json): choose a new or "
          "empty folder; nothing was changed",
          dir.string()));
    if (info.value("source_hash", "") != plan.hash ||
        info.value("shard", "") != shard_text(o.shard))
      throw OutputError(fmt::format(
          "--out {}: holds another batch (other pairs, settings or shard: {}); choose another "
          "folder for this one; nothing was changed",
          dir.string(), info.value("shard", "?")));
    const std::vector<nlohmann::json> rows = read_rows(dir / "summary.jsonl");
    if (!o.resume)
      throw OutputError(fmt::format(
          "--out {}: holds this batch already ({} of {} pairs done): add --resume to complete "
          "it, or choose another folder to start again; nothing was changed",
          dir.string(), rows.size(), plan.mine.size()));
    std::set<std::string> mine;
    for (const auto& p : plan.mine) mine.insert(p.id);
    std::set<std::string> seen;
    for (const auto& r : rows)
      if (mine.count(r.value("id", "")) && seen.insert(r["id"]).second) kept.push_back(r);
    fs::remove(dir / std::string(kManifestName),
               ec);  // the folder changes: marked again at the end
  } else {
    fs::create_directories(dir, ec);
    if (ec)
      throw OutputError(
          fmt::format("--out {}: cannot create the folder: {}", dir.string(), ec.message()));
  }
  nlohmann::json info = {
      {"schema", kBatchSchema},
      {"version", WHEELSET_VERSION},
      {"source_hash", plan.hash},
      {"settings", plan.settings},
      {"manifest", o.manifest.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.manifest)},
      {"wheels", o.wheels_glob},
      {"rails", o.rails_glob},
      {"shard", shard_text(o.shard)},
      {"pairs_total", plan.all.size()},
      {"pairs_in_shard", plan.mine.size()},
      {"window_m", o.window_m},
      {"limits", limits_json(plan.limits)},
      {"cross_grid", plan.grid.has_value()}};
  if (plan.grid) info["grid"] = {{"wheels", plan.grid->wheels}, {"rails", plan.grid->rails}};
  write_file_atomically(dir / "batch.json", info.dump(2) + "\n");
  // The streamed files restarted from the kept rows (a line cut by an interruption is gone).
  std::string jsonl, csv = summary_csv_header() + "\n";
  for (const auto& r : kept) {
    jsonl += r.dump() + "\n";
    csv += summary_csv_line(r) + "\n";
  }
  write_file_atomically(dir / "summary.jsonl", jsonl);
  write_file_atomically(dir / "summary.csv", csv);
  return kept;
}

// The end of a batch folder: summaries in order, line analysis, figures, then the manifest that
// lists the folder's files (kind "batch", the batch's hash).
void finish_folder(const fs::path& dir, const std::vector<nlohmann::json>& rows,
                   const nlohmann::json& info, const ConicityLimits& limits,
                   const std::optional<CrossGrid>& grid, bool no_plots) {
  write_batch_summaries(dir, rows, info.value("window_m", 100.0), limits, grid, no_plots);
  Manifest m;
  m.version = WHEELSET_VERSION;
  m.kind = "batch";
  m.source_hash = info.value("source_hash", "");
  m.files = list_files(dir);
  write_manifest(dir, m);
}

std::size_t count_failed(const std::vector<nlohmann::json>& rows) {
  return static_cast<std::size_t>(std::count_if(
      rows.begin(), rows.end(), [](const auto& r) { return r.value("status", "") != "ok"; }));
}

}  // namespace

std::string batch_settings_text(const BatchOptions& o) {
  return fmt::format(
      "analyses={} smoothing={:.17g} rtol={:.17g} amplitudes_mm=1..6 orbits=half version={}",
      !o.exact_3d ? "en15302"
      : o.en15302 ? "all"
                  : "exact3d",
      o.defaults.smoothing_mm, o.defaults.rtol, WHEELSET_VERSION);
}

Options pair_options(const BatchPair& p, const BatchOptions& b) {
  Options o;
  o.wheel_file = p.wheel;
  o.rail_file = p.rail;
  o.wheel_right_file = p.wheel_right;
  o.rail_right_file = p.rail_right;
  o.gauge_mm = p.gauge_mm;
  o.inclination = p.inclination;
  o.flange_back_mm = p.flange_back_mm;
  o.radius_mm = p.radius_mm;
  o.smoothing_mm = b.defaults.smoothing_mm;
  o.rtol = b.defaults.rtol;
  o.amplitudes_mm = kBatchAmplitudesMm;
  o.exact_3d = b.exact_3d;
  o.en15302 = b.en15302;
  o.quiet = true;
  o.uncertainty = 0;
  if (!b.detail) {  // what a row does not need
    o.taylor = false;
    o.smoothing_check_mm = 0.0;
  }
  o.parallel_stages = false;  // the batch's threads run the pairs
  o.half_periods = true;      // a row carries no closure: half the integration
  return o;
}

nlohmann::json row_of_result(const BatchPair& pair, const Options& o, const Result& res) {
  BatchOptions b;
  b.exact_3d = o.exact_3d;
  b.en15302 = o.en15302;
  nlohmann::json row = row_head(pair, b);
  row["status"] = "ok";
  row["message"] = "";
  row["nominal"] = {{"r_m", res.contact.rolling_radius},
                    {"d_m", res.contact.semi_gauge},
                    {"h", res.contact.conicity}};
  nlohmann::json conicity = nlohmann::json::array();
  for (const auto& c : res.conicity)
    if (c.amplitude <= kBatchAmplitudesMm.back() * 1e-3 + 1e-12)
      conicity.push_back({{"amplitude_mm", c.amplitude * 1e3},
                          {"en15302_nonlinear", row_number(c.nonlinear)},
                          {"exact_3d", row_number(c.exact_3d)}});
  row["conicity"] = conicity;
  // The jumps within 6 mm: of the rigid wheelset's contact functions (exact 3D), else of the
  // EN 15302 Δr (independent wheels).
  const bool rigid = o.exact_3d && !res.asymmetric;
  nlohmann::json jumps = nlohmann::json::array();
  for (const auto& j : rigid ? res.functions.jumps : res.en15302.jumps)
    if (std::abs(j.lateral) <= kRowJumpRange + 1e-12) jumps.push_back(row_jump(j));
  row["jumps"] = jumps;
  row["jumps_source"] = rigid       ? "contact functions (rigid wheelset)"
                        : o.en15302 ? "EN 15302 dr (independent wheels)"
                                    : "none";
  nlohmann::json flange = nullptr;  // the first flange contact toward the right rail
  if (rigid) {
    for (const auto& p : res.functions.points)
      if (p.lateral > 0 && p.flange[1]) {
        flange = p.lateral * 1e3;
        break;
      }
  } else {
    for (const auto& p : res.en15302.points)
      if (p.y > 0 && p.right.flange_contact) {
        flange = p.y * 1e3;
        break;
      }
  }
  row["flange_contact_from_mm"] = flange;
  row["smoothing_mm"] = {{"wheel", res.wheel_noise.smoothing_mm},
                         {"rail", res.rail_noise.smoothing_mm}};
  row["noise_sigma_mm"] = {{"wheel", res.wheel_noise.sigma_mm}, {"rail", res.rail_noise.sigma_mm}};
  std::vector<std::string> warnings = res.warnings;
  for (const auto& e : res.backbone)
    if (!e.orbit.ok)
      warnings.push_back(
          fmt::format("no exact 3D conicity at {:g} mm: {}", e.amplitude * 1e3, e.orbit.message));
  row["warnings"] = warnings;
  return row;
}

nlohmann::json batch_row(const BatchPair& pair, const BatchOptions& b, nlohmann::json* detail) {
  const Options o = pair_options(pair, b);
  try {
    const Result res = compute(o);
    if (detail) *detail = to_json(o, res);
    return row_of_result(pair, o, res);
  } catch (const std::exception& e) {
    nlohmann::json row = row_head(pair, b);
    row["status"] = "error";
    row["message"] = e.what();
    row["nominal"] = nullptr;
    row["conicity"] = nlohmann::json::array();
    row["jumps"] = nullptr;
    row["flange_contact_from_mm"] = nullptr;
    row["warnings"] = nlohmann::json::array();
    return row;
  }
}

BatchOutcome run_batch(const BatchOptions& o, bool show_progress) {
  const Clock::time_point start = Clock::now();
  const BatchPlan plan = plan_batch(o);
  const fs::path dir = fs::absolute(o.out_dir).lexically_normal();
  std::vector<nlohmann::json> rows = prepare_folder(dir, o, plan);
  BatchOutcome out;
  out.pairs = plan.mine.size();
  out.resumed = rows.size();
  std::set<std::string> done;
  for (const auto& r : rows) done.insert(r["id"].get<std::string>());
  std::vector<const BatchPair*> todo;
  for (const auto& p : plan.mine)
    if (!done.count(p.id)) todo.push_back(&p);

  StreamFile jsonl(dir / "summary.jsonl"), csv(dir / "summary.csv");
  std::mutex mutex;  // the streamed files, the rows, the progress bar
  ProgressBar bar(show_progress, plan.mine.size(), rows.size());
  std::size_t failed = count_failed(rows);
  std::atomic<std::size_t> next{0};
  std::exception_ptr output_failure;
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < todo.size();) {
      const BatchPair& pair = *todo[i];
      nlohmann::json detail;
      nlohmann::json row = batch_row(pair, o, o.detail ? &detail : nullptr);
      try {
        if (o.detail && !detail.is_null()) {
          const fs::path folder = dir / "pairs" / detail_folder_name(pair.id);
          fs::create_directories(folder);
          write_file_atomically(folder / "results.json", detail.dump(2) + "\n");
        }
        const std::lock_guard<std::mutex> lock(mutex);
        jsonl.line(row.dump());
        csv.line(summary_csv_line(row));
        if (row.value("status", "") != "ok") ++failed;
        rows.push_back(std::move(row));
        bar.update(rows.size(), failed);
        crash_point("batch-row");  // tests: an interruption after the first streamed row
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!output_failure) output_failure = std::current_exception();
        next = todo.size();  // the folder cannot be written: stop
      }
    }
  };
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = std::max<std::size_t>(
      1, std::min<std::size_t>(o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : cores, todo.size()));
  std::vector<std::thread> workers;
  for (std::size_t t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  if (output_failure) std::rethrow_exception(output_failure);
  out.computed = rows.size() - out.resumed;
  out.failed = failed;
  finish_folder(dir, rows, read_batch_info(dir), plan.limits, plan.grid, o.no_plots);
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

int run_batch_command(int argc, char** argv) {
  BatchOptions o;
  std::string analyses = "all", shard, pairing = "cross";
  CLI::App app{
      "wheelset-kin batch: one run over many wheel/rail pairs. Each pair gets a row in\n"
      "DIR/summary.csv and DIR/summary.jsonl (nominal r, d, h; tan ge at 1..6 mm by EN 15302 and\n"
      "exact 3D; the jumps within 6 mm, the first flange contact, the warnings), streamed as it\n"
      "finishes. With chainage_m: the moving mean along the line against speed-band limits.",
      "wheelset-kin batch"};
  app.footer(
      "Manifest (CSV, header line): wheel, rail (required); id, gauge, inclination, flange_back,\n"
      "radius, wheel_right, rail_right, chainage_m, mileage_km (optional; empty: the options).\n"
      "Relative paths are taken from the manifest's folder.\n"
      "Examples:\n"
      "  wheelset-kin batch --manifest pairs.csv --out fleet/\n"
      "  wheelset-kin batch --wheels 'measured/*.whl' --rails 'rails/*.ban' --out cross/\n"
      "  wheelset-kin batch --manifest pairs.csv --out part3 --shard 3/8   (a job array's task)\n"
      "  wheelset-kin merge part1 part2 ... part8 --out fleet/\n"
      "Exit codes: 0 the batch ran (failed pairs are rows with status error; --strict: 1),\n"
      "1 input or output failure before or while running, 2 usage error.");
  auto* manifest = app.add_option("--manifest", o.manifest, "the pairs: a CSV file (see below)");
  auto* wheels = app.add_option("--wheels", o.wheels_glob, "wheel files: a pattern, quoted");
  auto* rails = app.add_option("--rails", o.rails_glob, "rail files: a pattern, quoted");
  manifest->excludes(wheels)->excludes(rails);
  wheels->needs(rails);
  rails->needs(wheels);
  app.add_option("--pairing", pairing,
                 "with --wheels/--rails: cross (every wheel with every rail) or zip (i-th with "
                 "i-th)")
      ->capture_default_str()
      ->check(CLI::IsMember({"cross", "zip"}));
  app.add_option("--out", o.out_dir,
                 "the batch folder (created; an earlier run of the same "
                 "batch is completed with --resume)")
      ->required();
  app.add_option("--jobs,-j", o.jobs, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  app.add_option("--shard", shard, "K/N: run every N-th pair from the K-th (a job array's task)");
  app.add_flag("--resume", o.resume, "complete an interrupted run of this batch in --out");
  app.add_option("--analyses", analyses,
                 "en15302 (Δr and its conicity only: fastest), exact3d, or all (both)")
      ->capture_default_str()
      ->check(CLI::IsMember({"en15302", "exact3d", "all"}));
  app.add_flag("--strict", o.strict, "exit 1 if any pair failed");
  app.add_flag("--detail", o.detail,
               "each pair's single-run results.json in DIR/pairs/ID/ (slower: Taylor, the "
               "smoothing check)");
  app.add_option("--gauge", o.defaults.gauge_mm, "track gauge [mm] where the manifest gives none")
      ->capture_default_str()
      ->check(CLI::Range(1000.0, 1700.0));
  app.add_option("--inclination", o.defaults.inclination,
                 "rail inclination 1:N where the manifest gives none (0: already inclined)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--flange-back", o.defaults.flange_back_mm,
                 "flange-back spacing [mm] where the manifest gives none")
      ->capture_default_str()
      ->check(CLI::Range(900.0, 1700.0));
  app.add_option("--radius", o.defaults.radius_mm,
                 "nominal rolling radius [mm] where the manifest gives none")
      ->capture_default_str()
      ->check(CLI::Range(100.0, 1500.0));
  app.add_option("--smoothing", o.defaults.smoothing_mm,
                 "profile smoothing wavelength [mm] (default: the single run's rule)")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--rtol", o.defaults.rtol, "relative tolerance of the CVODE orbits")
      ->capture_default_str()
      ->check(CLI::Range(1e-13, 1e-3));
  app.add_option("--window", o.window_m, "moving-mean window along the line [m]")
      ->capture_default_str()
      ->check(CLI::Range(1e-3, 1e7));
  app.add_option("--limits", o.limits_file,
                 "speed-band limit table of the moving mean (CSV: up_to_kmh, limit) replacing "
                 "the in-service defaults")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-plots", o.no_plots, "CSV and JSON only");
  app.add_flag("--quiet,-q", o.quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
    if (o.manifest.empty() && o.wheels_glob.empty())
      throw CLI::RequiredError("--manifest (or --wheels and --rails)");
    if (!shard.empty()) o.shard = parse_shard(shard);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::cerr << "wheelset-kin batch: " << e.what() << "\nRun with --help for more information.\n";
    return 2;
  }
  o.pairing = pairing == "zip" ? Pairing::kZip : Pairing::kCross;
  o.exact_3d = analyses != "en15302";
  o.en15302 = analyses != "exact3d";
  return run_reporting_errors("batch", [&] {
    const BatchOutcome r = run_batch(o, !o.quiet && isatty(fileno(stderr)));
    if (!o.quiet)
      fmt::print(
          "wheelset-kin batch: {} pairs{} in {:.1f} s ({} computed, {} kept from the "
          "earlier run); {} failed{} -> {}\n",
          r.pairs, o.shard.whole() ? "" : " (shard " + shard_text(o.shard) + ")", r.seconds,
          r.computed, r.resumed, r.failed, r.failed ? " (status error in summary.csv)" : "",
          o.out_dir);
    return o.strict && r.failed > 0 ? 1 : 0;
  });
}

int run_merge_command(int argc, char** argv) {
  std::vector<std::string> inputs;
  std::string out_dir;
  bool no_plots = false, quiet = false, force_replace = false;
  CLI::App app{
      "wheelset-kin merge: joins the folders of a batch's shards (--shard K/N) into one batch\n"
      "folder: the rows in the manifest's order, the line analysis and the figures.",
      "wheelset-kin merge"};
  app.add_option("folders", inputs, "the shards' batch folders")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--out", out_dir, "the merged folder (created, or an earlier merge replaced)")
      ->required();
  app.add_flag("--force-replace", force_replace,
               "move a folder that is not a wheelset-kin result aside instead of refusing it");
  app.add_flag("--no-plots", no_plots, "CSV and JSON only");
  app.add_flag("--quiet,-q", quiet, "print nothing but errors");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return run_reporting_errors("merge", [&]() -> int {
    nlohmann::json first;
    std::map<std::size_t, nlohmann::json> by_index;
    std::set<std::string> shards;
    for (const auto& input : inputs) {
      const nlohmann::json info = read_batch_info(input);
      if (info.is_null())
        throw InputError(
            fmt::format("{}: no batch.json: not the folder of a wheelset-kin batch", input));
      if (first.is_null()) first = info;
      if (info.value("source_hash", "") != first.value("source_hash", ""))
        throw InputError(fmt::format(
            "{}: a shard of another batch (other pairs or settings) than {}: merge only the "
            "shards of one batch",
            input, inputs.front()));
      const std::string shard = info.value("shard", ""), first_shard = first.value("shard", "");
      if (shard.substr(shard.find('/') + 1) != first_shard.substr(first_shard.find('/') + 1))
        throw InputError(fmt::format(
            "{}: shard {} of a batch split into {} parts, but {} is shard {}: merge the shards "
            "of one split",
            input, shard, shard.substr(shard.find('/') + 1), inputs.front(), first_shard));
      if (!shards.insert(info.value("shard", "")).second)
        throw InputError(
            fmt::format("{}: shard {} is given twice", input, info.value("shard", "")));
      for (auto& r : read_rows(fs::path(input) / "summary.jsonl"))
        by_index.emplace(r.value("index", std::size_t{0}), std::move(r));
    }
    const std::size_t total = first.value("pairs_total", std::size_t{0});
    std::vector<nlohmann::json> rows;
    std::vector<std::size_t> missing;
    for (std::size_t i = 0; i < total; ++i) {
      const auto it = by_index.find(i);
      if (it == by_index.end())
        missing.push_back(i);
      else
        rows.push_back(it->second);
    }
    std::optional<CrossGrid> grid;
    if (first.contains("grid"))
      grid = CrossGrid{first["grid"]["wheels"].get<std::vector<std::string>>(),
                       first["grid"]["rails"].get<std::vector<std::string>>()};
    const ConicityLimits limits = limits_from_json(first["limits"]);
    nlohmann::json info = first;
    info["shard"] = "merged";
    info["merged_from"] = inputs;
    info["pairs_in_shard"] = rows.size();
    write_result_folder(out_dir, force_replace, "batch", [&](const fs::path& partial) {
      write_file_atomically(partial / "batch.json", info.dump(2) + "\n");
      write_batch_summaries(partial, rows, first.value("window_m", 100.0), limits, grid, no_plots);
    });
    const std::size_t failed = count_failed(rows);
    if (!quiet)
      fmt::print("wheelset-kin merge: {} of {} pairs from {} folder(s); {} failed -> {}\n",
                 rows.size(), total, inputs.size(), failed, out_dir);
    if (!missing.empty()) {
      std::string list;
      for (std::size_t k = 0; k < missing.size() && k < 8; ++k)
        list += (k ? ", " : "") + std::to_string(missing[k] + 1);
      std::cerr << fmt::format(
          "wheelset-kin merge: {} pair(s) missing (pair numbers {}{} in the manifest's order): run "
          "their shards (with "
          "--resume if interrupted) and merge again\n",
          missing.size(), list, missing.size() > 8 ? ", ..." : "");
      return 1;
    }
    return 0;
  });
}

}  // namespace wheelset::cli
