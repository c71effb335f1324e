// power_flow: a plane curve moving by X_t = c kappa^p n, for closed curves and curves periodic
// with a shift. The example plugin of share/docs/plugins.md, built out of tree.
#include "strand/geometry/plane_flow.hpp"
#include "strand/plugin/plugin.hpp"

namespace {

using namespace strand;

class PowerFlow final : public plane::FlowModel {
 public:
  void declare(ConfigSpec& spec) const override {
    FlowModel::declare(spec);  // [curve], [model] formulation, tangential, reconstruction
    spec.add("model.p", ValueType::real, 3.0, "the power p of the normal velocity U = c kappa^p");
    spec.add("model.c", ValueType::real, 1.0, "the coefficient c of U = c kappa^p").greater_than(0.0);
  }
  void configure(const Config& config, const SpectralGrid& grid) override {
    p_ = config.real("model.p");
    c_ = config.real("model.c");
    FlowModel::configure(config, grid);  // last: it checks leading_order on the initial curve
  }
  // n is the tangent turned left: U > 0 moves a counter-clockwise circle inwards.
  Field normal_velocity(const plane::FlowInput& in) const override { return c_ * in.kappa().pow(p_); }
  // dU/dkappa = c p kappa^(p-1): the stiff symbol is -c p max(kappa^(p-1)) q^2, q = 2 pi k / L.
  plane::LeadingOrder leading_order(const plane::FlowInput& in) const override {
    return {2, c_ * p_ * in.kappa().pow(p_ - 1.0)};
  }

 private:
  double p_ = 3.0, c_ = 1.0;
};

}  // namespace

STRAND_REGISTER_MODEL(PowerFlow, "X_t = c kappa^p n (the README's example plugin)", strand_power_flow_default_toml)
