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

// Appends `name` to a comma-separated list of missing markers when `marker` was not found.
void pigNoteMissing(std::string& list, int marker, const std::string& name) {
  if (marker < 0) list += (list.empty() ? "" : ", ") + name;
}

struct PigLegMarkers {
  int asi, thi, kne, tib, ank, toe;
};

// Which markers the file has. Helen Hayes names (Davis et al.'s marker set, from which Plug-in Gait's
// comes) are accepted too: VSAC for the sacrum, SHA for the shank wand.
struct PigMarkerSet {
  int lasi, rasi, lpsi, rpsi, sacr;
  std::array<PigLegMarkers, 2> leg;

  explicit PigMarkerSet(const Markers& mk)
      : lasi(mk.find("LASI")), rasi(mk.find("RASI")), lpsi(mk.find("LPSI")), rpsi(mk.find("RPSI")),
        sacr(mk.find("SACR") >= 0 ? mk.find("SACR") : mk.find("VSAC")) {
    for (int s = 0; s < 2; ++s) {
      const std::string p = s == 0 ? "L" : "R";
      const int tib = mk.find(p + "TIB") >= 0 ? mk.find(p + "TIB") : mk.find(p + "SHA");
      leg[s] = {s == 0 ? lasi : rasi, mk.find(p + "THI"), mk.find(p + "KNE"), tib, mk.find(p + "ANK"), mk.find(p + "TOE")};
    }
  }
  bool hasBack() const { return sacr >= 0 || (lpsi >= 0 && rpsi >= 0); }
  // The pelvis markers missing ("" when the pelvis can be built).
  std::string pelvisMissing() const {
    std::string missing;
    pigNoteMissing(missing, lasi, "LASI");
    pigNoteMissing(missing, rasi, "RASI");
    if (!hasBack()) missing += std::string(missing.empty() ? "" : ", ") + "SACR or LPSI+RPSI";
    return missing;
  }
};

// Subject measurements not stated: the inter-ASIS distance and leg lengths estimated from the markers
// (medians over frames). Returns the mean leg length the hip regression uses (one known side stands for both).
double pigEstimateLengths(PlugInGaitSubject& used, std::vector<std::string>& notes, const Markers& mk,
                          const PigMarkerSet& ms, int F) {
  if (!known(used.interAsisDistance)) {
    std::vector<double> d;
    for (int f = 0; f < F; ++f)
      if (mk.valid(ms.lasi, f) && mk.valid(ms.rasi, f)) d.push_back((mk.at(ms.lasi, f) - mk.at(ms.rasi, f)).norm() / mm);
    used.interAsisDistance = median(d);
    notes.push_back(format("inter-ASIS distance %.1f mm measured from the markers (median)", used.interAsisDistance));
  }
  std::array<bool, 2> legKnown{};
  for (int s = 0; s < 2; ++s) {
    const PigLegMarkers& l = ms.leg[s];
    if (!known(used.legLength[s])) {
      std::vector<double> d;
      for (int f = 0; f < F; ++f)
        if (mk.valid(l.asi, f) && mk.valid(l.kne, f) && mk.valid(l.ank, f))
          d.push_back(((mk.at(l.asi, f) - mk.at(l.kne, f)).norm() + (mk.at(l.kne, f) - mk.at(l.ank, f)).norm()) / mm);
      used.legLength[s] = median(d);
      if (std::isfinite(used.legLength[s]))
        notes.push_back(std::string(sideName(s)) +
                        format(" leg length %.0f mm estimated from the markers (ASIS-knee-ankle, median)",
                               used.legLength[s]));
    }
    legKnown[s] = std::isfinite(used.legLength[s]);
  }
  if (legKnown[0] && legKnown[1]) return 0.5 * (used.legLength[0] + used.legLength[1]);
  if (legKnown[0] || legKnown[1]) return legKnown[0] ? used.legLength[0] : used.legLength[1];
  return nan_value;
}

