// klein_majda: interacting vortex filaments (paper Sec. 5, 7.6; Klein, Majda & Damodaran 1995),
// any number of them, each z-periodic (shift (0, 0, P)) or closed:
//   X_i,t = Gamma_i S_i + sum_{j != i} 2 Gamma_j t0 x (X_i - X_j*) / D_ij^2,   t0 = (0, 0, 1),
// with the self-induction S_i chosen by [model] self:
//   kappaB      S = kappa B = kappa2 N1 + kappa1 N2 (local induction, the paper's eq. (81));
//   asymptotic  S = t0 x X_zz, the Klein-Majda-Damodaran asymptotic self-induction (X_zz the
//               second derivative in the height z along the filament: psi_t = i Gamma psi_zz for
//               psi = x + i y as a function of z), for filaments that are graphs over z;
// and the partner point X_j* and distance D by [model] partner and distance (interaction.hpp).
//
// Formulations ([model] formulation):
//   intrinsic (default): kappa1, kappa2, omega, L and the anchor per filament, the kernel's
//     equal-arclength kinematics (strand/geometry/frame3d.hpp) with U = v . N1, V = v . N2, lambda3 = 0,
//     v the velocity above (its tangential part is the gauge's). The stiff part per filament
//     is the Schroedinger-like 2 x 2 block of the self-induction: with kappaB, U ~ Gamma kappa2,
//     V ~ Gamma kappa1 and (frame3d.hpp) kappa1_t ~ U_ss, kappa2_t ~ -V_ss, so
//       d/dt (kappa1, kappa2)^_k = c q^2 [[0, -1], [1, 0]] (kappa1, kappa2)^_k,  q = 2 pi k / L,
//     eigenvalues +- i c q^2, c = Gamma; with asymptotic, U ~ Gamma kappa2 / T_z and the frozen
//     coefficient is c = Gamma L / |P_z| (1 / mean T_z, since mean T_z = P_z / L exactly).
//   cartesian-rk4: the points evolved directly by explicit RK4 with the same velocity (spectral
//     derivatives; the equal-arclength tangential velocity added, so alpha labels the same
//     points as in the intrinsic formulation and partner = "alpha" means the same pairing):
//     the independent reference.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "strand/forces/interaction.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/geometry/frame3d.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"

namespace strand::klein_majda {

using interaction::FilamentPoints;
using interaction::Induced;
using interaction::partner_at_height;

enum class Self { kappa_b, asymptotic };

// One filament as the interaction and the diagnostics see it.
struct Shape {
  Eigen::Matrix3Xd points;
  Eigen::Matrix3Xd xa;  // dX/dalpha
  Field kappa, kappa1, kappa2, omega;
  double length = 0.0, closure = 0.0;
  space::Frame frame;  // intrinsic only
};

// How the filaments are represented in the state: fields, shape and rates given the velocity.
class Formulation {
 public:
  virtual ~Formulation() = default;
  virtual space::FilamentFields fields() const = 0;
  virtual bool intrinsic() const = 0;
  virtual Shape shape(const SpectralGrid& grid, const space::Filament& f, const State& u) const = 0;
  // The rates of filament f moving by Gamma S + induced (S the self-induction `self`).
  virtual void rates(const SpectralGrid& grid, const space::Filament& f, const State& u, const Shape& s,
                     const Eigen::Matrix3Xd& induced, double gamma, Self self, State& dudt) const = 0;
};

class IntrinsicFilaments final : public Formulation {
 public:
  space::FilamentFields fields() const override { return {}; }
  bool intrinsic() const override { return true; }
  Shape shape(const SpectralGrid& grid, const space::Filament& f, const State& u) const override;
  void rates(const SpectralGrid& grid, const space::Filament& f, const State& u, const Shape& s,
             const Eigen::Matrix3Xd& induced, double gamma, Self self, State& dudt) const override;
};

class CartesianFilaments final : public Formulation {
 public:
  space::FilamentFields fields() const override;
  bool intrinsic() const override { return false; }
  Shape shape(const SpectralGrid& grid, const space::Filament& f, const State& u) const override;
  void rates(const SpectralGrid& grid, const space::Filament& f, const State& u, const Shape& s,
             const Eigen::Matrix3Xd& induced, double gamma, Self self, State& dudt) const override;
};

}  // namespace strand::klein_majda
