#pragma once
// ReaderRegistry: the one table of recording formats — name, file extensions, how to recognise
// the first bytes, and the reader. readRecording() chooses by extension, then by content for files
// whose extension says nothing; adding a format is adding a row (ReaderRegistry.cpp).
#include <span>
#include <string>
#include <string_view>

#include "aspace/acquisition/Recording.h"
#include "aspace/acquisition/RecordingReader.h"

namespace aspace::acquisition {

struct RecordingFormat {
  std::string_view name;                         ///< "c3d", as Recording::format
  std::span<const std::string_view> extensions;  ///< lower case, with the dot
  bool (*recognises)(std::string_view head);     ///< true when the first bytes are this format's
  Recording (*read)(const std::string& path, const ReadOptions& options);
};

class ReaderRegistry {
 public:
  /// Bytes of a file's start that recognises() is given (fewer when the file is shorter).
  static constexpr std::size_t kHeadBytes = 16;
  static std::span<const RecordingFormat> formats();
  /// The format owning `path`'s extension (any case), or null.
  static const RecordingFormat* byExtension(const std::string& path);
  /// The first format that recognises `head`, or null.
  static const RecordingFormat* byContent(std::string_view head);
  /// ".c3d, .trc, .amc or .bvh" for messages.
  static std::string extensionList();
};

}  // namespace aspace::acquisition
