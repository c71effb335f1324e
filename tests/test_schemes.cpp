// Every scheme's observed order, on linear stiff problems with exact solutions: a diffusive
// 1x1 block and a dispersive 2x2 block, both with an explicit part and a symbol that depends
// on an explicitly evolved scalar (as the kappa-L symbols depend on L).
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "strand/scheme.hpp"
#include "strand/stepper.hpp"

namespace {

using namespace strand;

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
  std::vector<StiffBlock> stiff_blocks() const override {
    if (dispersive_) return {{{0, 1}}};
    return {{{0}}};
  }
  void prepare_stiff(const State& predicted) override { length_ = predicted.scalar(0); }
  void stiff_symbol(std::size_t, int k, StiffMatrix& a) const override {
    const double q = D * length_ * k * k;
    if (dispersive_) {
      a(0, 1) = q;
      a(1, 0) = -q;
    } else {
      a(0, 0) = -q;
    }
  }
  std::vector<Diagnostic> diagnostic_columns() const override { return {}; }
  std::vector<double> diagnostics(double, const State&) override { return {}; }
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

 private:
  bool dispersive_;
  SpectralGrid grid_;
  std::shared_ptr<StateLayout> layout_;
  double length_ = 1.0;
};

double error_at(LinearTest& m, const ImexScheme& scheme, int steps, double t_end) {
  const SpectralGrid grid(16, 2.0 * std::numbers::pi);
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
    MESSAGE(std::string(scheme.name), (dispersive ? " dispersive" : " diffusive"), ": errors ", e1, ", ", e2,
            " -> order ", observed);
    CHECK(e2 < 0.1);  // converging, not merely of the right slope
    CHECK(std::abs(observed - scheme.order) < 0.3);
  }
}

}  // namespace

TEST_SUITE("schemes") {
  TEST_CASE("every scheme shows its design order on a diffusive block with an L-dependent symbol") {
    check_orders(false);
  }
  TEST_CASE("every scheme shows its design order on a dispersive 2x2 block") { check_orders(true); }

  TEST_CASE("unknown scheme names list the valid ones") {
    CHECK_THROWS_WITH_AS(scheme_by_name("sbdf5"), doctest::Contains("valid: sbdf1, sbdf2"), InputError);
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
