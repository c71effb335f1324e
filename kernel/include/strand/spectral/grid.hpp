// Spectral grid: N equispaced points on one period P of the parameter alpha, with FFTW plans
// created once per grid and reused. Fourier coefficients are normalised so that
//   f(alpha) = sum_k fhat_k exp(i 2 pi k alpha / P),  k = -N/2+1 .. N/2,
// and only k = 0 .. N/2 are stored (real fields). The Nyquist mode k = N/2 is dropped by odd
// derivatives and the Hilbert transform (its derivative is not a real grid function).
// A grid owns scratch buffers: one grid must not be used by two threads at once.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "strand/api.hpp"

namespace strand {

using Field = Eigen::ArrayXd;
using Spectrum = Eigen::ArrayXcd;
using FieldRef = Eigen::Ref<const Eigen::ArrayXd>;
using SpectrumRef = Eigen::Ref<const Eigen::ArrayXcd>;

// FFTW plans. A grid's plans are fixed, so that identical runs give identical bits: FFTW's
// heuristic (FFTW_ESTIMATE), or, for the sizes the wisdom compiled into the kernel holds
// (kernel/src/spectral/fft_wisdom.inc), the plans FFTW_PATIENT chose when that wisdom was made.
class STRAND_API SpectralGrid {
 public:
  SpectralGrid(int n, double period);
  // Forgets all of FFTW's wisdom, plans a grid's transforms for each size with FFTW_PATIENT
  // (by timing them) and returns the wisdom: bench_fft --wisdom writes fft_wisdom.inc from it.
  // Grids made after it, in this process, use the new wisdom.
  static std::string measure_wisdom(const std::vector<int>& sizes);
  // Whether this FFTW accepted the compiled wisdom (it rejects wisdom of another FFTW version or
  // configuration: every plan is then the heuristic's).
  static bool compiled_wisdom_accepted();
  ~SpectralGrid();
  SpectralGrid(const SpectralGrid& other);
  SpectralGrid& operator=(const SpectralGrid&) = delete;

  int size() const { return n_; }
  int modes() const { return n_ / 2 + 1; }
  double period() const { return period_; }
  double spacing() const { return period_ / n_; }
  // Angular wavenumber 2 pi k / P of stored mode k.
  double wavenumber(int k) const;
  Field nodes() const;

  Spectrum forward(const FieldRef& f) const;
  void forward(const FieldRef& f, Eigen::Ref<Eigen::ArrayXcd> out) const;
  Field inverse(const SpectrumRef& fhat) const;
  void inverse(const SpectrumRef& fhat, Eigen::Ref<Eigen::ArrayXd> out) const;

  Field derivative(const FieldRef& f, int order = 1) const;
  // The first derivatives of two fields with one complex transform pair of a + i b instead of
  // two real pairs (the derivative is real-linear and maps real fields to real fields). Agrees
  // with derivative() to round-off, not bit for bit.
  void derivatives(const FieldRef& a, const FieldRef& b, Eigen::Ref<Eigen::ArrayXd> da,
                   Eigen::Ref<Eigen::ArrayXd> db) const;
  // out = the field whose spectrum is f's times the real symbol (one value per stored mode):
  // forward, the product and inverse in one pass, as inverse(forward(f) * symbol) but without
  // the intermediate spectrum (the same bits). out may be f.
  void apply_symbol(const FieldRef& f, const FieldRef& symbol, Eigen::Ref<Eigen::ArrayXd> out) const;
  // Multiplies a spectrum by (i k)^order in place (Nyquist dropped for odd order).
  void differentiate(Eigen::Ref<Eigen::ArrayXcd> fhat, int order) const;
  // H f with symbol -i sgn(k) (paper eq. (26)); the mean and the Nyquist mode map to zero.
  Field hilbert(const FieldRef& f) const;
  double mean(const FieldRef& f) const { return f.mean(); }
  // Periodic antiderivative of f - mean(f), zero at alpha = 0.
  Field antiderivative(const FieldRef& f) const;
  // int_0^alpha f: mean(f) alpha + antiderivative(f) (the linear part kept).
  Field integral(const FieldRef& f) const;
  // Trigonometric interpolant of f at an arbitrary alpha.
  double interpolate(const SpectrumRef& fhat, double alpha) const;
  double interpolate_derivative(const SpectrumRef& fhat, double alpha) const;
  // The interpolants of several fields at alpha, from their spectra as the columns of fhat
  // (modes x fields): one pass over the modes for all of them.
  Eigen::ArrayXd interpolate_columns(const Eigen::Ref<const Eigen::ArrayXXcd>& fhat, double alpha) const;

 private:
  struct Plans;
  int n_;
  double period_;
  std::unique_ptr<Plans> plans_;
};

// Fourier filters applied to a spectrum in place (the mean is never touched).
enum class FilterKind { none, krasny, exponential };
struct STRAND_API Filter {
  FilterKind kind = FilterKind::none;
  double threshold = 1e-13;  // krasny: modes with |fhat_k| below this are zeroed
  double strength = 10.0;    // exponential: rho(k) = exp(-strength (2|k|/N)^order)
  int order = 25;
  // exponential: the step the strength is for; a step h applies rho^(h / step), so the damping
  // per unit time does not depend on how many steps reach it (0: rho at every step).
  double step = 0.0;
  // exponential with a step, under an additive Runge-Kutta scheme: integrate the filter as the
  // damping rate(k) in the stiff part instead of applying it after each step.
  bool in_stiff_part = false;
  // After a step of size h (0: a step of `step`).
  void apply(Eigen::Ref<Eigen::ArrayXcd> fhat, int n, double h = 0.0) const;
  // exponential with a step: rho^(h / step) is the exact flow over h of u_t = -rate(k) u, rate(k) =
  // strength (2|k|/N)^order / step, which a scheme can integrate with its stiff part instead.
  double rate(int k, int n) const;
  std::string describe() const;
};

// Relative amplitude sqrt(E_tail / E) of the top quarter of a field's modes (k > 3N/8): the
// blow-up detector's measure of spectral-tail growth.
STRAND_API double tail_fraction(const SpectrumRef& fhat);

}  // namespace strand
