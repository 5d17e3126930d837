#pragma once
// The line a command prints for a file it could not handle: `FILE: reason`. A file error
// (base::FileError: ReadError, ModelFileError, SessionError) names its file already; any other error
// gets the file in front.
#include <exception>
#include <string>

#include "aspace/base/FileError.h"

namespace aspace::cli {

inline std::string fileErrorLine(const std::string& file, const std::exception& e) {
  if (dynamic_cast<const base::FileError*>(&e)) return e.what();
  return file + ": " + e.what();
}

}  // namespace aspace::cli
