// The bad-input corpus: each case of bad_inputs/cases.tsv runs the real runner and must exit
// with its code and print exactly one line, "error: ...", containing the expected text.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Outcome {
  int code;
  std::string err;
};

// Each case writes (if it gets that far) into a folder of its own, unless it names one.
Outcome run(const std::string& name, const std::string& args) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("strand-corpus-" + name);
  std::filesystem::remove_all(dir);
  const std::string output = args.find("--output") == std::string::npos ? " --output " + dir.string() : "";
  const std::string cmd = std::string("cd " STRAND_TEST_DIR "/bad_inputs && STRAND_PLUGIN_PATH= ") + STRAND_RUNNER +
                          " " + args + output + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

}  // namespace

TEST_SUITE("corpus") {
  TEST_CASE("every bad input gives its one-line error and exit code") {
    std::ifstream in(STRAND_TEST_DIR "/bad_inputs/cases.tsv");
    REQUIRE(in);
    std::string line;
    int cases = 0;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const auto f = split(line, '\t');
      REQUIRE(f.size() == 4);
      const std::string& name = f[0];
      const int expected_code = std::stoi(f[1]);
      const std::string& expected = f[2];
      const std::string& args = f[3];
      CAPTURE(name);
      CAPTURE(args);
      const Outcome o = run(name, args);
      CAPTURE(o.err);
      CHECK(o.code == expected_code);
      CHECK(o.err.rfind("error: ", 0) == 0);
      CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
      CHECK(o.err.find(expected) != std::string::npos);
      ++cases;
    }
    CHECK(cases >= 20);
  }
}
