// Step-size control for a scheme with an error estimate (the additive Runge-Kutta pairs).
//
// The error of a trial step is measured per field and per scalar: the root mean square of the
// estimate over a field's points, relative to rtol x (the field's largest |value| before or
// after the step) + atol, and |estimate| / (rtol |value| + atol) for a scalar; the step's norm
// is the largest of these, and the step is accepted when it is <= 1.
// The next step is the PI controller's (Gustafsson 1991; SUNDIALS ARKODE's "PI" option)
//   h' = h safety eps_n^(-alpha/k) eps_{n-1}^(beta/k),  k = embedded order + 1,
// limited to [0.2 h, 5 h] (to h right after a rejection, to 10^4 h after the first step, as
// ARKODE's etamx1) and to dt_max; a rejected step is retried with h safety eps_n^(-1/k), at
// least 0.1 h and, from the second rejection in a row on, at most 0.3 h (ARKODE's etamxf: the
// estimate is then not shrinking like h^k). A step below dt_min stops the run.
#pragma once

#include <algorithm>
#include <functional>
#include <string>

#include "strand/api.hpp"
#include "strand/io/checkpoint_codec.hpp"
#include "strand/state.hpp"

namespace strand {

struct StepLimits {
  double rtol = 1e-6, atol = 1e-9;
  double dt_min = 0.0, dt_max = 0.0;
};

class STRAND_API StepController {
 public:
  StepController(StepLimits limits, int embedded_order, double first_dt);
  // The norm of an error estimate for the step from `before` to `after` (see above).
  double norm(const State& error, const State& before, const State& after) const;
  // Judges a trial step of size h with error norm eps (NaN or infinite: rejected); updates the
  // proposal. Returns whether the step is accepted.
  bool judge(double h, double eps);
  // The next step to try (not yet clipped to an output time).
  double proposed() const { return proposed_; }
  // The first step from the initial state (Hairer, Norsett & Wanner, Solving ODEs I, Sec. II.4,
  // in this controller's norm): with d0 = |u|, d1 = |F(u)|, h0 = 0.01 d0 / d1 and
  // d2 = |F(u + h0 F(u)) - F(u)| / h0, h = min(100 h0, (0.01 / max(d1, d2))^(1/(order+1))), in
  // [dt_min, dt_max]. `rate` evaluates F (two calls). Sets the proposal and returns it.
  double start(const std::function<State(double, const State&)>& rate, double t, const State& u, int order);
  // After an accepted step that was shortened to land on an output time: propose at least the
  // step it was shortened from.
  void at_least(double h) { proposed_ = std::max(proposed_, std::min(h, limits_.dt_max)); }
  const StepLimits& limits() const { return limits_; }
  // The controller's memory, for checkpoints.
  void save(CheckpointWriter& out) const;
  void load(CheckpointReader& in);

  static constexpr double safety = 0.9, alpha = 0.7, beta = 0.4;

 private:
  StepLimits limits_;
  double k_;
  double proposed_;
  double previous_eps_ = 1.0;
  int failures_ = 0;   // rejections in a row of the step being tried
  bool first_ = true;  // no step accepted yet
};

}  // namespace strand
