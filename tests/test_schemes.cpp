// Every scheme's observed order, on linear stiff problems with exact solutions: a diffusive
// 1x1 block and a dispersive 2x2 block, both with an explicit part and a symbol that depends
// on an explicitly evolved scalar (as the kappa-L symbols depend on L); the additive
// Runge-Kutta pairs also on forced (Prothero-Robinson) blocks in the stiff regime |lambda| dt >> 1.
// The pairs' tables are checked against the order conditions, and the stability properties the
// models' refusals ask about against the tables.
#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

#include "strand/time/scheme.hpp"
#include "strand/time/stepper.hpp"

namespace {

using namespace strand;

// The stiff block of the test models: u, or (u, v) when dispersive; their right-hand sides take
// second derivatives at once, which keep the Nyquist mode.
std::vector<StiffBlock> blocks(const StateLayout& layout, bool dispersive) {
  if (dispersive) return {{{layout.field("u"), layout.field("v")}, true}};
  return {{{layout.field("u")}, true}};
}

// Fields u (and v for the dispersive case); scalar L with L_t = lambda L.
// Diffusive:  u_t = -D L k^2 u + c u                    (stiff: -D L k^2; explicit: c u)
// Dispersive: (u, v)_t = q_k [[0, 1], [-1, 0]] (u, v) + c (u, v),  q_k = D L k^2.
class LinearTest final : public Model {
 public:
  explicit LinearTest(bool dispersive) : dispersive_(dispersive), grid_(16, 2.0 * std::numbers::pi) {
    layout_ = std::make_shared<StateLayout>(
        StateLayout{dispersive ? std::vector<std::string>{"u", "v"} : std::vector<std::string>{"u"}, {"L"}});
  }
  void declare(ConfigSpec&) const override {}
  void configure(const Config&, const SpectralGrid&) override {}
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override {
    State s(layout_, grid_.size());
    const Field a = grid_.nodes();
    s.field(0) = a.cos() + 0.5 * (2.0 * a).sin();
    if (dispersive_) s.field(1) = 0.3 * (2.0 * a).cos();
    s.scalar(0) = 1.0;
    return s;
  }
  void rhs(double, const State& u, State& dudt) override {
    const double L = u.scalar(0);
    if (!dispersive_) {
      dudt.field(0) = D * L * grid_.derivative(u.field(0), 2) + c * u.field(0);
    } else {
      // q_k multiplies -d^2/da^2 for each mode: q_k f = -D L f_aa.
      dudt.field(0) = -D * L * grid_.derivative(u.field(1), 2) + c * u.field(0);
      dudt.field(1) = D * L * grid_.derivative(u.field(0), 2) + c * u.field(1);
    }
    dudt.scalar(0) = lambda * L;
  }
  std::vector<StiffBlock> stiff_blocks() const override { return blocks(*layout_, dispersive_); }
  // Frozen: no parameter, so the symbol stays at L = 1 and the rest is explicit.
  void stiff_parameters(const State& predicted, std::vector<double>& p) const override {
    if (!frozen_symbol) p.push_back(predicted.scalar(0));
  }
  void stiff_symbol(std::size_t, int k, const std::vector<double>& p, StiffMatrix& a) const override {
    ++symbol_calls;
    const double q = nan_symbol ? std::numeric_limits<double>::quiet_NaN() : D * (p.empty() ? 1.0 : p[0]) * k * k;
    if (dispersive_) {
      a(0, 1) = q;
      a(1, 0) = -q;
    } else {
      a(0, 0) = -q;
    }
  }
  std::vector<CurveGeometry> geometry(const State&) override { return {}; }

  // Exact solution at time t.
  State exact(double t) const {
    State s(layout_, grid_.size());
    const double L = std::exp(lambda * t), int_L = (L - 1.0) / lambda;
    const Field a = grid_.nodes();
    auto phase = [&](int k) { return D * k * k * int_L; };  // int_0^t q_k
    const double g = std::exp(c * t);
    if (!dispersive_) {
      s.field(0) = g * (std::exp(-phase(1)) * a.cos() + 0.5 * std::exp(-phase(2)) * (2.0 * a).sin());
    } else {
      // (u, v)_k rotates: u = u0 cos(phi) + v0 sin(phi), v = v0 cos(phi) - u0 sin(phi).
      const double p1 = phase(1), p2 = phase(2);
      s.field(0) =
          g * (a.cos() * std::cos(p1) + (0.5 * (2.0 * a).sin() * std::cos(p2) + 0.3 * (2.0 * a).cos() * std::sin(p2)));
      s.field(1) =
          g * (-a.cos() * std::sin(p1) + (0.3 * (2.0 * a).cos() * std::cos(p2) - 0.5 * (2.0 * a).sin() * std::sin(p2)));
    }
    s.scalar(0) = L;
    return s;
  }

