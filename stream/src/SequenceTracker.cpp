#include "aspace/stream/SequenceTracker.h"

namespace aspace::stream {

SequenceTracker::Observation SequenceTracker::observe(std::string_view key, std::uint64_t epoch,
                                                      std::uint64_t sequence) {
  return observe(stream(key), epoch, sequence);
}

SequenceStats& SequenceTracker::stream(std::string_view key) {
  auto it = streams_.find(key);
  if (it == streams_.end()) it = streams_.emplace(std::string(key), SequenceStats{}).first;
  return it->second;
}

SequenceTracker::Observation SequenceTracker::observe(SequenceStats& s, std::uint64_t epoch, std::uint64_t sequence) {
  if (s.received == 0) {  // nothing accepted yet: wherever a stream starts is not a gap
    s.received = 1;
    s.first_sequence = s.last_sequence = sequence;
    s.epoch = epoch;
    return {SequenceVerdict::First, 0};
  }
  if (epoch != s.epoch) {
    ++s.restarts;
    ++s.received;
    s.epoch = epoch;
    s.first_sequence = s.last_sequence = sequence;
    return {SequenceVerdict::Restart, 0};
  }
  if (sequence <= s.last_sequence) {
    ++s.stale;
    return {SequenceVerdict::Stale, 0};
  }
  ++s.received;
  const std::uint64_t skipped = sequence - s.last_sequence - 1;
  s.last_sequence = sequence;
  if (skipped == 0) return {SequenceVerdict::InOrder, 0};
  ++s.gaps;
  s.lost += skipped;
  return {SequenceVerdict::Gap, skipped};
}

const SequenceStats* SequenceTracker::stats(std::string_view key) const {
  auto it = streams_.find(key);
  return it == streams_.end() ? nullptr : &it->second;
}

SequenceStats SequenceTracker::total() const {
  SequenceStats sum;
  for (const auto& [key, s] : streams_) {
    sum.received += s.received;
    sum.gaps += s.gaps;
    sum.lost += s.lost;
    sum.stale += s.stale;
    sum.restarts += s.restarts;
  }
  return sum;
}

}  // namespace aspace::stream
