#pragma once
// UsbDeviceHandle: an opened device (libusb_device_handle), closed on destruction, with the
// enumeration facts of the device it refers to.
#include <utility>

#include "aspace/acquisition/usb/UsbDeviceInfo.h"

struct libusb_device_handle;

namespace aspace::acquisition::usb {

class UsbDeviceHandle {
 public:
  UsbDeviceHandle() = default;
  UsbDeviceHandle(libusb_device_handle* handle, UsbDeviceInfo info) : handle_(handle), info_(std::move(info)) {}
  UsbDeviceHandle(UsbDeviceHandle&& o) noexcept : handle_(std::exchange(o.handle_, nullptr)), info_(std::move(o.info_)) {}
  UsbDeviceHandle& operator=(UsbDeviceHandle&& o) noexcept {
    if (this != &o) {
      close();
      handle_ = std::exchange(o.handle_, nullptr);
      info_ = std::move(o.info_);
    }
    return *this;
  }
  UsbDeviceHandle(const UsbDeviceHandle&) = delete;
  UsbDeviceHandle& operator=(const UsbDeviceHandle&) = delete;
  ~UsbDeviceHandle() { close(); }

  void close();
  libusb_device_handle* get() const { return handle_; }
  explicit operator bool() const { return handle_ != nullptr; }
  const UsbDeviceInfo& info() const { return info_; }

 private:
  libusb_device_handle* handle_ = nullptr;
  UsbDeviceInfo info_;
};

}  // namespace aspace::acquisition::usb
