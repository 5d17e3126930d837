#pragma once
// SessionBoard: what the monitor knows of every session on the bus, fed message by message from the
// bus thread, and turned into the JSON pieces the page shows (one overview row per session; for
// watched sessions a detail: stick figure, dropout, latency ledger, strides' deviation, recent events
// and trajectory). No sockets, threads or clocks: the caller passes the times and holds the one
// lock that guards a board (MonitorServer's), for each apply() and for snapshot().
//
// Memory is bounded per session (rings of BoardLimits sizes) and in sessions (max_sessions; more are
// refused and counted), whatever the traffic. A message whose sequence number is implausible or
// from a second publisher of a session (stream::SequenceTracker: suspect, rival) is counted, not shown.
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "aspace/analysis/MarkerSetBinding.h"
#include "aspace/analysis/UpAxisDetector.h"
#include "aspace/monitor/BoardSnapshot.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/StringKeyHash.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::monitor {

struct BoardLimits {
  int events = 64;            ///< events kept per session (a newly watched session shows them)
  int trail = 150;            ///< trajectory points kept per session (5 s at 30 Hz)
  int dropout_frames = 150;   ///< frames over which per-marker dropout is counted
  int lag_samples = 256;      ///< capture -> monitor lags kept for p50 / p99
  double silent_after_s = 2;  ///< no message for this long: the session shows as silent
  double overview_interval_s = 0.25;  ///< an overview row is rebuilt at most this often (4 Hz)
  std::size_t max_sessions = 4096;    ///< sessions on the board at most (the online stage's default cap)
};

struct BoardCounters {
  std::uint64_t messages = 0;
  std::uint64_t sessions = 0;
  std::uint64_t restarts = 0;  ///< epoch changes seen on any topic
  std::uint64_t gaps = 0;      ///< sequence gaps of the monitor's own subscription
  std::uint64_t lost = 0;      ///< messages those gaps skipped
  std::uint64_t stale = 0;
  std::uint64_t suspect = 0;           ///< implausible sequence numbers (not shown)
  std::uint64_t rival = 0;             ///< messages of a second publisher of a session (not shown)
  std::uint64_t sessions_refused = 0;  ///< messages of new sessions while max_sessions were on the board
  std::uint64_t events = 0;
};

class SessionBoard {
 public:
  explicit SessionBoard(BoardLimits limits = {});
  ~SessionBoard();
  SessionBoard(const SessionBoard&) = delete;
  SessionBoard& operator=(const SessionBoard&) = delete;

  /// Takes one decoded message; received_ns is the monotonic time it was received. A snapshot
  /// entry (from a state endpoint) goes through the same path: an entry older than what is known is
  /// stale and ignored by sequence.
  void apply(const stream::Envelope& envelope, std::int64_t received_ns);

  /// Rebuilds what changed and returns the picture the browsers read: every session's overview
  /// row (rebuilt at most every overview_interval_s), and for each session in `watched` its detail,
  /// events and trajectory. `wall_ms` is stamped into the ledger's monitor-side step.
  std::shared_ptr<const BoardSnapshot> snapshot(std::int64_t now_ns, const std::set<std::string, std::less<>>& watched,
                                                SharedText stats);

  std::size_t size() const { return sessions_.size(); }
  const BoardCounters& counters() const { return counters_; }
  /// Names in board order.
  std::vector<std::string> names() const;

 private:
  struct Session;
  /// nullptr when the session is new and the board full.
  Session* session(std::string_view name);
  void onInfo(Session& s, const proto::SessionInfo& info);
  void onFrame(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns);
  void onPhase(Session& s, const proto::PhaseState& phase, std::int64_t received_ns);
  void onEvent(Session& s, const proto::PhaseEvent& event);
  /// Starts a new generation of the session: its capture restarted.
  void restart(Session& s);
  std::string rowJson(const Session& s, std::int64_t now_ns);
  std::string detailJson(Session& s, std::int64_t now_ns);

  BoardLimits limits_;
  std::vector<std::unique_ptr<Session>> sessions_;
  std::unordered_map<std::string, Session*, stream::StringKeyHash, std::equal_to<>> index_;
  stream::SequenceTracker sequences_;
  BoardCounters counters_;
  std::uint64_t tick_ = 0;
  std::uint64_t event_seq_ = 0;
  std::vector<double> scratch_xyz_;
  std::vector<std::int32_t> lag_scratch_;
};

}  // namespace aspace::monitor
