// `aspace capture FILE... --publish ENDPOINT`: the recorded-file replayer. Each FILE becomes one
// session, resampled to --rate and released on an absolute schedule (Pacer), published as
// [frames/<session>, MarkerFrame]; SessionInfo goes out at start, every --info-interval seconds, and
// is kept with the latest frame on the state endpoint (Clone snapshot) for late joiners.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "Command.h"
#include "UsbCaptureOptions.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/StateServer.h"

namespace aspace::cli {
namespace {

using namespace aspace::stream;

struct CaptureOptions {
  std::vector<std::string> files;
  std::vector<std::string> sessions;
  std::string publish;
  std::string state;
  bool no_state = false;
  double rate = 30.0;
  double speed = 1.0;
  bool loop = false;
  bool max = false;
  double wait_subscriber_s = 0.0;
  double info_interval_s = 1.0;
  int hwm = 10000;
  bool quiet = false;
};

/// Session id from a file stem: characters outside [A-Za-z0-9._-] become '_', at most 64.
std::string sessionFromStem(const std::string& path) {
  std::string stem = std::filesystem::path(path).stem().string();
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  if (stem.size() > 64) stem.resize(64);
  return stem.empty() ? "session" : stem;
}

struct SessionStream {
  std::string name;
  std::unique_ptr<acquisition::FileFrameSource> source;
  proto::SessionInfo info;
  proto::MarkerFrame frame;  // reused: no allocation per frame after the first
  std::string frames_topic;
  std::string session_topic;
  int next_frame = 0;
  std::uint32_t pass = 0;
  std::uint64_t sequence = 0;
  bool done = false;
};

int runCapture(const CaptureOptions& o) {
  ShutdownSignal::install();
  if (!o.sessions.empty() && o.sessions.size() != o.files.size())
    throw std::invalid_argument("--session given " + std::to_string(o.sessions.size()) + " times for " +
                                std::to_string(o.files.size()) + " files; give one per FILE or none");
  const std::uint64_t epoch = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());

  std::vector<SessionStream> streams(o.files.size());
  std::set<std::string> names;
  for (std::size_t i = 0; i < o.files.size(); ++i) {
    SessionStream& s = streams[i];
    s.name = o.sessions.empty() ? sessionFromStem(o.files[i]) : o.sessions[i];
    if (!Topic::isValidSession(s.name))
      throw std::invalid_argument("session '" + s.name + "': expected 1-64 characters of A-Z a-z 0-9 . _ -");
    if (!names.insert(s.name).second)
      throw std::invalid_argument("session '" + s.name + "' given twice (" + o.files[i] + "); name them with --session");
    s.source = std::make_unique<acquisition::FileFrameSource>(acquisition::readRecording(o.files[i]), o.rate);
    s.info = s.source->sessionInfo(s.name, o.loop);
    s.info.set_epoch(epoch);
    s.frames_topic = Topic::build(TopicKind::Frames, s.name);
    s.session_topic = Topic::build(TopicKind::Session, s.name);
    s.frame.set_session(s.name);
    s.frame.set_epoch(epoch);
  }

  zmq::context_t context(1);
  Publisher publisher(context, o.publish, PublisherOptions{o.hwm, 1000});
  std::unique_ptr<StateServer> state;
  if (!o.no_state) state = std::make_unique<StateServer>(context, o.state.empty() ? Endpoint::withPortOffset(o.publish, 1) : o.state);
  StateCache cache;
  if (!o.quiet) {
    std::cerr << "capture: publishing " << streams.size() << " session(s) on " << publisher.endpoint();
    if (state) std::cerr << ", state on " << state->endpoint();
    std::cerr << "\n";
  }

  auto publishInfos = [&] {
    for (auto& s : streams) {
      s.info.set_published_ns(MonotonicClock::nowNs());
      publisher.publish(s.info);
      cache.update(s.session_topic, publisher.lastPayload());
    }
  };
  // Fill the cache before anyone can ask.
  for (auto& s : streams) {
    WireCodec::stamp(s.info);
    cache.update(s.session_topic, s.info.SerializeAsString());
  }
  auto serveState = [&](int timeout_ms) {
    if (state) state->serve(cache, timeout_ms);
    else if (timeout_ms > 0) publisher.pollSubscriptions(timeout_ms);
    publisher.pollSubscriptions(0);
  };

