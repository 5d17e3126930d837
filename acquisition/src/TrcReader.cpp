#include "aspace/acquisition/TrcReader.h"

#include <cmath>
#include <optional>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingText.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {
namespace {

/// Metres per file unit, or nullopt for a unit we do not know (better an error than a silent
/// factor of 1000).
std::optional<double> metresPerUnit(std::string_view units) {
  if (equalsIgnoreCase(units, "mm") || equalsIgnoreCase(units, "millimeters")) return 0.001;
  if (equalsIgnoreCase(units, "cm") || equalsIgnoreCase(units, "centimeters")) return 0.01;
  if (equalsIgnoreCase(units, "m") || equalsIgnoreCase(units, "meters")) return 1.0;
  if (equalsIgnoreCase(units, "in") || equalsIgnoreCase(units, "inches")) return 0.0254;
  return std::nullopt;
}

bool isBlank(std::string_view line) { return trim(line).empty(); }

/// Data cells: tab separated (blanks meaningful); a row without tabs is whitespace separated.
std::vector<std::string_view> splitRow(std::string_view line) {
  if (line.find('\t') == std::string_view::npos) return splitWhitespace(line);
  return splitTabs(line);
}

}  // namespace

Recording TrcReader::read(const std::string& path) { return parse(readTextFile(path), path); }

