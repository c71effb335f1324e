// curvature3d: exact solutions and cross-checks of space-curve shortening, run through the
// kernel's simulation driver exactly as the runner runs them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "strand/record.hpp"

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

}  // namespace

TEST_SUITE("curvature3d") {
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
