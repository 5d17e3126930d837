#include "aspace/acquisition/AmcReader.h"

#include <Eigen/Geometry>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "aspace/acquisition/ForwardKinematics.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingText.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {
namespace {

using Dof = AsfSkeleton::Dof;

bool isRotation(Dof d) { return d == Dof::RX || d == Dof::RY || d == Dof::RZ; }

/// A line holding only a frame number.
bool isFrameLine(const std::vector<std::string_view>& tokens) {
  if (tokens.size() != 1) return false;
  for (char c : tokens[0])
    if (c < '0' || c > '9') return false;
  return true;
}

std::vector<std::string_view> tokensOf(std::string_view line) { return splitWhitespace(line); }

// The rate stated in a header comment: "# Frame Rate: 200.000 fps" (Vicon Blade, BodyLanguage),
// "#FrameRate 120", "# frames per second = 60", "# Samples per second: 100". 0 when none is stated.
double commentRate(std::string_view line) {
  std::string l;
  for (char c : line) l.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  std::size_t at = std::string::npos, len = 0;
  for (std::string_view key : {"frame rate", "framerate", "frame-rate", "frames per second", "samples per second",
                               "sample rate", "samplerate"})
    if ((at = l.find(key)) != std::string::npos) {
      len = key.size();
      break;
    }
  if (at == std::string::npos) return 0.0;
  std::size_t i = at + len;
  while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == ':' || l[i] == '=')) ++i;
  std::size_t end = i;
  while (end < l.size() && (std::isdigit(static_cast<unsigned char>(l[end])) || l[end] == '.')) ++end;
  if (end == i) return 0.0;
  try {
    return std::stod(l.substr(i, end - i));
  } catch (const std::exception&) {
    return 0.0;
  }
}

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

// What the header (up to the first frame number) states.
struct AmcHeader {
  bool degrees = true;
  double rate = 0.0;  // 0: the file states none
  std::size_t firstFrameLine = 0;
};

AmcHeader readHeader(const TextLines& lines, const AsfSkeleton& skeleton) {
  AmcHeader h;
  h.degrees = skeleton.anglesInDegrees();
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const auto t = tokensOf(lines.line(i));
    if (t.empty()) continue;
    if (isFrameLine(t)) break;
    if (t[0][0] == '#') {
      if (t.size() >= 3 && t[0] == "#" && equalsIgnoreCase(t[1], "rate")) h.rate = lines.toDouble(i, t[2], "the rate hint");
      else if (t.size() >= 2 && equalsIgnoreCase(t[0], "#rate")) h.rate = lines.toDouble(i, t[1], "the rate hint");
      else if (const double stated = commentRate(lines.line(i)); stated != 0.0) h.rate = stated;
      else continue;
      if (!(h.rate > 0.0) || !std::isfinite(h.rate)) lines.fail(i, "expected a positive rate, found " + formatNumber(h.rate));
      continue;
    }
    if (t[0][0] != ':') lines.fail(i, "expected a frame number or a :KEYWORD header line, found " + quoted(t[0]));
    if (equalsIgnoreCase(t[0], ":DEGREES")) h.degrees = true;
    else if (equalsIgnoreCase(t[0], ":RADIANS")) h.degrees = false;
    else if (equalsIgnoreCase(t[0], ":SAMPLES-PER-SECOND")) {
      if (t.size() < 2) lines.fail(i, "expected a rate after :SAMPLES-PER-SECOND");
      h.rate = lines.toDouble(i, t[1], ":SAMPLES-PER-SECOND");
      if (!(h.rate > 0.0)) lines.fail(i, "expected a positive rate, found " + formatNumber(h.rate));
    }
  }
  h.firstFrameLine = i;
  return h;
}

// Labels (root, then the bones), marker and orientation storage, and the rest pose.
void allocate(Recording& rec, const AsfSkeleton& skeleton, ForwardKinematics& fk, std::size_t frameCount, double rate) {
  const auto& bones = skeleton.bones();
  const int markerCount = static_cast<int>(bones.size()) + 1;
  rec.markers.rate_hz = rate;
  rec.markers.labels.reserve(markerCount);
  rec.markers.labels.push_back("root");
  for (const auto& b : bones) rec.markers.labels.push_back(b.name);
  rec.markers.resize(static_cast<int>(frameCount), markerCount);
  // Rest pose (all motion values zero): the reference of every segment orientation.
  std::vector<double> pose(fk.poseSize(), 0.0);
  fk.compute(pose.data());
  const double restMetres = skeleton.metresPerUnit();
  rec.orientations.rest.resize(markerCount, 3);
  rec.orientations.rest.row(0) = (fk.rootPosition() * restMetres).transpose();
  for (std::size_t b = 0; b < bones.size(); ++b)
    rec.orientations.rest.row(static_cast<Eigen::Index>(b) + 1) = (fk.boneEnd(static_cast<int>(b)) * restMetres).transpose();
  rec.orientations.rotations.resize(static_cast<Eigen::Index>(frameCount), 4 * markerCount);
}

