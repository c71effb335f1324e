// binormal_flow: the exact ring and helix motions, the order of the default scheme, the stiff
// symbol against the linearised right-hand side, the impulse of a closed curve, the refusals.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "strand/error.hpp"
#include "strand/testing.hpp"

extern const char strand_binormal_flow_default_toml[];
extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;

struct Run {
  Record record;
  Eigen::Matrix3Xd points;  // the last state's
};

Run run(const char* toml, const std::vector<std::string>& sets = {}) {
  ModelPtr model = make_model(strand_plugin_entry());
  Record r = record(*model, toml, sets);
  Eigen::Matrix3Xd points = model->geometry(r.result.last_good).front().points;
  return {std::move(r), std::move(points)};
}

// The largest distance of a node X(alpha_j) from where the exact motion puts it.
double point_error(const Eigen::Matrix3Xd& points, const std::function<Eigen::Vector3d(double)>& exact) {
  double e = 0.0;
  const auto n = static_cast<double>(points.cols());
  for (Eigen::Index j = 0; j < points.cols(); ++j)
    e = std::max(e, (points.col(j) - exact(2 * std::numbers::pi * static_cast<double>(j) / n)).norm());
  return e;
}

// The helix X = (R cos a, R sin a, h a) of default.toml, s = |X_a| = sqrt(R^2 + h^2):
//   T = (-R sin a, R cos a, h) / s,  kappa N = T_s = -(R / s^2)(cos a, sin a, 0),
//   kappa B = T x kappa N = (R / s^3)(h sin a, -h cos a, R)
// (kappa = R / s^2, tau = h / s^2). c kappa B is normal to T, so no tangential velocity enters
// and the point of label a moves by it exactly: its horizontal part is Omega z x X with
// Omega = -c h / s^3 = -c tau sqrt(kappa^2 + tau^2), its vertical part Vz = c R^2 / s^3 =
// c kappa^2 / sqrt(kappa^2 + tau^2). The helix turns rigidly about z and rises:
//   X(a, t) = (R cos(a + Omega t), R sin(a + Omega t), h a + Vz t).
constexpr double radius = 1.0, pitch = 0.5;
Eigen::Vector3d helix_at(double a, double t, double c) {
  const double s = std::sqrt(radius * radius + pitch * pitch);
  const double omega = -c * pitch / (s * s * s), rise = c * radius * radius / (s * s * s);
  return {radius * std::cos(a + omega * t), radius * std::sin(a + omega * t), pitch * a + rise * t};
}

// A ring of radius 1/2 in the plane y = 0, traversed from +x towards +z: T = (-sin a, 0, cos a),
// kappa N = -(cos a, 0, sin a) / R, kappa B = (0, -1, 0) / R. It translates along -y at c / R.
const char* ring = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.001
t_end = 0.5
[output]
every = 0.25
[curve]
x = "0.5*cos(a)"
y = "0"
z = "0.5*sin(a)"
)toml";

// A closed non-planar curve with every mode of kappa1, kappa2 moving.
const char* saddle = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.001
t_end = 0.5
[output]
every = 0.05
[curve]
x = "cos(a)"
y = "1.5*sin(a)"
z = "0.3*sin(2*a)"
)toml";

}  // namespace

