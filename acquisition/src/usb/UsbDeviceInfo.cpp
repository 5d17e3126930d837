#include "aspace/acquisition/usb/UsbDeviceInfo.h"

#include <cstdio>

namespace aspace::acquisition::usb {

std::string UsbDeviceInfo::portPathString() const {
  std::string s = std::to_string(bus);
  for (std::size_t i = 0; i < port_path.size(); ++i) s += (i == 0 ? "-" : ".") + std::to_string(port_path[i]);
  return s;
}

std::string UsbDeviceInfo::idString() const {
  char buf[10];
  std::snprintf(buf, sizeof buf, "%04x:%04x", vendor_id, product_id);
  return buf;
}

std::string UsbDeviceInfo::summary() const {
  char cls[8];
  std::snprintf(cls, sizeof cls, "%02x", device_class);
  std::string s = "bus " + std::to_string(bus) + " port " + portPathString() + " addr " + std::to_string(address) +
                  "  " + idString() + "  class " + cls;
  if (strings_error.empty()) {
    s += "  \"" + manufacturer + "\" \"" + product + "\"";
    if (!serial.empty()) s += " serial " + serial;
  } else {
    s += "  (strings unreadable: " + strings_error + ")";
  }
  return s;
}

}  // namespace aspace::acquisition::usb
