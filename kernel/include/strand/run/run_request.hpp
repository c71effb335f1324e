// One run's configuration, resolved the same way by the runner, its sweep and scan-dt, and the
// Python module: the model's embedded default experiment, a TOML file or a config a program
// built; then the overrides (--set), in order; then validation against the kernel's and the
// model's keys, which fills in the defaults.
//
//   strand::RunRequest request(loader.info("curvature2d"));
//   request.file("fig06.toml").set("time.dt=0.0005");
//   const strand::ResolvedConfig run = request.resolve(*model);  // run.config, run.spec
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "strand/api.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/model.hpp"
#include "strand/plugin/plugin.hpp"

namespace strand {

struct ResolvedConfig {
  Config config;    // validated, every default filled in
  ConfigSpec spec;  // the kernel's and the model's keys (config.to_toml(&spec) documents them)
};

// Where the shipped experiments are: the source tree's share/configs (a build tree's runner) and
// the install prefix's share/strand/configs, those that exist.
STRAND_API std::vector<std::string> shipped_config_folders();
// The first line of a run folder's config.toml: "# resolved configuration of a <model> run from
// <source> (defaults filled in)", source as RunRequest::source() names it.
STRAND_API std::string config_header(const std::string& model, const std::string& source);

class STRAND_API RunRequest {
 public:
  // The model's default experiment until file() or config() names another source.
  explicit RunRequest(const PluginInfo& model);

  // A TOML file; an empty path keeps the default experiment (the runner without --config). A
  // relative path that names no file here is looked up among the shipped configs
  // (shipped_config_folders()), so `--config rod.toml` works from any folder; source() is then
  // the file found. A miss is an InputError listing where it looked.
  RunRequest& file(std::string path);
  // A config a program built (the Python module's dict), or an earlier run's resolved config.
  RunRequest& config(Config config);
  // "section.key=value" as Config::set takes it; `origin` is what messages name for the key
  // (default "--set <assignment>").
  RunRequest& set(std::string assignment, std::string origin = {});
  RunRequest& set(const std::vector<std::string>& assignments);

  const std::string& model() const { return model_; }
  // What the run's records name as its config: the file, "(default)" for the default
  // experiment, or a built config's source name ("config dict").
  std::string source() const;

  // Reads the source, applies the overrides in order and validates the result against the
  // kernel's keys and `model`'s. Throws InputError (the file, line and key).
  ResolvedConfig resolve(const Model& model) const;

 private:
  std::string model_, default_toml_, file_;
  std::optional<Config> config_;
  std::vector<std::pair<std::string, std::string>> sets_;  // assignment, origin
};

}  // namespace strand
