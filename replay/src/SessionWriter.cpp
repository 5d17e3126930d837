#include "aspace/replay/SessionWriter.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <unistd.h>

#include "aspace/replay/SessionError.h"
#include "aspace/replay/SessionFormat.h"

namespace aspace::replay {

constexpr std::size_t kMaxAttachmentName = 65535;  // its length is a 16-bit field

SessionWriter::SessionWriter(std::string path, WriterOptions options) : path_(std::move(path)), options_(options) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw SessionError(path_, "is a directory, expected a file path");
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (options_.overwrite ? O_TRUNC : O_EXCL);
  fd_ = base::UniqueFd(::open(path_.c_str(), flags, 0644));
  if (!fd_.valid()) {
    const int err = errno;
    if (err == EEXIST) throw SessionError(path_, "file exists; refusing to overwrite it (use --force)");
    throw SessionError(path_, std::string("cannot create: ") + std::strerror(err));
  }
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  buffer_ = SessionFormat::header(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
  oldest_pending_ns_ = 1;  // the header is pending
  flush();                 // the header reaches the disk at once: an empty recording is still a valid file
}

SessionWriter::~SessionWriter() {
  if (fd_.valid() && !failed_) {
    try {
      close();
    } catch (...) {  // destructors must not throw; the file stays recoverable
    }
  }
}

void SessionWriter::beginRecord(std::int64_t receive_ns, std::size_t body_size) {
  if (!fd_.valid()) throw SessionError(path_, "append after close");
  if (body_size > SessionFormat::kMaxBody)
    throw SessionError(path_, "record of " + std::to_string(body_size) + " bytes exceeds the " +
                                  std::to_string(SessionFormat::kMaxBody) + "-byte limit");
  if (oldest_pending_ns_ == 0) oldest_pending_ns_ = receive_ns;
  if (index_.empty() || receive_ns - last_index_ns_ >= SessionFormat::kIndexStrideNs) {
    index_.push_back({file_offset_ + buffer_.size(), receive_ns, ordinal_});
    last_index_ns_ = receive_ns;
  }
  ++ordinal_;
  statistics_.countRecord(SessionFormat::kRecordHeadSize + body_size);
}

void SessionWriter::appendMessage(std::int64_t receive_ns, std::string_view topic, std::string_view payload,
                                  const stream::Envelope& decoded) {
  if (topic.size() > 255) throw SessionError(path_, "topic longer than 255 bytes");
  beginRecord(receive_ns, 1 + topic.size() + payload.size());
  char prefix[256];
  prefix[0] = static_cast<char>(topic.size());
  std::memcpy(prefix + 1, topic.data(), topic.size());
  SessionFormat::appendRecord(buffer_, RecordType::Message, receive_ns, std::string_view(prefix, 1 + topic.size()),
                              payload);
  statistics_.observe(decoded, receive_ns);
}

void SessionWriter::appendAttachment(std::int64_t receive_ns, std::uint8_t kind, std::string_view name,
                                     std::string_view bytes) {
  if (name.size() > kMaxAttachmentName) throw SessionError(path_, "attachment name longer than 65535 bytes");
  const std::size_t record_offset = file_offset_ + buffer_.size();
  beginRecord(receive_ns, 3 + name.size() + bytes.size());
  std::string head;
  head.push_back(static_cast<char>(kind));
  SessionFormat::put<std::uint16_t>(head, static_cast<std::uint16_t>(name.size()));
  head.append(name);
  SessionFormat::appendRecord(buffer_, RecordType::Attachment, receive_ns, head, bytes);
  statistics_.observeAttachment({kind, std::string(name), record_offset, bytes.size()});
}

void SessionWriter::appendRecorderInfo(std::int64_t receive_ns, std::string_view json) {
  beginRecord(receive_ns, json.size());
  SessionFormat::appendRecord(buffer_, RecordType::RecorderInfo, receive_ns, json);
}

void SessionWriter::writeAll(const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd_.get(), data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      failed_ = true;
      throw SessionError(path_, std::string("write failed after ") + std::to_string(file_offset_) +
                                    " bytes: " + std::strerror(err) +
                                    (err == ENOSPC ? " (disk full; everything flushed before is intact)" : ""));
    }
    data += n;
    size -= static_cast<std::size_t>(n);
    file_offset_ += static_cast<std::uint64_t>(n);
  }
}

void SessionWriter::flush() {
  if (!fd_.valid() || failed_) return;
  if (!buffer_.empty()) {
    writeAll(buffer_.data(), buffer_.size());
    buffer_.clear();
    if (options_.sync && ::fdatasync(fd_.get()) != 0 && errno != EINVAL && errno != EROFS) {
      const int err = errno;
      failed_ = true;
      throw SessionError(path_, std::string("fdatasync failed: ") + std::strerror(err));
    }
    ++flushes_;
  }
  oldest_pending_ns_ = 0;
}

void SessionWriter::close() {
  if (!fd_.valid()) return;
  if (failed_) {
    fd_.reset();
    return;
  }
  flush();
  nlohmann::json summary;
  statistics_.toJson(summary);
  SessionFormat::appendClosingRecords(buffer_, file_offset_, statistics_.lastReceiveNs(), index_,
                                      summary.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  flush();
  if (::fsync(fd_.get()) != 0 && errno != EINVAL && errno != EROFS) {
    const int err = errno;
    fd_.reset();
    throw SessionError(path_, std::string("fsync failed: ") + std::strerror(err));
  }
  fd_.reset();
}

}  // namespace aspace::replay
