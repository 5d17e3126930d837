#pragma once
// UsbDeviceSelector: which device `aspace capture --usb VID:PID[:SERIAL]` means. VID and PID are
// 1-4 hexadecimal digits each (an optional 0x is accepted); the serial, when given, must equal the
// device's serial-number string.
#include <cstdint>
#include <string>
#include <string_view>

namespace aspace::acquisition::usb {

struct UsbDeviceSelector {
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  std::string serial;  ///< "" = any serial

  /// Throws UsbError(BadSelector) naming the text and the expected form.
  static UsbDeviceSelector parse(std::string_view text);
  /// "1209:0001" or "1209:0001:SN123".
  std::string str() const;
  bool matches(std::uint16_t vid, std::uint16_t pid) const { return vid == vendor_id && pid == product_id; }
};

}  // namespace aspace::acquisition::usb