  static constexpr double D = 1.0, c = -0.4, lambda = 0.5;
  bool frozen_symbol = false;
  bool nan_symbol = false;  // a NaN symbol (a model's failure the step must not hide)
  mutable long symbol_calls = 0;

 private:
  bool dispersive_;
  SpectralGrid grid_;
  std::shared_ptr<StateLayout> layout_;
};

// A stiff mode driven by a smooth forcing: u_t = A (u - phi) + phi_t + c (u - phi), exact
// u = phi, with the stiff part A u treated implicitly and the rest (-A phi + phi_t + c (u - phi))
// explicitly. phi excites the modes k = 1 and k = K = 30, the second with amplitude 1/K^2, so the
// explicit forcing is of order one in both while the second mode has |lambda| dt = L K^2 dt
// >> 1 (22 to 45 at the steps used): its solution is the quasi-static response to the forcing,
// where an implicit part of low stage order loses accuracy. Diffusive: A = D L d^2/da^2;
// dispersive: the 2x2 rotation block of LinearTest (eigenvalues +- i L k^2).
class ForcedStiff final : public Model {
 public:
  explicit ForcedStiff(bool dispersive) : dispersive_(dispersive), grid_(64, 2.0 * std::numbers::pi) {
    layout_ = std::make_shared<StateLayout>(
        StateLayout{dispersive ? std::vector<std::string>{"u", "v"} : std::vector<std::string>{"u"}, {"L"}});
  }
  void declare(ConfigSpec&) const override {}
  void configure(const Config&, const SpectralGrid&) override {}
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override { return exact(0.0); }
  // phi and phi_t at time t, for field f.
  Field phi(int f, double t, bool rate) const {
    const Field a = grid_.nodes();
    const double w1 = f == 0 ? 1.0 : 2.0, w2 = f == 0 ? 3.0 : 0.5, s = 1.0 / (K * K);
    if (rate) return w1 * std::cos(w1 * t) * a.cos() - s * w2 * std::sin(w2 * t) * (K * a).sin();
    return std::sin(w1 * t) * a.cos() + s * std::cos(w2 * t) * (K * a).sin() + 0.2;
  }
  void rhs(double t, const State& u, State& dudt) override {
    const double L = u.scalar(0);
    const int nf = dispersive_ ? 2 : 1;
    for (int f = 0; f < nf; ++f) {
      const Field e = u.field(f) - phi(f, t, false);
      Field ae;  // A (u - phi)
      if (!dispersive_)
        ae = D * L * grid_.derivative(e, 2);
      else
        ae = (f == 0 ? -1.0 : 1.0) * D * L * grid_.derivative(u.field(1 - f) - phi(1 - f, t, false), 2);
      dudt.field(f) = ae + phi(f, t, true) + c * e;
    }
    dudt.scalar(0) = lambda * L;
  }
  std::vector<StiffBlock> stiff_blocks() const override { return blocks(*layout_, dispersive_); }
  void stiff_parameters(const State& predicted, std::vector<double>& p) const override {
    p.push_back(predicted.scalar(0));
  }
  void stiff_symbol(std::size_t, int k, const std::vector<double>& p, StiffMatrix& a) const override {
    const double q = D * p[0] * k * k;
    if (dispersive_) {
      a(0, 1) = q;
      a(1, 0) = -q;
    } else {
      a(0, 0) = -q;
    }
  }
  std::vector<CurveGeometry> geometry(const State&) override { return {}; }
  State exact(double t) const {
    State s(layout_, grid_.size());
    for (int f = 0; f < s.field_count(); ++f) s.field(f) = phi(f, t, false);
    s.scalar(0) = std::exp(lambda * t);
    return s;
  }
  static constexpr double D = 1.0, K = 30.0, c = -0.4, lambda = 0.5;

