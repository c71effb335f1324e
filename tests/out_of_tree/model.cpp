// X_t = kappa^3 n, written outside strand's tree: the README's plugin example, built against
// an installed strand by the `install` test.
#include "strand/plane_flow.hpp"
#include "strand/plugin.hpp"

namespace {
class CubicFlow final : public strand::plane::FlowModel {
 public:
  strand::Field normal_velocity(const strand::Field& kappa, double) const override { return kappa * kappa * kappa; }
};
}  // namespace

STRAND_REGISTER_MODEL(CubicFlow, "X_t = kappa^3 n (an out-of-tree example)", strand_cubic_flow_default_toml)
