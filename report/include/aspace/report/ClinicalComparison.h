#pragma once
// aspace::report — the clinical part of a comparison: hip, knee, ankle and pelvis angles in the
// Plug-in Gait conventions (docs/kinematics.md) over the synchronised gait cycle (0-100 % from the
// right foot strike, 101 samples), per performer mean ± SD, the difference A − B with its 95 %
// interval, foot-off timing, and each performer's mean posture at the model's key-frames (drawn as
// stick figures). Kept apart from the limb-angle comparison so either can change on its own.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "aspace/analysis/Joint.h"

namespace aspace::report {

/// One angle channel compared.
struct ClinicalCurve {
  std::string name;   ///< ClinicalAngles channel name ("left_knee_flexion")
  std::string joint;  ///< "left_knee"
  std::string plane;  ///< "flexion", "abduction", "rotation", "tilt", "obliquity", "progression"
  int stridesA = 0, stridesB = 0;  ///< strides with this angle over the whole cycle
  bool compared = false;           ///< both performers have at least 2 such strides
  std::string note;                ///< why not compared
  Eigen::VectorXd meanA, sdA, meanB, sdB;        ///< 101 samples, degrees (empty for a side with no stride)
  Eigen::VectorXd difference, lower, upper;      ///< A − B and its 95 % interval (Welch), degrees
  Eigen::Array<bool, Eigen::Dynamic, 1> significant;  ///< Welch t, Benjamini-Hochberg over the 101 samples
  double rmsDifference = 0.0, maxAbsDifference = 0.0, maxDifferencePercent = 0.0;
  double rangeA = 0.0, rangeB = 0.0;
};

/// Mean joint positions of a performer at one key-frame (heading-normalised: pelvis over the origin,
/// walking along +Z, Y up; metres).
struct KeyFramePosture {
  int keyFrame = 0;            ///< index of the model's key-frame (figures are numbered keyFrame + 1)
  double percent = 0.0;        ///< the key-frame's % of the gait cycle
  int strides = 0;             ///< strides averaged
  Eigen::Matrix<double, 3, analysis::kLandmarkCount> joints = Eigen::Matrix<double, 3, analysis::kLandmarkCount>::Zero();
  std::uint32_t valid = 0;     ///< bit j: joint j averaged from at least one stride
};

/// Timing of one event inside the stride, % of the gait cycle over the synchronised cycle.
struct EventTiming {
  double meanPercent = 0.0, sdPercent = 0.0;
  int strides = 0;  ///< 0 = not known
};

struct ClinicalPerformer {
  std::string models;          ///< angle models used ("plug-in-gait", "skeleton (cmu-asf)")
  std::string eventSource;     ///< where foot off came from: "events", "detected", "events+detected", ""
  EventTiming rightFootOff, leftFootOff, leftFootStrike;
  std::vector<KeyFramePosture> keyFrames;
  std::vector<std::string> unavailable;  ///< "left_ankle: missing LTOE (file)" per file and joint
};

struct ClinicalComparison {
  bool computed = false;
  std::string note;                 ///< why not computed, or remarks
  Eigen::VectorXd percent;          ///< 101 values 0..100
  std::vector<ClinicalCurve> curves;  ///< ClinicalAngles channel order
  ClinicalPerformer a, b;
  double alpha = 0.05;
};

}  // namespace aspace::report
