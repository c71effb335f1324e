#include "strand/forces/body_force.hpp"

#include <vector>

namespace strand {

void BodyForce::declare(ConfigSpec& spec) const {
  spec.add("model.body_force", ValueType::real_array, std::vector<double>{0.0, 0.0, 0.0},
           "uniform body force g per unit length (world components)")
      .at_least(3)
      .at_most(3);
}

void BodyForce::configure(const Config& config) {
  const std::vector<double> g = config.reals("model.body_force");
  force_ = Eigen::Vector3d(g[0], g[1], g[2]);
}

}  // namespace strand
