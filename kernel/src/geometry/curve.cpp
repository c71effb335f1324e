#include "strand/geometry/curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>

#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/io/curve_keys.hpp"

namespace strand {

SampledCurve::SampledCurve(const Eigen::MatrixXd& points, double period, const Eigen::VectorXd& shift)
    : grid_(std::make_unique<SpectralGrid>(static_cast<int>(points.cols()), period)), shift_(shift) {
  const Eigen::MatrixXd y = periodic_part(points, shift);
  for (Eigen::Index d = 0; d < points.rows(); ++d) spectra_.push_back(grid_->forward(y.row(d).transpose().array()));
}
SampledCurve::~SampledCurve() = default;

Eigen::VectorXd SampledCurve::operator()(double a) const {
  Eigen::VectorXd x = shift_ * (a / grid_->period());
  for (int d = 0; d < dimension(); ++d) x[d] += grid_->interpolate(spectra_[static_cast<std::size_t>(d)], a);
  return x;
}

int CurveFormula::dimension() const { return samples ? samples->dimension() : static_cast<int>(coordinates.size()); }

Eigen::VectorXd CurveFormula::operator()(double a) const {
  if (samples) return (*samples)(a);
  Eigen::VectorXd x(coordinates.size());
  for (std::size_t d = 0; d < coordinates.size(); ++d) x[static_cast<Eigen::Index>(d)] = coordinates[d](a);
  return x;
}

CurveFormula read_one_curve(const Config& config, int dimension) {
  require_curves(config, dimension);
  const std::vector<std::string> tables = curve_tables(config);
  if (tables.size() > 1)
    config.fail("filament.2.x",
                fmt::format("this model evolves one curve; {} [[filament]] tables given", tables.size()));
  return read_curve(config, dimension, tables.front());
}

namespace {
// The numbers of the points file `key` names: one point a line (d numbers separated by commas
// and/or blanks), blank lines and '#' comments skipped. A line that is not d numbers is an
// InputError at the file's line.
std::vector<double> read_points_file(const Config& config, const std::string& key, int dimension) {
  const std::string path = config.string(key);
  if (auto why = not_an_input_file(path)) config.fail(key, fmt::format("{} {}", path, *why));
  std::ifstream in(path);
  if (!in) config.fail(key, fmt::format("cannot read {}", path));
  std::vector<double> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::string text = line.substr(0, line.find('#'));
    std::replace(text.begin(), text.end(), ',', ' ');
    std::vector<double> values;
    const char* p = text.data();
    const char* end = p + text.size();
    bool bad = false;
    for (;;) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p == end) break;
      double x = 0.0;
      const auto [next, ec] = std::from_chars(p, end, x);
      if (ec != std::errc() || (next < end && !std::isspace(static_cast<unsigned char>(*next))) || !std::isfinite(x)) {
        bad = true;
        break;
      }
      values.push_back(x);
      p = next;
    }
    if (values.empty() && !bad) continue;
    if (bad || values.size() != static_cast<std::size_t>(dimension))
      throw InputError(fmt::format("{}:{}: '{}': expected {} finite numbers ({}) for {} ({})", path, number, line,
                                   dimension, dimension == 3 ? "x, y, z" : "x, y", Config::shown(key),
                                   config.where(key)));
    out.insert(out.end(), values.begin(), values.end());
  }
  return out;
}

// The points of key (x0, y0, (z0,) x1, ...), or of the text file key names, as a d x M matrix.
Eigen::MatrixXd points_of(const Config& config, const std::string& key, int dimension, const Eigen::VectorXd& shift) {
  const std::vector<double> v = key.ends_with(".file") ? read_points_file(config, key, dimension) : config.reals(key);
  const auto d = static_cast<std::size_t>(dimension);
  if (v.size() < 4 * d) config.fail(key, fmt::format("{} points: a curve needs at least 4", v.size() / d));
  if (v.size() % d != 0)
    config.fail(key, fmt::format("{} values are not a whole number of {}-D points", v.size(), dimension));
  const auto m = static_cast<Eigen::Index>(v.size() / d);
  if (m % 2 != 0) config.fail(key, fmt::format("{} points: the number of points must be even", m));
  // The same checks as a formula's: a curve is bad input whatever its form.
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      config.fail(key, fmt::format("point {} has coordinate {}: every coordinate must be finite", i / d + 1, v[i]));
  const Eigen::MatrixXd points = Eigen::Map<const Eigen::MatrixXd>(v.data(), dimension, m);
  if ((points.colwise() - points.col(0)).cwiseAbs().maxCoeff() == 0.0 && shift.norm() == 0.0)
    config.fail(key,
                fmt::format("the curve has length 0: all {} points are ({:.6g})", m, fmt::join(points.col(0), ", ")));
  return points;
}
}  // namespace

