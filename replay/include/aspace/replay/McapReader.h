#pragma once
// McapReader: reads an MCAP file whole and checks it (written from the MCAP specification; see
// docs/exports.md): magic at both ends, every record's length against the bytes left, the header
// first, every chunk's CRC and uncompressed size, every attachment's CRC, the data section's CRC,
// the footer and the summary's CRC, and the summary's statistics against what was read. Chunks must
// be uncompressed (aspace writes them so); a compressed one is refused, naming its compression.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::replay {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding;
  std::string data;
};
struct McapChannel {
  std::uint16_t id = 0, schema = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct McapMessage {
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string_view data;  ///< into the reader's copy of the file
};
struct McapAttachment {
  std::uint64_t log_time_ns = 0, create_time_ns = 0;
  std::string name, media_type;
  std::string_view data;
};
struct McapMetadata {
  std::string name;
  std::map<std::string, std::string> values;
};

class McapReader {
 public:
  /// Largest file read (it is read whole, then converted): as for the text recordings, 4 GiB.
  static constexpr std::uint64_t kMaxFileBytes = 4ull << 30;

  /// Reads and checks `path`. Throws SessionError("FILE: MCAP byte N: reason") on anything wrong,
  /// and SessionError("FILE: reason") for a file that is not regular or is larger than kMaxFileBytes.
  explicit McapReader(const std::string& path);
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  /// True when the file starts with the MCAP magic.
  static bool isMcap(const std::string& path);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<std::uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, McapChannel>& channels() const { return channels_; }
  /// Every message, in file order.
  const std::vector<McapMessage>& messages() const { return messages_; }
  const std::vector<McapAttachment>& attachments() const { return attachments_; }
  const std::vector<McapMetadata>& metadata() const { return metadata_; }
  std::uint32_t chunks() const { return chunks_; }

 private:
  void readDataSection();
  struct Record {
    std::size_t pos, content, next;  ///< where the record, its content and the next record start
  };
  void readRecords(std::size_t begin, std::size_t end, bool in_chunk);
  void readSchema(const Record& rec);
  void readChannel(const Record& rec);
  void readMessage(const Record& rec);
  void readChunk(const Record& rec);
  void readAttachment(const Record& rec);
  void readSummary(std::uint64_t summary_start, std::size_t summary_end);
  [[noreturn]] void fail(std::size_t at, const std::string& why) const;

  std::string path_;
  std::string bytes_;
  std::string profile_, library_;
  std::map<std::uint16_t, McapSchema> schemas_;
  std::map<std::uint16_t, McapChannel> channels_;
  std::vector<McapMessage> messages_;
  std::vector<McapAttachment> attachments_;
  std::vector<McapMetadata> metadata_;
  std::uint32_t chunks_ = 0;
  std::size_t data_end_ = 0;  // offset of the DataEnd record
  bool header_seen_ = false;
};

}  // namespace aspace::replay
