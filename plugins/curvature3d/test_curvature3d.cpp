// curvature3d: exact solutions and cross-checks of space-curve shortening, run through the
// kernel's simulation driver exactly as the runner runs them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "strand/run/record.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;
constexpr double pi = std::numbers::pi;

Record run(std::string_view toml, const std::vector<std::string>& sets = {}) {
  ModelPtr model = make_model(strand_plugin_entry());
  return record(*model, toml, sets);
}

double max_of(const Record& r, std::string_view name) {
  const std::vector<double> v = r.column(name);
  return *std::max_element(v.begin(), v.end());
}

// A unit circle in the plane with normal (1, 2, 3)/sqrt(14): tilted out of every coordinate plane.
const char* tilted_circle = R"toml(
[grid]
N = 64
[time]
dt = 0.0005
t_end = 0.25
scheme = "sbdf4"
[output]
every = 0.05
[curve]
x = "0.89442719099991586*cos(a) + 0.35856858280031811*sin(a)"
y = "-0.44721359549995793*cos(a) + 0.71713716560063623*sin(a)"
z = "-0.59761430466719678*sin(a)"
period = 6.283185307179586
)toml";

// Two circles as [[filament]] tables: radius 1 tilted about the origin, radius 0.5 in the plane
// z = 2 around (3, -1, 2). Curve shortening moves each independently: r^2 = r0^2 - 2t.
const char* two_circles = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.00005
t_end = 0.1
scheme = "sbdf4"
[output]
every = 0.05
[[filament]]
x = "0.89442719099991586*cos(a) + 0.35856858280031811*sin(a)"
y = "-0.44721359549995793*cos(a) + 0.71713716560063623*sin(a)"
z = "-0.59761430466719678*sin(a)"
[[filament]]
x = "3 + 0.5*cos(a)"
y = "-1 + 0.5*sin(a)"
z = "2"
)toml";

// fig12 (share/configs/fig12.toml) unfiltered at N = 512.
const char* fig12_unfiltered = R"toml(
[grid]
N = 512
[time]
dt = 0.0005
t_end = 0.6
scheme = "sbdf4"
[output]
every = 0.1
[filter]
kind = "none"
[curve]
x = "sin(2*a)"
y = "cos(a)"
z = "sin(a) + 2*cos(2*a)"
period = 6.283185307179586
)toml";

}  // namespace

