#include "strand/run/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <limits>

#include "strand/error.hpp"
#include "strand/io/checkpoint_codec.hpp"
#include "strand/run/output.hpp"

namespace strand {

std::string encode_checkpoint(const std::string& model, const Checkpoint& c) {
  CheckpointWriter out;
  out.put("model", model);
  out.put("step", static_cast<std::int64_t>(c.step));
  out.put("rejected_steps", static_cast<std::int64_t>(c.rejected_steps));
  out.put("rhs_evaluations", static_cast<std::int64_t>(c.rhs_evaluations));
  out.put("t", c.t);
  out.put("n", static_cast<std::int64_t>(c.n));
  out.put("dt", c.dt);
  out.put("scheme", c.scheme);
  out.put("config_hash", static_cast<std::int64_t>(c.config_hash));
  out.put("initial_tail", c.initial_tail);
  out.put("closure_baseline", c.closure_baseline);
  out.put("invariant_baseline", c.invariant_baseline);
  out.put("invariant_drift", c.invariant_drift);
  out.put("state", c.state);
  out.put_section("history", c.history);
  out.put_section("controller", c.controller);
  out.put_section("model", c.model_state);
  return out.file();
}

void write_checkpoint(const std::filesystem::path& path, const std::string& model, const Checkpoint& c) {
  write_atomically(path, encode_checkpoint(model, c));
}

Checkpoint decode_checkpoint(const std::string& bytes, const std::string& name, std::string& model) {
  CheckpointReader in = CheckpointReader::from_file(bytes, name);
  const auto reals = [&](std::string_view key) {
    const Eigen::ArrayXd a = in.get_reals(key);
    return std::vector<double>(a.begin(), a.end());
  };
  Checkpoint c;
  c.origin = name;
  model = in.get_text("model");
  const std::int64_t step = in.get_integer("step");
  const std::int64_t rejected = in.get_integer("rejected_steps");
  const std::int64_t evaluations = in.get_integer("rhs_evaluations");
  c.t = in.get_real("t");
  const std::int64_t n = in.get_integer("n");
  if (step < 0 || rejected < 0 || evaluations < 0 || n < 0 || n > std::numeric_limits<int>::max())
    in.corrupt("a negative count or grid size");
  c.step = step;
  c.rejected_steps = rejected;
  c.rhs_evaluations = evaluations;
  c.n = static_cast<int>(n);
  c.dt = in.get_real("dt");
  c.scheme = in.get_text("scheme");
  c.config_hash = static_cast<std::uint64_t>(in.get_integer("config_hash"));
  c.initial_tail = in.get_real("initial_tail");
  c.closure_baseline = reals("closure_baseline");
  c.invariant_baseline = reals("invariant_baseline");
  c.invariant_drift = reals("invariant_drift");
  if (c.invariant_drift.size() != c.invariant_baseline.size()) in.corrupt("not as many invariant drifts as invariants");
  c.state = in.get_reals("state");
  c.history = in.section("history").records();
  c.controller = in.section("controller").records();
  c.model_state = in.section("model").records();
  in.finish();
  return c;
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::string& model) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: no checkpoint to restart from", path.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return decode_checkpoint(bytes, path.string(), model);
}

}  // namespace strand
