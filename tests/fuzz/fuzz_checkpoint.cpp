// The checkpoint reader: any bytes decode or are an InputError, and what decodes encodes back to
// exactly the same bytes (every byte of the file is accounted for). The header's payload length
// and crc32 are first made to match the payload, so that mutations reach the records rather
// than stopping at the checksum (which rejects every one of them).
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "strand/error.hpp"
#include "strand/run/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  // The header: magic (8), format version (4), payload length (8), crc32 (4).
  constexpr std::size_t length_at = 12, crc_at = 20, header = 24;
  if (bytes.size() >= header) {
    const auto length = static_cast<std::uint64_t>(bytes.size() - header);
    const auto crc = static_cast<std::uint32_t>(
        crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data() + header), static_cast<uInt>(length)));
    std::memcpy(bytes.data() + length_at, &length, sizeof length);
    std::memcpy(bytes.data() + crc_at, &crc, sizeof crc);
  }
  std::string model;
  try {
    const strand::Checkpoint c = strand::decode_checkpoint(bytes, "fuzz.bin", model);
    if (strand::encode_checkpoint(model, c) != bytes) __builtin_trap();
  } catch (const strand::InputError&) {
  }
  return 0;
}
