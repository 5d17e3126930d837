// `aspace monitor --from EP... [--model M] [--http ADDR:PORT]`: the live monitor. Subscribes to the
// publishers (the online stage for phase and events, the capture for frames) and serves the page
// on loopback by default; prints its URL, and on exit one stats line on stderr. docs/monitor.md.
#include <signal.h>

#include <cctype>

#include <iostream>
#include <memory>
#include <thread>

#include "Command.h"
#include "CurveOptions.h"
#include "aspace/base/RegularFile.h"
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
  CurveOptions curve;
  std::string http_token_file;
};

constexpr std::size_t kMaxTokenFileBytes = 4096;  // a token is one short line; anything larger is not one
constexpr std::size_t kMinTokenChars = 16;

// The --http-token file: one line of at least 16 characters usable in a cookie and a URL.
std::string readHttpToken(const std::string& path) {
  std::string token = base::RegularFile::read(path, kMaxTokenFileBytes, "HTTP token file");
  while (!token.empty() && (token.back() == '\n' || token.back() == '\r' || token.back() == ' ')) token.pop_back();
  if (token.size() < kMinTokenChars) throw base::FileError(path, "token shorter than 16 characters (e.g. openssl rand -hex 16 > FILE)");
  for (char c : token)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' || c == '~'))
      throw base::FileError(path, "token characters must be A-Z a-z 0-9 - _ . ~ (it travels in URLs and cookies)");
  return token;
}

int runMonitor(MonitorCommandOptions& o) {
  stream::ShutdownSignal::install();
  ::signal(SIGPIPE, SIG_IGN);  // a browser that goes away mid-write is an error return, not a signal
  if (o.monitor.update_hz <= 0 || o.monitor.update_hz > 240) throw UsageError("--update-hz: expected 0 < Hz <= 240");
  // The monitor only connects on the bus: its key pair, if any, is its client identity.
  const auto security = applyCurveOptions(nullptr, o.curve, o.quiet ? nullptr : &std::cerr);
  if (!o.http_token_file.empty()) o.monitor.http_token = readHttpToken(o.http_token_file);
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
  addCurveOptions(sub, o->curve, false, true);
  sub.add_option("--http-token", o->http_token_file,
                 "File holding a token every HTTP request must carry (needed to serve off loopback)");
  sub.add_flag("--insecure", m.http_insecure, "Serve the page off loopback without a token");
  return [o] { return runMonitor(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(monitor, "monitor", "Live monitor: a web page of every session on the bus", configureMonitor);

}  // namespace aspace::cli
