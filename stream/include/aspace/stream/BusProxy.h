#pragma once
// BusProxy: where many captures and online stages meet (`aspace proxy`; zguide "Clone" broker).
// One SUB connects to every upstream publisher and takes everything (subscription ""); each valid
// message is forwarded, as the bytes that arrived, on one XPUB bound for every downstream
// subscriber, and the last value of every state topic is kept (StateCache) and served on a
// ROUTER state endpoint, as StatefulPublisher's is. At start, and after an upstream connection is
// renewed, the cache is filled from the upstream state endpoints (fan-in), so a late joiner of the
// proxy sees what the upstreams hold. Downstream filtering is ZeroMQ's, on the XPUB: a sharded
// online stage subscribes to frames/<s> of its own sessions only, so the proxy sends each stage
// only its shard's frames (docs/deploy.md, "Sharded stages").
//
// Not zmq_proxy's XSUB forwarding of subscriptions: the proxy must see every state topic to
// answer snapshots, so it takes everything from upstream (each upstream sends to it once however
// many subscribe downstream). Sockets (docs/wire.md): upstream SUB RCVHWM `hwm`, linger 0,
// ZMQ_MAXMSGSIZE 4 MiB; downstream XPUB SNDHWM `hwm`, linger 200 ms, PeerGuard; state ROUTER as
// StateServer. Losses are counted: garbage and wrong-schema messages are not forwarded; sequence
// gaps between an upstream and the proxy are counted per topic (upstream_lost); drops at the
// downstream HWM are invisible to an XPUB and show as gaps at that subscriber.
//
// Idle expiry, as the online stage's: a session from which nothing has come for session_idle_s
// (any topic of it: frames, SessionInfo, phase, events) is forgotten, its cached state and
// sequence accounting dropped, so a proxy that outlives many sessions does not grow with them.
// Checked at most once a second.
#include <cstdint>
#include <unordered_map>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/StatefulPublisher.h"
#include "aspace/stream/StringKeyHash.h"
#include "aspace/stream/Subscriber.h"

namespace aspace::stream {

struct BusProxyOptions {
  std::vector<std::string> upstreams;        ///< publishers to connect to (captures, online stages)
  std::vector<std::string> upstream_states;  ///< their state endpoints; empty: each port + 1; "-": none
  std::string publish;                       ///< downstream XPUB to bind
  std::string state;                         ///< state endpoint to bind; empty: publish port + 1; "-": none
  int hwm = 10000;                           ///< SNDHWM downstream and RCVHWM upstream, messages
  int snapshot_timeout_ms = 500;             ///< per upstream state endpoint
  double session_idle_s = 60;                ///< forget a session silent this long (0: never)
};

struct BusProxyCounters {
  std::uint64_t forwarded = 0;          ///< messages sent downstream
  std::uint64_t send_failures = 0;      ///< messages the XPUB refused
  std::uint64_t upstream_lost = 0;      ///< sequence numbers skipped between an upstream and the proxy
  std::uint64_t upstream_gaps = 0;
  std::uint64_t snapshot_fetches = 0;   ///< upstream state requests
  std::uint64_t snapshot_failures = 0;  ///< of which timed out or were refused
  std::uint64_t snapshot_entries = 0;   ///< state topics taken from upstream snapshots
  std::uint64_t sessions_expired = 0;   ///< forgotten after session_idle_s without a message
};

class BusProxy {
 public:
  /// Binds downstream, connects upstream. Throws std::runtime_error naming an endpoint.
  BusProxy(zmq::context_t& context, BusProxyOptions options);

  /// Forwards what arrives within timeout_ms, answers snapshot requests, reads subscriptions;
  /// fetches upstream state when a connection was renewed. Returns the messages forwarded.
  int poll(int timeout_ms);
  /// Fills the cache from every upstream state endpoint (the constructor does it once).
  void fetchUpstreamState();

  BusProxyCounters counters() const;
  /// Sessions the proxy holds now (seen within session_idle_s).
  std::size_t sessions() const { return last_input_ns_.size(); }
  const WireCounters& wireCounters() const { return upstream_.counters(); }
  std::uint64_t upstreamDisconnects() const { return upstream_.disconnects(); }
  StatefulPublisher& downstream() { return downstream_; }
  std::string describe() const { return downstream_.describe(); }

 private:
  zmq::context_t& context_;
  BusProxyOptions options_;
  Subscriber upstream_;
  StatefulPublisher downstream_;
  SequenceTracker sequences_;
  BusProxyCounters counters_;
  std::uint64_t seen_disconnects_ = 0;
  Envelope envelope_;
  std::unordered_map<std::string, std::int64_t, StringKeyHash, std::equal_to<>> last_input_ns_;  // per session
  std::int64_t next_sweep_ns_ = 0;

  void touch(std::string_view session, std::int64_t now_ns);
  void expireIdle(std::int64_t now_ns);
};

}  // namespace aspace::stream
