#include "strand/spectral/grid.hpp"

#include <fftw3.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace strand {

namespace {
// FFTW's planner is not thread-safe; executing plans is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

// The wisdom compiled into the kernel: FFTW_PATIENT plans of the four transforms a grid uses,
// for the sizes bench_fft --wisdom was given (fft_wisdom.inc says which and how it was made).
constexpr const char* compiled_wisdom =
#include "fft_wisdom.inc"
    ;

// Imports the compiled wisdom once, under the planner's lock. False when this FFTW rejects it
// (another FFTW version or configuration): every plan is then FFTW_ESTIMATE's heuristic.
bool import_compiled_wisdom() {
  static const bool imported = fftw_import_wisdom_from_string(compiled_wisdom) != 0;
  return imported;
}
}  // namespace

struct SpectralGrid::Plans {
  double* real = nullptr;
  fftw_complex* spec = nullptr;
  fftw_complex* pair = nullptr;  // derivatives(): a + i b, transformed in place
  fftw_plan r2c = nullptr, c2r = nullptr, pair_forward = nullptr, pair_backward = nullptr;
  // The plan, and so the round-off, must be the same on every run: FFTW_MEASURE picks plans by
  // timing, which made identical runs differ at the 1e-9 level. FFTW_ESTIMATE plans are built
  // from wisdom where FFTW has some for the problem (wisdom from a more patient planner serves a
  // less patient one), else by its heuristic; both are fixed. The compiled wisdom's plans are
  // about twice as fast as the heuristic's at N = 256 (bench_fft).
  Plans(int n, unsigned flags) {
    std::lock_guard lock(planner_mutex());
    if (flags == FFTW_ESTIMATE) import_compiled_wisdom();
    real = fftw_alloc_real(n);
    spec = fftw_alloc_complex(n / 2 + 1);
    pair = fftw_alloc_complex(n);
    pair_forward = fftw_plan_dft_1d(n, pair, pair, FFTW_FORWARD, flags);
    pair_backward = fftw_plan_dft_1d(n, pair, pair, FFTW_BACKWARD, flags);
    r2c = fftw_plan_dft_r2c_1d(n, real, spec, flags);
    c2r = fftw_plan_dft_c2r_1d(n, spec, real, flags);
  }
  ~Plans() {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(r2c);
    fftw_destroy_plan(c2r);
    fftw_destroy_plan(pair_forward);
    fftw_destroy_plan(pair_backward);
    fftw_free(real);
    fftw_free(spec);
    fftw_free(pair);
  }
};

SpectralGrid::SpectralGrid(int n, double period) : n_(n), period_(period) {
  if (n < 4 || n % 2 != 0) throw std::invalid_argument(fmt::format("grid size N = {} must be even and >= 4", n));
  if (!(period > 0)) throw std::invalid_argument("grid period must be > 0");
  plans_ = std::make_unique<Plans>(n, FFTW_ESTIMATE);
}
SpectralGrid::SpectralGrid(const SpectralGrid& other) : SpectralGrid(other.n_, other.period_) {}
SpectralGrid::~SpectralGrid() = default;

std::string SpectralGrid::measure_wisdom(const std::vector<int>& sizes) {
  for (int n : sizes)
    if (n < 4 || n % 2 != 0) throw std::invalid_argument(fmt::format("grid size N = {} must be even and >= 4", n));
  {
    std::lock_guard lock(planner_mutex());
    import_compiled_wisdom();  // once only: it must not return over the new wisdom later
    fftw_forget_wisdom();
  }
  for (int n : sizes) const Plans plans(n, FFTW_PATIENT);
  std::lock_guard lock(planner_mutex());
  char* text = fftw_export_wisdom_to_string();
  std::string wisdom(text);
  std::free(text);
  return wisdom;
}

bool SpectralGrid::compiled_wisdom_accepted() {
  std::lock_guard lock(planner_mutex());
  return import_compiled_wisdom();
}

double SpectralGrid::wavenumber(int k) const { return 2.0 * std::numbers::pi * k / period_; }

Field SpectralGrid::nodes() const { return Field::LinSpaced(n_, 0.0, period_ - spacing()); }

void SpectralGrid::forward(const FieldRef& f, Eigen::Ref<Eigen::ArrayXcd> out) const {
  std::copy(f.data(), f.data() + n_, plans_->real);
  fftw_execute(plans_->r2c);
  const double scale = 1.0 / n_;
  for (int k = 0; k < modes(); ++k) out[k] = std::complex<double>(plans_->spec[k][0], plans_->spec[k][1]) * scale;
}

Spectrum SpectralGrid::forward(const FieldRef& f) const {
  Spectrum out(modes());
  forward(f, out);
  return out;
}

