// Equal-arclength reparametrisation and Cartesian geometry against closed forms.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "strand/geometry/curve.hpp"
#include "strand/geometry/frame2d.hpp"
#include "strand/io/config.hpp"

using namespace strand;
constexpr double pi = std::numbers::pi;

namespace {
CurveFormula formula(const char* x, const char* y, double period, Eigen::Vector2d shift = Eigen::Vector2d::Zero()) {
  CurveFormula c;
  c.coordinates.emplace_back(x, "x");
  c.coordinates.emplace_back(y, "y");
  c.period = period;
  c.shift = shift;
  return c;
}
}  // namespace

TEST_SUITE("curve") {
  TEST_CASE("equal-arclength points of an ellipse are equally spaced and lie on the ellipse") {
    // N = 256 resolves the reparametrised ellipse to round-off (at N = 128 the spectral
    // derivative of the points is accurate to ~2e-8 only).
    const auto c = equal_arclength(formula("-2*sin(2*pi*a)", "cos(2*pi*a)", 1.0), 256);
    const SpectralGrid g(256, 1.0);
    // Arclength speed |X_alpha| is uniform, equal to L / P.
    const Eigen::MatrixXd d1 = curve_derivative(g, c.points, Eigen::Vector2d::Zero(), 1);
    const Eigen::ArrayXd speed = d1.colwise().norm().transpose().array();
    CHECK((speed - c.length).abs().maxCoeff() < 1e-9 * c.length);
    // On the ellipse (x/2)^2 + y^2 = 1.
    const Eigen::ArrayXd on = (c.points.row(0).array() / 2).square() + c.points.row(1).array().square();
    CHECK((on - 1.0).abs().maxCoeff() < 1e-14);
    // Ellipse perimeter with semi-axes 2, 1 (complete elliptic integral): 9.688448220547675.
    CHECK(c.length == doctest::Approx(9.688448220547675).epsilon(1e-13));
  }

  TEST_CASE("above N = 4096 the local interpolation (O(N log N)) is as accurate as the series it replaces") {
    // N = 8192 (local) against N = 4096 (the trigonometric series at each point): every other
    // point of the first is a point of the second. An ellipse, and a wavy curve with a shift.
    for (const CurveFormula& f : {formula("-2*sin(2*pi*a)", "cos(2*pi*a)", 1.0),
                                  formula("a + 0.3*sin(a)", "0.8*cos(a) + 0.2*cos(5*a)", 2 * pi, {2 * pi, 0.0})}) {
      const auto local = equal_arclength(f, 8192), series = equal_arclength(f, 4096);
      CHECK(local.length == doctest::Approx(series.length).epsilon(1e-14));
      double points = 0.0, parameter = 0.0;
      for (Eigen::Index j = 0; j < 4096; ++j) {
        points = std::max(points, (local.points.col(2 * j) - series.points.col(j)).cwiseAbs().maxCoeff());
        parameter = std::max(parameter, std::abs(local.parameter[2 * j] - series.parameter[j]));
      }
      CHECK(points < 1e-14 * series.points.cwiseAbs().maxCoeff());
      CHECK(parameter < 1e-14 * f.period);
    }
    // The derivatives carry the fine grid's round-off amplified by k^order (both ways alike):
    // against the ellipse's closed form, the local error is at most the series' at half the N
    // times the growth of that amplification, 2^order, doubled.
    auto errors = [](int n) {
      const auto c = equal_arclength(formula("-2*sin(2*pi*a)", "cos(2*pi*a)", 1.0), n);
      std::array<double, 3> e{};
      const double w = 2 * pi;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double a = c.parameter[j];
        const Eigen::Vector2d exact[3] = {{-2 * w * std::cos(w * a), -w * std::sin(w * a)},
                                          {2 * w * w * std::sin(w * a), -w * w * std::cos(w * a)},
                                          {2 * w * w * w * std::cos(w * a), w * w * w * std::sin(w * a)}};
        for (std::size_t o = 0; o < 3; ++o)
          e[o] = std::max(e[o], (c.derivatives[o].col(j) - exact[o]).cwiseAbs().maxCoeff() / std::pow(w, o + 1));
      }
      return e;
    };
    const auto local = errors(8192), series = errors(4096);
    for (std::size_t o = 0; o < 3; ++o) {
      CAPTURE(o);
      CHECK(local[o] <= 2.0 * std::pow(2.0, o + 1) * series[o]);
    }
  }

  TEST_CASE("the reparametrised periodic curve keeps its shift; its speed is uniform and kappa exact") {
    // fig04's curve: max curvature 142.885 (computed independently on 2e5 points of the formula).
    const Eigen::Vector2d shift(1.0, 0.0);
    const auto c = equal_arclength(formula("a + 0.1*sin(2*pi*a)", "0.5*cos(2*pi*a)", 1.0, shift), 2048);
    const SpectralGrid g(2048, 1.0);
    const Eigen::MatrixXd d1 = curve_derivative(g, c.points, shift, 1);
    const Eigen::ArrayXd speed = d1.colwise().norm().transpose().array();
    // The near-cusp (radius 0.007 on a length 2.33) limits the spectral derivative of the
    // N = 2048 points to ~exp(-2 pi (N/2) 0.003) ~ 1e-8..1e-7 relative.
    CHECK((speed - c.length).abs().maxCoeff() < 1e-6 * c.length);
    CHECK(std::abs(c.parameter[0]) < 1e-15);
    CHECK(c.points(0, 0) == doctest::Approx(0.0));
    const auto in = plane::intrinsic(c);
    CHECK(in.kappa.maxCoeff() == doctest::Approx(142.885).epsilon(2e-4));
    // Pointwise curvature from the formula agrees with differentiating the resolved points.
    CHECK((in.kappa - plane_curvature(g, c.points, shift)).abs().maxCoeff() < 1e-5 * 142.9);
  }

  TEST_CASE("points of a curve, interpolated, reparametrise to the formula's curve with spectral convergence") {
    // Samples X(j P / M), equally spaced in a (far from equal arclength), closed and x-periodic.
    // The trigonometric interpolant of an analytic curve converges geometrically in M: the
    // equal-arclength points and the length approach the formula's, to round-off at M = 256.
    // The curvature is checked against the closed form of the ellipse (the formula's own
    // curvature carries ~1e-10 of round-off from its fine-grid second derivative, the
    // band-limited points' ~5e-12).
    for (const bool periodic : {false, true}) {
      CAPTURE(periodic);
      const Eigen::Vector2d shift = periodic ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d::Zero();
      // An ellipse about its focus, r = 1 / (1 + 0.6 cos theta), theta = 2 pi a (semi-axes
      // A = 1/0.64, B = 1/0.8, centre (-0.6 A, 0)): Fourier coefficients ~ (1/3)^k.
      const CurveFormula f =
          periodic ? formula("a + 0.1*sin(2*pi*a)/(1 + 0.6*cos(2*pi*a))", "0.2*cos(2*pi*a)/(1 + 0.6*cos(2*pi*a))", 1.0,
                             shift)
                   : formula("cos(2*pi*a)/(1 + 0.6*cos(2*pi*a))", "sin(2*pi*a)/(1 + 0.6*cos(2*pi*a))", 1.0);
      const auto exact = equal_arclength(f, 128);
      std::vector<double> errors;
      for (const int m : {16, 32, 64, 256}) {
        Eigen::MatrixXd points(2, m);
        for (int j = 0; j < m; ++j) points.col(j) = f(static_cast<double>(j) / m);
        CurveFormula sampled;
        sampled.samples = std::make_shared<const SampledCurve>(points, 1.0, shift);
        sampled.period = 1.0;
        sampled.shift = shift;
        CHECK(sampled.dimension() == 2);
        CHECK((sampled(3.0 / m) - points.col(3)).norm() < 1e-14);  // through every point
        const auto c = equal_arclength(sampled, 128);
        const double error =
            std::max((c.points - exact.points).cwiseAbs().maxCoeff(), std::abs(c.length - exact.length));
        MESSAGE("M = " << m << ": largest difference from the formula's curve " << error);
        errors.push_back(error);
        if (!periodic && m == 256) {
          // kappa = (X^2 / A^4 + y^2 / B^4)^(-3/2) / (A^2 B^2), X from the centre.
          const double a2 = 1 / (0.64 * 0.64), b2 = 1 / 0.64;
          const Eigen::ArrayXd x = c.points.row(0).transpose().array() + 0.6 * std::sqrt(a2);
          const Eigen::ArrayXd y = c.points.row(1).transpose().array();
          const Eigen::ArrayXd kappa = (x * x / (a2 * a2) + y * y / (b2 * b2)).pow(-1.5) / (a2 * b2);
          // Round-off amplified by the second derivative up to the band: (M/2)^2 eps ~ 4e-12,
          // times a constant that depends on FFTW's plan (measured 5e-12 with the heuristic's
          // plans, 1.003e-11 with the compiled wisdom's): 2.5e-11 still tells these points'
          // curvature from the formula's (1.6e-10).
          CHECK((plane::intrinsic(c).kappa - kappa).abs().maxCoeff() < 2.5e-11);
          MESSAGE("curvature: from the points " << (plane::intrinsic(c).kappa - kappa).abs().maxCoeff()
                                                << ", from the formula "
                                                << (plane::intrinsic(exact).kappa - kappa).abs().maxCoeff());
        }
      }
      for (std::size_t i = 1; i + 1 < errors.size(); ++i) CHECK(errors[i] < 0.1 * errors[i - 1]);
      CHECK(errors.back() < 1e-13);
    }
  }

  TEST_CASE("Cartesian curvature, length and area of a circle of radius 2") {
    const SpectralGrid g(64, 1.0);
    const Eigen::ArrayXd a = g.nodes();
    Eigen::MatrixXd p(2, 64);
    p.row(0) = (2.0 * (2 * pi * a).cos()).matrix().transpose();
    p.row(1) = (2.0 * (2 * pi * a).sin()).matrix().transpose();
    CHECK((plane_curvature(g, p, Eigen::Vector2d::Zero()) - 0.5).abs().maxCoeff() < 1e-12);
    CHECK(curve_length(g, p, Eigen::Vector2d::Zero()) == doctest::Approx(4 * pi).epsilon(1e-14));
    CHECK(plane_area(g, p) == doctest::Approx(4 * pi).epsilon(1e-14));
  }

  TEST_CASE("intrinsic then reconstruct returns the same curve (closed and shifted)") {
    for (bool periodic : {false, true}) {
      CAPTURE(periodic);
      const Eigen::Vector2d shift = periodic ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d::Zero();
      const auto c =
          periodic ? equal_arclength(formula("a + 0.1*sin(2*pi*a)", "0.1*cos(2*pi*a)", 1.0, shift), 256)
                   : equal_arclength(
                         formula("(1 + 0.2*sin(6*pi*a))*cos(2*pi*a)", "(1 + 0.2*sin(6*pi*a))*sin(2*pi*a)", 1.0), 256);
      const SpectralGrid g(256, 1.0);
      const auto in = plane::intrinsic(g, c.points, shift);
      const auto back = plane::reconstruct(g, in.kappa, in.length, in.theta0, in.anchor, shift);
      CHECK((back.points - c.points).cwiseAbs().maxCoeff() < 1e-10);
      CHECK(back.closure < 1e-10);
    }
  }
}
