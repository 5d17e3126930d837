#include "aspace/stream/BusProxy.h"

#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/StateClient.h"

namespace aspace::stream {

namespace {
std::string stateOf(const BusProxyOptions& o) {
  if (o.state == "-") return "";
  return o.state.empty() ? Endpoint::withPortOffset(o.publish, 1) : o.state;
}

template <class M>
void keepSequence(SequenceTracker& tracker, BusProxyCounters& c, std::string_view topic, const M& m) {
  const auto seen = tracker.observe(topic, m.epoch(), m.sequence());
  if (seen.verdict == SequenceVerdict::Gap) {
    ++c.upstream_gaps;
    c.upstream_lost += seen.lost;
  }
}
}  // namespace

BusProxy::BusProxy(zmq::context_t& context, BusProxyOptions options)
    : context_(context),
      options_(std::move(options)),
      upstream_(context, SubscriberOptions{options_.hwm}),
      downstream_(context, options_.publish, stateOf(options_), PublisherOptions{options_.hwm, 200}) {
  if (options_.upstream_states.empty())
    for (const auto& e : options_.upstreams) options_.upstream_states.push_back(Endpoint::withPortOffset(e, 1));
  upstream_.subscribe("");  // everything: every state topic is the proxy's to serve
  for (const auto& e : options_.upstreams) upstream_.connect(e);
  fetchUpstreamState();
}

void BusProxy::fetchUpstreamState() {
  if (!downstream_.stateServer()) return;
  StateClient client(context_);
  std::vector<Envelope> entries;
  std::string payload;
  for (const auto& e : options_.upstream_states) {
    if (e.empty() || e == "-") continue;
    ++counters_.snapshot_fetches;
    entries.clear();
    if (client.fetch(e, "", options_.snapshot_timeout_ms, entries) != SnapshotStatus::Ok) {
      ++counters_.snapshot_failures;
      continue;
    }
    for (const auto& entry : entries) {
      std::visit([&](const auto& m) { m.SerializeToString(&payload); }, entry.message);
      downstream_.keep(entry.topic.str(), payload);  // live messages newer than it replace it
      touch(entry.topic.session, MonotonicClock::nowNs());
      ++counters_.snapshot_entries;
    }
  }
}

int BusProxy::poll(int timeout_ms) {
  int forwarded = 0;
  // One wait for all three: upstream messages, subscription notices, snapshot requests.
  zmq::pollitem_t items[3] = {{upstream_.socket().handle(), 0, ZMQ_POLLIN, 0},
                              {downstream_.publisher().socket().handle(), 0, ZMQ_POLLIN, 0},
                              {nullptr, 0, ZMQ_POLLIN, 0}};
  int count = 2;
  if (auto* state = downstream_.stateServer()) items[count++].socket = state->socket().handle();
  try {
    zmq::poll(items, static_cast<std::size_t>(count), std::chrono::milliseconds(timeout_ms));
  } catch (const zmq::error_t&) {
    return 0;  // EINTR: the caller looks at ShutdownSignal
  }
  const std::int64_t now = MonotonicClock::nowNs();  // one reading a round is close enough for expiry
  // Up to 4096 messages a round, then snapshot requests and subscription notices get their turn.
  for (int n = 0; n < 4096; ++n) {
    if (upstream_.receive(envelope_, 0) != ReceiveStatus::Message) break;
    const std::string_view topic = upstream_.lastTopic(), payload = upstream_.lastPayload();
    touch(envelope_.topic.session, now);
    bool sent = false;
    if (std::holds_alternative<proto::PhaseEvent>(envelope_.message)) {
      keepSequence(sequences_, counters_, topic, std::get<proto::PhaseEvent>(envelope_.message));
      sent = downstream_.sendEvent(topic, payload);  // events are not state
    } else {
      if (const auto* f = std::get_if<proto::MarkerFrame>(&envelope_.message)) keepSequence(sequences_, counters_, topic, *f);
      else if (const auto* p = std::get_if<proto::PhaseState>(&envelope_.message)) keepSequence(sequences_, counters_, topic, *p);
      sent = downstream_.send(topic, payload);
    }
    if (sent) ++counters_.forwarded, ++forwarded;
    else ++counters_.send_failures;
  }
  downstream_.serve(0);
  if (upstream_.disconnects() != seen_disconnects_) {  // an upstream went and came back: take its state again
    seen_disconnects_ = upstream_.disconnects();
    fetchUpstreamState();
  }
  if (now >= next_sweep_ns_) expireIdle(now);
  return forwarded;
}

void BusProxy::touch(std::string_view session, std::int64_t now_ns) {
  const auto it = last_input_ns_.find(session);
  if (it != last_input_ns_.end()) it->second = now_ns;
  else last_input_ns_.emplace(std::string(session), now_ns);  // a new session: the one allocation
}

void BusProxy::expireIdle(std::int64_t now_ns) {
  next_sweep_ns_ = now_ns + 1'000'000'000;
  if (!(options_.session_idle_s > 0)) return;
  const auto idle_ns = static_cast<std::int64_t>(options_.session_idle_s * 1e9);
  for (auto it = last_input_ns_.begin(); it != last_input_ns_.end();) {
    if (now_ns - it->second <= idle_ns) {
      ++it;
      continue;
    }
    downstream_.cache().eraseSession(it->first);
    for (const auto kind : {TopicKind::Frames, TopicKind::Phase, TopicKind::Events, TopicKind::Session})
      sequences_.erase(Topic::build(kind, it->first));
    ++counters_.sessions_expired;
    it = last_input_ns_.erase(it);
  }
}

BusProxyCounters BusProxy::counters() const { return counters_; }

}  // namespace aspace::stream
