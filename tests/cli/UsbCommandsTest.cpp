// The real `aspace devices` and `aspace capture --usb` processes against this machine's libusb:
// listings (text and JSON), the errors a user meets (no such device, bad VID:PID, FILE and --usb
// together), and `--wait`: the session reports the device as disconnected on the bus and a SIGINT
// or SIGTERM ends it cleanly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "aspace/acquisition/usb/UsbContext.h"
#include "aspace/stream/Subscriber.h"
#include "aspace/stream/Topic.h"
#include "stream/ChildProcess.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using ::testing::HasSubstr;

namespace {
const std::string kBinary = ASPACE_BINARY;
const std::string kWalk = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";
}  // namespace

TEST(DevicesCommand, ListsWhatLibusbSees) {
  aspace::acquisition::usb::UsbContext usb;
  const auto devices = usb.enumerate(false);
  ChildProcess text("devices", {kBinary, "devices"});
  ASSERT_EQ(text.wait(10000), 0) << text.err();
  if (devices.empty()) {
    EXPECT_THAT(text.out(), HasSubstr("no USB devices visible to libusb"));
  } else {
    EXPECT_EQ(aspace::test::lines(text.out()).size(), devices.size());
    EXPECT_THAT(text.out(), HasSubstr(devices[0].idString()));
  }
  ChildProcess json("devices-json", {kBinary, "devices", "--json"});
  ASSERT_EQ(json.wait(10000), 0) << json.err();
  const auto j = nlohmann::json::parse(json.out());
  EXPECT_EQ(j["libusb"], aspace::acquisition::usb::UsbContext::libusbVersion());
  EXPECT_EQ(j["hotplug"], aspace::acquisition::usb::UsbContext::hasHotplug());
  ASSERT_EQ(j["devices"].size(), devices.size());
  for (std::size_t i = 0; i < devices.size(); ++i) {
    EXPECT_EQ(j["devices"][i]["vid_pid"], devices[i].idString());
    EXPECT_TRUE(j["devices"][i].contains("serial") || j["devices"][i].contains("strings_error"));
  }
}

TEST(CaptureUsb, NoSuchDeviceExitsWithTheReason) {
  const int port = freePortPair();
  ChildProcess c("nodev", {kBinary, "capture", "--usb", "1209:a5a5", "--publish", std::to_string(port)});
  ASSERT_EQ(c.wait(10000), 1);
  EXPECT_THAT(c.err(), HasSubstr("error: no USB device matching 1209:a5a5 was found"));
}

TEST(CaptureUsb, BadSelectorAndMixedSourcesAreRefused) {
  const int port = freePortPair();
  ChildProcess bad("badsel", {kBinary, "capture", "--usb", "zz:1", "--publish", std::to_string(port)});
  ASSERT_EQ(bad.wait(10000), 1);
  EXPECT_THAT(bad.err(), HasSubstr("--usb 'zz:1': vendor id 'zz' is not hexadecimal"));
  ChildProcess both("both", {kBinary, "capture", kWalk, "--usb", "1209:0001", "--publish", std::to_string(port)});
  ASSERT_EQ(both.wait(10000), 2);  // a usage error (README, "Exit status")
  EXPECT_THAT(both.err(), HasSubstr("give either FILEs or --usb, not both"));
  ChildProcess ep("endpoint", {kBinary, "capture", "--usb", "1209:0001", "--endpoint", "0x02", "--publish", std::to_string(port)});
  ASSERT_NE(ep.wait(10000).value_or(0), 0);
  EXPECT_THAT(ep.err(), HasSubstr("expected an IN endpoint address 0x81-0x8f"));
  ChildProcess none("none", {kBinary, "capture", "--publish", std::to_string(port)});
  ASSERT_EQ(none.wait(10000), 2);
  EXPECT_THAT(none.err(), HasSubstr("give recordings to replay (FILE...), --usb VID:PID or --natnet HOST[:CMDPORT]"));
}

TEST(CaptureUsb, WaitPublishesDisconnectedStateAndStopsCleanlyOnSignal) {
  for (int sig : {SIGINT, SIGTERM}) {
    const int port = freePortPair();
    const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
    zmq::context_t ctx(1);
    aspace::stream::Subscriber sub(ctx);
    sub.connect(ep);
    sub.subscribe(aspace::stream::Topic::prefix(aspace::stream::TopicKind::Session));
    ChildProcess c("wait", {kBinary, "capture", "--usb", "1209:a5a5", "--wait", "--session", "bench-1",
                            "--publish", ep, "--info-interval", "0.2"});
    aspace::stream::Envelope env;
    bool got = false;
    for (int i = 0; i < 50 && !got; ++i)
      got = sub.receive(env, 100) == aspace::stream::ReceiveStatus::Message;
    ASSERT_TRUE(got) << c.err();
    const auto& info = std::get<aspace::proto::SessionInfo>(env.message);
    EXPECT_EQ(info.session(), "bench-1");
    EXPECT_EQ(info.source(), aspace::proto::SOURCE_DEVICE);
    EXPECT_EQ(info.source_name(), "usb 1209:a5a5");
    EXPECT_EQ(info.source_state(), aspace::proto::SOURCE_DISCONNECTED);
    EXPECT_EQ(info.source_detail(), "waiting for USB device 1209:a5a5");
    const auto t0 = std::chrono::steady_clock::now();
    c.signal(sig);
    ASSERT_EQ(c.wait(3000), 0) << c.err();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(1500));
    EXPECT_THAT(c.err(), HasSubstr("capture: stopped by signal, 0 frames"));
  }
}
}  // namespace ASPACE_TEST_FILE
