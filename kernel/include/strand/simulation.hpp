// The time loop shared by the runner and the tests: fixed dt from the config, a diagnostics
// row at t = 0, at every output time and at the last step reached; snapshots at output times;
// blow-up detection (non-finite values, spectral-tail growth, the model's closure residual or
// breakdown) that stops the run with a message and keeps the last good state.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "strand/api.hpp"
#include "strand/config.hpp"
#include "strand/model.hpp"
#include "strand/spectral.hpp"
#include "strand/state.hpp"
#include "strand/stepper.hpp"

namespace strand {

struct RunSettings {
  int n = 0;
  double dt = 0.0, t_end = 0.0, output_every = 0.0;
  std::string scheme;
  double tail_limit = 0.0, closure_limit = 0.0;
  Filter filter;
  static RunSettings from(const Config& config);
};

struct RunResult {
  bool blew_up = false;
  bool interrupted = false;  // stopped by Observer::stop_requested; the state reached is emitted
  std::string message;       // why the run stopped early
  double t = 0.0;            // time of the last good state
  long steps = 0;
  State last_good;
  double wall_seconds = 0.0;
};

// Everything a run needs to continue bit for bit: the step count from t = 0, the state, the
// scheme's history and the blow-up baselines of the original start.
struct Checkpoint {
  long step = 0;
  double t = 0.0;
  double initial_closure = 0.0, initial_tail = 0.0;
  Eigen::ArrayXd state;
  std::string history;  // Stepper::save_history()
};
// A checkpoint file (binary, with the model's name); reading a missing or foreign file is an
// InputError.
STRAND_API void write_checkpoint(const std::filesystem::path& path, const std::string& model,
                                 const Checkpoint& checkpoint);
STRAND_API Checkpoint read_checkpoint(const std::filesystem::path& path, std::string& model);

// Hooks for output and progress; all optional.
struct Observer {
  std::function<void(double t, const State& u, const std::vector<double>& diagnostics)> diagnostics;
  std::function<void(double t, const State& u)> snapshot;
  std::function<void(double t, long step, long total)> progress;
  // Polled after every step (e.g. a SIGINT flag): true stops the run cleanly.
  std::function<bool()> stop_requested;
  // Called at t = 0, at every output time and on a stop request.
  std::function<void(const Checkpoint&)> checkpoint;
};

class STRAND_API Simulation {
 public:
  // Configures the model from an already validated config.
  Simulation(Model& model, const Config& config);
  ~Simulation();

  const SpectralGrid& grid() const { return *grid_; }
  const RunSettings& settings() const { return settings_; }
  Model& model() { return model_; }
  std::vector<std::string> diagnostic_names() const;
  RunResult run(const Observer& observer = {});
  // Continues from a given state at time t0 (e.g. the last good state of an earlier run) up to
  // time.t_end, with the configured dt; blow-up limits are measured from this state.
  RunResult run(const State& initial, double t0, const Observer& observer = {});
  // Continues a run from its checkpoint up to time.t_end (which may have been extended); the
  // result is the same, to the bit, as the run that was never stopped.
  RunResult resume(const Checkpoint& checkpoint, const Observer& observer = {});

 private:
  std::optional<std::string> check(const State& u, const std::vector<double>& diagnostics, double tail) const;
  RunResult advance(State u, double t0, long first_step, Stepper& stepper, const Observer& observer,
                    std::chrono::steady_clock::time_point start);
  Model& model_;
  RunSettings settings_;
  std::unique_ptr<SpectralGrid> grid_;
  double initial_closure_ = 0.0, initial_tail_ = 0.0;
};

// Declares kernel and model keys, validates, and returns the spec (for to_toml / printing).
STRAND_API ConfigSpec validated_spec(const Model& model, Config& config);

}  // namespace strand