Recording TrcReader::parse(std::string_view text, const std::string& name) {
  const TextLines lines(text, name);
  Recording rec;
  rec.file = name;
  rec.format = "trc";
  if (lines.size() == 0 || isBlank(text))
    lines.failFile("empty file; expected a TRC header starting with PathFileType");
  if (splitWhitespace(lines.line(0)).empty() ||
      !equalsIgnoreCase(splitWhitespace(lines.line(0))[0], "PathFileType"))
    lines.fail(0, "expected a TRC header starting with PathFileType, found " + quoted(trim(lines.line(0))));
  if (lines.size() < 5)
    lines.failFile("truncated header: expected 5 header lines, found " + std::to_string(lines.size()));

  // Header keys and values: whitespace split, because some exporters pad values with extra tabs.
  const auto keys = splitWhitespace(lines.line(1));
  const auto values = splitWhitespace(lines.line(2));
  if (values.size() < keys.size())
    lines.fail(2, "expected " + std::to_string(keys.size()) + " header values (one per key on line 2), found " +
                      std::to_string(values.size()));
  std::optional<double> rate;
  std::optional<long long> headerFrames, headerMarkers;
  std::string units;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k] == "DataRate") rate = lines.toDouble(2, values[k], "DataRate");
    else if (keys[k] == "NumFrames") headerFrames = lines.toInteger(2, values[k], "NumFrames");
    else if (keys[k] == "NumMarkers") headerMarkers = lines.toInteger(2, values[k], "NumMarkers");
    else if (keys[k] == "Units") units = std::string(values[k]);
    else if (keys[k] == "CameraRate") lines.toDouble(2, values[k], "CameraRate");
    else if (keys[k] == "OrigDataRate") lines.toDouble(2, values[k], "OrigDataRate");
    else if (keys[k] == "OrigDataStartFrame") lines.toInteger(2, values[k], "OrigDataStartFrame");
    else if (keys[k] == "OrigNumFrames") lines.toInteger(2, values[k], "OrigNumFrames");
  }
  if (!rate) lines.fail(1, "expected a DataRate header key, found none");
  if (!(*rate > 0.0)) lines.fail(2, "expected a positive DataRate, found " + std::to_string(*rate));
  if (units.empty()) lines.fail(1, "expected a Units header key, found none");
  const auto scale = metresPerUnit(units);
  if (!scale) lines.fail(2, "unsupported Units " + quoted(units) + "; expected mm, cm, m or in");
  rec.units = units;

  // Labels sit every third cell from cell 2 of line 4 (each spans its X, Y, Z columns).
  const auto labelCells = splitRow(lines.line(3));
  if (labelCells.size() < 2 || trim(labelCells[0]) != "Frame#")
    lines.fail(3, "expected the label line to start with Frame# and Time, found " + quoted(trim(lines.line(3))));
  std::vector<std::string> labels;
  for (std::size_t c = 2; c < labelCells.size(); c += 3) labels.emplace_back(trim(labelCells[c]));
  while (!labels.empty() && labels.back().empty()) labels.pop_back();
  for (std::size_t m = 0; m < labels.size(); ++m)
    if (labels[m].empty()) {
      labels[m] = "unlabeled" + std::to_string(m + 1);
      rec.warnings.push_back("marker " + std::to_string(m + 1) + " has no label; named " + labels[m]);
    }
  if (headerMarkers && *headerMarkers != static_cast<long long>(labels.size()))
    rec.warnings.push_back("header NumMarkers " + std::to_string(*headerMarkers) + " but " +
                           std::to_string(labels.size()) + " marker labels; using the labels");

  // Count rows before allocating: storage is sized by what the file holds, never by a header count.
  std::size_t firstData = 5;
  std::size_t rowCount = 0;
  for (std::size_t i = firstData; i < lines.size(); ++i)
    if (!isBlank(lines.line(i))) ++rowCount;
  if (rowCount == 0) lines.failFile("truncated: no data rows after the 5-line TRC header");
  if (headerFrames && *headerFrames != static_cast<long long>(rowCount))
    rec.warnings.push_back("header NumFrames " + std::to_string(*headerFrames) + " but the file holds " +
                           std::to_string(rowCount) + " data rows; using the rows");

  lines.checkSampleBudget(rowCount, labels.size(), text.size());
  const int markerCount = static_cast<int>(labels.size());
  rec.markers.labels = labels;
  rec.markers.rate_hz = *rate;
  rec.markers.resize(static_cast<int>(rowCount), markerCount);

  std::size_t partialCells = 0, rowsWithExtraCells = 0;
  bool nonConsecutiveWarned = false;
  long long previousFrame = 0;
  int row = 0;
  for (std::size_t i = firstData; i < lines.size(); ++i) {
    if (isBlank(lines.line(i))) continue;
    const auto cells = splitRow(lines.line(i));
    if (cells.size() < 2) lines.fail(i, "expected Frame# and Time cells, found " + quoted(trim(lines.line(i))));
    const long long frame = lines.toInteger(i, cells[0], "Frame#");
    lines.toDouble(i, cells[1], "Time");
    if (row == 0) {
      if (frame < -2147483647LL || frame > 2147483647LL) lines.fail(i, "Frame# out of range");
      rec.first_frame = static_cast<int>(frame);
    } else if (frame != previousFrame + 1 && !nonConsecutiveWarned) {
      rec.warnings.push_back("line " + std::to_string(lines.lineNumber(i)) + ": Frame# " + std::to_string(frame) +
                             " does not follow " + std::to_string(previousFrame));
      nonConsecutiveWarned = true;
    }
    previousFrame = frame;
    for (int m = 0; m < markerCount; ++m) {
      Eigen::Vector3d p;
      int blanks = 0;
      for (int a = 0; a < 3; ++a) {
        const std::size_t c = 2 + 3 * static_cast<std::size_t>(m) + a;
        if (c >= cells.size() || trim(cells[c]).empty()) {
          ++blanks;
          continue;
        }
        p[a] = lines.toDouble(i, cells[c], "a coordinate of " + labels[m]) * *scale;
      }
      if (blanks == 0) rec.markers.setPosition(row, m, p);
      else if (blanks < 3) ++partialCells;  // stays missing: a point with a blank axis is not a point
    }
    for (std::size_t c = 2 + 3 * static_cast<std::size_t>(markerCount); c < cells.size(); ++c)
      if (!trim(cells[c]).empty()) {
        ++rowsWithExtraCells;
        break;
      }
    ++row;
  }
  if (partialCells > 0)
    rec.warnings.push_back(std::to_string(partialCells) +
                           " samples had only some of X/Y/Z filled; they are treated as missing");
  if (rowsWithExtraCells > 0)
    rec.warnings.push_back(std::to_string(rowsWithExtraCells) + " rows hold values beyond the " +
                           std::to_string(markerCount) + " labelled markers; those cells are ignored");
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition
