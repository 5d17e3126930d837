#include "aspace/replay/McapReader.h"

#include <unistd.h>

#include <cstring>
#include <span>

#include "aspace/base/RegularFile.h"

#include "aspace/acquisition/Crc32.h"
#include "aspace/replay/McapFormat.h"
#include "aspace/replay/SessionError.h"

namespace aspace::replay {

namespace {
using F = McapFormat;
using acquisition::Crc32;

/// Reads fields of one record's content; every read is checked against the content's end.
class Fields {
 public:
  Fields(const McapReader& owner, const std::string& bytes, std::size_t begin, std::size_t end,
         void (McapReader::*fail)(std::size_t, const std::string&) const)
      : owner_(owner), bytes_(bytes), pos_(begin), end_(end), fail_(fail) {}
  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v = F::load<T>(reinterpret_cast<const std::uint8_t*>(bytes_.data()) + pos_);
    pos_ += sizeof(T);
    return v;
  }
  std::string_view bytes(std::uint64_t n, const char* what) {
    need(n, what);
    std::string_view v(bytes_.data() + pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return v;
  }
  std::string string(const char* what) { return std::string(bytes(get<std::uint32_t>(what), what)); }
  std::map<std::string, std::string> stringMap(const char* what) {
    const std::uint32_t n = get<std::uint32_t>(what);
    need(n, what);
    Fields inner(owner_, bytes_, pos_, pos_ + n, fail_);
    pos_ += n;
    std::map<std::string, std::string> out;
    while (inner.pos_ < inner.end_) {
      std::string k = inner.string(what);
      out[k] = inner.string(what);
    }
    return out;
  }
  std::size_t pos() const { return pos_; }
  std::size_t left() const { return end_ - pos_; }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > end_ - pos_)
      (owner_.*fail_)(pos_, std::string(what) + ": needs " + std::to_string(n) + " bytes, the record has " +
                                std::to_string(end_ - pos_) + " left");
  }
  const McapReader& owner_;
  const std::string& bytes_;
  std::size_t pos_, end_;
  void (McapReader::*fail_)(std::size_t, const std::string&) const;
};

std::uint32_t crcOf(const std::string& bytes, std::size_t begin, std::size_t end) {
  return Crc32::of(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()) + begin, end - begin));
}

std::string hex(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}
}  // namespace

bool McapReader::isMcap(const std::string& path) {
  // Through base::RegularFile: a FIFO or device is "not MCAP" at once (the session reader then
  // refuses it by name), never waited on.
  try {
    const base::RegularFile file(path);
    char magic[sizeof F::kMagic] = {};
    return ::pread(file.fd(), magic, sizeof magic, 0) == static_cast<ssize_t>(sizeof magic) &&
           std::memcmp(magic, F::kMagic, sizeof magic) == 0;
  } catch (const base::FileError&) {
    return false;
  }
}

void McapReader::fail(std::size_t at, const std::string& why) const {
  throw SessionError(path_, "MCAP byte " + std::to_string(at) + ": " + why);
}

McapReader::McapReader(const std::string& path) : path_(path) {
  try {
    bytes_ = base::RegularFile::read(path, kMaxFileBytes, "MCAP file");
  } catch (const base::FileError& e) {
    throw SessionError(path, e.reason());
  }
  const std::size_t size = bytes_.size();
  constexpr std::size_t magic = sizeof F::kMagic;
  const std::size_t footer_record = F::kRecordHeadSize + F::kFooterContentSize;
  if (size < 2 * magic + footer_record || std::memcmp(bytes_.data(), F::kMagic, magic) != 0)
    throw SessionError(path, "not an MCAP file (expected magic \\x89MCAP0\\r\\n)");
  if (std::memcmp(bytes_.data() + size - magic, F::kMagic, magic) != 0)
    fail(size - magic, "no closing magic: the file is truncated or still being written");
  readDataSection();
  // Footer: the last record before the closing magic.
  const std::size_t footer = size - magic - footer_record;
  if (static_cast<McapOp>(bytes_[footer]) != McapOp::Footer ||
      F::load<std::uint64_t>(reinterpret_cast<const std::uint8_t*>(bytes_.data()) + footer + 1) != F::kFooterContentSize)
    fail(footer, "expected the footer record before the closing magic");
  const auto* f = reinterpret_cast<const std::uint8_t*>(bytes_.data()) + footer + F::kRecordHeadSize;
  const auto summary_start = F::load<std::uint64_t>(f);
  const auto summary_offset_start = F::load<std::uint64_t>(f + 8);
  const auto summary_crc = F::load<std::uint32_t>(f + 16);
  if (summary_start != 0) {
    if (summary_start < data_end_ || summary_start > footer) fail(footer, "footer's summary start " + std::to_string(summary_start) + " outside the file's summary");
    if (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer))
      fail(footer, "footer's summary offset start outside the summary");
    if (summary_crc != 0) {
      const std::uint32_t computed = crcOf(bytes_, static_cast<std::size_t>(summary_start), footer + F::kRecordHeadSize + 16);
      if (computed != summary_crc) fail(static_cast<std::size_t>(summary_start), "summary CRC " + hex(summary_crc) + ", computed " + hex(computed));
    }
    readSummary(summary_start, static_cast<std::size_t>(summary_offset_start != 0 ? summary_offset_start : footer));
  }
}

