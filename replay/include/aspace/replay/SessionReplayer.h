#pragma once
// SessionReplayer: publishes a recorded session again on the live wire contract — SessionInfo, then
// the marker frames (and on request the recorded phase states and events) — released on an
// absolute schedule from the recorded receive times (stream::Pacer, shared with `aspace capture`),
// at any speed or as fast as possible. Frame contents are republished unchanged (same frame, time,
// coordinates, and the recorded sequence numbers, so gaps seen live are seen again); the epoch is
// the replay's own and capture/latency clocks are the replay's release times.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "aspace/replay/SessionFile.h"
#include "aspace/stream/StatefulPublisher.h"

namespace aspace::replay {

struct ReplayOptions {
  double speed = 1.0;          ///< > 0; ignored with max
  bool max = false;            ///< no pacing
  bool loop = false;           ///< replay the window again and again until stopped
  double start_s = 0.0;        ///< seek: seconds after the first selected frame
  double duration_s = 0.0;     ///< 0 = to the end
  std::int64_t start_frame = -1;  ///< seek: first frame whose MarkerFrame.frame >= this (overrides start_s)
  std::int64_t start_stride = -1; ///< seek: the recorded start of stride N (overrides both)
  std::vector<std::string> sessions;  ///< empty = all
  bool outputs = false;        ///< also publish recorded phase/<s> and events/<s>
  bool paused = false;         ///< start paused (SIGUSR1 resumes / pauses again)
};

struct ReplayCounters {
  std::uint64_t frames = 0;
  std::uint64_t session_infos = 0;
  std::uint64_t outputs = 0;
  std::uint64_t passes = 0;
  std::uint64_t undecodable = 0;  ///< recorded messages that no longer decode (skipped)
  std::int64_t max_late_ns = 0;   ///< worst release lateness against the schedule (paced only)
};

class SessionReplayer {
 public:
  /// Resolves the sessions and the time window. Throws std::invalid_argument for an unknown
  /// session, a seek beyond the recording, or a stride that was never recorded.
  SessionReplayer(const SessionFile& file, ReplayOptions options);

  /// Publishes until the window ends (or forever with loop) or ShutdownSignal is requested. The last
  /// SessionInfo, frame and phase state of every session are kept in `bus` and served to late
  /// joiners when it has a state endpoint, as `aspace capture` serves them (zguide Clone snapshot).
  ReplayCounters run(stream::StatefulPublisher& bus);

  std::int64_t windowStartNs() const { return start_ns_; }
  std::int64_t windowEndNs() const { return end_ns_; }
  const std::vector<std::string>& sessions() const { return sessions_; }

  /// SIGUSR1 toggles pause (installed by run() when needed; also callable from tests).
  static void installPauseSignal();
  static void togglePause();
  static bool pauseRequested();

 private:
  class Run;  // one run(): schedule, epoch map, reused message buffers
  bool selected(const std::string& session) const;
  void resolveSessions();
  std::int64_t strideStartNs() const;
  std::int64_t frameStartNs() const;
  template <class Accept>
  std::int64_t firstFrameReceiveNs(Accept&& accept) const;  ///< receive time of the first selected frame accepted; -1
  void measureWindow();
  const SessionFile& file_;
  ReplayOptions options_;
  std::vector<std::string> sessions_;
  std::int64_t start_ns_ = 0;
  std::int64_t end_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t last_ns_ = 0;          // last selected record inside the window
  std::uint64_t sequence_span_ = 1;   // max recorded sequence in the window + 1 (loop renumbering)
  std::uint32_t pass_span_ = 1;
  double rate_hz_ = 30.0;
};

}  // namespace aspace::replay
