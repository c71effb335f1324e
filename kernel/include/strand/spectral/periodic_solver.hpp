// Periodic variable-coefficient solve on a spectral grid:
//   (d_ss - c(s)) y = r,   d_s = (1/s_alpha) d_alpha,  y periodic,
// with c >= 0 and not identically zero (the Kirchhoff rod's tension equation
// F_T,ss - kappa^2 F_T = rhs, solved at every right-hand-side evaluation).
//
// Method: preconditioned conjugate gradients on the symmetric positive definite grid operator
//   A y = (c - d_ss) y   (we solve A y = -r),
// with d_ss applied spectrally with the TRUE symbol -q_k^2, q_k = 2 pi k / (P s_alpha), at every
// stored mode including the Nyquist mode k = N/2. (Forming d_ss as D1 D1 with the Nyquist mode
// zeroed would leave that mode set by -c y alone: a spurious mode that grows like k^2 in the rod.)
// The preconditioner is the constant-coefficient spectral inverse M^-1 = (q_k^2 + cbar)^-1 with
// cbar = mean(c): M then matches A exactly on the mean mode (cbar = <1, A 1> / <1, 1>), both
// tend to q_k^2 at high k, and cbar > 0 whenever c >= 0 is not identically zero (a harmonic mean
// or a minimum would be 0 when c vanishes somewhere). Measured alternatives change the count by
// at most ~20% (c = exp(3 sin a) + 0.01, iterations at s_alpha = 1 and 10: mean 19, 80;
// mean/2 18, 74; 2 mean 20, 86; rms 20, 84; max 23, 95; median 16, 68, but the median is 0 when
// c vanishes on half the period), because where c dominates q^2 the preconditioned operator
// is ~ c / cbar, whose condition number does not depend on cbar.
// The iteration count does not depend on N (19 at N = 64, 256, 1024 and 4096 for that c at
// s_alpha = 1); it grows with max c / min c once c s_alpha^2 >> 1 (a rod many tension decay
// lengths long). Measured (P = 2 pi, N = 256 .. 4096, tolerance 1e-13):
//   c = exp(3 sin a) + 0.01 (max/min 336):  19 iterations at s_alpha = 1, 80 at 10, 222-244 at 100
//   c = exp(5 sin a) + 0.001 (max/min 2e4): 34-35 at s_alpha = 1, 218-227 at 10, no convergence
//     in 500 at 100
//   c = exp(-1/sin a), 0 where sin a <= 0: 8 at s_alpha = 1, 24 at 10; at 100, 407 at N = 256
//     and a round-off floor of ~2e-13 at N >= 1024 (tolerance 1e-12: 135 iterations)
// so a long rod with strongly varying curvature would want a stronger preconditioner.
// Cost: two real FFTs per iteration (the preconditioner's product is reused for A p, see the
// .cpp) plus 6 per solve (10 with a guess): best of 200 solves, 19-20 iterations: 7 us at N = 64,
// 26 us at N = 256, 92 us at N = 1024, 355 us at N = 4096 (one FFT pair: 2.5 us at N = 1024).
//
// Deterministic: no randomness, no threads, fixed FFTW plans (strand/spectral/grid.hpp);
// the same inputs give the same iterations and the same bits.
#pragma once

#include <memory>

#include "strand/api.hpp"
#include "strand/spectral/grid.hpp"

namespace strand {

struct PeriodicSolveStats {
  int iterations = 0;  // CG iterations of the last solve (0: the initial guess was accepted)
  // Final preconditioned relative residual |M^-1 (r - (d_ss - c) y)|_2 / |M^-1 r|_2, recomputed
  // from y (not the CG recurrence). Why preconditioned: the plain |r - (d_ss - c) y| / |r| has a
  // round-off floor of ~eps q_max^2 |y| / |r|, ~ N^2 (measured 2e-12 at N = 256, 3e-11 at 1024),
  // so a tolerance of 1e-13 on it is unattainable; M^-1 divides the high modes by q_k^2 and the
  // floor drops to ~1e-15 (a tolerance of 1e-15 is reached at s_alpha = 1 up to N = 1024, and at
  // N = 4096 for most c). For constant c (M = A) it is exactly the relative error of y.
  double residual = 0.0;
};

class STRAND_API PeriodicSolver {
 public:
  // tolerance: the solve stops when PeriodicSolveStats::residual <= tolerance (default 1e-13;
  //   the solution then agrees with the exact discrete solution to 4e-15 .. 5e-14 in the tests).
  // max_iterations: 0 picks 500. The count depends on c and s_alpha, not on N (see above), so the
  //   bound is a constant: 25x the 19 iterations at s_alpha = 1, above the hardest converging
  //   case measured (407); it turns a stalled solve into a SolverError instead of a long loop.
  // The grid is copied: a grid owns scratch buffers, so the solver must not share it.
  explicit PeriodicSolver(const SpectralGrid& grid, double tolerance = 1e-13, int max_iterations = 0);
  ~PeriodicSolver();
  PeriodicSolver(PeriodicSolver&&) noexcept;
  PeriodicSolver& operator=(PeriodicSolver&&) noexcept;

  // Solves (d_ss - c) y = r for periodic y. c, r (and guess) are grid fields of size N.
  // guess: optional warm start (e.g. the previous right-hand-side evaluation's solution); a
  //   guess already within tolerance is returned as is with iterations = 0.
  // Throws SolverError for c with a negative or non-finite value, c identically zero (the
  // operator is singular: constants), non-finite r or guess, s_alpha not finite and > 0, or no
  // convergence within max_iterations (the message gives the iterations and residual reached).
  // r = 0 returns y = 0.
  Field solve(const FieldRef& c, const FieldRef& r, double s_alpha, const Field* guess = nullptr);

  // (d_ss - c) y with the solver's spectral d_ss (true Nyquist symbol); any c, no checks on its
  // sign. For residual checks and tests. Not const: it uses the solver's scratch spectrum.
  Field apply(const FieldRef& c, const FieldRef& y, double s_alpha);

  const PeriodicSolveStats& last() const { return last_; }
  double tolerance() const { return tolerance_; }
  int max_iterations() const { return max_iterations_; }

 private:
  struct Work;
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<Work> work_;
  double tolerance_;
  int max_iterations_;
  PeriodicSolveStats last_;
};

}  // namespace strand
