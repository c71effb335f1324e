// The runner end to end: the output folder of a completed run and of a run that blows up or
// fails, restarts from a checkpoint (bit for bit, and refused under another computation), the
// diagnostics and snapshot cadences.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "runner_process.hpp"
#include "strand/interface_hash.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args) { return strand_test::run_runner("-q " + args); }

std::string read(const fs::path& p) { return strand_test::read_file(p); }

std::vector<std::string> lines(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// A run's exit code and what it printed on stderr (stdout dropped); `env` prefixes the command
// (e.g. "STRAND_PLUGIN_PATH=dir ").
struct Outcome {
  int code;
  std::string err;
};
Outcome run_err(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + STRAND_RUNNER + " -q " + args + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string err;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) err += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

// 17 significant digits: the double read back is the double written.
std::string fmt_double(double x) {
  std::array<char, 32> buf{};
  std::snprintf(buf.data(), buf.size(), "%.17g", x);
  return buf.data();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  return out;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// The files a bit-identical continuation must reproduce exactly.
void check_identical(const fs::path& whole, const fs::path& parts, const std::string& last_snapshot) {
  CHECK(read(whole / "diagnostics.csv") == read(parts / "diagnostics.csv"));
  CHECK(read(whole / "snapshots.pvd") == read(parts / "snapshots.pvd"));
  REQUIRE(fs::exists(whole / "snapshots" / last_snapshot));
  CHECK(read(whole / "snapshots" / last_snapshot) == read(parts / "snapshots" / last_snapshot));
}

}  // namespace

TEST_SUITE("runner") {
  TEST_CASE("a completed run writes config, run.json, diagnostics rows at 0, every output time and the end") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-ok";
    fs::remove_all(out);
    // t_end = 0.0105 is not a multiple of every = 0.005: the last row is the last step.
    REQUIRE(run("-m curvature2d -c " STRAND_TEST_DIR
                "/bad_inputs/good.toml --set time.t_end=0.0105 --set output.csv=true -o " +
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
      REQUIRE(csv.size() == 2 + 1 + 64);  // metadata and curve lines, the header, the points
      CHECK(csv[0].rfind("# strand ", 0) == 0);
      CHECK(csv[0].find(" model=curvature2d N=64 scheme=sbdf4 dt=0.001 adaptive=false t=") != std::string::npos);
      CHECK(std::stod(csv[0].substr(csv[0].rfind("t=") + 2)) == doctest::Approx(expected_t[i]).epsilon(1e-12));
      CHECK(csv[1] == "# curve 0 closed name=curve");
      CHECK(csv[2].rfind("curve,x,y,z,alpha,kappa", 0) == 0);
    }
    CHECK(json.find("\"commit\": ") != std::string::npos);
    const std::string vtp = read(out / "snapshots" / "snap_000000.vtp");
    CHECK(vtp.find("NumberOfPoints=\"64\"") != std::string::npos);
    CHECK(vtp.find("Name=\"kappa\"") != std::string::npos);
    // No temporary file is left behind.
    for (const auto& e : fs::recursive_directory_iterator(out))
      CHECK(e.path().string().find(".tmp") == std::string::npos);
  }

  TEST_CASE("a circle given as a file of 64 points shrinks as the formula circle: L = 2 pi sqrt(1 - 2t) to 1e-9") {
    // Curve shortening of the unit circle: r' = -1/r, so r = sqrt(1 - 2t) and L = 2 pi r. sbdf4 at
    // dt = 5e-4 is 6e-11 from it at t = 0.2 (at dt = 1e-3 9e-10: a factor 16, fourth order, so
    // the time step, not the 64 points, sets the gap; the file and formula runs agree to 1e-11).
    const fs::path dir = fs::temp_directory_path() / "strand-e2e-curve-file";
    fs::remove_all(dir);
    fs::create_directories(dir / "data");
    {
      std::ofstream points(dir / "data" / "circle64.csv");
      points << "# the unit circle, 64 points, not starting at a = 0\n";
      for (int j = 0; j < 64; ++j) {
        const double a = 2 * M_PI * (j + 0.25) / 64;
        points << fmt_double(std::cos(a)) << ", " << fmt_double(std::sin(a)) << "\n";
      }
      std::ofstream config(dir / "file.toml");
      config << "[grid]\nN = 64\n[time]\ndt = 0.0005\nt_end = 0.2\n[output]\nevery = 0.05\n"
                "[curve]\nfile = \"data/circle64.csv\"\nperiod = 6.283185307179586\n";
    }
    const std::string common = " --set grid.N=64 --set time.dt=0.0005 --set time.t_end=0.2 --set output.every=0.05";
    // From another working folder: the file is found relative to the config file.
    REQUIRE(run("-m curvature2d -c " + (dir / "file.toml").string() + " -o " + (dir / "from-file").string()) == 0);
    REQUIRE(run("-m curvature2d -c " STRAND_TEST_DIR "/bad_inputs/good.toml" + common + " -o " +
                (dir / "formula").string()) == 0);
    const auto from_file = lines(dir / "from-file" / "diagnostics.csv"),
               formula = lines(dir / "formula" / "diagnostics.csv");
    REQUIRE(from_file.size() == 6);  // header, t = 0, 0.05, ..., 0.2
    REQUIRE(formula.size() == from_file.size());
    for (std::size_t i = 1; i < from_file.size(); ++i) {
      const double t = std::stod(from_file[i]);
      const double l_file = std::stod(from_file[i].substr(from_file[i].find(',') + 1));
      const double l_formula = std::stod(formula[i].substr(formula[i].find(',') + 1));
      CHECK(std::abs(l_file - 2 * M_PI * std::sqrt(1 - 2 * t)) < 1e-9);
      CHECK(std::abs(l_file - l_formula) < 1e-9);
    }
    // The resolved config names the file absolutely: a restart from the run folder finds it.
    REQUIRE(run("--restart " + (dir / "from-file").string() + " --set time.t_end=0.25") == 0);
    CHECK(lines(dir / "from-file" / "diagnostics.csv").size() == 7);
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

  TEST_CASE("the paper's pair, klein_majda's default experiment, ends as the event filaments_met: exit 0, one line") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-event";
    fs::remove_all(out);
    const std::string cmd = std::string(STRAND_RUNNER) + " -q -m klein_majda -o " + out.string() + " 2>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    std::string said;
    std::array<char, 512> buf{};
    while (fgets(buf.data(), buf.size(), p)) said += buf.data();
    const int status = pclose(p);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(said.starts_with("done: filaments 1 and 2 met at t = 0.78875 (z = "));
    CHECK(count(said, "\n") == 1);
    const std::string json = read(out / "run.json");
    CHECK(json.find("\"status\": \"event\"") != std::string::npos);
    CHECK(json.find("\"event\": \"filaments_met\"") != std::string::npos);
    CHECK(json.find("\"t_reached\": 0.78875") != std::string::npos);
    const auto diag = lines(out / "diagnostics.csv");
    CHECK(diag.back().starts_with("0.78875"));  // the event's state is the last row
  }

  TEST_CASE("a config name not found in the working folder is a shipped config, and config.toml names the file") {
    const fs::path here = fs::temp_directory_path() / "strand-e2e-elsewhere";
    fs::remove_all(here);
    fs::create_directories(here);
    const std::string cd = "cd " + here.string() + " && ";
    CHECK(run_err("-m kirchhoff -c rod.toml --set time.t_end=0.00125 -o out", cd).code == 0);
    const std::string shipped = fs::canonical(fs::path(STRAND_TEST_DIR) / ".." / "share" / "configs").string();
    CHECK(lines(here / "out" / "config.toml").front() ==
          "# resolved configuration of a kirchhoff run from " + shipped + "/rod.toml (defaults filled in)");
    const Outcome miss = run_err("-m kirchhoff -c no_such_rod.toml", cd);
    CHECK(miss.code == 2);
    CHECK(miss.err == "error: no_such_rod.toml: config file not found (looked in ., " + shipped + ")\n");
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
    CHECK(read(a / "snapshots" / "snap_000002.vtp") == read(b / "snapshots" / "snap_000002.vtp"));
  }
}

TEST_SUITE("runner") {
  TEST_CASE("SIGINT stops a run after the current step: exit 130, status interrupted, the state reached checkpointed") {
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
    // The state reached is the checkpoint's (no extra row or snapshot: a restart then writes the
    // files of a run never stopped).
    CHECK(fs::exists(out / "checkpoint.bin"));
    const std::string json = read(out / "run.json"), key = "\"t_reached\": ";
    REQUIRE(json.find(key) != std::string::npos);
    CHECK(std::stod(json.substr(json.find(key) + key.size())) > 0.0);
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
    CHECK(read(whole / "snapshots" / "snap_000016.vtp") == read(parts / "snapshots" / "snap_000016.vtp"));
    CHECK(run("--restart " + parts.string() + " --set grid.N=64") == 2);  // only t_end may change
  }
}

TEST_SUITE("runner") {
  TEST_CASE("a restart from a damaged, truncated or foreign checkpoint is exit 2 with one line") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-damaged";
    fs::remove_all(out);
    REQUIRE(run("-m curvature2d --set grid.N=16 --set time.t_end=0.002 --set output.every=0.001 -o " + out.string()) ==
            0);
    const std::string good = read(out / "checkpoint.bin");
    REQUIRE(good.size() > 100);
    std::string flipped_header = good, flipped_payload = good;
    flipped_header[9] ^= 0x01;  // the format version
    flipped_payload[good.size() / 2] ^= 0x01;
    for (const std::string& bytes : {flipped_header, flipped_payload, good.substr(0, good.size() - 1),
                                     good.substr(0, 20), std::string("[grid]\nN = 16\n")}) {
      write(out / "checkpoint.bin", bytes);
      const Outcome o = run_err("--restart " + out.string());
      CHECK(o.code == 2);
      CHECK(count(o.err, "\n") == 1);
      CHECK(o.err.find((out / "checkpoint.bin").string() + ": ") != std::string::npos);
    }
    CHECK(run_err("--restart " + out.string()).err.find("not a strand checkpoint") != std::string::npos);
    write(out / "checkpoint.bin", good);
    CHECK(run("--restart " + out.string() + " --set time.t_end=0.003") == 0);
  }
}

