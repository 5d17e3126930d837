#pragma once
// aspace::acquisition::usb — the thin libusb-1.0 layer: context and enumeration (UsbContext),
// device selection (UsbDeviceSelector), and asynchronous IN transfers whose events the caller handles
// (UsbTransferPump) whose completed bytes go to the shared DeviceFrameSource path.
// UsbError: what a user meets (no such device, permission denied, busy, gone), with a message
// that says what to do about it.
#include <stdexcept>
#include <string>

namespace aspace::acquisition::usb {

enum class UsbErrorKind { NotFound, BadSelector, Access, Busy, NoDevice, NoEndpoint, Other };

class UsbError : public std::runtime_error {
 public:
  UsbError(UsbErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  UsbErrorKind kind() const { return kind_; }

 private:
  UsbErrorKind kind_;
};

}  // namespace aspace::acquisition::usb
