#include "aspace/analysis/PhaseTrackerTables.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace aspace::analysis {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

PhaseTrackerTables::PhaseTrackerTables(PhaseReference reference, PhaseTrackerConfig config)
    : reference_(std::move(reference)), config_(config), phase_bins_(reference_.phaseBins()) {
  const std::string problem = reference_.validate();
  if (!problem.empty()) throw std::invalid_argument("PhaseTracker: " + problem);
  if (config_.frequency_bins < 1 || !(config_.min_stride_hz > 0) || !(config_.max_stride_hz >= config_.min_stride_hz) ||
      !(config_.frame_rate_hz > 0))
    throw std::invalid_argument("PhaseTracker: invalid frequency range or frame rate");
  const int rows = config_.frequency_bins;
  frequencies_.resize(rows);
  taps_.resize(rows, 4);
  tap_offset_.resize(rows);
  const double eps = std::clamp(config_.phase_diffusion, 0.0, 0.25);
  for (int r = 0; r < rows; ++r) {
    // Geometric spacing: equal relative steps of cadence.
    const double t = rows == 1 ? 0.5 : static_cast<double>(r) / (rows - 1);
    frequencies_[r] = config_.min_stride_hz * std::pow(config_.max_stride_hz / config_.min_stride_hz, t);
    const double shift = frequencies_[r] * phase_bins_ / config_.frame_rate_hz;
    if (shift >= phase_bins_ - 2)
      throw std::invalid_argument("PhaseTracker: stride frequency too high for the phase resolution");
    // Fractional shift by linear interpolation, combined with a 3-tap diffusion: 4 source taps.
    const int k = static_cast<int>(std::floor(shift));
    const double a = shift - k;
    tap_offset_[r] = k - 1;
    taps_(r, 0) = eps * (1 - a);
    taps_(r, 1) = (1 - a) * (1 - 2 * eps) + eps * a;
    taps_(r, 2) = a * (1 - 2 * eps) + eps * (1 - a);
    taps_(r, 3) = eps * a;
  }
  taps_single_ = taps_.cast<float>();
  cos_.resize(phase_bins_);
  sin_.resize(phase_bins_);
  for (int i = 0; i < phase_bins_; ++i) {
    cos_[i] = std::cos(kTwoPi * i / phase_bins_);
    sin_[i] = std::sin(kTwoPi * i / phase_bins_);
  }
}

}  // namespace aspace::analysis
