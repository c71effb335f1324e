// Curves given by formulas, their equal-arclength reparametrisation, and Cartesian geometry
// (curvature, length, area) computed directly from points, independent of the kappa-L frame.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/io/curve_keys.hpp"
#include "strand/io/formula.hpp"
#include "strand/spectral/grid.hpp"

namespace strand {

class Config;

// A curve given by M points X(a_j), a_j = j P / M, equally spaced in its parameter a (not
// necessarily in arclength): the trigonometric interpolant of its periodic part
// X(a) - shift a / P (mode M/2 as a cosine), so that X passes through every point.
class STRAND_API SampledCurve {
 public:
  // points: d x M, M even and >= 4.
  SampledCurve(const Eigen::MatrixXd& points, double period, const Eigen::VectorXd& shift);
  ~SampledCurve();
  int dimension() const { return static_cast<int>(spectra_.size()); }
  int size() const { return grid_->size(); }  // M
  Eigen::VectorXd operator()(double a) const;

 private:
  std::unique_ptr<SpectralGrid> grid_;
  std::vector<Spectrum> spectra_;  // of each coordinate's periodic part
  Eigen::VectorXd shift_;
};

// A curve X(a), a in [0, P), closed (shift = 0) or periodic with X(a + P) = X(a) + shift, given
// by formulas or by points (read_curve builds either; equal_arclength treats them alike).
struct STRAND_API CurveFormula {
  std::vector<Formula> coordinates;             // 2 or 3 formulas, or none when `samples` is set
  std::shared_ptr<const SampledCurve> samples;  // the curve's points
  double period = 1.0;
  Eigen::VectorXd shift;  // zero vector for a closed curve
  bool closed() const { return shift.norm() == 0.0; }
  int dimension() const;
  Eigen::VectorXd operator()(double a) const;
};

// Reads one curve's x, y (z) or points, and shift, from a table of curve_tables(); its period is
// curve_period. Points that are not a whole number of d-vectors, or an odd number of them, are
// an InputError.
STRAND_API CurveFormula read_curve(const Config& config, int dimension, const std::string& table = "curve");
// The initial curve of a one-curve model: [curve] or a single [[filament]] (more is an InputError).
STRAND_API CurveFormula read_one_curve(const Config& config, int dimension);

struct EqualArclengthCurve {
  Eigen::MatrixXd points;     // d x N, at alpha_j = j P / N
  double length = 0.0;        // of one period
  Eigen::ArrayXd parameter;   // the original parameter a_j of each point
  Eigen::ArrayXd dparameter;  // d a / d alpha at each point (transforms densities per d alpha)
  // dX/da, d2X/da2, d3X/da3 at each point (with respect to the original parameter), from the
  // finely sampled formula: geometric quantities (curvature, torsion) evaluated from these are
  // exact pointwise, even where N points would under-resolve the curve.
  std::array<Eigen::MatrixXd, 3> derivatives;
};

// Points at equal arclength spacing, found by Newton iteration on the arclength function of
// a finely sampled (spectrally interpolated) speed |X_a|; accurate to ~1e-13 for analytic X.
STRAND_API EqualArclengthCurve equal_arclength(const CurveFormula& curve, int n);
// The bytes equal_arclength holds at its peak for a d-dimensional curve on n points (its fine
// grid of >= 4 n nodes: samples, derivatives, interpolation tables, FFT buffers; the result).
STRAND_API std::size_t equal_arclength_bytes(int dimension, int n);

// Periodic part X(alpha) - shift alpha / P of points sampled at alpha_j = j P / N (d x N).
STRAND_API Eigen::MatrixXd periodic_part(const Eigen::MatrixXd& points, const Eigen::VectorXd& shift);

// Derivatives of sampled points (d x N) with respect to alpha, spectrally, respecting shift.
STRAND_API Eigen::MatrixXd curve_derivative(const SpectralGrid& grid, const Eigen::MatrixXd& points,
                                            const Eigen::VectorXd& shift, int order);

// Signed curvature (x_a y_aa - x_aa y_a) / s_a^3 of a plane curve, computed from its points.
STRAND_API Eigen::ArrayXd plane_curvature(const SpectralGrid& grid, const Eigen::MatrixXd& points,
                                          const Eigen::VectorXd& shift);
// Length of one period, by spectral quadrature of |X_alpha|.
STRAND_API double curve_length(const SpectralGrid& grid, const Eigen::MatrixXd& points, const Eigen::VectorXd& shift);
// Signed area (1/2) \oint (x y_a - y x_a) d alpha of a closed plane curve (> 0 counter-clockwise).
STRAND_API double plane_area(const SpectralGrid& grid, const Eigen::MatrixXd& points);

}  // namespace strand
