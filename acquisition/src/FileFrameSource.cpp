#include "aspace/acquisition/FileFrameSource.h"

#include <cmath>
#include <limits>
#include <stdexcept>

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

  // TODO(integrator): replace this plain linear interpolation by analysis::Resampler (branch `body`)
  // once it is merged; keep the rule that a sample next to a missing one is missing.
  const double duration_s = (src.frameCount() - 1) / src.rate_hz;
  const int frames = static_cast<int>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
  const int markers = src.markerCount();
  const bool has_residual = src.residual.rows() == src.frameCount() && src.residual.cols() == markers;
  resampled_.labels = src.labels;
  resampled_.rate_hz = rate_hz;
  resampled_.resize(frames, markers);
  resampled_.residual.resize(frames, markers);
  source_frame_.resize(frames);
  start_time_s_ = recording.timeOfRow(0);
  for (int k = 0; k < frames; ++k) {
    const double u = k * src.rate_hz / rate_hz;  // position in source rows
    int i = static_cast<int>(std::floor(u + 1e-9));
    double w = u - i;
    if (w < 1e-9) w = 0.0;
    if (i >= src.frameCount() - 1) {
      i = src.frameCount() - 1;
      w = 0.0;
    }
    source_frame_[k] = recording.first_frame + static_cast<long long>(std::llround(u));
    for (int m = 0; m < markers; ++m) {
      const bool missing = src.isMissing(i, m) || (w > 0.0 && src.isMissing(i + 1, m));
      if (missing) {
        resampled_.setMissing(k, m);
        resampled_.residual(k, m) = -1.0f;
        continue;
      }
      Eigen::Vector3d p = src.position(i, m);
      if (w > 0.0) p = (1.0 - w) * p + w * src.position(i + 1, m);
      resampled_.setPosition(k, m, p);
      resampled_.residual(k, m) = (w == 0.0 && has_residual) ? src.residual(i, m) : 0.0f;
    }
  }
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
  info.set_marker_set("");  // recordings do not name their marker set
  info.set_source_rate_hz(source_rate_hz_);
  info.set_frame_count(static_cast<std::uint64_t>(framesPerPass()));
  info.set_looping(looping);
  return info;
}

void FileFrameSource::fill(int k, std::uint32_t pass, proto::MarkerFrame& out) const {
  const int markers = resampled_.markerCount();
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
