#pragma once
// aspace::analysis — the conventional gait model (Plug-in Gait; Davis et al. 1991) on marker
// trajectories: pelvis from the ASIS and sacrum (or PSIS) markers, hip joint centres by the Davis
// regression, knee and ankle joint centres by the chord construction from the thigh and tibia wands,
// segment frames, and the clinical angles of ClinicalAngles. Subject measurements the file does not
// state are estimated from the markers or defaulted, and every such choice is reported in notes().
// docs/kinematics.md states the conventions.
#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "aspace/analysis/ClinicalAngles.h"
#include "aspace/analysis/MarkerSequence.h"

namespace aspace::analysis {

/// Subject measurements as Plug-in Gait takes them (its PROCESSING parameters). Lengths in mm,
/// angles in radians; NaN = not stated. Index 0 = left, 1 = right.
struct PlugInGaitSubject {
  static constexpr double unknown = std::numeric_limits<double>::quiet_NaN();
  double markerDiameter = unknown;
  double interAsisDistance = unknown;
  std::array<double, 2> legLength{unknown, unknown};
  std::array<double, 2> asisTrochanterDistance{unknown, unknown};
  std::array<double, 2> kneeWidth{unknown, unknown};
  std::array<double, 2> ankleWidth{unknown, unknown};
  std::array<double, 2> thighRotation{unknown, unknown};         ///< wand offset from the knee flexion plane
  std::array<double, 2> shankRotation{unknown, unknown};         ///< wand offset from the ankle flexion plane
  std::array<double, 2> tibialTorsion{unknown, unknown};         ///< knee axis to ankle axis
  std::array<double, 2> staticPlantarFlexion{unknown, unknown};  ///< static-trial foot offsets
  std::array<double, 2> staticRotationOffset{unknown, unknown};
};

class PlugInGait {
 public:
  enum class Status { Ok, NotComputed, NoPelvis };

  struct Options {
    double defaultMarkerDiameter = 14.0;  ///< mm, Vicon's default marker
    double defaultKneeWidth = 100.0;      ///< mm, used (and reported) when the file states none
    double defaultAnkleWidth = 70.0;      ///< mm
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< laboratory vertical (Plug-in Gait labs are Z-up)
  };

  /// Joint centres computed, in this order, frames x 3 each (metres).
  enum Centre : int { LeftHip, RightHip, LeftKnee, RightKnee, LeftAnkle, RightAnkle, kCentreCount };

  PlugInGait() = default;
  PlugInGait(PlugInGaitSubject subject, Options options) : subject_(subject), options_(options) {}

  /// Computes every frame. Labels are matched exactly or after a subject prefix ("A22:LASI").
  PlugInGait& compute(const MarkerSequence& markers);

  Status info() const { return status_; }
  /// frames x kClinicalChannelCount, degrees, NaN where the markers of a frame do not allow it.
  const Eigen::MatrixXd& angles() const { return angles_; }
  /// frames x (3 * kCentreCount) joint centres in metres, NaN where not computed.
  const Eigen::MatrixXd& centres() const { return centres_; }
  /// Per joint (ClinicalJoint): empty when it can be computed, otherwise why not (the markers missing).
  const std::array<std::string, kClinicalJointCount>& unavailable() const { return unavailable_; }
  /// The measurements used, after estimation and defaults.
  const PlugInGaitSubject& subjectUsed() const { return used_; }
  /// What was estimated, defaulted or left out ("left leg length 879 mm estimated from the markers").
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  PlugInGaitSubject subject_;
  Options options_;
  Status status_ = Status::NotComputed;
  Eigen::MatrixXd angles_, centres_;
  std::array<std::string, kClinicalJointCount> unavailable_;
  PlugInGaitSubject used_;
  std::vector<std::string> notes_;
};

}  // namespace aspace::analysis
