#pragma once
// PeerGuard: holds each TCP peer of a bound socket to a budget of bytes it may send, and cuts the
// peer (shutdown of its connection) that goes beyond it, leaving every other peer connected.
// Why: ZeroMQ's XPUB stores each subscription a peer sends in its trie (about 1.9 kB for a
// 66-byte prefix) inside one library call, before the application sees any notice, and neither
// ZMQ_XPUB_VERBOSE nor ZMQ_XPUB_MANUAL changes that (manual mode keeps a second trie of every
// subscription, for the unsubscriptions it owes when a peer goes). What a peer can have ZeroMQ
// store is bounded by the bytes it has sent, which the kernel counts (TCP_INFO), so the bound is
// enforced there, from a thread of its own: the socket's thread may be inside that library call.
// Touches: a ZeroMQ socket monitor (inproc PAIR, linger 0) on the guarded socket, and the file
// descriptors of its accepted connections (read TCP_INFO; shutdown, never close). tcp:// only.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <zmq.hpp>

namespace aspace::stream {

struct PeerBudget {
  std::uint64_t per_peer_bytes = 0;    ///< what one peer may send beyond its refill
  std::uint64_t all_peers_bytes = 0;   ///< what the peers connected at once may send, together
  std::uint64_t refill_bytes_per_s = 0;  ///< credit a connection earns per second it stays (heartbeats, churn)
  std::chrono::milliseconds check_interval{5};  ///< how often each peer's count is read
};

class PeerGuard {
 public:
  /// Starts guarding `socket`, which must be bound to tcp://HOST:`port` (call it from the socket's
  /// thread, right after bind). Throws zmq::error_t when the monitor cannot be set up.
  PeerGuard(zmq::context_t& context, zmq::socket_t& socket, int port, PeerBudget budget);
  ~PeerGuard();
  PeerGuard(const PeerGuard&) = delete;
  PeerGuard& operator=(const PeerGuard&) = delete;

  /// Peers cut so far for sending more than their budget (any thread).
  std::uint64_t peersCut() const { return cut_.load(std::memory_order_relaxed); }
  /// Handshakes of peers that failed (no CURVE against a CURVE server, a wrong server key, a client
  /// key the ZAP handler refused): the peer got nothing. Every attempt counts (any thread).
  std::uint64_t handshakesFailed() const { return handshakes_failed_.load(std::memory_order_relaxed); }

 private:
  void run(zmq::socket_t events);
  void* socket_ = nullptr;  // the handle, which stays with the socket when its owner moves
  int port_;
  PeerBudget budget_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> cut_{0};
  std::atomic<std::uint64_t> handshakes_failed_{0};
  std::thread thread_;
};

}  // namespace aspace::stream
