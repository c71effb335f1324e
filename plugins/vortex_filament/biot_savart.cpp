#include "biot_savart.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "treecode.hpp"

namespace strand::vortex_filament {

namespace {

constexpr double pi = std::numbers::pi;

// t x d / |d|^3: the Biot-Savart kernel per unit alpha of a source with tangent t = X_alpha at
// d = X_target - X_source.
Eigen::Vector3d kernel(const Eigen::Vector3d& t, const Eigen::Vector3d& d) {
  const double r2 = d.squaredNorm();
  return t.cross(d) / (r2 * std::sqrt(r2));
}

// d/dn of kernel(t, r - n S): the first Euler-Maclaurin correction of the image tail (BS5).
Eigen::Vector3d kernel_dn(const Eigen::Vector3d& t, const Eigen::Vector3d& d, const Eigen::Vector3d& shift) {
  const double r2 = d.squaredNorm(), r3 = r2 * std::sqrt(r2);
  return -t.cross(shift) / r3 + 3.0 * d.dot(shift) * t.cross(d) / (r3 * r2);
}

// Sum over the periodic images n of kernel(t, r - n S) (one term for a closed filament): |n| <=
// images directly, the rest as int dn by the midpoint rule with its f' / 24 correction (BS5):
//   int_{M+1/2}^inf = (1/l)[t x rho / (R0 (R0 + u0)) - t x e / R0],  u0 = (M + 1/2) l - r.e,
//   int_-inf^{-M-1/2} = (1/l)[t x rho / (R1 (R1 + u1)) + t x e / R1],  u1 = (M + 1/2) l + r.e,
// e = S / l, l = |S|, rho = r - (r.e) e, R = sqrt(rho^2 + u^2).
// With primary = false the n = 0 term is left out (the target's own node).
Eigen::Vector3d image_sum(const Eigen::Vector3d& t, const Eigen::Vector3d& r, const Eigen::Vector3d& shift, int images,
                          bool primary = true) {
  if (shift.squaredNorm() == 0.0) return kernel(t, r);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int n = -images; n <= images; ++n)
    if (n != 0 || primary) sum += kernel(t, r - n * shift);
  const double l = shift.norm(), m = images + 0.5;
  const Eigen::Vector3d e = shift / l;
  const double rz = r.dot(e);
  const Eigen::Vector3d rho = r - rz * e;
  const double rho2 = rho.squaredNorm();
  const double u0 = m * l - rz, u1 = m * l + rz;
  const double r0 = std::sqrt(rho2 + u0 * u0), r1 = std::sqrt(rho2 + u1 * u1);
  const Eigen::Vector3d tr = t.cross(rho), te = t.cross(e);
  sum += (tr / (r0 * (r0 + u0)) - te / r0 + tr / (r1 * (r1 + u1)) + te / r1) / l;
  sum += (kernel_dn(t, r - m * shift, shift) - kernel_dn(t, r + m * shift, shift)) / 24.0;
  return sum;
}

// The representative of source node j nearest target node i along a periodic filament (node
// j - N or j + N when j is more than half a period away), as a multiple of the shift.
int representative(int i, int j, int n) {
  if (j - i > n / 2) return -1;
  if (i - j > n / 2) return 1;
  return 0;
}

// A C-infinity step: 1 for distance <= inner, 0 for distance >= inner + width.
double smooth_step(double distance, double inner, double width) {
  const double x = (distance - inner) / width;
  if (x <= 0.0) return 1.0;
  if (x >= 1.0) return 0.0;
  const double f = std::exp(-1.0 / x), g = std::exp(-1.0 / (1.0 - x));
  return g / (f + g);
}

// The window chi of (BS4): 1 for |m| <= N/8, 0 for |m| >= 3N/8.
double window(int m, int n) { return smooth_step(std::min(m, n - m), n / 8.0, n / 4.0); }

// Per target node of every filament: the closest other point offered (under the rule of
// Closest, checked by the caller), reduced in a fixed order by closest().
class Nearest {
 public:
  Nearest(int count, int n)
      : distance_(static_cast<std::size_t>(count),
                  Eigen::ArrayXd::Constant(n, std::numeric_limits<double>::infinity())),
        partner_(static_cast<std::size_t>(count), Eigen::ArrayXi::Constant(n, -1)),
        where_(static_cast<std::size_t>(count), Eigen::Matrix3Xd::Zero(3, n)) {}
  // Source filament b at r = X_target - X_source, |r|^2 = r2, for target i of filament a.
  void offer(int a, int i, double r2, int b, const Eigen::Vector3d& x, const Eigen::Vector3d& r) {
    double& d = distance_[static_cast<std::size_t>(a)][i];
    if (r2 >= d * d) return;
    d = std::sqrt(r2);  // squared distances: the square root only for a new closest pair
    partner_[static_cast<std::size_t>(a)][i] = b;
    where_[static_cast<std::size_t>(a)].col(i) = x - 0.5 * r;
  }
  Closest closest() const {
    Closest c;
    for (std::size_t a = 0; a < distance_.size(); ++a)
      for (Eigen::Index i = 0; i < distance_[a].size(); ++i)
        if (distance_[a][i] < c.distance) {
          c.distance = distance_[a][i];
          c.i = static_cast<int>(a);
          c.j = partner_[a][i];
          c.where = where_[a].col(i);
        }
    return c;
  }

