#pragma once
// UsbFrameSource: a USB device as a live FrameSource (`aspace capture --usb VID:PID[:SERIAL]`).
// Opens the device (or waits for it), claims its IN endpoint, and turns each completed transfer
// into descriptors and frames through DeviceFrameSource, all on the thread that calls pump(). It
// survives unplugging: the sink hears SOURCE_DISCONNECTED with the reason, and the same source
// resumes (frame numbering continuing) when the device returns. Framing: docs/usb-device-protocol.md.
#include <memory>
#include <string>

#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/FrameSource.h"
#include "aspace/acquisition/usb/UsbContext.h"
#include "aspace/acquisition/usb/UsbDeviceSelector.h"
#include "aspace/acquisition/usb/UsbTransferPump.h"

namespace aspace::acquisition::usb {

struct UsbSourceOptions {
  UsbPumpOptions pump;  ///< interface, endpoint, kernel driver, transfers in flight
  bool wait = false;    ///< wait for the device to appear instead of failing when it is absent
};

class UsbFrameSource : public FrameSource {
 public:
  /// Without options.wait, opens the device at once and throws UsbError (not found, permission
  /// denied with the udev rule, busy) so a command fails before binding anything.
  UsbFrameSource(const UsbDeviceSelector& selector, UsbSourceOptions options);
  ~UsbFrameSource() override;

  Timing timing() const override { return Timing::Live; }
  std::string name() const override { return "usb " + selector_.str(); }
  PumpResult pump(FrameSink& sink, int timeout_ms) override;
  SourceCounters counters() const override { return device_.sourceCounters(); }
  void stop() override;

  const DeviceFrameSource& device() const { return device_; }

 private:
  // Notes whether DeviceFrameSource handed anything on during a pump().
  class Relay : public FrameSink {
   public:
    void onDescriptor(const proto::SessionInfo& descriptor) override {
      delivered = true;
      target->onDescriptor(descriptor);
    }
    void onFrame(proto::MarkerFrame& frame) override {
      delivered = true;
      target->onFrame(frame);
    }
    void onSourceState(proto::SourceState state, const std::string& detail) override { target->onSourceState(state, detail); }
    FrameSink* target = nullptr;
    bool delivered = false;
  };
  void disconnect(FrameSink& sink, const std::string& why);
  bool pausing(int timeout_ms);  // true while a retry pause is still running

  UsbDeviceSelector selector_;
  UsbSourceOptions options_;
  UsbContext usb_;
  UsbDeviceHandle first_;  // opened by the constructor when not waiting
  std::unique_ptr<UsbTransferPump> pump_;
  Relay relay_;
  DeviceFrameSource device_;
  std::int64_t retry_at_ns_ = 0;
  bool announced_ = false;
  bool stopped_ = false;
};

}  // namespace aspace::acquisition::usb
