// The safety rules of --out (src/result_folder.hpp): which existing folder is replaced, which is
// refused or moved aside, that no file that is not ours is ever lost (a property test over random
// folder trees), and that the swap is crash-safe (the process killed at every stage through the
// WHEELSET_KIN_TEST_CRASH_AT hook). In-process, plus end-to-end runs of the CLI.
#include "result_folder.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "../support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using wheelset::cli::check_replaceable;
using wheelset::cli::classify_existing_folder;
using wheelset::cli::Expected;
using wheelset::cli::FolderState;
using wheelset::cli::kManifestName;
using wheelset::cli::make_partial_folder;
using wheelset::cli::Manifest;
using wheelset::cli::OutputError;
using wheelset::cli::protected_folder_reason;
using wheelset::cli::read_manifest;
using wheelset::cli::replace_atomically;
using wheelset::cli::resolve_output_path;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// Every file under dir (links not followed) → its content ("->target" for a link).
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  if (!fs::exists(fs::symlink_status(dir))) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = e.path().lexically_relative(dir).generic_string();
    if (e.is_symlink())
      out[rel] = "->" + fs::read_symlink(e.path()).string();
    else if (e.is_regular_file())
      out[rel] = slurp(e.path());
    else if (e.is_directory())
      out[rel + "/"] = "";
  }
  return out;
}

// A result written the way write_output_folder does: files into a partial folder, then swapped
// in. Returns the files written (without the manifest).
std::map<std::string, std::string> write_result(const fs::path& final_dir,
                                                const std::map<std::string, std::string>& files,
                                                bool force = false) {
  const fs::path partial = make_partial_folder(final_dir);
  for (const auto& [name, text] : files) spit(partial / name, text);
  Manifest m;
  m.version = "test";
  try {
    replace_atomically(partial, final_dir, m, force);
  } catch (...) {
    fs::remove_all(partial);
    throw;
  }
  return files;
}

const std::map<std::string, std::string> kOld = {
    {"results.json", "{\"run\": 1}\n"}, {"conicity.csv", "a,b\n1,2\n"}, {"profiles.png", "PNG1"}};
const std::map<std::string, std::string> kNew = {{"results.json", "{\"run\": 2, \"more\": 1}\n"},
                                                 {"conicity.csv", "a,b\n1,2\n3,4\n"},
                                                 {"backbone.csv", "x\n"}};

// The folder holds exactly this result and its manifest.
::testing::AssertionResult holds_result(const fs::path& dir,
                                        const std::map<std::string, std::string>& files) {
  auto t = tree(dir);
  std::erase_if(t, [](const auto& e) { return e.first.ends_with('/'); });  // folders
  if (t.erase(std::string(kManifestName)) != 1)
    return ::testing::AssertionFailure() << dir << " has no manifest";
  if (t != files) return ::testing::AssertionFailure() << dir << " holds other files";
  if (classify_existing_folder(dir).state != FolderState::kOurs)
    return ::testing::AssertionFailure() << dir << " is not recognised as ours";
  return ::testing::AssertionSuccess();
}

class OutputFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wheelset_outfolder_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    dir_ = fs::canonical(dir_);
    cwd_ = fs::current_path();
  }
  void TearDown() override {
    fs::current_path(cwd_);
    fs::remove_all(dir_);
  }
  // The message of check_replaceable, or "" if it accepts.
  static std::string refusal(const fs::path& out, bool force = false) {
    try {
      check_replaceable(out.string(), force);
    } catch (const OutputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_, cwd_;
};

// ---------------------------------------------------------------------------------------------
// Recognising our own result.

TEST_F(OutputFolder, ManifestListsEveryFileWithItsSize) {
  const auto out = dir_ / "out";
  write_result(out, {{"results.json", "{}\n"}, {"sub/t.csv", "12345"}});
  EXPECT_TRUE(holds_result(out, {{"results.json", "{}\n"}, {"sub/t.csv", "12345"}}));
  std::string why;
  const auto m = read_manifest(out, &why);
  ASSERT_TRUE(m) << why;
  EXPECT_EQ(m->schema, "wheelset-kin-output/1");
  EXPECT_EQ(m->kind, "single");
  EXPECT_EQ(m->version, "test");
  ASSERT_EQ(m->files.size(), 2u);
  EXPECT_EQ(m->files[0].path, "results.json");
  EXPECT_EQ(m->files[0].size, 3u);
  EXPECT_EQ(m->files[1].path, "sub/t.csv");
  EXPECT_EQ(m->files[1].size, 5u);
  // Nothing else beside it.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(OutputFolder, AbsentEmptyAndOurs) {
  EXPECT_EQ(classify_existing_folder(dir_ / "none").state, FolderState::kAbsent);
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(classify_existing_folder(dir_ / "empty").state, FolderState::kEmpty);
  write_result(dir_ / "ours", kOld);
  EXPECT_EQ(classify_existing_folder(dir_ / "ours").state, FolderState::kOurs);
  spit(dir_ / "file", "x");
  EXPECT_EQ(classify_existing_folder(dir_ / "file").state, FolderState::kNotAFolder);
  EXPECT_EQ(refusal(dir_ / "none"), "");
  EXPECT_EQ(refusal(dir_ / "empty"), "");
  EXPECT_EQ(refusal(dir_ / "ours"), "");
  EXPECT_NE(refusal(dir_ / "file").find("is not a folder"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "file", true).find("is not a folder"), std::string::npos);
}

struct ForeignCase {
  const char* name;
  void (*make)(const fs::path& out);
  const char* first_foreign;  // relative to out
  const char* problem;        // part of the message
};

const ForeignCase kForeignCases[] = {
    {"foreign file", [](const fs::path& out) { spit(out / "notes.txt", "mine"); }, "notes.txt",
     "no .wheelset-kin-output.json manifest"},
    {"foreign results.json",
     [](const fs::path& out) {
       spit(out / "results.json", "{}");
       spit(out / "important.txt", "keep");
     },
     "important.txt", "has a results.json but no"},
    {"added file",
     [](const fs::path& out) {
       write_result(out, kOld);
       spit(out / "my_notes.txt", "mine");
     },
     "my_notes.txt", "was not written by wheelset-kin"},
    {"subfolder",
     [](const fs::path& out) {
       write_result(out, kOld);
       fs::create_directories(out / "analysis");
     },
     "analysis", "subfolder wheelset-kin did not write"},
    {"file in a subfolder",
     [](const fs::path& out) {
       write_result(out, {{"a/t.csv", "1"}});
       spit(out / "a/extra.csv", "2");
     },
     "a/extra.csv", "was not written by wheelset-kin"},
    {"changed size",
     [](const fs::path& out) {
       write_result(out, kOld);
       std::ofstream(out / "conicity.csv", std::ios::app) << "my row\n";
     },
     "conicity.csv", "has 15 bytes and the manifest records 8"},
    {"missing file",
     [](const fs::path& out) {
       write_result(out, kOld);
       fs::remove(out / "profiles.png");
     },
     "profiles.png", "listed in the manifest but missing"},
    {"symbolic link inside",
     [](const fs::path& out) {
       write_result(out, kOld);
       fs::create_symlink("/etc/hostname", out / "link");
     },
     "link", "was not written by wheelset-kin"},
    {"broken manifest",
     [](const fs::path& out) {
       write_result(out, kOld);
       spit(out / std::string(kManifestName), "{\"schema\": 3");
     },
     ".wheelset-kin-output.json", "is not a valid manifest"},
    {"manifest pointing outside",
     [](const fs::path& out) {
       spit(out / std::string(kManifestName),
            R"({"schema":"wheelset-kin-output/1","version":"x","kind":"single",)"
            R"("source_hash":"","files":[{"path":"../victim.txt","size":4}]})");
     },
     ".wheelset-kin-output.json", "invalid path"},
};

TEST_F(OutputFolder, EveryForeignCaseIsRefusedNamingTheFirstForeignFile) {
  for (const auto& c : kForeignCases) {
    SCOPED_TRACE(c.name);
    const fs::path out = dir_ / "out";
    fs::remove_all(out);
    fs::create_directories(out);
    c.make(out);
    const auto before = tree(out);
    const auto check = classify_existing_folder(out);
    EXPECT_EQ(check.state, FolderState::kForeign);
    EXPECT_EQ(check.first_foreign, out / c.first_foreign);
    const std::string message = refusal(out);
    EXPECT_NE(message.find((out / c.first_foreign).string()), std::string::npos) << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << message;
    EXPECT_NE(message.find("--force-replace"), std::string::npos) << message;
    EXPECT_NE(message.find("Choose another folder"), std::string::npos) << message;
    // Refused again at the swap (the folder may change during the computation).
    EXPECT_THROW(write_result(out, kNew), OutputError);
    EXPECT_EQ(tree(out), before);
    // --force-replace moves it aside whole and puts the new result in.
    EXPECT_EQ(refusal(out, true), "");
    write_result(out, kNew, true);
    EXPECT_TRUE(holds_result(out, kNew));
    std::vector<fs::path> aside;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().starts_with("out.old-")) aside.push_back(e.path());
    ASSERT_EQ(aside.size(), 1u);
    EXPECT_EQ(tree(aside[0]), before);
    fs::remove_all(aside[0]);
    // Nothing else left beside it (no hidden folders).
    EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  }
}

