// run.h5, the HDF5 form of a run's output (the layout: strand/run/output.hpp). Private to the
// kernel: OutputFolder is its only user.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "strand/plugin/model.hpp"
#include "strand/run/output.hpp"

namespace strand {

// What run.h5 says in words: the resolved configuration (TOML; its numbers also become root
// attributes "section.key") and, per diagnostics column after t, its meaning and unit.
struct RunFileText {
  std::string config_toml;
  std::vector<std::string> long_names, units;
};

class RunFile {
 public:
  // A new file at path (an old one replaced): written under a temporary name with the metadata,
  // the diagnostics columns (t first) and empty datasets, renamed, then opened for writing.
  static std::unique_ptr<RunFile> create(const std::filesystem::path& path, const RunInfo& info,
                                         const std::vector<std::string>& diagnostic_columns, const RunFileText& text);
  // An existing file, to continue (a restart); std::runtime_error when it cannot be read.
  static std::unique_ptr<RunFile> open(const std::filesystem::path& path);
  ~RunFile();
  RunFile(const RunFile&) = delete;
  RunFile& operator=(const RunFile&) = delete;

  // The diagnostics columns after t, as the file holds them (to check a restart against).
  std::vector<std::string> diagnostic_names() const;
  void add_diagnostics(double t, const std::vector<double>& values);
  void add_snapshot(std::size_t index, double t, const std::vector<CurveGeometry>& curves);
  // Drops the rows and snapshots after time t (keep(time, t) false); returns the index after
  // the last snapshot kept (0 when none is).
  std::size_t cut(double t);

 private:
  struct Impl;
  explicit RunFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Whether a row or snapshot at `time` belongs to a run restarted at t (round-off tolerant).
inline bool keep_time(double time, double t) { return time <= t * (1 + 1e-12) + 1e-300; }

}  // namespace strand
