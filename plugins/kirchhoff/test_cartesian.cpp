// kirchhoff: checks of the Cartesian explicit reference (cartesian.hpp), driven directly through
// the Formulation interface with the kernel's FilamentSet for the slots and a hand-written RK4 that
// does what the kernel's time.scheme = "rk4" does (four rhs calls per step, then project()).
//  1. a twisted ring (Tw = omega0 R below Michell's sqrt(3) / Gamma) is a steady state;
//  2. the energy E = 1/2 int (|X_t|^2 + lambda3^2 + kappa^2 / Gamma + omega^2) ds is conserved with
//     eta = 0 and decays at eta1 int |X_t|^2 + eta2 int lambda3^2 with damping, to the scheme's
//     error (the state converges at RK4's 4th order), also over long runs without a filter;
//  3. the tension equals kirchhoff-derivation.md Sec. 4's F_T computed from the intrinsic
//     variables sampled from the Cartesian state (and the acceleration's and frame rate's frame
//     components equal Sec. 1 and 3's F1, F2 and eq. (50)'s lambda1, lambda2);
//  4. the largest stable RK4 step scales like h^2 (bending waves, omega = q^2 / sqrt(Gamma)).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "cartesian.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"
#include "strand/spectral/periodic_solver.hpp"

namespace {

using namespace strand;
using kirchhoff::CartesianRod;
using kirchhoff::Parameters;
constexpr double pi = std::numbers::pi;

// A perturbed ring: radius 1 + 0.05 cos 2a, lifted by 0.05 sin 3a (L = 6.30).
const char* perturbed_x = "(1 + 0.05*cos(2*a))*cos(a)";
const char* perturbed_y = "(1 + 0.05*cos(2*a))*sin(a)";
const char* perturbed_z = "0.05*sin(3*a)";

// One rod on N points of alpha in [0, 2 pi): its grid, slots, formulation and state.
struct Setup {
  Setup(int n, const std::string& x, const std::string& y, const std::string& z, const Parameters& p)
      : grid(n, 2.0 * pi) {
    ConfigSpec spec;
    declare_kernel_keys(spec);
    space::FilamentSet::declare(spec);
    Config config =
        Config::from_string("[grid]\nN = " + std::to_string(n) + "\nperiod = 6.283185307179586\n[curve]\nx = \"" + x +
                                "\"\ny = \"" + y + "\"\nz = \"" + z + "\"\n",
                            "test");
    config.validate(spec);
    rod = std::make_unique<CartesianRod>(grid, p);
    set = std::make_unique<space::FilamentSet>(config, grid, rod->fields());
    rod->bind(*set);
    u = set->initial_state(grid);
  }
  const space::Filament& f() const { return (*set)[0]; }

  // Initialises the rod at rest with a material frame turning `turns` times about T relative to
  // the kernel's constant-twist frame, plus a twist perturbation phi(alpha).
  template <class Phi>
  void initialise(double turns, const Phi& phi) {
    const Eigen::Matrix3Xd points = f().points(grid, u);
    const space::Intrinsic base = space::intrinsic(grid, points, f().shift());
    const Field alpha = grid.nodes();
    Eigen::Matrix3Xd n1(3, grid.size());
    for (int j = 0; j < grid.size(); ++j) {
      const double angle = turns * alpha[j] + phi(alpha[j]);
      n1.col(j) = std::cos(angle) * base.frame.n1.col(j) + std::sin(angle) * base.frame.n2.col(j);
    }
    rod->initialise(grid, f(), space::intrinsic(grid, points, f().shift(), n1), points, u);
  }

