#include "aspace/acquisition/RecordingReader.h"

#include <filesystem>
#include <fstream>

#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/ReaderRegistry.h"

namespace aspace::acquisition {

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
  return format->read(path, options);
}

}  // namespace aspace::acquisition
