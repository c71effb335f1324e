// runner sweep: what a point's folder holds (run.json, the last diagnostics row), and the
// sweep's table of every point, DIR/sweep.csv.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sweep_grid.hpp"

namespace strand::runner {

// A file's content, or nothing when it cannot be read.
std::optional<std::string> read_text(const std::filesystem::path& path);

// A point's folder as the sweep sees it: run.json read generically (every number and boolean,
// nested objects flattened as "object.key"; a malformed run.json as none), the last diagnostics
// row, and whether it holds a checkpoint.
struct PointFolder {
  std::optional<std::string> status, message;                  // run.json's
  std::vector<std::pair<std::string, std::string>> numbers;    // run.json's numbers and booleans
  std::vector<std::pair<std::string, std::string>> final_row;  // the last diagnostics row, without t
  bool checkpoint = false;
};

PointFolder read_point_folder(const std::filesystem::path& dir);

// Whether a run.json status is a final result (completed or blew_up): such a point is not rerun.
bool finished_status(const std::optional<std::string>& status);

// The runner's exit codes (main.cpp) as statuses.
std::string status_of_exit(int code);

// One row of sweep.csv.
struct Row {
  std::string status = "pending";
  std::optional<int> exit_code;
  std::string message;
  PointFolder folder;
};

// sweep.csv: a row per point with its --vary values, status, exit code, run.json's numbers,
// the last diagnostics row (a diagnostic named like a run.json field as final_<name>) and the
// message.
std::string sweep_csv(const std::vector<Vary>& varies, const std::vector<Point>& points, const std::vector<Row>& rows);

}  // namespace strand::runner
