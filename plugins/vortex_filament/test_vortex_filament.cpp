// vortex_filament: the velocity against an independent quadrature of the desingularised
// Biot-Savart integral, the ring against Kelvin's speed, Kelvin waves against the thin-core
// dispersion relation, the symbol against the linearised right-hand side, the invariants, the
// intrinsic formulation against the Cartesian reference, restart and bad input through the runner.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <sys/wait.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "biot_savart.hpp"
#include "strand/run/record.hpp"
#include "strand/testing.hpp"
#include "treecode.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;
using vortex_filament::BiotSavart;
using vortex_filament::Core;
using vortex_filament::FilamentCurve;
namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

// A parametrised curve X(t), t in [0, 2 pi), with its first two derivatives.
struct Curve {
  std::function<Eigen::Vector3d(double)> x, xt, xtt;
};

const Curve ellipse{[](double t) { return Eigen::Vector3d(std::cos(t), 0.5 * std::sin(t), 0.0); },
                    [](double t) { return Eigen::Vector3d(-std::sin(t), 0.5 * std::cos(t), 0.0); },
                    [](double t) { return Eigen::Vector3d(-std::cos(t), -0.5 * std::sin(t), 0.0); }};
// The trefoil knot (sin t + 2 sin 2t, cos t - 2 cos 2t, -sin 3t): no symmetry plane.
const Curve trefoil{[](double t) {
                      return Eigen::Vector3d(std::sin(t) + 2 * std::sin(2 * t), std::cos(t) - 2 * std::cos(2 * t),
                                             -std::sin(3 * t));
                    },
                    [](double t) {
                      return Eigen::Vector3d(std::cos(t) + 4 * std::cos(2 * t), -std::sin(t) + 4 * std::sin(2 * t),
                                             -3 * std::cos(3 * t));
                    },
                    [](double t) {
                      return Eigen::Vector3d(-std::sin(t) - 8 * std::sin(2 * t), -std::cos(t) + 8 * std::cos(2 * t),
                                             9 * std::sin(3 * t));
                    }};

Eigen::Vector3d kappa_b(const Curve& c, double t) {
  const Eigen::Vector3d a = c.xt(t), b = c.xtt(t);
  return a.cross(b) / std::pow(a.norm(), 3);
}

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n).
struct Gauss {
  std::vector<double> x, w;
  explicit Gauss(int n) : x(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n)) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[static_cast<std::size_t>(i)] = z;
      w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
  template <class F>
  auto integrate(double a, double b, F f) const {
    decltype(f(a)) sum = f(a);
    sum.setZero();
    for (std::size_t i = 0; i < x.size(); ++i) sum += w[i] * f(0.5 * (a + b) + 0.5 * (b - a) * x[i]);
    return decltype(f(a))(0.5 * (b - a) * sum);
  }
};

// The thin-core velocity at X(t0) by its definition, independently of the plugin's product rule:
// (Gamma / 4 pi)[int_{|s - s0| > delta} T' x (X - X') / |X - X'|^3 ds' + (ln(2 delta / a) - Delta) kappa B],
// the excluded arc found in t by Newton on the arclength, the rest by Gauss-Legendre on panels
// graded geometrically towards the cut; delta -> 0 by Richardson (the error is O(delta^2)).
Eigen::Vector3d direct_velocity(const Curve& c, double t0, double gamma, Core core) {
  const Gauss g(32);
  const Eigen::Vector3d x0 = c.x(t0);
  auto integrand = [&](double t) {
    const Eigen::Vector3d d = x0 - c.x(t);
    return Eigen::Vector3d(c.xt(t).cross(d) / std::pow(d.norm(), 3));
  };
  auto arclength = [&](double a, double b) {
    return g.integrate(a, b, [&](double t) { return Eigen::Matrix<double, 1, 1>(c.xt(t).norm()); })(0);
  };
  auto cut = [&](double delta, double sign) {  // t with |s(t) - s(t0)| = delta on the side `sign`
    double t = t0 + sign * delta / c.xt(t0).norm();
    for (int it = 0; it < 50; ++it) t -= (sign * arclength(t0, t) - delta) / (sign * c.xt(t).norm());
    return t;
  };
  auto at = [&](double delta) {
    const double lo = cut(delta, 1.0), hi = cut(delta, -1.0) + 2 * pi;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const double mid = 0.5 * (lo + hi);
    // Panels double in width away from the cut up to 2 pi / 256 (the other strands pass close).
    const double widest = 2 * pi / 512;
    for (double a = lo, w = lo - t0; a < mid; a += w, w = std::min(2.0 * w, widest))
      sum += g.integrate(a, std::min(a + w, mid), integrand);
    for (double b = hi, w = t0 + 2 * pi - hi; b > mid; b -= w, w = std::min(2.0 * w, widest))
      sum += g.integrate(std::max(b - w, mid), b, integrand);
    return Eigen::Vector3d(gamma / (4 * pi) *
                           (sum + (std::log(2 * delta / core.radius) - core.parameter) * kappa_b(c, t0)));
  };
  // Three levels: the O(delta^2) and O(delta^4) terms eliminated.
  const double delta = 2e-3;
  return (64.0 * at(delta / 4) - 20.0 * at(delta / 2) + at(delta)) / 45.0;
}

