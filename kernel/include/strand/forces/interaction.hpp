// The foreign-induced velocity of the Klein-Majda-Damodaran filament system (paper eq. (81),
// for any number of filaments):
//   X_i,t  +=  sum_{j != i} 2 Gamma_j t0 x (X_i - X_j*) / D_ij^2,   t0 = (0, 0, 1),
// the 2-D point-vortex interaction of filament i with the partner point X_j* of filament j. The
// paper leaves X_j* and D open; both are choices here:
//   partner alpha: X_j* = X_j(alpha_i), the point of filament j at the same label (the labels
//                  slide in the equal-arclength gauge, so this depends on the gauge: W(0) = 0);
//   partner z:     X_j* the point of filament j at the height z of X_i (the asymptotic model's
//                  pairing; the filaments must be graphs over z), found by Newton iteration on
//                  a 10-point Lagrange interpolant of filament j in alpha;
//   distance planar: D^2 = (x_i - x_j*)^2 + (y_i - y_j*)^2; 3d: D^2 = |X_i - X_j*|^2 (the same
//                  as planar for partner z, where the heights agree).
// t0 x d sees only the planar part of d = X_i - X_j*. Every formulation of klein_majda (the
// kappa1-kappa2-omega-L frame and the Cartesian reference) calls this with its points.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/forces/term.hpp"

namespace strand::interaction {

enum class Partner { alpha, z };
enum class Distance { planar, three_d };

struct Interaction {
  Partner partner = Partner::alpha;
  Distance distance = Distance::three_d;
};

// One filament as the interaction sees it: its points (3 x N at the nodes alpha_j = j P / N),
// its period vector (X(alpha + P) = X(alpha) + shift) and its circulation.
struct FilamentPoints {
  const Eigen::Matrix3Xd* points = nullptr;
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  double circulation = 0.0;
};

// The closest partner pair over all pairs of filaments, in the interaction's distance D.
struct Separation {
  double distance = 0.0;
  int i = -1, j = -1;  // 0-based filaments: X_i's node `node` and its partner on X_j
  int node = -1;
  double z = 0.0;  // height of that node
};

struct Induced {
  std::vector<Eigen::Matrix3Xd> velocity;  // per filament, 3 x N
  Separation closest;                      // distance +inf with one filament
};

// The foreign-induced velocity of every filament. Partner z needs z-periodic filaments
// (shift (0, 0, P), P != 0) whose z increases (or decreases) monotonically in alpha.
STRAND_API Induced induced_velocity(const std::vector<FilamentPoints>& filaments, const Interaction& law);

// The partner of every node of `a` on filament `b` at equal height (partner z), 3 x N.
STRAND_API Eigen::Matrix3Xd partner_at_height(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b,
                                              const Eigen::Vector3d& shift_b);

}  // namespace strand::interaction

namespace strand {

// The interaction as a term: keys model.partner (alpha | z) and model.distance (planar | 3d);
// with more than one filament, the columns min_distance (accuracy), min_distance_z,
// min_distance_i and min_distance_j of the closest pair.
class STRAND_API FilamentInteraction final : public ForceTerm {
 public:
  std::string name() const override { return "interaction"; }
  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config) override;
  bool active() const override { return filaments_ > 1; }
  void declare_diagnostics(DiagnosticTable& table) override;

  const interaction::Interaction& law() const { return law_; }
  interaction::Induced induced(const std::vector<interaction::FilamentPoints>& filaments) const {
    return interaction::induced_velocity(filaments, law_);
  }
  // Sets the closest pair's columns (nothing with one filament).
  void measure(const interaction::Separation& closest, Measurement& m) const;

 private:
  interaction::Interaction law_;
  std::size_t filaments_ = 0;
  DiagnosticId distance_, height_, first_, second_;
};

}  // namespace strand
