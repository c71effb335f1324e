#include "strand/time/controller.hpp"

#include <algorithm>
#include <cmath>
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

double StepController::start(const std::function<State(double, const State&)>& rate, double t, const State& u,
                             int order) {
  const State f0 = rate(t, u);
  const double d0 = norm(u, u, u), d1 = norm(f0, u, u);
  const double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
  State euler = u;
  euler.data += h0 * f0.data;
  State change = rate(t + h0, euler);
  change.data -= f0.data;
  const double d2 = norm(change, u, u) / h0, d = std::max(d1, d2);
  const double h1 = d <= 1e-15 ? std::max(1e-6, 1e-3 * h0) : std::pow(0.01 / d, 1.0 / (order + 1.0));
  proposed_ = std::clamp(std::min(100.0 * h0, h1), limits_.dt_min, limits_.dt_max);
  return proposed_;
}

bool StepController::judge(double h, double eps) {
  const double floor = 1e-10;  // an error estimate of zero would ask for an infinite step
  if (!(eps <= 1.0)) {
    double factor = std::isfinite(eps) ? std::clamp(safety * std::pow(eps, -1.0 / k_), 0.1, 0.9) : 0.1;
    // A second failure in a row: the estimate does not shrink like h^k here (order reduction
    // of a stiff or stability-limited step), so cut harder (ARKODE's etamxf after small_nef).
    if (failures_ >= 1) factor = std::min(factor, 0.3);
    proposed_ = h * factor;
    ++failures_;
    return false;
  }
  const double e = std::max(eps, floor);
  double factor = safety * std::pow(e, -alpha / k_) * std::pow(previous_eps_, beta / k_);
  // The first step: time.dt is only a guess, let the estimate set the scale (ARKODE's etamx1).
  const double growth = failures_ > 0 ? 1.0 : first_ ? 1e4 : 5.0;
  factor = std::clamp(factor, 0.2, growth);
  proposed_ = std::min(h * factor, limits_.dt_max);
  previous_eps_ = e;
  failures_ = 0;
  first_ = false;
  return true;
}

void StepController::save(CheckpointWriter& out) const {
  out.put("proposed", proposed_);
  out.put("previous_eps", previous_eps_);
  out.put("first", std::int64_t{first_});  // failures_ is 0 between steps
}

void StepController::load(CheckpointReader& in) {
  proposed_ = in.get_real("proposed");
  previous_eps_ = in.get_real("previous_eps");
  first_ = in.get_integer("first") != 0;
  failures_ = 0;
}

}  // namespace strand
