// MonitorServer against the real `aspace capture` process over TCP loopback, spoken to over real
// HTTP sockets: the page and its files are served, unknown paths are 404, a late-joining monitor
// knows every session's labels at once (state endpoint), a malformed client message closes only its
// own connection, and a browser that never reads is dropped after its bounded buffer while another
// page keeps getting updates and the bus keeps being read.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "aspace/monitor/MonitorServer.h"
#include "stream/ChildProcess.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::monitor::MonitorOptions;
using aspace::monitor::MonitorServer;
using aspace::test::ChildProcess;
using nlohmann::json;

namespace {

const std::string kBinary = ASPACE_BINARY;
const std::string kWalk = std::string(ASPACE_DATA_DIR) + "/amc/cmu/02_01.amc";

std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }

/// A plain TCP connection to the monitor.
class Connection {
 public:
  explicit Connection(int port, int receive_buffer = 0) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0) ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~Connection() { ::close(fd_); }
  bool connected() const { return connected_; }
  void send(const std::string& bytes) { ASSERT_EQ(::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size())); }
  /// Reads what arrives within timeout_ms (until `until` is seen, if given). closed(): the peer closed.
  std::string read(int timeout_ms, const std::string& until = "") {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buffer[65536];
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buffer, static_cast<std::size_t>(n));
      if (!until.empty() && out.find(until) != std::string::npos) break;
    }
    return out;
  }
  bool closed() const { return closed_; }

 private:
  int fd_ = -1;
  bool connected_ = false;
  bool closed_ = false;
};

std::string get(int port, const std::string& path, int* status = nullptr) {
  Connection c(port);
  c.send("GET " + path + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n\r\n");
  std::string reply = c.read(3000);
  if (status) *status = reply.size() > 12 ? std::stoi(reply.substr(9, 3)) : 0;
  const auto body = reply.find("\r\n\r\n");
  return body == std::string::npos ? "" : reply.substr(body + 4);
}

json stats(int port) { return json::parse(get(port, "/api/stats")); }

/// The client id of an event stream, from its hello event.
std::uint64_t helloClient(const std::string& stream) {
  const auto at = stream.find("event: hello\ndata: ");
  if (at == std::string::npos) return 0;
  const auto line = stream.substr(at + 19, stream.find('\n', at + 19) - at - 19);
  return json::parse(line)["client"].get<std::uint64_t>();
}

std::vector<std::string> captureArgs(int port, int sessions) {
  std::vector<std::string> argv{kBinary, "capture"};
  for (int k = 0; k < sessions; ++k) argv.push_back(kWalk);
  for (int k = 0; k < sessions; ++k) {
    argv.push_back("--session");
    argv.push_back("walk" + std::to_string(k));
  }
  for (const char* a : {"--loop", "--quiet", "--info-interval", "60", "--publish"}) argv.push_back(a);
  argv.push_back(ep(port));
  return argv;
}

MonitorOptions options(int capture_port) {
  MonitorOptions o;
  o.bus.endpoints = {ep(capture_port)};
  o.http = "127.0.0.1:0";
  return o;
}

bool waitFor(const std::function<bool()>& condition, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

}  // namespace

TEST(MonitorServer, ServesThePageKnowsLateSessionsAtOnceAndRefusesUnknownPaths) {
  const int cap = aspace::test::freePortPair();
  // SessionInfo only every 60 s: the labels can only come from the capture's state endpoint.
  ChildProcess capture("capture", captureArgs(cap, 2));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  MonitorServer server(options(cap));
  server.start();
  const int port = server.port();
  ASSERT_GT(port, 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(port) + "/");
  int status = 0;
  EXPECT_NE(get(port, "/", &status).find("<title>aspace monitor</title>"), std::string::npos);
  EXPECT_EQ(status, 200);
  EXPECT_NE(get(port, "/monitor.js", &status).find("EventSource"), std::string::npos);
  EXPECT_EQ(status, 200);
  EXPECT_NE(get(port, "/chart.umd.min.js", &status).find("Chart"), std::string::npos);
  EXPECT_NE(get(port, "/monitor.css", &status).find(".panel"), std::string::npos);
  EXPECT_NE(get(port, "/no/such/page", &status).find("404 not found: /no/such/page"), std::string::npos);
  EXPECT_EQ(status, 404);
  get(port, "/favicon.ico", &status);
  EXPECT_EQ(status, 404);
  EXPECT_EQ(stats(port)["http"]["not_found"], 2);
  EXPECT_EQ(json::parse(get(port, "/api/model"))["loaded"], false);

  json rows;
  ASSERT_TRUE(waitFor([&] {
    rows = json::parse(get(port, "/api/state"))["rows"];
    return rows.size() == 2 && rows[0]["markers"].get<int>() > 0 && rows[1]["markers"].get<int>() > 0;
  }, 3000)) << rows.dump();
  EXPECT_EQ(rows[0]["session"], "walk0");
  EXPECT_EQ(rows[0]["marker_set"], "cmu-asf");
  EXPECT_GT(stats(port)["bus"]["snapshot_entries"].get<int>(), 0);
  server.stop();
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(5000), 0);
}

