#pragma once
// UsbCapture: `aspace capture --usb VID:PID[:SERIAL]`. Opens the device, pumps its IN endpoint on
// libusb's event thread through the shared DeviceFrameSource -> DevicePublisher path, serves the
// state endpoint and the 1 s SessionInfo heartbeat, and survives unplugging: the session reports
// SOURCE_DISCONNECTED and resumes (same session, same epoch, sequence continuing) when the device
// returns. SIGINT/SIGTERM end it cleanly: transfers cancelled and reaped, interface released.
#include <iosfwd>
#include <string>

namespace aspace::stream {

struct UsbCaptureOptions {
  std::string device;          ///< VID:PID[:SERIAL]
  std::string publish;         ///< endpoint to bind
  std::string state;           ///< state endpoint ("" = publish port + 1)
  bool no_state = false;
  std::string session;         ///< "" = "usb-VVVV-PPPP"
  int interface_number = -1;   ///< -1 = first with a bulk/interrupt IN endpoint
  int endpoint_address = -1;   ///< -1 = that interface's first IN endpoint
  bool detach_kernel_driver = false;
  bool wait = false;           ///< wait for the device to appear instead of failing
  double info_interval_s = 1.0;
  int hwm = 10000;
  int transfers = 4;
  int transfer_size = 16384;
  bool quiet = false;
};

/// Runs until SIGINT/SIGTERM (exit status 0). Throws acquisition::usb::UsbError (no such device
/// without --wait, permission denied, busy, bad selector) or std::runtime_error (endpoints) with a
/// message for the user; the command turns those into exit status 1.
int runUsbCapture(const UsbCaptureOptions& options, std::ostream& log);

}  // namespace aspace::stream
