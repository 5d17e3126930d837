#pragma once
#include <string>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

struct ReadOptions {
  /// For AMC files: the skeleton to use; empty = the .asf of the same stem beside it
  /// (CMU naming: 07_06.amc -> 07.asf is also tried).
  std::string asf_path;
};

/// Opens any supported recording, choosing the reader by content and extension.
/// Throws ReadError naming the file and the problem.
Recording readRecording(const std::string& path, const ReadOptions& options = {});

}  // namespace aspace::acquisition
