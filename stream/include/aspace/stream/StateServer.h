#pragma once
// StateServer: the snapshot half of the zguide Clone pattern. A ROUTER socket bound to the state
// endpoint answers "SNAPSHOT [session]" with the cached last value of every state topic at once,
// so a late or reconnecting subscriber need not wait for the next periodic message.
//
// Request  (REQ or DEALER): ["SNAPSHOT"] or ["SNAPSHOT", session]
// Reply    (one multipart):  ["SNAPSHOT", N, topic_1, payload_1, ..., topic_N, payload_N]
// Bad request:               ["ERROR", reason]
// REQ's empty delimiter frame is echoed when present, so both REQ and DEALER clients work.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include <zmq.hpp>

#include "aspace/stream/StateCache.h"

namespace aspace::stream {

struct StateServerCounters {
  std::uint64_t snapshots = 0;     ///< requests answered with a snapshot
  std::uint64_t bad_requests = 0;  ///< requests answered with ERROR
};

class StateServer {
 public:
  /// Binds `endpoint` (normalised by Endpoint). Throws std::runtime_error naming it on failure.
  StateServer(zmq::context_t& context, std::string_view endpoint);

  /// Answers the requests that arrive within timeout_ms (0 = only those already queued).
  /// Returns the number answered. Never throws on a malformed request.
  int serve(const StateCache& cache, int timeout_ms);

  const std::string& endpoint() const { return endpoint_; }
  const StateServerCounters& counters() const { return counters_; }
  zmq::socket_t& socket() { return socket_; }

 private:
  void answer(const StateCache& cache, std::vector<zmq::message_t>& request);
  zmq::socket_t socket_;
  std::string endpoint_;
  StateServerCounters counters_;
  std::vector<std::pair<std::string, std::string>> scratch_;
};

}  // namespace aspace::stream
