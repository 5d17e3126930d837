// `aspace listen ENDPOINT`: prints what a publisher sends. It first asks the state endpoint for a
// snapshot (Clone pattern) so the current state of every session shows at once, then prints live
// messages, skipping any not newer than the snapshot. With --json: one object per line on stdout,
// and a final {"type":"stats"} line on stderr with what was received, skipped and lost.
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "CurveOptions.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StateClient.h"
#include "aspace/stream/Subscriber.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::cli {
namespace {

using namespace aspace::stream;
using nlohmann::json;

struct ListenOptions {
  std::string endpoint;
  std::string session;
  std::string state;
  bool no_state = false;
  bool events_only = false;
  bool json_lines = false;
  std::uint64_t count = 0;
  double timeout_s = 0.0;
  int snapshot_timeout_ms = 500;
  CurveOptions curve;
};

json latencyJson(const proto::LatencyRecord& l) {
  return {{"capture_ns", l.capture_ns()}, {"received_ns", l.received_ns()},
          {"computed_ns", l.computed_ns()}, {"published_ns", l.published_ns()},
          {"arrived_ns", l.arrived_ns()}};
}

json toJson(const WireMessage& message, std::int64_t now_ns) {
  json j;
  if (auto* info = std::get_if<proto::SessionInfo>(&message)) {
    j = {{"type", "session"}, {"session", info->session()}, {"frame", nullptr}, {"phase", nullptr},
         {"stride", nullptr}, {"time_s", nullptr}, {"source", info->source_name()},
         {"labels", std::vector<std::string>(info->labels().begin(), info->labels().end())},
         {"rate_hz", info->rate_hz()}, {"units", info->units()}, {"up_axis", info->up_axis()},
         {"subject", info->subject()}, {"marker_set", info->marker_set()},
         {"marker_set_file", !info->marker_set_json().empty()},
         {"source_rate_hz", info->source_rate_hz()}, {"frame_count", info->frame_count()},
         {"looping", info->looping()}, {"epoch", info->epoch()}};
  } else if (auto* f = std::get_if<proto::MarkerFrame>(&message)) {
    int missing = 0;
    for (bool m : f->missing()) missing += m;
    j = {{"type", "frame"}, {"session", f->session()}, {"sequence", f->sequence()}, {"frame", f->frame()},
         {"pass", f->pass()}, {"source_frame", f->source_frame()}, {"phase", nullptr}, {"stride", nullptr},
         {"time_s", f->time_s()}, {"markers", f->missing_size()}, {"missing", missing},
         {"capture_ns", f->capture_ns()}, {"lag_us", (now_ns - f->capture_ns()) / 1000}};
  } else if (auto* p = std::get_if<proto::PhaseState>(&message)) {
    j = {{"type", "phase"}, {"session", p->session()}, {"sequence", p->sequence()}, {"frame", p->frame()},
         {"phase", p->phase()}, {"stride", p->stride()}, {"time_s", p->time_s()}, {"arc_length", p->arc_length()},
         {"phase_rate_hz", p->phase_rate_hz()}, {"cadence_steps_per_min", p->cadence_steps_per_min()},
         {"distance", p->distance()}, {"confidence", p->confidence()}, {"status", stream::trackingStatusName(p->status())},
         {"frames_lost", p->frames_lost()}, {"gaps", p->gaps()}, {"latency", latencyJson(p->latency())}};
  } else if (auto* e = std::get_if<proto::PhaseEvent>(&message)) {
    j = {{"session", e->session()}, {"sequence", e->sequence()}, {"frame", e->frame()}, {"phase", nullptr},
         {"stride", nullptr}, {"time_s", e->time_s()}, {"latency", latencyJson(e->latency())}};
    switch (e->kind_case()) {
      case proto::PhaseEvent::kKeyframe:
        j["type"] = "keyframe";
        j["keyframe"] = e->keyframe().index();
        j["time_s"] = e->keyframe().time_s();
        break;
      case proto::PhaseEvent::kStride:
        j["type"] = "stride";
        j["stride"] = e->stride().stride();
        j["duration_s"] = e->stride().duration_s();
        j["cadence_steps_per_min"] = e->stride().cadence_steps_per_min();
        j["start_time_s"] = e->stride().start_time_s();
        j["first_after_acquisition"] = e->stride().first_after_acquisition();
        break;
      case proto::PhaseEvent::kTracking:
        j["type"] = "tracking";
        j["from"] = stream::trackingStatusName(e->tracking().from());
        j["to"] = stream::trackingStatusName(e->tracking().to());
        j["reason"] = e->tracking().reason();
        break;
      case proto::PhaseEvent::kSummary: {
        j["type"] = "summary";
        j["stride"] = e->summary().stride();
        json limbs = json::object();
        for (const auto& l : e->summary().limbs()) limbs[l.limb()] = l.deviation();
        j["limbs"] = limbs;
        break;
      }
      case proto::PhaseEvent::kFoot:
        j["type"] = "foot";
        j["foot"] = e->foot().foot() == proto::FOOT_LEFT ? "left" : e->foot().foot() == proto::FOOT_RIGHT ? "right" : "unknown";
        j["kind"] = e->foot().kind() == proto::FOOT_OFF ? "off" : e->foot().kind() == proto::FOOT_STRIKE ? "strike" : "unknown";
        j["time_s"] = e->foot().time_s();
        break;
      default: j["type"] = "event"; break;
    }
  }
  return j;
}

// One human-readable line.
std::string toText(const json& j) {
  std::string line = j["type"].get<std::string>() + " " + j["session"].get<std::string>();
  for (const char* key : {"sequence", "frame", "time_s", "phase", "stride", "keyframe", "foot", "kind", "status", "missing",
                          "lag_us"}) {
    if (!j.contains(key) || j[key].is_null()) continue;
    line += std::string(" ") + key + "=" + j[key].dump();
  }
  if (j["type"] == "session")
    line += " labels=" + std::to_string(j["labels"].size()) + " rate_hz=" + j["rate_hz"].dump() + " source=" +
            j["source"].get<std::string>();
  return line;
}

bool listenSequenceOf(const WireMessage& m, std::uint64_t& epoch, std::uint64_t& seq) {
  if (auto* f = std::get_if<proto::MarkerFrame>(&m)) { epoch = f->epoch(); seq = f->sequence(); return true; }
  if (auto* p = std::get_if<proto::PhaseState>(&m)) { epoch = p->epoch(); seq = p->sequence(); return true; }
  if (auto* e = std::get_if<proto::PhaseEvent>(&m)) { epoch = e->epoch(); seq = e->sequence(); return true; }
  return false;
}

// Prints what is newer than what was shown, per topic; counts the rest.
class ListenPrinter {
 public:
  explicit ListenPrinter(const ListenOptions& o) : o_(o) {}

