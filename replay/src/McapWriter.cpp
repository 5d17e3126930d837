#include "aspace/replay/McapWriter.h"

#include <stdexcept>

#include "aspace/acquisition/Crc32.h"
#include "aspace/replay/McapFormat.h"

namespace aspace::replay {

namespace {

constexpr std::size_t kMaxMcapId = 65535;  // schema and channel ids are 16-bit (0 is reserved)
using F = McapFormat;
using acquisition::Crc32;

std::span<const std::uint8_t> bytesOf(std::string_view s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

std::string record(McapOp op, std::string_view content) {
  std::string r;
  r.reserve(F::kRecordHeadSize + content.size());
  r.push_back(static_cast<char>(op));
  F::put<std::uint64_t>(r, content.size());
  r.append(content);
  return r;
}

void putMap(std::string& out, const std::map<std::string, std::string>& map) {
  std::string entries;
  for (const auto& [k, v] : map) {
    F::putString(entries, k);
    F::putString(entries, v);
  }
  F::putString(out, entries);  // a map is its byte length and its entries, as a string is
}
}  // namespace

McapWriter::McapWriter(const std::string& path, Options options)
    : path_(path), options_(std::move(options)), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error(path + ": cannot create MCAP file");
  data_crc_ = Crc32::start();
  write(std::string_view(F::kMagic, sizeof F::kMagic));
  std::string header;
  F::putString(header, options_.profile);
  F::putString(header, options_.library);
  write(record(McapOp::Header, header));
}

McapWriter::~McapWriter() = default;

void McapWriter::write(std::string_view bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!finished_) data_crc_ = Crc32::update(data_crc_, bytesOf(bytes));
  offset_ += bytes.size();
}

std::uint16_t McapWriter::addSchema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (schemas_.size() >= kMaxMcapId) throw std::runtime_error(path_ + ": more than 65535 MCAP schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  std::string content;
  F::put<std::uint16_t>(content, id);
  F::putString(content, name);
  F::putString(content, encoding);
  F::putString(content, data);  // Bytes with a u32 length
  schemas_.push_back(record(McapOp::Schema, content));
  schema_in_chunk_.push_back(false);
  return id;
}

std::uint16_t McapWriter::addChannel(std::uint16_t schema, std::string_view topic, std::string_view message_encoding,
                                     const std::map<std::string, std::string>& metadata) {
  if (channels_.size() >= kMaxMcapId) throw std::runtime_error(path_ + ": more than 65535 MCAP channels");
  if (schema == 0 || schema > schemas_.size()) throw std::invalid_argument(path_ + ": channel on unknown schema");
  const auto id = static_cast<std::uint16_t>(channels_.size());
  std::string content;
  F::put<std::uint16_t>(content, id);
  F::put<std::uint16_t>(content, schema);
  F::putString(content, topic);
  F::putString(content, message_encoding);
  putMap(content, metadata);
  channels_.push_back({id, record(McapOp::Channel, content)});
  channel_schema_.push_back(schema);
  channel_in_chunk_.push_back(false);
  return id;
}

void McapWriter::addMessage(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time_ns,
                            std::uint64_t publish_time_ns, std::string_view data) {
  if (channel >= channels_.size()) throw std::invalid_argument(path_ + ": message on unknown channel");
  // A chunk carries the schema and channel records its messages need, so it can be read alone.
  const std::uint16_t schema = channel_schema_[channel];
  if (!schema_in_chunk_[schema - 1]) {
    chunk_ += schemas_[schema - 1];
    schema_in_chunk_[schema - 1] = true;
  }
  if (!channel_in_chunk_[channel]) {
    chunk_ += channels_[channel].record;
    channel_in_chunk_[channel] = true;
  }
  if (chunk_messages_ == 0 || log_time_ns < chunk_start_ns_) chunk_start_ns_ = log_time_ns;
  if (chunk_messages_ == 0 || log_time_ns > chunk_end_ns_) chunk_end_ns_ = log_time_ns;
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
  chunk_.push_back(static_cast<char>(McapOp::Message));
  F::put<std::uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  F::put<std::uint16_t>(chunk_, channel);
  F::put<std::uint32_t>(chunk_, sequence);
  F::put<std::uint64_t>(chunk_, log_time_ns);
  F::put<std::uint64_t>(chunk_, publish_time_ns);
  chunk_.append(data);
  ++chunk_messages_;
  if (message_count_ == 0 || log_time_ns < first_ns_) first_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > last_ns_) last_ns_ = log_time_ns;
  ++message_count_;
  ++channel_counts_[channel];
  if (chunk_.size() >= options_.chunk_bytes) closeChunk();
}

