#include "aspace/replay/SessionReplayer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <map>
#include <stdexcept>
#include <thread>

#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/Topic.h"

namespace aspace::replay {

namespace {
using stream::MonotonicClock;

std::atomic<bool>& pauseFlag() {
  static std::atomic<bool> paused{false};
  return paused;
}
extern "C" void onPauseSignal(int) { SessionReplayer::togglePause(); }

// Visits decoded messages of the window in file order.
template <class Visit>
void forEachMessage(const SessionFile& file, std::uint64_t from, Visit&& visit) {
  stream::WireCodec codec;
  stream::Envelope envelope;
  file.forEach(from, [&](const RecordView& r) {
    if (r.type != RecordType::Message) return true;
    std::string_view topic, payload;
    const bool ok = SessionFile::splitMessage(r.body, topic, payload) &&
                    codec.decode(topic, payload, envelope) == stream::DecodeStatus::Ok;
    return visit(r, ok ? &envelope : nullptr);
  });
}
}  // namespace

void SessionReplayer::installPauseSignal() {
  pauseFlag();
  struct sigaction action {};
  action.sa_handler = onPauseSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &action, nullptr);
}
void SessionReplayer::togglePause() { pauseFlag().store(!pauseFlag().load()); }
bool SessionReplayer::pauseRequested() { return pauseFlag().load(); }

bool SessionReplayer::selected(const std::string& session) const {
  return std::find(sessions_.begin(), sessions_.end(), session) != sessions_.end();
}

SessionReplayer::SessionReplayer(const SessionFile& file, ReplayOptions options) : file_(file), options_(std::move(options)) {
  if (!options_.max && !(options_.speed > 0.0)) throw std::invalid_argument("replay speed must be > 0");
  if (options_.start_s < 0 || options_.duration_s < 0) throw std::invalid_argument("--start and --duration must be >= 0");
  resolveSessions();
  const auto& known = file_.statistics().sessions();
  std::int64_t first_ns = std::numeric_limits<std::int64_t>::max();
  for (const auto& s : sessions_) {
    first_ns = std::min(first_ns, known.at(s).first_receive_ns);
    if (known.at(s).rate_hz > 0) rate_hz_ = known.at(s).rate_hz;
  }
  start_ns_ = first_ns + static_cast<std::int64_t>(options_.start_s * 1e9);
  if (options_.start_stride >= 0) start_ns_ = strideStartNs();
  else if (options_.start_frame >= 0) start_ns_ = frameStartNs();
  if (options_.duration_s > 0) end_ns_ = start_ns_ + static_cast<std::int64_t>(options_.duration_s * 1e9);
  measureWindow();
}

void SessionReplayer::resolveSessions() {
  const auto& known = file_.statistics().sessions();
  if (options_.sessions.empty()) {
    for (const auto& [name, c] : known)
      if (c.frames > 0) sessions_.push_back(name);
  } else {
    for (const auto& s : options_.sessions) {
      auto it = known.find(s);
      if (it == known.end() || it->second.frames == 0) {
        std::string list;
        for (const auto& [name, c] : known) list += (list.empty() ? "" : ", ") + name;
        throw std::invalid_argument(file_.path() + ": no frames of session '" + s + "' recorded (sessions: " +
                                    (list.empty() ? "none" : list) + ")");
      }
      sessions_.push_back(s);
    }
  }
  if (sessions_.empty()) throw std::invalid_argument(file_.path() + ": no marker frames recorded");
}

template <class Accept>
std::int64_t SessionReplayer::firstFrameReceiveNs(Accept&& accept) const {
  std::int64_t found = -1;
  forEachMessage(file_, SessionFile::kFirstRecord, [&](const RecordView& r, const stream::Envelope* m) {
    if (!m || !selected(m->topic.session)) return true;
    if (const auto* f = std::get_if<proto::MarkerFrame>(&m->message))
      if (accept(*f)) {
        found = r.receive_ns;
        return false;
      }
    return true;
  });
  return found;
}

std::int64_t SessionReplayer::strideStartNs() const {
  // The recorded StrideCompleted of stride N carries the interpolated foot strike that began it.
  double stride_start = -1;
  forEachMessage(file_, SessionFile::kFirstRecord, [&](const RecordView&, const stream::Envelope* m) {
    if (!m || !selected(m->topic.session)) return true;
    if (const auto* e = std::get_if<proto::PhaseEvent>(&m->message))
      if (e->has_stride() && e->stride().stride() == static_cast<std::uint64_t>(options_.start_stride)) {
        stride_start = e->stride().start_time_s();
        return false;
      }
    return true;
  });
  if (stride_start < 0)
    throw std::invalid_argument(file_.path() + ": stride " + std::to_string(options_.start_stride) +
                                " was not recorded (no StrideCompleted event for it)");
  const std::int64_t found = firstFrameReceiveNs([&](const proto::MarkerFrame& f) { return f.time_s() >= stride_start - 1e-9; });
  if (found < 0) throw std::invalid_argument(file_.path() + ": no frame at or after stride start");
  return found;
}

