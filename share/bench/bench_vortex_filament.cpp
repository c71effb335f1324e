// vortex_filament: the cost of one direct Biot-Savart velocity evaluation (biot_savart.hpp, the
// O(N^2) product-rule sum) against the total number of points N = 1k ... 8k, a closed trefoil
// knot, on 1 thread and on every OpenMP thread (the figures of plugins/vortex_filament/README.md).
//   build/bin/bench_vortex_filament
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "../../plugins/vortex_filament/biot_savart.hpp"
#include "least_time.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

int main() {
  using namespace strand::vortex_filament;
  constexpr double pi = std::numbers::pi;
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  fmt::print("{:>6} {:>14} {:>14} {:>18}\n", "N", "1 thread (s)", fmt::format("{} threads (s)", threads),
             "ns per pair (1)");
  for (int n = 1024; n <= 8192; n *= 2) {
    Eigen::Matrix3Xd x(3, n), xa(3, n), kb(3, n);
    for (int j = 0; j < n; ++j) {
      const double t = 2 * pi * j / n;
      x.col(j) << std::sin(t) + 2 * std::sin(2 * t), std::cos(t) - 2 * std::cos(2 * t), -std::sin(3 * t);
      xa.col(j) << std::cos(t) + 4 * std::cos(2 * t), -std::sin(t) + 4 * std::sin(2 * t), -3 * std::cos(3 * t);
      const Eigen::Vector3d b(-std::sin(t) - 8 * std::sin(2 * t), -std::cos(t) + 8 * std::cos(2 * t),
                              9 * std::sin(3 * t));
      kb.col(j) = xa.col(j).cross(b) / std::pow(xa.col(j).norm(), 3);
    }
    const BiotSavart sum(n, 2 * pi, {1e-3, 0.25}, 8);
    const std::vector<FilamentCurve> curves{{&x, &xa, &kb, Eigen::Vector3d::Zero(), 1.0}};
    auto call = [&] { return sum.velocity(curves).velocity[0](0, 0); };
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    const double one = strand::bench::least_seconds_per_call(call);
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    const double all = strand::bench::least_seconds_per_call(call);
    fmt::print("{:>6} {:>14.4g} {:>14.4g} {:>18.3g}\n", n, one, all, one / (double(n) * n) * 1e9);
  }
}
