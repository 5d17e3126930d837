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
  std::uint32_t crc = Crc32c::extend(0, head + kRecordLengthAt, 4);  // the length is covered: a flipped length fails
  crc = Crc32c::extend(crc, head + kRecordTypeAt, kRecordHeadSize - kRecordTypeAt);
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
  std::uint32_t crc = Crc32c::extend(0, head + kRecordLengthAt, 4);
  crc = Crc32c::extend(crc, head + kRecordTypeAt, out.size() - start - kRecordTypeAt);
  std::memcpy(out.data() + start + kRecordCrcAt, &crc, 4);
}

void SessionFormat::appendClosingRecords(std::string& out, std::uint64_t data_end, std::int64_t receive_ns,
                                         const std::vector<IndexEntry>& index, std::string_view summary) {
  std::string index_body;
  put<std::uint32_t>(index_body, static_cast<std::uint32_t>(index.size()));
  for (const auto& e : index) {
    put<std::uint64_t>(index_body, e.offset);
    put<std::int64_t>(index_body, e.receive_ns);
    put<std::uint64_t>(index_body, e.ordinal);
  }
  const std::uint64_t index_offset = data_end + out.size();
  appendRecord(out, RecordType::Index, receive_ns, index_body);
  const std::uint64_t summary_offset = data_end + out.size();
  appendRecord(out, RecordType::Summary, receive_ns, summary);
  std::string footer;
  put<std::uint64_t>(footer, index_offset);
  put<std::uint64_t>(footer, summary_offset);
  put<std::uint64_t>(footer, data_end);
  footer.append(kFooterMagic, sizeof kFooterMagic);
  appendRecord(out, RecordType::Footer, receive_ns, footer);
}

bool SessionFormat::parseIndex(std::string_view body, std::vector<IndexEntry>& out) {
  if (body.size() < 4) return false;
  const auto* p = reinterpret_cast<const std::uint8_t*>(body.data());
  const std::uint32_t count = load<std::uint32_t>(p);
  if (body.size() != 4 + std::size_t(count) * kIndexEntrySize) return false;  // the count is checked before use
  out.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::uint8_t* e = p + 4 + std::size_t(i) * kIndexEntrySize;
    out[i] = {load<std::uint64_t>(e), load<std::int64_t>(e + 8), load<std::uint64_t>(e + 16)};
  }
  return true;
}

}  // namespace aspace::replay
