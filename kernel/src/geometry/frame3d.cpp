#include "strand/geometry/frame3d.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace strand::space {

namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

Field row(const Eigen::Matrix3Xd& m, int d) { return m.row(d).transpose().array(); }

// The rotation exp([v]x), [v]x the skew matrix of v, as Rodrigues' I + s K + c K^2 (an exact
// rotation): v and its coefficients s = sin(a)/a, c = (1 - cos(a))/a^2, a = |v|.
struct Increment {
  double x, y, z, s, c;
};

// s and c of |v|^2 = a2. Below 0.25 rad from their Taylor series (truncation < 0.25^12/13! ~
// 1e-17), where libm's sincos was a tenth of a rod run; the caller redoes larger angles with
// exact_coefficients (this one has no branch, so a loop of it vectorises).
inline void series_coefficients(double a2, double& s, double& c) {
  constexpr double i6 = 1.0 / 6, i20 = 1.0 / 20, i42 = 1.0 / 42, i72 = 1.0 / 72, i110 = 1.0 / 110;
  constexpr double i12 = 1.0 / 12, i30 = 1.0 / 30, i56 = 1.0 / 56, i90 = 1.0 / 90, i132 = 1.0 / 132;
  s = 1.0 - a2 * i6 * (1.0 - a2 * i20 * (1.0 - a2 * i42 * (1.0 - a2 * i72 * (1.0 - a2 * i110))));
  c = 0.5 * (1.0 - a2 * i12 * (1.0 - a2 * i30 * (1.0 - a2 * i56 * (1.0 - a2 * i90 * (1.0 - a2 * i132)))));
}
constexpr double series_limit = 0.0625;  // a2 below which the series serve
void exact_coefficients(double a2, double& s, double& c) {
  const double angle = std::sqrt(a2);
  s = std::sin(angle) / angle;
  c = (1.0 - std::cos(angle)) / a2;
}

// r <- r exp([v]x). Row by row, rho K = rho x v, so r exp = r + s (r K) + c (r K) K: six cross
// products instead of forming K^2 and a matrix product (the reconstruction does this once per
// sub-cell and node, in sequence).
void rotate_by(Eigen::Matrix3d& r, const Increment& v) {
  for (int i = 0; i < 3; ++i) {
    const double x = r(i, 0), y = r(i, 1), z = r(i, 2);
    const double ux = y * v.z - z * v.y, uy = z * v.x - x * v.z, uz = x * v.y - y * v.x;
    const double wx = uy * v.z - uz * v.y, wy = uz * v.x - ux * v.z, wz = ux * v.y - uy * v.x;
    r(i, 0) = x + v.s * ux + v.c * wx;
    r(i, 1) = y + v.s * uy + v.c * wy;
    r(i, 2) = z + v.s * uz + v.c * wz;
  }
}

// Rotation of v about the unit axis a by angle theta.
Eigen::Vector3d rotate(const Eigen::Vector3d& v, const Eigen::Vector3d& a, double theta) {
  return v * std::cos(theta) + a.cross(v) * std::sin(theta) + a * a.dot(v) * (1.0 - std::cos(theta));
}

// A unit vector orthogonal to t.
Eigen::Vector3d some_normal(const Eigen::Vector3d& t) {
  Eigen::Index i = 0;
  t.cwiseAbs().minCoeff(&i);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[i] = 1.0;
  return (e - e.dot(t) * t).normalized();
}

// Spectral derivative in alpha of each row of a periodic 3 x N field.
Eigen::Matrix3Xd derivative_rows(const SpectralGrid& grid, const Eigen::Matrix3Xd& m) {
  Eigen::Matrix3Xd out(3, m.cols());
  for (int d = 0; d < 3; ++d) out.row(d) = grid.derivative(row(m, d)).matrix().transpose();
  return out;
}

