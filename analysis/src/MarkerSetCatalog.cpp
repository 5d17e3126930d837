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
                    std::vector<std::string> posterior, const std::string& note = {}) {
  const double a = 0.71, b = 0.05, c = 0.24;
  const double cp = c / static_cast<double>(posterior.size());
  MarkerSet::Definition left{{lasi, a}, {rasi, b}};
  MarkerSet::Definition right{{rasi, a}, {lasi, b}};
  for (const auto& p : posterior) {
    left.push_back({p, cp});
    right.push_back({p, cp});
  }
  s.define(J::LeftHip, left, note);
  s.define(J::RightHip, right, note);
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
  // Wand triads without knee or ankle data (MACsample.c3d: RTHI, RTHI_2, RTHI_3 and RSHA x3, its
  // knee and ankle markers never valid): knee = midpoint of the thigh and shank triads, ankle = the
  // shank triad extrapolated (1.5 shank - 0.5 thigh), as the clusters preset does.
  for (const char* side : {"L", "R"}) {
    const bool left = side[0] == 'L';
    MarkerSet::Definition knee, ankle;
    for (const char* suffix : {"", "_2", "_3"}) {
      knee.push_back({std::string(side) + "THI" + suffix, 1.0 / 6});
      knee.push_back({std::string(side) + "SHA" + suffix, 1.0 / 6});
      ankle.push_back({std::string(side) + "SHA" + suffix, 0.5});
      ankle.push_back({std::string(side) + "THI" + suffix, -1.0 / 6});
    }
    const std::string note = "no knee or ankle marker with data: knee = midpoint of the thigh and shank wand triads, "
                             "ankle = shank triad extrapolated (1.5 shank - 0.5 thigh)";
    s.define(left ? J::LeftKnee : J::RightKnee, knee, note);
    s.define(left ? J::LeftAnkle : J::RightAnkle, ankle, note);
  }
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
  // Frames where the computed centres are blank (dataWithBlanksForMissingMarkers.trc): the
  // condyles and malleoli they were computed from, and the pelvis markers for the hips.
  hipsFromPelvis(s, "LASI", "RASI", {"LPSI", "RPSI"});
  s.mean(J::LeftKnee, {"LLFC", "LMFC"});
  s.mean(J::RightKnee, {"RLFC", "RMFC"});
  s.mean(J::LeftAnkle, {"LLMAL", "LMMAL"});
  s.mean(J::RightAnkle, {"RLMAL", "RMMAL"});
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
  MarkerSet s("cmu-asf", "CMU/Vicon ASF skeleton: bone end points (lfemur end = left knee, ...)", LabelKind::BoneEnds);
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
  // Each BVH joint's origin is a marker named after the joint (BvhReader). The CMU conversions
  // for 3ds Max (131_01.bvh) use Biovision-style names: LeftHip, LeftKnee, LeftCollar (clavicle),
  // LeftShoulder (the shoulder joint). MotionBuilder names are mobu-bvh's: there LeftShoulder is
  // the clavicle.
  MarkerSet s("cmu-bvh", "CMU BVH conversions for 3ds Max, Biovision-style joint names (Hips, LeftHip, LeftKnee, ...)",
              LabelKind::JointOrigins);
  s.mean(J::Pelvis, {"Hips"});
  s.mean(J::LeftHip, {"LeftHip"});
  s.mean(J::RightHip, {"RightHip"});
  s.mean(J::LeftKnee, {"LeftKnee"});
  s.mean(J::RightKnee, {"RightKnee"});
  s.mean(J::LeftAnkle, {"LeftAnkle"});
  s.mean(J::RightAnkle, {"RightAnkle"});
  s.mean(J::Thorax, {"lowerneck"});
  s.mean(J::Thorax, {"Neck"});
  s.mean(J::LeftShoulder, {"LeftShoulder"});
  s.mean(J::RightShoulder, {"RightShoulder"});
  s.mean(J::LeftElbow, {"LeftElbow"});
  s.mean(J::RightElbow, {"RightElbow"});
  s.mean(J::LeftWrist, {"LeftWrist"});
  s.mean(J::RightWrist, {"RightWrist"});
  s.mean(J::Head, {"Head"});
  return s;
}

