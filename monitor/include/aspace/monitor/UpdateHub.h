#pragma once
// UpdateHub: hands board snapshots to browser connections, each at its own pace. The tick thread
// publish()es a new immutable BoardSnapshot; a connection's thread waits in next() for one newer
// than it last sent and composes, from it alone, everything that changed since: so a slow or
// stalled browser is coalesced to the latest state (ticks it missed are counted, never queued), and
// the tick and bus threads never wait for a browser. Memory per connection is bounded: its cursors
// (five numbers per session) and the one update it is writing.
//
// What a connection cannot be given is counted: ticks skipped (coalesced), events and trajectory
// points that left the board's rings before the connection caught up.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/monitor/BoardSnapshot.h"

namespace aspace::monitor {

struct HubCounters {
  std::uint64_t connected = 0;        ///< browser connections open now
  std::uint64_t accepted = 0;         ///< connections opened so far
  std::uint64_t rejected = 0;         ///< refused: max_clients were open
  std::uint64_t closed = 0;           ///< ended by the browser (or the server stopping)
  std::uint64_t dropped_stalled = 0;  ///< ended by us: the browser stopped reading (write timed out)
  std::uint64_t updates = 0;          ///< updates composed
  std::uint64_t coalesced = 0;        ///< ticks a connection skipped because it was still busy
  std::uint64_t events_dropped = 0;   ///< events that left the ring before a connection sent them
  std::uint64_t trail_dropped = 0;    ///< trajectory points likewise
  std::uint64_t watch_requests = 0;
  std::uint64_t bad_messages = 0;     ///< malformed client messages (their connection was closed)
};

enum class CloseReason { Closed, Stalled };

class UpdateHub {
 public:
  class Client {
   public:
    std::uint64_t id() const { return id_; }
    std::uint64_t coalesced() const { return coalesced_; }
    std::uint64_t eventsDropped() const { return events_dropped_; }

   private:
    friend class UpdateHub;
    struct Cursor {
      std::uint64_t generation = 0, row = 0, detail = 0, event = 0, trail = 0, labels = 0;
      bool watching = false;
    };
    std::uint64_t id_ = 0;
    std::uint64_t last_tick_ = 0;
    bool open_ = true;
    std::set<std::string, std::less<>> watch_;  // guarded by the hub's mutex
    std::vector<Cursor> cursors_;               // only the connection's own thread touches these
    std::uint64_t coalesced_ = 0, events_dropped_ = 0, trail_dropped_ = 0;
  };

  explicit UpdateHub(int max_clients = 16, int max_watch = 64) : max_clients_(max_clients), max_watch_(max_watch) {}

  /// A new connection, or nullptr when max_clients are open (counted as rejected).
  std::shared_ptr<Client> open();
  /// Ends a connection (idempotent).
  void close(Client& client, CloseReason reason);
  /// Replaces the sessions a connection watches. False when no such connection is open or there
  /// are more than max_watch names.
  bool setWatch(std::uint64_t client_id, std::vector<std::string> sessions);
  /// Sessions watched by any open connection.
  std::set<std::string, std::less<>> watched() const;

  /// The tick thread's new snapshot; wakes every waiting connection.
  void publish(std::shared_ptr<const BoardSnapshot> snapshot);
  std::shared_ptr<const BoardSnapshot> latest() const;
  /// Waits up to timeout_ms for a snapshot newer than the last this connection composed, then
  /// composes the update into `out`: the members of one JSON object without its braces (the writer
  /// adds the send time). False on timeout, on stop() and for a closed connection.
  bool next(Client& client, int timeout_ms, std::string& out);
  /// Wakes and refuses every waiter (server shutdown).
  void stop();

  void countBadMessage();
  HubCounters counters() const;
  int maxWatch() const { return max_watch_; }

 private:
  void compose(Client& client, const BoardSnapshot& snapshot, std::string& out);
  // The parts of one update, each advancing the client's cursors past what it writes.
  static void composeRows(Client& client, const BoardSnapshot& snapshot, std::string& out);
  static void composeDetails(Client& client, const BoardSnapshot& snapshot, std::string& out,
                             std::vector<const EventEntry*>& events);
  static void composeLabels(Client& client, const BoardSnapshot& snapshot, std::string& out);
  static void composeTrails(Client& client, const BoardSnapshot& snapshot, std::string& out);
  static void composeClient(const Client& client, const BoardSnapshot& snapshot, std::string& out);

  const int max_clients_;
  const int max_watch_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::shared_ptr<const BoardSnapshot> latest_;
  std::vector<std::shared_ptr<Client>> clients_;
  std::uint64_t next_id_ = 1;
  bool stopped_ = false;
  HubCounters counters_;
};

}  // namespace aspace::monitor
