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
  std::int64_t first_ns = std::numeric_limits<std::int64_t>::max();
  for (const auto& s : sessions_) {
    first_ns = std::min(first_ns, known.at(s).first_receive_ns);
    if (known.at(s).rate_hz > 0) rate_hz_ = known.at(s).rate_hz;
  }
  start_ns_ = first_ns + static_cast<std::int64_t>(options_.start_s * 1e9);

  if (options_.start_stride >= 0) {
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
    std::int64_t found = -1;
    forEachMessage(file_, SessionFile::kFirstRecord, [&](const RecordView& r, const stream::Envelope* m) {
      if (!m || !selected(m->topic.session)) return true;
      if (const auto* f = std::get_if<proto::MarkerFrame>(&m->message))
        if (f->time_s() >= stride_start - 1e-9) {
          found = r.receive_ns;
          return false;
        }
      return true;
    });
    if (found < 0) throw std::invalid_argument(file_.path() + ": no frame at or after stride start");
    start_ns_ = found;
  } else if (options_.start_frame >= 0) {
    std::int64_t found = -1;
    forEachMessage(file_, SessionFile::kFirstRecord, [&](const RecordView& r, const stream::Envelope* m) {
      if (!m || !selected(m->topic.session)) return true;
      if (const auto* f = std::get_if<proto::MarkerFrame>(&m->message))
        if (f->frame() >= options_.start_frame) {
          found = r.receive_ns;
          return false;
        }
      return true;
    });
    if (found < 0)
      throw std::invalid_argument(file_.path() + ": no recorded frame numbered " + std::to_string(options_.start_frame) +
                                  " or later");
    start_ns_ = found;
  }
  if (options_.duration_s > 0) end_ns_ = start_ns_ + static_cast<std::int64_t>(options_.duration_s * 1e9);

  // Window extent and sequence spans (loops renumber pass p by p * span, keeping sequences increasing).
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