TEST_SUITE("runner") {
  TEST_CASE("an adaptive run restarted from its checkpoint ends identical to the bit to one never stopped") {
    const fs::path whole = fs::temp_directory_path() / "strand-e2e-adaptive-whole",
                   parts = fs::temp_directory_path() / "strand-e2e-adaptive-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    // The checkpoint must carry the controller's proposal and memory and the step counts.
    const std::string adaptive =
        "-m curvature2d --set 'time.scheme=\"ark324\"' --set time.adaptive=true "
        "--set time.rtol=1e-7 --set time.dt=1e-5 ";
    REQUIRE(run(adaptive + "--set time.t_end=0.08 -o " + whole.string()) == 0);
    REQUIRE(run(adaptive + "--set time.t_end=0.04 -o " + parts.string()) == 0);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.08") == 0);
    check_identical(whole, parts, "snap_000016.vtp");
    // The counts of the continued run are those of the run never stopped.
    auto line_of = [](const std::string& json, const std::string& key) {
      const auto at = json.find("\"" + key + "\"");
      return at == std::string::npos ? std::string() : json.substr(at, json.find('\n', at) - at);
    };
    for (const char* key : {"steps", "rejected_steps", "rhs_evaluations"}) {
      CAPTURE(key);
      CHECK(!line_of(read(whole / "run.json"), key).empty());
      CHECK(line_of(read(whole / "run.json"), key) == line_of(read(parts / "run.json"), key));
    }
    // Rows land on their times exactly, and the dt column holds the steps taken.
    const auto diag = lines(whole / "diagnostics.csv");
    REQUIRE(diag.size() > 3);
    CHECK(diag[0].substr(diag[0].rfind(',')) == ",dt");
    CHECK(std::stod(split(diag[2], ',')[0]) == 0.005);    // output.every = 0.005
    CHECK(std::stod(split(diag[2], ',').back()) > 1e-5);  // grown from the first step
  }
}

