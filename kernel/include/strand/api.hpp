// Export macro and version of the strand kernel.
#pragma once

#define STRAND_API __attribute__((visibility("default")))

namespace strand {
inline constexpr const char* version = "0.1.0";
}  // namespace strand
