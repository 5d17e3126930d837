#include "aspace/analysis/Resampler.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace aspace::analysis {

int Resampler::outputFrames(int frames, double source_hz) const {
  // Rates outside [1 Hz, 100 kHz] are not motion capture: refuse rather than size the output by
  // a corrupt rate (0.001 Hz would ask for 30 000 rows per input row).
  if (frames <= 0 || !(source_hz >= 1.0 && source_hz <= 1e5) || !(target_hz_ >= 1.0 && target_hz_ <= 1e5)) return 0;
  const double span = (frames - 1) / source_hz;
  // The small epsilon keeps an output sample that falls exactly on the last input sample.
  const double rows = std::floor(span * target_hz_ + 1e-9) + 1;
  return rows < 2147483647.0 ? static_cast<int>(rows) : 0;  // more rows than an int counts: refuse
}

MarkerSequence Resampler::resample(const MarkerSequence& in) const {
  MarkerSequence out;
  out.labels = in.labels;
  out.rate_hz = target_hz_;
  const int n_out = outputFrames(in.frameCount(), in.rate_hz);
  const int markers = in.markerCount();
  out.resize(n_out, markers);
  if (n_out == 0) return out;
  const bool has_residual = in.residual.size() > 0;
  if (!has_residual) out.residual.resize(0, 0);
  const double ratio = in.rate_hz / target_hz_;  // input rows per output row
  const double max_gap_rows = max_gap_s_ * in.rate_hz;
  std::vector<int> valid;
  valid.reserve(static_cast<size_t>(in.frameCount()));
  for (int m = 0; m < markers; ++m) {
    valid.clear();
    for (int f = 0; f < in.frameCount(); ++f)
      if (!in.isMissing(f, m)) valid.push_back(f);
    if (valid.empty()) continue;
    size_t seg = 0;  // valid[seg] <= u < valid[seg + 1]
    for (int k = 0; k < n_out; ++k) {
      const double u = k * ratio;
      while (seg + 1 < valid.size() && valid[seg + 1] <= u + 1e-9) ++seg;
      const int a = valid[seg];
      if (std::abs(u - a) < 1e-9) {  // on a valid sample: copy it exactly
        out.setPosition(k, m, in.position(a, m));
        if (has_residual) out.residual(k, m) = in.residual(a, m);
        continue;
      }
      if (u < a || seg + 1 >= valid.size()) continue;  // before the first / after the last valid sample
      const int b = valid[seg + 1];
      if (b - a - 1 > max_gap_rows) continue;  // a long gap stays missing
      const Eigen::Vector3d pa = in.position(a, m), pb = in.position(b, m);
      // Tangents (per input row) from the neighbouring valid samples; one-sided at the ends.
      const int prev = seg > 0 ? valid[seg - 1] : a;
      const int next = seg + 2 < valid.size() ? valid[seg + 2] : b;
      const Eigen::Vector3d ta =
          prev < a && a - prev - 1 <= max_gap_rows ? Eigen::Vector3d((pb - in.position(prev, m)) / (b - prev))
                                                   : Eigen::Vector3d((pb - pa) / (b - a));
      const Eigen::Vector3d tb =
          next > b && next - b - 1 <= max_gap_rows ? Eigen::Vector3d((in.position(next, m) - pa) / (next - a))
                                                   : Eigen::Vector3d((pb - pa) / (b - a));
      const double h = b - a;
      const double s = (u - a) / h;
      const double s2 = s * s, s3 = s2 * s;
      const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
      out.setPosition(k, m, h00 * pa + h10 * h * ta + h01 * pb + h11 * h * tb);
      if (has_residual) out.residual(k, m) = 0.0f;  // interpolated
    }
  }
  return out;
}

}  // namespace aspace::analysis