 private:
  std::vector<Eigen::ArrayXd> distance_;
  std::vector<Eigen::ArrayXi> partner_;
  std::vector<Eigen::Matrix3Xd> where_;
};

}  // namespace

BiotSavart::BiotSavart(int n, double period, Core core, int images, Summation summation)
    : n_(n),
      period_(period),
      core_(core),
      images_(images),
      w_(n),
      chord_(n),
      window_(n),
      weighted_(n),
      summation_(summation) {
  // H_k = sum_{l <= k} 1 / (2l - 1): the finite part of int cos(k theta) / |sin(theta / 2)| is
  // 4 ln(4 / eps) - 8 H_k (README.md, (BS2)).
  Eigen::ArrayXd h(n / 2 + 1);
  h[0] = 0.0;
  for (int k = 1; k <= n / 2; ++k) h[k] = h[k - 1] + 1.0 / (2.0 * k - 1.0);
  for (int m = 0; m < n; ++m) {
    double s = h[0];
    for (int k = 1; k < n / 2; ++k) s += 2.0 * h[k] * std::cos(2.0 * pi * k * m / n);
    s += h[n / 2] * std::cos(pi * m);
    w_[m] = s / n;
    chord_[m] = (period / pi) * std::abs(std::sin(pi * m / n));
    window_[m] = window(m, n);
    weighted_[m] = w_[m] * chord_[m];
  }
  // The band (at most half the filament: the window then is (BS4)'s).
  summation_.band = std::min(summation_.band, n / 2);
  band_window_.resize(summation_.band);
  for (int m = 0; m < summation_.band; ++m)
    band_window_[m] = smooth_step(m, summation_.band / 4.0, summation_.band / 2.0);
}

Induced BiotSavart::velocity(const std::vector<FilamentCurve>& filaments, double near) const {
  return summation_.tree ? tree_velocity(filaments, near) : direct_velocity(filaments);
}

