// Base class of the 2-D geometric flows X_t = U(kappa) n (curvature2d, area_preserving2d):
// everything but the normal velocity law lives here, so a plugin states only U.
//
// Two formulations, chosen by [model] formulation:
//
// "kappa-L" (default, the paper's method, Sec. 2.1): field kappa; scalars L, theta0, x0, y0
//   (the anchor at alpha = 0). The kinematics come from strand/frame2d.hpp (eqs. (30)-(32)
//   for a general period). The stiff part is the leading term U_aa / s_alpha^2 of eq. (32),
//   which for U = kappa + (lower order) has the symbol -(2 pi k / L)^2 per mode k and is
//   treated implicitly by the IMEX scheme. time.scheme = "rk4" is allowed knowingly: it
//   integrates the same kappa-L system fully explicitly (stiff term included, dt ~ h^2).
//   [model] reconstruction chooses how the curve X is obtained (paper Sec. 6.2):
//   "frenet" (default): X is no part of the state; it is rebuilt from kappa, L and the anchor
//     by integrating the Frenet equations (frame2d.hpp, reconstruct()). Nothing is advected.
//   "evolve" (the paper's Sec. 6.2 / 7.1 reconstruction): fields kappa, x, y (x, y the periodic
//     part of the points, X - shift alpha / P) and scalar L. X is evolved by
//       X_t = U n + T s,  U from the kappa field, T from eq. (30), n, s from X's own spectral
//     derivative, fully explicitly (x, y are in no stiff block: the IMEX scheme's explicit part
//     advances them). After every step (project()) X is redistributed by eq. (88):
//       X_a <- (L / (P |Xbar_a|)) Xbar_a, integrated spectrally from the anchor Xbar(0)
//     (the mean of X_a dropped, so X(P) - X(0) is the shift). The diagnostics and geometry
//     (L, kappa, area, ...) are those of the evolved X; its closure residual is the larger of
//     X's turning residual and the Frenet closure of (kappa, L).
//
// "cartesian-rk4" (the explicit reference the paper compares against): fields x, y, the
//   periodic part of the points (X - shift alpha / P), evolved directly by
//     X_t = U n + T s,   n = (-y_s, x_s),   kappa = (x_a y_aa - x_aa y_a) / s_a^3,
//   with spectral alpha-derivatives. No stiff blocks; it requires time.scheme = "rk4"
//   (classical explicit Runge-Kutta). [model] tangential chooses T:
//   "equal-arclength" (default): T_a = U kappa s_a - <U kappa s_a>, which keeps the points at
//     equal arclength as in the kappa-L frame, so the comparison isolates explicit vs implicit
//     treatment of the same equations; the explicit limit is dt ~ (L h)^2 (eq. (7)).
//   "none": plain X_t = U n as the paper's explicit comparison assumes. The points then drift:
//     under U = kappa they crowd where kappa is large (s_a,t = -kappa^2 s_a) and thin out
//     elsewhere; the X2 ellipse at N = 128 loses its resolution near t = 0.5 whatever dt.
//
// Both formulations report the same diagnostics (L, kappa_max, kappa_min, and area and the
// isoperimetric ratio 4 pi A / L^2 for closed curves or y_max, y_min for x-periodic ones, and
// a closure residual), computed from the Cartesian points of the curve.
//
// A velocity law that needs an average over the curve must use arclength_mean(), not
// Field::mean(): in the Cartesian formulation the points are not at equal arclength.
#pragma once

#include <memory>
#include <string>

#include "strand/curve.hpp"
#include "strand/frame2d.hpp"
#include "strand/model.hpp"

namespace strand::plane {

enum class Formulation { kappa_l, cartesian_rk4 };
enum class Reconstruction { frenet, evolve };

class STRAND_API FlowModel : public Model {
 public:
  // U as a function of the curvature field at the grid points and the curve's length
  // (e.g. kappa - arclength_mean(kappa)).
  virtual Field normal_velocity(const Field& kappa, double length) const = 0;

  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config, const SpectralGrid& grid) override;
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override;
  void rhs(double t, const State& u, State& dudt) override;
  std::vector<StiffBlock> stiff_blocks() const override;
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override;
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& parameters, StiffMatrix& a) const override;
  void declare_diagnostics(DiagnosticTable& table) override;
  void measure(double t, const State& u, Measurement& m) override;
  std::vector<CurveGeometry> geometry(const State& u) override;

  Formulation formulation() const { return formulation_; }
  Reconstruction reconstruction() const { return reconstruction_; }
  // Eq. (88) redistribution of the evolved points (reconstruction = "evolve"; else nothing).
  void project(State& u) override;
  // The points (2 x N, shift included) of the curve a state describes, either formulation.
  Eigen::MatrixXd points(const State& u) const;

 protected:
  const SpectralGrid& grid() const { return *grid_; }
  bool closed() const { return shift_.norm() == 0.0; }
  // (1/L) \oint f ds over the curve whose velocity is being evaluated: the plain mean over
  // alpha in the kappa-L formulation (equal arclength), the s_alpha-weighted mean in the
  // Cartesian one. Only valid inside normal_velocity().
  double arclength_mean(const Field& f) const;

 private:
  struct Cartesian {  // geometry of Cartesian points
    Eigen::MatrixXd points, d1, d2;
    Field speed, kappa;
    double length = 0.0;
  };
  Cartesian cartesian(const State& u) const;
  Field velocity(const Field& kappa, double length, const Field* speed) const;

  std::shared_ptr<const StateLayout> layout_;
  FieldId kappa_, x_, y_;  // kappa (kappa-L); x, y (the points, when in the state)
  ScalarId length_;        // L (kappa-L)
  FrameSlots slots_;       // kappa-L with reconstruction = "frenet": kappa, L and the anchor
  Formulation formulation_ = Formulation::kappa_l;
  Reconstruction reconstruction_ = Reconstruction::frenet;
  // Fields x, y hold the points (cartesian-rk4, or kappa-L with reconstruction = "evolve").
  bool points_in_state() const {
    return formulation_ == Formulation::cartesian_rk4 || reconstruction_ == Reconstruction::evolve;
  }
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<CurveFormula> curve_;
  Eigen::Vector2d shift_ = Eigen::Vector2d::Zero();
  bool equal_arclength_ = true;
  mutable const Field* weights_ = nullptr;  // s_alpha of the curve being evaluated (Cartesian)
  struct Columns {
    DiagnosticId length, kappa_max, kappa_min, closure;
    DiagnosticId area, isoperimetric;  // closed curves
    DiagnosticId y_max, y_min;         // periodic curves
  };
  Columns diagnostics_;
};

}  // namespace strand::plane
