#include "strand/run/run_request.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>

#include "strand/error.hpp"
#include "strand/run/simulation.hpp"

namespace strand {

namespace fs = std::filesystem;

std::vector<std::string> shipped_config_folders() {
  std::vector<std::string> folders;
  for (const char* folder : {STRAND_SOURCE_CONFIG_DIR, STRAND_INSTALL_CONFIG_DIR}) {
    std::error_code ec;
    if (fs::is_directory(folder, ec) && std::find(folders.begin(), folders.end(), std::string(folder)) == folders.end())
      folders.emplace_back(folder);
  }
  return folders;
}

std::string config_header(const std::string& model, const std::string& source) {
  return fmt::format("# resolved configuration of a {} run from {} (defaults filled in)\n", model,
                     source == "(default)" ? "its default experiment" : source);
}

namespace {

// `path` itself when it names something, else the first shipped config of that relative name.
std::string find_config(const std::string& path) {
  std::error_code ec;
  if (path.empty() || fs::exists(path, ec) || fs::path(path).is_absolute()) return path;
  std::vector<std::string> looked = {"."};
  for (const std::string& folder : shipped_config_folders()) {
    const fs::path candidate = fs::path(folder) / path;
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
    looked.push_back(folder);
  }
  throw InputError(fmt::format("{}: config file not found (looked in {})", path, fmt::join(looked, ", ")));
}

}  // namespace

RunRequest::RunRequest(const PluginInfo& model) : model_(model.name), default_toml_(model.default_toml) {}

RunRequest& RunRequest::file(std::string path) {
  file_ = find_config(path);
  config_.reset();
  return *this;
}

RunRequest& RunRequest::config(Config config) {
  config_ = std::move(config);
  file_.clear();
  return *this;
}

RunRequest& RunRequest::set(std::string assignment, std::string origin) {
  sets_.emplace_back(std::move(assignment), std::move(origin));
  return *this;
}

RunRequest& RunRequest::set(const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) set(a);
  return *this;
}

std::string RunRequest::source() const {
  if (config_) return config_->source();
  return file_.empty() ? "(default)" : file_;
}

ResolvedConfig RunRequest::resolve(const Model& model) const {
  ResolvedConfig out;
  // Branch by branch: a copy of a Config loses its source lines (config.hpp), so a parsed
  // one is moved in, never copied through a conditional expression.
  if (config_)
    out.config = *config_;
  else if (file_.empty())
    out.config = Config::from_string(default_toml_, model_ + " default.toml");
  else
    out.config = Config::from_file(file_);
  for (const auto& [assignment, origin] : sets_) out.config.set(assignment, origin);
  out.spec = validated_spec(model, out.config);
  return out;
}

}  // namespace strand
