// The time loop shared by the runner and the tests: fixed dt from the config, or with
// time.adaptive the step of a StepController (strand/time/controller.hpp), rejected steps retried and
// each step clipped to land on the next output time; a diagnostics row (with the step that
// reached it in the last column, `dt`) at t = 0, every output.diagnostics_every and at the last
// step reached; snapshots (and
// checkpoints) every output.every; blow-up detection (non-finite values, spectral-tail growth,
// the growth of every closure column, the drift of invariant columns beyond
// run.invariant_limit, the model's breakdown) that stops the run with a message and keeps the
// last good state. An exception from the model or a kernel solver during a step is not a
// blow-up: the run stops as failed (runner exit 5), keeping the last good state; an
// InputError propagates (exit 2).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "strand/api.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/model.hpp"
#include "strand/run/checkpoint.hpp"
#include "strand/run/output.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"
#include "strand/time/controller.hpp"
#include "strand/time/stepper.hpp"

namespace strand {

// The kernel's own keys: [grid] N, period; [time] dt, t_end, scheme; [output] every,
// diagnostics_every; [run] blow-up limits; [filter]. Models add theirs.
STRAND_API void declare_kernel_keys(ConfigSpec& spec);

struct STRAND_API RunSettings {
  int n = 0;
  double period = 1.0;
  double dt = 0.0, t_end = 0.0;
  double output_every = 0.0;       // snapshots (and checkpoints)
  double diagnostics_every = 0.0;  // diagnostics rows (output.diagnostics_every, default output.every)
  std::string scheme;
  OutputFormat output_format = OutputFormat::vtp;
  bool output_csv = false;  // output.csv: a .csv twin beside each .vtp
  bool adaptive = false;
  StepLimits limits;  // adaptive: tolerances and step bounds
  double tail_limit = 0.0, closure_limit = 0.0;
  std::optional<double> invariant_limit;
  Filter filter;
  static RunSettings from(const Config& config);
};

struct RunResult {
  bool blew_up = false;            // a numerical failure: non-finite values, tail growth, closure, breakdown
  bool failed = false;             // not numerical: a model's logic error or a solver that did not converge
  bool interrupted = false;        // stopped by Observer::stop_requested; the state reached is emitted
  std::optional<StopEvent> event;  // the model's physical end (Model::event); the state reached is emitted
  std::string message;             // why the run stopped early
  double t = 0.0;                  // time of the last good state
  long steps = 0;                  // accepted steps
  long rejected_steps = 0;         // adaptive: steps retried with a smaller dt
  long rhs_evaluations = 0;
  State last_good;
  double wall_seconds = 0.0;
  // Largest drift of each invariant column from its initial value (relative to |initial|, or
  // absolute when that is 0), over the diagnostics rows.
  std::vector<std::pair<std::string, double>> invariant_drift;
};

// FNV-1a of the resolved configuration with time.t_end left out (the one key a restart may change).
STRAND_API std::uint64_t config_hash(const Config& config);

// Hooks for output and progress; all optional.
struct Observer {
  std::function<void(double t, const State& u, const std::vector<double>& diagnostics)> diagnostics;
  std::function<void(double t, const State& u)> snapshot;
  // total: the number of steps of a fixed-step run (0 when adaptive); dt: the last step.
  std::function<void(double t, long step, long total, double dt)> progress;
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
  const std::vector<Diagnostic>& diagnostic_columns() const { return columns_; }
  std::vector<std::string> diagnostic_names() const { return names_of(columns_); }
  RunResult run(const Observer& observer = {});
  // Continues from a given state at time t0 (e.g. the last good state of an earlier run) up to
  // time.t_end, with the configured dt; blow-up limits are measured from this state.
  RunResult run(const State& initial, double t0, const Observer& observer = {});
  // Continues a run from its checkpoint up to time.t_end (which may have been extended); the
  // result is the same, to the bit, as the run that was never stopped. A checkpoint of another
  // N, dt, scheme or configuration is refused with an InputError.
  RunResult resume(const Checkpoint& checkpoint, const Observer& observer = {});
  // Throws the InputError resume() would throw for this checkpoint (call it before touching
  // the run's folder, so a refused restart leaves it as it was).
  void check_restart(const Checkpoint& checkpoint) const;

 private:
  // Measures the model's diagnostics at step `step`: every column on a row, else the columns
  // watched at this step (none, often). The values of columns not wanted are NaN.
  const std::vector<double>& measure(double t, const State& u, long step, bool row);
  // Whether a limit on a column is checked at this step: a watched column only on its own
  // cadence (so where a run stops does not depend on the rows), any other when measured.
  bool checked(std::size_t column, long step) const;
  // The blow-up checks of u at time t (step `step`), on what the last measure() measured.
  std::optional<std::string> check(const State& u, double t, long step, double tail);
  void set_baselines(const State& u, const std::vector<double>& diagnostics);
  RunResult advance(State u, double t0, const Checkpoint* resumed, Stepper& stepper, const Observer& observer,
                    std::chrono::steady_clock::time_point start);
  Model& model_;
  RunSettings settings_;
  std::uint64_t config_hash_ = 0;
  std::unique_ptr<SpectralGrid> grid_;
  std::vector<Diagnostic> columns_;
  std::vector<std::size_t> closures_, invariants_;  // column indices by role
  Measurement measurement_;
  std::vector<double> closure_baseline_, invariant_baseline_, invariant_drift_;
  double initial_tail_ = 0.0;
};

// Declares kernel and model keys, validates, and returns the spec (for to_toml / printing).
STRAND_API ConfigSpec validated_spec(const Model& model, Config& config);

}  // namespace strand