// The frame-building core shared by the intrinsic() overloads. t: unit tangents; k: curvature
// vector T_s; speed: |X_alpha| at the nodes; n1: a smooth periodic unit normal field (if
// constant_twist, it is rotated so that omega is constant).
Intrinsic build(const SpectralGrid& grid, const Eigen::Matrix3Xd& points, const Eigen::Matrix3Xd& t,
                const Eigen::Matrix3Xd& k, const Field& speed, double length, Eigen::Matrix3Xd n1,
                bool constant_twist) {
  const int n = grid.size();
  for (int j = 0; j < n; ++j) n1.col(j) = (n1.col(j) - n1.col(j).dot(t.col(j)) * t.col(j)).normalized();
  Eigen::Matrix3Xd n2(3, n);
  for (int j = 0; j < n; ++j) n2.col(j) = t.col(j).cross(n1.col(j));
  const Eigen::Matrix3Xd n1_a = derivative_rows(grid, n1);
  Field twist(n);
  for (int j = 0; j < n; ++j) twist[j] = n1_a.col(j).dot(n2.col(j)) / speed[j];
  Intrinsic in;
  in.length = length;
  if (constant_twist) {
    // phi_s = w - twist with w constant and phi periodic mod 2 pi (see the header).
    const double total = (twist * speed).mean() * grid.period();  // int twist ds
    const double wind = std::round(-total / two_pi);
    const double w = (total + two_pi * wind) / length;
    const Field phi = w * grid.integral(speed) - grid.integral(twist * speed);  // phi(P) = 2 pi wind
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d a = n1.col(j), b = n2.col(j);
      n1.col(j) = std::cos(phi[j]) * a + std::sin(phi[j]) * b;
      n2.col(j) = t.col(j).cross(n1.col(j));
    }
    in.omega = Field::Constant(n, w);
  } else {
    in.omega = twist;
  }
  in.kappa1.resize(n);
  in.kappa2.resize(n);
  for (int j = 0; j < n; ++j) {
    in.kappa1[j] = k.col(j).dot(n1.col(j));
    in.kappa2[j] = -k.col(j).dot(n2.col(j));
  }
  in.anchor.x = points.col(0);
  in.anchor.frame.col(0) = t.col(0);
  in.anchor.frame.col(1) = n1.col(0);
  in.anchor.frame.col(2) = n2.col(0);
  in.frame = {t, n1, n2};
  return in;
}

// A smooth periodic reference normal field: discrete parallel transport (the minimal rotation
// between neighbouring tangents), its holonomy spread linearly over the period.
Eigen::Matrix3Xd reference_normal(const Eigen::Matrix3Xd& t) {
  const Eigen::Index n = t.cols();
  Eigen::Matrix3Xd m(3, n);
  m.col(0) = some_normal(t.col(0));
  Eigen::Vector3d last = m.col(0);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Vector3d a = t.col(j), b = t.col((j + 1) % n);
    const Eigen::Vector3d axis = a.cross(b);
    const double sn = axis.norm(), cs = a.dot(b);
    Eigen::Vector3d next = m.col(j);
    if (sn > 0.0) next = rotate(next, axis / sn, std::atan2(sn, cs));
    if (j + 1 < n)
      m.col(j + 1) = next;
    else
      last = next;
  }
  const Eigen::Vector3d m0 = m.col(0);
  const double holonomy = std::atan2(m0.cross(last).dot(t.col(0)), m0.dot(last));
  for (Eigen::Index j = 0; j < n; ++j)
    m.col(j) = rotate(m.col(j), t.col(j), -holonomy * static_cast<double>(j) / static_cast<double>(n));
  return m;
}

// out[k] = z^k, by recurrence in real arithmetic (std::complex's product checks for NaNs
// through a library call).
void powers(std::complex<double> z, Spectrum& out) {
  double re = 1.0, im = 0.0;
  for (Eigen::Index k = 0; k < out.size(); ++k) {
    out[k] = {re, im};
    const double next = re * z.real() - im * z.imag();
    im = re * z.imag() + im * z.real();
    re = next;
  }
}

// Values at alpha_j + delta of the trigonometric interpolant of fhat, given the phase factors
// e^{i k delta} (the Nyquist mode keeps its real part times cos(k delta)).
void shifted(const SpectralGrid& grid, const Spectrum& fhat, const Spectrum& phase, Spectrum& work,
             Eigen::Ref<Field> out) {
  const int half = grid.size() / 2;
  work.head(half) = fhat.head(half) * phase.head(half);
  work[half] = fhat[half].real() * phase[half].real();
  grid.inverse(work, out);
}

double gauss_sum(const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& xa, const Eigen::Matrix3Xd& y,
                 const Eigen::Matrix3Xd& ya, bool same) {
  double sum = 0.0;
  const Eigen::Index n = x.cols(), m = y.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = x.col(i), ti = xa.col(i);
    for (Eigen::Index j = same ? i + 1 : 0; j < m; ++j) {
      const Eigen::Vector3d r = xi - y.col(j);
      const double d2 = r.squaredNorm();
      sum += ti.cross(ya.col(j)).dot(r) / (d2 * std::sqrt(d2));
    }
  }
  return same ? 2.0 * sum : sum;
}

// Rejects a sample that is not of a closed curve (see writhe in the header).
void require_closed(const Eigen::Matrix3Xd& points, const char* what) {
  const Eigen::Index n = points.cols();
  if (n < 3) return;
  double widest = 0.0;
  for (Eigen::Index j = 0; j + 1 < n; ++j) widest = std::max(widest, (points.col(j + 1) - points.col(j)).norm());
  const double gap = (points.col(0) - points.col(n - 1)).norm();
  if (gap > 2.0 * widest)
    throw std::invalid_argument(fmt::format(
        "space::{} is for closed curves: the sample's wrap-around gap {:.3g} exceeds twice its largest spacing {:.3g} "
        "(a shift-periodic filament?)",
        what, gap, widest));
}

}  // namespace

Rates kinematics(const SpectralGrid& grid, const FieldRef& kappa1, const FieldRef& kappa2, const FieldRef& omega,
                 double length, const FieldRef& u, const FieldRef& v, const FieldRef& lambda3, const Anchor& anchor,
                 const TangentialGauge& gauge) {
  const double s_alpha = length / grid.period();
  const int n = grid.size();
  auto d_s = [&](const FieldRef& f) {
    Field d = grid.derivative(f);
    d /= s_alpha;  // in place: one field allocated, not two
    return d;
  };
  // d/ds of two fields with one complex transform pair.
  Field da(n), db(n);
  auto d_s_pair = [&](const FieldRef& a, const FieldRef& b) {
    grid.derivatives(a, b, da, db);
    da /= s_alpha;
    db /= s_alpha;
  };
  const Field g = u * kappa1 - v * kappa2;
  Rates r;
  r.tangential = s_alpha * grid.antiderivative(g);  // W_s = g - <g>, W(0) = 0: eq. (56)
  r.extension_rate = -length * g.mean();
  if (gauge.kind == TangentialGauge::Kind::material) {
    r.tangential += gauge.mean - r.tangential.mean();  // mean(W) = Wbar; s_alpha and L fixed
    r.length_t = 0.0;
  } else {
    r.length_t = r.extension_rate;
  }
  const Field& w = r.tangential;
  d_s_pair(u, v);
  r.lambda1 = -db - u * omega + w * kappa2;  // eq. (50)
  r.lambda2 = da - v * omega + w * kappa1;
  const double rate = r.length_t / length;
  d_s_pair(r.lambda2, r.lambda1);
  r.kappa1_t = da + omega * r.lambda1 - kappa2 * lambda3 - kappa1 * rate;
  r.kappa2_t = db + kappa1 * lambda3 - omega * r.lambda2 - kappa2 * rate;
  r.omega_t = kappa2 * r.lambda2 - kappa1 * r.lambda1 - omega * rate;
  if ((lambda3 != 0.0).any()) r.omega_t += d_s(lambda3);  // no spin (curve shortening): one FFT pair fewer
  const Eigen::Vector3d t0 = anchor.frame.col(0), n10 = anchor.frame.col(1), n20 = anchor.frame.col(2);
  r.anchor_x_t = u[0] * n10 + v[0] * n20 + w[0] * t0;
  const Eigen::Vector3d big_lambda = lambda3[0] * t0 + r.lambda1[0] * n10 + r.lambda2[0] * n20;
  for (int c = 0; c < 3; ++c) r.anchor_frame_t.col(c) = big_lambda.cross(anchor.frame.col(c));
  return r;
}

Eigen::Matrix3Xd rotation_vector(const Frame& frame, const FieldRef& lambda1, const FieldRef& lambda2,
                                 const FieldRef& lambda3) {
  Eigen::Matrix3Xd out(3, frame.t.cols());
  for (Eigen::Index j = 0; j < out.cols(); ++j)
    out.col(j) = lambda3[j] * frame.t.col(j) + lambda1[j] * frame.n1.col(j) + lambda2[j] * frame.n2.col(j);
  return out;
}