// The frames: each frame number line, then one line per bone with its dof values; a frame is
// posed when the next begins. Every frame must give the bones the first one gave.
class AmcFrames {
 public:
  AmcFrames(const TextLines& lines, const AsfSkeleton& skeleton, ForwardKinematics& fk, Recording& rec, bool degrees)
      : lines_(lines), skeleton_(skeleton), bones_(skeleton.bones()), fk_(fk), rec_(rec),
        pose_(fk.poseSize(), 0.0), given_(bones_.size() + 1, 0),
        angleScale_(degrees ? std::numbers::pi / 180.0 : 1.0), metres_(skeleton.metresPerUnit()) {}

  void read(std::size_t firstFrameLine) {
    for (std::size_t i = firstFrameLine; i < lines_.size(); ++i) {
      const auto t = tokensOf(lines_.line(i));
      if (t.empty() || t[0][0] == '#') continue;
      if (isFrameLine(t)) startFrame(i, t[0]);
      else boneValues(i, t);
    }
    finishFrame();
  }

 private:
  void startFrame(std::size_t i, std::string_view token) {
    finishFrame();
    frameNumber_ = lines_.toInteger(i, token, "the frame number");
    if (frameNumber_ > 2147483647LL) lines_.fail(i, "frame number out of range");
    if (row_ < 0) rec_.first_frame = static_cast<int>(frameNumber_);
    else if (frameNumber_ != previousFrame_ + 1 && !nonConsecutiveWarned_) {
      rec_.warnings.push_back("line " + std::to_string(lines_.lineNumber(i)) + ": frame " + std::to_string(frameNumber_) +
                              " does not follow " + std::to_string(previousFrame_));
      nonConsecutiveWarned_ = true;
    }
    previousFrame_ = frameNumber_;
    frameLine_ = i;
    ++row_;
    std::fill(pose_.begin(), pose_.end(), 0.0);
    std::fill(given_.begin(), given_.end(), 0);
  }

  void boneValues(std::size_t i, const std::vector<std::string_view>& t) {
    const std::string_view boneName = t[0];
    int slot = 0;
    const std::vector<Dof>* dofs = &skeleton_.root().order;
    int offset = fk_.rootPoseOffset();
    if (boneName != "root") {
      const int b = skeleton_.indexOf(boneName);
      if (b < 0) lines_.fail(i, "bone " + quoted(boneName) + " is not in the skeleton " + skeleton_.file());
      slot = b + 1;
      dofs = &bones_[b].dofs;
      offset = fk_.poseOffset(b);
    }
    if (given_[slot]) lines_.fail(i, "bone " + std::string(boneName) + " given twice in frame " + std::to_string(frameNumber_));
    given_[slot] = 1;
    if (t.size() - 1 != dofs->size())
      lines_.fail(i, "expected " + std::to_string(dofs->size()) + " values for " + std::string(boneName) + ", found " +
                         std::to_string(t.size() - 1));
    for (std::size_t k = 0; k < dofs->size(); ++k) {
      const double v = lines_.toDouble(i, t[k + 1], std::string(boneName));
      pose_[offset + k] = isRotation((*dofs)[k]) ? v * angleScale_ : v;
    }
  }

  // The first frame fixes which bones every frame gives.
  void checkBonesGiven() {
    if (row_ == 0) {
      givenInFirst_ = given_;
      std::string neverGiven;
      for (std::size_t b = 0; b < bones_.size(); ++b)
        if (!given_[b + 1] && !bones_[b].dofs.empty()) neverGiven += (neverGiven.empty() ? "" : " ") + bones_[b].name;
      if (!neverGiven.empty())
        rec_.warnings.push_back("bones with dofs absent from the motion (held at rest): " + neverGiven);
      if (!given_[0]) lines_.fail(frameLine_, "frame " + std::to_string(frameNumber_) + " gives no root values");
      return;
    }
    for (std::size_t b = 0; b < given_.size(); ++b)
      if (given_[b] != givenInFirst_[b])
        lines_.fail(frameLine_, "frame " + std::to_string(frameNumber_) + (given_[b] ? " gives " : " lacks ") +
                                    (b == 0 ? std::string("root") : bones_[b - 1].name) +
                                    ", unlike the first frame (truncated or inconsistent file?)");
  }

