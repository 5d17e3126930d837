#pragma once
// aspace::monitor — the live monitor: a small HTTP server that subscribes to the bus (session/,
// frames/, phase/ and events/ topics of every --from publisher, and their state endpoints for late
// join) and serves one self-contained page (monitor/web/, embedded with Chart.js) that shows every
// session at a glance and a detailed panel per session. Updates go to the browser as Server-Sent
// Events (cpp-httplib); a slow browser is coalesced to the latest state and never slows the bus.
// May use: stream (subscriber, state client, codec), model (the model file), analysis (marker sets,
// body model, up axis), cpp-httplib, nlohmann-json. Nothing but cli depends on it. docs/monitor.md.
//
// MonitorServer: three threads besides cpp-httplib's pool. The bus thread (BusReader) applies each
// message to the SessionBoard; the tick thread, update_hz times a second, takes a BoardSnapshot of
// it for the sessions somebody watches and hands it to the UpdateHub; each browser connection's
// thread composes and writes its own update from the latest snapshot. The board's lock is held by
// the bus thread per message and by the tick thread while it rebuilds what changed; no browser
// connection ever takes it.
#include <cstdint>
#include <memory>
#include <string>

#include "aspace/monitor/BusReader.h"
#include "aspace/monitor/SessionBoard.h"

namespace aspace::monitor {

struct MonitorOptions {
  BusReaderOptions bus;
  std::string http = "127.0.0.1:8090";  ///< HttpAddress text; port 0: any free port
  std::string model;                    ///< model file for key-frames and the mean manifold; "" = none
  double update_hz = 30;                ///< snapshots (and so updates per browser) per second, at most
  int max_clients = 16;                 ///< browser connections (pages) at once; more get 503
  int write_timeout_ms = 2000;          ///< a browser that takes no bytes this long is dropped
  int send_buffer_bytes = 256 * 1024;   ///< SO_SNDBUF of each connection: what one may hold unread
  BoardLimits limits;
  bool log_requests = false;
  /// Off loopback, every request (the page, the API, the event stream) must carry this token: an
  /// `Authorization: Bearer TOKEN` header, a `token=TOKEN` query parameter (which sets an HttpOnly
  /// cookie, so the page's own requests carry it), or that cookie. Empty: loopback only, unless
  /// http_insecure. docs/monitor.md, "Off loopback".
  std::string http_token;
  bool http_insecure = false;  ///< serve off loopback without a token
};

class MonitorServer {
 public:
  /// Loads the model, binds the HTTP address and connects to the bus. Throws std::runtime_error
  /// (model::ModelFileError for the model) naming what cannot be used.
  explicit MonitorServer(MonitorOptions options);
  ~MonitorServer();
  MonitorServer(const MonitorServer&) = delete;
  MonitorServer& operator=(const MonitorServer&) = delete;

  /// Starts the bus, tick and HTTP threads.
  void start();
  /// Stops them (idempotent): open pages see the stream end and reconnect to the next server.
  void stop();

  /// "http://127.0.0.1:PORT/"
  std::string url() const;
  int port() const;
  /// Every counter (bus, board, browser connections, HTTP) as one JSON object.
  std::string statsJson() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aspace::monitor