Reconstruction reconstruct(const SpectralGrid& grid, const FieldRef& kappa1, const FieldRef& kappa2,
                           const FieldRef& omega, double length, const Anchor& anchor, const Eigen::Vector3d& shift,
                           int refine) {
  const int n = grid.size();
  const double s_alpha = length / grid.period();
  const double h = grid.spacing();
  if (refine <= 0) {
    // Sub-cells small enough that the frame turns by at most 0.03 rad in each: the Magnus
    // method's local error, ~angle^7, then stays at round-off (measured on a writhed rod's
    // curvatures: |dX| 1.8e-9, 3e-11, 5e-13, 3e-14 for 0.24, 0.12, 0.06, 0.03 rad per sub-cell).
    const double rate = (omega.square() + kappa1.square() + kappa2.square()).sqrt().maxCoeff() * s_alpha;
    refine = std::clamp(static_cast<int>(std::ceil(rate * h / 0.03)), 1, 128);
  }
  const double delta = h / refine;
  // Body components (w, k2, k1) of the Darboux vector at the three Gauss points of every
  // sub-cell, stored sub-cell after sub-cell in the order the integration reads them.
  const double c[3] = {0.5 - std::sqrt(15.0) / 10.0, 0.5, 0.5 + std::sqrt(15.0) / 10.0};
  const Spectrum hat[3] = {s_alpha * grid.forward(omega), s_alpha * grid.forward(kappa2),
                           s_alpha * grid.forward(kappa1)};
  // The shift (i + c) delta's phase factors by recurrence in i: e^{i k delta} per sub-cell
  // (round-off grows like refine * eps), not sincos per sub-cell and mode; and in k, from one
  // sincos per shift (round-off ~ k eps): 4 (N/2 + 1) sincos were a twentieth of a rod run.
  Spectrum step(grid.modes()), work(grid.modes());
  Spectrum phase[3] = {Spectrum(grid.modes()), Spectrum(grid.modes()), Spectrum(grid.modes())};
  powers(std::polar(1.0, grid.wavenumber(1) * delta), step);
  for (int gp = 0; gp < 3; ++gp) powers(std::polar(1.0, grid.wavenumber(1) * c[gp] * delta), phase[gp]);
  // body(i n + j, 3 gp + f): field f at Gauss point gp of sub-cell i of cell j, each transform's
  // output contiguous.
  Eigen::ArrayXXd body(static_cast<Eigen::Index>(n) * refine, 9);
  for (int i = 0; i < refine; ++i)
    for (int gp = 0; gp < 3; ++gp) {
      for (int f = 0; f < 3; ++f)
        shifted(grid, hat[f], phase[gp], work, body.col(3 * gp + f).segment(static_cast<Eigen::Index>(i) * n, n));
      phase[gp] *= step;
    }
  // R = [T N1 N2] solves R_alpha = R B(alpha), B the skew matrix of the body vector b; its
  // transpose solves Z' = -B Z, to which the 6th-order Magnus method with Gauss points (Blanes,
  // Casas & Ros 2000) applies; commutators of skew matrices are cross products.
  Reconstruction rec;
  rec.frame.t.resize(3, n);
  rec.frame.n1.resize(3, n);
  rec.frame.n2.resize(3, n);
  // The sub-cells' Magnus exponents do not depend on the frame: all of them first, in a loop
  // without branches that vectorises (in sub-cell order i n + j, as body), then the product
  // along the rod, the only part in sequence.
  const double sq15 = std::sqrt(15.0);
  const Eigen::Index subcells = static_cast<Eigen::Index>(n) * refine;
  std::vector<Increment> increments(static_cast<std::size_t>(subcells));
  for (Eigen::Index at = 0; at < subcells; ++at) {
    // a_g = -body at Gauss point g; b1, b2, b3 their combinations, c1 = b1 x b2,
    // c2 = -(1/60) b1 x (2 b3 + c1), m = b1 + b3/12 + (1/240) (-20 b1 - b3 + c1) x (b2 + c2).
    double a[3][3];
    for (int g = 0; g < 3; ++g)
      for (int f = 0; f < 3; ++f) a[g][f] = -body(at, 3 * g + f);
    double b1[3], b2[3], b3[3];
    for (int f = 0; f < 3; ++f) {
      b1[f] = delta * a[1][f];
      b2[f] = (sq15 * delta / 3.0) * (a[2][f] - a[0][f]);
      b3[f] = (10.0 * delta / 3.0) * (a[2][f] - 2.0 * a[1][f] + a[0][f]);
    }
    const auto cross = [](const double* x, const double* y, double* out) {
      out[0] = x[1] * y[2] - x[2] * y[1];
      out[1] = x[2] * y[0] - x[0] * y[2];
      out[2] = x[0] * y[1] - x[1] * y[0];
    };
    double c1[3], c2[3], e[3], g[3], h[3], cr[3];
    cross(b1, b2, c1);
    for (int f = 0; f < 3; ++f) e[f] = 2.0 * b3[f] + c1[f];
    cross(b1, e, c2);
    for (int f = 0; f < 3; ++f) {
      c2[f] = -(1.0 / 60.0) * c2[f];
      g[f] = -20.0 * b1[f] - b3[f] + c1[f];
      h[f] = b2[f] + c2[f];
    }
    cross(g, h, cr);
    Increment& v = increments[static_cast<std::size_t>(at)];
    v.x = -(b1[0] + (1.0 / 12.0) * b3[0] + (1.0 / 240.0) * cr[0]);
    v.y = -(b1[1] + (1.0 / 12.0) * b3[1] + (1.0 / 240.0) * cr[1]);
    v.z = -(b1[2] + (1.0 / 12.0) * b3[2] + (1.0 / 240.0) * cr[2]);
    series_coefficients(v.x * v.x + v.y * v.y + v.z * v.z, v.s, v.c);
  }
  for (Increment& v : increments) {
    const double a2 = v.x * v.x + v.y * v.y + v.z * v.z;
    if (!(a2 < series_limit)) exact_coefficients(a2, v.s, v.c);
  }
  Eigen::Matrix3d r = anchor.frame;
  for (int j = 0; j < n; ++j) {
    rec.frame.t.col(j) = r.col(0);
    rec.frame.n1.col(j) = r.col(1);
    rec.frame.n2.col(j) = r.col(2);
    for (int i = 0; i < refine; ++i) rotate_by(r, increments[static_cast<std::size_t>(i) * n + j]);
  }
  const double frame_gap = (r - anchor.frame).cwiseAbs().maxCoeff();
  // Re-orthonormalise (the Magnus steps are rotations, so this corrects round-off only; one
  // reciprocal square root per vector, not Eigen's normalized()'s three divisions).
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d t = rec.frame.t.col(j) * (1.0 / rec.frame.t.col(j).norm());
    Eigen::Vector3d n1 = rec.frame.n1.col(j) - rec.frame.n1.col(j).dot(t) * t;
    n1 *= 1.0 / n1.norm();
    rec.frame.t.col(j) = t;
    rec.frame.n1.col(j) = n1;
    rec.frame.n2.col(j) = t.cross(n1);
  }
  const Eigen::Vector3d gap = length * rec.frame.t.rowwise().mean() - shift;
  rec.closure = std::max(gap.norm() / length, frame_gap);
  const Field alpha = grid.nodes();
  rec.points.resize(3, n);
  for (int d = 0; d < 3; ++d)
    rec.points.row(d) =
        (anchor.x[d] + shift[d] * alpha / grid.period() + s_alpha * grid.antiderivative(row(rec.frame.t, d)))
            .matrix()
            .transpose();
  return rec;
}

