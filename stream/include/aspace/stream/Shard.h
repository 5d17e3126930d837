#pragma once
// Shard: which sessions one of N online stages tracks (`aspace online --shard K/N`). A session
// belongs to shard K (1-based) when mix(FNV-1a-64(name)) mod N == K - 1: stable across processes,
// hosts and restarts, computed from the name alone (docs/deploy.md, "Sharded stages"). A sharded
// stage subscribes to every session/ topic (1 Hz each) and to frames/<s> of its own sessions
// only, so the publisher it connects to (a capture or `aspace proxy`) routes each session's frames
// to one stage: ZeroMQ filters by subscription on the publisher's side.
#include <cstdint>
#include <string>
#include <string_view>

namespace aspace::stream {

struct Shard {
  unsigned index = 1;  ///< K, 1-based
  unsigned count = 1;  ///< N; 1 = every session

  /// "K/N" with 1 <= K <= N <= 1024; throws std::invalid_argument naming the text.
  static Shard parse(std::string_view text);
  /// FNV-1a, 64 bits, of the name's bytes.
  static std::uint64_t hash(std::string_view session);
  /// hash() through a 64-bit finaliser (MurmurHash3's fmix64): FNV-1a's low bits depend only on
  /// the bytes' low bits (for N = 2, on how many bytes are odd), so the shard is taken from a mix.
  static std::uint64_t bucketHash(std::string_view session);
  /// The shard (1-based) a session belongs to among `count`.
  static unsigned of(std::string_view session, unsigned count) {
    return count <= 1 ? 1 : static_cast<unsigned>(bucketHash(session) % count) + 1;
  }
  bool sharded() const { return count > 1; }
  bool owns(std::string_view session) const { return count <= 1 || of(session, count) == index; }
  std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
};

}  // namespace aspace::stream
