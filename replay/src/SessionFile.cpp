#include "aspace/replay/SessionFile.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "aspace/base/Crc32c.h"
#include "aspace/base/RegularFile.h"
#include "aspace/base/UniqueFd.h"
#include "aspace/replay/SessionError.h"

namespace aspace::replay {

using base::Crc32c;

namespace {
using F = SessionFormat;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

}  // namespace

SessionFile::SessionFile(const std::string& path, const std::string& name) : path_(name.empty() ? path : name) {
  try {
    // Regular files only, opened without blocking: a FIFO or device is refused, never waited on.
    // The mapping keeps the bytes once the descriptor is closed.
    const base::RegularFile file(path);
    size_ = file.size();
    map_ = base::FileMapping(file.fd(), size_, path);
    data_ = map_.data();
  } catch (const base::FileError& e) {
    throw SessionError(path_, e.reason());
  }
  if (size_ < F::kHeaderSize)
    throw SessionError(path_, "expected a " + std::to_string(F::kHeaderSize) + "-byte session header, found " +
                                 std::to_string(size_) + " bytes");
  if (std::memcmp(data_, F::kMagic, sizeof F::kMagic) != 0)
    throw SessionError(path_, "not an aspace session file (expected magic \\x89ASR\\r\\n\\x1a\\n)");
  if (Crc32c::of(data_, F::kHeaderCrcAt) != F::load<std::uint32_t>(data_ + F::kHeaderCrcAt))
    throw SessionError(path_, "session header checksum mismatch (header damaged)");
  const auto major = F::load<std::uint16_t>(data_ + F::kHeaderMajorAt);
  if (major != F::kMajor)
    throw SessionError(path_, "session format major " + std::to_string(major) + ", expected " + std::to_string(F::kMajor));
  created_unix_ns_ = F::load<std::int64_t>(data_ + F::kHeaderCreatedAt);
  if (!readFooter()) recover();
}

SessionFile::~SessionFile() = default;

std::size_t SessionFile::validRecordAt(std::uint64_t pos, std::uint64_t end, std::string* why) const {
  if (end - pos < F::kRecordHeadSize) {
    if (why) *why = "record head cut short: " + std::to_string(end - pos) + " of " + std::to_string(F::kRecordHeadSize) + " bytes";
    return 0;
  }
  const std::uint8_t* head = data_ + pos;
  const auto sync = F::load<std::uint32_t>(head);
  if (sync != F::kSync) {
    if (why) *why = "expected record sync " + hex32(F::kSync) + ", found " + hex32(sync);
    return 0;
  }
  const auto length = F::load<std::uint32_t>(head + F::kRecordLengthAt);
  if (length > F::kMaxBody) {
    if (why) *why = "record declares " + std::to_string(length) + " bytes, more than the limit";
    return 0;
  }
  if (length > end - pos - F::kRecordHeadSize) {
    if (why)
      *why = "record declares " + std::to_string(length) + " bytes, only " +
             std::to_string(end - pos - F::kRecordHeadSize) + " remain";
    return 0;
  }
  const std::string_view body(reinterpret_cast<const char*>(head + F::kRecordHeadSize), length);
  const auto stored = F::load<std::uint32_t>(head + F::kRecordCrcAt);
  const auto computed = F::recordCrc(head, body);
  if (stored != computed) {
    if (why) *why = "record checksum " + hex32(stored) + ", computed " + hex32(computed);
    return 0;
  }
  const auto type = F::typeOf(head);
  if (type < 1 || type > F::kLastRecordType) {
    if (why) *why = "unknown record type " + std::to_string(type);
    return 0;
  }
  return F::kRecordHeadSize + length;
}

std::uint64_t SessionFile::nextValidRecord(std::uint64_t from, std::uint64_t end) const {
  std::uint8_t sync[4];
  std::memcpy(sync, &F::kSync, 4);
  for (std::uint64_t pos = from; pos + F::kRecordHeadSize <= end;) {
    const void* hit = std::memchr(data_ + pos, sync[0], end - pos);
    if (!hit) break;
    pos = static_cast<std::uint64_t>(static_cast<const std::uint8_t*>(hit) - data_);
    if (pos + F::kRecordHeadSize > end) break;
    if (std::memcmp(data_ + pos, sync, 4) == 0 && validRecordAt(pos, end, nullptr) > 0) return pos;
    ++pos;
  }
  return end;
}

bool SessionFile::readFooter() {
  if (size_ < F::kHeaderSize + F::kFooterRecordSize) return false;
  const std::uint64_t footer_pos = size_ - F::kFooterRecordSize;
  if (validRecordAt(footer_pos, size_, nullptr) != F::kFooterRecordSize) return false;
  const std::uint8_t* head = data_ + footer_pos;
  if (F::typeOf(head) != static_cast<std::uint8_t>(RecordType::Footer)) return false;
  const std::uint8_t* body = head + F::kRecordHeadSize;
  if (std::memcmp(body + F::kFooterMagicAt, F::kFooterMagic, sizeof F::kFooterMagic) != 0) return false;
  const auto index_offset = F::load<std::uint64_t>(body + F::kFooterIndexAt);
  const auto summary_offset = F::load<std::uint64_t>(body + F::kFooterSummaryAt);
  const auto data_end = F::load<std::uint64_t>(body + F::kFooterDataEndAt);
  if (data_end < F::kHeaderSize || index_offset < data_end || summary_offset <= index_offset ||
      summary_offset >= footer_pos)
    return false;
  const std::size_t index_len = validRecordAt(index_offset, footer_pos, nullptr);
  const std::size_t summary_len = validRecordAt(summary_offset, footer_pos, nullptr);
  if (index_len == 0 || summary_len == 0 || F::typeOf(data_ + index_offset) != static_cast<std::uint8_t>(RecordType::Index) ||
      F::typeOf(data_ + summary_offset) != static_cast<std::uint8_t>(RecordType::Summary))
    return false;
  auto bodyOf = [&](std::uint64_t pos, std::size_t len) {
    return std::string_view(reinterpret_cast<const char*>(data_ + pos + F::kRecordHeadSize), len - F::kRecordHeadSize);
  };
  std::vector<IndexEntry> index;
  if (!F::parseIndex(bodyOf(index_offset, index_len), index)) return false;
  try {
    statistics_ = SessionStatistics::fromJson(nlohmann::json::parse(bodyOf(summary_offset, summary_len)));
  } catch (const std::exception&) {
    return false;  // an unreadable summary is rebuilt by the scan
  }
  for (const auto& e : index)
    if (e.offset < F::kHeaderSize || e.offset >= data_end) return false;
  index_ = std::move(index);
  data_end_ = data_end;
  clean_ = true;
  return true;
}

void SessionFile::recover() {
  clean_ = false;
  statistics_ = SessionStatistics{};
  index_.clear();
  std::uint64_t pos = kFirstRecord;
  std::uint64_t last_data_end = kFirstRecord;
  std::int64_t last_index_ns = 0;
  std::uint64_t ordinal = 0;
  stream::WireCodec codec;
  stream::Envelope envelope;
  std::string why;
  while (pos < size_) {
    const std::size_t len = validRecordAt(pos, size_, &why);
    if (len == 0) {
      const std::uint64_t next = nextValidRecord(pos + 1, size_);
      if (next >= size_) {
        torn_tail_bytes_ = size_ - pos;
        issues_.push_back({pos, torn_tail_bytes_, "torn tail dropped (" + why + ")"});
        break;
      }
      ++corrupt_records_;
      statistics_.countCorrupt(next - pos);
      issues_.push_back({pos, next - pos, "corrupt record skipped (" + why + ")"});
      pos = next;
      continue;
    }
    const std::uint8_t* head = data_ + pos;
    const auto type = static_cast<RecordType>(F::typeOf(head));
    const auto receive_ns = F::load<std::int64_t>(head + F::kRecordReceiveAt);
    const std::string_view body(reinterpret_cast<const char*>(head + F::kRecordHeadSize), len - F::kRecordHeadSize);
    if (type == RecordType::Message || type == RecordType::Attachment || type == RecordType::RecorderInfo) {
      if (index_.empty() || receive_ns - last_index_ns >= F::kIndexStrideNs) {
        index_.push_back({pos, receive_ns, ordinal});
        last_index_ns = receive_ns;
      }
      ++ordinal;
      statistics_.countRecord(len);
      if (type == RecordType::Message) {
        std::string_view topic, payload;
        if (splitMessage(body, topic, payload) && codec.decode(topic, payload, envelope) == stream::DecodeStatus::Ok)
          statistics_.observe(envelope, receive_ns);
      } else if (type == RecordType::Attachment && body.size() >= F::kAttachmentHeadSize) {
        const auto name_len = F::load<std::uint16_t>(reinterpret_cast<const std::uint8_t*>(body.data()) + 1);
        if (body.size() >= F::kAttachmentHeadSize + name_len)
          statistics_.observeAttachment({static_cast<std::uint8_t>(body[0]),
                                         std::string(body.substr(F::kAttachmentHeadSize, name_len)), pos,
                                         body.size() - F::kAttachmentHeadSize - name_len});
      }
      last_data_end = pos + len;
    }
    pos += len;
  }
  data_end_ = last_data_end;
}

void SessionFile::forEach(std::uint64_t from, const std::function<bool(const RecordView&)>& visit,
                          std::vector<FileIssue>* issues) const {
  std::uint64_t pos = std::max<std::uint64_t>(from, kFirstRecord);
  std::string why;
  while (pos < data_end_) {
    const std::size_t len = validRecordAt(pos, data_end_, issues ? &why : nullptr);
    if (len == 0) {
      const std::uint64_t next = nextValidRecord(pos + 1, data_end_);
      if (issues) issues->push_back({pos, next - pos, "corrupt record skipped (" + why + ")"});
      pos = next;
      continue;
    }
    const std::uint8_t* head = data_ + pos;
    RecordView r;
    r.offset = pos;
    r.type = static_cast<RecordType>(F::typeOf(head));
    r.receive_ns = F::load<std::int64_t>(head + F::kRecordReceiveAt);
    r.body = std::string_view(reinterpret_cast<const char*>(head + F::kRecordHeadSize), len - F::kRecordHeadSize);
    pos += len;
    if (!visit(r)) return;
  }
}

std::size_t SessionFile::verify() {
  std::vector<FileIssue> found;
  forEach(kFirstRecord, [](const RecordView&) { return true; }, &found);
  for (auto& f : found) issues_.push_back(std::move(f));
  corrupt_records_ += found.size();
  return found.size();
}

std::uint64_t SessionFile::offsetAtOrBefore(std::int64_t receive_ns) const {
  std::uint64_t best = kFirstRecord;
  for (const auto& e : index_) {
    if (e.receive_ns > receive_ns) break;
    best = e.offset;
  }
  return best;
}

std::optional<std::string> SessionFile::attachment(std::uint8_t kind, std::string* name) const {
  for (const auto& a : statistics_.attachments()) {
    if (a.kind != kind) continue;
    const std::size_t len = validRecordAt(a.offset, data_end_, nullptr);
    if (len == 0 || F::typeOf(data_ + a.offset) != static_cast<std::uint8_t>(RecordType::Attachment)) continue;
    const std::uint8_t* body = data_ + a.offset + F::kRecordHeadSize;
    const std::size_t body_len = len - F::kRecordHeadSize;
    const auto name_len = F::load<std::uint16_t>(body + 1);
    if (body_len < F::kAttachmentHeadSize + name_len) continue;
    const std::uint8_t* name_at = body + F::kAttachmentHeadSize;
    if (name) name->assign(reinterpret_cast<const char*>(name_at), name_len);
    return std::string(reinterpret_cast<const char*>(name_at + name_len), body_len - F::kAttachmentHeadSize - name_len);
  }
  return std::nullopt;
}

bool SessionFile::splitMessage(std::string_view body, std::string_view& topic, std::string_view& payload) {
  if (body.empty()) return false;
  const std::size_t n = static_cast<std::uint8_t>(body[0]);
  if (body.size() < 1 + n) return false;
  topic = body.substr(1, n);
  payload = body.substr(1 + n);
  return true;
}

SessionFile::RepairReport SessionFile::repair(const std::string& path) {
  RepairReport report;
  std::uint64_t data_end = 0;
  std::vector<IndexEntry> index;
  std::string summary;
  {
    SessionFile file(path);
    if (file.closedCleanly()) {
      if (file.verify() == 0) {
        report.size = file.size();
        report.was_clean = true;
        return report;
      }
      file.issues_.clear();  // the scan below finds them again, with the rest
      file.corrupt_records_ = 0;
      file.recover();
    }
    for (const auto& i : file.issues())
      if (i.offset < file.dataEnd()) report.corrupt.push_back(i);
    report.torn_tail_bytes = file.tornTailBytes();
    data_end = file.dataEnd();
    index = file.index();
    nlohmann::json j;
    file.statistics().toJson(j);
    summary = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }
  const base::UniqueFd fd(::open(path.c_str(), O_WRONLY | O_CLOEXEC));
  if (!fd.valid()) throw SessionError(path, std::string("cannot open for repair: ") + std::strerror(errno));
  std::string tail;
  F::appendClosingRecords(tail, data_end, 0, index, summary);
  const bool ok = ::ftruncate(fd.get(), static_cast<off_t>(data_end)) == 0 &&
                  ::pwrite(fd.get(), tail.data(), tail.size(), static_cast<off_t>(data_end)) == static_cast<ssize_t>(tail.size()) &&
                  ::fsync(fd.get()) == 0;
  if (!ok) throw SessionError(path, std::string("repair failed: ") + std::strerror(errno));
  report.size = data_end + tail.size();
  return report;
}

}  // namespace aspace::replay