Intrinsic intrinsic(const SpectralGrid& grid, const EqualArclengthCurve& curve) {
  if (curve.points.rows() != 3) throw std::invalid_argument("space::intrinsic needs a 3-D curve");
  const int n = grid.size();
  const Eigen::MatrixXd& d1 = curve.derivatives[0];
  const Eigen::MatrixXd& d2 = curve.derivatives[1];
  Eigen::Matrix3Xd t(3, n), k(3, n);
  for (int j = 0; j < n; ++j) {
    const double sp = d1.col(j).norm();
    t.col(j) = d1.col(j) / sp;
    k.col(j) = (d2.col(j) - t.col(j).dot(d2.col(j)) * t.col(j)) / (sp * sp);
  }
  const Field speed = Field::Constant(n, curve.length / grid.period());
  return build(grid, curve.points, t, k, speed, curve.length, reference_normal(t), true);
}

namespace {
void tangent_and_curvature(const SpectralGrid& grid, const Eigen::Matrix3Xd& points, const Eigen::Vector3d& shift,
                           Eigen::Matrix3Xd& t, Eigen::Matrix3Xd& k, Field& speed) {
  const Eigen::MatrixXd d1 = curve_derivative(grid, points, shift, 1);
  const Eigen::MatrixXd d2 = curve_derivative(grid, points, shift, 2);
  const int n = grid.size();
  t.resize(3, n);
  k.resize(3, n);
  speed.resize(n);
  for (int j = 0; j < n; ++j) {
    speed[j] = d1.col(j).norm();
    t.col(j) = d1.col(j) / speed[j];
    k.col(j) = (d2.col(j) - t.col(j).dot(d2.col(j)) * t.col(j)) / (speed[j] * speed[j]);
  }
}
}  // namespace

