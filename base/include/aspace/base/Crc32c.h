#pragma once
// Crc32c: CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of every session-file
// record and of the model file.
// Chosen over CRC-32 (zlib) for its better error detection on short messages (same choice as
// iSCSI, ext4 metadata, LevelDB); computed in software, 8 bytes per step.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace aspace::base {

class Crc32c {
 public:
  /// Continues a running CRC (start with 0) over `size` bytes.
  static std::uint32_t extend(std::uint32_t crc, const void* data, std::size_t size);
  static std::uint32_t of(const void* data, std::size_t size) { return extend(0, data, size); }
  static std::uint32_t of(std::string_view bytes) { return extend(0, bytes.data(), bytes.size()); }
};

}  // namespace aspace::base
