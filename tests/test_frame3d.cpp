// The 3-D kappa1-kappa2-omega-L frame against direct Cartesian computations
// (ARCHITECTURE.md, Verification 2).
//
// Kinematics: on a generic closed space curve and on a z-periodic one, with smooth non-trivial
// U, V, l3, the curve and its frame are moved directly in Cartesian form, X -> X + e Xdot with
// Xdot = U N1 + V N2 + W T and e -> exp(e Lambda^) e (an exact rotation), for e = +-eps, +-2 eps;
// the intrinsic variables of the moved curve are measured (spectral derivatives of the points
// and of N1), and their central differences, Richardson-combined, are compared with the
// kernel's kappa1_t, kappa2_t, omega_t, L_t and with s_alpha,t = L_t / P. The map
// e -> measured variables is smooth, so the central difference is its derivative at 0 (the
// time derivative, by the chain rule) up to O(eps^4) after Richardson; the straight-line path
// differs from the true trajectory only at O(eps^2), which does not enter a first derivative.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "strand/curve.hpp"
#include "strand/frame3d.hpp"

using namespace strand;
constexpr double pi = std::numbers::pi;

namespace {

CurveFormula formula(const char* x, const char* y, const char* z, Eigen::Vector3d shift = Eigen::Vector3d::Zero()) {
  CurveFormula c;
  c.coordinates.emplace_back(x, "x");
  c.coordinates.emplace_back(y, "y");
  c.coordinates.emplace_back(z, "z");
  c.period = 2 * pi;
  c.shift = shift;
  return c;
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& v) {
  const double a = v.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d k;
  k << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  k /= a;
  return Eigen::Matrix3d::Identity() + std::sin(a) * k + (1 - std::cos(a)) * k * k;
}

struct Measured {
  Field kappa1, kappa2, omega, speed;
  double length = 0.0;
};

// Intrinsic variables of the curve and frame moved by e along (Xdot, Lambda).
Measured measure(const SpectralGrid& g, const space::Intrinsic& in, const Eigen::Matrix3Xd& points,
                 const Eigen::Vector3d& shift, const Eigen::Matrix3Xd& xdot, const Eigen::Matrix3Xd& lambda, double e) {
  const int n = g.size();
  const Eigen::Matrix3Xd x = points + e * xdot;
  Eigen::Matrix3Xd n1(3, n);
  for (int j = 0; j < n; ++j) n1.col(j) = rotation(e * lambda.col(j)) * in.frame.n1.col(j);
  const space::Intrinsic m = space::intrinsic(g, x, shift, n1);
  const Eigen::MatrixXd d1 = curve_derivative(g, x, shift, 1);
  return {m.kappa1, m.kappa2, m.omega, d1.colwise().norm().transpose().array(), m.length};
}

void check_kinematics(const CurveFormula& c, int n) {
  const SpectralGrid g(n, c.period);
  const EqualArclengthCurve eq = equal_arclength(c, n);
  const space::Intrinsic in = space::intrinsic(g, eq);
  const Eigen::Vector3d shift = c.shift;
  const Field a = g.nodes();
  const Field u = 0.4 + 0.3 * a.cos() - 0.2 * (2 * a).sin();
  const Field v = -0.2 + 0.25 * (a + 0.3).sin() + 0.1 * (3 * a).cos();
  const Field l3 = 0.3 * (2 * a).cos() + 0.15 * a.sin() + 0.1;
  const space::Rates r = space::kinematics(g, in.kappa1, in.kappa2, in.omega, in.length, u, v, l3, in.anchor);

  // Xdot, and Lambda measured independently: T_t = (Xdot_alpha)_perp / |X_alpha|, and the
  // normal part of Lambda is T x T_t.
  Eigen::Matrix3Xd xdot(3, n), lambda(3, n);
  for (int j = 0; j < n; ++j)
    xdot.col(j) = u[j] * in.frame.n1.col(j) + v[j] * in.frame.n2.col(j) + r.tangential[j] * in.frame.t.col(j);
  const Eigen::MatrixXd xdot_a = curve_derivative(g, xdot, Eigen::Vector3d::Zero(), 1);
  const double s_alpha = in.length / g.period();
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d t = in.frame.t.col(j);
    const Eigen::Vector3d tt = (xdot_a.col(j) - xdot_a.col(j).dot(t) * t) / s_alpha;
    lambda.col(j) = l3[j] * t + t.cross(tt);
  }
  // Eq. (50) against the Cartesian Lambda.
  const Eigen::Matrix3Xd lambda_kernel = space::rotation_vector(in.frame, r.lambda1, r.lambda2, l3);
  CHECK((lambda_kernel - lambda).cwiseAbs().maxCoeff() < 1e-10 * lambda.cwiseAbs().maxCoeff());

