#pragma once
// UsbTransferPump: claims one interface of an opened device and keeps several asynchronous bulk
// or interrupt IN transfers in flight. Events are handled on the caller's thread (handleEvents),
// so each completed transfer's bytes reach the handler, stamped with the host monotonic time of
// completion, with no thread hop and no lock. On unplug (or a fatal transfer error) it stops resubmitting and reports the
// state; stop() cancels and reaps every transfer, releases the interface and re-attaches a kernel
// driver it detached. Nothing here decodes: the handler is DeviceFrameSource::consume's caller.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "aspace/acquisition/usb/UsbContext.h"
#include "aspace/acquisition/usb/UsbDeviceHandle.h"

struct libusb_transfer;

namespace aspace::acquisition::usb {

struct UsbPumpOptions {
  int interface_number = -1;   ///< -1: the first interface with a bulk or interrupt IN endpoint
  int endpoint_address = -1;   ///< -1: that interface's first such endpoint (e.g. 0x81)
  bool detach_kernel_driver = false;  ///< take the interface from a bound kernel driver
  int transfers = 4;           ///< in flight at once
  int transfer_size = 16384;   ///< bytes per bulk transfer (interrupt: wMaxPacketSize)
};

enum class UsbPumpState { Idle, Running, DeviceGone, Failed, Stopped };

struct UsbPumpCounters {
  std::uint64_t completed = 0;   ///< transfers completed with data or empty
  std::uint64_t bytes = 0;
  std::uint64_t errors = 0;      ///< transfer errors / stalls that were retried
};

class UsbTransferPump {
 public:
  using ChunkHandler = std::function<void(std::span<const std::uint8_t> bytes, std::int64_t completion_ns)>;

  /// Finds the endpoint, detaches the kernel driver when allowed, claims the interface. Throws
  /// UsbError: NoEndpoint (lists what the device has), Busy (kernel driver or another process),
  /// NoDevice, Other.
  UsbTransferPump(UsbContext& context, UsbDeviceHandle device, UsbPumpOptions options, ChunkHandler handler);
  ~UsbTransferPump();
  UsbTransferPump(const UsbTransferPump&) = delete;
  UsbTransferPump& operator=(const UsbTransferPump&) = delete;

  /// Submits the transfers. Throws UsbError when none can be submitted.
  void start();
  /// Handles libusb events for up to timeout_ms on this thread: completions call the handler and
  /// are resubmitted. Does nothing once the pump is not running.
  void handleEvents(int timeout_ms);
  /// Cancels and reaps all transfers. Idempotent; the destructor releases the interface.
  void stop();

  UsbPumpState state() const { return state_; }
  /// Why the pump is not running ("" while running).
  std::string detail() const;
  const UsbDeviceInfo& device() const { return device_.info(); }
  int interfaceNumber() const { return interface_; }
  int endpointAddress() const { return endpoint_; }
  bool interruptEndpoint() const { return interrupt_; }
  UsbPumpCounters counters() const;

 private:
  static void onTransfer(libusb_transfer* transfer);
  void complete(libusb_transfer* transfer);
  void fail(UsbPumpState state, std::string why);

  UsbContext& context_;
  UsbDeviceHandle device_;
  UsbPumpOptions options_;
  ChunkHandler handler_;
  int interface_ = -1;
  int endpoint_ = -1;
  bool interrupt_ = false;
  int packet_size_ = 0;
  bool claimed_ = false;
  bool detached_ = false;
  std::vector<libusb_transfer*> transfers_;
  std::vector<std::vector<std::uint8_t>> buffers_;
  int in_flight_ = 0;
  UsbPumpState state_ = UsbPumpState::Idle;
  bool stopping_ = false;
  std::string detail_;
  UsbPumpCounters counters_;
};

}  // namespace aspace::acquisition::usb
