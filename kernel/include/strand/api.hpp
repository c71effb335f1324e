// Export macro and version of the strand kernel.
#pragma once

#define STRAND_API __attribute__((visibility("default")))

namespace strand {
inline constexpr const char* version = "0.1.0";
// The git commit the kernel was built from (12 hex digits, "-dirty" when tracked files differed
// from it at build time), or "unknown" when built outside a git checkout.
STRAND_API const char* commit();
// Whether this build writes HDF5 output ([output] format = "hdf5" or "both"; CMake STRAND_HDF5).
STRAND_API bool has_hdf5();
}  // namespace strand
