// Per-step cost of curvature3d's kappa-omega formulation (SBDF4, the fig12 curve) at N = 256
// and 1024, beside one FFT forward + inverse pair of the same size (the least time of batches);
// one right-hand side of kappa-omega against one of the Cartesian reference (cartesian-rk4); and
// the wall time of the whole fig12 run (the model's default experiment, N = 256 to t = 1.4,
// with diagnostics).
//   build/bin/bench_curvature3d
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "least_time.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/record.hpp"
#include "strand/run/simulation.hpp"
#include "strand/time/stepper.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main() {
  using namespace strand;
  for (int n : {256, 1024}) {
    std::unique_ptr<Model, void (*)(Model*)> model(strand_plugin_entry()->create(), strand_plugin_entry()->destroy);
    Config config = Config::from_string(strand_plugin_entry()->default_toml, "default.toml");
    config.set("grid.N=" + std::to_string(n));
    validated_spec(*model, config);
    Simulation sim(*model, config);
    const SpectralGrid& grid = sim.grid();
    State u = model->initial_state();
    Stepper stepper(*model, grid, scheme_by_name("sbdf4"), 1e-4);
    for (int i = 0; i < 20; ++i) stepper.step(u, i * 1e-4);  // past the start-up steps
    double t = 20e-4;
    const double step = bench::least_seconds_per_call([&] {
      stepper.step(u, t);
      t += 1e-4;
    });
    const Field f = u.field(0);
    Field g(n);
    Spectrum h(grid.modes());
    const double fft = bench::least_seconds_per_call([&] {
      grid.forward(f, h);
      grid.inverse(h, g);
    });
    std::printf("N = %5d: kappa-omega step %8.2f us, FFT pair %6.2f us, ratio %.1f\n", n, step * 1e6, fft * 1e6,
                step / fft);
  }
  // One right-hand side and one step of each formulation: the intrinsic one (SBDF4, one
  // right-hand side a step) against the Cartesian reference (X_t = kappa N on the points with the
  // equal-arclength tangential velocity, rk4: four a step), both without a filter.
  struct Cost {
    double rhs, step;
  };
  for (int n : {256, 1024}) {
    const auto cost = [n](const std::vector<std::string>& sets, const char* scheme) {
      ModelPtr model = make_model(strand_plugin_entry());
      Config config = Config::from_string(strand_plugin_entry()->default_toml, "default.toml");
      config.set("grid.N=" + std::to_string(n));
      for (const std::string& s : sets) config.set(s);
      validated_spec(*model, config);
      Simulation sim(*model, config);
      State u = model->initial_state();
      State dudt(u.layout_ptr(), u.size());
      Cost c{};
      c.rhs = bench::least_seconds_per_call([&] { model->rhs(0.0, u, dudt); });
      Stepper stepper(*model, sim.grid(), scheme_by_name(scheme), 1e-6);
      double t = 0.0;
      for (int i = 0; i < 20; ++i, t += 1e-6) stepper.step(u, t);  // past the start-up steps
      c.step = bench::least_seconds_per_call([&] {
        stepper.step(u, t);
        t += 1e-6;
      });
      return c;
    };
    const Cost intrinsic = cost({}, "sbdf4");
    const Cost cartesian = cost({"model.formulation=\"cartesian-rk4\"", "time.scheme=\"rk4\""}, "rk4");
    std::printf("N = %5d: right-hand side kappa-omega %7.2f us, Cartesian %7.2f us, ratio %.2f\n", n,
                intrinsic.rhs * 1e6, cartesian.rhs * 1e6, intrinsic.rhs / cartesian.rhs);
    std::printf(
        "N = %5d: step per right-hand side kappa-omega (sbdf4) %7.2f us, Cartesian (rk4) %7.2f us, ratio %.2f\n", n,
        intrinsic.step * 1e6, cartesian.step / 4 * 1e6, intrinsic.step / (cartesian.step / 4));
  }
  {
    ModelPtr model = make_model(strand_plugin_entry());
    const auto t0 = std::chrono::steady_clock::now();
    const Record r = record(*model, strand_plugin_entry()->default_toml);
    std::printf("fig12 whole run (default experiment): reached t = %g in %ld steps, wall %.3f s\n", r.result.t,
                r.result.steps, seconds_since(t0));
  }
  return 0;
}
