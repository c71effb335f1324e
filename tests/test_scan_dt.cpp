// runner scan-dt end to end: the accuracy test covers the whole run, not only t_end
// (share/docs/stability.md). Under X_t = (kappa - <kappa>) n an ellipse ends at the circle of
// its area whatever the transient, so the end state alone passes steps that are wrong mid-run.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "runner_process.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) { return strand_test::run_runner(args); }

std::string read(const fs::path& p) { return strand_test::read_file(p); }

double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\": ");
  REQUIRE(at != std::string::npos);
  return std::stod(json.substr(at + key.size() + 4));
}

// diagnostics.csv as rows of named columns (comment lines skipped).
std::vector<std::map<std::string, double>> diagnostics(const fs::path& dir) {
  std::ifstream in(dir / "diagnostics.csv");
  std::vector<std::string> names;
  std::vector<std::map<std::string, double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (names.empty()) {
      names = cells;
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) row[names[i]] = std::stod(cells[i]);
    rows.push_back(row);
  }
  return rows;
}

// The X2 ellipse of the paper's Sec. 7.2 under kappa - <kappa>, coarse: it is a circle by t = 0.9.
const char* ellipse = R"toml([grid]
N = 64
[time]
dt = 0.005
t_end = 0.9
scheme = "sbdf4"
[output]
every = 0.09
[curve]
x = "-2*sin(2*pi*a)"
y = "cos(2*pi*a)"
)toml";

}  // namespace

TEST_SUITE("runner") {
  TEST_CASE("scan-dt rejects a dt that ends at the right state after a wrong transient (kappa - <kappa> ellipse)") {
    const fs::path dir = fs::temp_directory_path() / "strand-scan-dt";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path config = dir / "ellipse.toml";
    std::ofstream(config) << ellipse;
    const std::string base = "scan-dt -q -m area_preserving2d -c " + config.string();
    REQUIRE(run(base + " --end-only --json " + (dir / "end.json").string()) == 0);
    REQUIRE(run(base + " --json " + (dir / "whole.json").string()) == 0);
    const std::string end_json = read(dir / "end.json"), whole_json = read(dir / "whole.json");
    const double dt_end = json_number(end_json, "dt_max"), dt_whole = json_number(whole_json, "dt_max");
    CHECK(end_json.find("\"compare\": \"end\"") != std::string::npos);
    CHECK(whole_json.find("\"compare\": \"every row\"") != std::string::npos);
    CHECK(dt_whole < dt_end / 2);

    // Independently of scan-dt: at dt_end the run agrees with a 16 times finer one at t_end but
    // not on the way (rows every coarse step in both runs, so at the same times).
    const auto at = [&](double dt, double every, const std::string& name) {
      const fs::path out = dir / name;
      char sets[160];
      std::snprintf(sets, sizeof sets, " --set time.dt=%.17g --set output.diagnostics_every=%.17g", dt, every);
      REQUIRE(run("-q -m area_preserving2d -c " + config.string() + sets + " -o " + out.string()) == 0);
      return diagnostics(out);
    };
    const auto coarse = at(dt_end, dt_end, "coarse"), fine = at(dt_end / 16, dt_end, "fine");
    // The definition's relative differences of L and kappa_max (against max |kappa| of the reference).
    const auto difference = [](const std::map<std::string, double>& c, const std::map<std::string, double>& f) {
      const double kappa = std::max(std::abs(f.at("kappa_max")), std::abs(f.at("kappa_min")));
      return std::max(std::abs(c.at("L") - f.at("L")) / f.at("L"),
                      std::abs(c.at("kappa_max") - f.at("kappa_max")) / kappa);
    };
    double worst_mid = 0.0, at_end = 0.0;
    std::size_t compared = 0;
    for (const auto& c : coarse)
      for (const auto& f : fine)
        if (std::abs(c.at("t") - f.at("t")) < 1e-9) {
          const double e = difference(c, f);
          if (std::abs(c.at("t") - 0.9) < 1e-9)
            at_end = e;
          else if (c.at("t") > 0.0)
            worst_mid = std::max(worst_mid, e), ++compared;
        }
    REQUIRE(compared > 0);
    CHECK(at_end <= 1e-3);    // the end state passes
    CHECK(worst_mid > 1e-3);  // the transient does not
    // And the whole-run scan's answer is accurate at every row it was judged at (the first step
    // at or after each multiple of output.every = 0.09), by the same independent check.
    const auto ok = at(dt_whole, dt_whole, "ok"), ok_fine = at(dt_whole / 16, dt_whole, "ok_fine");
    REQUIRE(ok.size() == ok_fine.size());
    for (int k = 1; k <= 10; ++k) {
      const auto c = std::find_if(ok.begin(), ok.end(), [&](const auto& r) { return r.at("t") >= 0.09 * k - 1e-9; });
      REQUIRE(c != ok.end());
      const auto& f = ok_fine[static_cast<std::size_t>(c - ok.begin())];
      REQUIRE(std::abs(f.at("t") - c->at("t")) < 1e-9);
      CHECK(difference(*c, f) <= 1e-3);
    }
  }
}
