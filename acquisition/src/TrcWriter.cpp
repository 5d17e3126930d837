#include "aspace/acquisition/TrcWriter.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace aspace::acquisition {

namespace {
std::string fixed(double v, const char* format) {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
}  // namespace

TrcWriter::Rotation TrcWriter::toYUp(char up_axis) {
  switch (up_axis) {
    case 'z': return {{0, 2, 1}, {1, 1, -1}};   // Z up: X stays, Y = Z, Z = -Y (det +1)
    case 'x': return {{1, 0, 2}, {1, 1, -1}};   // X up: X = Y, Y = X, Z = -Z (det +1)
    default: return {};
  }
}

std::string TrcWriter::cleanLabel(const std::string& label) {
  std::string out = label;
  for (char& c : out)
    if (c == '\t' || c == '\r' || c == '\n') c = '_';
  return out;
}

std::string TrcWriter::encode(const Recording& rec, const std::string& file_name) {
  const analysis::MarkerSequence& m = rec.markers;
  const int points = m.markerCount(), frames = m.frameCount();
  if (!(m.rate_hz > 0) || !std::isfinite(m.rate_hz)) throw std::invalid_argument(rec.file + ": TRC needs a positive rate");
  if (m.positions.cols() != 3 * points || m.missing.cols() != points || m.missing.rows() != frames)
    throw std::invalid_argument(rec.file + ": marker arrays do not match " + std::to_string(points) + " labels");
  const Rotation r = toYUp(rec.declared_up_axis);
  const std::string rate = fixed(m.rate_hz, "%.17g");
  std::string out;
  out += "PathFileType\t4\t(X/Y/Z)\t" + cleanLabel(file_name) + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out += rate + "\t" + rate + "\t" + std::to_string(frames) + "\t" + std::to_string(points) + "\tm\t" + rate + "\t" +
         std::to_string(rec.first_frame) + "\t" + std::to_string(frames) + "\n";
  out += "Frame#\tTime";
  for (const auto& l : m.labels) out += "\t" + cleanLabel(l) + "\t\t";
  out += "\n\t";
  for (int p = 1; p <= points; ++p) {
    const std::string n = std::to_string(p);
    out += "\tX" + n + "\tY" + n + "\tZ" + n;
  }
  out += "\n\n";
  for (int f = 0; f < frames; ++f) {
    out += std::to_string(rec.first_frame + f) + "\t" + fixed(rec.timeOfRow(f), "%.17g");
    for (int p = 0; p < points; ++p) {
      if (m.isMissing(f, p)) {
        out += "\t\t\t";
        continue;
      }
      for (int a = 0; a < 3; ++a)
        out += "\t" + fixed(r.sign[a] * static_cast<double>(static_cast<float>(m.positions(f, 3 * p + r.index[a]))), "%.9g");
    }
    out += "\n";
  }
  return out;
}

void TrcWriter::write(const Recording& recording, const std::string& path) {
  const std::string name = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const std::string text = encode(recording, name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create TRC file");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace aspace::acquisition
