#include "strand/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace strand {

StepController::StepController(StepLimits limits, int embedded_order, double first_dt)
    : limits_(limits), k_(embedded_order + 1.0), proposed_(std::clamp(first_dt, limits.dt_min, limits.dt_max)) {}

double StepController::norm(const State& error, const State& before, const State& after) const {
  double worst = 0.0;
  for (int f = 0; f < error.field_count(); ++f) {
    const double scale =
        limits_.rtol * std::max(before.field(f).abs().maxCoeff(), after.field(f).abs().maxCoeff()) + limits_.atol;
    worst = std::max(worst, std::sqrt(error.field(f).square().mean()) / scale);
  }
  for (int s = 0; s < error.scalar_count(); ++s) {
    const double scale = limits_.rtol * std::max(std::abs(before.scalar(s)), std::abs(after.scalar(s))) + limits_.atol;
    worst = std::max(worst, std::abs(error.scalar(s)) / scale);
  }
  return std::isfinite(worst) ? worst : INFINITY;
}

bool StepController::judge(double h, double eps) {
  const double floor = 1e-10;  // an error estimate of zero would ask for an infinite step
  if (!(eps <= 1.0)) {
    const double factor = std::isfinite(eps) ? std::clamp(safety * std::pow(eps, -1.0 / k_), 0.1, 0.9) : 0.1;
    proposed_ = h * factor;
    after_rejection_ = true;
    return false;
  }
  const double e = std::max(eps, floor);
  double factor = safety * std::pow(e, -alpha / k_) * std::pow(previous_eps_, beta / k_);
  factor = std::clamp(factor, 0.2, after_rejection_ ? 1.0 : 5.0);
  proposed_ = std::min(h * factor, limits_.dt_max);
  previous_eps_ = e;
  after_rejection_ = false;
  return true;
}

std::string StepController::save() const {
  std::string out(sizeof(double) * 2 + 1, '\0');
  std::memcpy(out.data(), &proposed_, sizeof(double));
  std::memcpy(out.data() + sizeof(double), &previous_eps_, sizeof(double));
  out[2 * sizeof(double)] = after_rejection_ ? 1 : 0;
  return out;
}

void StepController::load(const std::string& bytes) {
  if (bytes.size() != sizeof(double) * 2 + 1) throw std::runtime_error("checkpoint: malformed step controller state");
  std::memcpy(&proposed_, bytes.data(), sizeof(double));
  std::memcpy(&previous_eps_, bytes.data() + sizeof(double), sizeof(double));
  after_rejection_ = bytes[2 * sizeof(double)] != 0;
}

}  // namespace strand
