#include "aspace/analysis/PhaseReference.h"

#include <cmath>
#include <string>

namespace aspace::analysis {

namespace {
double wrap01(double x) { return x - std::floor(x); }
}  // namespace

double PhaseReference::arcAtPhase(double phase) const {
  const size_t k = keyframe_phase.size();
  phase = wrap01(phase);
  if (k == 0 || keyframe_arc.size() != k) return phase;
  if (k == 1) return wrap01(keyframe_arc[0] + (phase - keyframe_phase[0]));
  // Find the key-frame segment [j, j+1) (cyclic) that contains the phase.
  for (size_t j = 0; j < k; ++j) {
    const size_t n = (j + 1) % k;
    double p0 = keyframe_phase[j], p1 = keyframe_phase[n];
    double a0 = keyframe_arc[j], a1 = keyframe_arc[n];
    if (p1 <= p0) p1 += 1.0;
    if (a1 <= a0) a1 += 1.0;
    double p = phase;
    if (p < p0) p += 1.0;
    if (p >= p0 && p < p1) return wrap01(a0 + (a1 - a0) * (p - p0) / (p1 - p0));
  }
  return phase;
}

std::string PhaseReference::validate() const {
  if (samples.rows() < 8) return "reference has " + std::to_string(samples.rows()) + " phase samples, expected at least 8";
  if (samples.cols() < 1) return "reference has no aSpace dimensions";
  if (weights.size() != samples.cols())
    return "weights have " + std::to_string(weights.size()) + " entries, expected " + std::to_string(samples.cols());
  if (!samples.allFinite() || !weights.allFinite()) return "reference holds non-finite values";
  if ((weights.array() < 0).any()) return "negative distance weight";
  if (keyframe_phase.size() != keyframe_arc.size()) return "key-frame phase and arc lists differ in length";
  for (size_t j = 0; j < keyframe_phase.size(); ++j) {
    if (!(keyframe_phase[j] >= 0 && keyframe_phase[j] < 1)) return "key-frame phase outside [0, 1)";
    if (j > 0 && keyframe_phase[j] <= keyframe_phase[j - 1]) return "key-frame phases not increasing";
  }
  return {};
}

}  // namespace aspace::analysis