std::int64_t SessionReplayer::frameStartNs() const {
  const std::int64_t found = firstFrameReceiveNs([&](const proto::MarkerFrame& f) { return f.frame() >= options_.start_frame; });
  if (found < 0)
    throw std::invalid_argument(file_.path() + ": no recorded frame numbered " + std::to_string(options_.start_frame) +
                                " or later");
  return found;
}

// Window extent and sequence spans (loops renumber pass p by p * span, keeping sequences increasing).
void SessionReplayer::measureWindow() {
  std::uint64_t max_sequence = 0;
  std::uint32_t max_pass = 0;
  bool any = false;
  forEachMessage(file_, file_.offsetAtOrBefore(start_ns_), [&](const RecordView& r, const stream::Envelope* m) {
    if (r.receive_ns >= end_ns_) return false;
    if (!m || r.receive_ns < start_ns_ || !selected(m->topic.session)) return true;
    std::visit([&](const auto& msg) {
      if constexpr (!std::is_same_v<std::decay_t<decltype(msg)>, proto::SessionInfo>)
        max_sequence = std::max<std::uint64_t>(max_sequence, msg.sequence());
    }, m->message);
    if (const auto* f = std::get_if<proto::MarkerFrame>(&m->message)) {
      max_pass = std::max(max_pass, f->pass());
      any = true;
      last_ns_ = r.receive_ns;
    } else if (options_.outputs && !std::holds_alternative<proto::SessionInfo>(m->message)) {
      last_ns_ = r.receive_ns;  // outputs may trail the last frame (the online stage's latency)
    }
    return true;
  });
  if (!any) throw std::invalid_argument(file_.path() + ": no frames in the requested window (start " +
                                        std::to_string(options_.start_s) + " s)");
  sequence_span_ = max_sequence + 1;
  pass_span_ = max_pass + 1;
}

