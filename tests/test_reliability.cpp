// The runner under abuse (issue 13): a time step far beyond t_end, two stop signals, an output
// folder that holds another run, SIGKILL at random moments, and the thread count. Every run is
// bounded by `timeout -s KILL`, so a hang fails its test (exit 137) instead of stalling ctest.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code;
  std::string err;
};

Outcome runner(const std::string& args, const std::string& env = "", int seconds = 300) {
  const std::string cmd =
      env + "timeout -s KILL " + std::to_string(seconds) + " " + STRAND_RUNNER + " -q " + args + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string err;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) err += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("strand-rel-" + name);
  fs::remove_all(p);
  return p;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

bool is_temporary(const std::string& name) { return name[0] == '.' && name.find(".tmp") != std::string::npos; }

// The snapshot files of a folder, and the .vtp files its snapshots.pvd lists.
std::set<std::string> snapshot_files(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir / "snapshots"))
    if (!is_temporary(e.path().filename().string())) out.insert(e.path().filename().string());
  return out;
}
std::set<std::string> pvd_files(const fs::path& dir) {
  std::set<std::string> out;
  const std::string key = "file=\"snapshots/";
  for (const auto& l : lines(read(dir / "snapshots.pvd")))
    if (const auto at = l.find(key); at != std::string::npos)
      out.insert(l.substr(at + key.size(), l.find('"', at + key.size()) - at - key.size()));
  return out;
}
// The .vtp of every snapshot the .pvd lists: what the folder must hold, nothing more ([output]
// csv is off).
std::set<std::string> listed_files(const fs::path& dir) { return pvd_files(dir); }

// A CSV is complete when every line ends with its newline and has the header's columns (after
// the '#' lines of a snapshot's metadata).
void check_csv(const fs::path& p) {
  const std::string text = read(p);
  CAPTURE(p);
  REQUIRE(!text.empty());
  CHECK(text.back() == '\n');
  auto rows = lines(text);
  std::erase_if(rows, [](const std::string& r) { return r.starts_with('#'); });
  REQUIRE(!rows.empty());
  const auto columns = std::count(rows[0].begin(), rows[0].end(), ',');
  for (const auto& r : rows) CHECK(std::count(r.begin(), r.end(), ',') == columns);
}

// Every file a killed run left is absent or complete and readable; temporary files (the one
// being written when the kill came) are the only exception, and the next run removes them.
void check_folder(const fs::path& dir) {
  if (fs::exists(dir / "config.toml")) CHECK_NOTHROW(strand::Config::from_file((dir / "config.toml").string()));
  if (fs::exists(dir / "checkpoint.bin")) {
    std::string model;
    CHECK_NOTHROW(strand::read_checkpoint(dir / "checkpoint.bin", model));
  }
  if (fs::exists(dir / "diagnostics.csv")) check_csv(dir / "diagnostics.csv");
  if (fs::exists(dir / "run.json")) CHECK(read(dir / "run.json").ends_with("}\n"));
  if (fs::exists(dir / "snapshots.pvd")) {
    CHECK(read(dir / "snapshots.pvd").ends_with("</Collection>\n</VTKFile>\n"));
    for (const auto& f : listed_files(dir)) CHECK(fs::exists(dir / "snapshots" / f));
  }
  if (!fs::exists(dir / "snapshots")) return;
  for (const auto& f : snapshot_files(dir)) {
    if (f.ends_with(".vtp")) CHECK(read(dir / "snapshots" / f).ends_with("</VTKFile>\n"));
    if (f.ends_with(".csv")) check_csv(dir / "snapshots" / f);
  }
}

std::size_t temporaries(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) n += is_temporary(e.path().filename().string());
  return n;
}

}  // namespace

