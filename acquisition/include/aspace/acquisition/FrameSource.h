#pragma once
// FrameSource: anything that yields marker frames — a recording replayed, a USB device, a network
// motion-capture system. Every source says up front what it measures (a descriptor: labels in
// frame order, rate, units, up axis, subject, marker set), then hands over frames with the source's
// own timestamps and missing markers flagged, tells when a live device goes away or comes back, and
// says when it has ended. stream::CaptureLoop drives any source into the bus the same way, so adding
// a source is writing this interface and nothing in stream/.
//
// Inputs: the recording or device. Outputs: calls on a FrameSink, on the thread that calls pump().
#include <cstdint>
#include <string>

#include "aspace/wire.pb.h"

namespace aspace::acquisition {

/// Receives what a source produces, always on the thread that called FrameSource::pump().
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  /// What the source measures: labels, rate_hz, units ("m"), up_axis, subject, marker_set,
  /// source kind and name, source_rate_hz, frame_count, looping. Before the first frame, and again
  /// whenever it changes. Session, epoch and clocks are the publisher's.
  virtual void onDescriptor(const proto::SessionInfo& descriptor) = 0;
  /// One frame consistent with the last descriptor: frame, pass, source_frame, time_s, xyz (metres,
  /// NaN where missing), missing, residual; capture_ns is the source's own timestamp (monotonic ns;
  /// 0 for recordings, whose release time the publisher stamps). The sink may modify it.
  virtual void onFrame(proto::MarkerFrame& frame) = 0;
  /// A live source attached (SOURCE_CONNECTED) or lost (SOURCE_DISCONNECTED), with the reason.
  virtual void onSourceState(proto::SourceState state, const std::string& detail) = 0;
};

/// What a source counted on its side of the wire (all zero for recordings).
struct SourceCounters {
  std::uint64_t frames = 0;       ///< frames handed to the sink
  std::uint64_t gaps = 0;         ///< forward jumps of the source's own frame counter
  std::uint64_t frames_lost = 0;  ///< counter values skipped by those jumps
  std::uint64_t errors = 0;       ///< messages the source rejected (framing, checks, parsing)
};

class FrameSource {
 public:
  /// Recorded: every pump() delivers exactly the next frame, so the caller sets the pace (and may
  /// ask as fast as it likes). Live: frames come when the device sends them; pump() waits for them.
  enum class Timing { Recorded, Live };
  enum class PumpResult {
    Delivered,  ///< at least one call reached the sink
    Idle,       ///< nothing happened within the timeout (live only)
    Ended       ///< no more frames, ever (end of a recording, or stop()); this call may have
                ///< delivered the last one
  };

  virtual ~FrameSource() = default;
  virtual Timing timing() const = 0;
  /// What was opened, as SessionInfo.source_name carries it: a file path, "usb 1209:0001".
  virtual std::string name() const = 0;
  /// SessionInfo.source: SOURCE_FILE for recordings, SOURCE_DEVICE for live systems.
  proto::SourceKind kind() const { return timing() == Timing::Recorded ? proto::SOURCE_FILE : proto::SOURCE_DEVICE; }
  /// Recorded sources: delivers the descriptor (first call) and the next frame; timeout_ms is not
  /// used. Live sources: waits up to timeout_ms for the device and delivers what it sent (device
  /// attach/detach included). Errors a source can survive are counted, never thrown; what it cannot
  /// survive (the device can never be opened, say) is thrown with a message for the user.
  virtual PumpResult pump(FrameSink& sink, int timeout_ms) = 0;
  virtual SourceCounters counters() const { return {}; }
  /// Releases the device; pump() returns Ended afterwards.
  virtual void stop() {}
};

}  // namespace aspace::acquisition
