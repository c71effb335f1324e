// --set: each line of the input is one assignment applied to a valid config, which is then
// validated; every assignment is applied or an InputError, and the result is a valid config or
// an InputError (never another exception, a crash or undefined behaviour).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "strand/error.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"

namespace {
constexpr const char* base = R"toml([grid]
N = 16
[time]
dt = 0.01
[[filament]]
x = "cos(a)"
y = "sin(a)"
z = "0"
[[filament]]
x = "3 + cos(a)"
y = "sin(a)"
z = "0"
)toml";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  static const strand::ConfigSpec spec = [] {
    strand::ConfigSpec s;
    strand::declare_kernel_keys(s);
    strand::space::FilamentSet::declare(s);
    return s;
  }();
  static const strand::Config parsed = strand::Config::from_string(base, "base.toml");
  strand::Config config = parsed;
  for (std::string line; std::getline(lines, line);) {
    try {
      config.set(line);
    } catch (const strand::InputError&) {
    }
  }
  try {
    config.validate(spec);
    strand::RunSettings::from(config);
    config.to_toml(&spec);
  } catch (const strand::InputError&) {
  }
  return 0;
}
