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

// Line 2 keys, line 3 values: the rate, the counts the header claims and the units.
struct TrcHeader {
  double rate = 0.0;
  std::optional<long long> frames, markers;
  std::string units;
  double metresPerUnit = 1.0;
};

TrcHeader readHeader(const TextLines& lines) {
  // Header keys and values: whitespace split, because some exporters pad values with extra tabs.
  const auto keys = splitWhitespace(lines.line(1));
  const auto values = splitWhitespace(lines.line(2));
  if (values.size() < keys.size())
    lines.fail(2, "expected " + std::to_string(keys.size()) + " header values (one per key on line 2), found " +
                      std::to_string(values.size()));
  TrcHeader h;
  std::optional<double> rate;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (keys[k] == "DataRate") rate = lines.toDouble(2, values[k], "DataRate");
    else if (keys[k] == "NumFrames") h.frames = lines.toInteger(2, values[k], "NumFrames");
    else if (keys[k] == "NumMarkers") h.markers = lines.toInteger(2, values[k], "NumMarkers");
    else if (keys[k] == "Units") h.units = std::string(values[k]);
    else if (keys[k] == "CameraRate") lines.toDouble(2, values[k], "CameraRate");
    else if (keys[k] == "OrigDataRate") lines.toDouble(2, values[k], "OrigDataRate");
    else if (keys[k] == "OrigDataStartFrame") lines.toInteger(2, values[k], "OrigDataStartFrame");
    else if (keys[k] == "OrigNumFrames") lines.toInteger(2, values[k], "OrigNumFrames");
  }
  if (!rate) lines.fail(1, "expected a DataRate header key, found none");
  if (!(*rate > 0.0)) lines.fail(2, "expected a positive DataRate, found " + std::to_string(*rate));
  h.rate = *rate;
  if (h.units.empty()) lines.fail(1, "expected a Units header key, found none");
  const auto scale = metresPerUnit(h.units);
  if (!scale) lines.fail(2, "unsupported Units " + quoted(h.units) + "; expected mm, cm, m or in");
  h.metresPerUnit = *scale;
  return h;
}

// Labels sit every third cell from cell 2 of line 4 (each spans its X, Y, Z columns).
std::vector<std::string> readLabels(const TextLines& lines, std::vector<std::string>& warnings) {
  const auto labelCells = splitRow(lines.line(3));
  if (labelCells.size() < 2 || trim(labelCells[0]) != "Frame#")
    lines.fail(3, "expected the label line to start with Frame# and Time, found " + quoted(trim(lines.line(3))));
  std::vector<std::string> labels;
  for (std::size_t c = 2; c < labelCells.size(); c += 3) labels.emplace_back(trim(labelCells[c]));
  while (!labels.empty() && labels.back().empty()) labels.pop_back();
  for (std::size_t m = 0; m < labels.size(); ++m)
    if (labels[m].empty()) {
      labels[m] = "unlabeled" + std::to_string(m + 1);
      warnings.push_back("marker " + std::to_string(m + 1) + " has no label; named " + labels[m]);
    }
  return labels;
}

// The data rows (from line 6) into rec.markers, already sized; blank lines are skipped.
class TrcRows {
 public:
  TrcRows(const TextLines& lines, Recording& rec, double metresPerUnit)
      : lines_(lines), rec_(rec), scale_(metresPerUnit), markerCount_(rec.markers.markerCount()) {}

  void read(std::size_t firstData) {
    for (std::size_t i = firstData; i < lines_.size(); ++i) {
      if (isBlank(lines_.line(i))) continue;
      const auto cells = splitRow(lines_.line(i));
      if (cells.size() < 2) lines_.fail(i, "expected Frame# and Time cells, found " + quoted(trim(lines_.line(i))));
      const long long frame = lines_.toInteger(i, cells[0], "Frame#");
      lines_.toDouble(i, cells[1], "Time");
      frameNumber(i, frame);
      for (int m = 0; m < markerCount_; ++m) marker(i, cells, m);
      for (std::size_t c = 2 + 3 * static_cast<std::size_t>(markerCount_); c < cells.size(); ++c)
        if (!trim(cells[c]).empty()) {
          ++rowsWithExtraCells_;
          break;
        }
      ++row_;
    }
    if (partialCells_ > 0)
      rec_.warnings.push_back(std::to_string(partialCells_) +
                              " samples had only some of X/Y/Z filled; they are treated as missing");
    if (rowsWithExtraCells_ > 0)
      rec_.warnings.push_back(std::to_string(rowsWithExtraCells_) + " rows hold values beyond the " +
                              std::to_string(markerCount_) + " labelled markers; those cells are ignored");
  }

 private:
  void frameNumber(std::size_t i, long long frame) {
    if (row_ == 0) {
      if (frame < -2147483647LL || frame > 2147483647LL) lines_.fail(i, "Frame# out of range");
      rec_.first_frame = static_cast<int>(frame);
    } else if (frame != previousFrame_ + 1 && !nonConsecutiveWarned_) {
      rec_.warnings.push_back("line " + std::to_string(lines_.lineNumber(i)) + ": Frame# " + std::to_string(frame) +
                              " does not follow " + std::to_string(previousFrame_));
      nonConsecutiveWarned_ = true;
    }
    previousFrame_ = frame;
  }

  void marker(std::size_t i, const std::vector<std::string_view>& cells, int m) {
    Eigen::Vector3d p;
    int blanks = 0;
    for (int a = 0; a < 3; ++a) {
      const std::size_t c = 2 + 3 * static_cast<std::size_t>(m) + a;
      if (c >= cells.size() || trim(cells[c]).empty()) {
        ++blanks;
        continue;
      }
      p[a] = lines_.toDouble(i, cells[c], "a coordinate of " + rec_.markers.labels[m]) * scale_;
    }
    if (blanks == 0) rec_.markers.setPosition(row_, m, p);
    else if (blanks < 3) ++partialCells_;  // stays missing: a point with a blank axis is not a point
  }

  const TextLines& lines_;
  Recording& rec_;
  const double scale_;
  const int markerCount_;
  std::size_t partialCells_ = 0, rowsWithExtraCells_ = 0;
  bool nonConsecutiveWarned_ = false;
  long long previousFrame_ = 0;
  int row_ = 0;
};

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
  const TrcHeader header = readHeader(lines);
  rec.units = header.units;
  const std::vector<std::string> labels = readLabels(lines, rec.warnings);
  if (header.markers && *header.markers != static_cast<long long>(labels.size()))
    rec.warnings.push_back("header NumMarkers " + std::to_string(*header.markers) + " but " +
                           std::to_string(labels.size()) + " marker labels; using the labels");

  // Count rows before allocating: storage is sized by what the file holds, never by a header count.
  const std::size_t firstData = 5;
  std::size_t rowCount = 0;
  for (std::size_t i = firstData; i < lines.size(); ++i)
    if (!isBlank(lines.line(i))) ++rowCount;
  if (rowCount == 0) lines.failFile("truncated: no data rows after the 5-line TRC header");
  if (header.frames && *header.frames != static_cast<long long>(rowCount))
    rec.warnings.push_back("header NumFrames " + std::to_string(*header.frames) + " but the file holds " +
                           std::to_string(rowCount) + " data rows; using the rows");
  lines.checkSampleBudget(rowCount, labels.size(), text.size());
  rec.markers.labels = labels;
  rec.markers.rate_hz = header.rate;
  rec.markers.resize(static_cast<int>(rowCount), static_cast<int>(labels.size()));
  TrcRows(lines, rec, header.metresPerUnit).read(firstData);
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition
