#include "aspace/acquisition/DeviceFrameSource.h"

#include <cmath>
#include <limits>

namespace aspace::acquisition {

DeviceFrameSource::DeviceFrameSource(FrameSink& sink, std::size_t max_payload)
    : sink_(&sink), decoder_(max_payload) {}

void DeviceFrameSource::consume(std::span<const std::uint8_t> bytes, std::int64_t completion_ns) {
  decoder_.feed(bytes, [&](const DeviceMessage& m) { onMessage(m, completion_ns); });
}

SourceCounters DeviceFrameSource::sourceCounters() const {
  const auto& d = decoder_.counters();
  return {counters_.frames, counters_.gaps, counters_.frames_lost,
          counters_.invalid + counters_.before_descriptor + d.bad_header + d.bad_payload + d.bad_length + d.bad_version};
}

void DeviceFrameSource::detach() {
  decoder_.reset();
  has_counter_ = false;
}

void DeviceFrameSource::invalid(std::string why) {
  ++counters_.invalid;
  last_error_ = std::move(why);
}

void DeviceFrameSource::onMessage(const DeviceMessage& message, std::int64_t completion_ns) {
  if (message.type == DeviceMessageType::Descriptor) acceptDescriptor(message);
  else acceptFrame(message, completion_ns);
}

void DeviceFrameSource::acceptDescriptor(const DeviceMessage& message) {
  if (!incoming_descriptor_.ParseFromArray(message.payload.data(), static_cast<int>(message.payload.size())))
    return invalid("descriptor: payload is not a serialised aspace.proto.SessionInfo");
  const auto& d = incoming_descriptor_;
  if (d.labels_size() == 0) return invalid("descriptor: expected at least one marker label, found none");
  if (!(std::isfinite(d.rate_hz()) && d.rate_hz() > 0))
    return invalid("descriptor: expected a positive frame rate, found " + std::to_string(d.rate_hz()));
  if (!d.units().empty() && d.units() != "m")
    return invalid("descriptor: expected units \"m\", found \"" + d.units() + "\"");
  descriptor_.Swap(&incoming_descriptor_);
  descriptor_.set_units("m");
  descriptor_.set_source(proto::SOURCE_DEVICE);
  if (!(descriptor_.source_rate_hz() > 0)) descriptor_.set_source_rate_hz(descriptor_.rate_hz());
  descriptor_.set_frame_count(0);  // live: no end known
  descriptor_.set_looping(false);
  has_descriptor_ = true;
  ++counters_.descriptors;
  sink_->onDescriptor(descriptor_);
}

void DeviceFrameSource::countCounter(std::uint32_t counter) {
  if (has_counter_) {
    const std::uint32_t expected = last_counter_ + 1;  // wraps at 2^32 like the device's counter
    const std::uint32_t ahead = counter - expected;
    if (ahead != 0) {
      if (ahead < 0x80000000u) {
        ++counters_.gaps;
        counters_.frames_lost += ahead;
      } else {
        ++counters_.counter_resets;  // behind: the device renumbered, start a new baseline
      }
    }
  }
  has_counter_ = true;
  last_counter_ = counter;
}

void DeviceFrameSource::acceptFrame(const DeviceMessage& message, std::int64_t completion_ns) {
  if (!frame_.ParseFromArray(message.payload.data(), static_cast<int>(message.payload.size())))
    return invalid("frame " + std::to_string(message.counter) + ": payload is not a serialised aspace.proto.MarkerFrame");
  if (!has_descriptor_) {
    ++counters_.before_descriptor;
    last_error_ = "frame " + std::to_string(message.counter) + ": arrived before any descriptor";
    return;
  }
  const int markers = descriptor_.labels_size();
  if (frame_.xyz_size() != 3 * markers)
    return invalid("frame " + std::to_string(message.counter) + ": expected " + std::to_string(3 * markers) +
                   " xyz values for " + std::to_string(markers) + " markers, found " + std::to_string(frame_.xyz_size()));
  if (frame_.missing_size() != 0 && frame_.missing_size() != markers)
    return invalid("frame " + std::to_string(message.counter) + ": expected " + std::to_string(markers) +
                   " missing flags (or none), found " + std::to_string(frame_.missing_size()));
  if (frame_.residual_size() != 0 && frame_.residual_size() != markers)
    return invalid("frame " + std::to_string(message.counter) + ": expected " + std::to_string(markers) +
                   " residuals (or none), found " + std::to_string(frame_.residual_size()));
  countCounter(message.counter);
  // Missing is data: derive the flags from NaN when the device sent none, and make every flagged
  // sample NaN, so a flagged marker can never be read as a position.
  const bool derive = frame_.missing_size() == 0;
  const bool residuals = frame_.residual_size() == markers;
  if (derive) frame_.mutable_missing()->Resize(markers, false);
  float* xyz = frame_.mutable_xyz()->mutable_data();
  for (int m = 0; m < markers; ++m) {
    const bool nan = std::isnan(xyz[3 * m]) || std::isnan(xyz[3 * m + 1]) || std::isnan(xyz[3 * m + 2]);
    if (derive) frame_.set_missing(m, nan);
    if (frame_.missing(m) || nan) {
      frame_.set_missing(m, true);
      xyz[3 * m] = xyz[3 * m + 1] = xyz[3 * m + 2] = std::numeric_limits<float>::quiet_NaN();
      if (residuals) frame_.set_residual(m, -1.0f);
    }
  }
  frame_.set_source_frame(message.counter);
  frame_.set_frame(static_cast<std::uint32_t>(counters_.frames));  // live: frames since the source began
  frame_.set_pass(0);
  frame_.set_capture_ns(completion_ns);
  frame_.mutable_latency()->set_capture_ns(completion_ns);
  ++counters_.frames;
  sink_->onFrame(frame_);
}

}  // namespace aspace::acquisition
