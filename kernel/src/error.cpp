#include "strand/error.hpp"

#include <atomic>

namespace strand {

// Out of line on purpose (error.hpp): the vtables live in the kernel, not in every plugin.
InputError::~InputError() = default;
PluginError::~PluginError() = default;
SolverError::~SolverError() = default;
NonFiniteError::~NonFiniteError() = default;
Interrupted::~Interrupted() = default;

namespace {
std::atomic<bool (*)()> interrupt_check{nullptr};
}  // namespace

void set_interrupt_check(bool (*check)()) { interrupt_check = check; }

void check_interrupt() {
  if (auto check = interrupt_check.load(); check && check())
    throw Interrupted("interrupted during the set-up; nothing was written");
}

}  // namespace strand