TEST_SUITE("runner") {
  TEST_CASE(
      "a two-filament curvature3d run restarted from its checkpoint ends identical to the bit to one never stopped") {
    const fs::path tmp = fs::temp_directory_path();
    const fs::path config = tmp / "strand-e2e-two-filaments.toml";
    // A unit circle in the plane spanned by (1, 0, 0) and (0, cos 0.5, sin 0.5), and a circle of
    // radius 0.5 about (3, 0, 0) in the xy plane.
    write(config, R"toml([grid]
N = 64

[time]
dt = 0.0005
t_end = 0.04
scheme = "sbdf4"

[output]
every = 0.01

[[filament]]
x = "cos(2*pi*a)"
y = "cos(0.5)*sin(2*pi*a)"
z = "sin(0.5)*sin(2*pi*a)"

[[filament]]
x = "3 + 0.5*cos(2*pi*a)"
y = "0.5*sin(2*pi*a)"
z = "0"
)toml");
    const fs::path whole = tmp / "strand-e2e-3d-whole", parts = tmp / "strand-e2e-3d-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    const std::string args = "-m curvature3d -c " + config.string();
    REQUIRE(run(args + " -o " + whole.string()) == 0);
    REQUIRE(run(args + " --set time.t_end=0.02 -o " + parts.string()) == 0);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.04") == 0);
    check_identical(whole, parts, "snap_000004.vtp");
    CHECK(read(parts / "run.json").find("\"status\": \"completed\"") != std::string::npos);

    const auto diag = lines(whole / "diagnostics.csv");
    REQUIRE(diag.size() == 6);  // header and t = 0, 0.01, ..., 0.04
    const auto header = split(diag[0], ',');
    for (const char* column : {"L_1", "L_2", "closure_1", "closure_2"}) {
      CAPTURE(column);
      CHECK(std::find(header.begin(), header.end(), column) != header.end());
    }
    const std::string vtp = read(whole / "snapshots" / "snap_000004.vtp");
    CHECK(vtp.find("NumberOfLines=\"2\"") != std::string::npos);
    CHECK(vtp.find("NumberOfPoints=\"128\"") != std::string::npos);  // 2 x 64

    // Another grid, scheme or step is another computation: refused with one line naming it.
    // Each is tried on its own copy of the finished folder (the next test case checks that a
    // refused restart leaves its folder as it was).
    const std::pair<std::string, std::string> refusals[] = {
        {"--set grid.N=128", "grid.N"}, {"--set time.scheme=sbdf2", "time.scheme"}, {"--set time.dt=0.001", "time.dt"}};
    for (const auto& [set, key] : refusals) {
      CAPTURE(set);
      const fs::path copy = tmp / "strand-e2e-3d-refused";
      fs::remove_all(copy);
      fs::copy(parts, copy, fs::copy_options::recursive);
      const Outcome o = run_err("--restart " + copy.string() + " " + set);
      CAPTURE(o.err);
      CHECK(o.code == 2);
      CHECK(o.err.rfind("error: ", 0) == 0);
      CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
      CHECK(o.err.find(key) != std::string::npos);
    }
  }

  TEST_CASE("a refused restart leaves the run folder as it was, so a plain restart still continues it") {
    const fs::path tmp = fs::temp_directory_path();
    const fs::path whole = tmp / "strand-e2e-refused-whole", parts = tmp / "strand-e2e-refused-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    const std::string args = "-m curvature2d -c " STRAND_TEST_DIR "/bad_inputs/good.toml";
    REQUIRE(run(args + " --set time.t_end=0.02 -o " + whole.string()) == 0);
    REQUIRE(run(args + " -o " + parts.string()) == 0);
    const std::string config = read(parts / "config.toml"), diagnostics = read(parts / "diagnostics.csv");
    CHECK(run("--restart " + parts.string() + " --set grid.N=128 --set time.t_end=0.02") == 2);
    CHECK(read(parts / "config.toml") == config);
    CHECK(read(parts / "diagnostics.csv") == diagnostics);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.02") == 0);
    check_identical(whole, parts, "snap_000004.vtp");
  }

  TEST_CASE("a vortex_sheet theta-L run restarted from its checkpoint ends identical to the bit") {
    // The model's own state (the winding number of theta) travels in the checkpoint.
    const fs::path tmp = fs::temp_directory_path();
    const fs::path whole = tmp / "strand-e2e-sheet-whole", parts = tmp / "strand-e2e-sheet-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    const std::string args =
        "-m vortex_sheet --set model.formulation=theta-L --set grid.N=64 --set time.dt=0.001 --set output.every=0.01";
    REQUIRE(run(args + " --set time.t_end=0.04 -o " + whole.string()) == 0);
    REQUIRE(run(args + " --set time.t_end=0.02 -o " + parts.string()) == 0);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.04") == 0);
    check_identical(whole, parts, "snap_000004.vtp");
    CHECK(lines(whole / "diagnostics.csv").size() == 6);
  }

  TEST_CASE(
      "a vortex_sheet theta-L run of a looped sheet (winding number 1) restarted from its checkpoint ends "
      "identical to the bit") {
    // The default sheet's theta does not wind (winding number 0, the value a model that forgot
    // its state would also have); this trochoid's tangent turns once per period, so theta's
    // periodic part is theta - 2 pi alpha / P and the restart needs the saved winding number.
    const fs::path tmp = fs::temp_directory_path();
    const fs::path whole = tmp / "strand-e2e-loop-whole", parts = tmp / "strand-e2e-loop-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    const std::string args =
        "-m vortex_sheet --set model.formulation=theta-L --set grid.N=64 --set time.dt=0.001 --set output.every=0.01 "
        "--set 'curve.x=\"a + 0.3*cos(2*pi*a)\"' --set 'curve.y=\"0.3*sin(2*pi*a)\"'";
    REQUIRE(run(args + " --set time.t_end=0.04 -o " + whole.string()) == 0);
    REQUIRE(run(args + " --set time.t_end=0.02 -o " + parts.string()) == 0);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.04") == 0);
    check_identical(whole, parts, "snap_000004.vtp");
  }

  TEST_CASE("a curvature3d frenet run restarted from its checkpoint ends identical to the bit") {
    // The model's own state (each filament's initial torsion tail, the breakdown baseline)
    // travels in the checkpoint.
    const fs::path tmp = fs::temp_directory_path();
    const fs::path whole = tmp / "strand-e2e-frenet-whole", parts = tmp / "strand-e2e-frenet-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    // The default curve (fig12) needs N = 128: at N = 64 its torsion is under-resolved at once.
    const std::string args = "-m curvature3d --set model.formulation=frenet --set grid.N=128 --set output.every=0.01";
    REQUIRE(run(args + " --set time.t_end=0.04 -o " + whole.string()) == 0);
    REQUIRE(run(args + " --set time.t_end=0.02 -o " + parts.string()) == 0);
    REQUIRE(run("--restart " + parts.string() + " --set time.t_end=0.04") == 0);
    check_identical(whole, parts, "snap_000004.vtp");
    CHECK(read(parts / "run.json").find("\"status\": \"completed\"") != std::string::npos);
  }
}

