#include "aspace/acquisition/usb/UsbFrameSource.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "aspace/acquisition/usb/UsbError.h"

namespace aspace::acquisition::usb {
namespace {

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

constexpr std::int64_t kRetryPauseNs = 1'000'000'000;  // after a device that is present but unusable

}  // namespace

UsbFrameSource::UsbFrameSource(const UsbDeviceSelector& selector, UsbSourceOptions options)
    : selector_(selector), options_(options), device_(relay_) {
  if (!options_.wait) first_ = usb_.open(selector_);
}

UsbFrameSource::~UsbFrameSource() { stop(); }

void UsbFrameSource::stop() {
  stopped_ = true;
  pump_.reset();  // cancel, reap, release the interface
  device_.detach();
}

bool UsbFrameSource::pausing(int timeout_ms) {
  const std::int64_t left = retry_at_ns_ - nowNs();
  if (left <= 0) return false;
  std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<std::int64_t>(left, std::int64_t(timeout_ms) * 1'000'000)));
  return retry_at_ns_ > nowNs();
}

FrameSource::PumpResult UsbFrameSource::pump(FrameSink& sink, int timeout_ms) {
  if (stopped_) return PumpResult::Ended;
  relay_.target = &sink;
  relay_.delivered = false;
  if (!announced_) {
    announced_ = true;
    sink.onSourceState(proto::SOURCE_DISCONNECTED, "waiting for USB device " + selector_.str());
    return PumpResult::Delivered;
  }
  if (pump_) {
    pump_->handleEvents(timeout_ms);
    if (pump_->state() == UsbPumpState::Running) return relay_.delivered ? PumpResult::Delivered : PumpResult::Idle;
    const bool gone = pump_->state() == UsbPumpState::DeviceGone;
    disconnect(sink, (gone ? "device gone: " : "device failed: ") + pump_->detail() + "; waiting for it to return");
    return PumpResult::Delivered;
  }
  if (pausing(timeout_ms)) return PumpResult::Idle;
  UsbDeviceHandle handle = std::move(first_);
  if (!handle) {
    const std::int64_t deadline = nowNs() + std::int64_t(timeout_ms) * 1'000'000;
    if (!usb_.waitForDevice(selector_, [&] { return nowNs() >= deadline; })) return PumpResult::Idle;
    try {
      handle = usb_.open(selector_);
    } catch (const UsbError& e) {
      // Present but not usable (permissions, busy, a serial mismatch): say so and retry.
      sink.onSourceState(proto::SOURCE_DISCONNECTED, e.what());
      retry_at_ns_ = nowNs() + kRetryPauseNs;
      return PumpResult::Delivered;
    }
  }
  const std::string where = handle.info().summary();
  try {
    pump_ = std::make_unique<UsbTransferPump>(usb_, std::move(handle), options_.pump,
                                              [this](std::span<const std::uint8_t> bytes, std::int64_t completion_ns) {
                                                device_.consume(bytes, completion_ns);
                                              });
    pump_->start();
  } catch (const UsbError& e) {
    pump_.reset();
    // A first open that cannot work at all is the user's to fix now; later, wait for the device.
    if (!options_.wait && device_.counters().frames == 0 && e.kind() != UsbErrorKind::NoDevice) throw;
    sink.onSourceState(proto::SOURCE_DISCONNECTED, e.what());
    retry_at_ns_ = nowNs() + kRetryPauseNs;
    return PumpResult::Delivered;
  }
  sink.onSourceState(proto::SOURCE_CONNECTED, "connected: " + where + ", interface " +
                                                  std::to_string(pump_->interfaceNumber()) + ", endpoint " +
                                                  std::to_string(pump_->endpointAddress()) +
                                                  (pump_->interruptEndpoint() ? " (interrupt)" : " (bulk)"));
  return PumpResult::Delivered;
}

void UsbFrameSource::disconnect(FrameSink& sink, const std::string& why) {
  pump_.reset();  // cancel, reap, release the interface
  device_.detach();
  sink.onSourceState(proto::SOURCE_DISCONNECTED, why);
}

}  // namespace aspace::acquisition::usb
