// The libusb layer against this machine's real libusb-1.0: context set-up, enumeration (whatever
// devices exist, possibly none: compared with the device nodes the kernel exposes), selector
// parsing, the no-such-device error and waiting for a device that never comes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "aspace/acquisition/usb/UsbContext.h"
#include "aspace/acquisition/usb/UsbError.h"
#include "aspace/acquisition/usb/UsbTransferPump.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::acquisition::usb;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

namespace {
/// Device nodes under /dev/bus/usb/BBB/DDD: what libusb on Linux enumerates.
std::size_t kernelDeviceNodes() {
  std::size_t n = 0;
  std::error_code ec;
  if (!std::filesystem::is_directory("/dev/bus/usb", ec)) return 0;
  for (const auto& bus : std::filesystem::directory_iterator("/dev/bus/usb", ec))
    for (const auto& dev : std::filesystem::directory_iterator(bus.path(), ec)) n += dev.is_character_file() ? 1 : 0;
  return n;
}
}  // namespace

TEST(UsbDeviceSelector, ParsesVidPidAndSerial) {
  auto s = UsbDeviceSelector::parse("1209:0001");
  EXPECT_EQ(s.vendor_id, 0x1209);
  EXPECT_EQ(s.product_id, 0x0001);
  EXPECT_EQ(s.serial, "");
  EXPECT_EQ(s.str(), "1209:0001");
  s = UsbDeviceSelector::parse("0xCafe:beef:SN:42");  // the serial may itself contain ':'
  EXPECT_EQ(s.vendor_id, 0xCAFE);
  EXPECT_EQ(s.product_id, 0xBEEF);
  EXPECT_EQ(s.serial, "SN:42");
  EXPECT_EQ(s.str(), "cafe:beef:SN:42");
}

TEST(UsbDeviceSelector, RejectsBadText) {
  for (const char* bad : {"", "1209", "12345:0001", "1209:", ":0001", "12g9:0001", "1209:0001:", "1209;0001"}) {
    try {
      UsbDeviceSelector::parse(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsbError& e) {
      EXPECT_EQ(e.kind(), UsbErrorKind::BadSelector);
      EXPECT_THAT(e.what(), HasSubstr(std::string("--usb '") + bad + "'"));
      EXPECT_THAT(e.what(), HasSubstr("expected VID:PID[:SERIAL]"));
    }
  }
}

TEST(UsbContext, InitialisesAndEnumeratesWhatTheKernelExposes) {
  UsbContext usb;
  ASSERT_NE(usb.get(), nullptr);
  EXPECT_THAT(UsbContext::libusbVersion(), MatchesRegex("1\\.[0-9]+\\.[0-9]+"));
  const auto devices = usb.enumerate(true);
  EXPECT_EQ(devices.size(), kernelDeviceNodes());
  for (const auto& d : devices) {
    EXPECT_GE(d.bus, 1);
    EXPECT_THAT(d.idString(), MatchesRegex("[0-9a-f]{4}:[0-9a-f]{4}"));
    EXPECT_THAT(d.portPathString(), HasSubstr(std::to_string(d.bus)));
  }
  if (devices.empty()) std::cout << "[ INFO     ] libusb sees no USB devices on this machine\n";
  // A second context coexists with the first (capture and tests may each hold one).
  UsbContext other;
  EXPECT_EQ(other.enumerate(false).size(), devices.size());
}

TEST(UsbContext, NoSuchDeviceSaysSoAndListsWhatIsThere) {
  UsbContext usb;
  const auto present = usb.enumerate(false);
  // A VID:PID no device here has (pid.codes test range; none of the present ones).
  UsbDeviceSelector s = UsbDeviceSelector::parse("1209:a5a5");
  for (const auto& d : present) ASSERT_FALSE(s.matches(d.vendor_id, d.product_id)) << "pick another test VID:PID";
  try {
    usb.open(s);
    FAIL() << "opened a device that does not exist";
  } catch (const UsbError& e) {
    EXPECT_EQ(e.kind(), UsbErrorKind::NotFound);
    EXPECT_THAT(e.what(), HasSubstr("no USB device matching 1209:a5a5 was found"));
    if (present.empty()) EXPECT_THAT(e.what(), HasSubstr("libusb sees no USB devices at all"));
    else EXPECT_THAT(e.what(), HasSubstr(present[0].idString()));
  }
}

TEST(UsbContext, WaitingForAnAbsentDeviceEndsWhenAskedToStop) {
  UsbContext usb;
  const auto start = std::chrono::steady_clock::now();
  int polls = 0;
  const bool found = usb.waitForDevice(UsbDeviceSelector::parse("1209:a5a5"), [&] {
    ++polls;
    return std::chrono::steady_clock::now() - start > std::chrono::milliseconds(600);
  });
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_FALSE(found);
  EXPECT_GE(polls, 5);  // stop() is polled at least every 100 ms
  EXPECT_LT(took, std::chrono::milliseconds(1000));
}

TEST(UsbContext, UdevRuleNamesTheDevice) {
  EXPECT_EQ(UsbContext::udevRuleFor(0x1209, 0x0001),
            "SUBSYSTEM==\"usb\", ATTR{idVendor}==\"1209\", ATTR{idProduct}==\"0001\", MODE=\"0660\", GROUP=\"plugdev\"");
}

TEST(UsbTransferPump, RefusesAClosedHandle) {
  UsbContext usb;
  int calls = 0;
  auto handler = [&](std::span<const std::uint8_t>, std::int64_t) { ++calls; };
  try {
    UsbTransferPump pump(usb, UsbDeviceHandle{}, UsbPumpOptions{}, handler);
    FAIL() << "a pump without a device";
  } catch (const UsbError& e) {
    EXPECT_EQ(e.kind(), UsbErrorKind::Other);
    EXPECT_STREQ(e.what(), "UsbTransferPump: no device");
  }
  EXPECT_EQ(calls, 0);
}
}  // namespace ASPACE_TEST_FILE
