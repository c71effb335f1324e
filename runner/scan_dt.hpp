// runner scan-dt: the largest fixed time step that is stable up to time.t_end (see
// share/docs/stability.md for the definition of "stable" applied to every formulation).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace strand::runner {

struct ScanOptions {
  std::string model, config, json;
  std::vector<std::string> sets;
  std::vector<std::string> reference_sets;  // extra overrides for the reference run only
  double tolerance = 1e-3;                  // relative agreement of L and kappa_max with the reference
  double resolution = 0.02;                 // stop when the bracket [stable, unstable] is this narrow
  double reference_factor = 8.0;            // reference dt = (first stable dt found) / factor
  std::optional<double> reference_dt;       // or given
  std::optional<double> t0;                 // continue from the state at t0 (reached at the config's dt)
  bool end_only = false;                    // compare the accuracy columns at t_end only (the earlier definition)
  bool quiet = false;
};

// Returns the runner's exit code (0 found, 2 bad input, 3 nothing stable found).
int scan_dt(const ScanOptions& options);

}  // namespace strand::runner
