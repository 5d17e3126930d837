#pragma once
// FileFrameSource: the recorded-file replayer's source. Turns a Recording into wire MarkerFrames
// at a fixed output rate (30 Hz), standing in for a live optical system. Resampling is done once,
// up front, so producing a frame is a copy into reused message storage. As a FrameSource it is
// Recorded: the caller paces it, one frame per pump(), again from the start when looping.
#include <cstdint>
#include <string>

#include "aspace/acquisition/FrameSource.h"
#include "aspace/acquisition/Recording.h"
#include "aspace/analysis/MarkerSequence.h"
#include "aspace/wire.pb.h"

namespace aspace::acquisition {

class FileFrameSource : public FrameSource {
 public:
  /// Resamples `recording` to `rate_hz` with analysis::Resampler (cubic Hermite; gaps up to 0.1 s
  /// bridged, longer gaps stay missing; samples on the output grid copied exactly). Throws std::invalid_argument naming the file when the
  /// recording has no frames, no markers or a rate outside [1 Hz, 100 kHz], or rate_hz is outside
  /// that range, or the output would exceed kMaxOutputSamples.
  FileFrameSource(const Recording& recording, double rate_hz = 30.0);
  /// Most marker samples (frames x markers) a resampled recording may hold (~4 GB of storage):
  /// far beyond a real trial, so only a corrupt rate or count meets it.
  static constexpr std::uint64_t kMaxOutputSamples = 1ull << 27;

  /// Frames in one pass of the file at the output rate: floor(duration * rate) + 1.
  int framesPerPass() const { return resampled_.frameCount(); }
  double rate() const { return resampled_.rate_hz; }
  /// Output frames at the output rate (positions in metres, NaN + flag where missing).
  const analysis::MarkerSequence& resampled() const { return resampled_; }

  /// SessionInfo for this source (schema, epoch and published_ns are the publisher's to fill).
  proto::SessionInfo sessionInfo(const std::string& session, bool looping) const;
  /// Fills frame k (0 <= k < framesPerPass) of pass `pass`: frame, pass, source_frame, time_s,
  /// xyz, missing, residual. Session, sequence, epoch and clocks are the publisher's to fill.
  void fill(int k, std::uint32_t pass, proto::MarkerFrame& out) const;

  // FrameSource: the descriptor first, then frame 0, 1, ... of pass 0 (and of every next pass when
  // looping); Ended after the last frame of a pass that does not loop.
  void setLooping(bool looping) { looping_ = looping; }
  /// The marker set SessionInfo names (wire 1.4): a preset's name, or a user set's name with the
  /// JSON text of its file. Default: none (the receiver chooses from the labels).
  void setMarkerSet(std::string name, std::string json = {}) {
    marker_set_ = std::move(name);
    marker_set_json_ = std::move(json);
  }
  Timing timing() const override { return Timing::Recorded; }
  std::string name() const override { return file_; }
  PumpResult pump(FrameSink& sink, int timeout_ms) override;
  void stop() override { stopped_ = true; }

 private:
  analysis::MarkerSequence resampled_;
  std::vector<long long> source_frame_;  // nearest file frame number per output frame
  double start_time_s_ = 0.0;
  std::string file_;
  std::string subject_;
  std::string format_;
  char up_axis_ = 0;
  double source_rate_hz_ = 0.0;
  std::string marker_set_, marker_set_json_;
  // Cursor of pump().
  proto::MarkerFrame frame_;
  bool looping_ = false;
  bool described_ = false;
  bool stopped_ = false;
  int next_frame_ = 0;
  std::uint32_t pass_ = 0;
};

}  // namespace aspace::acquisition
