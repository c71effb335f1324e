#include "strand/forces/interaction.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace strand::interaction {

namespace {

// The points of filament b for indices -N .. 2N - 1 (X(alpha_m) with m wrapped into the period
// and the shift added), so a stencil near either end of the period reads them directly.
class Extended {
 public:
  Extended(const Eigen::Matrix3Xd& b, const Eigen::Vector3d& shift) : n_(b.cols()), points_(3, 3 * b.cols()) {
    for (long w = 0; w < 3; ++w) points_.middleCols(w * n_, n_) = b.colwise() + static_cast<double>(w - 1) * shift;
    shift_ = shift;
  }
  Eigen::Vector3d operator()(long m) const {
    if (m >= -n_ && m < 2 * n_) return points_.col(m + n_);
    const long wraps = m >= 0 ? m / n_ : -((-m + n_ - 1) / n_);  // far off: wrap by hand
    return points_.col(m - wraps * n_ + n_) + static_cast<double>(wraps) * shift_;
  }

 private:
  long n_;
  Eigen::Matrix3Xd points_;
  Eigen::Vector3d shift_;
};

// The degree-9 Lagrange interpolant through the nodes m - 4 .. m + 5 at m + u (barycentric form
// for equispaced nodes, weights (-1)^k C(9, k)). On a filament resolved by its N Fourier modes
// its error is (h / scale)^10: far below the spectral reconstruction's at the grids we run.
class LocalInterpolant {
 public:
  static constexpr int points = 10, left = 4;
  LocalInterpolant(const Extended& b, long m) {
    for (int k = 0; k < points; ++k) node_[k] = b(m - left + k);
  }
  Eigen::Vector3d operator()(double u) const {
    Eigen::Vector3d num = Eigen::Vector3d::Zero();
    double den = 0.0;
    for (int k = 0; k < points; ++k) {
      const double d = u - (k - left);
      if (d == 0.0) return node_[k];
      num += (weight[k] / d) * node_[k];
      den += weight[k] / d;
    }
    return num / den;
  }
  double height(double u) const {
    double num = 0.0, den = 0.0;
    for (int k = 0; k < points; ++k) {
      const double d = u - (k - left);
      if (d == 0.0) return node_[k].z();
      num += (weight[k] / d) * node_[k].z();
      den += weight[k] / d;
    }
    return num / den;
  }

 private:
  static constexpr std::array<double, points> weight{1, -9, 36, -84, 126, -126, 84, -36, 9, -1};
  std::array<Eigen::Vector3d, points> node_;
};

}  // namespace

Eigen::Matrix3Xd partner_at_height(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b,
                                   const Eigen::Vector3d& shift_b) {
  const long n = b.cols();
  const double s = shift_b.z() > 0.0 ? 1.0 : -1.0;  // z increases (s = 1) or decreases along b
  const double pz = std::abs(shift_b.z());
  const Extended points(b, shift_b);
  auto height = [&](long m) { return s * points(m).z(); };
  Eigen::Matrix3Xd out(3, a.cols());
  long m = 0;
  for (Eigen::Index i = 0; i < a.cols(); ++i) {
    const double target = s * a(2, i);
    // The bracket height(m) <= target < height(m + 1): from a whole-period estimate at the first
    // node, then by steps (the targets rise by about P_z / N per node).
    if (i == 0) m = static_cast<long>(std::floor((target - height(0)) / pz)) * n;
    while (height(m + 1) <= target) ++m;
    while (height(m) > target) --m;
    const LocalInterpolant p(points, m);
    // Chord iteration (Newton with the bracket's slope, which the barycentric derivative cannot
    // give stably next to a node): z is nearly linear over a cell, so each step gains about
    // log10(1 / (h z_aa / z_a)) digits.
    const double h0 = height(m), h1 = height(m + 1);
    double u = (target - h0) / (h1 - h0);
    for (int it = 0; it < 30; ++it) {
      const double step = (s * p.height(u) - target) / (h1 - h0);
      u = std::clamp(u - step, 0.0, 1.0);
      if (std::abs(step) < 1e-12) break;  // a position error ~ 1e-12 h |X_alpha|: round-off
    }
    const Eigen::Vector3d x = p(u);
    out.col(i) = x;
  }
  return out;
}

