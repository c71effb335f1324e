// The plugin descriptor check: a descriptor built from the input (ABI number; name, summary,
// default TOML, create and destroy each present or null; the interface hash this kernel's or,
// with flag bit 6, read from the input after the other strings, or null) passes check_descriptor only if the
// loader can then use it as it does (PluginInfo's strings, create, destroy); otherwise it is
// a PluginError.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "strand/error.hpp"
#include "strand/plugin/plugin.hpp"

namespace {
strand::Model* no_model() { return nullptr; }
void destroy(strand::Model* m) { delete m; }

// Reads the next NUL-ended string of the input, or null when the flag byte says so.
const char* next_string(const std::string& in, std::size_t& pos, unsigned char flags, int bit) {
  if (!(flags & (1u << bit)) || pos > in.size()) return nullptr;
  const char* s = in.c_str() + pos;
  pos += std::strlen(s) + 1;
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  int abi = 0;
  std::memcpy(&abi, data, sizeof abi);
  const unsigned char flags = data[4];
  const std::string in(reinterpret_cast<const char*>(data) + 5, size - 5);  // c_str() ends it
  std::size_t pos = 0;
  const char* expected = next_string(in, pos, 0xff, 0);
  const char* name = next_string(in, pos, flags, 0);
  const char* summary = next_string(in, pos, flags, 1);
  const char* toml = next_string(in, pos, flags, 2);
  const char* hash = (flags & 64) ? next_string(in, pos, 0xff, 0) : STRAND_INTERFACE_HASH;
  strand_plugin_descriptor d{
      abi, hash, name, summary, toml, (flags & 8) ? no_model : nullptr, (flags & 16) ? destroy : nullptr};
  try {
    strand::check_descriptor((flags & 32) ? nullptr : &d, "fuzz.so", expected);
  } catch (const strand::PluginError&) {
    return 0;
  }
  // What PluginLoader::info and create do with a descriptor that passed.
  const std::string info[] = {d.name, d.summary ? d.summary : "", d.default_toml ? d.default_toml : ""};
  if (strand::Model* m = d.create()) d.destroy(m);
  return 0;
}