  void finishFrame() {
    if (row_ < 0) return;
    checkBonesGiven();
    fk_.compute(pose_.data());
    rec_.markers.setPosition(row_, 0, fk_.rootPosition() * metres_);
    for (std::size_t b = 0; b < bones_.size(); ++b)
      rec_.markers.setPosition(row_, static_cast<int>(b) + 1, fk_.boneEnd(b) * metres_);
    auto orientation = rec_.orientations.rotations.row(row_);
    const auto store = [&](int m, const Eigen::Matrix3d& r) {
      const Eigen::Quaterniond q(r);
      orientation.segment<4>(4 * m) << q.w(), q.x(), q.y(), q.z();
    };
    store(0, fk_.rootRotation());
    for (std::size_t b = 0; b < bones_.size(); ++b) store(static_cast<int>(b) + 1, fk_.boneRotation(static_cast<int>(b)));
  }

  const TextLines& lines_;
  const AsfSkeleton& skeleton_;
  const std::vector<AsfSkeleton::Bone>& bones_;
  ForwardKinematics& fk_;
  Recording& rec_;
  std::vector<double> pose_;
  std::vector<char> given_, givenInFirst_;  // slot 0: root
  const double angleScale_, metres_;
  std::size_t frameLine_ = 0;
  long long frameNumber_ = 0, previousFrame_ = 0;
  int row_ = -1;
  bool nonConsecutiveWarned_ = false;
};

}  // namespace

std::string AmcReader::findSkeleton(const std::string& amc_path) {
  namespace fs = std::filesystem;
  const fs::path amc(amc_path);
  const std::string stem = amc.stem().string();
  std::vector<fs::path> candidates = {amc.parent_path() / (stem + ".asf"), amc.parent_path() / (stem + ".ASF")};
  const auto underscore = stem.find('_');
  if (underscore != std::string::npos && underscore > 0) {
    candidates.push_back(amc.parent_path() / (stem.substr(0, underscore) + ".asf"));
    candidates.push_back(amc.parent_path() / (stem.substr(0, underscore) + ".ASF"));
  }
  std::string tried;
  for (const auto& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c.string();
    tried += (tried.empty() ? "" : ", ") + c.string();
  }
  throw ReadError(amc_path, "no ASF skeleton found (tried " + tried + "); name one with the asf path option");
}

Recording AmcReader::read(const std::string& amc_path, const std::string& asf_path) {
  const std::string text = readTextFile(amc_path);  // a missing AMC is reported before its skeleton
  const std::string skeletonPath = asf_path.empty() ? findSkeleton(amc_path) : asf_path;
  const AsfSkeleton skeleton = AsfSkeleton::read(skeletonPath);
  return parse(text, amc_path, skeleton);
}

Recording AmcReader::parse(std::string_view amc_text, const std::string& name, const AsfSkeleton& skeleton) {
  const TextLines lines(amc_text, name);
  Recording rec;
  rec.file = name;
  rec.format = "amc";
  rec.declared_up_axis = 'y';
  rec.units = "in/" + formatNumber(skeleton.lengthMultiplier());
  if (trim(amc_text).empty()) lines.failFile("empty file; expected AMC motion (:FULLY-SPECIFIED, frames)");

  AmcHeader header = readHeader(lines, skeleton);
  if (header.rate == 0.0) {
    header.rate = kDefaultRateHz;
    rec.rate_assumed = true;
    rec.warnings.push_back("no frame rate in the file (no '# Frame Rate: N fps' comment or :SAMPLES-PER-SECOND); " +
                           formatNumber(kDefaultRateHz) + " Hz assumed (the CMU rate); give --rate to set it");
  }
  // Count frames before allocating: storage follows what the file holds.
  std::size_t frameCount = 0;
  for (std::size_t k = header.firstFrameLine; k < lines.size(); ++k)
    if (isFrameLine(tokensOf(lines.line(k)))) ++frameCount;
  if (frameCount == 0) lines.failFile("truncated: no frames after the AMC header");
  lines.checkSampleBudget(frameCount, skeleton.bones().size() + 1, amc_text.size());

  ForwardKinematics fk(skeleton);
  allocate(rec, skeleton, fk, frameCount, header.rate);
  AmcFrames(lines, skeleton, fk, rec, header.degrees).read(header.firstFrameLine);
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition
