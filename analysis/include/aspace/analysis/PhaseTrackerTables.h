#pragma once
// aspace::analysis — the read-only part of a PhaseTracker: the reference cycle, the configuration
// and the tables derived from them (stride frequency of each belief row, the taps of each row's
// fractional shift, cos/sin of the phase bins). One instance per model, shared by every session's
// tracker: thousands of trackers in one online stage then keep one warm copy instead of thousands
// of cold ones.
#include <Eigen/Core>

#include "aspace/analysis/PhaseReference.h"
#include "aspace/analysis/PhaseTrackerConfig.h"

namespace aspace::analysis {

class PhaseTrackerTables {
 public:
  /// Throws std::invalid_argument when the reference is unusable (PhaseReference::validate) or the
  /// frequency range or frame rate are invalid.
  PhaseTrackerTables(PhaseReference reference, PhaseTrackerConfig config);

  const PhaseReference& reference() const { return reference_; }
  const PhaseTrackerConfig& config() const { return config_; }
  int phaseBins() const { return phase_bins_; }
  int rows() const { return static_cast<int>(frequencies_.size()); }
  const Eigen::VectorXd& frequencies() const { return frequencies_; }   ///< stride frequency of each row
  double tap(int row, int k) const { return taps_(row, k); }            ///< weight of source tap k (0..3)
  int tapOffset(int row) const { return tap_offset_[row]; }             ///< source offset of tap 0
  const float* tapData() const { return taps_single_.data(); }          ///< rows × 4, row-major, single precision
  const int* tapOffsetData() const { return tap_offset_.data(); }
  const Eigen::VectorXd& cosines() const { return cos_; }               ///< of each phase bin centre
  const Eigen::VectorXd& sines() const { return sin_; }

 private:
  PhaseReference reference_;
  PhaseTrackerConfig config_;
  int phase_bins_;
  Eigen::VectorXd frequencies_;
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> taps_;
  Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor> taps_single_;  // what the belief update uses
  Eigen::VectorXi tap_offset_;
  Eigen::VectorXd cos_, sin_;
};

}  // namespace aspace::analysis
