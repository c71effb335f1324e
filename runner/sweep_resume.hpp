// runner sweep: a rerun into the same folder continues the sweep. DIR/sweep.points lists the
// points with a hash of each resolved config; a rerun must define the same points, then skips
// the finished ones, continues interrupted ones from their checkpoint and reruns the others.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sweep_grid.hpp"
#include "sweep_results.hpp"

namespace strand::runner {

// The hash sweep.points records of a point's resolved config (FNV-1a of its TOML, in hex).
std::string hex_hash(const std::string& text);

// DIR/sweep.points: written (after `heading`, a comment line) on the first run, compared on a
// rerun; another sweep's folder is an InputError.
void claim_folder(const std::filesystem::path& dir, const std::vector<Point>& points, const std::string& heading);

// Whether the point in `dir` continues from its checkpoint (`runner --restart`): it was
// interrupted (or killed before it wrote run.json) and its checkpoint, of `model`, reads back.
bool continues_from_checkpoint(const std::filesystem::path& dir, const PointFolder& folder, const std::string& model);

}  // namespace strand::runner
