#pragma once
// McapSession: a session file as MCAP and back (docs/exports.md, "MCAP").
//   write(): every recorded wire message as an MCAP message with the exact recorded payload: one
//     channel per topic (frames/<s>, phase/<s>, events/<s>, session/<s>), protobuf schemas from the
//     wire contract (a FileDescriptorSet per message type), log times on the wall clock (the
//     recorder's start, Unix ns, plus the monotonic receive time since), publish times from the
//     latency ledger (LatencyRecord.published_ns, SessionInfo.published_ns) on the same clock when
//     the publisher shared the recorder's host, else the log time; the embedded model as an
//     attachment; the recorder's information and clock origin as metadata.
//   open(): an MCAP file with aspace wire channels as a SessionFile (held in memory), so replay and
//     export read MCAP as they read session files; the clock origin metadata, when present, gives
//     back the recorded receive times exactly.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aspace/replay/SessionFile.h"

namespace aspace::replay {

struct McapWriteSummary {
  std::uint64_t messages = 0;
  std::uint32_t channels = 0, chunks = 0, attachments = 0;
};

struct McapOpenSummary {
  std::uint64_t messages = 0;  ///< wire messages taken
  std::uint64_t skipped = 0;   ///< messages on channels that are not aspace wire topics, or that do not decode
};

class McapSession {
 public:
  /// Throws std::runtime_error naming `out` when it cannot be written.
  static McapWriteSummary write(const SessionFile& file, const std::vector<std::string>& sessions, const std::string& out);
  /// Throws SessionError naming `path` when it is not a readable MCAP file.
  static std::unique_ptr<SessionFile> open(const std::string& path, McapOpenSummary* summary = nullptr);
};

/// A recording, whichever format it is in: an MCAP file (by its magic) through McapSession::open,
/// else a session file. `notes` receives what the conversion skipped, if anything.
std::unique_ptr<SessionFile> openRecording(const std::string& path, std::vector<std::string>* notes = nullptr);

}  // namespace aspace::replay
