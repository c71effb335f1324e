#include "sweep_resume.hpp"

#include <fmt/format.h>

#include <cstdint>

#include "strand/error.hpp"
#include "strand/run/output.hpp"
#include "strand/run/simulation.hpp"

namespace strand::runner {

namespace fs = std::filesystem;

std::string hex_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

void claim_folder(const fs::path& dir, const std::vector<Point>& points, const std::string& heading) {
  std::string listing;
  for (const auto& p : points) listing += fmt::format("{} {} {}\n", p.name, p.hash, fmt::join(p.assignments, " "));
  const fs::path manifest = dir / "sweep.points";
  // The points are compared, not the heading: the same config may be named by another path.
  if (auto old = read_text(manifest)) {
    if (old->substr(old->find('\n') + 1) == listing) return;
    throw InputError(
        fmt::format("--output {}: the folder holds another sweep ({} defines other points or "
                    "configurations); give another --output",
                    dir.string(), manifest.string()));
  }
  fs::create_directories(dir / "logs");
  write_atomically(manifest, heading + "\n" + listing);
}

bool continues_from_checkpoint(const fs::path& dir, const PointFolder& folder, const std::string& model) {
  if (!folder.checkpoint || folder.status.value_or("interrupted") != "interrupted") return false;
  try {
    std::string saved_model;
    read_checkpoint(dir / "checkpoint.bin", saved_model);
    return saved_model == model;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace strand::runner
