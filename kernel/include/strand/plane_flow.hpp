// Base class of the 2-D geometric flows X_t = U(kappa) n (curvature2d, area_preserving2d):
// everything but the normal velocity law lives here, so a plugin states only U.
//
// State (kappa-L formulation): field kappa; scalars L, theta0, x0, y0 (the anchor at
// alpha = 0). The stiff part is the leading term U_aa / s_alpha^2 of eq. (32), which for
// U = kappa + (lower order) has the symbol -(2 pi k / L)^2 per mode k.
#pragma once

#include <memory>

#include "strand/curve.hpp"
#include "strand/model.hpp"

namespace strand::plane {

class STRAND_API FlowModel : public Model {
 public:
  // U as a function of the curvature field and the length (e.g. kappa - <kappa>).
  virtual Field normal_velocity(const Field& kappa, double length) const = 0;

  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config, const SpectralGrid& grid) override;
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override;
  void rhs(double t, const State& u, State& dudt) override;
  std::vector<StiffBlock> stiff_blocks() const override { return {{{0}}}; }
  void stiff_symbol(std::size_t block, int k, const State& u, StiffMatrix& a) const override;
  std::vector<std::string> diagnostic_names() const override;
  std::vector<double> diagnostics(double t, const State& u) override;
  std::vector<CurveGeometry> geometry(const State& u) override;

 protected:
  const SpectralGrid& grid() const { return *grid_; }
  bool closed() const { return shift_.norm() == 0.0; }

 private:
  std::shared_ptr<const StateLayout> layout_ =
      std::make_shared<StateLayout>(StateLayout{{"kappa"}, {"L", "theta0", "x0", "y0"}});
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<CurveFormula> curve_;
  Eigen::Vector2d shift_ = Eigen::Vector2d::Zero();
};

}  // namespace strand::plane
