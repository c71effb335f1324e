// power_flow: the exact circle law, the stiff symbol against the linearised right-hand side,
// and the velocity laws the kernel refuses.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "strand/error.hpp"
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
const std::vector<std::string> wave = {"curve.x=\"a\"", "curve.y=\"0.1*sin(2*pi*a)\"", "curve.shift=[1.0, 0.0]",
                                       "time.t_end=0.02", "output.every=0.01"};

}  // namespace

TEST_SUITE("power_flow") {
  TEST_CASE("the unit circle under kappa^3 follows R^4 = 1 - 4t: L(0.2) to 1e-8") {
    const Record s = run({});
    REQUIRE_FALSE(s.result.blew_up);
    for (double t : {0.05, 0.1, 0.15, 0.2}) {
      CAPTURE(t);
      CHECK(std::abs(s.at(t, "L") - exact_length(3, 1, 1, t)) / exact_length(3, 1, 1, t) < 1e-8);
    }
  }

  TEST_CASE("c = 2, p = 2 on a circle of radius 2: L(t) follows R^3 = 8 - 6t to 1e-8") {
    const Record s = run({"model.p=2.0", "model.c=2.0", "curve.x=\"2*cos(2*pi*a)\"", "curve.y=\"2*sin(2*pi*a)\""});
    REQUIRE_FALSE(s.result.blew_up);
    CHECK(std::abs(s.at(0.2, "L") - exact_length(2, 2, 2, 0.2)) / exact_length(2, 2, 2, 0.2) < 1e-8);
  }

  TEST_CASE("L(0.2) converges at SBDF4's fourth order on the circle (error ratio >= 12 when dt halves)") {
    const double exact = exact_length(3, 1, 1, 0.2);
    const double e1 = std::abs(run({"time.dt=0.01"}).at(0.2, "L") - exact);
    const double e2 = std::abs(run({"time.dt=0.005"}).at(0.2, "L") - exact);
    MESSAGE("L(0.2) errors: dt = 0.01: ", e1, ", dt = 0.005: ", e2, ", observed order ", std::log2(e1 / e2));
    CHECK(e1 / e2 >= 12.0);
  }

  TEST_CASE("the declared stiff symbol -3 kappa^2 q^2 is the linearised right-hand side at high modes") {
    ModelPtr model = make_model(strand_plugin_entry());
    // Lower-order terms (kappa^2 U) leave 5 / (3 K^2) of it on the unit circle.
    CHECK(testing::stiff_symbol_misfit(*model, strand_power_flow_default_toml, {16, 24, 31}) < 1e-2);
  }

  TEST_CASE("the check fails for a wrong symbol: kappa^3 declared with the curve-shortening coefficient 1") {
    struct WrongLead final : plane::FlowModel {
      Field normal_velocity(const plane::FlowInput& in) const override { return in.kappa().cube(); }
      plane::LeadingOrder leading_order(const plane::FlowInput& in) const override {
        return {2, Field::Ones(in.kappa().size())};
      }
    } wrong;
    CHECK(testing::stiff_symbol_misfit(wrong, strand_power_flow_default_toml, {16, 24, 31}) > 0.5);
  }

  TEST_CASE("at N = 64 and N = 256 with dt = 1e-3 the circle runs to t = 0.2 (the README's example)") {
    for (const char* n : {"grid.N=64", "grid.N=256"}) {
      CAPTURE(n);
      const Record s = run({n});
      REQUIRE_FALSE(s.result.blew_up);
      CHECK(s.t.back() == doctest::Approx(0.2));
    }
  }

  TEST_CASE("a periodic graph with inflections flattens under kappa^3 with sbdf2; sbdf4 is refused, naming sbdf2") {
    std::vector<std::string> sets = wave;
    sets.emplace_back("time.scheme=\"sbdf2\"");
    const Record s = run(sets);
    REQUIRE_FALSE(s.result.blew_up);
    CHECK(s.at(0.02, "y_max") < s.at(0.0, "y_max"));
    sets.back() = "time.scheme=\"sbdf4\"";
    CHECK_THROWS_WITH_AS(run(sets), doctest::Contains("sbdf2"), InputError);
  }

  TEST_CASE("kappa^2 on a curve with kappa < 0 somewhere is refused: backward diffusion") {
    std::vector<std::string> sets = wave;
    sets.emplace_back("model.p=2.0");
    CHECK_THROWS_WITH_AS(run(sets), doctest::Contains("backward diffusion"), InputError);
  }
}
