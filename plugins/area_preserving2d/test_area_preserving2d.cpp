// area_preserving2d: invariants of X_t = (kappa - <kappa>) n in both formulations.
//
// The area and the isoperimetric ratio are computed from the Cartesian points (the kappa-L
// state reconstructed), the Cartesian formulation is checked against the kappa-L one, and
// neither expected value comes from the code under test: A_t = 0 and L_t = -\oint (kappa -
// <kappa>)^2 ds <= 0 are properties of the flow.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/record.hpp"

extern const char strand_area_preserving2d_default_toml[];
extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

using namespace strand;

namespace {

Record run(const std::vector<std::string>& sets) {
  ModelPtr model = make_model(strand_plugin_entry());
  return record(*model, strand_area_preserving2d_default_toml, sets);
}

// The area's drift in the kappa-L method is the time scheme's truncation error (A_t = 0 holds
// for any kappa field at equal arclength; only the discrete time step breaks it).
double area_drift(const Record& s) {
  const double a0 = 2.0 * std::numbers::pi;  // the ellipse with semi-axes 2 and 1
  double worst = 0.0;
  for (double a : s.column("area")) worst = std::max(worst, std::abs(a - a0) / a0);
  return worst;
}

}  // namespace

TEST_SUITE("area_preserving2d") {
  TEST_CASE("fig07 ellipse, kappa-L at the paper's dt = 0.005: L decreasing, 4 pi A / L^2 rising to 1") {
    const Record s = run({"output.every=0.05"});  // the default config: N = 256, dt = 0.005, sbdf4, t = 0 .. 2
    REQUIRE_FALSE(s.result.blew_up);
    REQUIRE(s.t.back() == doctest::Approx(2.0));
    const auto length = s.column("L"), ratio = s.column("isoperimetric");
    CHECK(s.column("area").front() == doctest::Approx(2.0 * std::numbers::pi).epsilon(1e-12));
    for (std::size_t i = 1; i < length.size(); ++i) {
      CAPTURE(s.t[i]);
      CHECK(length[i] < length[i - 1]);
      CHECK(ratio[i] > ratio[i - 1]);
    }
    // The ellipse starts at 4 pi A / L^2 = 0.84 and is nearly a circle at t = 2.
    CHECK(ratio.front() < 0.85);
    CHECK(ratio.back() > 0.999);
    CHECK(ratio.back() <= 1.0 + 1e-12);
    // Area drift at this dt: sbdf4's truncation error, ~1e-6 (see the next case).
    CHECK(area_drift(s) < 1e-5);
  }

  TEST_CASE("fig07 ellipse, kappa-L: the area drift converges at 4th order and is below 1e-9 at dt = 0.000625") {
    const double e1 = area_drift(run({"time.dt=0.00125", "output.every=0.05"}));
    const Record fine = run({"time.dt=0.000625", "output.every=0.05"});
    REQUIRE_FALSE(fine.result.blew_up);
    REQUIRE(fine.t.back() == doctest::Approx(2.0));
    const double e2 = area_drift(fine);
    CAPTURE(e1);
    CAPTURE(e2);
    CHECK(e2 < 1e-9);
    CHECK(e1 / e2 > 10.0);  // sbdf4: 16 asymptotically
  }

  TEST_CASE("cartesian-rk4 keeps the area (arclength-weighted <kappa>) and agrees with kappa-L") {
    // The points are not at equal arclength once they move, so a plain mean over alpha for
    // <kappa> would change the area at O(1); the arclength-weighted mean keeps it to rk4's error.
    const Record c = run({"model.formulation=\"cartesian-rk4\"", "time.scheme=\"rk4\"", "time.dt=2e-4",
                          "time.t_end=0.5", "output.every=0.25", "grid.N=64"});
    const Record k = run({"time.dt=1e-3", "time.t_end=0.5", "output.every=0.25", "grid.N=64"});
    REQUIRE_FALSE(c.result.blew_up);
    REQUIRE_FALSE(k.result.blew_up);
    const auto ca = c.column("area"), cl = c.column("L"), kl = k.column("L"), kk = k.column("kappa_max"),
               ck = c.column("kappa_max");
    const double a0 = 2.0 * std::numbers::pi;
    for (double a : ca) CHECK(std::abs(a - a0) / a0 < 1e-8);
    REQUIRE(cl.size() == kl.size());
    for (std::size_t i = 0; i < cl.size(); ++i) {
      CAPTURE(c.t[i]);
      CHECK(cl[i] == doctest::Approx(kl[i]).epsilon(1e-7));
      CHECK(ck[i] == doctest::Approx(kk[i]).epsilon(1e-5));
    }
    CHECK(cl.back() < cl.front() - 0.1);  // it did move
  }

  TEST_CASE("cartesian-rk4 refuses an IMEX scheme, naming the key") {
    try {
      run({"model.formulation=\"cartesian-rk4\"", "time.scheme=\"sbdf4\""});
      FAIL("no error");
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find("time.scheme") != std::string::npos);
      CHECK(what.find("rk4") != std::string::npos);
    }
  }
}
