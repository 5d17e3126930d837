// `aspace monitor --from EP... [--model M] [--http ADDR:PORT]`: the live monitor. Subscribes to the
// publishers (the online stage for phase and events, the capture for frames) and serves the page
// on loopback by default; prints its URL, and on exit one stats line on stderr. docs/monitor.md.
#include <signal.h>

#include <iostream>
#include <memory>
#include <thread>

#include "Command.h"
#include "aspace/monitor/MonitorServer.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::cli {

namespace {

using namespace aspace::monitor;

struct MonitorCommandOptions {
  MonitorOptions monitor;
  double seconds = 0;
  bool quiet = false;
};

int runMonitor(MonitorCommandOptions& o) {
  stream::ShutdownSignal::install();
  ::signal(SIGPIPE, SIG_IGN);  // a browser that goes away mid-write is an error return, not a signal
  if (o.monitor.update_hz <= 0 || o.monitor.update_hz > 240) throw UsageError("--update-hz: expected 0 < Hz <= 240");
  MonitorServer server(o.monitor);
  server.start();
  std::cout << "monitor: " << server.url() << "\n" << std::flush;
  if (!o.quiet) {
    std::cerr << "monitor: serving " << server.url() << " from";
    for (const auto& e : o.monitor.bus.endpoints) std::cerr << " " << e;
    std::cerr << (o.monitor.model.empty() ? " (no model: no key-frames or manifold)" : ", model " + o.monitor.model) << "\n";
  }
  const std::int64_t end = o.seconds > 0 ? stream::MonotonicClock::nowNs() + static_cast<std::int64_t>(o.seconds * 1e9) : INT64_MAX;
  while (!stream::ShutdownSignal::requested() && stream::MonotonicClock::nowNs() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server.stop();
  std::cerr << "{\"type\":\"monitor-stats\",\"stats\":" << server.statsJson() << "}\n";
  return 0;
}

std::function<int()> configureMonitor(CLI::App& sub) {
  auto o = std::make_shared<MonitorCommandOptions>();
  auto& m = o->monitor;
  sub.add_option("--from", m.bus.endpoints, "Publishers to subscribe to (online stage, capture): PORT, tcp://HOST:PORT, ipc://PATH")
      ->required()->expected(1, -1)->check(endpointCheck());
  sub.add_option("--from-state", m.bus.state_endpoints, "Their state endpoints, one per --from (default: port + 1; '-': none)")
      ->expected(1, -1);
  sub.add_option("--model", m.model, "Model file: key-frames, mean manifold and limbs for the session view");
  sub.add_option("--http", m.http, "Address to serve the page on: PORT (loopback), HOST:PORT; port 0 = any free port")
      ->default_val("127.0.0.1:8090")->check(httpAddressCheck());
  sub.add_option("--update-hz", m.update_hz, "Updates per second to each page, at most")->default_val(30.0);
  sub.add_option("--max-clients", m.max_clients, "Pages open at once (more get 503)")->default_val(16)->check(CLI::Range(1, 256));
  sub.add_option("--write-timeout-ms", m.write_timeout_ms, "Drop a page that reads nothing for this long")
      ->default_val(2000)->check(CLI::Range(100, 60000));
  sub.add_option("--seconds", o->seconds, "Stop after S seconds (default: until SIGINT/SIGTERM)");
  sub.add_flag("--log-requests", m.log_requests, "One stderr line per HTTP request");
  sub.add_flag("--quiet", o->quiet, "No start-up line on stderr");
  return [o] { return runMonitor(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(monitor, "monitor", "Live monitor: a web page of every session on the bus", configureMonitor);

}  // namespace aspace::cli
