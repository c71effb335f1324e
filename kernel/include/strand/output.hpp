// One folder per run: config.toml, run.json, diagnostics.csv, snapshots/ (.vtp per output
// time, collected by snapshots.pvd for ParaView, and .csv). Every file is written to a
// temporary name and renamed, so a reader never sees a half-written file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/model.hpp"

namespace strand {

STRAND_API void write_atomically(const std::filesystem::path& path, const std::string& content);

class STRAND_API OutputFolder {
 public:
  explicit OutputFolder(std::filesystem::path dir);
  const std::filesystem::path& dir() const { return dir_; }

  void write_config(const std::string& toml);
  void write_run_json(const std::string& json);
  void set_diagnostic_names(std::vector<std::string> names);
  void add_diagnostics(double t, const std::vector<double>& values);  // rewrites the csv
  void write_snapshot(double t, const std::vector<CurveGeometry>& curves);
  // Continues the folder of a run restarted at time t: keeps diagnostics rows and snapshots up
  // to t (those after it belong to the part of the run that is being redone).
  void resume(double t);

 private:
  std::filesystem::path dir_;
  std::vector<std::string> names_;
  std::string csv_;
  std::vector<std::pair<double, std::string>> snapshots_;
};

}  // namespace strand