void McapReader::readDataSection() {
  const std::size_t end = bytes_.size() - sizeof F::kMagic;
  readRecords(sizeof F::kMagic, end, false);
  if (data_end_ == 0) fail(end, "no data-end record: the file is truncated");
}

void McapReader::readRecords(std::size_t begin, std::size_t end, bool in_chunk) {
  std::size_t pos = begin;
  while (pos < end) {
    if (end - pos < F::kRecordHeadSize) fail(pos, "record head cut short");
    const auto op = static_cast<McapOp>(bytes_[pos]);
    const auto length = F::load<std::uint64_t>(reinterpret_cast<const std::uint8_t*>(bytes_.data()) + pos + 1);
    const std::size_t content = pos + F::kRecordHeadSize;
    if (length > end - content)
      fail(pos, "record declares " + std::to_string(length) + " bytes, " + std::to_string(end - content) + " remain");
    const Record rec{pos, content, content + static_cast<std::size_t>(length)};
    if (!in_chunk && !header_seen_ && op != McapOp::Header) fail(pos, "expected the header record first");
    if (in_chunk && (op == McapOp::Chunk || op == McapOp::Attachment || op == McapOp::DataEnd))
      fail(pos, op == McapOp::Chunk        ? "a chunk inside a chunk"
                : op == McapOp::Attachment ? "an attachment inside a chunk"
                                           : "a data-end record inside a chunk");
    Fields r(*this, bytes_, rec.content, rec.next, &McapReader::fail);
    switch (op) {
      case McapOp::Header:
        if (in_chunk || header_seen_) fail(pos, "a second header record");
        header_seen_ = true;
        profile_ = r.string("header profile");
        library_ = r.string("header library");
        break;
      case McapOp::Schema: readSchema(rec); break;
      case McapOp::Channel: readChannel(rec); break;
      case McapOp::Message: readMessage(rec); break;
      case McapOp::Chunk: readChunk(rec); break;
      case McapOp::Attachment: readAttachment(rec); break;
      case McapOp::Metadata: {
        McapMetadata m;
        m.name = r.string("metadata name");
        m.values = r.stringMap("metadata");
        metadata_.push_back(std::move(m));
        break;
      }
      case McapOp::DataEnd: {
        const auto crc = r.get<std::uint32_t>("data section CRC");
        if (crc != 0) {
          const std::uint32_t computed = crcOf(bytes_, 0, pos);
          if (computed != crc) fail(pos, "data section CRC " + hex(crc) + ", computed " + hex(computed));
        }
        data_end_ = pos;
        return;  // the summary follows; readSummary() reads it
      }
      case McapOp::Footer:
        fail(pos, "footer before the data-end record");
      default:
        break;  // message and chunk indexes, and records of later versions: not needed to read
    }
    pos = rec.next;
  }
}

void McapReader::readSchema(const Record& rec) {
  Fields r(*this, bytes_, rec.content, rec.next, &McapReader::fail);
  McapSchema s;
  s.id = r.get<std::uint16_t>("schema id");
  s.name = r.string("schema name");
  s.encoding = r.string("schema encoding");
  s.data = r.string("schema data");
  if (s.id == 0) fail(rec.pos, "schema id 0 (reserved for 'no schema')");
  auto [it, added] = schemas_.try_emplace(s.id, s);
  if (!added && (it->second.name != s.name || it->second.data != s.data))
    fail(rec.pos, "schema " + std::to_string(s.id) + " redefined differently");
}

void McapReader::readChannel(const Record& rec) {
  Fields r(*this, bytes_, rec.content, rec.next, &McapReader::fail);
  McapChannel c;
  c.id = r.get<std::uint16_t>("channel id");
  c.schema = r.get<std::uint16_t>("channel schema id");
  c.topic = r.string("channel topic");
  c.message_encoding = r.string("channel message encoding");
  c.metadata = r.stringMap("channel metadata");
  if (c.schema != 0 && !schemas_.count(c.schema))
    fail(rec.pos, "channel '" + c.topic + "' on schema " + std::to_string(c.schema) + ", not defined before it");
  auto [it, added] = channels_.try_emplace(c.id, c);
  if (!added && (it->second.topic != c.topic || it->second.schema != c.schema))
    fail(rec.pos, "channel " + std::to_string(c.id) + " redefined differently");
}

