// The runner end to end: the output folder of a completed run and of a run that blows up.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) {
  const std::string cmd = std::string(STRAND_RUNNER) + " -q " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_SUITE("runner") {
  TEST_CASE("a completed run writes config, run.json, diagnostics rows at 0, every output time and the end") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-ok";
    fs::remove_all(out);
    // t_end = 0.0105 is not a multiple of every = 0.005: the last row is the last step.
    REQUIRE(run("-m curvature2d -c " STRAND_TEST_DIR "/bad_inputs/good.toml --set time.t_end=0.0105 -o " +
                out.string()) == 0);
    const auto diag = lines(out / "diagnostics.csv");
    REQUIRE(diag.size() == 5);
    CHECK(diag[0].rfind("t,L,kappa_max,kappa_min,area,", 0) == 0);
    CHECK(diag[0].find(",closure") != std::string::npos);
    const double expected_t[] = {0.0, 0.005, 0.01, 0.011};  // the last: 11 steps of 0.001
    for (std::size_t i = 0; i < 4; ++i) CHECK(std::stod(diag[i + 1]) == doctest::Approx(expected_t[i]).epsilon(1e-12));
    const std::string json = read(out / "run.json");
    CHECK(json.find("\"status\": \"completed\"") != std::string::npos);
    CHECK(json.find("\"steps\": 11") != std::string::npos);
    const std::string config = read(out / "config.toml");
    CHECK(config.find("scheme = \"sbdf4\"") != std::string::npos);  // defaults filled in
    CHECK(config.find("N = 64") != std::string::npos);
    const std::string pvd = read(out / "snapshots.pvd");
    for (int i = 0; i < 4; ++i) {
      const std::string name = "snap_00000" + std::to_string(i);
      CHECK(pvd.find("snapshots/" + name + ".vtp") != std::string::npos);
      CHECK(fs::exists(out / "snapshots" / (name + ".vtp")));
      const auto csv = lines(out / "snapshots" / (name + ".csv"));
      REQUIRE(csv.size() == 65);
      CHECK(csv[0].rfind("curve,x,y,z,alpha,kappa", 0) == 0);
    }
    const std::string vtp = read(out / "snapshots" / "snap_000000.vtp");
    CHECK(vtp.find("NumberOfPoints=\"64\"") != std::string::npos);
    CHECK(vtp.find("Name=\"kappa\"") != std::string::npos);
    // No temporary file is left behind.
    for (const auto& e : fs::recursive_directory_iterator(out))
      CHECK(e.path().string().find(".tmp") == std::string::npos);
  }

  TEST_CASE("a run that blows up exits 3 and keeps its last good state in the output") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-blowup";
    fs::remove_all(out);
    CHECK(run("-m curvature2d -c " STRAND_TEST_DIR "/bad_inputs/blows_up.toml -o " + out.string()) == 3);
    const auto diag = lines(out / "diagnostics.csv");
    REQUIRE(diag.size() == 2);  // header and t = 0, the last good state
    const std::string json = read(out / "run.json");
    CHECK(json.find("\"status\": \"blew_up\"") != std::string::npos);
    CHECK(json.find("keeping the last good state") != std::string::npos);
  }

  TEST_CASE("STRAND_PLUGIN_PATH is searched first, and --list-models lists what it finds") {
    const fs::path dir = fs::temp_directory_path() / "strand-e2e-plugins";
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::copy_file(STRAND_PLUGIN_DIR "/strand_curvature2d.so", dir / "strand_curvature2d.so");
    fs::copy_file(STRAND_FIXTURE_DIR "/broken_wrong_abi.so", dir / "strand_wrong_abi.so");
    const std::string env = "STRAND_PLUGIN_PATH=" + dir.string() + " ";
    const std::string list = (fs::temp_directory_path() / "strand-e2e-list.txt").string();
    const int status = std::system((env + STRAND_RUNNER " --list-models > " + list).c_str());
    CHECK(WEXITSTATUS(status) == 0);
    const std::string text = read(list);
    CHECK(text.find("curvature2d") != std::string::npos);
    CHECK(text.find("wrong_abi            (cannot be loaded:") != std::string::npos);
    const int load = std::system((env + STRAND_RUNNER " -q -m wrong_abi >/dev/null 2>&1").c_str());
    CHECK(WEXITSTATUS(load) == 4);
  }
}

TEST_SUITE("runner") {
  TEST_CASE("two runs of the same configuration write identical diagnostics (reproducible to the bit)") {
    const fs::path a = fs::temp_directory_path() / "strand-e2e-rep-a",
                   b = fs::temp_directory_path() / "strand-e2e-rep-b";
    for (const auto& out : {a, b}) {
      fs::remove_all(out);
      REQUIRE(run("-m curvature2d --set time.t_end=0.01 -o " + out.string()) == 0);
    }
    CHECK(read(a / "diagnostics.csv") == read(b / "diagnostics.csv"));
    CHECK(read(a / "snapshots" / "snap_000002.csv") == read(b / "snapshots" / "snap_000002.csv"));
  }
}

TEST_SUITE("runner") {
  TEST_CASE("SIGINT stops a run after the current step: exit 130, status interrupted, the state reached written") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-sigint";
    fs::remove_all(out);
    // A run far too long to finish; interrupted once its first diagnostics row exists.
    const std::string cmd =
        std::string(STRAND_RUNNER) + " -q -m curvature2d --set time.t_end=1000 --set grid.N=512 -o " + out.string() +
        " >/dev/null 2>&1 & pid=$!; " + "for i in $(seq 1 600); do [ -f " + (out / "diagnostics.csv").string() +
        " ] && break; sleep 0.05; done; " + "sleep 0.2; kill -INT $pid; wait $pid";
    const int status = std::system(("bash -c '" + cmd + "'").c_str());
    CHECK(WEXITSTATUS(status) == 130);
    CHECK(read(out / "run.json").find("\"status\": \"interrupted\"") != std::string::npos);
    CHECK(lines(out / "diagnostics.csv").size() >= 3);  // header, t = 0, the state reached
  }
}

TEST_SUITE("runner") {
  TEST_CASE(
      "a run stopped at t = 0.04 and restarted from its checkpoint ends identical to the bit to one never stopped") {
    const fs::path whole = fs::temp_directory_path() / "strand-e2e-whole",
                   parts = fs::temp_directory_path() / "strand-e2e-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    // SBDF4 with a 4-level history: the checkpoint must carry the history, not just the state.
    REQUIRE(run("-m curvature2d --set time.t_end=0.08 -o " + whole.string()) == 0);
    REQUIRE(run("-m curvature2d --set time.t_end=0.04 -o " + parts.string()) == 0);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.08") == 0);
    CHECK(read(whole / "diagnostics.csv") == read(parts / "diagnostics.csv"));
    CHECK(read(whole / "snapshots.pvd") == read(parts / "snapshots.pvd"));
    CHECK(read(whole / "snapshots" / "snap_000016.csv") == read(parts / "snapshots" / "snap_000016.csv"));
    CHECK(run("--restart " + parts.string() + " --set grid.N=64") == 2);  // only t_end may change
  }
}
