// The pairs of a batch: read from a manifest CSV, or every wheel with every rail of two file
// patterns; a cluster task's share of them (--shard K/N). Errors are InputError naming the file,
// the line and the column, and saying what to do.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace wheelset::cli {

// The single run's options that a manifest column may set per pair.
struct PairDefaults {
  double gauge_mm = 1435.0;
  double inclination = 40.0;  // 1:N; 0: the rail file is already inclined
  double flange_back_mm = 1360.0;
  double radius_mm = 460.0;
  double smoothing_mm = -1.0;  // < 0: the single run's rule
  double rtol = 1e-10;
};

struct BatchPair {
  std::size_t index = 0;  // position in the manifest (or the pairing), from 0
  std::string id;
  std::string wheel, rail;              // paths; a manifest's relative paths from its folder
  std::string wheel_right, rail_right;  // empty: as the left side
  double gauge_mm = 1435.0, inclination = 40.0, flange_back_mm = 1360.0, radius_mm = 460.0;
  std::optional<double> chainage_m, mileage_km;
  int line = 0;  // manifest line; 0 for a pairing of --wheels and --rails
};

// Reads the manifest. Columns (a header line, any order, case-insensitive): wheel, rail
// (required); id, gauge, inclination, flange_back, radius (mm, 1:N), wheel_right, rail_right,
// chainage_m, mileage_km (optional). Fields may be quoted ("a, b.csv"); '#' starts a comment line;
// blank lines are skipped. An empty id is the file names' stems ("WHEEL@RAIL"). Unknown columns,
// a missing required value, a value that is not a number or out of range, and duplicate ids are
// errors with their line.
std::vector<BatchPair> read_batch_manifest(const std::string& file, const PairDefaults& defaults);

enum class Pairing { kCross, kZip };

// The pairs of two file patterns (shell globs, sorted): every wheel with every rail (kCross, ids
// "WHEEL@RAIL"), or the i-th wheel with the i-th rail (kZip, ids the wheels' stems). No match, or
// patterns of different counts for kZip, are errors.
std::vector<BatchPair> pair_files(const std::string& wheels_glob, const std::string& rails_glob,
                                  Pairing pairing, const PairDefaults& defaults);

// A task's share: the pairs whose index i has i mod count == index − 1.
struct Shard {
  std::size_t index = 1, count = 1;
  bool whole() const { return count == 1; }
};
// "K/N" with 1 <= K <= N; anything else is an InputError that says so.
Shard parse_shard(const std::string& text);
std::vector<BatchPair> shard_pairs(const std::vector<BatchPair>& pairs, const Shard& shard);

// The pairs of a cross pairing: every wheel with every rail, each once (for the heat map).
struct CrossGrid {
  std::vector<std::string> wheels, rails;  // in order of first appearance
};
std::optional<CrossGrid> cross_grid(const std::vector<BatchPair>& pairs);

// A hash (FNV-1a, hex) of every pair's files and settings and of `settings`: the identity of a
// batch, kept in its folder, so that --resume and merge refuse folders of another batch.
std::string pairs_hash(const std::vector<BatchPair>& pairs, const std::string& settings);

}  // namespace wheelset::cli