  void emit(const Envelope& envelope, bool from_snapshot) {
    std::uint64_t epoch = 0, seq = 0;
    std::uint64_t lost = 0;
    if (listenSequenceOf(envelope.message, epoch, seq)) {
      auto seen = sequences.observe(envelope.topic.str(), epoch, seq);
      if (seen.conflict)
        std::cerr << "listen: " << envelope.topic.str() << " has two publishers (runs " << epoch << " and "
                  << sequences.stats(envelope.topic.str())->rival_epoch << "): showing the first, counting the other\n";
      // Stale, an implausible number (suspect) or the second publisher's (rival): counted, not shown.
      if (seen.verdict == SequenceVerdict::Stale || seen.verdict == SequenceVerdict::Suspect ||
          seen.verdict == SequenceVerdict::Rival)
        return;
      lost = seen.lost;
    }
    json j = toJson(envelope.message, MonotonicClock::nowNs());
    if (from_snapshot) j["snapshot"] = true;
    if (lost > 0) j["lost_before"] = lost;
    if (o_.json_lines) std::cout << j.dump() << '\n';
    else std::cout << toText(j) << (from_snapshot ? " (snapshot)" : "") << (lost ? " lost_before=" + std::to_string(lost) : "") << '\n';
    std::cout.flush();
    ++printed;
  }
  bool done() const { return o_.count && printed >= o_.count; }

  SequenceTracker sequences;
  std::uint64_t printed = 0;

