#include "strand/geometry/frame2d.hpp"

#include <cmath>
#include <numbers>

#include "strand/geometry/curve.hpp"

namespace strand::plane {

Rates kappa_l_rates(const SpectralGrid& grid, const FieldRef& kappa, double length, const FieldRef& normal_velocity,
                    double theta0) {
  const double s_alpha = length / grid.period();
  const Field u_kappa = normal_velocity * kappa;
  Spectrum u_hat = grid.forward(normal_velocity);
  Spectrum u_a_hat = u_hat, u_aa_hat = u_hat;
  grid.differentiate(u_a_hat, 1);
  grid.differentiate(u_aa_hat, 2);
  const double u_a0 = grid.inverse(u_a_hat)[0];

  Rates r;
  r.tangential = s_alpha * grid.antiderivative(u_kappa);         // eq. (30), T(0) = 0
  r.length_t = -length * u_kappa.mean();                         // eq. (31)
  r.kappa_t = grid.inverse(u_aa_hat) / (s_alpha * s_alpha) +     // eq. (32) with the
              r.tangential * grid.derivative(kappa) / s_alpha +  // general s_alpha,
              kappa * kappa * normal_velocity;                   // not 2 pi / L
  r.theta0_t = u_a0 / s_alpha;
  r.anchor_t = normal_velocity[0] * Eigen::Vector2d(-std::sin(theta0), std::cos(theta0));
  return r;
}

Curve reconstruct(const SpectralGrid& grid, const FieldRef& kappa, double length, double theta0,
                  const Eigen::Vector2d& anchor, const Eigen::Vector2d& shift) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  const double s_alpha = length / grid.period();
  const Field alpha = grid.nodes();
  const double turning = length * kappa.mean();
  const double winding = std::round(turning / two_pi);
  Curve c;
  c.theta = theta0 + winding * two_pi * alpha / grid.period() + s_alpha * grid.antiderivative(kappa);
  const Field cos_t = c.theta.cos(), sin_t = c.theta.sin();
  const Eigen::Vector2d gap = length * Eigen::Vector2d(cos_t.mean(), sin_t.mean()) - shift;
  c.closure = std::max(gap.norm() / length, std::abs(turning - winding * two_pi) / two_pi);
  c.points.resize(2, grid.size());
  c.points.row(0) =
      (anchor[0] + shift[0] * alpha / grid.period() + s_alpha * grid.antiderivative(cos_t)).matrix().transpose();
  c.points.row(1) =
      (anchor[1] + shift[1] * alpha / grid.period() + s_alpha * grid.antiderivative(sin_t)).matrix().transpose();
  return c;
}

Intrinsic intrinsic(const SpectralGrid& grid, const Eigen::MatrixXd& points, const Eigen::Vector2d& shift) {
  Intrinsic in;
  in.kappa = plane_curvature(grid, points, shift);
  in.length = curve_length(grid, points, shift);
  const Eigen::MatrixXd d1 = curve_derivative(grid, points, shift, 1);
  in.theta0 = std::atan2(d1(1, 0), d1(0, 0));
  in.anchor = points.col(0);
  return in;
}

Intrinsic intrinsic(const EqualArclengthCurve& curve) {
  const Eigen::MatrixXd& d1 = curve.derivatives[0];
  const Eigen::MatrixXd& d2 = curve.derivatives[1];
  Intrinsic in;
  const Eigen::ArrayXd xa = d1.row(0).transpose().array(), ya = d1.row(1).transpose().array();
  const Eigen::ArrayXd xaa = d2.row(0).transpose().array(), yaa = d2.row(1).transpose().array();
  in.kappa = (xa * yaa - xaa * ya) / (xa * xa + ya * ya).pow(1.5);
  in.length = curve.length;
  in.theta0 = std::atan2(d1(1, 0), d1(0, 0));
  in.anchor = curve.points.col(0);
  return in;
}

std::vector<std::string> frame_field_names(const std::string& suffix) { return {"kappa" + suffix}; }

std::vector<std::string> frame_scalar_names(const std::string& suffix) {
  return {"L" + suffix, "theta0" + suffix, "x0" + suffix, "y0" + suffix};
}

FrameSlots frame_slots(const StateLayout& layout, const std::string& suffix) {
  return {layout.field("kappa" + suffix), layout.scalar("L" + suffix), layout.scalar("theta0" + suffix),
          layout.scalar("x0" + suffix), layout.scalar("y0" + suffix)};
}

void write(const Intrinsic& in, const FrameSlots& slots, State& u) {
  u[slots.kappa] = in.kappa;
  u[slots.length] = in.length;
  u[slots.theta0] = in.theta0;
  u[slots.x0] = in.anchor[0];
  u[slots.y0] = in.anchor[1];
}

void store_rates(const Rates& r, const FrameSlots& slots, State& dudt) {
  dudt[slots.kappa] = r.kappa_t;
  dudt[slots.length] = r.length_t;
  dudt[slots.theta0] = r.theta0_t;
  dudt[slots.x0] = r.anchor_t[0];
  dudt[slots.y0] = r.anchor_t[1];
}

Curve reconstruct(const SpectralGrid& grid, const State& u, const FrameSlots& slots, const Eigen::Vector2d& shift) {
  return reconstruct(grid, u[slots.kappa], u[slots.length], u[slots.theta0], {u[slots.x0], u[slots.y0]}, shift);
}

}  // namespace strand::plane