TEST_SUITE("runner") {
  TEST_CASE("diagnostics rows and snapshots follow their own cadences") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-cadence";
    fs::remove_all(out);
    // good.toml: dt = 0.001, t_end = 0.01, output.every = 0.005.
    REQUIRE(run("-m curvature2d -c " STRAND_TEST_DIR
                "/bad_inputs/good.toml --set output.every=0.005 --set output.diagnostics_every=0.001 -o " +
                out.string()) == 0);
    const auto diag = lines(out / "diagnostics.csv");
    REQUIRE(diag.size() == 12);  // header and t = 0, 0.001, ..., 0.01
    for (std::size_t i = 0; i <= 10; ++i) {
      CAPTURE(i);
      CHECK(std::stod(diag[i + 1]) == doctest::Approx(0.001 * static_cast<double>(i)).epsilon(1e-12));
    }
    std::vector<fs::path> vtp;
    for (const auto& e : fs::directory_iterator(out / "snapshots"))
      if (e.path().extension() == ".vtp") vtp.push_back(e.path().filename());
    std::sort(vtp.begin(), vtp.end());
    CHECK(vtp == std::vector<fs::path>{"snap_000000.vtp", "snap_000001.vtp", "snap_000002.vtp"});
    const std::string pvd = read(out / "snapshots.pvd");
    CHECK(count(pvd, "<DataSet ") == 3);
    for (const char* t : {"timestep=\"0\"", "timestep=\"0.005", "timestep=\"0.01"}) {
      CAPTURE(t);
      CHECK(pvd.find(t) != std::string::npos);
    }
  }
}

