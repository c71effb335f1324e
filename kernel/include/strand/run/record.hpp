// Runs a model in-process, exactly as the runner does (validate, configure, simulate), and
// records its diagnostics rows: the harness of the plugin test suites, benchmarks and scripts.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strand/api.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/simulation.hpp"

namespace strand {

struct STRAND_API Record {
  std::vector<std::string> names;  // diagnostics, without t
  std::vector<double> t;
  std::vector<std::vector<double>> rows;
  RunResult result;

  // The named diagnostic over all rows; throws std::out_of_range for an unknown name.
  std::vector<double> column(std::string_view name) const;
  // The named diagnostic in the row at `time` (within 1e-9); throws std::out_of_range.
  double at(double time, std::string_view name) const;
};

using ModelPtr = std::unique_ptr<Model, void (*)(Model*)>;
// A model from a plugin's descriptor (in a plugin's own suite: strand_plugin_entry()).
STRAND_API ModelPtr make_model(const strand_plugin_descriptor* descriptor);

// Parses `toml`, applies `sets` (section.key=value), validates and runs to time.t_end.
STRAND_API Record record(Model& model, std::string_view toml, const std::vector<std::string>& sets = {});

}  // namespace strand