CurveFormula read_curve(const Config& config, int dimension, const std::string& table) {
  CurveFormula c;
  const char* axes[] = {"x", "y", "z"};
  c.period = curve_period(config);
  c.shift = Eigen::VectorXd::Zero(dimension);
  if (config.has(table + ".shift")) {
    const auto s = config.reals(table + ".shift");
    for (int d = 0; d < dimension; ++d) c.shift[d] = s[static_cast<std::size_t>(d)];
  }
  for (const char* form : {".points", ".file"}) {
    if (!config.has(table + form)) continue;
    // The interpolant repeats with the shift by construction: nothing to check.
    c.samples =
        std::make_shared<const SampledCurve>(points_of(config, table + form, dimension, c.shift), c.period, c.shift);
    return c;
  }
  for (int d = 0; d < dimension; ++d) c.coordinates.emplace_back(config, fmt::format("{}.{}", table, axes[d]));
  // A curve that does not close (or does not repeat with its shift) is a config error, not a
  // numerical surprise later.
  const Eigen::VectorXd gap = c(c.period) - c(0.0) - c.shift;
  const double scale = std::max(1.0, c(0.0).norm());
  Eigen::Index worst = 0;  // the coordinate that fails to close the most is the one named
  gap.cwiseAbs().maxCoeff(&worst);
  if (gap.norm() > 1e-8 * scale)
    config.fail(fmt::format("{}.{}", table, axes[worst]),
                fmt::format("X(period) - X(0) = ({:.6g}) differs from the shift by {:.3g}; the curve must "
                            "close, or repeat with {}",
                            fmt::join(c(c.period) - c(0.0), ", "), gap.norm(), Config::shown(table + ".shift")));
  // A curve that is one point (x = "0*a", ...) has no arclength to parametrise by.
  if (c.shift.norm() == 0.0) {
    const Eigen::VectorXd x0 = c(0.0);
    double spread = 0.0;
    for (int j = 1; j < 1024; ++j) spread = std::max(spread, (c(c.period * j / 1024.0) - x0).norm());
    if (spread == 0.0)
      config.fail(table + ".x",
                  fmt::format("the curve has length 0: X(a) = ({:.6g}) at every a sampled", fmt::join(x0, ", ")));
  }
  return c;
}

Eigen::MatrixXd periodic_part(const Eigen::MatrixXd& points, const Eigen::VectorXd& shift) {
  const Eigen::Index n = points.cols();
  Eigen::MatrixXd out = points;
  for (Eigen::Index j = 0; j < n; ++j) out.col(j) -= shift * (static_cast<double>(j) / n);  // alpha_j / P = j / N
  return out;
}

Eigen::MatrixXd curve_derivative(const SpectralGrid& grid, const Eigen::MatrixXd& points, const Eigen::VectorXd& shift,
                                 int order) {
  const Eigen::MatrixXd y = periodic_part(points, shift);
  Eigen::MatrixXd out(points.rows(), points.cols());
  for (Eigen::Index d = 0; d < points.rows(); ++d) {
    const Eigen::ArrayXd row = y.row(d).transpose().array();
    out.row(d) = grid.derivative(row, order).matrix().transpose();
    if (order == 1) out.row(d).array() += shift[d] / grid.period();
  }
  return out;
}