MarkerSet mobuBvh() {
  // MotionBuilder / HumanIK joint names, as in the CMU conversions for MotionBuilder and Mixamo
  // rigs ("mixamorig:" is a subject prefix to LabelNormaliser). Joint origins: LeftUpLeg = hip,
  // LeftLeg = knee, LeftFoot = ankle, LeftShoulder = clavicle, LeftArm = shoulder.
  MarkerSet s("mobu-bvh", "BVH with MotionBuilder/HumanIK names (CMU MotionBuilder conversions, Mixamo): joint origins",
              LabelKind::JointOrigins);
  s.mean(J::Pelvis, {"Hips"});
  s.mean(J::LeftHip, {"LeftUpLeg"});
  s.mean(J::RightHip, {"RightUpLeg"});
  s.mean(J::LeftKnee, {"LeftLeg"});
  s.mean(J::RightKnee, {"RightLeg"});
  s.mean(J::LeftAnkle, {"LeftFoot"});
  s.mean(J::RightAnkle, {"RightFoot"});
  s.mean(J::Thorax, {"Neck"});
  s.mean(J::Thorax, {"Neck1"});
  s.mean(J::LeftShoulder, {"LeftArm"});
  s.mean(J::RightShoulder, {"RightArm"});
  s.mean(J::LeftElbow, {"LeftForeArm"});
  s.mean(J::RightElbow, {"RightForeArm"});
  s.mean(J::LeftWrist, {"LeftHand"});
  s.mean(J::RightWrist, {"RightHand"});
  s.mean(J::Head, {"HeadTop_End"});
  s.mean(J::Head, {"Head_end"});
  s.mean(J::Head, {"Head"});
  return s;
}

MarkerSet bipedBvh() {
  // 3ds Max Biped names (Truebones-style BVH): "Bip01 L Thigh" is the hip joint's origin. The
  // "Bip01"/"Bip001" word is a rig prefix to LabelNormaliser, so both spellings match.
  MarkerSet s("biped-bvh", "BVH with 3ds Max Biped names (Truebones-style: Bip01 Pelvis, Bip01 L Thigh, ...)",
              LabelKind::JointOrigins);
  s.mean(J::Pelvis, {"Bip01 Pelvis"});
  s.mean(J::Pelvis, {"Bip01"});
  s.mean(J::LeftHip, {"Bip01 L Thigh"});
  s.mean(J::RightHip, {"Bip01 R Thigh"});
  s.mean(J::LeftKnee, {"Bip01 L Calf"});
  s.mean(J::RightKnee, {"Bip01 R Calf"});
  s.mean(J::LeftAnkle, {"Bip01 L Foot"});
  s.mean(J::RightAnkle, {"Bip01 R Foot"});
  s.mean(J::Thorax, {"Bip01 Neck"});
  s.mean(J::LeftShoulder, {"Bip01 L UpperArm"});
  s.mean(J::RightShoulder, {"Bip01 R UpperArm"});
  s.mean(J::LeftElbow, {"Bip01 L Forearm"});
  s.mean(J::RightElbow, {"Bip01 R Forearm"});
  s.mean(J::LeftWrist, {"Bip01 L Hand"});
  s.mean(J::RightWrist, {"Bip01 R Hand"});
  s.mean(J::Head, {"Bip01 HeadNub"});
  s.mean(J::Head, {"Bip01 Head"});
  return s;
}

