#include "aspace/acquisition/BvhReader.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

#include "aspace/acquisition/BvhHierarchy.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingText.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {

namespace {

// The MOTION header: "Frames: N" and "Frame Time: T", from line `i` on.
struct BvhMotion {
  long long declaredFrames = 0;
  double rate = 0.0;
  std::size_t firstFrameLine = 0;
};

BvhMotion readMotionHeader(const TextLines& lines, std::size_t i) {
  auto nextTokens = [&](const char* what) {
    while (i < lines.size() && trim(lines.line(i)).empty()) ++i;
    if (i >= lines.size()) lines.failFile(std::string("truncated: expected ") + what + " after MOTION");
    return splitWhitespace(lines.line(i));
  };
  BvhMotion m;
  auto t = nextTokens("Frames:");
  if (t.size() != 2 || t[0] != "Frames:") lines.fail(i, "expected 'Frames: N', found " + quoted(trim(lines.line(i))));
  m.declaredFrames = lines.toInteger(i, t[1], "Frames");
  if (m.declaredFrames < 0) lines.fail(i, "expected a non-negative frame count, found " + std::to_string(m.declaredFrames));
  ++i;
  t = nextTokens("Frame Time:");
  if (t.size() != 3 || t[0] != "Frame" || t[1] != "Time:")
    lines.fail(i, "expected 'Frame Time: SECONDS', found " + quoted(trim(lines.line(i))));
  const double frameTime = lines.toDouble(i, t[2], "Frame Time");
  if (!(frameTime > 0.0)) lines.fail(i, "expected a positive Frame Time, found " + quoted(t[2]));
  // Exporters print 1/120 as .0083333: a rate within 1e-4 of a whole number is that number.
  m.rate = 1.0 / frameTime;
  if (std::abs(m.rate - std::round(m.rate)) < 1e-4 * m.rate) m.rate = std::round(m.rate);
  m.firstFrameLine = i + 1;
  return m;
}

// Joint positions and rotations of the rest pose (all channels zero).
void restPose(const BvhHierarchy& hierarchy, std::vector<Eigen::Vector3d>& positions, std::vector<Eigen::Matrix3d>& rotations) {
  const std::vector<double> zeros(hierarchy.channelCount(), 0.0);
  hierarchy.pose(zeros.data(), positions, rotations);
}

// Every frame line posed into rec.markers and rec.orientations (already sized).
void readFrames(const TextLines& lines, std::size_t first, const BvhHierarchy& hierarchy, Recording& rec) {
  const int markerCount = static_cast<int>(hierarchy.joints().size());
  std::vector<double> values(hierarchy.channelCount());
  std::vector<Eigen::Vector3d> positions(hierarchy.joints().size());
  std::vector<Eigen::Matrix3d> rotations(hierarchy.joints().size());
  const std::size_t expected = values.size();
  int row = 0;
  for (std::size_t i = first; i < lines.size(); ++i) {
    const std::string_view line = lines.line(i);
    if (trim(line).empty()) continue;
    const auto cells = splitWhitespace(line);
    if (cells.size() != expected)
      lines.fail(i, "expected " + std::to_string(expected) + " channel values, found " + std::to_string(cells.size()));
    for (std::size_t k = 0; k < expected; ++k) values[k] = lines.toDouble(i, cells[k], "a channel value");
    hierarchy.pose(values.data(), positions, rotations);
    for (int m = 0; m < markerCount; ++m) {
      rec.markers.setPosition(row, m, positions[m] * BvhReader::kMetresPerUnit);
      const Eigen::Quaterniond q(rotations[m]);
      rec.orientations.rotations.row(row).segment<4>(4 * m) << q.w(), q.x(), q.y(), q.z();
    }
    ++row;
  }
}

// BVH states no unit: flags a skeleton whose rest height is implausible in CMU units.
void checkRestHeight(const BvhHierarchy& hierarchy, std::vector<std::string>& warnings) {
  if (hierarchy.joints().empty()) return;
  std::vector<Eigen::Vector3d> positions(hierarchy.joints().size());
  std::vector<Eigen::Matrix3d> rotations(hierarchy.joints().size());
  restPose(hierarchy, positions, rotations);
  double low = positions[0].y(), high = low;
  for (const auto& p : positions) low = std::min(low, p.y()), high = std::max(high, p.y());
  const double height = (high - low) * BvhReader::kMetresPerUnit;
  if (height < 1.0 || height > 2.5) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "rest-pose height %.3g m with CMU units (0.0254/0.45 m per unit); the file may use other units", height);
    warnings.push_back(buffer);
  }
}

}  // namespace

Recording BvhReader::read(const std::string& path) { return parse(readTextFile(path), path); }

Recording BvhReader::parse(std::string_view text, const std::string& name) {
  const TextLines lines(text, name);
  Recording rec;
  rec.file = name;
  rec.format = "bvh";
  rec.units = "in/0.45";
  rec.declared_up_axis = 'y';
  if (trim(text).empty()) lines.failFile("empty file; expected a BVH file starting with HIERARCHY");
  std::size_t i = 0;
  while (i < lines.size() && trim(lines.line(i)).empty()) ++i;
  if (trim(lines.line(i)) != "HIERARCHY") lines.fail(i, "expected HIERARCHY, found " + quoted(trim(lines.line(i))));
  BvhHierarchy hierarchy;
  const BvhMotion motion = readMotionHeader(lines, hierarchy.parse(lines, i) + 1);

  // Count frame lines before allocating: the declared count is checked, never trusted for storage.
  std::size_t rows = 0;
  for (std::size_t k = motion.firstFrameLine; k < lines.size(); ++k)
    if (!trim(lines.line(k)).empty()) ++rows;
  if (static_cast<long long>(rows) < motion.declaredFrames)
    lines.failFile("truncated: Frames: " + std::to_string(motion.declaredFrames) + " but only " + std::to_string(rows) +
                   " frame lines");
  if (static_cast<long long>(rows) > motion.declaredFrames)
    rec.warnings.push_back("Frames: " + std::to_string(motion.declaredFrames) + " but " + std::to_string(rows) +
                           " frame lines; reading them all");
  lines.checkSampleBudget(rows, hierarchy.joints().size(), text.size());

  const auto& joints = hierarchy.joints();
  const int markerCount = static_cast<int>(joints.size());
  rec.markers.rate_hz = motion.rate;
  for (const auto& j : joints) rec.markers.labels.push_back(j.name);
  rec.markers.resize(static_cast<int>(rows), markerCount);
  std::vector<Eigen::Vector3d> positions(joints.size());
  std::vector<Eigen::Matrix3d> rotations(joints.size());
  restPose(hierarchy, positions, rotations);  // the reference of every joint orientation
  rec.orientations.rest.resize(markerCount, 3);
  for (int m = 0; m < markerCount; ++m) rec.orientations.rest.row(m) = (positions[m] * kMetresPerUnit).transpose();
  rec.orientations.rotations.resize(static_cast<Eigen::Index>(rows), 4 * markerCount);
  readFrames(lines, motion.firstFrameLine, hierarchy, rec);
  checkRestHeight(hierarchy, rec.warnings);
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition
