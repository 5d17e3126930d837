#pragma once
// RecordedSession: one session of a session file gathered for the single-session exporters (C3D,
// TRC, MOT): its SessionInfo, the marker frames of its first publisher run (in sequence order;
// stale, repeated, implausible and rival numbers dropped as stream::SequenceTracker judges them live)
// split into loop passes, and the online stage's phase states
// and events, each matched to the input frame it was computed from.
//
// Matching an output to its frame: wire 1.3 outputs say it (frame_sequence); for older events, the
// last phase state of the same frame number received before the event names it; failing both
// (events published without phase states), the first recorded frame of that number at or before
// the event's arrival. An output of a later publisher run, or one whose frame was not recorded, is
// kept unmatched (exporters leave it out).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "aspace/replay/SessionFile.h"
#include "aspace/wire.pb.h"

namespace aspace::replay {

class RecordedSession {
 public:
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  struct Frame {
    proto::MarkerFrame message;
    std::int64_t receive_ns = 0;
  };
  struct Phase {
    proto::PhaseState message;
    std::int64_t receive_ns = 0;
    std::size_t frame = npos;  ///< index into frames()
  };
  struct Event {
    proto::PhaseEvent message;
    std::int64_t receive_ns = 0;
    std::size_t frame = npos;  ///< index into frames() of the frame it was detected on
  };
  /// A loop pass: frames()[first..last] all carry MarkerFrame.pass == pass.
  struct Pass {
    std::uint32_t pass = 0;
    std::size_t first = 0, last = 0;
  };

  /// Throws std::invalid_argument naming the file and session: no frames, no SessionInfo, a
  /// SessionInfo without a positive rate.
  RecordedSession(const SessionFile& file, const std::string& session);

  const std::string& name() const { return name_; }
  const std::string& file() const { return file_; }
  /// The first SessionInfo of the frames' publisher run (else the first recorded).
  const proto::SessionInfo& info() const { return info_; }
  double rate() const { return info_.rate_hz(); }
  const std::vector<Frame>& frames() const { return frames_; }
  const std::vector<Phase>& phases() const { return phases_; }
  const std::vector<Event>& events() const { return events_; }
  const std::vector<Pass>& passes() const { return passes_; }
  /// Frames of the first run left out for an implausible sequence number (or numbered before a
  /// re-baseline within the run): not rows.
  std::uint64_t skipped() const { return skipped_; }
  /// The pass numbered `pass`; throws std::invalid_argument listing the recorded ones.
  const Pass& pass(std::uint32_t pass) const;
  /// Index of the recorded frame with this sequence number, or npos.
  std::size_t frameBySequence(std::uint64_t sequence) const;
  /// Rows a pass spans by sequence number (frames lost live are rows too). Throws
  /// std::invalid_argument when that exceeds `max_rows` (the numbers are the wire's word, not memory's).
  std::size_t rowCount(const Pass& pass, std::size_t max_rows) const;
  /// The recording clock's offset from the pass's own frame clock: frame k of the pass (MarkerFrame.frame)
  /// lies at time_s = offset + k / rate.
  double clockOffset(const Pass& pass) const;

 private:
  /// Reads the session's messages: frames of its first run, infos, outputs; returns that run's epoch.
  std::uint64_t collect(const SessionFile& file, std::vector<std::pair<proto::SessionInfo, std::uint64_t>>& infos,
                        std::vector<std::int64_t>& event_hint);
  /// A wire 1.0 event's frame_sequence: that of the latest phase state of its frame, or -1.
  std::int64_t eventHint(const proto::PhaseEvent& event) const;
  /// Each phase state and event to the frame it came from, when near it in time.
  void matchOutputs(const std::vector<std::int64_t>& event_hint);
  std::size_t eventFrame(const Event& event, std::int64_t hint) const;
  std::string file_, name_;
  proto::SessionInfo info_;
  std::vector<Frame> frames_;
  std::vector<Phase> phases_;
  std::vector<Event> events_;
  std::vector<Pass> passes_;
  std::uint64_t skipped_ = 0;
};

}  // namespace aspace::replay
