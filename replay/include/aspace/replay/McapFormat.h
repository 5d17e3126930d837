#pragma once
// McapFormat: the byte layout of MCAP files (docs/exports.md, "MCAP"), as McapWriter writes and
// McapReader reads it. An MCAP file is the magic "\x89MCAP0\r\n", records, and the magic again. A
// record is an opcode (u8), the content's length (u64) and the content; integers are little-endian,
// a string is a u32 byte length and UTF-8, a map or array a u32 byte length and its entries.
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace aspace::replay {

enum class McapOp : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

struct McapFormat {
  static constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  static constexpr std::size_t kRecordHeadSize = 9;  // opcode + u64 length
  static constexpr std::size_t kFooterContentSize = 20;
  /// Media type of the model attachment (the recorder's embedded model file).
  static constexpr std::string_view kModelMediaType = "application/vnd.aspace.model+protobuf";
  /// Metadata record holding the session file's recorder information and clock origin.
  static constexpr std::string_view kSessionMetadata = "aspace.session";

  template <class T>
  static void put(std::string& out, T v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  static void putString(std::string& out, std::string_view s) {
    put<std::uint32_t>(out, static_cast<std::uint32_t>(s.size()));
    out.append(s);
  }
  template <class T>
  static T load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
};

}  // namespace aspace::replay
