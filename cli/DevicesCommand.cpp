// `aspace devices [--json]`: the USB devices libusb sees (bus, port path, VID:PID, class, strings
// where readable and why not where not), so a user can find the VID:PID for `capture --usb`.
#include <iostream>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "aspace/acquisition/usb/UsbContext.h"

namespace aspace::cli {
namespace {

int runDevices(bool json) {
  acquisition::usb::UsbContext usb;
  const auto devices = usb.enumerate(true);
  if (json) {
    nlohmann::json out = nlohmann::json::object();
    out["libusb"] = acquisition::usb::UsbContext::libusbVersion();
    out["hotplug"] = acquisition::usb::UsbContext::hasHotplug();
    out["devices"] = nlohmann::json::array();
    for (const auto& d : devices) {
      nlohmann::json j;
      j["bus"] = d.bus;
      j["address"] = d.address;
      j["port_path"] = d.portPathString();
      j["vid_pid"] = d.idString();
      j["vendor_id"] = d.vendor_id;
      j["product_id"] = d.product_id;
      j["class"] = d.device_class;
      if (d.strings_error.empty()) {
        j["manufacturer"] = d.manufacturer;
        j["product"] = d.product;
        j["serial"] = d.serial;
      } else {
        j["strings_error"] = d.strings_error;
      }
      out["devices"].push_back(std::move(j));
    }
    std::cout << out.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";  // device strings
    return 0;
  }
  if (devices.empty()) {
    std::cout << "no USB devices visible to libusb " << acquisition::usb::UsbContext::libusbVersion()
              << " (no USB bus on this machine, or /dev/bus/usb not mounted)\n";
    return 0;
  }
  for (const auto& d : devices) std::cout << d.summary() << "\n";
  return 0;
}

std::function<int()> configureDevices(CLI::App& sub) {
  auto json = std::make_shared<bool>(false);
  sub.add_flag("--json", *json, "One JSON object: libusb version, hot-plug support, devices");
  return [json] { return runDevices(*json); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(devices, "devices", "List the USB devices libusb sees (for capture --usb)", configureDevices);

}  // namespace aspace::cli
