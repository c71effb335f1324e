#include "strand/geometry/plane_flow.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "strand/geometry/frame2d.hpp"
#include "strand/time/scheme.hpp"

namespace strand::plane {

namespace {
const std::string kappa_l_name = "kappa-L";
const std::string cartesian_name = "cartesian-rk4";

// The largest amplification of one step of `scheme` on the split test u' = -a q^2 u, c q^2
// implicit and (c - a) q^2 explicit, with a / c = ratio, over dt c q^2 = mu in [1e-4, 1e10]:
// the largest root of the characteristic polynomial (multistep), or |R(mu)| of the stability
// function (additive Runge-Kutta).
double split_amplification(const ImexScheme& scheme, double ratio) {
  double worst = 0.0;
  for (double e = -4.0; e <= 10.0; e += 0.05) {
    const double mu = std::pow(10.0, e), implicit = -mu, explicit_part = mu * (1.0 - ratio);
    if (scheme.multistep()) {
      // sum_j (a_j - dt lambda_E b_j - dt lambda_I c_j) z^(s - j) = 0 as a companion matrix.
      const int s = scheme.steps;
      const auto coefficient = [&](int j) {
        const auto i = static_cast<std::size_t>(j);
        return scheme.a[i] - explicit_part * (j == 0 ? 0.0 : scheme.b[i]) - implicit * scheme.c[i];
      };
      Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(s, s);
      for (int j = 1; j <= s; ++j) companion(0, j - 1) = -coefficient(j) / coefficient(0);
      for (int j = 1; j < s; ++j) companion(j, j - 1) = 1.0;
      worst = std::max(worst, companion.eigenvalues().cwiseAbs().maxCoeff());
    } else if (scheme.additive_rk()) {
      // Stages Y = 1 + Z Y, Z = dt (lambda_E A_E + lambda_I A_I); u_new = 1 + (dt lambda b)^T Y.
      const ArkTableau& t = *scheme.ark;
      Eigen::MatrixXd z(t.stages, t.stages);
      Eigen::VectorXd weights(t.stages);
      for (int i = 0; i < t.stages; ++i) {
        const auto r = static_cast<std::size_t>(i);
        for (int j = 0; j < t.stages; ++j) {
          const auto c = static_cast<std::size_t>(j);
          z(i, j) = explicit_part * t.ae[r][c] + implicit * t.ai[r][c];
        }
        weights[i] = explicit_part * t.explicit_b()[r] + implicit * t.b[r];
      }
      const Eigen::VectorXd stages =
          (Eigen::MatrixXd::Identity(t.stages, t.stages) - z).partialPivLu().solve(Eigen::VectorXd::Ones(t.stages));
      worst = std::max(worst, std::abs(1.0 + weights.dot(stages)));
    }
  }
  return worst;
}

// Whether `scheme` is stable on the split for every a / c in [spread, 1] (c = max a).
bool holds_spread(const ImexScheme& scheme, double spread) {
  for (int i = 0; i <= 8; ++i)
    if (split_amplification(scheme, spread + (1.0 - spread) * i / 8.0) > 1.0 + 1e-6)
      return false;  // a double root on |z| = 1 is found to ~1e-8
  return true;
}
}  // namespace

double leading_symbol(int power, double q, double c) {
  const double q2 = q * q;
  return -c * (power == 4 ? q2 * q2 : q2);
}

FlowInput::FlowInput(const SpectralGrid& grid, const Field& kappa, double length, const Field* speed)
    : grid_(grid), kappa_(kappa), length_(length), speed_(speed) {}

double FlowInput::arclength_mean(const Field& f) const {
  if (speed_ == nullptr) return f.mean();
  return (f * *speed_).sum() / speed_->sum();
}

Field FlowInput::d_ds(const Field& f) const {
  if (speed_ == nullptr) return grid_.derivative(f) * (grid_.period() / length_);
  return grid_.derivative(f) / *speed_;
}

void FlowModel::declare(ConfigSpec& spec) const {
  declare_curve_keys(spec, 2);
  spec.add("model.formulation", ValueType::string, kappa_l_name,
           "kappa-L: the paper's implicit kappa-L method (any IMEX scheme, or rk4 fully explicitly); "
           "cartesian-rk4: the points evolved directly by X_t = U n with explicit rk4 (needs time.scheme = "
           "\"rk4\"), the stiff reference")
      .one_of({kappa_l_name, cartesian_name});
  spec.add("model.tangential", ValueType::string, std::string("equal-arclength"),
           "cartesian-rk4 only: the tangential velocity T of X_t = U n + T s; equal-arclength keeps the points at "
           "equal arclength (the kappa-L frame, eq. (30)), none is plain X_t = U n (points drift and cluster)")
      .one_of({"equal-arclength", "none"});
  spec.add("model.reconstruction", ValueType::string, std::string("frenet"),
           "kappa-L only: how the curve X is obtained; frenet integrates the Frenet equations from kappa, L and the "
           "anchor (no time stepping of X), evolve makes x, y part of the state, advanced explicitly by X_t = U n + T "
           "s and redistributed after every step by eq. (88) (the paper's Sec. 6.2 / 7.1)")
      .one_of({"frenet", "evolve"});
}

void FlowModel::configure(const Config& config, const SpectralGrid& grid) {
  grid_ = std::make_unique<SpectralGrid>(grid);
  curve_ = std::make_unique<CurveFormula>(read_one_curve(config, 2));
  shift_ = curve_->shift;
  formulation_ =
      config.string("model.formulation") == cartesian_name ? Formulation::cartesian_rk4 : Formulation::kappa_l;
  if (formulation_ == Formulation::cartesian_rk4) {
    equal_arclength_ = config.string("model.tangential") == "equal-arclength";
  }
  reconstruction_ = config.string("model.reconstruction") == "evolve" ? Reconstruction::evolve : Reconstruction::frenet;
  if (formulation_ == Formulation::cartesian_rk4 && reconstruction_ == Reconstruction::evolve)
    config.fail(
        "model.reconstruction",
        fmt::format("\"evolve\" applies to the kappa-L formulation; \"{}\" always evolves the points", cartesian_name));
  auto layout = std::make_shared<StateLayout>();
  if (formulation_ == Formulation::kappa_l) kappa_ = layout->add_field("kappa");
  if (points_in_state()) x_ = layout->add_field("x"), y_ = layout->add_field("y");
  if (reconstruction_ == Reconstruction::evolve) {
    length_ = layout->add_scalar("L");
  } else if (formulation_ == Formulation::kappa_l) {
    for (const std::string& name : frame_scalar_names()) layout->add_scalar(name);
    slots_ = frame_slots(*layout);
    length_ = slots_.length;
  }
  layout_ = std::move(layout);
  initial_.reset();
  initial_ = initial_state();
  const LeadingOrder lead = leading_order(*initial_);
  if (auto why = unsuitable(lead)) config.fail("model", *why + " (strand/geometry/plane_flow.hpp)");
  initial_spread_ = lead.coefficient.minCoeff() / lead.coefficient.maxCoeff();
}

std::vector<StiffBlock> FlowModel::stiff_blocks() const {
  if (formulation_ == Formulation::cartesian_rk4) return {};
  // U_aa is a second derivative taken at once (frame2d.cpp), which keeps the Nyquist mode.
  return {{{kappa_}, true}};
}

State FlowModel::initial_state() {
  if (initial_) return *initial_;
  const EqualArclengthCurve c = equal_arclength(*curve_, grid_->size());
  State u(layout_, grid_->size());
  if (points_in_state()) {
    const Eigen::MatrixXd p = periodic_part(c.points, shift_);
    u[x_] = p.row(0).transpose().array();
    u[y_] = p.row(1).transpose().array();
    if (formulation_ == Formulation::cartesian_rk4) return u;
  }
  const Intrinsic in = intrinsic(c);
  if (reconstruction_ == Reconstruction::evolve) {
    u[kappa_] = in.kappa;
    u[length_] = in.length;
    return u;
  }
  write(in, slots_, u);
  return u;
}

LeadingOrder FlowModel::leading_order(const State& u) const {
  if (formulation_ == Formulation::cartesian_rk4) {
    const Cartesian c = cartesian(u);
    return leading_order(FlowInput(*grid_, c.kappa, c.length, &c.speed));
  }
  const Field kappa = u[kappa_];
  return leading_order(FlowInput(*grid_, kappa, u[length_], nullptr));
}

std::optional<std::string> FlowModel::unsuitable(const LeadingOrder& lead) const {
  if (lead.power != 2 && lead.power != 4)
    return fmt::format(
        "the velocity law declares a leading order q^{}; the kernel treats q^2 (U = f(kappa)) and "
        "q^4 (U = -b kappa_ss) implicitly",
        lead.power);
  if (lead.coefficient.size() != grid_->size())
    return fmt::format("the velocity law's leading coefficient has {} values, not one per grid point ({})",
                       lead.coefficient.size(), grid_->size());
  Eigen::Index at = 0;
  const double least = lead.coefficient.minCoeff(&at);
  if (!std::isfinite(least) || !std::isfinite(lead.coefficient.maxCoeff()))
    return std::string("the velocity law's leading coefficient is not finite");
  const double alpha = grid_->nodes()[at];
  if (least < 0.0)
    return fmt::format("U {} at alpha = {:.4g} (leading coefficient {:.4g} < 0): backward diffusion, ill-posed",
                       lead.power == 2 ? "decreases with kappa" : "has -b kappa_ss with b < 0", alpha, least);
  if (lead.coefficient.maxCoeff() == 0.0)
    return std::string(
        "the velocity law's leading coefficient is zero everywhere: no parabolic leading order for the implicit part");
  return std::nullopt;
}

Eigen::MatrixXd FlowModel::points(const State& u) const {
  if (points_in_state()) {
    Eigen::MatrixXd p(2, grid_->size());
    const Field alpha = grid_->nodes() / grid_->period();
    p.row(0) = (u[x_] + shift_[0] * alpha).matrix().transpose();
    p.row(1) = (u[y_] + shift_[1] * alpha).matrix().transpose();
    return p;
  }
  return reconstruct(*grid_, u, slots_, shift_).points;
}

FlowModel::Cartesian FlowModel::cartesian(const State& u) const {
  Cartesian c;
  c.points = points(u);
  c.d1 = curve_derivative(*grid_, c.points, shift_, 1);
  c.d2 = curve_derivative(*grid_, c.points, shift_, 2);
  const Field xa = c.d1.row(0).transpose().array(), ya = c.d1.row(1).transpose().array();
  const Field xaa = c.d2.row(0).transpose().array(), yaa = c.d2.row(1).transpose().array();
  c.speed = (xa * xa + ya * ya).sqrt();
  c.kappa = (xa * yaa - xaa * ya) / c.speed.cube();
  c.length = grid_->period() * c.speed.mean();
  return c;
}

void FlowModel::rhs(double, const State& u, State& dudt) {
  if (formulation_ == Formulation::cartesian_rk4) {
    const Cartesian c = cartesian(u);
    const Field un = normal_velocity(FlowInput(*grid_, c.kappa, c.length, &c.speed));
    // X_t = U n + T s, n = (-y_a, x_a) / s_a, s = (x_a, y_a) / s_a; the shift's part of X does
    // not move. With T_a = U kappa s_a - <U kappa s_a> (zero when tangential = "none") the
    // speed s_a of every point changes at the same rate, so points that start at equal
    // arclength stay there (eq. (30) without assuming s_a uniform).
    Field tangential = Field::Zero(grid_->size());
    if (equal_arclength_) tangential = grid_->antiderivative(un * c.kappa * c.speed);
    const Field xs = c.d1.row(0).transpose().array() / c.speed, ys = c.d1.row(1).transpose().array() / c.speed;
    dudt[x_] = -un * ys + tangential * xs;
    dudt[y_] = un * xs + tangential * ys;
    return;
  }
  const Field kappa = u[kappa_];
  const double length = u[length_];
  const Field un = normal_velocity(FlowInput(*grid_, kappa, length, nullptr));
  if (reconstruction_ == Reconstruction::evolve) {
    const Rates r = kappa_l_rates(*grid_, kappa, length, un, 0.0);
    dudt[kappa_] = r.kappa_t;
    dudt[length_] = r.length_t;
    // X_t = U n + T s with s = X_a / |X_a|, n = (-s_y, s_x) from the evolved points themselves.
    const Eigen::MatrixXd d1 = curve_derivative(*grid_, points(u), shift_, 1);
    const Field xa = d1.row(0).transpose().array(), ya = d1.row(1).transpose().array();
    const Field speed = (xa * xa + ya * ya).sqrt();
    const Field xs = xa / speed, ys = ya / speed;
    dudt[x_] = -un * ys + r.tangential * xs;
    dudt[y_] = un * xs + r.tangential * ys;
    return;
  }
  store_rates(kappa_l_rates(*grid_, kappa, length, un, u[slots_.theta0]), slots_, dudt);
}

void FlowModel::project(State& u) {
  if (reconstruction_ != Reconstruction::evolve) return;
  // Eq. (88): X_a = (L / (P |Xbar_a|)) Xbar_a, integrated from the anchor Xbar(0). The
  // antiderivative drops the mean of X_a, so X(P) - X(0) stays the shift (periodic part stored).
  const Eigen::MatrixXd d1 = curve_derivative(*grid_, points(u), shift_, 1);
  const Field xa = d1.row(0).transpose().array(), ya = d1.row(1).transpose().array();
  const Field scale = (u[length_] / grid_->period()) / (xa * xa + ya * ya).sqrt();
  const double x0 = u[x_][0], y0 = u[y_][0];
  u[x_] = x0 + grid_->antiderivative(scale * xa);
  u[y_] = y0 + grid_->antiderivative(scale * ya);
}

// L, and the leading order's power and coefficient frozen at its largest value over the curve.
void FlowModel::stiff_parameters(const State& predicted, std::vector<double>& parameters) const {
  const LeadingOrder lead = leading_order(predicted);
  parameters.insert(parameters.end(),
                    {predicted[length_], static_cast<double>(lead.power), lead.coefficient.maxCoeff()});
}

void FlowModel::stiff_symbol(std::size_t, int k, const std::vector<double>& p, StiffMatrix& a) const {
  const double q = grid_->wavenumber(k) * grid_->period() / p[0];  // 2 pi k / L
  a(0, 0) = leading_symbol(static_cast<int>(p[1]), q, p[2]);
}
std::optional<std::string> FlowModel::refuse_scheme(const ImexScheme& scheme, double, const SpectralGrid&) const {
  if (formulation_ == Formulation::cartesian_rk4 || scheme.explicit_rk() || holds_spread(scheme, initial_spread_))
    return std::nullopt;
  std::vector<std::string> holding;
  for (const ImexScheme& s : schemes())
    if (!s.explicit_rk() && holds_spread(s, initial_spread_)) holding.emplace_back(s.name);
  return fmt::format(
      "the velocity law's leading coefficient spreads over the curve (min / max = {:.3g}); {} treats "
      "it frozen at its maximum stably only for a narrower spread and would amplify the high modes "
      "where it is small; schemes that hold this spread: {}",
      initial_spread_, scheme.name, fmt::join(holding, ", "));
}

std::optional<std::string> FlowModel::breakdown(const State& u) const {
  if (auto why = unsuitable(leading_order(u))) return "the flow left the contract: " + *why;
  return std::nullopt;
}

void FlowModel::declare_diagnostics(DiagnosticTable& table) {
  // kappa_max is compared relative to the larger of |kappa_max| and |kappa_min| (scale "kappa").
  diagnostics_.length = table.add(Diagnostic("L", Role::accuracy).means("length of the curve", "length"));
  diagnostics_.kappa_max =
      table.add(Diagnostic("kappa_max", Role::accuracy, "kappa").means("largest curvature", "1/length"));
  diagnostics_.kappa_min = table.add(Diagnostic("kappa_min", Role::info, "kappa").means("least curvature", "1/length"));
  if (closed()) {
    diagnostics_.area = table.add(Diagnostic("area").means("signed enclosed area", "length^2"));
    diagnostics_.isoperimetric = table.add(Diagnostic("isoperimetric").means("4 pi A / L^2, 1 for a circle"));
  } else {
    diagnostics_.y_max = table.add(Diagnostic("y_max").means("highest point of the curve", "length"));
    diagnostics_.y_min = table.add(Diagnostic("y_min").means("lowest point of the curve", "length"));
  }
  diagnostics_.closure =
      table.add(Diagnostic("closure", Role::closure).means("how far the intrinsic variables fail to close the curve"));
}

void FlowModel::measure(double, const State& u, Measurement& m) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  Eigen::MatrixXd p;
  double length = 0.0, closure = 0.0;
  Field kappa;
  if (points_in_state()) {
    const Cartesian c = cartesian(u);
    p = c.points;
    length = c.length;
    kappa = c.kappa;
    // The points are periodic by construction; what can fail is the total turning
    // \oint kappa ds = 2 pi w (w the winding number), by spectral quadrature.
    const double turning = grid_->period() * (c.kappa * c.speed).mean();
    closure = std::abs(turning - two_pi * std::round(turning / two_pi)) / two_pi;
    if (reconstruction_ == Reconstruction::evolve)  // and whether (kappa, L) still close a curve
      closure = std::max(closure, reconstruct(*grid_, u[kappa_], u[length_], 0.0, {0.0, 0.0}, shift_).closure);
  } else {
    kappa = u[kappa_];
    length = u[length_];
    const Curve c = reconstruct(*grid_, u, slots_, shift_);
    p = c.points;
    closure = c.closure;
  }
  m.set(diagnostics_.closure, closure);
  if (!m.wanted(diagnostics_.length)) return;  // a watched step: only the closure
  m.set(diagnostics_.length, length);
  m.set(diagnostics_.kappa_max, kappa.maxCoeff());
  m.set(diagnostics_.kappa_min, kappa.minCoeff());
  if (closed()) {
    const double area = plane_area(*grid_, p);
    m.set(diagnostics_.area, area);
    m.set(diagnostics_.isoperimetric, 2.0 * two_pi * std::abs(area) / (length * length));
  } else {
    m.set(diagnostics_.y_max, p.row(1).maxCoeff());
    m.set(diagnostics_.y_min, p.row(1).minCoeff());
  }
}

std::vector<CurveGeometry> FlowModel::geometry(const State& u) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  CurveGeometry g;
  g.points = Eigen::Matrix3Xd::Zero(3, grid_->size());
  g.closed = closed();
  if (points_in_state()) {
    const Cartesian c = cartesian(u);
    g.points.topRows(2) = c.points;
    Field theta(grid_->size());
    for (int j = 0; j < grid_->size(); ++j) {  // the tangent angle, unwrapped along the curve
      theta[j] = std::atan2(c.d1(1, j), c.d1(0, j));
      if (j > 0) theta[j] -= two_pi * std::round((theta[j] - theta[j - 1]) / two_pi);
    }
    g.point_data = {{"alpha", grid_->nodes()}, {"kappa", c.kappa}, {"theta", theta}, {"s_alpha", c.speed}};
    return {g};
  }
  const Field kappa = u[kappa_];
  const Curve c = reconstruct(*grid_, u, slots_, shift_);
  g.points.topRows(2) = c.points;
  g.point_data = {{"alpha", grid_->nodes()},
                  {"kappa", kappa},
                  {"theta", c.theta},
                  {"s_alpha", Field::Constant(grid_->size(), u[length_] / grid_->period())}};
  return {g};
}

}  // namespace strand::plane