Induced induced_velocity(const std::vector<FilamentPoints>& filaments, const Interaction& law) {
  Induced r;
  r.closest.distance = std::numeric_limits<double>::infinity();
  for (const FilamentPoints& f : filaments) r.velocity.push_back(Eigen::Matrix3Xd::Zero(3, f.points->cols()));
  for (std::size_t i = 0; i < filaments.size(); ++i) {
    const Eigen::Matrix3Xd& xi = *filaments[i].points;
    for (std::size_t j = 0; j < filaments.size(); ++j) {
      if (j == i) continue;
      const Eigen::Matrix3Xd partner = law.partner == Partner::z
                                           ? partner_at_height(xi, *filaments[j].points, filaments[j].shift)
                                           : *filaments[j].points;
      const double gamma = filaments[j].circulation;
      for (Eigen::Index k = 0; k < xi.cols(); ++k) {
        const Eigen::Vector3d d = xi.col(k) - partner.col(k);
        double d2 = d.x() * d.x() + d.y() * d.y();
        if (law.distance == Distance::three_d) d2 += d.z() * d.z();
        // 2 Gamma_j t0 x d / D^2, t0 x d = (-d_y, d_x, 0).
        r.velocity[i](0, k) -= 2.0 * gamma * d.y() / d2;
        r.velocity[i](1, k) += 2.0 * gamma * d.x() / d2;
        const double distance = std::sqrt(d2);
        if (distance < r.closest.distance)
          r.closest = {distance, static_cast<int>(i), static_cast<int>(j), static_cast<int>(k), xi(2, k)};
      }
    }
  }
  return r;
}

}  // namespace strand::interaction

namespace strand {

void FilamentInteraction::declare(ConfigSpec& spec) const {
  spec.add("model.partner", ValueType::string, std::string("alpha"),
           "partner point of the interaction on the other filament: alpha (same label alpha) or z (same height z; "
           "z-periodic filaments that are graphs over z)")
      .one_of({"alpha", "z"});
  spec.add("model.distance", ValueType::string, std::string("3d"),
           "distance D in the interaction 2 Gamma_j t0 x (X_i - X_j*) / D^2: planar (in the plane normal to t0) "
           "or 3d (|X_i - X_j*|; the same as planar for partner = \"z\")")
      .one_of({"planar", "3d"});
}

void FilamentInteraction::configure(const Config& config) {
  law_.partner = config.string("model.partner") == "z" ? interaction::Partner::z : interaction::Partner::alpha;
  law_.distance =
      config.string("model.distance") == "3d" ? interaction::Distance::three_d : interaction::Distance::planar;
  filaments_ = std::max<std::size_t>(config.count("filament"), 1);
}

void FilamentInteraction::declare_diagnostics(DiagnosticTable& table) {
  if (!active()) return;
  distance_ =
      table.add(Diagnostic("min_distance", Role::accuracy).means("closest distance between two filaments", "length"));
  height_ = table.add(Diagnostic("min_distance_z").means("height z of the closest pair", "length"));
  first_ = table.add(Diagnostic("min_distance_i").means("first filament of the closest pair"));
  second_ = table.add(Diagnostic("min_distance_j").means("second filament of the closest pair"));
}

void FilamentInteraction::measure(const interaction::Separation& closest, Measurement& m) const {
  if (!active()) return;
  m.set(distance_, closest.distance);
  m.set(height_, closest.z);
  m.set(first_, closest.i + 1.0);
  m.set(second_, closest.j + 1.0);
}

}  // namespace strand