  const double eps = 1e-3;
  const Measured p1 = measure(g, in, eq.points, shift, xdot, lambda, eps);
  const Measured m1 = measure(g, in, eq.points, shift, xdot, lambda, -eps);
  const Measured p2 = measure(g, in, eq.points, shift, xdot, lambda, 2 * eps);
  const Measured m2 = measure(g, in, eq.points, shift, xdot, lambda, -2 * eps);
  auto rate = [&](auto get) -> Field {
    return ((4.0 * (get(p1) - get(m1)) / (2 * eps)) - (get(p2) - get(m2)) / (4 * eps)) / 3.0;
  };
  const Field k1_t = rate([](const Measured& m) { return m.kappa1; });
  const Field k2_t = rate([](const Measured& m) { return m.kappa2; });
  const Field w_t = rate([](const Measured& m) { return m.omega; });
  const Field speed_t = rate([](const Measured& m) { return m.speed; });
  const double length_t = (4.0 * (p1.length - m1.length) / (2 * eps) - (p2.length - m2.length) / (4 * eps)) / 3.0;

  // Tolerance: the Richardson truncation is O(eps^4) ~ 1e-12 times fourth time derivatives of
  // order 10-100 here, and round-off in the measured second derivatives of the points
  // (~1e-16 k_max^2 |X| ~ 1e-13) is amplified by 1/eps = 1e3: ~1e-10 of the rates, whose
  // magnitude is O(1-10). 1e-8 relative leaves a margin of ~10-100; the printed sign of
  // l3 k1 in eq. (53) misses by 2 |l3 k1| ~ 0.1-1 (checked below), so the check discriminates
  // by many orders of magnitude.
  const double scale = std::max({r.kappa1_t.abs().maxCoeff(), r.kappa2_t.abs().maxCoeff(), r.omega_t.abs().maxCoeff()});
  CAPTURE(scale);
  const double tol = 1e-8 * scale;
  CHECK((k1_t - r.kappa1_t).abs().maxCoeff() < tol);
  CHECK((k2_t - r.kappa2_t).abs().maxCoeff() < tol);
  CHECK((w_t - r.omega_t).abs().maxCoeff() < tol);
  CHECK(std::abs(length_t - r.length_t) < 1e-8 * std::abs(r.length_t));
  // W keeps the parametrisation at equal arclength: s_alpha,t is uniform, = L_t / P.
  CHECK((speed_t - r.length_t / g.period()).abs().maxCoeff() < 1e-8 * std::abs(r.length_t));
  // The rates are not trivially small, and the printed (53) would fail.
  CHECK(scale > 0.5);
  CHECK((k2_t - (r.kappa2_t - 2.0 * in.kappa1 * l3)).abs().maxCoeff() > 1e3 * tol);
  CHECK(std::abs(r.length_t) > 0.1);
}

}  // namespace