ReplayCounters SessionReplayer::run(stream::StatefulPublisher& bus) {
  ReplayCounters counters;
  std::string topic_buffer;
  // Publishes and, for state topics, keeps the exact bytes sent for snapshots.
  auto send = [&](auto& message) {
    if (!bus.publisher().publish(message)) return;
    const stream::TopicKind kind = stream::WireCodec::kindOf(message);
    if (kind == stream::TopicKind::Events) return;  // events are not state
    topic_buffer = stream::Topic::build(kind, message.session());
    bus.keep(topic_buffer, bus.publisher().lastPayload());
  };
  const auto interrupted = [] { return stream::ShutdownSignal::requested() || pauseFlag().load(); };
  installPauseSignal();
  if (options_.paused) pauseFlag().store(true);
  const std::uint64_t replay_epoch = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  std::map<std::uint64_t, std::uint64_t> epochs;  // recorded epoch -> replay epoch
  auto epochFor = [&](std::uint64_t recorded) {
    auto it = epochs.find(recorded);
    if (it == epochs.end()) it = epochs.emplace(recorded, replay_epoch + epochs.size()).first;
    return it->second;
  };

  // A seek lands mid-recording: subscribers still need each session's SessionInfo first.
  std::map<std::string, proto::SessionInfo> infos;
  forEachMessage(file_, SessionFile::kFirstRecord, [&](const RecordView& r, const stream::Envelope* m) {
    if (r.receive_ns >= start_ns_) return false;
    if (m && selected(m->topic.session))
      if (const auto* info = std::get_if<proto::SessionInfo>(&m->message)) infos[info->session()] = *info;
    return true;
  });
  for (auto& [name, info] : infos) {
    info.set_epoch(epochFor(info.epoch()));
    info.set_looping(options_.loop);
    info.set_published_ns(MonotonicClock::nowNs());
    send(info);
    ++counters.session_infos;
  }

  stream::Pacer pacer(rate_hz_, options_.max ? 1.0 : options_.speed);
  // One loop pass lasts the window plus one frame period, so the first frame of the next pass
  // keeps the recorded spacing.
  const std::int64_t pass_ns = (last_ns_ - start_ns_) + static_cast<std::int64_t>(1e9 / rate_hz_);
  const std::uint64_t from = file_.offsetAtOrBefore(start_ns_);
  pacer.start(MonotonicClock::nowNs());
  proto::MarkerFrame frame;
  proto::PhaseState phase;
  proto::PhaseEvent event;
  proto::SessionInfo info;
  stream::WireCodec codec;
  stream::Envelope envelope;
  bool stop = false;
  for (std::uint64_t pass = 0; !stop; ++pass) {
    file_.forEach(from, [&](const RecordView& r) {
      if (r.receive_ns >= end_ns_ || r.receive_ns > last_ns_) return false;
      if (r.type != RecordType::Message || r.receive_ns < start_ns_) return true;
      std::string_view topic, payload;
      if (!SessionFile::splitMessage(r.body, topic, payload) ||
          codec.decode(topic, payload, envelope) != stream::DecodeStatus::Ok) {
        ++counters.undecodable;
        return true;
      }
      if (!selected(envelope.topic.session)) return true;
      const bool is_frame = std::holds_alternative<proto::MarkerFrame>(envelope.message);
      const bool is_info = std::holds_alternative<proto::SessionInfo>(envelope.message);
      if (!is_frame && !is_info && !options_.outputs) return true;
      // Pause, then wait for the release time.
      while (pauseFlag().load() && !stream::ShutdownSignal::requested()) {
        const std::int64_t t = MonotonicClock::nowNs();
        bus.serve(10);
        if (!options_.max) pacer.shift(MonotonicClock::nowNs() - t);
      }
      if (stream::ShutdownSignal::requested()) {
        stop = true;
        return false;
      }
      if (!options_.max) {
        const std::int64_t due = pacer.dueAfterNs(static_cast<std::int64_t>(pass) * pass_ns + (r.receive_ns - start_ns_));
        // Waits in slices, serving snapshots, so a signal (stop, pause) is seen within 100 ms.
        if (bus.waitUntil(due, interrupted))
          counters.max_late_ns = std::max(counters.max_late_ns, MonotonicClock::nowNs() - due);
        if (stream::ShutdownSignal::requested()) {
          stop = true;
          return false;
        }
      }
      const std::int64_t now = MonotonicClock::nowNs();
      const std::uint64_t seq_offset = pass * sequence_span_;
      if (is_frame) {
        frame = std::move(std::get<proto::MarkerFrame>(envelope.message));
        frame.set_epoch(epochFor(frame.epoch()));
        frame.set_sequence(frame.sequence() + seq_offset);
        frame.set_pass(frame.pass() + static_cast<std::uint32_t>(pass) * pass_span_);
        frame.set_capture_ns(now);
        frame.clear_latency();
        frame.mutable_latency()->set_capture_ns(now);
        frame.mutable_latency()->set_published_ns(MonotonicClock::nowNs());
        send(frame);
        ++counters.frames;
      } else if (is_info) {
        info = std::move(std::get<proto::SessionInfo>(envelope.message));
        info.set_epoch(epochFor(info.epoch()));
        info.set_looping(options_.loop);
        info.set_published_ns(now);
        send(info);
        ++counters.session_infos;
      } else if (auto* p = std::get_if<proto::PhaseState>(&envelope.message)) {
        phase = std::move(*p);
        phase.set_epoch(epochFor(phase.epoch()));
        phase.set_sequence(phase.sequence() + seq_offset);
        phase.set_frame_sequence(phase.frame_sequence() + seq_offset);
        send(phase);
        ++counters.outputs;
      } else if (auto* e = std::get_if<proto::PhaseEvent>(&envelope.message)) {
        event = std::move(*e);
        event.set_epoch(epochFor(event.epoch()));
        event.set_sequence(event.sequence() + seq_offset);
        send(event);
        ++counters.outputs;
      }
      if (options_.max && (counters.frames & 255) == 0) bus.serve(0);
      return true;
    });
    ++counters.passes;
    if (!options_.loop || stream::ShutdownSignal::requested()) break;
  }
  return counters;
}

}  // namespace aspace::replay
