#include "aspace/monitor/MonitorServer.h"

#include <httplib.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "aspace/model/ModelFile.h"
#include "aspace/monitor/HttpAddress.h"
#include "aspace/monitor/ModelView.h"
#include "aspace/monitor/UpdateHub.h"
#include "aspace/monitor/WebAssets.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Topic.h"

namespace aspace::monitor {

using nlohmann::json;
using stream::MonotonicClock;

namespace {

double wallMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool isLoopbackHost(const std::string& host) {
  return host.starts_with("127.") || host == "localhost" || host == "::1";
}

// The token a request carries: Authorization: Bearer, ?token=, or the cookie set by the latter.
std::string tokenOf(const httplib::Request& req) {
  if (const std::string auth = req.get_header_value("Authorization"); auth.starts_with("Bearer ")) return auth.substr(7);
  if (req.has_param("token")) return req.get_param_value("token");
  const std::string cookies = req.get_header_value("Cookie");
  for (std::size_t at = cookies.find("aspace_token="); at != std::string::npos; at = cookies.find("aspace_token=", at + 1)) {
    if (at > 0 && cookies[at - 1] != ' ' && cookies[at - 1] != ';') continue;
    const std::size_t start = at + 13, end = cookies.find(';', start);
    return cookies.substr(start, end == std::string::npos ? std::string::npos : end - start);
  }
  return {};
}

// Compared in time independent of where they differ: the token is a password.
bool sameToken(const std::string& given, const std::string& expected) {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < expected.size(); ++i) diff |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : 0));
  return diff == 0;
}

std::string peer(const httplib::Request& req) { return req.remote_addr + ":" + std::to_string(req.remote_port); }

/// The sessions of a watch message, or an error saying what is wrong with it.
std::string parseWatch(const std::string& body, int max_watch, std::uint64_t& client, std::vector<std::string>& sessions) {
  const json j = json::parse(body, nullptr, false);
  if (j.is_discarded()) return "not JSON";
  if (!j.is_object()) return "expected an object {\"client\": ID, \"sessions\": [...]}";
  if (!j.contains("client") || !j["client"].is_number_unsigned()) return "\"client\" must be the id from the hello event";
  if (!j.contains("sessions") || !j["sessions"].is_array()) return "\"sessions\" must be an array of session names";
  if (static_cast<int>(j["sessions"].size()) > max_watch)
    return "more than " + std::to_string(max_watch) + " sessions in \"sessions\"";
  client = j["client"].get<std::uint64_t>();
  for (const auto& s : j["sessions"]) {
    if (!s.is_string() || !stream::Topic::isValidSession(s.get<std::string>()))
      return "\"sessions\" holds something that is not a session name (1-64 of A-Z a-z 0-9 . _ -)";
    sessions.push_back(s.get<std::string>());
  }
  return "";
}

}  // namespace

struct MonitorServer::Impl {
  MonitorOptions options;
  HttpAddress address;
  std::string model_json;
  std::string body_json;
  zmq::context_t context{1};
  std::mutex board_mutex;
  SessionBoard board;
  std::unique_ptr<BusReader> bus;
  UpdateHub hub;
  httplib::Server http;
  int bound_port = 0;
  std::thread http_thread, tick_thread;
  std::atomic<bool> stopping{false};
  bool started = false;
  double started_ms = wallMs();
  // HTTP counters (any handler thread).
  std::atomic<std::uint64_t> requests{0}, not_found{0}, unauthorised{0};
  // Tick thread: how long it held the board's lock (the longest the bus thread can wait).
  std::atomic<std::int64_t> tick_hold_max_us{0}, tick_hold_last_us{0};
  std::atomic<std::uint64_t> ticks{0};

  explicit Impl(MonitorOptions o)
      : options(std::move(o)), address(HttpAddress::parse(options.http)), board(options.limits),
        hub(options.max_clients) {
    if (!isLoopbackHost(address.host) && options.http_token.empty() && !options.http_insecure)
      throw std::runtime_error("monitor: refusing to serve " + address.host + ":" + std::to_string(address.port) +
                               " off loopback without a token: anyone on the network could watch every walker (give "
                               "--http-token FILE, or --insecure)");
    if (!options.model.empty()) {
      const auto model = model::ModelFile::load(options.model);
      model_json = ModelView::json(model, options.model);
    } else {
      model_json = ModelView::none();
    }
    body_json = ModelView::body();
    bus = std::make_unique<BusReader>(context, options.bus, board, board_mutex);
    routes();
    const int buffer = options.send_buffer_bytes;
    http.set_socket_options([buffer](socket_t sock) {
      int yes = 1;
      ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      // Inherited by accepted connections: what one browser may hold unread in the kernel.
      if (buffer > 0) ::setsockopt(sock, SOL_SOCKET, SO_SNDBUF, &buffer, sizeof buffer);
    });
    const int threads = options.max_clients + 8;  // every open page holds one; the rest serve requests
    http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
    http.set_keep_alive_timeout(2);
    http.set_read_timeout(5, 0);
    http.set_write_timeout(options.write_timeout_ms / 1000, (options.write_timeout_ms % 1000) * 1000);
    http.set_tcp_nodelay(true);
    bound_port = address.port == 0 ? http.bind_to_any_port(address.host) : (http.bind_to_port(address.host, address.port) ? address.port : -1);
    if (bound_port <= 0)
      throw std::runtime_error("monitor: cannot listen on " + address.host + ":" + std::to_string(address.port) +
                               " (address in use, or not an address of this machine)");
  }

