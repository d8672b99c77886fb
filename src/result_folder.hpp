// The safety rules of --out: which existing folder may be replaced, and the crash-safe swap.
//
// A folder written by wheelset-kin holds a manifest, written last, that lists every file of the
// folder with its size (kManifestName). An existing folder is replaced only when it holds that
// manifest, nothing but the files it lists and each of them with the recorded size; anything
// else is foreign and refused, or with --force-replace moved aside to DIR.old-<time> (nothing is
// deleted). The current directory, its parents, the home directory and the root are never
// replaced, nor a symbolic link to one of them. When an old result is replaced, only the files its
// manifest lists are deleted.
//
// Standard library only (with fmt and nlohmann_json in the .cpp), so it is tested in-process.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace wheelset::cli {

// A file or folder that cannot be written; the message names it and says what to do.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::string_view kManifestName = ".wheelset-kin-output.json";
inline constexpr std::string_view kManifestSchema = "wheelset-kin-output/1";

struct ManifestFile {
  std::string path;  // relative to the folder, '/' separated
  std::uintmax_t size = 0;
  bool operator==(const ManifestFile&) const = default;
};

struct Manifest {
  std::string schema{kManifestSchema};
  std::string version;              // of the wheelset-kin that wrote the folder
  std::string kind = "single";      // "single": one run's --out; "tsi", "map": those subcommands;
                                    // "batch": a batch folder
  std::string source_hash;          // "batch": hash of the batch manifest it runs; empty otherwise
  std::vector<ManifestFile> files;  // every file but the manifest, sorted by path
};

// Lists every regular file under dir (recursively, the manifest excepted) with its size. Throws
// OutputError on anything else than regular files and folders.
std::vector<ManifestFile> list_files(const std::filesystem::path& dir);

// Writes dir/kManifestName (through a temporary file renamed into place).
void write_manifest(const std::filesystem::path& dir, const Manifest& manifest);

// The manifest of dir; nullopt with *problem set when it is missing or not a valid manifest.
std::optional<Manifest> read_manifest(const std::filesystem::path& dir, std::string* problem);

// What an existing folder is expected to be: a single run's result, or (a future --resume) a
// batch of the batch manifest with this hash.
struct Expected {
  std::string kind = "single";
  std::string source_hash;  // compared when kind == "batch"
};

enum class FolderState {
  kAbsent,     // nothing there: created
  kEmpty,      // an empty folder: replaced (nothing is lost)
  kOurs,       // a result of ours, as its manifest says: replaced
  kForeign,    // anything else: refused (or moved aside with --force-replace)
  kNotAFolder  // a file, a dangling link, ...: refused
};

struct FolderCheck {
  FolderState state = FolderState::kAbsent;
  std::filesystem::path first_foreign;  // kForeign: the first entry that is not ours
  std::string problem;                  // kForeign, kNotAFolder: what is wrong with it
  std::optional<Manifest> manifest;     // kOurs: its manifest
};

// Classifies an existing (real, symlinks resolved) folder against the rules above. Entries are
// examined in sorted order, so first_foreign is deterministic.
FolderCheck classify_existing_folder(const std::filesystem::path& dir,
                                     const Expected& expected = {});

// The folder --out DIR names: absolute, normalised, symbolic links resolved.
std::filesystem::path resolve_output_path(const std::string& given);

// Why the (resolved) folder must never be replaced, or nullopt: the current directory, one of its
// parents, the home directory, one of its parents, or the root.
std::optional<std::string> protected_folder_reason(const std::filesystem::path& resolved);

// Throws OutputError unless --out `given` may receive a result (see the rules above); the
// message names the path and the first foreign file, and says what to do.
void check_replaceable(const std::string& given, bool force_replace, const Expected& expected = {});

// A new hidden folder beside final_dir (.<name>.partial-<pid>-<n>) to write the result into.
std::filesystem::path make_partial_folder(const std::filesystem::path& final_dir);

struct ReplaceOutcome {
  std::filesystem::path moved_aside;  // --force-replace: where the foreign folder went
  std::filesystem::path old_kept;     // an old result that changed during the run, kept here
};

// Writes partial's manifest (last), then puts partial in place of final_dir: the old result is
// swapped out atomically (renameat2 RENAME_EXCHANGE; two renames where the file system lacks it)
// and only then removed, file by file from its manifest. Checks final_dir again first, so a
// folder that became foreign during the computation is refused (or moved aside when forced).
ReplaceOutcome replace_atomically(const std::filesystem::path& partial,
                                  const std::filesystem::path& final_dir, Manifest manifest,
                                  bool force_replace);

// Test hook: when the environment variable WHEELSET_KIN_TEST_CRASH_AT equals stage, the process
// ends at once with _exit(99), as if killed there. Stages, in order: "written" (files written,
// no manifest yet), "manifest" (partial complete), "aside" (two-rename fallback only: the old
// result moved aside), "swapped" (new result in place, old not yet removed), "removing" (the
// first file of the old result removed); "batch-row" (batch.cpp: the first row of a batch
// streamed). Used by tests/cli/test_output_folder.cpp and test_batch.cpp only.
void crash_point(std::string_view stage);

}  // namespace wheelset::cli
