#pragma once
// SessionError: a session file that cannot be created, written or read. what() is "FILE: reason";
// file() and reason() from base::FileError, the one base of the file errors (ReadError, ModelFileError).
#include <string>

#include "aspace/base/FileError.h"

namespace aspace::replay {

class SessionError : public base::FileError {
 public:
  using base::FileError::FileError;
};

}  // namespace aspace::replay
