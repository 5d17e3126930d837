#pragma once
// SessionExporter: turns a recorded session into what other tools read (docs/exports.md).
//   - recording(): one loop pass of a session's marker frames as an acquisition::Recording (rows at
//     the session rate in sequence order, frames lost live as all-missing rows; the first publisher
//     run only) with its gait events on the pass's own clock (PassEvents says which and whence),
//     for the C3D and TRC writers.
//   - writeCsv(): tidy frames.csv, phase.csv and events.csv of any sessions, every field of every
//     message, RFC 4180 quoting.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"
#include "aspace/replay/RecordedSession.h"
#include "aspace/replay/SessionFile.h"

namespace aspace::replay {

/// The events of one exported pass and what was left out, for the user's summary line.
struct PassEvents {
  std::vector<acquisition::RecordingEvent> events;  ///< sorted by time, on the pass's clock
  std::size_t keyframes = 0, stride_starts = 0, foot_events = 0;
  std::string foot_source;          ///< "wire" (the online stage's), "markers" (detected here), or ""
  std::string foot_note;            ///< why no foot strikes were detected, when that is known
  std::size_t outside_range = 0;    ///< events before the first or after the last frame, left out
  std::size_t duplicates = 0;       ///< the same label, context and time (within 1 ms) again, left out
  std::size_t unmatched = 0;        ///< outputs whose frame was not recorded in this run, left out
};

class SessionExporter {
 public:
  explicit SessionExporter(const SessionFile& file) : file_(file) {}

  /// The session to export when none is named: the only one recorded, else an error listing them.
  std::string defaultSession() const;
  /// One pass of a loaded session. Throws std::invalid_argument naming the file and session when
  /// the frames disagree with the session's labels or the pass spans more than kMaxRows.
  acquisition::Recording recording(const RecordedSession& session, const RecordedSession::Pass& pass,
                                   PassEvents* events = nullptr) const;
  /// The passes to export: `pass` when given (error when not recorded), else every recorded one.
  static std::vector<RecordedSession::Pass> passesToExport(const RecordedSession& session, std::optional<std::uint32_t> pass);
  /// Writes DIR/frames.csv, DIR/phase.csv, DIR/events.csv for `sessions` (empty = all). Creates DIR.
  void writeCsv(const std::string& dir, const std::vector<std::string>& sessions) const;

  /// Largest row count recording() will allocate (about 6 days at 30 Hz); a longer span is refused
  /// rather than allocated on the word of a sequence number.
  static constexpr std::size_t kMaxRows = std::size_t(1) << 24;

 private:
  const SessionFile& file_;
};

}  // namespace aspace::replay
