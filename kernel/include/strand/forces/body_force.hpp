// A uniform body force g per unit length (world components), key model.body_force: added to the
// external force of every node; its power int g . X_t ds enters a model's energy balance.
#pragma once

#include <Eigen/Core>

#include "strand/api.hpp"
#include "strand/forces/term.hpp"

namespace strand {

class STRAND_API BodyForce final : public ForceTerm {
 public:
  std::string name() const override { return "body_force"; }
  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config) override;
  bool active() const override { return force_.squaredNorm() > 0.0; }

  const Eigen::Vector3d& force() const { return force_; }
  // g added to every column of `g` (3 x N).
  void add(Eigen::Matrix3Xd& g) const { g.colwise() += force_; }

 private:
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
};

}  // namespace strand
