#pragma once
// Pacer: an absolute release schedule. Frame k is due at t0 + k / (rate * speed), computed from k
// every time (never by adding periods), so rounding cannot accumulate: no drift over an hour.
// Shared by `aspace capture` and the session replayer.
#include <cstdint>

namespace aspace::stream {

class Pacer {
 public:
  /// rate_hz > 0; speed > 0 (2 = twice real time). Throws std::invalid_argument otherwise.
  Pacer(double rate_hz, double speed = 1.0);

  /// Starts the schedule: frame 0 is due at t0_ns (monotonic ns).
  void start(std::int64_t t0_ns) { t0_ns_ = t0_ns; }
  std::int64_t startNs() const { return t0_ns_; }
  /// Monotonic ns at which frame k is due.
  std::int64_t dueNs(std::uint64_t k) const;
  /// Nanoseconds from now_ns until frame k is due (<= 0: due or late).
  std::int64_t remainingNs(std::uint64_t k, std::int64_t now_ns) const { return dueNs(k) - now_ns; }
  /// Sleeps (absolute deadline) until frame k is due; returns at once when late.
  void sleepUntilDue(std::uint64_t k) const;

  // Schedules by recorded time rather than by frame count (the session replayer): an item recorded
  // offset_ns after the start of what is replayed is due at t0 + offset_ns / speed.
  std::int64_t dueAfterNs(std::int64_t offset_ns) const;
  /// Sleeps (absolute deadline) until monotonic time due_ns; returns at once when it has passed.
  static void sleepUntilNs(std::int64_t due_ns);
  /// Moves the whole schedule later by ns (resuming after a pause of that length).
  void shift(std::int64_t ns) { t0_ns_ += ns; }

  double rate() const { return rate_hz_; }
  double speed() const { return speed_; }

 private:
  double rate_hz_;
  double speed_;
  double period_ns_;  // 1e9 / (rate * speed): only ever multiplied by k
  std::int64_t t0_ns_ = 0;
};

}  // namespace aspace::stream
