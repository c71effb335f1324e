// The plugin ABI. Each model plugin (a MODULE library strand_<name>.so) exports one
// extern "C" function, strand_plugin_entry, returning a static descriptor. STRAND_ABI_VERSION
// is bumped on any change to the interface headers (a test compares them with
// kernel/interface.lock); STRAND_INTERFACE_HASH, the build's hash of those headers, is compiled
// into the kernel and every plugin. The loader refuses a plugin whose version or hash differs.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/interface_hash.hpp"
#include "strand/plugin/model.hpp"

#define STRAND_ABI_VERSION 4

extern "C" {
struct strand_plugin_descriptor {
  int abi;                     // STRAND_ABI_VERSION; the layout below is that version's
  const char* interface_hash;  // STRAND_INTERFACE_HASH
  const char* name;
  const char* summary;
  const char* default_toml;
  strand::Model* (*create)();
  void (*destroy)(strand::Model*);
};
using strand_plugin_entry_fn = const strand_plugin_descriptor* (*)();
}

// In a plugin's model.cpp: STRAND_REGISTER_MODEL(ClassName, "one-line summary").
// The name comes from the build (STRAND_MODEL_NAME) and the default TOML is embedded from
// the plugin's default.toml by strand_add_model.
#define STRAND_PLUGIN_CONCAT2(a, b) a##b
#define STRAND_PLUGIN_CONCAT(a, b) STRAND_PLUGIN_CONCAT2(a, b)
#define STRAND_REGISTER_MODEL(CLASS, SUMMARY, TOML_SYMBOL)                                           \
  extern const char TOML_SYMBOL[];                                                                   \
  extern "C" STRAND_API const strand_plugin_descriptor* strand_plugin_entry() noexcept {             \
    static const strand_plugin_descriptor descriptor{STRAND_ABI_VERSION,                             \
                                                     STRAND_INTERFACE_HASH,                          \
                                                     STRAND_MODEL_NAME,                              \
                                                     SUMMARY,                                        \
                                                     TOML_SYMBOL,                                    \
                                                     []() -> strand::Model* { return new CLASS(); }, \
                                                     [](strand::Model* m) { delete m; }};            \
    return &descriptor;                                                                              \
  }

namespace strand {

class PluginLibrary;

// What the loader checks of a plugin's descriptor before it uses it: present, this ABI, this
// interface hash, the name expected from the file name, a create and a destroy function
// (summary and default_toml may be null). Throws PluginError naming the file, or for a hash
// mismatch the one line "plugin '<name>' was built against strand interface <hash>, this kernel
// has <hash>: rebuild the plugin".
STRAND_API void check_descriptor(const strand_plugin_descriptor* d, const std::filesystem::path& file,
                                 const std::string& expected_name);

// A model instance that keeps its library loaded until the model is destroyed.
class STRAND_API LoadedModel {
 public:
  LoadedModel(std::shared_ptr<PluginLibrary> library, Model* model);
  ~LoadedModel();
  LoadedModel(LoadedModel&&) noexcept;
  LoadedModel(const LoadedModel&) = delete;
  Model& operator*() const { return *model_; }
  Model* operator->() const { return model_; }
  Model& get() const { return *model_; }

 private:
  std::shared_ptr<PluginLibrary> library_;
  Model* model_;
};

struct PluginInfo {
  std::string name, summary, default_toml;
  std::filesystem::path file;
};

class STRAND_API PluginLoader {
 public:
  // Search path: $STRAND_PLUGIN_PATH (colon-separated), then <exe>/../lib/strand/plugins (the
  // build tree and a relocated install), then <folder of libstrand_kernel.so>/strand/plugins
  // (the same for the runner; for another program, such as python3 with the strand module, the
  // plugins beside the kernel it loaded), then the configured install prefix.
  PluginLoader();
  explicit PluginLoader(std::vector<std::filesystem::path> search_path);
  const std::vector<std::filesystem::path>& search_path() const { return path_; }

  // Names of every loadable plugin on the path, sorted.
  std::vector<std::string> available() const;
  // Loads and checks the plugin called `name`; throws PluginError explaining the failure.
  PluginInfo info(const std::string& name) const;
  LoadedModel create(const std::string& name) const;
  // Loads a plugin from an explicit file (for tests of the failure modes).
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file, const std::string& expected_name);

 private:
  std::shared_ptr<PluginLibrary> find(const std::string& name) const;
  std::vector<std::filesystem::path> path_;
};

}  // namespace strand
