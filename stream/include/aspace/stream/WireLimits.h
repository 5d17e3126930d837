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
  /// Bytes of subscriptions (and anything else) one TCP peer of a publisher may send beyond its
  /// refill before it alone is cut (PeerGuard): ZeroMQ stores what a peer sends before the
  /// application can judge it, about 28 bytes of trie per byte received for long distinct
  /// prefixes, so this is what bounds a flood. An honest subscriber sends its handshake (~100 B)
  /// and a few prefixes; a relay holding 8000 per-session prefixes sends ~160 kB.
  static constexpr std::uint64_t kMaxPeerBytes = 256 << 10;
  /// The same for all the peers connected at once, together (many peers each within its budget).
  /// 2000 per-session listeners send ~320 kB; 512 KiB of long distinct prefixes is ~15 MB of trie
  /// and ~7500 prefixes, well below kMaxSubscriptions, so the backstop below is not what acts.
  static constexpr std::uint64_t kMaxAllPeersBytes = 512 << 10;
  /// Credit a connection earns per second it stays connected, so that heartbeats and the
  /// occasional resubscription of a long-lived subscriber never add up to its budget.
  static constexpr std::uint64_t kPeerRefillBytesPerSecond = 64;
  /// Distinct subscriptions a publisher lets its peers hold, together: the backstop for peers that
  /// stay within their byte budgets (a slow trickle over hours, or ipc:// peers, which PeerGuard
  /// does not see). XPUB does not tell the application which peer sent a subscription, so beyond
  /// this the publisher drops every connection (each subscriber reconnects and subscribes again
  /// within ~100 ms; what it missed shows as a gap). Legitimate use is a few prefixes per
  /// subscriber: 4 per session for 2000 per-session listeners is 8000.
  static constexpr std::size_t kMaxSubscriptions = 16384;
};

}  // namespace aspace::stream
