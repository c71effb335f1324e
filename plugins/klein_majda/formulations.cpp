#include <cmath>

#include "model.hpp"
#include "strand/geometry/curve.hpp"

namespace strand::klein_majda {

namespace {
Field row(const Eigen::Matrix3Xd& m, int d) { return m.row(d).transpose().array(); }
}  // namespace

Shape IntrinsicFilaments::shape(const SpectralGrid& grid, const space::Filament& f, const State& u) const {
  space::Reconstruction rec = f.reconstruct(grid, u);
  Shape s;
  s.kappa1 = f.kappa1(u);
  s.kappa2 = f.kappa2(u);
  s.omega = f.omega(u);
  s.kappa = (s.kappa1.square() + s.kappa2.square()).sqrt();
  s.length = f.length(u);
  s.xa = (s.length / grid.period()) * rec.frame.t;
  s.points = std::move(rec.points);
  s.closure = rec.closure;
  s.frame = std::move(rec.frame);
  return s;
}

void IntrinsicFilaments::rates(const SpectralGrid& grid, const space::Filament& f, const State& u, const Shape& s,
                               const Eigen::Matrix3Xd& induced, double gamma, Self self, State& dudt) const {
  const int n = grid.size();
  Field big_u(n), big_v(n);
  for (int j = 0; j < n; ++j) {
    big_u[j] = induced.col(j).dot(s.frame.n1.col(j));
    big_v[j] = induced.col(j).dot(s.frame.n2.col(j));
  }
  if (self == Self::kappa_b) {
    // kappa B = kappa2 N1 + kappa1 N2 (frame of eq. (45)).
    big_u += gamma * s.kappa2;
    big_v += gamma * s.kappa1;
  } else {
    // t0 x X_zz with X_zz = kappa N / T_z^2 - T (T_z)_s / T_z^3, (T_z)_s = kappa1 N1_z - kappa2 N2_z:
    // N1 . (t0 x X_zz) = kappa2 / T_z - N2_z c / T_z^3, N2 . (t0 x X_zz) = kappa1 / T_z + N1_z c / T_z^3.
    const Field tz = row(s.frame.t, 2), n1z = row(s.frame.n1, 2), n2z = row(s.frame.n2, 2);
    const Field c = s.kappa1 * n1z - s.kappa2 * n2z;
    big_u += gamma * (s.kappa2 / tz - n2z * c / tz.cube());
    big_v += gamma * (s.kappa1 / tz + n1z * c / tz.cube());
  }
  f.store(space::kinematics(grid, s.kappa1, s.kappa2, s.omega, s.length, big_u, big_v, Field::Zero(n), f.anchor(u)),
          dudt);
}

space::FilamentFields CartesianFilaments::fields() const {
  space::FilamentFields f;
  f.kind = space::FilamentFields::Kind::cartesian;
  return f;
}

Shape CartesianFilaments::shape(const SpectralGrid& grid, const space::Filament& f, const State& u) const {
  Shape s;
  s.points = f.points(grid, u);
  s.xa = curve_derivative(grid, s.points, f.shift(), 1);
  const Eigen::MatrixXd xaa = curve_derivative(grid, s.points, f.shift(), 2);
  s.kappa.resize(grid.size());
  for (int j = 0; j < grid.size(); ++j) {
    const Eigen::Vector3d a = s.xa.col(j), b = xaa.col(j);
    s.kappa[j] = a.cross(b).norm() / std::pow(a.norm(), 3);
  }
  s.length = curve_length(grid, s.points, f.shift());
  return s;
}

void CartesianFilaments::rates(const SpectralGrid& grid, const space::Filament& f, const State&, const Shape& s,
                               const Eigen::Matrix3Xd& induced, double gamma, Self self, State& dudt) const {
  const int n = grid.size();
  const Eigen::MatrixXd xaa = curve_derivative(grid, s.points, f.shift(), 2);
  Eigen::Matrix3Xd v(3, n), tangent(3, n);
  Field g(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d xa = s.xa.col(j), a2 = xaa.col(j);
    const double speed = xa.norm();
    const Eigen::Vector3d t = xa / speed;
    const Eigen::Vector3d xss = (a2 - a2.dot(t) * t) / (speed * speed);  // kappa N
    Eigen::Vector3d w = induced.col(j);
    if (self == Self::kappa_b) {
      w += gamma * t.cross(xss);
    } else {
      const Eigen::Vector3d xzz = (a2 * xa.z() - xa * a2.z()) / std::pow(xa.z(), 3);
      w += gamma * Eigen::Vector3d(-xzz.y(), xzz.x(), 0.0);
    }
    v.col(j) = w - w.dot(t) * t;  // the normal velocity; the tangential one is the gauge's
    tangent.col(j) = t;
    g[j] = v.col(j).dot(xss) * speed;
  }
  // W_alpha = g |X_alpha| - mean (the equal-arclength gauge of frame3d.hpp, W(0) = 0).
  const Field w = grid.antiderivative(g);
  for (int j = 0; j < n; ++j) v.col(j) += w[j] * tangent.col(j);
  for (int d = 0; d < 3; ++d) dudt[f.point_id(d)] = row(v, d);
}

}  // namespace strand::klein_majda
