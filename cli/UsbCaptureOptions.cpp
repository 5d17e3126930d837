#include "UsbCaptureOptions.h"


namespace aspace::cli {

void addUsbCaptureOptions(CLI::App& sub, UsbCaptureOptions& usb) {
  sub.add_option("--usb", usb.device, "Capture from a USB device VID:PID[:SERIAL] instead of FILEs (see `aspace devices`)");
  sub.add_option("--interface", usb.source.pump.interface_number, "USB interface number (default: first with a bulk/interrupt IN endpoint)")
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
           usb.source.pump.endpoint_address = v;
         },
         "USB IN endpoint address, e.g. 0x81 (default: the interface's first bulk/interrupt IN)");
  sub.add_flag("--detach-kernel-driver", usb.source.pump.detach_kernel_driver, "Take the interface from a kernel driver bound to it");
  sub.add_flag("--wait", usb.source.wait, "Wait for the USB device to appear instead of failing when it is absent");
  sub.add_option("--transfers", usb.source.pump.transfers, "USB transfers in flight")->check(CLI::Range(1, 64));
}

}  // namespace aspace::cli
