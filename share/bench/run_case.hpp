// One in-process run of a shipped config with overrides, for the benchmarks that compare runs
// (work-precision, time to accuracy): its last diagnostics row, result and columns. No output
// files; the wall time is RunResult::wall_seconds (the stepping, not the set-up).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/simulation.hpp"

namespace strand::bench {

struct Outcome {
  std::vector<double> row;  // the last diagnostics row
  RunResult result;
  std::vector<Diagnostic> columns;
  bool finished() const { return !result.blew_up && !result.failed; }
};

inline Outcome run(const PluginLoader& loader, const std::string& model, const std::string& config_file,
                   const std::vector<std::string>& sets) {
  LoadedModel m = loader.create(model);
  Config config = Config::from_file(config_file);
  for (const auto& s : sets) config.set(s);
  validated_spec(*m, config);
  Simulation sim(*m, config);
  Outcome o;
  Observer obs;
  obs.diagnostics = [&](double, const State&, const std::vector<double>& d) { o.row = d; };
  o.result = sim.run(obs);
  o.columns = sim.diagnostic_columns();
  return o;
}

// accuracy_error of `o` against `reference`, matching columns by name (another formulation of the
// same model may declare other columns); NaN for a run that did not finish.
inline double error_against(const Outcome& o, const Outcome& reference) {
  if (!o.finished()) return NAN;
  std::vector<double> row(reference.columns.size(), NAN);
  for (std::size_t i = 0; i < reference.columns.size(); ++i)
    for (std::size_t j = 0; j < o.columns.size() && j < o.row.size(); ++j)
      if (o.columns[j].name == reference.columns[i].name) row[i] = o.row[j];
  return accuracy_error(reference.columns, row, reference.row);
}

}  // namespace strand::bench