MarkerSet clusters() {
  // Technical marker clusters without the static trial that would place joints in them (c3d.org
  // sample01/08: PV1-4 pelvis and RTH1-4 / RSK1-4 / RFT1-3 thigh, shank and foot clusters; sample02:
  // triads). Checked on those files: thigh clusters sit at mid-thigh (0.61-0.65 m), shank clusters at
  // mid-shank (0.28-0.34 m), foot clusters at ankle height (0.05-0.13 m), pelvis clusters at 0.9 m.
  MarkerSet s("clusters",
              "Technical clusters only (pelvis PV1-4, thigh TH1-4, shank SK1-4, foot FT1-3): approximate joints");
  auto cluster = [](const char* side, const char* segment, int n, double w) {
    MarkerSet::Definition d;
    for (int i = 1; i <= n; ++i) d.push_back({std::string(side) + segment + std::to_string(i), w / n});
    return d;
  };
  auto join = [](MarkerSet::Definition a, const MarkerSet::Definition& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const std::string pelvis = "pelvis = centre of the pelvis cluster (no static calibration)";
  s.define(J::Pelvis, cluster("", "PV", 4, 1.0), pelvis);
  s.define(J::Pelvis, cluster("", "PV", 3, 1.0), pelvis);
  for (int n : {4, 3}) {
    // No pelvis cluster (sample02 has the right half only): the hips' midpoint.
    s.define(J::Pelvis,
             join(join(cluster("L", "TH", n, 0.75), cluster("L", "SK", n, -0.25)),
                  join(cluster("R", "TH", n, 0.75), cluster("R", "SK", n, -0.25))),
             "pelvis = midpoint of the hips estimated from the thigh and shank clusters");
  }
  const std::string legs = "technical clusters without a static calibration: knee = midpoint of the thigh and shank "
                           "cluster centres, hip = thigh centre extrapolated (1.5 thigh - 0.5 shank)";
  const std::string feet = "ankle and heel = centre of the foot cluster";
  for (const char* side : {"L", "R"}) {
    const bool left = side[0] == 'L';
    for (int n : {4, 3}) {
      s.define(left ? J::LeftHip : J::RightHip, join(cluster(side, "TH", n, 1.5), cluster(side, "SK", n, -0.5)), legs);
      s.define(left ? J::LeftKnee : J::RightKnee, join(cluster(side, "TH", n, 0.5), cluster(side, "SK", n, 0.5)), legs);
    }
    s.define(left ? J::LeftAnkle : J::RightAnkle, cluster(side, "FT", 3, 1.0), feet);
    s.define(left ? J::LeftHeel : J::RightHeel, cluster(side, "FT", 3, 1.0), feet);
  }
  return s;
}

MarkerSet mobuAsf() {
  // ASF skeletons with MotionBuilder-style bone names (Vicon Blade, Vicon BodyLanguage, the CMU
  // skeleton renamed as the CMU MotionBuilder conversions name it). A bone is named after its
  // segment and its distal end is the marker (AmcReader): LeftUpLeg end = knee, LeftLeg end =
  // ankle, LeftShoulder (clavicle) end = shoulder, LeftArm end = elbow, LeftForeArm end = wrist.
  // The hip needs a bone ending at it (LHipJoint, as CMU's lhipjoint).
  MarkerSet s("mobu-asf", "ASF/AMC with MotionBuilder-style bone names (Vicon Blade, BodyLanguage): bone ends",
              LabelKind::BoneEnds);
  s.mean(J::Pelvis, {"root"});
  s.mean(J::Pelvis, {"Hips"});
  for (const char* hip : {"LHipJoint", "LeftHipJoint", "LeftHip"}) s.mean(J::LeftHip, {hip});
  for (const char* hip : {"RHipJoint", "RightHipJoint", "RightHip"}) s.mean(J::RightHip, {hip});
  s.mean(J::LeftKnee, {"LeftUpLeg"});
  s.mean(J::RightKnee, {"RightUpLeg"});
  s.mean(J::LeftAnkle, {"LeftLeg"});
  s.mean(J::RightAnkle, {"RightLeg"});
  for (const char* spine : {"Spine3", "Spine2", "Spine1"}) s.mean(J::Thorax, {spine});
  s.mean(J::LeftShoulder, {"LeftShoulder"});
  s.mean(J::RightShoulder, {"RightShoulder"});
  s.mean(J::LeftElbow, {"LeftArm"});
  s.mean(J::RightElbow, {"RightArm"});
  s.mean(J::LeftWrist, {"LeftForeArm"});
  s.mean(J::RightWrist, {"RightForeArm"});
  s.mean(J::Head, {"Head"});
  return s;
}

MarkerSet motive() {
  // OptiTrack Motive "Baseline" skeleton markers (NatNet sends them as Asset:Label).
  MarkerSet s("motive", "OptiTrack Motive baseline skeleton markers (WaistLFront, LKneeOut, LAnkleOut, BackTop, ...)");
  s.mean(J::Pelvis, {"WaistLFront", "WaistRFront", "WaistLBack", "WaistRBack"});
  hipsFromPelvis(s, "WaistLFront", "WaistRFront", {"WaistLBack", "WaistRBack"},
                 "hip centres from the waist markers as from ASIS/PSIS (Harrington weights)");
  s.mean(J::LeftKnee, {"LKneeOut"});
  s.mean(J::RightKnee, {"RKneeOut"});
  s.mean(J::LeftAnkle, {"LAnkleOut"});
  s.mean(J::RightAnkle, {"RAnkleOut"});
  s.mean(J::LeftHeel, {"LHeel"});
  s.mean(J::RightHeel, {"RHeel"});
  s.mean(J::Thorax, {"BackTop", "Chest"});
  s.mean(J::LeftShoulder, {"LShoulderTop"});
  s.mean(J::RightShoulder, {"RShoulderTop"});
  s.mean(J::LeftElbow, {"LElbowOut"});
  s.mean(J::RightElbow, {"RElbowOut"});
  s.mean(J::LeftWrist, {"LWristOut", "LWristIn"});
  s.mean(J::RightWrist, {"RWristOut", "RWristIn"});
  s.mean(J::Head, {"HeadTop", "HeadFront", "HeadSide"});
  s.mean(J::Head, {"HeadTop", "HeadFront"});
  return s;
}

MarkerSet anatomical() {
  // Any lab's anatomical landmarks, through LabelNormaliser's synonyms (the labels below are read
  // by landmark: "LKNM" finds LKNEin, L_FME, RMFC, R.Knee.Medial, pLeftKneeMedEpicondyle, ...).
  // Best definition first: joint centres, then lateral + medial means, then single markers.
  MarkerSet s("anatomical",
              "Any protocol's anatomical landmarks, read by landmark (synonyms across Plug-in Gait, CAST, ISB, Cortex, "
              "Xsens, Motive, OpenSim)");
  s.mean(J::Pelvis, {"LASI", "RASI", "LPSI", "RPSI"});
  s.mean(J::Pelvis, {"LASI", "RASI", "SACR"});
  s.mean(J::Pelvis, {"LHJC", "RHJC"});
  s.mean(J::Pelvis, {"LHIP", "RHIP", "SACR"});
  s.mean(J::Pelvis, {"LGTR", "RGTR"});
  s.mean(J::LeftHip, {"LHJC"});
  s.mean(J::RightHip, {"RHJC"});
  hipsFromPelvis(s, "LASI", "RASI", {"LPSI", "RPSI"});
  hipsFromPelvis(s, "LASI", "RASI", {"SACR"});
  s.mean(J::LeftHip, {"LHIP"});
  s.mean(J::RightHip, {"RHIP"});
  s.define(J::LeftHip, {{"LGTR", 1.0}}, "hip centre = greater trochanter marker (lateral of the joint)");
  s.define(J::RightHip, {{"RGTR", 1.0}}, "hip centre = greater trochanter marker (lateral of the joint)");
  s.mean(J::LeftKnee, {"LKJC"});
  s.mean(J::RightKnee, {"RKJC"});
  s.mean(J::LeftKnee, {"LKNE", "LKNM"});
  s.mean(J::RightKnee, {"RKNE", "RKNM"});
  s.mean(J::LeftKnee, {"LKNE"});
  s.mean(J::RightKnee, {"RKNE"});
  s.mean(J::LeftAnkle, {"LAJC"});
  s.mean(J::RightAnkle, {"RAJC"});
  s.mean(J::LeftAnkle, {"LANK", "LANM"});
  s.mean(J::RightAnkle, {"RANK", "RANM"});
  s.mean(J::LeftAnkle, {"LANK"});
  s.mean(J::RightAnkle, {"RANK"});
  s.mean(J::LeftHeel, {"LHEE"});
  s.mean(J::RightHeel, {"RHEE"});
  s.mean(J::Thorax, {"C7", "CLAV"});
  s.mean(J::Thorax, {"C7", "STRN"});
  s.mean(J::Thorax, {"LSHO", "RSHO"});
  s.mean(J::Thorax, {"C7"});
  s.mean(J::LeftShoulder, {"LSHO"});
  s.mean(J::RightShoulder, {"RSHO"});
  s.mean(J::LeftElbow, {"LELB", "LELM"});
  s.mean(J::RightElbow, {"RELB", "RELM"});
  s.mean(J::LeftElbow, {"LELB"});
  s.mean(J::RightElbow, {"RELB"});
  s.mean(J::LeftWrist, {"LWRA", "LWRB"});
  s.mean(J::RightWrist, {"RWRA", "RWRB"});
  s.mean(J::LeftWrist, {"LWRI"});
  s.mean(J::RightWrist, {"RWRI"});
  s.mean(J::Head, {"LFHD", "RFHD", "LBHD", "RBHD"});
  s.mean(J::Head, {"FHEA", "RHEA", "THEA"});
  s.mean(J::Head, {"LTMP", "RTMP", "THEA"});
  s.mean(J::Head, {"LEAR", "REAR", "THEA"});
  s.mean(J::Head, {"LFHD", "RFHD"});
  s.mean(J::Head, {"LEAR", "REAR"});
  s.mean(J::Head, {"THEA"});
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
      plugInGait(true), plugInGait(false), helenHayes(),       qualisys(),   xsens(),
      opensimGait2354(), opensimFullBody(), opensimJointCentres(), descriptive(), cmuAsf(),
      cmuBvh(),         motive(),          anatomical(),       clusters(),   mobuAsf(),
      mobuBvh(),        bipedBvh()};
  return sets;
}