TEST_F(OutputFolder, BatchManifestsAreRecognisedByKindAndSource) {
  const fs::path out = dir_ / "batch";
  const fs::path partial = make_partial_folder(out);
  spit(partial / "case1/results.json", "{}");
  Manifest m;
  m.kind = "batch";
  m.source_hash = "abc123";
  replace_atomically(partial, out, m, false);
  EXPECT_EQ(classify_existing_folder(out, {"batch", "abc123"}).state, FolderState::kOurs);
  const auto other = classify_existing_folder(out, {"batch", "def456"});
  EXPECT_EQ(other.state, FolderState::kForeign);
  EXPECT_NE(other.problem.find("another batch manifest"), std::string::npos);
  // A single run does not replace a batch folder, nor a batch run a single result.
  EXPECT_EQ(classify_existing_folder(out).state, FolderState::kForeign);
  write_result(dir_ / "single", kOld);
  EXPECT_EQ(classify_existing_folder(dir_ / "single", {"batch", "abc123"}).state,
            FolderState::kForeign);
}

// ---------------------------------------------------------------------------------------------
// Folders that are never replaced.

TEST_F(OutputFolder, NeverTheCurrentDirectoryItsParentsHomeOrRoot) {
  const fs::path work = dir_ / "project" / "work";
  write_result(work, kOld);  // even when it holds a result of ours
  fs::current_path(work);
  for (const char* given : {".", "./", "..", "../..", "/"}) {
    const std::string message = refusal(given, true);
    EXPECT_NE(message.find("never replaces"), std::string::npos) << given << ": " << message;
  }
  EXPECT_NE(refusal(".").find("the current directory"), std::string::npos);
  EXPECT_NE(refusal("..").find("a parent of the current directory"), std::string::npos);
  EXPECT_NE(refusal("/").find("the file-system root"), std::string::npos);
  EXPECT_EQ(refusal("result"), "");  // a new folder inside is fine
  // The home directory.
  const char* old_home = std::getenv("HOME");
  const std::string saved = old_home ? old_home : "";
  const fs::path home = dir_ / "home";
  write_result(home, kOld);
  setenv("HOME", home.c_str(), 1);
  EXPECT_NE(refusal(home, true).find("the home directory"), std::string::npos);
  // Symbolic links to any of them.
  fs::create_symlink(work, dir_ / "to_cwd");
  fs::create_symlink(home, dir_ / "to_home");
  fs::create_symlink("/", dir_ / "to_root");
  fs::create_symlink(dir_ / "project", dir_ / "to_parent");
  EXPECT_EQ(resolve_output_path((dir_ / "to_cwd").string()), work);
  EXPECT_NE(refusal(dir_ / "to_cwd", true).find("the current directory"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "to_home", true).find("the home directory"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "to_root", true).find("the file-system root"), std::string::npos);
  EXPECT_NE(refusal(dir_ / "to_parent", true).find("a parent of the current directory"),
            std::string::npos);
  EXPECT_TRUE(protected_folder_reason(fs::path("/")));
  // And at the swap too.
  EXPECT_THROW(write_result(work, kNew, true), OutputError);
  EXPECT_THROW(write_result(home, kNew, true), OutputError);
  if (old_home)
    setenv("HOME", saved.c_str(), 1);
  else
    unsetenv("HOME");
  EXPECT_TRUE(holds_result(work, kOld));
  EXPECT_TRUE(holds_result(home, kOld));
}

