// runner sweep end to end: the points of --vary lists, ranges and --zip; the same sweep.csv
// whatever the parallelism (-j 1, -j 2, MPI ranks); a sweep stopped half-way (SIGINT, or its
// process killed) completed by a rerun that redoes no finished point; failed points rerun; a
// bad --vary refused before any point runs.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code;
  std::string out, err;
};

// A shell command's exit code, stdout and stderr.
Outcome shell(const std::string& cmd) {
  const fs::path err = fs::temp_directory_path() / ("strand-sweep-stderr-" + std::to_string(getpid()) + ".txt");
  FILE* p = popen((cmd + " 2>" + err.string()).c_str(), "r");
  std::string out;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, ss.str()};
}

// The runner with `args`; `env` prefixes the command (e.g. "STRAND_PLUGIN_PATH=dir ").
Outcome runner(const std::string& args, const std::string& env = "") { return shell(env + STRAND_RUNNER + " " + args); }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string item; std::getline(ss, item, sep);) out.push_back(item);
  return out;
}

std::vector<std::string> lines(const std::string& text) { return split(text, '\n'); }

// sweep.csv without its wall_seconds column: the part that must not depend on how the points
// were scheduled.
std::string without_wall_time(const fs::path& csv) {
  const auto rows = lines(read(csv));
  REQUIRE(!rows.empty());
  const auto header = split(rows[0], ',');
  std::size_t wall = header.size();
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == "wall_seconds") wall = i;
  REQUIRE(wall < header.size());
  std::string out;
  for (const auto& r : rows) {
    const auto f = split(r, ',');  // the test's messages hold no comma before wall_seconds
    for (std::size_t i = 0; i < f.size(); ++i)
      if (i != wall) out += f[i] + (i + 1 < f.size() ? "," : "");
    out += "\n";
  }
  return out;
}

// The value of `column` in each row of sweep.csv, in point order.
std::vector<std::string> column(const fs::path& csv, const std::string& name) {
  const auto rows = lines(read(csv));
  const auto header = split(rows.at(0), ',');
  std::vector<std::string> out;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto f = split(rows[r], ',');
    for (std::size_t i = 0; i < header.size() && i < f.size(); ++i)
      if (header[i] == name) out.push_back(f[i]);
  }
  return out;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

// A circle of radius 0.25 shrinking by curvature under explicit RK4, N and dt varied: its
// stiff term (k / r)^2 makes the finer grid unstable (N = 32 blows up at these dt, N = 16
// does not), so the six points (N = 16, 32) x (dt = 1e-3, 2e-3, 4e-3) hold both kinds of row.
const fs::path config_dir = fs::temp_directory_path() / "strand-sweep-configs";
std::string circle_config() {
  fs::create_directories(config_dir);
  const fs::path p = config_dir / ("circle-" + std::to_string(getpid()) + ".toml");
  write(p, R"toml([grid]
N = 16
[time]
dt = 0.001
t_end = 0.01
scheme = "rk4"
[output]
every = 0.005
[curve]
x = "0.25*cos(2*pi*a)"
y = "0.25*sin(2*pi*a)"
)toml");
  return p.string();
}
const std::string six_points = " --vary grid.N=16,32 --vary time.dt=log:1e-3:4e-3:3";

