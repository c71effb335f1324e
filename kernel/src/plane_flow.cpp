#include "strand/plane_flow.hpp"

#include "strand/frame2d.hpp"

namespace strand::plane {

void FlowModel::declare(ConfigSpec& spec) const { declare_curve_keys(spec, 2); }

void FlowModel::configure(const Config& config, const SpectralGrid& grid) {
  grid_ = std::make_unique<SpectralGrid>(grid);
  curve_ = std::make_unique<CurveFormula>(read_curve(config, 2));
  shift_ = curve_->shift;
  if (std::abs(curve_->period - grid.period()) > 0.0) config.fail("curve.period", "must equal the grid period");
}

State FlowModel::initial_state() {
  const EqualArclengthCurve c = equal_arclength(*curve_, grid_->size());
  const Intrinsic in = intrinsic(c);
  State u(layout_, grid_->size());
  u.field(0) = in.kappa;
  u.scalar(0) = in.length;
  u.scalar(1) = in.theta0;
  u.scalar(2) = in.anchor[0];
  u.scalar(3) = in.anchor[1];
  return u;
}

void FlowModel::rhs(double, const State& u, State& dudt) {
  const Field kappa = u.field(0);
  const double length = u.scalar(0);
  const Rates r = kappa_l_rates(*grid_, kappa, length, normal_velocity(kappa, length), u.scalar(1));
  dudt.field(0) = r.kappa_t;
  dudt.scalar(0) = r.length_t;
  dudt.scalar(1) = r.theta0_t;
  dudt.scalar(2) = r.anchor_t[0];
  dudt.scalar(3) = r.anchor_t[1];
}

void FlowModel::stiff_symbol(std::size_t, int k, const State& u, StiffMatrix& a) const {
  const double q = grid_->wavenumber(k) * grid_->period() / u.scalar(0);  // 2 pi k / L
  a(0, 0) = -q * q;
}

std::vector<std::string> FlowModel::diagnostic_names() const {
  if (closed()) return {"L", "kappa_max", "kappa_min", "area", "closure"};
  return {"L", "kappa_max", "kappa_min", "y_max", "y_min", "closure"};
}

std::vector<double> FlowModel::diagnostics(double, const State& u) {
  const Field kappa = u.field(0);
  const Curve c = reconstruct(*grid_, kappa, u.scalar(0), u.scalar(1), {u.scalar(2), u.scalar(3)}, shift_);
  if (closed()) return {u.scalar(0), kappa.maxCoeff(), kappa.minCoeff(), plane_area(*grid_, c.points), c.closure};
  return {u.scalar(0), kappa.maxCoeff(), kappa.minCoeff(), c.points.row(1).maxCoeff(), c.points.row(1).minCoeff(),
          c.closure};
}

std::vector<CurveGeometry> FlowModel::geometry(const State& u) {
  const Field kappa = u.field(0);
  const Curve c = reconstruct(*grid_, kappa, u.scalar(0), u.scalar(1), {u.scalar(2), u.scalar(3)}, shift_);
  CurveGeometry g;
  g.points = Eigen::Matrix3Xd::Zero(3, grid_->size());
  g.points.topRows(2) = c.points;
  g.closed = closed();
  g.point_data = {{"alpha", grid_->nodes()}, {"kappa", kappa}, {"theta", c.theta}};
  return {g};
}

}  // namespace strand::plane