TEST_SUITE("reliability") {
  TEST_CASE("a time step far beyond t_end takes one step and ends: the output cadence has no loop to hang in") {
    const fs::path out = fresh("huge-dt");
    const Outcome o = runner("-m curvature2d --set time.dt=1e300 -o " + out.string(), "", 60);
    CAPTURE(o.err);
    CHECK(o.code != 137);  // the timeout's SIGKILL: the run hung
    CHECK((o.code == 0 || o.code == 3));
    CHECK(read(out / "run.json").find("\"status\"") != std::string::npos);
  }

  TEST_CASE("a second SIGTERM ends the run at once with exit 130, and its checkpoint still restarts it") {
    const fs::path out = fresh("two-signals");
    // fixtures/slow_steps.cpp: each step takes 0.3 s, so the second signal, 0.1 s after the
    // first, comes while the first is still being honoured (the step, then the final output).
    const std::string env = "STRAND_PLUGIN_PATH=" STRAND_FIXTURE_DIR " ";
    const std::string cmd = env + STRAND_RUNNER + " -q -m slow_steps -o " + out.string() +
                            " >/dev/null 2>&1 & pid=$!; for i in $(seq 1 600); do [ -f " +
                            (out / "checkpoint.bin").string() +
                            " ] && break; sleep 0.05; done; kill -TERM $pid; sleep 0.1; kill -TERM $pid; wait $pid";
    const int status = std::system(("timeout -s KILL 120 bash -c '" + cmd + "'").c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 130);     // before: 143, killed by the second signal itself
    CHECK(!fs::exists(out / "run.json"));  // at once: the first signal's orderly stop never ended
    check_folder(out);
    const Outcome o = runner("--restart " + out.string() + " --set time.t_end=0.002", env);
    CAPTURE(o.err);
    CHECK(o.code == 0);
    CHECK(read(out / "run.json").find("\"status\": \"completed\"") != std::string::npos);
    CHECK(temporaries(out) == 0);
  }

  TEST_CASE("re-running a config into its folder leaves none of the earlier, longer run's snapshots") {
    const fs::path out = fresh("rerun");
    const std::string run = "-m curvature2d --set grid.N=32 --set output.every=0.01 -o " + out.string();
    REQUIRE(runner(run + " --set time.t_end=0.1").code == 0);
    REQUIRE(snapshot_files(out).size() == 11);  // t = 0, 0.01, ..., 0.1
    REQUIRE(runner(run + " --set time.t_end=0.032").code == 0);
    CHECK(snapshot_files(out) == listed_files(out));
    CHECK(pvd_files(out).size() == 5);  // t = 0, 0.01, 0.02, 0.03 and the end, 0.032
    CHECK(!fs::exists(out / "snapshots" / "snap_000005.vtp"));
  }

  TEST_CASE("a folder holding a run of another config or model is refused, untouched, unless --overwrite") {
    const fs::path out = fresh("other-run");
    const std::string dir = " -o " + out.string();
    REQUIRE(runner("-m curvature2d --set grid.N=32 --set time.t_end=0.02" + dir).code == 0);
    const std::string before = read(out / "diagnostics.csv");

    Outcome o = runner("-m curvature2d --set grid.N=64 --set time.t_end=0.02" + dir);
    CAPTURE(o.err);
    CHECK(o.code == 2);
    CHECK(o.err.find("holds a run of another configuration: --overwrite replaces it") != std::string::npos);
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    o = runner("-m curvature3d --set time.t_end=0.02" + dir);
    CHECK(o.code == 2);
    CHECK(o.err.find("holds a run of model 'curvature2d'") != std::string::npos);
    CHECK(read(out / "diagnostics.csv") == before);

    std::ofstream(out / "notes.txt") << "not strand's\n";
    o = runner("-m curvature2d --set grid.N=64 --set time.t_end=0.02 --overwrite" + dir);
    CHECK(o.code == 0);
    CHECK(read(out / "config.toml").find("N = 64") != std::string::npos);
    CHECK(snapshot_files(out) == listed_files(out));
    CHECK(read(out / "notes.txt") == "not strand's\n");  // only the run's own files are replaced
    CHECK(runner("--restart " + out.string() + " --overwrite").code == 2);
  }

  TEST_CASE("SIGKILL at random moments leaves every file absent or complete, and --restart then ends bit-identical") {
    const std::string config =
        "-m curvature2d --set grid.N=128 --set time.t_end=0.4 --set output.every=0.004 "
        "--set output.diagnostics_every=0.001";
    const fs::path whole = fresh("kill-whole"), parts = fresh("kill-parts");
    const auto start = std::chrono::steady_clock::now();
    REQUIRE(runner(config + " -o " + whole.string()).code == 0);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> moment(0.0, 0.8 * wall);
    int killed = 0;
    // Fresh runs and restarts in turn (a restart needs a checkpoint), each killed at a random
    // moment of the uninterrupted run's wall time.
    for (int i = 0; i < 30; ++i) {
      const std::string args = i % 2 == 1 && fs::exists(parts / "checkpoint.bin")
                                   ? "--restart " + parts.string()
                                   : config + " --overwrite -o " + parts.string();
      const std::string cmd = std::string("exec ") + STRAND_RUNNER + " -q " + args + " >/dev/null 2>&1";
      const pid_t pid = fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {
        execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng)));
      kill(pid, SIGKILL);
      int status = 0;
      waitpid(pid, &status, 0);
      killed += WIFSIGNALED(status) ? 1 : 0;
      CAPTURE(i);
      check_folder(parts);
    }
    CHECK(killed >= 10);  // the fresh runs at least were cut, not finished before the kill
    const Outcome o = runner(fs::exists(parts / "checkpoint.bin") ? "--restart " + parts.string()
                                                                  : config + " --overwrite -o " + parts.string());
    CAPTURE(o.err);
    REQUIRE(o.code == 0);
    CHECK(read(whole / "diagnostics.csv") == read(parts / "diagnostics.csv"));
    CHECK(read(whole / "snapshots.pvd") == read(parts / "snapshots.pvd"));
    CHECK(snapshot_files(whole) == snapshot_files(parts));
    CHECK(read(whole / "snapshots" / "snap_000100.vtp") == read(parts / "snapshots" / "snap_000100.vtp"));
    CHECK(temporaries(parts) == 0);
  }

  TEST_CASE("vortex_sheet writes bit-identical output with 1 and 2 OpenMP threads (N = 2048: the sum is threaded)") {
    std::vector<fs::path> outs;
    for (int threads : {1, 2}) {
      outs.push_back(fresh("threads-" + std::to_string(threads)));
      const Outcome o = runner("-m vortex_sheet --set grid.N=2048 --set time.t_end=5e-4 --set output.every=2.5e-4 -o " +
                                   outs.back().string(),
                               "OMP_NUM_THREADS=" + std::to_string(threads) + " ");
      CAPTURE(o.err);
      REQUIRE(o.code == 0);
    }
    CHECK(read(outs[0] / "diagnostics.csv") == read(outs[1] / "diagnostics.csv"));
    CHECK(read(outs[0] / "snapshots" / "snap_000002.vtp") == read(outs[1] / "snapshots" / "snap_000002.vtp"));
  }
}

