// Linear damping of a rod's motion (kirchhoff-derivation.md; paper eqs. (64), (65) with eta1, eta2):
//   X_tt = ... - eta1 X_t,     lambda3_t = ... - eta2 lambda3.
// Linear in the velocities, so a model puts -eta1 and -eta2 on its stiff blocks' diagonal as
// well as in its right-hand side. Keys model.eta1, model.eta2; column `dissipation`, the rate at
// which it takes energy, int eta1 |X_t|^2 + eta2 lambda3^2 ds.
#pragma once

#include <Eigen/Core>

#include "strand/api.hpp"
#include "strand/forces/term.hpp"

namespace strand {

class STRAND_API Damping final : public ForceTerm {
 public:
  std::string name() const override { return "damping"; }
  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config) override;
  bool active() const override { return translational_ != 0.0 || rotational_ != 0.0; }
  void declare_diagnostics(DiagnosticTable& table) override;

  double translational() const { return translational_; }  // eta1
  double rotational() const { return rotational_; }        // eta2
  // int eta1 |X_t|^2 + eta2 lambda3^2 ds on nodes at spacing ds (velocity 3 x N, spin N).
  double dissipation(const Eigen::Matrix3Xd& velocity, const Eigen::ArrayXd& spin, double ds) const;
  void measure(const Eigen::Matrix3Xd& velocity, const Eigen::ArrayXd& spin, double ds, Measurement& m) const;

 private:
  double translational_ = 0.0, rotational_ = 0.0;
  DiagnosticId dissipation_;
};

}  // namespace strand
