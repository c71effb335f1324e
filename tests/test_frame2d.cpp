

// The 2-D kappa-L kinematics against a direct Cartesian computation: for a generic curve and
// an arbitrary smooth normal velocity U, the kernel's kappa_t and L_t must equal the rates
// measured by moving the points with X_t = U n + T s (T the kernel's tangential velocity)
// for +-eps and recomputing kappa and L from the moved points (central difference, O(eps^2)).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "rk4.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/frame2d.hpp"

using namespace strand;
constexpr double pi = std::numbers::pi;

namespace {
CurveFormula formula(const char* x, const char* y, Eigen::Vector2d shift) {
  CurveFormula c;
  c.coordinates.emplace_back(x, "x");
  c.coordinates.emplace_back(y, "y");
  c.period = 1.0;
  c.shift = shift;
  return c;
}

void check_against_cartesian(const CurveFormula& f) {
  const int n = 256;  // at 128 the test curves are resolved only to ~1e-3 in kappa_t (three derivatives deep)
  const SpectralGrid g(n, 1.0);
  const auto c = equal_arclength(f, n);
  const Eigen::Vector2d shift = f.shift;
  const auto in = plane::intrinsic(g, c.points, shift);
  const Field alpha = g.nodes();
  const Field u = 0.3 * (2 * pi * alpha).sin() + 0.2 * (4 * pi * alpha).cos() + 0.1;  // arbitrary, smooth
  const plane::Rates r = plane::kappa_l_rates(g, in.kappa, in.length, u, in.theta0);

  // The velocity in Cartesian form, with the tangent and normal of the points themselves.
  const Eigen::MatrixXd d1 = curve_derivative(g, c.points, shift, 1);
  Eigen::MatrixXd velocity(2, n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d s = d1.col(j).normalized();
    const Eigen::Vector2d normal(-s[1], s[0]);
    velocity.col(j) = u[j] * normal + r.tangential[j] * s;
  }
  const double eps = 1e-5;
  const Eigen::MatrixXd plus = c.points + eps * velocity, minus = c.points - eps * velocity;
  const Field kappa_t = (plane_curvature(g, plus, shift) - plane_curvature(g, minus, shift)) / (2 * eps);
  const double length_t = (curve_length(g, plus, shift) - curve_length(g, minus, shift)) / (2 * eps);
  // Also the equal-arclength property: the moved points' speed stays uniform to first order.
  const Field speed_t =
      (curve_derivative(g, plus, shift, 1).colwise().norm() - curve_derivative(g, minus, shift, 1).colwise().norm())
          .transpose()
          .array() /
      (2 * eps);
  // Tolerance: eps^2 times third variations (~1e-10 relative) plus round-off / eps
  // (~1e-16 * |kappa| * N^2 / 1e-5 ~ 1e-8 at this N).
  const double scale = r.kappa_t.abs().maxCoeff();
  CHECK((kappa_t - r.kappa_t).abs().maxCoeff() < 1e-6 * scale);
  CHECK(length_t == doctest::Approx(r.length_t).epsilon(1e-7));
  CHECK((speed_t - r.length_t).abs().maxCoeff() < 1e-6 * std::abs(r.length_t) + 1e-8);
  // The anchor and its tangent angle move as the point alpha = 0 does.
  CHECK((r.anchor_t - velocity.col(0)).norm() < 1e-12);
}

// Absolute motion of the 2-D anchor (theta0, x0, y0) against a direct Cartesian time evolution:
// the points are integrated by classical RK4 with X_t = U n + T s, where at every stage s, n
// come from the spectral derivative of the points and T = int_0^a (g s_a - <g s_a>), with
// g s_a = U kappa s_a = -s . (U n)_a also from the points (equal arclength, T(0) = 0). In
// parallel kappa, L, theta0, x0 are integrated by the same RK4 from plane::kappa_l_rates and the
// curve rebuilt with plane::reconstruct. Same motion of the same labelled points, so
// X(alpha = 0), theta(alpha = 0) and the whole curve must agree at the end.
using Vector = Eigen::VectorXd;

using strand::testing::rk4;

enum class AnchorLaw { kernel, frozen_angle, reversed_normal };

void check_anchor_motion(const CurveFormula& f) {
  const int n = 256;
  const SpectralGrid g(n, 1.0);
  const auto c = equal_arclength(f, n);
  const Eigen::Vector2d shift = f.shift;
  const auto in = plane::intrinsic(g, c.points, shift);
  const Field alpha = g.nodes();
  const Field u = 0.3 * (2 * pi * alpha).sin() + 0.2 * (4 * pi * alpha).cos() + 0.1;
  const double t_end = 0.05;
  const int steps = 100;
  const double dt = t_end / steps;

  Vector y(2 * n);
  Eigen::Map<Eigen::MatrixXd>(y.data(), 2, n) = c.points;
  const Vector cart = rk4(y, dt, steps, [&](const Vector& state) -> Vector {
    const Eigen::MatrixXd x = Eigen::Map<const Eigen::MatrixXd>(state.data(), 2, n);
    const Eigen::MatrixXd xa = curve_derivative(g, x, shift, 1);
    Eigen::MatrixXd s(2, n), un(2, n);
    for (int j = 0; j < n; ++j) {
      s.col(j) = xa.col(j).normalized();
      un.col(j) = u[j] * Eigen::Vector2d(-s(1, j), s(0, j));
    }
    const Eigen::MatrixXd un_a = curve_derivative(g, un, Eigen::Vector2d::Zero(), 1);
    Field g_speed(n);
    for (int j = 0; j < n; ++j) g_speed[j] = -s.col(j).dot(un_a.col(j));
    const Field tangential = g.antiderivative(g_speed);
    Vector out(2 * n);
    Eigen::Map<Eigen::MatrixXd>(out.data(), 2, n) = un + s * tangential.matrix().asDiagonal();
    return out;
  });
  const Eigen::MatrixXd cart_points = Eigen::Map<const Eigen::MatrixXd>(cart.data(), 2, n);
  const Eigen::MatrixXd cart_xa = curve_derivative(g, cart_points, shift, 1);
  const double cart_theta0 = std::atan2(cart_xa(1, 0), cart_xa(0, 0));

  struct Result {
    double anchor, theta0, points;
  };
  auto intrinsic_run = [&](AnchorLaw law) {
    Vector z(n + 4);
    z.head(n) = in.kappa.matrix();
    z[n] = in.length;
    z[n + 1] = in.theta0;
    z.tail<2>() = in.anchor;
    const Vector end = rk4(z, dt, steps, [&](const Vector& state) -> Vector {
      const plane::Rates r = plane::kappa_l_rates(g, state.head(n).array(), state[n], u, state[n + 1]);
      Vector out(n + 4);
      out.head(n) = r.kappa_t.matrix();
      out[n] = r.length_t;
      out[n + 1] = law == AnchorLaw::frozen_angle ? 0.0 : r.theta0_t;
      out.tail<2>() = law == AnchorLaw::reversed_normal ? Eigen::Vector2d(-r.anchor_t) : r.anchor_t;
      return out;
    });
    const plane::Curve rec = plane::reconstruct(g, end.head(n).array(), end[n], end[n + 1], end.tail<2>(), shift);
    return Result{(end.tail<2>() - cart_points.col(0)).norm(),
                  std::abs(std::remainder(end[n + 1] - cart_theta0, 2 * pi)),
                  (rec.points - cart_points).colwise().norm().maxCoeff()};
  };
  const Result ok = intrinsic_run(AnchorLaw::kernel);
  const Result frozen = intrinsic_run(AnchorLaw::frozen_angle);
  const Result reversed = intrinsic_run(AnchorLaw::reversed_normal);
  const Field speed = cart_xa.colwise().norm().transpose().array();
  MESSAGE(std::string(f.closed() ? "closed" : "x-periodic"), " curve: |dX0| ", ok.anchor, ", |dtheta0| ", ok.theta0,
          ", max |dX| ", ok.points, "; Cartesian s_alpha spread ", (speed - speed.mean()).abs().maxCoeff(),
          "; theta0_t = 0 instead: |dtheta0| ", frozen.theta0, ", max |dX| ", frozen.points,
          "; X0_t = -U n instead: |dX0| ", reversed.anchor, ", max |dX| ", reversed.points);
  // Tolerance: both runs are RK4 with dt = 5e-4 on the same motion (global error ~ t dt^4
  // |y^(5)| ~ 1e-13), on curves resolved to ~1e-11 in kappa at N = 256; round-off in the
  // Cartesian run's spectral derivatives (~1e-16 N |X|) is integrated over t = 0.05. Measured:
  // 4e-16 - 1.4e-14 in X0, 3e-14 - 9e-13 in theta0, 4e-15 - 5e-13 over the curve; 1e-10 leaves a
  // margin of > 100, while the anchor moves by ~|U| t ~ 0.02 and turns by ~|U_s| t ~ 0.01 - 0.09.
  const double tol = 1e-10;
  CHECK(ok.anchor < tol);
  CHECK(ok.theta0 < tol);
  CHECK(ok.points < tol);
  CHECK((speed - speed.mean()).abs().maxCoeff() < tol * speed.mean());
  CHECK((cart_points.col(0) - c.points.col(0)).norm() > 1e-3);
  CHECK(std::abs(std::remainder(cart_theta0 - in.theta0, 2 * pi)) > 1e-3);
  // Wrong anchor laws miss by far more.
  CHECK(frozen.theta0 > 1e4 * tol);
  CHECK(frozen.points > 1e4 * tol);
  CHECK(reversed.anchor > 1e4 * tol);
  CHECK(reversed.points > 1e4 * tol);
}
}  // namespace

