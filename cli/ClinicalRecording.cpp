#include "ClinicalRecording.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

#include "aspace/analysis/SkeletonKinematics.h"

namespace aspace::cli {
namespace {

std::string compact(std::string_view s) {
  std::string out;
  for (char c : s)
    if (c != ' ' && c != '_') out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// PROCESSING:<name>, matched ignoring case, spaces and underscores ("MARKER DIAMETER"); Vicon's
// "not set" value (about -1.7e38) is no value.
double processing(const acquisition::Recording& r, std::string_view name) {
  const std::string want = compact(name);
  for (const auto& p : r.parameters)
    if (p.group == "PROCESSING" && compact(p.name) == want && !p.numbers.empty()) {
      const double v = p.numbers.front();
      return std::isfinite(v) && std::abs(v) < 1e30 ? v : analysis::PlugInGaitSubject::unknown;
    }
  return analysis::PlugInGaitSubject::unknown;
}

bool isWorkstation(const acquisition::Recording& r) {
  const acquisition::RecordingParameter* p = r.parameter("MANUFACTURER", "SOFTWARE");
  return p && !p->strings.empty() && p->strings.front().find("Workstation") != std::string::npos;
}

}  // namespace

analysis::PlugInGaitSubject plugInGaitSubject(const acquisition::Recording& r, std::vector<std::string>& notes) {
  analysis::PlugInGaitSubject s;
  // Only the model's own parameter: SEG:MARKER_DIAMETER is Vicon's reconstruction setting, not the
  // subject model's (gait-pig.c3d says 25 mm there while its Plug-in Gait output fits 14 mm).
  s.markerDiameter = processing(r, "MarkerDiameter");
  s.interAsisDistance = processing(r, "InterAsisDistance");
  const bool degrees = isWorkstation(r);
  const double angle = degrees ? std::numbers::pi / 180.0 : 1.0;
  bool anyAngle = false;
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "L" : "R";
    s.legLength[side] = processing(r, p + "LegLength");
    s.asisTrochanterDistance[side] = processing(r, p + "AsisTrocanterDistance");
    s.kneeWidth[side] = processing(r, p + "KneeWidth");
    s.ankleWidth[side] = processing(r, p + "AnkleWidth");
    double* angles[] = {&s.thighRotation[side], &s.shankRotation[side], &s.tibialTorsion[side],
                        &s.staticPlantarFlexion[side], &s.staticRotationOffset[side]};
    const char* names[] = {"ThighRotation", "ShankRotation", "TibialTorsion", "StaticPlantFlex", "StaticRotOff"};
    for (int k = 0; k < 5; ++k) {
      *angles[k] = processing(r, p + names[k]) * angle;
      anyAngle = anyAngle || std::isfinite(*angles[k]);
    }
  }
  if (anyAngle)
    notes.push_back(degrees ? "angle offsets (StaticPlantFlex, ...) read as degrees (Vicon Workstation file)"
                            : "angle offsets (StaticPlantFlex, ...) read as radians (Vicon Nexus convention)");
  return s;
}

ClinicalRecording clinicalAngles(const acquisition::Recording& r) {
  ClinicalRecording out;
  if (!r.orientations.empty()) {
    analysis::SkeletonKinematics k;
    k.compute(r.markers, r.orientations.rotations, r.orientations.rest);
    out.model = k.info() == analysis::SkeletonKinematics::Status::Ok ? "skeleton (" + k.layoutName() + ")" : "";
    out.angles = k.angles();
    out.unavailable = k.unavailable();
    out.notes = k.notes();
    return out;
  }
  analysis::PlugInGait::Options o;
  const char up = static_cast<char>(std::tolower(static_cast<unsigned char>(r.declared_up_axis)));
  if (up == 'x' || up == 'y' || up == 'z') o.up = Eigen::Vector3d::Unit(up - 'x');
  analysis::PlugInGaitSubject subject = plugInGaitSubject(r, out.notes);
  analysis::PlugInGait pig(subject, o);
  pig.compute(r.markers);
  out.model = pig.info() == analysis::PlugInGait::Status::Ok ? "plug-in-gait" : "";
  out.angles = pig.angles();
  out.unavailable = pig.unavailable();
  out.notes.insert(out.notes.end(), pig.notes().begin(), pig.notes().end());
  out.centres = pig.centres();
  return out;
}

std::vector<StoredCentre> compareCentresWithStored(const acquisition::Recording& r, const ClinicalRecording& c) {
  std::vector<StoredCentre> out;
  if (c.centres.cols() != 3 * analysis::PlugInGait::kCentreCount) return out;
  static const char* names[] = {"left_hip", "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle"};
  static const char* stored[] = {"LFEP", "RFEP", "LFEO", "RFEO", "LTIO", "RTIO"};
  for (int k = 0; k < analysis::PlugInGait::kCentreCount; ++k) {
    int m = r.markers.indexOf(stored[k]);
    const std::string suffix = std::string(":") + stored[k];
    for (int i = 0; m < 0 && i < r.markers.markerCount(); ++i) {
      const std::string& l = r.markers.labels[static_cast<std::size_t>(i)];
      if (l.size() > suffix.size() && l.compare(l.size() - suffix.size(), suffix.size(), suffix) == 0) m = i;
    }
    if (m < 0) continue;
    StoredCentre s{names[k], stored[k]};
    double sum = 0;
    for (int f = 0; f < std::min<int>(r.frameCount(), static_cast<int>(c.centres.rows())); ++f) {
      const Eigen::Vector3d ours = c.centres.block<1, 3>(f, 3 * k).transpose();
      if (r.markers.isMissing(f, m) || !ours.allFinite()) continue;
      const double d = (ours - r.markers.position(f, m)).norm() * 1000.0;
      ++s.frames;
      sum += d;
      s.maxMm = std::max(s.maxMm, d);
    }
    if (s.frames == 0) continue;
    s.meanMm = sum / s.frames;
    out.push_back(s);
  }
  return out;
}

std::pair<std::string, int> storedAngleOf(int channel) {
  using C = analysis::ClinicalChannel;
  if (channel < 0 || channel >= analysis::kClinicalChannelCount) return {"", 0};
  if (channel == static_cast<int>(C::LeftFootProgression)) return {"LFootProgressAngles", 2};
  if (channel == static_cast<int>(C::RightFootProgression)) return {"RFootProgressAngles", 2};
  if (channel >= static_cast<int>(C::PelvisTilt)) return {"RPelvisAngles", channel - static_cast<int>(C::PelvisTilt)};
  static const char* joints[] = {"Hip", "Knee", "Ankle"};
  const std::string side = channel < 9 ? "L" : "R";
  return {side + joints[(channel % 9) / 3] + "Angles", channel % 3};
}

std::vector<StoredAgreement> compareWithStored(const acquisition::Recording& r, const ClinicalRecording& c) {
  std::vector<StoredAgreement> out;
  const auto& q = r.quantities;
  for (int ch = 0; ch < analysis::kClinicalChannelCount; ++ch) {
    const auto [name, component] = storedAngleOf(ch);
    int index = q.indexOf(name);
    for (int i = 0; index < 0 && i < q.count(); ++i) {  // after a subject prefix ("A22:LHipAngles")
      const std::string& l = q.labels[static_cast<std::size_t>(i)];
      if (l.size() > name.size() && l[l.size() - name.size() - 1] == ':' &&
          l.compare(l.size() - name.size(), name.size(), name) == 0)
        index = i;
    }
    if (index < 0 || q.kinds[static_cast<std::size_t>(index)] != "angle") continue;
    StoredAgreement a;
    a.channel = ch;
    a.reference = q.labels[static_cast<std::size_t>(index)] + "[" + std::to_string(component) + "]";
    double sum = 0, sum2 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    const Eigen::Index rows = std::min<Eigen::Index>(q.values.rows(), c.angles.rows());
    for (Eigen::Index f = 0; f < rows; ++f) {
      const double ours = c.angles(f, ch), theirs = q.values(f, 3 * index + component);
      if (!std::isfinite(ours) || !std::isfinite(theirs)) continue;
      const double d = ours - theirs;
      ++a.frames;
      sum += d;
      sum2 += d * d;
      sx += ours;
      sy += theirs;
      sxx += ours * ours;
      syy += theirs * theirs;
      sxy += ours * theirs;
    }
    if (a.frames > 0) {
      const double n = a.frames;
      a.rms = std::sqrt(sum2 / n);
      a.bias = sum / n;
      const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
      a.correlation = vx > 0 && vy > 0 ? (sxy - sx * sy / n) / std::sqrt(vx * vy) : 0.0;
    }
    out.push_back(a);
  }
  return out;
}

}  // namespace aspace::cli
