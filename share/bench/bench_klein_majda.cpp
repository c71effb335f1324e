// klein_majda: the paper's pair (share/configs/fig17.toml, the model's default experiment:
// N = 1024, dt = 0.00125, CNLF, to t = 0.79, where the filaments meet), wall and CPU time of
// the whole run; then, for n = 2, 4, 8 filaments at N = 1024, the cost of one CNLF step and of
// the interaction alone (the induced velocity of every filament, partner alpha and z).
//   build/bin/bench_klein_majda
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <string>

#include "strand/forces/interaction.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/record.hpp"
#include "strand/run/simulation.hpp"
#include "strand/time/stepper.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
double cpu_since(std::clock_t c0) { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }

// n perturbed filaments along z on a circle of radius 2, circulations alternating +1, -1.
std::string bundle(int n, const std::string& partner) {
  std::string toml = fmt::format(
      "[grid]\nN = 1024\nperiod = 6.283185307179586\n[time]\ndt = 0.00125\nt_end = 1.0\n[model]\npartner = "
      "\"{}\"\ndistance = \"planar\"\n",
      partner);
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / n;
    toml += fmt::format(
        "[[filament]]\nx = \"{:.17g} + 0.1*cos(a + {})\"\ny = \"{:.17g} + 0.1*sin(a + {})\"\nz = \"a\"\n"
        "shift = [0.0, 0.0, 6.283185307179586]\ncirculation = {}\n",
        2.0 * std::cos(phi), i, 2.0 * std::sin(phi), i, i % 2 == 0 ? 1.0 : -1.0);
  }
  return toml;
}

}  // namespace

int main() {
  using namespace strand;
  {
    ModelPtr model = make_model(strand_plugin_entry());
    const auto t0 = Clock::now();
    const std::clock_t c0 = std::clock();
    const Record r = record(*model, strand_plugin_entry()->default_toml);
    std::printf(
        "fig17 whole run (N = 1024, dt = 0.00125, cnlf): stopped at t = %g after %ld steps (%s), wall %.3f s, "
        "cpu %.3f s\n",
        r.result.t, r.result.steps, r.result.event ? "the filaments met" : r.result.blew_up ? "blew up" : "completed", seconds_since(t0),
        cpu_since(c0));
  }
  for (const char* partner : {"alpha", "z"}) {
    for (int n : {2, 4, 8}) {
      ModelPtr model = make_model(strand_plugin_entry());
      Config config = Config::from_string(bundle(n, partner), "bundle.toml");
      validated_spec(*model, config);
      Simulation sim(*model, config);
      State u = model->initial_state();
      Stepper stepper(*model, sim.grid(), scheme_by_name("cnlf"), 0.00125);
      for (int i = 0; i < 5; ++i) stepper.step(u, i * 0.00125);  // past the start-up steps
      const int steps = 100;
      std::clock_t c0 = std::clock();
      for (int i = 0; i < steps; ++i) stepper.step(u, i * 0.00125);
      const double step = cpu_since(c0) / steps;
      std::vector<Eigen::Matrix3Xd> points;
      for (const CurveGeometry& g : model->geometry(u)) points.push_back(g.points);
      std::vector<interaction::FilamentPoints> in;
      for (int i = 0; i < n; ++i)
        in.push_back({&points[static_cast<std::size_t>(i)], {0, 0, 2 * std::numbers::pi}, 1.0});
      interaction::Interaction law;
      law.partner = std::string(partner) == "z" ? interaction::Partner::z : interaction::Partner::alpha;
      law.distance = interaction::Distance::planar;
      const int reps = 100;
      c0 = std::clock();
      double sink = 0.0;
      for (int i = 0; i < reps; ++i) sink += interaction::induced_velocity(in, law).closest.distance;
      const double interaction = cpu_since(c0) / reps;
      std::printf(
          "partner %-5s n = %d: cnlf step %7.1f us (%6.1f us per filament), interaction %7.1f us (%5.1f us "
          "per ordered pair) [%g]\n",
          partner, n, step * 1e6, step * 1e6 / n, interaction * 1e6, interaction * 1e6 / (n * (n - 1)), sink / reps);
    }
  }
  return 0;
}
