#include "aspace/analysis/MarkerSetCatalog.h"

#include <string>

namespace aspace::analysis {

namespace {

using J = Joint;

// Hip joint centre as a weighted mean of pelvis markers. Harrington et al. (2007) place the hip
// centre 0.33 pelvis widths lateral of the midline and 0.24 pelvis depths behind the ASIS line;
// with a = same-side ASIS, b = other ASIS, c = posterior (sacrum or PSIS pair): a - b = 0.66,
// c = 0.24. The regression's inferior offset cannot be expressed as a mean of markers and is
// omitted (it shortens the thigh by a near-constant amount; documented in docs/body-model.md).
void hipsFromPelvis(MarkerSet& s, const std::string& lasi, const std::string& rasi,
                    std::vector<std::string> posterior) {
  const double a = 0.71, b = 0.05, c = 0.24;
  const double cp = c / static_cast<double>(posterior.size());
  MarkerSet::Definition left{{lasi, a}, {rasi, b}};
  MarkerSet::Definition right{{rasi, a}, {lasi, b}};
  for (const auto& p : posterior) {
    left.push_back({p, cp});
    right.push_back({p, cp});
  }
  s.define(J::LeftHip, left);
  s.define(J::RightHip, right);
}

MarkerSet plugInGait(bool full) {
  MarkerSet s(full ? "plug-in-gait" : "plug-in-gait-lower",
              full ? "Vicon Plug-in Gait full body (39 markers)"
                   : "Vicon Plug-in Gait lower body (16 markers)");
  s.mean(J::Pelvis, {"LASI", "RASI", "LPSI", "RPSI"});
  s.mean(J::Pelvis, {"LASI", "RASI", "SACR"});
  hipsFromPelvis(s, "LASI", "RASI", {"LPSI", "RPSI"});
  hipsFromPelvis(s, "LASI", "RASI", {"SACR"});
  s.mean(J::LeftKnee, {"LKNE"});
  s.mean(J::RightKnee, {"RKNE"});
  s.mean(J::LeftAnkle, {"LANK"});
  s.mean(J::RightAnkle, {"RANK"});
  s.mean(J::LeftHeel, {"LHEE"});
  s.mean(J::RightHeel, {"RHEE"});
  if (full) {
    s.mean(J::Thorax, {"C7", "CLAV"});
    s.mean(J::LeftShoulder, {"LSHO"});
    s.mean(J::RightShoulder, {"RSHO"});
    s.mean(J::LeftElbow, {"LELB"});
    s.mean(J::RightElbow, {"RELB"});
    s.mean(J::LeftWrist, {"LWRA", "LWRB"});
    s.mean(J::RightWrist, {"RWRA", "RWRB"});
    s.mean(J::Head, {"LFHD", "RFHD", "LBHD", "RBHD"});
  }
  return s;
}

MarkerSet helenHayes() {
  MarkerSet s("helen-hayes", "Helen Hayes / Motion Analysis (Kadaba 1990): ASIS, sacral marker, wands");
  s.mean(J::Pelvis, {"LASI", "RASI", "VSAC"});
  s.mean(J::Pelvis, {"LHIP", "RHIP", "VSAC"});  // MAC sample: hip markers instead of ASIS
  hipsFromPelvis(s, "LASI", "RASI", {"VSAC"});
  s.mean(J::LeftHip, {"LHIP"});
  s.mean(J::RightHip, {"RHIP"});
  s.mean(J::LeftKnee, {"LKNE"});
  s.mean(J::RightKnee, {"RKNE"});
  s.mean(J::LeftAnkle, {"LANK"});
  s.mean(J::RightAnkle, {"RANK"});
  s.mean(J::LeftHeel, {"LHEE"});
  s.mean(J::RightHeel, {"RHEE"});
  s.mean(J::Thorax, {"C7", "IJ"});
  s.mean(J::Thorax, {"LSHO", "RSHO"});
  s.mean(J::LeftShoulder, {"LSHO"});
  s.mean(J::RightShoulder, {"RSHO"});
  s.mean(J::LeftElbow, {"LELB"});
  s.mean(J::RightElbow, {"RELB"});
  s.mean(J::LeftWrist, {"LWRI"});
  s.mean(J::RightWrist, {"RWRI"});
  s.mean(J::Head, {"FHEA", "RHEA", "THEA"});
  // The same set exported with spelled-out names (BTK's Gait.trc beside Gait.c3d).
  s.mean(J::Pelvis, {"L.ASIS", "R.ASIS", "V.Sacral"});
  hipsFromPelvis(s, "L.ASIS", "R.ASIS", {"V.Sacral"});
  s.mean(J::LeftKnee, {"L.Knee"});
  s.mean(J::RightKnee, {"R.Knee"});
  s.mean(J::LeftAnkle, {"L.Ankle"});
  s.mean(J::RightAnkle, {"R.Ankle"});
  s.mean(J::LeftHeel, {"L.Heel"});
  s.mean(J::RightHeel, {"R.Heel"});
  s.mean(J::LeftShoulder, {"L.Shoulder"});
  s.mean(J::RightShoulder, {"R.Shoulder"});
  s.mean(J::LeftElbow, {"L.Elbow"});
  s.mean(J::RightElbow, {"R.Elbow"});
  s.mean(J::LeftWrist, {"L.Wrist"});
  s.mean(J::RightWrist, {"R.Wrist"});
  return s;
}

MarkerSet qualisys() {
  MarkerSet s("qualisys", "Qualisys sports/CAST anatomical set (L_IAS, L_FLE, L_FAL, L_SAJ, ...)");
  s.mean(J::Pelvis, {"L_IAS", "R_IAS", "L_IPS", "R_IPS"});
  hipsFromPelvis(s, "L_IAS", "R_IAS", {"L_IPS", "R_IPS"});
  s.mean(J::LeftKnee, {"L_FLE", "L_FME"});
  s.mean(J::RightKnee, {"R_FLE", "R_FME"});
  s.mean(J::LeftAnkle, {"L_FAL", "L_TAM"});
  s.mean(J::RightAnkle, {"R_FAL", "R_TAM"});
  s.mean(J::LeftHeel, {"L_FCC"});
  s.mean(J::RightHeel, {"R_FCC"});
  s.mean(J::Thorax, {"CV7", "SNJ"});
  s.mean(J::LeftShoulder, {"L_SAJ"});
  s.mean(J::RightShoulder, {"R_SAJ"});
  s.mean(J::LeftElbow, {"L_HLE", "L_HME"});
  s.mean(J::RightElbow, {"R_HLE", "R_HME"});
  s.mean(J::LeftWrist, {"L_RSP", "L_UHE"});
  s.mean(J::RightWrist, {"R_RSP", "R_UHE"});
  s.mean(J::Head, {"L_HDF", "R_HDF", "L_HDB", "R_HDB"});
  return s;
}

MarkerSet xsens() {
  MarkerSet s("xsens", "Xsens MVN virtual anatomical landmarks (pRightASI, pRightKneeLatEpicondyle, ...)");
  s.mean(J::Pelvis, {"pLeftASI", "pRightASI", "pSacrum"});
  hipsFromPelvis(s, "pLeftASI", "pRightASI", {"pSacrum"});
  s.mean(J::LeftKnee, {"pLeftKneeLatEpicondyle", "pLeftKneeMedEpicondyle"});
  s.mean(J::RightKnee, {"pRightKneeLatEpicondyle", "pRightKneeMedEpicondyle"});
  s.mean(J::LeftAnkle, {"pLeftLatMalleolus", "pLeftMedMalleolus"});
  s.mean(J::RightAnkle, {"pRightLatMalleolus", "pRightMedMalleolus"});
  s.mean(J::LeftHeel, {"pLeftHeelFoot"});
  s.mean(J::RightHeel, {"pRightHeelFoot"});
  s.mean(J::Thorax, {"pC7SpinalProcess", "pIJ"});
  s.mean(J::LeftShoulder, {"pLeftAcromion"});
  s.mean(J::RightShoulder, {"pRightAcromion"});
  s.mean(J::LeftElbow, {"pLeftArmLatEpicondyle", "pLeftArmMedEpicondyle"});
  s.mean(J::RightElbow, {"pRightArmLatEpicondyle", "pRightArmMedEpicondyle"});
  s.mean(J::LeftWrist, {"pLeftUlnarStyloid", "pLeftRadialStyloid"});
  s.mean(J::RightWrist, {"pRightUlnarStyloid", "pRightRadialStyloid"});
  s.mean(J::Head, {"pLeftAuricularis", "pRightAuricularis", "pTopOfHead"});
  return s;
}

MarkerSet opensimGait2354() {
  MarkerSet s("opensim-gait2354",
              "OpenSim gait2354 tutorial set (R.ASIS, V.Sacral, thigh/shank triads, R.Heel, R.Acromium)");
  s.mean(J::Pelvis, {"L.ASIS", "R.ASIS", "V.Sacral"});
  hipsFromPelvis(s, "L.ASIS", "R.ASIS", {"V.Sacral"});
  // No knee or ankle markers: the knee is taken between the thigh and shank triads, the ankle
  // between heel and mid-foot (approximations, see docs/body-model.md).
  s.mean(J::LeftKnee, {"L.Thigh.Front", "L.Thigh.Rear", "L.Shank.Upper", "L.Shank.Front", "L.Shank.Rear",
                       "L.Thigh.Upper"});
  s.mean(J::RightKnee, {"R.Thigh.Front", "R.Thigh.Rear", "R.Shank.Upper", "R.Shank.Front", "R.Shank.Rear",
                        "R.Thigh.Upper"});
  s.mean(J::LeftAnkle, {"L.Heel", "L.Midfoot.Sup", "L.Midfoot.Lat"});
  s.mean(J::RightAnkle, {"R.Heel", "R.Midfoot.Sup", "R.Midfoot.Lat"});
  s.mean(J::LeftHeel, {"L.Heel"});
  s.mean(J::RightHeel, {"R.Heel"});
  s.mean(J::Thorax, {"L.Acromium", "R.Acromium", "Sternum"});
  s.mean(J::LeftShoulder, {"L.Acromium"});
  s.mean(J::RightShoulder, {"R.Acromium"});
  s.mean(J::LeftElbow, {"L.Elbow"});
  s.mean(J::RightElbow, {"R.Elbow"});
  s.mean(J::LeftWrist, {"L.Wrist.Med", "L.Wrist.Lat"});
  s.mean(J::RightWrist, {"R.Wrist.Med", "R.Wrist.Lat"});
  s.mean(J::Head, {"L.Temple", "R.Temple", "Top.Head"});
  return s;
}

MarkerSet opensimFullBody() {
  MarkerSet s("opensim-fullbody",
              "OpenSim full-body walking set (R.ASIS, R.PSIS, S2, R.Knee, R.Ankle, R.Shoulder, R.Clavicle)");
  s.mean(J::Pelvis, {"L.ASIS", "R.ASIS", "L.PSIS", "R.PSIS"});
  hipsFromPelvis(s, "L.ASIS", "R.ASIS", {"L.PSIS", "R.PSIS"});
  s.mean(J::LeftKnee, {"L.Knee"});
  s.mean(J::RightKnee, {"R.Knee"});
  s.mean(J::LeftAnkle, {"L.Ankle"});
  s.mean(J::RightAnkle, {"R.Ankle"});
  s.mean(J::LeftHeel, {"L.Heel"});
  s.mean(J::RightHeel, {"R.Heel"});
  s.mean(J::Thorax, {"L.Clavicle", "R.Clavicle"});
  s.mean(J::LeftShoulder, {"L.Shoulder"});
  s.mean(J::RightShoulder, {"R.Shoulder"});
  s.mean(J::LeftElbow, {"L.Elbow"});
  s.mean(J::RightElbow, {"R.Elbow"});
  s.mean(J::LeftWrist, {"L.Wrist"});
  s.mean(J::RightWrist, {"R.Wrist"});
  return s;
}

MarkerSet opensimJointCentres() {
  MarkerSet s("opensim-joint-centres",
              "OpenSim walking trials with computed joint centres (LHJC, LKJC, LAJC) and trunk markers");
  s.mean(J::Pelvis, {"LASI", "RASI", "LPSI", "RPSI"});
  s.mean(J::LeftHip, {"LHJC"});
  s.mean(J::RightHip, {"RHJC"});
  s.mean(J::LeftKnee, {"LKJC"});
  s.mean(J::RightKnee, {"RKJC"});
  s.mean(J::LeftAnkle, {"LAJC"});
  s.mean(J::RightAnkle, {"RAJC"});
  s.mean(J::LeftHeel, {"LCAL"});
  s.mean(J::RightHeel, {"RCAL"});
  s.mean(J::Thorax, {"C7", "CLAV"});
  s.mean(J::Head, {"LFHD", "RFHD", "LBHD", "RBHD"});
  return s;
}

MarkerSet descriptive() {
  MarkerSet s("descriptive", "Spelled-out lower-case labels (r asis, r knee, r ankle, sacrum, c7; r_knjntln)");
  s.mean(J::Pelvis, {"l asis", "r asis", "sacrum"});
  s.mean(J::LeftHip, {"l hip"});
  s.mean(J::RightHip, {"r hip"});
  hipsFromPelvis(s, "l asis", "r asis", {"sacrum"});
  s.mean(J::LeftKnee, {"l knee"});
  s.mean(J::RightKnee, {"r knee"});
  s.mean(J::LeftKnee, {"l knjntln"});
  s.mean(J::RightKnee, {"r knjntln"});
  s.mean(J::LeftAnkle, {"l ankle"});
  s.mean(J::RightAnkle, {"r ankle"});
  s.mean(J::LeftAnkle, {"l mall"});
  s.mean(J::RightAnkle, {"r mall"});
  s.mean(J::LeftHeel, {"l heel"});
  s.mean(J::RightHeel, {"r heel"});
  s.mean(J::Thorax, {"l should", "r should"});
  s.mean(J::Thorax, {"l shoulder", "r shoulder"});
  s.mean(J::LeftShoulder, {"l should"});
  s.mean(J::RightShoulder, {"r should"});
  s.mean(J::LeftShoulder, {"l shoulder"});
  s.mean(J::RightShoulder, {"r shoulder"});
  return s;
}

MarkerSet cmuAsf() {
  // Each ASF bone's distal end is a marker named after the bone (AmcReader).
  MarkerSet s("cmu-asf", "CMU/Vicon ASF skeleton: bone end points (lfemur end = left knee, ...)");
  s.mean(J::Pelvis, {"root"});
  s.mean(J::LeftHip, {"lhipjoint"});
  s.mean(J::RightHip, {"rhipjoint"});
  s.mean(J::LeftKnee, {"lfemur"});
  s.mean(J::RightKnee, {"rfemur"});
  s.mean(J::LeftAnkle, {"ltibia"});
  s.mean(J::RightAnkle, {"rtibia"});
  s.mean(J::Thorax, {"thorax"});
  s.mean(J::LeftShoulder, {"lclavicle"});
  s.mean(J::RightShoulder, {"rclavicle"});
  s.mean(J::LeftElbow, {"lhumerus"});
  s.mean(J::RightElbow, {"rhumerus"});
  s.mean(J::LeftWrist, {"lradius"});
  s.mean(J::RightWrist, {"rradius"});
  s.mean(J::Head, {"head"});
  s.mean(J::Head, {"upperneck"});
  return s;
}

MarkerSet cmuBvh() {
  // Each BVH joint's origin is a marker named after the joint (BvhReader).
  MarkerSet s("cmu-bvh", "CMU BVH conversions: joint origins (Hips, LeftHip, LeftKnee, ...)");
  s.mean(J::Pelvis, {"Hips"});
  s.mean(J::LeftHip, {"LeftHip"});
  s.mean(J::RightHip, {"RightHip"});
  s.mean(J::LeftHip, {"LeftUpLeg"});
  s.mean(J::RightHip, {"RightUpLeg"});
  s.mean(J::LeftKnee, {"LeftKnee"});
  s.mean(J::RightKnee, {"RightKnee"});
  s.mean(J::LeftKnee, {"LeftLeg"});
  s.mean(J::RightKnee, {"RightLeg"});
  s.mean(J::LeftAnkle, {"LeftAnkle"});
  s.mean(J::RightAnkle, {"RightAnkle"});
  s.mean(J::LeftAnkle, {"LeftFoot"});
  s.mean(J::RightAnkle, {"RightFoot"});
  s.mean(J::Thorax, {"lowerneck"});
  s.mean(J::Thorax, {"Neck"});
  s.mean(J::LeftShoulder, {"LeftShoulder"});
  s.mean(J::RightShoulder, {"RightShoulder"});
  s.mean(J::LeftShoulder, {"LeftArm"});
  s.mean(J::RightShoulder, {"RightArm"});
  s.mean(J::LeftElbow, {"LeftElbow"});
  s.mean(J::RightElbow, {"RightElbow"});
  s.mean(J::LeftElbow, {"LeftForeArm"});
  s.mean(J::RightElbow, {"RightForeArm"});
  s.mean(J::LeftWrist, {"LeftWrist"});
  s.mean(J::RightWrist, {"RightWrist"});
  s.mean(J::LeftWrist, {"LeftHand"});
  s.mean(J::RightWrist, {"RightHand"});
  s.mean(J::Head, {"Head"});
  return s;
}

int definedButUnresolved(const MarkerSet& set, const MarkerSetBinding& b) {
  int n = 0;
  for (int j = 0; j < kJointCount; ++j)
    if (set.defines(static_cast<Joint>(j)) && !b.resolves(j)) ++n;
  return n;
}

}  // namespace

const std::vector<MarkerSet>& MarkerSetCatalog::presets() {
  static const std::vector<MarkerSet> sets = {
      plugInGait(true), plugInGait(false), helenHayes(),       qualisys(),
      xsens(),          opensimGait2354(), opensimFullBody(),  opensimJointCentres(),
      descriptive(),    cmuAsf(),          cmuBvh()};
  return sets;
}

const MarkerSet* MarkerSetCatalog::find(std::string_view name) {
  for (const auto& s : presets())
    if (s.name() == name) return &s;
  return nullptr;
}

MarkerSetChoice MarkerSetCatalog::use(const MarkerSet& set, const MarkerSequence& markers) {
  const auto present = MarkerSet::presentMarkers(markers);
  return use(set, markers.labels, &present);
}

MarkerSetChoice MarkerSetCatalog::choose(const MarkerSequence& markers) {
  const auto present = MarkerSet::presentMarkers(markers);
  return choose(markers.labels, &present);
}

MarkerSetChoice MarkerSetCatalog::use(const MarkerSet& set, const std::vector<std::string>& labels,
                                      const std::vector<std::uint8_t>* present) {
  MarkerSetChoice c;
  c.set = &set;
  c.binding = set.bind(labels, present);
  c.resolved = c.binding.resolvedJointCount();
  return c;
}

MarkerSetChoice MarkerSetCatalog::choose(const std::vector<std::string>& labels,
                                         const std::vector<std::uint8_t>* present) {
  MarkerSetChoice best;
  int best_unresolved = 0;
  for (const auto& s : presets()) {
    MarkerSetBinding b = s.bind(labels, present);
    if (!b.resolves(Joint::Pelvis)) continue;
    const int resolved = b.resolvedJointCount();
    const int unresolved = definedButUnresolved(s, b);
    if (best.set == nullptr || resolved > best.resolved ||
        (resolved == best.resolved && unresolved < best_unresolved)) {
      best.set = &s;
      best.binding = std::move(b);
      best.resolved = resolved;
      best_unresolved = unresolved;
    }
  }
  return best;
}

}  // namespace aspace::analysis
