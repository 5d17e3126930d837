#pragma once
// StatefulPublisher: the publishing end every producer on the bus shares (`aspace capture` for any
// frame source, `aspace replay`): one PUB (XPUB) socket for [topic, payload], plus the snapshot
// half of the zguide Clone pattern — the last value of every state topic kept as the bytes that
// went out (StateCache) and served on a ROUTER state endpoint to late joiners. It also owns the
// one paced wait of the house: sleeping until a release time while answering snapshot requests
// and reading subscription notices, so neither is starved by a long wait.
//
// Sockets: the PUB's high-water mark and linger are the caller's (PublisherOptions); the state
// endpoint's are StateServer's (docs/wire.md).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <zmq.hpp>

#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/StateServer.h"

namespace aspace::stream {

class StatefulPublisher {
 public:
  /// Binds `publish`, and `state` unless it is empty (no state endpoint). Throws
  /// std::runtime_error naming an endpoint that cannot be bound.
  StatefulPublisher(zmq::context_t& context, std::string_view publish, std::string_view state,
                    PublisherOptions options = {});

  /// Publishes [topic, payload] and keeps it as the topic's last value for snapshots (when there
  /// is a state endpoint to serve them).
  bool send(std::string_view topic, std::string_view payload);
  /// Publishes without keeping it (events are not state).
  bool sendEvent(std::string_view topic, std::string_view payload) { return publisher_.sendRaw(topic, payload); }
  /// Keeps a value for snapshots without publishing it (fills the cache before anyone can ask).
  void keep(std::string_view topic, std::string_view payload) {
    if (state_) cache_.update(topic, payload);
  }

  /// Answers snapshot requests and reads subscription notices for up to timeout_ms.
  void serve(int timeout_ms);
  /// Waits until monotonic time due_ns (returns at once when it has passed), serving in slices of
  /// at most 100 ms while more than 2 ms remain and sleeping to the deadline for the rest. Returns
  /// false early when interrupted() turns true (checked after every slice), true when due.
  template <class Interrupted>
  bool waitUntil(std::int64_t due_ns, Interrupted&& interrupted);
  /// Waits up to `seconds` for a first subscriber (so a short unpaced run is not lost to the slow
  /// joiner), serving snapshots meanwhile. Returns whether one came. When one came, waits a little
  /// longer (kSettleMs, and up to kSnapshotWaitMs for the snapshot request a late joiner sends).
  template <class Interrupted>
  bool waitForSubscriber(double seconds, Interrupted&& interrupted);

  Publisher& publisher() { return publisher_; }
  StateServer* stateServer() { return state_.get(); }
  StateCache& cache() { return cache_; }
  /// "tcp://127.0.0.1:5555, state on tcp://127.0.0.1:5556" for start-up lines.
  std::string describe() const;

 private:
  static constexpr int kSettleMs = 50;
  static constexpr int kSnapshotWaitMs = 500;
  bool waitSlice(std::int64_t due_ns);  // one slice of waitUntil; true when due
  void settleSubscribers();
  Publisher publisher_;
  std::unique_ptr<StateServer> state_;
  StateCache cache_;
};

template <class Interrupted>
bool StatefulPublisher::waitUntil(std::int64_t due_ns, Interrupted&& interrupted) {
  while (!waitSlice(due_ns))
    if (interrupted()) return false;
  return true;
}

template <class Interrupted>
bool StatefulPublisher::waitForSubscriber(double seconds, Interrupted&& interrupted) {
  const std::int64_t start = MonotonicClock::nowNs();
  const std::int64_t until = start + static_cast<std::int64_t>(seconds * 1e9);
  while (publisher_.counters().subscriptions == 0 && MonotonicClock::nowNs() < until && !interrupted()) {
    if (state_) state_->serve(cache_, 0);
    publisher_.pollSubscriptions(20);
  }
  if (publisher_.counters().subscriptions == 0) return false;
  settleSubscribers();
  return true;
}

}  // namespace aspace::stream
