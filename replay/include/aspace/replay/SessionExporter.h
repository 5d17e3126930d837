#pragma once
// SessionExporter: turns a recorded session into files other tools read. recording() gives one
// session's marker frames as an acquisition::Recording (rows at the session rate in sequence order,
// frames lost live as all-missing rows; the first publisher run only) with the detected key-frames
// (label "Keyframe", context General) and stride starts (label "Foot Strike", context Right) as
// events on the C3D clock; writeCsv() writes tidy frames.csv, phase.csv and events.csv.
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"
#include "aspace/replay/SessionFile.h"

namespace aspace::replay {

class SessionExporter {
 public:
  explicit SessionExporter(const SessionFile& file) : file_(file) {}

  /// Throws std::invalid_argument naming the file and session when there is nothing to export or
  /// the frames disagree with the session's labels.
  acquisition::Recording recording(const std::string& session) const;
  /// The session to export when none is named: the only one recorded, else an error listing them.
  std::string defaultSession() const;
  /// Writes DIR/frames.csv, DIR/phase.csv, DIR/events.csv for `sessions` (empty = all). Creates DIR.
  void writeCsv(const std::string& dir, const std::vector<std::string>& sessions) const;

  /// Largest row count recording() will allocate (about 6 days at 30 Hz); a longer span is refused
  /// rather than allocated on the word of a sequence number.
  static constexpr std::int64_t kMaxRows = 1 << 24;

 private:
  const SessionFile& file_;
};

}  // namespace aspace::replay
