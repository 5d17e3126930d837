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

  // Header up to the first frame number.
  bool degrees = skeleton.anglesInDegrees();
  double rate = 0.0;  // 0: the file states none
  std::size_t i = 0;
  for (; i < lines.size(); ++i) {
    const auto t = tokensOf(lines.line(i));
    if (t.empty()) continue;
    if (isFrameLine(t)) break;
    if (t[0][0] == '#') {
      if (t.size() >= 3 && t[0] == "#" && equalsIgnoreCase(t[1], "rate")) rate = lines.toDouble(i, t[2], "the rate hint");
      else if (t.size() >= 2 && equalsIgnoreCase(t[0], "#rate")) rate = lines.toDouble(i, t[1], "the rate hint");
      else if (const double stated = commentRate(lines.line(i)); stated != 0.0) rate = stated;
      else continue;
      if (!(rate > 0.0) || !std::isfinite(rate)) lines.fail(i, "expected a positive rate, found " + formatNumber(rate));
      continue;
    }
    if (t[0][0] != ':') lines.fail(i, "expected a frame number or a :KEYWORD header line, found " + quoted(t[0]));
    if (equalsIgnoreCase(t[0], ":DEGREES")) degrees = true;
    else if (equalsIgnoreCase(t[0], ":RADIANS")) degrees = false;
    else if (equalsIgnoreCase(t[0], ":SAMPLES-PER-SECOND")) {
      if (t.size() < 2) lines.fail(i, "expected a rate after :SAMPLES-PER-SECOND");
      rate = lines.toDouble(i, t[1], ":SAMPLES-PER-SECOND");
      if (!(rate > 0.0)) lines.fail(i, "expected a positive rate, found " + formatNumber(rate));
    }
  }
  const std::size_t firstFrameLine = i;
  if (rate == 0.0) {
    rate = kDefaultRateHz;
    rec.rate_assumed = true;
    rec.warnings.push_back("no frame rate in the file (no '# Frame Rate: N fps' comment or :SAMPLES-PER-SECOND); " +
                           formatNumber(kDefaultRateHz) + " Hz assumed (the CMU rate); give --rate to set it");
  }

  // Count frames before allocating: storage follows what the file holds.
  std::size_t frameCount = 0;
  for (std::size_t k = firstFrameLine; k < lines.size(); ++k)
    if (isFrameLine(tokensOf(lines.line(k)))) ++frameCount;
  if (frameCount == 0) lines.failFile("truncated: no frames after the AMC header");

  lines.checkSampleBudget(frameCount, skeleton.bones().size() + 1, amc_text.size());
  const auto& bones = skeleton.bones();
  const int markerCount = static_cast<int>(bones.size()) + 1;
  rec.markers.rate_hz = rate;
  rec.markers.labels.reserve(markerCount);
  rec.markers.labels.push_back("root");
  for (const auto& b : bones) rec.markers.labels.push_back(b.name);
  rec.markers.resize(static_cast<int>(frameCount), markerCount);

  ForwardKinematics fk(skeleton);
  std::vector<double> pose(fk.poseSize(), 0.0);
  // Rest pose (all motion values zero): the reference of every segment orientation.
  fk.compute(pose.data());
  const double restMetres = skeleton.metresPerUnit();
  rec.orientations.rest.resize(markerCount, 3);
  rec.orientations.rest.row(0) = (fk.rootPosition() * restMetres).transpose();
  for (std::size_t b = 0; b < bones.size(); ++b)
    rec.orientations.rest.row(static_cast<Eigen::Index>(b) + 1) = (fk.boneEnd(static_cast<int>(b)) * restMetres).transpose();
  rec.orientations.rotations.resize(static_cast<Eigen::Index>(frameCount), 4 * markerCount);
  std::vector<char> given(bones.size() + 1, 0), givenInFirst;  // slot 0: root
  std::size_t frameLine = 0;
  long long frameNumber = 0, previousFrame = 0;
  int row = -1;
  bool nonConsecutiveWarned = false;
  const double angleScale = degrees ? std::numbers::pi / 180.0 : 1.0;
  const double metres = skeleton.metresPerUnit();

  auto finishFrame = [&]() {
    if (row < 0) return;
    if (row == 0) {
      givenInFirst = given;
      std::string neverGiven;
      for (std::size_t b = 0; b < bones.size(); ++b)
        if (!given[b + 1] && !bones[b].dofs.empty()) neverGiven += (neverGiven.empty() ? "" : " ") + bones[b].name;
      if (!neverGiven.empty())
        rec.warnings.push_back("bones with dofs absent from the motion (held at rest): " + neverGiven);
      if (!given[0]) lines.fail(frameLine, "frame " + std::to_string(frameNumber) + " gives no root values");
    } else {
      for (std::size_t b = 0; b < given.size(); ++b)
        if (given[b] != givenInFirst[b])
          lines.fail(frameLine, "frame " + std::to_string(frameNumber) + (given[b] ? " gives " : " lacks ") +
                                    (b == 0 ? std::string("root") : bones[b - 1].name) +
                                    ", unlike the first frame (truncated or inconsistent file?)");
    }
    fk.compute(pose.data());
    rec.markers.setPosition(row, 0, fk.rootPosition() * metres);
    for (std::size_t b = 0; b < bones.size(); ++b) rec.markers.setPosition(row, static_cast<int>(b) + 1, fk.boneEnd(b) * metres);
    auto orientation = rec.orientations.rotations.row(row);
    const auto store = [&](int m, const Eigen::Matrix3d& r) {
      const Eigen::Quaterniond q(r);
      orientation.segment<4>(4 * m) << q.w(), q.x(), q.y(), q.z();
    };
    store(0, fk.rootRotation());
    for (std::size_t b = 0; b < bones.size(); ++b) store(static_cast<int>(b) + 1, fk.boneRotation(static_cast<int>(b)));
  };

  for (i = firstFrameLine; i < lines.size(); ++i) {
    const auto t = tokensOf(lines.line(i));
    if (t.empty() || t[0][0] == '#') continue;
    if (isFrameLine(t)) {
      finishFrame();
      frameNumber = lines.toInteger(i, t[0], "the frame number");
      if (frameNumber > 2147483647LL) lines.fail(i, "frame number out of range");
      if (row < 0) rec.first_frame = static_cast<int>(frameNumber);
      else if (frameNumber != previousFrame + 1 && !nonConsecutiveWarned) {
        rec.warnings.push_back("line " + std::to_string(lines.lineNumber(i)) + ": frame " + std::to_string(frameNumber) +
                               " does not follow " + std::to_string(previousFrame));
        nonConsecutiveWarned = true;
      }
      previousFrame = frameNumber;
      frameLine = i;
      ++row;
      std::fill(pose.begin(), pose.end(), 0.0);
      std::fill(given.begin(), given.end(), 0);
      continue;
    }
    const std::string_view boneName = t[0];
    int slot = 0;
    const std::vector<Dof>* dofs = &skeleton.root().order;
    int offset = fk.rootPoseOffset();
    if (boneName != "root") {
      const int b = skeleton.indexOf(boneName);
      if (b < 0) lines.fail(i, "bone " + quoted(boneName) + " is not in the skeleton " + skeleton.file());
      slot = b + 1;
      dofs = &bones[b].dofs;
      offset = fk.poseOffset(b);
    }
    if (given[slot]) lines.fail(i, "bone " + std::string(boneName) + " given twice in frame " + std::to_string(frameNumber));
    given[slot] = 1;
    if (t.size() - 1 != dofs->size())
      lines.fail(i, "expected " + std::to_string(dofs->size()) + " values for " + std::string(boneName) + ", found " +
                        std::to_string(t.size() - 1));
    for (std::size_t k = 0; k < dofs->size(); ++k) {
      const double v = lines.toDouble(i, t[k + 1], std::string(boneName));
      pose[offset + k] = isRotation((*dofs)[k]) ? v * angleScale : v;
    }
  }
  finishFrame();
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition
