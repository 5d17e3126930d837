#pragma once
// MonotonicClock: the one clock every latency field uses (steady_clock, ns since an arbitrary
// epoch, never jumps). Differences are meaningful only between processes on one host.
#include <chrono>
#include <cstdint>

namespace aspace::stream {

struct MonotonicClock {
  using clock = std::chrono::steady_clock;
  static std::int64_t nowNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(clock::now().time_since_epoch()).count();
  }
  static clock::time_point fromNs(std::int64_t ns) {
    return clock::time_point(std::chrono::duration_cast<clock::duration>(std::chrono::nanoseconds(ns)));
  }
};

}  // namespace aspace::stream
