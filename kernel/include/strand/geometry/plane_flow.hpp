// Base class of the 2-D geometric flows X_t = U(kappa) n (curvature2d, area_preserving2d):
// everything but the normal velocity law lives here, so a plugin states only U.
//
// Two formulations, chosen by [model] formulation:
//
// "kappa-L" (default, the paper's method, Sec. 2.1): field kappa; scalars L, theta0, x0, y0
//   (the anchor at alpha = 0). The kinematics come from strand/geometry/frame2d.hpp (eqs. (30)-(32)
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
// The stiff part. From kappa_t = U_ss + T kappa_s + kappa^2 U (frame2d.hpp, s = arclength) the
// highest derivative of kappa comes from U_ss alone (T is an integral of U kappa, one order
// lower than U, and kappa^2 U has no derivative of what U has), so a velocity law's leading
// order in kappa sets the stiffness:
//   U = f(kappa) + lower order: U_ss = f'(kappa) kappa_ss + f''(kappa) kappa_s^2, leading part
//     a(alpha) kappa_ss, a = f'(kappa): per Fourier mode the symbol -a q^2, q = 2 pi k / L;
//   U = -b kappa_ss + lower order (surface-diffusion-like): leading part -b kappa_ssss, symbol
//     -b q^4.
// A model states it as a LeadingOrder: the power of q and the pointwise coefficient a(alpha)
// (or b) of the state it is given. A mode's symbol must be one number, so the kernel freezes
// the coefficient at c = max a over the curve and treats a kappa_ss as the split
//   a kappa_ss = c kappa_ss (implicit) + (a - c) kappa_ss (explicit).
// Why the maximum: frozen at a point, the split is the scalar test u' = -a q^2 u with
// lambda_I = -c q^2 implicit and lambda_E = (c - a) q^2 explicit. In the stiff limit
// dt c q^2 -> infinity a multistep scheme's roots solve sum_j (c_j - (1 - a/c) b_j) z^(s-j) = 0,
// and SBDF1 (IMEX Euler) amplifies by 1 - a/c: stable iff 0 <= a <= 2c, the condition of Douglas
// & Dupont (1971) for the alternating-direction / stabilised Galerkin methods and of Smereka,
// J. Sci. Comput. 19 (2003) and Duchemin & Eggers, J. Comput. Phys. 263 (2014) (the explicit-
// implicit-null method) for this add-and-subtract split. Measured over dt c q^2 in [1e-4, 1e10]
// (every root of the scheme's characteristic polynomial, |z| <= 1), the schemes are stable for
//   sbdf1, cnlf: 0 < a/c <= 2;  sbdf2: 0 < a/c <= 4/3;  cnab2: 0 < a/c <= 1;
//   sbdf3: 1/2 <= a/c <= 8/7;   sbdf4: 4/5 <= a/c <= 16/15.
// Every scheme's window reaches a/c = 1 and cnab2's ends there, so c must bound a from above: a
// mean (c < max a) is unstable wherever a exceeds the window (U = kappa^3 on the 2:1 ellipse has
// a from 0.19 to 12). SBDF3/4 also need a not far below c: a flow whose a(alpha) spreads wider
// than their window (min a < 0.5 max a, 0.8 max a) is refused with them at configure, naming
// the schemes whose window holds it (computed from the scheme's coefficients, refuse_scheme).
// Measured (power_flow, U = kappa^3 on the 2:1 ellipse, sbdf2, to t = 0.1): c = max a runs at
// N = 64, 128, 256 with dt = 2e-4 and scan-dt's dt_max is 2.15e-4 at all three; c = the mean
// of a blows up at N = 128 (t = 0.0038) and N = 256 (t = 0.0015) with dt = 1e-4. For U = kappa (a = 1) c = 1 and the
// symbol is the paper's
// -(2 pi k / L)^2 exactly.
// Refused at configure, with the reason, rather than run with the stiffness left explicit: a
// coefficient negative anywhere (U decreasing in kappa: backward diffusion, ill-posed), none
// positive (no parabolic leading order for an implicit part to take), or a power other than
// 2 and 4. During a run a coefficient turning negative is reported as a breakdown.
// Not removed by this split: explicit lower-order terms of a power-4 law (kappa^2 U =
// -kappa^2 kappa_ss is a q^2 term), and the limited smoothness of a degenerate law where its
// coefficient vanishes (U = kappa^3 at an inflection point is a porous-medium equation there).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "strand/geometry/curve.hpp"
#include "strand/geometry/frame2d.hpp"
#include "strand/plugin/model.hpp"