// Per side: trochanter distance from the regression, default widths, zero wand offsets and static offsets
// where the file states none (each default said in a note).
void pigDefaultSideMeasurements(PlugInGaitSubject& used, std::vector<std::string>& notes,
                                const PlugInGait::Options& options) {
  bool staticNoted = false;
  for (int s = 0; s < 2; ++s) {
    const std::string side = sideName(s);
    if (!known(used.asisTrochanterDistance[s]) && std::isfinite(used.legLength[s]))
      used.asisTrochanterDistance[s] = kTrochanterSlope * used.legLength[s] - kTrochanterIntercept;
    if (!known(used.kneeWidth[s])) {
      used.kneeWidth[s] = options.defaultKneeWidth;
      notes.push_back(side + format(" knee width %.0f mm (default: the file states none)", used.kneeWidth[s]));
    }
    if (!known(used.ankleWidth[s])) {
      used.ankleWidth[s] = options.defaultAnkleWidth;
      notes.push_back(side + format(" ankle width %.0f mm (default: the file states none)", used.ankleWidth[s]));
    }
    for (double* v : {&used.thighRotation[s], &used.shankRotation[s], &used.tibialTorsion[s]})
      if (!std::isfinite(*v)) *v = 0.0;
    if (!std::isfinite(used.staticPlantarFlexion[s]) || !std::isfinite(used.staticRotationOffset[s])) {
      if (!staticNoted)
        notes.push_back("no static calibration offsets (StaticPlantFlex / StaticRotOff) for the " + side +
                        " foot: its ankle angles and foot progression use the uncorrected foot (ankle to toe)");
      staticNoted = true;
      if (!std::isfinite(used.staticPlantarFlexion[s])) used.staticPlantarFlexion[s] = 0.0;
      if (!std::isfinite(used.staticRotationOffset[s])) used.staticRotationOffset[s] = 0.0;
    }
  }
}

// Which joints each side can have: every marker of the chain up to the joint, and a leg length.
struct PigJointsPossible {
  std::array<bool, 2> hip{}, knee{}, ankle{};
};

PigJointsPossible pigJointsPossible(const PigMarkerSet& ms, double meanLeg,
                                    std::array<std::string, kClinicalJointCount>& unavailable) {
  PigJointsPossible ok;
  for (int s = 0; s < 2; ++s) {
    const PigLegMarkers& l = ms.leg[s];
    const std::string p = s == 0 ? "L" : "R";
    std::string hipMissing, kneeMissing, ankleMissing;
    pigNoteMissing(hipMissing, l.thi, p + "THI");
    pigNoteMissing(hipMissing, l.kne, p + "KNE");
    if (!std::isfinite(meanLeg)) hipMissing += std::string(hipMissing.empty() ? "" : ", ") + "leg length (not stated; " + p + "ANK needed to estimate it)";
    kneeMissing = hipMissing;
    pigNoteMissing(kneeMissing, l.tib, p + "TIB");
    pigNoteMissing(kneeMissing, l.ank, p + "ANK");
    ankleMissing = kneeMissing;
    pigNoteMissing(ankleMissing, l.toe, p + "TOE");
    const int hipJ = s == 0 ? static_cast<int>(ClinicalJoint::LeftHip) : static_cast<int>(ClinicalJoint::RightHip);
    if (!hipMissing.empty()) unavailable[hipJ] = "missing " + hipMissing;
    if (!kneeMissing.empty()) unavailable[hipJ + 1] = "missing " + kneeMissing;
    if (!ankleMissing.empty()) {
      unavailable[hipJ + 2] = "missing " + ankleMissing;
      unavailable[static_cast<int>(s == 0 ? ClinicalJoint::LeftFoot : ClinicalJoint::RightFoot)] = "missing " + ankleMissing;
    }
    ok.hip[s] = hipMissing.empty();
    ok.knee[s] = kneeMissing.empty();
    ok.ankle[s] = ankleMissing.empty();
  }
  return ok;
}

