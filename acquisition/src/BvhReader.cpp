#include "aspace/acquisition/BvhReader.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

#include "aspace/acquisition/BvhHierarchy.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingText.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {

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
  i = hierarchy.parse(lines, i) + 1;

  // "Frames: N" and "Frame Time: T".
  auto nextTokens = [&](const char* what) {
    while (i < lines.size() && trim(lines.line(i)).empty()) ++i;
    if (i >= lines.size()) lines.failFile(std::string("truncated: expected ") + what + " after MOTION");
    return splitWhitespace(lines.line(i));
  };
  auto t = nextTokens("Frames:");
  if (t.size() != 2 || t[0] != "Frames:") lines.fail(i, "expected 'Frames: N', found " + quoted(trim(lines.line(i))));
  const long long declaredFrames = lines.toInteger(i, t[1], "Frames");
  if (declaredFrames < 0) lines.fail(i, "expected a non-negative frame count, found " + std::to_string(declaredFrames));
  ++i;
  t = nextTokens("Frame Time:");
  if (t.size() != 3 || t[0] != "Frame" || t[1] != "Time:")
    lines.fail(i, "expected 'Frame Time: SECONDS', found " + quoted(trim(lines.line(i))));
  const double frameTime = lines.toDouble(i, t[2], "Frame Time");
  if (!(frameTime > 0.0)) lines.fail(i, "expected a positive Frame Time, found " + quoted(t[2]));
  ++i;
  // Exporters print 1/120 as .0083333: a rate within 1e-4 of a whole number is that number.
  double rate = 1.0 / frameTime;
  if (std::abs(rate - std::round(rate)) < 1e-4 * rate) rate = std::round(rate);

  // Count frame lines before allocating: the declared count is checked, never trusted for storage.
  std::size_t rows = 0;
  for (std::size_t k = i; k < lines.size(); ++k)
    if (!trim(lines.line(k)).empty()) ++rows;
  if (static_cast<long long>(rows) < declaredFrames)
    lines.failFile("truncated: Frames: " + std::to_string(declaredFrames) + " but only " + std::to_string(rows) +
                   " frame lines");
  if (static_cast<long long>(rows) > declaredFrames)
    rec.warnings.push_back("Frames: " + std::to_string(declaredFrames) + " but " + std::to_string(rows) +
                           " frame lines; reading them all");

  lines.checkSampleBudget(rows, hierarchy.joints().size(), text.size());
  const auto& joints = hierarchy.joints();
  const int markerCount = static_cast<int>(joints.size());
  rec.markers.rate_hz = rate;
  for (const auto& j : joints) rec.markers.labels.push_back(j.name);
  rec.markers.resize(static_cast<int>(rows), markerCount);

  std::vector<double> values(hierarchy.channelCount());
  std::vector<Eigen::Vector3d> positions(joints.size());
  std::vector<Eigen::Matrix3d> rotations(joints.size());
  // Rest pose (all channels zero): the reference of every joint orientation.
  {
    const std::vector<double> zeros(hierarchy.channelCount(), 0.0);
    hierarchy.pose(zeros.data(), positions, rotations);
    rec.orientations.rest.resize(markerCount, 3);
    for (int m = 0; m < markerCount; ++m) rec.orientations.rest.row(m) = (positions[m] * kMetresPerUnit).transpose();
  }
  rec.orientations.rotations.resize(static_cast<Eigen::Index>(rows), 4 * markerCount);
  const std::size_t expected = values.size();
  int row = 0;
  for (; i < lines.size(); ++i) {
    const std::string_view line = lines.line(i);
    if (trim(line).empty()) continue;
    const auto cells = splitWhitespace(line);
    if (cells.size() != expected)
      lines.fail(i, "expected " + std::to_string(expected) + " channel values, found " + std::to_string(cells.size()));
    for (std::size_t k = 0; k < expected; ++k) values[k] = lines.toDouble(i, cells[k], "a channel value");
    hierarchy.pose(values.data(), positions, rotations);
    for (int m = 0; m < markerCount; ++m) {
      rec.markers.setPosition(row, m, positions[m] * kMetresPerUnit);
      const Eigen::Quaterniond q(rotations[m]);
      rec.orientations.rotations.row(row).segment<4>(4 * m) << q.w(), q.x(), q.y(), q.z();
    }
    ++row;
  }

  // BVH states no unit: flag a skeleton whose rest height is implausible in CMU units.
  if (!joints.empty()) {
    std::vector<double> zeros(hierarchy.channelCount(), 0.0);
    hierarchy.pose(zeros.data(), positions, rotations);
    double low = positions[0].y(), high = low;
    for (const auto& p : positions) low = std::min(low, p.y()), high = std::max(high, p.y());
    const double height = (high - low) * kMetresPerUnit;
    if (height < 1.0 || height > 2.5) {
      char buffer[160];
      std::snprintf(buffer, sizeof buffer,
                    "rest-pose height %.3g m with CMU units (0.0254/0.45 m per unit); the file may use other units",
                    height);
      rec.warnings.push_back(buffer);
    }
  }
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition
