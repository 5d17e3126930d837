#include "aspace/acquisition/usb/UsbDeviceSelector.h"

#include <cstdio>

#include "aspace/acquisition/usb/UsbError.h"

namespace aspace::acquisition::usb {
namespace {

bool parseHex16(std::string_view s, std::uint16_t& out) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s.remove_prefix(2);
  if (s.empty() || s.size() > 4) return false;
  unsigned v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') d = c - '0';
    else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
    else return false;
    v = v * 16 + unsigned(d);
  }
  out = static_cast<std::uint16_t>(v);
  return true;
}

}  // namespace

UsbDeviceSelector UsbDeviceSelector::parse(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return UsbError(UsbErrorKind::BadSelector,
                    "--usb '" + std::string(text) + "': " + why + "; expected VID:PID[:SERIAL] with VID and PID " +
                        "as 1-4 hexadecimal digits, e.g. 1209:0001 or 1209:0001:SN42");
  };
  const auto c1 = text.find(':');
  if (c1 == std::string_view::npos) throw bad("no ':' between vendor and product id");
  const auto c2 = text.find(':', c1 + 1);
  UsbDeviceSelector s;
  if (!parseHex16(text.substr(0, c1), s.vendor_id)) throw bad("vendor id '" + std::string(text.substr(0, c1)) + "' is not hexadecimal 0000-ffff");
  const auto pid = text.substr(c1 + 1, c2 == std::string_view::npos ? std::string_view::npos : c2 - c1 - 1);
  if (!parseHex16(pid, s.product_id)) throw bad("product id '" + std::string(pid) + "' is not hexadecimal 0000-ffff");
  if (c2 != std::string_view::npos) {
    s.serial = std::string(text.substr(c2 + 1));
    if (s.serial.empty()) throw bad("empty serial after the second ':'");
  }
  return s;
}

std::string UsbDeviceSelector::str() const {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%04x:%04x", vendor_id, product_id);
  return serial.empty() ? std::string(buf) : std::string(buf) + ":" + serial;
}

}  // namespace aspace::acquisition::usb
