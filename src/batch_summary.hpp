// The summaries of a batch folder, from its rows (the JSON objects of summary.jsonl): the CSV
// table, the line analysis (the moving mean of tan γe along the chainage against a speed-band
// limit table) and the figures. Shared by `batch` (at its end) and `merge`.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch_manifest.hpp"
#include "wheelset/en15302/tsi.hpp"

namespace wheelset::cli {

inline constexpr const char* kBatchRowSchema = "wheelset-kin-batch-row/1";
inline constexpr const char* kBatchSchema = "wheelset-kin-batch/1";

// The amplitudes of a row's conicity table [mm].
inline const std::vector<double> kBatchAmplitudesMm = {1, 2, 3, 4, 5, 6};

// The in-service speed-band limits of the moving mean of tan γe along a line (infrastructure
// practice for track in service, as issue 17 gives them): none up to 60 km/h, 0.40 to 120,
// 0.35 to 160, 0.30 to 230, 0.25 above.
ConicityLimits in_service_limits();

// tan γe at 3 mm of a row: the EN 15302 nonlinear value, else the exact 3D one (exact3d only);
// nothing for an error row or a missing value.
std::optional<double> row_conicity_3mm(const nlohmann::json& row);

// summary.csv: a header line and one line per row (numbers in full precision; warnings joined).
std::string summary_csv_header();
std::string summary_csv_line(const nlohmann::json& row);

// The line analysis of the rows with a chainage_m and a tan γe at 3 mm.
struct LinePoint {
  double chainage_m = 0.0;
  std::string id;
  double conicity = 0.0;     // tan γe at 3 mm of the pair
  double moving_mean = 0.0;  // over the pairs within ± window/2
  std::size_t in_window = 0;
  double permissible_kmh = 0.0;  // the highest speed of the bands whose limit the mean meets
};
struct Exceedance {
  double up_to_kmh = 0.0, limit = 0.0;  // the band and its limit
  double from_m = 0.0, to_m = 0.0;      // chainage of the first and last point above the limit
  double max_mean = 0.0;
  std::size_t points = 0;
};
struct LineAnalysis {
  std::vector<LinePoint> points;  // increasing chainage
  std::vector<Exceedance> exceedances;
  double window_m = 100.0;
};
LineAnalysis line_analysis(const std::vector<nlohmann::json>& rows, double window_m,
                           const ConicityLimits& limits);

// The limit table as JSON (kept in batch.json, so that merge applies the same one) and back.
nlohmann::json limits_json(const ConicityLimits& limits);
ConicityLimits limits_from_json(const nlohmann::json& j);

// Writes into dir, each file complete or not at all: summary.jsonl and summary.csv (rows in
// manifest order), line.csv and exceedances.csv (with chainages), conicity_matrix.csv (cross
// pairings) and, unless no_plots, the figures: the distribution of tan γe at 3 mm, tan γe against
// mileage and against chainage (with the moving mean and the limits), the wheel × rail heat map.
// Returns the names of the files written.
std::vector<std::string> write_batch_summaries(const std::filesystem::path& dir,
                                               std::vector<nlohmann::json> rows, double window_m,
                                               const ConicityLimits& limits,
                                               const std::optional<CrossGrid>& grid, bool no_plots);

// A file written through a temporary beside it and renamed into place.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace wheelset::cli
