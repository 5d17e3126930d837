#pragma once
// Publisher: binds one PUB-type socket (XPUB, so it can also see subscriptions arrive) and sends
// [topic, payload]. Sending never blocks: at the high-water mark ZeroMQ drops per subscriber, so a
// slow subscriber cannot slow the pipeline; receivers see such drops as sequence gaps. What peers
// send it is bounded: a subscription longer than WireLimits::kMaxSubscriptionBytes disconnects
// that peer; on tcp:// a PeerGuard cuts the one peer that sends more than WireLimits::kMaxPeerBytes
// (all peers together: kMaxAllPeersBytes), so a flood of subscriptions is never stored; and more
// than WireLimits::kMaxSubscriptions distinct ones held at once drop every peer (the backstop).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_set>
#include <zmq.hpp>

#include "aspace/stream/PeerGuard.h"
#include "aspace/stream/Topic.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::stream {

struct PublisherOptions {
  int send_hwm = 10000;   ///< messages queued per subscriber before ZeroMQ drops (ZMQ_SNDHWM)
  int linger_ms = 1000;   ///< how long close() waits to flush queued messages (ZMQ_LINGER)
};

struct PublisherCounters {
  std::uint64_t sent = 0;           ///< messages handed to ZeroMQ
  std::uint64_t send_failures = 0;  ///< messages ZeroMQ refused (counted, never fatal)
  std::uint64_t subscriptions = 0;  ///< subscribe requests seen
  std::uint64_t unsubscriptions = 0;
  std::uint64_t distinct_subscriptions = 0;  ///< prefixes some peer holds now
  std::uint64_t peer_drops = 0;     ///< times every peer was dropped for holding too many subscriptions
  std::uint64_t peers_cut = 0;      ///< peers cut, alone, for sending beyond their byte budget (PeerGuard)
  std::uint64_t handshakes_failed = 0;  ///< tcp:// peers refused at the handshake (CURVE: no key, wrong key, not allowed)
};

class Publisher {
 public:
  /// Binds `endpoint` (normalised by Endpoint: a bare port is loopback). Throws std::runtime_error
  /// naming the endpoint when it cannot bind.
  Publisher(zmq::context_t& context, std::string_view endpoint, PublisherOptions options = {});

  /// Stamps the schema version and sends on the message's topic. Returns false (and counts) on failure.
  template <class M>
  bool publish(M& message) {
    WireCodec::stamp(message);
    if (!Topic::isValidSession(message.session())) {
      ++counters_.send_failures;  // would be unparseable for every receiver
      return false;
    }
    // Built in place: the buffer's capacity is reused, no allocation per message.
    topic_buffer_.assign(Topic::kindName(WireCodec::kindOf(message)));
    topic_buffer_ += '/';
    topic_buffer_ += message.session();
    message.SerializeToString(&payload_buffer_);
    return sendRaw(topic_buffer_, payload_buffer_);
  }
  /// Sends arbitrary frames (tests use it to inject garbage).
  bool sendRaw(std::string_view topic, std::string_view payload);
  /// Reads subscription notices for up to timeout_ms; returns how many subscribe notices arrived.
  /// Call it regularly (every poll that sees the socket readable): unread notices queue up.
  int pollSubscriptions(int timeout_ms);

  /// Bytes of the payload last sent by publish() (for a StateCache).
  const std::string& lastPayload() const { return payload_buffer_; }
  /// The address actually bound (resolves port 0).
  const std::string& endpoint() const { return endpoint_; }
  const PublisherCounters& counters() const {
    if (guard_) counters_.peers_cut = guard_->peersCut(), counters_.handshakes_failed = guard_->handshakesFailed();
    return counters_;
  }
  zmq::socket_t& socket() { return socket_; }

 private:
  void dropPeers();  // unbind and bind again: every connection and its subscriptions go
  zmq::socket_t socket_;
  std::string endpoint_;
  mutable PublisherCounters counters_;
  std::unordered_set<std::string> subscribed_;  // distinct prefixes (XPUB tells the first and the last)
  std::string topic_buffer_;
  std::string payload_buffer_;
  std::unique_ptr<PeerGuard> guard_;  // after socket_: stops before the socket closes
};

}  // namespace aspace::stream