namespace strand::plane {

enum class Formulation { kappa_l, cartesian_rk4 };
enum class Reconstruction { frenet, evolve };

// Everything a velocity law may use: the curvature at the grid points, the curve's length, and
// the arclength operations of the curve (in the Cartesian formulation the points are not at
// equal arclength, so a plain mean over alpha or d/d alpha would be wrong).
class STRAND_API FlowInput {
 public:
  FlowInput(const SpectralGrid& grid, const Field& kappa, double length, const Field* speed);
  const Field& kappa() const { return kappa_; }
  double length() const { return length_; }
  // (1/L) \oint f ds.
  double arclength_mean(const Field& f) const;
  // df/ds.
  Field d_ds(const Field& f) const;

 private:
  const SpectralGrid& grid_;
  const Field& kappa_;
  double length_;
  const Field* speed_;  // s_alpha of Cartesian points; null: uniform, L / P
};

// The leading order of U in kappa (see above): U = f(kappa) + ..., coefficient f'(kappa) (power
// 2), or U = -b kappa_ss + ..., coefficient b (power 4); pointwise, at the grid points.
struct LeadingOrder {
  int power = 2;
  Field coefficient;
};
// The stiff symbol of mode wavenumber q = 2 pi k / L for a frozen coefficient c.
STRAND_API double leading_symbol(int power, double q, double c);

class STRAND_API FlowModel : public Model {
 public:
  // U at the grid points, e.g. in.kappa() - in.arclength_mean(in.kappa()). n = (-sin theta,
  // cos theta) is the tangent turned left: on a counter-clockwise circle it points inwards.
  virtual Field normal_velocity(const FlowInput& in) const = 0;
  // U's leading order in kappa at the same input (evaluated at configure and before every
  // stiff solve, so a state-dependent coefficient refreshes the symbols).
  virtual LeadingOrder leading_order(const FlowInput& in) const = 0;

  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config, const SpectralGrid& grid) override;
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override;
  void rhs(double t, const State& u, State& dudt) override;
  std::vector<StiffBlock> stiff_blocks() const override;
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override;
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& parameters, StiffMatrix& a) const override;
  std::optional<std::string> refuse_scheme(const ImexScheme& scheme, double dt,
                                           const SpectralGrid& grid) const override;
  std::optional<std::string> breakdown(const State& u) const override;
  // kappa-L allows rk4 knowingly (the same system fully explicitly); cartesian-rk4 is explicit.
  SchemeRequirement scheme_requirement() const override {
    return formulation_ == Formulation::cartesian_rk4 ? SchemeRequirement::explicit_only
                                                      : SchemeRequirement::imex_or_explicit;
  }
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

 private:
  struct Cartesian {  // geometry of Cartesian points
    Eigen::MatrixXd points, d1, d2;
    Field speed, kappa;
    double length = 0.0;
  };
  Cartesian cartesian(const State& u) const;
  // The leading order at a state, checked: the reason it cannot be treated, if it cannot.
  std::optional<std::string> unsuitable(const LeadingOrder& lead) const;
  LeadingOrder leading_order(const State& u) const;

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
  double initial_spread_ = 1.0;  // min a / max a of the initial state (refuse_scheme)
  // The initial state configure computed (its leading order is checked there): initial_state()
  // returns it rather than reparametrise the curve again.
  std::optional<State> initial_;
  struct Columns {
    DiagnosticId length, kappa_max, kappa_min, closure;
    DiagnosticId area, isoperimetric;  // closed curves
    DiagnosticId y_max, y_min;         // periodic curves
  };
  Columns diagnostics_;
};

}  // namespace strand::plane
