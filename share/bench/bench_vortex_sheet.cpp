// bench_vortex_sheet: Birkhoff-Rott evaluation time at N = 1024 and 4096, one full right-hand
// side at N = 1024, and the whole fig09 run (the plugin's default.toml: N = 1024,
// dt = 1.25e-4, t -> 1.4).
//   cmake --build build --target bench_vortex_sheet && build/bin/bench_vortex_sheet [--no-fig09]
// OMP_NUM_THREADS sets the Birkhoff-Rott threads (default: all cores).
#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

#include "birkhoff_rott.hpp"
#include "model.hpp"
#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"

extern const char strand_vortex_sheet_default_toml[];

namespace {

double seconds_per_call(int n, int reps) {
  Eigen::ArrayXd a = Eigen::ArrayXd::LinSpaced(n, 0.0, 1.0 - 1.0 / n), u, v;
  const Eigen::ArrayXd x = a + 0.01 * (2 * std::numbers::pi * a).sin();
  const Eigen::ArrayXd y = -0.01 * (2 * std::numbers::pi * a).sin();
  const Eigen::ArrayXd g = Eigen::ArrayXd::Ones(n);
  strand::vortex_sheet::BirkhoffRott br(n);
  br.evaluate(x, y, g, 1.0, u, v);
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) br.evaluate(x, y, g, 1.0, u, v);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
}

}  // namespace

int main(int argc, char** argv) {
  fmt::print("threads: {}\n", omp_get_max_threads());
  for (int n : {1024, 4096}) {
    const double s = seconds_per_call(n, n == 1024 ? 2000 : 100);
    fmt::print("Birkhoff-Rott N = {:5d}: {:8.3f} ms per evaluation, {:.3f} ns per pair\n", n, 1e3 * s,
               1e9 * s / (0.5 * n * n));
  }
  strand::vortex_sheet::VortexSheet model;
  strand::Config config = strand::Config::from_string(strand_vortex_sheet_default_toml, "default.toml");
  if (argc > 1 && std::strcmp(argv[1], "--no-fig09") == 0) config.set("time.t_end=0.01");
  strand::validated_spec(model, config);
  strand::Simulation sim(model, config);
  {
    strand::State u = model.initial_state(), f = u;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < 500; ++r) model.rhs(0.0, u, f);
    fmt::print("full right-hand side N = 1024: {:.3f} ms\n",
               1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 500);
  }
  const strand::RunResult r = sim.run();
  fmt::print("fig09 (N = {}, dt = {:g}, t_end = {:g}, {}): {} steps, reached t = {:g}{}, wall {:.2f} s\n",
             sim.settings().n, sim.settings().dt, sim.settings().t_end, sim.settings().scheme, r.steps, r.t,
             r.blew_up ? " (BLEW UP: " + r.message + ")" : "", r.wall_seconds);
  return r.blew_up ? 1 : 0;
}
