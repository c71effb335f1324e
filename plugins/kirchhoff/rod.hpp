// kirchhoff: the parts shared by the rod's formulations (intrinsic kappa1-kappa2-omega-L with
// U, V, lambda3, W-bar; and the Cartesian explicit reference). Equations:
// ../shared/paper/kirchhoff-derivation.md (re-derived; the printed (68)-(79) are wrong in
// places). Conventions: material arclength s (inextensible: s_alpha = L / P constant),
// frame (T, N1, N2) with N2 = T x N1, e_s = Omega x e, Omega = omega T + kappa2 N1 + kappa1 N2
// (eq. (45)), X_t = U N1 + V N2 + W T, e_t = Lambda x e, Lambda = lambda3 T + lambda1 N1 +
// lambda2 N2; moment M = Gamma^-1 kappa B + omega T (eq. (67)); X_tt = F_s - eta1 X_t + g,
// M_s + T x F = (lambda3_t + eta2 lambda3) T.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "strand/geometry/filament.hpp"
#include "strand/geometry/frame3d.hpp"
#include "strand/plugin/model.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"

namespace strand::kirchhoff {

struct Parameters {
  double gamma = 1.0;  // twist-to-bend ratio: bending stiffness 1 / gamma, twist stiffness 1
  double eta1 = 0.0;   // translational damping
  double eta2 = 0.0;   // rotational (spin) damping
  Eigen::Vector3d body_force = Eigen::Vector3d::Zero();  // uniform force per unit length
};

// The rod as diagnostics and snapshots see it, at the grid nodes, whatever the formulation.
struct Rod {
  Eigen::Matrix3Xd points;      // X
  space::Frame frame;           // T, N1, N2 (material frame)
  Field kappa1, kappa2, omega;  // curvatures and twist density in the material frame
  Eigen::Matrix3Xd velocity;    // X_t
  Field lambda3;                // spin rate about T
  double length = 0.0;          // L (constant for an inextensible rod)
  double closure = 0.0;         // reconstruction residual (0 for the Cartesian form)
};

// The external force per unit length (body force plus contact) at the nodes, in world
// components, as a function of the rod's points: a formulation calls it with the positions it
// has (the intrinsic one after its reconstruction, which then also gives the frame to project on).
using ExternalForce = std::function<Eigen::Matrix3Xd(const Eigen::Matrix3Xd& points)>;

// A formulation of one rod (a space::Filament of the model's FilamentSet).
class Formulation {
 public:
  virtual ~Formulation() = default;
  // What each filament carries in the state.
  virtual space::FilamentFields fields() const = 0;
  // Takes the handles of its fields from the set made of fields().
  virtual void bind(const space::FilamentSet& set) = 0;
  // Writes the rod at rest with the material frame `in` (kappa1, kappa2, omega on the nodes,
  // its frame and anchor; in.frame's columns at the nodes) and points X at the nodes.
  virtual void initialise(const SpectralGrid& grid, const space::Filament& f, const space::Intrinsic& in,
                          const Eigen::Matrix3Xd& points, State& u) const = 0;
  // The full time derivative; `force` is nullptr when there is no external force.
  virtual void rhs(const SpectralGrid& grid, const space::Filament& f, const State& u, const ExternalForce* force,
                   State& dudt) = 0;
  virtual Rod rod(const SpectralGrid& grid, const space::Filament& f, const State& u) const = 0;
  // The stiff part (none for an explicit formulation): blocks of this filament's fields and
  // the symbol per block at arclength wavenumber q, linearised about the mean twist density
  // mean_twist (the model's, refreshed between steps).
  virtual std::vector<StiffBlock> stiff_blocks(const space::Filament&) const { return {}; }
  virtual void stiff_symbol(std::size_t /*block_of_filament*/, double /*q*/, double /*mean_twist*/,
                            StiffMatrix& /*a*/) const {}
  virtual void project(const SpectralGrid&, const space::Filament&, State&) const {}
  // State beyond the State vector that a restart needs to continue bit for bit (e.g. the
  // tension solver's warm start).
  virtual void save_state(CheckpointWriter& /*out*/) const {}
  virtual void load_state(CheckpointReader& /*in*/) {}
};

}  // namespace strand::kirchhoff
