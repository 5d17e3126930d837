#pragma once
// BusReader: the monitor's one subscriber (zguide PUB/SUB + Clone). A SUB socket connected to every
// --from publisher, subscribed to everything (session/, frames/, phase/, events/), whose messages it
// applies to the SessionBoard under the board's lock; and, for late join, a snapshot of each
// publisher's state endpoint at start and again (at most every snapshot_retry_s) when a session it
// has not seen or a restarted publisher shows up. Runs on its own thread; it never touches a browser
// connection, so no browser can slow it.
//
// Socket: SUB, connect, RCVHWM subscriber_hwm (10000 by default), linger 0 (stream::Subscriber).
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_set>
#include <vector>
#include <zmq.hpp>

#include "aspace/monitor/SessionBoard.h"
#include "aspace/stream/Subscriber.h"

namespace aspace::monitor {

struct BusReaderOptions {
  std::vector<std::string> endpoints;        ///< publishers to connect to
  std::vector<std::string> state_endpoints;  ///< their state endpoints; empty: each port + 1; "-": none
  int subscriber_hwm = 10000;
  int snapshot_timeout_ms = 300;
  double snapshot_retry_s = 0.5;
};

struct BusCounters {
  std::uint64_t decoded = 0, garbage = 0, wrong_schema = 0;
  std::uint64_t snapshots = 0, snapshot_failures = 0, snapshot_entries = 0;
  std::string last_error;
};

class BusReader {
 public:
  /// Connects at once (throws std::runtime_error / std::invalid_argument naming a bad endpoint);
  /// start() begins reading.
  BusReader(zmq::context_t& context, BusReaderOptions options, SessionBoard& board, std::mutex& board_mutex);
  ~BusReader();
  void start();
  void stop();
  BusCounters counters() const;
  const std::vector<std::string>& stateEndpoints() const { return state_endpoints_; }

 private:
  void run();
  void fetchSnapshots();

  zmq::context_t& context_;
  BusReaderOptions options_;
  std::vector<std::string> state_endpoints_;
  SessionBoard& board_;
  std::mutex& board_mutex_;
  stream::Subscriber subscriber_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  mutable std::mutex counters_mutex_;
  BusCounters counters_;
  std::unordered_set<std::string> known_;  // sessions seen (bus thread only)
  std::unordered_set<std::string> epochs_;  // "topic epoch" pairs seen, to notice restarts
  std::int64_t last_snapshot_ns_ = 0;
};

}  // namespace aspace::monitor
