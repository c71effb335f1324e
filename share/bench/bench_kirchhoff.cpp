// Cost of the kirchhoff rod: the whole Fig. 15 run (the plugin's default experiment: N = 256,
// dt = 0.00125, 9600 steps, contact on, diagnostics every 0.1, no output files) with ars222 (the
// default), ark324 and ark436, and the same without contact, the least wall time of three runs and
// its CPU time (the machine is shared); the intrinsic step (the default scheme) beside the
// Cartesian RK4 step at N = 64 .. 512, and the stable step of each (the explicit one from the
// measured dt ~ 12 / N^2 of plugins/kirchhoff's test, the intrinsic one is the paper's dt,
// stable here).
//   build/bin/bench_kirchhoff
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>

#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/record.hpp"
#include "strand/run/simulation.hpp"
#include "strand/time/stepper.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Seconds per step of one formulation at N, past its start-up.
double step_seconds(int n, const std::vector<std::string>& sets, double dt) {
  using namespace strand;
  ModelPtr model = make_model(strand_plugin_entry());
  Config config = Config::from_string(strand_plugin_entry()->default_toml, "default.toml");
  config.set("grid.N=" + std::to_string(n));
  for (const auto& s : sets) config.set(s);
  validated_spec(*model, config);
  Simulation sim(*model, config);
  State u = model->initial_state();
  Stepper stepper(*model, sim.grid(), scheme_by_name(config.string("time.scheme")), dt);
  for (int i = 0; i < 5; ++i) stepper.step(u, i * dt);
  const int steps = 200;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) stepper.step(u, i * dt);
  return seconds_since(t0) / steps;
}
}  // namespace

int main() {
  using namespace strand;
  // The default (ars222, 2 right-hand sides a step), ark324 (4) and ark436 (6), at the paper's dt;
  // the least wall time of three runs (the machine is shared: single runs vary by 30 %).
  double default_wall = 0.0;  // Fig. 15 with the default scheme and contact
  const std::string scheme =
      Config::from_string(strand_plugin_entry()->default_toml, "default.toml").string("time.scheme");
  for (const char* scheme_name : {"ars222", "ark324", "ark436"})
    for (const char* contact : {"paper", "none"}) {
      double wall = INFINITY, cpu = INFINITY, link = 0.0;
      Record r;
      for (int repeat = 0; repeat < 3; ++repeat) {
        ModelPtr model = make_model(strand_plugin_entry());
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        r = record(*model, strand_plugin_entry()->default_toml,
                   {std::string("contact.kind=") + contact, std::string("time.scheme=") + scheme_name});
        const double seconds = seconds_since(t0);
        if (seconds < wall) wall = seconds, cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      }
      for (double v : r.column("link")) link = std::max(link, std::abs(v - 5.0));
      if (scheme_name == scheme && std::string(contact) == "paper") default_wall = wall;
      std::printf(
          "Fig. 15 (default experiment), %s, contact %s: t = %g in %ld steps, wall %.3f s, cpu %.3f s (least of 3), "
          "max "
          "|link - 5| %.2g%s\n",
          scheme_name, contact, r.result.t, r.result.steps, wall, cpu, link,
          r.result.blew_up ? " (stopped early)" : "");
    }
  std::printf(
      "\n    N  %s step [us]  cartesian-rk4 step [us]  explicit dt_max  steps per unit time, explicit / "
      "intrinsic at dt = 0.00125\n",
      scheme.c_str());
  double cartesian_256 = 0.0;
  for (int n : {64, 128, 256, 512}) {
    const double intrinsic = step_seconds(n, {"contact.kind=none"}, 0.00125);
    // The measured RK4 limit dt N^2 ~ 12 (test_cartesian.cpp); timed at half of it.
    const double dt_explicit = 12.0 / (static_cast<double>(n) * n);
    const double cartesian =
        step_seconds(n, {"contact.kind=none", "model.formulation=cartesian-rk4", "time.scheme=rk4"}, 0.5 * dt_explicit);
    if (n == 256) cartesian_256 = cartesian;
    std::printf("%5d  %16.1f  %23.1f  %15.3g  %.2g (wall per unit time %.1fx)\n", n, intrinsic * 1e6, cartesian * 1e6,
                dt_explicit, 0.00125 / dt_explicit, (cartesian / dt_explicit) / (intrinsic / 0.00125));
  }
  // The machine's speed varies from day to day; the Cartesian step's code does not change, so
  // the run's cost in Cartesian steps, both timed in this run, is the figure to compare.
  std::printf(
      "\nFig. 15 with %s and contact costs %.0f Cartesian RK4 steps at N = 256 (the two timed above): under 2 s "
      "while that step takes under %.1f us\n",
      scheme.c_str(), default_wall / cartesian_256, 2.0 / (default_wall / cartesian_256) * 1e6);
  return 0;
}