// The curve at N nodes t_j = 2 pi j / N, for BiotSavart.
struct Sampled {
  Eigen::Matrix3Xd points, xa, kb;
  Sampled(const Curve& c, int n) : points(3, n), xa(3, n), kb(3, n) {
    for (int j = 0; j < n; ++j) {
      const double t = 2 * pi * j / n;
      points.col(j) = c.x(t);
      xa.col(j) = c.xt(t);
      kb.col(j) = kappa_b(c, t);
    }
  }
  FilamentCurve curve(double gamma, Eigen::Vector3d shift = Eigen::Vector3d::Zero()) const {
    return {&points, &xa, &kb, shift, gamma};
  }
};

double kelvin_ring_speed(double gamma, double r, Core core) {
  return gamma / (4 * pi * r) * (std::log(8 * r / core.radius) - core.parameter);
}

// The Kelvin wave X = (eps cos kz, eps sin kz, z), period 2 pi, sampled at z_j = 2 pi j / N (a
// helix: equal arclength).
Curve kelvin_wave(double eps, double k) {
  return {
      [=](double z) { return Eigen::Vector3d(eps * std::cos(k * z), eps * std::sin(k * z), z); },
      [=](double z) { return Eigen::Vector3d(-eps * k * std::sin(k * z), eps * k * std::cos(k * z), 1.0); },
      [=](double z) { return Eigen::Vector3d(-eps * k * k * std::cos(k * z), -eps * k * k * std::sin(k * z), 0.0); }};
}

// The thin-core dispersion relation omega = (Gamma k^2 / 4 pi)[ln(2 / (k a)) - gamma_E + 1/2 - Delta].
double kelvin_frequency(double gamma, double k, Core core) {
  return gamma * k * k / (4 * pi) * (std::log(2 / (k * core.radius)) - std::numbers::egamma + 0.5 - core.parameter);
}

// The frequency of psi = x + i y at fixed height from the velocity at node 0 (psi = eps there):
// psi_t|_z = v_x + i v_y - psi_z v_z = -i omega psi.
double wave_frequency(const Eigen::Matrix3Xd& v, double eps, double k) {
  const std::complex<double> psi(eps, 0.0), psi_z(0.0, eps * k);
  const std::complex<double> rate = std::complex<double>(v(0, 0), v(1, 0)) - psi_z * v(2, 0);
  return (std::complex<double>(0.0, 1.0) * rate / psi).real();
}

std::string ring_toml(double a, int n) {
  return fmt::format(R"toml(
[grid]
N = {}
period = 6.283185307179586
[time]
dt = 0.01
t_end = 0.5
[output]
every = 0.25
[model]
core_radius = {:.17g}
[curve]
x = "cos(a)"
y = "sin(a)"
z = "0"
circulation = 1.0
)toml",
                     n, a);
}

// A non-planar closed filament, a ring with two bumps.
const char* wobbly = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.002
t_end = 0.1
[output]
every = 0.05
[model]
core_radius = 0.01
[curve]
x = "cos(a) + 0.1*cos(3*a)"
y = "sin(a)"
z = "0.2*sin(2*a)"
circulation = 1.0
)toml";

