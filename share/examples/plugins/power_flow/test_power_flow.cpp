// power_flow: the exact circle law, the stiff symbol against the linearised right-hand side,
// and the velocity laws the kernel refuses.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "strand/error.hpp"
#include "strand/geometry/plane_flow.hpp"
#include "strand/testing.hpp"

extern const char strand_power_flow_default_toml[];
extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;
constexpr double pi = std::numbers::pi;

Record run(const std::vector<std::string>& sets) {
  ModelPtr model = make_model(strand_plugin_entry());
  return record(*model, strand_power_flow_default_toml, sets);
}

// On a circle of radius R, kappa = 1/R and U = c R^-p inwards: R_t = -c R^-p, so
// R^(p+1)(t) = R0^(p+1) - (p+1) c t.
double exact_length(double p, double c, double r0, double t) {
  return 2 * pi * std::pow(std::pow(r0, p + 1) - (p + 1) * c * t, 1 / (p + 1));
}

// An x-periodic graph y = 0.1 sin 2 pi x: its curvature changes sign.
const std::vector<std::string> wave = {"curve.x=\"a\"",   "curve.y=\"0.1*sin(2*pi*a)\"", "curve.shift=[1.0, 0.0]",
                                       "time.t_end=0.02", "output.every=0.01",           "time.dt=1e-4"};

// A unit circle, for the velocity laws of this suite that have no [model] p and c.
const char* circle = R"toml(
[grid]
N = 64
[time]
dt = 0.001
t_end = 0.1
[output]
every = 0.05
[curve]
x = "cos(2*pi*a)"
y = "sin(2*pi*a)"
)toml";

}  // namespace

TEST_SUITE("power_flow") {
  TEST_CASE("the unit circle under kappa^3 follows R^4 = 1 - 4t: L to 1e-6 at dt = 1e-3") {
    const Record s = run({});
    INFO(s.result.message);
    REQUIRE_FALSE(s.result.blew_up);
    for (double t : {0.05, 0.1, 0.15, 0.2}) {
      CAPTURE(t);
      // SBDF4's truncation error: 1.8e-6 absolute at dt = 1.25e-3, t = 0.2 (next case).
      CHECK(std::abs(s.at(t, "L") - exact_length(3, 1, 1, t)) / exact_length(3, 1, 1, t) < 1e-6);
    }
  }

  TEST_CASE("c = 2, p = 2 on a circle of radius 2: L(t) follows R^3 = 8 - 6t to 1e-6") {
    const Record s = run({"model.p=2.0", "model.c=2.0", "curve.x=\"2*cos(2*pi*a)\"", "curve.y=\"2*sin(2*pi*a)\""});
    INFO(s.result.message);
    REQUIRE_FALSE(s.result.blew_up);
    CHECK(std::abs(s.at(0.2, "L") - exact_length(2, 2, 2, 0.2)) / exact_length(2, 2, 2, 0.2) < 1e-6);
  }

  TEST_CASE("L(0.2) converges at SBDF4's fourth order on the circle (error ratio >= 12 when dt halves)") {
    const double exact = exact_length(3, 1, 1, 0.2);
    const double e1 = std::abs(run({"time.dt=0.0025"}).at(0.2, "L") - exact);
    const double e2 = std::abs(run({"time.dt=0.00125"}).at(0.2, "L") - exact);
    MESSAGE("L(0.2) errors: dt = 0.0025: ", e1, ", dt = 0.00125: ", e2, ", observed order ", std::log2(e1 / e2));
    CHECK(e1 / e2 >= 12.0);
  }

  TEST_CASE("the declared stiff symbol -3 kappa^2 q^2 is the linearised right-hand side at high modes") {
    ModelPtr model = make_model(strand_plugin_entry());
    // Lower-order terms (kappa^2 U) leave 5 / (3 K^2) of it on the unit circle.
    const double misfit = testing::stiff_symbol_misfit(*model, strand_power_flow_default_toml, {16, 24, 31});
    MESSAGE("largest relative misfit at K = 16, 24, 31: ", misfit, " (5 / (3 16^2) = ", 5.0 / (3 * 16 * 16), ")");
    CHECK(misfit < 1e-2);
  }

  TEST_CASE("the check fails for a wrong symbol: kappa^3 declared with the curve-shortening coefficient 1") {
    struct WrongLead final : plane::FlowModel {
      Field normal_velocity(const plane::FlowInput& in) const override { return in.kappa().cube(); }
      plane::LeadingOrder leading_order(const plane::FlowInput& in) const override {
        return {2, Field::Ones(in.kappa().size())};
      }
    } wrong;
    CHECK(testing::stiff_symbol_misfit(wrong, circle, {16, 24, 31}) > 0.5);
  }

  TEST_CASE("a q^4 leading order: U = -kappa_ss declares the symbol -q^4, and the check agrees") {
    // A surface-diffusion-like law; on the unit circle the lower-order kappa^2 U leaves 1/K^2.
    struct SurfaceDiffusion final : plane::FlowModel {
      Field normal_velocity(const plane::FlowInput& in) const override { return -in.d_ds(in.d_ds(in.kappa())); }
      plane::LeadingOrder leading_order(const plane::FlowInput& in) const override {
        return {4, Field::Ones(in.kappa().size())};
      }
    } model;
    CHECK(testing::stiff_symbol_misfit(model, circle, {16, 24, 31}) < 1e-2);
  }

  TEST_CASE("at N = 64 and N = 256 with dt = 1e-3 the circle runs to t = 0.2 (the README's example)") {
    for (const char* n : {"grid.N=64", "grid.N=256"}) {
      CAPTURE(n);
      const Record s = run({n});
      REQUIRE_FALSE(s.result.blew_up);
      CHECK(s.t.back() == doctest::Approx(0.2));
    }
  }

  TEST_CASE("a periodic graph: c = 2 is curve shortening at twice the speed (y_max(t) of c = 1 at 2t, to 1e-12)") {
    std::vector<std::string> fast = wave, slow = wave;
    fast.insert(fast.end(), {"model.p=1.0", "model.c=2.0"});
    slow.insert(slow.end(), {"model.p=1.0", "time.dt=2e-4", "time.t_end=0.04", "output.every=0.02"});
    const Record f = run(fast), s = run(slow);
    REQUIRE_FALSE(f.result.blew_up);
    INFO(s.result.message);
    REQUIRE_FALSE(s.result.blew_up);
    CHECK(std::abs(f.at(0.02, "y_max") - s.at(0.04, "y_max")) < 1e-12);
    CHECK(f.at(0.02, "y_max") < 0.5 * f.at(0.0, "y_max"));
  }

  TEST_CASE(
      "kappa^3 on a graph with inflections: its dU/dkappa = 3 kappa^2 spreads to 0, sbdf4 is refused naming sbdf2") {
    std::vector<std::string> sets = wave;
    sets.emplace_back("time.scheme=\"sbdf4\"");
    CHECK_THROWS_WITH_AS(run(sets), doctest::Contains("sbdf2"), InputError);
  }

  TEST_CASE("kappa^2 on a curve with kappa < 0 somewhere is refused: backward diffusion") {
    std::vector<std::string> sets = wave;
    sets.emplace_back("model.p=2.0");
    CHECK_THROWS_WITH_AS(run(sets), doctest::Contains("backward diffusion"), InputError);
  }
}
