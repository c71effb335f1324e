// curvature2d: exact solutions and invariants of plane curve shortening, run through the
// kernel's simulation driver exactly as the runner runs them.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "strand/run/record.hpp"

extern const char strand_curvature2d_default_toml[];
extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;
constexpr double pi = std::numbers::pi;

Record run(std::string_view toml, const std::vector<std::string>& sets = {}) {
  ModelPtr model = make_model(strand_plugin_entry());
  return record(*model, toml, sets);
}

const char* circle = R"toml(
[grid]
N = 64
[time]
dt = 0.001
t_end = 0.25
scheme = "sbdf4"
[output]
every = 0.05
[curve]
x = "cos(2*pi*a)"
y = "sin(2*pi*a)"
)toml";

const char* ellipse = R"toml(
[grid]
N = 256
[time]
dt = 0.0025
t_end = 0.5
[output]
every = 0.1
[curve]
x = "-2*sin(2*pi*a)"
y = "cos(2*pi*a)"
)toml";

}  // namespace

TEST_SUITE("curvature2d") {
  TEST_CASE("a unit circle shrinks as r^2 = 1 - 2t: L(0.25) = 2 pi sqrt(0.5) to 1e-9") {
    const Record s = run(circle);
    REQUIRE_FALSE(s.result.blew_up);
    const double exact = 2 * pi * std::sqrt(0.5);
    CHECK(std::abs(s.at(0.25, "L") - exact) / exact < 1e-9);
    // Curvature stays uniform, 1/r.
    CHECK(s.at(0.25, "kappa_max") == doctest::Approx(1 / std::sqrt(0.5)).epsilon(1e-8));
    CHECK(s.at(0.25, "kappa_min") == doctest::Approx(1 / std::sqrt(0.5)).epsilon(1e-8));
  }

  TEST_CASE("SBDF4 converges at fourth order on the circle (error ratio >= 12 when dt halves)") {
    const double exact = 2 * pi * std::sqrt(0.5);
    const double e1 = std::abs(run(circle, {"time.dt=0.01"}).at(0.25, "L") - exact);
    const double e2 = std::abs(run(circle, {"time.dt=0.005"}).at(0.25, "L") - exact);
    MESSAGE("L(0.25) errors: dt = 0.01: ", e1, ", dt = 0.005: ", e2, ", ratio ", e1 / e2);
    CHECK(e1 / e2 >= 12.0);
  }

  TEST_CASE("an ellipse loses area at exactly 2 pi per unit time (area(0.5) = pi to 1e-6)") {
    const Record s = run(ellipse);
    REQUIRE_FALSE(s.result.blew_up);
    for (double t : {0.1, 0.2, 0.3, 0.4, 0.5}) {
      CAPTURE(t);
      CHECK(std::abs(s.at(t, "area") - (2 * pi - 2 * pi * t)) < 1e-6);
    }
    CHECK(std::abs(s.at(0.5, "area") - pi) < 1e-6);
    CHECK(s.at(0.5, "closure") < 1e-8);
  }

  TEST_CASE("the periodic graph of fig01 runs to t = 0.08 at N = 128, dt = 0.00025 and flattens") {
    const Record s = run(strand_curvature2d_default_toml);
    REQUIRE_FALSE(s.result.blew_up);
    CHECK(s.t.back() == doctest::Approx(0.08));
    double prev_y = 1e9, prev_kappa = 1e9;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      CAPTURE(s.t[i]);
      const double y = std::max(s.at(s.t[i], "y_max"), -s.at(s.t[i], "y_min"));
      CHECK(y < prev_y);  // max |y| decreases monotonically
      prev_y = y;
      if (s.t[i] >= 0.04) {
        CHECK(s.at(s.t[i], "kappa_max") < prev_kappa);  // kappa_max decreasing at late times
      }
      prev_kappa = s.at(s.t[i], "kappa_max");
    }
    CHECK(s.at(0.08, "y_max") < 0.2 * s.at(0.0, "y_max"));
  }

  TEST_CASE("every IMEX scheme runs the circle to second-order accuracy or better") {
    for (const char* scheme : {"sbdf1", "sbdf2", "sbdf3", "sbdf4", "cnlf", "cnab2"}) {
      CAPTURE(scheme);
      const Record s = run(circle, {std::string("time.scheme=") + scheme, "time.t_end=0.05"});
      CHECK_FALSE(s.result.blew_up);
      CHECK(s.at(0.05, "L") == doctest::Approx(2 * pi * std::sqrt(0.9)).epsilon(1e-4));
    }
  }
}