  std::string statsJson() const {
    const BusCounters b = bus->counters();
    const HubCounters h = hub.counters();
    BoardCounters c;
    std::size_t sessions = 0;
    {
      std::lock_guard lock(const_cast<std::mutex&>(board_mutex));
      c = board.counters();
      sessions = board.size();
    }
    json j = {
        {"bus", {{"decoded", b.decoded}, {"garbage", b.garbage}, {"wrong_schema", b.wrong_schema}, {"snapshots", b.snapshots},
                 {"snapshot_failures", b.snapshot_failures}, {"snapshot_entries", b.snapshot_entries}, {"gaps", c.gaps},
                 {"lost", c.lost}, {"stale", c.stale}, {"suspect", c.suspect}, {"rival", c.rival},
                 {"sessions_refused", c.sessions_refused}, {"restarts", c.restarts}, {"events", c.events},
                 {"last_error", b.last_error}}},
        {"sessions", sessions},
        {"clients", {{"connected", h.connected}, {"accepted", h.accepted}, {"rejected", h.rejected}, {"closed", h.closed},
                     {"dropped_stalled", h.dropped_stalled}, {"updates", h.updates}, {"coalesced", h.coalesced},
                     {"events_dropped", h.events_dropped}, {"trail_dropped", h.trail_dropped},
                     {"watch_requests", h.watch_requests}, {"bad_messages", h.bad_messages}}},
        {"http", {{"requests", requests.load()}, {"not_found", not_found.load()}, {"unauthorised", unauthorised.load()}}},
        {"ticks", ticks.load()},
        {"tick_hold_us", {{"last", tick_hold_last_us.load()}, {"max", tick_hold_max_us.load()}}},
        {"started_ms", static_cast<std::int64_t>(started_ms)}};
    return j.dump();
  }

