#include "aspace/acquisition/usb/UsbTransferPump.h"

#include <libusb-1.0/libusb.h>

#include <chrono>
#include <cstdio>

#include "aspace/acquisition/usb/UsbError.h"

namespace aspace::acquisition::usb {
namespace {

std::string libusbError(int code) { return std::string(libusb_error_name(code)) + " (" + libusb_strerror(code) + ")"; }

std::int64_t monotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string hex2(int v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%02x", v);
  return b;
}

}  // namespace

UsbTransferPump::UsbTransferPump(UsbContext& context, UsbDeviceHandle device, UsbPumpOptions options,
                                 ChunkHandler handler)
    : context_(context), device_(std::move(device)), options_(options), handler_(std::move(handler)) {
  if (!device_) throw UsbError(UsbErrorKind::Other, "UsbTransferPump: no device");
  if (options_.transfers < 1 || options_.transfer_size < 1)
    throw std::invalid_argument("UsbTransferPump: transfers and transfer_size must be positive");
  const std::string name = device_.info().idString() + " at " + device_.info().portPathString();
  libusb_device* dev = libusb_get_device(device_.get());
  libusb_config_descriptor* config = nullptr;
  int rc = libusb_get_active_config_descriptor(dev, &config);
  if (rc != 0) throw UsbError(rc == LIBUSB_ERROR_NO_DEVICE ? UsbErrorKind::NoDevice : UsbErrorKind::Other,
                              "USB device " + name + ": cannot read its configuration: " + libusbError(rc));
  std::string seen;
  for (int i = 0; i < config->bNumInterfaces && endpoint_ < 0; ++i) {
    if (config->interface[i].num_altsetting < 1) continue;
    const libusb_interface_descriptor& alt = config->interface[i].altsetting[0];
    for (int e = 0; e < alt.bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = alt.endpoint[e];
      const int type = ep.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK;
      const bool in = (ep.bEndpointAddress & LIBUSB_ENDPOINT_DIR_MASK) == LIBUSB_ENDPOINT_IN;
      seen += "\n  interface " + std::to_string(alt.bInterfaceNumber) + " endpoint " + hex2(ep.bEndpointAddress) +
              (in ? " IN " : " OUT ") +
              (type == LIBUSB_TRANSFER_TYPE_BULK ? "bulk" : type == LIBUSB_TRANSFER_TYPE_INTERRUPT ? "interrupt"
                                                        : type == LIBUSB_TRANSFER_TYPE_ISOCHRONOUS ? "isochronous" : "control");
      if (options_.interface_number >= 0 && alt.bInterfaceNumber != options_.interface_number) continue;
      if (options_.endpoint_address >= 0 && ep.bEndpointAddress != options_.endpoint_address) continue;
      if (!in || (type != LIBUSB_TRANSFER_TYPE_BULK && type != LIBUSB_TRANSFER_TYPE_INTERRUPT)) continue;
      if (endpoint_ >= 0) continue;
      interface_ = alt.bInterfaceNumber;
      endpoint_ = ep.bEndpointAddress;
      interrupt_ = type == LIBUSB_TRANSFER_TYPE_INTERRUPT;
      packet_size_ = ep.wMaxPacketSize;
    }
  }
  libusb_free_config_descriptor(config);
  if (endpoint_ < 0)
    throw UsbError(UsbErrorKind::NoEndpoint,
                   "USB device " + name + " has no bulk or interrupt IN endpoint" +
                       (options_.interface_number >= 0 ? " on interface " + std::to_string(options_.interface_number) : "") +
                       (options_.endpoint_address >= 0 ? " with address " + hex2(options_.endpoint_address) : "") +
                       "; it has:" + (seen.empty() ? std::string(" no endpoints") : seen));

  if (libusb_kernel_driver_active(device_.get(), interface_) == 1) {
    if (!options_.detach_kernel_driver)
      throw UsbError(UsbErrorKind::Busy, "USB device " + name + ": interface " + std::to_string(interface_) +
                                             " is bound to a kernel driver; pass --detach-kernel-driver to take it over");
    rc = libusb_detach_kernel_driver(device_.get(), interface_);
    if (rc != 0) throw UsbError(rc == LIBUSB_ERROR_ACCESS ? UsbErrorKind::Access : UsbErrorKind::Busy,
                                "USB device " + name + ": cannot detach the kernel driver of interface " +
                                    std::to_string(interface_) + ": " + libusbError(rc));
    detached_ = true;
  }
  rc = libusb_claim_interface(device_.get(), interface_);
  if (rc != 0) {
    if (detached_) libusb_attach_kernel_driver(device_.get(), interface_);
    const UsbErrorKind kind = rc == LIBUSB_ERROR_BUSY ? UsbErrorKind::Busy
                              : rc == LIBUSB_ERROR_NO_DEVICE ? UsbErrorKind::NoDevice : UsbErrorKind::Other;
    throw UsbError(kind, "USB device " + name + ": cannot claim interface " + std::to_string(interface_) + ": " +
                             libusbError(rc) + (rc == LIBUSB_ERROR_BUSY ? "; another process or driver holds it" : ""));
  }
  claimed_ = true;
}

UsbTransferPump::~UsbTransferPump() {
  stop();
  // A transfer still in flight after the reap deadline is leaked rather than freed under libusb.
  if (in_flight_ == 0)
    for (libusb_transfer* t : transfers_) libusb_free_transfer(t);
  if (claimed_) libusb_release_interface(device_.get(), interface_);
  if (detached_) libusb_attach_kernel_driver(device_.get(), interface_);
}

void UsbTransferPump::start() {
  if (state_ != UsbPumpState::Idle) return;
  const int size = interrupt_ && packet_size_ > 0 ? packet_size_ : options_.transfer_size;
  buffers_.resize(std::size_t(options_.transfers));
  for (int i = 0; i < options_.transfers; ++i) {
    buffers_[i].resize(std::size_t(size));
    libusb_transfer* t = libusb_alloc_transfer(0);
    if (!t) throw UsbError(UsbErrorKind::Other, "libusb: cannot allocate a transfer");
    transfers_.push_back(t);
    if (interrupt_)
      libusb_fill_interrupt_transfer(t, device_.get(), std::uint8_t(endpoint_), buffers_[i].data(), size, onTransfer, this, 0);
    else
      libusb_fill_bulk_transfer(t, device_.get(), std::uint8_t(endpoint_), buffers_[i].data(), size, onTransfer, this, 0);
    const int rc = libusb_submit_transfer(t);
    if (rc != 0) {
      if (in_flight_ == 0) {
        stopping_ = true;
        throw UsbError(rc == LIBUSB_ERROR_NO_DEVICE ? UsbErrorKind::NoDevice : UsbErrorKind::Other,
                       "USB device " + device_.info().idString() + ": cannot submit a transfer: " + libusbError(rc));
      }
      break;  // run with fewer in flight
    }
    ++in_flight_;
  }
  state_ = UsbPumpState::Running;
}

void UsbTransferPump::onTransfer(libusb_transfer* transfer) {
  static_cast<UsbTransferPump*>(transfer->user_data)->complete(transfer);
}

void UsbTransferPump::fail(UsbPumpState state, std::string why) {
  if (detail_.empty()) detail_ = std::move(why);
  if (state_ == UsbPumpState::Running) state_ = state;
}

void UsbTransferPump::complete(libusb_transfer* t) {
  const std::int64_t now = monotonicNs();  // first thing: the completion timestamp
  --in_flight_;
  bool resubmit = !stopping_ && state_ == UsbPumpState::Running;
  switch (t->status) {
    case LIBUSB_TRANSFER_COMPLETED:
    case LIBUSB_TRANSFER_TIMED_OUT:  // partial data possible
      if (t->actual_length > 0) handler_({t->buffer, std::size_t(t->actual_length)}, now);
      ++counters_.completed;
      counters_.bytes += std::uint64_t(t->actual_length);
      break;
    case LIBUSB_TRANSFER_CANCELLED:
      resubmit = false;
      break;
    case LIBUSB_TRANSFER_NO_DEVICE:
      fail(UsbPumpState::DeviceGone, "device unplugged");
      resubmit = false;
      break;
    default: {  // ERROR, STALL, OVERFLOW: count and retry (no synchronous clear_halt inside a callback)
      ++counters_.errors;
      // Repeated errors without any data mean the device is wedged: give up after 100.
      if (counters_.errors > 100 && counters_.bytes == 0) resubmit = false;
    }
      if (!resubmit && !stopping_) fail(UsbPumpState::Failed, "transfer errors without data");
      break;
  }
  if (!resubmit) return;
  const int rc = libusb_submit_transfer(t);
  if (rc == 0) {
    ++in_flight_;
  } else if (rc == LIBUSB_ERROR_NO_DEVICE) {
    fail(UsbPumpState::DeviceGone, "device unplugged");
  } else {
    fail(UsbPumpState::Failed, "cannot resubmit a transfer: " + libusbError(rc));
  }
}

void UsbTransferPump::handleEvents(int timeout_ms) {
  if (state_ != UsbPumpState::Running) return;
  timeval tv{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  libusb_handle_events_timeout_completed(context_.get(), &tv, nullptr);
}

void UsbTransferPump::stop() {
  stopping_ = true;
  // Cancel whatever is in flight (the others return NOT_FOUND) and reap the cancellations: libusb
  // must not hold a transfer when its buffer goes. A device that never answers gets 2 s.
  if (in_flight_ > 0) {
    for (libusb_transfer* t : transfers_) libusb_cancel_transfer(t);
    const std::int64_t reap_deadline = monotonicNs() + 2'000'000'000;
    while (in_flight_ > 0 && monotonicNs() < reap_deadline) {
      timeval tv{0, 50000};
      libusb_handle_events_timeout_completed(context_.get(), &tv, nullptr);
    }
  }
  if (state_ == UsbPumpState::Running || state_ == UsbPumpState::Idle) state_ = UsbPumpState::Stopped;
}

std::string UsbTransferPump::detail() const { return detail_; }

UsbPumpCounters UsbTransferPump::counters() const { return counters_; }

}  // namespace aspace::acquisition::usb
