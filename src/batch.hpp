// `wheelset-kin batch` and `wheelset-kin merge`: one run over many wheel/rail pairs (a fleet of
// measured wheels, the rails of a line). Each pair is a single run without what a summary row
// does not need (plots, Taylor, the smoothing check, the replicas); its row streams into
// DIR/summary.jsonl and DIR/summary.csv as it finishes. Pairs run on threads (--jobs), a share
// of them per task of a cluster's job array (--shard K/N), an interrupted batch is completed by
// --resume, and merge joins the shards' folders. At the end the summaries are rewritten in the
// manifest's order, with the line analysis (batch_summary.hpp) and the figures.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis.hpp"
#include "batch_manifest.hpp"
#include "wheelset/en15302/tsi.hpp"

namespace wheelset::cli {

struct BatchOptions {
  std::string manifest;                 // --manifest pairs.csv, or:
  std::string wheels_glob, rails_glob;  // --wheels, --rails
  Pairing pairing = Pairing::kCross;    // --pairing
  PairDefaults defaults;                // the single run's options for columns left out
  std::string out_dir;
  int jobs = 0;  // 0: all cores
  Shard shard;
  bool resume = false;
  // --analyses: all (the default, EN 15302 and exact 3D), en15302 or exact3d.
  bool exact_3d = true;
  bool en15302 = true;
  bool strict = false;  // any failed pair: exit 1
  bool detail = false;  // each pair's single-run results.json in DIR/pairs/ID/
  bool no_plots = false, quiet = false;
  double window_m = 100.0;  // moving mean along the line (chainage_m)
  std::string limits_file;  // a speed-band limit table replacing the in-service defaults
};

// The settings that make two batches the same computation (the row content depends on them):
// part of the source hash, so --resume refuses a folder of other settings.
std::string batch_settings_text(const BatchOptions& options);

// The options of the single run of a pair (batch settings, the pair's own columns), and the
// pair's row computed from them. A bad file or a failed computation gives a row with status
// "error" and the message; nothing is thrown. With `detail`, the single run's JSON.
Options pair_options(const BatchPair& pair, const BatchOptions& options);
nlohmann::json batch_row(const BatchPair& pair, const BatchOptions& options,
                         nlohmann::json* detail = nullptr);
// The row of a single run's result (the part of batch_row after compute()).
nlohmann::json row_of_result(const BatchPair& pair, const Options& options, const Result& result);

struct BatchOutcome {
  std::size_t pairs = 0;     // in this shard
  std::size_t computed = 0;  // in this run
  std::size_t resumed = 0;   // kept from an earlier, interrupted run (--resume)
  std::size_t failed = 0;    // rows with status "error" (all of them, resumed included)
  double seconds = 0.0;
};

// Runs the batch into options.out_dir. Throws InputError (manifest, pairing, folder) before any
// pair runs; a pair's failure is its row.
BatchOutcome run_batch(const BatchOptions& options, bool show_progress);

int run_batch_command(int argc, char** argv);  // argv[0] is "batch"
int run_merge_command(int argc, char** argv);  // argv[0] is "merge"

}  // namespace wheelset::cli
