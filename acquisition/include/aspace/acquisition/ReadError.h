#pragma once
#include <string>

#include "aspace/base/FileError.h"

namespace aspace::acquisition {

/// A recording that cannot be read. what() is "FILE: reason", reason saying what was expected
/// and what was found (file() and reason() from base::FileError).
class ReadError : public base::FileError {
 public:
  using base::FileError::FileError;
};

}  // namespace aspace::acquisition
