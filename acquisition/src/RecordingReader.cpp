#include "aspace/acquisition/RecordingReader.h"

#include <optional>
#include <unistd.h>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/ReaderRegistry.h"
#include "aspace/base/RegularFile.h"

namespace aspace::acquisition {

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
  return format->read(path, options);
}

}  // namespace aspace::acquisition
