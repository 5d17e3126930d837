#pragma once
// aspace::analysis — splitmix64, the small fixed generator of every resampling here (permutation
// test, trial bootstrap, model stability): the same draws with every standard library, so a report
// reruns to the same numbers.
#include <cstdint>

namespace aspace::analysis {

struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// A draw in [0, n) (n > 0), by remainder.
  std::uint64_t below(std::uint64_t n) { return next() % n; }
};

}  // namespace aspace::analysis
