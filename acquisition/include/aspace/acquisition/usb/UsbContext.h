#pragma once
// UsbContext: one libusb-1.0 context (libusb_init ... libusb_exit). Enumerates devices, opens the
// one a selector names with errors a user can act on, and waits for a device to appear (libusb
// hot-plug arrival events where the platform has them, polling the device list otherwise).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "aspace/acquisition/usb/UsbDeviceHandle.h"
#include "aspace/acquisition/usb/UsbDeviceInfo.h"
#include "aspace/acquisition/usb/UsbDeviceSelector.h"

struct libusb_context;

namespace aspace::acquisition::usb {

class UsbContext {
 public:
  /// Throws UsbError(Other) with libusb's reason when the context cannot be created.
  UsbContext();
  ~UsbContext();
  UsbContext(const UsbContext&) = delete;
  UsbContext& operator=(const UsbContext&) = delete;

  libusb_context* get() const { return context_; }
  /// libusb's version, e.g. "1.0.26".
  static std::string libusbVersion();
  /// Whether this platform's libusb delivers hot-plug events.
  static bool hasHotplug();

  /// Every device libusb sees, in bus/port order. With read_strings each device is opened briefly
  /// to read manufacturer/product/serial; failures (permissions) go into strings_error.
  std::vector<UsbDeviceInfo> enumerate(bool read_strings = true) const;

  /// Opens the first device matching `selector`. Throws UsbError: NotFound (the message lists the
  /// devices present), Access (names the udev rule that would fix it), Other.
  UsbDeviceHandle open(const UsbDeviceSelector& selector) const;

  /// Blocks until a device matching VID:PID is present (true), or stop() returns true (false).
  /// stop() is polled at least every 100 ms.
  bool waitForDevice(const UsbDeviceSelector& selector, const std::function<bool()>& stop) const;

  /// The udev rule granting non-root access to VID:PID.
  static std::string udevRuleFor(std::uint16_t vendor_id, std::uint16_t product_id);

 private:
  libusb_context* context_ = nullptr;
};

}  // namespace aspace::acquisition::usb
