#include "strand/run/run_request.hpp"

#include "strand/run/simulation.hpp"

namespace strand {

RunRequest::RunRequest(const PluginInfo& model) : model_(model.name), default_toml_(model.default_toml) {}

RunRequest& RunRequest::file(std::string path) {
  file_ = std::move(path);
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
