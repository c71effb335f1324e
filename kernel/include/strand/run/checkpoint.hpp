// A run's checkpoint: what Simulation::resume needs to continue bit for bit, and its file
// (checkpoint.bin in the output folder), written with the checkpoint codec.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "strand/api.hpp"

namespace strand {

// Everything a run needs to continue bit for bit: the step count from t = 0, the state, the
// scheme's history, the blow-up baselines of the original start, the invariants' drift so far
// and the model's own state;
// plus what identifies the computation (N, dt, scheme, a hash of the resolved config apart
// from time.t_end), so a restart under another configuration is refused.
struct Checkpoint {
  long step = 0;
  long rejected_steps = 0, rhs_evaluations = 0;
  double t = 0.0;
  int n = 0;
  double dt = 0.0;
  std::string scheme;
  std::uint64_t config_hash = 0;
  double initial_tail = 0.0;
  std::vector<double> closure_baseline, invariant_baseline;
  std::vector<double> invariant_drift;  // the largest drift since the run's first state
  Eigen::ArrayXd state;
  // Sections: the records (CheckpointWriter::records()) of
  std::string history;      // Stepper::save_history
  std::string controller;   // StepController::save (adaptive runs; else none)
  std::string model_state;  // Model::save_state
  std::string origin;       // the file it was decoded from (named in the sections' errors)
};
// A checkpoint file (with the model's name); reading a missing, foreign or damaged file is an
// InputError of one line.
STRAND_API void write_checkpoint(const std::filesystem::path& path, const std::string& model,
                                 const Checkpoint& checkpoint);
STRAND_API Checkpoint read_checkpoint(const std::filesystem::path& path, std::string& model);
// The file's bytes (strand/io/checkpoint_codec.hpp: the header, then records "model", "step",
// ..., "state" and the sections "history", "controller", "model"). Decoding any bytes that are
// not exactly such a file (damaged, truncated, trailing bytes, a negative step or N) is an
// InputError naming `name`.
STRAND_API std::string encode_checkpoint(const std::string& model, const Checkpoint& checkpoint);
STRAND_API Checkpoint decode_checkpoint(const std::string& bytes, const std::string& name, std::string& model);

}  // namespace strand