TEST(MonitorServer, AMalformedClientMessageClosesOnlyItsConnection) {
  const int cap = aspace::test::freePortPair();
  ChildProcess capture("capture", captureArgs(cap, 1));
  MonitorServer server(options(cap));
  server.start();
  const int port = server.port();
  Connection page(port);
  page.send("GET /events HTTP/1.1\r\nHost: localhost\r\n\r\n");
  const std::string hello = page.read(3000, "event: update");
  const std::uint64_t id = helloClient(hello);
  ASSERT_NE(id, 0u) << hello;

  for (const std::string& body : {std::string("{not json"), std::string(R"({"client":"x","sessions":[]})"),
                                 R"({"client":)" + std::to_string(id) + R"(,"sessions":["bad/name"]})"}) {
    Connection bad(port);
    bad.send("POST /api/watch HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: " +
             std::to_string(body.size()) + "\r\n\r\n" + body);
    const std::string reply = bad.read(3000);
    EXPECT_EQ(reply.substr(0, 12), "HTTP/1.1 400") << reply;
    bad.read(1000);
    EXPECT_TRUE(bad.closed()) << "the connection that sent " << body << " stays open";
  }
  EXPECT_EQ(stats(port)["clients"]["bad_messages"], 3);
  // The page's own stream is unaffected, and a good message on it works.
  EXPECT_NE(page.read(1000, "event: update").find("event: update"), std::string::npos);
  EXPECT_FALSE(page.closed());
  const std::string good = R"({"client":)" + std::to_string(id) + R"(,"sessions":["walk0"]})";
  Connection ok(port);
  ok.send("POST /api/watch HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: " +
          std::to_string(good.size()) + "\r\n\r\n" + good);
  EXPECT_EQ(ok.read(3000).substr(0, 12), "HTTP/1.1 200");
  EXPECT_NE(page.read(2000, "\"figure\"").find("\"figure\""), std::string::npos);  // the watched session's detail
  server.stop();
}

TEST(MonitorServer, ABrowserThatNeverReadsIsDroppedWhileOthersAndTheBusCarryOn) {
  const int cap = aspace::test::freePortPair();
  ChildProcess capture("capture", captureArgs(cap, 20));
  MonitorOptions o = options(cap);
  o.write_timeout_ms = 1500;
  o.send_buffer_bytes = 32 * 1024;
  MonitorServer server(o);
  server.start();
  const int port = server.port();

  // The stalled page reads its hello, watches all 20 sessions (30 Hz details) and then reads nothing.
  Connection stalled(port, 16 * 1024);
  stalled.send("GET /events HTTP/1.1\r\nHost: localhost\r\n\r\n");
  const std::uint64_t id = helloClient(stalled.read(3000, "event: update"));
  ASSERT_NE(id, 0u);
  std::string names;
  for (int k = 0; k < 20; ++k) names += std::string(k ? "," : "") + "\"walk" + std::to_string(k) + "\"";
  const std::string watch = R"({"client":)" + std::to_string(id) + R"(,"sessions":[)" + names + "]}";
  {
    Connection c(port);
    c.send("POST /api/watch HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\nContent-Length: " + std::to_string(watch.size()) +
           "\r\n\r\n" + watch);
    ASSERT_EQ(c.read(3000).substr(0, 12), "HTTP/1.1 200");
  }
  // A reading page alongside it: its updates keep coming at the tick rate the whole time.
  std::atomic<bool> done{false};
  std::atomic<int> updates{0};
  std::atomic<std::int64_t> longest_gap_ms{0};
  std::thread reader([&] {
    Connection page(port);
    page.send("GET /events HTTP/1.1\r\nHost: localhost\r\n\r\n");
    auto last = std::chrono::steady_clock::now();
    std::size_t seen = 0;
    std::string all;
    while (!done) {
      all += page.read(50);
      std::size_t at = 0, n = 0;
      while ((at = all.find("event: update", at)) != std::string::npos) ++n, at += 13;
      const auto now = std::chrono::steady_clock::now();
      if (n > seen) {
        if (seen > 0)
          longest_gap_ms = std::max<std::int64_t>(longest_gap_ms, std::chrono::duration_cast<std::chrono::milliseconds>(now - last).count());
        seen = n;
        last = now;
      }
      if (all.size() > (1u << 20)) all.erase(0, all.rfind("event: update")), seen = 1;
      updates = static_cast<int>(n);
    }
  });
  // Counted from here: frames published before the monitor's subscription took effect are counted as
  // lost at start-up (the state snapshot says where each session was), and that is not this test's case.
  // The capture reads its 20 files and picks each one's marker set before it publishes, so the count
  // starts once frames of every session flow (10 each), after those start-up losses.
  ASSERT_TRUE(waitFor([&] { return stats(port)["bus"]["decoded"].get<std::uint64_t>() >= 200; }, 20000)) << stats(port).dump();
  const json stats_before = stats(port);
  const auto decoded_before = stats_before["bus"]["decoded"].get<std::uint64_t>();
  const auto lost_before = stats_before["bus"]["lost"].get<std::uint64_t>();
  const auto t_before = std::chrono::steady_clock::now();
  ASSERT_TRUE(waitFor([&] { return stats(port)["clients"]["dropped_stalled"] == 1; }, 8000)) << stats(port).dump();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  const json s = stats(port);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_before).count();
  done = true;
  reader.join();
  EXPECT_EQ(s["clients"]["connected"], 1);  // the reading page
  // The 20 sessions kept flowing into the monitor and its subscription lost nothing. The rate floor is
  // 1 Hz per session, not the nominal 30: under the sanitizers on a loaded CI machine the capture itself
  // published only ~100 frames/s in all. A wait on the stalled page shows as the reading page's gap
  // below; frames dropped at the subscriber's high-water mark show as sequence gaps (lost).
  EXPECT_GT(static_cast<double>(s["bus"]["decoded"].get<std::uint64_t>() - decoded_before), 20.0 * seconds);
  EXPECT_EQ(s["bus"]["lost"].get<std::uint64_t>() - lost_before, 0u) << s.dump();
  EXPECT_GT(updates.load(), 10);
  // Waiting on the stalled page would show as a pause of the whole write timeout (1.5 s).
  EXPECT_LT(longest_gap_ms.load(), 1000) << "the reading page waited on the stalled one";
  server.stop();
}
}  // namespace ASPACE_TEST_FILE