// The runner as a child process: its exit code and what it printed on stderr.
struct Outcome {
  int code;
  std::string err;
};
Outcome run_runner(const std::string& args) {
  const std::string cmd = std::string(STRAND_RUNNER) + " -q " + args + " 2>&1 >/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string err;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) err += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, err};
}
std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_SUITE("vortex_filament") {
  TEST_CASE("the velocity of an ellipse and a trefoil knot matches a direct graded quadrature of the definition") {
    const Core core{0.01, 0.25};
    for (const Curve* c : {&ellipse, &trefoil}) {
      const int n = c == &ellipse ? 128 : 256;
      const Sampled s(*c, n);
      const BiotSavart sum(n, 2 * pi, core, 8);
      const Eigen::Matrix3Xd v = sum.velocity({s.curve(1.3)}).velocity[0];
      double error = 0.0, scale = 0.0;
      for (int j : {0, 5, 17, n / 3, n / 2 + 1}) {
        const Eigen::Vector3d direct = direct_velocity(*c, 2 * pi * j / n, 1.3, core);
        error = std::max(error, (v.col(j) - direct).norm());
        scale = std::max(scale, direct.norm());
      }
      MESSAGE(fmt::format("{}: N = {}, largest error {:.3g} relative to |v| = {:.3g}",
                          c == &ellipse ? "ellipse" : "trefoil", n, error / scale, scale));
      // The trefoil's strands pass within 0.6 of each other: the graded direct quadrature itself
      // is good to a few 1e-10 there (3.3e-10 at N = 512, other nodes), the plugin's sum converges
      // faster (next test).
      CHECK(error / scale < (c == &ellipse ? 1e-10 : 1e-9));
    }
  }

  TEST_CASE(
      "the product rule converges spectrally on the trefoil: the errors at N = 32 and 64 and 128 against N = 512") {
    const Core core{0.01, 0.25};
    const Sampled fine(trefoil, 512);
    const Eigen::Matrix3Xd reference = BiotSavart(512, 2 * pi, core, 8).velocity({fine.curve(1.0)}).velocity[0];
    std::vector<double> errors;
    for (int n : {32, 64, 128}) {
      const Sampled s(trefoil, n);
      const Eigen::Matrix3Xd v = BiotSavart(n, 2 * pi, core, 8).velocity({s.curve(1.0)}).velocity[0];
      double e = 0.0;
      for (int j = 0; j < n; ++j) e = std::max(e, (v.col(j) - reference.col(j * (512 / n))).norm());
      errors.push_back(e / reference.colwise().norm().maxCoeff());
    }
    MESSAGE(fmt::format("relative errors at N = 32, 64, 128: {:.3g}, {:.3g}, {:.3g}", errors[0], errors[1], errors[2]));
    // Faster than any power: a factor 90 from 32 to 64 points, 2600 from 64 to 128.
    CHECK(errors[1] < 0.02 * errors[0]);
    CHECK(errors[2] < 1e-3 * errors[1]);
    CHECK(errors[2] < 1e-8);
  }

  TEST_CASE("a ring moves at Kelvin's speed Gamma / (4 pi R) (ln(8R/a) - Delta) at a/R = 1e-2 and 1e-4 and 1e-6") {
    for (double a : {1e-2, 1e-4, 1e-6}) {
      CAPTURE(a);
      ModelPtr model = make_model(strand_plugin_entry());
      const Record r = record(*model, ring_toml(a, 32));
      REQUIRE(!r.result.blew_up);
      const std::vector<CurveGeometry> g = model->geometry(r.result.last_good);
      const Eigen::Vector3d centre = g[0].points.rowwise().mean();
      const double expected = kelvin_ring_speed(1.0, 1.0, {a, 0.25});
      const double error = std::abs(centre.z() / 0.5 - expected) / expected;
      double radius_error = 0.0;
      for (int j = 0; j < g[0].points.cols(); ++j)
        radius_error = std::max(radius_error, std::abs((g[0].points.col(j) - centre).norm() - 1.0));
      MESSAGE(fmt::format("a/R = {:g}: speed {:.15g}, Kelvin {:.15g}, relative error {:.2e}; radius error {:.2e}", a,
                          centre.z() / 0.5, expected, error, radius_error));
      // Round-off of 50 steps of the frame's reconstruction (the speed itself is exact at t = 0: the
      // product rule integrates the ring's constant G exactly).
      CHECK(error < 1e-10);
      CHECK(radius_error < 1e-10);
      CHECK(std::abs(centre.x()) + std::abs(centre.y()) < 1e-10);
    }
  }

  TEST_CASE("a ring's energy is (Gamma^2 R / 2)(ln(8R/a) - 1 - Delta) and its impulse pi R^2 Gamma") {
    ModelPtr model = make_model(strand_plugin_entry());
    const Record r = record(*model, ring_toml(1e-3, 32));
    const double energy = 0.5 * (std::log(8.0 / 1e-3) - 1.0 - 0.25);
    CHECK(std::abs(r.column("energy").front() - energy) < 1e-12 * energy);
    CHECK(std::abs(r.column("impulse_z").front() - pi) < 1e-12);
    CHECK(std::abs(r.column("impulse_z").back() - pi) < 1e-12);
  }

  TEST_CASE("Kelvin waves k = 1..8 on a z-periodic line of period 2 pi follow the thin-core dispersion relation") {
    // The model's linear dispersion relation is exact for a straight line (README.md, (BS8)); a
    // helix of amplitude eps is an exact rotating solution whose frequency differs at O((k eps)^2):
    // that is the neglected order, seen falling fourfold as eps halves.
    const Core core{1e-3, 0.25};
    const int n = 128;
    const BiotSavart sum(n, 2 * pi, core, 8);
    for (int k = 1; k <= 8; ++k) {
      CAPTURE(k);
      std::vector<double> errors;
      for (double keps : {1e-2, 5e-3, 2.5e-3}) {
        const double eps = keps / k;
        const Sampled s(kelvin_wave(eps, k), n);
        const Eigen::Matrix3Xd v = sum.velocity({s.curve(1.0, Eigen::Vector3d(0, 0, 2 * pi))}).velocity[0];
        const double omega = wave_frequency(v, eps, k), expected = kelvin_frequency(1.0, k, core);
        errors.push_back(std::abs(omega - expected) / expected);
      }
      const double order = std::log2(errors[1] / errors[2]);
      MESSAGE(
          fmt::format("k = {}: relative frequency error {:.3e}, {:.3e}, {:.3e} at k eps = 1e-2, 5e-3, 2.5e-3 "
                      "(order {:.3f}, {:.3f} in eps)",
                      k, errors[0], errors[1], errors[2], std::log2(errors[0] / errors[1]), order));
      CHECK(errors[0] < 1e-4);
      CHECK(std::abs(order - 2.0) < 0.01);
    }
  }

  TEST_CASE("the image sum of a z-periodic filament converges like images^-5: 2 and 8 each side against 64") {
    const Core core{1e-3, 0.25};
    const int n = 64;
    const Sampled s(kelvin_wave(0.4, 1.0), n);
    const FilamentCurve c = s.curve(1.0, Eigen::Vector3d(0, 0, 2 * pi));
    const Eigen::Matrix3Xd v8 = BiotSavart(n, 2 * pi, core, 8).velocity({c}).velocity[0];
    const Eigen::Matrix3Xd v2 = BiotSavart(n, 2 * pi, core, 2).velocity({c}).velocity[0];
    const Eigen::Matrix3Xd v64 = BiotSavart(n, 2 * pi, core, 64).velocity({c}).velocity[0];
    const double e8 = (v8 - v64).cwiseAbs().maxCoeff() / v64.cwiseAbs().maxCoeff();
    const double e2 = (v2 - v64).cwiseAbs().maxCoeff() / v64.cwiseAbs().maxCoeff();
    MESSAGE(fmt::format("images 2: {:.3g}, images 8: {:.3g} relative to images 64", e2, e8));
    CHECK(e8 < 1e-8);        // at amplitude 0.4 (k eps = 0.4)
    CHECK(e2 / e8 > 512.0);  // 4^4.5: at least order 4.5 in the images
  }

#ifdef _OPENMP
  TEST_CASE("the direct sum gives the same bits on 1 and 2 threads") {
    const Sampled s(trefoil, 128);
    const BiotSavart sum(128, 2 * pi, {0.01, 0.25}, 8);
    omp_set_num_threads(1);
    const Eigen::Matrix3Xd one = sum.velocity({s.curve(1.0)}).velocity[0];
    omp_set_num_threads(2);
    const Eigen::Matrix3Xd two = sum.velocity({s.curve(1.0)}).velocity[0];
    CHECK((one.array() == two.array()).all());
  }
#endif

  // A trefoil and a tilted ellipse threading it (two filaments, opposite circulations), for the
  // tree summation against the direct sum.
  struct Threaded {
    Sampled knot, loop;
    explicit Threaded(int n)
        : knot(trefoil, n),
          loop({[](double t) { return Eigen::Vector3d(2.2 + 1.2 * std::cos(t), 0.3 * std::sin(t), 1.1 * std::sin(t)); },
                [](double t) { return Eigen::Vector3d(-1.2 * std::sin(t), 0.3 * std::cos(t), 1.1 * std::cos(t)); },
                [](double t) { return Eigen::Vector3d(-1.2 * std::cos(t), -0.3 * std::sin(t), -1.1 * std::sin(t)); }},
               n) {}
    std::vector<FilamentCurve> curves() const { return {knot.curve(1.0), loop.curve(-0.7)}; }
  };

  Eigen::Vector3d kernel_of(const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
    return q.cross(r) / std::pow(r.norm(), 3);
  }

  // The largest difference of the velocities relative to the largest speed.
  double relative_difference(const vortex_filament::Induced& a, const vortex_filament::Induced& b) {
    double difference = 0.0, speed = 0.0;
    for (std::size_t f = 0; f < a.velocity.size(); ++f) {
      difference = std::max(difference, (a.velocity[f] - b.velocity[f]).colwise().norm().maxCoeff());
      speed = std::max(speed, b.velocity[f].colwise().norm().maxCoeff());
    }
    return difference / speed;
  }

  vortex_filament::Induced tree_sum(const Threaded& c, int n, int order, double theta, int band) {
    vortex_filament::Summation tree{true, order, theta, band};
    return BiotSavart(n, 2 * pi, {0.01, 0.25}, 8, tree).velocity(c.curves());
  }

  TEST_CASE("the tree summation's windowed product rule converges to the direct sum as the band widens") {
    // theta = 0.1, p = 10: the expansion's own error (~ 1e-13) below the window's.
    const int n = 512;
    const Threaded c(n);
    const vortex_filament::Induced direct = BiotSavart(n, 2 * pi, {0.01, 0.25}, 8).velocity(c.curves());
    std::vector<double> e;
    for (int band : {8, 16, 32, 64, 128}) e.push_back(relative_difference(tree_sum(c, n, 10, 0.1, band), direct));
    MESSAGE(
        fmt::format("band 8, 16, 32, 64, 128: {:.3g}, {:.3g}, {:.3g}, {:.3g}, {:.3g}", e[0], e[1], e[2], e[3], e[4]));
    for (std::size_t i = 1; i < e.size(); ++i) CHECK(e[i - 1] / e[i] > 10.0);
    CHECK(e.back() < 1e-12);
  }

  TEST_CASE("the treecode's error against the direct sum falls with theta and geometrically in p") {
    // The reference: the same band, every pair summed directly (theta -> 0).
    const int n = 512;
    const Threaded c(n);
    const vortex_filament::Induced all_direct = tree_sum(c, n, 0, 1e-9, 32);
    const std::vector<double> thetas{0.6, 0.45, 0.3, 0.2};
    std::vector<double> by_theta, by_order;
    for (double theta : thetas) by_theta.push_back(relative_difference(tree_sum(c, n, 4, theta, 32), all_direct));
    for (int order : {2, 4, 6, 8, 10})
      by_order.push_back(relative_difference(tree_sum(c, n, order, 0.5, 32), all_direct));
    const double order = std::log(by_theta.front() / by_theta.back()) / std::log(thetas.front() / thetas.back());
    MESSAGE(fmt::format("p = 4, theta = 0.6, 0.45, 0.3, 0.2: {:.3g}, {:.3g}, {:.3g}, {:.3g}; order {:.2f}", by_theta[0],
                        by_theta[1], by_theta[2], by_theta[3], order));
    MESSAGE(fmt::format("theta = 0.5, p = 2, 4, 6, 8, 10: {:.3g}, {:.3g}, {:.3g}, {:.3g}, {:.3g}", by_order[0],
                        by_order[1], by_order[2], by_order[3], by_order[4]));
    // The clusters expanded change with theta: the error falls, not at one order (that is the
    // single cluster's, below).
    for (std::size_t i = 1; i < by_theta.size(); ++i) CHECK(by_theta[i] < by_theta[i - 1]);
    // theta^-1.5 per two orders at least (theta^-2 = 4 in theory).
    for (std::size_t i = 1; i < by_order.size(); ++i) CHECK(by_order[i - 1] / by_order[i] > 2.8);
  }

  TEST_CASE("one cluster's expansion of order p has a relative error falling like (r / D)^(p + 1)") {
    // 24 sources in the unit ball (one leaf, expanded whole), targets at distance D = 4, 8, 16.
    Eigen::Matrix3Xd sources(3, 24), charges(3, 24);
    for (int j = 0; j < 24; ++j) {
      sources.col(j) =
          0.9 * Eigen::Vector3d(std::sin(1.3 * j), std::cos(2.1 * j), std::sin(0.7 * j + 1.0)) / std::sqrt(3.0);
      charges.col(j) = Eigen::Vector3d(std::cos(0.4 * j), 1.0 + std::sin(j), std::cos(3.3 * j));
    }
    const Eigen::Vector3d direction = Eigen::Vector3d(1.0, 0.6, -0.3).normalized();
    for (int p : {2, 4, 6}) {
      vortex_filament::Treecode tree(p, 0.9);
      tree.build(sources, charges);
      std::vector<double> e;
      for (double d : {4.0, 8.0, 16.0}) {
        const Eigen::Vector3d x = d * direction;
        Eigen::Vector3d exact = Eigen::Vector3d::Zero();
        for (int j = 0; j < 24; ++j) exact += kernel_of(charges.col(j), x - sources.col(j));
        e.push_back((tree.velocity(x, -1, 0.0, [](int, const Eigen::Vector3d&) {}) - exact).norm() / exact.norm());
      }
      const double o1 = std::log2(e[0] / e[1]), o2 = std::log2(e[1] / e[2]);
      MESSAGE(fmt::format("p = {}: D = 4, 8, 16: {:.3g}, {:.3g}, {:.3g}; orders {:.2f}, {:.2f}", p, e[0], e[1], e[2],
                          o1, o2));
      CHECK(o2 == doctest::Approx(p + 1.0).epsilon(0.1));
    }
  }

  TEST_CASE("the tree summation finds the direct sum's closest pair when it is nearer than `near`") {
    const int n = 256;
    const Threaded c(n);
    const vortex_filament::Induced direct = BiotSavart(n, 2 * pi, {0.01, 0.25}, 8).velocity(c.curves());
    const BiotSavart tree(n, 2 * pi, {0.01, 0.25}, 8, {true, 6, 0.5, 16});
    const vortex_filament::Closest found = tree.velocity(c.curves(), 1.01 * direct.closest.distance).closest;
    CHECK(found.distance == direct.closest.distance);
    CHECK(found.i == direct.closest.i);
    CHECK(found.j == direct.closest.j);
    CHECK((found.where - direct.closest.where).norm() == 0.0);
  }

#ifdef _OPENMP
  TEST_CASE("the tree summation gives the same bits on 1 and 2 threads") {
    const Threaded c(512);
    const BiotSavart sum(512, 2 * pi, {0.01, 0.25}, 8, {true, 6, 0.5, 32});
    omp_set_num_threads(1);
    const vortex_filament::Induced one = sum.velocity(c.curves());
    omp_set_num_threads(2);
    const vortex_filament::Induced two = sum.velocity(c.curves());
    for (std::size_t f = 0; f < 2; ++f) CHECK((one.velocity[f].array() == two.velocity[f].array()).all());
  }
#endif

  TEST_CASE("the stiff symbol beta(q) q^2 matches the linearised full right-hand side with a misfit falling in K") {
    ModelPtr model = make_model(strand_plugin_entry());
    const std::string toml = std::string(wobbly);
    const std::vector<std::string> sets{"grid.N=256"};
    const double m16 = testing::stiff_symbol_misfit(*model, toml, {16}, sets);
    const double m32 = testing::stiff_symbol_misfit(*model, toml, {32}, sets);
    const double m48 = testing::stiff_symbol_misfit(*model, toml, {48}, sets);
    MESSAGE(fmt::format("relative misfit at K = 16, 32, 48: {:.3g}, {:.3g}, {:.3g}", m16, m32, m48));
    // beta(q) changes by ln 3 (half its value) from K = 16 to 48: a symbol with a constant
    // logarithm (local induction's) would miss by ~0.5 at one end.
    CHECK(std::max({m16, m32, m48}) < 0.02);
    CHECK(m48 < m32);
    CHECK(m32 < m16);
  }

  TEST_CASE("the intrinsic formulation converges like dt^2 (cnlf) to the Cartesian RK4 reference on a wobbly ring") {
    const Record ca = record(*make_model(strand_plugin_entry()), wobbly,
                             {"model.formulation=cartesian-rk4", "time.scheme=rk4", "time.dt=0.0001"});
    REQUIRE(!ca.result.blew_up);
    std::vector<double> differences;
    for (const char* dt : {"time.dt=0.001", "time.dt=0.0005"}) {
      const Record in = record(*make_model(strand_plugin_entry()), wobbly, {dt});
      REQUIRE(!in.result.blew_up);
      double d = 0.0;
      for (const char* q : {"L", "kappa_max", "impulse_x", "impulse_z", "energy"})
        d = std::max(
            d, std::abs(in.column(q).back() - ca.column(q).back()) / std::max(1.0, std::abs(ca.column(q).back())));
      differences.push_back(d);
    }
    MESSAGE(fmt::format("largest relative difference {:.3g} at dt = 0.001, {:.3g} at 0.0005 (order {:.2f})",
                        differences[0], differences[1], std::log2(differences[0] / differences[1])));
    CHECK(std::log2(differences[0] / differences[1]) > 1.8);
    CHECK(differences[1] < 1e-5);
  }

  TEST_CASE("a run with summation = tree ends within the tree's error of the direct sum's run") {
    // N = 256, band 16, p = 4, theta = 0.5: the tree expands clusters (the runs differ).
    const std::vector<std::string> sets{"grid.N=256", "time.dt=0.001", "time.t_end=0.02"};
    std::vector<std::string> tree = sets;
    for (const char* set :
         {"model.summation=\"tree\"", "model.tree_band=16", "model.tree_order=4", "model.tree_theta=0.5"})
      tree.emplace_back(set);
    const Record direct = record(*make_model(strand_plugin_entry()), wobbly, sets);
    const Record fast = record(*make_model(strand_plugin_entry()), wobbly, tree);
    REQUIRE(!direct.result.blew_up);
    REQUIRE(!fast.result.blew_up);
    auto relative = [&](const char* q) {
      return std::abs(fast.column(q).back() - direct.column(q).back()) / std::abs(direct.column(q).back());
    };
    double integral = 0.0;
    for (const char* q : {"L", "impulse_z", "energy"}) integral = std::max(integral, relative(q));
    MESSAGE(fmt::format("relative difference at t = 0.02: L, impulse_z, energy at most {:.3g}; kappa_max {:.3g}",
                        integral, relative("kappa_max")));
    CHECK(integral > 0.0);
    CHECK(integral < 1e-6);
    // The tree's error jumps where the clusters expanded change from one point to the next: the
    // curvature sees it amplified (two derivatives of the motion).
    CHECK(relative("kappa_max") < 1e-3);
  }

  TEST_CASE("impulse and energy drift falls like dt^2 (cnlf) on a wobbly ring") {
    std::vector<double> drift;
    for (const char* dt : {"time.dt=0.004", "time.dt=0.002"}) {
      const Record r = record(*make_model(strand_plugin_entry()), wobbly, {dt});
      REQUIRE(!r.result.blew_up);
      double d = 0.0;
      for (const char* q : {"impulse_x", "impulse_y", "impulse_z"}) {
        const std::vector<double> c = r.column(q);
        d = std::max(d, std::abs(c.back() - c.front()));
      }
      drift.push_back(d);
    }
    MESSAGE(fmt::format("impulse drift {:.3g} at dt = 0.004, {:.3g} at 0.002 (order {:.2f})", drift[0], drift[1],
                        std::log2(drift[0] / drift[1])));
    CHECK(std::log2(drift[0] / drift[1]) > 1.8);
  }

  TEST_CASE("a run stopped and restarted from its checkpoint ends identical to the bit to one never stopped") {
    const fs::path tmp = fs::temp_directory_path();
    const fs::path whole = tmp / "strand-vf-whole", parts = tmp / "strand-vf-parts";
    for (const auto& out : {whole, parts}) fs::remove_all(out);
    const std::string args =
        "-m vortex_filament --set curve.z=\"0.2*sin(2*a)\" --set grid.N=32 --set time.dt=0.005 --set output.every=0.02";
    REQUIRE(run_runner(args + " --set time.t_end=0.08 -o " + whole.string()).code == 0);
    REQUIRE(run_runner(args + " --set time.t_end=0.04 -o " + parts.string()).code == 0);
    REQUIRE(run_runner("--restart " + parts.string() + " --set time.t_end=0.08").code == 0);
    CHECK(read(whole / "diagnostics.csv") == read(parts / "diagnostics.csv"));
    CHECK(!read(whole / "diagnostics.csv").empty());
  }

  TEST_CASE("the Sec. 7.6 pair under the full law ends as the event reconnection, exit 0, saying when and where") {
    const fs::path out = fs::temp_directory_path() / "strand-vf-pair";
    fs::remove_all(out);
    // share/configs/vf_pair76.toml, found among the shipped configs; at N = 128 as at 256 (README.md).
    const std::string pair = "-m vortex_filament -c vf_pair76.toml --set grid.N=128";
    const Outcome o = run_runner(pair + " -o " + out.string());
    CAPTURE(o.err);
    CHECK(o.code == 0);
    const std::string json = read(out / "run.json");
    CHECK(json.find("\"status\": \"event\"") != std::string::npos);
    CHECK(json.find("\"event\": \"reconnection\"") != std::string::npos);
    CHECK(json.find("reconnection: filaments 1 and 2 met at t = 0.37") != std::string::npos);
  }

  TEST_CASE(
      "bad input (a <= 0, Delta out of range, closed and periodic filaments mixed, a tree on z-periodic filaments or "
      "theta >= 1) is exit 2 with one line") {
    const fs::path mixed = fs::temp_directory_path() / "strand-vf-mixed.toml";
    std::ofstream(mixed) << R"toml(
[grid]
N = 32
period = 6.283185307179586
[[filament]]
x = "cos(a)"
y = "sin(a)"
z = "0"
circulation = 1.0
[[filament]]
x = "3 + 0.1*cos(a)"
y = "0"
z = "a"
shift = [0.0, 0.0, 6.283185307179586]
circulation = 1.0
)toml";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"-m vortex_filament --set model.core_radius=0", "model.core_radius = 0: value must be > 0"},
        {"-m vortex_filament --set model.core_radius=-1e-3", "value must be > 0"},
        {"-m vortex_filament --set model.core_parameter=-0.1", "model.core_parameter = -0.1: value must be >= 0"},
        {"-m vortex_filament --set model.core_parameter=1.5", "model.core_parameter = 1.5: value must be <= 1"},
        {"-m vortex_filament -c " + mixed.string(), "must be all closed or all z-periodic"},
        {"-m vortex_filament -c vf_kelvin_waves.toml --set model.summation=tree",
         "the tree summation sums closed filaments only"},
        {"-m vortex_filament --set model.summation=tree --set model.tree_theta=1", "value must be <= 0.9"},
    };
    for (const auto& [args, text] : cases) {
      CAPTURE(args);
      const Outcome o = run_runner(args);
      CHECK(o.code == 2);
      CHECK(o.err.find(text) != std::string::npos);
      CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
      CAPTURE(o.err);
    }
  }
}