  void serveAsset(httplib::Response& res, const char* text, const char* type) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(text, type);
  }

  void routes() {
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      ++requests;
      if (options.log_requests) std::cerr << "monitor: " << req.method << " " << req.path << " from " << peer(req) << "\n";
      if (!options.http_token.empty()) {
        const std::string given = tokenOf(req);
        if (!sameToken(given, options.http_token)) {
          ++unauthorised;
          res.status = 401;
          res.set_header("WWW-Authenticate", "Bearer");
          res.set_content("401: this monitor needs its token (?token=... once, or Authorization: Bearer ...)\n",
                          "text/plain");
          return httplib::Server::HandlerResponse::Handled;
        }
        if (req.has_param("token"))  // the page's own requests (EventSource cannot set headers) carry the cookie
          res.set_header("Set-Cookie", "aspace_token=" + options.http_token + "; HttpOnly; SameSite=Strict; Path=/");
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    http.Get("/", [this](const httplib::Request&, httplib::Response& res) { serveAsset(res, indexHtml(), "text/html; charset=utf-8"); });
    http.Get("/monitor.js", [this](const httplib::Request&, httplib::Response& res) { serveAsset(res, monitorJs(), "text/javascript; charset=utf-8"); });
    http.Get("/monitor.css", [this](const httplib::Request&, httplib::Response& res) { serveAsset(res, monitorCss(), "text/css; charset=utf-8"); });
    http.Get("/chart.umd.min.js", [this](const httplib::Request&, httplib::Response& res) { serveAsset(res, chartJs(), "text/javascript; charset=utf-8"); });
    http.Get("/api/stats", [this](const httplib::Request&, httplib::Response& res) { res.set_content(statsJson(), "application/json"); });
    http.Get("/api/model", [this](const httplib::Request&, httplib::Response& res) { res.set_content(model_json, "application/json"); });
    http.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
      // Every session's overview row as of the last tick (for scripts; the page uses /events).
      std::string out = "{\"rows\":[";
      if (auto snap = hub.latest()) {
        bool first = true;
        for (const auto& s : snap->sessions) {
          if (!s.row) continue;
          if (!first) out += ',';
          first = false;
          out += *s.row;
        }
      }
      out += "],\"stats\":" + statsJson() + "}";
      res.set_content(out, "application/json");
    });
    http.Post("/api/watch", [this](const httplib::Request& req, httplib::Response& res) {
      std::uint64_t client = 0;
      std::vector<std::string> sessions;
      const std::string error = parseWatch(req.body, hub.maxWatch(), client, sessions);
      if (!error.empty()) {
        // A malformed client message: logged, counted, and its connection closed; nothing else changes.
        hub.countBadMessage();
        std::cerr << "monitor: bad client message from " << peer(req) << " on /api/watch: " << error << " (connection closed)\n";
        res.status = 400;
        res.set_header("Connection", "close");
        res.set_content(json{{"error", error}}.dump(), "application/json");
        return;
      }
      if (!hub.setWatch(client, std::move(sessions))) {
        res.status = 404;
        res.set_content(R"({"error":"no open event stream with this client id"})", "application/json");
        return;
      }
      res.set_content(R"({"ok":true})", "application/json");
    });
    http.Get("/events", [this](const httplib::Request& req, httplib::Response& res) { events(req, res); });
    http.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (res.status == 404) {
        ++not_found;
        res.set_content("404 not found: " + req.path + "\n", "text/plain");
      }
    });
  }

  void events(const httplib::Request& req, httplib::Response& res) {
    auto client = hub.open();
    if (!client) {
      res.status = 503;
      res.set_content("too many monitor pages open (at most " + std::to_string(options.max_clients) + ")\n", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    const std::string who = peer(req);
    struct StreamState {
      bool hello_pending = true;
      std::int64_t last_write_ns = MonotonicClock::nowNs();
      std::string body, frame;  // kept: their capacity is reused by every update of this page
    };
    auto state = std::make_shared<StreamState>();
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, client, state, who](std::size_t, httplib::DataSink& sink) {
          if (stopping) return false;
          std::string& frame = state->frame;
          std::string& body = state->body;
          frame.clear();
          if (state->hello_pending) {
            state->hello_pending = false;
            frame = "retry: 500\nevent: hello\ndata: {\"client\":" + std::to_string(client->id()) + ",\"model\":" + model_json +
                    ",\"body\":" + body_json + ",\"update_hz\":" + json(options.update_hz).dump() +
                    ",\"started_ms\":" + std::to_string(static_cast<std::int64_t>(started_ms)) + "}\n\n";
          } else {
            if (hub.next(*client, 250, body)) {
              char stamp[64];
              std::snprintf(stamp, sizeof stamp, "%.3f", wallMs());
              frame += "event: update\ndata: {\"server_ms\":";
              frame += stamp;
              frame += ',';
              frame += body;
              frame += "}\n\n";
            } else if (stopping) {
              return false;
            } else if (MonotonicClock::nowNs() - state->last_write_ns > 5'000'000'000) {
              frame = ": keep-alive\n\n";  // idle: lets a dead connection show itself
            } else {
              return true;
            }
          }
          const std::int64_t t0 = MonotonicClock::nowNs();
          if (!sink.write(frame.data(), frame.size())) {
            // Blocked for the whole write timeout: the browser stopped reading. Otherwise it went away.
            const bool stalled = MonotonicClock::nowNs() - t0 >= (options.write_timeout_ms - 50) * 1'000'000ll;
            hub.close(*client, stalled ? CloseReason::Stalled : CloseReason::Closed);
            if (stalled) std::cerr << "monitor: dropped " << who << ": it read nothing for " << options.write_timeout_ms << " ms\n";
            return false;
          }
          state->last_write_ns = MonotonicClock::nowNs();
          return true;
        },
        [this, client](bool) { hub.close(*client, CloseReason::Closed); });
  }

  void tickLoop() {
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / options.update_hz));
    auto due = std::chrono::steady_clock::now();
    while (!stopping) {
      due += period;
      std::this_thread::sleep_until(due);
      if (std::chrono::steady_clock::now() - due > 10 * period) due = std::chrono::steady_clock::now();  // overslept: no burst
      const auto watched = hub.watched();
      auto stats = std::make_shared<const std::string>(statsJson());
      std::shared_ptr<const BoardSnapshot> snapshot;
      const std::int64_t t0 = MonotonicClock::nowNs();
      {
        std::lock_guard lock(board_mutex);
        snapshot = board.snapshot(MonotonicClock::nowNs(), watched, std::move(stats));
      }
      const std::int64_t held = (MonotonicClock::nowNs() - t0) / 1000;
      tick_hold_last_us = held;
      if (held > tick_hold_max_us) tick_hold_max_us = held;
      ++ticks;
      hub.publish(std::move(snapshot));
    }
  }
};

MonitorServer::MonitorServer(MonitorOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

MonitorServer::~MonitorServer() { stop(); }

void MonitorServer::start() {
  if (impl_->started) return;
  impl_->started = true;
  impl_->bus->start();
  impl_->tick_thread = std::thread([this] { impl_->tickLoop(); });
  impl_->http_thread = std::thread([this] { impl_->http.listen_after_bind(); });
}

void MonitorServer::stop() {
  if (!impl_ || impl_->stopping.exchange(true)) return;
  impl_->hub.stop();
  impl_->http.stop();
  if (impl_->http_thread.joinable()) impl_->http_thread.join();
  if (impl_->tick_thread.joinable()) impl_->tick_thread.join();
  impl_->bus->stop();
}

std::string MonitorServer::url() const {
  const std::string& host = impl_->address.host;
  const bool v6 = host.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(impl_->bound_port) + "/";
}

int MonitorServer::port() const { return impl_->bound_port; }

std::string MonitorServer::statsJson() const { return impl_->statsJson(); }

}  // namespace aspace::monitor
