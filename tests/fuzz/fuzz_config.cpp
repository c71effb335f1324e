// A TOML config and its validation against the kernel's keys and the 3-D curve tables ([curve]
// or [[filament]]): any text is a valid config or an InputError (never another exception, a
// crash or undefined behaviour); a valid one reads its run settings and curves, and its
// resolved TOML parses back to the same resolved TOML.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "strand/error.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const strand::ConfigSpec spec = [] {
    strand::ConfigSpec s;
    strand::declare_kernel_keys(s);
    strand::space::FilamentSet::declare(s);
    return s;
  }();
  std::string resolved;
  try {
    strand::Config config = strand::Config::from_string(text, "fuzz.toml");
    config.validate(spec);
    resolved = config.to_toml(&spec);
    strand::RunSettings::from(config);
    for (const auto& table : strand::curve_tables(config)) strand::read_curve(config, 3, table);
  } catch (const strand::InputError&) {
    if (resolved.empty()) return 0;
  }
  strand::Config again = strand::Config::from_string(resolved, "resolved.toml");  // must not throw
  again.validate(spec);
  if (again.to_toml(&spec) != resolved) __builtin_trap();
  return 0;
}
