#include "strand/forces/damping.hpp"

namespace strand {

void Damping::declare(ConfigSpec& spec) const {
  spec.add("model.eta1", ValueType::real, 0.0, "translational damping eta1 (X_tt = F_s - eta1 X_t + g)").at_least(0.0);
  spec.add("model.eta2", ValueType::real, 0.0, "spin damping eta2 (lambda3_t = omega_s - eta2 lambda3)").at_least(0.0);
}

void Damping::configure(const Config& config) {
  translational_ = config.real("model.eta1");
  rotational_ = config.real("model.eta2");
}

void Damping::declare_diagnostics(DiagnosticTable& table) {
  dissipation_ = table.add(
      Diagnostic("dissipation").means("the damping's rate of energy loss, int eta1 |X_t|^2 + eta2 lambda3^2 ds"));
}

double Damping::dissipation(const Eigen::Matrix3Xd& velocity, const Eigen::ArrayXd& spin, double ds) const {
  return ds * (translational_ * velocity.colwise().squaredNorm().sum() + rotational_ * spin.square().sum());
}

void Damping::measure(const Eigen::Matrix3Xd& velocity, const Eigen::ArrayXd& spin, double ds, Measurement& m) const {
  m.set(dissipation_, dissipation(velocity, spin, ds));
}

}  // namespace strand