void McapWriter::closeChunk() {
  if (chunk_.empty()) return;
  const std::uint64_t chunk_offset = offset_;
  std::string content;
  F::put<std::uint64_t>(content, chunk_start_ns_);
  F::put<std::uint64_t>(content, chunk_end_ns_);
  F::put<std::uint64_t>(content, chunk_.size());  // uncompressed size
  F::put<std::uint32_t>(content, Crc32::of(bytesOf(chunk_)));
  F::putString(content, "");  // no compression
  F::put<std::uint64_t>(content, chunk_.size());
  content += chunk_;
  const std::string chunk_record = record(McapOp::Chunk, content);
  write(chunk_record);
  // One message index per channel in the chunk, offsets relative to the chunk's records.
  std::string index_offsets;
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string index;
    F::put<std::uint16_t>(index, channel);
    F::put<std::uint32_t>(index, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      F::put<std::uint64_t>(index, time);
      F::put<std::uint64_t>(index, offset);
    }
    F::put<std::uint16_t>(index_offsets, channel);
    F::put<std::uint64_t>(index_offsets, offset_);
    write(record(McapOp::MessageIndex, index));
  }
  std::string ci;
  F::put<std::uint64_t>(ci, chunk_start_ns_);
  F::put<std::uint64_t>(ci, chunk_end_ns_);
  F::put<std::uint64_t>(ci, chunk_offset);
  F::put<std::uint64_t>(ci, chunk_record.size());
  F::putString(ci, index_offsets);  // Map<u16, u64>: byte length, entries
  F::put<std::uint64_t>(ci, offset_ - indexes_start);
  F::putString(ci, "");
  F::put<std::uint64_t>(ci, chunk_.size());  // compressed size = records as stored
  F::put<std::uint64_t>(ci, chunk_.size());
  chunk_indexes_.push_back(record(McapOp::ChunkIndex, ci));
  chunk_.clear();
  chunk_index_.clear();
  chunk_messages_ = 0;
  std::fill(schema_in_chunk_.begin(), schema_in_chunk_.end(), false);
  std::fill(channel_in_chunk_.begin(), channel_in_chunk_.end(), false);
}

void McapWriter::addAttachment(std::uint64_t log_time_ns, std::uint64_t create_time_ns, std::string_view name,
                               std::string_view media_type, std::string_view data) {
  std::string content;
  F::put<std::uint64_t>(content, log_time_ns);
  F::put<std::uint64_t>(content, create_time_ns);
  F::putString(content, name);
  F::putString(content, media_type);
  F::put<std::uint64_t>(content, data.size());
  content.append(data);
  F::put<std::uint32_t>(content, Crc32::of(bytesOf(content)));  // over every field before it
  const std::string r = record(McapOp::Attachment, content);
  std::string index;
  F::put<std::uint64_t>(index, offset_);
  F::put<std::uint64_t>(index, r.size());
  F::put<std::uint64_t>(index, log_time_ns);
  F::put<std::uint64_t>(index, create_time_ns);
  F::put<std::uint64_t>(index, data.size());
  F::putString(index, name);
  F::putString(index, media_type);
  attachment_indexes_.push_back(record(McapOp::AttachmentIndex, index));
  write(r);
  ++attachment_count_;
}

void McapWriter::addMetadata(std::string_view name, const std::map<std::string, std::string>& metadata) {
  std::string content;
  F::putString(content, name);
  putMap(content, metadata);
  const std::string r = record(McapOp::Metadata, content);
  std::string index;
  F::put<std::uint64_t>(index, offset_);
  F::put<std::uint64_t>(index, r.size());
  F::putString(index, name);
  metadata_indexes_.push_back(record(McapOp::MetadataIndex, index));
  write(r);
  ++metadata_count_;
}

void McapWriter::finish() {
  if (finished_) return;
  closeChunk();
  std::string data_end;
  F::put<std::uint32_t>(data_end, Crc32::finish(data_crc_));  // every byte before this record
  finished_ = true;
  write(record(McapOp::DataEnd, data_end));

  // Summary: one group per record kind, each found again through a summary offset.
  const std::uint64_t summary_start = offset_;
  std::string tail;
  std::string offsets;
  auto group = [&](McapOp op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + tail.size();
    for (const auto& r : records) tail += r;
    std::string so;
    so.push_back(static_cast<char>(op));
    F::put<std::uint64_t>(so, start);
    F::put<std::uint64_t>(so, summary_start + tail.size() - start);
    offsets += record(McapOp::SummaryOffset, so);
  };
  group(McapOp::Schema, schemas_);
  std::vector<std::string> channel_records;
  for (const auto& c : channels_) channel_records.push_back(c.record);
  group(McapOp::Channel, channel_records);
  std::string stats;
  F::put<std::uint64_t>(stats, message_count_);
  F::put<std::uint16_t>(stats, static_cast<std::uint16_t>(schemas_.size()));
  F::put<std::uint32_t>(stats, static_cast<std::uint32_t>(channels_.size()));
  F::put<std::uint32_t>(stats, attachment_count_);
  F::put<std::uint32_t>(stats, metadata_count_);
  F::put<std::uint32_t>(stats, static_cast<std::uint32_t>(chunk_indexes_.size()));
  F::put<std::uint64_t>(stats, first_ns_);
  F::put<std::uint64_t>(stats, last_ns_);
  std::string counts;
  for (const auto& [channel, n] : channel_counts_) {
    F::put<std::uint16_t>(counts, channel);
    F::put<std::uint64_t>(counts, n);
  }
  F::putString(stats, counts);
  group(McapOp::Statistics, {record(McapOp::Statistics, stats)});
  group(McapOp::ChunkIndex, chunk_indexes_);
  group(McapOp::AttachmentIndex, attachment_indexes_);
  group(McapOp::MetadataIndex, metadata_indexes_);
  const std::uint64_t summary_offset_start = summary_start + tail.size();
  tail += offsets;
  // Footer: its CRC covers the summary, the summary offsets and the footer up to the CRC itself.
  tail.push_back(static_cast<char>(McapOp::Footer));
  F::put<std::uint64_t>(tail, F::kFooterContentSize);
  F::put<std::uint64_t>(tail, summary_start);
  F::put<std::uint64_t>(tail, summary_offset_start);
  F::put<std::uint32_t>(tail, Crc32::of(bytesOf(tail)));
  tail.append(F::kMagic, sizeof F::kMagic);
  write(tail);
  out_.close();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace aspace::replay
