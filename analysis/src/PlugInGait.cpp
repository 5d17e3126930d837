#include "aspace/analysis/PlugInGait.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace aspace::analysis {
namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double mm = 0.001;  // metres per millimetre

// Davis et al. (1991) hip joint centre regression as Plug-in Gait uses it (lengths in mm).
constexpr double kHipTheta = 0.5;     // rad
constexpr double kHipBeta = 0.314;    // rad
constexpr double kHipCSlope = 0.115;  // C = 0.115 x mean leg length - 15.3
constexpr double kHipCIntercept = 15.3;
constexpr double kTrochanterSlope = 0.1288;  // ASIS-trochanter distance = 0.1288 x leg length - 48.56
constexpr double kTrochanterIntercept = 48.56;

bool known(double v) { return std::isfinite(v) && v != 0.0; }

std::string format(const char* fmt, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Marker lookup: the exact label, or the label after a subject prefix ("A22:LASI").
class Markers {
 public:
  explicit Markers(const MarkerSequence& m) : m_(m) {}
  int find(const std::string& name) const {
    int prefixed = -1;
    for (int i = 0; i < m_.markerCount(); ++i) {
      const std::string& l = m_.labels[static_cast<std::size_t>(i)];
      if (l == name) return present(i) ? i : -1;
      if (prefixed < 0 && l.size() > name.size() && l[l.size() - name.size() - 1] == ':' &&
          l.compare(l.size() - name.size(), name.size(), name) == 0 && present(i))
        prefixed = i;
    }
    return prefixed;
  }
  bool valid(int marker, int frame) const { return marker >= 0 && !m_.isMissing(frame, marker); }
  Eigen::Vector3d at(int marker, int frame) const { return m_.position(frame, marker); }

 private:
  bool present(int i) const { return (m_.missing.col(i) == 0).any(); }
  const MarkerSequence& m_;
};

// The point J with |J - lat| = delta, (lat - J) perpendicular to (prox - J), in the plane of prox, wand
// and lat, on the medial side: Plug-in Gait's chord construction of the knee and ankle centres.
std::optional<Eigen::Vector3d> chord(const Eigen::Vector3d& prox, const Eigen::Vector3d& wand, const Eigen::Vector3d& lat,
                                     double delta, const Eigen::Vector3d& medial) {
  Eigen::Vector3d u = prox - lat;
  const double d = u.norm();
  if (!(d > delta) || !(delta > 0)) return std::nullopt;
  u /= d;
  const Eigen::Vector3d n = (wand - lat).cross(prox - lat);
  if (!(n.norm() > 1e-12)) return std::nullopt;
  Eigen::Vector3d v = n.normalized().cross(u);
  if (v.dot(medial) < 0) v = -v;
  const double c = delta / d;
  return lat + delta * (c * u + std::sqrt(1.0 - c * c) * v);
}

double median(std::vector<double> v) {
  if (v.empty()) return nan_value;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

const char* sideName(int s) { return s == 0 ? "left" : "right"; }

}  // namespace

PlugInGait& PlugInGait::compute(const MarkerSequence& markers) {
  const int F = markers.frameCount();
  angles_.setConstant(F, kClinicalChannelCount, nan_value);
  centres_.setConstant(F, 3 * kCentreCount, nan_value);
  notes_.clear();
  for (auto& u : unavailable_) u.clear();
  used_ = subject_;
  const Markers mk(markers);

  // --- which markers the file has ------------------------------------------------------------------
  // Helen Hayes names (Davis et al.'s marker set, from which Plug-in Gait's comes) are accepted too:
  // VSAC for the sacrum, SHA for the shank wand.
  const int lasi = mk.find("LASI"), rasi = mk.find("RASI"), lpsi = mk.find("LPSI"), rpsi = mk.find("RPSI");
  const int sacr = mk.find("SACR") >= 0 ? mk.find("SACR") : mk.find("VSAC");
  const bool hasBack = sacr >= 0 || (lpsi >= 0 && rpsi >= 0);
  struct Leg {
    int asi, thi, kne, tib, ank, toe;
  };
  std::array<Leg, 2> leg;
  for (int s = 0; s < 2; ++s) {
    const std::string p = s == 0 ? "L" : "R";
    const int tib = mk.find(p + "TIB") >= 0 ? mk.find(p + "TIB") : mk.find(p + "SHA");
    leg[s] = {s == 0 ? lasi : rasi, mk.find(p + "THI"), mk.find(p + "KNE"), tib, mk.find(p + "ANK"), mk.find(p + "TOE")};
  }
  std::string pelvisMissing;
  const auto need = [](std::string& list, int marker, const std::string& name) {
    if (marker < 0) list += (list.empty() ? "" : ", ") + name;
  };
  need(pelvisMissing, lasi, "LASI");
  need(pelvisMissing, rasi, "RASI");
  if (!hasBack) pelvisMissing += std::string(pelvisMissing.empty() ? "" : ", ") + "SACR or LPSI+RPSI";
  if (!pelvisMissing.empty()) {
    for (int j = 0; j < kClinicalJointCount; ++j) unavailable_[j] = "no pelvis: missing " + pelvisMissing;
    status_ = Status::NoPelvis;
    return *this;
  }

  // --- subject measurements: stated, estimated from the markers, or defaulted ------------------------
  if (!known(used_.markerDiameter)) {
    used_.markerDiameter = options_.defaultMarkerDiameter;
    notes_.push_back(format("marker diameter %.0f mm (default: the file states none)", used_.markerDiameter));
  }
  if (!known(used_.interAsisDistance)) {
    std::vector<double> d;
    for (int f = 0; f < F; ++f)
      if (mk.valid(lasi, f) && mk.valid(rasi, f)) d.push_back((mk.at(lasi, f) - mk.at(rasi, f)).norm() / mm);
    used_.interAsisDistance = median(d);
    notes_.push_back(format("inter-ASIS distance %.1f mm measured from the markers (median)", used_.interAsisDistance));
  }
  std::array<bool, 2> legKnown{};
  for (int s = 0; s < 2; ++s) {
    const Leg& l = leg[s];
    if (!known(used_.legLength[s])) {
      std::vector<double> d;
      for (int f = 0; f < F; ++f)
        if (mk.valid(l.asi, f) && mk.valid(l.kne, f) && mk.valid(l.ank, f))
          d.push_back(((mk.at(l.asi, f) - mk.at(l.kne, f)).norm() + (mk.at(l.kne, f) - mk.at(l.ank, f)).norm()) / mm);
      used_.legLength[s] = median(d);
      if (std::isfinite(used_.legLength[s]))
        notes_.push_back(std::string(sideName(s)) +
                         format(" leg length %.0f mm estimated from the markers (ASIS-knee-ankle, median)",
                                used_.legLength[s]));
    }
    legKnown[s] = std::isfinite(used_.legLength[s]);
  }
  // The regression's C takes the mean leg length; one known side stands for both.
  double meanLeg = nan_value;
  if (legKnown[0] && legKnown[1]) meanLeg = 0.5 * (used_.legLength[0] + used_.legLength[1]);
  else if (legKnown[0] || legKnown[1]) meanLeg = legKnown[0] ? used_.legLength[0] : used_.legLength[1];
  bool staticNoted = false;
  for (int s = 0; s < 2; ++s) {
    const std::string side = sideName(s);
    if (!known(used_.asisTrochanterDistance[s]) && std::isfinite(used_.legLength[s]))
      used_.asisTrochanterDistance[s] = kTrochanterSlope * used_.legLength[s] - kTrochanterIntercept;
    if (!known(used_.kneeWidth[s])) {
      used_.kneeWidth[s] = options_.defaultKneeWidth;
      notes_.push_back(side + format(" knee width %.0f mm (default: the file states none)", used_.kneeWidth[s]));
    }
    if (!known(used_.ankleWidth[s])) {
      used_.ankleWidth[s] = options_.defaultAnkleWidth;
      notes_.push_back(side + format(" ankle width %.0f mm (default: the file states none)", used_.ankleWidth[s]));
    }
    for (double* v : {&used_.thighRotation[s], &used_.shankRotation[s], &used_.tibialTorsion[s]})
      if (!std::isfinite(*v)) *v = 0.0;
    if (!std::isfinite(used_.staticPlantarFlexion[s]) || !std::isfinite(used_.staticRotationOffset[s])) {
      if (!staticNoted)
        notes_.push_back("no static calibration offsets (StaticPlantFlex / StaticRotOff) for the " + side +
                         " foot: its ankle angles and foot progression use the uncorrected foot (ankle to toe)");
      staticNoted = true;
      if (!std::isfinite(used_.staticPlantarFlexion[s])) used_.staticPlantarFlexion[s] = 0.0;
      if (!std::isfinite(used_.staticRotationOffset[s])) used_.staticRotationOffset[s] = 0.0;
    }
  }

  // --- what each joint needs -------------------------------------------------------------------------
  std::array<bool, 2> hipOk{}, kneeOk{}, ankleOk{};
  for (int s = 0; s < 2; ++s) {
    const Leg& l = leg[s];
    const std::string p = s == 0 ? "L" : "R";
    std::string hipMissing, kneeMissing, ankleMissing;
    need(hipMissing, l.thi, p + "THI");
    need(hipMissing, l.kne, p + "KNE");
    if (!std::isfinite(meanLeg)) hipMissing += std::string(hipMissing.empty() ? "" : ", ") + "leg length (not stated; " + p + "ANK needed to estimate it)";
    kneeMissing = hipMissing;
    need(kneeMissing, l.tib, p + "TIB");
    need(kneeMissing, l.ank, p + "ANK");
    ankleMissing = kneeMissing;
    need(ankleMissing, l.toe, p + "TOE");
    const int hipJ = s == 0 ? static_cast<int>(ClinicalJoint::LeftHip) : static_cast<int>(ClinicalJoint::RightHip);
    if (!hipMissing.empty()) unavailable_[hipJ] = "missing " + hipMissing;
    if (!kneeMissing.empty()) unavailable_[hipJ + 1] = "missing " + kneeMissing;
    if (!ankleMissing.empty()) {
      unavailable_[hipJ + 2] = "missing " + ankleMissing;
      unavailable_[static_cast<int>(s == 0 ? ClinicalJoint::LeftFoot : ClinicalJoint::RightFoot)] = "missing " + ankleMissing;
    }
    hipOk[s] = hipMissing.empty();
    kneeOk[s] = kneeMissing.empty();
    ankleOk[s] = ankleMissing.empty();
  }

  // --- per frame: pelvis, joint centres, segment frames --------------------------------------------
  std::vector<SegmentFrames> frames(static_cast<std::size_t>(F));
  Eigen::MatrixX3d origin = Eigen::MatrixX3d::Constant(F, 3, nan_value), forward = origin;
  const double C = kHipCSlope * meanLeg - kHipCIntercept;
  const double md = used_.markerDiameter;
  for (int f = 0; f < F; ++f) {
    SegmentFrames& sf = frames[static_cast<std::size_t>(f)];
    if (!mk.valid(lasi, f) || !mk.valid(rasi, f)) continue;
    Eigen::Vector3d back;
    if (mk.valid(sacr, f)) back = mk.at(sacr, f);
    else if (mk.valid(lpsi, f) && mk.valid(rpsi, f)) back = 0.5 * (mk.at(lpsi, f) + mk.at(rpsi, f));
    else continue;
    const Eigen::Vector3d o = 0.5 * (mk.at(lasi, f) + mk.at(rasi, f));
    const Eigen::Vector3d y = (mk.at(lasi, f) - mk.at(rasi, f)).normalized();
    Eigen::Vector3d x = o - back;
    x -= x.dot(y) * y;
    if (!(x.norm() > 1e-9) || !y.allFinite()) continue;
    x.normalize();
    Eigen::Matrix3d pelvis;
    pelvis << x, y, x.cross(y);
    sf.set(SegmentFrames::Pelvis, pelvis);
    origin.row(f) = o.transpose();
    forward.row(f) = x.transpose();

    for (int s = 0; s < 2; ++s) {
      if (!hipOk[s]) continue;
      const Leg& l = leg[s];
      const double side = s == 0 ? 1.0 : -1.0;  // left +Y, right -Y
      const Eigen::Vector3d medial = -side * y;
      const double troc = used_.asisTrochanterDistance[s] + 0.5 * md;
      const Eigen::Vector3d hipLocal(C * std::cos(kHipTheta) * std::sin(kHipBeta) - troc * std::cos(kHipBeta),
                                     side * (0.5 * used_.interAsisDistance - C * std::sin(kHipTheta)),
                                     -C * std::cos(kHipTheta) * std::cos(kHipBeta) - troc * std::sin(kHipBeta));
      const Eigen::Vector3d hjc = o + pelvis * (hipLocal * mm);
      centres_.block<1, 3>(f, 3 * (LeftHip + s)) = hjc.transpose();
      if (!mk.valid(l.thi, f) || !mk.valid(l.kne, f)) continue;
      const Eigen::Vector3d kne = mk.at(l.kne, f);
      // Thigh rotation offset: the wand turned about the hip-to-knee-marker line before the chord.
      const Eigen::Vector3d thi =
          hjc + Eigen::AngleAxisd(side * used_.thighRotation[s], (kne - hjc).normalized()) * (mk.at(l.thi, f) - hjc);
      const auto kjc = chord(hjc, thi, kne, 0.5 * (used_.kneeWidth[s] + md) * mm, medial);
      if (!kjc) continue;
      centres_.block<1, 3>(f, 3 * (LeftKnee + s)) = kjc->transpose();
      const auto thigh = frameFromZY(hjc - *kjc, side * (kne - *kjc));
      if (!thigh) continue;
      sf.set(s == 0 ? SegmentFrames::LeftThigh : SegmentFrames::RightThigh, *thigh);
      if (!kneeOk[s] || !mk.valid(l.tib, f) || !mk.valid(l.ank, f)) continue;
      const Eigen::Vector3d ank = mk.at(l.ank, f);
      const Eigen::Vector3d tib =
          *kjc + Eigen::AngleAxisd(side * used_.shankRotation[s], (ank - *kjc).normalized()) * (mk.at(l.tib, f) - *kjc);
      const auto ajc = chord(*kjc, tib, ank, 0.5 * (used_.ankleWidth[s] + md) * mm, medial);
      if (!ajc) continue;
      centres_.block<1, 3>(f, 3 * (LeftAnkle + s)) = ajc->transpose();
      const auto shank = frameFromZY(*kjc - *ajc, side * (ank - *ajc));
      if (!shank) continue;
      sf.set(s == 0 ? SegmentFrames::LeftShank : SegmentFrames::RightShank, *shank);
      // The knee uses the shank without tibial torsion (its Y along the knee's flexion axis).
      sf.set(s == 0 ? SegmentFrames::LeftKneeShank : SegmentFrames::RightKneeShank,
             rotateAboutOwnAxis(*shank, 2, side * used_.tibialTorsion[s]));
      if (!ankleOk[s] || !mk.valid(l.toe, f)) continue;
      const auto foot = frameFromXY(mk.at(l.toe, f) - *ajc, shank->col(1));
      if (!foot) continue;
      // Static offsets: the foot lifted by the plantarflexion offset, then turned by the rotation offset.
      const Eigen::Matrix3d corrected = rotateAboutOwnAxis(
          rotateAboutOwnAxis(*foot, 1, -used_.staticPlantarFlexion[s]), 2, -side * used_.staticRotationOffset[s]);
      sf.set(s == 0 ? SegmentFrames::LeftFoot : SegmentFrames::RightFoot, corrected);
    }
  }

  const auto progression = progressionFrame(origin, forward, options_.up, true);
  if (!progression) {
    status_ = Status::NoPelvis;
    for (int j = 0; j < kClinicalJointCount; ++j)
      if (unavailable_[j].empty()) unavailable_[j] = "no frame with a complete pelvis";
    return *this;
  }
  for (int f = 0; f < F; ++f) {
    SegmentFrames& sf = frames[static_cast<std::size_t>(f)];
    sf.progression = *progression;
    Eigen::Matrix<double, 1, kClinicalChannelCount> row;
    clinicalAngles(sf, row.data());
    angles_.row(f) = row;
  }
  status_ = Status::Ok;
  return *this;
}

}  // namespace aspace::analysis
