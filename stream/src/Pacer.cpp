#include "aspace/stream/Pacer.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

#include "aspace/stream/MonotonicClock.h"

namespace aspace::stream {

Pacer::Pacer(double rate_hz, double speed) : rate_hz_(rate_hz), speed_(speed) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("pacer: rate must be a positive number of Hz, found " + std::to_string(rate_hz));
  if (!(speed > 0.0) || !std::isfinite(speed))
    throw std::invalid_argument("pacer: speed must be a positive factor, found " + std::to_string(speed));
  period_ns_ = 1e9 / (rate_hz * speed);
}

std::int64_t Pacer::dueNs(std::uint64_t k) const {
  // long double keeps k * period exact to well under a nanosecond for days of frames.
  return t0_ns_ + static_cast<std::int64_t>(std::llround(static_cast<long double>(k) * period_ns_));
}

void Pacer::sleepUntilDue(std::uint64_t k) const {
  std::this_thread::sleep_until(MonotonicClock::fromNs(dueNs(k)));
}

std::int64_t Pacer::dueAfterNs(std::int64_t offset_ns) const {
  if (speed_ == 1.0) return t0_ns_ + offset_ns;  // exact: the recorded spacing itself
  return t0_ns_ + static_cast<std::int64_t>(std::llround(static_cast<long double>(offset_ns) / speed_));
}

void Pacer::sleepUntilNs(std::int64_t due_ns) { std::this_thread::sleep_until(MonotonicClock::fromNs(due_ns)); }

}  // namespace aspace::stream
