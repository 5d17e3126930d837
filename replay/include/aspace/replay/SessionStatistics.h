#pragma once
// SessionStatistics: what a session file holds, per session — frames, outputs, live gaps, time span.
// The writer feeds it as records are appended and stores it as the Summary record on clean close;
// a scan of a recovered file feeds the same class, so both paths give the same numbers.
#include <cstdint>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::replay {

struct SessionCounts {
  std::string name;
  std::uint64_t frames = 0;          ///< MarkerFrame messages recorded
  std::uint64_t phase_states = 0;
  std::uint64_t events = 0;          ///< PhaseEvent messages, all kinds
  std::uint64_t keyframe_events = 0;
  std::uint64_t stride_events = 0;
  std::uint64_t session_infos = 0;
  std::uint64_t gaps = 0;            ///< forward sequence jumps in frames/<s> seen live
  std::uint64_t frames_lost = 0;     ///< frames skipped by those jumps
  std::uint64_t stale = 0;           ///< repeated or old frame sequence numbers
  std::uint64_t restarts = 0;        ///< publisher epoch changes after the first frame
  std::uint64_t suspect = 0;         ///< frames with an implausible sequence jump (SequenceTracker)
  std::uint64_t rival = 0;           ///< frames of a second publisher of the session
  std::int64_t first_receive_ns = 0; ///< of the first frame (0 = none)
  std::int64_t last_receive_ns = 0;
  double first_time_s = 0.0;         ///< MarkerFrame.time_s of the first and last frames
  double last_time_s = 0.0;
  double rate_hz = 0.0;              ///< from SessionInfo
  std::uint32_t markers = 0;         ///< labels in SessionInfo
  double durationS() const { return frames > 1 ? (last_receive_ns - first_receive_ns) * 1e-9 : 0.0; }
};

struct Attachment {
  std::uint8_t kind = 0;
  std::string name;
  std::uint64_t offset = 0;  ///< record offset in the file
  std::uint64_t size = 0;    ///< bytes of content
};

class SessionStatistics {
 public:
  /// Counts one decoded wire message received at receive_ns.
  void observe(const stream::Envelope& message, std::int64_t receive_ns);
  void observeAttachment(const Attachment& attachment) { attachments_.push_back(attachment); }
  void countRecord(std::uint64_t bytes) {
    ++records_;
    record_bytes_ += bytes;
  }
  /// A stretch of `bytes` that is not a valid record, found by a recovery scan or a repair.
  void countCorrupt(std::uint64_t bytes) {
    ++corrupt_records_;
    corrupt_bytes_ += bytes;
  }

  const std::map<std::string, SessionCounts>& sessions() const { return sessions_; }
  const std::vector<Attachment>& attachments() const { return attachments_; }
  std::uint64_t records() const { return records_; }
  std::uint64_t recordBytes() const { return record_bytes_; }
  std::uint64_t corruptRecords() const { return corrupt_records_; }
  std::uint64_t corruptBytes() const { return corrupt_bytes_; }
  std::uint64_t totalFrames() const;
  std::int64_t firstReceiveNs() const { return first_receive_ns_; }
  std::int64_t lastReceiveNs() const { return last_receive_ns_; }

  void toJson(nlohmann::json& out) const;
  /// Throws std::runtime_error naming the missing or mistyped field.
  static SessionStatistics fromJson(const nlohmann::json& in);

 private:
  std::map<std::string, SessionCounts> sessions_;
  std::vector<Attachment> attachments_;
  stream::SequenceTracker frame_sequences_;
  std::uint64_t records_ = 0;
  std::uint64_t record_bytes_ = 0;
  std::uint64_t corrupt_records_ = 0;  // skipped inside the data (written to the summary by repair)
  std::uint64_t corrupt_bytes_ = 0;
  std::int64_t first_receive_ns_ = 0;
  std::int64_t last_receive_ns_ = 0;
};

}  // namespace aspace::replay
