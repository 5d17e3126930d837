#include "aspace/replay/SessionFormat.h"

#include "aspace/base/Crc32c.h"

namespace aspace::replay {

using base::Crc32c;

std::string SessionFormat::header(std::int64_t created_unix_ns) {
  std::string h(kMagic, sizeof kMagic);
  put<std::uint16_t>(h, kMajor);
  put<std::uint16_t>(h, kMinor);
  put<std::uint32_t>(h, static_cast<std::uint32_t>(kHeaderSize));
  put<std::int64_t>(h, created_unix_ns);
  put<std::uint32_t>(h, 0);
  put<std::uint32_t>(h, Crc32c::of(h.data(), h.size()));
  return h;
}

std::uint32_t SessionFormat::recordCrc(const std::uint8_t* head, std::string_view body) {
  std::uint32_t crc = Crc32c::extend(0, head + 4, 4);  // the length is covered: a flipped length fails
  crc = Crc32c::extend(crc, head + 12, kRecordHeadSize - 12);
  return Crc32c::extend(crc, body.data(), body.size());
}

void SessionFormat::appendRecord(std::string& out, RecordType type, std::int64_t receive_ns, std::string_view body) {
  appendRecord(out, type, receive_ns, body, {});
}

void SessionFormat::appendRecord(std::string& out, RecordType type, std::int64_t receive_ns, std::string_view body_a,
                                 std::string_view body_b) {
  const std::size_t start = out.size();
  const std::uint32_t length = static_cast<std::uint32_t>(body_a.size() + body_b.size());
  put<std::uint32_t>(out, kSync);
  put<std::uint32_t>(out, length);
  put<std::uint32_t>(out, 0);  // CRC, filled below
  out.push_back(static_cast<char>(type));
  out.push_back(0);
  put<std::uint16_t>(out, 0);
  put<std::int64_t>(out, receive_ns);
  out.append(body_a);
  out.append(body_b);
  const auto* head = reinterpret_cast<const std::uint8_t*>(out.data() + start);
  std::uint32_t crc = Crc32c::extend(0, head + 4, 4);
  crc = Crc32c::extend(crc, head + 12, out.size() - start - 12);
  std::memcpy(out.data() + start + 8, &crc, 4);
}

}  // namespace aspace::replay
