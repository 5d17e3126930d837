#pragma once
// UsbTransferPump: claims one interface of an opened device and keeps several asynchronous bulk
// or interrupt IN transfers in flight on a dedicated libusb event thread. Each completed
// transfer's bytes go to the handler, stamped with the host monotonic time of completion, on the
// event thread. On unplug (or a fatal transfer error) it stops resubmitting and reports the
// state; stop() cancels and reaps every transfer, releases the interface and re-attaches a kernel
// driver it detached. Nothing here decodes: the handler is DeviceFrameSource::consume's caller.
#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <thread>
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

  /// Submits the transfers and starts the event thread. Throws UsbError when none can be submitted.
  void start();
  /// Cancels and reaps all transfers, joins the event thread, releases the interface. Idempotent.
  void stop();

  UsbPumpState state() const { return state_.load(); }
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
  void eventLoop();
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
  int in_flight_ = 0;  // event thread only (after start)
  std::atomic<UsbPumpState> state_{UsbPumpState::Idle};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
  mutable std::mutex mutex_;  // guards detail_ and counters_
  std::string detail_;
  UsbPumpCounters counters_;
};

}  // namespace aspace::acquisition::usb