namespace {
// Values at any a of periodic functions known at the m nodes of a grid (one column each), by
// barycentric Lagrange interpolation on the 16 nodes around a: O(1) a point, where summing the
// trigonometric series is O(m). On equal_arclength's fine grid (m >= 4 N) a mode the N points
// can hold (|k| <= m / 8: 8 nodes a wavelength or more) is reproduced to ~1e-15 of its amplitude.
class LocalInterpolant {
 public:
  static constexpr int width = 16;
  LocalInterpolant(Eigen::ArrayXXd values, double period)
      : v_(std::move(values)), m_(static_cast<long>(v_.rows())), h_(period / static_cast<double>(m_)) {
    double binomial = 1.0;  // C(width - 1, i), the equispaced barycentric weights (-1)^i C(15, i)
    for (int i = 0; i < width; ++i) {
      w_[static_cast<std::size_t>(i)] = (i % 2 == 0 ? 1.0 : -1.0) * binomial;
      binomial = binomial * (width - 1 - i) / (i + 1);
    }
  }
  Eigen::ArrayXd operator()(double a) const {
    const double x = a / h_;
    const long base = static_cast<long>(std::floor(x)) - width / 2 + 1;
    const double t = x - static_cast<double>(base);  // in [7, 8): the middle of the stencil
    auto row = [&](int i) { return static_cast<Eigen::Index>(((base + i) % m_ + m_) % m_); };
    if (t == width / 2 - 1) return v_.row(row(width / 2 - 1)).transpose();
    std::array<double, width> c{};
    double sum = 0.0;
    for (int i = 0; i < width; ++i) sum += c[static_cast<std::size_t>(i)] = w_[static_cast<std::size_t>(i)] / (t - i);
    Eigen::ArrayXd out = Eigen::ArrayXd::Zero(v_.cols());
    for (int i = 0; i < width; ++i) out += c[static_cast<std::size_t>(i)] * v_.row(row(i)).transpose();
    return out / sum;
  }

 private:
  Eigen::ArrayXXd v_;
  long m_;
  double h_;
  std::array<double, width> w_{};
};

// Above this N the reparametrisation interpolates locally (O(N log N) in all); at and below it
// sums the trigonometric series at each point (O(N^2), 0.4 s at N = 4096), as every result
// computed before at these N was.
constexpr int direct_evaluation_up_to = 4096;
}  // namespace

namespace {
// The fine grid's size: a power of two, at least 4 n.
std::size_t fine_size(int n) {
  std::size_t m = 1024;
  while (m < 4 * static_cast<std::size_t>(n)) m *= 2;
  return m;
}
}  // namespace

std::size_t equal_arclength_bytes(int dimension, int n) {
  const auto d = static_cast<std::size_t>(dimension);
  // Per fine node: the node, the samples, X_a, the derivative being formed and its row, the
  // 1 + 3 d interpolated columns, the Newton table (2 columns and its spectra), speed,
  // antiderivative and arclength, the FFT plans' buffers (4); per point: the result.
  return sizeof(double) * (fine_size(n) * (14 + 6 * d) + static_cast<std::size_t>(n) * (2 + 4 * d));
}

