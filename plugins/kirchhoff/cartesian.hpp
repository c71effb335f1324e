// kirchhoff: the Cartesian explicit reference of the rod (classical RK4, time.scheme = "rk4").
// It evolves one closed (or shift-periodic) inextensible rod directly in world coordinates and
// shares no rod-specific code with the intrinsic formulation: only the kernel's spectral
// derivatives, its periodic solver and (for initialisation and output) the frame types. It is the
// independent check of the intrinsic code and the baseline of the "stable step" comparison.
//
// State per filament: x, y, z (the periodic part of X), vx, vy, vz (X_t), n1x, n1y, n1z (the
// material normal N1), spin (lambda3) and the scalar L (the material length, fixed at t = 0).
//
// Equations (Hou, Klapper & Si 1998, eqs. (65)-(67); re-derived in Cartesian form, and checked
// against the intrinsic statement of ../shared/paper/kirchhoff-derivation.md by test_cartesian.cpp).
// d_s = (1 / s_alpha) d_alpha with s_alpha = L / P constant (material arclength), and
//   T = X_alpha / |X_alpha|            (normalised; the .cpp says why)
//   N1 <- unit part of N1 normal to T,  N2 = T x N1,  omega = N1_s . N2,  kappa^2 = |T_s|^2
//   M = Gamma^-1 T x T_s + omega T                                                   (67)
//   F_perp = T x M_s                   (normal part of M_s + T x F = (lambda3_t + eta2 lambda3) T)
//          = -Gamma^-1 (T_ss + |T_s|^2 T) + omega T x T_s      (for |T| = 1; the form evaluated)
//   F = F_perp + F_T T, F_T from d_tt |X_alpha| = -2 beta d_t |X_alpha| - beta^2 (|X_alpha| - s_alpha)
//   (inextensibility, its drift damped at rate beta), with T_t = (X_t)_alpha,perp / |X_alpha|:
//     F_T,ss - kappa^2 F_T = -T . (F_perp)_ss - |T_t|^2 |X_alpha| / s_alpha + (eta1 - 2 beta) T . (X_t)_s
//                            - beta^2 (|X_alpha| / s_alpha - 1) - T . g_s        (strand::PeriodicSolver)
//   X_tt = F_s - eta1 X_t + g                                                        (65)
//   N1_t = Lambda x N1,  Lambda = lambda3 T + T x T_t
//   lambda3_t = omega_s - eta2 lambda3            (T-part of the moment balance; the gyroscopic
//                                                  term lambda3 T_t dropped, as in the paper)
// On the constraint (|X_alpha| = s_alpha, T . (X_t)_s = 0) this is kirchhoff-derivation.md Sec. 1-4
// term by term; the beta terms vanish there. Energy: E = 1/2 int (|X_t|^2 + lambda3^2 +
// Gamma^-1 kappa^2 + omega^2) ds obeys dE/dt = -eta1 int |X_t|^2 - eta2 int lambda3^2 + int g . X_t.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "rod.hpp"
#include "strand/spectral/periodic_solver.hpp"

namespace strand::kirchhoff {

class CartesianRod final : public Formulation {
 public:
  // constraint_rate: beta of the constraint stabilisation (see the .cpp); 0 turns it off.
  static constexpr double default_constraint_rate = 10.0;
  CartesianRod(const SpectralGrid& grid, const Parameters& parameters,
               double constraint_rate = default_constraint_rate);

  space::FilamentFields fields() const override;
  void bind(const space::FilamentSet& set) override;
  // The velocity X_t, the stored normal N1 (x, y, z components), the spin lambda3 and L.
  const std::array<space::FilamentField, 3>& velocity() const { return velocity_; }
  const std::array<space::FilamentField, 3>& normal() const { return normal_; }
  space::FilamentField spin() const { return spin_; }
  space::FilamentScalar length() const { return length_; }
  void initialise(const SpectralGrid& grid, const space::Filament& f, const space::Intrinsic& in,
                  const Eigen::Matrix3Xd& points, State& u) const override;
  void rhs(const SpectralGrid& grid, const space::Filament& f, const State& u, const ExternalForce* force,
           State& dudt) override;
  Rod rod(const SpectralGrid& grid, const space::Filament& f, const State& u) const override;
  // Re-orthonormalises the stored N1 against the tangent of the stored points (after each step).
  void project(const SpectralGrid& grid, const space::Filament& f, State& u) const override;

  // The last tension solved (per filament) is the warm start of the next solve: a checkpoint
  // carries it, so a restarted run takes the same iterations and the same bits.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

  // The tension F_T of filament `index` at the last rhs evaluation (empty before the first).
  const Field& tension(int index = 0) const;
  // The tension solver's statistics of the last rhs evaluation.
  const PeriodicSolveStats& tension_stats() const { return solver_.last(); }

 private:
  // Vector fields as N x 3 arrays: each component is a contiguous grid field, so spectral
  // derivatives need no copies and pointwise products are column expressions.
  using Vectors = Eigen::Array<double, Eigen::Dynamic, 3>;
  // Writes d_s^order of every component of `in` (s_alpha-scaled spectral derivative) into `out`.
  void derivative(const SpectralGrid& grid, const Vectors& in, int order, double s_alpha, Vectors& out) const;
  void derivative(const SpectralGrid& grid, const FieldRef& in, int order, double s_alpha, Eigen::Ref<Field> out) const;
  // T = X_alpha / |X_alpha| and |X_alpha| from the state's points (x, y, z plus the shift).
  void tangent(const SpectralGrid& grid, const space::Filament& f, const State& u) const;

  Parameters p_;
  double beta_;
  std::array<space::FilamentField, 3> velocity_, normal_;
  space::FilamentField spin_;
  space::FilamentScalar length_;
  PeriodicSolver solver_;
  std::vector<Field> tension_;  // per filament: the last F_T (the solver's warm start)

  // Scratch, sized once for the grid (mutable: project() is const and shares it; one rod
  // object is used by one thread, as its grid is).
  mutable Spectrum hat_;
  mutable Vectors xa_, t_;
  mutable Field speed_;
  Vectors ts_, tss_, kb_, n1_, n2_, n1s_, fp_, fpss_, v_, vs_, tt_, g_, gs_, f_, fs_, lambda_;
  Field kappa_sq_, omega_, omegas_, r_, tmp_;
};

}  // namespace strand::kirchhoff