TEST_SUITE("binormal_flow") {
  TEST_CASE("a ring translates along its binormal at c / R, every point, with its length and curvature kept") {
    for (double c : {1.0, -0.5}) {
      CAPTURE(c);
      const Run r = run(ring, {"model.c=" + std::to_string(c)});
      INFO(r.record.result.message);
      REQUIRE_FALSE(r.record.result.blew_up);
      const double t = r.record.t.back(), speed = c / 0.5;
      const double e = point_error(
          r.points, [&](double a) { return Eigen::Vector3d(0.5 * std::cos(a), -speed * t, 0.5 * std::sin(a)); });
      MESSAGE("ring, c = ", c, ": largest point error at t = ", t, ": ", e);
      CHECK(e < 1e-10);
      CHECK(std::abs(r.record.at(t, "L") - std::numbers::pi) < 1e-12);
      CHECK(std::abs(r.record.at(t, "kappa_max") - 2.0) < 1e-10);
    }
  }

  TEST_CASE("the helix turns about z at -c h / s^3 and rises at c R^2 / s^3: every point at t = 1") {
    for (double c : {1.0, 2.0}) {
      CAPTURE(c);
      const Run r = run(strand_binormal_flow_default_toml, {"model.c=" + std::to_string(c)});
      INFO(r.record.result.message);
      REQUIRE_FALSE(r.record.result.blew_up);
      const double e = point_error(r.points, [&](double a) { return helix_at(a, 1.0, c); });
      MESSAGE("helix, c = ", c, ": largest point error at t = 1, dt = 1e-3: ", e);
      CHECK(e < 1e-6);
      CHECK(std::abs(r.record.at(1.0, "kappa_max") - radius / (radius * radius + pitch * pitch)) < 1e-10);
    }
  }

  TEST_CASE("the helix's point error converges at second order with cnlf and sbdf2 (ratio >= 3.5 as dt halves)") {
    for (const std::string scheme : {"cnlf", "sbdf2"}) {
      CAPTURE(scheme);
      double previous = 0.0;
      for (const std::string dt : {"time.dt=0.02", "time.dt=0.01", "time.dt=0.005"}) {
        const Run r = run(strand_binormal_flow_default_toml, {dt, "time.scheme=\"" + scheme + "\""});
        const double e = point_error(r.points, [](double a) { return helix_at(a, 1.0, 1.0); });
        MESSAGE(scheme, ", ", dt, ": point error at t = 1: ", e,
                previous > 0.0 ? ", observed order " + std::to_string(std::log2(previous / e)) : std::string());
        if (previous > 0.0) CHECK(previous / e >= 3.5);
        previous = e;
      }
    }
  }

  TEST_CASE("the declared block c q^2 [[0, -1], [1, 0]] is the linearised right-hand side, to O(1/K)") {
    for (const char* toml : {strand_binormal_flow_default_toml, saddle}) {
      for (const std::string c : {"model.c=1.0", "model.c=-2.0"}) {
        ModelPtr model = make_model(strand_plugin_entry());
        const std::vector<std::string> sets = {"grid.N=256", c};
        std::map<int, double> worst;
        for (const testing::SymbolMisfit& m : testing::stiff_symbol_misfits(*model, toml, {16, 32, 64, 127}, sets))
          worst[m.mode] = std::max(worst[m.mode], m.relative);
        for (const auto& [k, misfit] : worst) MESSAGE(c, ", K = ", k, ": relative misfit ", misfit);
        CHECK(worst[127] < 1e-2);
        // The lower-order terms (-2 c omega kappa_s, ...) leave 2 omega / q: 0.89 / K on the helix.
        CHECK(worst[127] < 0.25 * worst[16]);
      }
    }
  }

  TEST_CASE("a closed non-planar curve keeps its length and impulse (1/2) oint X x dX, with an O(dt^2) drift") {
    double previous = 0.0;
    for (double dt : {0.002, 0.001}) {
      CAPTURE(dt);
      const Run r = run(saddle, {"time.dt=" + std::to_string(dt)});
      INFO(r.record.result.message);
      REQUIRE_FALSE(r.record.result.blew_up);
      const std::vector<double> length = r.record.column("L");
      double drift = 0.0, scale = 0.0;
      for (const char* axis : {"impulse_x", "impulse_y", "impulse_z"}) {
        const std::vector<double> p = r.record.column(axis);
        scale = std::max(scale, std::abs(p.front()));
        for (double v : p) drift = std::max(drift, std::abs(v - p.front()));
      }
      drift /= scale;
      MESSAGE("dt = ", dt, ": largest relative impulse drift to t = 0.5: ", drift, ", L drift ",
              std::abs(length.back() - length.front()) / length.front());
      CHECK(std::abs(length.back() - length.front()) < 1e-12 * length.front());
      CHECK(drift < 5 * dt * dt);  // CNLF's error constant on this curve: ~3 dt^2
      if (previous > 0.0) CHECK(previous / drift >= 3.5);
      previous = drift;
    }
  }

  TEST_CASE("cnlf is the default scheme, and sbdf3, sbdf4 are refused naming the imaginary axis") {
    ModelPtr model = make_model(strand_plugin_entry());
    Config config = Config::from_string(ring, "ring.toml");
    validated_spec(*model, config);
    CHECK(config.string("time.scheme") == "cnlf");
    for (const char* scheme : {"sbdf3", "sbdf4"})
      CHECK_THROWS_WITH_AS(run(ring, {std::string("time.scheme=\"") + scheme + "\""}),
                           doctest::Contains("imaginary axis"), InputError);
  }
}
