#pragma once
// WireLimits: the bounds every socket of the house enforces on what it receives (docs/wire.md,
// "Sockets and patterns"), so that no peer can make a process hold more than they allow.
// ZMQ_MAXMSGSIZE applies to each frame of a message: a peer that sends a larger one is
// disconnected by ZeroMQ (it reconnects; what it lost meanwhile shows as a sequence gap).
#include <cstddef>
#include <cstdint>

namespace aspace::stream {

struct WireLimits {
  /// Largest frame (topic or payload) a subscriber or snapshot client accepts. A MarkerFrame of
  /// 10 000 markers is ~170 kB, a SessionInfo with as many labels ~200 kB.
  static constexpr std::int64_t kMaxMessageBytes = 4 << 20;
  /// Largest subscription a publisher accepts: 1 byte, then a topic prefix, which is at most
  /// "session/" + 64 characters.
  static constexpr std::int64_t kMaxSubscriptionBytes = 256;
  /// Largest whole snapshot reply a client keeps (2000 sessions' state is ~5 MB).
  static constexpr std::uint64_t kMaxSnapshotBytes = 256ull << 20;
  /// Largest frame of a snapshot request a state server accepts (["SNAPSHOT", session]).
  static constexpr std::int64_t kMaxRequestBytes = 256;
  /// Distinct subscriptions a publisher lets its peers hold. ZeroMQ's XPUB keeps every
  /// subscription of every peer and does not tell the application which peer sent one, so the cap
  /// cannot be per peer: beyond it the publisher drops every connection (each subscriber reconnects
  /// and subscribes again within ~100 ms; what it missed shows as a gap). Legitimate use is a few
  /// prefixes per subscriber: 4 per session for 2000 per-session listeners is 8000.
  static constexpr std::size_t kMaxSubscriptions = 16384;
};

}  // namespace aspace::stream
