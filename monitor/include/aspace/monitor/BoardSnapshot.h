#pragma once
// BoardSnapshot: one immutable picture of the session board, built by the tick thread and read by
// every browser connection without a lock. Its strings are the board's cached JSON pieces, shared
// (not copied) from one snapshot to the next while they do not change, so a connection composes its
// update by comparing version numbers and concatenating what is newer than what it last sent.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace aspace::monitor {

using SharedText = std::shared_ptr<const std::string>;

/// One point of a session's trajectory: phase and the first three aSpace coordinates.
struct TrailPoint {
  std::uint64_t seq = 0;  ///< counts PhaseStates of the session's current generation, from 1
  float phase = 0;
  float a[3] = {0, 0, 0};
  std::uint8_t status = 0;  ///< proto::TrackingStatus
};

struct EventEntry {
  std::uint64_t seq = 0;     ///< board-wide arrival order, from 1 (the page shows events in this order)
  std::uint64_t number = 0;  ///< the session's own count, from 1: a jump is events a reader missed
  SharedText json;
};

struct SessionSlice {
  SharedText name;
  std::uint64_t generation = 0;   ///< bumps when the session's capture restarts (new epoch)
  std::uint64_t row_version = 0;  ///< of `row`, the overview line
  SharedText row;
  // Only for sessions some browser watches (a session panel is open):
  bool watched = false;
  std::uint64_t labels_version = 0;  ///< of `labels`, the marker labels in frame order (a JSON array)
  SharedText labels;
  std::uint64_t detail_version = 0;
  SharedText detail;
  std::shared_ptr<const std::vector<EventEntry>> events;  ///< the last events, oldest first
  std::shared_ptr<const std::vector<TrailPoint>> trail;   ///< the last trajectory points, oldest first
};

struct BoardSnapshot {
  std::uint64_t tick = 0;
  std::int64_t built_ns = 0;  ///< monotonic
  std::vector<SessionSlice> sessions;  ///< in board order (append only: an index never changes)
  SharedText stats;                    ///< server counters as a JSON object
};

}  // namespace aspace::monitor
