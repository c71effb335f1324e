// The 3-D kappa1-kappa2-omega-L frame (paper Sec. 3 and 6.2, written for a general period P,
// s_alpha = L / P). Read ../shared/paper/NOTES.md: several printed frame equations are wrong;
// everything here is derived from the frame convention and checked against a direct Cartesian
// evolution (tests/test_frame3d.cpp).
//
// Frame (eq. (45)): T_s = k1 N1 - k2 N2, N1_s = -k1 T + w N2, N2_s = k2 T - w N1, N2 = T x N1,
// i.e. e_s = Omega x e with the Darboux vector Omega = w T + k2 N1 + k1 N2.
// Motion: X_t = U N1 + V N2 + W T and e_t = Lambda x e, Lambda = l3 T + l1 N1 + l2 N2, where
// (eq. (50), from (X_alpha)_t = (X_t)_alpha)
//   l1 = -V_s - U w + W k2,    l2 = U_s - V w + W k1,    l3 free (the frame's spin).
// The T-component of (X_alpha)_t = (X_t)_alpha is s_alpha,t = W_alpha - g s_alpha, g = U k1 - V k2;
// a uniform s_alpha stays uniform iff W_s = g - <g> (<.> the mean over alpha), and then
// L_t = -L <g>. The tangential velocity is therefore fixed up to its mean, which is a gauge
// (TangentialGauge below):
//  - equal arclength (eq. (56), curve shortening, vortex filaments): W = s_alpha int_0^alpha
//    (g - <g>), W(0) = 0, L_t = -L <g>; alpha is a label that slides along the curve.
//  - material (inextensible Kirchhoff rod, ../shared/paper/kirchhoff-derivation.md Sec. 0 and 3):
//    alpha is the material label and material arclength stays arclength, so s_alpha and L are
//    constants; W = Wbar + s_alpha (A - mean A), A = int_0^alpha (g - <g>), so W_s = g - <g> and
//    mean(W) = Wbar, the rod's rigid sliding along itself (a state scalar of the model, with its
//    own equation). Eqs. (70), (72) need this material W, not (56)'s.
// Compatibility of d_alpha d_t = d_t d_alpha for the frame gives, with a uniform s_alpha,
//   k1_t = l2_s + w l1 - k2 l3 - k1 L_t / L
//   k2_t = l1_s + k1 l3 - w l2 - k2 L_t / L
//   w_t  = l3_s + k2 l2 - k1 l1 - w  L_t / L
// which expand to eqs. (57)-(60) with the corrections listed in NOTES.md (+l3 k1 in k2_t, U w^2,
// and w_t = (2pi/L)(k1 V_a + k2 U_a + l3_a) + w (g + <g>)). In the material gauge L_t = 0 and the
// -k L_t / L terms are absent.
// <g> = 0 exactly for an inextensible motion. The material gauge does not enforce it: it keeps L
// fixed and evolves k1, k2, w as if <g> were zero, i.e. it drops the uniform stretch
// s_alpha,t = -s_alpha <g> that the prescribed (U, V) would cause. For a rod the tension enforces
// the constraint's second time derivative, so <g> stays zero only up to time-stepping and
// discretisation error; Rates::extension_rate = -L <g> (in both gauges; = length_t in the
// equal-arclength gauge) is that residual, for a model to monitor.
// The anchor (X, T, N1 at alpha = 0) moves with X0_t = U(0) N1(0) + V(0) N2(0) + W(0) T(0)
// (W(0) = 0 in the equal-arclength gauge) and e0_t = Lambda(0) x e0; it is stored as 9 state
// scalars and re-orthonormalised after each step.
//
// Every helper works on one curve's fields; where a curve's fields live in a State is the
// business of space::FilamentSet (strand/geometry/filament.hpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"

