#include "UsbCaptureOptions.h"

#include <iostream>
#include <stdexcept>

namespace aspace::cli {

void addUsbCaptureOptions(CLI::App& sub, stream::UsbCaptureOptions& usb) {
  sub.add_option("--usb", usb.device, "Capture from a USB device VID:PID[:SERIAL] instead of FILEs (see `aspace devices`)");
  sub.add_option("--interface", usb.interface_number, "USB interface number (default: first with a bulk/interrupt IN endpoint)")
      ->check(CLI::Range(0, 255));
  sub.add_option_function<std::string>(
         "--endpoint",
         [&usb](const std::string& text) {
           std::size_t used = 0;
           int v = -1;
           try {
             v = std::stoi(text, &used, 0);
           } catch (const std::exception&) {
           }
           if (used != text.size() || v < 0x81 || v > 0x8F)
             throw CLI::ValidationError("--endpoint", "'" + text + "': expected an IN endpoint address 0x81-0x8f");
           usb.endpoint_address = v;
         },
         "USB IN endpoint address, e.g. 0x81 (default: the interface's first bulk/interrupt IN)");
  sub.add_flag("--detach-kernel-driver", usb.detach_kernel_driver, "Take the interface from a kernel driver bound to it");
  sub.add_flag("--wait", usb.wait, "Wait for the USB device to appear instead of failing when it is absent");
  sub.add_option("--transfers", usb.transfers, "USB transfers in flight")->check(CLI::Range(1, 64));
}

int runUsbCaptureCommand(stream::UsbCaptureOptions usb, const std::vector<std::string>& files,
                         const std::vector<std::string>& sessions) {
  if (!files.empty())
    throw std::invalid_argument("capture: give either FILEs or --usb, not both (got " + std::to_string(files.size()) +
                                " file(s) and --usb " + usb.device + ")");
  if (sessions.size() > 1)
    throw std::invalid_argument("capture --usb: one device is one session; --session given " +
                                std::to_string(sessions.size()) + " times");
  if (!sessions.empty()) usb.session = sessions[0];
  return stream::runUsbCapture(usb, std::cerr);
}

}  // namespace aspace::cli
