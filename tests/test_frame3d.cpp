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
#include <stdexcept>
#include <string>

#include "rk4.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/frame3d.hpp"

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

// ---- Absolute motion: a direct Cartesian time evolution against the intrinsic system ----
//
// The kinematics checks above are all invariant under rigid motion. The anchor (X, T, N1 at
// alpha = 0) is not, and interacting filaments see absolute positions, so it is checked here
// against a time evolution that uses nothing of the kernel's kinematics: the points X_j and
// the frame vectors T_j, N1_j are integrated directly by classical RK4 with
//   X_t = U N1 + V N2 + W T,   e_t = Lambda x e,   Lambda = l3 T + T x T_t,
// where at every stage T = X_a / |X_a| and T_t = (X_t)_a,perp / |X_a| come from spectral
// derivatives of the points, and W from the points too: with g s_a = -T . (U N1 + V N2)_a
// (= (U k1 - V k2) s_a, but computed without any curvature), W = int_0^a (g s_a - <g s_a>)
// (equal arclength: s_a,t = W_a - g s_a is then uniform; W(0) = 0) or W = Wbar + that - its
// mean (material). In parallel the kernel's intrinsic state (k1, k2, w, L, anchor) is
// integrated by the same RK4 with space::kinematics, and the curve rebuilt with
// space::reconstruct. Both are the same motion of the same labelled points, so X_j, T_j, N1_j
// must agree at the end.
using Vector = Eigen::VectorXd;

using strand::testing::rk4;

Eigen::Map<Eigen::Matrix3Xd> block(Vector& y, int first, int n) { return {y.data() + first, 3, n}; }
Eigen::Map<const Eigen::Matrix3Xd> block(const Vector& y, int first, int n) { return {y.data() + first, 3, n}; }

Eigen::Matrix3Xd periodic_derivative(const SpectralGrid& g, const Eigen::Matrix3Xd& m) {
  return curve_derivative(g, m, Eigen::Vector3d::Zero(), 1);
}

// The prescribed motion: U, V, l3 fixed functions of the label alpha. If u1, v1 are given,
// (U, V) += c (u1, v1) with c uniform, chosen at every stage (by each side from its own state)
// so that <g> = 0: the motion is then inextensible, s_alpha is frozen pointwise and the
// material gauge's fixed L is exact. u1, v1 are fixed functions of alpha too (the initial
// k1, -k2, so that <g1> = <u1 k1 - v1 k2> ~ <k^2> stays away from 0); taking the current
// curvature instead would add c k_ss to k_t, a heat term that limits dt (and is ill-posed
// for c < 0).
struct Motion {
  Field u, v, l3;
  space::TangentialGauge gauge;
  Field u1, v1;  // empty: no compensation
};

struct CartesianCurve {
  Eigen::Matrix3Xd x, t, n1;
};

