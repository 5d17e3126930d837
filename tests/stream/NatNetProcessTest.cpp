// The real processes over real sockets: `aspace natnet-serve` serving CMU subject 35's walk over
// NatNet (UDP loopback, multicast) into `aspace capture --natnet`, then `aspace online` (a model of
// subject 07 only) and `aspace listen`, against the same walk replayed by `aspace capture FILE`
// through the same online stage: the same key-frame and stride events, each within one frame
// (1/30 s) of the other. Also the command's refusals of bad options.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "OnlineFixture.h"
#include "aspace/acquisition/natnet/UdpSocket.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;
using nlohmann::json;
using ::testing::HasSubstr;

namespace {

const std::string kBinary = ASPACE_BINARY;
const std::string kWalk = aspace::test::kCmu + "35_01.amc";

std::string ep(int port) { return "tcp://127.0.0.1:" + std::to_string(port); }

std::pair<std::uint16_t, std::uint16_t> freeUdpPorts() {
  using namespace aspace::acquisition::natnet;
  UdpSocket a, b;
  a.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  b.bind(Ipv4Endpoint::parse("127.0.0.1", 0));
  return {a.localEndpoint().port, b.localEndpoint().port};
}

struct Event {
  std::string type;  // keyframe, stride
  std::int64_t index = 0;
  double time_s = 0;
};

std::vector<Event> events(const std::string& listen_out) {
  std::vector<Event> out;
  for (const auto& line : lines(listen_out)) {
    if (!line.starts_with("{")) continue;
    const json j = json::parse(line);
    if (j["type"] == "keyframe") out.push_back({"keyframe", j["keyframe"].get<std::int64_t>(), j["time_s"].get<double>()});
    if (j["type"] == "stride") out.push_back({"stride", j["stride"].get<std::int64_t>(), j["start_time_s"].get<double>()});
  }
  return out;
}

// Online stage and listener first, then the capture started by `start_capture`; returns the
// key-frame and stride events once `finished` says the source is done.
std::vector<Event> runChain(const std::string& model, const std::function<void(int capture_port)>& start_capture,
                            const std::function<void()>& finished) {
  const int cap = freePortPair(), onl = freePortPair();
  ChildProcess online("online", {kBinary, "online", "--model", model, "--frames", ep(cap), "--publish", ep(onl)});
  EXPECT_TRUE(online.waitForErr("publishing on", 10000)) << online.err();
  ChildProcess listen("listen", {kBinary, "listen", ep(onl), "--json", "--events-only", "--timeout", "60"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // listen's subscription reaches the stage
  start_capture(cap);
  finished();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last events reach the listener
  listen.signal(SIGINT);
  EXPECT_EQ(listen.wait(3000), 0) << listen.err();
  online.signal(SIGINT);
  EXPECT_EQ(online.wait(3000), 0) << online.err();
  return events(listen.out());
}

}  // namespace

TEST(NatNetProcess, AWalkServedOverNatNetGivesTheEventsOfTheFileWithinOneFrame) {
  const std::string model = aspace::test::subject07Model();
  ASSERT_FALSE(model.empty());
  // The file replayed (--wait-subscriber: the online stage sees it from its first frame).
  std::unique_ptr<ChildProcess> file_capture;
  const auto from_file = runChain(
      model,
      [&](int cap) {
        file_capture = std::make_unique<ChildProcess>(
            "capture-file", std::vector<std::string>{kBinary, "capture", kWalk, "--publish", ep(cap), "--session", "walk",
                                                     "--speed", "2", "--wait-subscriber", "5", "--quiet"});
      },
      [&] { EXPECT_EQ(file_capture->wait(20000), 0) << file_capture->err(); });

  // The same walk over NatNet: capture waits for the online stage before it connects; the server
  // waits for a client that has read its model definitions before its first frame.
  const auto udp_ports = freeUdpPorts();  // not a structured binding: clang 14 cannot capture one
  const std::uint16_t cmd = udp_ports.first, data = udp_ports.second;
  std::unique_ptr<ChildProcess> capture, serve;
  const auto from_natnet = runChain(
      model,
      [&](int cap) {
        capture = std::make_unique<ChildProcess>(
            "capture-natnet", std::vector<std::string>{kBinary, "capture", "--natnet", "127.0.0.1:" + std::to_string(cmd),
                                                       "--local", "127.0.0.1", "--publish", ep(cap), "--session", "walk",
                                                       "--wait-subscriber", "5"});
        serve = std::make_unique<ChildProcess>(
            "natnet-serve", std::vector<std::string>{kBinary, "natnet-serve", kWalk, "--rate", "30", "--speed", "2",
                                                     "--command-port", std::to_string(cmd), "--data-port",
                                                     std::to_string(data), "--wait-client", "10"});
      },
      [&] { EXPECT_EQ(serve->wait(20000), 0) << serve->err(); });
  capture->signal(SIGINT);
  ASSERT_EQ(capture->wait(3000), 0) << capture->err();
  EXPECT_THAT(capture->err(), HasSubstr("connected: aspace natnet-serve 0.1.0.0 (NatNet 3.0.0.0)"));
  EXPECT_THAT(serve->err(), HasSubstr("finished, 90 frames"));

  int keyframes = 0, strides = 0;
  for (const Event& e : from_file) (e.type == "keyframe" ? keyframes : strides) += 1;
  EXPECT_GE(keyframes, 5);
  EXPECT_GE(strides, 1);
  ASSERT_EQ(from_natnet.size(), from_file.size()) << "key-frame and stride events, file vs NatNet";
  for (std::size_t k = 0; k < from_file.size(); ++k) {
    SCOPED_TRACE("event " + std::to_string(k));
    EXPECT_EQ(from_natnet[k].type, from_file[k].type);
    EXPECT_EQ(from_natnet[k].index, from_file[k].index);
    EXPECT_NEAR(from_natnet[k].time_s, from_file[k].time_s, 1.0 / 30.0);
  }
}

TEST(NatNetProcess, BadOptionsAreRefusedNamingThem) {
  const int cap = freePortPair();
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"capture", "--natnet", "no.such.host.invalid", "--publish", ep(cap)}, "cannot resolve host 'no.such.host.invalid'"},
      {{"capture", "--natnet", "127.0.0.1:99999", "--publish", ep(cap)}, "port '99999' is not a number 1-65535"},
      {{"capture", "--natnet", "127.0.0.1", "--multicast", "10.0.0.1", "--publish", ep(cap)},
       "--multicast '10.0.0.1': expected an IPv4 multicast group"},
      {{"capture", "--natnet", "127.0.0.1", "--natnet-version", "3.x", "--publish", ep(cap)}, "--natnet-version: NatNet version '3.x'"},
      {{"capture", kWalk, "--natnet", "127.0.0.1", "--publish", ep(cap)}, "give either FILEs or --natnet"},
      {{"capture", "--natnet", "127.0.0.1", "--usb", "1209:0001", "--publish", ep(cap)}, "give --usb or --natnet, not both"},
      {{"natnet-serve", "/no/such/file.c3d"}, "/no/such/file.c3d"},
      {{"natnet-serve", kWalk, "--natnet-version", "1.4", "--command-port", "0"}, "NatNet 1.4.0.0 is not supported"},
      {{"natnet-serve", kWalk, "--unicast", "--multicast", "239.1.1.1"}, "give --unicast or --multicast GROUP, not both"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv{kBinary};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    ChildProcess p("bad", argv);
    const auto rc = p.wait(5000);
    ASSERT_TRUE(rc.has_value()) << c.args[1];
    EXPECT_NE(*rc, 0) << c.message;
    EXPECT_THAT(p.err(), HasSubstr(c.message)) << p.err();
    EXPECT_THAT(p.err(), HasSubstr("error")) << p.err();
  }
}
}  // namespace ASPACE_TEST_FILE
