

// The 2-D kappa-L kinematics against a direct Cartesian computation: for a generic curve and
// an arbitrary smooth normal velocity U, the kernel's kappa_t and L_t must equal the rates
// measured by moving the points with X_t = U n + T s (T the kernel's tangential velocity)
// for +-eps and recomputing kappa and L from the moved points (central difference, O(eps^2)).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "strand/curve.hpp"
#include "strand/frame2d.hpp"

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
}  // namespace

TEST_SUITE("frame2d") {
  TEST_CASE("kappa_t and L_t of the kappa-L frame equal the Cartesian rates on a closed curve") {
    check_against_cartesian(
        formula("(1 + 0.2*sin(6*pi*a))*cos(2*pi*a)", "(1 + 0.2*sin(6*pi*a))*sin(2*pi*a) + 0.1*cos(4*pi*a)", {0, 0}));
  }
  TEST_CASE("kappa_t and L_t of the kappa-L frame equal the Cartesian rates on an x-periodic curve") {
    check_against_cartesian(formula("a + 0.05*sin(2*pi*a)", "0.1*cos(2*pi*a) + 0.05*sin(4*pi*a)", {1.0, 0.0}));
  }
}
