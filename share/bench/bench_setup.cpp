// The set-up's cost against N: each model's default experiment at grid.N = 1024 ... 1048576,
// staged as the runner meets the stages (one run each, wall clock):
//   configure   validation, the grid's FFT plans, the model's configure (the curve read, ...)
//   initial     the initial state (the equal-arclength reparametrisation) and the first row of
//               diagnostics
//   snapshot    the first snapshot: the model's geometry and its .vtp written
//   checkpoint  the stepper built and the first checkpoint written
//   set-up      the sum: the time from the config to the first step
//   1st step    the first step (a multistep scheme's extrapolated start; the stiff symbols)
//   build/bin/bench_setup [--max-n N]
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "strand/plugin/plugin.hpp"
#include "strand/run/checkpoint.hpp"
#include "strand/run/output.hpp"
#include "strand/run/run_request.hpp"
#include "strand/run/simulation.hpp"

namespace fs = std::filesystem;

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

struct Stages {
  double configure = 0, initial = 0, snapshot = 0, checkpoint = 0, first_step = 0;
};

Stages set_up(const strand::PluginLoader& loader, const std::string& name, int n, const fs::path& dir) {
  const strand::PluginInfo info = loader.info(name);
  strand::LoadedModel model = loader.create(name);
  strand::RunRequest request(info);
  request.set(fmt::format("grid.N={}", n));
  Stages s;
  auto t = clock_type::now();
  const auto [config, spec] = request.resolve(*model);
  strand::Simulation sim(*model, config);
  s.configure = seconds_since(t);
  fs::remove_all(dir);
  strand::OutputFolder folder(dir, sim.settings().output_format, sim.settings().output_csv);
  const strand::RunSettings& rs = sim.settings();
  folder.set_run_info({name, rs.n, rs.scheme, rs.dt, rs.adaptive});
  folder.set_diagnostic_columns(sim.diagnostic_columns());
  bool stepped = false;
  strand::Observer obs;
  t = clock_type::now();
  obs.diagnostics = [&](double, const strand::State&, const std::vector<double>& d) {
    if (s.initial == 0) s.initial = seconds_since(t), t = clock_type::now();
    folder.add_diagnostics(0.0, d);
  };
  obs.snapshot = [&](double time, const strand::State& u) {
    folder.write_snapshot(time, model->geometry(u));
    if (s.snapshot == 0) s.snapshot = seconds_since(t), t = clock_type::now();
  };
  obs.checkpoint = [&](const strand::Checkpoint& c) {
    if (s.checkpoint != 0) return;
    strand::write_checkpoint(dir / "checkpoint.bin", name, c);
    s.checkpoint = seconds_since(t), t = clock_type::now();
  };
  obs.progress = [&](double, long, long, double) {
    if (!stepped) s.first_step = seconds_since(t);
    stepped = true;
  };
  obs.stop_requested = [&] { return stepped; };
  sim.run(obs);
  fs::remove_all(dir);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int max_n = 1 << 20;
  if (argc == 3 && std::strcmp(argv[1], "--max-n") == 0) max_n = std::atoi(argv[2]);
  const strand::PluginLoader loader;
  const fs::path dir = fs::temp_directory_path() / fmt::format("strand-bench-setup-{}", ::getpid());
  std::printf("%-12s %8s %10s %10s %10s %10s %10s %10s\n", "model", "N", "configure", "initial", "snapshot",
              "checkpoint", "set-up [s]", "1st step");
  for (const char* name : {"curvature2d", "curvature3d", "kirchhoff"})
    for (int n = 1024; n <= max_n; n *= 4) {
      const Stages s = set_up(loader, name, n, dir);
      const double total = s.configure + s.initial + s.snapshot + s.checkpoint;
      std::printf("%-12s %8d %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f\n", name, n, s.configure, s.initial, s.snapshot,
                  s.checkpoint, total, s.first_step);
      std::fflush(stdout);
      // An O(N^2) stage (the writhe) takes 16 times longer at each next N: not run.
      if (total > 10.0 && n < max_n) {
        std::printf("%-12s (larger N not run: this set-up took over 10 s, its O(N^2) part x16 at each next N)\n", name);
        break;
      }
    }
  return 0;
}