Intrinsic intrinsic(const SpectralGrid& grid, const Eigen::Matrix3Xd& points, const Eigen::Vector3d& shift) {
  Eigen::Matrix3Xd t, k;
  Field speed;
  tangent_and_curvature(grid, points, shift, t, k, speed);
  const double length = speed.mean() * grid.period();
  return build(grid, points, t, k, speed, length, reference_normal(t), true);
}

Intrinsic intrinsic(const SpectralGrid& grid, const Eigen::Matrix3Xd& points, const Eigen::Vector3d& shift,
                    const Eigen::Matrix3Xd& n1) {
  Eigen::Matrix3Xd t, k;
  Field speed;
  tangent_and_curvature(grid, points, shift, t, k, speed);
  const double length = speed.mean() * grid.period();
  return build(grid, points, t, k, speed, length, n1, false);
}

double writhe(const SpectralGrid& grid, const Eigen::Matrix3Xd& points) {
  // Wr = (1/4 pi) int da int_0^P F(a, a + h) dh, F the Gauss integrand. With theta = 2 pi h / P,
  // |r|^3 = 8 sin^3(theta/2) Q^(3/2) on 0 < theta < 2 pi, Q = |r|^2 / (4 sin^2(theta/2)) smooth,
  // periodic and positive, and the numerator (X_a x X_a') . r is smooth, periodic and O(h^4):
  // F = sin(theta/2) H with H smooth and periodic in theta (the |h| kink of F is all in the
  // factor sin(theta/2)). Product quadrature for int_0^2pi sin(theta/2) H dtheta on the grid,
  // from int_0^2pi sin(theta/2) e^(ik theta) dtheta = 4 / (1 - 4 k^2), is spectrally accurate;
  // H(a, 0) = [X_a, X_aa, X_aaa] P / (12 pi |X_a|^3).
  require_closed(points, "writhe");
  const int n = grid.size();
  const double p = grid.period();
  const Eigen::Matrix3Xd xa = derivative_rows(grid, points);
  const Eigen::Matrix3Xd xaa = derivative_rows(grid, xa);
  const Eigen::Matrix3Xd xaaa = derivative_rows(grid, xaa);
  // weight[j] / sin(theta_j / 2): the weights of the sampled F for offsets j = 1 .. N-1.
  std::vector<double> weight(static_cast<std::size_t>(n));
  {
    auto c = [](int k) { return 4.0 / (1.0 - 4.0 * static_cast<double>(k) * k); };
    Spectrum spec(grid.modes());
    for (int k = 0; k < grid.modes(); ++k) spec[k] = c(k);
    // w_j = (1/N) sum_k c_k e^(-ik theta_j): c is real and even, so this is the inverse
    // transform of c / N (the Nyquist term enters once, as in the trigonometric interpolant).
    Field w(n);
    grid.inverse(spec / static_cast<double>(n), w);
    weight[0] = w[0];
    for (int j = 1; j < n; ++j) weight[static_cast<std::size_t>(j)] = w[j] / std::sin(std::numbers::pi * j / n);
  }
  double diagonal = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a = xa.col(i);
    diagonal += a.cross(xaa.col(i)).dot(xaaa.col(i)) / std::pow(a.norm(), 3);
  }
  diagonal *= weight[0] * p / (12.0 * std::numbers::pi);
  // F is symmetric in its two points and weight[j] = weight[N - j]: sum the pairs i < k once.
  double off = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d xi = points.col(i), ti = xa.col(i);
    for (int k = i + 1; k < n; ++k) {
      const Eigen::Vector3d r = xi - points.col(k);
      const double d2 = r.squaredNorm();
      off += weight[static_cast<std::size_t>(k - i)] * ti.cross(xa.col(k)).dot(r) / (d2 * std::sqrt(d2));
    }
  }
  const double h = p / n;
  return (diagonal + 2.0 * off) * h * (p / two_pi) / (4.0 * std::numbers::pi);
}

double linking_number(const SpectralGrid& grid, const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  require_closed(a, "linking_number");
  require_closed(b, "linking_number");
  const double h = grid.spacing();
  return gauss_sum(a, derivative_rows(grid, a), b, derivative_rows(grid, b), false) * h * h / (4.0 * std::numbers::pi);
}

}  // namespace strand::space
