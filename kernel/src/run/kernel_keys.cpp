// The driver's own keys ([grid], [time], [output], [run], [filter]), kept beside the driver
// that reads them (simulation.cpp) rather than in the schema engine.
#include <string>
#include <vector>

#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"
#include "strand/time/scheme.hpp"

namespace strand {

void declare_kernel_keys(ConfigSpec& spec) {
  // The largest N is what the machine's memory holds (Simulation checks it before allocating);
  // this bound is the reparametrisation's: its fine grid of 4 N nodes is an FFTW (int) size.
  spec.add("grid.N", ValueType::integer, 128LL, "number of grid points per period (even)").at_least(8).at_most(1 << 28);
  spec.add("grid.period", ValueType::real, std::nullopt,
           "period P of the parameter alpha shared by every curve (default: the curve's or every filament's period)")
      .greater_than(0.0)
      .may_be_absent();
  spec.add("time.dt", ValueType::real, 1e-3,
           "fixed time step (with time.adaptive: the step filter.dt defaults to; the first step is estimated from the "
           "initial state)")
      .greater_than(0.0);
  spec.add(
      "time.adaptive", ValueType::boolean, false,
      "adapt the step to the embedded error estimate (time.rtol, time.atol; schemes ark213, ars222, ark324, ark436)");
  spec.add("time.rtol", ValueType::real, 1e-6, "adaptive: relative tolerance per step").greater_than(0.0);
  spec.add("time.atol", ValueType::real, 1e-9, "adaptive: absolute tolerance per step").greater_than(0.0);
  spec.add("time.dt_min", ValueType::real, 1e-12, "adaptive: a step below this stops the run (exit 3)")
      .greater_than(0.0);
  spec.add("time.dt_max", ValueType::real, std::nullopt, "adaptive: the largest step (default: time.t_end)")
      .greater_than(0.0)
      .may_be_absent();
  spec.add("time.t_end", ValueType::real, 1.0, "end time of the run").greater_than(0.0);
  std::vector<std::string> names;
  for (const auto& s : schemes()) names.emplace_back(s.name);
  spec.add("time.scheme", ValueType::string, std::string("sbdf4"), "time-stepping scheme").one_of(names);
  spec.add("time.override_refusal", ValueType::boolean, false,
           "run a scheme the model refuses for its stiff part (for stability studies: the run is expected to blow "
           "up); the refusal is logged as a warning");
  spec.add("output.every", ValueType::real, 0.1, "simulated time between snapshots and diagnostics rows")
      .greater_than(0.0);
  spec.add("output.format", ValueType::string, std::string("vtp"),
           "vtp: a .vtp file per snapshot (ParaView: snapshots.pvd); hdf5: one file run.h5 holding "
           "every snapshot and diagnostics row (needs a build with HDF5); both")
      .one_of({"vtp", "hdf5", "both"});
  spec.add("output.csv", ValueType::boolean, false,
           "beside each .vtp (formats vtp and both) a .csv twin with the same numbers as text (for a spreadsheet; "
           "the .vtp and run.h5 hold them to the last bit)");
  spec.add("output.diagnostics_every", ValueType::real, std::nullopt,
           "simulated time between diagnostics rows (default: output.every)")
      .greater_than(0.0)
      .may_be_absent();
  spec.add("run.tail_limit", ValueType::real, 0.05,
           "blow-up when a field's spectral tail (k > 3N/8) exceeds this fraction of its amplitude (or twice its "
           "initial value)")
      .greater_than(0.0);
  spec.add("run.closure_limit", ValueType::real, 1e-3,
           "blow-up when the reconstruction's closure residual grows by more than this")
      .greater_than(0.0);
  spec.add("run.invariant_limit", ValueType::real, std::nullopt,
           "blow-up when a diagnostic the model declares invariant drifts by more than this (relative to its "
           "initial value, absolute when that is 0); absent: drift is only reported in run.json")
      .greater_than(0.0)
      .may_be_absent();
  spec.add("filter.kind", ValueType::string, std::string("none"),
           "Fourier filter applied to every field after each step")
      .one_of({"none", "krasny", "exponential"});
  spec.add("filter.threshold", ValueType::real, 1e-13, "krasny: Fourier modes with |fhat_k| below this are zeroed")
      .greater_than(0.0);
  spec.add("filter.strength", ValueType::real, 10.0, "exponential: rho(k) = exp(-strength (2|k|/N)^order)")
      .greater_than(0.0);
  spec.add("filter.order", ValueType::integer, 25LL, "exponential: the filter's order").at_least(2).at_most(200);
  spec.add("filter.dt", ValueType::real, std::nullopt,
           "exponential: the step filter.strength is for; a step h applies rho^(h / filter.dt), the same damping "
           "per unit time at every step size (default: time.dt)")
      .greater_than(0.0)
      .may_be_absent();
  spec.add("filter.in_stiff_part", ValueType::boolean, false,
           "exponential, with ark213/ark324/ark436: integrate the filter as the damping rate "
           "strength (2|k|/N)^order / filter.dt in the stiff part instead of applying it after each step");
}

}  // namespace strand
