// Preconditioned conjugate gradients for (c - d_ss) y = -r on a periodic spectral grid; see
// strand/spectral/periodic_solver.hpp for the method and the choice of preconditioner.
//
// Two FFTs per iteration instead of four. With M = cbar - d_ss the preconditioner and
// A = c - d_ss = (c - cbar) + M, the search direction obeys p <- z + beta p with M z = r, so
//   w := M p  obeys  w <- r + beta w   and   A p = (c - cbar) p + w,
// i.e. A p costs no FFT once z = M^-1 r (one forward and one inverse FFT) is known. The
// recurrences (for r and w) drift from the truth by round-off, so convergence is always
// confirmed on the true residual b - A x computed from x (in the preconditioned norm, see
// PeriodicSolveStats::residual); if that misses the tolerance the iteration restarts from the
// current x (counted in the same iteration budget).
#include "strand/spectral/periodic_solver.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "strand/error.hpp"

namespace strand {

namespace {
// A fixed summation order (four partial sums by index mod 4, then a fixed tree): Eigen's
// vectorised reductions may split a sum differently with the data's alignment or the instruction
// set, and the solve must be bit-for-bit reproducible. Four partial sums rather than one let the
// compiler use SIMD without reordering (~20% off the solve time at N = 1024).
double dot(const Field& a, const Field& b) {
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  const Eigen::Index n = a.size();
  Eigen::Index i = 0;
  for (; i + 4 <= n; i += 4)
    for (int l = 0; l < 4; ++l) s[l] += a[i + l] * b[i + l];
  for (; i < n; ++i) s[0] += a[i] * b[i];
  return (s[0] + s[1]) + (s[2] + s[3]);
}
double norm(const Field& a) { return std::sqrt(dot(a, a)); }
}  // namespace

struct PeriodicSolver::Work {
  Field omega2;  // (2 pi k / P)^2 per stored mode: the alpha-symbol of -d_aa
  Field q2;      // omega2 / s_alpha^2 for the current solve: the symbol of -d_ss
  Field inv;     // (q2 + cbar)^-1: the preconditioner's symbol
  Spectrum hat;
  Field x, r, z, p, w, ap;
  explicit Work(const SpectralGrid& grid)
      : omega2(grid.modes()),
        q2(grid.modes()),
        inv(grid.modes()),
        hat(grid.modes()),
        x(grid.size()),
        r(grid.size()),
        z(grid.size()),
        p(grid.size()),
        w(grid.size()),
        ap(grid.size()) {
    for (int k = 0; k < grid.modes(); ++k) omega2[k] = grid.wavenumber(k) * grid.wavenumber(k);
  }
};

PeriodicSolver::PeriodicSolver(const SpectralGrid& grid, double tolerance, int max_iterations)
    : grid_(std::make_unique<SpectralGrid>(grid)),
      work_(std::make_unique<Work>(*grid_)),
      tolerance_(tolerance),
      max_iterations_(max_iterations == 0 ? 500 : max_iterations) {
  if (!(tolerance > 0.0) || !std::isfinite(tolerance))
    throw std::invalid_argument(fmt::format("periodic solver tolerance {} must be finite and > 0", tolerance));
  if (max_iterations < 0)
    throw std::invalid_argument(fmt::format("periodic solver max_iterations {} must be >= 0", max_iterations));
}

PeriodicSolver::~PeriodicSolver() = default;
PeriodicSolver::PeriodicSolver(PeriodicSolver&&) noexcept = default;
PeriodicSolver& PeriodicSolver::operator=(PeriodicSolver&&) noexcept = default;

Field PeriodicSolver::apply(const FieldRef& c, const FieldRef& y, double s_alpha) {
  const int n = grid_->size();
  if (c.size() != n || y.size() != n)
    throw std::invalid_argument(
        fmt::format("periodic solver: fields of size {} and {} on a grid of {}", c.size(), y.size(), n));
  Work& v = *work_;
  const double inv_s2 = 1.0 / (s_alpha * s_alpha);
  grid_->forward(y, v.hat);
  for (int k = 0; k < grid_->modes(); ++k) v.hat[k] *= -v.omega2[k] * inv_s2;
  Field out(n);
  grid_->inverse(v.hat, out);
  return out - c * y;
}

Field PeriodicSolver::solve(const FieldRef& c, const FieldRef& rhs, double s_alpha, const Field* guess) {
  const int n = grid_->size();
  const int m = grid_->modes();
  if (c.size() != n || rhs.size() != n || (guess != nullptr && guess->size() != n))
    throw std::invalid_argument(fmt::format("periodic solver: fields of size {}, {}{} on a grid of {}", c.size(),
                                            rhs.size(), guess ? fmt::format(", {}", guess->size()) : "", n));
  last_ = {};
  if (!std::isfinite(s_alpha) || !(s_alpha > 0.0))
    throw SolverError(fmt::format("periodic solve: s_alpha = {} must be finite and > 0", s_alpha));
  if (!c.allFinite()) throw SolverError("periodic solve: the coefficient c has a non-finite value");
  if (!rhs.allFinite()) throw SolverError("periodic solve: the right-hand side has a non-finite value");
  if (guess != nullptr && !guess->allFinite())
    throw SolverError("periodic solve: the initial guess has a non-finite value");
  if (c.minCoeff() < 0.0)
    throw SolverError(fmt::format("periodic solve: the coefficient c must be >= 0 (min c = {:.3g})", c.minCoeff()));
  if (!(c.maxCoeff() > 0.0))
    throw SolverError("periodic solve: the coefficient c is identically zero (d_ss alone is singular on constants)");

  Work& v = *work_;
  // We solve A y = b with A = c - d_ss (SPD), b = -rhs.
  if ((rhs == 0.0).all()) return Field::Zero(n);
  const double inv_s2 = 1.0 / (s_alpha * s_alpha);
  const double cbar = c.mean();
  for (int k = 0; k < m; ++k) {
    v.q2[k] = v.omega2[k] * inv_s2;
    v.inv[k] = 1.0 / (v.q2[k] + cbar);
  }

  // v.r <- b - A x, from x itself (two FFTs).
  auto true_residual = [&] {
    grid_->apply_symbol(v.x, v.q2, v.ap);  // -d_ss x
    v.r = -rhs - c * v.x - v.ap;
  };
  // v.z <- M^-1 v.r (two FFTs); returns |z|.
  auto precondition = [&] {
    grid_->apply_symbol(v.r, v.inv, v.z);
    return norm(v.z);
  };

  // |M^-1 b|: the scale of the stopping test.
  v.r = -rhs;
  const double bnorm = precondition();
  const double target = tolerance_ * bnorm;
  double znorm = bnorm;
  if (guess != nullptr) {
    v.x = *guess;
    true_residual();
    znorm = precondition();
  } else {
    v.x.setZero();
  }
  // Here and after every restart v.r is the true residual and v.z = M^-1 v.r.
  int it = 0;
  // A right-hand side that is round-off (a rod at rest) is white noise: its exact solution's
  // residual is then eps times the condition number (q_max^2 / s_alpha^2 + max c) / mean c,
  // not the tolerance. When a whole restart cycle makes no progress below that floor, accept.
  const double floor = 1e3 * std::numeric_limits<double>::epsilon() * (v.q2[m - 1] + c.maxCoeff()) / cbar * bnorm;
  double previous = std::numeric_limits<double>::infinity();
  while (znorm > target && it < max_iterations_) {
    if (znorm <= floor && znorm > 0.5 * previous) break;
    previous = znorm;
    const int it_start = it;
    double rho = dot(v.r, v.z);
    v.p = v.z;
    v.w = v.r;  // M p
    while (it < max_iterations_) {
      v.ap = (c - cbar) * v.p + v.w;
      const double pap = dot(v.p, v.ap);
      if (!(pap > 0.0)) break;  // round-off broke the recurrence: restart from x
      const double alpha = rho / pap;
      v.x += alpha * v.p;
      v.r -= alpha * v.ap;
      ++it;
      if (precondition() <= target) break;
      const double rho_next = dot(v.r, v.z);
      const double beta = rho_next / rho;
      rho = rho_next;
      v.p = v.z + beta * v.p;
      v.w = v.r + beta * v.w;
    }
    true_residual();
    znorm = precondition();
    if (!std::isfinite(znorm) || it == it_start) break;  // no progress possible: report it
  }
  last_.iterations = it;
  last_.residual = znorm / bnorm;
  if (!(znorm <= target) && !(znorm <= floor))
    throw SolverError(
        fmt::format("periodic solve did not converge: preconditioned relative residual {:.3g} after {} iterations "
                    "(tolerance {:.3g}, N = {}, "
                    "c in [{:.3g}, {:.3g}])",
                    last_.residual, it, tolerance_, n, c.minCoeff(), c.maxCoeff()));
  return v.x;
}

}  // namespace strand
