#pragma once
// DeviceFrameEncoder: writes messages in the device framing (DeviceProtocol.h). It is what device
// firmware does, kept here as the reference implementation for tests, the fuzz seed generator,
// benchmarks and any test gadget, so all of them emit exactly the documented bytes.
#include <cstdint>
#include <span>
#include <string>

#include "aspace/acquisition/DeviceProtocol.h"
#include "aspace/wire.pb.h"

namespace aspace::acquisition {

class DeviceFrameEncoder {
 public:
  /// Appends one framed message to `out`. Throws std::length_error when the payload exceeds
  /// DeviceProtocol::kMaxPayload.
  static void append(DeviceMessageType type, std::uint32_t counter, std::span<const std::uint8_t> payload,
                     std::string& out);
  /// Serialises `info` / `frame` and appends it framed.
  static void appendDescriptor(const proto::SessionInfo& info, std::string& out);
  static void appendFrame(std::uint32_t counter, const proto::MarkerFrame& frame, std::string& out);
};

}  // namespace aspace::acquisition