// Issue 25 (reliability, round 2): one output folder per run, an --overwrite that can fail, the
// restart's end time, interrupted runs whose files are those of a run never stopped, the drift
// of an invariant over restarts, SIGPIPE and SIGHUP, and inputs of any size.
namespace {

// A runner started in the background (stdout and stderr dropped), for signals and a second run.
pid_t start(const std::string& args, const std::string& env = "") {
  const std::string cmd = "exec env " + env + " " + STRAND_RUNNER + " -q " + args + " >/dev/null 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}
int exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
// Waits (up to a minute) for path to exist.
bool appears(const fs::path& path) {
  for (int i = 0; i < 1200 && !fs::exists(path); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return fs::exists(path);
}
std::string json_line(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\"");
  return at == std::string::npos ? std::string() : json.substr(at, json.find('\n', at) - at);
}
const std::string fixtures = "STRAND_PLUGIN_PATH=" STRAND_FIXTURE_DIR;

}  // namespace

TEST_SUITE("reliability") {
  TEST_CASE("an output folder is held by one run: a second runner exits 2 naming the holder, a dead one's is taken") {
    const fs::path out = fresh("locked");
    const pid_t holder = start("-m slow_steps -o " + out.string(), fixtures);
    REQUIRE(appears(out / "checkpoint.bin"));
    for (const std::string& args : {"-m slow_steps -o " + out.string(), "-m slow_steps --overwrite -o " + out.string(),
                                    "--restart " + out.string()}) {
      CAPTURE(args);
      const Outcome o = runner(args, fixtures + " ");
      CAPTURE(o.err);
      CHECK(o.code == 2);
      CHECK(o.err.find("is in use by another run (process " + std::to_string(holder) + ")") != std::string::npos);
      CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    }
    kill(holder, SIGKILL);  // the lock dies with its holder
    CHECK(exit_code(holder) == 128 + SIGKILL);
    const Outcome o = runner("--restart " + out.string() + " --set time.t_end=0.002", fixtures + " ");
    CAPTURE(o.err);
    CHECK(o.code == 0);
  }

  TEST_CASE("an --overwrite that fails before its first checkpoint leaves the old run, which --restart continues") {
    const fs::path out = fresh("overwrite-fails"), aside = fresh("overwrite-fails-snapshots");
    REQUIRE(runner("-m curvature2d --set grid.N=32 --set time.t_end=0.02 -o " + out.string()).code == 0);
    std::map<std::string, std::string> before;
    for (const char* f : {"checkpoint.bin", "config.toml", "run.json", "diagnostics.csv", "snapshots.pvd"})
      before[f] = read(out / f);
    // snapshots/ replaced by a file: the new run cannot create its snapshots folder.
    fs::rename(out / "snapshots", aside);
    std::ofstream(out / "snapshots") << "in the way\n";
    const Outcome o = runner("-m curvature2d --set grid.N=64 --set time.t_end=0.02 --overwrite -o " + out.string());
    CAPTURE(o.err);
    CHECK(o.code == 2);
    for (const auto& [f, bytes] : before) CHECK(read(out / f) == bytes);
    CHECK(!fs::exists(out / ".strand-previous"));
    fs::remove(out / "snapshots");
    fs::rename(aside, out / "snapshots");
    CHECK(runner("--restart " + out.string() + " --set time.t_end=0.03").code == 0);
  }

  TEST_CASE("--restart with a time.t_end before the time reached is bad input and changes nothing") {
    const fs::path out = fresh("restart-earlier");
    REQUIRE(runner("-m curvature2d --set grid.N=32 --set time.t_end=0.2 --set time.dt=0.01 -o " + out.string()).code ==
            0);
    const std::string json = read(out / "run.json");
    const Outcome o = runner("--restart " + out.string() + " --set time.t_end=0.05");
    CAPTURE(o.err);
    CHECK(o.code == 2);
    CHECK(o.err.find("time.t_end = 0.05 is before the time the run reached, t = 0.2") != std::string::npos);
    CHECK(read(out / "run.json") == json);
  }

  TEST_CASE("a rod interrupted three times and restarted writes the files of the run never stopped, byte for byte") {
    const std::string config = "-m kirchhoff -c " STRAND_TEST_DIR
                               "/bad_inputs/rod_ok.toml --set grid.N=128 --set time.dt=1e-4 --set time.t_end=5 "
                               "--set output.every=0.05 --set output.diagnostics_every=0.01";  // ~4 s
    const fs::path whole = fresh("rod-whole"), parts = fresh("rod-parts");
    REQUIRE(runner(config + " -o " + whole.string()).code == 0);
    int interrupted = 0;
    for (int i = 0; i < 3; ++i) {
      const pid_t pid = start(i == 0 ? config + " -o " + parts.string() : "--restart " + parts.string());
      REQUIRE(appears(parts / "checkpoint.bin"));
      std::this_thread::sleep_for(std::chrono::milliseconds(700));
      kill(pid, SIGINT);
      const int code = exit_code(pid);
      CHECK((code == 130 || code == 0));
      interrupted += code == 130;
    }
    CHECK(interrupted >= 2);  // the test is void unless the runs were cut
    const Outcome o = runner("--restart " + parts.string());
    CAPTURE(o.err);
    REQUIRE(o.code == 0);
    CHECK(read(whole / "diagnostics.csv") == read(parts / "diagnostics.csv"));
    CHECK(read(whole / "snapshots.pvd") == read(parts / "snapshots.pvd"));
    CHECK(snapshot_files(whole) == snapshot_files(parts));
    for (const auto& f : snapshot_files(whole)) CHECK(read(whole / "snapshots" / f) == read(parts / "snapshots" / f));
    // The drift is measured from the first state over the whole run, not from the last restart.
    const std::string drift = json_line(read(whole / "run.json"), "link");
    CHECK(!drift.empty());
    CHECK(json_line(read(parts / "run.json"), "link") == drift);
  }

  TEST_CASE("an invariant that starts at zero (a rod of link 0) reports its absolute drift") {
    const fs::path out = fresh("link-zero");
    const Outcome o = runner("-m kirchhoff -c " STRAND_TEST_DIR
                             "/bad_inputs/rod_ok.toml --set model.link=0 --set time.t_end=0.01 -o " +
                             out.string());
    CAPTURE(o.err);
    REQUIRE(o.code == 0);
    const std::string line = json_line(read(out / "run.json"), "link");
    REQUIRE(line.find(':') != std::string::npos);
    CAPTURE(line);
    CHECK(std::stod(line.substr(line.find(':') + 1)) < 1e-10);  // before: 2.95, relative to -6.9e-16
  }

  TEST_CASE("a closed stdout does not end the run (SIGPIPE ignored), and SIGHUP stops it as SIGTERM does") {
    const fs::path out = fresh("sigpipe");
    const std::string cmd = std::string(STRAND_RUNNER) + " -m curvature2d --set grid.N=64 --set time.t_end=0.05 -o " +
                            out.string() + " 2>/dev/null | head -c1 >/dev/null; exit ${PIPESTATUS[0]}";
    const int status = std::system(("timeout -s KILL 120 bash -c '" + cmd + "'").c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);  // before: 141, killed by SIGPIPE with no run.json
    CHECK(read(out / "run.json").find("\"status\": \"completed\"") != std::string::npos);

    const fs::path hup = fresh("sighup");
    const pid_t pid = start("-m slow_steps -o " + hup.string(), fixtures);
    REQUIRE(appears(hup / "checkpoint.bin"));
    kill(pid, SIGHUP);
    CHECK(exit_code(pid) == 130);
    CHECK(read(hup / "run.json").find("\"status\": \"interrupted\"") != std::string::npos);
  }

  TEST_CASE("inputs of any size: a 10 MB formula is cut in its error, large or endless files are refused unread") {
    const fs::path dir = fresh("big-inputs");
    fs::create_directories(dir);
    const std::string formula = "cos(2*pi*a) + " + std::string(10'000'000, '(');
    std::ofstream(dir / "long.toml") << "[curve]\nx = \"" << formula << "\"\ny = \"sin(2*pi*a)\"\n";
    Outcome o = runner("-m curvature2d -c " + (dir / "long.toml").string());
    CAPTURE(o.err.substr(0, 1000));
    CHECK(o.code == 2);
    CHECK(o.err.size() < 1000);
    CHECK(o.err.find("(" + std::to_string(formula.size()) + " characters)") != std::string::npos);

    std::ofstream(dir / "huge.toml").close();
    fs::resize_file(dir / "huge.toml", (64u << 20) + 1);  // sparse: no 64 MiB written
    o = runner("-m curvature2d -c " + (dir / "huge.toml").string());
    CAPTURE(o.err);
    CHECK(o.code == 2);
    CHECK(o.err.find("is 67108865 bytes, more than the 64 MiB an input file may be") != std::string::npos);
    std::ofstream(dir / "huge_points.toml") << "[curve]\nfile = \"huge.toml\"\n";
    o = runner("-m curvature2d -c " + (dir / "huge_points.toml").string());
    CHECK(o.code == 2);
    CHECK(o.err.find("more than the 64 MiB") != std::string::npos);

    fs::create_directory_symlink(dir / "nowhere", dir / "dangling");
    o = runner("-m curvature2d -o " + (dir / "dangling").string());
    CAPTURE(o.err);
    CHECK(o.code == 2);
    CHECK(o.err.find("is a symbolic link to nothing") != std::string::npos);

    o = runner("-m " + std::string(5000, 'a'));
    CHECK(o.code == 2);
    CHECK(o.err.size() < 300);
    CHECK(o.err.find("(5000 characters) is not a model name") != std::string::npos);
  }

  TEST_CASE("klein_majda reads filaments given as points and as a file, as it reads formulas") {
    const fs::path formulas = fresh("km-formulas"), points = fresh("km-points");
    const std::string dir = STRAND_TEST_DIR "/bad_inputs/";
    REQUIRE(runner("-m klein_majda -c " + dir + "pair_ok.toml -o " + formulas.string()).code == 0);
    const Outcome o = runner("-m klein_majda -c " + dir + "pair_points.toml -o " + points.string());
    CAPTURE(o.err);
    REQUIRE(o.code == 0);  // before: "filament[1].x: must be a string"
    // The straight filaments are interpolated exactly: the same rows to round-off.
    const auto a = lines(read(formulas / "diagnostics.csv")), b = lines(read(points / "diagnostics.csv"));
    REQUIRE(a.size() == b.size());
    CHECK(a[0] == b[0]);
    for (std::size_t r = 1; r < a.size(); ++r) {
      std::stringstream sa(a[r]), sb(b[r]);
      for (std::string x, y; std::getline(sa, x, ',') && std::getline(sb, y, ',');)
        CHECK(std::abs(std::stod(x) - std::stod(y)) <= 1e-12 * std::max(1.0, std::abs(std::stod(x))));
    }
  }
}

TEST_SUITE("reliability") {
  TEST_CASE(
      "an N whose run needs more memory than is available is refused with exit 2 and one line before allocating") {
    // A pretended small memory: the estimate (about 8 MiB at N = 65536) is above it.
    Outcome o = runner("-m curvature2d --set grid.N=65536 -o " + fresh("memory-small").string(),
                       "STRAND_MEMORY_AVAILABLE=4000000 ");
    CAPTURE(o.err);
    CHECK(o.code == 2);
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK(o.err.find("N = 65536 needs about") != std::string::npos);
    CHECK(o.err.find("GiB available (STRAND_MEMORY_AVAILABLE)") != std::string::npos);
    CHECK(!fs::exists(fs::temp_directory_path() / "strand-rel-memory-small"));  // refused before the folder
    // The largest N the kernel allows, on this machine's own memory: refused at once, not by
    // the allocator (the reparametrisation alone needs about 284 GiB).
    const auto start = std::chrono::steady_clock::now();
    o = runner("-m kirchhoff --set grid.N=268435456 -o " + fresh("memory-large").string());
    CAPTURE(o.err);
    CHECK(o.code == 2);
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
    CHECK(o.err.find("N = 268435456 needs about") != std::string::npos);
    // With enough memory pretended the same small run goes ahead.
    o = runner("-m curvature2d --set grid.N=64 --set time.t_end=0.001 -o " + fresh("memory-enough").string(),
               "STRAND_MEMORY_AVAILABLE=1e12 ");
    CHECK(o.code == 0);
  }
}

// The set-up at the largest N answers a signal (issue 25): over 20 s, so labelled slow.
TEST_SUITE("slow") {
  TEST_CASE(
      "SIGTERM at any moment of the set-up of a 1048576-point run ends it at once with exit 130 and leaves no run") {
    // The delays fall in the reparametrisation, the FFT plans, the first diagnostics (the rod's
    // O(N^2) writhe), the first snapshot and checkpoint, and the first step (its start-up
    // substeps) of curvature2d, whose set-up at this N takes ~10 s on a loaded 2-core machine.
    const std::vector<std::pair<std::string, double>> cases = {
        {"curvature2d", 0.2},  {"curvature2d", 1.0},  {"curvature2d", 3.0}, {"curvature2d", 6.0},
        {"curvature2d", 10.0}, {"curvature2d", 16.0}, {"kirchhoff", 2.0},   {"kirchhoff", 12.0}};
    double worst = 0.0;
    for (const auto& [model, delay] : cases) {
      const fs::path out = fresh("setup-signal");
      const pid_t pid = start("-m " + model + " --set grid.N=1048576 -o " + out.string());
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
      const auto sent = std::chrono::steady_clock::now();
      kill(pid, SIGTERM);
      const int code = exit_code(pid);
      const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
      const bool checkpointed = fs::exists(out / "checkpoint.bin");
      MESSAGE(model << " SIGTERM after " << delay << " s: exit " << code << " in " << latency << " s"
                    << std::string(checkpointed ? " (after the first checkpoint)" : ""));
      CAPTURE(model);
      CAPTURE(delay);
      CHECK(code == 130);
      CHECK(latency < 3.0);  // the claim is < 1 s (measured above); 3 s leaves room for a loaded machine
      worst = std::max(worst, latency);
      if (checkpointed) {
        CHECK(read(out / "run.json").find("\"status\": \"interrupted\"") != std::string::npos);
      } else {
        // A folder the run never checkpointed holds no run: another run takes it as it is.
        const Outcome o = runner("-m curvature2d --set grid.N=64 --set time.t_end=0.001 -o " + out.string());
        CAPTURE(o.err);
        CHECK(o.code == 0);
      }
    }
    MESSAGE("largest latency " << worst << " s");
  }
}