// The pelvis of one frame: origin between the ASIS, Y to the left ASIS, X forward from the sacrum.
struct PigPelvis {
  Eigen::Vector3d origin;
  Eigen::Matrix3d axes;
};

std::optional<PigPelvis> pigPelvisAt(const Markers& mk, const PigMarkerSet& ms, int f) {
  if (!mk.valid(ms.lasi, f) || !mk.valid(ms.rasi, f)) return std::nullopt;
  Eigen::Vector3d back;
  if (mk.valid(ms.sacr, f)) back = mk.at(ms.sacr, f);
  else if (mk.valid(ms.lpsi, f) && mk.valid(ms.rpsi, f)) back = 0.5 * (mk.at(ms.lpsi, f) + mk.at(ms.rpsi, f));
  else return std::nullopt;
  const Eigen::Vector3d o = 0.5 * (mk.at(ms.lasi, f) + mk.at(ms.rasi, f));
  const Eigen::Vector3d y = (mk.at(ms.lasi, f) - mk.at(ms.rasi, f)).normalized();
  Eigen::Vector3d x = o - back;
  x -= x.dot(y) * y;
  if (!(x.norm() > 1e-9) || !y.allFinite()) return std::nullopt;
  x.normalize();
  PigPelvis pelvis{o, {}};
  pelvis.axes << x, y, x.cross(y);
  return pelvis;
}

// One leg of one frame: hip centre by the regression, knee and ankle centres by the chord construction,
// thigh, shank and foot frames; stops at the first link it cannot build.
struct PigLegInputs {
  const Markers& mk;
  const PigLegMarkers& l;
  const PlugInGaitSubject& used;
  const PigJointsPossible& ok;
  double hipC;  // the regression's C (mm)
};

void pigLegAt(const PigLegInputs& in, int s, int f, const PigPelvis& pelvis, SegmentFrames& sf,
              Eigen::MatrixXd& centres) {
  const Markers& mk = in.mk;
  const PigLegMarkers& l = in.l;
  const PlugInGaitSubject& used = in.used;
  const double C = in.hipC, md = used.markerDiameter;
  const double side = s == 0 ? 1.0 : -1.0;  // left +Y, right -Y
  const Eigen::Vector3d medial = -side * pelvis.axes.col(1);
  const double troc = used.asisTrochanterDistance[s] + 0.5 * md;
  const Eigen::Vector3d hipLocal(C * std::cos(kHipTheta) * std::sin(kHipBeta) - troc * std::cos(kHipBeta),
                                 side * (0.5 * used.interAsisDistance - C * std::sin(kHipTheta)),
                                 -C * std::cos(kHipTheta) * std::cos(kHipBeta) - troc * std::sin(kHipBeta));
  const Eigen::Vector3d hjc = pelvis.origin + pelvis.axes * (hipLocal * mm);
  centres.block<1, 3>(f, 3 * (PlugInGait::LeftHip + s)) = hjc.transpose();
  if (!mk.valid(l.thi, f) || !mk.valid(l.kne, f)) return;
  const Eigen::Vector3d kne = mk.at(l.kne, f);
  // Thigh rotation offset: the wand turned about the hip-to-knee-marker line before the chord.
  const Eigen::Vector3d thi =
      hjc + Eigen::AngleAxisd(side * used.thighRotation[s], (kne - hjc).normalized()) * (mk.at(l.thi, f) - hjc);
  const auto kjc = chord(hjc, thi, kne, 0.5 * (used.kneeWidth[s] + md) * mm, medial);
  if (!kjc) return;
  centres.block<1, 3>(f, 3 * (PlugInGait::LeftKnee + s)) = kjc->transpose();
  const auto thigh = frameFromZY(hjc - *kjc, side * (kne - *kjc));
  if (!thigh) return;
  sf.set(s == 0 ? SegmentFrames::LeftThigh : SegmentFrames::RightThigh, *thigh);
  if (!in.ok.knee[s] || !mk.valid(l.tib, f) || !mk.valid(l.ank, f)) return;
  const Eigen::Vector3d ank = mk.at(l.ank, f);
  const Eigen::Vector3d tib =
      *kjc + Eigen::AngleAxisd(side * used.shankRotation[s], (ank - *kjc).normalized()) * (mk.at(l.tib, f) - *kjc);
  const auto ajc = chord(*kjc, tib, ank, 0.5 * (used.ankleWidth[s] + md) * mm, medial);
  if (!ajc) return;
  centres.block<1, 3>(f, 3 * (PlugInGait::LeftAnkle + s)) = ajc->transpose();
  const auto shank = frameFromZY(*kjc - *ajc, side * (ank - *ajc));
  if (!shank) return;
  sf.set(s == 0 ? SegmentFrames::LeftShank : SegmentFrames::RightShank, *shank);
  // The knee uses the shank without tibial torsion (its Y along the knee's flexion axis).
  sf.set(s == 0 ? SegmentFrames::LeftKneeShank : SegmentFrames::RightKneeShank,
         rotateAboutOwnAxis(*shank, 2, side * used.tibialTorsion[s]));
  if (!in.ok.ankle[s] || !mk.valid(l.toe, f)) return;
  const auto foot = frameFromXY(mk.at(l.toe, f) - *ajc, shank->col(1));
  if (!foot) return;
  // Static offsets: the foot lifted by the plantarflexion offset, then turned by the rotation offset.
  const Eigen::Matrix3d corrected = rotateAboutOwnAxis(
      rotateAboutOwnAxis(*foot, 1, -used.staticPlantarFlexion[s]), 2, -side * used.staticRotationOffset[s]);
  sf.set(s == 0 ? SegmentFrames::LeftFoot : SegmentFrames::RightFoot, corrected);
}

}  // namespace

