// The periodic variable-coefficient solver (d_ss - c) y = r against an independent dense solve,
// closed-form solutions and the Nyquist mode's true symbol.
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "strand/error.hpp"
#include "strand/spectral/periodic_solver.hpp"

using strand::Field;
using strand::PeriodicSolver;
using strand::SpectralGrid;
constexpr double pi = std::numbers::pi;

namespace {

using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VectorL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// d_ss on the grid as a dense matrix, from the closed form (Trefethen, Spectral Methods in
// MATLAB, 2000, ch. 3) of the second derivative of the periodic trigonometric interpolant on
// [0, 2 pi) with N even, whose Nyquist term is cos(N x / 2) (symbol -(N/2)^2):
//   D_jj = -pi^2 / (3 h^2) - 1/6,   D_ij = -(-1)^(i-j) / (2 sin^2((i - j) h / 2)),  h = 2 pi / N,
// scaled by (2 pi / (P s_alpha))^2. Long double so that the reference's own round-off is far
// below the tolerances checked. Nothing here uses the FFT or the solver.
MatrixL dense_dss(int n, double period, double s_alpha) {
  const long double lpi = std::numbers::pi_v<long double>;
  const long double h = 2.0L * lpi / n;
  const long double w = 2.0L * lpi / (static_cast<long double>(period) * s_alpha);
  MatrixL d(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int m = i - j;
      const long double s = std::sin(m * h / 2.0L);
      d(i, j) = m == 0 ? -lpi * lpi / (3.0L * h * h) - 1.0L / 6.0L : -((m % 2 == 0) ? 1.0L : -1.0L) / (2.0L * s * s);
    }
  return w * w * d;
}

// Dense reference: Eigen's partial-pivoting LU of (d_ss - c), plus two steps of iterative
// refinement with the residual in long double. Why refine: cond(d_ss - c) ~ q_max^2 / min c
// (~3e5 here), and the plain double LU solution is only ~1e-12 accurate (measured 2e-13 .. 5e-12
// against closed-form solutions at N = 256), too coarse to be the reference for a 1e-12 check.
Field dense_solve(const Field& c, const Field& r, double period, double s_alpha) {
  const int n = static_cast<int>(c.size());
  MatrixL a = dense_dss(n, period, s_alpha);
  a.diagonal() -= c.matrix().cast<long double>();
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(a.cast<double>());
  const VectorL rl = r.matrix().cast<long double>();
  Eigen::VectorXd y = lu.solve(r.matrix());
  for (int step = 0; step < 2; ++step) {
    const VectorL res = rl - a * y.cast<long double>();
    y += lu.solve(res.cast<double>());
  }
  return y.array();
}

double rel_max(const Field& a, const Field& b) { return (a - b).abs().maxCoeff() / b.abs().maxCoeff(); }

// theta = 2 pi alpha / P: the coefficient fields, as functions of the grid's phase.
Field strongly_varying(const Field& theta) { return (3.0 * theta.sin()).exp() + 0.01; }  // max/min = 336
Field vanishing_on_half(const Field& theta) {
  // exp(-1 / sin theta) for sin theta > 0, exactly 0 on [pi, 2 pi): smooth, zero on an interval.
  Field c(theta.size());
  for (Eigen::Index j = 0; j < theta.size(); ++j) {
    const double s = std::sin(theta[j]);
    c[j] = s > 0.0 ? std::exp(-1.0 / s) : 0.0;
  }
  return c;
}
// A right-hand side with content in every mode, the Nyquist mode included.
Field rough_rhs(const Field& theta) {
  Field nyquist(theta.size());
  for (Eigen::Index j = 0; j < theta.size(); ++j) nyquist[j] = j % 2 == 0 ? 1.0 : -1.0;
  return theta.cos().exp() + 0.3 * (2.0 * theta).sin() + 0.2 * theta.sin().abs() + 0.1 * nyquist;
}
Field phase(const SpectralGrid& g) { return 2.0 * pi / g.period() * g.nodes(); }

}  // namespace

