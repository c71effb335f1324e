// The 2-D kappa-L frame (paper Sec. 2.1, 2.4, written for a general period P, s_alpha = L/P).
//
// A plane curve X(alpha) with unit tangent s = (cos theta, sin theta), normal n = (-sin, cos)
// and curvature kappa = theta_s moves with X_t = U n + T s. Requiring s_alpha to stay uniform
// fixes the tangential velocity (eq. (30)) and gives (eqs. (31), (32)):
//   T    = s_alpha int_0^alpha (U kappa - <U kappa>) d alpha',  T(0) = 0
//   L_t  = -L <U kappa>                      (<.> the mean over alpha)
//   kappa_t = U_aa / s_alpha^2 + T kappa_a / s_alpha + kappa^2 U
// The curve is rebuilt from kappa, L and an anchor (X and theta at alpha = 0), which move with
//   X0_t = U(0) n(0),   theta0_t = U_a(0) / s_alpha.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"

namespace strand::plane {

struct Rates {
  Field kappa_t;
  Field tangential;  // T
  double length_t = 0.0;
  double theta0_t = 0.0;
  Eigen::Vector2d anchor_t = Eigen::Vector2d::Zero();
};

// Full kinematics for a given normal velocity U.
STRAND_API Rates kappa_l_rates(const SpectralGrid& grid, const FieldRef& kappa, double length,
                               const FieldRef& normal_velocity, double theta0);

struct Curve {
  Eigen::MatrixXd points;  // 2 x N
  Field theta;
  // How far the intrinsic variables fail to describe a closed (or shift-periodic) curve:
  // max(|gap| / L, |turning - 2 pi w| / 2 pi), with gap = X(P) - X(0) - shift before the
  // reconstruction enforces it. Zero in exact arithmetic.
  double closure = 0.0;
};

// Rebuilds X from kappa, L and the anchor: theta = theta0 + s_alpha int kappa, then
// X = X0 + s_alpha int (cos theta, sin theta), with the period's gap enforced to be `shift`.
STRAND_API Curve reconstruct(const SpectralGrid& grid, const FieldRef& kappa, double length, double theta0,
                             const Eigen::Vector2d& anchor, const Eigen::Vector2d& shift);

struct Intrinsic {
  Field kappa;
  double length = 0.0;
  double theta0 = 0.0;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
};

// kappa, L, theta0 and anchor of a curve sampled at equal arclength (2 x N points), by
// spectral differentiation of the points.
STRAND_API Intrinsic intrinsic(const SpectralGrid& grid, const Eigen::MatrixXd& points, const Eigen::Vector2d& shift);
// The same from a reparametrised formula, exact pointwise (the initial state of a model).
STRAND_API Intrinsic intrinsic(const EqualArclengthCurve& curve);

// Where one plane curve's kappa-L variables live in a State: the field kappa and the scalars L,
// theta0, x0, y0 (named as below, with an optional suffix); models ask, never count.
struct STRAND_API FrameSlots {
  FieldId kappa;
  ScalarId length, theta0, x0, y0;
};
STRAND_API std::vector<std::string> frame_field_names(const std::string& suffix = "");   // kappa
STRAND_API std::vector<std::string> frame_scalar_names(const std::string& suffix = "");  // L, theta0, x0, y0
STRAND_API FrameSlots frame_slots(const StateLayout& layout, const std::string& suffix = "");
// Writes a curve's intrinsic variables, or its rates, at its slots.
STRAND_API void write(const Intrinsic& in, const FrameSlots& slots, State& u);
STRAND_API void store_rates(const Rates& r, const FrameSlots& slots, State& dudt);
// The curve a state's kappa-L variables describe.
STRAND_API Curve reconstruct(const SpectralGrid& grid, const State& u, const FrameSlots& slots,
                             const Eigen::Vector2d& shift);

}  // namespace strand::plane
