// vortex_filament: the cost of one Biot-Savart velocity evaluation (biot_savart.hpp) against the
// total number of points N = 1k ... 64k, a closed trefoil knot: the direct O(N^2) sum and the
// treecode (treecode.hpp, [model] summation = "tree" at its default order, theta and band), with
// the tree's largest error against the direct sum relative to the largest speed, on every OpenMP
// thread (the figures of plugins/vortex_filament/README.md).
//   build/bin/bench_vortex_filament [order theta band [largest N]]   (the defaults: the model's, 65536)
// From N = 8192 on the direct sum is timed once (a call is seconds to a minute), below as the
// least of 5 batches.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <numbers>
#include <string>

#include "../../plugins/vortex_filament/biot_savart.hpp"
#include "least_time.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

int main(int argc, char** argv) {
  using namespace strand::vortex_filament;
  constexpr double pi = std::numbers::pi;
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  Summation tree{true};
  int largest = 65536;
  if (argc >= 4) tree = {true, std::stoi(argv[1]), std::stod(argv[2]), std::stoi(argv[3])};
  if (argc >= 5) largest = std::stoi(argv[4]);
  fmt::print("tree: order {}, theta {}, band {}; {} threads\n", tree.order, tree.theta, tree.band, threads);
  fmt::print("{:>6} {:>12} {:>12} {:>8} {:>12}\n", "N", "direct (s)", "tree (s)", "ratio", "tree error");
  for (int n = 1024; n <= largest; n *= 2) {
    Eigen::Matrix3Xd x(3, n), xa(3, n), kb(3, n);
    for (int j = 0; j < n; ++j) {
      const double t = 2 * pi * j / n;
      x.col(j) << std::sin(t) + 2 * std::sin(2 * t), std::cos(t) - 2 * std::cos(2 * t), -std::sin(3 * t);
      xa.col(j) << std::cos(t) + 4 * std::cos(2 * t), -std::sin(t) + 4 * std::sin(2 * t), -3 * std::cos(3 * t);
      const Eigen::Vector3d b(-std::sin(t) - 8 * std::sin(2 * t), -std::cos(t) + 8 * std::cos(2 * t),
                              9 * std::sin(3 * t));
      kb.col(j) = xa.col(j).cross(b) / std::pow(xa.col(j).norm(), 3);
    }
    const std::vector<FilamentCurve> curves{{&x, &xa, &kb, Eigen::Vector3d::Zero(), 1.0}};
    const BiotSavart direct(n, 2 * pi, {1e-3, 0.25}, 8), fast(n, 2 * pi, {1e-3, 0.25}, 8, tree);
    Eigen::Matrix3Xd exact;
    double direct_time = 0.0;
    if (n < 8192) {
      direct_time = strand::bench::least_seconds_per_call([&] { return direct.velocity(curves).velocity[0](0, 0); });
      exact = direct.velocity(curves).velocity[0];
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      exact = direct.velocity(curves).velocity[0];
      direct_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    const double tree_time =
        strand::bench::least_seconds_per_call([&] { return fast.velocity(curves).velocity[0](0, 0); });
    const Eigen::Matrix3Xd approximate = fast.velocity(curves).velocity[0];
    const double error = (approximate - exact).colwise().norm().maxCoeff() / exact.colwise().norm().maxCoeff();
    fmt::print("{:>6} {:>12.4g} {:>12.4g} {:>8.3g} {:>12.3g}\n", n, direct_time, tree_time, direct_time / tree_time,
               error);
  }
}
