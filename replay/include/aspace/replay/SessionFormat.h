#pragma once
// SessionFormat: the byte layout of a session file (docs/recording.md). All integers little-endian.
//
//   file    = header(32) record* 
//   header  = magic "\x89ASR\r\n\x1a\n" | u16 major | u16 minor | u32 header_size=32 |
//             i64 created_unix_ns | u32 reserved=0 | u32 crc32c(bytes 0..27)
//   record  = u32 sync 0x0D5AE5A5 | u32 body_length | u32 crc32c(length bytes, then bytes 12..end) |
//             u8 type | u8 0 | u16 0 | i64 receive_ns | body[body_length]
//
// A clean close appends Index, Summary and a fixed-size Footer record as the last 56 bytes; a file
// without a valid footer was not closed cleanly and is recovered by scanning.
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::replay {

static_assert(std::endian::native == std::endian::little, "session files are written on little-endian hosts");

enum class RecordType : std::uint8_t {
  Message = 1,     ///< u8 topic_length | topic | wire payload (exact bytes received)
  Attachment = 2,  ///< u8 kind (1 = model) | u16 name_length | name | bytes
  RecorderInfo = 3,  ///< JSON: recorder version, endpoints, flush interval, start wall clock
  Index = 4,       ///< u32 count | count x {u64 offset, i64 receive_ns, u64 record_ordinal}
  Summary = 5,     ///< JSON: per-session statistics (the same SessionStatistics a scan computes)
  Footer = 6,      ///< u64 index_offset | u64 summary_offset | u64 data_end | "ASRFOOT\n"
};

/// One Index entry: a record's file offset, its receive time and how many records precede it.
struct IndexEntry {
  std::uint64_t offset = 0;
  std::int64_t receive_ns = 0;
  std::uint64_t ordinal = 0;  ///< records before this one
};

struct SessionFormat {
  static constexpr char kMagic[8] = {'\x89', 'A', 'S', 'R', '\r', '\n', '\x1a', '\n'};
  static constexpr std::uint16_t kMajor = 1;
  static constexpr std::uint16_t kMinor = 0;
  static constexpr std::size_t kHeaderSize = 32;
  // Header fields: byte offsets.
  static constexpr std::size_t kHeaderMajorAt = 8;
  static constexpr std::size_t kHeaderCreatedAt = 16;
  static constexpr std::size_t kHeaderCrcAt = 28;  ///< the CRC covers the bytes before it
  static constexpr std::uint32_t kSync = 0x0D5AE5A5u;
  static constexpr std::size_t kRecordHeadSize = 24;
  // Record head fields: byte offsets from the sync word.
  static constexpr std::size_t kRecordLengthAt = 4;
  static constexpr std::size_t kRecordCrcAt = 8;
  static constexpr std::size_t kRecordTypeAt = 12;  ///< the CRC covers the length, then from here on
  static constexpr std::size_t kRecordReceiveAt = 16;
  /// Record types 1..kLastRecordType are known; any other byte is corruption.
  static constexpr std::uint8_t kLastRecordType = static_cast<std::uint8_t>(RecordType::Footer);
  /// Largest body a record may declare; anything larger is corruption (a wire message is far smaller).
  static constexpr std::uint32_t kMaxBody = 64u << 20;
  static constexpr std::size_t kFooterBodySize = 32;
  static constexpr std::size_t kFooterRecordSize = kRecordHeadSize + kFooterBodySize;
  static constexpr char kFooterMagic[8] = {'A', 'S', 'R', 'F', 'O', 'O', 'T', '\n'};
  // Footer body fields: byte offsets.
  static constexpr std::size_t kFooterIndexAt = 0;
  static constexpr std::size_t kFooterSummaryAt = 8;
  static constexpr std::size_t kFooterDataEndAt = 16;
  static constexpr std::size_t kFooterMagicAt = 24;
  static constexpr std::size_t kIndexEntrySize = 24;
  /// Attachment body: u8 kind | u16 name_length, then the name and the bytes.
  static constexpr std::size_t kAttachmentHeadSize = 3;
  static constexpr std::uint8_t kAttachmentModel = 1;
  /// One index entry per this much receive time (and the first record).
  static constexpr std::int64_t kIndexStrideNs = 250'000'000;

  /// The 32-byte file header.
  static std::string header(std::int64_t created_unix_ns);
  /// Appends one framed record to `out`.
  static void appendRecord(std::string& out, RecordType type, std::int64_t receive_ns, std::string_view body);
  /// Appends a record whose body is the concatenation of two parts (saves a copy for messages).
  static void appendRecord(std::string& out, RecordType type, std::int64_t receive_ns, std::string_view body_a,
                           std::string_view body_b);
  /// Appends what a clean close writes after the data, which ends at byte `data_end` of the file
  /// with `out` written from there: the Index, the Summary (JSON text) and the Footer record.
  static void appendClosingRecords(std::string& out, std::uint64_t data_end, std::int64_t receive_ns,
                                   const std::vector<IndexEntry>& index, std::string_view summary);
  /// An Index body; false when its count does not match its size.
  static bool parseIndex(std::string_view body, std::vector<IndexEntry>& out);
  /// Type byte of the record at `head`.
  static std::uint8_t typeOf(const std::uint8_t* head) { return head[kRecordTypeAt]; }
  /// CRC of a record from its head (bytes 0..23) and body.
  static std::uint32_t recordCrc(const std::uint8_t* head, std::string_view body);

  template <class T>
  static T load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  template <class T>
  static void put(std::string& out, T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
};

}  // namespace aspace::replay