CartesianCurve evolve_cartesian(const SpectralGrid& g, const Eigen::Vector3d& shift, const CartesianCurve& start,
                                const Motion& m, double t_end, int steps) {
  const int n = g.size();
  Vector y(9 * n);
  block(y, 0, n) = start.x;
  block(y, 3 * n, n) = start.t;
  block(y, 6 * n, n) = start.n1;
  auto rhs = [&](const Vector& s) -> Vector {
    const Eigen::Matrix3Xd x = block(s, 0, n), t = block(s, 3 * n, n), n1 = block(s, 6 * n, n);
    const Eigen::MatrixXd xa = curve_derivative(g, x, shift, 1);
    Eigen::Matrix3Xd tc(3, n), normal(3, n);
    Field speed(n);
    for (int j = 0; j < n; ++j) {
      speed[j] = xa.col(j).norm();
      tc.col(j) = xa.col(j) / speed[j];
      normal.col(j) = m.u[j] * n1.col(j) + m.v[j] * t.col(j).cross(n1.col(j));
    }
    auto g_speed = [&](const Eigen::Matrix3Xd& vn) -> Field {  // g s_a = -T . (normal velocity)_a
      const Eigen::Matrix3Xd vn_a = periodic_derivative(g, vn);
      Field out(n);
      for (int j = 0; j < n; ++j) out[j] = -tc.col(j).dot(vn_a.col(j));
      return out;
    };
    if (m.u1.size() > 0) {
      Eigen::Matrix3Xd normal1(3, n);
      for (int j = 0; j < n; ++j) normal1.col(j) = m.u1[j] * n1.col(j) + m.v1[j] * t.col(j).cross(n1.col(j));
      normal -= (g_speed(normal).mean() / g_speed(normal1).mean()) * normal1;
    }
    Field w = g.antiderivative(g_speed(normal));
    if (m.gauge.kind == space::TangentialGauge::Kind::material) w += m.gauge.mean - w.mean();
    Eigen::Matrix3Xd xt(3, n);
    for (int j = 0; j < n; ++j) xt.col(j) = normal.col(j) + w[j] * tc.col(j);
    const Eigen::Matrix3Xd xt_a = periodic_derivative(g, xt);
    Vector out(9 * n);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d d = xt_a.col(j), tj = tc.col(j);
      const Eigen::Vector3d t_t = (d - d.dot(tj) * tj) / speed[j];
      const Eigen::Vector3d lambda = m.l3[j] * t.col(j) + tj.cross(t_t);
      out.segment<3>(3 * j) = xt.col(j);
      out.segment<3>(3 * n + 3 * j) = lambda.cross(t.col(j));
      out.segment<3>(6 * n + 3 * j) = lambda.cross(n1.col(j));
    }
    return out;
  };
  const Vector end = rk4(y, t_end / steps, steps, rhs);
  return {block(end, 0, n), block(end, 3 * n, n), block(end, 6 * n, n)};
}

// The anchor law used by the intrinsic run: the kernel's, or a deliberately wrong one.
enum class AnchorLaw { kernel, without_tangential, reversed_rotation };

struct IntrinsicRun {
  Field kappa1, kappa2, omega;
  double length = 0.0;
  space::Anchor anchor;
  double extension = 0.0;  // max |Rates::extension_rate| over the stages
};

IntrinsicRun evolve_intrinsic(const SpectralGrid& g, const space::Intrinsic& in, const Motion& m, double t_end,
                              int steps, AnchorLaw law = AnchorLaw::kernel) {
  const int n = g.size();
  Vector y(3 * n + 10);
  y.segment(0, n) = in.kappa1.matrix();
  y.segment(n, n) = in.kappa2.matrix();
  y.segment(2 * n, n) = in.omega.matrix();
  y[3 * n] = in.length;
  y.segment<3>(3 * n + 1) = in.anchor.x;
  y.segment<3>(3 * n + 4) = in.anchor.frame.col(0);
  y.segment<3>(3 * n + 7) = in.anchor.frame.col(1);
  double extension = 0.0;
  auto anchor_of = [n](const Vector& s) {
    space::Anchor a;
    a.x = s.segment<3>(3 * n + 1);
    a.frame.col(0) = s.segment<3>(3 * n + 4);
    a.frame.col(1) = s.segment<3>(3 * n + 7);
    a.frame.col(2) = a.frame.col(0).cross(a.frame.col(1));
    return a;
  };
  auto rhs = [&](const Vector& s) -> Vector {
    const Field k1 = s.segment(0, n).array(), k2 = s.segment(n, n).array(), w = s.segment(2 * n, n).array();
    const space::Anchor a = anchor_of(s);
    Field u = m.u, v = m.v;
    if (m.u1.size() > 0) {
      const double c = -(u * k1 - v * k2).mean() / (m.u1 * k1 - m.v1 * k2).mean();
      u += c * m.u1;
      v += c * m.v1;
    }
    space::Rates r = space::kinematics(g, k1, k2, w, s[3 * n], u, v, m.l3, a, m.gauge);
    extension = std::max(extension, std::abs(r.extension_rate));
    if (law == AnchorLaw::without_tangential) r.anchor_x_t -= r.tangential[0] * a.frame.col(0);
    if (law == AnchorLaw::reversed_rotation) r.anchor_frame_t = -r.anchor_frame_t;
    Vector out(3 * n + 10);
    out.segment(0, n) = r.kappa1_t.matrix();
    out.segment(n, n) = r.kappa2_t.matrix();
    out.segment(2 * n, n) = r.omega_t.matrix();
    out[3 * n] = r.length_t;
    out.segment<3>(3 * n + 1) = r.anchor_x_t;
    out.segment<3>(3 * n + 4) = r.anchor_frame_t.col(0);
    out.segment<3>(3 * n + 7) = r.anchor_frame_t.col(1);
    return out;
  };
  const Vector end = rk4(y, t_end / steps, steps, rhs);
  return {end.segment(0, n).array(),
          end.segment(n, n).array(),
          end.segment(2 * n, n).array(),
          end[3 * n],
          anchor_of(end),
          extension};
}

