#include "aspace/monitor/BusReader.h"

#include <algorithm>
#include <stdexcept>

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/StateClient.h"

namespace aspace::monitor {

using namespace aspace::stream;

BusReader::BusReader(zmq::context_t& context, BusReaderOptions options, SessionBoard& board, std::mutex& board_mutex)
    : context_(context),
      options_(std::move(options)),
      board_(board),
      board_mutex_(board_mutex),
      subscriber_(context, SubscriberOptions{options_.subscriber_hwm}) {
  if (options_.endpoints.empty()) throw std::invalid_argument("monitor: no --from endpoint");
  if (!options_.state_endpoints.empty() && options_.state_endpoints.size() != options_.endpoints.size())
    throw std::invalid_argument("monitor: give one --from-state per --from (or none)");
  subscriber_.subscribe("");
  for (std::size_t i = 0; i < options_.endpoints.size(); ++i) {
    subscriber_.connect(options_.endpoints[i]);
    std::string state = options_.state_endpoints.empty() ? "" : options_.state_endpoints[i];
    if (state.empty()) {
      try {
        state = Endpoint::withPortOffset(Endpoint::normalise(options_.endpoints[i]), 1);
      } catch (const std::invalid_argument&) {
        state.assign(1, '-');  // no neighbouring port to guess: live messages only
      }
    }
    state_endpoints_.push_back(state == "-" ? state : Endpoint::normalise(state));
  }
}

BusReader::~BusReader() { stop(); }

void BusReader::start() { thread_ = std::thread([this] { run(); }); }

void BusReader::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

BusCounters BusReader::counters() const {
  std::lock_guard lock(counters_mutex_);
  BusCounters c = counters_;
  return c;
}

void BusReader::fetchSnapshots() {
  last_snapshot_ns_ = MonotonicClock::nowNs();
  StateClient client(context_);
  std::vector<Envelope> entries;
  for (const auto& endpoint : state_endpoints_) {
    if (endpoint == "-") continue;
    entries.clear();
    const auto status = client.fetch(endpoint, "", options_.snapshot_timeout_ms, entries);
    // SessionInfo first, so the labels are known before the first frame is applied.
    std::stable_partition(entries.begin(), entries.end(), [](const Envelope& e) { return e.topic.kind == TopicKind::Session; });
    const std::int64_t now = MonotonicClock::nowNs();
    {
      std::lock_guard lock(board_mutex_);
      for (const auto& e : entries) board_.apply(e, now);
    }
    for (const auto& e : entries) known_.insert(e.topic.session);
    std::lock_guard lock(counters_mutex_);
    if (status == SnapshotStatus::Ok) {
      ++counters_.snapshots;
      counters_.snapshot_entries += entries.size();
    } else {
      ++counters_.snapshot_failures;
      counters_.last_error = client.lastError();
    }
  }
}

void BusReader::run() {
  fetchSnapshots();
  Envelope envelope;
  bool want_snapshot = false;
  while (!stop_) {
    const auto status = subscriber_.receive(envelope, 100);
    if (status == ReceiveStatus::Message) {
      const std::int64_t now = MonotonicClock::nowNs();
      {
        std::lock_guard lock(board_mutex_);
        board_.apply(envelope, now);
      }
      // A session not seen yet, or a publisher run not seen yet: its state endpoint has what was
      // published before we joined (the session's labels above all).
      if (!known_.contains(envelope.topic.session)) {
        known_.insert(envelope.topic.session);
        want_snapshot = true;
      }
      std::uint64_t epoch = 0;
      if (auto* f = std::get_if<proto::MarkerFrame>(&envelope.message)) epoch = f->epoch();
      else if (auto* p = std::get_if<proto::PhaseState>(&envelope.message)) epoch = p->epoch();
      if (epoch && epochs_.size() < 100000 && epochs_.insert(std::to_string(epoch)).second && epochs_.size() > 1) want_snapshot = true;
    }
    if (want_snapshot && MonotonicClock::nowNs() - last_snapshot_ns_ > static_cast<std::int64_t>(options_.snapshot_retry_s * 1e9)) {
      want_snapshot = false;
      fetchSnapshots();
    }
    std::lock_guard lock(counters_mutex_);
    const auto& c = subscriber_.counters();
    counters_.decoded = c.decoded;
    counters_.garbage = c.garbage;
    counters_.wrong_schema = c.wrong_schema;
    if (!subscriber_.lastError().empty()) counters_.last_error = subscriber_.lastError();
  }
}

}  // namespace aspace::monitor
