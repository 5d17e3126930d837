#include "aspace/stream/StatefulPublisher.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "aspace/stream/Pacer.h"

namespace aspace::stream {

StatefulPublisher::StatefulPublisher(zmq::context_t& context, std::string_view publish, std::string_view state,
                                     PublisherOptions options)
    : publisher_(context, publish, options) {
  if (!state.empty()) state_ = std::make_unique<StateServer>(context, state);
}

bool StatefulPublisher::send(std::string_view topic, std::string_view payload) {
  if (state_) cache_.update(topic, payload);  // without a state endpoint nobody can ask
  return publisher_.sendRaw(topic, payload);
}

void StatefulPublisher::serve(int timeout_ms) {
  if (state_) state_->serve(cache_, timeout_ms);
  else if (timeout_ms > 0) publisher_.pollSubscriptions(timeout_ms);
  publisher_.pollSubscriptions(0);
}

bool StatefulPublisher::waitSlice(std::int64_t due_ns) {
  const std::int64_t now = MonotonicClock::nowNs();
  const std::int64_t remaining = due_ns - now;
  if (remaining <= 0) return true;
  // Serving polls with millisecond timeouts: keep it for waits well above that, and sleep to the
  // absolute deadline for the last 2 ms, where a poll's rounding would make the release late.
  if (remaining > 2'000'000) serve(static_cast<int>(std::min<std::int64_t>(remaining / 1'000'000 - 1, 100)));
  else Pacer::sleepUntilNs(due_ns);
  return MonotonicClock::nowNs() >= due_ns;
}

void StatefulPublisher::settleSubscribers() {
  // The subscription reaches the publisher before the subscriber's pipe is fully attached on other
  // connections; a short pause lets every subscriber that connected together settle. A subscriber
  // that asks for a snapshot (aspace listen, the online stage) asks right after subscribing: it is
  // answered before the first message, so nothing it then receives live is older than its snapshot
  // (and dropped as stale). Waits for that at most kSnapshotWaitMs.
  const std::int64_t start = MonotonicClock::nowNs();
  const std::uint64_t served = state_ ? state_->counters().snapshots : 0;
  for (;;) {
    const std::int64_t waited_ms = (MonotonicClock::nowNs() - start) / 1'000'000;
    const bool asked = !state_ || state_->counters().snapshots > served;
    if (waited_ms >= kSettleMs && (asked || waited_ms >= kSnapshotWaitMs)) break;
    serve(5);
  }
}

std::string StatefulPublisher::describe() const {
  std::string s = publisher_.endpoint();
  if (state_) s += ", state on " + state_->endpoint();
  return s;
}

}  // namespace aspace::stream
