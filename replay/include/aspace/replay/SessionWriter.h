#pragma once
// SessionWriter: appends framed records to a new session file. Records collect in memory and go to
// the kernel with one write() when flush() is called (the recorder calls it on a deadline: at most
// flush_interval after the oldest unwritten record arrived), followed by fdatasync unless disabled.
// Nothing already in the file is ever rewritten, so a crash or a failed write can at worst leave a
// torn last record, which the reader drops. close() appends Index, Summary and Footer.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/base/UniqueFd.h"
#include "aspace/replay/SessionFormat.h"
#include "aspace/replay/SessionStatistics.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::replay {

struct WriterOptions {
  bool overwrite = false;  ///< replace an existing file (otherwise: error)
  bool sync = true;        ///< fdatasync after each flush (survives power loss, not only a crash)
};

class SessionWriter {
 public:
  /// Creates `path` and writes the header. Throws SessionError naming the file: exists (without
  /// overwrite), cannot be created (directory, permissions), or the header cannot be written.
  SessionWriter(std::string path, WriterOptions options = {});
  ~SessionWriter();  // closes cleanly if close() was not called and no write failed
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  /// A received wire message: topic and payload exactly as received, `decoded` their decoding.
  void appendMessage(std::int64_t receive_ns, std::string_view topic, std::string_view payload,
                     const stream::Envelope& decoded);
  /// An attached file (kind SessionFormat::kAttachmentModel for the model in use).
  void appendAttachment(std::int64_t receive_ns, std::uint8_t kind, std::string_view name, std::string_view bytes);
  /// Free-form JSON about the recording (written first by the recorder).
  void appendRecorderInfo(std::int64_t receive_ns, std::string_view json);

  /// Monotonic ns of the oldest record not yet written (0 = none pending).
  std::int64_t oldestPendingNs() const { return oldest_pending_ns_; }
  std::size_t pendingBytes() const { return buffer_.size(); }
  /// Writes pending records (and syncs). Throws SessionError (e.g. disk full); the file keeps every
  /// record flushed before.
  void flush();
  /// Flushes, appends Index, Summary and Footer, syncs and closes. Idempotent.
  void close();

  const SessionStatistics& statistics() const { return statistics_; }
  const std::string& path() const { return path_; }
  std::uint64_t bytesWritten() const { return file_offset_; }
  std::uint64_t flushes() const { return flushes_; }

 private:
  void beginRecord(std::int64_t receive_ns, std::size_t body_size);
  void writeAll(const char* data, std::size_t size);
  std::string path_;
  WriterOptions options_;
  base::UniqueFd fd_;
  bool failed_ = false;
  std::string buffer_;
  std::uint64_t file_offset_ = 0;  // bytes written to the fd so far
  std::int64_t oldest_pending_ns_ = 0;
  std::int64_t last_index_ns_ = 0;
  std::uint64_t ordinal_ = 0;
  std::uint64_t flushes_ = 0;
  std::vector<IndexEntry> index_;
  SessionStatistics statistics_;
};

}  // namespace aspace::replay
