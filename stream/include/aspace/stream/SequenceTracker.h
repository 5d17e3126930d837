#pragma once
// SequenceTracker: per-stream (per session) accounting of sequence numbers. A jump forward is a gap
// (messages lost: HWM drops, a stalled network, a restart of ours); a new epoch is a publisher
// restart and starts a new baseline; an old or repeated number is stale and should be ignored.
// Hot paths keep the SequenceStats& of their stream (stream()) and call observe(stats, ...): no
// lookup per message.
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include "aspace/stream/StringKeyHash.h"

namespace aspace::stream {

struct SequenceStats {
  std::uint64_t received = 0;    ///< messages accepted in order (including after gaps)
  std::uint64_t gaps = 0;        ///< forward jumps
  std::uint64_t lost = 0;        ///< sequence numbers skipped by those jumps
  std::uint64_t stale = 0;       ///< old or repeated numbers (not accepted)
  std::uint64_t restarts = 0;    ///< epoch changes after the first message
  std::uint64_t first_sequence = 0;  ///< where this subscriber joined the current epoch
  std::uint64_t last_sequence = 0;
  std::uint64_t epoch = 0;
};

enum class SequenceVerdict { First, InOrder, Gap, Restart, Stale };

class SequenceTracker {
 public:
  struct Observation {
    SequenceVerdict verdict;
    std::uint64_t lost;  ///< messages skipped just before this one (Gap only)
  };

  /// Records message `sequence` of run `epoch` on stream `key` (e.g. the session).
  Observation observe(std::string_view key, std::uint64_t epoch, std::uint64_t sequence);
  /// Records a message on the stream whose stats are `stats` (from stream()).
  static Observation observe(SequenceStats& stats, std::uint64_t epoch, std::uint64_t sequence);
  /// The stats of stream `key`, created empty (nothing observed yet) if absent. The reference
  /// stays valid for the tracker's lifetime.
  SequenceStats& stream(std::string_view key);
  /// nullptr for a stream never seen.
  const SequenceStats* stats(std::string_view key) const;
  /// Sum over all streams.
  SequenceStats total() const;
  using Streams = std::unordered_map<std::string, SequenceStats, StringKeyHash, std::equal_to<>>;
  const Streams& streams() const { return streams_; }

 private:
  Streams streams_;
};

}  // namespace aspace::stream
