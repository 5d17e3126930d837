#pragma once
// OnlineModel: the read-only part of the online stage shared by every session: the posture
// variant, the aSpace projection (x̄, E_mᵀ), the tracker's phase reference and configuration, the
// reference postures for per-limb deviation, and which posture entries belong to which limb.
// Built once from a trained ActionModel; SessionTrackers hold it by shared_ptr.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "aspace/analysis/ActionModel.h"
#include "aspace/analysis/BodyModel.h"
#include "aspace/analysis/PhaseReferenceBuilder.h"
#include "aspace/analysis/StrideDeviation.h"

namespace aspace::analysis {

struct OnlineModel {
  PostureVariant variant = PostureVariant::FullBody;
  Eigen::VectorXd mean;                 ///< x̄, n
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> projection;  ///< E_mᵀ, m x n
  PhaseReference reference;
  PhaseTrackerConfig tracker;
  /// reference + tracker as the tables every session's PhaseTracker shares (built by fromActionModel;
  /// when null, each SessionTracker builds its own from reference and tracker).
  std::shared_ptr<const PhaseTrackerTables> tracker_tables;
  Eigen::MatrixXd reference_postures;   ///< bins x n
  /// The same, row-major, shared by every session's StrideDeviation (one cache-warm copy).
  std::shared_ptr<const StrideDeviation::Reference> reference_posture_rows;
  std::vector<std::string> limb_names;  ///< limbs of the variant, posture order
  std::vector<std::vector<int>> limb_entries;  ///< posture entries of each limb
  /// Phases of the right / left heel peaks in the training strides, moved by the calibration's phase
  /// offset like the reference (unknown: no heel observations).
  HeelPeakPhase right_heel_peak, left_heel_peak;
  double heel_peak_sd = 0;  ///< SD (cycles) of a heel-peak observation; 0 = off
  /// Phases of the heel troughs (near each foot off) and the SD of their observations (0 = off).
  HeelPeakPhase right_heel_trough, left_heel_trough;
  double heel_trough_sd = 0;
  /// Foot events: strike = heel peak + strike_delay_s, foot off = heel trough + foot_off_delay_s.
  double strike_delay_s = 0, foot_off_delay_s = 0;
  /// When > 0: strike = heel peak + strike_delay_cycles / (the tracker's stride frequency).
  double strike_delay_cycles = 0;
  /// Session bias (TrackerCalibration::session_bias_gain / _prior); gain 0 = off.
  double session_bias_gain = 0, session_bias_prior = 0;
  /// A full-body model's lower-body twin (ActionModel::variants, model file 1.5), for sessions
  /// whose labels give no arms or head; null when the model carries none.
  std::shared_ptr<const OnlineModel> lower_body;

  int dimension() const { return static_cast<int>(mean.size()); }
  int m() const { return static_cast<int>(projection.rows()); }

  /// Throws std::invalid_argument when the model's variant is unknown or its parts disagree.
  static std::shared_ptr<const OnlineModel> fromActionModel(const ActionModel& model,
                                                            const TrackerCalibration& calibration = {},
                                                            double frame_rate_hz = 30.0);
};

/// A model's variant (BodyModel::variantFromName); throws std::invalid_argument naming any other.
PostureVariant postureVariantOf(const std::string& model_variant);

}  // namespace aspace::analysis
