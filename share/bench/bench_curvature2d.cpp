// Per-step cost of curvature2d (kappa-L, SBDF4) beside one forward + inverse FFT pair of the
// same size, on the ellipse of fig08.
//   ./build/bin/bench_curvature2d
#include <cstdio>

#include "least_time.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/simulation.hpp"
#include "strand/time/stepper.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

int main() {
  std::printf("%6s %16s %16s %10s\n", "N", "step [us]", "FFT pair [us]", "ratio");
  for (int n : {256, 1024}) {
    std::unique_ptr<strand::Model, void (*)(strand::Model*)> model(strand_plugin_entry()->create(),
                                                                   strand_plugin_entry()->destroy);
    strand::Config config = strand::Config::from_string(
        "[grid]\nN = " + std::to_string(n) +
            "\n[time]\ndt = 1e-5\nt_end = 1.0\n[curve]\nx = \"-2*sin(2*pi*a)\"\ny = \"cos(2*pi*a)\"\n",
        "bench");
    strand::validated_spec(*model, config);
    strand::Simulation sim(*model, config);
    strand::State u = model->initial_state();
    strand::Stepper stepper(*model, sim.grid(), strand::scheme_by_name("sbdf4"), 1e-5);
    for (int i = 0; i < 8; ++i) stepper.step(u, i * 1e-5);  // past the start-up steps
    double t = 8e-5;
    const double step = strand::bench::least_seconds_per_call([&] {
      stepper.step(u, t);
      t += 1e-5;
    });
    const strand::Field f = u.field(0);
    strand::Spectrum fhat(sim.grid().modes());
    strand::Field back(n);
    const double fft = strand::bench::least_seconds_per_call([&] {
      sim.grid().forward(f, fhat);
      sim.grid().inverse(fhat, back);
    });
    std::printf("%6d %16.2f %16.3f %10.1f\n", n, 1e6 * step, 1e6 * fft, step / fft);
  }
  return 0;
}
