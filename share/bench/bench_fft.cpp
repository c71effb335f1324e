// bench_fft: the FFTW plans a SpectralGrid uses (strand/spectral/grid.hpp), timed per size: a real
// transform pair (r2c then c2r, as forward + inverse and apply_symbol) and a complex pair (as
// derivatives()), with FFTW_ESTIMATE's heuristic plans against the plans from the wisdom compiled
// into the kernel (kernel/src/spectral/fft_wisdom.inc), in one run.
//   cmake --build build --target bench_fft && build/bin/bench_fft
//   build/bin/bench_fft --wisdom 16 32 ... > kernel/src/spectral/fft_wisdom.inc   (on an idle machine)
// --wisdom plans the grids' transforms with FFTW_PATIENT, which times candidate plans, and
// prints the wisdom as the source file the kernel compiles in.
#include <fftw3.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "least_time.hpp"
#include "strand/spectral/grid.hpp"

namespace {

const std::vector<int> bench_sizes = {64, 128, 256, 512, 1024, 4096};

// Plans of the transforms SpectralGrid makes (spectral.cpp's Plans), on buffers of the same
// shapes: FFTW keys wisdom by the problem (size, in or out of place, alignment), and the
// heuristic's plans must be made here, before a grid imports the compiled wisdom.
struct Transforms {
  double* real;
  fftw_complex *spec, *pair;
  fftw_plan r2c, c2r, forward, backward;
  explicit Transforms(int n) {
    real = fftw_alloc_real(n);
    spec = fftw_alloc_complex(n / 2 + 1);
    pair = fftw_alloc_complex(n);
    forward = fftw_plan_dft_1d(n, pair, pair, FFTW_FORWARD, FFTW_ESTIMATE);
    backward = fftw_plan_dft_1d(n, pair, pair, FFTW_BACKWARD, FFTW_ESTIMATE);
    r2c = fftw_plan_dft_r2c_1d(n, real, spec, FFTW_ESTIMATE);
    c2r = fftw_plan_dft_c2r_1d(n, spec, real, FFTW_ESTIMATE);
    for (int j = 0; j < n; ++j) real[j] = pair[j][0] = pair[j][1] = 1.0 / (1 + j % 7);
  }
  ~Transforms() {
    for (fftw_plan p : {r2c, c2r, forward, backward}) fftw_destroy_plan(p);
    fftw_free(real);
    fftw_free(spec);
    fftw_free(pair);
  }
};

struct Timing {
  double real_pair, complex_pair;  // seconds
};

Timing time_transforms(int n) {
  Transforms t(n);
  const double scale = 1.0 / n;
  Timing out;
  out.real_pair = strand::bench::least_seconds_per_call([&] {
    fftw_execute(t.r2c);
    fftw_execute(t.c2r);
    for (int j = 0; j < n; ++j) t.real[j] *= scale;  // keeps the data bounded
  });
  out.complex_pair = strand::bench::least_seconds_per_call([&] {
    fftw_execute(t.forward);
    fftw_execute(t.backward);
    for (int j = 0; j < n; ++j) t.pair[j][0] *= scale, t.pair[j][1] *= scale;
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--wisdom") == 0) {
    std::vector<int> sizes;
    for (int a = 2; a < argc; ++a) sizes.push_back(std::atoi(argv[a]));
    const std::string wisdom = strand::SpectralGrid::measure_wisdom(sizes);
    std::printf("// FFTW wisdom compiled into the kernel (spectral.cpp): FFTW_PATIENT plans of a SpectralGrid's\n");
    std::printf("// transforms for N =");
    for (int n : sizes) std::printf(" %d", n);
    std::printf(".\n// Made by share/bench/bench_fft --wisdom with those sizes, on an idle machine; do not edit.\n");
    std::printf("R\"(%s)\"\n", wisdom.c_str());
    return 0;
  }
  // The heuristic's plans first: FFTW serves FFTW_ESTIMATE from wisdom once it has some.
  std::vector<Timing> heuristic;
  for (int n : bench_sizes) heuristic.push_back(time_transforms(n));
  const strand::SpectralGrid grid(bench_sizes.front(), 1.0);  // imports the compiled wisdom
  std::printf("compiled wisdom: %s\n", strand::SpectralGrid::compiled_wisdom_accepted()
                                           ? "accepted by this FFTW"
                                           : "rejected by this FFTW (every plan is the heuristic's)");
  std::printf("%6s %18s %18s %8s %21s %21s %8s\n", "N", "real pair, ESTIMATE", "real pair, wisdom", "ratio",
              "complex pair, ESTIMATE", "complex pair, wisdom", "ratio");
  for (std::size_t i = 0; i < bench_sizes.size(); ++i) {
    const Timing w = time_transforms(bench_sizes[i]), e = heuristic[i];
    std::printf("%6d %15.3f us %15.3f us %8.2f %18.3f us %18.3f us %8.2f\n", bench_sizes[i], 1e6 * e.real_pair,
                1e6 * w.real_pair, e.real_pair / w.real_pair, 1e6 * e.complex_pair, 1e6 * w.complex_pair,
                e.complex_pair / w.complex_pair);
  }
}
