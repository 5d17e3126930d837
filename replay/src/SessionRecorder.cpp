#include "aspace/replay/SessionRecorder.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aspace/base/RegularFile.h"
#include "aspace/replay/SessionError.h"
#include "aspace/replay/SessionFormat.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/Topic.h"

namespace aspace::replay {

namespace {
using stream::MonotonicClock;

// The flush deadline is set this much before first-receipt + interval, so that the end-to-end
// bound (publish -> on disk) holds despite poll wake-up latency and the write itself.
constexpr std::int64_t kFlushSlackNs = 20'000'000;
// A flush also happens when this much is pending, whatever the deadline (bounds memory).
constexpr std::size_t kMaxPendingBytes = 4u << 20;

std::string readWholeFile(const std::string& path) {
  try {
    return base::RegularFile::read(path, 256ull << 20, "model file");  // never a FIFO or /dev/zero
  } catch (const base::FileError& e) {
    throw SessionError(path, e.reason());
  }
}
}  // namespace

SessionRecorder::SessionRecorder(zmq::context_t& context, const std::string& path, RecorderOptions options)
    : options_(std::move(options)),
      writer_([&] {
        if (!(options_.flush_interval_s > 0.0) || options_.flush_interval_s > 3600.0)
          throw std::invalid_argument("flush interval must be in (0, 3600] s, found " +
                                      std::to_string(options_.flush_interval_s));
        if (options_.endpoints.empty()) throw std::invalid_argument("no endpoint to record from");
        for (const auto& s : options_.sessions)
          if (!stream::Topic::isValidSession(s)) throw std::invalid_argument("invalid session name '" + s + "'");
        return path;
      }(), WriterOptions{options_.overwrite, options_.sync}),
      subscriber_(context, stream::SubscriberOptions{options_.receive_hwm}),
      flush_interval_ns_(static_cast<std::int64_t>(options_.flush_interval_s * 1e9)) {
  const auto started = std::chrono::system_clock::now().time_since_epoch();
  nlohmann::json info{{"recorder", "aspace record 0.1.0"},
                      {"endpoints", options_.endpoints},
                      {"sessions", options_.sessions},
                      {"flush_interval_s", options_.flush_interval_s},
                      {"sync", options_.sync},
                      {"started_unix_ns", std::chrono::duration_cast<std::chrono::nanoseconds>(started).count()},
                      {"model", options_.model_path}};
  const std::int64_t now = MonotonicClock::nowNs();
  writer_.appendRecorderInfo(now, info.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));  // a path may not be UTF-8
  if (!options_.model_path.empty()) {
    const std::string model = readWholeFile(options_.model_path);
    writer_.appendAttachment(now, SessionFormat::kAttachmentModel,
                             std::filesystem::path(options_.model_path).filename().string(), model);
  }
  writer_.flush();
  for (const auto& e : options_.endpoints) subscriber_.connect(e);
  if (options_.sessions.empty()) {
    subscriber_.subscribe("");
  } else {
    for (const auto& s : options_.sessions)
      for (auto kind : {stream::TopicKind::Frames, stream::TopicKind::Phase, stream::TopicKind::Events,
                        stream::TopicKind::Session})
        subscriber_.subscribe(stream::Topic::prefix(kind, s));
  }
}

bool SessionRecorder::wanted(const std::string& session) const {
  return options_.sessions.empty() ||
         std::find(options_.sessions.begin(), options_.sessions.end(), session) != options_.sessions.end();
}

void SessionRecorder::flushIfDue(std::int64_t now_ns) {
  const std::int64_t oldest = writer_.oldestPendingNs();
  if (oldest == 0) return;
  if (now_ns >= oldest + flush_interval_ns_ - std::min(kFlushSlackNs, flush_interval_ns_ / 4) ||
      writer_.pendingBytes() >= kMaxPendingBytes)
    writer_.flush();
}

bool SessionRecorder::step(int max_wait_ms) {
  zmq::socket_t& socket = subscriber_.socket();
  std::int64_t now = MonotonicClock::nowNs();
  int wait_ms = max_wait_ms;
  if (const std::int64_t oldest = writer_.oldestPendingNs(); oldest != 0) {
    const std::int64_t due = oldest + flush_interval_ns_ - std::min(kFlushSlackNs, flush_interval_ns_ / 4);
    wait_ms = static_cast<int>(std::clamp<std::int64_t>((due - now + 999'999) / 1'000'000, 0, max_wait_ms));
  }
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  try {
    zmq::poll(&item, 1, std::chrono::milliseconds(wait_ms));
  } catch (const zmq::error_t& e) {
    if (e.num() == EINTR) return false;
    throw;
  }
  // Drain what is queued, checking the flush deadline as we go so a flood cannot postpone it.
  for (int n = 0; n < 100000; ++n) {
    try {
      if (!socket.recv(topic_, zmq::recv_flags::dontwait)) break;
    } catch (const zmq::error_t& e) {
      if (e.num() == EINTR) return false;
      throw;
    }
    now = MonotonicClock::nowNs();
    ++counters_.received;
    if (!topic_.more()) {
      ++counters_.rejected;
      last_rejection_ = "single-frame message";
      continue;
    }
    (void)socket.recv(payload_, zmq::recv_flags::none);
    if (payload_.more()) {
      do (void)socket.recv(extra_, zmq::recv_flags::none);
      while (extra_.more());
      ++counters_.rejected;
      last_rejection_ = "message with more than two frames";
      continue;
    }
    const std::string_view topic = topic_.to_string_view(), payload = payload_.to_string_view();
    if (codec_.decode(topic, payload, envelope_) != stream::DecodeStatus::Ok) {
      ++counters_.rejected;
      last_rejection_ = codec_.lastError();
      continue;
    }
    if (!wanted(envelope_.topic.session)) {
      ++counters_.filtered;
      continue;
    }
    if (1 + topic.size() + payload.size() > SessionFormat::kMaxBody) {
      ++counters_.rejected;  // far beyond any frame; refusing it keeps the record limit a corruption check
      last_rejection_ = std::string(topic) + ": " + std::to_string(payload.size()) + "-byte payload exceeds the record limit";
      continue;
    }
    writer_.appendMessage(now, topic, payload, envelope_);
    ++counters_.recorded;
    if ((n & 63) == 63) flushIfDue(now);
  }
  flushIfDue(MonotonicClock::nowNs());
  subscriber_.maintainConnections();  // a publisher cut off for an oversized frame is connected again
  return true;
}

void SessionRecorder::run(const std::function<bool()>& keep_going) {
  while (!stream::ShutdownSignal::requested() && (!keep_going || keep_going())) step(100);
  writer_.close();
}

}  // namespace aspace::replay
