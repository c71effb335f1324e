// The step-size controller on error models with a known law eps(h): the PI rule's fixed point,
// the first step's larger growth, the harder cut after two rejections in a row, and the
// starting step on a linear equation.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "strand/time/controller.hpp"

using namespace strand;

namespace {

// Steps a controller through `steps` accepted steps on eps(h) = (h / h_star)^q; returns the
// number of rejections and leaves the last accepted step in `last`.
int drive(StepController& c, double h_star, double q, int steps, double& last) {
  int rejected = 0;
  for (int accepted = 0; accepted < steps;) {
    const double h = c.proposed();
    if (c.judge(h, std::pow(h / h_star, q))) {
      ++accepted;
      last = h;
    } else {
      ++rejected;
    }
  }
  return rejected;
}

}  // namespace

TEST_SUITE("controller") {
  TEST_CASE("the PI controller settles without rejections on the step its safety factor predicts") {
    // eps = (h/h*)^k with k = embedded order + 1 = 4: at a fixed point h' = h, so
    // safety eps^(-(alpha - beta)/k) = 1, eps = safety^(k/(alpha - beta)), h = h* safety^(1/(alpha - beta)).
    const double h_star = 1e-2, k = 4.0;
    const double fixed =
        h_star * std::pow(StepController::safety, 1.0 / (StepController::alpha - StepController::beta));
    StepController c({1e-6, 1e-6, 1e-12, 1.0}, 3, 1e-6);
    double last = 0.0;
    CHECK(drive(c, h_star, k, 40, last) == 0);
    CHECK(last == doctest::Approx(fixed).epsilon(1e-3));
  }

  TEST_CASE("the first accepted step may grow by more than the usual limit of 5") {
    StepController c({1e-6, 1e-6, 1e-12, 1.0}, 3, 1e-6);
    REQUIRE(c.judge(1e-6, 1e-16));
    const double second = c.proposed();
    CHECK(second > 10.0 * 1e-6);
    REQUIRE(c.judge(second, 1e-16));
    CHECK(c.proposed() <= 5.0 * second * (1.0 + 1e-12));  // later steps: 5 at most
  }

  TEST_CASE("the starting step of u' = lambda u is Hairer's formula evaluated by hand") {
    // One scalar, u = 2, lambda = -3, rtol = 1e-4, atol = 1e-8: scale s = rtol |u| + atol;
    // d0 = |u|/s, d1 = |lambda u|/s, h0 = 0.01 d0/d1 = 0.01/|lambda|; the Euler step gives
    // F(u + h0 F) - F = lambda^2 u h0, so d2 = lambda^2 |u| / s; h = min(100 h0, (0.01/d2)^(1/5)).
    const double u0 = 2.0, lambda = -3.0, rtol = 1e-4, atol = 1e-8;
    auto layout = std::make_shared<StateLayout>(StateLayout{{}, {"y"}});
    State u(layout, 4);
    u.scalar(0) = u0;
    StepController c({rtol, atol, 1e-12, 1.0}, 3, 1.0);
    int calls = 0;
    const double h = c.start(
        [&](double, const State& v) {
          ++calls;
          State f = v;
          f.scalar(0) = lambda * v.scalar(0);
          return f;
        },
        0.0, u, 4);
    const double s = rtol * u0 + atol, d2 = lambda * lambda * u0 / s;
    const double expected = std::min(100.0 * 0.01 / std::abs(lambda), std::pow(0.01 / d2, 0.2));
    CHECK(calls == 2);
    CHECK(h == doctest::Approx(expected).epsilon(1e-6));
    CHECK(c.proposed() == h);
  }

  TEST_CASE("a second rejection in a row cuts the step to at most 0.3 of the rejected one") {
    // An estimate that shrinks only like h (order reduction): from 10 h*, the first rejection cuts
    // by safety 10^(-1/4) = 0.51, every later one by 0.3 at most.
    const double h_star = 1e-3;
    StepController c({1e-6, 1e-6, 1e-12, 1.0}, 3, 10.0 * h_star);
    c.judge(0.5 * h_star, 0.5);  // one accepted step first, so that the growth limits are the usual ones
    double h = 10.0 * h_star;
    CHECK_FALSE(c.judge(h, h / h_star));
    CHECK(c.proposed() == doctest::Approx(h * StepController::safety * std::pow(10.0, -0.25)));
    for (int failure = 2; failure <= 3; ++failure) {
      h = c.proposed();
      if (c.judge(h, h / h_star)) break;
      CHECK(c.proposed() <= 0.3 * h * (1.0 + 1e-12));
    }
    // After a rejection the accepted step does not grow.
    h = c.proposed();
    REQUIRE(c.judge(h, h / h_star));
    CHECK(c.proposed() <= h);
  }

  TEST_CASE("the controller's memory survives save and load") {
    StepController a({1e-6, 1e-6, 1e-12, 1.0}, 2, 1e-4), b({1e-6, 1e-6, 1e-12, 1.0}, 2, 1.0);
    a.judge(1e-4, 0.3);
    CheckpointWriter saved;
    a.save(saved);
    CheckpointReader memory(saved.records(), "controller.bin");
    b.load(memory);
    CHECK(memory.at_end());
    for (double eps : {0.5, 2.0, 0.7}) {
      const double h = a.proposed();
      CHECK(b.proposed() == h);
      CHECK(a.judge(h, eps) == b.judge(h, eps));
    }
    CHECK(b.proposed() == a.proposed());
  }
}