// Max deviations between the intrinsic run (rebuilt) and the Cartesian one.
struct Agreement {
  double anchor_x = 0.0, anchor_frame = 0.0, points = 0.0, frame = 0.0;
  double worst() const { return std::max({anchor_x, anchor_frame, points, frame}); }
};

Agreement agreement(const SpectralGrid& g, const IntrinsicRun& run, const CartesianCurve& c,
                    const Eigen::Vector3d& shift) {
  const space::Reconstruction rec =
      space::reconstruct(g, run.kappa1, run.kappa2, run.omega, run.length, run.anchor, shift);
  Agreement a;
  a.anchor_x = (run.anchor.x - c.x.col(0)).norm();
  a.anchor_frame =
      std::max((run.anchor.frame.col(0) - c.t.col(0)).norm(), (run.anchor.frame.col(1) - c.n1.col(0)).norm());
  a.points = (rec.points - c.x).colwise().norm().maxCoeff();
  a.frame =
      std::max((rec.frame.t - c.t).colwise().norm().maxCoeff(), (rec.frame.n1 - c.n1).colwise().norm().maxCoeff());
  return a;
}

void check_absolute_motion(const CurveFormula& f, int n, space::TangentialGauge gauge) {
  const bool material = gauge.kind == space::TangentialGauge::Kind::material;
  const SpectralGrid g(n, f.period);
  const EqualArclengthCurve eq = equal_arclength(f, n);
  const space::Intrinsic in = space::intrinsic(g, eq);
  const Eigen::Vector3d shift = f.shift;
  const Field a = g.nodes();
  Motion m;
  m.u = 0.4 + 0.3 * a.cos() - 0.2 * (2 * a).sin();
  m.v = -0.2 + 0.25 * (a + 0.3).sin() + 0.1 * (3 * a).cos();
  m.l3 = 0.3 * (2 * a).cos() + 0.15 * a.sin() + 0.1;
  m.gauge = gauge;
  if (material) {
    m.u1 = in.kappa1;
    m.v1 = -in.kappa2;
  }
  const double t_end = 0.05;
  const int steps = 100;
  const CartesianCurve cart = evolve_cartesian(g, shift, {eq.points, in.frame.t, in.frame.n1}, m, t_end, steps);
  const IntrinsicRun run = evolve_intrinsic(g, in, m, t_end, steps);
  const Agreement ok = agreement(g, run, cart, shift);

  // The Cartesian run on its own: its frame stays the tangent of its points, and s_alpha stays
  // uniform (equal arclength) or frozen at L / P (material, inextensible motion).
  const Eigen::MatrixXd xa = curve_derivative(g, cart.x, shift, 1);
  const Field speed = xa.colwise().norm().transpose().array();
  double tangent = 0.0;
  for (int j = 0; j < n; ++j) tangent = std::max(tangent, (xa.col(j) / speed[j] - cart.t.col(j)).norm());
  const double speed_spread =
      material ? (speed - in.length / g.period()).abs().maxCoeff() : (speed - speed.mean()).abs().maxCoeff();
  MESSAGE(std::string(material ? "material" : "equal-arclength"), " gauge, ",
          std::string(f.closed() ? "closed" : "z-periodic"), " curve: |dX0| ", ok.anchor_x, ", |d(T0, N1_0)| ",
          ok.anchor_frame, ", max |dX| ", ok.points, ", max |d(T, N1)| ", ok.frame, "; Cartesian run: |T - X_a/|X_a|| ",
          tangent, ", s_alpha spread ", speed_spread, "; L ", in.length, " -> ", run.length, ", max |extension_rate| ",
          run.extension);
  // Tolerance. The two runs are the same ODE in different coordinates, each integrated by RK4 with
  // dt = 5e-4: global error ~ t dt^4 |y^(5)| ~ 0.05 * 6e-14 * O(10-100) < 1e-12 per side. The
  // whole-curve comparison has a floor set by the representation, not by the motion: rebuilding
  // the t = 0 intrinsic state already misses the sampled points by 5e-12 (closed, N = 256) and
  // 7e-12 (z-periodic, N = 128), as in the reconstruction test above (< 1e-10 there), and the
  // t = 0.05 differences equal that floor for 25 to 200 steps (measured), i.e. the RK4 and
  // round-off errors of the runs are below it. The anchor itself (no reconstruction) agrees to
  // ~1e-16 - 4e-14 in position and 2e-15 - 2e-12 in frame. 1e-10 leaves a margin of > 10 over
  // the floor, while the anchor moves by ~|X_t| t ~ 0.02 and a wrong anchor law misses by
  // 1e-3 - 0.3 (below).
  const double tol = 1e-10;
  CHECK(ok.worst() < tol);
  CHECK(tangent < tol);
  CHECK(speed_spread < tol);
  // The motion is not trivially small: the anchor moved and turned.
  CHECK((cart.x.col(0) - eq.points.col(0)).norm() > 1e-2);
  CHECK((cart.n1.col(0) - in.frame.n1.col(0)).norm() > 1e-2);
  if (material) {
    CHECK(run.length == in.length);
    CHECK(run.extension < 1e-12);  // the compensated motion is inextensible
  } else {
    CHECK(std::abs(run.length - in.length) > 1e-3);
  }
  // Deliberately wrong anchor laws fail by far more than the tolerance. (In the equal-arclength
  // gauge W(0) = 0, so dropping W(0) T(0) changes nothing there.)
  const Agreement reversed =
      agreement(g, evolve_intrinsic(g, in, m, t_end, steps, AnchorLaw::reversed_rotation), cart, shift);
  MESSAGE("  e0_t = -Lambda(0) x e0 instead: |dX0| ", reversed.anchor_x, ", |d(T0, N1_0)| ", reversed.anchor_frame,
          ", max |dX| ", reversed.points);
  CHECK(reversed.anchor_frame > 1e4 * tol);
  CHECK(reversed.points > 1e4 * tol);
  if (material) {
    const Agreement slid =
        agreement(g, evolve_intrinsic(g, in, m, t_end, steps, AnchorLaw::without_tangential), cart, shift);
    MESSAGE("  X0_t without W(0) T(0): |dX0| ", slid.anchor_x, ", max |dX| ", slid.points);
    CHECK(slid.anchor_x > 1e4 * tol);
    CHECK(slid.points > 1e4 * tol);
  }
}