void SpectralGrid::inverse(const SpectrumRef& fhat, Eigen::Ref<Eigen::ArrayXd> out) const {
  for (int k = 0; k < modes(); ++k) {
    plans_->spec[k][0] = fhat[k].real();
    plans_->spec[k][1] = fhat[k].imag();
  }
  // The mean and Nyquist coefficients of a real field are real.
  plans_->spec[0][1] = 0.0;
  plans_->spec[n_ / 2][1] = 0.0;
  fftw_execute(plans_->c2r);
  std::copy(plans_->real, plans_->real + n_, out.data());
}

Field SpectralGrid::inverse(const SpectrumRef& fhat) const {
  Field out(n_);
  inverse(fhat, out);
  return out;
}

void SpectralGrid::derivatives(const FieldRef& a, const FieldRef& b, Eigen::Ref<Eigen::ArrayXd> da,
                               Eigen::Ref<Eigen::ArrayXd> db) const {
  fftw_complex* z = plans_->pair;
  for (int j = 0; j < n_; ++j) z[j][0] = a[j], z[j][1] = b[j];
  fftw_execute(plans_->pair_forward);
  // Z_k times i w k / N, k = -N/2 + 1 .. N/2 stored at k mod N; the Nyquist mode dropped, as by
  // derivative(): of a + i b it is a's and b's Nyquist coefficients together.
  const double w = 2.0 * std::numbers::pi / period_ / n_;
  for (int k = 0; k < n_; ++k) {
    const double kw = w * (k < n_ / 2 ? k : k - n_), re = z[k][0];
    z[k][0] = -kw * z[k][1];
    z[k][1] = kw * re;
  }
  z[n_ / 2][0] = z[n_ / 2][1] = 0.0;
  fftw_execute(plans_->pair_backward);
  for (int j = 0; j < n_; ++j) da[j] = z[j][0], db[j] = z[j][1];
}

void SpectralGrid::apply_symbol(const FieldRef& f, const FieldRef& symbol, Eigen::Ref<Eigen::ArrayXd> out) const {
  std::copy(f.data(), f.data() + n_, plans_->real);
  fftw_execute(plans_->r2c);
  const double scale = 1.0 / n_;
  for (int k = 0; k < modes(); ++k) {
    plans_->spec[k][0] = plans_->spec[k][0] * scale * symbol[k];
    plans_->spec[k][1] = plans_->spec[k][1] * scale * symbol[k];
  }
  plans_->spec[0][1] = 0.0;
  plans_->spec[n_ / 2][1] = 0.0;
  fftw_execute(plans_->c2r);
  std::copy(plans_->real, plans_->real + n_, out.data());
}

