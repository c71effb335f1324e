// The thin-core Biot-Savart velocity of n vortex filaments (README.md of this folder derives
// every formula here; the equation numbers (BS1)-(BS6) are its):
//   X_t(s) = (Gamma / 4 pi) lim_{delta -> 0} [ int_{|s' - s| > delta} T' x (X - X') / |X - X'|^3 ds'
//            + (ln(2 delta / a) - Delta) X_s x X_ss ]  +  every other filament's and image's full integral,
// the local induction term with the core's logarithm in the limit where the excluded arc
// [s - l-, s + l+] of the segment form (ln(2 sqrt(l- l+) / a) - Delta) shrinks: the two agree to
// O(l) and this limit is spectrally computable. The finite part over the filament itself is a
// product quadrature, exact for trigonometric polynomials: with d(m) = (P / pi) |sin(pi m / N)|
// the chord of the circle of circumference P, G = d K is smooth and periodic, and (BS3)
//   v_i = (Gamma / 4 pi) { kappaB_i [ln(4 P |X_alpha,i| / (pi a)) - Delta] - 4 sum_j w_{j - i} G_ij },
//   w_m = (1 / N) sum_k H_|k| cos(2 pi k m / N),  H_k = sum_{l = 1}^{k} 1 / (2 l - 1),
// G_ii = kappaB_i / 2. On a z-periodic filament d times an image's smooth kernel would have
// d's kink at j = i: there the product rule takes the primary point's kernel times a C-infinity
// window chi (1 near j = i, 0 near the half-period) and the trapezoidal rule the rest, the images
// and (1 - chi) times the primary (BS4), both smooth and periodic. The images (shift S, X(alpha + P) = X + S) are
// summed for |n| <= images and the rest as the midpoint-rule integral of the image index n with its first
// Euler-Maclaurin correction (BS5); the neglected remainder is O(images^-5). The sum over source points has a fixed
// order for every target point: the result is the same to the bit for any number of OpenMP threads.
// The tree summation (closed filaments only, (BS9)) keeps the local term and takes the product rule
// on the filament's own kernel times a window of `band` points each side, the trapezoidal rule on
// the rest, that rest (every other point of every filament) by the treecode of treecode.hpp.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

namespace strand::vortex_filament {

// One filament as the sum sees it, at the nodes alpha_j = j P / N.
struct FilamentCurve {
  const Eigen::Matrix3Xd* points = nullptr;         // X
  const Eigen::Matrix3Xd* xa = nullptr;             // dX / dalpha
  const Eigen::Matrix3Xd* kb = nullptr;             // kappa B = X_s x X_ss
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();  // zero: closed
  double circulation = 0.0;
};

// How the far field is summed: directly (O(N^2)) or by the treecode (closed filaments only).
struct Summation {
  bool tree = false;
  int order = 8;       // p: the Taylor order of a cluster's expansion
  double theta = 0.3;  // a cluster of radius r is expanded at distances over r / theta
  int band = 32;       // the product rule's window: 1 for |j - i| <= band / 4, 0 from 3 band / 4
};

struct Core {
  double radius = 0.0;     // a
  double parameter = 0.0;  // Delta: 1/4 a solid (Rankine) core, 1/2 a hollow one
};

// The closest approach of two filaments, or of two parts of one (points whose chord is under half
// their arclength apart: far along the filament, near in space).
struct Closest {
  double distance = std::numeric_limits<double>::infinity();
  int i = -1, j = -1;                               // 0-based filaments
  Eigen::Vector3d where = Eigen::Vector3d::Zero();  // the midpoint of the pair
};

struct Induced {
  std::vector<Eigen::Matrix3Xd> velocity;  // per filament, 3 x N
  Closest closest;
};

class BiotSavart {
 public:
  // n nodes on the period P of alpha; `images` periodic images each side summed directly.
  BiotSavart(int n, double period, Core core, int images, Summation summation = {});
  // With the tree summation every pair of points closer than `near` is summed directly and
  // Induced::closest is exact below `near` (and otherwise the closest pair summed directly).
  Induced velocity(const std::vector<FilamentCurve>& filaments, double near = 0.0) const;
  // The thin-core model's Hamiltonian, closed filaments only (BS6):
  //   H = sum_i (Gamma_i^2 / 8 pi) int s_alpha dalpha [2 ln(4 P s_alpha / (pi a)) - 2 Delta + 2 - 4 sum_j w G]
  //       + sum_{i < j} (Gamma_i Gamma_j / 4 pi) oint oint X_alpha . X'_alpha / |X - X'| dalpha dalpha'.
  double energy(const std::vector<FilamentCurve>& filaments) const;
  // The quadrature weights w_m of (BS3), m = 0 .. N - 1.
  const Eigen::ArrayXd& weights() const { return w_; }

 private:
  int n_;
  double period_;
  Core core_;
  int images_;
  Eigen::ArrayXd w_, chord_, window_, weighted_;  // w_m, d(m), chi(m) and w_m d(m)
  Summation summation_;
  Eigen::ArrayXd band_window_;  // the tree summation's window chi(|m|), |m| < band
  Induced direct_velocity(const std::vector<FilamentCurve>& filaments) const;
  Induced tree_velocity(const std::vector<FilamentCurve>& filaments, double near) const;
};

}  // namespace strand::vortex_filament