namespace strand::space {

// Position and frame of a curve at alpha = 0. frame's columns are T, N1, N2.
struct STRAND_API Anchor {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
};

// The tangential velocity's gauge (see the header comment).
struct STRAND_API TangentialGauge {
  enum class Kind { equal_arclength, material } kind = Kind::equal_arclength;
  double mean = 0.0;  // material: Wbar, the mean tangential velocity (a state scalar of the model)
};

struct STRAND_API Rates {
  Field kappa1_t, kappa2_t, omega_t;
  Field tangential;        // W
  Field lambda1, lambda2;  // the normal components of Lambda, eq. (50)
  double length_t = 0.0;   // -L <g> (equal arclength) or 0 (material)
  // -L <g>, g = U k1 - V k2, in both gauges: the rate at which the prescribed motion would
  // change the length. For the material gauge, the inextensibility residual.
  double extension_rate = 0.0;
  Eigen::Vector3d anchor_x_t = Eigen::Vector3d::Zero();
  Eigen::Matrix3d anchor_frame_t = Eigen::Matrix3d::Zero();  // d/dt of (T, N1, N2) at alpha = 0
};

// Full kinematics of one curve for normal velocities U, V and spin l3 (all on the grid), in the
// given tangential gauge (default: equal arclength, eq. (56)).
STRAND_API Rates kinematics(const SpectralGrid& grid, const FieldRef& kappa1, const FieldRef& kappa2,
                            const FieldRef& omega, double length, const FieldRef& u, const FieldRef& v,
                            const FieldRef& lambda3, const Anchor& anchor, const TangentialGauge& gauge = {});

struct STRAND_API Frame {
  Eigen::Matrix3Xd t, n1, n2;  // unit vectors at the nodes
};

// World components of Lambda = l3 T + l1 N1 + l2 N2 at the nodes.
STRAND_API Eigen::Matrix3Xd rotation_vector(const Frame& frame, const FieldRef& lambda1, const FieldRef& lambda2,
                                            const FieldRef& lambda3);

struct STRAND_API Reconstruction {
  Eigen::Matrix3Xd points;
  Frame frame;
  // How far the intrinsic variables fail to describe a closed (or shift-periodic) curve with a
  // periodic frame: max(|L <T> - shift| / L, max |e(P) - e(0)|), measured before the
  // reconstruction enforces the gap. Zero in exact arithmetic.
  double closure = 0.0;
};

// Rebuilds the frame by integrating e_s = Omega x e from the anchor (a 6th-order Magnus
// method on `refine` sub-cells per grid cell, chosen automatically when 0, the fields
// interpolated spectrally at the Gauss points; each step is an exact rotation), then
// X = X0 + shift alpha / P + s_alpha int T.
STRAND_API Reconstruction reconstruct(const SpectralGrid& grid, const FieldRef& kappa1, const FieldRef& kappa2,
                                      const FieldRef& omega, double length, const Anchor& anchor,
                                      const Eigen::Vector3d& shift, int refine = 0);

struct STRAND_API Intrinsic {
  Field kappa1, kappa2, omega;
  double length = 0.0;
  Anchor anchor;
  Frame frame;
};

// Intrinsic variables of a curve with a smooth periodic N1 field whose twist w is constant:
// a smooth reference normal (discrete parallel transport, its holonomy spread linearly) is
// rotated about T by phi with phi_s = w - w_ref, and w = (int w_ref ds + 2 pi n) / L with n
// making |w| smallest, so the frame closes around a closed curve (or repeats over a period).
// From a reparametrised formula (derivatives exact pointwise) ...
STRAND_API Intrinsic intrinsic(const SpectralGrid& grid, const EqualArclengthCurve& curve);
// ... or from points sampled at equal arclength (spectral derivatives, respecting shift).
STRAND_API Intrinsic intrinsic(const SpectralGrid& grid, const Eigen::Matrix3Xd& points, const Eigen::Vector3d& shift);
// The same for a prescribed frame (N1 is projected normal to the curve's tangent): k1 = T_s . N1,
// k2 = -T_s . N2, w = N1_s . N2, with T_s and N1_s spectral (any parametrisation).
STRAND_API Intrinsic intrinsic(const SpectralGrid& grid, const Eigen::Matrix3Xd& points, const Eigen::Vector3d& shift,
                               const Eigen::Matrix3Xd& n1);

// Writhe of a closed curve (Gauss double integral) on the grid's N points, spectrally accurate:
// the integrand's |s - s'| kink on the diagonal is the factor sin(pi |a - a'| / P) of a smooth
// periodic function, integrated against it by product quadrature (O(N^2) pair evaluations).
// Closed curves only (X(P) = X(0)): the points are differentiated as a periodic sample. A
// shift-periodic filament (X(P) = X(0) + shift, e.g. a z-periodic vortex) has no writhe here:
// its writhe per period would need the periodic images (which this does not sum) and a
// convention for the infinite curve. Such a sample is detected cheaply and rejected: throws
// std::invalid_argument if the wrap-around gap |X_0 - X_{N-1}| exceeds twice the largest other
// gap |X_{j+1} - X_j| (a closed, resolved curve has a wrap gap equal to its neighbours' to
// O(h); a one-period sample of a periodic curve has a gap ~ |shift|, of the order of N
// spacings). Close the curve yourself if a closure is what you mean.
STRAND_API double writhe(const SpectralGrid& grid, const Eigen::Matrix3Xd& points);
// Gauss linking integral of two closed curves on the same grid (no singularity: the trapezoidal
// rule). Closed curves only, with the same check and exception as writhe.
STRAND_API double linking_number(const SpectralGrid& grid, const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b);

}  // namespace strand::space
