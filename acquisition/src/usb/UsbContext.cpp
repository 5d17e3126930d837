#include "aspace/acquisition/usb/UsbContext.h"

#include <libusb-1.0/libusb.h>

#include <algorithm>
#include <tuple>
#include <chrono>
#include <cstdio>
#include <thread>

#include "aspace/acquisition/usb/UsbError.h"

namespace aspace::acquisition::usb {
namespace {

std::string libusbError(int code) { return std::string(libusb_error_name(code)) + " (" + libusb_strerror(code) + ")"; }

UsbDeviceInfo describe(libusb_device* dev) {
  UsbDeviceInfo info;
  info.bus = libusb_get_bus_number(dev);
  info.address = libusb_get_device_address(dev);
  std::uint8_t ports[8];
  const int n = libusb_get_port_numbers(dev, ports, sizeof ports);
  for (int i = 0; i < n; ++i) info.port_path.push_back(ports[i]);
  libusb_device_descriptor d{};
  if (libusb_get_device_descriptor(dev, &d) == 0) {
    info.vendor_id = d.idVendor;
    info.product_id = d.idProduct;
    info.device_class = d.bDeviceClass;
  }
  return info;
}

std::string readString(libusb_device_handle* h, std::uint8_t index) {
  if (index == 0) return {};
  unsigned char buf[256];
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<char*>(buf), std::size_t(n)) : std::string();
}

void readStrings(libusb_device* dev, libusb_device_handle* h, UsbDeviceInfo& info) {
  libusb_device_descriptor d{};
  libusb_get_device_descriptor(dev, &d);
  info.manufacturer = readString(h, d.iManufacturer);
  info.product = readString(h, d.iProduct);
  info.serial = readString(h, d.iSerialNumber);
}

std::string accessHint(int code) {
  if (code == LIBUSB_ERROR_ACCESS) return "permission denied (run as root or add a udev rule)";
  if (code == LIBUSB_ERROR_BUSY) return "busy";
  return libusbError(code);
}

/// RAII for libusb_get_device_list.
struct DeviceList {
  libusb_device** list = nullptr;
  ssize_t count = 0;
  explicit DeviceList(libusb_context* ctx) {
    count = libusb_get_device_list(ctx, &list);
    if (count < 0) throw UsbError(UsbErrorKind::Other, "libusb: cannot list USB devices: " + libusbError(int(count)));
  }
  ~DeviceList() {
    if (list) libusb_free_device_list(list, 1);
  }
};

}  // namespace

void UsbDeviceHandle::close() {
  if (handle_) libusb_close(handle_);
  handle_ = nullptr;
}

UsbContext::UsbContext() {
  const int rc = libusb_init(&context_);
  if (rc != 0) {
    context_ = nullptr;
    throw UsbError(UsbErrorKind::Other, "libusb: cannot initialise: " + libusbError(rc));
  }
}

UsbContext::~UsbContext() {
  if (context_) libusb_exit(context_);
}

std::string UsbContext::libusbVersion() {
  const libusb_version* v = libusb_get_version();
  return std::to_string(v->major) + "." + std::to_string(v->minor) + "." + std::to_string(v->micro);
}

bool UsbContext::hasHotplug() { return libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0; }

std::vector<UsbDeviceInfo> UsbContext::enumerate(bool read_strings) const {
  DeviceList devices(context_);
  std::vector<UsbDeviceInfo> out;
  out.reserve(std::size_t(devices.count));
  for (ssize_t i = 0; i < devices.count; ++i) {
    UsbDeviceInfo info = describe(devices.list[i]);
    if (read_strings) {
      libusb_device_handle* h = nullptr;
      const int rc = libusb_open(devices.list[i], &h);
      if (rc == 0) {
        readStrings(devices.list[i], h, info);
        libusb_close(h);
      } else {
        info.strings_error = accessHint(rc);
      }
    } else {
      info.strings_error = "not read";
    }
    out.push_back(std::move(info));
  }
  std::sort(out.begin(), out.end(), [](const UsbDeviceInfo& a, const UsbDeviceInfo& b) {
    return std::tie(a.bus, a.port_path, a.address) < std::tie(b.bus, b.port_path, b.address);
  });
  return out;
}

std::string UsbContext::udevRuleFor(std::uint16_t vid, std::uint16_t pid) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "SUBSYSTEM==\"usb\", ATTR{idVendor}==\"%04x\", ATTR{idProduct}==\"%04x\", MODE=\"0660\", "
                "GROUP=\"plugdev\"",
                vid, pid);
  return buf;
}

UsbDeviceHandle UsbContext::open(const UsbDeviceSelector& selector) const {
  int last_failure = 0;
  std::string failures;
  {
    DeviceList devices(context_);
    for (ssize_t i = 0; i < devices.count; ++i) {
      libusb_device* dev = devices.list[i];
      libusb_device_descriptor d{};
      if (libusb_get_device_descriptor(dev, &d) != 0 || !selector.matches(d.idVendor, d.idProduct)) continue;
      UsbDeviceInfo info = describe(dev);
      libusb_device_handle* h = nullptr;
      const int rc = libusb_open(dev, &h);
      if (rc != 0) {
        last_failure = rc;
        failures += "\n  " + info.summary() + ": " + accessHint(rc);
        continue;
      }
      readStrings(dev, h, info);
      if (!selector.serial.empty() && info.serial != selector.serial) {
        libusb_close(h);
        failures += "\n  " + info.summary() + ": serial differs";
        continue;
      }
      return UsbDeviceHandle(h, std::move(info));
    }
  }
  if (last_failure == LIBUSB_ERROR_ACCESS)
    throw UsbError(UsbErrorKind::Access,
                   "permission denied opening USB device " + selector.str() + failures +
                       "\nAllow it with a udev rule, e.g. in /etc/udev/rules.d/70-aspace.rules:\n  " +
                       udevRuleFor(selector.vendor_id, selector.product_id) +
                       "\nthen run `udevadm control --reload-rules && udevadm trigger`, add yourself to group "
                       "plugdev and replug the device.");
  if (last_failure == LIBUSB_ERROR_BUSY)
    throw UsbError(UsbErrorKind::Busy, "USB device " + selector.str() + " is busy" + failures);
  if (last_failure != 0)
    throw UsbError(UsbErrorKind::Other, "cannot open USB device " + selector.str() + failures);
  std::string present;
  for (const UsbDeviceInfo& info : enumerate(false)) present += "\n  " + info.summary().substr(0, info.summary().find("  (strings"));
  throw UsbError(UsbErrorKind::NotFound, "no USB device matching " + selector.str() + " was found" + failures +
                                             (present.empty() ? "; libusb sees no USB devices at all on this machine"
                                                              : "; devices present:" + present));
}

bool UsbContext::waitForDevice(const UsbDeviceSelector& selector, const std::function<bool()>& stop) const {
  std::atomic<bool> arrived{false};
  libusb_hotplug_callback_handle handle = 0;
  bool registered = false;
  const auto onArrival = [](libusb_context*, libusb_device*, libusb_hotplug_event, void* user) -> int {
    static_cast<std::atomic<bool>*>(user)->store(true);
    return 0;  // stay registered; deregistered below
  };
  if (hasHotplug()) {
    registered = libusb_hotplug_register_callback(context_, LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED, LIBUSB_HOTPLUG_ENUMERATE,
                                                  selector.vendor_id, selector.product_id, LIBUSB_HOTPLUG_MATCH_ANY,
                                                  onArrival, &arrived, &handle) == LIBUSB_SUCCESS;
  }
  auto present = [&] {
    DeviceList devices(context_);
    for (ssize_t i = 0; i < devices.count; ++i) {
      libusb_device_descriptor d{};
      if (libusb_get_device_descriptor(devices.list[i], &d) == 0 && selector.matches(d.idVendor, d.idProduct)) return true;
    }
    return false;
  };
  bool found = false;
  auto last_poll = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  while (!stop()) {
    if (registered) {
      timeval tv{0, 100000};
      libusb_handle_events_timeout_completed(context_, &tv, nullptr);
      if (arrived.load()) {
        found = true;
        break;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    // Poll the list too (every 500 ms): covers platforms without hot-plug and missed events.
    const auto now = std::chrono::steady_clock::now();
    if (now - last_poll >= std::chrono::milliseconds(500)) {
      last_poll = now;
      if (present()) {
        found = true;
        break;
      }
    }
  }
  if (registered) libusb_hotplug_deregister_callback(context_, handle);
  return found;
}

}  // namespace aspace::acquisition::usb
