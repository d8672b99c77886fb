// tests/support/cli_runner.hpp — runs the wheelset-kin executable (WHEELSET_CLI, set by the
// test target) through the shell for the end-to-end tests: its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace wheelset::test_support {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs `prefix WHEELSET_CLI args` (prefix: e.g. environment settings, may be empty); stderr goes
// through a temporary file, unique per process and call (ctest runs test cases in parallel
// processes).
inline CliRun run_cli(const std::string& args, const std::string& prefix = "") {
  static int calls = 0;
  const auto err_file =
      std::filesystem::temp_directory_path() /
      ("wheelset_cli_stderr_" + std::to_string(getpid()) + "_" + std::to_string(++calls) + ".txt");
  const std::string command = (prefix.empty() ? "" : prefix + " ") + std::string(WHEELSET_CLI) +
                              " " + args + " 2>" + err_file.string();
  CliRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.out += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  {
    std::ifstream err(err_file, std::ios::binary);
    r.err.assign(std::istreambuf_iterator<char>(err), {});
  }
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace wheelset::test_support
