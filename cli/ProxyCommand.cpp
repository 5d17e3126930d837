// `aspace proxy --from EP... --publish EP [--state EP]`: where many captures and online stages
// meet at one address (stream::BusProxy): everything the upstreams publish, forwarded to every
// downstream subscriber by its subscriptions, with one state endpoint holding the state of all.
// Stops cleanly on SIGINT / SIGTERM and prints its counters (proxy-stats JSON).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "CurveOptions.h"
#include "aspace/stream/BusProxy.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::cli {
namespace {

struct ProxyCommandOptions {
  stream::BusProxyOptions proxy;
  double seconds = 0;
  bool quiet = false;
  CurveOptions curve;
};

int runProxy(ProxyCommandOptions& o) {
  stream::ShutdownSignal::install();
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, o.quiet ? nullptr : &std::cerr);
  stream::BusProxy proxy(context, o.proxy);
  if (!o.quiet) {
    std::cerr << "proxy: from";
    for (const auto& e : o.proxy.upstreams) std::cerr << " " << e;
    const auto c = proxy.counters();
    std::cerr << " (" << c.snapshot_entries << " state topics from " << c.snapshot_fetches - c.snapshot_failures << " of "
              << c.snapshot_fetches << " state endpoints), publishing on " << proxy.describe() << "\n";
  }
  const std::int64_t start = stream::MonotonicClock::nowNs();
  while (!stream::ShutdownSignal::requested()) {
    proxy.poll(100);
    if (o.seconds > 0 && stream::MonotonicClock::nowNs() - start > static_cast<std::int64_t>(o.seconds * 1e9)) break;
  }
  const auto c = proxy.counters();
  const auto& w = proxy.wireCounters();
  auto& publisher = proxy.downstream().publisher();
  if (stream::ShutdownSignal::requested()) publisher.socket().set(zmq::sockopt::linger, 100);
  const auto& p = publisher.counters();
  const nlohmann::json stats = {{"type", "proxy-stats"},
                                {"stopped_by_signal", stream::ShutdownSignal::requested()},
                                {"received", w.decoded},
                                {"forwarded", c.forwarded},
                                {"send_failures", c.send_failures},
                                {"garbage", w.garbage},
                                {"wrong_schema", w.wrong_schema},
                                {"upstream_gaps", c.upstream_gaps},
                                {"upstream_lost", c.upstream_lost},
                                {"upstream_disconnects", proxy.upstreamDisconnects()},
                                {"snapshot_fetches", c.snapshot_fetches},
                                {"snapshot_failures", c.snapshot_failures},
                                {"snapshot_entries", c.snapshot_entries},
                                {"sessions", proxy.sessions()},
                                {"sessions_expired", c.sessions_expired},
                                {"snapshots_served", proxy.downstream().stateServer()
                                                         ? proxy.downstream().stateServer()->counters().snapshots
                                                         : 0},
                                {"subscriptions", p.distinct_subscriptions},
                                {"peer_drops", p.peer_drops},
                                {"peers_cut", p.peers_cut},
                                {"handshakes_failed", p.handshakes_failed},
                                {"curve_admitted", stream::TransportSecurity::admitted()},
                                {"curve_refused", stream::TransportSecurity::refused()}};
  if (!o.quiet) std::cerr << "proxy: " << stats.dump() << "\n";
  return 0;
}

std::function<int()> configureProxy(CLI::App& sub) {
  auto o = std::make_shared<ProxyCommandOptions>();
  sub.add_option("--from", o->proxy.upstreams, "Publishers to take everything from (captures, online stages)")
      ->required()
      ->expected(1, -1)
      ->check(endpointCheck());
  sub.add_option("--from-state", o->proxy.upstream_states,
                 "Their state endpoints, one per --from (default: each port + 1; '-': none)")
      ->expected(1, -1);
  sub.add_option("--publish", o->proxy.publish, "Endpoint to bind for every downstream subscriber")
      ->required()
      ->check(endpointCheck());
  sub.add_option("--state", o->proxy.state, "State endpoint to bind (default: publish port + 1; '-': none)");
  sub.add_option("--hwm", o->proxy.hwm, "High-water mark, messages per peer (both sides)")
      ->default_val(o->proxy.hwm)
      ->check(CLI::Range(1, 10000000));
  sub.add_option("--session-idle", o->proxy.session_idle_s,
                 "Forget a session (its cached state and sequence accounting) after S seconds without a message; 0: never")
      ->default_val(o->proxy.session_idle_s)
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--seconds", o->seconds, "Stop after S seconds (default: until SIGINT/SIGTERM)");
  sub.add_flag("--quiet", o->quiet, "No status lines on stderr");
  addCurveOptions(sub, o->curve, true, true);
  return [o] {
    if (!o->proxy.upstream_states.empty() && o->proxy.upstream_states.size() != o->proxy.upstreams.size())
      throw UsageError("--from-state given " + std::to_string(o->proxy.upstream_states.size()) + " times for " +
                       std::to_string(o->proxy.upstreams.size()) + " --from; give one per --from or none");
    return runProxy(*o);
  };
}

}  // namespace

ASPACE_REGISTER_COMMAND(proxy, "proxy",
                        "Meeting point of many captures and online stages: forward everything, one state endpoint",
                        configureProxy);

}  // namespace aspace::cli
