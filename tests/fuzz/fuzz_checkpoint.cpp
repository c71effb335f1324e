// The checkpoint reader: any bytes decode or are an InputError, and what decodes encodes back to
// exactly the same bytes (every byte of the file is accounted for).
#include <cstddef>
#include <cstdint>
#include <string>

#include "strand/error.hpp"
#include "strand/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::string model;
  try {
    const strand::Checkpoint c = strand::decode_checkpoint(bytes, "fuzz.bin", model);
    if (strand::encode_checkpoint(model, c) != bytes) __builtin_trap();
  } catch (const strand::InputError&) {
  }
  return 0;
}