TEST_F(OutputFolder, ALinkToAResultReplacesTheTargetAndKeepsTheLink) {
  write_result(dir_ / "real", kOld);
  fs::create_symlink(dir_ / "real", dir_ / "link");
  write_result(resolve_output_path((dir_ / "link").string()), kNew);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link"));
  EXPECT_TRUE(holds_result(dir_ / "real", kNew));
  fs::create_symlink(dir_ / "nowhere", dir_ / "dangling");
  EXPECT_NE(refusal(dir_ / "dangling", true).find("symbolic link"), std::string::npos);
}

TEST_F(OutputFolder, ReplacingDeletesOnlyWhatTheManifestLists) {
  const fs::path out = dir_ / "out";
  write_result(out, kOld);
  write_result(out, kNew);
  EXPECT_TRUE(holds_result(out, kNew));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// ---------------------------------------------------------------------------------------------
// Property: over random folder trees, with or without --force-replace, every file that is not
// ours survives with its content; a result of ours is replaced by the new one.

TEST_F(OutputFolder, PropertyNoForeignFileIsEverLost) {
  std::mt19937 rng(20261217);
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  const char* names[] = {"results.json", "conicity.csv", "a.txt", "b.png", "keep.txt", "notes"};
  auto random_name = [&] { return std::string(names[pick(6)]) + (pick(3) == 0 ? "2" : ""); };
  int refused = 0, replaced = 0, moved = 0;
  for (int round = 0; round < 300; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const fs::path base = dir_ / ("r" + std::to_string(round));
    const fs::path out = base / "out";
    fs::create_directories(base);
    // Ours: a random earlier result, or none.
    std::map<std::string, std::string> ours;
    if (pick(3) != 0) {
      for (int i = 0, n = 1 + pick(5); i < n; ++i)
        ours[(pick(4) == 0 ? "sub/" : "") + random_name()] = std::string(pick(20), 'o');
      write_result(out, ours);
    }
    // Then the user's changes: added files and folders, grown or removed files of ours.
    std::map<std::string, std::string> foreign;  // path (relative to out) → content
    const int changes = pick(4);
    bool changed = false;
    for (int i = 0; i < changes; ++i) {
      const int what = pick(5);
      if (what == 0 || ours.empty()) {
        changed = true;
        std::string path =
            (pick(3) == 0 ? "dir" + std::to_string(pick(3)) + "/" : "") + random_name();
        if (ours.contains(path)) path += ".user";
        const std::string text = "user " + std::to_string(round) + " " + path;
        spit(out / path, text);
        foreign[path] = text;
      } else if (what == 1) {
        changed = true;
        fs::create_directories(out / ("empty" + std::to_string(pick(3))));
      } else if (what == 2 || what == 3) {
        auto it = std::next(ours.begin(), pick(static_cast<int>(ours.size())));
        if (!fs::exists(out / it->first)) continue;
        changed = true;
        std::ofstream(out / it->first, std::ios::app) << "edited";
        foreign[it->first] = slurp(out / it->first);  // no longer ours
      } else {
        auto it = std::next(ours.begin(), pick(static_cast<int>(ours.size())));
        if (foreign.contains(it->first)) continue;  // the user's own edit: kept
        if (fs::remove(out / it->first)) changed = true;
      }
    }
    for (const auto& [path, text] : foreign) ours.erase(path);
    // Foreign exactly when the user changed something (a result of ours or nothing otherwise).
    const auto before = tree(out);
    EXPECT_EQ(classify_existing_folder(out).state == FolderState::kForeign, changed);
    const bool force = pick(2) == 0;
    std::map<std::string, std::string> fresh = {{"results.json", "new " + std::to_string(round)}};
    if (pick(2) == 0) fresh["sub/t.csv"] = "t";
    bool ok = true;
    try {
      check_replaceable(out.string(), force);
      write_result(out, fresh, force);
    } catch (const OutputError&) {
      ok = false;
    }
    // Where the user's files must be now: in place, or in the folder moved aside.
    fs::path aside;
    for (const auto& e : fs::directory_iterator(base))
      if (e.path().filename().string().starts_with("out.old-")) aside = e.path();
    const fs::path home = aside.empty() ? out : aside;
    for (const auto& [path, text] : foreign) {
      ASSERT_TRUE(fs::exists(home / path)) << path;
      EXPECT_EQ(slurp(home / path), text) << path;
    }
    if (ok) {
      EXPECT_TRUE(!changed || force);
      EXPECT_TRUE(holds_result(out, fresh));
      EXPECT_EQ(aside.empty(), !changed);  // ours: replaced; the user's: moved aside whole
      if (!aside.empty()) {
        EXPECT_EQ(tree(aside), before);
      }
      (aside.empty() ? replaced : moved) += 1;
    } else {
      EXPECT_TRUE(changed && !force);
      EXPECT_EQ(tree(out), before);  // refused: not touched at all
      ++refused;
    }
    // No hidden folder is left behind.
    for (const auto& e : fs::directory_iterator(base))
      EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
    fs::remove_all(base);
  }
  // The generator reaches every outcome.
  EXPECT_GT(refused, 20);
  EXPECT_GT(replaced, 20);
  EXPECT_GT(moved, 20);
}

// ---------------------------------------------------------------------------------------------
// Crash safety: the process killed at every stage leaves the old result or the new one complete
// (never neither, never a mix) and every file of the user's.

struct CrashCase {
  const char* stage;
  bool new_in_place;  // when killed there, DIR holds the new result (else the old one)
};
const CrashCase kCrashStages[] = {
    {"written", false}, {"manifest", false}, {"swapped", true}, {"removing", true}};

// Runs write_result in a child process that dies at stage; returns its exit code.
int crash_at(const char* stage, const fs::path& out, bool force) {
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("WHEELSET_KIN_TEST_CRASH_AT", stage, 1);
    try {
      write_result(out, kNew, force);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(OutputFolder, CrashAtEveryStageLeavesOldOrNewComplete) {
  for (const auto& c : kCrashStages) {
    SCOPED_TRACE(c.stage);
    // Replacing an earlier result.
    const fs::path out = dir_ / "out";
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    write_result(out, kOld);
    EXPECT_EQ(crash_at(c.stage, out, false), 99);
    EXPECT_TRUE(holds_result(out, c.new_in_place ? kNew : kOld));
    // The next run cleans up nothing of the user's and replaces it normally.
    write_result(out, kNew);
    EXPECT_TRUE(holds_result(out, kNew));
    // Writing a new folder: nothing there yet, or the complete new result.
    const fs::path fresh = dir_ / "fresh";
    const int code = crash_at(c.stage, fresh, false);
    if (std::string(c.stage) == "removing") {
      EXPECT_EQ(code, 0);  // nothing to remove: the run completes
      EXPECT_TRUE(holds_result(fresh, kNew));
    } else {
      EXPECT_EQ(code, 99);
      if (c.new_in_place)
        EXPECT_TRUE(holds_result(fresh, kNew));
      else
        EXPECT_FALSE(fs::exists(fresh));
    }
  }
}

TEST_F(OutputFolder, CrashWithForceReplaceKeepsTheUsersFiles) {
  for (const char* stage : {"written", "manifest", "aside", "swapped"}) {
    SCOPED_TRACE(stage);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path out = dir_ / "out";
    spit(out / "important.txt", "keep");
    spit(out / "results.json", "{}");
    const auto before = tree(out);
    EXPECT_EQ(crash_at(stage, out, true), 99);
    fs::path aside;
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().starts_with("out.old-")) aside = e.path();
    if (aside.empty()) {
      EXPECT_EQ(tree(out), before);  // killed before the move
    } else {
      EXPECT_EQ(tree(aside), before);
      if (std::string(stage) == "swapped") {
        EXPECT_TRUE(holds_result(out, kNew));
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// End to end: the CLI refuses before the computation, with exit 1 and a message naming the file.

using wheelset::test_support::CliRun;
using wheelset::test_support::run_cli;

const std::string kRun = "--profile " + std::string(WHEELSET_PROFILE_DIR) + "/S1002.csv --rail " +
                         std::string(WHEELSET_PROFILE_DIR) + "/UIC60.csv --no-plots -q";

TEST_F(OutputFolder, CliRefusesTheIssuesFolders) {
  // A folder with another program's results.json and the user's important.txt.
  const fs::path out = dir_ / "project";
  spit(out / "results.json", "{}");
  spit(out / "important.txt", "my notes");
  CliRun r = run_cli(kRun + " --amplitudes 1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((out / "important.txt").string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force-replace"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "important.txt"), "my notes");
  EXPECT_EQ(slurp(out / "results.json"), "{}");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  // --out . in a working folder with a results.json, a keep.txt and a subfolder.
  spit(dir_ / "work/results.json", "{}");
  spit(dir_ / "work/keep.txt", "keep");
  spit(dir_ / "work/sub/x.txt", "x");
  const auto before = tree(dir_ / "work");
  for (const char* given : {".", "..", "/"}) {
    r = run_cli(kRun + " --amplitudes 1 --force-replace --out " + given,
                "cd " + (dir_ / "work").string() + " &&");
    EXPECT_EQ(r.exit_code, 1) << given;
    EXPECT_NE(r.err.find("never replaces"), std::string::npos) << r.err;
  }
  r = run_cli(kRun + " --amplitudes 1 --force-replace --out " + (dir_ / "work").string(),
              "HOME=" + (dir_ / "work").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("the home directory"), std::string::npos) << r.err;
  EXPECT_EQ(tree(dir_ / "work"), before);
}

TEST_F(OutputFolder, CliReplacesItsOwnResultAndMovesOthersAsideWhenForced) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run_cli(kRun + " --amplitudes 1 --out " + out.string()).exit_code, 0);
  ASSERT_EQ(classify_existing_folder(out).state, FolderState::kOurs);
  CliRun r = run_cli(kRun + " --amplitudes 1 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(classify_existing_folder(out).state, FolderState::kOurs);
  // The user adds a file: refused, then moved aside with --force-replace.
  spit(out / "mine.txt", "mine");
  r = run_cli(kRun + " --amplitudes 1 --out " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find((out / "mine.txt").string()), std::string::npos) << r.err;
  r = run_cli(kRun + " --amplitudes 1 --force-replace --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(classify_existing_folder(out).state, FolderState::kOurs);
  fs::path aside;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().filename().string().starts_with("out.old-")) aside = e.path();
  ASSERT_FALSE(aside.empty());
  EXPECT_EQ(slurp(aside / "mine.txt"), "mine");
}

TEST_F(OutputFolder, CliKilledAtEveryStage) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run_cli(kRun + " --amplitudes 1 --out " + out.string()).exit_code, 0);
  const auto old_results = slurp(out / "results.json");
  for (const auto& c : kCrashStages) {
    SCOPED_TRACE(c.stage);
    // A different computation, so that old and new differ.
    const CliRun r = run_cli(kRun + " --amplitudes 2 --out " + out.string(),
                             std::string("WHEELSET_KIN_TEST_CRASH_AT=") + c.stage);
    EXPECT_EQ(r.exit_code, 99) << r.err;
    EXPECT_EQ(classify_existing_folder(out).state, FolderState::kOurs);
    EXPECT_EQ(fs::exists(out / "trajectory_lateral_2mm.csv"), c.new_in_place);
    EXPECT_EQ(fs::exists(out / "trajectory_lateral_1mm.csv"), !c.new_in_place);
    // Back to the old result for the next stage.
    ASSERT_EQ(run_cli(kRun + " --amplitudes 1 --out " + out.string()).exit_code, 0);
  }
}

}  // namespace