PlugInGait& PlugInGait::compute(const MarkerSequence& markers) {
  const int F = markers.frameCount();
  angles_.setConstant(F, kClinicalChannelCount, nan_value);
  centres_.setConstant(F, 3 * kCentreCount, nan_value);
  notes_.clear();
  for (auto& u : unavailable_) u.clear();
  used_ = subject_;
  const Markers mk(markers);
  const PigMarkerSet ms(mk);
  const std::string pelvisMissing = ms.pelvisMissing();
  if (!pelvisMissing.empty()) {
    for (int j = 0; j < kClinicalJointCount; ++j) unavailable_[j] = "no pelvis: missing " + pelvisMissing;
    status_ = Status::NoPelvis;
    return *this;
  }

  // Subject measurements: stated, estimated from the markers, or defaulted.
  if (!known(used_.markerDiameter)) {
    used_.markerDiameter = options_.defaultMarkerDiameter;
    notes_.push_back(format("marker diameter %.0f mm (default: the file states none)", used_.markerDiameter));
  }
  const double meanLeg = pigEstimateLengths(used_, notes_, mk, ms, F);
  pigDefaultSideMeasurements(used_, notes_, options_);
  const PigJointsPossible ok = pigJointsPossible(ms, meanLeg, unavailable_);

  // Per frame: pelvis, joint centres, segment frames.
  std::vector<SegmentFrames> frames(static_cast<std::size_t>(F));
  Eigen::MatrixX3d origin = Eigen::MatrixX3d::Constant(F, 3, nan_value), forward = origin;
  const double C = kHipCSlope * meanLeg - kHipCIntercept;
  for (int f = 0; f < F; ++f) {
    SegmentFrames& sf = frames[static_cast<std::size_t>(f)];
    const auto pelvis = pigPelvisAt(mk, ms, f);
    if (!pelvis) continue;
    sf.set(SegmentFrames::Pelvis, pelvis->axes);
    origin.row(f) = pelvis->origin.transpose();
    forward.row(f) = pelvis->axes.col(0).transpose();
    for (int s = 0; s < 2; ++s)
      if (ok.hip[s]) pigLegAt({mk, ms.leg[s], used_, ok, C}, s, f, *pelvis, sf, centres_);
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
