// vortex_sheet: the 2-D inertial vortex sheet with surface tension between two fluids of
// equal density (Atwood ratio 0), periodic in x with period 1 (paper Sec. 2.2-2.4, 7.3).
// See model.cpp for the equations and README.md for their derivation and the linear theory.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "birkhoff_rott.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/frame2d.hpp"
#include "strand/io/formula.hpp"
#include "strand/plugin/model.hpp"

namespace strand::vortex_sheet {

enum class Formulation { kappa_l, theta_l };

// The geometry and velocity of one state, shared by the right-hand side and the diagnostics.
struct Kinematics {
  Eigen::MatrixXd points;      // 2 x N
  Field theta, kappa;          // full tangent angle and curvature
  Field u, v;                  // Birkhoff-Rott velocity
  Field normal, tangential_w;  // U = W.n and W.s
  double closure = 0.0;
};

class VortexSheet final : public Model {
 public:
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
  void project(State& u) override;
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;
  void declare_diagnostics(DiagnosticTable& table) override;
  void measure(double t, const State& u, Measurement& m) override;
  std::vector<CurveGeometry> geometry(const State& u) override;

  Formulation formulation() const { return formulation_; }
  double surface_tension() const { return s_; }
  // The curve (points, theta, kappa, closure) and, with kinematics, its Birkhoff-Rott velocity.
  Kinematics shape(const State& u) const;
  Kinematics kinematics(const State& u);
  // Kinetic energy (relative to the flat sheet's infinite far-field part) plus S L.
  double energy(const State& u);

 private:
  Formulation formulation_ = Formulation::kappa_l;
  double s_ = 0.0;
  double winding_ = 0.0;         // theta-L: theta = field + 2 pi winding alpha / P
  double initial_length_ = 1.0;  // of the initial curve (refuse_scheme's estimate of s_alpha)
  // configure's reparametrisation of the curve, taken by the first initial_state() (a later one
  // reparametrises again: it is N points of several columns, not kept for the run).
  std::optional<EqualArclengthCurve> initial_curve_;
  plane::FrameSlots frame_;            // kappa-L: all of it; theta-L: length, x0, y0
  FieldId shape_field_, gamma_field_;  // kappa (or theta) and gamma
  struct Columns {
    DiagnosticId length, kappa_max, circulation, y_amplitude, min_neck, closure, energy;
  };
  Columns columns_;
  std::shared_ptr<const StateLayout> layout_;
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<CurveFormula> curve_;
  std::unique_ptr<Formula> gamma0_;
  std::unique_ptr<BirkhoffRott> br_;
  Eigen::Vector2d shift_{1.0, 0.0};
};

// The narrowest gap between non-neighbouring parts of an x-periodic curve (2 x N points,
// period vector `shift`): the smallest |X_i - X_j| over discrete local minima of the pair
// distance away from the diagonal (a neck: the chord is normal to the curve at both ends),
// refined to the nearest segment. NaN when there is no neck (e.g. a graph y(x)).
double min_neck(const Eigen::MatrixXd& points, const Eigen::Vector2d& shift);

}  // namespace strand::vortex_sheet
