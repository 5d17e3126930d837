#include "aspace/analysis/StrikePhaseEstimator.h"

#include <cmath>

#include "aspace/analysis/FootStrikeDetector.h"

namespace aspace::analysis {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;
}

double StrikePhaseEstimator::forwardDistance(const JointFrame& j, bool right, bool use_heel) {
  const Joint landmark = use_heel ? (right ? Joint::RightHeel : Joint::LeftHeel)
                                  : (right ? Joint::RightAnkle : Joint::LeftAnkle);
  if (!j.isValid(landmark) || !j.isValid(Joint::Pelvis)) return std::numeric_limits<double>::quiet_NaN();
  return j.position(2, index(landmark)) - j.position(2, index(Joint::Pelvis));
}

std::vector<double> StrikePhaseEstimator::strideHeelPeaks(const PostureSequence& s, double t0,
                                                          const std::vector<StrideSpan>& strides, bool right,
                                                          OnlineStrikeDetector::Options options, bool trough) {
  std::vector<double> peaks;
  if (s.rate_hz > 0) {
    OnlineStrikeDetector detector(options);
    const bool heel = FootStrikeDetector::prefersHeel(s, right);  // one landmark rule for both paths
    const double sign = trough ? -1.0 : 1.0;
    for (std::size_t f = 0; f < s.joints.size(); ++f)
      if (detector.update(sign * forwardDistance(s.joints[f], right, heel), t0 + static_cast<double>(f) / s.rate_hz))
        peaks.push_back(detector.peakTime());
  }
  std::vector<double> out;
  for (const StrideSpan& span : strides) {
    double phase = std::numeric_limits<double>::quiet_NaN();
    const double length = span.end_s - span.start_s;
    for (double t : peaks)
      if (length > 0 && t >= span.start_s && t < span.end_s) {
        phase = (t - span.start_s) / length;
        break;
      }
    out.push_back(phase);
  }
  return out;
}

HeelPeakPhase StrikePhaseEstimator::aggregate(const std::vector<double>& phases) {
  HeelPeakPhase h;
  double c = 0, s = 0;
  for (double p : phases)
    if (std::isfinite(p)) {
      c += std::cos(kTwoPi * p);
      s += std::sin(kTwoPi * p);
      ++h.strides;
    }
  if (h.strides == 0) return h;
  c /= h.strides;
  s /= h.strides;
  const double mean = std::atan2(s, c) / kTwoPi;
  h.phase = mean - std::floor(mean);
  const double r = std::min(1.0, std::sqrt(c * c + s * s));
  h.sd = r > 0 ? std::sqrt(-2.0 * std::log(r)) / kTwoPi : 0.5;
  return h;
}

}  // namespace aspace::analysis
