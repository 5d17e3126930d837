#include "aspace/stream/UsbCapture.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "aspace/acquisition/DeviceFrameSource.h"
#include "aspace/acquisition/usb/UsbContext.h"
#include "aspace/acquisition/usb/UsbError.h"
#include "aspace/acquisition/usb/UsbTransferPump.h"
#include "aspace/stream/DevicePublisher.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/StateServer.h"

namespace aspace::stream {

using namespace aspace::acquisition;
using namespace aspace::acquisition::usb;

int runUsbCapture(const UsbCaptureOptions& o, std::ostream& log) {
  ShutdownSignal::install();
  const UsbDeviceSelector selector = UsbDeviceSelector::parse(o.device);
  std::string session = o.session;
  if (session.empty()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "usb-%04x-%04x", selector.vendor_id, selector.product_id);
    session = buf;
  }
  UsbContext usb;
  // Fail before binding anything when the device is absent and we were not asked to wait.
  UsbDeviceHandle first;
  if (!o.wait) first = usb.open(selector);

  const std::uint64_t epoch = static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  zmq::context_t context(1);
  Publisher publisher(context, o.publish, PublisherOptions{o.hwm, 1000});
  std::unique_ptr<StateServer> state;
  if (!o.no_state) state = std::make_unique<StateServer>(context, o.state.empty() ? Endpoint::withPortOffset(o.publish, 1) : o.state);
  StateCache cache;
  DevicePublisher sink(publisher, &cache, session, "usb " + selector.str(), epoch);
  DeviceFrameSource source(sink);
  // One lock for the sockets, the cache and the source: the event thread publishes frames, this
  // thread serves the state endpoint and the heartbeat.
  std::mutex lock;
  if (!o.quiet) {
    log << "capture: usb " << selector.str() << " as session " << session << ", publishing on " << publisher.endpoint();
    if (state) log << ", state on " << state->endpoint();
    log << " (libusb " << UsbContext::libusbVersion() << ", hot-plug " << (UsbContext::hasHotplug() ? "yes" : "polling") << ")\n";
  }

  std::int64_t next_info = 0;
  auto housekeeping = [&] {
    std::lock_guard guard(lock);
    if (state) state->serve(cache, 0);
    publisher.pollSubscriptions(0);
    const std::int64_t now = MonotonicClock::nowNs();
    if (now >= next_info) {
      sink.updateCounters(source);
      sink.publishInfo();
      next_info = now + std::int64_t(o.info_interval_s * 1e9);
    }
  };
  auto setState = [&](proto::SourceState s, const std::string& detail) {
    std::lock_guard guard(lock);
    sink.updateCounters(source);
    sink.setSourceState(s, detail);
    if (!o.quiet) log << "capture: " << detail << "\n";
  };

  setState(proto::SOURCE_DISCONNECTED, "waiting for USB device " + selector.str());
  const auto stopRequested = [&] {
    housekeeping();
    return ShutdownSignal::requested();
  };

  while (!ShutdownSignal::requested()) {
    UsbDeviceHandle handle = std::move(first);
    if (!handle) {
      if (!usb.waitForDevice(selector, stopRequested)) break;
      try {
        handle = usb.open(selector);
      } catch (const UsbError& e) {
        // Present but not usable (permissions, busy, a serial mismatch): say so in the state and retry.
        setState(proto::SOURCE_DISCONNECTED, e.what());
        for (int i = 0; i < 10 && !stopRequested(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
    }
    const std::string where = handle.info().summary();
    UsbPumpOptions po;
    po.interface_number = o.interface_number;
    po.endpoint_address = o.endpoint_address;
    po.detach_kernel_driver = o.detach_kernel_driver;
    po.transfers = o.transfers;
    po.transfer_size = o.transfer_size;
    std::unique_ptr<UsbTransferPump> pump;
    try {
      pump = std::make_unique<UsbTransferPump>(usb, std::move(handle), po,
                                               [&](std::span<const std::uint8_t> bytes, std::int64_t completion_ns) {
                                                 std::lock_guard guard(lock);
                                                 source.consume(bytes, completion_ns);
                                               });
      pump->start();
    } catch (const UsbError& e) {
      if (!o.wait && sink.framesPublished() == 0 && e.kind() != UsbErrorKind::NoDevice) throw;
      setState(proto::SOURCE_DISCONNECTED, e.what());
      pump.reset();
      for (int i = 0; i < 10 && !stopRequested(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    setState(proto::SOURCE_CONNECTED, "connected: " + where + ", interface " + std::to_string(pump->interfaceNumber()) +
                                          ", endpoint " + std::to_string(pump->endpointAddress()) +
                                          (pump->interruptEndpoint() ? " (interrupt)" : " (bulk)"));
    while (pump->state() == UsbPumpState::Running && !ShutdownSignal::requested()) {
      housekeeping();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const UsbPumpState ended = pump->state();
    const std::string why = pump->detail();
    pump.reset();  // cancel, reap, release the interface
    {
      std::lock_guard guard(lock);
      source.detach();
    }
    if (ShutdownSignal::requested()) break;
    setState(proto::SOURCE_DISCONNECTED, (ended == UsbPumpState::DeviceGone ? "device gone: " : "device failed: ") + why +
                                             "; waiting for it to return");
  }
  setState(proto::SOURCE_DISCONNECTED, "capture stopped");
  if (!o.quiet) {
    const auto& c = source.counters();
    log << "capture: stopped by signal, " << sink.framesPublished() << " frames published, " << c.gaps
        << " device gaps (" << c.frames_lost << " frames lost), " << c.invalid << " invalid messages, "
        << source.decoder().counters().skipped_bytes << " bytes skipped\n";
  }
  return 0;
}

}  // namespace aspace::stream
