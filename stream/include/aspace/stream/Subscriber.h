#pragma once
// Subscriber: a SUB socket that connects (so publishers may come and go; ZeroMQ reconnects every
// 100 ms), filters by topic prefix, and returns only well-formed messages of our schema. Anything
// else is counted in counters() and skipped.
#include <cstdint>
#include <string>
#include <string_view>
#include <zmq.hpp>

#include "aspace/stream/WireCodec.h"

namespace aspace::stream {

struct SubscriberOptions {
  int receive_hwm = 10000;  ///< messages queued before ZeroMQ drops (ZMQ_RCVHWM)
};

enum class ReceiveStatus { Message, Timeout, Interrupted };

class Subscriber {
 public:
  explicit Subscriber(zmq::context_t& context, SubscriberOptions options = {});

  /// Connects to a publisher (normalised by Endpoint). Throws std::runtime_error naming the endpoint.
  void connect(std::string_view endpoint);
  /// Adds a topic prefix ("" = everything). See Topic::prefix.
  void subscribe(std::string_view prefix);

  /// Waits up to timeout_ms for the next valid message, skipping (and counting) invalid ones.
  /// Interrupted: a signal arrived (EINTR) — check ShutdownSignal.
  ReceiveStatus receive(Envelope& out, int timeout_ms);

  const WireCounters& counters() const { return codec_.counters(); }
  const std::string& lastError() const { return codec_.lastError(); }
  zmq::socket_t& socket() { return socket_; }

 private:
  zmq::socket_t socket_;
  WireCodec codec_;
  zmq::message_t topic_;
  zmq::message_t payload_;
  zmq::message_t extra_;
};

}  // namespace aspace::stream
