#include "aspace/acquisition/RecordingReader.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/ReaderRegistry.h"
#include "aspace/acquisition/SubjectSplit.h"

namespace aspace::acquisition {

namespace {
std::string hz(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g Hz", v);
  return b;
}

void applyRate(Recording& r, double rate_hz) {
  if (rate_hz == 0.0) return;
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw ReadError(r.file, "--rate " + hz(rate_hz) + ": expected a positive rate");
  if (r.rate_assumed) {
    // The reader's "assumed" warning is answered: the rate is given now.
    std::erase_if(r.warnings, [](const std::string& w) { return w.find("give --rate to set it") != std::string::npos; });
  } else if (std::abs(r.markers.rate_hz - rate_hz) > 1e-9 * rate_hz) {
    r.warnings.push_back("rate " + hz(rate_hz) + " given overrides the file's " + hz(r.markers.rate_hz));
  }
  r.markers.rate_hz = rate_hz;
  r.rate_assumed = false;
}
}  // namespace

Recording readRecording(const std::string& path, const ReadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw ReadError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw ReadError(path, "is a directory, expected a recording file");
  const RecordingFormat* format = ReaderRegistry::byExtension(path);
  if (format == nullptr) {
    std::ifstream in(path, std::ios::binary);
    char head[ReaderRegistry::kHeadBytes] = {};
    in.read(head, sizeof head);
    format = ReaderRegistry::byContent(std::string_view(head, static_cast<std::size_t>(in.gcount())));
  }
  if (format == nullptr) throw ReadError(path, "unsupported format; expected " + ReaderRegistry::extensionList());
  Recording r = format->read(path, options);
  applyRate(r, options.rate_hz);
  return r;
}

std::vector<Recording> readSubjects(const std::string& path, const ReadOptions& options) {
  Recording r = readRecording(path, options);
  if (!options.subject.empty()) return {subjectPart(r, options.subject)};
  return splitSubjects(r);
}

}  // namespace aspace::acquisition
