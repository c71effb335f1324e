#include "strand/error.hpp"

namespace strand {

// Out of line on purpose (error.hpp): the vtables live in the kernel, not in every plugin.
InputError::~InputError() = default;
PluginError::~PluginError() = default;
SolverError::~SolverError() = default;
NonFiniteError::~NonFiniteError() = default;

}  // namespace strand