TEST_SUITE("runner") {
  TEST_CASE("a plugin built against another interface exits 4 with one line naming both hashes") {
    const Outcome o = run_err("-q -m wrong_interface -o " + (fs::temp_directory_path() / "strand-e2e-iface").string(),
                              "STRAND_PLUGIN_PATH=" STRAND_FIXTURE_DIR " ");
    CHECK(o.code == 4);
    CHECK(o.err == fmt::format("error: plugin 'wrong_interface' was built against strand interface 0123456789abcdef, "
                               "this kernel has {}: rebuild the plugin\n",
                               STRAND_INTERFACE_HASH));
  }

  TEST_CASE("a model that throws a logic error mid-run exits 5 with status failed, not 3 'blew up'") {
    const fs::path out = fs::temp_directory_path() / "strand-e2e-throws";
    fs::remove_all(out);
    // fixtures/throws_midrun.cpp: U = kappa on a unit circle, dt = 0.001, output.every = 0.005;
    // its rhs throws std::logic_error("fixture: ...") once t > 0.005.
    const Outcome o = run_err("-m throws_midrun -o " + out.string(), "STRAND_PLUGIN_PATH=" STRAND_FIXTURE_DIR " ");
    CAPTURE(o.err);
    CHECK(o.code == 5);
    CHECK(o.err.rfind("error: failed at t =", 0) == 0);
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK(o.err.find("fixture: throws_midrun's rhs throws once t > 0.005") != std::string::npos);
    const std::string json = read(out / "run.json");
    CHECK(json.find("\"status\": \"failed\"") != std::string::npos);
    CHECK(json.find("\"status\": \"blew_up\"") == std::string::npos);
    const auto diag = lines(out / "diagnostics.csv");
    REQUIRE(diag.size() >= 2);
    CHECK(std::stod(diag[1]) == 0.0);  // the t = 0 row, and the last good state kept
    CHECK(std::stod(diag.back()) <= 0.006 + 1e-12);
  }
}
