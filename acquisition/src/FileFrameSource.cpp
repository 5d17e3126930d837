#include "aspace/acquisition/FileFrameSource.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "aspace/analysis/Resampler.h"

namespace aspace::acquisition {

FileFrameSource::FileFrameSource(const Recording& recording, double rate_hz)
    : file_(recording.file), subject_(recording.subject), format_(recording.format),
      up_axis_(recording.declared_up_axis), source_rate_hz_(recording.rate()) {
  const auto& src = recording.markers;
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument(file_ + ": output rate must be positive, found " + std::to_string(rate_hz));
  if (!(src.rate_hz > 0.0) || !std::isfinite(src.rate_hz))
    throw std::invalid_argument(file_ + ": recording rate must be positive, found " + std::to_string(src.rate_hz));
  if (src.frameCount() < 1 || src.markerCount() < 1)
    throw std::invalid_argument(file_ + ": nothing to replay (" + std::to_string(src.frameCount()) + " frames, " +
                                std::to_string(src.markerCount()) + " markers)");
  if (src.missing.rows() != src.frameCount() || src.missing.cols() != src.markerCount() ||
      src.positions.cols() != 3 * src.markerCount())
    throw std::invalid_argument(file_ + ": marker storage does not match its labels");

  // The resampler gives nothing outside [1 Hz, 100 kHz] (rates no motion capture has: a corrupt
  // header field); say so rather than replay an empty recording.
  auto rateText = [](double hz) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", hz);
    return std::string(buf);
  };
  if (!(src.rate_hz >= 1.0 && src.rate_hz <= 1e5))
    throw std::invalid_argument(file_ + ": recording rate " + rateText(src.rate_hz) +
                                " Hz is outside 1 Hz - 100 kHz, so it cannot be resampled (a corrupt rate field?)");
  if (!(rate_hz >= 1.0 && rate_hz <= 1e5))
    throw std::invalid_argument(file_ + ": output rate " + rateText(rate_hz) + " Hz is outside 1 Hz - 100 kHz");
  const analysis::Resampler resampler(rate_hz);
  const double samples = double(resampler.outputFrames(src.frameCount(), src.rate_hz)) * src.markerCount();
  if (resampler.outputFrames(src.frameCount(), src.rate_hz) < 1 || samples > double(kMaxOutputSamples))
    throw std::invalid_argument(file_ + ": " + std::to_string(src.frameCount()) + " frames at " + rateText(src.rate_hz) +
                                " Hz resample to more than " + std::to_string(kMaxOutputSamples) +
                                " samples at " + rateText(rate_hz) + " Hz; refusing to allocate");
  // Cubic Hermite resampling (analysis::Resampler): valid samples on the output grid are copied
  // exactly, gaps up to 0.1 s are bridged, longer ones stay missing.
  resampled_ = resampler.resample(src);
  const int frames = resampled_.frameCount();
  const int markers = resampled_.markerCount();
  if (resampled_.residual.rows() != frames || resampled_.residual.cols() != markers) {
    // The source had no residuals: -1 where missing, 0 (unknown) elsewhere.
    resampled_.residual.resize(frames, markers);
    for (int k = 0; k < frames; ++k)
      for (int m = 0; m < markers; ++m) resampled_.residual(k, m) = resampled_.isMissing(k, m) ? -1.0f : 0.0f;
  }
  source_frame_.resize(frames);
  for (int k = 0; k < frames; ++k)
    source_frame_[k] = recording.first_frame + static_cast<long long>(std::llround(k * src.rate_hz / rate_hz));
  start_time_s_ = recording.timeOfRow(0);
}

proto::SessionInfo FileFrameSource::sessionInfo(const std::string& session, bool looping) const {
  proto::SessionInfo info;
  info.set_session(session);
  info.set_source(proto::SOURCE_FILE);
  info.set_source_name(file_);
  for (const auto& label : resampled_.labels) info.add_labels(label);
  info.set_rate_hz(resampled_.rate_hz);
  info.set_units("m");
  if (up_axis_ != 0) info.set_up_axis(std::string(1, up_axis_));
  info.set_subject(subject_);
  info.set_marker_set(marker_set_);  // recordings do not name theirs: the capture chooses or is told
  info.set_marker_set_json(marker_set_json_);
  info.set_source_rate_hz(source_rate_hz_);
  info.set_frame_count(static_cast<std::uint64_t>(framesPerPass()));
  info.set_looping(looping);
  return info;
}

FrameSource::PumpResult FileFrameSource::pump(FrameSink& sink, int) {
  if (stopped_) return PumpResult::Ended;
  if (!described_) {
    described_ = true;
    sink.onDescriptor(sessionInfo("", looping_));
    return PumpResult::Delivered;
  }
  if (next_frame_ == framesPerPass()) {
    if (!looping_) return PumpResult::Ended;
    next_frame_ = 0;
    ++pass_;
  }
  fill(next_frame_++, pass_, frame_);
  sink.onFrame(frame_);
  return next_frame_ == framesPerPass() && !looping_ ? PumpResult::Ended : PumpResult::Delivered;
}

void FileFrameSource::fill(int k, std::uint32_t pass, proto::MarkerFrame& out) const {
  const int markers = resampled_.markerCount();
  out.set_capture_ns(0);  // no capture clock: the publisher stamps the release
  out.set_frame(static_cast<std::uint32_t>(k));
  out.set_pass(pass);
  out.set_source_frame(source_frame_[k]);
  out.set_time_s(start_time_s_ + k / resampled_.rate_hz);
  auto* xyz = out.mutable_xyz();
  auto* missing = out.mutable_missing();
  auto* residual = out.mutable_residual();
  xyz->Resize(3 * markers, 0.0f);  // Resize keeps capacity: no allocation after the first frame
  missing->Resize(markers, false);
  residual->Resize(markers, 0.0f);
  const double* row = resampled_.positions.row(k).data();
  for (int j = 0; j < 3 * markers; ++j) xyz->Set(j, static_cast<float>(row[j]));
  for (int m = 0; m < markers; ++m) {
    missing->Set(m, resampled_.isMissing(k, m));
    residual->Set(m, resampled_.residual(k, m));
  }
}

}  // namespace aspace::acquisition
