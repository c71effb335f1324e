// The output's size and cost (kernel/src/run/output.cpp), measured through the runner as a user
// runs it:
//  - the rod (share/configs/rod.toml, N = 256): the size of one snapshot, .vtp (binary, zlib)
//    and its optional .csv twin ([output] csv = true), at t = 0 (a ring at rest: its velocity
//    zero, which compresses to nothing) and at t = 2.5 (writhing: every array busy);
//  - the paper's pair (klein_majda's default experiment, N = 1024 x 2 filaments) with a snapshot
//    every 0.005: wall time and folder size against the same run writing snapshots only at the
//    start and the end (output.every = 100, the diagnostics rows still every 0.005: the
//    computation alone), the least of 3 runs each.
//   build/bin/bench_output
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>

namespace fs = std::filesystem;

namespace {

// The least wall time of 3 runs of `runner -q <args> -o dir --overwrite` (the machines are shared).
double least_run_seconds(const std::string& args, const fs::path& dir) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    fs::remove_all(dir);
    const std::string command =
        fmt::format("OMP_NUM_THREADS=1 {} -q {} -o {} >/dev/null 2>&1", STRAND_RUNNER, args, dir.string());
    const auto t0 = std::chrono::steady_clock::now();
    const int code = std::system(command.c_str());
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    // The pair ends when its filaments meet: the event filaments_met, exit 0.
    if (code != 0) {
      std::fprintf(stderr, "bench_output: `%s` failed\n", command.c_str());
      std::exit(1);
    }
  }
  return best;
}

std::uintmax_t folder_bytes(const fs::path& dir) {
  std::uintmax_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) n += e.file_size();
  return n;
}

std::size_t snapshots(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir / "snapshots")) n += e.path().extension() == ".vtp";
  return n;
}

}  // namespace

int main() {
  const fs::path scratch = fs::temp_directory_path() / "strand-bench-output";
  fs::create_directories(scratch);
  {
    const fs::path dir = scratch / "rod";
    least_run_seconds(fmt::format("--model kirchhoff --config {}/share/configs/rod.toml --set time.t_end=2.5 "
                                  "--set output.every=2.5 --set output.csv=true",
                                  STRAND_SOURCE_DIR),
                      dir);
    const auto kb = [&](const char* name) { return fs::file_size(dir / "snapshots" / name) / 1e3; };
    std::printf(
        "rod snapshot (N = 256, kirchhoff, share/configs/rod.toml): at t = 0 .vtp %.1f KB, .csv twin %.1f KB; "
        "at t = 2.5 .vtp %.1f KB, .csv twin %.1f KB\n",
        kb("snap_000000.vtp"), kb("snap_000000.csv"), kb("snap_000001.vtp"), kb("snap_000001.csv"));
  }
  const fs::path dense = scratch / "pair-dense", sparse = scratch / "pair-alone";
  const double alone =
      least_run_seconds("--model klein_majda --set output.every=100 --set output.diagnostics_every=0.005", sparse);
  const double with = least_run_seconds("--model klein_majda --set output.every=0.005", dense);
  std::printf(
      "pair (klein_majda default, N = 1024 x 2, to the meeting at t ~ 0.79): computation alone %.3f s (%zu snapshots, "
      "%.2f MB); with a snapshot every 0.005 %.3f s (%zu snapshots, %.2f MB): %.2fx the computation\n",
      alone, snapshots(sparse), folder_bytes(sparse) / 1e6, with, snapshots(dense), folder_bytes(dense) / 1e6,
      with / alone);
  const double csv = least_run_seconds("--model klein_majda --set output.every=0.005 --set output.csv=true", dense);
  std::printf("the same with the .csv twins (output.csv = true): %.3f s, %.2f MB: %.2fx the computation\n", csv,
              folder_bytes(dense) / 1e6, csv / alone);
  fs::remove_all(scratch);
}
