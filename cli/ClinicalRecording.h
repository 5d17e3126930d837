#pragma once
// cli — clinical joint angles of one recording, shared by `aspace kinematics` and the comparison:
// Plug-in Gait on marker recordings (subject measurements from the file's PROCESSING parameters),
// the skeleton rule on ASF/AMC and BVH (their joint rotations); and the agreement of those angles
// with model outputs a file already stores (Vicon's own Plug-in Gait angles).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"
#include "aspace/analysis/ClinicalAngles.h"
#include "aspace/analysis/PlugInGait.h"

namespace aspace::cli {

struct ClinicalRecording {
  std::string model;           ///< "plug-in-gait", "skeleton (cmu-asf)", ... or "" when none applies
  Eigen::MatrixXd angles;      ///< recording frames x kClinicalChannelCount, degrees, NaN = not available
  std::array<std::string, analysis::kClinicalJointCount> unavailable;  ///< per joint: why not (empty = available)
  std::vector<std::string> notes;  ///< measurements estimated or defaulted, calibrations used
  /// Plug-in Gait only: frames x 18 joint centres (PlugInGait::Centre order), metres; empty otherwise.
  Eigen::MatrixXd centres;
};

/// Plug-in Gait measurements from PROCESSING (Vicon names: LLegLength, InterAsisDistance,
/// MarkerDiameter, ...). Angle offsets are degrees in Vicon
/// Workstation files and radians in Nexus files; `notes` says which was assumed.
analysis::PlugInGaitSubject plugInGaitSubject(const acquisition::Recording& recording, std::vector<std::string>& notes);

/// The clinical angles of a recording (never throws for a readable recording).
ClinicalRecording clinicalAngles(const acquisition::Recording& recording);

/// Agreement of one channel with the angle the file stores for it.
struct StoredAgreement {
  int channel = 0;
  std::string reference;  ///< e.g. "LHipAngles[0]"; empty when the file stores no such angle
  int frames = 0;         ///< frames where both exist
  double rms = 0.0;       ///< RMS difference, degrees
  double bias = 0.0;      ///< mean difference (ours - stored), degrees
  double correlation = 0.0;
};

/// Stored angle label of a channel (Vicon Plug-in Gait output name) and its component.
std::pair<std::string, int> storedAngleOf(int channel);

/// Distance of a joint centre from the one the file stores (Vicon's segment points: LFEP = hip
/// centre, LFEO = knee centre, LTIO = ankle centre, and the R... twins).
struct StoredCentre {
  std::string centre;     ///< "left_hip", ...
  std::string reference;  ///< "LFEP", ...
  int frames = 0;
  double meanMm = 0.0, maxMm = 0.0;
};
std::vector<StoredCentre> compareCentresWithStored(const acquisition::Recording& recording, const ClinicalRecording& clinical);

/// Compares the channels with the angles the file stores (Recording::quantities), same frames.
/// Channels whose stored angle is absent are left out.
std::vector<StoredAgreement> compareWithStored(const acquisition::Recording& recording, const ClinicalRecording& clinical);

}  // namespace aspace::cli
