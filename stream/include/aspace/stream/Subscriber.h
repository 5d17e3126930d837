#pragma once
// Subscriber: a SUB socket that connects (so publishers may come and go; ZeroMQ reconnects every
// 100 ms), filters by topic prefix, and returns only well-formed messages of our schema. Anything
// else is counted in counters() and skipped.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>
#include <zmq.hpp>

#include "aspace/stream/WireCodec.h"
#include "aspace/stream/WireLimits.h"

namespace aspace::stream {

struct SubscriberOptions {
  int receive_hwm = 10000;  ///< messages queued before ZeroMQ drops (ZMQ_RCVHWM)
  std::int64_t max_message_bytes = WireLimits::kMaxMessageBytes;  ///< per frame (ZMQ_MAXMSGSIZE)
};

enum class ReceiveStatus { Message, Timeout, Interrupted };

class Subscriber {
 public:
  explicit Subscriber(zmq::context_t& context, SubscriberOptions options = {});
  ~Subscriber();
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  /// Connects to a publisher (normalised by Endpoint). Throws std::runtime_error naming the endpoint.
  void connect(std::string_view endpoint);
  /// Adds a topic prefix ("" = everything). See Topic::prefix.
  void subscribe(std::string_view prefix);
  /// Removes a prefix given to subscribe().
  void unsubscribe(std::string_view prefix);

  /// Waits up to timeout_ms for the next valid message, skipping (and counting) invalid ones.
  /// Interrupted: a signal arrived (EINTR) — check ShutdownSignal.
  ReceiveStatus receive(Envelope& out, int timeout_ms);

  /// Connects again to every endpoint whose connection was lost since the last call (a publisher
  /// that sent a frame above max_message_bytes is cut off by ZeroMQ and not reconnected otherwise).
  /// receive() calls it when nothing is queued; callers reading socket() directly call it. Returns
  /// how many connections were renewed.
  int maintainConnections();
  /// Connections lost so far (publisher restarts, oversized frames, network errors).
  std::uint64_t disconnects() const { return disconnects_; }

  /// The frames of the message receive() returned last, as they arrived (valid until the next
  /// receive()): what a proxy forwards without serialising again.
  std::string_view lastTopic() const { return topic_.to_string_view(); }
  std::string_view lastPayload() const { return payload_.to_string_view(); }

  const WireCounters& counters() const { return codec_.counters(); }
  const std::string& lastError() const { return codec_.lastError(); }
  zmq::socket_t& socket() { return socket_; }

 private:
  zmq::socket_t socket_;
  zmq::socket_t monitor_;  // ZMQ_EVENT_DISCONNECTED of socket_
  std::vector<std::string> endpoints_;
  std::uint64_t disconnects_ = 0;
  std::int64_t last_maintenance_ns_ = 0;
  WireCodec codec_;
  zmq::message_t topic_;
  zmq::message_t payload_;
  zmq::message_t extra_;
};

}  // namespace aspace::stream