TEST_SUITE("frame3d") {
  // The curves are chosen (and N) so that their equal-arclength samples are resolved to
  // round-off: a reparametrised curve with strongly varying speed |X_a| has a slowly decaying
  // spectrum (the fig12 curve needs N = 512), and an unresolved curve limits every check.
  TEST_CASE("kinematics agree with a direct Cartesian evolution: closed curve") {
    check_kinematics(formula("cos(a) + 0.05*sin(2*a)", "sin(a) + 0.08*cos(3*a)", "0.2*sin(2*a) + 0.1*cos(a)"), 256);
  }

  TEST_CASE("kinematics agree with a direct Cartesian evolution: z-periodic curve") {
    check_kinematics(formula("0.3*cos(a) + 0.1*sin(2*a)", "0.3*sin(a) + 0.05*cos(3*a)", "a + 0.1*sin(a)",
                             Eigen::Vector3d(0, 0, 2 * pi)),
                     128);
  }

  TEST_CASE("initialisation gives a closing frame with constant omega; reconstruction returns the curve") {
    for (const auto& [c, what] : {std::pair{formula("sin(2*a)", "cos(a)", "sin(a) + 2*cos(2*a)"), "fig12 curve"},
                                  std::pair{formula("0.3*cos(a) + 0.1*sin(2*a)", "0.3*sin(a) + 0.05*cos(3*a)",
                                                    "a + 0.1*sin(a)", Eigen::Vector3d(0, 0, 2 * pi)),
                                            "z-periodic"}}) {
      CAPTURE(what);
      // The fig12 curve, reparametrised to equal arclength, is resolved to ~1e-9 at N = 256
      // and to round-off at N = 512.
      const int n = 512;
      const SpectralGrid g(n, 2 * pi);
      const EqualArclengthCurve eq = equal_arclength(c, n);
      const space::Intrinsic in = space::intrinsic(g, eq);
      // Independent checks of the intrinsic variables: k1^2 + k2^2 is the Cartesian |X_ss|^2
      // (from the formula's derivatives), and the frame is orthonormal with N1 . T = 0.
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector3d d1 = eq.derivatives[0].col(j), d2 = eq.derivatives[1].col(j);
        const double kappa = d1.cross(d2).norm() / std::pow(d1.norm(), 3);
        CHECK(std::hypot(in.kappa1[j], in.kappa2[j]) == doctest::Approx(kappa).epsilon(1e-12));
        CHECK(std::abs(in.frame.n1.col(j).dot(in.frame.t.col(j))) < 1e-14);
      }
      CHECK((in.omega - in.omega[0]).abs().maxCoeff() == 0.0);
      // The N1 field is smooth: its spectrum decays to round-off.
      const Spectrum n1x = g.forward(Field(in.frame.n1.row(0).transpose().array()));
      CHECK(n1x.tail(n / 8).abs().maxCoeff() < 1e-12);
      const space::Reconstruction rec =
          space::reconstruct(g, in.kappa1, in.kappa2, in.omega, in.length, in.anchor, c.shift);
      // Limited by the N = 512 representation of the curve (k1 spectrum tail ~2e-12, times
      // the length ~20), not by the Magnus integration (whose refinement changes nothing).
      CHECK(rec.closure < 1e-10);
      CHECK((rec.points - eq.points).cwiseAbs().maxCoeff() < 1e-10);
      CHECK((rec.frame.n1 - in.frame.n1).cwiseAbs().maxCoeff() < 1e-10);
      // A wrong omega does not close: the residual measures it.
      const space::Reconstruction bad =
          space::reconstruct(g, in.kappa1, in.kappa2, in.omega + 0.01, in.length, in.anchor, c.shift);
      CHECK(bad.closure > 1e-3);
    }
  }

  TEST_CASE("reconstruction of a tilted circle of radius 2 from k1 = 1/2, k2 = omega = 0 is exact") {
    const int n = 64;
    const SpectralGrid g(n, 2 * pi);
    const double radius = 2.0, length = 2 * pi * radius;
    space::Anchor an;
    const Eigen::Vector3d m = Eigen::Vector3d(1, 2, 3).normalized();
    const Eigen::Vector3d e1 = m.cross(Eigen::Vector3d(0, 0, 1)).normalized(), e2 = m.cross(e1);
    an.x = radius * e1;
    an.frame.col(0) = e2;   // T
    an.frame.col(1) = -e1;  // N1 = N, towards the centre
    an.frame.col(2) = e2.cross(-e1);
    const space::Reconstruction rec = space::reconstruct(g, Field::Constant(n, 1 / radius), Field::Zero(n),
                                                         Field::Zero(n), length, an, Eigen::Vector3d::Zero());
    const Field a = g.nodes();
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d exact = radius * (std::cos(a[j]) * e1 + std::sin(a[j]) * e2);
      CHECK((rec.points.col(j) - exact).norm() < 1e-13);
    }
    CHECK(rec.closure < 1e-13);
  }

  TEST_CASE("writhe: planar curves 0, and Calugareanu Lk = Tw + Wr for a ribbon") {
    const int n = 256;
    const SpectralGrid g(n, 2 * pi);
    const auto planar = equal_arclength(formula("cos(a) + 0.3*cos(2*a)", "sin(a)", "0"), n);
    CHECK(std::abs(space::writhe(g, planar.points)) < 1e-12);
    // (2,3) torus knot (trefoil) on a torus of radii 2 and 0.8, and the fig12 curve.
    for (const auto& c : {formula("(2 + 0.8*cos(3*a))*cos(2*a)", "(2 + 0.8*cos(3*a))*sin(2*a)", "0.8*sin(3*a)"),
                          formula("sin(2*a)", "cos(a)", "sin(a) + 2*cos(2*a)")}) {
      const auto eq = equal_arclength(c, n);
      const space::Intrinsic in = space::intrinsic(g, eq);
      const double wr = space::writhe(g, eq.points);
      // Spectral accuracy: N = 256 and N = 512 agree.
      const SpectralGrid g2(2 * n, 2 * pi);
      const double wr2 = space::writhe(g2, equal_arclength(c, 2 * n).points);
      CHECK(std::abs(wr - wr2) < 1e-9);
      // ... and so do N = 128 and N = 512 (a rule with an O(h^2) diagonal error misses by ~1e-3).
      const SpectralGrid g1(n / 2, 2 * pi);
      CHECK(std::abs(space::writhe(g1, equal_arclength(c, n / 2).points) - wr2) < 1e-9);
      // Ribbon X + d N1: its linking number with X is an integer, equal to Tw + Wr with
      // Tw = (1/2 pi) int omega ds (Calugareanu-White). The Gauss integral between the two
      // edges is smooth but peaked at distance d: sampled at N = 1024 (spacing < d / 10).
      const SpectralGrid g4(4 * n, 2 * pi);
      const auto eq4 = equal_arclength(c, 4 * n);
      const space::Intrinsic in4 = space::intrinsic(g4, eq4);
      const double tw = in4.omega.mean() * in4.length / (2 * pi);
      CHECK(std::abs(in.omega.mean() - in4.omega.mean()) < 1e-12);
      const double lk = space::linking_number(g4, eq4.points, eq4.points + 0.15 * in4.frame.n1);
      CAPTURE(wr);
      CAPTURE(tw);
      CAPTURE(lk);
      CHECK(std::abs(lk - std::round(lk)) < 1e-3);
      CHECK(std::abs(tw + wr - std::round(lk)) < 1e-9);
    }
  }
}