void SpectralGrid::differentiate(Eigen::Ref<Eigen::ArrayXcd> fhat, int order) const {
  // (i k)^order = k^order * i^order: a real power times one of 1, i, -1, -i.
  static constexpr std::complex<double> i_power[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  const std::complex<double> unit = i_power[order % 4];
  const double w = 2.0 * std::numbers::pi / period_;
  for (int k = 0; k < modes(); ++k) {
    double kp = 1.0;
    for (int p = 0; p < order; ++p) kp *= w * k;
    fhat[k] *= unit * kp;
  }
  if (order % 2 != 0) fhat[n_ / 2] = 0.0;
}

Field SpectralGrid::derivative(const FieldRef& f, int order) const {
  if (order != 1) {
    Spectrum fhat = forward(f);
    differentiate(fhat, order);
    return inverse(fhat);
  }
  // The first derivative, the most frequent transform pair, in the plans' own buffers: the
  // arithmetic of forward, differentiate(1) and inverse (the same products, so the same bits),
  // without the two intermediate spectra.
  std::copy(f.data(), f.data() + n_, plans_->real);
  fftw_execute(plans_->r2c);
  const double scale = 1.0 / n_, w = 2.0 * std::numbers::pi / period_;
  for (int k = 0; k < modes(); ++k) {
    const double re = plans_->spec[k][0] * scale, im = plans_->spec[k][1] * scale, kp = w * k;
    // (re + i im) (0 + i kp), as std::complex's product forms it.
    plans_->spec[k][0] = re * 0.0 - im * kp;
    plans_->spec[k][1] = re * kp + im * 0.0;
  }
  plans_->spec[0][1] = 0.0;
  plans_->spec[n_ / 2][0] = 0.0;  // dropped by an odd derivative
  plans_->spec[n_ / 2][1] = 0.0;
  fftw_execute(plans_->c2r);
  return Eigen::Map<const Field>(plans_->real, n_);
}

Field SpectralGrid::hilbert(const FieldRef& f) const {
  Spectrum fhat = forward(f);
  fhat[0] = 0.0;
  for (int k = 1; k < modes(); ++k) fhat[k] *= std::complex<double>(0.0, -1.0);
  fhat[n_ / 2] = 0.0;
  return inverse(fhat);
}

Field SpectralGrid::antiderivative(const FieldRef& f) const {
  // In the plans' own buffers, as derivative(f).
  std::copy(f.data(), f.data() + n_, plans_->real);
  fftw_execute(plans_->r2c);
  const double scale = 1.0 / n_;
  // (a + ib) / (i w) = b / w - i a / w, in real arithmetic (std::complex's division is a library
  // call handling infinities).
  for (int k = 1; k < n_ / 2; ++k) {
    const double w = wavenumber(k), re = plans_->spec[k][0] * scale, im = plans_->spec[k][1] * scale;
    plans_->spec[k][0] = im / w;
    plans_->spec[k][1] = -re / w;
  }
  for (int k : {0, n_ / 2}) plans_->spec[k][0] = plans_->spec[k][1] = 0.0;  // its antiderivative vanishes on the grid
  fftw_execute(plans_->c2r);
  const double first = plans_->real[0];
  return Eigen::Map<const Field>(plans_->real, n_) - first;
}

Field SpectralGrid::integral(const FieldRef& f) const { return f.mean() * nodes() + antiderivative(f); }

double SpectralGrid::interpolate(const SpectrumRef& fhat, double alpha) const {
  const double xi = 2.0 * std::numbers::pi * alpha / period_;
  double sum = fhat[0].real() + fhat[n_ / 2].real() * std::cos(0.5 * n_ * xi);
  const std::complex<double> step = std::polar(1.0, xi);
  std::complex<double> e = step;
  for (int k = 1; k < n_ / 2; ++k, e *= step) sum += 2.0 * (fhat[k] * e).real();
  return sum;
}

Eigen::ArrayXd SpectralGrid::interpolate_columns(const Eigen::Ref<const Eigen::ArrayXXcd>& fhat, double alpha) const {
  const double xi = 2.0 * std::numbers::pi * alpha / period_;
  const int half = n_ / 2;
  // The phases e^{i k xi} once (the recurrence of interpolate), then one dot product per field.
  // (Real arithmetic: std::complex's operator* checks for NaNs through a library call.)
  Eigen::ArrayXd cs(half), sn(half);
  const double c1 = std::cos(xi), s1 = std::sin(xi);
  double c = c1, s = s1;
  for (int k = 1; k < half; ++k) {
    cs[k] = c, sn[k] = s;
    const double next = c * c1 - s * s1;
    s = s * c1 + c * s1;
    c = next;
  }
  Eigen::ArrayXd sum(fhat.cols());
  for (Eigen::Index c = 0; c < fhat.cols(); ++c) {
    const std::complex<double>* f = fhat.data() + c * fhat.outerStride();
    double acc = 0.0;
    for (int k = 1; k < half; ++k) acc += f[k].real() * cs[k] - f[k].imag() * sn[k];
    sum[c] = f[0].real() + f[half].real() * std::cos(0.5 * n_ * xi) + 2.0 * acc;
  }
  return sum;
}

double SpectralGrid::interpolate_derivative(const SpectrumRef& fhat, double alpha) const {
  const double xi = 2.0 * std::numbers::pi * alpha / period_;
  double sum = 0.0;
  const std::complex<double> step = std::polar(1.0, xi);
  std::complex<double> e = step;
  for (int k = 1; k < n_ / 2; ++k, e *= step)
    sum += 2.0 * (std::complex<double>(0.0, wavenumber(k)) * fhat[k] * e).real();
  return sum;
}

void Filter::apply(Eigen::Ref<Eigen::ArrayXcd> fhat, int n, double h) const {
  switch (kind) {
    case FilterKind::none:
      return;
    case FilterKind::krasny:
      for (Eigen::Index k = 1; k < fhat.size(); ++k)
        if (std::abs(fhat[k]) < threshold) fhat[k] = 0.0;
      return;
    case FilterKind::exponential: {
      const double s = step > 0.0 && h > 0.0 ? strength * (h / step) : strength;
      for (Eigen::Index k = 1; k < fhat.size(); ++k)
        fhat[k] *= std::exp(-s * std::pow(2.0 * static_cast<double>(k) / n, order));
      return;
    }
  }
}

double Filter::rate(int k, int n) const { return strength * std::pow(2.0 * static_cast<double>(k) / n, order) / step; }

std::string Filter::describe() const {
  switch (kind) {
    case FilterKind::none:
      return "none";
    case FilterKind::krasny:
      return fmt::format("krasny (|fhat_k| < {:g} zeroed)", threshold);
    case FilterKind::exponential:
      return step > 0.0
                 ? fmt::format("exponential rho(k) = exp(-{:g} (2|k|/N)^{}) per time {:g}", strength, order, step)
                 : fmt::format("exponential rho(k) = exp(-{:g} (2|k|/N)^{})", strength, order);
  }
  return "none";
}

double tail_fraction(const SpectrumRef& fhat) {
  const Eigen::Index m = fhat.size();
  const Eigen::Index start = (3 * (m - 1)) / 4;  // k > 3N/8
  // Measured against the whole amplitude (mean included), with a floor so that a field that is
  // zero up to round-off (kappa2 of a planar curve) does not count as all tail.
  const double total = fhat.abs2().sum() + 1e-20;
  return std::sqrt(fhat.tail(m - start).abs2().sum() / total);
}

}  // namespace strand