Induced BiotSavart::direct_velocity(const std::vector<FilamentCurve>& filaments) const {
  const int n = n_, count = static_cast<int>(filaments.size());
  const double dalpha = period_ / n;
  Induced out;
  Nearest nearest(count, n);
  for (int a = 0; a < count; ++a) {
    const FilamentCurve& fa = filaments[static_cast<std::size_t>(a)];
    const Eigen::Matrix3Xd& xa = *fa.points;
    Eigen::Matrix3Xd v(3, n);
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d x = xa.col(i);
      Eigen::Vector3d vi = Eigen::Vector3d::Zero();
      for (int b = 0; b < count; ++b) {
        const FilamentCurve& fb = filaments[static_cast<std::size_t>(b)];
        const Eigen::Matrix3Xd& xb = *fb.points;
        const Eigen::Matrix3Xd& tb = *fb.xa;
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        if (b == a) {
          // (BS3): the finite part by the product rule, G_ij = d(j - i) K_ij, G_ii = kappaB_i / 2.
          const Eigen::Vector3d kb = fa.kb->col(i);
          const double speed = fa.xa->col(i).norm();
          const bool periodic = fb.shift.squaredNorm() != 0.0;
          sum += w_[0] * 0.5 * kb;
          // The images of the target's own node (n != 0): the trapezoidal rule's j = i term.
          Eigen::Vector3d smooth = Eigen::Vector3d::Zero();
          if (periodic) smooth += image_sum(tb.col(i), Eigen::Vector3d::Zero(), fb.shift, images_, false);
          for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const int m = j > i ? j - i : j - i + n;
            const int o = representative(i, j, n);
            const Eigen::Vector3d r = x - (xb.col(j) + o * fb.shift);
            const double r2 = r.squaredNorm();
            if (periodic) {
              // (BS4): the primary point by the product rule within the window chi, the images and
              // the primary outside it by the trapezoidal rule (both smooth and periodic).
              const Eigen::Vector3d primary = kernel(tb.col(j), r);
              sum += weighted_[m] * window_[m] * primary;
              smooth += image_sum(tb.col(j), r, fb.shift, images_) - window_[m] * primary;
            } else {
              sum += (weighted_[m] / (r2 * std::sqrt(r2))) * tb.col(j).cross(r);
            }
            const double near = 0.5 * speed * std::min(m, n - m) * dalpha;
            if (r2 < near * near) nearest.offer(a, i, r2, b, x, r);
          }
          vi += fb.circulation / (4.0 * pi) *
                (kb * (std::log(4.0 * period_ * speed / (pi * core_.radius)) - core_.parameter) - 4.0 * sum +
                 dalpha * smooth);
        } else {
          const double ls = fb.shift.squaredNorm();
          for (int j = 0; j < n; ++j) {
            const Eigen::Vector3d r0 = x - xb.col(j);
            sum += image_sum(tb.col(j), r0, fb.shift, images_);
            // The nearest image in the shift's direction and its neighbours.
            const int c = ls == 0.0 ? 0 : static_cast<int>(std::lround(r0.dot(fb.shift) / ls));
            for (int k = c - (ls == 0.0 ? 0 : 1); k <= c + (ls == 0.0 ? 0 : 1); ++k) {
              const Eigen::Vector3d r = r0 - k * fb.shift;
              nearest.offer(a, i, r.squaredNorm(), b, x, r);
            }
          }
          vi += fb.circulation / (4.0 * pi) * dalpha * sum;
        }
      }
      v.col(i) = vi;
    }
    out.velocity.push_back(std::move(v));
  }
  out.closest = nearest.closest();
  return out;
}