// Values of the (shift-periodic) sampled points and of a periodic frame at alpha_j + delta.
Eigen::Matrix3Xd shifted_points(const SpectralGrid& g, const Eigen::Matrix3Xd& m, const Eigen::Vector3d& shift,
                                double delta) {
  const Eigen::MatrixXd p = periodic_part(m, shift);
  const Field a = g.nodes();
  Eigen::Matrix3Xd out(3, m.cols());
  for (int d = 0; d < 3; ++d) {
    const Spectrum hat = g.forward(Field(p.row(d).transpose().array()));
    for (int j = 0; j < g.size(); ++j)
      out(d, j) = g.interpolate(hat, a[j] + delta) + shift[d] * (a[j] + delta) / g.period();
  }
  return out;
}

// Rigid sliding: with U = V = 0 the material gauge's W = Wbar slides the rod along itself. The
// curve as a set does not move: X(alpha, t) = X(alpha + delta, 0), delta = Wbar t / s_alpha, so
// the anchor runs along the curve (X0_t = Wbar T(0)); the frame at a material point is the
// frame field at the shifted label turned about T by phi = (l3 - Wbar w) t (w constant here):
// Lambda = Wbar (k2 N1 + k1 N2) + l3 T = Wbar Omega + (l3 - Wbar w) T and e_s = Omega x e.
// With l3 = Wbar w nothing turns at all. An exact solution, independent of both runs above.
void check_sliding(const CurveFormula& f, int n) {
  const SpectralGrid g(n, f.period);
  const EqualArclengthCurve eq = equal_arclength(f, n);
  const space::Intrinsic in = space::intrinsic(g, eq);
  const Eigen::Vector3d shift = f.shift;
  const double wbar = 0.3, t_end = 0.05, s_alpha = in.length / g.period(), delta = wbar * t_end / s_alpha;
  const Eigen::Matrix3Xd x = shifted_points(g, eq.points, shift, delta);
  const Eigen::Matrix3Xd t = shifted_points(g, in.frame.t, Eigen::Vector3d::Zero(), delta);
  const Eigen::Matrix3Xd n1 = shifted_points(g, in.frame.n1, Eigen::Vector3d::Zero(), delta);
  for (const double spin : {0.0, wbar * in.omega[0]}) {
    CAPTURE(spin);
    Motion m;
    m.u = m.v = Field::Zero(n);
    m.l3 = Field::Constant(n, spin);
    m.gauge = {space::TangentialGauge::Kind::material, wbar};
    const IntrinsicRun run = evolve_intrinsic(g, in, m, t_end, 100);
    const double phi = (spin - wbar * in.omega[0]) * t_end;
    Eigen::Matrix3Xd turned(3, n);
    for (int j = 0; j < n; ++j) turned.col(j) = std::cos(phi) * n1.col(j) + std::sin(phi) * t.col(j).cross(n1.col(j));
    const Agreement ok = agreement(g, run, {x, t, turned}, shift);
    MESSAGE("sliding by Wbar = 0.3 (l3 = ", spin, ", ", std::string(f.closed() ? "closed" : "z-periodic"), "): |dX0| ",
            ok.anchor_x, ", |d(T0, N1_0)| ", ok.anchor_frame, ", max |dX| ", ok.points, ", max |d(T, N1)| ", ok.frame,
            "; |X0(t) - X0(0)| ", (run.anchor.x - in.anchor.x).norm(), ", L ", in.length, " -> ", run.length);
    CHECK(ok.worst() < 1e-10);
    if (spin == 0.0) {
      // With l3 = 0 the material frame does turn about T against the frame field (by -Wbar w t);
      // the check tells: the unturned frame field misses by |phi| ~ 1e-4 - 6e-4.
      CAPTURE(phi);
      CHECK(agreement(g, run, {x, t, n1}, shift).frame > 1e4 * 1e-10);
    }
    CHECK(run.length == in.length);
    CHECK(run.extension == 0.0);
    // The anchor moved along T(0) (to first order: |X0(t) - X0(0) - Wbar t T(0)| = O(t^2 k)).
    const Eigen::Vector3d moved = run.anchor.x - in.anchor.x;
    CHECK(moved.norm() == doctest::Approx(wbar * t_end).epsilon(1e-2));
    CHECK((moved - wbar * t_end * in.anchor.frame.col(0)).norm() <
          2 * (wbar * t_end) * (wbar * t_end) * (in.kappa1.square() + in.kappa2.square()).sqrt().maxCoeff());
  }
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
    // Closed curves only: one period of a z-periodic filament is rejected, not given a wrong number.
    const auto helix = equal_arclength(formula("0.5*cos(3*a)", "0.5*sin(3*a)", "a", Eigen::Vector3d(0, 0, 2 * pi)), n);
    CHECK_THROWS_AS(space::writhe(g, helix.points), std::invalid_argument);
    CHECK_THROWS_AS(space::linking_number(g, helix.points, planar.points), std::invalid_argument);
    CHECK_THROWS_AS(space::linking_number(g, planar.points, helix.points), std::invalid_argument);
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

  TEST_CASE("the 3-D anchor moves as a direct Cartesian evolution of the curve and its frame: closed curve") {
    check_absolute_motion(formula("cos(a) + 0.05*sin(2*a)", "sin(a) + 0.08*cos(3*a)", "0.2*sin(2*a) + 0.1*cos(a)"), 256,
                          {});
  }

  TEST_CASE("the 3-D anchor moves as a direct Cartesian evolution of the curve and its frame: z-periodic curve") {
    check_absolute_motion(formula("0.3*cos(a) + 0.1*sin(2*a)", "0.3*sin(a) + 0.05*cos(3*a)", "a + 0.1*sin(a)",
                                  Eigen::Vector3d(0, 0, 2 * pi)),
                          128, {});
  }

  TEST_CASE("material gauge: an inextensible motion with mean sliding moves the rod as a direct Cartesian evolution") {
    const space::TangentialGauge material{space::TangentialGauge::Kind::material, 0.3};
    check_absolute_motion(formula("cos(a) + 0.05*sin(2*a)", "sin(a) + 0.08*cos(3*a)", "0.2*sin(2*a) + 0.1*cos(a)"), 256,
                          material);
    check_absolute_motion(formula("0.3*cos(a) + 0.1*sin(2*a)", "0.3*sin(a) + 0.05*cos(3*a)", "a + 0.1*sin(a)",
                                  Eigen::Vector3d(0, 0, 2 * pi)),
                          128, material);
  }

  TEST_CASE("material gauge: mean sliding alone slides the rod along itself, X0 along T(0), the curve unmoved") {
    check_sliding(formula("cos(a) + 0.05*sin(2*a)", "sin(a) + 0.08*cos(3*a)", "0.2*sin(2*a) + 0.1*cos(a)"), 256);
    check_sliding(formula("0.3*cos(a) + 0.1*sin(2*a)", "0.3*sin(a) + 0.05*cos(3*a)", "a + 0.1*sin(a)",
                          Eigen::Vector3d(0, 0, 2 * pi)),
                  128);
  }

  TEST_CASE("material gauge: W has mean Wbar and W_s = g - <g>; L is fixed; extension_rate = -L <g> in both gauges") {
    const int n = 256;
    const SpectralGrid g(n, 2 * pi);
    const space::Intrinsic in = space::intrinsic(
        g,
        equal_arclength(formula("cos(a) + 0.05*sin(2*a)", "sin(a) + 0.08*cos(3*a)", "0.2*sin(2*a) + 0.1*cos(a)"), n));
    const Field a = g.nodes();
    const Field u = 0.4 + 0.3 * a.cos(), v = -0.2 + 0.25 * (a + 0.3).sin(), l3 = 0.1 * a.sin();
    const space::Rates eq = space::kinematics(g, in.kappa1, in.kappa2, in.omega, in.length, u, v, l3, in.anchor);
    const space::Rates mat = space::kinematics(g, in.kappa1, in.kappa2, in.omega, in.length, u, v, l3, in.anchor,
                                               {space::TangentialGauge::Kind::material, -0.7});
    const Field gg = u * in.kappa1 - v * in.kappa2;
    const double s_alpha = in.length / g.period();
    CHECK(eq.extension_rate == doctest::Approx(-in.length * gg.mean()).epsilon(1e-14));
    CHECK(eq.length_t == eq.extension_rate);
    CHECK(mat.extension_rate == eq.extension_rate);
    CHECK(std::abs(eq.extension_rate) > 0.1);  // this (U, V) is not inextensible
    CHECK(mat.length_t == 0.0);
    CHECK(std::abs(eq.tangential[0]) < 1e-15);
    CHECK(mat.tangential.mean() == doctest::Approx(-0.7).epsilon(1e-14));
    CHECK((g.derivative(mat.tangential) / s_alpha - (gg - gg.mean())).abs().maxCoeff() < 1e-12);
    CHECK((mat.tangential - eq.tangential - (mat.tangential[0] - eq.tangential[0])).abs().maxCoeff() < 1e-14);
    // The anchor slides with W(0).
    CHECK((mat.anchor_x_t - eq.anchor_x_t - mat.tangential[0] * in.anchor.frame.col(0)).norm() < 1e-14);
  }
}