 private:
  bool dispersive_;
  SpectralGrid grid_;
  std::shared_ptr<StateLayout> layout_;
};

template <class M>
double error_at(M& m, const ImexScheme& scheme, int steps, double t_end, int n = 16) {
  const SpectralGrid grid(n, 2.0 * std::numbers::pi);
  const double dt = t_end / steps;
  Stepper stepper(m, grid, scheme, dt);
  State u = m.initial_state();
  for (int n = 0; n < steps; ++n) stepper.step(u, n * dt);
  return (u.data - m.exact(t_end).data).abs().maxCoeff();
}

void check_orders(bool dispersive) {
  LinearTest m(dispersive);
  for (const auto& scheme : schemes()) {
    CAPTURE(scheme.name);
    CAPTURE(dispersive);
    const double e1 = error_at(m, scheme, 40, 1.0);
    const double e2 = error_at(m, scheme, 80, 1.0);
    const double observed = std::log2(e1 / e2);
    MESSAGE(std::string(scheme.name), std::string(dispersive ? " dispersive" : " diffusive"), ": errors ", e1, ", ", e2,
            " -> order ", observed);
    CHECK(e2 < 0.1);  // converging, not merely of the right slope
    CHECK(std::abs(observed - scheme.order) < 0.3);
  }
}

// Order conditions of an additive Runge-Kutta pair with shared c (Kennedy & Carpenter
// 2003, Sec. 3): for every rooted tree of order <= p with its inner vertices coloured explicit
// or implicit, b . Phi = 1 / gamma(tree). The leaves reduce to c because both tables have row
// sums c (checked first).
struct Tables {
  Eigen::MatrixXd e, i;
  Eigen::VectorXd c;
};
Tables tables(const ArkTableau& t) {
  const int s = t.stages;
  Tables out{Eigen::MatrixXd(s, s), Eigen::MatrixXd(s, s), Eigen::VectorXd(s)};
  for (int r = 0; r < s; ++r) {
    out.c[r] = t.c[static_cast<std::size_t>(r)];
    for (int k = 0; k < s; ++k) {
      out.e(r, k) = t.ae[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
      out.i(r, k) = t.ai[static_cast<std::size_t>(r)][static_cast<std::size_t>(k)];
    }
  }
  return out;
}
// The largest |b . Phi - 1/gamma| over the coloured trees of order q exactly.
double order_defect(const Tables& t, const Eigen::VectorXd& b, int q) {
  const Eigen::VectorXd& c = t.c;
  const std::array<const Eigen::MatrixXd*, 2> a{&t.e, &t.i};
  double worst = 0.0;
  auto check = [&](double value, double exact) { worst = std::max(worst, std::abs(value - exact)); };
  if (q == 1) check(b.sum(), 1.0);
  if (q == 2) check(b.dot(c), 0.5);
  if (q == 3) {
    check(b.dot(c.cwiseProduct(c)), 1.0 / 3.0);
    for (const auto* x : a) check(b.dot(*x * c), 1.0 / 6.0);
  }
  if (q == 4) {
    check(b.dot(c.cwiseProduct(c).cwiseProduct(c)), 0.25);
    for (const auto* x : a) {
      check(b.dot(c.cwiseProduct(*x * c)), 1.0 / 8.0);
      check(b.dot(*x * c.cwiseProduct(c)), 1.0 / 12.0);
      for (const auto* y : a) check(b.dot(*x * (*y * c)), 1.0 / 24.0);
    }
  }
  return worst;
}

// |R(iy)| of a Runge-Kutta table on y' = lambda y, R(z) = 1 + z b^T (I - z A)^{-1} 1.
double rk_amplification(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, std::complex<double> z) {
  const auto s = a.rows();
  const Eigen::MatrixXcd m = Eigen::MatrixXcd::Identity(s, s) - z * a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = m.partialPivLu().solve(Eigen::VectorXcd::Ones(s));
  return std::abs(1.0 + z * b.cast<std::complex<double>>().dot(x));
}
// The largest root of sum_j (a_j - z b_j - w c_j) zeta^{s-j} for a multistep scheme: explicit
// part alone (w = 0) or implicit part alone (z = 0).
double multistep_amplification(const ImexScheme& s, std::complex<double> z, std::complex<double> w) {
  const int n = s.steps;
  std::vector<std::complex<double>> p(static_cast<std::size_t>(n + 1));
  for (int j = 0; j <= n; ++j) {
    const auto u = static_cast<std::size_t>(j);
    p[u] = s.a[u] - z * s.b[u] - w * s.c[u];
  }
  Eigen::MatrixXcd companion = Eigen::MatrixXcd::Zero(n, n);
  for (int j = 0; j < n; ++j) companion(0, j) = -p[static_cast<std::size_t>(j + 1)] / p[0];
  for (int j = 1; j < n; ++j) companion(j, j - 1) = 1.0;
  return companion.eigenvalues().cwiseAbs().maxCoeff();
}
double explicit_amplification(const ImexScheme& s, double y) {
  const std::complex<double> z(0.0, y);
  if (s.multistep()) return multistep_amplification(s, z, 0.0);
  if (s.additive_rk()) {
    const Tables t = tables(*s.ark);
    Eigen::VectorXd b(t.c.size());
    for (int k = 0; k < b.size(); ++k) b[k] = s.ark->explicit_b()[static_cast<std::size_t>(k)];
    return rk_amplification(t.e, b, z);
  }
  // rk4: 1 + z + z^2/2 + z^3/6 + z^4/24
  return std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0);
}
double implicit_amplification(const ImexScheme& s, std::complex<double> w) {
  if (s.multistep()) return multistep_amplification(s, 0.0, w);
  const Tables t = tables(*s.ark);
  Eigen::VectorXd b(t.c.size());
  for (int k = 0; k < b.size(); ++k) b[k] = s.ark->b[static_cast<std::size_t>(k)];
  return rk_amplification(t.i, b, w);
}

// Errors at 20, 40, 80, 160 and 320 steps to t = 1 on a forced stiff block.
std::vector<double> forced_errors(bool dispersive, const ImexScheme& scheme) {
  ForcedStiff m(dispersive);
  std::vector<double> errors;
  for (int n = 20; n <= 320; n *= 2) {
    errors.push_back(error_at(m, scheme, n, 1.0, 64));
    MESSAGE(std::string(scheme.name), std::string(dispersive ? " forced dispersive" : " forced diffusive"), ": ", n,
            " steps (|lambda| dt = ", 900.0 / n, "), error ", errors.back());
  }
  return errors;
}

// u_t = 0 for one field with no stiff part: with a filter, only the filter acts.
class Still final : public Model {
 public:
  Still() : grid_(32, 2.0 * std::numbers::pi) {}
  void declare(ConfigSpec&) const override {}
  void configure(const Config&, const SpectralGrid&) override {}
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override {
    State s(layout_, grid_.size());
    const Field a = grid_.nodes();
    s.field(0) = 1.0 + a.cos() + (6.0 * a).sin() + (12.0 * a).cos();
    return s;
  }
  void rhs(double, const State&, State& dudt) override { dudt.data.setZero(); }
  std::vector<StiffBlock> stiff_blocks() const override { return {}; }
  std::vector<CurveGeometry> geometry(const State&) override { return {}; }
  // The state after time t of damping mode k at the filter's rate(k) (exactly rho^(t / step)).
  State filtered(const Filter& filter, double t) const {
    State s(layout_, grid_.size());
    const Field a = grid_.nodes();
    auto decay = [&](int k) { return std::exp(-filter.rate(k, grid_.size()) * t); };
    s.field(0) = 1.0 + decay(1) * a.cos() + decay(6) * (6.0 * a).sin() + decay(12) * (12.0 * a).cos();
    return s;
  }