Induced BiotSavart::tree_velocity(const std::vector<FilamentCurve>& filaments, double near) const {
  const int n = n_, count = static_cast<int>(filaments.size()), band = summation_.band;
  const double dalpha = period_ / n;
  // Every point of every filament a source of charge Gamma dalpha X_alpha (the trapezoidal rule).
  Eigen::Matrix3Xd sources(3, count * n), charges(3, count * n);
  for (int b = 0; b < count; ++b) {
    const FilamentCurve& fb = filaments[static_cast<std::size_t>(b)];
    if (fb.shift.squaredNorm() != 0.0)
      throw std::invalid_argument("the tree summation sums closed filaments only (no periodic images)");
    sources.middleCols(b * n, n) = *fb.points;
    charges.middleCols(b * n, n) = (fb.circulation * dalpha) * *fb.xa;
  }
  Treecode tree(summation_.order, summation_.theta);
  tree.build(sources, charges);
  // The band's points, within band spacings of their target, summed directly: each is ~ 1 / h
  // alone (their sum is not: the kernel's singularity is 1 / |sigma|), so expanding them would
  // lose the expansion's relative error times 1 / h.
  double spacing = 0.0;
  for (const FilamentCurve& f : filaments) spacing = std::max(spacing, f.xa->colwise().norm().maxCoeff() * dalpha);
  near = std::max(near, band * spacing);
  Induced out;
  Nearest nearest(count, n);
  for (int a = 0; a < count; ++a) {
    const FilamentCurve& fa = filaments[static_cast<std::size_t>(a)];
    const Eigen::Matrix3Xd &xa = *fa.points, &ta = *fa.xa;
    Eigen::Matrix3Xd v(3, n);
#pragma omp parallel for schedule(dynamic, 64)
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d x = xa.col(i), kb = fa.kb->col(i);
      const double speed = ta.col(i).norm();
      // The closest pair under the rule of Closest (two parts of one filament: a chord under half
      // their arclength), among the pairs summed directly.
      auto near_pair = [&](int source, const Eigen::Vector3d& r) {
        const int b = source / n, j = source % n;
        const double r2 = r.squaredNorm();
        if (b == a) {
          const double along = 0.5 * speed * std::min(std::abs(j - i), n - std::abs(j - i)) * dalpha;
          if (r2 >= along * along) return;
        }
        nearest.offer(a, i, r2, b, x, r);
      };
      Eigen::Vector3d vi = tree.velocity(x, a * n + i, near, near_pair) / (4.0 * pi);
      // (BS9): the product rule on chi K within the band, less the trapezoidal rule's chi K
      // (the tree summed every point's K), G_ii = kappaB_i / 2.
      Eigen::Vector3d product = w_[0] * 0.5 * kb, trapezoidal = Eigen::Vector3d::Zero();
      for (int m = 1 - band; m < band; ++m) {
        if (m == 0) continue;
        const int j = (i + m + n) % n, mm = (m + n) % n;
        const Eigen::Vector3d r = x - xa.col(j);
        const Eigen::Vector3d k = band_window_[std::abs(m)] * kernel(ta.col(j), r);
        product += weighted_[mm] * k;
        trapezoidal += k;
        near_pair(a * n + j, r);
      }
      vi += fa.circulation / (4.0 * pi) *
            (kb * (std::log(4.0 * period_ * speed / (pi * core_.radius)) - core_.parameter) - 4.0 * product -
             dalpha * trapezoidal);
      v.col(i) = vi;
    }
    out.velocity.push_back(std::move(v));
  }
  out.closest = nearest.closest();
  return out;
}

double BiotSavart::energy(const std::vector<FilamentCurve>& filaments) const {
  const int n = n_, count = static_cast<int>(filaments.size());
  const double dalpha = period_ / n;
  double h = 0.0;
  for (int a = 0; a < count; ++a) {
    const FilamentCurve& fa = filaments[static_cast<std::size_t>(a)];
    const Eigen::Matrix3Xd &xa = *fa.points, &ta = *fa.xa;
    for (int b = a; b < count; ++b) {
      const FilamentCurve& fb = filaments[static_cast<std::size_t>(b)];
      const Eigen::Matrix3Xd &xb = *fb.points, &tb = *fb.xa;
      double pair = 0.0;
      for (int i = 0; i < n; ++i) {
        const double speed = ta.col(i).norm();
        double inner = 0.0;
        if (a == b) {
          // (BS6): G_ij = d(j - i) T_i . X_alpha,j / |X_i - X_j|, G_ii = 1.
          inner += w_[0];
          for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const int m = ((j - i) % n + n) % n;
            inner += w_[m] * chord_[m] * ta.col(i).dot(tb.col(j)) / (speed * (xa.col(i) - xb.col(j)).norm());
          }
          pair += speed * (2.0 * std::log(4.0 * period_ * speed / (pi * core_.radius)) - 2.0 * core_.parameter + 2.0 -
                           4.0 * inner);
        } else {
          for (int j = 0; j < n; ++j) inner += ta.col(i).dot(tb.col(j)) / (xa.col(i) - xb.col(j)).norm();
          pair += 2.0 * dalpha * inner;
        }
      }
      h += fa.circulation * fb.circulation / (8.0 * pi) * dalpha * pair;
    }
  }
  return h;
}

}  // namespace strand::vortex_filament
