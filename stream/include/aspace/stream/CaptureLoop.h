#pragma once
// CaptureLoop: drives frame sources onto the bus, one session each, for `aspace capture` whatever
// the source. Recorded sources are released on the absolute schedule of a Pacer (or as fast as
// possible), one frame per source per tick; live sources are pumped as their devices deliver.
// Either way the loop serves the state endpoint between frames, sends each session's SessionInfo
// every info interval (the heartbeat carrying the source's counters), reports source attach and
// detach as they happen, and stops within ~100 ms of SIGINT/SIGTERM.
//
// Inputs: FrameSources (one timing per loop). Outputs: session/<s>, frames/<s> through
// SessionPublisher on a StatefulPublisher.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "aspace/acquisition/FrameSource.h"
#include "aspace/stream/SessionPublisher.h"
#include "aspace/stream/StatefulPublisher.h"

namespace aspace::stream {

struct CaptureLoopOptions {
  double rate_hz = 30.0;          ///< recorded sources: release rate
  double speed = 1.0;             ///< recorded sources: 2 = twice real time
  bool max = false;               ///< recorded sources: no pacing
  double info_interval_s = 1.0;   ///< SessionInfo heartbeat (paced or live runs)
  double wait_subscriber_s = 0.0; ///< before the first frame: wait up to this for a subscriber
};

struct CaptureCounters {
  std::uint64_t frames = 0;        ///< frames handed to the bus, all sessions
  std::uint64_t ticks = 0;         ///< pacer ticks (recorded sources)
  std::int64_t max_late_ns = 0;    ///< worst release lateness against the schedule (paced only)
  bool interrupted = false;        ///< stopped by a signal rather than by the sources ending
};

class CaptureLoop {
 public:
  /// `log` receives source attach/detach lines (null: quiet).
  CaptureLoop(StatefulPublisher& bus, CaptureLoopOptions options, std::ostream* log = nullptr);

  /// Adds `source` as session `session` of the run `epoch`. Throws std::invalid_argument for a bad
  /// or repeated session name, or a source whose timing differs from those already added.
  void add(std::unique_ptr<acquisition::FrameSource> source, const std::string& session, std::uint64_t epoch);
  /// Runs until every source has ended or ShutdownSignal is requested.
  CaptureCounters run();

  std::size_t size() const { return sessions_.size(); }
  const SessionPublisher& session(std::size_t i) const { return *sessions_[i].publisher; }
  const acquisition::FrameSource& source(std::size_t i) const { return *sessions_[i].source; }

 private:
  struct Session {
    std::unique_ptr<acquisition::FrameSource> source;
    std::unique_ptr<SessionPublisher> publisher;
    std::string logged_detail;
    bool ended = false;
  };
  void runRecorded(CaptureCounters& counters);
  void runLive(CaptureCounters& counters);
  bool pump(Session& s, int timeout_ms, CaptureCounters& counters);  // false once the source ended
  void heartbeat();
  void logState(Session& s);

  StatefulPublisher& bus_;
  CaptureLoopOptions options_;
  std::ostream* log_;
  std::vector<Session> sessions_;
  std::size_t active_ = 0;
  std::int64_t next_info_ns_ = 0;
};

}  // namespace aspace::stream