TEST_SUITE("periodic_solver") {
  TEST_CASE("matches a dense LU solve to 1e-12 for c varying 336-fold and for c vanishing on half the period") {
    const double period = 2.0 * pi, s_alpha = 1.0;
    const SpectralGrid g(256, period);
    const Field theta = phase(g);
    const Field r = rough_rhs(theta);
    PeriodicSolver solver(g);
    for (const Field& c : {strongly_varying(theta), vanishing_on_half(theta)}) {
      CAPTURE(c.maxCoeff());
      CAPTURE(c.minCoeff());
      const Field y = solver.solve(c, r, s_alpha);
      const Field ref = dense_solve(c, r, period, s_alpha);
      const double err = rel_max(y, ref);
      MESSAGE("N = 256, c in [", c.minCoeff(), ", ", c.maxCoeff(), "]: ", solver.last().iterations,
              " iterations, |y - y_dense|_max / |y_dense|_max = ", err);
      CHECK(err < 1e-12);
      CHECK(solver.last().residual <= 1e-13);
    }
  }

  TEST_CASE("iteration count is bounded and independent of N and repeated calls give identical bits") {
    // Measured (c = exp(3 sin) + 0.01, s_alpha = 1): 19 iterations at N = 64, 256 and 1024.
    int counts[3] = {0, 0, 0};
    int i = 0;
    for (int n : {64, 256, 1024}) {
      const SpectralGrid g(n, 2.0 * pi);
      const Field theta = phase(g);
      const Field c = strongly_varying(theta), r = rough_rhs(theta);
      PeriodicSolver solver(g);
      const Field y1 = solver.solve(c, r, 1.0);
      const int it1 = solver.last().iterations;
      const Field y2 = solver.solve(c, r, 1.0);
      PeriodicSolver fresh(g);
      const Field y3 = fresh.solve(c, r, 1.0);
      MESSAGE("N = ", n, ": ", it1, " iterations, relative preconditioned residual ", solver.last().residual);
      CHECK(it1 <= 25);
      CHECK(solver.last().iterations == it1);
      CHECK(fresh.last().iterations == it1);
      CHECK((y1 == y2).all());
      CHECK((y1 == y3).all());
      counts[i++] = it1;
    }
    // Independent of N (equal today; one iteration of slack for round-off in other FFT plans).
    CHECK(std::abs(counts[0] - counts[1]) <= 1);
    CHECK(std::abs(counts[1] - counts[2]) <= 1);
  }

  TEST_CASE("a warm start with the solution converges in at most one iteration and a nearby one saves iterations") {
    const double period = 2.0 * pi, s_alpha = 1.0;
    const SpectralGrid g(256, period);
    const Field theta = phase(g);
    const Field c = strongly_varying(theta), r = rough_rhs(theta);
    PeriodicSolver solver(g);
    const Field y = solver.solve(c, r, s_alpha);
    const int cold = solver.last().iterations;
    // Its own answer is accepted as is.
    const Field again = solver.solve(c, r, s_alpha, &y);
    CHECK(solver.last().iterations == 0);
    CHECK((again == y).all());
    // The dense solution (a different round-off) within one iteration.
    const Field ref = dense_solve(c, r, period, s_alpha);
    const Field from_ref = solver.solve(c, r, s_alpha, &ref);
    CHECK(solver.last().iterations <= 1);
    CHECK(rel_max(from_ref, ref) < 1e-12);
    // The rod's case: the previous step's solution for a slightly different c and r.
    const Field c_next = c * (1.0 + 1e-4 * theta.cos()), r_next = r * (1.0 + 1e-4 * theta.sin());
    solver.solve(c_next, r_next, s_alpha);
    const int cold_next = solver.last().iterations;
    const Field warm = solver.solve(c_next, r_next, s_alpha, &y);
    const int warm_next = solver.last().iterations;
    MESSAGE("cold ", cold, " / ", cold_next, " iterations, warm start from the previous c: ", warm_next);
    CHECK(warm_next < cold_next);
    CHECK(rel_max(warm, dense_solve(c_next, r_next, period, s_alpha)) < 1e-12);
  }

  TEST_CASE("recovers a manufactured solution to 1e-12 with s_alpha != 1 and P != 2 pi") {
    const double period = 3.7, s_alpha = 1.9;
    const SpectralGrid g(256, period);
    const Field theta = phase(g);
    // y = exp(sin theta) + 0.5 cos 3 theta, d_s = (2 pi / (P s_alpha)) d_theta, so in closed form
    // y_ss = w^2 [(cos^2 theta - sin theta) exp(sin theta) - 4.5 cos 3 theta].
    const double w = 2.0 * pi / (period * s_alpha);
    const Field y = theta.sin().exp() + 0.5 * (3.0 * theta).cos();
    const Field y_ss = w * w * ((theta.cos().square() - theta.sin()) * theta.sin().exp() - 4.5 * (3.0 * theta).cos());
    PeriodicSolver solver(g);
    for (const Field& c : {strongly_varying(theta), vanishing_on_half(theta)}) {
      const Field r = y_ss - c * y;
      const Field got = solver.solve(c, r, s_alpha);
      const double err = rel_max(got, y);
      MESSAGE("manufactured, c in [", c.minCoeff(), ", ", c.maxCoeff(), "]: ", solver.last().iterations,
              " iterations, |y - y_exact|_max / |y_exact|_max = ", err);
      CHECK(err < 1e-12);
    }
  }

  TEST_CASE("the Nyquist mode gets the true symbol -(pi N / (P s_alpha))^2 and matches the dense solve") {
    const int n = 256;
    const double period = 3.7, s_alpha = 1.9;
    const SpectralGrid g(n, period);
    const Field theta = phase(g);
    Field nyquist(n);
    for (int j = 0; j < n; ++j) nyquist[j] = j % 2 == 0 ? 1.0 : -1.0;
    const double q2 = std::pow(pi * n / period / s_alpha, 2);
    PeriodicSolver solver(g);
    // The operator on the N/2 mode (c = 0 in apply: d_ss alone), and the grid's own d_aa.
    CHECK((solver.apply(Field::Zero(n), nyquist, s_alpha) + q2 * nyquist).abs().maxCoeff() < 1e-12 * q2);
    CHECK((g.derivative(nyquist, 2) / (s_alpha * s_alpha) + q2 * nyquist).abs().maxCoeff() < 1e-12 * q2);
    // The solver's d_ss is the closed-form dense matrix, column by column (unit vectors).
    const MatrixL dense = dense_dss(n, period, s_alpha);
    double worst = 0.0;
    for (int j = 0; j < n; ++j) {
      Field unit = Field::Zero(n);
      unit[j] = 1.0;
      const Field col = solver.apply(Field::Zero(n), unit, s_alpha);
      worst = std::max(worst, (col - dense.col(j).cast<double>().array()).abs().maxCoeff());
    }
    CHECK(worst < 1e-12 * q2);
    // Constant c: the pure Nyquist mode is solved exactly. A d_ss that dropped the Nyquist mode
    // would give (q2 + c0) / c0 ~ 1e4 times it instead.
    const double c0 = 0.7;
    const Field y_nyq = solver.solve(Field::Constant(n, c0), -(q2 + c0) * nyquist, s_alpha);
    CHECK((y_nyq - nyquist).abs().maxCoeff() < 1e-13);
    // Variable c, every mode in r: the Nyquist coefficient of y matches the dense solve's.
    const Field c = strongly_varying(theta), r = rough_rhs(theta);
    const Field y = solver.solve(c, r, s_alpha);
    const Field ref = dense_solve(c, r, period, s_alpha);
    const double got = g.forward(y)[n / 2].real(), want = g.forward(ref)[n / 2].real();
    MESSAGE("Nyquist coefficient ", got, " (dense ", want, ")");
    CHECK(std::abs(want) > 1e-7);  // the check below is not vacuous
    CHECK(std::abs(got - want) < 1e-9 * std::abs(want));
    CHECK(rel_max(solver.apply(c, y, s_alpha), r) < 1e-10);
  }

  TEST_CASE("zero right-hand side gives y = 0 without iterating") {
    const SpectralGrid g(64, 2.0 * pi);
    PeriodicSolver solver(g);
    const Field y = solver.solve(strongly_varying(phase(g)), Field::Zero(64), 1.0);
    CHECK((y == 0.0).all());
    CHECK(solver.last().iterations == 0);
  }

  TEST_CASE("c identically zero or negative or non-finite and bad s_alpha and non-convergence throw SolverError") {
    const int n = 64;
    const SpectralGrid g(n, 2.0 * pi);
    const Field theta = phase(g);
    const Field c = strongly_varying(theta), r = rough_rhs(theta);
    PeriodicSolver solver(g);
    CHECK_THROWS_AS(solver.solve(Field::Zero(n), r, 1.0), strand::SolverError);
    Field negative = c;
    negative[5] = -1e-3;
    CHECK_THROWS_AS(solver.solve(negative, r, 1.0), strand::SolverError);
    Field bad = c;
    bad[3] = std::nan("");
    CHECK_THROWS_AS(solver.solve(bad, r, 1.0), strand::SolverError);
    CHECK_THROWS_AS(solver.solve(c, bad, 1.0), strand::SolverError);
    CHECK_THROWS_AS(solver.solve(c, r, 1.0, &bad), strand::SolverError);
    bad[3] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(solver.solve(bad, r, 1.0), strand::SolverError);
    CHECK_THROWS_AS(solver.solve(c, r, 0.0), strand::SolverError);
    CHECK_THROWS_AS(solver.solve(c, r, std::nan("")), strand::SolverError);
    CHECK_THROWS_AS(solver.solve(c, Field::Zero(n + 2), 1.0), std::invalid_argument);
    // Too few iterations: the message names the iterations and the residual reached.
    PeriodicSolver capped(g, 1e-13, 3);
    std::string what;
    try {
      capped.solve(c, r, 1.0);
    } catch (const strand::SolverError& e) {
      what = e.what();
    }
    MESSAGE(what);
    CHECK(what.find("did not converge") != std::string::npos);
    CHECK(what.find("after 3 iterations") != std::string::npos);
    CHECK(capped.last().iterations == 3);
    CHECK(capped.last().residual > 1e-13);
  }
}