 private:
  SpectralGrid grid_;
  std::shared_ptr<StateLayout> layout_ = std::make_shared<StateLayout>(StateLayout{{"u"}, {}});
};

// The error after time 0.1 in n steps of a scheme with an exponential filter for step 0.01.
double filter_error(const ImexScheme& scheme, int n) {
  Still m;
  const SpectralGrid grid(32, 2.0 * std::numbers::pi);
  Filter filter;
  filter.kind = FilterKind::exponential;
  filter.order = 4;
  filter.strength = 2.0;
  filter.step = 0.01;
  filter.in_stiff_part = true;  // (multistep schemes ignore it)
  const double h = 0.1 / n;
  Stepper stepper(m, grid, scheme, h, filter);
  State u = m.initial_state();
  for (int i = 0; i < n; ++i) stepper.step(u, i * h);
  return (u.data - m.filtered(filter, 0.1).data).abs().maxCoeff();
}

}  // namespace

TEST_SUITE("schemes") {
  TEST_CASE("a field negligible against the state is not a blow-up by its own tail; a growing tail is") {
    // kappa: a smooth field of amplitude 3; spin: a decaying field carrying a steady tail 5e-6
    // (Fig. 16 at eta1 = 15.2 near rest: spin amplitude 2.8e-4, its tail 5.2e-6).
    const int n = 256;
    SpectralGrid grid(n, 2 * std::numbers::pi);
    const auto layout = std::make_shared<StateLayout>(StateLayout{{"kappa", "spin"}, {}});
    const auto state = [&](double spin, double tail) {
      State u(layout, n);
      for (int j = 0; j < n; ++j) {
        const double a = 2 * std::numbers::pi * j / n;
        u.field(0)[j] = 3.0 + std::cos(2 * a);
        u.field(1)[j] = spin * std::cos(3 * a) + tail * std::cos(120 * a);
      }
      return u;
    };
    // Dying away: the spin's own tail fraction is 1.9e-2 at 2.8e-4 and 1 at 1e-8, but against
    // the floor 1e-2 x 3.2 it stays below 1e-3.
    for (double spin : {2.8e-4, 1e-6, 1e-8, 0.0}) CHECK(largest_tail_fraction(grid, state(spin, 5.2e-6)) < 1e-3);
    // A rod in contact (Fig. 15 at eta2 = 2, t = 9.4): spin 7.7e-3 with a tail 3.9e-4 inherited
    // from the state's, 5 % of its own amplitude (the old floor's blow-up), 1.2 % of the floor.
    CHECK(largest_tail_fraction(grid, state(7.7e-3, 3.9e-4)) < 0.02);
    // Growth: a tail that has reached a few 1e-2 of the state's scale is seen, whatever the field's size.
    CHECK(largest_tail_fraction(grid, state(1e-8, 0.3)) > 0.9);
    CHECK(largest_tail_fraction(grid, state(0.1, 0.02)) > 0.1);
  }

  TEST_CASE("the exponential filter damps by the same amount per unit time whatever the step count") {
    // Multistep schemes apply rho^(h / step) after each step: on u_t = 0, IMEX Euler (which
    // keeps u) is then exact for every h. The additive Runge-Kutta pairs integrate
    // u_t = -rate(k) u with their stiff part: to their order.
    for (int n : {10, 7, 40}) CHECK(filter_error(scheme_by_name("sbdf1"), n) < 1e-14);
    for (const auto& scheme : schemes()) {
      if (!scheme.additive_rk()) continue;
      CAPTURE(scheme.name);
      const double e1 = filter_error(scheme, 20), e2 = filter_error(scheme, 40);
      MESSAGE(std::string(scheme.name), " filter as damping: errors ", e1, ", ", e2, " -> order ", std::log2(e1 / e2));
      CHECK(e1 < 1e-2);
      CHECK(std::abs(std::log2(e1 / e2) - scheme.order) < 0.3);
    }
  }

  TEST_CASE("every additive Runge-Kutta pair satisfies the order conditions of its order and embedding") {
    for (const auto& scheme : schemes()) {
      if (!scheme.additive_rk()) continue;
      CAPTURE(scheme.name);
      const ArkTableau& tab = *scheme.ark;
      const Tables t = tables(tab);
      const int s = tab.stages;
      Eigen::VectorXd b(s), bhat(s), be(s), behat(s);
      for (int k = 0; k < s; ++k) {
        const auto u = static_cast<std::size_t>(k);
        b[k] = tab.b[u], bhat[k] = tab.bhat[u], be[k] = tab.explicit_b()[u], behat[k] = tab.explicit_bhat()[u];
      }
      // Shape: explicit strictly lower, ESDIRK with an explicit first stage and one diagonal
      // value, stiffly accurate (last implicit row = b), both row sums = c, entries past s zero.
      for (int r = 0; r < s; ++r) {
        CHECK(std::abs(t.e.row(r).sum() - t.c[r]) < 1e-15);
        CHECK(std::abs(t.i.row(r).sum() - t.c[r]) < 1e-15);
        for (int k = r; k < s; ++k) CHECK(t.e(r, k) == 0.0);
        for (int k = r + 1; k < s; ++k) CHECK(t.i(r, k) == 0.0);
        CHECK(t.i(r, r) == (r == 0 ? 0.0 : t.i(1, 1)));
      }
      CHECK((t.i.row(s - 1).transpose() - b).cwiseAbs().maxCoeff() == 0.0);
      for (int k = s; k < ArkTableau::max_stages; ++k) CHECK(tab.b[static_cast<std::size_t>(k)] == 0.0);
      // A tree's weights are those of its root's colour (be for an explicit root, b for an
      // implicit one); its inner vertices take either table (order_defect loops over both).
      for (int q = 1; q <= scheme.order; ++q) {
        CAPTURE(q);
        CHECK(order_defect(t, b, q) < 1e-14);
        CHECK(order_defect(t, be, q) < 1e-14);
      }
      for (int q = 1; q <= tab.embedded_order; ++q) {
        CAPTURE(q);
        CHECK(order_defect(t, bhat, q) < 1e-14);
        CHECK(order_defect(t, behat, q) < 1e-14);
      }
      // The embedding is of exactly its order, so b - bhat estimates the error.
      CHECK(order_defect(t, bhat, tab.embedded_order + 1) > 1e-4);
      CHECK(order_defect(t, behat, tab.embedded_order + 1) > 1e-4);
    }
  }

  TEST_CASE("the stability properties in the scheme table are those of its coefficients") {
    for (const auto& scheme : schemes()) {
      CAPTURE(scheme.name);
      // explicit_imaginary_limit: stable below it, amplifying just past it (or at once for 0).
      const double limit = scheme.explicit_imaginary_limit;
      for (int k = 1; k < 50 && limit > 0.0; ++k) {
        const double y = k * limit / 50.0;
        CAPTURE(y);
        CHECK(explicit_amplification(scheme, y) <= 1.0 + 1e-9);
      }
      const double past = limit > 0.0 ? 1.02 * limit : 0.1;
      CHECK(explicit_amplification(scheme, past) > 1.0 + 1e-9);
      if (scheme.explicit_rk()) continue;
      // imaginary_axis_stable and stiff_decay of the implicit part.
      double worst = 0.0;
      for (double y = 1e-3; y < 1e4; y *= 1.05)
        worst = std::max(worst, implicit_amplification(scheme, std::complex<double>(0.0, y)));
      CHECK((worst <= 1.0 + 1e-9) == scheme.imaginary_axis_stable);
      CHECK((implicit_amplification(scheme, -1e6) < 0.5) == scheme.stiff_decay);
    }
  }

  // In the stiff regime the pairs lose order (their stage order is 2): measured from 20 to 320
  // steps, ark324 converges at order 2.2 (|lambda| dt = 45 .. 5.6) and ark436 stays near 4e-6
  // up to |lambda| dt ~ 10 before its order recovers (Kennedy & Carpenter 2003, Sec. 2.3, on
  // stage order). What holds for all: no instability at |lambda| dt = 45 on either axis, and
  // convergence through the transition.
  TEST_CASE("the additive Runge-Kutta pairs stay stable and converge on forced blocks with |lambda| dt >> 1") {
    for (const auto& scheme : schemes()) {
      if (!scheme.additive_rk()) continue;
      CAPTURE(scheme.name);
      for (bool dispersive : {false, true}) {
        CAPTURE(dispersive);
        const std::vector<double> e = forced_errors(dispersive, scheme);
        CHECK(e.front() < 1e-2);
        CHECK(e.back() < e.front() / 16.0);
      }
    }
  }

  TEST_CASE("the embedded error estimate tracks the embedded solution's true local error within a factor of 10") {
    for (const auto& scheme : schemes()) {
      if (!scheme.embedded()) continue;
      for (bool dispersive : {false, true}) {
        LinearTest m(dispersive);
        const SpectralGrid grid(16, 2.0 * std::numbers::pi);
        for (double h : {0.2, 0.1, 0.05, 0.025}) {
          CAPTURE(scheme.name);
          CAPTURE(dispersive);
          CAPTURE(h);
          Stepper stepper(m, grid, scheme, h);
          State u = m.initial_state();
          stepper.step(u, 0.0, h);
          const Eigen::ArrayXd estimate = stepper.last_error().data;
          const Eigen::ArrayXd embedded = u.data - estimate;  // the embedded solution
          const double truth = (embedded - m.exact(h).data).abs().maxCoeff();
          const double ratio = estimate.abs().maxCoeff() / truth;
          MESSAGE(std::string(scheme.name), std::string(dispersive ? " dispersive" : " diffusive"), " h = ", h,
                  ": estimate / true local error = ", ratio);
          CHECK(ratio > 0.1);
          CHECK(ratio < 10.0);
        }
      }
    }
  }

  TEST_CASE(
      "a first-same-as-last pair takes s - 1 right-hand sides a step, and a stepper restored from its history "
      "continues it to the bit") {
    for (const auto& scheme : schemes()) {
      if (!scheme.additive_rk() || !scheme.ark->last_stage_is_step()) continue;
      CAPTURE(scheme.name);
      LinearTest m(true);
      const SpectralGrid grid(16, 2.0 * std::numbers::pi);
      const double dt = 0.05;
      Stepper a(m, grid, scheme, dt);
      State u = m.initial_state();
      for (int n = 0; n < 10; ++n) a.step(u, n * dt);
      CHECK(a.rhs_evaluations() == 1 + 10 * (scheme.ark->stages - 1));
      Stepper b(m, grid, scheme, dt);
      CheckpointWriter history;
      a.save_history(history);
      CheckpointReader saved(history.records(), "history.bin");
      b.load_history(saved);
      State w = u;
      for (int n = 10; n < 15; ++n) a.step(u, n * dt), b.step(w, n * dt);
      CHECK((u.data == w.data).all());
      CHECK(b.rhs_evaluations() == 5 * (scheme.ark->stages - 1));
    }
  }

  TEST_CASE("every scheme shows its design order on a diffusive block with an L-dependent symbol") {
    check_orders(false);
  }
  TEST_CASE("every scheme shows its design order on a dispersive 2x2 block") { check_orders(true); }

  TEST_CASE("unknown scheme names list the valid ones") {
    CHECK_THROWS_WITH_AS(scheme_by_name("sbdf5"), doctest::Contains("valid: sbdf1, sbdf2"), InputError);
  }

  TEST_CASE("the stepper asks for the symbols again only when the stiff parameters change") {
    for (const std::string name : {"sbdf2", "ark324"}) {
      CAPTURE(name);
      LinearTest frozen(true), following(true);
      frozen.frozen_symbol = true;
      const SpectralGrid grid(16, 2.0 * std::numbers::pi);
      const double dt = 0.01;
      Stepper a(frozen, grid, scheme_by_name(name), dt), b(following, grid, scheme_by_name(name), dt);
      State u = frozen.initial_state(), v = following.initial_state();
      const int steps = 50;
      for (int i = 0; i < steps; ++i) a.step(u, i * dt), b.step(v, i * dt);
      CHECK(frozen.symbol_calls == grid.modes());            // one table for the whole run
      CHECK(following.symbol_calls > steps * grid.modes());  // L changes every stage
      // Both splits are consistent: the frozen symbol only moves part of the stiff term into
      // the explicit remainder, and both runs land on the exact solution to the scheme's error
      // (sbdf2: order 2, ark324: 3).
      const State exact = following.exact(steps * dt);
      const double bound = 10.0 * std::pow(dt, scheme_by_name(name).order);  // measured: 4-6 and 1-2.4 dt^p
      CHECK((u.data - exact.data).abs().maxCoeff() < bound);
      CHECK((v.data - exact.data).abs().maxCoeff() < bound);
    }
  }

  TEST_CASE("a NaN symbol reaches the solve: the step is not finite") {
    for (const bool dispersive : {false, true}) {
      for (const std::string name : {"sbdf2", "ark324"}) {
        CAPTURE(dispersive);
        CAPTURE(name);
        LinearTest m(dispersive);
        m.nan_symbol = true;
        const SpectralGrid grid(16, 2.0 * std::numbers::pi);
        Stepper stepper(m, grid, scheme_by_name(name), 0.01);
        State u = m.initial_state();
        stepper.step(u, 0.0);
        CHECK_FALSE(u.data.isFinite().all());
      }
    }
  }

  TEST_CASE("the stiff part the kernel applies is the model's symbol") {
    LinearTest m(false);
    const SpectralGrid grid(16, 2.0 * std::numbers::pi);
    Stepper stepper(m, grid, scheme_by_name("sbdf2"), 0.1);
    const State u = m.initial_state();
    const State au = stepper.stiff_part(u);
    const Field a = grid.nodes();
    CHECK((au.field(0) - (-a.cos() - 0.5 * 4.0 * (2.0 * a).sin())).abs().maxCoeff() < 1e-13);
  }
}