 private:
  const ListenOptions& o_;
};

void listenSubscribe(Subscriber& subscriber, const ListenOptions& o) {
  if (o.events_only) {
    subscriber.subscribe(Topic::prefix(TopicKind::Events, o.session));
  } else if (!o.session.empty()) {
    for (auto kind : {TopicKind::Session, TopicKind::Frames, TopicKind::Phase, TopicKind::Events})
      subscriber.subscribe(Topic::prefix(kind, o.session));
  } else {
    subscriber.subscribe("");
  }
  subscriber.connect(o.endpoint);
}

// The start-up snapshot (Clone pattern) from the state endpoint (--state, or the port after the
// publisher's). Returns its status name ("off" when none was asked for); counts its entries.
std::string listenSnapshot(zmq::context_t& context, const ListenOptions& o, ListenPrinter& printer,
                           std::uint64_t& entries) {
  if (o.no_state || o.events_only) return "off";
  std::string state_endpoint = o.state;
  if (state_endpoint.empty()) {
    try {
      state_endpoint = Endpoint::withPortOffset(o.endpoint, 1);
    } catch (const std::invalid_argument&) {
      return "off";  // no neighbouring port to guess: live messages only
    }
  }
  StateClient client(context);
  std::vector<Envelope> snapshot;
  const auto status = client.fetch(state_endpoint, o.session, o.snapshot_timeout_ms, snapshot);
  if (status != SnapshotStatus::Ok) std::cerr << "listen: " << client.lastError() << "\n";
  // SessionInfo first, so a reader knows the labels before the first frame.
  std::stable_partition(snapshot.begin(), snapshot.end(), [](const Envelope& e) { return e.topic.kind == TopicKind::Session; });
  for (const auto& envelope : snapshot) {
    if (printer.done()) break;
    ++entries;
    printer.emit(envelope, true);
  }
  return status == SnapshotStatus::Ok ? "ok" : status == SnapshotStatus::Timeout ? "timeout" : "bad_reply";
}

// Live messages until --count, the deadline (--timeout from the start, snapshot included) or a signal;
// true when the deadline ended it.
bool listenLive(Subscriber& subscriber, const ListenOptions& o, std::int64_t deadline_ns, ListenPrinter& printer) {
  Envelope envelope;
  while (!ShutdownSignal::requested() && !printer.done()) {
    const std::int64_t now = MonotonicClock::nowNs();
    if (now >= deadline_ns) return true;
    const int wait_ms = static_cast<int>(std::min<std::int64_t>((deadline_ns - now) / 1'000'000 + 1, 100));
    if (subscriber.receive(envelope, wait_ms) != ReceiveStatus::Message) continue;
    // ZeroMQ filters by prefix: "frames/a" also lets "frames/ab" through.
    if (o.session.empty() || envelope.topic.session == o.session) printer.emit(envelope, false);
  }
  return false;
}

int runListen(const ListenOptions& o) {
  ShutdownSignal::install();
  if (!o.session.empty() && !Topic::isValidSession(o.session))
    throw UsageError("--session '" + o.session + "': expected 1-64 characters of A-Z a-z 0-9 . _ -");
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, &std::cerr);
  Subscriber subscriber(context);
  listenSubscribe(subscriber, o);
  ListenPrinter printer(o);
  const std::int64_t start_ns = MonotonicClock::nowNs();
  const std::int64_t deadline_ns = o.timeout_s > 0 ? start_ns + std::int64_t(o.timeout_s * 1e9) : INT64_MAX;
  std::uint64_t snapshot_entries = 0;
  const std::string snapshot_status = listenSnapshot(context, o, printer, snapshot_entries);
  const bool timed_out = listenLive(subscriber, o, deadline_ns, printer);

  const auto total = printer.sequences.total();
  json stats = {{"type", "stats"}, {"printed", printer.printed}, {"decoded", subscriber.counters().decoded},
                {"garbage", subscriber.counters().garbage}, {"wrong_schema", subscriber.counters().wrong_schema},
                {"gaps", total.gaps}, {"lost", total.lost}, {"stale", total.stale}, {"restarts", total.restarts},
                {"suspect", total.suspect}, {"rival", total.rival},
                {"snapshot", snapshot_status}, {"snapshot_entries", snapshot_entries},
                {"timed_out", timed_out}, {"interrupted", ShutdownSignal::requested()}};
  if (!subscriber.lastError().empty()) stats["last_error"] = subscriber.lastError();
  std::cerr << (o.json_lines ? stats.dump() : "listen: " + stats.dump()) << "\n";
  // --count not reached before --timeout: tell scripts (exit 3); a signal or no --count is success.
  return (timed_out && o.count && printer.printed < o.count) ? 3 : 0;
}

std::function<int()> configureListen(CLI::App& sub) {
  auto o = std::make_shared<ListenOptions>();
  sub.add_option("endpoint", o->endpoint, "Publisher to connect to: PORT (loopback), tcp://HOST:PORT, ipc://PATH")
      ->required()
      ->check(endpointCheck());
  sub.add_option("--session", o->session, "Only this session");
  sub.add_flag("--events-only", o->events_only, "Only phase events (key-frames, strides, tracking)");
  sub.add_flag("--json", o->json_lines, "One JSON object per line");
  sub.add_option("--count", o->count, "Stop after N messages (0 = no limit)")->default_val(0);
  sub.add_option("--timeout", o->timeout_s, "Stop after S seconds (0 = no limit)")->default_val(0.0);
  sub.add_option("--state", o->state, "State endpoint for the start-up snapshot; default: endpoint port + 1");
  sub.add_flag("--no-state", o->no_state, "Do not ask for a snapshot");
  addCurveOptions(sub, o->curve, false, true);
  sub.add_option("--snapshot-timeout-ms", o->snapshot_timeout_ms, "How long to wait for the snapshot")->default_val(500);
  return [o] { return runListen(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(listen, "listen", "Print frames, phase and events published on an endpoint", configureListen);

}  // namespace aspace::cli
