// runner sweep: one model run per point of a parameter grid, each an ordinary output folder
// DIR/pNNNN/, summarised in DIR/sweep.csv (sweep.cpp explains the design).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace strand::runner {

struct SweepOptions {
  std::string model, config, output;
  std::vector<std::string> sets;    // --set, applied to every point before its --vary values
  std::vector<std::string> varies;  // KEY=LIST
  bool zip = false;                 // pair the lists instead of forming their Cartesian product
  bool list = false;                // print the points, run nothing
  std::optional<long> point;        // run this point only (1-based), write no sweep.csv
  int jobs = 0;                     // points at once per process (0: the cores; 1 per rank under MPI)
  int threads = 1;                  // OMP_NUM_THREADS of each point
  double timeout = 0.0;             // seconds a point may take before it is stopped (0: no limit)
  bool quiet = false;
};

// The runner's exit code: 0 every point completed or blew up, 2 bad input (before any point
// runs), 5 a point failed or crashed (running the same command again retries it), 130
// interrupted.
int sweep(const SweepOptions& options);

// Whether this build distributes sweeps over MPI ranks (-DSTRAND_MPI).
bool sweep_has_mpi();

}  // namespace strand::runner
