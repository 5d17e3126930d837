// The monitor's HTTP endpoint off loopback (issue 20): refused without a token unless insecure;
// with a token, every request (page, API, event stream) without it gets 401 and is counted, and
// one with it (Bearer header, ?token= which sets the cookie, or the cookie) is served.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "aspace/monitor/MonitorServer.h"
#include "stream/ChildProcess.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::monitor::MonitorOptions;
using aspace::monitor::MonitorServer;

namespace {

const std::string kToken = "0123456789abcdef0123456789abcdef";

/// One HTTP/1.1 request to 127.0.0.1:port; the status line's code and the whole reply.
int request(int port, const std::string& target, const std::string& headers, std::string* reply = nullptr) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return 0;
  }
  const std::string text = "GET " + target + " HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n" + headers + "\r\n";
  (void)::send(fd, text.data(), text.size(), MSG_NOSIGNAL);
  std::string out;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  while (std::chrono::steady_clock::now() < end) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    char buffer[8192];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
    if (target.starts_with("/events") && out.find("event: hello") != std::string::npos) break;  // a stream: enough
  }
  ::close(fd);
  if (reply) *reply = out;
  return out.size() > 12 ? std::stoi(out.substr(9, 3)) : 0;
}

MonitorOptions offLoopback() {
  MonitorOptions o;
  o.bus.endpoints = {"tcp://127.0.0.1:" + std::to_string(aspace::test::freePortPair())};  // nobody there: fine
  o.http = "0.0.0.0:0";
  return o;
}

}  // namespace

TEST(MonitorToken, OffLoopbackIsRefusedWithoutATokenUnlessInsecure) {
  MonitorOptions o = offLoopback();
  try {
    MonitorServer server(o);
    ADD_FAILURE() << "served 0.0.0.0 without a token";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("off loopback without a token"), std::string::npos) << e.what();
  }
  o.http_insecure = true;
  MonitorServer server(o);
  server.start();
  EXPECT_EQ(request(server.port(), "/api/stats", ""), 200);
  server.stop();
}

TEST(MonitorToken, EveryRequestWithoutTheTokenIsRefusedAndCounted) {
  MonitorOptions o = offLoopback();
  o.http_token = kToken;
  MonitorServer server(o);
  server.start();
  const int port = server.port();
  for (const char* path : {"/", "/api/stats", "/api/state", "/events", "/monitor.js"})
    EXPECT_EQ(request(port, path, ""), 401) << path;
  EXPECT_EQ(request(port, "/api/stats", "Authorization: Bearer wrong" + kToken.substr(5) + "\r\n"), 401);
  EXPECT_EQ(request(port, "/api/stats?token=" + kToken.substr(1), ""), 401);
  EXPECT_EQ(request(port, "/api/stats", "Cookie: aspace_token=" + kToken + "x\r\n"), 401);

  std::string reply;
  EXPECT_EQ(request(port, "/?token=" + kToken, "", &reply), 200);  // the page, and the cookie for its requests
  EXPECT_NE(reply.find("Set-Cookie: aspace_token=" + kToken + "; HttpOnly; SameSite=Strict"), std::string::npos) << reply;
  EXPECT_EQ(request(port, "/events", "Cookie: other=1; aspace_token=" + kToken + "\r\n", &reply), 200);  // SSE
  EXPECT_NE(reply.find("event: hello"), std::string::npos);
  EXPECT_EQ(request(port, "/api/stats", "Authorization: Bearer " + kToken + "\r\n", &reply), 200);
  const auto body = nlohmann::json::parse(reply.substr(reply.find("\r\n\r\n") + 4));
  EXPECT_EQ(body["http"]["unauthorised"], 8);
  server.stop();
}

}  // namespace ASPACE_TEST_FILE
