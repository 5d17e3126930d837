#include "aspace/stream/CaptureLoop.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>

#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::stream {

using acquisition::FrameSource;

CaptureLoop::CaptureLoop(StatefulPublisher& bus, CaptureLoopOptions options, std::ostream* log)
    : bus_(bus), options_(options), log_(log) {
  if (!(options_.info_interval_s > 0))
    throw std::invalid_argument("info interval " + std::to_string(options_.info_interval_s) + " s, expected > 0");
}

void CaptureLoop::add(std::unique_ptr<FrameSource> source, const std::string& session, std::uint64_t epoch) {
  for (const Session& s : sessions_) {
    if (s.publisher->session() == session)
      throw std::invalid_argument("session '" + session + "' given twice (" + source->name() + "); name them with --session");
    if (s.source->timing() != source->timing())
      throw std::invalid_argument("capture: " + source->name() + " and " + s.source->name() +
                                  " cannot share one run (a recording is paced by the run, a device by itself)");
  }
  Session s;
  s.publisher = std::make_unique<SessionPublisher>(bus_, session, epoch);
  s.publisher->setSource(source->kind(), source->name());
  s.source = std::move(source);
  sessions_.push_back(std::move(s));
  ++active_;
}

CaptureCounters CaptureLoop::run() {
  CaptureCounters counters;
  if (sessions_.empty()) return counters;
  if (sessions_.front().source->timing() == FrameSource::Timing::Recorded) runRecorded(counters);
  else runLive(counters);
  counters.interrupted = ShutdownSignal::requested();
  for (Session& s : sessions_) {
    s.source->stop();
    if (s.source->timing() == FrameSource::Timing::Live) s.publisher->onSourceState(proto::SOURCE_DISCONNECTED, "capture stopped");
  }
  return counters;
}

bool CaptureLoop::pump(Session& s, int timeout_ms, CaptureCounters& counters) {
  const std::uint64_t before = s.publisher->framesPublished();
  const FrameSource::PumpResult r = s.source->pump(*s.publisher, timeout_ms);
  counters.frames += s.publisher->framesPublished() - before;
  if (r == FrameSource::PumpResult::Delivered) logState(s);
  if (r != FrameSource::PumpResult::Ended) return true;
  s.ended = true;
  --active_;
  return false;
}

void CaptureLoop::logState(Session& s) {
  const std::string& detail = s.publisher->info().source_detail();
  if (detail == s.logged_detail) return;
  s.logged_detail = detail;
  if (log_ && !detail.empty()) *log_ << "capture: " << s.publisher->session() << ": " << detail << "\n";
}

void CaptureLoop::heartbeat() {
  for (Session& s : sessions_) {
    s.publisher->setSourceCounters(s.source->counters());
    s.publisher->publishInfo();
  }
  next_info_ns_ = MonotonicClock::nowNs() + static_cast<std::int64_t>(options_.info_interval_s * 1e9);
}

void CaptureLoop::runRecorded(CaptureCounters& counters) {
  // First pump of a recording delivers its descriptor alone: every SessionInfo is in the state
  // cache before anyone can ask, and goes out before the first frame.
  for (Session& s : sessions_) pump(s, 0, counters);
  const auto stop = [] { return ShutdownSignal::requested(); };
  if (options_.wait_subscriber_s > 0) bus_.waitForSubscriber(options_.wait_subscriber_s, stop);
  heartbeat();
  Pacer pacer(options_.rate_hz, options_.max ? 1.0 : options_.speed);
  pacer.start(MonotonicClock::nowNs());
  std::uint64_t tick = 0;
  while (active_ > 0 && !ShutdownSignal::requested()) {
    if (!options_.max) {
      const std::int64_t due = pacer.dueNs(tick);
      if (!bus_.waitUntil(due, stop)) break;
      counters.max_late_ns = std::max(counters.max_late_ns, MonotonicClock::nowNs() - due);
    } else if (tick % 64 == 0) {
      bus_.serve(0);
    }
    for (Session& s : sessions_)
      if (!s.ended) pump(s, 0, counters);
    ++tick;
    if (!options_.max && MonotonicClock::nowNs() >= next_info_ns_) heartbeat();
  }
  counters.ticks = tick;
}

void CaptureLoop::runLive(CaptureCounters& counters) {
  // A live source is not started before a subscriber is there (or the wait is over), so the first
  // frames it delivers have somewhere to go.
  if (options_.wait_subscriber_s > 0)
    bus_.waitForSubscriber(options_.wait_subscriber_s, [] { return ShutdownSignal::requested(); });
  // Each source gets a short slice in turn, so the state endpoint and the heartbeat are never more
  // than ~20 ms behind whatever a device does.
  const int slice_ms = std::max(1, 20 / static_cast<int>(sessions_.size()));
  while (active_ > 0 && !ShutdownSignal::requested()) {
    for (Session& s : sessions_)
      if (!s.ended) pump(s, slice_ms, counters);
    bus_.serve(0);
    if (MonotonicClock::nowNs() >= next_info_ns_) heartbeat();
  }
}

}  // namespace aspace::stream