EqualArclengthCurve equal_arclength(const CurveFormula& curve, int n) {
  const int dim = curve.dimension();
  const double period = curve.period;
  // A sampled curve's fine spectra are cut to its band below (the series, not the node values).
  const bool local = n > direct_evaluation_up_to && !curve.samples;
  const int m = static_cast<int>(fine_size(n));
  const SpectralGrid fine(m, period);
  const Eigen::ArrayXd a = fine.nodes();
  Eigen::MatrixXd pts(dim, m);
  for (int j = 0; j < m; ++j) {
    if (j % 65536 == 0) check_interrupt();
    pts.col(j) = curve(a[j]);
  }
  Eigen::MatrixXd xa = curve_derivative(fine, pts, curve.shift, 1);
  // Spectra (or, when local, node values) interpolated together: the arclength and the speed
  // (Newton), then the speed and the derivatives of orders 1..3 (columns 1 + (order - 1) dim + c)
  // at the point found.
  Eigen::ArrayXXcd newton_hat(fine.modes(), 2), point_hat(local ? 0 : fine.modes(), 1 + 3 * dim);
  Eigen::ArrayXXd point_values(local ? m : 0, 1 + 3 * dim);
  for (int order = 1; order <= 3; ++order) {
    check_interrupt();
    const Eigen::MatrixXd d = order == 1 ? xa : curve_derivative(fine, pts, curve.shift, order);
    for (int c = 0; c < dim; ++c) {
      const Eigen::ArrayXd row = d.row(c).transpose().array();
      if (local)
        point_values.col(1 + (order - 1) * dim + c) = row;
      else
        point_hat.col(1 + (order - 1) * dim + c) = fine.forward(row);
    }
  }
  if (curve.samples) {
    // A sampled curve has no modes above M/2: there the fine spectra hold only the round-off of
    // evaluating its interpolant, which the derivatives amplify by k^order (it made a circle's
    // curvature from 64 points wrong by 4e-11).
    const Eigen::Index band = curve.samples->size() / 2 + 1;
    if (point_hat.rows() > band) point_hat.bottomRows(point_hat.rows() - band).setZero();
    for (int c = 0; c < dim; ++c) xa.row(c) = fine.inverse(point_hat.col(1 + c)).matrix().transpose();
  }
  const Eigen::ArrayXd speed = xa.colwise().norm().transpose().array();
  const double mean_speed = speed.mean();
  const Field anti = fine.antiderivative(speed);
  newton_hat.col(0) = fine.forward(anti);
  newton_hat.col(1) = fine.forward(speed);
  std::optional<LocalInterpolant> newton_local, point_local;
  if (local) {
    Eigen::ArrayXXd newton_values(m, 2);
    newton_values << anti, speed;
    newton_local.emplace(std::move(newton_values), period);
    point_values.col(0) = speed;
    point_local.emplace(std::move(point_values), period);
  } else {
    point_hat.col(0) = newton_hat.col(1);
  }
  const double arc0 = fine.interpolate(newton_hat.col(0), 0.0);

  EqualArclengthCurve out;
  out.length = mean_speed * period;
  out.points.resize(dim, n);
  out.parameter.resize(n);
  out.dparameter.resize(n);
  for (auto& d : out.derivatives) d.resize(dim, n);
  // Arclength at the fine nodes brackets each target; Newton on the interpolant then
  // converges, with a bisection fallback should a step leave the bracket.
  Eigen::ArrayXd arc_nodes(m + 1);
  for (int i = 0; i < m; ++i) arc_nodes[i] = mean_speed * a[i] + anti[i];
  arc_nodes[m] = mean_speed * period;

  int i = 0;
  for (int j = 0; j < n; ++j) {
    if (j % 4096 == 0) check_interrupt();
    const double target = out.length * j / n;
    while (i < m - 1 && arc_nodes[i + 1] <= target) ++i;
    double lo = a[i], hi = (i + 1 < m) ? a[i + 1] : period;
    double aj = lo + (hi - lo) * (target - arc_nodes[i]) / (arc_nodes[i + 1] - arc_nodes[i]);
    for (int it = 0; it < 60; ++it) {
      // arclength - linear part, speed
      const Eigen::ArrayXd v = local ? (*newton_local)(aj) : fine.interpolate_columns(newton_hat, aj);
      const double r = mean_speed * aj + v[0] - arc0 - target;
      if (r > 0)
        hi = aj;
      else
        lo = aj;
      const double newton = -r / v[1];
      // Converged: stop here (a Newton step this small can land on the bracket's end, which
      // sent the search into ~40 bisections towards the point it had already found).
      if (std::abs(newton) < 1e-15 * period) break;
      double next = aj + newton;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const double step = next - aj;
      aj = next;
      if (std::abs(step) < 1e-15 * period) break;
    }
    out.parameter[j] = aj;
    out.points.col(j) = curve(aj);
    const Eigen::ArrayXd v = local ? (*point_local)(aj) : fine.interpolate_columns(point_hat, aj);
    out.dparameter[j] = (out.length / period) / v[0];
    for (int order = 0; order < 3; ++order)
      for (int c = 0; c < dim; ++c) out.derivatives[static_cast<std::size_t>(order)](c, j) = v[1 + order * dim + c];
  }
  return out;
}

Eigen::ArrayXd plane_curvature(const SpectralGrid& grid, const Eigen::MatrixXd& points, const Eigen::VectorXd& shift) {
  const Eigen::MatrixXd d1 = curve_derivative(grid, points, shift, 1);
  const Eigen::MatrixXd d2 = curve_derivative(grid, points, shift, 2);
  const Eigen::ArrayXd xa = d1.row(0).transpose().array(), ya = d1.row(1).transpose().array();
  const Eigen::ArrayXd xaa = d2.row(0).transpose().array(), yaa = d2.row(1).transpose().array();
  return (xa * yaa - xaa * ya) / (xa * xa + ya * ya).pow(1.5);
}

double curve_length(const SpectralGrid& grid, const Eigen::MatrixXd& points, const Eigen::VectorXd& shift) {
  return curve_derivative(grid, points, shift, 1).colwise().norm().mean() * grid.period();
}

double plane_area(const SpectralGrid& grid, const Eigen::MatrixXd& points) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(points.rows());
  const Eigen::MatrixXd d1 = curve_derivative(grid, points, zero, 1);
  const Eigen::ArrayXd integrand =
      points.row(0).array() * d1.row(1).array() - points.row(1).array() * d1.row(0).array();
  return 0.5 * integrand.mean() * grid.period();
}

}  // namespace strand