  SpectralGrid grid;
  std::unique_ptr<CartesianRod> rod;
  std::unique_ptr<space::FilamentSet> set;
  State u;
};

// E = 1/2 int (|X_t|^2 + lambda3^2 + kappa^2 / Gamma + omega^2) ds, ds = (L / N) per node.
double energy(const Setup& s, double gamma) {
  const kirchhoff::Rod r = s.rod->rod(s.grid, s.f(), s.u);
  const double ds = s.f().scalar(s.u, s.rod->length()) / s.grid.size();
  const double sum = r.velocity.colwise().squaredNorm().sum() + r.lambda3.square().sum() +
                     (r.kappa1.square() + r.kappa2.square()).sum() / gamma + r.omega.square().sum();
  return 0.5 * sum * ds;
}

// The damping's power eta1 int |X_t|^2 + eta2 int lambda3^2 of a state.
double dissipation(const Setup& s, const State& v, const Parameters& p) {
  const double ds = s.f().scalar(v, s.rod->length()) / s.grid.size();
  double sum = p.eta2 * s.f().field(v, s.rod->spin()).square().sum();
  for (const auto c : s.rod->velocity()) sum += p.eta1 * s.f().field(v, c).square().sum();
  return sum * ds;
}

// One classical RK4 step as the kernel's Stepper::runge_kutta takes it, then project(). The
// dissipated energy Q (Q_t = dissipation) is integrated with the same weights, so E + Q - E0 is
// RK4's error.
struct Rk4Stepper {
  Rk4Stepper(Setup& s_, const Parameters& p_) : s(s_), p(p_), k1(s.u), k2(s.u), k3(s.u), k4(s.u), v(s.u) {}
  void step(double dt, const kirchhoff::ExternalForce* force = nullptr) {
    const space::Filament& f = s.f();
    s.rod->rhs(s.grid, f, s.u, force, k1);
    const double d1 = dissipation(s, s.u, p);
    v.data = s.u.data + 0.5 * dt * k1.data;
    s.rod->rhs(s.grid, f, v, force, k2);
    const double d2 = dissipation(s, v, p);
    v.data = s.u.data + 0.5 * dt * k2.data;
    s.rod->rhs(s.grid, f, v, force, k3);
    const double d3 = dissipation(s, v, p);
    v.data = s.u.data + dt * k3.data;
    s.rod->rhs(s.grid, f, v, force, k4);
    const double d4 = dissipation(s, v, p);
    s.u.data += (dt / 6.0) * (k1.data + 2.0 * k2.data + 2.0 * k3.data + k4.data);
    dissipated += (dt / 6.0) * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
    s.rod->project(s.grid, f, s.u);
  }
  Setup& s;
  Parameters p;
  State k1, k2, k3, k4, v;
  double dissipated = 0.0;
};

// max_j | |X_alpha| / s_alpha - 1 |: the inextensibility drift.
double extension(const Setup& s) {
  const Eigen::Matrix3Xd x = s.f().points(s.grid, s.u);
  const Eigen::MatrixXd xa = curve_derivative(s.grid, x, s.f().shift(), 1);
  const double s_alpha = s.f().scalar(s.u, s.rod->length()) / s.grid.period();
  return (xa.colwise().norm().array() / s_alpha - 1.0).abs().maxCoeff();
}

// A run on the perturbed twisted ring (Tw = 1 plus a twist perturbation 0.1 sin a): the relative
// energy residual |E(t) + Q(t) - E(0)| / E(0) at t_end (Q: the energy damped away) and the state.
struct Run {
  double energy_residual = 0.0;
  State u;
};
Run perturbed_ring(int n, double dt, double t_end, const Parameters& p) {
  Setup s(n, perturbed_x, perturbed_y, perturbed_z, p);
  s.initialise(1.0, [](double a) { return 0.1 * std::sin(a); });
  Rk4Stepper rk(s, p);
  const double e0 = energy(s, p.gamma);
  const int steps = static_cast<int>(std::lround(t_end / dt));
  for (int i = 0; i < steps; ++i) rk.step(dt);
  return {std::abs(energy(s, p.gamma) + rk.dissipated - e0) / e0, s.u};
}

// Whether RK4 at step dt stays bounded on the perturbed twisted ring over t in [0, t_end]:
// finite, the energy within 1% of its initial value, and the points' spectral tail (modes above
// 3N/8) not above twice its initial value or 1e-8 (the kernel's blow-up detector, sharpened: an
// unstable mode at the top of the spectrum shows there long before the energy changes).
bool bounded(int n, double dt, double t_end, const Parameters& p) {
  Setup s(n, perturbed_x, perturbed_y, perturbed_z, p);
  s.initialise(1.0, [](double a) { return 0.1 * std::sin(a); });
  Rk4Stepper rk(s, p);
  const double e0 = energy(s, p.gamma);
  auto tail = [&] {
    double t = 0.0;
    for (int d = 0; d < 3; ++d) t = std::max(t, tail_fraction(s.grid.forward(s.u[s.f().point_id(d)])));
    return t;
  };
  const double tail_limit = std::max(1e-8, 2.0 * tail());
  const int steps = static_cast<int>(std::ceil(t_end / dt - 1e-9));
  for (int i = 0; i < steps; ++i) {
    rk.step(dt);
    if (!s.u.all_finite()) return false;
    if (std::abs(energy(s, p.gamma) - e0) > 1e-2 * e0 || tail() > tail_limit) return false;
  }
  return true;
}

// Bisection for the largest bounded dt in [lo, hi] (lo bounded, hi not), to relative `tol`.
double largest_stable_dt(int n, double lo, double hi, const Parameters& p, double tol = 0.01) {
  while (hi - lo > tol * lo) {
    const double mid = std::sqrt(lo * hi);
    (bounded(n, mid, 0.1, p) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_SUITE("kirchhoff") {
  TEST_CASE("cartesian: a twisted ring below Michell's threshold is a steady state") {
    // The rates vanish to round-off, whose floor is that of a fourth derivative: machine epsilon
    // times q_max^4 / Gamma, q_max = N / 2 on L = 2 pi (measured max |rate| at N = 32, 64, 128 for
    // Gamma = 1: 1.4e-11, 2.8e-10, 4.9e-9, all in the in-plane acceleration; 1.2 eps q_max^4 at
    // N = 64). So the 1e-10 bound holds at N = 32, and N = 64 is checked against 4 eps q_max^4 / Gamma.
    for (const double gamma : {1.0, 0.7, 2.0}) {
      for (const int n : {32, 64}) {
        CAPTURE(gamma);
        CAPTURE(n);
        Parameters p;
        p.gamma = gamma;
        Setup s(n, "cos(a)", "sin(a)", "0", p);
        s.initialise(1.0, [](double) { return 0.0; });  // Tw = omega0 R = 1 < sqrt(3) / Gamma for these Gamma
        const kirchhoff::Rod r = s.rod->rod(s.grid, s.f(), s.u);
        CHECK((r.omega - 1.0).abs().maxCoeff() < 1e-12);
        CHECK(r.length == doctest::Approx(2.0 * pi).epsilon(1e-13));
        State dudt = s.u;
        s.rod->rhs(s.grid, s.f(), s.u, nullptr, dudt);
        const double rate = dudt.data.abs().maxCoeff();
        const double floor = 2.2e-16 * std::pow(n / 2.0, 4) / std::min(gamma, 1.0);
        MESSAGE("twisted ring, Gamma = ", gamma, ", N = ", n, ": max |rate| = ", rate, " (", rate / floor,
                " eps q_max^4 / Gamma), max |F_T| = ", s.rod->tension().abs().maxCoeff());
        CHECK(rate < (n == 32 ? 1e-10 : 4.0 * floor));
        if (n != 64) continue;
        // ... and it stays put under RK4 (no mode grows out of the round-off): t = 2 at dt = 1e-3.
        const Eigen::Matrix3Xd x0 = s.f().points(s.grid, s.u);
        Rk4Stepper rk(s, p);
        for (int i = 0; i < 2000; ++i) rk.step(1e-3);
        const double moved = (s.f().points(s.grid, s.u) - x0).cwiseAbs().maxCoeff();
        const double speed = s.rod->rod(s.grid, s.f(), s.u).velocity.cwiseAbs().maxCoeff();
        MESSAGE("  after t = 2: max |X - X(0)| = ", moved, ", max |X_t| = ", speed);
        CHECK(moved < 1e-9);
        CHECK(speed < 1e-9);
      }
    }
  }

  TEST_CASE("cartesian: RK4 converges at 4th order; the energy balance holds, with and without damping") {
    // The energy residual converges faster than the state (measured ratios 31-35 per halving):
    // RK4's amplification on the imaginary axis is |R(iy)| = 1 - y^6 / 144 + ..., so an undamped
    // oscillation loses energy at O(dt^5) per unit time while its phase errs at O(dt^4).
    const double dts[] = {2e-3, 1e-3, 5e-4};
    for (const bool damped : {false, true}) {
      CAPTURE(damped);
      Parameters p;
      p.gamma = damped ? 0.7 : 1.0;
      p.eta1 = damped ? 0.3 : 0.0;
      p.eta2 = damped ? 0.5 : 0.0;
      const std::string which = damped ? "damped (Gamma 0.7, eta1 0.3, eta2 0.5)" : "eta = 0 (Gamma 1)";
      const State reference = perturbed_ring(64, 1.25e-4, 0.5, p).u;
      double previous_e = 0.0, previous_x = 0.0;
      for (const double dt : dts) {
        const Run run = perturbed_ring(64, dt, 0.5, p);
        const double e = run.energy_residual;
        const double x = (run.u.data - reference.data).abs().maxCoeff();
        MESSAGE(which, ", N = 64, t = 0.5, dt = ", dt, ": |E + Q - E0| / E0 = ", e,
                previous_e > 0.0 ? " (ratio " + std::to_string(previous_e / e) + ")" : "", "; max state error = ", x,
                previous_x > 0.0 ? " (ratio " + std::to_string(previous_x / x) + ")" : "");
        CHECK(e < 1e-8);
        if (previous_e > 0.0) CHECK(previous_e / e > 16.0);
        if (previous_x > 0.0) CHECK(previous_x / x == doctest::Approx(16.0).epsilon(0.15));
        previous_e = e;
        previous_x = x;
      }
    }
  }

  TEST_CASE("cartesian: long runs keep the energy balance and the constraints without a filter") {
    // Before the two choices in cartesian.cpp's header (F_perp expanded, the constraint's drift
    // damped at rate beta) the undamped run blew up near t = 0.8 (product form) or t = 5 (no
    // damping of the drift). Measured now: eta = 0, t = 10: |E - E0| / E0 = 4.1e-10 (RK4's O(dt^5)
    // drift, linear in t), extension 1.1e-11; damped, t = 10: 3.7e-10, 1.1e-12.
    for (const bool damped : {false, true}) {
      CAPTURE(damped);
      Parameters p;
      p.gamma = damped ? 0.7 : 1.0;
      p.eta1 = damped ? 0.3 : 0.0;
      p.eta2 = damped ? 0.5 : 0.0;
      Setup s(64, perturbed_x, perturbed_y, perturbed_z, p);
      s.initialise(1.0, [](double a) { return 0.1 * std::sin(a); });
      Rk4Stepper rk(s, p);
      const double e0 = energy(s, p.gamma);
      for (int i = 0; i < 10000; ++i) rk.step(1e-3);
      const double e = energy(s, p.gamma);
      const double drift = extension(s);
      double normal = 0.0;  // |N1 . T| and | |N1| - 1 | of the stored frame after project()
      {
        const kirchhoff::Rod r = s.rod->rod(s.grid, s.f(), s.u);
        for (int j = 0; j < s.grid.size(); ++j) {
          const auto& n1_field = s.rod->normal();
          const Eigen::Vector3d n1(s.f().field(s.u, n1_field[0])[j], s.f().field(s.u, n1_field[1])[j],
                                   s.f().field(s.u, n1_field[2])[j]);
          normal = std::max({normal, std::abs(n1.dot(r.frame.t.col(j))), std::abs(n1.norm() - 1.0)});
        }
      }
      MESSAGE(std::string(damped ? "damped" : "eta = 0"), ", N = 64, t = 10, dt = 1e-3: E0 = ", e0, ", E = ", e,
              ", damped Q = ", rk.dissipated, ", |E + Q - E0| / E0 = ", std::abs(e + rk.dissipated - e0) / e0,
              ", max ||X_a| / s_a - 1| = ", drift, ", N1 off the frame ", normal);
      if (damped) CHECK(rk.dissipated > 0.4);  // the perturbation's energy above the twisted ring's (E0 - E_ring ~ 0.4)
      CHECK(std::abs(e + rk.dissipated - e0) < 2e-9 * e0);
      CHECK(drift < 1e-9);
      CHECK(normal < 1e-12);
    }
  }

  TEST_CASE("cartesian: the tension and the rates agree with kirchhoff-derivation.md from the intrinsic variables") {
    // Spectral convergence, measured (relative F_T; acceleration; frame rate): N = 64: 5.5e-5, 1.1e-3,
    // 3.8e-4; 96: 2.6e-7, 1.5e-5, 2.0e-6; 128: 5.2e-10, 1.5e-7, 4.1e-9; 192: 1.8e-12, 4.9e-10, 2.0e-12;
    // 256: 1.6e-12, 1.8e-9, 7.4e-12 (round-off times q^4 from there on).
    struct Case {
      int n;
      double tension, acceleration, frame;
    };
    for (const Case c : {Case{128, 1e-8, 1e-6, 1e-7}, Case{192, 1e-10, 1e-8, 1e-10}}) {
      const int n = c.n;
      CAPTURE(n);
      Parameters p;
      p.gamma = 0.7;
      p.eta1 = 0.3;
      p.eta2 = 0.5;
      // A non-planar curve with no symmetry, resolved at N = 128 after its equal-arclength
      // reparametrisation (spectral tail 1e-14, |X_alpha| uniform to 1e-10).
      Setup s(n, "(1 + 0.1*cos(2*a))*cos(a)", "(1 + 0.1*cos(2*a))*sin(a) + 0.05*sin(3*a)",
              "0.15*sin(2*a) + 0.1*cos(3*a)", p);
      s.initialise(2.0, [](double a) { return 0.5 * std::sin(a) + 0.3 * std::cos(2.0 * a); });
      const space::Filament& f = s.f();
      const SpectralGrid& grid = s.grid;
      const Field alpha = grid.nodes();
      const double s_alpha = f.scalar(s.u, s.rod->length()) / grid.period();
      auto d = [&](const Field& y) -> Field { return grid.derivative(y) / s_alpha; };

      // A generic inextensible motion: U, V given, mean(U k1 - V k2) removed along k1, W from
      // W_s = U k1 - V k2 with a mean sliding; a generic spin and a non-uniform force.
      kirchhoff::Rod r = s.rod->rod(grid, f, s.u);
      Field uu = 0.3 * alpha.sin() + 0.2 * (3.0 * alpha).cos();
      const Field vv = 0.25 * (2.0 * alpha).cos() - 0.1 * alpha.sin();
      uu -= ((uu * r.kappa1 - vv * r.kappa2).mean() / r.kappa1.square().mean()) * r.kappa1;
      const Field ww = 0.15 + s_alpha * grid.antiderivative(uu * r.kappa1 - vv * r.kappa2);
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector3d x_t = uu[j] * r.frame.n1.col(j) + vv[j] * r.frame.n2.col(j) + ww[j] * r.frame.t.col(j);
        for (std::size_t c = 0; c < 3; ++c) f.field(s.u, s.rod->velocity()[c])[j] = x_t[static_cast<Eigen::Index>(c)];
      }
      f.field(s.u, s.rod->spin()) = 0.2 * alpha.cos() + 0.1;
      Eigen::Matrix3Xd g(3, n);
      g.row(0) = (0.3 * alpha.sin()).matrix().transpose();
      g.row(1) = (0.2 * (2.0 * alpha).cos()).matrix().transpose();
      g.row(2).setConstant(0.5);

      const kirchhoff::ExternalForce force = [&](const Eigen::Matrix3Xd&) { return g; };
      State dudt = s.u;
      s.rod->rhs(grid, f, s.u, &force, dudt);
      const Field& tension = s.rod->tension(0);

      // Sample the intrinsic variables from the Cartesian state (rod() computes them from X and N1).
      r = s.rod->rod(grid, f, s.u);
      Field u1(n), v2(n), w(n), g1(n), g2(n), gt(n);
      for (int j = 0; j < n; ++j) {
        u1[j] = r.velocity.col(j).dot(r.frame.n1.col(j));
        v2[j] = r.velocity.col(j).dot(r.frame.n2.col(j));
        w[j] = r.velocity.col(j).dot(r.frame.t.col(j));
        g1[j] = g.col(j).dot(r.frame.n1.col(j));
        g2[j] = g.col(j).dot(r.frame.n2.col(j));
        gt[j] = g.col(j).dot(r.frame.t.col(j));
      }
      const Field &k1 = r.kappa1, &k2 = r.kappa2, &om = r.omega;
      const double ig = 1.0 / p.gamma;
      const Field k1s = d(k1), k2s = d(k2);
      // eq. (50), Sec. 1's forces (general Gamma) and Sec. 4's tension equation.
      const Field lambda1 = -d(v2) - u1 * om + w * k2;
      const Field lambda2 = d(u1) - v2 * om + w * k1;
      const Field f1 = -ig * k1s + (1.0 - ig) * om * k2;
      const Field f2 = ig * k2s + (1.0 - ig) * om * k1;
      const Field f1s = d(f1), f2s = d(f2);
      const Field rhs = 2.0 * k1 * f1s - 2.0 * k2 * f2s + k1s * f1 - k2s * f2 - om * (k1 * f2 + k2 * f1) -
                        (lambda1.square() + lambda2.square()) + k1 * g1 - k2 * g2 - d(gt);
      PeriodicSolver solver(grid);
      const Field intrinsic_tension = solver.solve(k1.square() + k2.square(), rhs, s_alpha);
      const double scale = intrinsic_tension.abs().maxCoeff();
      const double tension_error = (tension - intrinsic_tension).abs().maxCoeff() / scale;

      // The acceleration's frame components (Sec. 3 without the rotating-frame terms):
      //   X_tt . N1 = F1_s - omega F2 + k1 F_T - eta1 U + g1, X_tt . N2 = F2_s + omega F1 - k2 F_T - eta1 V + g2,
      //   X_tt . T = F_T,s - k1 F1 + k2 F2 - eta1 W + gT;  the frame rate N1_t = Lambda x N1:
      //   N1_t . T = -lambda2, N1_t . N2 = lambda3; and lambda3_t = omega_s - eta2 lambda3.
      const Field ft = intrinsic_tension;
      const Field a1 = f1s - om * f2 + k1 * ft - p.eta1 * u1 + g1;
      const Field a2 = f2s + om * f1 - k2 * ft - p.eta1 * v2 + g2;
      const Field at = d(ft) - k1 * f1 + k2 * f2 - p.eta1 * w + gt;
      double accel_error = 0.0, accel_scale = 0.0, frame_error = 0.0;
      for (int j = 0; j < n; ++j) {
        const auto& v = s.rod->velocity();
        const auto& n1 = s.rod->normal();
        const Eigen::Vector3d acc(f.field(dudt, v[0])[j], f.field(dudt, v[1])[j], f.field(dudt, v[2])[j]);
        const Eigen::Vector3d n1t(f.field(dudt, n1[0])[j], f.field(dudt, n1[1])[j], f.field(dudt, n1[2])[j]);
        const Eigen::Vector3d expected =
            a1[j] * r.frame.n1.col(j) + a2[j] * r.frame.n2.col(j) + at[j] * r.frame.t.col(j);
        accel_error = std::max(accel_error, (acc - expected).cwiseAbs().maxCoeff());
        accel_scale = std::max(accel_scale, expected.cwiseAbs().maxCoeff());
        frame_error =
            std::max({frame_error, std::abs(n1t.dot(r.frame.t.col(j)) + lambda2[j]),
                      std::abs(n1t.dot(r.frame.n2.col(j)) - r.lambda3[j]), std::abs(n1t.dot(r.frame.n1.col(j)))});
      }
      const double spin_error = (f.field(dudt, s.rod->spin()) - (d(om) - p.eta2 * r.lambda3)).abs().maxCoeff();
      MESSAGE("generic state, N = ", n, ": max |F_T| = ", scale, ", relative F_T difference = ", tension_error,
              "; acceleration ", accel_error / accel_scale, " (of ", accel_scale, "); frame rate ", frame_error,
              "; spin rate ", spin_error, "; extension ", extension(s), "; solver iterations ",
              s.rod->tension_stats().iterations);
      CHECK(tension_error < c.tension);
      CHECK(accel_error < c.acceleration * accel_scale);
      CHECK(frame_error < c.frame);
      CHECK(spin_error < 1e-12);
    }
  }

  TEST_CASE("cartesian: the largest stable RK4 step scales like h^2") {
    Parameters p;
    double previous = 0.0;
    for (const int n : {64, 128, 256}) {
      // Bending waves omega = q^2 / sqrt(Gamma), q up to N / 2 on L = 2 pi: RK4 reaches 2.83 on
      // the imaginary axis, so dt ~ 2.83 * 4 / N^2; bracket it by a factor 4 either side.
      // Measured: 3.04e-3, 7.36e-4, 1.78e-4 (dt N^2 = 12.5, 12.1, 11.7; 2 sqrt(2) / q^2 with
      // q = (N/2 - 1) 2 pi / L, the Nyquist mode being inert, gives 2.95e-3, 7.15e-4, 1.76e-4).
      // The ratios print as exactly 4.13 because the brackets scale by 4: the bisection's 1%
      // grid is the same relative grid at every N. `runner scan-dt` (share/docs/stability.md) on
      // the same ring gives 3.23e-3, 7.35e-4, 1.78e-4.
      const double guess = 11.3 / (static_cast<double>(n) * n);
      const double dt = largest_stable_dt(n, guess / 4.0, guess * 4.0, p);
      MESSAGE("N = ", n, ": largest stable RK4 dt = ", dt, " (dt N^2 = ", dt * n * n, ")",
              previous > 0.0 ? ", ratio to N / 2: " + std::to_string(previous / dt) : "");
      if (previous > 0.0) CHECK(previous / dt == doctest::Approx(4.0).epsilon(0.1));
      previous = dt;
    }
  }
}