  // Optional: wait for a first subscriber, so a short --max replay is not lost to the slow joiner.
  if (o.wait_subscriber_s > 0) {
    const std::int64_t until = MonotonicClock::nowNs() + std::int64_t(o.wait_subscriber_s * 1e9);
    while (publisher.counters().subscriptions == 0 && MonotonicClock::nowNs() < until && !ShutdownSignal::requested()) {
      if (state) state->serve(cache, 0);
      publisher.pollSubscriptions(20);
    }
    // The subscription reaches the publisher before the subscriber's pipe is fully attached on
    // other connections; a short pause lets every subscriber that connected together settle.
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  Pacer pacer(o.rate, o.max ? 1.0 : o.speed);
  publishInfos();
  std::int64_t last_info = MonotonicClock::nowNs();
  pacer.start(last_info);
  std::int64_t max_late_ns = 0;
  std::uint64_t tick = 0;
  std::uint64_t frames_sent = 0;
  std::size_t active = streams.size();
  while (active > 0 && !ShutdownSignal::requested()) {
    if (!o.max) {
      for (;;) {
        const std::int64_t remaining = pacer.remainingNs(tick, MonotonicClock::nowNs());
        if (remaining <= 0) {
          max_late_ns = std::max(max_late_ns, -remaining);
          break;
        }
        if (remaining > 2'000'000) serveState(static_cast<int>(std::min<std::int64_t>(remaining / 1'000'000 - 1, 100)));
        else pacer.sleepUntilDue(tick);
        if (ShutdownSignal::requested()) break;
      }
      if (ShutdownSignal::requested()) break;
    } else if (tick % 64 == 0) {
      serveState(0);
    }
    const std::int64_t capture_ns = MonotonicClock::nowNs();
    for (auto& s : streams) {
      if (s.done) continue;
      s.source->fill(s.next_frame, s.pass, s.frame);
      s.frame.set_sequence(s.sequence++);
      s.frame.set_capture_ns(capture_ns);
      auto* latency = s.frame.mutable_latency();
      latency->set_capture_ns(capture_ns);
      latency->set_published_ns(MonotonicClock::nowNs());
      publisher.publish(s.frame);
      cache.update(s.frames_topic, publisher.lastPayload());
      ++frames_sent;
      if (++s.next_frame == s.source->framesPerPass()) {
        if (o.loop) {
          s.next_frame = 0;
          ++s.pass;
        } else {
          s.done = true;
          --active;
        }
      }
    }
    ++tick;
    if (!o.max && MonotonicClock::nowNs() - last_info >= std::int64_t(o.info_interval_s * 1e9)) {
      publishInfos();
      last_info = MonotonicClock::nowNs();
    }
  }
  const bool interrupted = ShutdownSignal::requested();
  // Interrupted: do not wait for slow subscribers. Finished: let queued frames drain (linger 1 s).
  if (interrupted) publisher.socket().set(zmq::sockopt::linger, 100);
  if (!o.quiet) {
    std::cerr << "capture: " << (interrupted ? "stopped by signal" : "finished") << ", " << frames_sent
              << " frames in " << tick << " ticks, send failures " << publisher.counters().send_failures
              << ", subscriptions " << publisher.counters().subscriptions;
    if (!o.max) std::cerr << ", max lateness " << max_late_ns / 1000 << " us";
    if (state) std::cerr << ", snapshots served " << state->counters().snapshots;
    std::cerr << "\n";
  }
  return 0;
}

std::function<int()> configureCapture(CLI::App& sub) {
  auto o = std::make_shared<CaptureOptions>();
  sub.add_option("files", o->files, "Recordings to replay (C3D, TRC, AMC, BVH); one session per file (or --usb)");
  sub.add_option("--publish", o->publish, "Endpoint to bind: PORT (loopback), tcp://ADDR:PORT, ipc://PATH")->required();
  sub.add_option("--state", o->state, "State (snapshot) endpoint to bind; default: publish port + 1");
  sub.add_flag("--no-state", o->no_state, "Do not bind a state endpoint");
  sub.add_option("--rate", o->rate, "Output frame rate in Hz")->default_val(30.0)->check(CLI::PositiveNumber);
  sub.add_option("--speed", o->speed, "Replay speed factor (2 = twice real time)")->default_val(1.0)->check(CLI::PositiveNumber);
  sub.add_flag("--loop", o->loop, "Start each file again at its end");
  sub.add_option("--session", o->sessions, "Session id per FILE (default: file stem)");
  sub.add_flag("--max", o->max, "No pacing: publish as fast as possible");
  sub.add_option("--wait-subscriber", o->wait_subscriber_s, "Wait up to S seconds for a first subscriber")->default_val(0.0);
  sub.add_option("--info-interval", o->info_interval_s, "Seconds between SessionInfo messages")->default_val(1.0)->check(CLI::PositiveNumber);
  sub.add_option("--hwm", o->hwm, "Send high-water mark, messages per subscriber")->default_val(10000)->check(CLI::Range(1, 10000000));
  sub.add_flag("--quiet", o->quiet, "No progress lines on stderr");
  auto usb = std::make_shared<stream::UsbCaptureOptions>();
  addUsbCaptureOptions(sub, *usb);
  return [o, usb] {
    if (!usb->device.empty()) {  // shared options carry over; the USB loop lives in stream/UsbCapture
      usb->publish = o->publish, usb->state = o->state, usb->no_state = o->no_state;
      usb->info_interval_s = o->info_interval_s, usb->hwm = o->hwm, usb->quiet = o->quiet;
      return runUsbCaptureCommand(*usb, o->files, o->sessions);
    }
    if (o->files.empty()) throw std::invalid_argument("capture: give recordings to replay (FILE...) or --usb VID:PID");
    return runCapture(*o);
  };
}

}  // namespace

ASPACE_REGISTER_COMMAND(capture, "capture", "Replay recordings as 30 Hz marker frames over ZeroMQ", configureCapture);

}  // namespace aspace::cli
