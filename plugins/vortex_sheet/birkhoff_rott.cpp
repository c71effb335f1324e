#include "birkhoff_rott.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace strand::vortex_sheet {

namespace {

// sum_k g_k / (e - E_k) over one parity class, as (real, imag). The loop is a plain SIMD
// reduction; on x86-64 an AVX2 clone is chosen at load time when the CPU has it.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void source_sum(double ejr, double eji, const double* __restrict er, const double* __restrict ei,
                const double* __restrict gr, const double* __restrict gi, long m, double& out_r, double& out_i) {
  double sr = 0.0, si = 0.0;
#pragma omp simd reduction(+ : sr, si)
  for (long k = 0; k < m; ++k) {
    const double dr = ejr - er[k], di = eji - ei[k];
    const double inv = 1.0 / (dr * dr + di * di);
    sr += (gr[k] * dr + gi[k] * di) * inv;  // g conj(d) / |d|^2
    si += (gi[k] * dr - gr[k] * di) * inv;
  }
  out_r = sr;
  out_i = si;
}

}  // namespace

BirkhoffRott::BirkhoffRott(int n) : n_(n) {
  if (n < 4 || n % 2 != 0) throw std::invalid_argument("BirkhoffRott: N must be even and at least 4");
  for (int p = 0; p < 2; ++p) {
    er_[p].resize(n / 2);
    ei_[p].resize(n / 2);
    gr_[p].resize(n / 2);
    gi_[p].resize(n / 2);
  }
}

void BirkhoffRott::evaluate(const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& gamma,
                            double period, Eigen::ArrayXd& u, Eigen::ArrayXd& v) {
  if (x.size() != n_ || y.size() != n_ || gamma.size() != n_)
    throw std::invalid_argument("BirkhoffRott: size mismatch");
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const int m = n_ / 2;
  // The kernel depends on differences only: centring y keeps |E| = exp(-2 pi (y - ybar)) near 1.
  const double ybar = y.mean();
  double gsum[2] = {0.0, 0.0};
  for (int j = 0; j < n_; ++j) {
    const int p = j % 2, k = j / 2;
    const double mag = std::exp(-two_pi * (y[j] - ybar));
    const double c = mag * std::cos(two_pi * x[j]), s = mag * std::sin(two_pi * x[j]);
    er_[p][k] = c;
    ei_[p][k] = s;
    gr_[p][k] = gamma[j] * c;
    gi_[p][k] = gamma[j] * s;
    gsum[p] += gamma[j];
  }
  u.resize(n_);
  v.resize(n_);
  const double h = period / n_;
  // Threads only from N = 2048: below that one evaluation takes < 1 ms and a thread team's
  // barrier costs more than it saves whenever the cores are shared (measured: N = 1024 on a
  // loaded 2-core machine, 0.39 ms on 1 thread, 2.6 ms on 2).
  const long big = 2048;
#pragma omp parallel for schedule(static) if (n_ >= big)
  for (int j = 0; j < n_; ++j) {
    const int p = j % 2, q = 1 - p;  // sources: the other parity
    const int k = j / 2;
    double sr, si;
    source_sum(er_[p][k], ei_[p][k], er_[q].data(), ei_[q].data(), gr_[q].data(), gi_[q].data(), m, sr, si);
    // u - i v = h (gsum_q + 2 (sr + i si))
    u[j] = h * (gsum[q] + 2.0 * sr);
    v[j] = -h * 2.0 * si;
  }
}

}  // namespace strand::vortex_sheet
