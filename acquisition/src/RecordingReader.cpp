#include "aspace/acquisition/RecordingReader.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <optional>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/ReaderRegistry.h"
#include "aspace/acquisition/SubjectSplit.h"
#include "aspace/base/RegularFile.h"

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
  // Regular files only: a directory, FIFO or device is refused here, before any reader waits on it.
  std::optional<base::RegularFile> file;
  try {
    file.emplace(path);
  } catch (const base::FileError& e) {
    throw ReadError(e.file(), e.reason());
  }
  const RecordingFormat* format = ReaderRegistry::byExtension(path);
  if (format == nullptr) {
    char head[ReaderRegistry::kHeadBytes] = {};
    const ssize_t n = ::pread(file->fd(), head, sizeof head, 0);
    format = ReaderRegistry::byContent(std::string_view(head, n > 0 ? static_cast<std::size_t>(n) : 0));
  }
  file.reset();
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
