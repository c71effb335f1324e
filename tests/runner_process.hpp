// Helpers of the runner's end-to-end tests (test_runner): the runner as a child process.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace strand_test {

// `runner ARGS` with its output discarded; its exit code (-1 if it did not exit).
inline int run_runner(const std::string& args) {
  const std::string cmd = std::string(STRAND_RUNNER) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace strand_test
