#pragma once
// UsbDeviceInfo: what enumeration tells about one device: where it is (bus, port path, address),
// what it is (VID:PID, class) and its strings when the descriptor strings could be read. Reading
// strings needs the device opened; when that fails (permissions, busy) strings_error says why.
#include <cstdint>
#include <string>
#include <vector>

namespace aspace::acquisition::usb {

struct UsbDeviceInfo {
  int bus = 0;
  int address = 0;
  std::vector<int> port_path;  ///< ports from the root hub, e.g. {1, 4} for "1-1.4"
  std::uint16_t vendor_id = 0;
  std::uint16_t product_id = 0;
  int device_class = 0;        ///< bDeviceClass (0: defined per interface)
  std::string manufacturer;
  std::string product;
  std::string serial;
  std::string strings_error;   ///< "" when the strings were read

  /// "1-1.4" style: bus, then ports joined by '.'.
  std::string portPathString() const;
  /// "1209:0001".
  std::string idString() const;
  /// One line for listings and error messages.
  std::string summary() const;
};

}  // namespace aspace::acquisition::usb