// Waits until `done` holds (up to a minute).
template <class F>
bool wait_for(F done) {
  for (int i = 0; i < 6000; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

std::string fmt_point(std::size_t i) { return "p000" + std::to_string(i + 1); }

bool completed(const fs::path& point) { return read(point / "run.json").find("\"completed\"") != std::string::npos; }

}  // namespace

TEST_SUITE("sweep") {
  TEST_CASE("--list prints the Cartesian product with the last --vary fastest and --zip pairs the lists") {
    const std::string cfg = circle_config();
    const Outcome product =
        runner("sweep -m curvature2d -c " + cfg + " --vary time.dt=log:1e-3:1e-1:3 --vary grid.N=16,32 --list");
    REQUIRE(product.code == 0);
    CHECK(product.out ==
          "p0001 time.dt=0.001 grid.N=16\np0002 time.dt=0.001 grid.N=32\np0003 time.dt=0.01 grid.N=16\n"
          "p0004 time.dt=0.01 grid.N=32\np0005 time.dt=0.1 grid.N=16\np0006 time.dt=0.1 grid.N=32\n");
    // Range values with 15 significant digits: 0.1 + 0.2 is listed as 0.3.
    const Outcome linear = runner("sweep -m curvature2d -c " + cfg + " --vary output.every=0.1:1.1:11 --list");
    REQUIRE(linear.code == 0);
    const auto listed = lines(linear.out);
    REQUIRE(listed.size() == 11);
    const char* values[] = {"0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1", "1.1"};
    for (std::size_t i = 0; i < 11; ++i) CHECK(split(listed[i], ' ').at(1) == std::string("output.every=") + values[i]);
    const Outcome zip = runner("sweep -m curvature2d -c " + cfg +
                               " --zip --vary time.t_end=0:0.01:5 --vary grid.N=8:24:5 --list --set time.t_end=1");
    CHECK(zip.code == 2);  // t_end = 0 is out of range: refused before listing
    const Outcome zipped =
        runner("sweep -m curvature2d -c " + cfg + " --zip --vary time.t_end=0.01:0.03:5 --vary grid.N=8:24:5 --list");
    REQUIRE(zipped.code == 0);
    CHECK(zipped.out ==
          "p0001 time.t_end=0.01 grid.N=8\np0002 time.t_end=0.015 grid.N=12\np0003 time.t_end=0.02 grid.N=16\n"
          "p0004 time.t_end=0.025 grid.N=20\np0005 time.t_end=0.03 grid.N=24\n");
  }

  TEST_CASE("a bad --vary is one line and exit 2 before any point runs") {
    const std::string cfg = circle_config();
    const fs::path out = fs::temp_directory_path() / "strand-sweep-bad";
    const std::pair<const char*, const char*> cases[] = {
        {"--vary time.dtt=1e-3,2e-3", "--vary time.dtt=1e-3,2e-3: unknown key 'time.dtt' (did you mean 'time.dt'?)"},
        {"--vary time.dt=", "--vary time.dt=: empty list of values"},
        {"--vary time.dt=1e-3,,2e-3", "--vary time.dt=1e-3,,2e-3: value 2 of the list is empty"},
        {"--vary time.dt=1e-3:1e-2:0", "--vary time.dt=1e-3:1e-2:0: count 0: a range needs at least 1 value"},
        {"--vary time.dt=log:0:1:3", "--vary time.dt=log:0:1:3: a log range needs start > 0 and stop > 0"},
        {"--vary grid.N=16,32.5", "--vary grid.N=16,32.5: grid.N = 32.5: must be an integer"},
        {"--vary grid.N=16:32:4", "--vary grid.N=16:32:4: grid.N = 21.3333333333333: must be an integer"},
        {"--vary time.scheme=sbdf2,sbdf9", "--vary time.scheme=sbdf2,sbdf9: time.scheme = \"sbdf9\": must be one of"},
        {"--zip --vary grid.N=16,32 --vary time.dt=1e-3", "--zip: --vary time.dt has 1 values but --vary grid.N has 2"},
        {"--vary N=16,32", "--vary N=16,32: the key must be section.key"},
    };
    for (const auto& [args, expected] : cases) {
      CAPTURE(args);
      fs::remove_all(out);
      const Outcome o = runner("sweep -m curvature2d -c " + cfg + " " + args + " -o " + out.string());
      CAPTURE(o.err);
      CHECK(o.code == 2);
      CHECK(o.err.rfind("error: ", 0) == 0);
      CHECK(o.err.find(expected) != std::string::npos);
      CHECK(lines(o.err).size() == 1);
      CHECK(!fs::exists(out));  // nothing ran, nothing was written
    }
  }

  TEST_CASE("a 6-point sweep gives the same sweep.csv with -j 1 and -j 2 and on 3 MPI ranks") {
    const std::string cfg = circle_config();
    const std::string sweep = "sweep -q -m curvature2d -c " + cfg + six_points + " -o ";
    const fs::path one = fs::temp_directory_path() / "strand-sweep-j1",
                   two = fs::temp_directory_path() / "strand-sweep-j2";
    fs::remove_all(one), fs::remove_all(two);
    REQUIRE(runner(sweep + one.string() + " -j 1").code == 0);  // blown-up points do not fail the sweep
    REQUIRE(runner(sweep + two.string() + " -j 2").code == 0);
    const std::string reference = without_wall_time(one / "sweep.csv");
    CHECK(lines(reference).size() == 7);
    CHECK(reference == without_wall_time(two / "sweep.csv"));
    // Each row is what the plain runner gives for its point: the exit code, run.json's numbers.
    const auto status = column(one / "sweep.csv", "status"), code = column(one / "sweep.csv", "exit_code");
    const auto steps = column(one / "sweep.csv", "steps");
    const char* values[][2] = {{"16", "0.001"}, {"16", "0.002"}, {"16", "0.004"},
                               {"32", "0.001"}, {"32", "0.002"}, {"32", "0.004"}};
    const fs::path alone = fs::temp_directory_path() / ("strand-sweep-alone-" + std::to_string(getpid()));
    for (std::size_t i = 0; i < 6; ++i) {
      CAPTURE(i);
      fs::remove_all(alone);
      const Outcome o = runner("-q -m curvature2d -c " + cfg + " --set grid.N=" + values[i][0] +
                               " --set time.dt=" + values[i][1] + " -o " + alone.string());
      CHECK(code[i] == std::to_string(o.code));
      CHECK(status[i] == (o.code == 0 ? "completed" : "blew_up"));
      const std::string json = read(alone / "run.json");
      CHECK(json.find("\"steps\": " + steps[i] + ",") != std::string::npos);
      CHECK(read(one / fmt_point(i) / "diagnostics.csv") == read(alone / "diagnostics.csv"));
    }
    CHECK(std::count(status.begin(), status.end(), "completed") > 0);
    CHECK(std::count(status.begin(), status.end(), "blew_up") > 0);
    // Every point is an ordinary run folder with its own values in its config.
    CHECK(read(one / "p0004" / "config.toml").find("N = 32") != std::string::npos);
    CHECK(read(one / "p0004" / "config.toml").find("dt = 0.001") != std::string::npos);
    // The final diagnostics of a point are the last row of its diagnostics.csv.
    const auto diag = lines(read(one / "p0001" / "diagnostics.csv"));
    CHECK(column(one / "sweep.csv", "L")[0] == split(diag.back(), ',')[1]);
#ifdef STRAND_MPIEXEC
    const fs::path ranks = fs::temp_directory_path() / "strand-sweep-mpi";
    fs::remove_all(ranks);
    // CI runs as root, which Open MPI refuses unless told.
    const Outcome mpi = shell("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " STRAND_MPIEXEC
                              " --oversubscribe -n 3 " STRAND_RUNNER " " +
                              sweep + ranks.string());
    CAPTURE(mpi.err);
    REQUIRE(mpi.code == 0);
    CHECK(reference == without_wall_time(ranks / "sweep.csv"));
#else
    MESSAGE("built without MPI (STRAND_MPI): the sweep on 3 ranks is not run");
#endif
  }

  TEST_CASE("a sweep stopped half-way is completed by a rerun that redoes no finished point") {
    // Four points at -j 1, the third ten times as long as the others (5000 steps), stopped
    // while it runs: by SIGINT (it is interrupted and checkpoints) and by SIGKILL of the sweep
    // (it is stopped by PR_SET_PDEATHSIG). The rerun continues it from its checkpoint and must
    // end with the sweep.csv of a sweep never stopped.
    const std::string cfg = circle_config();
    const std::string args =
        "sweep -q -m curvature2d -c " + cfg +
        " --set time.scheme=sbdf2 --set grid.N=128 --set time.dt=2e-6 --set output.every=0.0005 --zip"
        " --vary time.t_end=0.001,0.001,0.01,0.001"
        " --vary 'curve.x=0.25*cos(2*pi*a),0.26*cos(2*pi*a),0.27*cos(2*pi*a),0.28*cos(2*pi*a)' -o ";
    const fs::path whole = fs::temp_directory_path() / "strand-sweep-whole";
    fs::remove_all(whole);
    REQUIRE(runner(args + whole.string() + " -j 2").code == 0);
    // Third variant: SIGINT, then the checkpoint damaged: the point is run again from scratch.
    for (const int variant : {0, 1, 2}) {
      CAPTURE(variant);
      const int sig = variant == 1 ? SIGKILL : SIGINT;
      const bool damaged = variant == 2;
      const fs::path out = fs::temp_directory_path() / "strand-sweep-stopped";
      fs::remove_all(out);
      const std::string cmd = std::string(STRAND_RUNNER) + " " + args + out.string() + " -j 1";
      const pid_t pid = fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {
        execl("/bin/sh", "sh", "-c", ("exec " + cmd + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      // Two points done and the third running (its first checkpoint written).
      REQUIRE(wait_for([&] { return completed(out / "p0002") && fs::exists(out / "p0003" / "checkpoint.bin"); }));
      kill(pid, sig);
      int status = 0;
      waitpid(pid, &status, 0);
      if (sig == SIGINT) CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 130));
      // The orphaned point stops by itself (SIGKILL) and leaves its checkpoint.
      REQUIRE(wait_for([&] { return fs::exists(out / "p0003" / "run.json"); }));
      CHECK(read(out / "p0003" / "run.json").find("\"interrupted\"") != std::string::npos);
      CHECK(!fs::exists(out / "p0004"));
      const std::string first = read(out / "p0001" / "run.json"), second = read(out / "p0002" / "run.json");
      const auto snap0 = fs::last_write_time(out / "p0003" / "snapshots" / "snap_000000.vtp");
      if (damaged) write(out / "p0003" / "checkpoint.bin", "not a checkpoint");
      const Outcome rerun = runner(args + out.string() + " -j 2");
      CAPTURE(rerun.err);
      CHECK(rerun.code == 0);
      CHECK(read(out / "p0001" / "run.json") == first);  // not rerun: its wall time is the first run's
      CHECK(read(out / "p0002" / "run.json") == second);
      // The interrupted point was continued from its checkpoint, not run again from t = 0 (unless
      // the checkpoint was damaged).
      CHECK((fs::last_write_time(out / "p0003" / "snapshots" / "snap_000000.vtp") == snap0) == !damaged);
      CHECK(read(out / "p0003" / "run.json").find("\"completed\"") != std::string::npos);
      CHECK(without_wall_time(out / "sweep.csv") == without_wall_time(whole / "sweep.csv"));
    }
  }

  TEST_CASE("a rerun reruns failed points from scratch and keeps finished ones but refuses another sweep") {
    // fixtures/throws_midrun.cpp throws once t > 0.005: t_end = 0.004 completes, 0.01 fails.
    const std::string env = "STRAND_PLUGIN_PATH=" STRAND_FIXTURE_DIR " ";
    const fs::path out = fs::temp_directory_path() / "strand-sweep-failed";
    fs::remove_all(out);
    const std::string args = "sweep -q -m throws_midrun --vary time.t_end=0.004,0.01 -o " + out.string();
    const Outcome first = runner(args, env);
    CHECK(first.code == 5);
    CHECK(lines(first.err).size() == 1);
    CHECK(column(out / "sweep.csv", "status") == std::vector<std::string>{"completed", "failed"});
    CHECK(column(out / "sweep.csv", "exit_code") == std::vector<std::string>{"0", "5"});
    write(out / "p0002" / "stale.txt", "left by the failed run");
    const std::string kept = read(out / "p0001" / "run.json");
    const Outcome again = runner(args, env);
    CHECK(again.code == 5);
    CHECK(read(out / "p0001" / "run.json") == kept);
    CHECK(!fs::exists(out / "p0002" / "stale.txt"));  // the failed point's folder was emptied
    CHECK(column(out / "sweep.csv", "status") == std::vector<std::string>{"completed", "failed"});
    const Outcome other = runner("sweep -q -m throws_midrun --vary time.t_end=0.004,0.003 -o " + out.string(), env);
    CHECK(other.code == 2);
    CHECK(other.err.find("holds another sweep") != std::string::npos);
  }

  TEST_CASE("--point K runs one point without sweep.csv and the plain sweep afterwards collects them") {
    const std::string cfg = circle_config();
    const fs::path out = fs::temp_directory_path() / "strand-sweep-points";
    fs::remove_all(out);
    const std::string args = "sweep -q -m curvature2d -c " + cfg + six_points + " -o " + out.string();
    for (int k = 1; k <= 6; ++k) CHECK(runner(args + " --point " + std::to_string(k)).code == 0);
    CHECK(!fs::exists(out / "sweep.csv"));
    const std::string p1 = read(out / "p0001" / "run.json");
    REQUIRE(runner(args).code == 0);
    CHECK(read(out / "p0001" / "run.json") == p1);
    const fs::path whole = fs::temp_directory_path() / "strand-sweep-all-points";
    fs::remove_all(whole);
    REQUIRE(runner("sweep -q -m curvature2d -c " + cfg + six_points + " -o " + whole.string()).code == 0);
    CHECK(without_wall_time(out / "sweep.csv") == without_wall_time(whole / "sweep.csv"));
    CHECK(runner(args + " --point 7").code == 2);
  }
}
