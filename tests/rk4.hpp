// Classical RK4 on an Eigen vector, for the tests' direct Cartesian evolutions (independent of
// the kernel's schemes on purpose).
#pragma once

#include <Eigen/Core>

namespace strand::testing {

template <class Rhs>
Eigen::VectorXd rk4(Eigen::VectorXd y, double dt, int steps, const Rhs& f) {
  using Vector = Eigen::VectorXd;
  for (int i = 0; i < steps; ++i) {
    const Vector k1 = f(y);
    const Vector k2 = f(Vector(y + 0.5 * dt * k1));
    const Vector k3 = f(Vector(y + 0.5 * dt * k2));
    const Vector k4 = f(Vector(y + dt * k3));
    y += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return y;
}

}  // namespace strand::testing
