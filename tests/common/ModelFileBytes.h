#pragma once
// Model files written by hand, for tests that need one the trainer would not write: the 16-byte
// header around a serialized ActionModelFile and, as since format 1.4, its checksum trailer
// (field 22: tag B5 01 and the CRC-32C of the payload before it; docs/aspace-model.md).
#include <cstdint>
#include <string>

#include "aspace/base/Crc32c.h"
#include "aspace/model.pb.h"

namespace aspace::testing {

inline std::string modelFileBytes(proto::ActionModelFile f, bool checksum = true) {
  f.clear_payload_crc32c();
  std::string p = f.SerializeAsString(), bytes("ASPCMODL", 8);
  if (checksum) {
    const std::uint32_t crc = base::Crc32c::of(p);
    p += "\xB5\x01";
    for (int b = 0; b < 4; ++b) p.push_back(static_cast<char>((crc >> (8 * b)) & 0xff));
  }
  for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<char>((std::uint64_t(p.size()) >> (8 * b)) & 0xff));
  return bytes + p;
}

}  // namespace aspace::testing