TEST_SUITE("curvature2d") {
  TEST_CASE("a stop request ends the run after the current step and checkpoints the state reached, no extra row") {
    ModelPtr model = make_model(strand_plugin_entry());
    Config config = Config::from_string(circle, "circle.toml");
    validated_spec(*model, config);
    Simulation sim(*model, config);
    std::vector<double> times;
    long steps = 0;
    Observer obs;
    obs.diagnostics = [&](double t, const State&, const std::vector<double>&) { times.push_back(t); };
    obs.progress = [&](double, long step, long, double) { steps = step; };
    obs.stop_requested = [&] { return steps == 3; };
    long checkpointed = -1;
    obs.checkpoint = [&](const Checkpoint& c) { checkpointed = c.step; };
    const RunResult r = sim.run(obs);
    CHECK(r.interrupted);
    CHECK_FALSE(r.blew_up);
    CHECK(r.steps == 3);
    CHECK(r.t == doctest::Approx(0.003));
    CHECK(checkpointed == 3);
    // Only the row at t = 0: a row at the stop would not be in the run never stopped (issue 25).
    REQUIRE(times.size() == 1);
    CHECK(times.back() == 0.0);
  }
}

TEST_SUITE("curvature2d") {
  // model.reconstruction = "evolve": x, y in the state, advanced explicitly by X_t = U n + T s
  // and redistributed by eq. (88) after every step (paper Sec. 6.2); diagnostics from that X.
  TEST_CASE("evolve reconstruction: the unit circle's L(0.25) = 2 pi sqrt(0.5) to 1e-9, kappa to 1e-8") {
    const Record s = run(circle, {"model.reconstruction=evolve"});
    REQUIRE_FALSE(s.result.blew_up);
    const double exact = 2 * pi * std::sqrt(0.5);
    CHECK(std::abs(s.at(0.25, "L") - exact) / exact < 1e-9);
    CHECK(s.at(0.25, "kappa_max") == doctest::Approx(1 / std::sqrt(0.5)).epsilon(1e-8));
    CHECK(s.at(0.25, "kappa_min") == doctest::Approx(1 / std::sqrt(0.5)).epsilon(1e-8));
  }

  TEST_CASE("evolve and frenet reconstructions agree on the X2 ellipse (N = 128, dt = 0.0025, t = 0.3)") {
    // Measured: L agrees to 1e-16, the area to 2e-8 and kappa_max (the evolved X's own
    // curvature against the kappa field) to 6.6e-4 absolute; both differences fall by 10-15x
    // when dt halves (time-discretisation error of the explicitly advanced X).
    const std::vector<std::string> common = {"grid.N=128", "time.t_end=0.3", "time.dt=0.0025", "output.every=0.1"};
    std::vector<std::string> evolve = common;
    evolve.emplace_back("model.reconstruction=evolve");
    const Record e = run(ellipse, evolve), f = run(ellipse, common);
    REQUIRE_FALSE(e.result.blew_up);
    REQUIRE_FALSE(f.result.blew_up);
    CHECK(std::abs(e.at(0.3, "L") - f.at(0.3, "L")) / f.at(0.3, "L") < 1e-12);
    CHECK(std::abs(e.at(0.3, "area") - f.at(0.3, "area")) < 1e-7);
    CHECK(std::abs(e.at(0.3, "kappa_max") - f.at(0.3, "kappa_max")) / f.at(0.3, "kappa_max") < 1e-3);
    CHECK(std::abs(e.at(0.3, "kappa_min") - f.at(0.3, "kappa_min")) / f.at(0.3, "kappa_max") < 1e-3);
    CHECK(e.at(0.3, "closure") < 1e-8);
  }

  TEST_CASE("evolve reconstruction is refused with the cartesian-rk4 formulation, naming the key") {
    CHECK_THROWS_WITH_AS(
        run(circle, {"model.formulation=cartesian-rk4", "time.scheme=rk4", "model.reconstruction=evolve"}),
        doctest::Contains("model.reconstruction"), InputError);
  }
}
