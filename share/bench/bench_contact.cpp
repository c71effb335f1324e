// bench_contact: one self-contact force evaluation (strand/forces/contact.hpp, the Fig. 15 law) with
// the block search (the default), the cell list and the O(N^2) direct loop, at N = 256 .. 16384, on a tightly coiled
// closed curve: a ring wound q = N/32 times around a torus of tube radius 5.1 ds, neighbouring turns 6 ds apart along
// the centre circle (2 .. 5.75 ds on the inner equator, 10 .. 6.25 ds on the outer as q grows), so every node has
// partners on the adjacent turns at any N (pairs/N ~ 31 from N = 1024 on). time/N flat means O(N), time/N^2 flat means
// O(N^2); pairs/N and cand./N (distances computed per node) are the work per node, which the fast searches' time/N
// follows.
//   cmake --build build --target bench_contact && build/bin/bench_contact
#include <cmath>
#include <cstdio>
#include <numbers>

#include "least_time.hpp"
#include "strand/forces/contact.hpp"

namespace {

constexpr double pi = std::numbers::pi;

// (R + a cos q t) (cos t, sin t) + a sin q t e_z at t_j = 2 pi j / N, with ds = 1 nominal.
Eigen::Matrix3Xd coil(int n) {
  const int q = n / 32;
  const double a = 32 / (2 * pi), r = 6.0 * q / (2 * pi);
  Eigen::Matrix3Xd x(3, n);
  for (int j = 0; j < n; ++j) {
    const double t = 2 * pi * j / n;
    x.col(j) << (r + a * std::cos(q * t)) * std::cos(t), (r + a * std::cos(q * t)) * std::sin(t), a * std::sin(q * t);
  }
  return x;
}

// One force evaluation, past the warm-up call that allocates the buffers.
double seconds_per_call(strand::SelfContact& contact, const Eigen::Matrix3Xd& x, double ds) {
  contact.force(x, ds);
  return strand::bench::least_seconds_per_call([&] { contact.force(x, ds); });
}

}  // namespace

int main() {
  using strand::SelfContact;
  std::printf("%6s %8s %8s %8s %12s %14s %11s %13s %12s %16s\n", "N", "pairs/N", "cand./N", "min d/ds", "blocks [us]",
              "blocks/N [ns]", "cells [us]", "cells/N [ns]", "direct [us]", "direct/N^2 [ns]");
  for (int n : {256, 512, 1024, 2048, 4096, 8192, 16384}) {
    const Eigen::Matrix3Xd x = coil(n);
    double length = 0;
    for (int j = 0; j < n; ++j) length += (x.col((j + 1) % n) - x.col(j)).norm();
    const double ds = length / n;
    SelfContact blocks(strand::ContactLaw::fig15(), SelfContact::Search::blocks);
    SelfContact cells(strand::ContactLaw::fig15(), SelfContact::Search::cells);
    SelfContact direct(strand::ContactLaw::fig15(), SelfContact::Search::direct);
    const double tb = seconds_per_call(blocks, x, ds), tc = seconds_per_call(cells, x, ds);
    const double td = seconds_per_call(direct, x, ds);
    const Eigen::Matrix3Xd reference = direct.force(x, ds);
    const bool same = (cells.force(x, ds).array() == reference.array()).all() &&
                      (blocks.force(x, ds).array() == reference.array()).all();
    std::printf("%6d %8.1f %8.1f %8.3f %12.1f %14.1f %11.1f %13.1f %12.1f %16.3f%s\n", n,
                double(blocks.stats().pairs) / n, double(blocks.stats().candidates) / n, blocks.stats().min_distance,
                tb * 1e6, tb / n * 1e9, tc * 1e6, tc / n * 1e9, td * 1e6, td / (double(n) * n) * 1e9,
                same ? "" : "  (searches differ!)");
  }
  return 0;
}
