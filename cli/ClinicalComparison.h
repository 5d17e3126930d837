#pragma once
// cli — clinical angles in the comparison of two walkers (docs/kinematics.md, docs/comparison.md):
// each stride's angles at its 30 Hz posture frames (Plug-in Gait or the skeleton rule, from the
// trial's own recording), its foot-off and opposite foot-strike timing (the file's events, else
// detected: toe farthest behind the pelvis) and its joints; then, per performer, every synchronised
// stride resampled on 0-100 % of the gait cycle (101 samples) through the same key-frame warp as
// the limb angles; then the two performers compared. A separate block: the limb-angle comparison
// does not depend on it.
#include <Eigen/Core>
#include <array>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"
#include "aspace/analysis/ActionModel.h"
#include "aspace/analysis/ClinicalAngles.h"
#include "aspace/analysis/Synchroniser.h"
#include "aspace/analysis/TrialAnalyser.h"
#include "aspace/report/ClinicalComparison.h"

namespace aspace::cli {

/// The clinical part of one stride, frame for frame with its postures.
struct ClinicalStride {
  static constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd angles;                   ///< stride frames x kClinicalChannelCount, degrees, NaN = not available
  std::vector<analysis::JointFrame> joints; ///< heading-normalised joints per frame
  double rightFootOff = unknown, leftFootOff = unknown, leftFootStrike = unknown;  ///< stride phase in [0, 1)
  std::string eventSource;                  ///< "events", "detected" or "" (foot off)
  std::string model;                        ///< angle model of the file ("plug-in-gait", ...), "" = none
  std::vector<std::string> unavailable;     ///< "FILE: joint: reason"
};

/// One ClinicalStride per stride of an analysed trial (analysis.strides order).
std::vector<ClinicalStride> clinicalStrides(const acquisition::Recording& recording,
                                            const analysis::TrialAnalysis& analysis, double t0);

/// % of the gait cycle (0 = right foot strike) of reference phase s, and back, through the model's
/// key-frames (piecewise linear, as the limb-angle curves are placed).
class GaitCycleMap {
 public:
  explicit GaitCycleMap(const analysis::ActionModel& model);
  double percentOf(double s) const;  ///< in [0, 100)
  double phaseOf(double percent) const;  ///< s in [0, 1)
 private:
  std::vector<double> s_, pct_;  // K + 1 knots, pct unrolled
};

/// Every synchronised stride of one performer.
class ClinicalAccumulator {
 public:
  static constexpr int kSamples = 101;
  explicit ClinicalAccumulator(const analysis::ActionModel& model);
  /// trial: the stride's trial (file) index, the unit of inference.
  void add(const ClinicalStride& stride, const analysis::Synchroniser& sync, int trial = 0);
  /// The performer's summary (event timing, key-frame postures, models, what was unavailable).
  report::ClinicalPerformer performer() const;
  /// Per channel: the curves (kSamples values each) of the strides where it is known throughout.
  const std::array<std::vector<Eigen::VectorXd>, analysis::kClinicalChannelCount>& curves() const { return curves_; }
  /// Per channel: the trial of each of those curves.
  const std::array<std::vector<int>, analysis::kClinicalChannelCount>& trials() const { return trials_; }
  int strides() const { return strides_; }

 private:
  GaitCycleMap map_;
  std::vector<double> keyFramePercent_;
  int strides_ = 0;
  std::array<std::vector<Eigen::VectorXd>, analysis::kClinicalChannelCount> curves_;
  std::array<std::vector<int>, analysis::kClinicalChannelCount> trials_;
  std::vector<double> rightOff_, leftOff_, leftStrike_;
  std::set<std::string> models_, sources_, unavailable_;
  std::vector<Eigen::Matrix<double, 3, analysis::kLandmarkCount>> keySum_;
  std::vector<std::array<int, analysis::kLandmarkCount>> keyCount_;
  std::vector<int> keyStrides_;
};

/// The two performers compared channel by channel, trials as units (StrideComparison: permutation of
/// the maximum statistic over the curve, trial-bootstrap 95 % interval of the difference), or
/// descriptively with fewer than 3 trials per performer.
report::ClinicalComparison compareClinical(const ClinicalAccumulator& a, const ClinicalAccumulator& b, double alpha);

}  // namespace aspace::cli
