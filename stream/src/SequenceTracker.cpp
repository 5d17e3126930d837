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

void SequenceTracker::erase(std::string_view key) {
  auto it = streams_.find(key);
  if (it != streams_.end()) streams_.erase(it);
}

namespace {

// A new baseline at `sequence` of run `epoch`.
void rebase(SequenceStats& s, std::uint64_t epoch, std::uint64_t sequence) {
  s.epoch = epoch;
  s.first_sequence = s.last_sequence = sequence;
  s.suspect_run = 0;
  s.rival_run = 0;
}

// A number implausibly far from the baseline, either way: ignored unless an unbroken run continues
// from it (then the baseline was the wrong number: a forged first message, say).
SequenceTracker::Observation suspect(SequenceStats& s, std::uint64_t sequence) {
  ++s.suspect;
  s.suspect_run = s.suspect_run > 0 && sequence == s.suspect_last + 1 ? s.suspect_run + 1 : 1;
  s.suspect_last = sequence;
  if (s.suspect_run < SequenceTracker::kConfirmRun) return {SequenceVerdict::Suspect, 0};
  ++s.restarts;
  ++s.received;
  rebase(s, s.epoch, sequence);
  return {SequenceVerdict::Restart, 0};
}

// A message of the followed run.
SequenceTracker::Observation inRun(SequenceStats& s, std::uint64_t sequence) {
  if (sequence <= s.last_sequence) {
    // Old numbers are stale (also how a live message older than a snapshot is dropped); only one
    // further back than any real loss says the baseline itself was wrong.
    if (s.last_sequence - sequence > SequenceTracker::kMaxPlausibleJump) return suspect(s, sequence);
    ++s.stale;
    return {SequenceVerdict::Stale, 0};
  }
  const std::uint64_t skipped = sequence - s.last_sequence - 1;
  if (skipped > SequenceTracker::kMaxPlausibleJump) return suspect(s, sequence);
  s.suspect_run = 0;
  s.rival_run = 0;
  ++s.received;
  s.last_sequence = sequence;
  if (skipped == 0) return {SequenceVerdict::InOrder, 0};
  ++s.gaps;
  s.lost += skipped;
  return {SequenceVerdict::Gap, skipped};
}

}  // namespace

SequenceTracker::Observation SequenceTracker::observe(SequenceStats& s, std::uint64_t epoch, std::uint64_t sequence) {
  if (s.received == 0) {  // nothing accepted yet: wherever a stream starts is not a gap
    s.received = 1;
    rebase(s, epoch, sequence);
    return {SequenceVerdict::First, 0};
  }
  if (epoch == s.epoch) return inRun(s, sequence);
  if (s.rival_epoch != 0 && epoch == s.rival_epoch) {
    ++s.rival;
    if (++s.rival_run < kHandoverRun) return {SequenceVerdict::Rival, 0};
    // The followed run has been silent for kHandoverRun of the rival's messages: it is gone.
    s.has_previous = false;
    s.rival_epoch = 0;
    ++s.restarts;
    ++s.received;
    rebase(s, epoch, sequence);
    return {SequenceVerdict::Restart, 0};
  }
  if (s.has_previous && epoch == s.previous_epoch) {
    // The run the last restart replaced is still publishing: two publishers of one stream. Follow
    // the first; the one that looked like a restart is the rival.
    s.rival_epoch = s.epoch;
    s.epoch = s.previous_epoch;
    s.last_sequence = s.previous_last_sequence;
    s.has_previous = false;
    s.suspect_run = 0;
    s.rival_run = 0;
    Observation o = inRun(s, sequence);
    o.conflict = true;
    return o;
  }
  // A restart (or, if it comes back, the first message of a rival).
  s.previous_epoch = s.epoch;
  s.previous_last_sequence = s.last_sequence;
  s.has_previous = true;
  ++s.restarts;
  ++s.received;
  rebase(s, epoch, sequence);
  return {SequenceVerdict::Restart, 0};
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
    sum.suspect += s.suspect;
    sum.rival += s.rival;
  }
  return sum;
}

}  // namespace aspace::stream
