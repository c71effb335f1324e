// Timing helper shared by the benchmarks.
#pragma once

#include <algorithm>
#include <chrono>
#include <limits>

namespace strand::bench {

// The least time per call of `call` over 5 batches of at least 0.05 s each (the machines are
// shared: the minimum is the figure least disturbed by other load).
template <class F>
double least_seconds_per_call(F&& call) {
  int reps = 1;
  double best = std::numeric_limits<double>::infinity();
  for (int batch = 0; batch < 5;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < reps; ++i) call();
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t < 0.05) {
      reps *= 2;
      continue;
    }
    best = std::min(best, t / reps);
    ++batch;
  }
  return best;
}

}  // namespace strand::bench
