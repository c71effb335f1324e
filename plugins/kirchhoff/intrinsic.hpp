// kirchhoff, intrinsic formulation: per rod the fields kappa1, kappa2, omega (the material
// frame's curvatures and twist), U, V (normal velocities), lambda3 (spin rate) and the scalars
// L (fixed), the anchor, and W-bar (the mean tangential velocity: sliding of the closed rod
// along itself). kirchhoff-derivation.md §0-§4, in the kernel's material gauge:
//   W = W-bar + int (U k1 - V k2) ds, lambda1 = -V_s - U w + W k2, lambda2 = U_s - V w + W k1,
//   k1_t = lambda2_s + w lambda1 - k2 lambda3,  k2_t = lambda1_s + k1 lambda3 - w lambda2,
//   w_t = lambda3_s + k2 lambda2 - k1 lambda1                      (space::kinematics)
//   F1 = -k1_s / G + (1 - 1/G) w k2,  F2 = k2_s / G + (1 - 1/G) w k1
//   U_t = F1_s - w F2 + k1 F_T + V lambda3 - W lambda2 - eta1 U + g1
//   V_t = F2_s + w F1 - k2 F_T - U lambda3 + W lambda1 - eta1 V + g2
//   lambda3_t = w_s - eta2 lambda3
//   W-bar_t = < -k1 F1 + k2 F2 + U lambda2 - V lambda1 + gT > - eta1 W-bar
//   F_T,ss - (k1^2 + k2^2) F_T = 2 k1 F1_s - 2 k2 F2_s + k1_s F1 - k2_s F2 - w (k1 F2 + k2 F1)
//                                - (lambda1^2 + lambda2^2) + k1 g1 - k2 g2 - gT_s
// (the tension, solved every right-hand side by the kernel's PeriodicSolver).
// Stiff blocks per rod, q = 2 pi k / L: the linearisation about a straight rod of uniform twist
// w0 (the rod's mean twist, which the model refreshes between steps) at orders q^2 and q, with
// the damping on the diagonal. With lambda1 ~ -V_s - w0 U, lambda2 ~ U_s - w0 V (the W k terms
// are quadratic): kappa1_t ~ U_ss - 2 w0 V_s, kappa2_t ~ -V_ss - 2 w0 U_s, and with
// b = 1/G, F1_s - w F2 ~ -b kappa1_ss + (1 - 2b) w0 kappa2_s (likewise for V); the w0^2 terms
// are of order 1, explicit. In Fourier (d_s -> i q):
//   (kappa1, kappa2, U, V): [[0, 0, -q^2, -2 i w0 q], [0, 0, -2 i w0 q, q^2],
//                            [b q^2, (1 - 2b) i w0 q, -eta1, 0], [(1 - 2b) i w0 q, -b q^2, 0, -eta1]]
//     eigenvalues ~ +- i (q^2 / sqrt(G) +- O(w0 q)): the bending waves, split by the twist
//   (omega, lambda3): [[0, i q], [i q, -eta2]]       twist waves, +- i q
// Both are dispersive. Left explicit (as the 2x2 blocks (kappa1, U), (kappa2, V) did), the twist
// couplings shift the bending waves' frequencies by ~ w0 q (+- 960 at q = 128, Tw = 5: dt times
// that is 1.2) on the imaginary axis, where CN-AB2 and the explicit halves of the short ARK
// pairs grow: on Fig. 15 at the paper's dt cnab2 blew up at t = 0.12, before the ring writhed.
// test_kirchhoff checks the symbol entry by entry against the right-hand side's derivative.
// The second derivatives are formed as two first derivatives (the Nyquist mode dropped), so
// the symbols vanish at k = N/2 and project() removes that mode.
#pragma once

#include <memory>

#include "rod.hpp"
#include "strand/spectral/periodic_solver.hpp"

namespace strand::kirchhoff {

class IntrinsicRod final : public Formulation {
 public:
  IntrinsicRod(const SpectralGrid& grid, const Parameters& p);
  space::FilamentFields fields() const override;
  void bind(const space::FilamentSet& set) override;
  void initialise(const SpectralGrid& grid, const space::Filament& f, const space::Intrinsic& in,
                  const Eigen::Matrix3Xd& points, State& u) const override;
  void rhs(const SpectralGrid& grid, const space::Filament& f, const State& u, const ExternalForce* force,
           State& dudt) override;
  Rod rod(const SpectralGrid& grid, const space::Filament& f, const State& u) const override;
  std::vector<StiffBlock> stiff_blocks(const space::Filament& f) const override;
  void stiff_symbol(std::size_t block, double q, double mean_twist, StiffMatrix& a) const override;
  void project(const SpectralGrid& grid, const space::Filament& f, State& u) const override;

  // The last tension solved is the warm start of the next solve: a checkpoint carries it, so a
  // restarted run takes the same iterations.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

 private:
  static constexpr double tension_tolerance = 1e-11;
  Parameters p_;
  PeriodicSolver solver_;
  Field tension_;
  space::FilamentField u_, v_, lambda3_;  // the normal velocities U, V and the spin
  space::FilamentScalar wbar_;            // the mean tangential velocity
};

}  // namespace strand::kirchhoff