TEST_SUITE("curvature3d") {
  TEST_CASE("unfiltered SBDF4 on fig12 at N = 512 stays clean: the stiff part has no -q^2 at the Nyquist mode") {
    // kinematics drops the Nyquist mode from kappa_ss (d_s of d_s); with -q_N^2 in the stiff part
    // the explicit part held +q_N^2 there, which SBDF4 amplified up to 1.11x per step: this run
    // blew up at t = 0.32 (share/repro/fig12_stability.py).
    const Record r = run(fig12_unfiltered);
    REQUIRE(!r.result.blew_up);
    CHECK(r.t.back() > 0.6 - 1e-9);
    CHECK(max_of(r, "closure") < 1e-9);
  }

  TEST_CASE("two [[filament]] circles each shrink as r^2 = r0^2 - 2t, with per-filament columns") {
    const Record s = run(two_circles);
    REQUIRE(!s.result.blew_up);
    for (const char* name : {"L_1", "L_2", "kappa_max_1", "closure_1", "closure_2", "writhe_2"}) {
      CAPTURE(name);
      CHECK(std::find(s.names.begin(), s.names.end(), name) != s.names.end());
    }
    CHECK(std::find(s.names.begin(), s.names.end(), "L") == s.names.end());  // suffixed when several
    // At t = 0.1 the small circle's radius is 0.22 (kappa = 4.5): its error is SBDF4's, ~2.4e-8
    // at dt = 2.5e-4 and falling 15x per halving (measured), so dt = 5e-5 keeps it below 1e-9.
    for (double t : {0.05, 0.1}) {
      CAPTURE(t);
      const double l1 = 2 * pi * std::sqrt(1 - 2 * t), l2 = 2 * pi * std::sqrt(0.25 - 2 * t);
      CHECK(std::abs(s.at(t, "L_1") - l1) < 1e-9 * l1);
      CHECK(std::abs(s.at(t, "L_2") - l2) < 1e-9 * l2);
      CHECK(std::abs(s.at(t, "kappa_max_2") - 1 / std::sqrt(0.25 - 2 * t)) < 1e-9 / std::sqrt(0.25 - 2 * t));
    }
    CHECK(max_of(s, "closure_2") < 1e-9);
    // The error is the scheme's: doubling dt multiplies it by ~2^4.
    const Record coarse = run(two_circles, {"time.dt=0.0001"});
    const double l2 = 2 * pi * std::sqrt(0.05);
    const double order = std::log2(std::abs(coarse.at(0.1, "L_2") - l2) / std::abs(s.at(0.1, "L_2") - l2));
    MESSAGE("observed order of L_2 at t = 0.1 (dt = 1e-4 vs 5e-5): " << order);
    CHECK(order > 3.5);
  }

  TEST_CASE("a second filament's centre stays where it is (absolute positions, not only shapes)") {
    ModelPtr model = make_model(strand_plugin_entry());
    Config config = Config::from_string(two_circles, "two.toml");
    validated_spec(*model, config);
    Simulation sim(*model, config);
    const RunResult r = sim.run();
    REQUIRE(!r.blew_up);
    const std::vector<CurveGeometry> curves = model->geometry(r.last_good);
    REQUIRE(curves.size() == 2);
    CHECK(curves[0].name == "filament_1");
    CHECK(curves[1].name == "filament_2");
    CHECK(curves[1].vector_data.size() == 2);  // N1, N2 for ribbons
    const Eigen::Vector3d centre = curves[1].points.rowwise().mean();
    CHECK((centre - Eigen::Vector3d(3, -1, 2)).norm() < 1e-10);
    const double radius = (curves[1].points.colwise() - centre).colwise().norm().maxCoeff();
    CHECK(std::abs(radius - std::sqrt(0.25 - 0.2)) < 1e-9);
  }

  TEST_CASE("a tilted unit circle shrinks as r^2 = 1 - 2t (kappa-omega)") {
    const Record s = run(tilted_circle);
    REQUIRE(!s.result.blew_up);
    // L = 2 pi sqrt(1 - 2t): exact, independent of the code.
    for (double t : {0.05, 0.1, 0.15, 0.2, 0.25}) {
      CAPTURE(t);
      CHECK(std::abs(s.at(t, "L") - 2 * pi * std::sqrt(1 - 2 * t)) < 1e-9);
      CHECK(std::abs(s.at(t, "kappa_max") - 1 / std::sqrt(1 - 2 * t)) < 1e-8);
    }
    // The closure residual here is the time-integration error of L kappa1 = 2 pi (L is stepped
    // by the explicit half of SBDF4, kappa1 by the implicit one): O(dt^4), ~7e-9 at dt = 0.001.
    CHECK(max_of(s, "closure") < 1e-9);
    CHECK(std::abs(s.at(0.25, "writhe")) < 1e-12);
  }

  TEST_CASE("a tilted unit circle shrinks as r^2 = 1 - 2t (cartesian-rk4, frenet)") {
    const Record c = run(tilted_circle, {"model.formulation=cartesian-rk4", "time.scheme=rk4", "time.dt=0.00025"});
    REQUIRE(!c.result.blew_up);
    CHECK(std::abs(c.at(0.25, "L") - 2 * pi * std::sqrt(0.5)) < 1e-9);
    const Record f = run(tilted_circle, {"model.formulation=frenet"});
    REQUIRE(!f.result.blew_up);
    CHECK(std::abs(f.at(0.25, "L") - 2 * pi * std::sqrt(0.5)) < 1e-9);
  }

  TEST_CASE("kappa-omega and cartesian-rk4 agree on a generic space curve") {
    // Two formulations sharing no code beyond spectral derivatives: L(t) and kappa_max agree.
    const std::vector<std::string> curve = {"curve.x=\"cos(a) + 0.05*sin(2*a)\"", "curve.y=\"sin(a) + 0.08*cos(3*a)\"",
                                            "curve.z=\"0.2*sin(2*a) + 0.1*cos(a)\"", "grid.N=128", "time.t_end=0.1"};
    auto with = [&](std::vector<std::string> extra) {
      extra.insert(extra.begin(), curve.begin(), curve.end());
      return extra;
    };
    const Record k = run(tilted_circle, with({"time.dt=0.0001"}));
    const Record c =
        run(tilted_circle, with({"model.formulation=cartesian-rk4", "time.scheme=rk4", "time.dt=0.00005"}));
    REQUIRE(!k.result.blew_up);
    REQUIRE(!c.result.blew_up);
    CHECK(std::abs(k.at(0.1, "L") - c.at(0.1, "L")) < 1e-9 * c.at(0.1, "L"));
    CHECK(std::abs(k.at(0.1, "writhe") - c.at(0.1, "writhe")) < 1e-8);
    CHECK(std::abs(k.at(0.1, "L") - k.at(0.0, "L")) > 0.1);  // the curve did move
  }

  TEST_CASE("cartesian-rk4 requires time.scheme = rk4, with a message naming the key") {
    try {
      run(tilted_circle, {"model.formulation=cartesian-rk4"});
      FAIL("expected an InputError");
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find("time.scheme") != std::string::npos);
      CHECK(what.find("rk4") != std::string::npos);
    }
  }
}