// One run of the replay: the release schedule, the epoch map and the message buffers it reuses.
class SessionReplayer::Run {
 public:
  Run(const SessionReplayer& replayer, stream::StatefulPublisher& bus)
      : r_(replayer), options_(replayer.options_), bus_(bus), pacer_(replayer.rate_hz_, options_.max ? 1.0 : options_.speed),
        replay_epoch_(static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                     std::chrono::system_clock::now().time_since_epoch())
                                                     .count())),
        // One loop pass lasts the window plus one frame period, so the first frame of the next pass
        // keeps the recorded spacing.
        pass_ns_((replayer.last_ns_ - replayer.start_ns_) + static_cast<std::int64_t>(1e9 / replayer.rate_hz_)) {}

  ReplayCounters run() {
    sendSeekInfos();
    const std::uint64_t from = r_.file_.offsetAtOrBefore(r_.start_ns_);
    pacer_.start(MonotonicClock::nowNs());
    for (std::uint64_t pass = 0; !stop_; ++pass) {
      r_.file_.forEach(from, [&](const RecordView& record) { return replayRecord(record, pass); });
      ++counters_.passes;
      if (!options_.loop || stream::ShutdownSignal::requested()) break;
    }
    return counters_;
  }

 private:
  // Publishes and, for state topics, keeps the exact bytes sent for snapshots.
  template <class Message>
  void send(Message& message) {
    if (!bus_.publisher().publish(message)) return;
    const stream::TopicKind kind = stream::WireCodec::kindOf(message);
    if (kind == stream::TopicKind::Events) return;  // events are not state
    topic_buffer_ = stream::Topic::build(kind, message.session());
    bus_.keep(topic_buffer_, bus_.publisher().lastPayload());
  }

  std::uint64_t epochFor(std::uint64_t recorded) {  // recorded epoch -> replay epoch
    auto it = epochs_.find(recorded);
    if (it == epochs_.end()) it = epochs_.emplace(recorded, replay_epoch_ + epochs_.size()).first;
    return it->second;
  }

  void sendInfo(proto::SessionInfo& info, std::int64_t now) {
    info.set_epoch(epochFor(info.epoch()));
    info.set_looping(options_.loop);
    info.set_published_ns(now);
    send(info);
    ++counters_.session_infos;
  }

  // A seek lands mid-recording: subscribers still need each session's SessionInfo first.
  void sendSeekInfos() {
    std::map<std::string, proto::SessionInfo> infos;
    forEachMessage(r_.file_, SessionFile::kFirstRecord, [&](const RecordView& r, const stream::Envelope* m) {
      if (r.receive_ns >= r_.start_ns_) return false;
      if (m && r_.selected(m->topic.session))
        if (const auto* info = std::get_if<proto::SessionInfo>(&m->message)) infos[info->session()] = *info;
      return true;
    });
    for (auto& [name, info] : infos) sendInfo(info, MonotonicClock::nowNs());
  }

  // Pause, then wait for the release time; false once a shutdown is requested.
  bool awaitRelease(const RecordView& r, std::uint64_t pass) {
    while (pauseFlag().load() && !stream::ShutdownSignal::requested()) {
      const std::int64_t t = MonotonicClock::nowNs();
      bus_.serve(10);
      if (!options_.max) pacer_.shift(MonotonicClock::nowNs() - t);
    }
    if (stream::ShutdownSignal::requested()) return false;
    if (options_.max) return true;
    const std::int64_t due = pacer_.dueAfterNs(static_cast<std::int64_t>(pass) * pass_ns_ + (r.receive_ns - r_.start_ns_));
    // Waits in slices, serving snapshots, so a signal (stop, pause) is seen within 100 ms.
    const auto interrupted = [] { return stream::ShutdownSignal::requested() || pauseFlag().load(); };
    if (bus_.waitUntil(due, interrupted))
      counters_.max_late_ns = std::max(counters_.max_late_ns, MonotonicClock::nowNs() - due);
    return !stream::ShutdownSignal::requested();
  }

  bool replayRecord(const RecordView& r, std::uint64_t pass) {
    if (r.receive_ns >= r_.end_ns_ || r.receive_ns > r_.last_ns_) return false;
    if (r.type != RecordType::Message || r.receive_ns < r_.start_ns_) return true;
    std::string_view topic, payload;
    if (!SessionFile::splitMessage(r.body, topic, payload) ||
        codec_.decode(topic, payload, envelope_) != stream::DecodeStatus::Ok) {
      ++counters_.undecodable;
      return true;
    }
    if (!r_.selected(envelope_.topic.session)) return true;
    const bool is_frame = std::holds_alternative<proto::MarkerFrame>(envelope_.message);
    const bool is_info = std::holds_alternative<proto::SessionInfo>(envelope_.message);
    if (!is_frame && !is_info && !options_.outputs) return true;
    if (!awaitRelease(r, pass)) {
      stop_ = true;
      return false;
    }
    publish(pass);
    if (options_.max && (counters_.frames & 255) == 0) bus_.serve(0);
    return true;
  }

  // The decoded message, renumbered for this pass (epoch, sequences, pass) and re-stamped.
  void publish(std::uint64_t pass) {
    const std::int64_t now = MonotonicClock::nowNs();
    const std::uint64_t seq_offset = pass * r_.sequence_span_;
    if (auto* f = std::get_if<proto::MarkerFrame>(&envelope_.message)) {
      frame_ = std::move(*f);
      frame_.set_epoch(epochFor(frame_.epoch()));
      frame_.set_sequence(frame_.sequence() + seq_offset);
      frame_.set_pass(frame_.pass() + static_cast<std::uint32_t>(pass) * r_.pass_span_);
      frame_.set_capture_ns(now);
      frame_.clear_latency();
      frame_.mutable_latency()->set_capture_ns(now);
      frame_.mutable_latency()->set_published_ns(MonotonicClock::nowNs());
      send(frame_);
      ++counters_.frames;
    } else if (auto* i = std::get_if<proto::SessionInfo>(&envelope_.message)) {
      info_ = std::move(*i);
      sendInfo(info_, now);
    } else if (auto* p = std::get_if<proto::PhaseState>(&envelope_.message)) {
      phase_ = std::move(*p);
      phase_.set_epoch(epochFor(phase_.epoch()));
      phase_.set_sequence(phase_.sequence() + seq_offset);
      phase_.set_frame_sequence(phase_.frame_sequence() + seq_offset);
      send(phase_);
      ++counters_.outputs;
    } else if (auto* e = std::get_if<proto::PhaseEvent>(&envelope_.message)) {
      event_ = std::move(*e);
      event_.set_epoch(epochFor(event_.epoch()));
      event_.set_sequence(event_.sequence() + seq_offset);
      send(event_);
      ++counters_.outputs;
    }
  }

  const SessionReplayer& r_;
  const ReplayOptions& options_;
  stream::StatefulPublisher& bus_;
  stream::Pacer pacer_;
  const std::uint64_t replay_epoch_;
  const std::int64_t pass_ns_;
  ReplayCounters counters_;
  std::string topic_buffer_;
  std::map<std::uint64_t, std::uint64_t> epochs_;
  proto::MarkerFrame frame_;
  proto::PhaseState phase_;
  proto::PhaseEvent event_;
  proto::SessionInfo info_;
  stream::WireCodec codec_;
  stream::Envelope envelope_;
  bool stop_ = false;
};

ReplayCounters SessionReplayer::run(stream::StatefulPublisher& bus) {
  installPauseSignal();
  if (options_.paused) pauseFlag().store(true);
  return Run(*this, bus).run();
}

}  // namespace aspace::replay
