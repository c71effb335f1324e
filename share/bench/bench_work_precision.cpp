// bench_work_precision: error at time.t_end against wall time and right-hand-side evaluations
// for fixed-step SBDF4 and SBDF2, adaptive ark324 / ark436 and the Cartesian explicit rk4
// reference, on fig06 (star, N = 1024, t = 0.2), fig12 (N = 512, t = 1.0) and fig09 (t = 1.4).
// The error is the one scan-dt uses (strand::accuracy_error: the model's accuracy columns
// against a reference run, here adaptive ark436 at rtol = atol = 1e-11 (fig09: 1e-10); the
// Cartesian runs, with the equal-arclength tangential velocity and the configured filter (without
// it its points grow a grid-scale instability), against a Cartesian run at half
// their step). The filtered cases (fig12, fig09) fix filter.dt, so that every run, whatever its
// steps, applies the same filter per unit time: they all approximate one problem; on fig09 the
// ARK pairs integrate the filter in their stiff part (filter.in_stiff_part), without which the
// after-step filter's first-order splitting error dominates the differences near the pinch.
// Each run is repeated (default 3 times) and the shortest wall time is reported: the machine is
// shared and a single short run's time is mostly noise.
//   cmake --build build --target bench_work_precision
//   build/bin/bench_work_precision [--repeat N] [fig06] [fig12] [fig09] > share/report/work_precision.csv
// Prints one CSV row per run: case, method, parameter (dt or rtol), error, wall seconds (the
// least of the repetitions), rhs evaluations, accepted and rejected steps.
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "run_case.hpp"

namespace {

using strand::bench::Outcome;
using strand::bench::run;

struct Case {
  std::string name, model, config;
  std::vector<std::string> sets;       // common to every run
  std::vector<std::string> cartesian;  // the Cartesian reference's formulation keys (empty: none)
  std::vector<double> sbdf4, sbdf2, rk4;
  double rk4_reference;  // the Cartesian runs' own reference dt
  std::vector<double> rtols;
  double reference_rtol;
};

void bench(const strand::PluginLoader& loader, const Case& c, int repeat) {
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> all = c.sets;
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  const auto tol = [](double r) {
    return std::vector<std::string>{fmt::format("time.rtol={:g}", r), fmt::format("time.atol={:g}", r)};
  };
  auto adaptive = [&](const char* scheme, double rtol) {
    std::vector<std::string> s = {fmt::format("time.scheme=\"{}\"", scheme), "time.adaptive=true"};
    for (auto& t : tol(rtol)) s.push_back(t);
    return with(s);
  };
  const Outcome ref = run(loader, c.model, c.config, adaptive("ark436", c.reference_rtol));
  if (ref.result.blew_up || ref.result.failed) {
    fmt::print(stderr, "{}: the reference run stopped: {}\n", c.name, ref.result.message);
    return;
  }
  auto report = [&](const std::string& method, double parameter, const std::vector<std::string>& sets,
                    const Outcome& ref) {
    Outcome o = run(loader, c.model, c.config, sets);
    for (int i = 1; i < repeat; ++i)
      o.result.wall_seconds = std::min(o.result.wall_seconds, run(loader, c.model, c.config, sets).result.wall_seconds);
    const double error = strand::bench::error_against(o, ref);
    fmt::print("{},{},{:g},{:.6e},{:.4f},{},{},{}\n", c.name, method, parameter, error, o.result.wall_seconds,
               o.result.rhs_evaluations, o.result.steps, o.result.rejected_steps);
    std::fflush(stdout);
  };
  for (double dt : c.sbdf4) report("sbdf4", dt, with({"time.scheme=\"sbdf4\"", fmt::format("time.dt={:g}", dt)}), ref);
  for (double dt : c.sbdf2) report("sbdf2", dt, with({"time.scheme=\"sbdf2\"", fmt::format("time.dt={:g}", dt)}), ref);
  for (const char* scheme : {"ark324", "ark436"})
    for (double r : c.rtols) report(fmt::format("{}-adaptive", scheme), r, adaptive(scheme, r), ref);
  if (c.rk4.empty()) return;
  // The Cartesian formulation against its own converged run (on fig12 its L(1.0) differs from
  // the intrinsic one's: see the report).
  auto cartesian = [&](double dt) {
    std::vector<std::string> s = c.cartesian;
    s.push_back(fmt::format("filter.dt={:g}", c.rk4.front()));  // the benchmarked step's filter per unit time
    s.push_back("time.scheme=\"rk4\"");
    s.push_back(fmt::format("time.dt={:g}", dt));
    return with(s);
  };
  const Outcome cref = run(loader, c.model, c.config, cartesian(c.rk4_reference));
  for (double dt : c.rk4) report("cartesian-rk4", dt, cartesian(dt), cref);
}

}  // namespace

int main(int argc, char** argv) {
  const strand::PluginLoader loader;
  const std::vector<Case> cases = {
      {"fig06",
       "curvature2d",
       STRAND_SOURCE_DIR "/share/configs/fig06.toml",
       {"grid.N=1024", "time.t_end=0.2", "run.closure_limit=0.001"},
       {},
       {1e-4, 5e-5, 2.5e-5, 1.25e-5},
       {5e-5, 2.5e-5, 1.25e-5},
       {},
       0.0,
       {1e-5, 1e-6, 1e-7, 1e-8},
       1e-11},
      {"fig12",
       "curvature3d",
       STRAND_SOURCE_DIR "/share/configs/fig12.toml",
       {"grid.N=512", "time.t_end=1.0", "filter.dt=5e-4"},
       {"model.formulation=\"cartesian-rk4\"", "model.tangential=\"arclength\""},
       {2e-3, 1e-3, 5e-4, 2.5e-4},
       {5e-4, 2.5e-4, 1.25e-4},
       {2.5e-5},
       1.25e-5,
       {1e-5, 3e-6, 1e-6, 1e-7, 1e-8},
       1e-11},
      {"fig09",
       "vortex_sheet",
       STRAND_SOURCE_DIR "/share/configs/fig09.toml",
       {"filter.dt=1.25e-4", "filter.in_stiff_part=true"},
       {},
       {},
       {2.5e-4, 1.25e-4},
       {},
       0.0,
       {1e-6, 1e-7, 1e-8},
       1e-10},
  };
  int repeat = 3;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else
      names.emplace_back(argv[i]);
  }
  fmt::print("case,method,parameter,error,wall_seconds,rhs_evaluations,steps,rejected_steps\n");
  for (const auto& c : cases)
    if (names.empty() || std::find(names.begin(), names.end(), c.name) != names.end()) bench(loader, c, repeat);
  return 0;
}
