#pragma once
// McapWriter: writes an MCAP file (written from the MCAP specification; docs/exports.md) to disk as
// it goes: schemas and channels, messages gathered into uncompressed chunks (each with the CRC-32
// of its records and, after it, one message index per channel), attachments and metadata outside
// the chunks, then the data-end record with the CRC of the data section, the summary (schemas,
// channels, statistics, chunk, attachment and metadata indexes), the summary offsets and the footer
// with the summary's CRC. Messages must come in log-time order.
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::replay {

class McapWriter {
 public:
  struct Options {
    std::string profile;                 ///< "" (no ROS profile)
    std::string library = "aspace";
    std::size_t chunk_bytes = 1 << 20;   ///< a chunk is closed once its records exceed this
  };

  /// Creates `path` and writes the magic and header. Throws std::runtime_error naming the file.
  McapWriter(const std::string& path, Options options);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Returns the schema's id (1, 2, ...).
  std::uint16_t addSchema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Returns the channel's id (0, 1, ...).
  std::uint16_t addChannel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                           const std::map<std::string, std::string>& metadata);
  void addMessage(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                  std::string_view data);
  void addAttachment(std::uint64_t log_time_ns, std::uint64_t create_time_ns, std::string_view name,
                     std::string_view media_type, std::string_view data);
  void addMetadata(std::string_view name, const std::map<std::string, std::string>& metadata);
  /// Closes the last chunk, writes the summary and the footer, and closes the file. Throws
  /// std::runtime_error naming the file when anything failed to write.
  void finish();

  std::uint64_t messages() const { return message_count_; }
  std::uint32_t chunks() const { return static_cast<std::uint32_t>(chunk_indexes_.size()); }

 private:
  struct ChannelRecord {
    std::uint16_t id = 0;
    std::string record;  // the whole Channel record, for the chunk that first uses it and the summary
  };
  void write(std::string_view bytes);
  void closeChunk();

  std::string path_;
  Options options_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;      // bytes written so far
  std::uint32_t data_crc_ = 0;    // running CRC-32 state of the data section
  bool finished_ = false;
  std::vector<std::string> schemas_;  // Schema records, by id - 1
  std::vector<ChannelRecord> channels_;
  std::vector<std::uint16_t> channel_schema_;
  // The open chunk.
  std::string chunk_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // channel -> (time, offset)
  std::vector<bool> schema_in_chunk_, channel_in_chunk_;
  std::uint64_t chunk_messages_ = 0;
  // Summary material.
  std::vector<std::string> chunk_indexes_, attachment_indexes_, metadata_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0, first_ns_ = 0, last_ns_ = 0;
  std::uint32_t attachment_count_ = 0, metadata_count_ = 0;
};

}  // namespace aspace::replay
