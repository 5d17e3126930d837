#pragma once
// SequenceTracker: per-stream (per session) accounting of sequence numbers. A jump forward is a gap
// (messages lost: HWM drops, a stalled network, a restart of ours); a new epoch is a publisher
// restart and starts a new baseline; an old or repeated number is stale and should be ignored.
//
// Two kinds of message must not move the baseline (docs/wire.md, Sequence sanity):
// - suspect: a jump larger than kMaxPlausibleJump within one run, forward or back (a forged or
//   corrupt number such as 2^64 - 2, which would otherwise make every genuine message after it
//   stale). It is counted and ignored; only kConfirmRun consecutive messages continuing from it
//   re-baseline the stream there (counted as a restart, nothing counted lost): so genuine messages
//   also recover from a forged number that came first.
// - rival: a second publisher of the same stream. Its first message looks like a restart; when the
//   run it replaced speaks again, the stream is known to have two publishers (the observation says
//   so once, `conflict`): the first run is followed and the other's messages are counted and
//   ignored. Should the followed run fall silent while kHandoverRun of the rival's arrive in a row,
//   the rival is followed from then on (a restart).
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
  std::uint64_t restarts = 0;    ///< epoch changes after the first message (and re-baselines)
  std::uint64_t suspect = 0;     ///< implausible forward jumps (not accepted)
  std::uint64_t rival = 0;       ///< messages of a second publisher of this stream (not accepted)
  std::uint64_t first_sequence = 0;  ///< where this subscriber joined the current epoch
  std::uint64_t last_sequence = 0;
  std::uint64_t epoch = 0;
  std::uint64_t rival_epoch = 0;     ///< the second publisher's run (0: none seen)
  // Bookkeeping of the rules above.
  std::uint64_t previous_epoch = 0;  ///< the run replaced by the last restart, and where it stood
  std::uint64_t previous_last_sequence = 0;
  bool has_previous = false;
  std::uint64_t suspect_last = 0;    ///< the last suspect number and how many followed it in a row
  std::uint32_t suspect_run = 0;
  std::uint32_t rival_run = 0;       ///< rival messages in a row (the followed run silent meanwhile)
};

enum class SequenceVerdict { First, InOrder, Gap, Restart, Stale, Suspect, Rival };

class SequenceTracker {
 public:
  /// Largest forward jump taken as loss within one run: 2^24 messages is 6.5 days of a 30 Hz
  /// session and 4.7 hours at 1 kHz; a larger jump is not loss but a wrong number.
  static constexpr std::uint64_t kMaxPlausibleJump = 1ull << 24;
  /// Consecutive messages continuing from a suspect number that make it the new baseline.
  static constexpr std::uint32_t kConfirmRun = 8;
  /// Consecutive messages of the rival run (none of the followed one) that hand the stream over.
  static constexpr std::uint32_t kHandoverRun = 64;

  struct Observation {
    SequenceVerdict verdict;
    std::uint64_t lost;     ///< messages skipped just before this one (Gap only)
    bool conflict = false;  ///< this message showed the stream has two publishers (once per pair)
  };

  /// Records message `sequence` of run `epoch` on stream `key` (e.g. the session).
  Observation observe(std::string_view key, std::uint64_t epoch, std::uint64_t sequence);
  /// Records a message on the stream whose stats are `stats` (from stream()).
  static Observation observe(SequenceStats& stats, std::uint64_t epoch, std::uint64_t sequence);
  /// The stats of stream `key`, created empty (nothing observed yet) if absent. The reference
  /// stays valid for the tracker's lifetime (or until erase(key)).
  SequenceStats& stream(std::string_view key);
  /// nullptr for a stream never seen.
  const SequenceStats* stats(std::string_view key) const;
  /// Forgets stream `key` (an expired session).
  void erase(std::string_view key);
  /// Sum over all streams.
  SequenceStats total() const;
  using Streams = std::unordered_map<std::string, SequenceStats, StringKeyHash, std::equal_to<>>;
  const Streams& streams() const { return streams_; }

 private:
  Streams streams_;
};

}  // namespace aspace::stream