void McapReader::readMessage(const Record& rec) {
  Fields r(*this, bytes_, rec.content, rec.next, &McapReader::fail);
  McapMessage m;
  m.channel = r.get<std::uint16_t>("message channel");
  m.sequence = r.get<std::uint32_t>("message sequence");
  m.log_time_ns = r.get<std::uint64_t>("message log time");
  m.publish_time_ns = r.get<std::uint64_t>("message publish time");
  m.data = r.bytes(r.left(), "message data");
  if (!channels_.count(m.channel)) fail(rec.pos, "message on channel " + std::to_string(m.channel) + ", not defined before it");
  messages_.push_back(m);
}

// An uncompressed chunk: its records are read in place (CRC checked when it has one).
void McapReader::readChunk(const Record& rec) {
  Fields r(*this, bytes_, rec.content, rec.next, &McapReader::fail);
  r.get<std::uint64_t>("chunk start time");
  r.get<std::uint64_t>("chunk end time");
  const auto uncompressed = r.get<std::uint64_t>("chunk uncompressed size");
  const auto crc = r.get<std::uint32_t>("chunk CRC");
  const std::string compression = r.string("chunk compression");
  const auto records = r.get<std::uint64_t>("chunk records length");
  r.bytes(records, "chunk records");
  const std::size_t records_begin = r.pos() - static_cast<std::size_t>(records);
  if (!compression.empty())
    fail(rec.pos, "chunk compressed with '" + compression + "': only uncompressed chunks are read (convert the file without compression)");
  if (uncompressed != records)
    fail(rec.pos, "chunk uncompressed size " + std::to_string(uncompressed) + " differs from its " + std::to_string(records) + " bytes of records");
  if (crc != 0) {
    const std::uint32_t computed = crcOf(bytes_, records_begin, records_begin + static_cast<std::size_t>(records));
    if (computed != crc) fail(rec.pos, "chunk CRC " + hex(crc) + ", computed " + hex(computed));
  }
  ++chunks_;
  readRecords(records_begin, records_begin + static_cast<std::size_t>(records), true);
}

void McapReader::readAttachment(const Record& rec) {
  Fields r(*this, bytes_, rec.content, rec.next, &McapReader::fail);
  McapAttachment a;
  a.log_time_ns = r.get<std::uint64_t>("attachment log time");
  a.create_time_ns = r.get<std::uint64_t>("attachment create time");
  a.name = r.string("attachment name");
  a.media_type = r.string("attachment media type");
  a.data = r.bytes(r.get<std::uint64_t>("attachment data length"), "attachment data");
  const std::size_t crc_at = r.pos();
  const auto crc = r.get<std::uint32_t>("attachment CRC");
  if (crc != 0) {
    const std::uint32_t computed = crcOf(bytes_, rec.content, crc_at);
    if (computed != crc) fail(rec.pos, "attachment '" + a.name + "' CRC " + hex(crc) + ", computed " + hex(computed));
  }
  attachments_.push_back(std::move(a));
}

void McapReader::readSummary(std::uint64_t summary_start, std::size_t summary_end) {
  std::size_t pos = static_cast<std::size_t>(summary_start);
  while (pos < summary_end) {
    if (summary_end - pos < F::kRecordHeadSize) fail(pos, "summary record head cut short");
    const auto op = static_cast<McapOp>(bytes_[pos]);
    const auto length = F::load<std::uint64_t>(reinterpret_cast<const std::uint8_t*>(bytes_.data()) + pos + 1);
    const std::size_t content = pos + F::kRecordHeadSize;
    if (length > summary_end - content) fail(pos, "summary record declares " + std::to_string(length) + " bytes past the summary");
    Fields r(*this, bytes_, content, content + static_cast<std::size_t>(length), &McapReader::fail);
    if (op == McapOp::Statistics) {
      const auto messages = r.get<std::uint64_t>("statistics message count");
      r.get<std::uint16_t>("statistics schema count");
      const auto channels = r.get<std::uint32_t>("statistics channel count");
      const auto attachments = r.get<std::uint32_t>("statistics attachment count");
      r.get<std::uint32_t>("statistics metadata count");
      const auto chunks = r.get<std::uint32_t>("statistics chunk count");
      if (messages != messages_.size() || channels != channels_.size() || attachments != attachments_.size() || chunks != chunks_)
        fail(pos, "statistics say " + std::to_string(messages) + " messages, " + std::to_string(channels) + " channels, " +
                      std::to_string(attachments) + " attachments, " + std::to_string(chunks) + " chunks; the file holds " +
                      std::to_string(messages_.size()) + ", " + std::to_string(channels_.size()) + ", " +
                      std::to_string(attachments_.size()) + ", " + std::to_string(chunks_));
    }
    pos = content + static_cast<std::size_t>(length);
  }
}

}  // namespace aspace::replay
