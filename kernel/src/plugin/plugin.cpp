#include "strand/plugin/plugin.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <string_view>

#include "strand/error.hpp"
#include "strand/io/config.hpp"

namespace strand {

namespace fs = std::filesystem;

class PluginLibrary {
 public:
  PluginLibrary(void* handle, const strand_plugin_descriptor* d, fs::path file)
      : handle_(handle), descriptor_(d), file_(std::move(file)) {}
  ~PluginLibrary() { dlclose(handle_); }
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  const strand_plugin_descriptor& descriptor() const { return *descriptor_; }
  const fs::path& file() const { return file_; }

 private:
  void* handle_;
  const strand_plugin_descriptor* descriptor_;
  fs::path file_;
};

LoadedModel::LoadedModel(std::shared_ptr<PluginLibrary> library, Model* model)
    : library_(std::move(library)), model_(model) {}
LoadedModel::LoadedModel(LoadedModel&& o) noexcept : library_(std::move(o.library_)), model_(o.model_) {
  o.model_ = nullptr;
}
LoadedModel::~LoadedModel() {
  // The model's code lives in the library: destroy it before the library can close.
  if (model_) library_->descriptor().destroy(model_);
}

namespace {
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}
// The folder of libstrand_kernel.so: a program that is not the runner (Python, with the module
// anywhere) finds the plugins installed or built beside the kernel it loaded.
fs::path kernel_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&executable_dir), &info) == 0 || !info.dli_fname) return {};
  return fs::absolute(info.dli_fname).parent_path();
}
std::string file_name(const std::string& model) { return "strand_" + model + ".so"; }

// A model name becomes part of a library's file name: only [a-z0-9_]+ (no '/', no "..") may, so
// a name from the command line, Python or a checkpoint cannot reach a library outside the path.
constexpr std::size_t max_name_length = 64;
bool valid_name(std::string_view name) {
  return !name.empty() && name.size() <= max_name_length && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}
void check_name(const std::string& name) {
  if (valid_name(name)) return;
  const std::string shown = name.size() > max_name_length ? name.substr(0, max_name_length) + "..." : name;
  throw InputError(fmt::format("'{}' ({} characters) is not a model name: a model name is 1 to {} of a-z, 0-9 and _",
                               shown, name.size(), max_name_length));
}

// dlopen maps a truncated library and the loader's first touch past its end is a SIGBUS: check
// that the ELF header, the program headers and every segment they describe lie in the file.
void check_elf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  auto bad = [&](const std::string& why) {
    throw PluginError(
        fmt::format("{} is not a loadable plugin: {} (a damaged or truncated file?)", file.string(), why));
  };
  if (!in || ec) bad("it cannot be read");
  Elf64_Ehdr h{};
  if (!in.read(reinterpret_cast<char*>(&h), sizeof h) || std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0)
    bad("no ELF header");
  if (h.e_ident[EI_CLASS] != ELFCLASS64 || h.e_phentsize != sizeof(Elf64_Phdr)) bad("not a 64-bit ELF file");
  if (h.e_phoff > size || h.e_phnum * std::uint64_t{sizeof(Elf64_Phdr)} > size - h.e_phoff)
    bad("its program headers lie beyond its end");
  if (h.e_shoff > size || h.e_shnum * std::uint64_t{h.e_shentsize} > size - h.e_shoff)
    bad("its section headers lie beyond its end");
  in.seekg(static_cast<std::streamoff>(h.e_phoff));
  for (int i = 0; i < h.e_phnum; ++i) {
    Elf64_Phdr p{};
    if (!in.read(reinterpret_cast<char*>(&p), sizeof p)) bad("its program headers cannot be read");
    if (p.p_type != PT_NULL && (p.p_offset > size || p.p_filesz > size - p.p_offset))
      bad(fmt::format("its segment {} ends at byte {}, the file has {}", i, p.p_offset + p.p_filesz, size));
  }
}
}  // namespace