const MarkerSet* MarkerSetCatalog::find(std::string_view name) {
  for (const auto& s : presets())
    if (s.name() == name) return &s;
  return nullptr;
}

std::string MarkerSetCatalog::names() {
  std::string out;
  for (const auto& s : presets()) out += (out.empty() ? "" : ", ") + s.name();
  return out;
}

MarkerSetScore MarkerSetCatalog::score(const MarkerSet& set, const LabelIndex& labels, LabelKind kind) {
  MarkerSetScore sc;
  sc.set = &set;
  sc.binding = set.bind(labels);
  sc.resolved = sc.binding.resolvedJointCount();
  sc.unresolved = definedButUnresolved(set, sc.binding);
  if (kind != LabelKind::Any && set.kind() != kind)
    sc.why_not = "reads " + std::string(labelKindName(set.kind())) + ", the recording has " +
                 std::string(labelKindName(kind));
  else if (!sc.binding.resolves(Joint::Pelvis))
    sc.why_not = "the pelvis does not resolve";
  sc.eligible = sc.why_not.empty();
  return sc;
}

std::vector<MarkerSetScore> MarkerSetCatalog::rank(const LabelIndex& labels, LabelKind kind) {
  std::vector<MarkerSetScore> scores;
  for (const auto& s : presets()) scores.push_back(score(s, labels, kind));
  std::stable_sort(scores.begin(), scores.end(), [](const MarkerSetScore& a, const MarkerSetScore& b) {
    if (a.eligible != b.eligible) return a.eligible;
    if (a.resolved != b.resolved) return a.resolved > b.resolved;
    if (a.binding.synonymTerms() != b.binding.synonymTerms()) return a.binding.synonymTerms() < b.binding.synonymTerms();
    return a.unresolved < b.unresolved;
  });
  return scores;
}

MarkerSetChoice MarkerSetCatalog::use(const MarkerSet& set, const MarkerSequence& markers) {
  const auto present = MarkerSet::presentMarkers(markers);
  return use(set, markers.labels, &present);
}

MarkerSetChoice MarkerSetCatalog::choose(const MarkerSequence& markers, LabelKind kind) {
  const auto present = MarkerSet::presentMarkers(markers);
  return choose(markers.labels, &present, kind);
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
                                         const std::vector<std::uint8_t>* present, LabelKind kind) {
  std::vector<MarkerSetScore> scores = rank(LabelIndex(labels, present), kind);
  MarkerSetChoice best;
  if (scores.empty() || !scores.front().eligible) return best;
  best.set = scores.front().set;
  best.binding = std::move(scores.front().binding);
  best.resolved = scores.front().resolved;
  return best;
}

}  // namespace aspace::analysis
