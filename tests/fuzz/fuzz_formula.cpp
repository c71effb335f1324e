// A formula of the parameter a (muparser): any text parses or is an InputError, and evaluating
// a parsed one gives a finite value or an InputError naming the point.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "strand/error.hpp"
#include "strand/io/formula.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const strand::Formula f(text, "fuzz");
    for (double a : {0.0, 0.25, 1.0, -3.5, 1e300}) {
      const double v = f(a);
      if (!std::isfinite(v)) __builtin_trap();
    }
  } catch (const strand::InputError&) {
  }
  return 0;
}