PluginLoader::PluginLoader() {
  if (const char* env = std::getenv("STRAND_PLUGIN_PATH")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t colon = std::min(s.find(':', start), s.size());
      if (colon > start) path_.emplace_back(s.substr(start, colon - start));
      start = colon + 1;
    }
  }
  path_.push_back(executable_dir() / ".." / STRAND_PLUGIN_SUBDIR);
  if (const fs::path kernel = kernel_dir(); !kernel.empty()) path_.push_back(kernel / "strand" / "plugins");
  path_.emplace_back(STRAND_INSTALL_PLUGIN_DIR);
  for (auto& p : path_) p = p.lexically_normal();
  path_.erase(std::unique(path_.begin(), path_.end()), path_.end());
}

PluginLoader::PluginLoader(std::vector<fs::path> search_path) : path_(std::move(search_path)) {}

std::vector<std::string> PluginLoader::available() const {
  std::set<std::string> names;
  for (const auto& dir : path_) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string f = entry.path().filename().string();
      if (f.starts_with("strand_") && f.ends_with(".so") && valid_name(f.substr(7, f.size() - 10)))
        names.insert(f.substr(7, f.size() - 10));
    }
  }
  return {names.begin(), names.end()};
}

void check_descriptor(const strand_plugin_descriptor* d, const fs::path& file, const std::string& expected_name) {
  if (!d || d->abi != STRAND_ABI_VERSION)
    throw PluginError(
        fmt::format("{} was built for plugin ABI {}, but this strand uses ABI {}: rebuild the plugin "
                    "against this strand",
                    file.string(), d ? d->abi : -1, STRAND_ABI_VERSION));
  // Read only once the version is known: an older descriptor has no hash field.
  if (!d->interface_hash || std::string_view(d->interface_hash) != STRAND_INTERFACE_HASH)
    throw PluginError(
        fmt::format("plugin '{}' was built against strand interface {}, this kernel has {}: rebuild the "
                    "plugin",
                    expected_name, d->interface_hash ? d->interface_hash : "(none)", STRAND_INTERFACE_HASH));
  if (!d->name || expected_name != d->name)
    throw PluginError(fmt::format("{} says it is the model '{}', not '{}'", file.string(), d->name ? d->name : "(null)",
                                  expected_name));
  if (!d->create || !d->destroy)
    throw PluginError(
        fmt::format("{}: the plugin's descriptor has no {} function", file.string(), d->create ? "destroy" : "create"));
}

std::shared_ptr<PluginLibrary> PluginLoader::open(const fs::path& file, const std::string& expected_name) {
  check_elf(file);
  dlerror();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw PluginError(fmt::format("cannot load plugin {}: {}", file.string(), dlerror()));
  auto entry = reinterpret_cast<strand_plugin_entry_fn>(dlsym(handle, "strand_plugin_entry"));
  if (!entry) {
    const std::string why = dlerror();
    dlclose(handle);
    throw PluginError(
        fmt::format("{} is not a strand plugin: it has no entry point strand_plugin_entry ({})", file.string(), why));
  }
  const strand_plugin_descriptor* d = entry();
  try {
    check_descriptor(d, file, expected_name);
  } catch (const PluginError&) {
    dlclose(handle);
    throw;
  }
  return std::make_shared<PluginLibrary>(handle, d, file);
}

std::shared_ptr<PluginLibrary> PluginLoader::find(const std::string& name) const {
  check_name(name);
  std::vector<std::string> tried;
  for (const auto& dir : path_) {
    const fs::path file = dir / file_name(name);
    if (std::error_code ec; fs::is_regular_file(file, ec)) return open(file, name);
    tried.push_back(dir.string());
  }
  const auto names = available();
  const std::string hint = did_you_mean(name, names, "'", "'");
  throw PluginError(fmt::format("no model '{}'{}: {} is not in {}; available: {}", name, hint, file_name(name),
                                fmt::join(tried, ", "),
                                names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
}

PluginInfo PluginLoader::info(const std::string& name) const {
  auto lib = find(name);
  const auto& d = lib->descriptor();
  return {d.name, d.summary ? d.summary : "", d.default_toml ? d.default_toml : "", lib->file()};
}

LoadedModel PluginLoader::create(const std::string& name) const {
  auto lib = find(name);
  Model* m = lib->descriptor().create();
  if (!m) throw PluginError(fmt::format("{}: the plugin's factory returned no model", lib->file().string()));
  return LoadedModel(std::move(lib), m);
}

}  // namespace strand
