// vortex_sheet: Birkhoff-Rott quadrature against an independent singularity-subtracted
// quadrature and a flat-sheet closed form; the stiff block against the linearised full
// right-hand side; small-amplitude growth and oscillation against the dispersion relation
// sigma^2 = q^2/4 - S |q|^3 / 2 (derived in README.md); circulation and energy invariants;
// kappa-L against theta-L; refusals.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "birkhoff_rott.hpp"
#include "model.hpp"
#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/time/stepper.hpp"

using strand::vortex_sheet::BirkhoffRott;
using strand::vortex_sheet::VortexSheet;

namespace {

constexpr double pi = std::numbers::pi;
using cplx = std::complex<double>;

std::string sheet_toml(int n, double dt, double t_end, double every, const std::string& formulation,
                       const std::string& x = "a + 0.01*sin(2*pi*a)", const std::string& y = "-0.01*sin(2*pi*a)",
                       const std::string& gamma = "1", const std::string& scheme = "sbdf2", double s = 0.005) {
  return fmt::format(
      "[grid]\nN = {}\n[time]\ndt = {}\nt_end = {}\nscheme = \"{}\"\n[output]\nevery = {}\n"
      "[model]\nS = {}\ngamma = \"{}\"\nformulation = \"{}\"\n"
      "[curve]\nx = \"{}\"\ny = \"{}\"\nperiod = 1.0\nshift = [1.0, 0.0]\n",
      n, dt, t_end, scheme, every, s, gamma, formulation, x, y);
}

struct Recorded {
  std::vector<double> t;
  std::vector<strand::State> states;
  std::vector<std::vector<double>> diagnostics;
  strand::RunResult result;
};

Recorded run(VortexSheet& model, const std::string& toml) {
  strand::Config config = strand::Config::from_string(toml, "test");
  strand::validated_spec(model, config);
  strand::Simulation sim(model, config);
  Recorded r;
  strand::Observer obs;
  obs.diagnostics = [&](double t, const strand::State& u, const std::vector<double>& d) {
    r.t.push_back(t);
    r.states.push_back(u);
    r.diagnostics.push_back(d);
  };
  r.result = sim.run(obs);
  return r;
}

std::size_t diag_index(VortexSheet& model, const std::string& name) {
  const auto names = strand::names_of(strand::declared_diagnostics(model));
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

// Test sheet: z(a) = a + 0.05 cos 4 pi a + 0.1 i sin 2 pi a, gamma = 1 + 0.3 cos 2 pi a.
cplx z_of(double a) { return {a + 0.05 * std::cos(4 * pi * a), 0.1 * std::sin(2 * pi * a)}; }
cplx za_of(double a) { return {1.0 - 0.2 * pi * std::sin(4 * pi * a), 0.2 * pi * std::cos(2 * pi * a)}; }
double g_of(double a) { return 1.0 + 0.3 * std::cos(2 * pi * a); }
cplx cot(cplx w) { return 1.0 / std::tan(w); }

// u - i v at alpha by singularity subtraction: the integrand
// gamma(a') cot pi (z - z') - gamma(a) / z_a(a) cot pi (a - a') is analytic and periodic (the
// subtracted term has zero principal value), so the plain trapezoidal rule on M points offset
// from the target converges spectrally. Independent of the alternating-point rule.
cplx reference_velocity(double alpha, int m) {
  const cplx z = z_of(alpha), lead = g_of(alpha) / za_of(alpha);
  cplx sum = 0.0;
  for (int j = 0; j < m; ++j) {
    const double a = alpha + (j + 0.5) / m;
    sum += g_of(a) * cot(pi * (z - z_of(a))) - lead * cot(pi * (alpha - a));
  }
  return sum / (2.0 * cplx(0.0, 1.0) * static_cast<double>(m));
}

double br_error(int n) {
  Eigen::ArrayXd x(n), y(n), g(n), u, v;
  for (int j = 0; j < n; ++j) {
    const double a = static_cast<double>(j) / n;
    x[j] = z_of(a).real(), y[j] = z_of(a).imag(), g[j] = g_of(a);
  }
  BirkhoffRott br(n);
  br.evaluate(x, y, g, 1.0, u, v);
  double err = 0.0;
  for (int j = 0; j < n; ++j) {
    const cplx ref = reference_velocity(static_cast<double>(j) / n, 4096);
    err = std::max(err, std::abs(cplx(u[j], -v[j]) - ref));
  }
  return err;
}

double sine_coefficient(const Eigen::ArrayXd& f, int k) {
  const int n = static_cast<int>(f.size());
  double s = 0.0;
  for (int j = 0; j < n; ++j) s += f[j] * std::sin(2 * pi * k * j / n);
  return 2.0 * s / n;
}

}  // namespace

TEST_SUITE("vortex_sheet") {
  TEST_CASE("Birkhoff-Rott: alternating-point rule converges spectrally to a singularity-subtracted quadrature") {
    const double e16 = br_error(16), e32 = br_error(32), e64 = br_error(64), e128 = br_error(128);
    MESSAGE("max |error| N=16: " << e16 << ", 32: " << e32 << ", 64: " << e64 << ", 128: " << e128);
    CHECK(e32 < 1e-2 * e16);  // geometric, not algebraic, decay
    CHECK(e64 < 1e-4 * e32);
    // The reference sums M = 4096 terms of size up to M / pi: its round-off floor is ~1e-12.
    CHECK(e64 < 1e-10);
    CHECK(e128 < 1e-11);
  }

  TEST_CASE("Birkhoff-Rott: flat sheet with gamma = 1 + 0.5 cos 6 pi a has u = 0, v = sin(6 pi a) / 4") {
    // u - i v = (1/2i) H[gamma] on z = a, and H cos = sin.
    const int n = 64;
    Eigen::ArrayXd x(n), y = Eigen::ArrayXd::Constant(n, 0.3), g(n), u, v;
    for (int j = 0; j < n; ++j) x[j] = static_cast<double>(j) / n, g[j] = 1.0 + 0.5 * std::cos(6 * pi * x[j]);
    BirkhoffRott br(n);
    br.evaluate(x, y, g, 1.0, u, v);
    CHECK(u.abs().maxCoeff() < 1e-13);
    CHECK((v - 0.25 * (6 * pi * x).sin()).abs().maxCoeff() < 1e-13);
  }

  TEST_CASE("the stiff block is the high-wavenumber linearisation of the full right-hand side") {
    // Perturb gamma (resp. kappa) by eps cos(2 pi K a) on a curved sheet and compare the mode-K
    // response of the full kappa_t (gamma_t) with the symbol. Catches the (2 pi/L)^2 of the
    // transcribed eq. (35): a factor 2 pi / L off.
    for (const std::string formulation : {"kappa-L", "theta-L"}) {
      CAPTURE(formulation);
      VortexSheet model;
      strand::Config config = strand::Config::from_string(
          sheet_toml(256, 1e-3, 1e-3, 1e-3, formulation, "a + 0.05*sin(2*pi*a)", "-0.05*sin(2*pi*a)"), "test");
      strand::validated_spec(model, config);
      strand::Simulation sim(model, config);
      const strand::SpectralGrid& grid = sim.grid();
      const strand::State u0 = model.initial_state();
      strand::State f0 = u0, f1 = u0;
      model.rhs(0.0, u0, f0);
      std::vector<double> rel;
      for (int kk : {20, 40, 80}) {
        for (int src = 0; src < 2; ++src) {
          const double eps = 1e-7;
          strand::State u1 = u0;
          u1.field(src) += eps * (2 * pi * kk * grid.nodes()).cos();
          model.rhs(0.0, u1, f1);
          const int dst = 1 - src;
          const cplx measured = grid.forward(f1.field(dst) - f0.field(dst))[kk] / (0.5 * eps);
          const cplx symbol = strand::stiff_symbols(model, grid, u0)[0][static_cast<std::size_t>(kk)](dst, src);
          rel.push_back(std::abs(measured - symbol) / std::abs(symbol));
        }
      }
      MESSAGE(formulation << " relative misfit, (K, src) = (20,0) (20,1) (40,0) (40,1) (80,0) (80,1): " << rel[0] << " "
                          << rel[1] << " " << rel[2] << " " << rel[3] << " " << rel[4] << " " << rel[5]);
      // gamma -> (kappa or theta): the Hilbert term, eq. (33) / (35) corrected, exact to O(1/K^2).
      CHECK(rel[1] < 1e-3);
      CHECK(rel[3] < 1e-3);
      CHECK(rel[5] < 1e-3);
      // (kappa or theta) -> gamma: the misfit is one order lower than the symbol (the curve's
      // motion changes W.s and T), so relative to it it falls like 1/K.
      CHECK(rel[2] < 0.6 * rel[0]);
      CHECK(rel[4] < 0.6 * rel[2]);
      CHECK(rel[4] < 0.25);
    }
  }

  TEST_CASE("linear theory: growth (k = 4) and oscillation (k = 20) rates within 1% at S = 0.005") {
    const double s = 0.005, eps = 1e-6;
    for (const std::string formulation : {"kappa-L", "theta-L"}) {
      for (int k : {4, 20}) {
        CAPTURE(formulation);
        CAPTURE(k);
        const double q = 2 * pi * k;
        const double sigma2 = q * q / 4 - s * q * q * q / 2;  // README.md
        const double rate = std::sqrt(std::abs(sigma2));
        const double t_end = sigma2 > 0 ? 0.3 : 1.9 / rate;  // omega t < pi for the stable mode
        VortexSheet model;
        const Recorded r = run(model, sheet_toml(64, 1e-4, t_end, t_end, formulation, "a",
                                                 fmt::format("{}*sin(2*pi*{}*a)", eps, k), "1", "sbdf2", s));
        REQUIRE_FALSE(r.result.blew_up);
        REQUIRE(r.states.size() == 2);
        // Whichever the formulation, measure the curvature's mode k: kappa(t) / kappa(0) is
        // cosh(sigma t) (cos(omega t)) for gamma's perturbation starting at zero.
        auto kappa = [&](const strand::State& u) -> Eigen::ArrayXd {
          if (formulation == "kappa-L") return u.field(0);
          strand::SpectralGrid g(64, 1.0);
          return g.derivative(u.field(0)) / u.scalar(0);
        };
        const double ratio = sine_coefficient(kappa(r.states[1]), k) / sine_coefficient(kappa(r.states[0]), k);
        const double t = r.t[1];
        const double measured = sigma2 > 0 ? std::acosh(ratio) / t : std::acos(ratio) / t;
        MESSAGE(formulation << " k = " << k << ": predicted " << std::string(sigma2 > 0 ? "growth" : "frequency") << " "
                            << rate << ", measured " << measured);
        CHECK(std::abs(measured - rate) < 0.01 * rate);
      }
    }
  }

  TEST_CASE("circulation: the reparametrised gamma keeps int gamma, and the evolution conserves it") {
    // A strongly non-uniform initial parametrisation and gamma: forgetting da/dalpha changes
    // the circulation at O(0.1).
    VortexSheet model;
    const Recorded r = run(model, sheet_toml(128, 2.5e-4, 0.15, 0.05, "kappa-L", "a + 0.05*sin(2*pi*a)",
                                             "-0.02*sin(2*pi*a)", "1 + 0.3*cos(2*pi*a)"));
    REQUIRE_FALSE(r.result.blew_up);
    const std::size_t c = diag_index(model, "circulation");
    const double c0 = r.diagnostics.front()[c];
    CHECK(std::abs(c0 - 1.0) < 1e-12);
    for (const auto& d : r.diagnostics) CHECK(std::abs(d[c] - c0) < 1e-10 * std::abs(c0));
  }

  TEST_CASE("energy: kinetic (periodic log kernel) + S L is conserved") {
    for (const std::string formulation : {"kappa-L", "theta-L"}) {
      CAPTURE(formulation);
      VortexSheet model;
      const Recorded r = run(model, sheet_toml(128, 2.5e-4, 0.3, 0.1, formulation));
      REQUIRE_FALSE(r.result.blew_up);
      const std::size_t e = diag_index(model, "energy"), l = diag_index(model, "L");
      const double e0 = r.diagnostics.front()[e];
      // The surface energy alone changes: the test is not empty.
      const double ds = model.surface_tension() * (r.diagnostics.back()[l] - r.diagnostics.front()[l]);
      MESSAGE(formulation << ": energy drift " << r.diagnostics.back()[e] - e0 << ", S dL " << ds);
      CHECK(std::abs(ds) > 1e-6);
      for (const auto& d : r.diagnostics) CHECK(std::abs(d[e] - e0) < 1e-3 * std::abs(ds));
    }
  }

  TEST_CASE("kappa-L and theta-L give the same interface") {
    // Through t = 0.3 of fig09 at N = 128 (resolved until the curvature peak near t = 0.4):
    // the formulations differ by time-discretisation error only.
    std::vector<Eigen::MatrixXd> x;
    for (const std::string formulation : {"kappa-L", "theta-L"}) {
      VortexSheet model;
      const Recorded r = run(model, sheet_toml(128, 2.5e-4, 0.3, 0.3, formulation));
      REQUIRE_FALSE(r.result.blew_up);
      x.push_back(model.geometry(r.states.back())[0].points);
    }
    const double diff = (x[0] - x[1]).cwiseAbs().maxCoeff();
    MESSAGE("max |X_kappaL - X_thetaL| at t = 0.3: " << diff);
    CHECK(diff < 1e-7);
  }

  TEST_CASE("min_neck: a waisted closed curve has its neck width; a graph has none") {
    const int n = 256;
    Eigen::MatrixXd p(2, n);
    for (int j = 0; j < n; ++j) {
      const double t = 2 * pi * j / n;
      p(0, j) = std::cos(t);
      p(1, j) = std::sin(t) * (0.2 + 0.8 * std::cos(t) * std::cos(t));
    }
    CHECK(strand::vortex_sheet::min_neck(p, Eigen::Vector2d::Zero()) == doctest::Approx(0.4).epsilon(1e-12));
    for (int j = 0; j < n; ++j) p(0, j) = static_cast<double>(j) / n, p(1, j) = 0.1 * std::sin(2 * pi * p(0, j));
    CHECK(std::isnan(strand::vortex_sheet::min_neck(p, Eigen::Vector2d(1.0, 0.0))));
  }

  TEST_CASE("refusals: Atwood ratio other than 0, and a period other than x-period 1") {
    {
      VortexSheet model;
      strand::Config config = strand::Config::from_string(sheet_toml(64, 1e-3, 1e-2, 1e-2, "kappa-L"), "test");
      config.set("model.atwood=0.5");
      strand::validated_spec(model, config);
      CHECK_THROWS_WITH_AS(strand::Simulation(model, config), doctest::Contains("only Atwood ratio 0"),
                           strand::InputError);
    }
    {
      VortexSheet model;
      strand::Config config =
          strand::Config::from_string(sheet_toml(64, 1e-3, 1e-2, 1e-2, "kappa-L", "2*a + 0.01*sin(2*pi*a)"), "test");
      config.set("curve.shift=[2.0, 0.0]");
      strand::validated_spec(model, config);
      CHECK_THROWS_WITH_AS(strand::Simulation(model, config), doctest::Contains("period 1"), strand::InputError);
    }
  }
}
