#pragma once
// aspace::analysis — strides (performances H_j, docs/method.md §4): right foot strike to the next right
// foot strike, from the file's events when it has them, otherwise from detected strikes.
#include <string>
#include <vector>

namespace aspace::analysis {

/// One stride on a sequence sampled at rate_hz (30 Hz for postures).
struct StrideSpan {
  double start_s = 0.0;  ///< right foot strike (file clock)
  double end_s = 0.0;    ///< next right foot strike
  int first_frame = 0;   ///< row of start_s in the rate_hz sequence (nearest)
  int last_frame = 0;    ///< row of end_s, inclusive
  std::string source;    ///< "events" or "detected"
};

class StrideSegmenter {
 public:
  struct Options {
    double rate_hz = 30.0;
    double min_duration_s = 0.5;  ///< shorter: duplicate events, dropped
    double max_duration_s = 2.5;  ///< longer: a strike is missing in between, dropped
  };

  StrideSegmenter() = default;
  explicit StrideSegmenter(Options o) : options_(o) {}

  /// Right foot strike times (any order) -> strides within rows [0, frames) of a sequence whose
  /// row 0 is at time t0.
  std::vector<StrideSpan> segment(std::vector<double> right_strikes_s, double t0, int frames,
                                  const std::string& source) const;

 private:
  Options options_{};
};

}  // namespace aspace::analysis