TEST_SUITE("frame2d") {
  TEST_CASE("kappa_t and L_t of the kappa-L frame equal the Cartesian rates on a closed curve") {
    check_against_cartesian(
        formula("(1 + 0.2*sin(6*pi*a))*cos(2*pi*a)", "(1 + 0.2*sin(6*pi*a))*sin(2*pi*a) + 0.1*cos(4*pi*a)", {0, 0}));
  }
  TEST_CASE("kappa_t and L_t of the kappa-L frame equal the Cartesian rates on an x-periodic curve") {
    check_against_cartesian(formula("a + 0.05*sin(2*pi*a)", "0.1*cos(2*pi*a) + 0.05*sin(4*pi*a)", {1.0, 0.0}));
  }
  TEST_CASE("the 2-D anchor (theta0, x0) moves as a direct Cartesian evolution of a closed curve") {
    check_anchor_motion(
        formula("(1 + 0.2*sin(6*pi*a))*cos(2*pi*a)", "(1 + 0.2*sin(6*pi*a))*sin(2*pi*a) + 0.1*cos(4*pi*a)", {0, 0}));
  }
  TEST_CASE("the 2-D anchor (theta0, x0) moves as a direct Cartesian evolution of an x-periodic curve") {
    // Milder than the x-periodic curve above (max kappa 7.6 rather than 19): moved normally by
    // |U| t ~ 0.03, a curve with radius of curvature 0.05 is close to forming the cusp of an
    // offset curve, and its spectrum widens beyond N = 256 within t = 0.05 (in both runs).
    check_anchor_motion(formula("a + 0.03*sin(2*pi*a)", "0.08*cos(2*pi*a) + 0.02*sin(4*pi*a)", {1.0, 0.0}));
  }
}
