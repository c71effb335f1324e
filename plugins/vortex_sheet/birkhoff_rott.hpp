// The Birkhoff-Rott velocity of an x-periodic vortex sheet (period 1 in x), by the
// alternating-point trapezoidal rule (Shelley 1992; Hou, Lowengrub & Shelley 1994):
//
//   u - i v (alpha_j) = (1 / 2i) PV int_0^P gamma(alpha') cot pi (z_j - z(alpha')) d alpha'
//                    ~= (1 / 2i) 2h sum_{k - j odd} gamma_k cot pi (z_j - z_k),    h = P / N,
//
// spectrally accurate for smooth periodic data (the rule skips the singular point and weights
// the remaining ones by 2h). With E = exp(2 pi i z), cot pi (z_j - z_k) = i (E_j + E_k) / (E_j - E_k)
// = i (1 + 2 E_k / (E_j - E_k)), so the sum costs one complex division per pair and no
// transcendental:  u - i v (alpha_j) = h [ sum_{k-j odd} gamma_k + 2 sum_{k-j odd} gamma_k E_k / (E_j - E_k) ].
// The rule excites a spurious sawtooth (k = N/2) mode; the model removes it every step.
#pragma once

#include <Eigen/Core>

namespace strand::vortex_sheet {

class BirkhoffRott {
 public:
  explicit BirkhoffRott(int n);
  // Velocity (u, v) at the N points (x_j, y_j) of a sheet with unnormalised strength gamma
  // (per d alpha) on a parameter period P. x-periodicity with period 1 is built in.
  void evaluate(const Eigen::ArrayXd& x, const Eigen::ArrayXd& y, const Eigen::ArrayXd& gamma, double period,
                Eigen::ArrayXd& u, Eigen::ArrayXd& v);
  int size() const { return n_; }

 private:
  int n_;
  // E_k and gamma_k E_k of the even- and odd-indexed points, structure of arrays.
  Eigen::ArrayXd er_[2], ei_[2], gr_[2], gi_[2];
};

}  // namespace strand::vortex_sheet
